//! The reachable amplitude–frequency domain of the servo (SPEC §15, E17; the source
//! study's Figure 20): for a sine `y = A·sin(2πft)` of the rod, with the design load and
//! both bodies in the loop, the amplitudes the servo can follow lie below three upper
//! asymptotes (stroke, speed, acceleration) and above the low-amplitude limit of its
//! dead stroke; the hydraulic natural frequency marks where compressibility takes over.

use std::f64::consts::PI;

use crate::analysis::redundancy::{RedundancyError, tandem_of};
use crate::analysis::{AnalysisOptions, analyze};
use crate::design::Design;

/// The asymptotes of the reachable domain of one design (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Reachable {
    /// Position limit `L`, the half stroke (m): `A ≤ L`.
    pub position_limit_m: f64,
    /// Rod speeds at full opening under the rod load, `(v_ext, v_ret)` (m/s; E15, the
    /// tandem with the design's δ).
    pub speeds_m_s: (f64, f64),
    /// Speed limit `v_lim = min(v_ext, |v_ret|)` (m/s): `A ≤ v_lim/(2πf)`.
    pub speed_limit_m_s: f64,
    /// Drive forces at full opening, rod at rest, `(F_d,ext, F_d,ret)` (N): the bodies'
    /// ports-blocked forces less their seals' friction and the load.
    pub drive_forces_n: (f64, f64),
    /// Moving mass `M` (kg).
    pub mass_kg: f64,
    /// Acceleration limit `a_lim = min(F_d,ext, F_d,ret)/M` (m/s²): `A ≤ a_lim/(2πf)²`.
    pub acceleration_limit_m_s2: f64,
    /// Low-amplitude limit `A_min`, half the dead stroke at the lever plus half the lever
    /// backlash (m): `A ≥ A_min`.
    pub low_amplitude_limit_m: f64,
    /// Hydraulic stiffness `k_h = Σ β·(S1²/V1 + S2²/V2)` at mid-stroke (N/m).
    pub hydraulic_stiffness_n_m: f64,
    /// Hydraulic natural frequency `f_h = √(k_h/M)/2π` (Hz).
    pub natural_frequency_hz: f64,
}

impl Reachable {
    /// The largest amplitude at `freq_hz` (m): the least of the three upper asymptotes.
    #[must_use]
    pub fn max_amplitude_m(&self, freq_hz: f64) -> f64 {
        let w = 2.0 * PI * freq_hz;
        self.position_limit_m
            .min(self.speed_limit_m_s / w)
            .min(self.acceleration_limit_m_s2 / (w * w))
    }

    /// Which upper asymptote sets the largest amplitude at `freq_hz`.
    #[must_use]
    pub fn limit_at(&self, freq_hz: f64) -> Limit {
        let w = 2.0 * PI * freq_hz;
        let a = self.max_amplitude_m(freq_hz);
        if a == self.position_limit_m {
            Limit::Stroke
        } else if a == self.speed_limit_m_s / w {
            Limit::Speed
        } else {
            Limit::Acceleration
        }
    }

    /// Whether a rod amplitude `amplitude_m` at `freq_hz` lies inside the domain.
    #[must_use]
    pub fn contains(&self, freq_hz: f64, amplitude_m: f64) -> bool {
        amplitude_m >= self.low_amplitude_limit_m && amplitude_m <= self.max_amplitude_m(freq_hz)
    }
}

/// The upper asymptotes of the domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// `A ≤ L`.
    Stroke,
    /// `A ≤ v_lim/(2πf)`.
    Speed,
    /// `A ≤ a_lim/(2πf)²`.
    Acceleration,
}

impl Limit {
    /// Its name in tables.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Stroke => "stroke",
            Self::Speed => "speed",
            Self::Acceleration => "acceleration",
        }
    }
}

/// The asymptotes of E17 for `design`: both bodies on the rod (E15, `[tandem]`), the
/// `[dynamics]` half stroke, mass, bulk modulus and dead volume, the design load.
///
/// # Errors
/// [`RedundancyError`] when a body is not valid or a solve fails.
pub fn reachable(design: &Design) -> Result<Reachable, RedundancyError> {
    let tandem = tandem_of(design)?;
    let dynamics = design.dynamics_or_default().to_model();
    let x_max = tandem.body1.valve.x_max_m;
    let v_ext = tandem.motion(x_max)?.speed_m_s;
    let v_ret = tandem.motion(-x_max)?.speed_m_s;
    let load_n = tandem.body1.jack.load_n;
    let bodies = [(&tandem.body1, 0.0), (&tandem.body2, tandem.desync_m)];
    let blocked_sum = |x: f64| -> Result<f64, RedundancyError> {
        let mut sum = 0.0;
        for (body, delta) in bodies {
            let xmax = body.valve.x_max_m;
            sum += body.blocked_force_n((x + delta).clamp(-xmax, xmax))?;
        }
        Ok(sum)
    };
    let friction_ext: f64 = bodies.iter().map(|(b, _)| b.jack.friction_ext_n).sum();
    let friction_ret: f64 = bodies.iter().map(|(b, _)| b.jack.friction_ret_n).sum();
    let drive_ext = blocked_sum(x_max)? - friction_ext - load_n;
    let drive_ret = -blocked_sum(-x_max)? - friction_ret + load_n;
    let mass = dynamics.mass_kg;
    let half_stroke = dynamics.stroke_half_m;
    let stiffness: f64 = bodies
        .iter()
        .map(|(b, _)| {
            let (s1, s2) = (b.jack.s1_m2, b.jack.s2_m2);
            let v1 = dynamics.dead_volume_m3 + s1 * half_stroke;
            let v2 = dynamics.dead_volume_m3 + s2 * half_stroke;
            dynamics.bulk_modulus_pa * (s1 * s1 / v1 + s2 * s2 / v2)
        })
        .sum();
    let statics = analyze(&tandem.body1, None, None, &AnalysisOptions::default())?;
    Ok(Reachable {
        position_limit_m: half_stroke,
        speeds_m_s: (v_ext, v_ret),
        speed_limit_m_s: v_ext.min(-v_ret),
        drive_forces_n: (drive_ext, drive_ret),
        mass_kg: mass,
        acceleration_limit_m_s2: drive_ext.min(drive_ret) / mass,
        low_amplitude_limit_m: 0.5
            * (statics.figures.dead_stroke_lever_m + dynamics.lever_backlash_m),
        hydraulic_stiffness_n_m: stiffness,
        natural_frequency_hz: (stiffness / mass).sqrt() / (2.0 * PI),
    })
}

