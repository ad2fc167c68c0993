//! The closed-loop tool of the window: Bode sweep (and amplitude sweep) plus time
//! responses on a worker thread, partial results drawn as they come, restarted whenever
//! the design or the settings change.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

pub use crate::io::templates::TemplateChoice;

use crate::analysis::dynamics::bode::{self, BodePoint, TimeResponse};
use crate::analysis::dynamics::closed_loop::{
    ClosedLoopOptions, ClosedLoopResult, closed_loop_analysis,
};
use crate::design::Design;
use crate::model::closed_loop::{ClosedLoop, Input};

/// Input of the time-response view.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeInputKind {
    /// A step on the lever.
    #[default]
    Step,
    /// A sine on the lever.
    Sine,
}

/// Settings of the closed-loop tool (persisted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ClosedLoopSettings {
    /// Transferometer lever amplitude (mm).
    pub amplitude_mm: f64,
    /// Lowest frequency (Hz).
    pub freq_min_hz: f64,
    /// Highest frequency (Hz).
    pub freq_max_hz: f64,
    /// Number of log-spaced frequencies.
    pub freq_count: usize,
    /// Also run the amplitude sweep (0.1, 0.35, 1, 3 mm).
    pub amplitude_sweep: bool,
    /// Template.
    pub template: TemplateChoice,
    /// Time-response input.
    pub time_input: TimeInputKind,
    /// Time-response amplitude at the lever (mm).
    pub time_amplitude_mm: f64,
    /// Time-response sine frequency (Hz).
    pub time_freq_hz: f64,
    /// Time-response duration (s).
    pub time_duration_s: f64,
}

impl Default for ClosedLoopSettings {
    fn default() -> Self {
        Self {
            amplitude_mm: 1.0,
            freq_min_hz: 0.1,
            freq_max_hz: 10.0,
            freq_count: 21,
            amplitude_sweep: false,
            template: TemplateChoice::Shipped,
            time_input: TimeInputKind::Step,
            time_amplitude_mm: 1.0,
            time_freq_hz: 1.0,
            time_duration_s: 0.5,
        }
    }
}

impl ClosedLoopSettings {
    /// The frequencies (Hz).
    #[must_use]
    pub fn freqs_hz(&self) -> Vec<f64> {
        bode::log_spaced(
            self.freq_min_hz.max(1e-3),
            self.freq_max_hz.max(self.freq_min_hz * 1.01),
            self.freq_count.clamp(2, 101),
        )
    }

    fn time_input(&self) -> Input {
        match self.time_input {
            TimeInputKind::Step => Input::Step {
                amplitude_m: self.time_amplitude_mm * 1e-3,
                at_s: 0.02 * self.time_duration_s,
            },
            TimeInputKind::Sine => Input::Sine {
                amplitude_m: self.time_amplitude_mm * 1e-3,
                freq_hz: self.time_freq_hz,
            },
        }
    }
}

/// Everything one closed-loop job produced.
#[derive(Clone, Debug)]
pub struct ClosedLoopOutput {
    /// The main sweep with its template check and small-amplitude result.
    pub main: ClosedLoopResult,
    /// Amplitude sweep: (lever amplitude m, points).
    pub amplitude_sweep: Vec<(f64, Vec<BodePoint>)>,
    /// Time response.
    pub time: Option<TimeResponse>,
}

/// What the job was started for.
#[derive(Clone, Debug, PartialEq)]
pub struct JobKey {
    /// The design.
    pub design: Design,
    /// The settings.
    pub settings: ClosedLoopSettings,
}

struct Running {
    key: JobKey,
    cancel: Arc<AtomicBool>,
    partial: Arc<Mutex<Vec<Option<BodePoint>>>>,
    done: Receiver<Result<ClosedLoopOutput, String>>,
}

/// State of the closed-loop tool.
#[derive(Default)]
pub struct ClosedLoopState {
    running: Option<Running>,
    /// The last finished job.
    pub last: Option<(JobKey, ClosedLoopOutput)>,
    /// Why the last job failed, if it did.
    pub message: Option<String>,
}

impl ClosedLoopState {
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

