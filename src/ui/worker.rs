//! A background job of the window: a thread that computes one result, with shared
//! [`Progress`] (steps done of a total, cancel) and a wake-up of the UI when it is done.
//! The panels poll it once per frame; they never block on it.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};

use crate::analysis::Progress;

/// Wakes the UI (requests a repaint) from a worker thread.
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// A job on a worker thread producing `T` (or a message saying why not).
pub struct Job<T> {
    rx: Receiver<Result<T, String>>,
    progress: Arc<Progress>,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a named thread; `total` is the first estimate of its steps.
    ///
    /// # Errors
    /// The operating system refused the thread (shown to the user).
    pub fn spawn(
        name: &str,
        total: usize,
        wake: Wake,
        work: impl FnOnce(&Progress) -> Result<T, String> + Send + 'static,
    ) -> Result<Self, String> {
        let (tx, rx) = channel();
        let progress = Arc::new(Progress::new(total));
        let p = progress.clone();
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                let r = if p.cancelled() {
                    Err("cancelled".to_string())
                } else {
                    work(&p)
                };
                let _ = tx.send(r);
                wake();
            })
            .map_err(|e| format!("cannot start the {name} thread: {e}"))?;
        Ok(Self { rx, progress })
    }

    /// The result, once the thread has finished.
    #[must_use]
    pub fn poll(&self) -> Option<Result<T, String>> {
        self.rx.try_recv().ok()
    }

    /// The result, waiting at most `budget` for it.
    #[must_use]
    pub fn wait(&self, budget: std::time::Duration) -> Option<Result<T, String>> {
        self.rx.recv_timeout(budget).ok()
    }

    /// Asks the thread to stop at its next step; it then reports "cancelled".
    pub fn cancel(&self) {
        self.progress.request_cancel();
    }

    /// True once a cancel was asked for.
    #[must_use]
    pub fn cancelling(&self) -> bool {
        self.progress.cancelled()
    }

    /// Steps done and (estimated) total.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        self.progress.get()
    }

    /// Fraction done in 0…1.
    #[must_use]
    pub fn fraction(&self) -> f32 {
        self.progress.fraction()
    }
}

impl<T> Drop for Job<T> {
    /// A job nobody waits for any more stops computing.
    fn drop(&mut self) {
        self.progress.request_cancel();
    }
}
