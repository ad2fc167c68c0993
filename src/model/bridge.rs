//! Node equations of the 4-way bridge with its supply restriction (SPEC §1, §5, §6):
//! ports blocked (pressure gain, internal leakage) and ports shorted (flow gain).
//!
//! Each solve runs a damped Newton on the whole node system (warm-started from the
//! previous grid point, nalgebra LU), and falls back on nested bracketed Brent solves of
//! the monotone node residuals when Newton does not converge, so it always converges on a
//! valid design. Convergence: every flow residual ≤ 1e-9 of the largest orifice flow, or
//! the rounding floor of f64 at the node pressures when that is larger (a chamber fed by a
//! wide-open edge at full supply pressure cannot be resolved below ~1e-16·P).
//!
//! A chamber whose two edges are both sealed (zero area: zero clearance and covered) has
//! no defined pressure; it is taken as the mean of its neighbours' pressures, the limit of
//! a symmetric vanishing leak.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::orifice::{ArmCoeffs, Edge, OrificeCoeffs, OrificeFlow};
use super::solver::{self, SolveError, SystemEval, Termination};

/// Relative tolerance on flow residuals (fraction of the largest orifice flow), SPEC §6.
pub const FLOW_REL_TOL: f64 = 1e-9;
/// Multiple of f64 rounding of the largest node pressure times the node conductance that
/// floors the flow tolerance.
const ROUNDOFF_FACTOR: f64 = 64.0 * f64::EPSILON;
/// Newton iterations before the bracketed fallback takes over.
const NEWTON_MAX_ITER: u32 = 60;

/// Orifice coefficients of the bridge at one spool opening, and the pressures around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bridge {
    /// Arms a, b, c, d (each the primary edge, with a back-up stage also its safety edge).
    pub edges: [ArmCoeffs; 4],
    /// Supply restriction, `None` when switched off.
    pub restriction: Option<OrificeCoeffs>,
    /// Supply pressure `P` (Pa).
    pub supply_pa: f64,
    /// Return pressure `R` (Pa).
    pub return_pa: f64,
    /// Fluid density (kg/m³).
    pub density_kg_m3: f64,
}

/// How a solve reached its answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveMethod {
    /// Damped Newton on the whole system.
    Newton,
    /// Nested bracketed (Brent) solves of the monotone node residuals.
    Bracketed,
    /// Nothing to solve (e.g. a hydraulically locked jack).
    Direct,
}

/// Convergence report of one operating-point solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// Method that produced the answer.
    pub method: SolveMethod,
    /// Newton iterations, or function evaluations of the bracketed solve.
    pub iterations: u32,
    /// Largest flow residual divided by its tolerance (≤ 1 when converged to tolerance;
    /// slightly above only at the rounding floor).
    pub residual_ratio: f64,
    /// Largest absolute flow residual (m³/s).
    pub max_flow_residual_m3_s: f64,
    /// Why it stopped.
    pub termination: Termination,
}

/// Ports blocked (Q1 = Q2 = 0): pressure gain and internal leakage, SPEC §6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockedPorts {
    /// Valve supply node pressure `Ps` after the restriction (Pa).
    pub ps_pa: f64,
    /// Chamber 1 (extension) pressure (Pa).
    pub p1_pa: f64,
    /// Chamber 2 (retraction) pressure (Pa).
    pub p2_pa: f64,
    /// Edge flows a, b, c, d in their path directions (m³/s).
    pub edge_flows_m3_s: [f64; 4],
    /// Convergence report.
    pub report: SolveReport,
}

impl BlockedPorts {
    /// `ΔP = P1 − P2` (Pa).
    #[must_use]
    pub fn dp_pa(&self) -> f64 {
        self.p1_pa - self.p2_pa
    }

    /// Internal leakage = valve consumption `Q_s = Q_b + Q_c` (m³/s).
    #[must_use]
    pub fn leakage_m3_s(&self) -> f64 {
        self.edge_flows_m3_s[Edge::B as usize] + self.edge_flows_m3_s[Edge::C as usize]
    }
}

/// Ports shorted (P1 = P2 = Pm): flow gain, SPEC §6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortedPorts {
    /// Valve supply node pressure `Ps` (Pa).
    pub ps_pa: f64,
    /// Common port pressure `Pm` (Pa).
    pub pm_pa: f64,
    /// Edge flows a, b, c, d (m³/s).
    pub edge_flows_m3_s: [f64; 4],
    /// Convergence report.
    pub report: SolveReport,
}

