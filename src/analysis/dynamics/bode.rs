//! The transferometer of the test bench (SPEC §9): a sine on the lever at each frequency,
//! let settle, take the fundamental of the body position over whole cycles → gain (dB)
//! and phase (deg). Also the amplitude sweep, the small-amplitude response and the
//! time-response view.

use std::f64::consts::PI;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::model::closed_loop::{ClosedLoop, Input, LoopError, LoopState, QuasiStatic};
use crate::model::integrator::Tolerances;

/// Default transferometer frequencies: 21 log-spaced from 0.1 to 10 Hz (SPEC §9).
#[must_use]
pub fn default_freqs_hz() -> Vec<f64> {
    log_spaced(0.1, 10.0, 21)
}

/// `n` log-spaced values from `lo` to `hi`.
#[must_use]
pub fn log_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// Default lever amplitude of the transferometer (m): 1 mm.
pub const DEFAULT_AMPLITUDE_M: f64 = 1e-3;
/// Amplitudes of the amplitude-sweep view (m).
pub const SWEEP_AMPLITUDES_M: [f64; 4] = [0.1e-3, 0.35e-3, 1e-3, 3e-3];

/// Fundamental of `y(t)` at `freq_hz` over the samples (whole cycles expected), by the
/// trapezoidal rule on the (possibly non-uniform) samples: `y ≈ a·sin ωt + b·cos ωt`.
/// Returns (amplitude, phase in rad relative to sin ωt). Exact for a sampled sinusoid on
/// a uniform grid over whole periods.
#[must_use]
pub fn fundamental(t_s: &[f64], y: &[f64], freq_hz: f64) -> (f64, f64) {
    let w = 2.0 * PI * freq_hz;
    let (mut a, mut b) = (0.0, 0.0);
    let n = t_s.len().min(y.len());
    if n >= 2 {
        let (mut s0, mut c0) = (w * t_s[0]).sin_cos();
        // A step as long as the last one (most are the run's h_max) turns the last angle
        // by the same rotation: no libm call; exact every RESYNC steps.
        let mut rotation = (f64::NAN, 0.0, 1.0); // (step, sin ωh, cos ωh)
        for k in 1..n {
            let h = t_s[k] - t_s[k - 1];
            let (s1, c1) = if k % FUNDAMENTAL_RESYNC == 0 {
                (w * t_s[k]).sin_cos()
            } else {
                if (h - rotation.0).abs() > 1e-9 * h.abs() || rotation.0.is_nan() {
                    let (sh, ch) = (w * h).sin_cos();
                    rotation = (h, sh, ch);
                }
                let (_, sh, ch) = rotation;
                (s0 * ch + c0 * sh, c0 * ch - s0 * sh)
            };
            a += 0.5 * h * (y[k - 1] * s0 + y[k] * s1);
            b += 0.5 * h * (y[k - 1] * c0 + y[k] * c1);
            (s0, c0) = (s1, c1);
        }
    }
    let span = t_s.last().copied().unwrap_or(0.0) - t_s.first().copied().unwrap_or(0.0);
    if span <= 0.0 {
        return (0.0, 0.0);
    }
    let (a, b) = (2.0 * a / span, 2.0 * b / span);
    (a.hypot(b), b.atan2(a))
}

/// Steps between exact angles in [`fundamental`] (the rotation between them adds an
/// error of ~1e-15 rad a step, and a step within 1e-9 of the last one's ~1e-11 rad).
const FUNDAMENTAL_RESYNC: usize = 32;

