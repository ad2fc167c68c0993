//! A background job of the window: a thread that computes one result, with shared
//! [`Progress`] (steps done of a total, cancel) and a wake-up of the UI when it is done.
//! The panels poll it once per frame; they never block on it.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};

use crate::analysis::Progress;

/// Wakes the UI (requests a repaint) from a worker thread.
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// Why a job gave no result: it was cancelled before it started, its analysis failed
/// with the analysis' own error `E` (which may itself say "cancelled"), or it panicked.
#[derive(Debug, thiserror::Error)]
pub enum JobError<E> {
    /// Cancelled before the work began.
    #[error("cancelled")]
    Cancelled,
    /// The work's own error.
    #[error("{0}")]
    Failed(E),
    /// The work panicked (a bug): the job's name and the panic's message. The window
    /// goes on; the job's tool shows this as its error.
    #[error("the {job} job stopped on an internal error: {message}")]
    Panicked {
        /// The job's (thread's) name.
        job: String,
        /// The panic's message.
        message: String,
    },
}

/// The operating system refused a worker thread.
#[derive(Debug, thiserror::Error)]
#[error("cannot start the {name} thread: {source}")]
pub struct SpawnError {
    /// The thread's name.
    pub name: String,
    /// The system's error.
    #[source]
    pub source: std::io::Error,
}