impl ShortedPorts {
    /// Load flow `Q_L = Q_b − Q_a` (m³/s), positive towards extension.
    #[must_use]
    pub fn load_flow_m3_s(&self) -> f64 {
        self.edge_flows_m3_s[Edge::B as usize] - self.edge_flows_m3_s[Edge::A as usize]
    }

    /// Supply flow `Q_s = Q_b + Q_c` (m³/s).
    #[must_use]
    pub fn supply_flow_m3_s(&self) -> f64 {
        self.edge_flows_m3_s[Edge::B as usize] + self.edge_flows_m3_s[Edge::C as usize]
    }
}

/// Errors of an operating-point solve. On a valid design they do not occur; the proptest
/// suite checks that.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BridgeError {
    /// The bracketed fallback failed.
    #[error("{what} did not converge: {source}")]
    NotConverged {
        /// Which solve.
        what: &'static str,
        /// The scalar solver's error.
        source: SolveError,
    },
}

/// Flows of every orifice at a set of node pressures, with their conductances.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeFlows {
    pub edges: [OrificeFlow; 4],
    /// Flow error of each edge from f64 rounding of its two end pressures and of its own
    /// evaluation (m³/s).
    pub rounding: [f64; 4],
    /// The same for the restriction.
    pub restriction_rounding: f64,
    /// Restriction flow `Q_σ` (m³/s); `None` without restriction.
    pub restriction: Option<OrificeFlow>,
}

impl NodeFlows {
    pub fn q(&self, e: Edge) -> f64 {
        self.edges[e as usize].flow_m3_s
    }
    pub fn g(&self, e: Edge) -> f64 {
        self.edges[e as usize].conductance_m3_s_pa
    }
    pub fn max_flow(&self) -> f64 {
        let edges = self
            .edges
            .iter()
            .map(|f| f.flow_m3_s.abs())
            .fold(0.0, f64::max);
        edges.max(self.restriction.map_or(0.0, |f| f.flow_m3_s.abs()))
    }
}

impl Bridge {
    /// Flows at supply-node pressure `ps`, chamber pressures `p1`, `p2` (Pa).
    pub(crate) fn flows(&self, ps: f64, p1: f64, p2: f64) -> NodeFlows {
        let rho = self.density_kg_m3;
        let r = self.return_pa;
        let [a, b, c, d] = self.edges;
        let edges = [
            a.flow(p1 - r, rho),
            b.flow(ps - p1, rho),
            c.flow(ps - p2, rho),
            d.flow(p2 - r, rho),
        ];
        let ends = [(p1, r), (ps, p1), (ps, p2), (p2, r)];
        let restriction = self.restriction.map(|s| s.flow(self.supply_pa - ps, rho));
        NodeFlows {
            rounding: std::array::from_fn(|i| {
                ROUNDOFF_FACTOR
                    * (edges[i].conductance_m3_s_pa * (ends[i].0.abs() + ends[i].1.abs())
                        + edges[i].flow_m3_s.abs())
            }),
            restriction_rounding: restriction.map_or(0.0, |f| {
                ROUNDOFF_FACTOR
                    * (f.conductance_m3_s_pa * (self.supply_pa.abs() + ps.abs())
                        + f.flow_m3_s.abs())
            }),
            edges,
            restriction,
        }
    }

    /// True when both edges of a chamber have zero area (the chamber is sealed).
    pub(crate) fn chamber_sealed(&self, chamber: u8) -> bool {
        let (up, down) = if chamber == 1 {
            (Edge::B, Edge::A)
        } else {
            (Edge::C, Edge::D)
        };
        self.edges[up as usize].effective_area_m2() <= 0.0
            && self.edges[down as usize].effective_area_m2() <= 0.0
    }

    /// A flow scale for merit weights (m³/s): the largest effective area at full drop.
    pub(crate) fn flow_scale_m3_s(&self) -> f64 {
        let area = self
            .edges
            .iter()
            .map(ArmCoeffs::effective_area_m2)
            .chain(self.restriction.iter().map(|c| c.effective_area_m2))
            .fold(0.0, f64::max);
        let drop = (self.supply_pa - self.return_pa).abs().max(1.0);
        (area * (2.0 * drop / self.density_kg_m3).sqrt()).max(f64::MIN_POSITIVE)
    }

