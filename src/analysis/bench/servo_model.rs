//! The servo on the bench as the fit sees it (SPEC §17): the parameters it may move, and
//! the model's answer to each measured row — a rod speed (E12–E13; E15 for a tandem, or
//! a body alone against both bodies' seals, §13) or the dynamic loop's rod position under
//! the measured lever signal (§15).

use super::servo_data::{Bodies, MeasuredResponse, ServoSpeeds};
use crate::analysis::dynamics::modes::{ServoMode, mode_dynamic};
use crate::analysis::redundancy::tandem_of;
use crate::design::{Design, Param, ranges};
use crate::model::Servo;
use crate::model::bridge::BridgeError;
use crate::model::closed_loop::{ClosedLoop, Input};
use crate::model::integrator::Tolerances;
use crate::model::tandem::Tandem;
use std::sync::Arc;

/// A servo parameter the fit may move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ServoFitParam {
    /// Seal friction opposing extension, each body's (`jack.friction_ext_n`).
    FrictionExt,
    /// Seal friction opposing retraction, each body's (`jack.friction_ret_n`).
    FrictionRet,
    /// Body 1's supply pressure (`supply.supply_bar`).
    Supply,
    /// Body 2's supply pressure (`tandem.body2.supply.supply_bar`).
    SupplyBody2,
    /// Lever ratio G (`stroke.lever_ratio`): needs lever positions.
    LeverRatio,
    /// Moving mass (`dynamics.mass_kg`): needs a time response.
    Mass,
}

impl ServoFitParam {
    /// Every one.
    pub const ALL: [Self; 6] = [
        Self::FrictionExt,
        Self::FrictionRet,
        Self::Supply,
        Self::SupplyBody2,
        Self::LeverRatio,
        Self::Mass,
    ];

    /// Its name on the command line.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::FrictionExt => "friction_ext",
            Self::FrictionRet => "friction_ret",
            Self::Supply => "supply",
            Self::SupplyBody2 => "supply_body2",
            Self::LeverRatio => "lever_ratio",
            Self::Mass => "mass",
        }
    }

    /// Parses a command-line name.
    #[must_use]
    pub fn parse(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.key() == key)
    }

    /// What it is, for a table (what a test clicks by).
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::FrictionExt => "seal friction, extension",
            Self::FrictionRet => "seal friction, retraction",
            Self::Supply => "supply, body 1",
            Self::SupplyBody2 => "supply, body 2",
            Self::LeverRatio => "lever ratio G",
            Self::Mass => "moving mass",
        }
    }

    /// The design parameter it moves (body 2's supply is its own key).
    fn param(self) -> Option<Param> {
        match self {
            Self::FrictionExt => Some(Param::FrictionExtN),
            Self::FrictionRet => Some(Param::FrictionRetN),
            Self::Supply => Some(Param::SupplyBar),
            Self::LeverRatio => Some(Param::LeverRatio),
            Self::Mass => Some(Param::MassKg),
            Self::SupplyBody2 => None,
        }
    }

    /// The bounds (SPEC ranges) and unit.
    #[must_use]
    pub fn range(self) -> ranges::Range {
        self.param()
            .and_then(Param::range)
            .unwrap_or(ranges::SUPPLY_BAR)
    }

    /// Value in the design (file units).
    #[must_use]
    pub fn get(self, d: &Design) -> f64 {
        match self.param() {
            Some(p) => p
                .get(d)
                .unwrap_or_else(|| Param::MassKg.get(&with_dynamics(d)).unwrap_or(0.0)),
            None => d.body2().supply.supply_bar,
        }
    }

    /// Sets the value in the design (file units); body 2's supply becomes an override.
    pub fn set(self, d: &mut Design, v: f64) {
        match self.param() {
            Some(p) => p.set(d, v),
            None => {
                let body2 = d
                    .tandem
                    .get_or_insert_with(Default::default)
                    .body2
                    .get_or_insert_with(Default::default);
                body2.supply.get_or_insert_with(Default::default).supply_bar = Some(v);
            }
        }
    }
}

pub(super) fn with_dynamics(d: &Design) -> Design {
    let mut d = d.clone();
    d.dynamics = Some(d.dynamics_or_default());
    d
}

/// The servo on the bench: one body, or the tandem.
#[allow(clippy::large_enum_variant)] // one per fit evaluation
enum Bench {
    One(Servo),
    Two(Tandem),
}

impl Bench {
    fn of(d: &Design) -> Result<Self, crate::design::ValidationErrors> {
        Ok(if d.tandem.is_some() {
            Self::Two(tandem_of(d)?)
        } else {
            Self::One(d.to_servo()?)
        })
    }

    fn body1(&self) -> &Servo {
        match self {
            Self::One(s) => s,
            Self::Two(t) => &t.body1,
        }
    }

    /// The rod speed (m/s) at body 1's opening `x_m` under `load_n`, `bodies` driving.
    fn speed(&self, x_m: f64, load_n: f64, bodies: Bodies) -> Result<f64, BridgeError> {
        let alone = |driver: &Servo, lost: Option<&Servo>, x: f64| -> Result<f64, BridgeError> {
            let s = lost.map_or(*driver, |l| Servo::driving_alone(driver, l));
            let b = s.bridge_at(x);
            let stall = b.solve_blocked(None)?;
            Ok(b.solve_motion(&s.jack, load_n, &stall, None)?.speed_m_s)
        };
        match (self, bodies) {
            (Self::One(s), _) => alone(s, None, x_m),
            (Self::Two(t), Bodies::Both) => {
                let mut t = *t;
                t.body1.jack.load_n = load_n;
                Ok(t.motion(x_m)?.speed_m_s)
            }
            (Self::Two(t), Bodies::Body1) => alone(&t.body1, Some(&t.body2), x_m),
            (Self::Two(t), Bodies::Body2) => {
                alone(&t.body2, Some(&t.body1), t.body2_opening_m(x_m))
            }
        }
    }
}

