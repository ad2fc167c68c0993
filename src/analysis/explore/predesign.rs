//! Pre-design (SPEC §10), automated: for the fixed parameters and the targets (seized
//! consumption Q_max, no-load speeds within ±10 % of the band centre), step the slot
//! width by 0.01 mm, with the restriction σ solved so that the seized-spool consumption
//! equals Q_max, until both speeds are in the target band. Generalised to the trapezoid:
//! for a given small base a, step the full-open area S_max instead.

use super::Rejected;
use crate::analysis::progress::{Cancelled, Progress};
use crate::design::Design;
use crate::model::Servo;
use crate::model::restriction::seized_valve_area_m2;

/// Targets of the pre-design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Targets {
    /// Seized-spool consumption to size σ for (m³/s): 4 L/min.
    pub q_max_m3_s: f64,
    /// Lower end of the speed band (m/s): 90 mm/s.
    pub speed_min_m_s: f64,
    /// Upper end (m/s): 130 mm/s.
    pub speed_max_m_s: f64,
    /// Tolerance around the band centre (fraction): 10 %.
    pub tolerance: f64,
    /// The step of buildable restriction diameters (mm; the manufacturing rules',
    /// SPEC §16): the answer's σ is also given rounded to it, with that design's figures.
    pub restriction_step_mm: f64,
}

impl Default for Targets {
    fn default() -> Self {
        Self {
            q_max_m3_s: crate::units::l_min_to_m3_s(4.0),
            speed_min_m_s: 0.090,
            speed_max_m_s: 0.130,
            tolerance: 0.10,
            restriction_step_mm: 0.05,
        }
    }
}

impl Targets {
    /// The band the no-load speeds must fall in (m/s): centre ± tolerance.
    #[must_use]
    pub fn band_m_s(&self) -> (f64, f64) {
        let centre = 0.5 * (self.speed_min_m_s + self.speed_max_m_s);
        (
            centre * (1.0 - self.tolerance),
            centre * (1.0 + self.tolerance),
        )
    }
}

/// One row of the iteration table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreDesignRow {
    /// Slot width a (mm) — the small base of a trapezoid.
    pub width_mm: f64,
    /// Full-open area of all slots (mm²).
    pub full_open_area_mm2: f64,
    /// Restriction diameter for the seized-consumption target (mm); `None` when the valve
    /// alone already stays below Q_max (no restriction needed).
    pub sigma_mm: Option<f64>,
    /// Seized-spool consumption with that σ (m³/s): Q_max unless σ hit its range.
    pub seized_m3_s: f64,
    /// No-load speed in extension (m/s).
    pub speed_extension_m_s: f64,
    /// No-load speed in retraction (m/s).
    pub speed_retraction_m_s: f64,
    /// Both speeds in the band.
    pub in_band: bool,
}

/// The pre-design result.
#[derive(Clone, Debug, PartialEq)]
pub struct PreDesign {
    /// Every step tried.
    pub rows: Vec<PreDesignRow>,
    /// The design of the first step in the band (`None` if none was reached).
    pub design: Option<Design>,
    /// Why the stepping ended without a design in the band (`None` when one was found).
    pub stop: Option<Stop>,
    /// The design with σ rounded to the buildable step, and its figures (SPEC §16):
    /// beside the exact one, whether it still puts both speeds in the band. `None`
    /// without a design, without a restriction, or when its solve failed.
    pub buildable: Option<(Design, PreDesignRow)>,
}

/// Why the pre-design ended without a design in the band: the design space, not the
/// model (a failed solve is a [`PreDesignError::Solve`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Stop {
    /// The next step makes no valve: the stepped value and the validation's words.
    Invalid {
        /// The stepped value (mm or mm²).
        value: f64,
        /// What validation said.
        why: String,
    },
    /// The band lies between two steps: no step puts both speeds in it.
    BandBetweenSteps,
    /// The speeds are above the band from the first step on (the trapezoid only grows).
    AboveBand,
    /// The steps allowed were used up (or the width left 0.1…3 mm).
    StepsExhausted,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Invalid { value, why } => write!(f, "the step to {value} makes no valve: {why}"),
            Self::BandBetweenSteps => f.write_str("the band lies between two steps"),
            Self::AboveBand => f.write_str("the speeds are above the band already"),
            Self::StepsExhausted => f.write_str("the steps allowed were used up"),
        }
    }
}

/// Why the pre-design could not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum PreDesignError {
    /// A cancel was asked for.
    #[error("cancelled")]
    Cancelled,
    /// The model failed to solve a step of a valid design.
    #[error("the model failed at {what} = {value}: {source}")]
    Solve {
        /// The stepped quantity.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The solver's error.
        source: crate::model::bridge::BridgeError,
    },
}

