//! A path of tolerances `t(s) = clamp(s·w, t_min, t_max)` and what is known of each
//! sample on it: the bisection on the scale with the cached verdicts (the star-shaped
//! assumption of the allocation).

use rayon::prelude::*;

use super::evaluator::{AllocateError, Evaluator};
use crate::analysis::explore::montecarlo::Sample;
use crate::analysis::spec::Verdict;

/// Bisection steps along a path (on the log of the scale).
const BISECTION_STEPS: usize = 14;

/// What is known of one sample along a path.
#[derive(Clone, Debug)]
pub(super) struct Known {
    /// Largest scale it was seen passing at.
    pub(super) pass_at: f64,
    /// Smallest scale it was seen failing at, and the items it failed there.
    pub(super) fail_at: f64,
    pub(super) failed_items: Vec<usize>,
}

/// A path `t(s) = clamp(s·w, t_min, t_max)` with what is known of each sample on it.
pub(super) struct Path {
    w: Vec<f64>,
    bounds: Vec<(f64, f64)>,
    pub(super) known: Vec<Known>,
}

impl Path {
    pub(super) fn new(w: Vec<f64>, bounds: Vec<(f64, f64)>, n: usize) -> Self {
        Self {
            w,
            bounds,
            known: vec![
                Known {
                    pass_at: f64::NEG_INFINITY,
                    fail_at: f64::INFINITY,
                    failed_items: Vec::new(),
                };
                n
            ],
        }
    }

    pub(super) fn t(&self, s: f64) -> Vec<f64> {
        self.w
            .iter()
            .zip(&self.bounds)
            .map(|(w, &(lo, hi))| (s * w).clamp(lo, hi))
            .collect()
    }

    /// The scales below which every t is at t_min and above which every t is at t_max.
    pub(super) fn span(&self) -> (f64, f64) {
        let lo = self
            .w
            .iter()
            .zip(&self.bounds)
            .map(|(w, b)| b.0 / w)
            .fold(f64::INFINITY, f64::min);
        let hi = self
            .w
            .iter()
            .zip(&self.bounds)
            .map(|(w, b)| b.1 / w)
            .fold(0.0, f64::max);
        (lo, hi.max(lo))
    }

    /// The yield (%, weighted) at scale `s` from what is known: the samples seen passing
    /// at `s` or a larger scale.
    pub(super) fn known_yield_pct(&self, ev: &Evaluator<'_>, s: f64) -> f64 {
        ev.yield_pct(self.known.iter().map(|k| s <= k.pass_at))
    }

    /// The yield (%, weighted) at scale `s`, evaluating only the samples not yet decided.
    pub(super) fn yield_pct(&mut self, ev: &Evaluator<'_>, s: f64) -> Result<f64, AllocateError> {
        let t = self.t(s);
        let todo: Vec<usize> = (0..self.known.len())
            .filter(|&k| s > self.known[k].pass_at && s < self.known[k].fail_at)
            .collect();
        let results: Result<Vec<(usize, Sample)>, AllocateError> = todo
            .par_iter()
            .map(|&k| ev.sample(k, &t).map(|smp| (k, smp)))
            .collect();
        for (k, smp) in results? {
            let known = &mut self.known[k];
            if smp.passes() {
                known.pass_at = s;
            } else {
                known.fail_at = s;
                known.failed_items = failed_items(&smp);
            }
        }
        Ok(self.known_yield_pct(ev, s))
    }

    /// The largest scale whose yield holds `target_pct`, with its yield (%); `None`
    /// when even the smallest scale does not.
    pub(super) fn largest_scale(
        &mut self,
        ev: &Evaluator<'_>,
        target_pct: f64,
    ) -> Result<Option<(f64, f64)>, AllocateError> {
        let (mut lo, mut hi) = self.span();
        let y_lo = self.yield_pct(ev, lo)?;
        if y_lo < target_pct {
            return Ok(None);
        }
        let y_hi = self.yield_pct(ev, hi)?;
        if y_hi >= target_pct {
            return Ok(Some((hi, y_hi)));
        }
        let mut y_best = y_lo;
        for _ in 0..BISECTION_STEPS {
            let mid = (lo * hi).sqrt();
            let y = self.yield_pct(ev, mid)?;
            if y >= target_pct {
                lo = mid;
                y_best = y;
            } else {
                hi = mid;
            }
        }
        Ok(Some((lo, y_best)))
    }

    /// Item failure counts at scale `s` (from what is known: a sample failing at a
    /// smaller scale counts with the items it failed there).
    pub(super) fn failure_counts(&self, s: f64, items: usize) -> Vec<usize> {
        let mut counts = vec![0; items];
        for k in &self.known {
            if s >= k.fail_at {
                for &i in &k.failed_items {
                    counts[i] += 1;
                }
            }
        }
        counts
    }
}

/// The items a sample fails; none for a sample that makes no valve (it fails, but no
/// item holds it: it is not counted against the items).
pub(super) fn failed_items(s: &Sample) -> Vec<usize> {
    if s.invalid.is_some() {
        return Vec::new();
    }
    s.verdicts
        .iter()
        .enumerate()
        .filter(|(_, v)| **v == Verdict::Fail)
        .map(|(i, _)| i)
        .collect()
}

/// Item indices with failures, most first.
pub(super) fn ranked(counts: &[usize]) -> Vec<usize> {
    let mut v: Vec<usize> = (0..counts.len()).filter(|&i| counts[i] > 0).collect();
    v.sort_by(|a, b| counts[*b].cmp(&counts[*a]).then(a.cmp(b)));
    v
}