    /// A conductance scale (m³/s/Pa) for rows that fix a pressure directly.
    pub(crate) fn conductance_scale(&self) -> f64 {
        self.flow_scale_m3_s() / (self.supply_pa - self.return_pa).abs().max(1.0)
    }

    /// Flow tolerance for a node row through `edges` (and the restriction when `supply`):
    /// 1e-9 of the largest orifice flow, plus the flow error that f64 rounding of each
    /// orifice's end pressures and of its flow law makes (the floor no arithmetic can go
    /// below).
    pub(crate) fn flow_tolerance(flows: &NodeFlows, edges: &[Edge], supply: bool) -> f64 {
        let rounding: f64 = edges.iter().map(|&e| flows.rounding[e as usize]).sum();
        let restriction = if supply {
            flows.restriction_rounding
        } else {
            0.0
        };
        FLOW_REL_TOL * flows.max_flow() + rounding + restriction + 1e-300
    }

    /// Largest pressure magnitude around the bridge (Pa).
    pub(crate) fn pressure_magnitude(&self, pressures: &[f64]) -> f64 {
        pressures
            .iter()
            .fold(self.supply_pa.abs().max(self.return_pa.abs()), |m, p| {
                m.max(p.abs())
            })
    }

    /// Restriction row of the node system: `Q_σ(P − Ps) − Q_supply = 0`, or `Ps = P`
    /// (scaled by a conductance) without restriction. Returns (residual, ∂/∂Ps of the
    /// restriction term, tolerance).
    pub(crate) fn supply_row(&self, flows: &NodeFlows, ps: f64) -> (f64, f64, f64) {
        let supply_flow = flows.q(Edge::B) + flows.q(Edge::C);
        match flows.restriction {
            Some(s) => (
                s.flow_m3_s - supply_flow,
                -s.conductance_m3_s_pa,
                Self::flow_tolerance(flows, &[Edge::B, Edge::C], true),
            ),
            None => {
                let g = self.conductance_scale();
                let tolerance = ROUNDOFF_FACTOR * g * self.supply_pa.abs() + 1e-300;
                ((self.supply_pa - ps) * g, -g, tolerance)
            }
        }
    }

    /// Ports blocked, SPEC §6: `Q_b = Q_a`, `Q_c = Q_d`, `Q_σ = Q_b + Q_c`.
    /// `warm` is a previous solution (Ps, P1, P2) used as the Newton start.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if even the bracketed fallback fails (not expected on
    /// a valid design).
    pub fn solve_blocked(&self, warm: Option<[f64; 3]>) -> Result<BlockedPorts, BridgeError> {
        self.blocked(warm, true)
    }

    /// Ports blocked by the nested bracketed solves alone (the fallback of
    /// [`Bridge::solve_blocked`]), public so that tests can cross-check the Newton path.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if a bracketed solve fails.
    pub fn solve_blocked_bracketed(&self) -> Result<BlockedPorts, BridgeError> {
        self.blocked(None, false)
    }