impl From<Cancelled> for PreDesignError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

/// Why one step gave no row.
enum StepError {
    /// The design makes no valve.
    Invalid(crate::design::ValidationErrors),
    /// A solve failed.
    Solve(crate::model::bridge::BridgeError),
}

impl StepError {
    /// The stop (invalid design) or the error (failed solve) of the step at `value`.
    fn into_stop(self, what: &'static str, value: f64) -> Result<Stop, PreDesignError> {
        match self {
            Self::Invalid(e) => Ok(Stop::Invalid {
                value,
                why: e.to_string(),
            }),
            Self::Solve(source) => Err(PreDesignError::Solve {
                what,
                value,
                source,
            }),
        }
    }
}

/// σ (m) for which the seized-spool consumption (SPEC §10) equals `q_max`, given one
/// edge's full-open area per chamber (E20); `None` when even without restriction the
/// consumption is lower.
#[must_use]
pub fn sigma_for_consumption(
    servo: &Servo,
    full_open_areas_m2: [f64; 2],
    q_max_m3_s: f64,
) -> Option<f64> {
    let v = (2.0 * (servo.supply_pa - servo.return_pa).max(0.0) / servo.fluid.density_kg_m3).sqrt();
    let parallel = seized_valve_area_m2(full_open_areas_m2);
    let cq = servo.valve.cq;
    // The restriction's own C_q (its flow test, SPEC §5), when it has one.
    let area = match servo.restriction.map(|r| r.cq) {
        Some(cq_r) if cq_r != cq => {
            // 1/(C_qσ·A_σ)² = (v/Q)² − 1/(C_q·2·S_path)².
            let inv = (v / q_max_m3_s).powi(2) - 1.0 / (cq * parallel).powi(2);
            (inv > 0.0).then(|| 1.0 / (cq_r * inv.sqrt()))
        }
        _ => {
            let s_eq = q_max_m3_s / (cq * v);
            let inv = 1.0 / (s_eq * s_eq) - 1.0 / (parallel * parallel);
            (inv > 0.0).then(|| 1.0 / inv.sqrt())
        }
    };
    area.map(|a| (4.0 * a / std::f64::consts::PI).sqrt())
}

fn no_load_speeds(servo: &Servo) -> Result<(f64, f64), crate::model::bridge::BridgeError> {
    let mut speeds = [0.0; 2];
    for (k, x) in [servo.valve.x_max_m, -servo.valve.x_max_m]
        .into_iter()
        .enumerate()
    {
        let bridge = servo.bridge_at(x);
        let stall = bridge.solve_blocked(None)?;
        speeds[k] = bridge
            .solve_motion(&servo.jack, 0.0, &stall, None)?
            .speed_m_s
            .abs();
    }
    Ok((speeds[0], speeds[1]))
}

/// Sizes the restriction of `d` so that the seized-spool consumption (closed formula,
/// SPEC §10) equals `q_max_m3_s`: σ within its range (SPEC §12; at the range's end the
/// consumption is then not exactly Q_max), or no restriction when the valve alone stays
/// below. Returns σ (m) and the servo with it.
///
/// # Errors
/// The design's validation errors (before or after sizing).
pub(crate) fn size_restriction(
    d: &mut Design,
    q_max_m3_s: f64,
) -> Result<(Option<f64>, Servo), crate::design::ValidationErrors> {
    // Fitted while sizing, so that its own C_q (if any) is the one used.
    d.restriction.enabled = true;
    let servo = d.to_servo()?;
    let areas = servo.valve.full_open_areas_m2();
    let sigma = sigma_for_consumption(&servo, areas, q_max_m3_s);
    let range = crate::design::ranges::DIAMETER_MM;
    let sigma = sigma.map(|s| (s * 1e3).clamp(range.min, range.max) * 1e-3);
    match sigma {
        Some(s) => {
            d.restriction.enabled = true;
            d.restriction.diameter_mm = s * 1e3;
        }
        None => d.restriction.enabled = false,
    }
    Ok((sigma, d.to_servo()?))
}

fn step(design: &Design, targets: &Targets) -> Result<(PreDesignRow, Design), StepError> {
    let mut d = design.clone();
    let (sigma, servo) =
        size_restriction(&mut d, targets.q_max_m3_s).map_err(StepError::Invalid)?;
    let seized = servo.seized_consumption_closed_m3_s();
    let (ext, ret) = no_load_speeds(&servo).map_err(StepError::Solve)?;
    let (lo, hi) = targets.band_m_s();
    let row = PreDesignRow {
        width_mm: d.slot.small_base_mm,
        full_open_area_mm2: d.full_open_area_mm2(),
        sigma_mm: sigma.map(|s| s * 1e3),
        seized_m3_s: seized,
        speed_extension_m_s: ext,
        speed_retraction_m_s: ret,
        in_band: (lo..=hi).contains(&ext) && (lo..=hi).contains(&ret),
    };
    Ok((row, d))
}