/// One point of the boundary the dynamic model finds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPoint {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// The largest rod amplitude the loop follows there (m): the output amplitude where
    /// the response has fallen 3 dB below its small-signal one, or the half stroke when it
    /// has not within the stroke.
    pub amplitude_m: f64,
    /// The lever amplitude at that point (m).
    pub input_amplitude_m: f64,
    /// Whether the stroke, not the response, ends the search.
    pub stroke_limited: bool,
}

/// Why the dynamic boundary could not be found.
#[derive(Debug, thiserror::Error)]
pub enum BoundaryError {
    /// The design's values make no valve.
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// A transferometer run failed or was cancelled.
    #[error(transparent)]
    Loop(#[from] super::bode::BodeError),
    /// Body 2 is not valid, or the loop's rest could not be solved.
    #[error(transparent)]
    Servo(#[from] RedundancyError),
}

/// The lever amplitude of the small-signal reference (m): the Bode test's 1 mm, above
/// the dead band and below the spool's saturation at every frequency (the error is at
/// most the input, and the spool saturates at `G·x_max`, 2.8 mm on the presets).
pub const BOUNDARY_REFERENCE_AMPLITUDE_M: f64 = 1e-3;
/// Bisection steps on log(amplitude) between the reference and the half stroke: the
/// amplitude to 0.1 % of itself.
const BOUNDARY_BISECTIONS: u32 = 12;

/// The boundary of the reachable domain found by the dynamic model of the whole servo
/// (SPEC §15: both bodies' chambers on the rod with the design's δ, as the asymptotes'
/// bodies in the loop): at each
/// frequency, the lever amplitude where the gain has fallen 3 dB below its value at
/// [`BOUNDARY_REFERENCE_AMPLITUDE_M`] (the spool saturating), by bisection on the
/// logarithm of the amplitude up to the half stroke; the point is the rod's output
/// amplitude there. Frequencies run over the cores; `progress` counts finished ones.
///
/// # Errors
/// [`BoundaryError`]: a design that is not valid, cancel or a failed run.
pub fn dynamic_boundary(
    design: &Design,
    freqs_hz: &[f64],
    cancel: &std::sync::atomic::AtomicBool,
    progress: &std::sync::atomic::AtomicUsize,
) -> Result<Vec<BoundaryPoint>, BoundaryError> {
    use super::bode::{BodeError, RunOptions, transferometer_point};
    use crate::model::closed_loop::ModelKind;
    use rayon::prelude::*;
    use std::sync::atomic::Ordering;
    let run_error = |freq_hz: f64| move |cause| BodeError::Run { freq_hz, cause };
    design.to_servo()?;
    // The whole servo, as the asymptotes: both bodies on the rod with the design's δ.
    let mode = super::modes::ServoMode::Tandem {
        desync_m: crate::units::um_to_m(design.desync_um()),
    };
    let model = super::modes::mode_model(design, mode, ModelKind::Dynamic)?;
    let half_stroke = design.dynamics_or_default().to_model().stroke_half_m;
    let options = RunOptions::default();
    let points: Result<Vec<BoundaryPoint>, BodeError> = freqs_hz
        .par_iter()
        .map(|&f| {
            if cancel.load(Ordering::Relaxed) {
                return Err(BodeError::Cancelled);
            }
            let gain = |a: f64| {
                transferometer_point(&model, f, a, &options)
                    .map(|p| p.gain_db)
                    .map_err(run_error(f))
            };
            let reference = gain(BOUNDARY_REFERENCE_AMPLITUDE_M)?;
            let dropped = |g: f64| g <= reference - 3.0;
            let out = |a: f64, g: f64| a * 10f64.powf(g / 20.0);
            let g_top = gain(half_stroke)?;
            let point = if dropped(g_top) {
                let (mut lo, mut hi) = (BOUNDARY_REFERENCE_AMPLITUDE_M.ln(), half_stroke.ln());
                let mut g_hi = g_top;
                for _ in 0..BOUNDARY_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let g = gain(mid.exp())?;
                    if dropped(g) {
                        (hi, g_hi) = (mid, g);
                    } else {
                        lo = mid;
                    }
                }
                BoundaryPoint {
                    freq_hz: f,
                    amplitude_m: out(hi.exp(), g_hi),
                    input_amplitude_m: hi.exp(),
                    stroke_limited: false,
                }
            } else {
                BoundaryPoint {
                    freq_hz: f,
                    amplitude_m: out(half_stroke, g_top).min(half_stroke),
                    input_amplitude_m: half_stroke,
                    stroke_limited: true,
                }
            };
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(point)
        })
        .collect();
    Ok(points?)
}
