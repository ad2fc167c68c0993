//! The steady flow force on the main spool and the force at the input lever (SPEC E22).
//! The study gives no model of its input-load item; this is the tool's: each open edge's
//! jet tends to close that edge, `F_i = 2·C_qi·A_i·|Δp_i|·cos θ`, and the spool force is
//! `Σ_open −ε_i·F_i`; the lever travels `G` times the spool, so the lever sees the spool
//! force over `G`.

use super::bridge::BridgeError;
use super::jack::MotionRegime;
use super::orifice::Edge;
use super::servo::Servo;

/// The last solutions of a walk along openings, to warm-start the next one's solves
/// (a curve of flow forces: the same answers to the solver's tolerance, in a few Newton
/// iterations instead of a cold start's).
#[derive(Clone, Copy, Debug, Default)]
pub struct FlowForceWarm {
    /// The last opening (m) and its ports-blocked solution (Ps, P1, P2).
    blocked: Option<[f64; 3]>,
    /// The last opening's steady motion (Ps, P1, P2, v) and that opening (m): used only
    /// on the same side of centre (the motion's direction).
    motion: Option<(f64, [f64; 4])>,
}

impl Servo {
    /// The steady flow force on the spool at opening `x_m` (N, along +X), SPEC E22: the
    /// no-load steady motion's pressures (E12–E13, against the body's own seals), each
    /// open edge's `F_i = 2·C_qi·A_i·|Δp_i|·cos θ = 2·|Q_i|·|Δp_i|/u_i·cos θ` with
    /// `u_i = sqrt(2|Δp_i|/ρ)` (the model's own `C_qi·A_i`), towards closing it:
    /// `Σ_open −ε_i·F_i`. Edges still covered (leakage only) give none.
    ///
    /// # Errors
    /// [`BridgeError`] if the steady-motion solve fails.
    pub fn spool_flow_force_n(&self, x_m: f64, jet_angle_deg: f64) -> Result<f64, BridgeError> {
        self.spool_flow_force_warm_n(x_m, jet_angle_deg, &mut FlowForceWarm::default())
    }

    /// [`Servo::spool_flow_force_n`] warm-started from the previous opening of a walk
    /// (`warm`, updated with this opening's solutions).
    ///
    /// # Errors
    /// [`BridgeError`] if the steady-motion solve fails.
    pub fn spool_flow_force_warm_n(
        &self,
        x_m: f64,
        jet_angle_deg: f64,
        warm: &mut FlowForceWarm,
    ) -> Result<f64, BridgeError> {
        let bridge = self.bridge_at(x_m);
        let stall = bridge.solve_blocked(warm.blocked)?;
        warm.blocked = Some([stall.ps_pa, stall.p1_pa, stall.p2_pa]);
        let same_side = |(x0, z): (f64, [f64; 4])| (x0 * x_m > 0.0).then_some(z);
        let m = bridge.solve_motion(&self.jack, 0.0, &stall, warm.motion.and_then(same_side))?;
        warm.motion = matches!(m.regime, MotionRegime::Extending | MotionRegime::Retracting)
            .then_some((x_m, [m.ps_pa, m.p1_pa, m.p2_pa, m.speed_m_s]));
        let flows = bridge.flows(m.ps_pa, m.p1_pa, m.p2_pa);
        let r = self.return_pa;
        let drops = [
            m.p1_pa - r,
            m.ps_pa - m.p1_pa,
            m.ps_pa - m.p2_pa,
            m.p2_pa - r,
        ];
        let cos_theta = jet_angle_deg.to_radians().cos();
        let rho = self.fluid.density_kg_m3;
        let mut force = 0.0;
        for edge in Edge::ALL {
            if self.valve.edge_geometry(edge, x_m).opening_m <= 0.0 {
                continue;
            }
            let dp = drops[edge as usize].abs();
            let u = (2.0 * dp / rho).sqrt();
            if u <= 0.0 {
                continue;
            }
            let q = flows.q(edge).abs();
            force -= edge.sign() * 2.0 * q * dp / u * cos_theta;
        }
        Ok(force)
    }
}
