//! Design of experiments (SPEC §10): plans (full factorial, fractional 2^(k−1), central
//! composite) over any numeric design parameters, virtual tests by the model (or typed
//! and imported responses), quadratic response surfaces by least squares with R² and the
//! ANOVA table, Derringer desirability, and the optimum by Nelder–Mead over the
//! continuous factors with the discrete ones enumerated.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{Analysis, AnalysisOptions, analyze};
use crate::design::Design;
use crate::numerics::nelder_mead;

/// A factor: a design parameter (file key) and its levels (file units).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Factor {
    /// Design file key, e.g. `slot.small_base_mm`.
    pub key: String,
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
        use crate::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min};
        let f = &a.figures;
        match self {
            Self::NoLoadSpeedExtension => m_s_to_mm_s(f.no_load_speed_extension_m_s),
            Self::NoLoadSpeedRetraction => m_s_to_mm_s(f.no_load_speed_retraction_m_s),
            Self::DeadStroke => m_to_mm(f.dead_stroke_lever_m),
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
    /// A factor key is not a design parameter.
    #[error("factor {0}")]
    Factor(String),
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
///
/// # Errors
/// A factor key that is not a design parameter.
pub fn run_design(base: &Design, factors: &[Factor], values: &[f64]) -> Result<Design, DoeError> {
    let mut d = base.clone();
    for (f, v) in factors.iter().zip(values) {
        d.set_parameter(&f.key, *v).map_err(DoeError::Factor)?;
    }
    Ok(d)
}

/// Virtual tests: the model's responses at every run (rows × responses, display units;
/// NaN where a run makes no valid geometry), runs spread over the cores.
///
/// # Errors
/// [`DoeError`].
pub fn virtual_tests(
    base: &Design,
    factors: &[Factor],
    plan_runs: &[Vec<f64>],
    responses: &[Response],
    reference: &SpeedReference,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<Vec<Vec<f64>>, DoeError> {
    let options = AnalysisOptions {
        points: 201,
        load_points: 11,
        ..AnalysisOptions::default()
    };
    plan_runs
        .par_iter()
        .map(|values| {
            if cancel.load(Ordering::Relaxed) {
                return Err(DoeError::Cancelled);
            }
            let d = run_design(base, factors, values)?;
            let row = match d.to_servo() {
                Ok(servo) => {
                    match analyze(&servo, d.oil_temperature_c(), Some(reference), &options) {
                        Ok(a) => responses.iter().map(|r| r.value(&a)).collect(),
                        Err(_) => vec![f64::NAN; responses.len()],
                    }
                }
                Err(_) => vec![f64::NAN; responses.len()],
            };
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(row)
        })
        .collect()
}

/// One term of the quadratic model in coded variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// The constant.
    Intercept,
    /// `x_i`.
    Linear(usize),
    /// `x_i²`.
    Square(usize),
    /// `x_i·x_j`.
    Interaction(usize, usize),
}

impl Term {
    fn eval(self, x: &[f64]) -> f64 {
        match self {
            Self::Intercept => 1.0,
            Self::Linear(i) => x[i],
            Self::Square(i) => x[i] * x[i],
            Self::Interaction(i, j) => x[i] * x[j],
        }
    }

    /// Readable name with factor keys.
    #[must_use]
    pub fn name(self, factors: &[Factor]) -> String {
        let k = |i: usize| factors.get(i).map_or("?", |f| f.key.as_str());
        match self {
            Self::Intercept => "1".into(),
            Self::Linear(i) => k(i).into(),
            Self::Square(i) => format!("{}²", k(i)),
            Self::Interaction(i, j) => format!("{}·{}", k(i), k(j)),
        }
    }
}

/// A row of the ANOVA table.
#[derive(Clone, Debug, PartialEq)]
pub struct AnovaRow {
    /// Source: regression, residual, total.
    pub source: &'static str,
    /// Degrees of freedom.
    pub df: usize,
    /// Sum of squares.
    pub ss: f64,
    /// Mean square (None for the total).
    pub ms: Option<f64>,
    /// F statistic (regression only).
    pub f: Option<f64>,
    /// p-value of F (regression only, needs residual degrees of freedom).
    pub p: Option<f64>,
}

/// A fitted quadratic response surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Terms of the model (square terms only for factors with three or more levels).
    pub terms: Vec<Term>,
    /// Coefficients (coded variables).
    pub coefficients: Vec<f64>,
    /// Coefficient of determination.
    pub r2: f64,
    /// Adjusted R² (NaN without residual degrees of freedom).
    pub adjusted_r2: f64,
    /// The ANOVA table.
    pub anova: Vec<AnovaRow>,
    /// Runs used (rows with a finite response).
    pub runs_used: usize,
}