    fn blocked(
        &self,
        warm: Option<[f64; 3]>,
        use_newton: bool,
    ) -> Result<BlockedPorts, BridgeError> {
        super::calls::count();
        let (p, r) = (self.supply_pa, self.return_pa);
        let sealed1 = self.chamber_sealed(1);
        let sealed2 = self.chamber_sealed(2);
        let start = warm.unwrap_or([p, 0.5 * (p + r), 0.5 * (p + r)]);
        let g_ref = self.conductance_scale();
        let eval = |z: &Vector3<f64>| {
            let (ps, p1, p2) = (z[0], z[1], z[2]);
            let f = self.flows(ps, p1, p2);
            let p_mag = self.pressure_magnitude(&[ps, p1, p2]);
            let (r0, g_sigma, tol0) = self.supply_row(&f, ps);
            let (ga, gb, gc, gd) = (f.g(Edge::A), f.g(Edge::B), f.g(Edge::C), f.g(Edge::D));
            let mut residual =
                Vector3::new(r0, f.q(Edge::B) - f.q(Edge::A), f.q(Edge::C) - f.q(Edge::D));
            let mut jacobian = Matrix3::new(
                g_sigma - gb - gc,
                gb,
                gc,
                gb,
                -gb - ga,
                0.0,
                gc,
                0.0,
                -gc - gd,
            );
            let mut tolerance = Vector3::new(
                tol0,
                Self::flow_tolerance(&f, &[Edge::A, Edge::B], false),
                Self::flow_tolerance(&f, &[Edge::C, Edge::D], false),
            );
            for (row, sealed, pk) in [(1, sealed1, p1), (2, sealed2, p2)] {
                if sealed {
                    residual[row] = (0.5 * (ps + r) - pk) * g_ref;
                    jacobian.set_row(row, &nalgebra::RowVector3::zeros());
                    jacobian[(row, 0)] = 0.5 * g_ref;
                    jacobian[(row, row)] = -g_ref;
                    tolerance[row] = ROUNDOFF_FACTOR * p_mag * g_ref + 1e-300;
                }
            }
            SystemEval {
                residual,
                jacobian,
                tolerance,
            }
        };
        let weight = Vector3::repeat(1.0 / self.flow_scale_m3_s());
        let (lo, hi) = (r.min(p), r.max(p));
        let pinned = self.restriction.is_none();
        let project = |z: &mut Vector3<f64>| {
            z[0] = if pinned { p } else { z[0].clamp(lo, hi) };
            let ps_lo = lo.min(z[0]);
            let ps_hi = hi.min(z[0]).max(ps_lo);
            z[1] = z[1].clamp(ps_lo, ps_hi);
            z[2] = z[2].clamp(ps_lo, ps_hi);
        };
        let newton = if use_newton {
            solver::newton(
                Vector3::from(start),
                &weight,
                NEWTON_MAX_ITER,
                eval,
                project,
            )
        } else {
            None
        };
        let (z, iterations, method, termination) = match newton {
            Some(rep) => (
                [rep.solution[0], rep.solution[1], rep.solution[2]],
                rep.iterations,
                SolveMethod::Newton,
                rep.termination,
            ),
            None => {
                let (z, evals) = self.blocked_bracketed()?;
                (z, evals, SolveMethod::Bracketed, Termination::Converged)
            }
        };
        let f = self.flows(z[0], z[1], z[2]);
        let e = eval(&Vector3::from(z));
        let report = report_of(&e.residual, &e.tolerance, method, iterations, termination);
        debug_assert!(
            report.residual_ratio <= 2.0,
            "blocked solve residual {report:?}"
        );
        Ok(BlockedPorts {
            ps_pa: z[0],
            p1_pa: z[1],
            p2_pa: z[2],
            edge_flows_m3_s: f.edges.map(|q| q.flow_m3_s),
            report,
        })
    }

    /// Nested bracketed solve of the blocked bridge: outer Ps in [R, P], inner chambers.
    fn blocked_bracketed(&self) -> Result<([f64; 3], u32), BridgeError> {
        let mut evals = 0;
        let mut inner = |ps: f64| -> Result<(f64, f64), BridgeError> {
            let p1 = self.chamber_pressure(Edge::B, Edge::A, ps, 0.0, &mut evals)?;
            let p2 = self.chamber_pressure(Edge::C, Edge::D, ps, 0.0, &mut evals)?;
            Ok((p1, p2))
        };
        let ps = self.supply_node_pressure(&mut inner, false)?;
        let (p1, p2) = inner(ps)?;
        Ok(([ps, p1, p2], evals))
    }

    /// Pressure of a chamber fed from `Ps` through `up` and drained to `R` through `down`,
    /// with `demand` (m³/s) taken by the jack: root of the decreasing residual
    /// `Q_up(Ps − p) − Q_down(p − R) − demand`.
    pub(crate) fn chamber_pressure(
        &self,
        up: Edge,
        down: Edge,
        ps: f64,
        demand_m3_s: f64,
        evals: &mut u32,
    ) -> Result<f64, BridgeError> {
        let (qu, qd) = (self.edges[up as usize], self.edges[down as usize]);
        let r = self.return_pa;
        let rho = self.density_kg_m3;
        if qu.effective_area_m2() <= 0.0 && qd.effective_area_m2() <= 0.0 {
            return Ok(0.5 * (ps + r));
        }
        let mut f = |pk: f64| {
            *evals += 1;
            qu.flow(ps - pk, rho).flow_m3_s - qd.flow(pk - r, rho).flow_m3_s - demand_m3_s
        };
        let (lo, hi) = ordered_bracket(r, ps);
        let (lo, hi) = solver::expand_bracket(&mut f, lo, hi, true).map_err(|source| {
            BridgeError::NotConverged {
                what: "chamber pressure bracket",
                source,
            }
        })?;
        root(f, lo, hi, "chamber pressure")
    }

