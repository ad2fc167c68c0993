//! The servo's speed predicted from a valve flow-gain test, SPEC E16 (the source study's
//! annex 1): on the valve bench the two ports are joined through a flowmeter, and the
//! measured flow with the port and supply pressures gives the turbulent conductances of
//! the inlet and outlet edges; the jack's force balance with those conductances gives the
//! speed the servo will have at that opening, before it is assembled.

use super::servo::Servo;
use super::solver::{self, SolveError};

/// One opening of a valve flow-gain test (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowTestPoint {
    /// Flow through the flowmeter `Q_c` (m³/s), signed, > 0 for X > 0.
    pub flow_m3_s: f64,
    /// Common port pressure `P_c` (Pa); `None`: `(P_v + R)/2` (symmetric valve).
    pub port_pa: Option<f64>,
    /// Valve supply pressure `P_v` after the restriction (Pa); `None`: the design's
    /// restriction passing `|Q_c|` from `P`.
    pub valve_supply_pa: Option<f64>,
}

/// The servo at one tested opening, E16.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowTestSpeed {
    /// Predicted jack speed (m/s), positive extension; 0 where the stall force does not
    /// overcome the seals.
    pub speed_m_s: f64,
    /// Inlet conductance `K_in = |Q_c|/sqrt(P_v − P_c)` (m³/s/√Pa).
    pub k_in: f64,
    /// Outlet conductance `K_out = |Q_c|/sqrt(P_c − R)` (m³/s/√Pa).
    pub k_out: f64,
    /// `P_v` used (Pa).
    pub valve_supply_pa: f64,
    /// `P_c` used (Pa).
    pub port_pa: f64,
}

/// Why a tested opening gives no speed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlowTestError {
    /// The pressures are not ordered `R < P_c < P_v` while flow passes.
    #[error(
        "pressures out of order: need return {return_bar} bar < port P_c {port_bar} bar < valve supply P_v {supply_bar} bar while flow passes"
    )]
    PressureOrder {
        /// `R` (bar).
        return_bar: f64,
        /// `P_c` (bar).
        port_bar: f64,
        /// `P_v` (bar).
        supply_bar: f64,
    },
    /// Without a measured `P_v`, the design's restriction cannot pass the measured flow
    /// from `P` with anything left for the valve.
    #[error(
        "the design's restriction σ = {diameter_mm:.3} mm cannot pass |Q_c| = {flow_l_min:.3} L/min from P = {supply_bar:.1} bar (it would take {drop_bar:.1} bar): measure pv_bar or check σ"
    )]
    RestrictionCannotPass {
        /// σ (mm).
        diameter_mm: f64,
        /// |Q_c| (L/min).
        flow_l_min: f64,
        /// `P` (bar).
        supply_bar: f64,
        /// The drop it would take (bar).
        drop_bar: f64,
    },
    /// A solve failed (not expected on a valid design).
    #[error(transparent)]
    Solve(#[from] SolveError),
}

impl Servo {
    /// Pressure drop of the restriction passing `q` (Pa), SPEC §5 inverted; 0 without a
    /// restriction or without flow.
    ///
    /// # Errors
    /// [`SolveError`] if the drop cannot be bracketed (not on a valid design).
    pub fn restriction_drop_pa(&self, q_m3_s: f64) -> Result<f64, SolveError> {
        let q = q_m3_s.abs();
        let Some(r) = self.restriction else {
            return Ok(0.0);
        };
        if q == 0.0 {
            return Ok(0.0);
        }
        let rho = self.fluid.density_kg_m3;
        let c = r.coeffs(r.cq, self.valve.lambda_t, &self.fluid);
        let f = |dp: f64| c.flow(dp, rho).flow_m3_s - q;
        let scale = (self.supply_pa - self.return_pa).abs().max(1.0);
        let (lo, hi) = solver::expand_bracket(f, 0.0, scale, false)?;
        Ok(solver::brent(f, lo, hi, 1e-9 * scale, 1e-12 * q)?.root)
    }