/// `design` with its σ rounded to the buildable step, and its figures as a row.
fn buildable(design: &Design, targets: &Targets) -> Option<(Design, PreDesignRow)> {
    if !design.restriction.enabled || targets.restriction_step_mm <= 0.0 {
        return None;
    }
    let rules = crate::analysis::spec::manufacturing::ManufacturingRules {
        restriction_step_mm: targets.restriction_step_mm,
        ..Default::default()
    };
    let mut d = design.clone();
    d.restriction.diameter_mm = rules.buildable_diameter_mm(d.restriction.diameter_mm);
    let servo = d.to_servo().ok()?;
    let (ext, ret) = no_load_speeds(&servo).ok()?;
    let (lo, hi) = targets.band_m_s();
    let row = PreDesignRow {
        width_mm: d.slot.small_base_mm,
        full_open_area_mm2: d.full_open_area_mm2(),
        sigma_mm: Some(d.restriction.diameter_mm),
        seized_m3_s: servo.seized_consumption_closed_m3_s(),
        speed_extension_m_s: ext,
        speed_retraction_m_s: ret,
        in_band: (lo..=hi).contains(&ext) && (lo..=hi).contains(&ret),
    };
    Some((d, row))
}

/// Steps still needed (an estimate for the progress bar): the gap from `value` to the
/// band `(lo, hi)` over the change per step, from the last two steps when there are two,
/// else from `value` being proportional to the stepped quantity `x` (step `dx`).
fn steps_left(value: f64, previous: Option<f64>, (lo, hi): (f64, f64), x: f64, dx: f64) -> usize {
    let gap = if value < lo {
        lo - value
    } else if value > hi {
        value - hi
    } else {
        return 0;
    };
    let per_step = previous.map_or(value * dx / x.max(1e-12), |p| (value - p).abs());
    if per_step > 0.0 && (gap / per_step).is_finite() {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = (gap / per_step).ceil() as usize;
        n.max(1)
    } else {
        1
    }
}

/// Rectangular slot: steps the width from `start_mm` by 0.01 mm (up while the speeds are
/// below the band, down while above) until both are in it, at most `max_steps`.
/// `progress` counts the steps, with the total estimated from the speeds' trend; a cancel
/// stops it before the next step.
///
/// # Errors
/// [`PreDesignError::Cancelled`] when a cancel was asked for; [`PreDesignError::Solve`]
/// when the model fails on a valid step (a step that makes no valve ends the stepping,
/// with its [`Stop`]).
pub fn rectangular(
    design: &Design,
    targets: &Targets,
    start_mm: f64,
    max_steps: usize,
    progress: &Progress,
) -> Result<PreDesign, PreDesignError> {
    let mut rows: Vec<PreDesignRow> = Vec::new();
    let mut width = (start_mm * 100.0).round() / 100.0;
    let (lo, hi) = targets.band_m_s();
    let mut direction = 0.0;
    let mut stop = Stop::StepsExhausted;
    progress.set_total(max_steps.min(2));
    for _ in 0..max_steps {
        progress.check()?;
        let mut d = design.clone();
        d.slot.set_rectangle(width);
        let (row, candidate) = match step(&d, targets) {
            Ok(r) => r,
            Err(e) => {
                stop = e.into_stop("slot width a [mm]", width)?;
                break;
            }
        };
        let mean_of = |r: &PreDesignRow| 0.5 * (r.speed_extension_m_s + r.speed_retraction_m_s);
        let previous = rows.last().map(mean_of);
        rows.push(row);
        progress.set_done(rows.len());
        if row.in_band {
            return Ok(PreDesign {
                rows,
                buildable: buildable(&candidate, targets),
                design: Some(candidate),
                stop: None,
            });
        }
        let mean = mean_of(&row);
        let left = steps_left(mean, previous, (lo, hi), width, 0.01);
        progress.set_total((rows.len() + left).min(max_steps));
        let wanted = if mean < lo {
            1.0
        } else if mean > hi {
            -1.0
        } else if row.speed_extension_m_s.min(row.speed_retraction_m_s) < lo {
            1.0
        } else {
            -1.0
        };
        if direction != 0.0 && wanted != direction {
            // The band lies between two steps: no 0.01 mm width puts both speeds in it.
            stop = Stop::BandBetweenSteps;
            break;
        }
        direction = wanted;
        width = ((width + 0.01 * direction) * 100.0).round() / 100.0;
        if !(0.1..=3.0).contains(&width) {
            break;
        }
    }
    progress.set_total(rows.len());
    Ok(PreDesign {
        rows,
        design: None,
        stop: Some(stop),
        buildable: None,
    })
}

