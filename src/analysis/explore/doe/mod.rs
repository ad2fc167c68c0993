//! Design of experiments (SPEC §10): plans (full factorial, fractional 2^(k−1), central
//! composite) over any numeric design parameters, virtual tests by the model (or typed
//! and imported responses), quadratic response surfaces by least squares with R² and the
//! ANOVA table, Derringer desirability, and the optimum by Nelder–Mead over the
//! continuous factors with the discrete ones enumerated.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

mod desirability;
mod study;
mod surface;

pub use desirability::*;
pub use study::*;
pub use surface::*;

use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{Analysis, AnalysisOptions, analyze_design};
use crate::design::{Design, Param};

/// A factor: a design parameter and its levels (file units).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Factor {
    /// The parameter, e.g. `Param::SmallBaseMm` (written as its file key).
    #[serde(rename = "key")]
    pub param: Param,
    /// Levels, increasing.
    pub levels: Vec<f64>,
    /// Only the given levels make sense (e.g. `slot.count`): enumerated, not optimised.
    pub discrete: bool,
}

impl Factor {
    /// Centre and half-range of the levels (for the coded −1…+1 variables).
    #[must_use]
    pub fn coding(&self) -> (f64, f64) {
        let lo = self.levels.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self
            .levels
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        (0.5 * (lo + hi), (0.5 * (hi - lo)).max(f64::MIN_POSITIVE))
    }

    /// Coded value of `v`.
    #[must_use]
    pub fn code(&self, v: f64) -> f64 {
        let (c, h) = self.coding();
        (v - c) / h
    }

    /// Actual value of coded `x`.
    #[must_use]
    pub fn decode(&self, x: f64) -> f64 {
        let (c, h) = self.coding();
        c + h * x
    }
}

/// An experimental plan.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Plan {
    /// Every combination of every factor's levels.
    FullFactorial,
    /// Two levels (lowest, highest) per factor, half fraction 2^(k−1) with the last
    /// factor generated as the product of the others (resolution k).
    HalfFraction,
    /// Face-centred central composite: 2^k corners, 2k axial points at ±1, the centre.
    CentralComposite,
}

/// The most runs a plan may have: a larger one is refused, not attempted.
pub const MAX_RUNS: usize = 10_000;

/// How many runs `plan` has over `factors`, counted without building them (checked: an
/// overflow is "too many").
///
/// # Errors
/// [`DoeError::TooManyRuns`] above [`MAX_RUNS`].
pub fn run_count(factors: &[Factor], plan: Plan) -> Result<usize, DoeError> {
    let k = factors.len();
    let too_many = |count: Option<usize>| DoeError::TooManyRuns {
        count: count.map_or_else(|| "more than usize".to_string(), |c| c.to_string()),
        limit: MAX_RUNS,
    };
    let corners = |free: usize| {
        u32::try_from(free)
            .ok()
            .and_then(|f| 1usize.checked_shl(f))
            .filter(|_| free < usize::BITS as usize)
    };
    let n = if k == 0 {
        Some(0)
    } else {
        match plan {
            Plan::FullFactorial => factors
                .iter()
                .try_fold(1usize, |acc, f| acc.checked_mul(f.levels.len())),
            Plan::HalfFraction => corners(if k > 1 { k - 1 } else { k }),
            Plan::CentralComposite => corners(k)
                .and_then(|c| c.checked_add(2 * k))
                .and_then(|c| c.checked_add(1)),
        }
    };
    match n {
        Some(n) if n <= MAX_RUNS => Ok(n),
        other => Err(too_many(other)),
    }
}