    /// Supply-node pressure Ps: root of `Q_σ(P − Ps) − Q_supply(Ps)` (decreasing), where
    /// `inner(Ps)` gives the chamber pressures. Without restriction `Ps = P`.
    pub(crate) fn supply_node_pressure(
        &self,
        inner: &mut impl FnMut(f64) -> Result<(f64, f64), BridgeError>,
        moving: bool,
    ) -> Result<f64, BridgeError> {
        let Some(sigma) = self.restriction else {
            return Ok(self.supply_pa);
        };
        let rho = self.density_kg_m3;
        let mut failure = None;
        let mut g = |ps: f64| match inner(ps) {
            Ok((p1, p2)) => {
                let f = self.flows(ps, p1, p2);
                sigma.flow(self.supply_pa - ps, rho).flow_m3_s - f.q(Edge::B) - f.q(Edge::C)
            }
            Err(e) => {
                failure = Some(e);
                f64::NAN
            }
        };
        let (lo, hi) = ordered_bracket(self.return_pa, self.supply_pa);
        let bracket = if moving {
            solver::expand_bracket(&mut g, lo, hi, true)
        } else {
            Ok((lo, hi))
        };
        let result = bracket.and_then(|(lo, hi)| solver::brent(&mut g, lo, hi, 0.0, 0.0));
        if let Some(e) = failure {
            return Err(e);
        }
        result
            .map(|rep| rep.root)
            .map_err(|source| BridgeError::NotConverged {
                what: "supply node pressure",
                source,
            })
    }

    /// Ports shorted, SPEC §6: `Q_b + Q_c = Q_a + Q_d`, `Q_σ = Q_b + Q_c`.
    /// `warm` is a previous solution (Ps, Pm).
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if even the bracketed fallback fails.
    pub fn solve_shorted(&self, warm: Option<[f64; 2]>) -> Result<ShortedPorts, BridgeError> {
        self.shorted(warm, true)
    }

    /// Ports shorted by the nested bracketed solves alone (the fallback of
    /// [`Bridge::solve_shorted`]), public so that tests can cross-check the Newton path.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if a bracketed solve fails.
    pub fn solve_shorted_bracketed(&self) -> Result<ShortedPorts, BridgeError> {
        self.shorted(None, false)
    }