    /// The jack speed at one opening of a valve flow-gain test, SPEC E16, one body as the
    /// design's (its jack, seals, load and restriction). Extension (`Q_c > 0`): inflow
    /// `v·S1 = K_in·sqrt(Ps − P1)` with `Ps` the restriction passing `v·S1`, outflow
    /// `v·S2 = K_out·sqrt(P2 − R)`, `P1·S1 − P2·S2 − F_L = F_ext`; retraction mirrors it
    /// (S2 in, S1 out, `P2·S2 − P1·S1 + F_L = F_ret`).
    ///
    /// # Errors
    /// [`FlowTestError::PressureOrder`] for pressures that pass no flow the way measured;
    /// [`FlowTestError::Solve`] if the balance cannot be solved.
    pub fn speed_from_flow_test(
        &self,
        point: &FlowTestPoint,
    ) -> Result<FlowTestSpeed, FlowTestError> {
        let q = point.flow_m3_s;
        let r = self.return_pa;
        let p = self.supply_pa;
        let pv = match point.valve_supply_pa {
            Some(pv) => pv,
            None => {
                let drop = self.restriction_drop_pa(q)?;
                if p - drop <= r
                    && let Some(restriction) = self.restriction
                {
                    return Err(FlowTestError::RestrictionCannotPass {
                        diameter_mm: restriction.diameter_m * 1e3,
                        flow_l_min: crate::units::m3_s_to_l_min(q.abs()),
                        supply_bar: p * 1e-5,
                        drop_bar: drop * 1e-5,
                    });
                }
                p - drop
            }
        };
        let pc = point.port_pa.unwrap_or(0.5 * (pv + r));
        let none = FlowTestSpeed {
            speed_m_s: 0.0,
            k_in: 0.0,
            k_out: 0.0,
            valve_supply_pa: pv,
            port_pa: pc,
        };
        if q == 0.0 {
            return Ok(none);
        }
        if !(r < pc && pc < pv) {
            return Err(FlowTestError::PressureOrder {
                return_bar: r * 1e-5,
                port_bar: pc * 1e-5,
                supply_bar: pv * 1e-5,
            });
        }
        let k_in = q.abs() / (pv - pc).sqrt();
        let k_out = q.abs() / (pc - r).sqrt();
        let j = &self.jack;
        // In and out areas, and the force the flow must overcome (seals and load).
        let (s_in, s_out, resisting_n) = if q > 0.0 {
            (j.s1_m2, j.s2_m2, j.friction_ext_n + j.load_n)
        } else {
            (j.s2_m2, j.s1_m2, j.friction_ret_n - j.load_n)
        };
        // Surplus force at speed v ≥ 0 (decreasing in v): inlet chamber minus outlet.
        let mut failure = None;
        let mut surplus = |v: f64| {
            let drop = match self.restriction_drop_pa(v * s_in) {
                Ok(d) => d,
                Err(e) => {
                    failure = Some(e);
                    f64::NAN
                }
            };
            let p_in = p - drop - (v * s_in / k_in).powi(2);
            let p_out = r + (v * s_out / k_out).powi(2);
            p_in * s_in - p_out * s_out - resisting_n
        };
        if surplus(0.0) <= 0.0 {
            return Ok(FlowTestSpeed {
                k_in,
                k_out,
                ..none
            });
        }
        let v0 = k_in * (p - r).abs().sqrt() / s_in;
        let bracket = solver::expand_bracket(&mut surplus, 0.0, v0, true);
        let (lo, hi) = match bracket {
            Ok(b) => b,
            Err(e) => return Err(failure.map_or(e, |f| f).into()),
        };
        let force_scale = p.abs() * s_in;
        let root = solver::brent(&mut surplus, lo, hi, 1e-12, 1e-12 * force_scale);
        if let Some(e) = failure {
            return Err(e.into());
        }
        let v = root?.root;
        Ok(FlowTestSpeed {
            speed_m_s: v.copysign(q),
            k_in,
            k_out,
            valve_supply_pa: pv,
            port_pa: pc,
        })
    }
}
