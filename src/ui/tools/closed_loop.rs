//! The closed-loop tool of the window: Bode sweep (and amplitude sweep) plus time
//! responses on a worker thread, partial results drawn as they come, restarted whenever
//! the design or the settings change (its settings: `ui::closed_loop`).

use std::sync::{Arc, Mutex};

use crate::analysis::dynamics::bode::{self, BodePoint};
use crate::analysis::dynamics::closed_loop::{
    ClosedLoopOptions, StudyOptions, closed_loop_study, closed_loop_study_with_model,
};
use crate::analysis::dynamics::modes::{ServoMode, mode_model};
use crate::analysis::dynamics::templates::Template;
use crate::design::Design;
use crate::ui::closed_loop::ClosedLoopSettings;
pub use crate::ui::closed_loop::JobKey;
use crate::ui::worker::{Job, Wake};

pub use crate::analysis::dynamics::closed_loop::ClosedLoopOutput;

/// Why a closed-loop job gave no result.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The design or the run failed.
    #[error(transparent)]
    Evaluate(#[from] crate::analysis::EvaluateError),
    /// The mode's speed gain could not be tabulated.
    #[error("the servo mode's speed gain: {0}")]
    Mode(crate::analysis::redundancy::RedundancyError),
}

impl From<crate::analysis::dynamics::bode::BodeError> for StudyError {
    fn from(e: crate::analysis::dynamics::bode::BodeError) -> Self {
        Self::Evaluate(e.into())
    }
}

impl From<crate::design::ValidationErrors> for StudyError {
    fn from(e: crate::design::ValidationErrors) -> Self {
        Self::Evaluate(e.into())
    }
}

struct Running {
    key: JobKey,
    job: Job<ClosedLoopOutput, StudyError>,
    partial: Arc<Mutex<Vec<Option<BodePoint>>>>,
}

/// State of the closed-loop tool.
#[derive(Default)]
pub struct ClosedLoopState {
    running: Option<Running>,
    /// The last finished job.
    pub last: Option<(JobKey, ClosedLoopOutput)>,
    /// Why the last job failed, if it did.
    pub message: Option<String>,
    /// Jobs finished so far (what joins their results rebuilds when this changes).
    pub finished: u64,
    /// What the window asks for now (the last `update`'s key).
    wanted: Option<JobKey>,
    /// The last finished run of body 1 alone (what the sheet and the recordings join,
    /// kept while the tabs show a mode of the whole servo).
    one_body: Option<(JobKey, ClosedLoopOutput)>,
}

impl ClosedLoopState {
    /// The finished result of what the window asks for now (design, settings and mode).
    #[must_use]
    pub fn current(&self) -> Option<&ClosedLoopOutput> {
        self.last
            .as_ref()
            .filter(|(k, _)| self.wanted.as_ref() == Some(k))
            .map(|(_, o)| o)
    }

    /// The servo mode of what the window asks for now (`None`: body 1 alone).
    #[must_use]
    pub fn wanted_mode(&self) -> Option<ServoMode> {
        self.wanted.as_ref().and_then(|k| k.mode)
    }

    /// True while a job runs.
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// Points computed so far by the running job (index = frequency).
    #[must_use]
    pub fn partial(&self) -> Vec<Option<BodePoint>> {
        self.running
            .as_ref()
            .and_then(|r| r.partial.lock().ok().map(|p| p.clone()))
            .unwrap_or_default()
    }

    /// The finished result of design revision `design_revision` with `settings`; any
    /// settings when `settings` is `None` (what the spec sheet and recordings join).
    #[must_use]
    pub fn result_for(
        &self,
        design_revision: u64,
        settings: Option<&ClosedLoopSettings>,
    ) -> Option<&ClosedLoopOutput> {
        match settings {
            Some(s) => self
                .last
                .as_ref()
                .filter(|(k, _)| k.design_revision == design_revision && *s == k.settings),
            // The sheet and the recordings join the valve's own loop only, never a
            // degraded mode's: the last run of body 1 alone.
            None => self
                .one_body
                .as_ref()
                .filter(|(k, _)| k.design_revision == design_revision),
        }
        .map(|(_, o)| o)
    }

