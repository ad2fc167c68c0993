//! The stability matrix (SPEC §15, the source study's stability tests): the dynamic
//! model of the whole servo (both bodies' chambers on the rod with the design's δ) under
//! every case of `[stability]` (steps and sines, large and small, fast and
//! slow, onto the end stops) and every combination of its anchorage, mass and load
//! factors, each judged once its input has stopped: it **settles** (stays within 2 % of
//! its final value) or holds a **limit cycle** (an oscillation above 1 µm sustained over
//! its last 10 periods), or it **creeps**: no oscillation, but still moving at the end
//! of the watch (the flow at null drawing the rod slowly into the dead band).

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::analysis::AnalysisError;
use crate::analysis::progress::{Cancelled, Progress};
use crate::design::{CaseInput, Design, StabilitySection, StrokeEnd, ValidationErrors};
use crate::model::closed_loop::{
    ClosedLoop, DEFAULT_ANCHORAGE_STIFFNESS_N_M, DynamicTandem, Input, LoopError,
};
use crate::model::integrator::Tolerances;
use crate::units::mm_to_m;

/// The settling band: 2 % of the case's move (SPEC §15), never below [`LIMIT_CYCLE_MIN_M`].
pub const SETTLING_BAND: f64 = 0.02;
/// The smallest oscillation amplitude that counts as a limit cycle (m): 1 µm.
pub const LIMIT_CYCLE_MIN_M: f64 = 1e-6;
/// Periods over which an oscillation must be sustained to count as a limit cycle.
pub const LIMIT_CYCLE_PERIODS: usize = 10;
/// Sustained: the last period's amplitude at least this share of the one 10 periods
/// before (a decaying ring-down is not a limit cycle).
const SUSTAINED_RATIO: f64 = 0.7;
/// The share of the watch at its end over which a settled response must stay in band.
const SETTLED_TAIL: f64 = 0.2;
/// Most step of the integrator (s): 0.2 ms, ≥ 25 samples per period below 200 Hz.
const H_MAX_S: f64 = 2e-4;
/// The longest watch (s): an oscillation too slow for 10 periods in the case's watch
/// is watched on up to this.
pub const MAX_WATCH_S: f64 = 20.0;
/// Points kept of each run's trace for the window.
const TRACE_POINTS: usize = 1500;

/// One condition of the matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    /// Factor on the nominal anchorage.
    pub anchorage_factor: f64,
    /// Anchorage stiffness (N/m).
    pub anchorage_n_m: f64,
    /// Factor on the design's moving mass.
    pub mass_factor: f64,
    /// Moving mass (kg).
    pub mass_kg: f64,
    /// Load as a fraction of one body's reversibility load in extension.
    pub load_fraction: f64,
    /// Load on the rod (N), positive opposes extension.
    pub load_n: f64,
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// Within the band of its final value from `settling_s` after the input stopped on.
    Settles {
        /// Rod position at the end (m).
        final_m: f64,
        /// Time after the input's end until the rod stays in the band (s).
        settling_s: f64,
    },
    /// A sustained oscillation.
    LimitCycle {
        /// Mean half peak-to-peak over the last 10 periods (m).
        amplitude_m: f64,
        /// Frequency (Hz).
        freq_hz: f64,
    },
    /// No sustained oscillation, but still moving near the end of the watch: a creep
    /// into the dead band (the leakage's flow at null), stable.
    Creeps {
        /// Largest distance from the final value over the watch's last fifth (m).
        spread_m: f64,
        /// Mean speed over the watch's last fifth (m/s).
        rate_m_s: f64,
    },
}

impl Verdict {
    /// Its key in the JSON: `settles`, `limit_cycle`, `creeps`.
    #[must_use]
    pub fn key(&self) -> &'static str {
        match self {
            Self::Settles { .. } => "settles",
            Self::LimitCycle { .. } => "limit_cycle",
            Self::Creeps { .. } => "creeps",
        }
    }

    /// `settles`, `limit cycle` or `creeps`.
    #[must_use]
    pub fn label(&self) -> &'static str {
        match self {
            Self::Settles { .. } => "settles",
            Self::LimitCycle { .. } => "limit cycle",
            Self::Creeps { .. } => "creeps",
        }
    }
}

