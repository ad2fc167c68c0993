//! Progress and cancellation of a long computation (pre-design, optimiser, DOE, Monte
//! Carlo, fit), shared between the thread that computes and the one that shows it.
//! Plain atomics: the computation polls `cancelled()` between steps, so it stops within
//! one step of a cancel; the total may grow or shrink while it runs (an estimate).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A computation stopped because a cancel was asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cancelled")]
pub struct Cancelled;

/// Steps done of a (possibly estimated) total, and a cancel flag.
#[derive(Debug, Default)]
pub struct Progress {
    /// Set to ask the computation to stop at its next step.
    pub cancel: AtomicBool,
    /// Steps done (runs, samples, iterations, evaluations).
    pub done: AtomicUsize,
    /// Steps expected in all; an estimate for searches whose end is not known ahead.
    pub total: AtomicUsize,
}

impl Progress {
    /// A computation of `total` steps.
    #[must_use]
    pub fn new(total: usize) -> Self {
        Self {
            cancel: AtomicBool::new(false),
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(total),
        }
    }

    /// True once a cancel was asked for.
    #[must_use]
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Asks the computation to stop.
    pub fn request_cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// `Err(Cancelled)` once a cancel was asked for (for `?` between steps).
    ///
    /// # Errors
    /// [`Cancelled`].
    pub fn check(&self) -> Result<(), Cancelled> {
        if self.cancelled() {
            Err(Cancelled)
        } else {
            Ok(())
        }
    }

    /// One more step done.
    pub fn advance(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    /// Sets the steps done.
    pub fn set_done(&self, done: usize) {
        self.done.store(done, Ordering::Relaxed);
    }

    /// Updates the expected total.
    pub fn set_total(&self, total: usize) {
        self.total.store(total, Ordering::Relaxed);
    }

    /// (done, total), with total ≥ done.
    #[must_use]
    pub fn get(&self) -> (usize, usize) {
        let done = self.done.load(Ordering::Relaxed);
        let total = self.total.load(Ordering::Relaxed);
        (done, total.max(done))
    }

    /// Fraction done in 0…1.
    #[must_use]
    pub fn fraction(&self) -> f32 {
        let (done, total) = self.get();
        if total == 0 {
            0.0
        } else {
            #[allow(clippy::cast_possible_truncation)]
            let f = (done as f64 / total as f64) as f32;
            f.clamp(0.0, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fraction_follows_done_and_a_changing_total() {
        let p = Progress::new(4);
        assert_eq!(p.fraction(), 0.0);
        p.advance();
        assert_eq!(p.get(), (1, 4));
        assert!((p.fraction() - 0.25).abs() < 1e-6);
        p.set_total(2);
        assert!((p.fraction() - 0.5).abs() < 1e-6);
        p.set_done(5);
        assert_eq!(p.get(), (5, 5), "total never below done");
        assert!(!p.cancelled());
        p.request_cancel();
        assert!(p.cancelled());
    }
}