/// The runs of a plan (actual values, one row per run); empty when the plan is over
/// [`MAX_RUNS`] (check [`run_count`] first).
#[must_use]
pub fn runs(factors: &[Factor], plan: Plan) -> Vec<Vec<f64>> {
    let k = factors.len();
    if k == 0 || run_count(factors, plan).is_err() {
        return Vec::new();
    }
    let corners = |fraction: bool| -> Vec<Vec<f64>> {
        let free = if fraction && k > 1 { k - 1 } else { k };
        (0..1usize << free)
            .map(|m| {
                let mut coded: Vec<f64> = (0..free)
                    .map(|i| if m >> i & 1 == 1 { 1.0 } else { -1.0 })
                    .collect();
                if free < k {
                    coded.push(coded.iter().product());
                }
                coded
                    .iter()
                    .zip(factors)
                    .map(|(x, f)| f.decode(*x))
                    .collect()
            })
            .collect()
    };
    match plan {
        Plan::FullFactorial => {
            let mut rows = vec![Vec::new()];
            for f in factors {
                rows = rows
                    .into_iter()
                    .flat_map(|r| {
                        f.levels.iter().map(move |l| {
                            let mut r = r.clone();
                            r.push(*l);
                            r
                        })
                    })
                    .collect();
            }
            rows
        }
        Plan::HalfFraction => corners(true),
        Plan::CentralComposite => {
            let mut rows = corners(false);
            for i in 0..k {
                for s in [-1.0, 1.0] {
                    rows.push(
                        factors
                            .iter()
                            .enumerate()
                            .map(|(j, f)| f.decode(if i == j { s } else { 0.0 }))
                            .collect(),
                    );
                }
            }
            rows.push(factors.iter().map(|f| f.decode(0.0)).collect());
            rows
        }
    }
}

/// A response the model computes (a virtual test).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Response {
    /// No-load speed in extension (mm/s).
    NoLoadSpeedExtension,
    /// No-load speed in retraction (mm/s).
    NoLoadSpeedRetraction,
    /// Dead stroke at the lever (mm).
    DeadStroke,
    /// Mixability worst |Δv| (mm/s).
    WorstDv,
    /// Largest internal leakage, one body (L/min).
    MaxLeakage,
    /// Seized-spool consumption (L/min).
    SeizedConsumption,
    /// %pilot.
    PctPilot,
}

impl Response {
    /// Every response.
    pub const ALL: [Self; 7] = [
        Self::NoLoadSpeedExtension,
        Self::NoLoadSpeedRetraction,
        Self::DeadStroke,
        Self::WorstDv,
        Self::MaxLeakage,
        Self::SeizedConsumption,
        Self::PctPilot,
    ];

    /// Name with unit.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::NoLoadSpeedExtension => "no-load speed ext [mm/s]",
            Self::NoLoadSpeedRetraction => "no-load speed ret [mm/s]",
            Self::DeadStroke => "dead stroke [mm]",
            Self::WorstDv => "worst |Δv| [mm/s]",
            Self::MaxLeakage => "max leakage [L/min]",
            Self::SeizedConsumption => "seized consumption [L/min]",
            Self::PctPilot => "%pilot [%]",
        }
    }

    /// Name with unit, and the reading in force for a response a sheet item reads
    /// (the dead stroke, SPEC §18).
    #[must_use]
    pub fn label_in(self, limits: &crate::analysis::SpecLimits) -> String {
        use crate::analysis::spec::readings::Reading as _;
        match self {
            Self::DeadStroke => format!("dead stroke, {} [mm]", limits.dead_stroke_reading.label()),
            other => other.label().to_string(),
        }
    }

    /// Short key for files and the command line.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::NoLoadSpeedExtension => "speed_ext_mm_s",
            Self::NoLoadSpeedRetraction => "speed_ret_mm_s",
            Self::DeadStroke => "dead_stroke_mm",
            Self::WorstDv => "worst_dv_mm_s",
            Self::MaxLeakage => "max_leakage_l_min",
            Self::SeizedConsumption => "seized_l_min",
            Self::PctPilot => "pct_pilot",
        }
    }

    /// Parses [`Response::key`].
    #[must_use]
    pub fn parse(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.key() == key)
    }

    /// Its value in an analysis (display units); NaN when not defined (no reference,
    /// no restriction).
    #[must_use]
    pub fn value(self, a: &Analysis) -> f64 {
        use crate::units::{m_s_to_mm_s, m3_s_to_l_min};
        let f = &a.figures;
        match self {
            Self::NoLoadSpeedExtension => m_s_to_mm_s(f.no_load_speed_extension_m_s),
            Self::NoLoadSpeedRetraction => m_s_to_mm_s(f.no_load_speed_retraction_m_s),
            // The sheet's own item, so that the response follows the reading in force
            // (SPEC §18: the overlap per side by default).
            Self::DeadStroke => a
                .spec
                .iter()
                .find(|i| i.id == "dead_stroke")
                .and_then(|i| i.value)
                .unwrap_or(f64::NAN),
            Self::WorstDv => a
                .mixability
                .as_ref()
                .map_or(f64::NAN, |m| m_s_to_mm_s(m.max_abs_dv_m_s)),
            Self::MaxLeakage => m3_s_to_l_min(f.max_leakage_m3_s),
            Self::SeizedConsumption => m3_s_to_l_min(f.seized_consumption_m3_s),
            Self::PctPilot => f.pct_pilot.unwrap_or(f64::NAN),
        }
    }
}