/// Trapezoid with small base `a_mm`: steps S_max by 0.01 mm² from the rectangle `n·a·h`
/// upwards until both speeds are in the band (σ solved at each step). Progress and
/// cancel as [`rectangular`].
///
/// # Errors
/// As [`rectangular`].
pub fn trapezoid(
    design: &Design,
    targets: &Targets,
    a_mm: f64,
    max_steps: usize,
    progress: &Progress,
) -> Result<PreDesign, PreDesignError> {
    let mut rows: Vec<PreDesignRow> = Vec::new();
    let n = f64::from(design.slot.count);
    let h = design.slot.length_mm;
    let mut area = ((n * a_mm * h) * 100.0).ceil() / 100.0;
    let (lo, hi) = targets.band_m_s();
    let mut stop = Stop::StepsExhausted;
    progress.set_total(max_steps.min(2));
    for _ in 0..max_steps {
        progress.check()?;
        let mut d = design.clone();
        d.slot.set_trapezoid_by_area(a_mm, area);
        let (row, candidate) = match step(&d, targets) {
            Ok(r) => r,
            Err(e) => {
                stop = e.into_stop("S_max [mm²]", area)?;
                break;
            }
        };
        let slowest = |r: &PreDesignRow| r.speed_extension_m_s.min(r.speed_retraction_m_s);
        let previous = rows.last().map(slowest);
        rows.push(row);
        progress.set_done(rows.len());
        if row.in_band {
            return Ok(PreDesign {
                rows,
                buildable: buildable(&candidate, targets),
                design: Some(candidate),
                stop: None,
            });
        }
        if slowest(&row) > hi {
            stop = Stop::AboveBand;
            break;
        }
        let left = steps_left(slowest(&row), previous, (lo, hi), area, 0.01);
        progress.set_total((rows.len() + left).min(max_steps));
        area = ((area + 0.01) * 100.0).round() / 100.0;
    }
    progress.set_total(rows.len());
    Ok(PreDesign {
        rows,
        design: None,
        stop: Some(stop),
        buildable: None,
    })
}

/// The trapezoid explorer's optimum: small base a and full-open area S_max minimising the
/// worst |Δv| against the reference, with the no-load speeds inside the speed band and —
/// when a template is given — the Bode diagram inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrapezoidOptimum {
    /// The optimised design.
    pub design: Design,
    /// Small base (mm).
    pub a_mm: f64,
    /// Full-open area (mm²).
    pub s_max_mm2: f64,
    /// Worst |Δv| (mm/s).
    pub worst_dv_mm_s: f64,
    /// No-load speeds (mm/s).
    pub speeds_mm_s: (f64, f64),
    /// Worst Bode gain and phase margins (dB, deg) when checked.
    pub bode_margins: Option<(f64, f64)>,
    /// Name of the Bode template the constraint used (None: no Bode constraint).
    pub template: Option<String>,
    /// All constraints met.
    pub feasible: bool,
    /// Model evaluations.
    pub evaluations: usize,
    /// Points where the model's solve failed on a valid design (rejected like points that
    /// make no valve, but counted: a well-posed search has none).
    pub solve_failures: usize,
}

struct Evaluation {
    objective: f64,
    worst_dv_mm_s: f64,
    speeds_mm_s: (f64, f64),
    bode: Option<(f64, f64)>,
    feasible: bool,
}