/// One run of the matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseRun {
    /// Index of the case in `[stability] cases`.
    pub case: usize,
    /// The case's name.
    pub name: String,
    /// The condition.
    pub condition: Condition,
    /// When the input stopped changing (s).
    pub input_end_s: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// `(t s, lever m, rod m)`, thinned to at most 1 500 points.
    pub trace: Vec<[f64; 3]>,
}

/// The whole matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityMatrix {
    /// Nominal anchorage stiffness (N/m): the design's, or SPEC §15's 1e8 N/m.
    pub nominal_anchorage_n_m: f64,
    /// The servo's reversibility load in extension (N, both bodies'), the base of the
    /// load fractions.
    pub reversibility_load_n: f64,
    /// Every run, case-major, then anchorage, mass and load.
    pub runs: Vec<CaseRun>,
}

impl StabilityMatrix {
    /// Runs that hold a limit cycle.
    #[must_use]
    pub fn limit_cycles(&self) -> usize {
        self.runs
            .iter()
            .filter(|r| matches!(r.verdict, Verdict::LimitCycle { .. }))
            .count()
    }
}

/// Why the matrix could not be run.
#[derive(Debug, thiserror::Error)]
pub enum StabilityError {
    /// The design's values make no valve.
    #[error(transparent)]
    Invalid(#[from] ValidationErrors),
    /// The static analysis (reversibility load) failed.
    #[error("static analysis: {0}")]
    Statics(#[from] AnalysisError),
    /// Body 2 is not valid.
    #[error(transparent)]
    Servo(#[from] crate::analysis::redundancy::RedundancyError),
    /// A run failed.
    #[error("case \"{case}\": {cause}")]
    Run {
        /// The case's name.
        case: String,
        /// What failed.
        cause: LoopError,
    },
    /// Cancelled.
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
}

/// The number of runs of `section`'s matrix.
#[must_use]
pub fn run_count(section: &StabilitySection) -> usize {
    section.cases.len()
        * section.anchorage_factors.len()
        * section.mass_factors.len()
        * section.load_fractions.len()
}

/// The lever input of a case for a half stroke `half_stroke_m`.
#[must_use]
pub fn case_input(input: &CaseInput, half_stroke_m: f64) -> Input {
    match *input {
        CaseInput::Step {
            amplitude_mm,
            rise_s,
        } => Input::Ramp {
            amplitude_m: mm_to_m(amplitude_mm),
            at_s: 0.0,
            rise_s,
        },
        CaseInput::Sine {
            amplitude_mm,
            freq_hz,
            cycles,
        } => Input::Burst {
            amplitude_m: mm_to_m(amplitude_mm),
            freq_hz,
            cycles,
        },
        CaseInput::Stop { end, beyond_mm } => {
            let sign = match end {
                StrokeEnd::Extension => 1.0,
                StrokeEnd::Retraction => -1.0,
            };
            Input::Ramp {
                amplitude_m: sign * (half_stroke_m + mm_to_m(beyond_mm)),
                at_s: 0.0,
                rise_s: 1e-3,
            }
        }
    }
}

/// Runs the matrix of `design`'s `[stability]` section on the dynamic model of the whole
/// servo (SPEC §15: both bodies' chambers on the rod with the design's δ, the rod's mass,
/// anchorage and end stops, the lever backlash; the load on the rod), the runs over
/// the cores; `progress` counts runs and cancels between them.
///
/// # Errors
/// [`StabilityError`].
pub fn stability_matrix(
    design: &Design,
    progress: &Progress,
) -> Result<StabilityMatrix, StabilityError> {
    let section = design.stability_or_default();
    // `to_servo` validates the design, `[stability]` included.
    design.to_servo()?;
    let tandem = crate::analysis::redundancy::tandem_of(design)?;
    let dynamics = design.dynamics_or_default().to_model();
    let nominal = if dynamics.anchorage_stiffness_n_m.is_finite() {
        dynamics.anchorage_stiffness_n_m
    } else {
        DEFAULT_ANCHORAGE_STIFFNESS_N_M
    };
    // The servo's: both bodies' back-driving loads in extension (the reversibility load
    // plus the opposite seal, SPEC §7). A load case of the matrix, not a verdict: it does
    // not follow the sheet's reading (docs/model.md §18.3).
    let reversibility = [&tandem.body1, &tandem.body2]
        .into_iter()
        .map(|b| {
            Ok(crate::analysis::statics::figures::full_opening(b)?
                .reversibility_load_n
                .0)
        })
        .sum::<Result<f64, AnalysisError>>()?;
    let mut jobs = Vec::new();
    for (case, c) in section.cases.iter().enumerate() {
        for &fa in &section.anchorage_factors {
            for &fm in &section.mass_factors {
                for &fl in &section.load_fractions {
                    let condition = Condition {
                        anchorage_factor: fa,
                        anchorage_n_m: fa * nominal,
                        mass_factor: fm,
                        mass_kg: fm * dynamics.mass_kg,
                        load_fraction: fl,
                        load_n: fl * reversibility,
                    };
                    jobs.push((case, c, condition));
                }
            }
        }
    }
    progress.set_total(jobs.len());
    let runs: Result<Vec<CaseRun>, StabilityError> = jobs
        .par_iter()
        .map(|&(case, c, condition)| {
            progress.check()?;
            // The rod load is body 1's (E15).
            let mut s = tandem;
            s.body1.jack.load_n = condition.load_n;
            let mut d = dynamics;
            d.anchorage_stiffness_n_m = condition.anchorage_n_m;
            d.mass_kg = condition.mass_kg;
            let input = case_input(&c.input, d.stroke_half_m);
            let size_m = mm_to_m(c.input.size_mm(crate::units::m_to_mm(d.stroke_half_m)));
            let run = run_case(&s, d, &input, section.hold_s, size_m).map_err(|cause| {
                StabilityError::Run {
                    case: c.name.clone(),
                    cause,
                }
            })?;
            progress.advance();
            Ok(CaseRun {
                case,
                name: c.name.clone(),
                condition,
                input_end_s: input.end_s(),
                verdict: run.0,
                trace: run.1,
            })
        })
        .collect();
    Ok(StabilityMatrix {
        nominal_anchorage_n_m: nominal,
        reversibility_load_n: reversibility,
        runs: runs?,
    })
}

/// One run: the input, then `hold_s` of watch; the verdict on the watch.
fn run_case(
    servo: &crate::model::Tandem,
    dynamics: crate::model::closed_loop::Dynamics,
    input: &Input,
    hold_s: f64,
    size_m: f64,
) -> Result<(Verdict, Vec<[f64; 3]>), LoopError> {
    let model = ClosedLoop::DynamicTandem(DynamicTandem::new(servo, dynamics)?);
    let mut run = model.start();
    let input_end = input.end_s();
    let end = input_end + hold_s;
    let tol = Tolerances {
        rtol: 1e-4,
        h_max: H_MAX_S,
        ..Tolerances::default()
    };
    let mut samples: Vec<[f64; 3]> = Vec::new();
    let mut watched = hold_s;
    let mut t_end = end;
    let verdict = loop {
        model.advance(&mut run, input, t_end, &tol, |s| {
            samples.push([s.t_s, s.lever_m, s.body_m]);
        })?;
        let watch: Vec<(f64, f64)> = samples
            .iter()
            .filter(|p| p[0] >= input_end)
            .map(|p| (p[0] - input_end, p[2]))
            .collect();
        // An oscillation with too few periods in the watch to tell: watch on until
        // 10 periods fit, up to MAX_WATCH_S.
        match oscillation(&watch) {
            Some(o) if o.periods < LIMIT_CYCLE_PERIODS && watched < MAX_WATCH_S => {
                let more = (LIMIT_CYCLE_PERIODS + 2 - o.periods) as f64 * o.period_s;
                // At least a tenth of the watch, at most what is left of 20 s.
                let more = more.max(0.1 * hold_s).min(MAX_WATCH_S - watched);
                watched += more;
                t_end += more;
            }
            _ => break judge(&watch, size_m, watched),
        }
    };
    let stride = samples.len().div_ceil(TRACE_POINTS).max(1);
    let mut trace: Vec<[f64; 3]> = samples.iter().step_by(stride).copied().collect();
    if let Some(last) = samples.last()
        && trace.last() != Some(last)
    {
        trace.push(*last);
    }
    Ok((verdict, trace))
}

/// The verdict on a watch `(t since the input stopped, rod position)` of length
/// `hold_s` after a move of `size_m`.
#[must_use]
pub fn judge(watch: &[(f64, f64)], size_m: f64, hold_s: f64) -> Verdict {
    let Some(&(_, final_m)) = watch.last() else {
        return Verdict::Creeps {
            spread_m: 0.0,
            rate_m_s: 0.0,
        };
    };
    if let Some((amplitude_m, freq_hz)) = sustained_oscillation(watch) {
        return Verdict::LimitCycle {
            amplitude_m,
            freq_hz,
        };
    }
    let band = (SETTLING_BAND * size_m).max(LIMIT_CYCLE_MIN_M);
    let last_out = watch
        .iter()
        .rev()
        .find(|(_, y)| (y - final_m).abs() > band)
        .map_or(0.0, |&(t, _)| t);
    let tail_from = (1.0 - SETTLED_TAIL) * hold_s;
    if last_out <= tail_from {
        Verdict::Settles {
            final_m,
            settling_s: last_out,
        }
    } else {
        let tail: Vec<&(f64, f64)> = watch.iter().filter(|(t, _)| *t >= tail_from).collect();
        let spread_m = tail
            .iter()
            .map(|(_, y)| (y - final_m).abs())
            .fold(0.0, f64::max);
        let rate_m_s = match (tail.first(), tail.last()) {
            (Some(a), Some(b)) if b.0 > a.0 => (b.1 - a.1) / (b.0 - a.0),
            _ => 0.0,
        };
        Verdict::Creeps { spread_m, rate_m_s }
    }
}

/// The periods of an oscillation in a watch: between upward crossings of the mean of the
/// watch's second half (with a 0.1 µm hysteresis), those above [`LIMIT_CYCLE_MIN_M`].
struct Oscillation {
    /// Periods above 1 µm, counted back from the last.
    periods: usize,
    /// Mean period of those (s).
    period_s: f64,
    /// Their half peak-to-peak amplitudes, oldest first (m).
    amplitudes_m: Vec<f64>,
}

/// The oscillation at the end of `watch`, if its last two periods exceed 1 µm.
fn oscillation(watch: &[(f64, f64)]) -> Option<Oscillation> {
    let half = &watch[watch.len() / 2..];
    let mean = half.iter().map(|(_, y)| y).sum::<f64>() / half.len().max(1) as f64;
    let hysteresis = 0.1e-6;
    let mut crossings: Vec<usize> = Vec::new();
    let mut below = false;
    for (k, &(_, y)) in watch.iter().enumerate() {
        if y < mean - hysteresis {
            below = true;
        } else if below && y >= mean {
            below = false;
            crossings.push(k);
        }
    }
    let amplitude = |a: usize, b: usize| {
        let (lo, hi) = watch[a..=b]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, y)| {
                (lo.min(y), hi.max(y))
            });
        0.5 * (hi - lo)
    };
    // Periods above 1 µm, counted back from the last.
    let mut amplitudes_m: Vec<f64> = crossings
        .windows(2)
        .rev()
        .map(|w| amplitude(w[0], w[1]))
        .take_while(|&a| a > LIMIT_CYCLE_MIN_M)
        .collect();
    if amplitudes_m.len() < 2 {
        return None;
    }
    amplitudes_m.reverse();
    let periods = amplitudes_m.len();
    // The mean period over the last 10 (all of them when fewer).
    let counted = periods.min(LIMIT_CYCLE_PERIODS);
    let last = crossings[crossings.len() - 1];
    let first = crossings[crossings.len() - 1 - counted];
    Some(Oscillation {
        periods,
        period_s: (watch[last].0 - watch[first].0) / counted as f64,
        amplitudes_m,
    })
}

/// A sustained oscillation of the watch: (amplitude m, frequency Hz) when its last
/// [`LIMIT_CYCLE_PERIODS`] periods each exceed [`LIMIT_CYCLE_MIN_M`] and do not decay.
fn sustained_oscillation(watch: &[(f64, f64)]) -> Option<(f64, f64)> {
    let o = oscillation(watch)?;
    if o.periods < LIMIT_CYCLE_PERIODS {
        return None;
    }
    let last = &o.amplitudes_m[o.periods - LIMIT_CYCLE_PERIODS..];
    if last[LIMIT_CYCLE_PERIODS - 1] < SUSTAINED_RATIO * last[0] {
        return None;
    }
    let amplitude = last.iter().sum::<f64>() / LIMIT_CYCLE_PERIODS as f64;
    Some((amplitude, 1.0 / o.period_s))
}

/// The undamped natural frequency of the rod on the anchorage in series with the
/// chambers at mid-stroke (Hz): `k = k_a·k_h/(k_a + k_h)`, for the table's reader.
#[must_use]
pub fn series_natural_frequency_hz(hydraulic_n_m: f64, anchorage_n_m: f64, mass_kg: f64) -> f64 {
    let k = anchorage_n_m * hydraulic_n_m / (anchorage_n_m + hydraulic_n_m);
    (k / mass_kg).sqrt() / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64, hold_s: f64) -> Vec<(f64, f64)> {
        (0..=20_000)
            .map(|k| {
                let t = hold_s * f64::from(k) / 20_000.0;
                (t, f(t))
            })
            .collect()
    }

