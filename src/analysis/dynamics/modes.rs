//! The closed loop of the whole servo in each mode of §13 (SPEC §15), with either model:
//! both bodies on the rod with body 2 at `X + δ` (E15), one circuit lost (the other body
//! drives against both bodies' seals), or the main spool seized at `X_s`. The quasi-static
//! loop `dy/dt = v(X)` runs on the mode's rod speed gain; the dynamic loop has both
//! bodies' chambers on the rod in tandem ([`DynamicTandem`]), the driver's alone when a
//! circuit is lost, the seized valve's bridge when the spool is seized. The rod load is
//! body 1's `jack.load_n`, shared by the bodies as in E15; the rod's mass, spring,
//! anchorage and stops are the design's `[dynamics]`.

use crate::analysis::redundancy::{RedundancyError, seized_position, seized_spool, tandem_of};
use crate::design::Design;
use crate::model::Servo;
use crate::model::closed_loop::{
    ClosedLoop, Dynamic, DynamicTandem, Dynamics, ModelKind, QuasiStatic,
};

/// Openings of a mode's speed-gain table: the quasi-static loop's 801 of
/// `ClosedLoop::new`.
pub const MODE_TABLE_POINTS: usize = 801;

/// The servo mode a closed loop runs in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ServoMode {
    /// Both bodies drive the rod, body 2's valve at `X + δ` (E15).
    Tandem {
        /// Desynchronisation at the spool δ (m).
        desync_m: f64,
    },
    /// Body 1's circuit lost: body 2 drives against both bodies' seals.
    Body1Lost,
    /// Body 2's circuit lost: body 1 drives.
    Body2Lost,
    /// The main spool seized in its back-up spool at `X_s` (the design's back-up stage,
    /// or the default one).
    Seized {
        /// Where the main spool is seized, `X_s` (m); `None`: `+x_max`.
        at_m: Option<f64>,
    },
}

impl ServoMode {
    /// Its key, as the command line and the JSON name it.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::Tandem { .. } => "tandem",
            Self::Body1Lost => "body1-lost",
            Self::Body2Lost => "body2-lost",
            Self::Seized { .. } => "seized",
        }
    }

    /// What it is, for a verdict line: the mode and its parameter.
    #[must_use]
    pub fn describe(self) -> String {
        match self {
            Self::Tandem { desync_m } => {
                format!(
                    "both bodies, δ = {} µm",
                    crate::units::format_sig(desync_m * 1e6, 3)
                )
            }
            Self::Body1Lost => "body 1's circuit lost".to_string(),
            Self::Body2Lost => "body 2's circuit lost".to_string(),
            Self::Seized { at_m } => match at_m {
                Some(x) => format!(
                    "main spool seized at {} mm",
                    crate::units::format_sig(x * 1e3, 3)
                ),
                None => "main spool seized at +x_max".to_string(),
            },
        }
    }
}

/// The quasi-static loop of `design` in `mode`: its rod speed gain tabulated on
/// [`MODE_TABLE_POINTS`] openings of body 1's valve over ±x_max (the grid of
/// `QuasiStatic::new`), body 1's lever ratio and the design's lever backlash.
///
/// # Errors
/// [`RedundancyError`]: a body that is not valid, a seized position beyond the stroke, a
/// failed solve.
pub fn mode_loop(design: &Design, mode: ServoMode) -> Result<QuasiStatic, RedundancyError> {
    let backlash_m = design.dynamics_or_default().to_model().lever_backlash_m;
    Ok(mode_table(design, mode)?.with_backlash(backlash_m))
}

/// The closed loop of `design` in `mode` with the model `kind`: the quasi-static loop of
/// [`mode_loop`], or the dynamic loop with the design's `[dynamics]` (lever backlash
/// included).
///
/// # Errors
/// [`RedundancyError`]: a body that is not valid, a seized position beyond the stroke, a
/// failed solve.
pub fn mode_model(
    design: &Design,
    mode: ServoMode,
    kind: ModelKind,
) -> Result<ClosedLoop, RedundancyError> {
    if kind == ModelKind::QuasiStatic {
        return Ok(ClosedLoop::QuasiStatic(mode_loop(design, mode)?));
    }
    mode_dynamic(design, mode, design.dynamics_or_default().to_model())
}

/// The dynamic loop of `design` in `mode` with the rod's `dynamics` (SPEC §15).
///
/// # Errors
/// As [`mode_model`].
pub fn mode_dynamic(
    design: &Design,
    mode: ServoMode,
    dynamics: Dynamics,
) -> Result<ClosedLoop, RedundancyError> {
    Ok(match mode {
        ServoMode::Tandem { desync_m } => {
            let mut tandem = tandem_of(design)?;
            tandem.desync_m = desync_m;
            ClosedLoop::DynamicTandem(DynamicTandem::new(&tandem, dynamics)?)
        }
        ServoMode::Body1Lost | ServoMode::Body2Lost => {
            ClosedLoop::Dynamic(Dynamic::new(&lost_circuit_driver(design, mode)?, dynamics)?)
        }
        ServoMode::Seized { at_m } => {
            let servo = design.with_backup_or_default().to_servo()?;
            let at = seized_position(servo.valve.x_max_m, at_m)?;
            ClosedLoop::Dynamic(Dynamic::seized(&servo, dynamics, at)?)
        }
    })
}

/// With one circuit lost (`mode` Body1Lost or Body2Lost), the other body driving the rod
/// against both bodies' seals (SPEC §13).
fn lost_circuit_driver(design: &Design, mode: ServoMode) -> Result<Servo, RedundancyError> {
    let tandem = tandem_of(design)?;
    let (driver, lost) = if mode == ServoMode::Body1Lost {
        (&tandem.body2, &tandem.body1)
    } else {
        (&tandem.body1, &tandem.body2)
    };
    Ok(Servo::driving_alone(driver, lost))
}

fn mode_table(design: &Design, mode: ServoMode) -> Result<QuasiStatic, RedundancyError> {
    let n = MODE_TABLE_POINTS;
    match mode {
        ServoMode::Tandem { desync_m } => {
            let mut tandem = tandem_of(design)?;
            tandem.desync_m = desync_m;
            let x_max = tandem.body1.valve.x_max_m;
            let grid = crate::analysis::statics::curves::opening_grid(x_max, n);
            let speeds = grid
                .iter()
                .map(|&x| tandem.motion(x).map(|m| m.speed_m_s))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(QuasiStatic::from_table(
                x_max,
                tandem.body1.lever_ratio,
                speeds,
            ))
        }
        ServoMode::Body1Lost | ServoMode::Body2Lost => {
            Ok(QuasiStatic::new(&lost_circuit_driver(design, mode)?, n)?)
        }
        ServoMode::Seized { at_m } => {
            let servo = design.with_backup_or_default().to_servo()?;
            let x_max = servo.valve.x_max_m;
            let at = seized_position(x_max, at_m)?;
            let s = seized_spool(&servo, at, n)?;
            Ok(QuasiStatic::from_table(
                x_max,
                servo.lever_ratio,
                s.curves.speed_m_s,
            ))
        }
    }
}
