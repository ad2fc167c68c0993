//! The plan of a design of experiments: its factors (design parameters and their
//! levels), the plan kinds and their runs, the design at one run, and what stops a DOE
//! step ([`DoeError`]).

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
