//! The small-base sweep on a worker thread: progress, cancel, and cancellation when the
//! design it was started from changes.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, channel};

use crate::analysis::SpeedReference;
use crate::analysis::statics::sweep::{SweepError, SweepResult, SweepSpec, small_base_sweep};
use crate::design::Design;

/// A running sweep.
pub struct RunningSweep {
    /// The design it sweeps around.
    pub design: Design,
    cancel: Arc<AtomicBool>,
    done: Arc<AtomicUsize>,
    total: usize,
    result: Receiver<Result<SweepResult, String>>,
}

/// State of the sweep tool.
#[derive(Default)]
pub struct SweepState {
    /// The sweep running now.
    pub running: Option<RunningSweep>,
    /// The last finished sweep and the design it belongs to.
    pub last: Option<(Design, SweepResult)>,
    /// Why the last sweep did not finish.
    pub message: Option<String>,
}

impl SweepState {
    /// Starts a sweep (cancelling one that runs); `wake` repaints the window on progress.
    pub fn start(
        &mut self,
        design: &Design,
        reference: Arc<SpeedReference>,
        spec: SweepSpec,
        tolerance_m_s: f64,
        wake: impl Fn() + Send + 'static,
    ) {
        self.cancel("restarted");
        let cancel = Arc::new(AtomicBool::new(false));
        let done = Arc::new(AtomicUsize::new(0));
        let (tx, rx) = channel();
        let (c, d, base) = (cancel.clone(), done.clone(), design.clone());
        let total = spec.values_mm().len();
        let spawned = std::thread::Builder::new()
            .name("sweep".into())
            .spawn(move || {
                let result =
                    small_base_sweep(&base, &reference, &spec, tolerance_m_s, &c, |k, _| {
                        d.store(k, Ordering::Relaxed);
                        wake();
                    });
                let message = match result {
                    Ok(r) => Ok(r),
                    Err(SweepError::Cancelled) => Err("cancelled".to_string()),
                    Err(e) => Err(e.to_string()),
                };
                let _ = tx.send(message);
                wake();
            });
        if let Err(e) = spawned {
            self.message = Some(format!("cannot start the sweep: {e}"));
            return;
        }
        self.message = None;
        self.running = Some(RunningSweep {
            design: design.clone(),
            cancel,
            done,
            total,
            result: rx,
        });
    }

    /// Cancels the running sweep, if any, saying why.
    pub fn cancel(&mut self, why: &str) {
        if let Some(run) = self.running.take() {
            run.cancel.store(true, Ordering::Relaxed);
            self.message = Some(format!("sweep {why}"));
        }
    }

    /// Progress of the running sweep (done, total).
    #[must_use]
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.running
            .as_ref()
            .map(|r| (r.done.load(Ordering::Relaxed), r.total))
    }

    /// Collects a finished sweep; cancels it if `current` is not the design it started from.
    pub fn update(&mut self, current: &Design) {
        let Some(run) = &self.running else { return };
        if run.design != *current {
            self.cancel("cancelled: the design changed");
            return;
        }
        if let Ok(result) = run.result.try_recv() {
            let design = run.design.clone();
            self.running = None;
            match result {
                Ok(r) => {
                    self.message = (!r.skipped.is_empty()).then(|| {
                        format!("{} value(s) skipped: no valid geometry", r.skipped.len())
                    });
                    self.last = Some((design, r));
                }
                Err(e) => self.message = Some(format!("sweep {e}")),
            }
        }
    }
}
