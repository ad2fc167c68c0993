//! The allocation keeps its word (SPEC §16): an answer found on the common random numbers
//! is re-checked on samples it was not chosen on, and is *met* only when that re-check's
//! 95 % lower bound reaches the target.
//!
//! A search that picks the cheapest tolerances whose yield on a fixed set of draws holds
//! the target overfits those draws (the winner's curse): the answer sits where its own
//! samples happen to pass, and an independent run sees less. So:
//! 1. the search runs for an *internal* target, the user's at first;
//! 2. its answer (rounded towards tighter) is re-checked on an independent seed with
//!    `n = max(samples, n₁)` draws, `n₁` the fewest whose two-sided 95 % Wilson half-width
//!    at the answer's own yield is ≤ 1 point ([`HALF_WIDTH`]), scaled up by the share the
//!    importance weights take (`samples / Kish effective size`) when importance sampled;
//! 3. met when the re-check's one-sided 95 % lower bound (on the effective sample size)
//!    reaches the target; otherwise the internal target is raised by the shortfall
//!    (target − lower bound) and the search runs again, on a fresh re-check seed
//!    (`check_seed + round − 1`), at most [`MAX_ROUNDS`] rounds;
//! 4. not met after the last round: the answer is the round with the highest lower bound,
//!    with its figures.

use rayon::prelude::*;
use std::sync::atomic::Ordering;

use super::evaluator::{AllocateError, Evaluator};
use super::path::Path;
use super::sensitivity::round_down_3;

use crate::analysis::explore::importance::{
    Importance, weighted_pct, weighted_share, yield_effective_sample_size,
};
use crate::analysis::explore::montecarlo::evaluate_sample;
use crate::analysis::explore::tolerances::{CostModel, ToleranceSet};
use crate::numerics::stats::{wilson_lower_95_of, wilson_samples_for_half_width_95};

/// Most searches per target: the first, and two raised internal targets.
pub const MAX_ROUNDS: usize = 3;
/// The re-check's two-sided 95 % Wilson half-width it is sized for (a fraction: 1 point).
pub const HALF_WIDTH: f64 = 0.01;

/// An answer re-checked on an independent seed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Recheck {
    /// The yield on the independent seed (%, weighted).
    pub yield_pct: f64,
    /// Its one-sided 95 % lower bound (Wilson on the effective sample size, %).
    pub lower_pct: f64,
    /// Draws of the re-check.
    pub samples: usize,
    /// Its effective sample size (`p̂(1 − p̂)/V̂`; the draws themselves when plain).
    pub effective_sample_size: f64,
    /// Its seed.
    pub seed: u64,
}

/// What the search needs besides the paths: the evaluator and the allocatable
/// tolerances' costs and bounds.
pub(super) struct Search<'a, 'e> {
    pub(super) ev: &'a Evaluator<'e>,
    pub(super) costs: &'a [CostModel],
    pub(super) bounds: &'a [(f64, f64)],
    pub(super) set: &'a ToleranceSet,
    pub(super) importance: Importance,
    /// The common random numbers' Kish effective sample size.
    pub(super) crn_effective_sample_size: f64,
}

/// One target's answer after its rounds.
#[derive(Clone, Debug)]
pub(super) struct Kept {
    /// The path and scale of the answer (before rounding).
    pub(super) path: usize,
    pub(super) scale: f64,
    /// The allocatable tolerances, rounded towards tighter (file unit).
    pub(super) t: Vec<f64>,
    /// The internal target the answer was searched for (%).
    pub(super) internal_target_pct: f64,
    /// The rounded tolerances' yield on the common random numbers (%).
    pub(super) internal_yield_pct: f64,
    /// The independent re-check.
    pub(super) recheck: Recheck,
    /// Searches run for this target.
    pub(super) rounds: usize,
    /// The re-check's lower bound reaches the user's target.
    pub(super) met: bool,
}

impl Search<'_, '_> {
    /// The re-check's draws for an answer of yield `internal_yield_pct` on the common
    /// random numbers: `max(samples, n₁)`, `n₁` scaled by the weights' share.
    pub(super) fn recheck_samples(&self, internal_yield_pct: f64) -> usize {
        let n = self.ev.options.samples;
        let n1 = wilson_samples_for_half_width_95(internal_yield_pct / 100.0, HALF_WIDTH);
        let inflation = if self.crn_effective_sample_size > 0.0 {
            (n as f64 / self.crn_effective_sample_size).max(1.0)
        } else {
            1.0
        };
        // n₁ ≤ 9 604 (p = ½): the product fits a usize.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let scaled = (n1 as f64 * inflation).ceil() as usize;
        n.max(scaled)
    }