    /// The finished result if it belongs to `key`.
    #[must_use]
    pub fn current(&self, key: &JobKey) -> Option<&ClosedLoopOutput> {
        self.last.as_ref().filter(|(k, _)| k == key).map(|(_, o)| o)
    }

    /// Starts (or restarts) the job for `key` unless it runs or finished already;
    /// collects a finished job. `wake` repaints the window.
    pub fn update(&mut self, key: Option<JobKey>, wake: &Arc<dyn Fn() + Send + Sync>) {
        if let Some(run) = &self.running
            && let Ok(result) = run.done.try_recv()
        {
            let run_key = run.key.clone();
            self.running = None;
            match result {
                Ok(out) => {
                    self.message = None;
                    self.last = Some((run_key, out));
                }
                Err(e) => self.message = Some(e),
            }
        }
        let Some(key) = key else {
            self.cancel();
            return;
        };
        let up_to_date = self.running.as_ref().map(|r| &r.key) == Some(&key)
            || self.last.as_ref().map(|(k, _)| k) == Some(&key);
        if up_to_date {
            return;
        }
        self.cancel();
        self.start(key, wake.clone());
    }

    fn cancel(&mut self) {
        if let Some(run) = self.running.take() {
            run.cancel.store(true, Ordering::Relaxed);
        }
    }

    fn start(&mut self, key: JobKey, wake: Arc<dyn Fn() + Send + Sync>) {
        let servo = match key.design.to_servo() {
            Ok(s) => s,
            Err(e) => {
                self.message = Some(e.to_string());
                return;
            }
        };
        let template = match crate::io::templates::load(&key.settings.template) {
            Ok(t) => t,
            Err(e) => {
                self.message = Some(e.to_string());
                return;
            }
        };
        let dynamics = key.design.dynamics_or_default();
        let settings = key.settings.clone();
        let options = ClosedLoopOptions {
            model: dynamics.model,
            dynamics: dynamics.to_model(),
            freqs_hz: settings.freqs_hz(),
            amplitude_m: settings.amplitude_mm * 1e-3,
            ..ClosedLoopOptions::default()
        };
        let cancel = Arc::new(AtomicBool::new(false));
        let partial = Arc::new(Mutex::new(vec![None; options.freqs_hz.len()]));
        let (tx, rx) = channel();
        let (c, p) = (cancel.clone(), partial.clone());
        let spawned = std::thread::Builder::new()
            .name("closed-loop".into())
            .spawn(move || {
                let on_point = |k: usize, point: &BodePoint| {
                    if let Ok(mut v) = p.lock()
                        && let Some(slot) = v.get_mut(k)
                    {
                        *slot = Some(*point);
                    }
                    wake();
                };
                let result = (|| -> Result<ClosedLoopOutput, String> {
                    let time = ClosedLoop::new(&servo, options.model, options.dynamics)
                        .map_err(|e| e.to_string())
                        .and_then(|m| {
                            bode::time_response(
                                &m,
                                &settings.time_input(),
                                settings.time_duration_s,
                                2000,
                            )
                            .map_err(|e| e.to_string())
                        })?;
                    let main = closed_loop_analysis(&servo, &options, &template, &c, &on_point)
                        .map_err(|e| e.to_string())?;
                    let mut sweep = Vec::new();
                    if settings.amplitude_sweep {
                        let model = ClosedLoop::new(&servo, options.model, options.dynamics)
                            .map_err(|e| e.to_string())?;
                        for &a in &bode::SWEEP_AMPLITUDES_M {
                            let pts = bode::bode_sweep(
                                &model,
                                &options.freqs_hz,
                                a,
                                &options.run,
                                &c,
                                &|_, _| {},
                            )
                            .map_err(|e| e.to_string())?;
                            sweep.push((a, pts));
                            wake();
                        }
                    }
                    Ok(ClosedLoopOutput {
                        main,
                        amplitude_sweep: sweep,
                        time: Some(time),
                    })
                })();
                let _ = tx.send(result);
                wake();
            });
        match spawned {
            Ok(_) => {
                self.running = Some(Running {
                    key,
                    cancel,
                    partial,
                    done: rx,
                });
            }
            Err(e) => self.message = Some(format!("cannot start the closed-loop job: {e}")),
        }
    }
}
