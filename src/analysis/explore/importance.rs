//! Importance sampling of the Monte Carlo's deviations near the failure boundary (SPEC
//! §16: a 99.9 % target needs 10⁵–10⁶ plain samples per yield estimate).
//!
//! **The proposal** is a *defensive mixture*: with probability `1 − share` a sample is
//! drawn from the tolerances themselves (`p`), with probability `share` from the same
//! tolerances widened `widening` = k times (`p_k`): a normal's σ times k, a truncated
//! normal's σ times k within the same limit (the process cannot deliver more). A uniform
//! is not widened: outside its support a sample would weigh nothing, and within it every
//! value is already as likely as at its ends. Widened samples reach the tails, where the
//! failures are; each sample carries the weight
//!
//! `w(x) = p(x) / q(x) = 1 / ((1 − share) + share · p_k(x)/p(x))`, `q = (1 − share)·p + share·p_k`,
//!
//! bounded by `1/(1 − share)`, so that the estimate is never much worse than plain
//! sampling (the reason for the mixture). `w = 0` for a widened sample beyond a truncated
//! normal's limit. A yield is the self-normalised `p̂ = Σ w·pass / Σ w`; its Wilson bound
//! takes, in place of N, the yield's effective sample size `p̂(1 − p̂)/V̂` with the
//! delta-method variance `V̂ = Σ w²(pass − p̂)² / (Σ w)²` — the plain sample count of the
//! same variance, above N when the widened samples pay (Kish's `(Σ w)²/Σ w²`, which
//! ignores where the failures are and is never above N, when no sample fails).
//!
//! **Common random numbers.** Scaling a tolerance by `s` (σ and limit, as
//! [`super::montecarlo::Dist::with_half_width`] does) scales `p`, `p_k` and the sample
//! alike, so `p_k(s·x)/p(s·x)` under the scaled tolerance is the ratio at `x`: a sample's
//! weight does not depend on the tolerances the allocation tries.

use rand::{RngExt as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

use super::montecarlo::{Dist, Tolerance, draw_deviations};

/// A proposal out of its range, named with its value and the range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ImportanceError {
    /// A widening below 1 or above [`Importance::MAX_WIDENING`].
    #[error("importance widening = {value}: must be in 1…{max} (1: plain sampling)")]
    Widening {
        /// The widening given.
        value: f64,
        /// The largest accepted.
        max: f64,
    },
    /// A share outside 0…1 (1 excluded).
    #[error("importance share = {value}: must be in 0…1 (1 excluded)")]
    Share {
        /// The share given.
        value: f64,
    },
}

/// The proposal of an importance-sampled run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Importance {
    /// How many times wider the widened component is (≥ 1; 1 is plain sampling).
    pub widening: f64,
    /// The widened component's share of the samples (0 ≤ share < 1).
    pub share: f64,
}

impl Importance {
    /// Plain sampling: every weight 1, the draws of the plain Monte Carlo.
    pub const OFF: Self = Self {
        widening: 1.0,
        share: 0.0,
    };
    /// The widened component's share when importance sampling is asked for: half the
    /// samples, weights at most 2.
    pub const DEFAULT_SHARE: f64 = 0.5;
    /// The largest widening accepted.
    pub const MAX_WIDENING: f64 = 5.0;

    /// Importance sampling with this widening and the default share.
    #[must_use]
    pub fn widened(widening: f64) -> Self {
        Self {
            widening,
            share: Self::DEFAULT_SHARE,
        }
    }

    /// True for plain sampling.
    #[must_use]
    pub fn is_off(&self) -> bool {
        self.widening == 1.0 || self.share == 0.0
    }

    /// Checks the widening (1…5) and the share (0…1, 1 excluded).
    ///
    /// # Errors
    /// The field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ImportanceError> {
        if !(1.0..=Self::MAX_WIDENING).contains(&self.widening) {
            return Err(ImportanceError::Widening {
                value: self.widening,
                max: Self::MAX_WIDENING,
            });
        }
        if !(0.0..1.0).contains(&self.share) {
            return Err(ImportanceError::Share { value: self.share });
        }
        Ok(())
    }

    /// Sample `k`'s deviations (of `tolerances`, seed `seed`) and its weight. Plain
    /// sampling gives [`draw_deviations`] and weight 1.
    #[must_use]
    pub fn draw(&self, seed: u64, k: usize, tolerances: &[Tolerance]) -> (Vec<f64>, f64) {
        if self.is_off() {
            return (draw_deviations(seed, k, tolerances), 1.0);
        }
        // The component is chosen on a stream of its own.
        let mut rng = ChaCha8Rng::seed_from_u64(
            seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03,
        );
        let d = if rng.random::<f64>() < self.share {
            draw_deviations(seed, k, &self.widened_tolerances(tolerances))
        } else {
            draw_deviations(seed, k, tolerances)
        };
        let w = self.weight(&d, tolerances);
        (d, w)
    }

    /// The widened component `p_k` of `tolerances`.
    #[must_use]
    pub fn widened_tolerances(&self, tolerances: &[Tolerance]) -> Vec<Tolerance> {
        let k = self.widening;
        tolerances
            .iter()
            .map(|t| Tolerance {
                param: t.param,
                dist: match t.dist {
                    Dist::Normal { sd } => Dist::Normal { sd: k * sd },
                    d @ Dist::TruncatedNormal { sd, limit } => {
                        if widens(&d) {
                            Dist::TruncatedNormal { sd: k * sd, limit }
                        } else {
                            d
                        }
                    }
                    u @ Dist::Uniform { .. } => u,
                },
            })
            .collect()
    }

    /// `p(x)/q(x)` of deviations `x` (of `tolerances`).
    #[must_use]
    pub fn weight(&self, x: &[f64], tolerances: &[Tolerance]) -> f64 {
        if self.is_off() {
            return 1.0;
        }
        let log_ratio: f64 = x
            .iter()
            .zip(tolerances)
            .filter(|(_, t)| widens(&t.dist))
            .map(|(&x, t)| log_widened_ratio(&t.dist, x, self.widening))
            .sum();
        1.0 / ((1.0 - self.share) + self.share * log_ratio.exp())
    }
}

