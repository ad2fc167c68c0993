//! Pre-design (SPEC §10), automated: for the fixed parameters and the targets (seized
//! consumption Q_max, no-load speeds within ±10 % of the band centre), step the slot
//! width by 0.01 mm, with the restriction σ solved so that the seized-spool consumption
//! equals Q_max, until both speeds are in the target band. Generalised to the trapezoid:
//! for a given small base a, step the full-open area S_max instead.

use crate::design::Design;
use crate::model::Servo;
use crate::model::restriction::series_area_m2;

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
}

impl Default for Targets {
    fn default() -> Self {
        Self {
            q_max_m3_s: 4.0 / 60_000.0,
            speed_min_m_s: 0.090,
            speed_max_m_s: 0.130,
            tolerance: 0.10,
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
}

/// σ (m) for which the seized-spool consumption (SPEC §10) equals `q_max`, given one
/// edge's full-open area; `None` when even without restriction the consumption is lower.
#[must_use]
pub fn sigma_for_consumption(
    servo: &Servo,
    full_open_area_m2: f64,
    q_max_m3_s: f64,
) -> Option<f64> {
    let v = (2.0 * (servo.supply_pa - servo.return_pa).max(0.0) / servo.fluid.density_kg_m3).sqrt();
    let s_eq = q_max_m3_s / (servo.valve.cq * v);
    let parallel = 2.0 * series_area_m2(&[full_open_area_m2, full_open_area_m2]);
    let inv = 1.0 / (s_eq * s_eq) - 1.0 / (parallel * parallel);
    (inv > 0.0).then(|| {
        let area = 1.0 / inv.sqrt();
        (4.0 * area / std::f64::consts::PI).sqrt()
    })
}

fn no_load_speeds(servo: &Servo) -> Option<(f64, f64)> {
    let mut speeds = [0.0; 2];
    for (k, x) in [servo.valve.x_max_m, -servo.valve.x_max_m]
        .into_iter()
        .enumerate()
    {
        let bridge = servo.bridge_at(x);
        let stall = bridge.solve_blocked(None).ok()?;
        speeds[k] = bridge
            .solve_motion(&servo.jack, 0.0, &stall, None)
            .ok()?
            .speed_m_s
            .abs();
    }
    Some((speeds[0], speeds[1]))
}

fn step(design: &Design, targets: &Targets) -> Option<(PreDesignRow, Design)> {
    let mut d = design.clone();
    let servo = d.to_servo().ok()?;
    let area = servo.valve.slot.full_open_area_m2();
    let sigma = sigma_for_consumption(&servo, area, targets.q_max_m3_s);
    // σ within the restriction's range (SPEC §12); at the range's end the consumption is
    // then not exactly Q_max, which the row shows.
    let range = crate::design::ranges::DIAMETER_MM;
    let sigma = sigma.map(|s| (s * 1e3).clamp(range.min, range.max) * 1e-3);
    match sigma {
        Some(s) => {
            d.restriction.enabled = true;
            d.restriction.diameter_mm = s * 1e3;
        }
        None => d.restriction.enabled = false,
    }
    let servo = d.to_servo().ok()?;
    let seized = crate::model::restriction::seized_consumption_m3_s(
        servo.valve.cq,
        area,
        servo.restriction.map(|r| r.area_m2()),
        servo.supply_pa - servo.return_pa,
        servo.fluid.density_kg_m3,
    );
    let (ext, ret) = no_load_speeds(&servo)?;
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
    Some((row, d))
}

/// Rectangular slot: steps the width from `start_mm` by 0.01 mm (up while the speeds are
/// below the band, down while above) until both are in it, at most `max_steps`.
#[must_use]
pub fn rectangular(
    design: &Design,
    targets: &Targets,
    start_mm: f64,
    max_steps: usize,
) -> PreDesign {
    let mut rows = Vec::new();
    let mut width = (start_mm * 100.0).round() / 100.0;
    let (lo, hi) = targets.band_m_s();
    let mut direction = 0.0;
    for _ in 0..max_steps {
        let mut d = design.clone();
        d.slot.small_base_mm = width;
        d.slot.large_base_mm = Some(width);
        d.slot.full_open_area_mm2 = None;
        let Some((row, candidate)) = step(&d, targets) else {
            break;
        };
        rows.push(row);
        if row.in_band {
            return PreDesign {
                rows,
                design: Some(candidate),
            };
        }
        let mean = 0.5 * (row.speed_extension_m_s + row.speed_retraction_m_s);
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
            break;
        }
        direction = wanted;
        width = ((width + 0.01 * direction) * 100.0).round() / 100.0;
        if !(0.1..=3.0).contains(&width) {
            break;
        }
    }
    PreDesign { rows, design: None }
}

/// Trapezoid with small base `a_mm`: steps S_max by 0.01 mm² from the rectangle `n·a·h`
/// upwards until both speeds are in the band (σ solved at each step).
#[must_use]
pub fn trapezoid(design: &Design, targets: &Targets, a_mm: f64, max_steps: usize) -> PreDesign {
    let mut rows = Vec::new();
    let n = f64::from(design.slot.count);
    let h = design.slot.length_mm;
    let mut area = ((n * a_mm * h) * 100.0).ceil() / 100.0;
    let (_, hi) = targets.band_m_s();
    for _ in 0..max_steps {
        let mut d = design.clone();
        d.slot.small_base_mm = a_mm;
        d.slot.large_base_mm = None;
        d.slot.full_open_area_mm2 = Some(area);
        let Some((row, candidate)) = step(&d, targets) else {
            break;
        };
        rows.push(row);
        if row.in_band {
            return PreDesign {
                rows,
                design: Some(candidate),
            };
        }
        if row.speed_extension_m_s.min(row.speed_retraction_m_s) > hi {
            break;
        }
        area = ((area + 0.01) * 100.0).round() / 100.0;
    }
    PreDesign { rows, design: None }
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
    /// All constraints met.
    pub feasible: bool,
    /// Model evaluations.
    pub evaluations: usize,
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
    reference: &super::mixability::SpeedReference,
    band_m_s: (f64, f64),
    template: Option<&super::templates::Template>,
) -> Option<Evaluation> {
    let servo = design.to_servo().ok()?;
    let curves = super::curves::static_curves(&servo, 201).ok()?;
    let mix = super::mixability::mixability(&curves, reference, 0.01);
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
        .ok()?;
        let points = super::bode::bode_sweep(
            &model,
            &super::bode::default_freqs_hz(),
            super::bode::DEFAULT_AMPLITUDE_M,
            &super::bode::RunOptions::default(),
            &std::sync::atomic::AtomicBool::new(false),
            &|_, _| {},
        )
        .ok()?;
        let c = t.check(&points);
        let gm = c.worst_gain_margin.map_or(0.0, |m| m.0);
        let pm = c.worst_phase_margin.map_or(0.0, |m| m.0);
        objective += 50.0 * ((-gm).max(0.0) * 10.0 + (-pm).max(0.0));
        feasible &= c.pass;
        bode = Some((gm, pm));
    }
    Some(Evaluation {
        objective,
        worst_dv_mm_s: 1e3 * mix.max_abs_dv_m_s,
        speeds_mm_s: (1e3 * ext, 1e3 * ret),
        bode,
        feasible,
    })
}

