//! What every yield estimate of an allocation shares: the draws, their importance
//! weights and the evaluator of one sample's sheet at trial tolerances ([`Evaluator`]),
//! and what stops an allocation ([`AllocateError`]).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::analysis::explore::importance::weighted_pct;
use crate::analysis::explore::montecarlo::{
    McOptions, Prepared, Sample, Tolerance, evaluate_sample,
};
use crate::analysis::statics::mixability::SpeedReference;
use crate::design::Design;

/// What stops an allocation.
#[derive(Debug, thiserror::Error)]
pub enum AllocateError {
    /// Bad input: the set, the target, the design.
    #[error("{0}")]
    Input(String),
    /// A Monte Carlo run of the allocation could not be made.
    #[error(transparent)]
    MonteCarlo(#[from] crate::analysis::explore::montecarlo::McError),
    /// Bad input: a manufacturing tolerance without a usable cost model.
    #[error(transparent)]
    Tolerances(#[from] crate::analysis::explore::tolerances::ToleranceSetError),
    /// Bad input: an importance proposal out of its range.
    #[error(transparent)]
    Importance(#[from] crate::analysis::explore::importance::ImportanceError),
    /// Cancelled.
    #[error("cancelled")]
    Cancelled,
}

/// The draws and the evaluator shared by every yield estimate.
pub(super) struct Evaluator<'a> {
    pub(super) nominal: &'a Design,
    pub(super) reference: &'a SpeedReference,
    pub(super) options: &'a McOptions,
    pub(super) prepared: Prepared,
    pub(super) tolerances: Vec<Tolerance>,
    /// Baseline deviations per sample.
    pub(super) base: Vec<Vec<f64>>,
    /// Each sample's importance weight (1 without importance sampling).
    pub(super) weights: Vec<f64>,
    /// Indices of the allocatable tolerances and their baseline t.
    pub(super) allocatable: Vec<(usize, f64)>,
    pub(super) cancel: &'a AtomicBool,
    pub(super) progress: &'a AtomicUsize,
}

impl Evaluator<'_> {
    /// The weighted yield (%) of the samples' verdicts, in sample order.
    pub(super) fn yield_pct(&self, passes: impl Iterator<Item = bool>) -> f64 {
        weighted_pct(&self.weights, passes)
    }

    pub(super) fn deviations(&self, k: usize, t: &[f64]) -> Vec<f64> {
        let mut d = self.base[k].clone();
        for (&(i, t0), &ti) in self.allocatable.iter().zip(t) {
            d[i] *= ti / t0;
        }
        d
    }

    pub(super) fn sample(&self, k: usize, t: &[f64]) -> Result<Sample, AllocateError> {
        if self.cancel.load(Ordering::Relaxed) {
            return Err(AllocateError::Cancelled);
        }
        let s = evaluate_sample(
            self.nominal,
            self.reference,
            self.options,
            &self.prepared,
            &self.tolerances,
            self.deviations(k, t),
        )
        .map_err(AllocateError::MonteCarlo)?;
        self.progress.fetch_add(1, Ordering::Relaxed);
        Ok(s)
    }
}
