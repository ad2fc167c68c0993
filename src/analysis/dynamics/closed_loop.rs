//! The closed-loop acceptance of one design (SPEC §9): Bode diagram against a template and
//! the small-amplitude response, with either closed-loop model.

use std::sync::atomic::AtomicBool;

use crate::analysis::dynamics::bode::{self, BodeError, BodePoint, RunOptions};
use crate::analysis::dynamics::templates::{Template, TemplateCheck};
use crate::model::Servo;
use crate::model::closed_loop::{ClosedLoop, Dynamics, ModelKind};

/// Small-amplitude test input, SPEC §9: 0.35 mm peak-to-peak (m).
pub const SMALL_AMPLITUDE_PP_M: f64 = 0.35e-3;
/// Small-amplitude test frequency (Hz).
pub const SMALL_AMPLITUDE_FREQ_HZ: f64 = 1.0;

/// What to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoopOptions {
    /// Which model.
    pub model: ModelKind,
    /// Dynamic parameters (used by the dynamic model).
    pub dynamics: Dynamics,
    /// Transferometer frequencies (Hz), increasing.
    pub freqs_hz: Vec<f64>,
    /// Lever amplitude (m).
    pub amplitude_m: f64,
    /// Settling and sampling of each run.
    pub run: RunOptions,
    /// Small-amplitude test input peak-to-peak (m).
    pub small_amplitude_pp_m: f64,
    /// Small-amplitude test frequency (Hz).
    pub small_amplitude_freq_hz: f64,
}

impl Default for ClosedLoopOptions {
    fn default() -> Self {
        Self {
            model: ModelKind::QuasiStatic,
            dynamics: Dynamics::default(),
            freqs_hz: bode::default_freqs_hz(),
            amplitude_m: bode::DEFAULT_AMPLITUDE_M,
            run: RunOptions::default(),
            small_amplitude_pp_m: SMALL_AMPLITUDE_PP_M,
            small_amplitude_freq_hz: SMALL_AMPLITUDE_FREQ_HZ,
        }
    }
}

/// The closed-loop result of one design.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoopResult {
    /// Model used.
    pub model: ModelKind,
    /// Lever amplitude (m).
    pub amplitude_m: f64,
    /// Bode points, increasing frequency.
    pub points: Vec<BodePoint>,
    /// Template name.
    pub template_name: String,
    /// Whether the template is provisional.
    pub template_provisional: bool,
    /// The template check.
    pub check: TemplateCheck,
    /// Small-amplitude response: output p-p / input p-p (%).
    pub small_amplitude_pct: f64,
    /// The same read as the ratio of the fundamentals (%, SPEC §18's option).
    pub small_amplitude_fundamental_pct: f64,
    /// The small-amplitude test's input, peak to peak (m).
    pub small_amplitude_pp_m: f64,
}

/// Builds the model, runs the Bode sweep (frequencies over the cores) and the
/// small-amplitude test, and checks the template.
///
/// # Errors
/// [`BodeError`] on cancel or failure.
pub fn closed_loop_analysis(
    servo: &Servo,
    options: &ClosedLoopOptions,
    template: &Template,
    cancel: &AtomicBool,
    on_point: &(dyn Fn(usize, &BodePoint) + Sync),
) -> Result<ClosedLoopResult, BodeError> {
    let model = build_model(servo, options.model, options.dynamics)?;
    closed_loop_with_model(&model, options.model, options, template, cancel, on_point)
}

/// The closed-loop model of `servo`, a failed tabulation as a run error at 0 Hz (before
/// any frequency).
///
/// # Errors
/// [`BodeError::Run`].
pub fn build_model(
    servo: &Servo,
    kind: ModelKind,
    dynamics: Dynamics,
) -> Result<ClosedLoop, BodeError> {
    ClosedLoop::new(servo, kind, dynamics).map_err(|e| BodeError::Run {
        freq_hz: 0.0,
        cause: e.into(),
    })
}

/// [`closed_loop_analysis`] on a model already built (`kind` says which, for the
/// result), e.g. the quasi-static model on a speed gain already tabulated.
///
/// # Errors
/// [`BodeError`] on cancel or failure.
pub fn closed_loop_with_model(
    model: &ClosedLoop,
    kind: ModelKind,
    options: &ClosedLoopOptions,
    template: &Template,
    cancel: &AtomicBool,
    on_point: &(dyn Fn(usize, &BodePoint) + Sync),
) -> Result<ClosedLoopResult, BodeError> {
    // The small-amplitude run beside the sweep's frequencies, on the same cores (it is
    // one more transferometer point).
    let (points, small) = rayon::join(
        || {
            bode::bode_sweep(
                model,
                &options.freqs_hz,
                options.amplitude_m,
                &options.run,
                cancel,
                on_point,
            )
        },
        || {
            bode::small_amplitude_point(
                model,
                options.small_amplitude_pp_m,
                options.small_amplitude_freq_hz,
            )
        },
    );
    let points = points?;
    let small = small.map_err(|cause| BodeError::Run {
        freq_hz: options.small_amplitude_freq_hz,
        cause,
    })?;
    Ok(result_of(kind, options, template, points, &small))
}

/// The small-amplitude test alone on `model` (SPEC §9): a result without Bode points,
/// whose template check has nothing to check — what a search that needs the
/// small-amplitude item only runs ([`crate::analysis::to_pass`]).
///
/// # Errors
/// [`BodeError::Run`] at the test's frequency.
pub fn small_amplitude_only(
    model: &ClosedLoop,
    kind: ModelKind,
    options: &ClosedLoopOptions,
    template: &Template,
) -> Result<ClosedLoopResult, BodeError> {
    let small = bode::small_amplitude_point(
        model,
        options.small_amplitude_pp_m,
        options.small_amplitude_freq_hz,
    )
    .map_err(|cause| BodeError::Run {
        freq_hz: options.small_amplitude_freq_hz,
        cause,
    })?;
    Ok(result_of(kind, options, template, Vec::new(), &small))
}