thread_local! {
    /// The name of a job whose next start, from this thread, panics: how the tests prove
    /// that a panicking job is reported, not hung ([`inject_panic`]).
    static PANIC_NEXT: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Makes the next job named `job` started from this thread panic as it begins (a test
/// hook: the window's tests click a tool's button and see its error). Thread-local, so
/// tests running beside it are not affected.
#[doc(hidden)]
pub fn inject_panic(job: &str) {
    PANIC_NEXT.with(|p| *p.borrow_mut() = Some(job.to_string()));
}

fn take_injected_panic(job: &str) -> bool {
    PANIC_NEXT.with(|p| {
        let mut p = p.borrow_mut();
        let hit = p.as_deref() == Some(job);
        if hit {
            *p = None;
        }
        hit
    })
}

/// The message of a caught panic's payload (`panic!("…")` gives a `&str` or a `String`).
#[must_use]
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// A job started for one design (a sweep, a boundary search): the design it computes for
/// beside it, so that a changed design cancels it.
pub struct DesignJob<T, E> {
    /// The design it computes for.
    pub design: crate::design::Design,
    job: Job<T, E>,
}

/// What a [`DesignJob`] says when polled.
pub enum DesignJobPoll<T, E> {
    /// Still computing.
    Running,
    /// The design is no longer the one it computes for: drop it (that cancels it).
    DesignChanged,
    /// Finished (for [`DesignJob::design`]).
    Done(Result<T, JobError<E>>),
}

impl<T: Send + 'static, E: Send + std::fmt::Display + 'static> DesignJob<T, E> {
    /// `job`, computing for `design`.
    #[must_use]
    pub fn new(design: crate::design::Design, job: Job<T, E>) -> Self {
        Self { design, job }
    }

    /// Steps done of the total.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        self.job.progress()
    }

    /// Its state against the `current` design.
    #[must_use]
    pub fn poll(&self, current: &crate::design::Design) -> DesignJobPoll<T, E> {
        if self.design != *current {
            return DesignJobPoll::DesignChanged;
        }
        match self.job.poll() {
            Some(r) => DesignJobPoll::Done(r),
            None => DesignJobPoll::Running,
        }
    }
}

/// A job on a worker thread producing `T`, or the analysis' own error `E`.
pub struct Job<T, E> {
    rx: Receiver<Result<T, JobError<E>>>,
    progress: Arc<Progress>,
}

impl<T: Send + 'static, E: Send + std::fmt::Display + 'static> Job<T, E> {
    /// Starts `work` on a named thread; `total` is the first estimate of its steps. A
    /// panic in `work` is caught and reported as [`JobError::Panicked`]; the window is
    /// woken when the job ends and, while it runs, each time its progress moves (at most
    /// every 100 ms), so that every job's progress bar moves.
    ///
    /// # Errors
    /// The operating system refused the thread (shown to the user).
    pub fn spawn(
        name: &str,
        total: usize,
        wake: Wake,
        work: impl FnOnce(&Progress) -> Result<T, E> + Send + 'static,
    ) -> Result<Self, SpawnError> {
        let (tx, rx) = channel();
        let progress = Arc::new(Progress::new(total));
        let p = progress.clone();
        let job = name.to_string();
        let injected = take_injected_panic(name);
        let running = Arc::new(std::sync::atomic::AtomicBool::new(true));
        let ticking = running.clone();
        let ticker_progress = progress.clone();
        let ticker_wake = wake.clone();
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                let r = if p.cancelled() {
                    Err(JobError::Cancelled)
                } else {
                    let run = || {
                        if injected {
                            std::panic::panic_any("injected panic (test hook)");
                        }
                        work(&p)
                    };
                    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
                        Ok(r) => r.map_err(JobError::Failed),
                        Err(payload) => Err(JobError::Panicked {
                            job,
                            message: panic_message(payload.as_ref()),
                        }),
                    }
                };
                running.store(false, std::sync::atomic::Ordering::Relaxed);
                let _ = tx.send(r);
                wake();
            })
            .map_err(|source| SpawnError {
                name: name.into(),
                source,
            })?;
        // The progress wake-up: a light thread that repaints while the steps move.
        let _ = std::thread::Builder::new()
            .name(format!("{name}-progress"))
            .spawn(move || {
                let mut last = ticker_progress.get();
                while ticking.load(std::sync::atomic::Ordering::Relaxed) {
                    std::thread::sleep(std::time::Duration::from_millis(100));
                    let now = ticker_progress.get();
                    if now != last {
                        last = now;
                        ticker_wake();
                    }
                }
            });
        Ok(Self { rx, progress })
    }

    /// The result, once the thread has finished.
    #[must_use]
    pub fn poll(&self) -> Option<Result<T, JobError<E>>> {
        self.rx.try_recv().ok()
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

impl<T, E> Drop for Job<T, E> {
    /// A job nobody waits for any more stops computing.
    fn drop(&mut self) {
        self.progress.request_cancel();
    }
}

/// A long-lived worker that computes the *newest* request only: the UI submits a request
/// each time its inputs change (every frame of a slider drag); a request that a newer one
/// replaced before the worker took it is never computed, and the work can ask between its
/// stages whether it was superseded. Each stage publishes a message as soon as it is
/// done (the UI polls them once per frame, or waits a frame budget for one).
pub struct Latest<R, M> {
    slot: Arc<Mailbox<R>>,
    rx: Receiver<M>,
}

struct Mailbox<R> {
    request: std::sync::Mutex<Option<R>>,
    ready: std::sync::Condvar,
    closed: std::sync::atomic::AtomicBool,
}

impl<R> Mailbox<R> {
    fn superseded(&self) -> bool {
        self.closed.load(std::sync::atomic::Ordering::Relaxed)
            || self.request.lock().is_ok_and(|r| r.is_some())
    }

    /// Waits up to `quiet` for a newer request; true when none came (nor a close).
    fn settle(&self, quiet: std::time::Duration) -> bool {
        if quiet.is_zero() {
            return !self.superseded();
        }
        let Ok(guard) = self.request.lock() else {
            return false;
        };
        let waited = self.ready.wait_timeout_while(guard, quiet, |r| {
            r.is_none() && !self.closed.load(std::sync::atomic::Ordering::Relaxed)
        });
        waited.is_ok_and(|(r, _)| r.is_none())
            && !self.closed.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// What a [`Latest`] worker's work is given besides its request.
pub struct Stage<'a, M> {
    mailbox: &'a dyn Fn() -> bool,
    settle: &'a dyn Fn(std::time::Duration) -> bool,
    publish: &'a dyn Fn(M),
}

impl<M> Stage<'_, M> {
    /// True when a newer request waits (or the worker is closing): later stages of this
    /// one are not worth computing.
    #[must_use]
    pub fn superseded(&self) -> bool {
        (self.mailbox)()
    }

    /// Waits up to `quiet` for a newer request (a slider still moving); true when none
    /// came: a later, costlier stage runs once the inputs are quiet for that long, and
    /// never holds up the next request's first stage.
    #[must_use]
    pub fn settle(&self, quiet: std::time::Duration) -> bool {
        (self.settle)(quiet)
    }

    /// Sends a finished stage's message to the UI and wakes it.
    pub fn publish(&self, message: M) {
        (self.publish)(message);
    }
}

impl<R: Send + 'static, M: Send + 'static> Latest<R, M> {
    /// Starts the worker thread `name` running `work` on each newest request. A panic in
    /// `work` is caught: `on_panic` turns the request and the panic's message into the
    /// message published for it, and the worker goes on with the next request.
    ///
    /// # Errors
    /// The operating system refused the thread (shown to the user).
    pub fn spawn(
        name: &str,
        wake: Wake,
        mut work: impl FnMut(&R, &Stage<'_, M>) + Send + 'static,
        on_panic: impl Fn(&R, String) -> M + Send + 'static,
    ) -> Result<Self, SpawnError> {
        let (tx, rx) = channel();
        let slot = Arc::new(Mailbox {
            request: std::sync::Mutex::new(None),
            ready: std::sync::Condvar::new(),
            closed: std::sync::atomic::AtomicBool::new(false),
        });
        let mailbox = slot.clone();
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                loop {
                    let request = {
                        let Ok(mut guard) = mailbox.request.lock() else {
                            return;
                        };
                        loop {
                            if mailbox.closed.load(std::sync::atomic::Ordering::Relaxed) {
                                return;
                            }
                            if let Some(r) = guard.take() {
                                break r;
                            }
                            guard = match mailbox.ready.wait(guard) {
                                Ok(g) => g,
                                Err(_) => return,
                            };
                        }
                    };
                    let superseded = || mailbox.superseded();
                    let settle = |quiet| mailbox.settle(quiet);
                    let publish = |m: M| {
                        if tx.send(m).is_ok() {
                            wake();
                        }
                    };
                    let stage = Stage {
                        mailbox: &superseded,
                        settle: &settle,
                        publish: &publish,
                    };
                    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        work(&request, &stage);
                    }));
                    if let Err(payload) = run {
                        publish(on_panic(&request, panic_message(payload.as_ref())));
                    }
                }
            })
            .map_err(|source| SpawnError {
                name: name.into(),
                source,
            })?;
        Ok(Self { slot, rx })
    }

    /// Asks for `request`, replacing any request the worker has not started yet.
    pub fn submit(&self, request: R) {
        if let Ok(mut r) = self.slot.request.lock() {
            *r = Some(request);
            self.slot.ready.notify_one();
        }
    }

    /// The messages published since the last call.
    #[must_use]
    pub fn poll(&self) -> Vec<M> {
        self.rx.try_iter().collect()
    }

    /// The messages published since the last call, waiting at most `budget` for one that
    /// `done` accepts (and returning as soon as it came).
    #[must_use]
    pub fn wait_for(&self, budget: std::time::Duration, done: impl Fn(&M) -> bool) -> Vec<M> {
        let deadline = std::time::Instant::now() + budget;
        let mut out = Vec::new();
        loop {
            let now = std::time::Instant::now();
            let Some(left) = deadline.checked_duration_since(now) else {
                break;
            };
            match self.rx.recv_timeout(left) {
                Ok(m) => {
                    let finished = done(&m);
                    out.push(m);
                    if finished {
                        break;
                    }
                }
                Err(_) => break,
            }
        }
        out.extend(self.rx.try_iter());
        out
    }
}