/// A distribution the proposal widens: a normal, or a truncated normal with a limit,
/// with a spread.
fn widens(d: &Dist) -> bool {
    match *d {
        Dist::Uniform { .. } => false,
        Dist::Normal { sd } => sd > 0.0,
        Dist::TruncatedNormal { sd, limit } => sd > 0.0 && limit > 0.0,
    }
}

/// `ln(p_k(x)/p(x))` of a normal (σ against kσ) or a truncated normal (σ against kσ,
/// the same limit L: the normalisers `erf(L/(σ√2))` differ); +∞ where `p(x) = 0`
/// (beyond the limit); 0 for a uniform (not widened).
#[must_use]
pub fn log_widened_ratio(d: &Dist, x: f64, k: f64) -> f64 {
    let normal = |sd: f64| {
        let z = x / sd;
        -k.ln() + 0.5 * z * z * (1.0 - 1.0 / (k * k))
    };
    match *d {
        Dist::Uniform { .. } => 0.0,
        Dist::Normal { sd } => normal(sd),
        Dist::TruncatedNormal { sd, limit } => {
            if x.abs() > limit {
                f64::INFINITY
            } else {
                let z = |s: f64| libm::erf(limit / (s * std::f64::consts::SQRT_2));
                normal(sd) + z(sd).ln() - z(k * sd).ln()
            }
        }
    }
}

/// The Kish effective sample size `(Σ w)² / Σ w²` (N for equal weights; 0 for none).
#[must_use]
pub fn effective_sample_size(weights: &[f64]) -> f64 {
    let (s, s2) = weights
        .iter()
        .fold((0.0, 0.0), |(s, s2), w| (s + w, s2 + w * w));
    if s2 > 0.0 { s * s / s2 } else { 0.0 }
}

/// `Σ w·pass` and `Σ w`.
fn sums(weights: &[f64], passes: impl Iterator<Item = bool>) -> (f64, f64) {
    weights
        .iter()
        .zip(passes)
        .fold((0.0, 0.0), |(n, d), (w, p)| {
            (n + if p { *w } else { 0.0 }, d + w)
        })
}

/// The weighted share `Σ w·pass / Σ w` (0…1; 0 when every weight is 0).
#[must_use]
pub fn weighted_share(weights: &[f64], passes: impl Iterator<Item = bool>) -> f64 {
    let (num, den) = sums(weights, passes);
    if den > 0.0 { num / den } else { 0.0 }
}

/// The weighted share in %, `100·Σ w·pass / Σ w`: with unit weights exactly the plain
/// `100·passing/N`.
#[must_use]
pub fn weighted_pct(weights: &[f64], passes: impl Iterator<Item = bool>) -> f64 {
    let (num, den) = sums(weights, passes);
    if den > 0.0 { 100.0 * num / den } else { 0.0 }
}