/// The small-amplitude test's time response (SPEC §19's figure): the servo's loop from
/// rest under the test's sine (`options.small_amplitude_pp_m` peak to peak at
/// `options.small_amplitude_freq_hz`), over the settling cycles the reading takes and
/// the two measured ones, ≤ 600 samples.
///
/// # Errors
/// [`BodeError`] when the model cannot be built or the run fails.
pub fn small_amplitude_trace(
    servo: &Servo,
    options: &ClosedLoopOptions,
) -> Result<bode::TimeResponse, BodeError> {
    small_amplitude_trace_with_model(
        &build_model(servo, options.model, options.dynamics)?,
        options,
    )
}

/// [`small_amplitude_trace`] on a model already built.
///
/// # Errors
/// [`BodeError::Run`] when the run fails.
pub fn small_amplitude_trace_with_model(
    model: &ClosedLoop,
    options: &ClosedLoopOptions,
) -> Result<bode::TimeResponse, BodeError> {
    let freq_hz = options.small_amplitude_freq_hz;
    let input = crate::model::input::Input::Sine {
        amplitude_m: options.small_amplitude_pp_m / 2.0,
        freq_hz,
    };
    bode::time_response(model, &input, 4.0 / freq_hz, 600)
        .map_err(|cause| BodeError::Run { freq_hz, cause })
}

/// The result of a sweep's `points` and the small-amplitude test's point `small`.
fn result_of(
    kind: ModelKind,
    options: &ClosedLoopOptions,
    template: &Template,
    points: Vec<BodePoint>,
    small: &BodePoint,
) -> ClosedLoopResult {
    ClosedLoopResult {
        model: kind,
        amplitude_m: options.amplitude_m,
        check: template.check(&points),
        points,
        template_name: template.name.clone(),
        template_provisional: template.provisional,
        small_amplitude_pct: small.pp_ratio_pct,
        small_amplitude_fundamental_pct: small.fundamental_ratio_pct(),
        small_amplitude_pp_m: options.small_amplitude_pp_m,
    }
}

/// A closed-loop study as the window runs it: the Bode sweep against the template, an
/// optional amplitude sweep and a time response.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyOptions {
    /// The transferometer and model.
    pub closed_loop: ClosedLoopOptions,
    /// Also sweep the lever amplitudes of [`bode::SWEEP_AMPLITUDES_M`].
    pub amplitude_sweep: bool,
    /// Time-response input.
    pub time_input: crate::model::closed_loop::Input,
    /// Time-response duration (s).
    pub time_duration_s: f64,
}

/// Everything one closed-loop study produced.
#[derive(Clone, Debug)]
pub struct ClosedLoopOutput {
    /// The main sweep with its template check and small-amplitude result.
    pub main: ClosedLoopResult,
    /// Amplitude sweep: (lever amplitude m, points).
    pub amplitude_sweep: Vec<(f64, Vec<BodePoint>)>,
    /// Time response.
    pub time: Option<bode::TimeResponse>,
    /// The small-amplitude test's time response (the review's figure, SPEC §19).
    pub small_amplitude: Option<bode::TimeResponse>,
}

/// Runs the study: time response, main sweep (each point reported to `on_point` as it
/// comes, `progress` counting frequencies), amplitude sweep.
///
/// # Errors
/// [`BodeError`] on cancel or failure.
pub fn closed_loop_study(
    servo: &Servo,
    options: &StudyOptions,
    template: &Template,
    progress: &crate::analysis::Progress,
    on_point: &(dyn Fn(usize, &BodePoint) + Sync),
) -> Result<ClosedLoopOutput, BodeError> {
    let o = &options.closed_loop;
    let model = build_model(servo, o.model, o.dynamics)?;
    closed_loop_study_with_model(&model, o.model, options, template, progress, on_point)
}

/// [`closed_loop_study`] on a model already built (`kind` says which), e.g. the
/// quasi-static loop of a servo mode (SPEC §15, [`super::modes::mode_loop`]).
///
/// # Errors
/// [`BodeError`] on cancel or failure.
pub fn closed_loop_study_with_model(
    model: &ClosedLoop,
    kind: ModelKind,
    options: &StudyOptions,
    template: &Template,
    progress: &crate::analysis::Progress,
    on_point: &(dyn Fn(usize, &BodePoint) + Sync),
) -> Result<ClosedLoopOutput, BodeError> {
    let o = &options.closed_loop;
    let time = bode::time_response(model, &options.time_input, options.time_duration_s, 2000)
        .map_err(|cause| BodeError::Run {
            freq_hz: 0.0,
            cause,
        })?;
    let count = |k: usize, p: &BodePoint| {
        progress.advance();
        on_point(k, p);
    };
    let main = closed_loop_with_model(model, kind, o, template, &progress.cancel, &count)?;
    let mut sweep = Vec::new();
    if options.amplitude_sweep {
        for &a in &bode::SWEEP_AMPLITUDES_M {
            let pts =
                bode::bode_sweep(model, &o.freqs_hz, a, &o.run, &progress.cancel, &|_, _| {})?;
            sweep.push((a, pts));
        }
    }
    Ok(ClosedLoopOutput {
        main,
        amplitude_sweep: sweep,
        time: Some(time),
        small_amplitude: Some(small_amplitude_trace_with_model(model, o)?),
    })
}