impl Surface {
    /// Prediction at coded `x`.
    #[must_use]
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .zip(&self.coefficients)
            .map(|(t, c)| c * t.eval(x))
            .sum()
    }
}

/// Fits the full quadratic model to coded runs `x` and responses `y` by least squares
/// (SVD, so that a plan too small for some terms still fits the rest). Rows whose response
/// is NaN are left out.
#[must_use]
pub fn fit_quadratic(factors: &[Factor], x: &[Vec<f64>], y: &[f64]) -> Surface {
    let k = factors.len();
    let mut terms = vec![Term::Intercept];
    terms.extend((0..k).map(Term::Linear));
    for (i, f) in factors.iter().enumerate() {
        let mut distinct = f.levels.clone();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        if distinct.len() >= 3 {
            terms.push(Term::Square(i));
        }
    }
    for i in 0..k {
        for j in i + 1..k {
            terms.push(Term::Interaction(i, j));
        }
    }
    let rows: Vec<usize> = (0..y.len().min(x.len()))
        .filter(|&r| y[r].is_finite())
        .collect();
    let n = rows.len();
    let p = terms.len();
    let a = DMatrix::from_fn(n, p, |r, c| terms[c].eval(&x[rows[r]]));
    let b = DVector::from_iterator(n, rows.iter().map(|&r| y[r]));
    let coefficients: Vec<f64> = a
        .clone()
        .svd(true, true)
        .solve(&b, 1e-10)
        .map_or_else(|_| vec![0.0; p], |c| c.iter().copied().collect());
    let mean = if n > 0 { b.sum() / n as f64 } else { 0.0 };
    let fitted = &a * DVector::from_vec(coefficients.clone());
    let ss_total: f64 = b.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = b
        .iter()
        .zip(fitted.iter())
        .map(|(v, f)| (v - f).powi(2))
        .sum();
    let ss_reg = (ss_total - ss_res).max(0.0);
    let rank = a.rank(1e-9 * a.norm().max(1.0));
    let df_reg = rank.saturating_sub(1);
    let df_res = n.saturating_sub(rank);
    let r2 = if ss_total > 0.0 {
        1.0 - ss_res / ss_total
    } else {
        1.0
    };
    let adjusted_r2 = if df_res > 0 && n > 1 {
        1.0 - (ss_res / df_res as f64) / (ss_total / (n - 1) as f64).max(f64::MIN_POSITIVE)
    } else {
        f64::NAN
    };
    let ms_reg = (df_reg > 0).then(|| ss_reg / df_reg as f64);
    let ms_res = (df_res > 0).then(|| ss_res / df_res as f64);
    let f = ms_reg
        .zip(ms_res)
        .and_then(|(r, e)| (e > 0.0).then(|| r / e));
    let p_value = f.and_then(|f| {
        use statrs::distribution::{ContinuousCDF, FisherSnedecor};
        FisherSnedecor::new(df_reg as f64, df_res as f64)
            .ok()
            .map(|d| 1.0 - d.cdf(f))
    });
    Surface {
        terms,
        coefficients,
        r2,
        adjusted_r2,
        anova: vec![
            AnovaRow {
                source: "regression",
                df: df_reg,
                ss: ss_reg,
                ms: ms_reg,
                f,
                p: p_value,
            },
            AnovaRow {
                source: "residual",
                df: df_res,
                ss: ss_res,
                ms: ms_res,
                f: None,
                p: None,
            },
            AnovaRow {
                source: "total",
                df: n.saturating_sub(1),
                ss: ss_total,
                ms: None,
                f: None,
                p: None,
            },
        ],
        runs_used: n,
    }
}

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

