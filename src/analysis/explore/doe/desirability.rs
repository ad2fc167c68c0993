//! Derringer desirability per response, their weighted geometric mean, the optimum by
//! Nelder–Mead on the surfaces (discrete factors enumerated), the desirability curve and
//! map the window draws, and the goals that the spec limits imply.

use super::plan::Factor;
use super::response::Response;
use super::surface::Surface;
use crate::numerics::nelder_mead;

/// A Derringer desirability function.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Goal {
    /// 1 at or below `target`, 0 at or above `upper`.
    Minimize {
        /// Fully desirable at or below.
        target: f64,
        /// Not acceptable at or above.
        upper: f64,
    },
    /// 0 at or below `lower`, 1 at or above `target`.
    Maximize {
        /// Not acceptable at or below.
        lower: f64,
        /// Fully desirable at or above.
        target: f64,
    },
    /// 1 at `target`, falling to 0 at `lower` and `upper`.
    Target {
        /// Lower limit.
        lower: f64,
        /// Target.
        target: f64,
        /// Upper limit.
        upper: f64,
    },
    /// 1 inside [lower, upper], 0 outside.
    Range {
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
}

/// A response's desirability: goal, shape exponent and importance.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Desirability {
    /// The goal.
    pub goal: Goal,
    /// Shape exponent s (1 = linear).
    pub shape: f64,
    /// Importance weight in the overall desirability.
    pub importance: f64,
}

impl Desirability {
    /// Desirability of `y` in [0, 1] (Derringer & Suich).
    #[must_use]
    pub fn of(&self, y: f64) -> f64 {
        if !y.is_finite() {
            return 0.0;
        }
        let s = self.shape;
        let d = match self.goal {
            Goal::Minimize { target, upper } => {
                if y <= target {
                    1.0
                } else if y >= upper {
                    0.0
                } else {
                    ((upper - y) / (upper - target)).powf(s)
                }
            }
            Goal::Maximize { lower, target } => {
                if y >= target {
                    1.0
                } else if y <= lower {
                    0.0
                } else {
                    ((y - lower) / (target - lower)).powf(s)
                }
            }
            Goal::Target {
                lower,
                target,
                upper,
            } => {
                if y < lower || y > upper {
                    0.0
                } else if y <= target {
                    ((y - lower) / (target - lower).max(f64::MIN_POSITIVE)).powf(s)
                } else {
                    ((upper - y) / (upper - target).max(f64::MIN_POSITIVE)).powf(s)
                }
            }
            Goal::Range { lower, upper } => f64::from(u8::from((lower..=upper).contains(&y))),
        };
        d.clamp(0.0, 1.0)
    }
}

/// The pressure-gain slope's default goal, maximised from the first to the second
/// (%/%): an assumption, the sheet has no limit on it.
pub const PRESSURE_GAIN_GOAL_PCT_PER_PCT: (f64, f64) = (5.0, 50.0);

/// Overall desirability: the importance-weighted geometric mean of the individual ones.
#[must_use]
pub fn overall(d: &[f64], importance: &[f64]) -> f64 {
    let total: f64 = importance.iter().sum();
    if total <= 0.0 || d.iter().any(|v| *v <= 0.0) {
        return 0.0;
    }
    (d.iter()
        .zip(importance)
        .map(|(d, w)| w * d.ln())
        .sum::<f64>()
        / total)
        .exp()
}

/// The optimum of the overall desirability on the response surfaces.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// Factor values (file units).
    pub values: Vec<f64>,
    /// Predicted responses there.
    pub predicted: Vec<f64>,
    /// Individual desirabilities.
    pub desirability: Vec<f64>,
    /// Overall desirability.
    pub overall: f64,
}

/// Overall desirability at actual factor values.
#[must_use]
pub fn desirability_at(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    values: &[f64],
) -> (Vec<f64>, Vec<f64>, f64) {
    let coded: Vec<f64> = factors
        .iter()
        .zip(values)
        .map(|(f, v)| f.code(*v))
        .collect();
    let predicted: Vec<f64> = surfaces.iter().map(|s| s.predict(&coded)).collect();
    let d: Vec<f64> = predicted.iter().zip(goals).map(|(y, g)| g.of(*y)).collect();
    let importance: Vec<f64> = goals.iter().map(|g| g.importance).collect();
    let o = overall(&d, &importance);
    (predicted, d, o)
}

