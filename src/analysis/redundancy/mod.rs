//! Redundancy (SPEC §13): the tandem servo's speed gain, desynchronisation and force
//! fighting, a lost circuit, the main spool seized in its back-up spool, and the
//! seized-spool consumption as the source study measured it (cases 3 and 4).

use crate::analysis::spec::readings::ReversibilityLoads;
use crate::analysis::statics::curves::CurveSet;
use crate::analysis::statics::curves::{self, AnalysisError, LoadSpeed, opening_grid};
use crate::analysis::statics::figures::{self, FigureOptions};
use crate::design::Design;
use crate::model::bridge::BridgeError;
use crate::model::{FightPoint, MotionRegime, Servo, Tandem, TandemMotion};

/// Grid sizes of the redundancy curves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedundancyOptions {
    /// Openings over ±x_max of the tandem and degraded speed gains.
    pub points: usize,
    /// Desynchronisation values of the fight-force curve over ±100 µm.
    pub desync_points: usize,
    /// Loads of the one-body-lost load/speed diagram.
    pub load_points: usize,
    /// Main spool seized at `X_s` (m) in its back-up spool; `None`: `+x_max`.
    pub seized_at_m: Option<f64>,
    /// The rod load in extension at which each body driving alone is timed for the
    /// servo-level speed ratio (N, SPEC §15): the sheet's `one_body_max_load_dan`.
    pub one_body_max_load_n: f64,
}

impl Default for RedundancyOptions {
    fn default() -> Self {
        Self {
            points: 101,
            desync_points: 21,
            load_points: 41,
            seized_at_m: None,
            one_body_max_load_n: crate::units::dan_to_n(
                crate::analysis::SpecLimits::default().one_body_max_load_dan,
            ),
        }
    }
}

/// Half range of the fight-force curve, ±100 µm (m).
pub const DESYNC_RANGE_M: f64 = 100e-6;

/// One circuit lost: the other body drives the rod against both bodies' seals.
#[derive(Clone, Debug, PartialEq)]
pub struct LostCircuit {
    /// The driving body's static curves on the grid (its speed gain against both bodies'
    /// seals).
    pub curves: CurveSet,
    /// No-load speeds at full opening, extension and retraction (m/s, both ≥ 0).
    pub no_load_speed_m_s: (f64, f64),
    /// Reversibility loads of the driving body, extension and retraction (N; the
    /// back-driving reading).
    pub reversibility_load_n: (f64, f64),
    /// Its reversibility loads in every reading (SPEC §18): its hydraulic force and
    /// both bodies' seals.
    pub reversibility: ReversibilityLoads,
    /// Load/speed diagram at full opening.
    pub load_speed: LoadSpeed,
}

/// The main spool seized in its back-up spool: the lever moves both spools together.
#[derive(Clone, Debug, PartialEq)]
pub struct SeizedSpool {
    /// Where the main spool is seized, `X_s` (m).
    pub seized_at_m: f64,
    /// Main-spool positions of the curves (m), ±x_max.
    pub main_spool_m: Vec<f64>,
    /// Back-up spool displacement `Y = clamp(X_main − X_s, ±Y_max)` (m).
    pub backup_m: Vec<f64>,
    /// The degraded static curves against the main-spool position (flow, pressures,
    /// leakage, speed gain).
    pub curves: CurveSet,
    /// Where the servo is stalled (within the seals' friction).
    pub stalled: Vec<bool>,
    /// Speeds at `X_main = +x_max` and `−x_max` (m/s, signed).
    pub no_load_speed_m_s: (f64, f64),
    /// Pilot force at the spool, `preload + rate·|Y|` at full opening (N).
    pub pilot_force_spool_n: f64,
    /// The same at the lever (N): divided by the lever ratio.
    pub pilot_force_lever_n: f64,
    /// The loop has a null: the speed changes sign over the stroke. Without one the
    /// servo can only run one way — a design finding, not an error.
    pub null_exists: bool,
}