/// The effective sample size of a weighted yield: `p̂(1 − p̂)/V̂`, `V̂ = Σ w²(pass − p̂)² /
/// (Σ w)²` (the plain count of the same variance); exactly N for unit weights; Kish's when
/// every sample passes or every one fails (`V̂ = 0`).
#[must_use]
pub fn yield_effective_sample_size(weights: &[f64], passes: &[bool]) -> f64 {
    if weights.iter().all(|&w| w == 1.0) {
        return weights.len() as f64;
    }
    let p = weighted_share(weights, passes.iter().copied());
    let den: f64 = weights.iter().sum();
    let v = weights
        .iter()
        .zip(passes)
        .map(|(w, &pass)| (w * (f64::from(u8::from(pass)) - p)).powi(2))
        .sum::<f64>()
        / (den * den);
    if v > 0.0 && den > 0.0 {
        p * (1.0 - p) / v
    } else {
        effective_sample_size(weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Param;

    fn normal(sd: f64) -> Tolerance {
        Tolerance {
            param: Param::ClearanceUm,
            dist: Dist::Normal { sd },
        }
    }

    /// The ratio of the closed-form densities: normal, uniform, truncated normal.
    #[test]
    fn log_ratio_is_that_of_the_densities() {
        let phi = |x: f64, sd: f64| {
            (-(x / sd).powi(2) / 2.0).exp() / (sd * (2.0 * std::f64::consts::PI).sqrt())
        };
        for x in [-3.0, -0.5, 0.0, 1.2, 4.0] {
            let want = (phi(x, 3.0) / phi(x, 2.0)).ln();
            let got = log_widened_ratio(&Dist::Normal { sd: 2.0 }, x, 1.5);
            assert!((got - want).abs() < 1e-12, "{x}: {got} vs {want}");
            // Truncation at ±5: the shares within ±5 of N(0, 2²) and N(0, 3²) are
            // 0.987581 and 0.904419 (tables of Φ at 2.5 and 1.6667).
            let t = Dist::TruncatedNormal {
                sd: 2.0,
                limit: 5.0,
            };
            let want = want + (0.987_580_7_f64 / 0.904_419_3).ln();
            assert!((log_widened_ratio(&t, x, 1.5) - want).abs() < 1e-6);
        }
        let t = Dist::TruncatedNormal {
            sd: 2.0,
            limit: 5.0,
        };
        assert_eq!(log_widened_ratio(&t, 6.0, 1.5), f64::INFINITY);
        assert_eq!(
            log_widened_ratio(&Dist::Uniform { lo: 0.0, hi: 3.0 }, 1.0, 2.0),
            0.0
        );
    }

    /// Off: the plain draws, weight 1. On: weights in 0…1/(1 − share), mean 1 (E_q[p/q]).
    #[test]
    fn weights_are_bounded_with_mean_one() {
        let tol = vec![
            normal(2.0),
            Tolerance {
                param: Param::Cq,
                dist: Dist::Uniform { lo: -1.0, hi: 1.0 },
            },
            Tolerance {
                param: Param::LambdaT,
                dist: Dist::TruncatedNormal {
                    sd: 2.0,
                    limit: 5.0,
                },
            },
        ];
        for k in 0..20 {
            assert_eq!(
                Importance::OFF.draw(7, k, &tol),
                (draw_deviations(7, k, &tol), 1.0)
            );
        }
        let imp = Importance::widened(2.0);
        let w: Vec<f64> = (0..40_000).map(|k| imp.draw(7, k, &tol).1).collect();
        assert!(w.iter().all(|&w| (0.0..=2.0).contains(&w)));
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        assert!((mean - 1.0).abs() < 0.01, "mean weight {mean}");
        let ess = effective_sample_size(&w);
        assert!(ess < 40_000.0 && ess > 10_000.0, "{ess}");
    }

    /// A tail probability, P(x > 3σ) = 0.134990 % of a normal: 20 000 importance-sampled
    /// draws are closer to it than 20 000 plain ones, on average over seeds.
    #[test]
    fn a_tail_is_estimated_better_than_by_plain_sampling() {
        let exact = 0.001_349_898;
        let tol = vec![normal(1.0)];
        let n = 20_000;
        let error = |imp: Importance, seed: u64| {
            let (w, pass): (Vec<f64>, Vec<bool>) = (0..n)
                .map(|k| {
                    let (d, w) = imp.draw(seed, k, &tol);
                    (w, d[0] <= 3.0)
                })
                .unzip();
            ((1.0 - weighted_share(&w, pass.into_iter())) - exact).powi(2)
        };
        let (mut plain, mut is) = (0.0, 0.0);
        for seed in 0..20 {
            plain += error(Importance::OFF, seed);
            is += error(Importance::widened(2.0), seed);
        }
        assert!(is < 0.5 * plain, "IS mse {is:e} vs plain {plain:e}");
        // The yield's effective sample size says so: more than the samples drawn, where
        // Kish's, blind to where the failures are, is fewer.
        let imp = Importance::widened(2.0);
        let (w, pass): (Vec<f64>, Vec<bool>) = (0..n)
            .map(|k| {
                let (d, w) = imp.draw(3, k, &tol);
                (w, d[0] <= 3.0)
            })
            .unzip();
        let n_eff = yield_effective_sample_size(&w, &pass);
        assert!(n_eff > n as f64, "{n_eff}");
        assert!(effective_sample_size(&w) < n as f64);
        let ones = vec![1.0; 50];
        assert_eq!(yield_effective_sample_size(&ones, &[true; 50]), 50.0);
    }

    #[test]
    fn bad_proposals_are_refused_with_their_range() {
        let e = Importance::widened(0.5).validate().unwrap_err().to_string();
        assert!(e.contains("widening = 0.5") && e.contains("1…5"), "{e}");
        let e = Importance {
            widening: 2.0,
            share: 1.0,
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("share = 1"), "{e}");
    }
}