fn evaluate_trapezoid(
    design: &Design,
    reference: &crate::analysis::statics::mixability::SpeedReference,
    band_m_s: (f64, f64),
    template: Option<&crate::analysis::dynamics::templates::Template>,
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Evaluation, Rejected> {
    let servo = design.to_servo()?;
    let curves =
        crate::analysis::statics::curves::static_curves(&servo, 201).map_err(Rejected::solve)?;
    let mix = crate::analysis::statics::mixability::mixability(&curves, reference, 0.01);
    let n = curves.len();
    let (ext, ret) = (curves.speed_m_s[n - 1], -curves.speed_m_s[0]);
    let violation = |v: f64| (band_m_s.0 - v).max(0.0) + (v - band_m_s.1).max(0.0);
    let speed_penalty = 1e3 * (violation(ext) + violation(ret));
    let mut objective = 1e3 * mix.max_abs_dv_m_s + 50.0 * speed_penalty;
    let mut bode = None;
    let mut feasible = speed_penalty == 0.0;
    if let Some(t) = template {
        let model = crate::model::closed_loop::ClosedLoop::new(
            &servo,
            crate::model::closed_loop::ModelKind::QuasiStatic,
            crate::model::closed_loop::Dynamics::default(),
        )
        .map_err(Rejected::solve)?;
        let points = crate::analysis::dynamics::bode::bode_sweep(
            &model,
            &crate::analysis::dynamics::bode::default_freqs_hz(),
            crate::analysis::dynamics::bode::DEFAULT_AMPLITUDE_M,
            &crate::analysis::dynamics::bode::RunOptions::default(),
            cancel,
            &|_, _| {},
        )
        .map_err(Rejected::solve)?;
        let c = t.check(&points);
        let gm = c.worst_gain_margin.map_or(0.0, |m| m.0);
        let pm = c.worst_phase_margin.map_or(0.0, |m| m.0);
        objective += 50.0 * ((-gm).max(0.0) * 10.0 + (-pm).max(0.0));
        feasible &= c.pass;
        bode = Some((gm, pm));
    }
    Ok(Evaluation {
        objective,
        worst_dv_mm_s: 1e3 * mix.max_abs_dv_m_s,
        speeds_mm_s: (1e3 * ext, 1e3 * ret),
        bode,
        feasible,
    })
}

/// Optimises the trapezoid (a, S_max) by Nelder–Mead from the design's current values,
/// inside a ∈ [0.1, 3] mm and S_max ∈ [0.1, 6] mm² (and b ≥ 0). `template` adds the Bode
/// constraint (quasi-static model, 21 frequencies per evaluation). `progress` counts the
/// model evaluations out of `max_evaluations` (Nelder–Mead may converge sooner); a cancel
/// stops it within one evaluation (the Bode sweep itself stops on it too).
///
/// # Errors
/// [`OptimizeError::Cancelled`], or [`OptimizeError::Best`] when the best point cannot
/// be evaluated (it makes no valve, or the model failed on it).
pub fn optimize_trapezoid(
    design: &Design,
    reference: &crate::analysis::statics::mixability::SpeedReference,
    band_m_s: (f64, f64),
    template: Option<&crate::analysis::dynamics::templates::Template>,
    max_evaluations: usize,
    progress: &Progress,
) -> Result<TrapezoidOptimum, OptimizeError> {
    let with = |x: &[f64]| {
        let mut d = design.clone();
        d.slot.set_trapezoid_by_area(x[0], x[1]);
        d
    };
    progress.set_total(max_evaluations + 1);
    let mut evaluations = 0;
    let mut solve_failures = 0;
    let (x, _, _) = crate::numerics::nelder_mead(
        |x| {
            if progress.cancelled() {
                // Nothing more is computed: the remaining simplex steps are free.
                return f64::INFINITY;
            }
            evaluations += 1;
            progress.set_done(evaluations);
            match evaluate_trapezoid(&with(x), reference, band_m_s, template, &progress.cancel) {
                Ok(e) => e.objective,
                Err(Rejected::Invalid(_)) => 1e9,
                Err(Rejected::Solve(_)) => {
                    solve_failures += 1;
                    1e9
                }
            }
        },
        &[design.slot.small_base_mm, design.full_open_area_mm2()],
        0.1,
        &[0.1, 0.1],
        &[3.0, 6.0],
        max_evaluations,
        1e-8,
    );
    progress.check()?;
    let best = with(&x);
    let e = evaluate_trapezoid(&best, reference, band_m_s, template, &progress.cancel)?;
    progress.check()?;
    progress.set_done(evaluations + 1);
    progress.set_total(evaluations + 1);
    Ok(TrapezoidOptimum {
        a_mm: x[0],
        s_max_mm2: x[1],
        design: best,
        worst_dv_mm_s: e.worst_dv_mm_s,
        speeds_mm_s: e.speeds_mm_s,
        bode_margins: e.bode,
        template: template.map(|t| t.name.clone()),
        feasible: e.feasible,
        evaluations,
        solve_failures,
    })
}

/// Why the trapezoid optimiser gave no result.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// A cancel was asked for.
    #[error("cancelled")]
    Cancelled,
    /// The best point has no score (why: [`Rejected`]).
    #[error("the optimiser's best point has no score: {0}")]
    Best(#[from] Rejected),
}

impl From<Cancelled> for OptimizeError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

#[cfg(test)]
#[path = "predesign_tests.rs"]
mod tests;