    fn shorted(
        &self,
        warm: Option<[f64; 2]>,
        use_newton: bool,
    ) -> Result<ShortedPorts, BridgeError> {
        super::calls::count();
        let (p, r) = (self.supply_pa, self.return_pa);
        let sealed = self.chamber_sealed(1) && self.chamber_sealed(2);
        let g_ref = self.conductance_scale();
        let start = warm.unwrap_or([p, 0.5 * (p + r)]);
        let eval = |z: &Vector2<f64>| {
            let (ps, pm) = (z[0], z[1]);
            let f = self.flows(ps, pm, pm);
            let p_mag = self.pressure_magnitude(&[ps, pm]);
            let (r0, g_sigma, tol0) = self.supply_row(&f, ps);
            let (ga, gb, gc, gd) = (f.g(Edge::A), f.g(Edge::B), f.g(Edge::C), f.g(Edge::D));
            let mut e = SystemEval {
                residual: Vector2::new(
                    r0,
                    f.q(Edge::B) + f.q(Edge::C) - f.q(Edge::A) - f.q(Edge::D),
                ),
                jacobian: Matrix2::new(g_sigma - gb - gc, gb + gc, gb + gc, -(ga + gb + gc + gd)),
                tolerance: Vector2::new(tol0, Self::flow_tolerance(&f, &Edge::ALL, false)),
            };
            if sealed {
                e.residual[1] = (0.5 * (ps + r) - pm) * g_ref;
                e.jacobian[(1, 0)] = 0.5 * g_ref;
                e.jacobian[(1, 1)] = -g_ref;
                e.tolerance[1] = ROUNDOFF_FACTOR * p_mag * g_ref + 1e-300;
            }
            e
        };
        let weight = Vector2::repeat(1.0 / self.flow_scale_m3_s());
        let (lo, hi) = (r.min(p), r.max(p));
        let pinned = self.restriction.is_none();
        let project = |z: &mut Vector2<f64>| {
            z[0] = if pinned { p } else { z[0].clamp(lo, hi) };
            z[1] = z[1].clamp(lo.min(z[0]), hi.min(z[0]).max(lo.min(z[0])));
        };
        let newton = if use_newton {
            solver::newton(
                Vector2::from(start),
                &weight,
                NEWTON_MAX_ITER,
                eval,
                project,
            )
        } else {
            None
        };
        let (z, iterations, method, termination) = match newton {
            Some(rep) => (
                [rep.solution[0], rep.solution[1]],
                rep.iterations,
                SolveMethod::Newton,
                rep.termination,
            ),
            None => {
                let (z, evals) = self.shorted_bracketed()?;
                (z, evals, SolveMethod::Bracketed, Termination::Converged)
            }
        };
        let f = self.flows(z[0], z[1], z[1]);
        let e = eval(&Vector2::from(z));
        let report = report_of(&e.residual, &e.tolerance, method, iterations, termination);
        debug_assert!(
            report.residual_ratio <= 2.0,
            "shorted solve residual {report:?}"
        );
        Ok(ShortedPorts {
            ps_pa: z[0],
            pm_pa: z[1],
            edge_flows_m3_s: f.edges.map(|q| q.flow_m3_s),
            report,
        })
    }

    /// Nested bracketed solve of the shorted bridge: outer Ps, inner Pm.
    fn shorted_bracketed(&self) -> Result<([f64; 2], u32), BridgeError> {
        let mut evals = 0;
        let rho = self.density_kg_m3;
        let r = self.return_pa;
        let [a, b, c, d] = self.edges;
        let mut inner = |ps: f64| -> Result<(f64, f64), BridgeError> {
            if self.chamber_sealed(1) && self.chamber_sealed(2) {
                let pm = 0.5 * (ps + r);
                return Ok((pm, pm));
            }
            let f = |pm: f64| {
                b.flow(ps - pm, rho).flow_m3_s + c.flow(ps - pm, rho).flow_m3_s
                    - a.flow(pm - r, rho).flow_m3_s
                    - d.flow(pm - r, rho).flow_m3_s
            };
            let (lo, hi) = ordered_bracket(r, ps);
            let mut counted = |pm| {
                evals += 1;
                f(pm)
            };
            let pm = root(&mut counted, lo, hi, "port pressure")?;
            Ok((pm, pm))
        };
        let ps = self.supply_node_pressure(&mut inner, false)?;
        let (pm, _) = inner(ps)?;
        Ok(([ps, pm], evals))
    }
}

/// `[lo, hi]` from two pressures, widened to a non-empty interval.
fn ordered_bracket(a: f64, b: f64) -> (f64, f64) {
    let (lo, hi) = (a.min(b), a.max(b));
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    }
}

/// Brent root to the rounding of the root itself (the fallback's flows can be many
/// decades below any a-priori flow scale, so no residual tolerance is used).
fn root(
    f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    what: &'static str,
) -> Result<f64, BridgeError> {
    solver::brent(f, lo, hi, 0.0, 0.0)
        .map(|rep| rep.root)
        .map_err(|source| BridgeError::NotConverged { what, source })
}

/// Convergence report from a final residual and its tolerances.
pub(crate) fn report_of<const N: usize>(
    residual: &nalgebra::SVector<f64, N>,
    tolerance: &nalgebra::SVector<f64, N>,
    method: SolveMethod,
    iterations: u32,
    termination: Termination,
) -> SolveReport {
    let residual_ratio = residual
        .iter()
        .zip(tolerance.iter())
        .map(|(r, t)| r.abs() / t)
        .fold(0.0, f64::max);
    SolveReport {
        method,
        iterations,
        residual_ratio,
        max_flow_residual_m3_s: residual.amax(),
        termination,
    }
}
