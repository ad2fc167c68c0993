//! The recompute worker: the window hands it design snapshots and waits a frame budget
//! for the answer; a result that takes longer arrives on a later frame while the plots
//! show the previous one greyed. Only the newest request is computed.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::time::{Duration, Instant};

use crate::analysis::{self, Analysis, AnalysisOptions, SpeedReference};
use crate::model::Servo;

/// One recompute request.
pub struct Job {
    /// Request number (increasing).
    pub id: u64,
    /// The validated design.
    pub servo: Servo,
    /// Oil temperature for the spec sheet (°C).
    pub oil_temperature_c: Option<f64>,
    /// Reference for mixability.
    pub reference: Arc<SpeedReference>,
    /// Grid and spec options.
    pub options: AnalysisOptions,
}

/// A finished recompute.
pub struct Done {
    /// Request number.
    pub id: u64,
    /// The analysis, or why it failed.
    pub result: Result<Analysis, String>,
    /// Wall time of the computation.
    pub elapsed: Duration,
}

/// Handle to the worker thread.
pub struct Recompute {
    jobs: Sender<Job>,
    done: Receiver<Done>,
    next_id: u64,
    /// Newest request not answered yet.
    pub pending: Option<u64>,
}

impl Recompute {
    /// Starts the worker; `wake` is called when a result is ready (e.g. request a repaint).
    #[must_use]
    pub fn new(wake: impl Fn() + Send + 'static) -> Self {
        let (jobs, job_rx) = channel::<Job>();
        let (done_tx, done) = channel::<Done>();
        std::thread::Builder::new()
            .name("recompute".into())
            .spawn(move || {
                while let Ok(mut job) = job_rx.recv() {
                    // Only the newest request matters.
                    while let Ok(newer) = job_rx.try_recv() {
                        job = newer;
                    }
                    let start = Instant::now();
                    let result = analysis::analyze(
                        &job.servo,
                        job.oil_temperature_c,
                        Some(&job.reference),
                        &job.options,
                    )
                    .map_err(|e| e.to_string());
                    let sent = done_tx.send(Done {
                        id: job.id,
                        result,
                        elapsed: start.elapsed(),
                    });
                    if sent.is_err() {
                        break;
                    }
                    wake();
                }
            })
            .ok();
        Self {
            jobs,
            done,
            next_id: 0,
            pending: None,
        }
    }

    /// Queues a request; returns its id.
    pub fn submit(&mut self, mut job: Job) -> u64 {
        self.next_id += 1;
        job.id = self.next_id;
        self.pending = Some(job.id);
        // A closed channel means the worker died; the caller sees no result and keeps the
        // last valid one.
        let _ = self.jobs.send(job);
        self.next_id
    }

    /// The newest finished result, waiting at most `budget` for the pending request.
    pub fn poll(&mut self, budget: Duration) -> Option<Done> {
        let deadline = Instant::now() + budget;
        let mut newest = None;
        loop {
            let result = if self.pending.is_some() {
                self.done
                    .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            } else {
                self.done.try_recv().map_err(|_| RecvTimeoutError::Timeout)
            };
            match result {
                Ok(done) => {
                    if Some(done.id) == self.pending {
                        self.pending = None;
                    }
                    newest = Some(done);
                }
                Err(_) => return newest,
            }
        }
    }
}