    /// Starts (or restarts) the job for `key` (of `design`, against `template`) unless it
    /// runs or finished already; collects a finished job. `wake` repaints the window. A
    /// job starts computing once the design has stayed unchanged for `quiet` (a drag
    /// replaces it before that, so that the curves have the cores).
    pub fn update(
        &mut self,
        key: Option<JobKey>,
        design: &Design,
        template: &Template,
        quiet: std::time::Duration,
        wake: &Wake,
    ) {
        if let Some(result) = self.running.as_ref().and_then(|r| r.job.poll())
            && let Some(run) = self.running.take()
        {
            self.finished += 1;
            match result {
                Ok(out) => {
                    self.message = None;
                    if run.key.mode.is_none() {
                        self.one_body = Some((run.key.clone(), out.clone()));
                    }
                    self.last = Some((run.key, out));
                }
                Err(e) => self.message = Some(e.to_string()),
            }
        }
        self.wanted.clone_from(&key);
        let Some(key) = key else {
            // Dropping the job cancels it.
            self.running = None;
            return;
        };
        let up_to_date = self.running.as_ref().map(|r| &r.key) == Some(&key)
            || self.last.as_ref().map(|(k, _)| k) == Some(&key);
        if up_to_date {
            return;
        }
        self.running = None;
        self.start(key, design.clone(), template.clone(), quiet, wake.clone());
    }

    /// Starts the job; the design is converted to its model on the worker.
    fn start(
        &mut self,
        key: JobKey,
        design: Design,
        template: Template,
        quiet: std::time::Duration,
        wake: Wake,
    ) {
        let settings = &key.settings;
        let options = StudyOptions {
            closed_loop: ClosedLoopOptions {
                freqs_hz: settings.freqs_hz(),
                amplitude_m: crate::units::mm_to_m(settings.amplitude_mm),
                ..crate::analysis::closed_loop_options(&design)
            },
            amplitude_sweep: settings.amplitude_sweep,
            time_input: settings.time_input(),
            time_duration_s: settings.time_duration_s,
        };
        let total = options.closed_loop.freqs_hz.len();
        let mode = key.mode;
        let partial = Arc::new(Mutex::new(vec![None; total]));
        let p = partial.clone();
        let w = wake.clone();
        let spawned = Job::spawn("closed-loop", total, wake, move |progress| {
            let on_point = |k: usize, point: &BodePoint| {
                if let Ok(mut v) = p.lock()
                    && let Some(slot) = v.get_mut(k)
                {
                    *slot = Some(*point);
                }
                w();
            };
            // A newer design replaces (cancels) this job while it waits.
            let until = std::time::Instant::now() + quiet;
            while std::time::Instant::now() < until {
                if progress.cancelled() {
                    return Err(bode::BodeError::Cancelled.into());
                }
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            let servo = design.to_servo()?;
            Ok(match mode {
                None => closed_loop_study(&servo, &options, &template, progress, &on_point)?,
                // A mode of the whole servo: the mode's loop with the chosen model.
                Some(mode) => {
                    let kind = options.closed_loop.model;
                    let model = mode_model(&design, mode, kind).map_err(StudyError::Mode)?;
                    closed_loop_study_with_model(
                        &model, kind, &options, &template, progress, &on_point,
                    )?
                }
            })
        });
        match spawned {
            Ok(job) => self.running = Some(Running { key, job, partial }),
            Err(e) => self.message = Some(e.to_string()),
        }
    }
}

impl super::WindowTool for ClosedLoopState {
    fn name(&self) -> &'static str {
        "closed loop"
    }
    /// Follows the tick's key: collects a finished job, (re)starts the one asked for.
    fn poll(&mut self, tick: &super::Tick<'_>) -> Vec<super::ToolEvent> {
        self.update(
            tick.closed_loop.clone(),
            tick.design,
            tick.template,
            tick.quiet,
            tick.wake,
        );
        Vec::new()
    }
    fn busy(&self) -> bool {
        self.is_running()
    }
    fn progress(&self) -> Option<(usize, usize)> {
        self.running.as_ref().map(|r| r.job.progress())
    }
    fn cancel(&mut self) {
        if let Some(r) = &self.running {
            r.job.cancel();
        }
    }
    /// It follows the design: stopped, it would start again.
    fn stoppable(&self) -> bool {
        false
    }
}