/// Why the model gives no answer to the bench's data, for a design the fit tries.
#[derive(Debug, thiserror::Error)]
pub enum ServoModelError {
    /// The design makes no servo.
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// A row's rod speed cannot be solved.
    #[error("line {line}: {error}")]
    Speed {
        /// The row's line in the file.
        line: usize,
        /// The solve's error.
        error: BridgeError,
    },
    /// The tandem's dynamic model cannot be built.
    #[error(transparent)]
    Tandem(#[from] crate::analysis::redundancy::RedundancyError),
    /// The dynamic loop's speed gain table cannot be built.
    #[error(transparent)]
    Table(#[from] BridgeError),
    /// The dynamic loop's integration fails.
    #[error(transparent)]
    Loop(#[from] crate::model::closed_loop::LoopError),
}

/// The model's rod speeds (m/s) at every row of `data`.
pub(super) fn model_speeds(d: &Design, data: &ServoSpeeds) -> Result<Vec<f64>, ServoModelError> {
    let bench = Bench::of(d)?;
    let s = bench.body1();
    (0..data.len())
        .map(|k| {
            let x = data.opening_m(k, s.valve.x_max_m, s.lever_ratio);
            bench
                .speed(x, data.load_at(k), data.bodies_at(k))
                .map_err(|error| ServoModelError::Speed {
                    line: data.line[k],
                    error,
                })
        })
        .collect()
}

/// The dynamic loop's rod positions (m) at the response's times, its lever signal the
/// input.
pub(super) fn model_response(
    d: &Design,
    r: &MeasuredResponse,
) -> Result<Vec<f64>, ServoModelError> {
    let dynamics = d.dynamics_or_default().to_model();
    let model = if d.tandem.is_some() {
        mode_dynamic(
            d,
            ServoMode::Tandem {
                desync_m: crate::units::um_to_m(d.desync_um()),
            },
            dynamics,
        )?
    } else {
        let servo = d.to_servo()?;
        ClosedLoop::new(
            &servo,
            crate::model::closed_loop::ModelKind::Dynamic,
            dynamics,
        )?
    };
    // The model starts centred (lever, rod and spool at 0, the blocked pressures of
    // X = 0) and is first left to settle with the lever held: an unequal-area jack's rest
    // force moves the rod to where the spool balances it within the seals' friction. The
    // measured signals are taken from where they rest before the lever moves, the
    // model's from where it settled.
    let t0 = r.t_s[0] - SETTLE_S;
    let (lever0, rod0) = r.rest();
    let samples: Arc<[(f64, f64)]> = r
        .t_s
        .iter()
        .zip(&r.lever_m)
        .map(|(t, x)| (t - t0, x - lever0))
        .collect();
    let input = Input::Samples(samples);
    let end = r.t_s[r.t_s.len() - 1] - t0;
    let mut run = model.start();
    let mut states: Vec<(f64, f64)> = Vec::new();
    let mut dt: Vec<f64> = r.t_s.windows(2).map(|w| w[1] - w[0]).collect();
    dt.sort_by(f64::total_cmp);
    // Tight tolerances and a step no longer than the typical sampling (the median: one
    // close pair of samples must not slow every run): the residuals must move smoothly
    // with the parameters for the finite-difference Jacobian.
    let tol = Tolerances {
        rtol: 1e-8,
        atol_fraction: 1e-9,
        h_max: dt[dt.len() / 2],
        ..Tolerances::default()
    };
    let mut settled = 0.0;
    model.advance(&mut run, &input, SETTLE_S, &tol, |s| settled = s.body_m)?;
    states.push((SETTLE_S, settled));
    model.advance(&mut run, &input, end, &tol, |s| {
        states.push((s.t_s, s.body_m));
    })?;
    Ok(r.t_s
        .iter()
        .map(|t| rod0 + interpolate(&states, t - t0) - settled)
        .collect())
}

/// How long the model settles with the lever held before the measured response (s).
pub const SETTLE_S: f64 = 0.3;

/// Linear interpolation in `(t, y)` samples, held beyond the ends.
fn interpolate(samples: &[(f64, f64)], t: f64) -> f64 {
    let k = samples.partition_point(|&(ts, _)| ts <= t);
    match (
        k.checked_sub(1).and_then(|i| samples.get(i)),
        samples.get(k),
    ) {
        (Some(&(ta, ya)), Some(&(tb, yb))) if tb > ta => ya + (yb - ya) * (t - ta) / (tb - ta),
        (Some(&(_, y)), _) | (None, Some(&(_, y))) => y,
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_held() {
        let s = [(0.0, 1.0), (1.0, 3.0)];
        assert!((interpolate(&s, 0.25) - 1.5).abs() < 1e-12);
        assert!((interpolate(&s, -1.0) - 1.0).abs() < 1e-12);
        assert!((interpolate(&s, 2.0) - 3.0).abs() < 1e-12);
    }
}