/// Options of a transferometer run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Cycles run first to let the start-up transient die, not measured; integrated
    /// with the looser `transient_rtol` (their accuracy only sets where the measured
    /// cycles start).
    pub settle_cycles: u32,
    /// Most cycles in all before giving up on settling.
    pub max_cycles: u32,
    /// Relative change of the fundamental between consecutive measured cycles that
    /// counts as settled.
    pub settle_tolerance: f64,
    /// Integrator samples per cycle at least.
    pub samples_per_cycle: u32,
    /// Integrator relative tolerance of the measured cycles.
    pub rtol: f64,
    /// Integrator relative tolerance of the settling cycles.
    pub transient_rtol: f64,
    /// The quasi-static loop's measured cycle corrected to the periodic one by a Newton
    /// step on its cycle map (see [`newton_cycle`]), so that one measured cycle
    /// usually does; `false`: cycles run until two agree. The dynamic models ignore it.
    pub newton_cycle: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            settle_cycles: 1,
            max_cycles: 12,
            settle_tolerance: 1e-4,
            samples_per_cycle: 200,
            rtol: RTOL,
            transient_rtol: TRANSIENT_RTOL,
            newton_cycle: false,
        }
    }
}

/// Integrator relative tolerance of the measured cycles (the time response keeps
/// [`Tolerances::default`]). The fundamental averages the local errors over a cycle:
/// against the 1e-5 of before, the presets' gains move by ≤ 0.0012 dB and their phases
/// by ≤ 0.004° (`tests/bode_speed.rs`), at a quarter of the cost.
const RTOL: f64 = 2e-3;
/// Integrator relative tolerance of the settling cycles: they only set where the measured
/// cycles start.
const TRANSIENT_RTOL: f64 = 2e-2;
/// Most step of the quasi-static loop's settling cycles: a period over this (the measured
/// cycles keep `samples_per_cycle`).
const ONE_STATE_TRANSIENT_SAMPLES_PER_CYCLE: u32 = 50;

/// One frequency of the Bode diagram.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodePoint {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Gain of the fundamental, 20·log10(|Y|/A) (dB).
    pub gain_db: f64,
    /// Phase of the fundamental relative to the input (deg), negative = lag.
    pub phase_deg: f64,
    /// Peak-to-peak body travel over the last cycle divided by the input's (%).
    pub pp_ratio_pct: f64,
    /// Cycles simulated.
    pub cycles: u32,
    /// The fundamental changed by less than the tolerance between the last two cycles.
    pub settled: bool,
}

impl BodePoint {
    /// The fundamentals' ratio (%), `100·10^(gain_db/20)`: the small-amplitude test's
    /// other reading (SPEC §18).
    #[must_use]
    pub fn fundamental_ratio_pct(&self) -> f64 {
        100.0 * 10f64.powf(self.gain_db / 20.0)
    }
}

impl BodePoint {
    /// The point a measured cycle reads: its body samples `y_m` (m), their fundamental
    /// `(amplitude m, phase rad)`, against the input's `amplitude_m` (m at the lever).
    fn of_cycle(
        freq_hz: f64,
        amplitude_m: f64,
        (amp, phase): (f64, f64),
        y_m: &[f64],
        cycles: u32,
        settled: bool,
    ) -> Self {
        let (lo, hi) = y_m
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(*v), h.max(*v))
            });
        Self {
            freq_hz,
            gain_db: 20.0 * (amp / amplitude_m).max(1e-300).log10(),
            phase_deg: phase.to_degrees(),
            pp_ratio_pct: 100.0 * (hi - lo) / (2.0 * amplitude_m),
            cycles,
            settled,
        }
    }
}