/// Seized-spool consumption as measured in the source study (valve bench, ports
/// blocked, through the restriction), and the closed formula beside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeizedConsumption {
    /// Case 3: lever centred, `X_main = 0`, `Y = −X_s` (m³/s).
    pub case3_m3_s: f64,
    /// Case 4: lever at the opposite extreme, `X_main = −x_max`, `Y = −x_max − X_s` (m³/s).
    pub case4_m3_s: f64,
    /// Their mean, the spec item when the design has a back-up stage (m³/s).
    pub mean_m3_s: f64,
    /// The closed formula of SPEC §10, the simplified estimate (m³/s).
    pub simplified_m3_s: f64,
}

/// The redundancy figures of the specification sheet (SPEC §13): what the sheet's items
/// need, without the curves — [`Redundancy::figures`] of the whole analysis, or
/// [`redundancy_figures`] alone (per Monte Carlo sample).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedundancyFigures {
    /// Desynchronisation at the lever (m), when both bodies have a zero-force opening.
    pub desync_lever_m: Option<f64>,
    /// Reversibility loads in every reading with body 1 lost (body 2 drives against
    /// both bodies' seals) and with body 2 lost.
    pub lost_reversibility: [ReversibilityLoads; 2],
    /// Seized consumption, cases 3 and 4.
    pub seized_consumption: SeizedConsumption,
    /// The design has no `[backup]`: the seized modes use the SPEC §13 defaults.
    pub backup_assumed: bool,
    /// The body driving alone when body 1 is lost (body 2) and when body 2 is lost (body
    /// 1), against both bodies' seals, at full opening in extension: its speed with no
    /// load and under the maximum load (SPEC §15).
    pub lost_loaded: [LoadedSpeed; 2],
    /// Body 1's piston area S1 (m²): the pump budget's speed per flow.
    pub s1_m2: f64,
    /// The spring box's force at the spool with the back-up spool at full stroke (N):
    /// the pilot load the end stops carry (SPEC §15).
    pub pilot_force_spool_n: f64,
}

/// Everything the redundancy analysis says about one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Redundancy {
    /// Body 1's spool openings of the curves (m), ±x_max.
    pub opening_m: Vec<f64>,
    /// The same in % of x_max.
    pub opening_pct: Vec<f64>,
    /// Desynchronisation at the spool `δ` of the design (m).
    pub desync_m: f64,
    /// Tandem speed gain (both bodies, E15) on the grid (m/s).
    pub tandem_speed_m_s: Vec<f64>,
    /// The tandem's motion at each opening (both bodies' pressures and forces).
    pub tandem_motion: Vec<TandemMotion>,
    /// One body's speed gain (the design alone) on the grid, for comparison (m/s).
    pub single_speed_m_s: Vec<f64>,
    /// Tandem no-load speeds, extension and retraction (m/s, both ≥ 0).
    pub no_load_speed_m_s: (f64, f64),
    /// Desynchronisation at the lever `G·|x_F0,1 − (x_F0,2 − δ)|` (m), when both bodies
    /// have a zero-force opening.
    pub desync_lever_m: Option<f64>,
    /// The fight at the design's δ (rod at rest, no motion).
    pub fight: Option<FightPoint>,
    /// Fight force against δ over ±100 µm: (δ m, (F1 − F2)/2 N).
    pub fight_curve: Vec<(f64, f64)>,
    /// Body 1 lost (body 2 drives), body 2 lost (body 1 drives).
    pub lost: [LostCircuit; 2],
    /// The main spool seized (the design's back-up stage, or the SPEC defaults).
    pub seized: SeizedSpool,
    /// Seized consumption, cases 3 and 4.
    pub seized_consumption: SeizedConsumption,
    /// The design has no `[backup]`: the seized modes use the SPEC §13 defaults.
    pub backup_assumed: bool,
    /// The bodies driving alone, [`RedundancyFigures::lost_loaded`].
    pub lost_loaded: [LoadedSpeed; 2],
    /// The spring box at full back-up stroke (N), [`RedundancyFigures::pilot_force_spool_n`].
    pub pilot_force_full_stroke_n: f64,
    /// Body 1's S1 (m²).
    pub s1_m2: f64,
}

