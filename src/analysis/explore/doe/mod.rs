//! Design of experiments (SPEC §10): plans (full factorial, fractional 2^(k−1), central
//! composite) over any numeric design parameters, virtual tests by the model (or typed
//! and imported responses), quadratic response surfaces by least squares with R² and the
//! ANOVA table, Derringer desirability, and the optimum by Nelder–Mead over the
//! continuous factors with the discrete ones enumerated.

mod desirability;
mod plan;
mod response;
mod study;
mod surface;

pub use desirability::{
    Desirability, Goal, LevelCurve, Optimum, PRESSURE_GAIN_GOAL_PCT_PER_PCT, curves_by_level,
    default_goal, desirability_at, desirability_curve, desirability_map, flat_interval, optimize,
    overall,
};
pub use plan::{DoeError, Factor, MAX_RUNS, Plan, factors_from_runs, run_count, run_design, runs};
pub use response::{Response, model_responses, virtual_tests};
pub use study::{
    CONTOUR_CELLS, CURVE_POINTS, Confirmation, DEFAULT_FLAT_SHARE, DoeStudy, virtual_study,
};
pub use surface::{AnovaRow, DropReason, Surface, Term, fit_all, fit_quadratic};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Param;

    /// A factor on the `i`-th parameter (the tests need distinct ones, not their meaning).
    fn factor(i: usize, levels: &[f64]) -> Factor {
        Factor {
            param: Param::ALL[i],
            levels: levels.to_vec(),
            discrete: false,
        }
    }

    #[test]
    fn exact_quadratic_is_recovered_with_r2_one() {
        let f = vec![factor(0, &[-1.0, 0.0, 1.0]), factor(1, &[10.0, 20.0, 30.0])];
        let rows = runs(&f, Plan::FullFactorial);
        assert_eq!(rows.len(), 9);
        let truth =
            |x1: f64, x2: f64| 1.0 + 2.0 * x1 - 3.0 * x2 + 0.5 * x1 * x1 + x1 * x2 - 0.25 * x2 * x2;
        let coded: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| vec![f[0].code(r[0]), f[1].code(r[1])])
            .collect();
        let y: Vec<f64> = coded.iter().map(|c| truth(c[0], c[1])).collect();
        let s = fit_quadratic(&f, &coded, &y);
        assert!((s.r2 - 1.0).abs() < 1e-12, "{}", s.r2);
        for (i, expected) in [1.0, 2.0, -3.0, 0.5, -0.25, 1.0].iter().enumerate() {
            assert!(
                (s.coefficients[i] - expected).abs() < 1e-9,
                "{:?} = {}",
                s.terms[i],
                s.coefficients[i]
            );
        }
        assert!(s.predict(&[0.3, -0.7]) - truth(0.3, -0.7) < 1e-9);
        assert_eq!(s.anova[0].df, 5);
        assert_eq!(s.anova[1].df, 3);
    }

    #[test]
    fn plans_have_the_expected_runs() {
        let f: Vec<Factor> = (0..4).map(|i| factor(i, &[0.0, 1.0])).collect();
        assert_eq!(runs(&f, Plan::FullFactorial).len(), 16);
        let half = runs(&f, Plan::HalfFraction);
        assert_eq!(half.len(), 8);
        // The generated column is the product of the others (coded).
        for r in &half {
            let c: Vec<f64> = r.iter().zip(&f).map(|(v, f)| f.code(*v)).collect();
            assert_eq!(c[3], c[0] * c[1] * c[2]);
        }
        assert_eq!(runs(&f, Plan::CentralComposite).len(), 16 + 8 + 1);
    }

    #[test]
    fn desirability_matches_hand_values() {
        let min = Desirability {
            goal: Goal::Minimize {
                target: 2.0,
                upper: 10.0,
            },
            shape: 1.0,
            importance: 1.0,
        };
        assert_eq!(min.of(1.0), 1.0);
        assert!((min.of(6.0) - 0.5).abs() < 1e-12);
        assert_eq!(min.of(12.0), 0.0);
        let max = Desirability {
            goal: Goal::Maximize {
                lower: 90.0,
                target: 110.0,
            },
            shape: 2.0,
            importance: 1.0,
        };
        assert!((max.of(100.0) - 0.25).abs() < 1e-12);
        let target = Desirability {
            goal: Goal::Target {
                lower: 90.0,
                target: 106.0,
                upper: 130.0,
            },
            shape: 1.0,
            importance: 1.0,
        };
        assert!((target.of(98.0) - 0.5).abs() < 1e-12);
        assert!((target.of(118.0) - 0.5).abs() < 1e-12);
        assert_eq!(target.of(131.0), 0.0);
        let range = Desirability {
            goal: Goal::Range {
                lower: 0.0,
                upper: 1.0,
            },
            shape: 1.0,
            importance: 1.0,
        };
        assert_eq!(range.of(0.5), 1.0);
        assert_eq!(range.of(1.5), 0.0);
        // Weighted geometric mean: (0.5^1 · 0.25^3)^(1/4) = 0.5^(7/4).
        assert!((overall(&[0.5, 0.25], &[1.0, 3.0]) - 0.5f64.powf(1.75)).abs() < 1e-12);
        assert_eq!(overall(&[0.5, 0.0], &[1.0, 1.0]), 0.0);
    }

    #[test]
    fn optimum_of_a_known_surface() {
        // y = (x − 0.3)² on coded x; target y = 0 → optimum at x = 0.3 coded.
        let f = vec![factor(0, &[0.0, 1.0, 2.0])];
        let s = Surface {
            terms: vec![Term::Intercept, Term::Linear(0), Term::Square(0)],
            coefficients: vec![0.09, -0.6, 1.0],
            r2: 1.0,
            adjusted_r2: 1.0,
            anova: Vec::new(),
            runs_used: 3,
            dropped: Vec::new(),
        };
        let g = Desirability {
            goal: Goal::Minimize {
                target: 0.0,
                upper: 1.0,
            },
            shape: 1.0,
            importance: 1.0,
        };
        let o = optimize(&f, &[s], &[g]);
        assert!((o.values[0] - 1.3).abs() < 1e-3, "{:?}", o.values);
        assert!(o.overall > 0.999);
    }
}