/// Optimises the trapezoid (a, S_max) by Nelder–Mead from the design's current values,
/// inside a ∈ [0.1, 3] mm and S_max ∈ [0.1, 6] mm² (and b ≥ 0). `template` adds the Bode
/// constraint (quasi-static model, 21 frequencies per evaluation).
#[must_use]
pub fn optimize_trapezoid(
    design: &Design,
    reference: &super::mixability::SpeedReference,
    band_m_s: (f64, f64),
    template: Option<&super::templates::Template>,
    max_evaluations: usize,
) -> Option<TrapezoidOptimum> {
    let with = |x: &[f64]| {
        let mut d = design.clone();
        d.slot.small_base_mm = x[0];
        d.slot.large_base_mm = None;
        d.slot.full_open_area_mm2 = Some(x[1]);
        d
    };
    let mut evaluations = 0;
    let (x, _, _) = super::doe::nelder_mead(
        |x| {
            evaluations += 1;
            evaluate_trapezoid(&with(x), reference, band_m_s, template).map_or(1e9, |e| e.objective)
        },
        &[design.slot.small_base_mm, design.full_open_area_mm2()],
        0.1,
        &[0.1, 0.1],
        &[3.0, 6.0],
        max_evaluations,
        1e-8,
    );
    let best = with(&x);
    let e = evaluate_trapezoid(&best, reference, band_m_s, template)?;
    Some(TrapezoidOptimum {
        a_mm: x[0],
        s_max_mm2: x[1],
        design: best,
        worst_dv_mm_s: e.worst_dv_mm_s,
        speeds_mm_s: e.speeds_mm_s,
        bode_margins: e.bode,
        feasible: e.feasible,
        evaluations,
    })
}