/// Maximises the overall desirability: Nelder–Mead over the continuous factors (inside
/// their level range) from several starts, every combination of the discrete factors'
/// levels enumerated.
#[must_use]
pub fn optimize(factors: &[Factor], surfaces: &[Surface], goals: &[Desirability]) -> Optimum {
    let continuous: Vec<usize> = (0..factors.len())
        .filter(|&i| !factors[i].discrete)
        .collect();
    let discrete: Vec<usize> = (0..factors.len())
        .filter(|&i| factors[i].discrete)
        .collect();
    let mut combos: Vec<Vec<f64>> = vec![Vec::new()];
    for &i in &discrete {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                factors[i].levels.iter().map(move |l| {
                    let mut c = c.clone();
                    c.push(*l);
                    c
                })
            })
            .collect();
    }
    let mut best: Option<Optimum> = None;
    for combo in combos {
        let assemble = |x: &[f64]| -> Vec<f64> {
            let mut v = vec![0.0; factors.len()];
            for (k, &i) in continuous.iter().enumerate() {
                v[i] = factors[i].decode(x[k]);
            }
            for (k, &i) in discrete.iter().enumerate() {
                v[i] = combo[k];
            }
            v
        };
        let m = continuous.len();
        let (lo, hi) = (vec![-1.0; m], vec![1.0; m]);
        let mut starts: Vec<Vec<f64>> = vec![vec![0.0; m]];
        for s in [-0.6, 0.6] {
            starts.push(vec![s; m]);
        }
        for start in starts {
            let (x, _, _) = if m == 0 {
                (Vec::new(), 0.0, 0)
            } else {
                nelder_mead(
                    |x| -desirability_at(factors, surfaces, goals, &assemble(x)).2,
                    &start,
                    0.4,
                    &lo,
                    &hi,
                    2000,
                    1e-10,
                )
            };
            let values = assemble(&x);
            let (predicted, desirability, o) = desirability_at(factors, surfaces, goals, &values);
            if best.as_ref().is_none_or(|b| o > b.overall) {
                best = Some(Optimum {
                    values,
                    predicted,
                    desirability,
                    overall: o,
                });
            }
        }
    }
    best.unwrap_or(Optimum {
        values: Vec::new(),
        predicted: Vec::new(),
        desirability: Vec::new(),
        overall: 0.0,
    })
}

/// The overall desirability along factor `i` (others at the optimum), `points` values
/// over its coded range: (factor value, D).
#[must_use]
pub fn desirability_curve(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    optimum: &Optimum,
    i: usize,
    points: usize,
) -> Vec<[f64; 2]> {
    curve_through(factors, surfaces, goals, &optimum.values, i, points)
}

/// The overall desirability along factor `i` through the point `at` (file units).
fn curve_through(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    at: &[f64],
    i: usize,
    points: usize,
) -> Vec<[f64; 2]> {
    let f = &factors[i];
    let (c, h) = f.coding();
    let last = points.max(2) - 1;
    (0..=last)
        .map(|k| {
            let x = c + h * (-1.0 + 2.0 * k as f64 / last as f64);
            let mut v = at.to_vec();
            v[i] = x;
            [x, desirability_at(factors, surfaces, goals, &v).2]
        })
        .collect()
}

/// One desirability curve along a continuous factor, at one level of a discrete factor
/// (the others at the optimum).
#[derive(Clone, Debug, PartialEq)]
pub struct LevelCurve {
    /// The discrete factor and its level (`None`: no discrete factor, the optimum's curve).
    pub level: Option<(usize, f64)>,
    /// (factor value, D).
    pub points: Vec<[f64; 2]>,
}

/// The desirability curves along factor `i`: one per level of each discrete factor (the
/// others at the optimum), or the optimum's alone when no factor is discrete or `i` is.
#[must_use]
pub fn curves_by_level(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    optimum: &Optimum,
    i: usize,
    points: usize,
) -> Vec<LevelCurve> {
    let mut curves = Vec::new();
    if !factors[i].discrete {
        for (j, f) in factors
            .iter()
            .enumerate()
            .filter(|(j, f)| *j != i && f.discrete)
        {
            for &level in &f.levels {
                let mut at = optimum.values.clone();
                at[j] = level;
                curves.push(LevelCurve {
                    level: Some((j, level)),
                    points: curve_through(factors, surfaces, goals, &at, i, points),
                });
            }
        }
    }
    if curves.is_empty() {
        curves.push(LevelCurve {
            level: None,
            points: desirability_curve(factors, surfaces, goals, optimum, i, points),
        });
    }
    curves
}

/// Steps of the flat interval's scan over a factor's range.
const FLAT_SCAN_STEPS: usize = 400;