/// Why a DOE step failed.
#[derive(Debug, thiserror::Error)]
pub enum DoeError {
    /// Cancelled.
    #[error("cancelled")]
    Cancelled,
    /// A plan too large to run.
    #[error(
        "{count} runs: more than {limit} are refused (fewer factors or levels, or a fractional plan)"
    )]
    TooManyRuns {
        /// Runs the plan would have.
        count: String,
        /// The limit.
        limit: usize,
    },
}

/// The design at one run.
#[must_use]
pub fn run_design(base: &Design, factors: &[Factor], values: &[f64]) -> Design {
    let mut d = base.clone();
    for (f, v) in factors.iter().zip(values) {
        f.param.set(&mut d, *v);
    }
    d
}

/// Virtual tests: the model's responses at every run (rows × responses, display units;
/// NaN where a run makes no valid geometry), runs spread over the cores.
///
/// # Errors
/// [`DoeError`].
#[allow(clippy::too_many_arguments)]
pub fn virtual_tests(
    base: &Design,
    factors: &[Factor],
    plan_runs: &[Vec<f64>],
    responses: &[Response],
    reference: &SpeedReference,
    limits: &crate::analysis::SpecLimits,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<Vec<Vec<f64>>, DoeError> {
    let options = AnalysisOptions {
        points: 201,
        load_points: 11,
        limits: limits.clone(),
    };
    plan_runs
        .par_iter()
        .map(|values| {
            if cancel.load(Ordering::Relaxed) {
                return Err(DoeError::Cancelled);
            }
            let d = run_design(base, factors, values);
            let row = match d.to_servo() {
                Ok(servo) => match analyze_design(&d, &servo, Some(reference), &options) {
                    Ok(a) => responses.iter().map(|r| r.value(&a)).collect(),
                    Err(_) => vec![f64::NAN; responses.len()],
                },
                Err(_) => vec![f64::NAN; responses.len()],
            };
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(row)
        })
        .collect()
}

/// Factors from imported test results: levels are the distinct values of each column
/// (`slot.count` is discrete).
#[must_use]
pub fn factors_from_runs(params: &[Param], runs: &[Vec<f64>]) -> Vec<Factor> {
    params
        .iter()
        .enumerate()
        .map(|(i, &param)| {
            let mut levels: Vec<f64> = runs.iter().map(|r| r[i]).collect();
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            Factor {
                param,
                levels,
                discrete: matches!(param, Param::SlotCount | Param::Chamber2SlotCount),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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

#[cfg(test)]
mod run_count_tests {
    use super::*;

    /// `k` factors (counting needs only their levels: past the 38 parameters they repeat).
    fn factors(k: usize, levels: usize) -> Vec<Factor> {
        (0..k)
            .map(|i| Factor {
                param: Param::ALL[i % Param::ALL.len()],
                levels: (0..levels).map(|l| l as f64).collect(),
                discrete: false,
            })
            .collect()
    }

    #[test]
    fn counts_without_building_and_refuses_large_plans() {
        assert_eq!(run_count(&factors(2, 3), Plan::FullFactorial).unwrap(), 9);
        assert_eq!(run_count(&factors(6, 3), Plan::FullFactorial).unwrap(), 729);
        assert_eq!(run_count(&factors(3, 3), Plan::HalfFraction).unwrap(), 4);
        assert_eq!(
            run_count(&factors(3, 2), Plan::CentralComposite).unwrap(),
            15
        );
        for (f, plan) in [
            (factors(10, 3), Plan::FullFactorial),
            (factors(70, 2), Plan::HalfFraction),
            (factors(200, 3), Plan::FullFactorial),
        ] {
            let e = run_count(&f, plan).unwrap_err().to_string();
            assert!(e.contains("more than 10000 are refused"), "{e}");
            assert!(runs(&f, plan).is_empty());
        }
        assert_eq!(runs(&factors(6, 3), Plan::FullFactorial).len(), 729);
    }
}
