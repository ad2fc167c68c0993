//! The physics of docs/model.md (the SPEC the doc comments cite): fluid, slot, orifice, restriction, bridge solves, jack.
//! Pure functions and plain data in SI units; never imports egui or rerun.

pub mod bridge;
pub mod closed_loop;
pub mod fluid;
pub mod integrator;
pub mod jack;
pub mod orifice;
pub mod restriction;
pub mod slot;
pub mod solver;

pub use bridge::{BlockedPorts, Bridge, ShortedPorts, SolveMethod, SolveReport};
pub use fluid::Fluid;
pub use jack::{Jack, Motion, MotionRegime};
pub use orifice::{Edge, EdgeGeometry, OrificeCoeffs, OrificeFlow, Valve};
pub use restriction::Restriction;
pub use slot::Slot;

/// Gauge pressure below which a chamber is reported as cavitating (Pa), SPEC §7.
pub const CAVITATION_GAUGE_PA: f64 = -1.0e5;

/// One servo body: fluid, supply, valve, restriction, jack and lever. Everything the
/// quasi-static model needs, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Hydraulic fluid.
    pub fluid: Fluid,
    /// Supply pressure `P` upstream of the restriction (Pa, gauge).
    pub supply_pa: f64,
    /// Return pressure `R` (Pa, gauge).
    pub return_pa: f64,
    /// Metering valve.
    pub valve: Valve,
    /// Flow-limiting restriction; `None` when switched off (then `Ps = P`).
    pub restriction: Option<Restriction>,
    /// Jack (one body).
    pub jack: Jack,
    /// Lever ratio `G`: lever input = `G` × spool opening.
    pub lever_ratio: f64,
}

impl Servo {
    /// The bridge (edge and restriction coefficients) at spool opening `X` (m).
    #[must_use]
    pub fn bridge_at(&self, spool_opening_m: f64) -> Bridge {
        Bridge {
            edges: self.valve.bridge_coeffs(spool_opening_m, &self.fluid),
            restriction: self
                .restriction
                .map(|r| r.coeffs(self.valve.cq, self.valve.lambda_t, &self.fluid)),
            supply_pa: self.supply_pa,
            return_pa: self.return_pa,
            density_kg_m3: self.fluid.density_kg_m3,
        }
    }
}