/// Runs the transferometer at one frequency and amplitude (m at the lever).
///
/// # Errors
/// [`LoopError`] if the integration fails.
pub fn transferometer_point(
    model: &ClosedLoop,
    freq_hz: f64,
    amplitude_m: f64,
    options: &RunOptions,
) -> Result<BodePoint, LoopError> {
    let input = Input::Sine {
        amplitude_m,
        freq_hz,
    };
    let period = 1.0 / freq_hz;
    let h_max = period / f64::from(options.samples_per_cycle.max(8));
    let measured = Tolerances {
        rtol: options.rtol,
        h_max,
        ..Tolerances::default()
    };
    // The quasi-static loop's start-up cycles take coarse steps: one state whose speed
    // gain rises with the opening forgets where it started (two solutions never cross and
    // their distance never grows), and the two measured cycles that must agree follow.
    // The dynamic model keeps the measured step (its pressures ring at coarse steps).
    let one_state = matches!(model, ClosedLoop::QuasiStatic(_));
    let transient = Tolerances {
        rtol: options.transient_rtol,
        h_max: if one_state {
            period / f64::from(ONE_STATE_TRANSIENT_SAMPLES_PER_CYCLE)
        } else {
            h_max
        },
        ..measured
    };
    // The start-up transient dies at the looser tolerance; the measured cycles then
    // start from a (nearly) settled state and run until two agree.
    let mut run = model.start();
    let settle = options
        .settle_cycles
        .min(options.max_cycles.saturating_sub(2));
    model.advance(
        &mut run,
        &input,
        f64::from(settle) * period,
        &transient,
        |_| {},
    )?;
    let mut cycles = settle;
    if let (true, ClosedLoop::QuasiStatic(q)) = (options.newton_cycle, model) {
        let at = Cycle {
            model,
            input: &input,
            tol: &measured,
            period_s: period,
        };
        if let Some(p) = newton_cycle(q, &at, &mut run, &mut cycles, amplitude_m, options)? {
            return Ok(p);
        }
    }
    let mut previous: Option<(f64, f64)> = None;
    let mut t: Vec<f64> = Vec::new();
    let mut y: Vec<f64> = Vec::new();
    loop {
        t.clear();
        y.clear();
        cycles += 1;
        let t_end = f64::from(cycles) * period;
        model.advance(&mut run, &input, t_end, &measured, |s: &LoopState| {
            t.push(s.t_s);
            y.push(s.body_m);
        })?;
        let (amp, phase) = fundamental(&t, &y, freq_hz);
        let (re, im) = (amp * phase.cos(), amp * phase.sin());
        let settled = previous.is_some_and(|(pr, pi)| {
            (re - pr).hypot(im - pi) <= options.settle_tolerance * amp.max(1e-12)
        });
        if settled || cycles >= options.max_cycles {
            return Ok(BodePoint::of_cycle(
                freq_hz,
                amplitude_m,
                (amp, phase),
                &y,
                cycles,
                settled,
            ));
        }
        previous = Some((re, im));
    }
}

/// A cycle of the transferometer: the loop, its input and the measured cycles' tolerances.
struct Cycle<'a> {
    model: &'a ClosedLoop,
    input: &'a Input,
    tol: &'a Tolerances,
    period_s: f64,
}

/// The Newton step's correction is taken when it moves the body by at most this share of
/// the response's amplitude; its error is of the second order in the step. On 200 Monte
/// Carlo samples × 21 frequencies the Bode it reads is as far from cycles settled to 1e-9
/// as cycles that agree to 1e-4 are (1.2e-3 dB, 1.0e-2°: the integrator's spread at 100
/// steps); 1e-2 would take 8 % off the sweep and put the phases 1.2e-2° off
/// (`tests/closed_loop.rs` holds the presets within 2e-3 dB and 0.02°).
const NEWTON_ACCEPT: f64 = 1e-3;

