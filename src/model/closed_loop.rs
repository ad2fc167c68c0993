//! Closed loop of the moving-body servo with mechanical feedback (SPEC §9), two models
//! behind one interface:
//!
//! - **quasi-static**: `dy/dt = v(X)`, the speed gain of §7 tabulated once per design;
//! - **dynamic**: body position and speed, chamber pressures with compressibility
//!   (`dP/dt = β/V·(Q ∓ S·ẏ)`), the supply node behind the restriction with a small
//!   volume, moving mass, friction smoothed over ~1 mm/s, external load and spring.
//!
//! Both integrate with the stiff Rosenbrock solver of [`super::integrator`]; the dynamic
//! one's equations are in [`super::dynamic`], its parameters in [`super::loop_parameters`].

use nalgebra::{SVector, Vector1};

use super::bridge::BridgeError;
use super::integrator::{self, IntegrationError, Tolerances};
use super::servo::Servo;

pub use super::input::{Input, LoopState};
pub use super::loop_parameters::{
    DEFAULT_ANCHORAGE_STIFFNESS_N_M, DEFAULT_END_STOP_STIFFNESS_N_M, Dynamics,
    END_STOP_DAMPING_RATIO, spool_opening_m,
};

/// Which closed-loop model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// `dy/dt = v(X)` from the tabulated speed gain.
    #[default]
    QuasiStatic,
    /// Compressibility, mass, smoothed friction.
    Dynamic,
}

impl ModelKind {
    /// Its key in files and JSON (`quasi_static`, `dynamic`: the serde name).
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::QuasiStatic => "quasi_static",
            Self::Dynamic => "dynamic",
        }
    }

    /// Its name in words (`quasi-static`, `dynamic`).
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::QuasiStatic => "quasi-static",
            Self::Dynamic => "dynamic",
        }
    }
}

/// Errors of building or running a closed-loop model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoopError {
    /// A static solve failed while tabulating.
    #[error("speed gain tabulation failed: {0}")]
    Table(#[from] BridgeError),
    /// The integrator stopped.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
}

pub use super::dynamic::{Dynamic, DynamicTandem};
use super::dynamic::{DynamicOde, LoopModel};
pub use super::quasi_static::QuasiStatic;
use super::quasi_static::QuasiStaticOde;

/// Either closed-loop model, behind one interface.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per simulation; boxing buys nothing
pub enum ClosedLoop {
    /// `dy/dt = v(X)`.
    QuasiStatic(QuasiStatic),
    /// Compressible chambers, mass, friction: one body on the rod.
    Dynamic(Dynamic),
    /// Both bodies' chambers on one rod (SPEC §15).
    DynamicTandem(DynamicTandem),
}

/// Where a simulation stands, to continue it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopRun {
    /// Time (s).
    pub t_s: f64,
    /// The model's state (its first 1, 5 or 8 entries).
    state: [f64; 8],
    step_s: f64,
    /// The lever backlash's memory (m, SPEC §15).
    played_m: f64,
}

impl LoopRun {
    /// The body's position y (m).
    #[must_use]
    pub fn body_m(&self) -> f64 {
        self.state[0]
    }

    /// Moves the body by `dy_m` (m), the rest of the state kept: the quasi-static loop's
    /// one state set to a better start (a Newton step on its cycle map).
    pub fn shift_body(&mut self, dy_m: f64) {
        self.state[0] += dy_m;
    }
}

/// Advances a dynamic loop of `N` states: [`ClosedLoop::advance`]'s body.
fn advance_dynamic<M: LoopModel<N>, const N: usize>(
    model: &M,
    run: &mut LoopRun,
    input: &Input,
    t_end: f64,
    tol: &Tolerances,
    mut observe: impl FnMut(&LoopState),
) -> Result<integrator::Stats, LoopError>
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let ode = DynamicOde::new(model, input.clone(), run.played_m);
    let z0 = SVector::<f64, N>::from_fn(|i, _| run.state[i]);
    let (z, stats) =
        integrator::integrate(&ode, run.t_s, z0, t_end, &mut run.step_s, tol, |t, z| {
            observe(&ode.accept(t, z));
        })?;
    run.state[..N].copy_from_slice(z.as_slice());
    run.played_m = ode.played();
    run.t_s = t_end;
    Ok(stats)
}

impl ClosedLoop {
    /// Builds the chosen model for a servo.
    ///
    /// # Errors
    /// A failed static solve.
    pub fn new(servo: &Servo, kind: ModelKind, dynamics: Dynamics) -> Result<Self, BridgeError> {
        Ok(match kind {
            ModelKind::QuasiStatic => Self::QuasiStatic(
                QuasiStatic::new(servo, 801)?.with_backlash(dynamics.lever_backlash_m),
            ),
            ModelKind::Dynamic => Self::Dynamic(Dynamic::new(servo, dynamics)?),
        })
    }

    /// Which model this is.
    #[must_use]
    pub fn kind(&self) -> ModelKind {
        match self {
            Self::QuasiStatic(_) => ModelKind::QuasiStatic,
            Self::Dynamic(_) | Self::DynamicTandem(_) => ModelKind::Dynamic,
        }
    }

    /// The state at rest at t = 0.
    #[must_use]
    pub fn start(&self) -> LoopRun {
        let mut state = [0.0; 8];
        match self {
            Self::QuasiStatic(_) => {}
            Self::Dynamic(d) => state[..5].copy_from_slice(d.initial().as_slice()),
            Self::DynamicTandem(d) => state.copy_from_slice(d.initial().as_slice()),
        }
        LoopRun {
            t_s: 0.0,
            state,
            step_s: 1e-4,
            played_m: 0.0,
        }
    }

    /// Advances `run` to `t_end` under `input`, calling `observe` at every accepted step
    /// (at most `tol.h_max` apart), with the integrator's tolerances `tol`. Returns the
    /// integrator's counters.
    ///
    /// # Errors
    /// [`LoopError::Integration`] when the integrator stops.
    pub fn advance(
        &self,
        run: &mut LoopRun,
        input: &Input,
        t_end: f64,
        tol: &Tolerances,
        mut observe: impl FnMut(&LoopState),
    ) -> Result<integrator::Stats, LoopError> {
        super::calls::count();
        match self {
            Self::QuasiStatic(m) => {
                let ode = QuasiStaticOde::new(m, input.clone(), run.played_m);
                let (z, stats) = integrator::integrate(
                    &ode,
                    run.t_s,
                    Vector1::new(run.state[0]),
                    t_end,
                    &mut run.step_s,
                    tol,
                    |t, z| {
                        ode.accept(t);
                        observe(&ode.view(t, z[0]));
                    },
                )?;
                run.state[0] = z[0];
                run.played_m = ode.played();
                run.t_s = t_end;
                Ok(stats)
            }
            Self::Dynamic(d) => advance_dynamic(d, run, input, t_end, tol, observe),
            Self::DynamicTandem(d) => advance_dynamic(d, run, input, t_end, tol, observe),
        }
    }
}