impl<R, M> Drop for Latest<R, M> {
    /// The thread ends once its current request is done.
    fn drop(&mut self) {
        self.slot
            .closed
            .store(true, std::sync::atomic::Ordering::Relaxed);
        self.slot.ready.notify_all();
    }
}

/// A tool that runs one [`DesignJob`] at a time for the design in the window (a
/// boundary search, the stability matrix): the running job, the last result with the
/// design it belongs to, and why the last run did not finish.
pub struct DesignTool<T, E> {
    /// What the tool is called in its messages ("boundary search").
    what: &'static str,
    /// The job running now.
    pub running: Option<DesignJob<T, E>>,
    /// The last finished result and the design it belongs to.
    pub last: Option<(crate::design::Design, T)>,
    /// Why the last run did not finish.
    pub message: Option<String>,
    /// The design the last run was started for (finished, failed or running).
    pub started_for: Option<crate::design::Design>,
}

impl<T: Send + 'static, E: Send + std::fmt::Display + 'static> DesignTool<T, E> {
    /// A tool called `what`, nothing run yet.
    #[must_use]
    pub fn new(what: &'static str) -> Self {
        Self {
            what,
            running: None,
            last: None,
            message: None,
            started_for: None,
        }
    }

    /// What the tool is called in its messages.
    #[must_use]
    pub fn what(&self) -> &'static str {
        self.what
    }

    /// Starts `work` of `total` steps on `design` (cancelling a run in progress).
    pub fn start(
        &mut self,
        design: &crate::design::Design,
        total: usize,
        wake: Wake,
        work: impl FnOnce(&Progress) -> Result<T, E> + Send + 'static,
    ) {
        self.cancel("restarted");
        self.started_for = Some(design.clone());
        match Job::spawn(self.what, total, wake, work) {
            Ok(job) => {
                self.message = None;
                self.running = Some(DesignJob::new(design.clone(), job));
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Cancels the running job, if any, saying why (the previous result stays).
    pub fn cancel(&mut self, why: &str) {
        if self.running.take().is_some() {
            self.message = Some(format!("{} {why}", self.what));
        }
    }

    /// Progress of the running job (done, total).
    #[must_use]
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.running.as_ref().map(DesignJob::progress)
    }

    /// Collects a finished job; cancels it if `current` is not the design it started
    /// from. True when a result has just arrived.
    pub fn update(&mut self, current: &crate::design::Design) -> bool {
        let Some(run) = &self.running else {
            return false;
        };
        match run.poll(current) {
            DesignJobPoll::Running => false,
            DesignJobPoll::DesignChanged => {
                self.cancel("cancelled: the design changed");
                false
            }
            DesignJobPoll::Done(result) => {
                let design = run.design.clone();
                self.running = None;
                match result {
                    Ok(r) => {
                        self.last = Some((design, r));
                        true
                    }
                    Err(e) => {
                        self.message = Some(format!("{}: {e}", self.what));
                        false
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_wake() -> Wake {
        Arc::new(|| {})
    }

    fn wait<T: Send + 'static, E: Send + std::fmt::Display + 'static>(
        job: &Job<T, E>,
    ) -> Result<T, JobError<E>> {
        let start = std::time::Instant::now();
        loop {
            if let Some(r) = job.poll() {
                return r;
            }
            assert!(start.elapsed().as_secs() < 10, "the job never ended");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }

    #[test]
    fn a_panicking_job_ends_with_its_name_and_message() {
        let job: Job<u32, String> =
            Job::spawn("sweep", 1, no_wake(), |_| panic!("index out of range")).unwrap();
        match wait(&job) {
            Err(JobError::Panicked { job, message }) => {
                assert_eq!(job, "sweep");
                assert_eq!(message, "index out of range");
            }
            other => panic!("{other:?}"),
        }
        let job: Job<u32, String> =
            Job::spawn("doe", 1, no_wake(), |_| panic!("{} runs", 3)).unwrap();
        assert_eq!(
            wait(&job).unwrap_err().to_string(),
            "the doe job stopped on an internal error: 3 runs"
        );
    }

    #[test]
    fn an_injected_panic_hits_the_named_job_once_and_only_on_its_thread() {
        inject_panic("fit");
        let other: Job<u32, String> = Job::spawn("doe", 1, no_wake(), |_| Ok(1)).unwrap();
        assert_eq!(wait(&other).unwrap(), 1);
        let hit: Job<u32, String> = Job::spawn("fit", 1, no_wake(), |_| Ok(2)).unwrap();
        assert!(matches!(wait(&hit), Err(JobError::Panicked { .. })));
        let again: Job<u32, String> = Job::spawn("fit", 1, no_wake(), |_| Ok(3)).unwrap();
        assert_eq!(wait(&again).unwrap(), 3);
        let elsewhere = std::thread::spawn(|| {
            inject_panic("fit");
        });
        elsewhere.join().unwrap();
        let mine: Job<u32, String> = Job::spawn("fit", 1, no_wake(), |_| Ok(4)).unwrap();
        assert_eq!(wait(&mine).unwrap(), 4);
    }

    #[test]
    fn progress_wakes_the_window_while_a_job_runs() {
        let wakes = Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let w = wakes.clone();
        let wake: Wake = Arc::new(move || {
            w.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        });
        let job: Job<(), String> = Job::spawn("slow", 5, wake, |p| {
            for _ in 0..5 {
                std::thread::sleep(std::time::Duration::from_millis(150));
                p.advance();
            }
            Ok(())
        })
        .unwrap();
        wait(&job).unwrap();
        // One wake at the end; the others are the progress ticks (one per ~100 ms tick
        // that saw a step).
        assert!(
            wakes.load(std::sync::atomic::Ordering::Relaxed) >= 4,
            "{}",
            wakes.load(std::sync::atomic::Ordering::Relaxed)
        );
    }

    #[test]
    fn a_panicking_request_is_reported_and_the_worker_goes_on() {
        /// What the test's worker publishes for a request that panicked.
        #[derive(Debug, PartialEq)]
        struct Panicked {
            request: u32,
            message: String,
        }
        let latest: Latest<u32, Result<u32, Panicked>> = Latest::spawn(
            "recompute",
            no_wake(),
            |r: &u32, stage: &Stage<'_, Result<u32, Panicked>>| {
                assert!(*r != 7, "seven");
                stage.publish(Ok(*r));
            },
            |r: &u32, message| {
                Err(Panicked {
                    request: *r,
                    message,
                })
            },
        )
        .unwrap();
        latest.submit(7);
        let first = latest.wait_for(std::time::Duration::from_secs(10), |_| true);
        assert_eq!(
            first,
            vec![Err(Panicked {
                request: 7,
                message: "seven".into()
            })]
        );
        latest.submit(8);
        let second = latest.wait_for(std::time::Duration::from_secs(10), |_| true);
        assert_eq!(second, vec![Ok(8)]);
    }
}