/// Factors from imported test results: levels are the distinct values of each column
/// (`slot.count` is discrete).
#[must_use]
pub fn factors_from_runs(keys: &[String], runs: &[Vec<f64>]) -> Vec<Factor> {
    keys.iter()
        .enumerate()
        .map(|(i, key)| {
            let mut levels: Vec<f64> = runs.iter().map(|r| r[i]).collect();
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            Factor {
                key: key.clone(),
                levels,
                discrete: key == "slot.count",
            }
        })
        .collect()
}

/// Surfaces of every response column over coded runs.
#[must_use]
pub fn fit_all(factors: &[Factor], runs: &[Vec<f64>], y: &[Vec<f64>]) -> Vec<Surface> {
    let coded: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| r.iter().zip(factors).map(|(v, f)| f.code(*v)).collect())
        .collect();
    let n = y.first().map_or(0, Vec::len);
    (0..n)
        .map(|k| fit_quadratic(factors, &coded, &y.iter().map(|r| r[k]).collect::<Vec<_>>()))
        .collect()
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

#[cfg(test)]
mod tests {
    use super::*;

    fn factor(key: &str, levels: &[f64]) -> Factor {
        Factor {
            key: key.into(),
            levels: levels.to_vec(),
            discrete: false,
        }
    }

    #[test]
    fn exact_quadratic_is_recovered_with_r2_one() {
        let f = vec![
            factor("x1", &[-1.0, 0.0, 1.0]),
            factor("x2", &[10.0, 20.0, 30.0]),
        ];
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
        let f: Vec<Factor> = (0..4)
            .map(|i| factor(&format!("x{i}"), &[0.0, 1.0]))
            .collect();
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
        let f = vec![factor("x", &[0.0, 1.0, 2.0])];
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
    let f = &factors[i];
    let (c, h) = f.coding();
    let last = points.max(2) - 1;
    (0..=last)
        .map(|k| {
            let x = c + h * (-1.0 + 2.0 * k as f64 / last as f64);
            let mut v = optimum.values.clone();
            v[i] = x;
            [x, desirability_at(factors, surfaces, goals, &v).2]
        })
        .collect()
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
/// consumption minimised under their limits, %pilot kept in 50…100 %.
#[must_use]
pub fn default_goal(r: Response, limits: &crate::analysis::SpecLimits) -> Desirability {
    let per_body = f64::from(limits.bodies.max(1));
    let goal = match r {
        Response::NoLoadSpeedExtension | Response::NoLoadSpeedRetraction => Goal::Target {
            lower: limits.no_load_speed_min_mm_s,
            target: limits.no_load_speed_target_mm_s,
            upper: limits.no_load_speed_max_mm_s,
        },
        Response::DeadStroke => Goal::Minimize {
            target: 0.5 * limits.dead_stroke_max_mm,
            upper: limits.dead_stroke_max_mm,
        },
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
        Response::PctPilot => Goal::Range {
            lower: 50.0,
            upper: 100.0,
        },
    };
    Desirability {
        goal,
        shape: 1.0,
        importance: 1.0,
    }
}

#[cfg(test)]
mod run_count_tests {
    use super::*;

    fn factors(k: usize, levels: usize) -> Vec<Factor> {
        (0..k)
            .map(|i| Factor {
                key: format!("f{i}"),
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