/// The quasi-static loop's periodic response from one measured cycle (`options.
/// newton_cycle`). The loop has one state, the body y, and the input's period T, so the
/// cycle map `P: y(0) ↦ y(T)` says it all: its fixed point is the periodic response.
/// Along the measured cycle from `y₀` the sensitivity `Φ(t) = ∂y(t)/∂y₀ =
/// exp(∫J dt)` (J = [`QuasiStatic::state_jacobian_per_s`]) is integrated with it, so
/// `P'(y₀) = Φ(T)`, and one Newton step gives the fixed point's offset
/// `δ = (y(T) − y₀)/(1 − Φ(T))`. The periodic cycle is then `y(t) + δ·Φ(t)`, to the
/// second order in δ: its fundamental and peak-to-peak are read from it, and the cycle
/// counts as settled when `|δ|` ≤ [`NEWTON_ACCEPT`] of its amplitude. Otherwise the
/// next cycle starts from `y₀ + δ`, up to `options.max_cycles`; `None` when none was
/// taken (the loop then runs its cycles until two agree, from where this left it;
/// `cycles` counts them all).
fn newton_cycle(
    q: &QuasiStatic,
    at: &Cycle<'_>,
    run: &mut crate::model::closed_loop::LoopRun,
    cycles: &mut u32,
    amplitude_m: f64,
    options: &RunOptions,
) -> Result<Option<BodePoint>, LoopError> {
    let freq_hz = 1.0 / at.period_s;
    let (mut t, mut y, mut log_phi) = (Vec::new(), Vec::new(), Vec::new());
    while *cycles + 1 < options.max_cycles {
        t.clear();
        y.clear();
        log_phi.clear();
        *cycles += 1;
        let y0 = run.body_m();
        let mut last: Option<(f64, f64)> = None;
        let mut integral = 0.0;
        at.model.advance(
            run,
            at.input,
            f64::from(*cycles) * at.period_s,
            at.tol,
            |s: &LoopState| {
                let j = q.state_jacobian_per_s(s);
                if let Some((t0, j0)) = last {
                    integral += 0.5 * (s.t_s - t0) * (j0 + j);
                }
                last = Some((s.t_s, j));
                t.push(s.t_s);
                y.push(s.body_m);
                log_phi.push(integral);
            },
        )?;
        let rho = integral.exp();
        let delta = (run.body_m() - y0) / (1.0 - rho);
        if !delta.is_finite() || rho > 0.999 {
            return Ok(None);
        }
        for (yk, lk) in y.iter_mut().zip(&log_phi) {
            *yk += delta * lk.exp();
        }
        let (amp, phase) = fundamental(&t, &y, freq_hz);
        if delta.abs() <= NEWTON_ACCEPT * amp {
            return Ok(Some(BodePoint::of_cycle(
                freq_hz,
                amplitude_m,
                (amp, phase),
                &y,
                *cycles,
                true,
            )));
        }
        // The next cycle from the Newton step's start (the end of this one moved by
        // Φ(T)·δ), within an amplitude.
        run.shift_body((rho * delta).clamp(-amp, amp));
    }
    Ok(None)
}

/// Errors of a sweep.
#[derive(Debug, thiserror::Error)]
pub enum BodeError {
    /// The cancel flag was raised.
    #[error("cancelled")]
    Cancelled,
    /// A run failed.
    #[error("at {freq_hz} Hz: {cause}")]
    Run {
        /// Frequency.
        freq_hz: f64,
        /// Cause.
        cause: LoopError,
    },
}

/// The Bode sweep over `freqs_hz` at one amplitude, frequencies spread over the cores.
/// `on_point(k, point)` is called as each frequency finishes (any order); phases are
/// unwrapped so that the curve is continuous from the lowest frequency.
///
/// # Errors
/// [`BodeError`].
pub fn bode_sweep(
    model: &ClosedLoop,
    freqs_hz: &[f64],
    amplitude_m: f64,
    options: &RunOptions,
    cancel: &AtomicBool,
    on_point: &(dyn Fn(usize, &BodePoint) + Sync),
) -> Result<Vec<BodePoint>, BodeError> {
    use rayon::prelude::*;
    let points: Result<Vec<BodePoint>, BodeError> = freqs_hz
        .par_iter()
        .enumerate()
        .map(|(k, &f)| {
            if cancel.load(Ordering::Relaxed) {
                return Err(BodeError::Cancelled);
            }
            let p = transferometer_point(model, f, amplitude_m, options)
                .map_err(|cause| BodeError::Run { freq_hz: f, cause })?;
            on_point(k, &p);
            Ok(p)
        })
        .collect();
    let mut points = points?;
    unwrap_phases(&mut points);
    Ok(points)
}