/// A body driving alone at full opening in extension: its speed with no load and under
/// `load_n` (m/s; ≤ 0 when the load holds it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadedSpeed {
    /// The load (N), positive opposes extension.
    pub load_n: f64,
    /// Speed with no load (m/s).
    pub no_load_m_s: f64,
    /// Speed under the load (m/s).
    pub loaded_m_s: f64,
}

/// `driver` moving the rod alone against both bodies' seals (`lost`'s too), whose
/// no-load extension speed is `no_load_m_s` (its full-opening figures): its
/// [`LoadedSpeed`] under `load_n`.
fn loaded_speed(
    driver: &Servo,
    lost: &Servo,
    no_load_m_s: f64,
    load_n: f64,
) -> Result<LoadedSpeed, AnalysisError> {
    let alone = Servo::driving_alone(driver, lost);
    Ok(LoadedSpeed {
        load_n,
        no_load_m_s,
        loaded_m_s: figures::extension_speed_at_load(&alone, load_n)?,
    })
}

/// The spring box's force with the back-up spool at full stroke (N).
fn pilot_force_full_stroke_n(with_backup: &Servo) -> f64 {
    with_backup
        .backup
        .map_or(0.0, |b| b.spring_force_n(b.stroke_m()))
}

/// Why the redundancy analysis failed.
#[derive(Debug, thiserror::Error)]
pub enum RedundancyError {
    /// The design (or body 2) is not valid.
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// A solve failed.
    #[error(transparent)]
    Solve(#[from] BridgeError),
    /// A static curve failed.
    #[error(transparent)]
    Curves(#[from] AnalysisError),
    /// The seized position lies beyond the stroke.
    #[error("seized position X_s = {value_mm} mm: must be in −{x_max_mm}…{x_max_mm} mm (±x_max)")]
    SeizedOutOfRange {
        /// The value given (mm).
        value_mm: f64,
        /// The stroke x_max (mm).
        x_max_mm: f64,
    },
}

/// The tandem of a design: body 1, body 2 (`[tandem.body2]`), δ.
///
/// # Errors
/// The validation errors of either body.
pub fn tandem_of(design: &Design) -> Result<Tandem, crate::design::ValidationErrors> {
    Ok(Tandem {
        body1: design.to_servo()?,
        body2: design.body2().to_servo()?,
        desync_m: crate::units::um_to_m(design.desync_um()),
    })
}

/// One circuit lost: `driver` moves the rod alone against both bodies' seals.
///
/// # Errors
/// [`AnalysisError`] if a solve fails.
pub fn lost_circuit(
    driver: &Servo,
    lost: &Servo,
    points: usize,
    load_points: usize,
) -> Result<LostCircuit, AnalysisError> {
    let alone = Servo::driving_alone(driver, lost);
    let c = curves::static_curves(&alone, points)?;
    let f = figures::figures(&alone, &c, &FigureOptions::default())?;
    let no_load = (
        f.no_load_speed_extension_m_s,
        f.no_load_speed_retraction_m_s,
    );
    Ok(LostCircuit {
        curves: c,
        no_load_speed_m_s: no_load,
        reversibility_load_n: (
            f.reversibility_load_extension_n,
            f.reversibility_load_retraction_n,
        ),
        reversibility: f.reversibility,
        load_speed: curves::load_speed(&alone, load_points)?,
    })
}

/// The main spool seized at `X_s` in the back-up spool of `servo` (which must have one):
/// the degraded curves over `X_main` ∈ ±x_max with `Y = clamp(X_main − X_s, ±Y_max)`.
///
/// # Errors
/// [`AnalysisError`] if a solve fails.
pub fn seized_spool(
    servo: &Servo,
    seized_at_m: f64,
    points: usize,
) -> Result<SeizedSpool, AnalysisError> {
    let backup = servo.backup.unwrap_or_else(|| {
        debug_assert!(false, "seized_spool needs a back-up stage");
        crate::model::BackupStage {
            valve: servo.valve,
            spring_preload_n: 0.0,
            spring_rate_n_m: 0.0,
        }
    });
    let y_max = backup.stroke_m();
    let y_of = |x: f64| (x - seized_at_m).clamp(-y_max, y_max);
    let main_spool_m = opening_grid(servo.valve.x_max_m, points);
    let curves = curves::curves_with(servo, main_spool_m.clone(), |x| {
        servo.two_stage_bridge_at(x, y_of(x))
    })?;
    let backup_m: Vec<f64> = main_spool_m.iter().map(|&x| y_of(x)).collect();
    let stalled = curves
        .regime
        .iter()
        .map(|r| matches!(r, MotionRegime::Stalled | MotionRegime::Locked))
        .collect();
    let v = &curves.speed_m_s;
    let n = v.len();
    let y_full = backup_m
        .iter()
        .fold(0.0f64, |m, y| if y.abs() > m.abs() { *y } else { m });
    let pilot = backup.spring_force_n(y_full);
    let null_exists = v.iter().any(|v| *v > 0.0) && v.iter().any(|v| *v < 0.0);
    Ok(SeizedSpool {
        seized_at_m,
        no_load_speed_m_s: (v[n - 1], v[0]),
        main_spool_m,
        backup_m,
        stalled,
        curves,
        pilot_force_spool_n: pilot,
        pilot_force_lever_n: pilot / servo.lever_ratio,
        null_exists,
    })
}

/// Seized consumption, cases 3 and 4 (ports blocked, through the restriction), and the
/// closed formula.
///
/// # Errors
/// [`BridgeError`] if a blocked solve fails.
pub fn seized_consumption(
    servo: &Servo,
    seized_at_m: f64,
) -> Result<SeizedConsumption, BridgeError> {
    let y_max = servo.backup.map_or(f64::INFINITY, |b| b.stroke_m());
    let x_max = servo.valve.x_max_m;
    let flow = |x_main: f64, y: f64| -> Result<f64, BridgeError> {
        let b = servo
            .two_stage_bridge_at(x_main, y.clamp(-y_max, y_max))
            .solve_blocked(None)?;
        Ok(b.leakage_m3_s())
    };
    let case3 = flow(0.0, -seized_at_m)?;
    let case4 = flow(-x_max, -x_max - seized_at_m)?;
    Ok(SeizedConsumption {
        case3_m3_s: case3,
        case4_m3_s: case4,
        mean_m3_s: 0.5 * (case3 + case4),
        simplified_m3_s: servo.seized_consumption_closed_m3_s(),
    })
}

impl Redundancy {
    /// The figures of the specification sheet.
    #[must_use]
    pub fn figures(&self) -> RedundancyFigures {
        RedundancyFigures {
            desync_lever_m: self.desync_lever_m,
            lost_reversibility: [self.lost[0].reversibility, self.lost[1].reversibility],
            seized_consumption: self.seized_consumption,
            backup_assumed: self.backup_assumed,
            lost_loaded: self.lost_loaded,
            s1_m2: self.s1_m2,
            pilot_force_spool_n: self.pilot_force_full_stroke_n,
        }
    }
}

/// The main spool's seized position `X_s` (`None`: `+x_max`), checked against the stroke.
pub(crate) fn seized_position(
    x_max: f64,
    seized_at_m: Option<f64>,
) -> Result<f64, RedundancyError> {
    let seized_at = seized_at_m.unwrap_or(x_max);
    if seized_at.is_nan() || seized_at.abs() > x_max * (1.0 + 1e-12) {
        return Err(RedundancyError::SeizedOutOfRange {
            value_mm: crate::units::m_to_mm(seized_at),
            x_max_mm: crate::units::m_to_mm(x_max),
        });
    }
    Ok(seized_at)
}

/// The redundancy figures of the sheet alone, without the curves (the same solves as
/// [`redundancy`]: equal to its [`Redundancy::figures`]); what a Monte Carlo sample needs.
///
/// # Errors
/// [`RedundancyError`].
pub fn redundancy_figures(
    design: &Design,
    seized_at_m: Option<f64>,
    one_body_max_load_n: f64,
) -> Result<RedundancyFigures, RedundancyError> {
    let tandem = tandem_of(design)?;
    let with_backup = design.with_backup_or_default().to_servo()?;
    let seized_at = seized_position(tandem.body1.valve.x_max_m, seized_at_m)?;
    let full =
        |driver: &Servo, lost: &Servo| figures::full_opening(&Servo::driving_alone(driver, lost));
    let lost_full = [
        full(&tandem.body2, &tandem.body1)?,
        full(&tandem.body1, &tandem.body2)?,
    ];
    Ok(RedundancyFigures {
        desync_lever_m: tandem.desync_at_lever_m()?,
        lost_reversibility: [lost_full[0].reversibility, lost_full[1].reversibility],
        seized_consumption: seized_consumption(&with_backup, seized_at)?,
        backup_assumed: design.backup.is_none(),
        lost_loaded: [
            loaded_speed(
                &tandem.body2,
                &tandem.body1,
                lost_full[0].no_load_speed_extension_m_s,
                one_body_max_load_n,
            )?,
            loaded_speed(
                &tandem.body1,
                &tandem.body2,
                lost_full[1].no_load_speed_extension_m_s,
                one_body_max_load_n,
            )?,
        ],
        s1_m2: tandem.body1.jack.s1_m2,
        pilot_force_spool_n: pilot_force_full_stroke_n(&with_backup),
    })
}

/// The whole redundancy analysis of a design.
///
/// # Errors
/// [`RedundancyError`].
pub fn redundancy(
    design: &Design,
    options: &RedundancyOptions,
) -> Result<Redundancy, RedundancyError> {
    let tandem = tandem_of(design)?;
    let grid = opening_grid(tandem.body1.valve.x_max_m, options.points);
    let x_max = tandem.body1.valve.x_max_m;
    let opening_pct: Vec<f64> = grid.iter().map(|x| 100.0 * x / x_max).collect();
    let tandem_motion = grid
        .iter()
        .map(|&x| tandem.motion(x))
        .collect::<Result<Vec<_>, _>>()?;
    let tandem_speed_m_s: Vec<f64> = tandem_motion.iter().map(|m| m.speed_m_s).collect();
    let single_speed_m_s = curves::curves_at(&tandem.body1, grid.clone())?.speed_m_s;
    let n = tandem_speed_m_s.len();
    let fight_curve = (0..options.desync_points.max(2))
        .map(|k| {
            let delta = -DESYNC_RANGE_M
                + 2.0 * DESYNC_RANGE_M * k as f64 / (options.desync_points.max(2) - 1) as f64;
            let t = Tandem {
                desync_m: delta,
                ..tandem
            };
            Ok((delta, t.fight()?.map_or(f64::NAN, |f| f.fight_n)))
        })
        .collect::<Result<Vec<_>, BridgeError>>()?;
    let with_backup = design.with_backup_or_default().to_servo()?;
    let seized_at = seized_position(x_max, options.seized_at_m)?;
    let lost = [
        lost_circuit(
            &tandem.body2,
            &tandem.body1,
            options.points,
            options.load_points,
        )?,
        lost_circuit(
            &tandem.body1,
            &tandem.body2,
            options.points,
            options.load_points,
        )?,
    ];
    let lost_loaded = [
        loaded_speed(
            &tandem.body2,
            &tandem.body1,
            lost[0].no_load_speed_m_s.0,
            options.one_body_max_load_n,
        )?,
        loaded_speed(
            &tandem.body1,
            &tandem.body2,
            lost[1].no_load_speed_m_s.0,
            options.one_body_max_load_n,
        )?,
    ];
    Ok(Redundancy {
        opening_m: grid,
        opening_pct,
        desync_m: tandem.desync_m,
        no_load_speed_m_s: (tandem_speed_m_s[n - 1], -tandem_speed_m_s[0]),
        tandem_speed_m_s,
        tandem_motion,
        single_speed_m_s,
        desync_lever_m: tandem.desync_at_lever_m()?,
        fight: tandem.fight()?,
        fight_curve,
        lost,
        seized: seized_spool(&with_backup, seized_at, options.points)?,
        seized_consumption: seized_consumption(&with_backup, seized_at)?,
        backup_assumed: design.backup.is_none(),
        lost_loaded,
        pilot_force_full_stroke_n: pilot_force_full_stroke_n(&with_backup),
        s1_m2: tandem.body1.jack.s1_m2,
    })
}