/// The flatness of the optimum along continuous factor `i` (the others held at the
/// optimum): the interval around it where D ≥ (1 − `share`)·D*, each end found on a scan
/// of the level range and refined by bisection (to 1e-9 of the range). `None` for a
/// discrete factor or D* = 0.
#[must_use]
pub fn flat_interval(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    optimum: &Optimum,
    i: usize,
    share: f64,
) -> Option<[f64; 2]> {
    if factors[i].discrete || optimum.overall <= 0.0 || optimum.values.len() != factors.len() {
        return None;
    }
    let threshold = (1.0 - share) * optimum.overall;
    let d = |x: f64| {
        let mut v = optimum.values.clone();
        v[i] = x;
        desirability_at(factors, surfaces, goals, &v).2
    };
    let (c, h) = factors[i].coding();
    let x0 = optimum.values[i];
    let step = 2.0 * h / FLAT_SCAN_STEPS as f64;
    // From the optimum towards `edge` (−1 or +1): the last x inside, refined.
    let end = |sign: f64| {
        let edge = c + sign * h;
        let mut inside = x0;
        loop {
            let next = inside + sign * step;
            if (next - edge) * sign > 0.0 {
                if d(edge) >= threshold {
                    return edge;
                }
                return bisect(&d, threshold, inside, edge);
            }
            if d(next) < threshold {
                return bisect(&d, threshold, inside, next);
            }
            inside = next;
        }
    };
    Some([end(-1.0), end(1.0)])
}

/// The crossing of `d = threshold` between `inside` (d ≥ threshold) and `outside`.
fn bisect(d: &dyn Fn(f64) -> f64, threshold: f64, mut inside: f64, mut outside: f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (inside + outside);
        if d(mid) >= threshold {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// The overall desirability over factors `a` (columns) and `b` (rows, from the highest
/// down), the others at the optimum: `n × n` cell centres over the coded square.
#[must_use]
pub fn desirability_map(
    factors: &[Factor],
    surfaces: &[Surface],
    goals: &[Desirability],
    optimum: &Optimum,
    (a, b): (usize, usize),
    n: usize,
) -> Vec<f64> {
    let mut values = Vec::with_capacity(n * n);
    for row in (0..n).rev() {
        for col in 0..n {
            let mut v = optimum.values.clone();
            v[a] = factors[a].decode(-1.0 + 2.0 * (col as f64 + 0.5) / n as f64);
            v[b] = factors[b].decode(-1.0 + 2.0 * (row as f64 + 0.5) / n as f64);
            values.push(desirability_at(factors, surfaces, goals, &v).2);
        }
    }
    values
}

/// The desirability goal of a response that the spec limits imply: the no-load speeds
/// on target in the band, the dead stroke, |Δv|, leakage (per body) and the seized
/// consumption minimised under their limits, %pilot maximised from the sheet's limit (70 %)
/// up to 100 %.
#[must_use]
pub fn default_goal(r: Response, limits: &crate::analysis::SpecLimits) -> Desirability {
    let per_body = f64::from(limits.bodies.max(1));
    let goal = match r {
        Response::NoLoadSpeedExtension | Response::NoLoadSpeedRetraction => Goal::Target {
            lower: limits.no_load_speed_min_mm_s,
            target: limits.no_load_speed_target_mm_s,
            upper: limits.no_load_speed_max_mm_s,
        },
        Response::DeadStroke => {
            // The limit of the reading in force (SPEC §18: per side by default).
            let upper = limits.dead_stroke_limit_mm(limits.dead_stroke_reading);
            Goal::Minimize {
                target: 0.5 * upper,
                upper,
            }
        }
        Response::WorstDv => Goal::Minimize {
            target: 0.0,
            upper: limits.mixability_max_mm_s,
        },
        Response::MaxLeakage => Goal::Minimize {
            target: 0.0,
            upper: limits.leakage_max_l_min / per_body,
        },
        Response::SeizedConsumption => Goal::Minimize {
            target: 0.75 * limits.seized_consumption_max_l_min,
            upper: limits.seized_consumption_max_l_min,
        },
        // The study's goal (SPEC §18, eq 55): at least the limit (70 %) and as large as
        // possible; over 100 % behaves as 100 % (fully desirable from there on).
        Response::PctPilot => Goal::Maximize {
            lower: limits.pilot_min_pct,
            target: 100.0,
        },
        // No sheet limit: a stiffer null is better for the loop (an assumption, said in
        // docs/model.md §10.6): from 5 %/% up to 50 %/% (the default design: 22 %/%).
        Response::PressureGain => Goal::Maximize {
            lower: PRESSURE_GAIN_GOAL_PCT_PER_PCT.0,
            target: PRESSURE_GAIN_GOAL_PCT_PER_PCT.1,
        },
    };
    Desirability {
        goal,
        shape: 1.0,
        importance: 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pct_pilot_is_maximised_from_the_studys_70_and_capped_at_100() {
        let g = default_goal(Response::PctPilot, &crate::analysis::SpecLimits::default());
        assert_eq!(
            g.goal,
            Goal::Maximize {
                lower: 70.0,
                target: 100.0
            }
        );
        assert_eq!(g.of(70.0), 0.0);
        assert!((g.of(85.0) - 0.5).abs() < 1e-12);
        // Over 100 % behaves as 100 % (the slot never reaches the restriction's area).
        assert_eq!(g.of(100.0), 1.0);
        assert_eq!(g.of(140.0), 1.0);
    }
}