    #[test]
    fn a_sustained_sine_is_a_limit_cycle_of_its_amplitude_and_frequency() {
        let w = sampled(|t| 1e-3 + 20e-6 * (2.0 * PI * 12.5 * t).sin(), 2.0);
        let Verdict::LimitCycle {
            amplitude_m,
            freq_hz,
        } = judge(&w, 1e-3, 2.0)
        else {
            panic!("{:?}", judge(&w, 1e-3, 2.0));
        };
        assert!((amplitude_m - 20e-6).abs() < 0.2e-6, "{amplitude_m}");
        assert!((freq_hz - 12.5).abs() < 0.05, "{freq_hz}");
    }

    #[test]
    fn a_decaying_ring_settles_and_a_sub_micron_ripple_is_no_limit_cycle() {
        let ring = sampled(
            |t| 5e-3 + 1e-4 * (-8.0 * t).exp() * (2.0 * PI * 10.0 * t).sin(),
            2.0,
        );
        assert!(matches!(judge(&ring, 5e-3, 2.0), Verdict::Settles { .. }));
        let ripple = sampled(|t| 5e-3 + 0.5e-6 * (2.0 * PI * 30.0 * t).sin(), 2.0);
        assert!(matches!(judge(&ripple, 5e-3, 2.0), Verdict::Settles { .. }));
    }

    #[test]
    fn a_creep_to_the_end_creeps_at_its_rate() {
        let creep = sampled(|t| 1e-3 * t, 2.0);
        let Verdict::Creeps { spread_m, rate_m_s } = judge(&creep, 1e-3, 2.0) else {
            panic!();
        };
        assert!((spread_m - 0.4e-3).abs() < 1e-9, "{spread_m}");
        assert!((rate_m_s - 1e-3).abs() < 1e-9, "{rate_m_s}");
    }
}