/// Makes consecutive phases differ by less than 180° (starting near 0 at low frequency).
pub fn unwrap_phases(points: &mut [BodePoint]) {
    let mut previous = 0.0;
    for p in points.iter_mut() {
        while p.phase_deg - previous > 180.0 {
            p.phase_deg -= 360.0;
        }
        while p.phase_deg - previous < -180.0 {
            p.phase_deg += 360.0;
        }
        previous = p.phase_deg;
    }
}

/// Small-amplitude response (SPEC §9): output peak-to-peak over input peak-to-peak (%).
///
/// # Errors
/// [`LoopError`].
pub fn small_amplitude_pct(model: &ClosedLoop, pp_m: f64, freq_hz: f64) -> Result<f64, LoopError> {
    Ok(small_amplitude_point(model, pp_m, freq_hz)?.pp_ratio_pct)
}

/// The small-amplitude test's transferometer point (SPEC §9, §18): its `pp_ratio_pct`
/// is the peak-to-peak reading, its `gain_db` the fundamentals' ratio.
///
/// # Errors
/// [`LoopError`].
pub fn small_amplitude_point(
    model: &ClosedLoop,
    pp_m: f64,
    freq_hz: f64,
) -> Result<BodePoint, LoopError> {
    let options = RunOptions {
        settle_cycles: 2,
        ..RunOptions::default()
    };
    transferometer_point(model, freq_hz, pp_m / 2.0, &options)
}

/// Samples of a time response.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeResponse {
    /// States at the accepted integrator steps (thinned to at most `max_samples`).
    pub samples: Vec<LoopState>,
}

/// Simulates `input` from rest for `duration_s`.
///
/// # Errors
/// [`LoopError`].
pub fn time_response(
    model: &ClosedLoop,
    input: &Input,
    duration_s: f64,
    max_samples: usize,
) -> Result<TimeResponse, LoopError> {
    let mut run = model.start();
    let mut samples = Vec::new();
    let tol = Tolerances {
        h_max: duration_s / (max_samples.max(10) as f64),
        ..Tolerances::default()
    };
    model.advance(&mut run, input, duration_s, &tol, |s| samples.push(*s))?;
    if samples.len() > max_samples {
        let stride = samples.len().div_ceil(max_samples);
        samples = samples.into_iter().step_by(stride).collect();
    }
    Ok(TimeResponse { samples })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fundamental_is_exact_on_a_sampled_sine() {
        let f = 2.5;
        let (amp, phase) = (0.37, -1.1);
        let n = 400;
        let cycles = 3.0;
        let t: Vec<f64> = (0..=n)
            .map(|k| cycles / f * f64::from(k) / f64::from(n))
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| amp * (2.0 * PI * f * t + phase).sin() + 0.2)
            .collect();
        let (a, p) = fundamental(&t, &y, f);
        assert!((a - amp).abs() < 1e-12, "{a}");
        assert!((p - phase).abs() < 1e-12, "{p}");
    }

    #[test]
    fn phases_unwrap_continuously() {
        let mut pts: Vec<BodePoint> = [-10.0, -90.0, -170.0, 170.0, 100.0]
            .iter()
            .map(|&phase_deg| BodePoint {
                freq_hz: 1.0,
                gain_db: 0.0,
                phase_deg,
                pp_ratio_pct: 0.0,
                cycles: 1,
                settled: true,
            })
            .collect();
        unwrap_phases(&mut pts);
        let p: Vec<f64> = pts.iter().map(|p| p.phase_deg).collect();
        assert_eq!(p, vec![-10.0, -90.0, -170.0, -190.0, -260.0]);
    }
}