    /// The rounds for `target` (%): `None` when even the tightest tolerances do not hold
    /// it on the common random numbers (the first search finds nothing).
    pub(super) fn keep_word(
        &self,
        paths: &mut [Path],
        target: f64,
        check_seed: u64,
    ) -> Result<Option<Kept>, AllocateError> {
        let mut internal = target;
        let mut best: Option<Kept> = None;
        let mut rounds = 0;
        while rounds < MAX_ROUNDS {
            let Some((p, s, _, _)) = cheapest_path(paths, self.ev, self.costs, internal)? else {
                break;
            };
            rounds += 1;
            let t: Vec<f64> = paths[p]
                .t(s)
                .iter()
                .zip(self.bounds)
                .map(|(&t, b)| round_down_3(t).clamp(b.0, b.1))
                .collect();
            let internal_yield_pct = self.crn_yield_pct(&t)?;
            let n = self.recheck_samples(internal_yield_pct);
            let seed = check_seed.wrapping_add(rounds as u64 - 1);
            let recheck = self.recheck(&set_with(self.set, &self.ev.allocatable, &t), seed, n)?;
            let met = recheck.lower_pct >= target;
            let shortfall = target - recheck.lower_pct;
            let kept = Kept {
                path: p,
                scale: s,
                t,
                internal_target_pct: internal,
                internal_yield_pct,
                recheck,
                rounds,
                met,
            };
            let better = met
                || best
                    .as_ref()
                    .is_none_or(|b| kept.recheck.lower_pct > b.recheck.lower_pct);
            if better {
                best = Some(kept);
            }
            if met {
                break;
            }
            internal += shortfall;
            if internal >= 100.0 {
                break;
            }
        }
        Ok(best.map(|b| Kept { rounds, ..b }))
    }

    /// The yield (%) on the common random numbers of every sample at tolerances `t`
    /// (no cache: the rounded answer is off the paths).
    pub(super) fn crn_yield_pct(&self, t: &[f64]) -> Result<f64, AllocateError> {
        let ev = self.ev;
        let passes: Result<Vec<bool>, AllocateError> = (0..ev.options.samples)
            .into_par_iter()
            .map(|k| ev.sample(k, t).map(|s| s.passes()))
            .collect();
        Ok(ev.yield_pct(passes?.into_iter()))
    }

    /// The independent re-check: `n` draws of `seed` at the set's tolerances, every one
    /// evaluated (no assumption).
    pub(super) fn recheck(
        &self,
        set: &ToleranceSet,
        seed: u64,
        n: usize,
    ) -> Result<Recheck, AllocateError> {
        let ev = self.ev;
        let tolerances = set.tolerances();
        let check: Result<Vec<(f64, bool)>, AllocateError> = (0..n)
            .into_par_iter()
            .map(|k| {
                if ev.cancel.load(Ordering::Relaxed) {
                    return Err(AllocateError::Cancelled);
                }
                let (d, w) = self.importance.draw(seed, k, &tolerances);
                let s = evaluate_sample(
                    ev.nominal,
                    ev.reference,
                    ev.options,
                    &ev.prepared,
                    &tolerances,
                    d,
                )
                .map_err(AllocateError::MonteCarlo)?;
                ev.progress.fetch_add(1, Ordering::Relaxed);
                Ok((w, s.passes()))
            })
            .collect();
        let (weights, passes): (Vec<f64>, Vec<bool>) = check?.into_iter().unzip();
        let share = weighted_share(&weights, passes.iter().copied());
        let effective_sample_size = yield_effective_sample_size(&weights, &passes);
        Ok(Recheck {
            yield_pct: weighted_pct(&weights, passes.iter().copied()),
            lower_pct: 100.0 * wilson_lower_95_of(share, effective_sample_size),
            samples: n,
            effective_sample_size,
            seed,
        })
    }
}

/// The cost (cost units) of the allocatable tolerances at widths `t`.
pub(super) fn cost_of(costs: &[CostModel], t: &[f64]) -> f64 {
    costs.iter().zip(t).map(|(c, &t)| c.cost(t)).sum()
}

/// The cheapest of the paths whose yield reaches the target: (path, scale, crn yield %,
/// cost).
pub(super) fn cheapest_path(
    paths: &mut [Path],
    ev: &Evaluator<'_>,
    costs: &[CostModel],
    target: f64,
) -> Result<Option<(usize, f64, f64, f64)>, AllocateError> {
    let mut best: Option<(usize, f64, f64, f64)> = None; // (path, scale, crn yield, cost)
    for (p, path) in paths.iter_mut().enumerate() {
        if let Some((s, y)) = path.largest_scale(ev, target)? {
            let c = cost_of(costs, &path.t(s));
            if best.is_none_or(|b| c < b.3) {
                best = Some((p, s, y, c));
            }
        }
    }
    Ok(best)
}

/// The set with the allocatable tolerances at widths `t` (rounded).
pub(super) fn set_with(
    set: &ToleranceSet,
    allocatable: &[(usize, f64)],
    t: &[f64],
) -> ToleranceSet {
    let mut set = set.clone();
    for (&(i, _), &ti) in allocatable.iter().zip(t) {
        let e = &mut set.entries[i];
        e.tolerance.dist = e.tolerance.dist.with_half_width(ti).rounded();
    }
    set
}
