//! Asymmetric jack in steady motion (SPEC §7): speed gain and load/speed diagram from the
//! full four-orifice bridge with restriction, equations E12–E13.

use nalgebra::{Matrix4, Vector4};

use super::bridge::{BlockedPorts, Bridge, BridgeError, SolveMethod, SolveReport, report_of};
use super::orifice::Edge;
use super::solver::{self, SystemEval, Termination};

/// Gauge pressure below which a chamber is reported as cavitating (Pa), SPEC §7.
pub const CAVITATION_GAUGE_PA: f64 = -1.0e5;

/// One jack body. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jack {
    /// Extension (large) chamber area `S1` (m²).
    pub s1_m2: f64,
    /// Retraction (small) chamber area `S2` (m²).
    pub s2_m2: f64,
    /// Seal friction opposing extension `F_ext` (N).
    pub friction_ext_n: f64,
    /// Seal friction opposing retraction `F_ret` (N).
    pub friction_ret_n: f64,
    /// External load `F_L` (N), positive opposes extension.
    pub load_n: f64,
}

impl Jack {
    /// Hydraulic force minus load, `P1·S1 − P2·S2 − F_L` (N), the left side of E13.
    #[must_use]
    pub fn net_force_n(&self, p1_pa: f64, p2_pa: f64, load_n: f64) -> f64 {
        p1_pa * self.s1_m2 - p2_pa * self.s2_m2 - load_n
    }
}

/// Chamber areas that hold required forces at full pressure (SPEC E19, the study's eqs
/// 5–9). SI units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct JackSizing {
    /// Extension chamber area `S1` (m²).
    pub s1_m2: f64,
    /// Retraction chamber area `S2` (m²).
    pub s2_m2: f64,
}

impl JackSizing {
    /// The asymmetry ratio `α = S1/S2`.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        self.s1_m2 / self.s2_m2
    }
}

/// E19: the areas of one body whose full-pressure forces are `f_ext_n` (extension,
/// `S1·P − S2·R`) and `f_ret_n` (retraction, `S2·P − S1·R`), supply `P`, return `R`:
/// `S1 = (F_ext·P + F_ret·R)/(P² − R²)`, `S2 = (F_ret·P + F_ext·R)/(P² − R²)`.
///
/// # Errors
/// A supply not above the return's magnitude (`P² − R² ≤ 0`), or forces that give an
/// area ≤ 0, each named with its value.
pub fn size_jack(
    f_ext_n: f64,
    f_ret_n: f64,
    supply_pa: f64,
    return_pa: f64,
) -> Result<JackSizing, JackSizingError> {
    let (p, r) = (supply_pa, return_pa);
    let det = p * p - r * r;
    if !(det > 0.0 && p > 0.0) {
        return Err(JackSizingError::Supply {
            supply_pa: p,
            return_pa: r,
        });
    }
    let s = JackSizing {
        s1_m2: (f_ext_n * p + f_ret_n * r) / det,
        s2_m2: (f_ret_n * p + f_ext_n * r) / det,
    };
    if !(s.s1_m2 > 0.0 && s.s2_m2 > 0.0 && s.s1_m2.is_finite() && s.s2_m2.is_finite()) {
        return Err(JackSizingError::Areas {
            f_ext_n,
            f_ret_n,
            s1_m2: s.s1_m2,
            s2_m2: s.s2_m2,
        });
    }
    Ok(s)
}

/// Why E19 gives no jack, each figure named with its value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JackSizingError {
    /// A supply not above the return's magnitude (`P² − R² ≤ 0`).
    #[error(
        "supply {} bar, return {} bar: the supply must exceed the return's magnitude",
        .supply_pa / 1e5,
        .return_pa / 1e5
    )]
    Supply {
        /// Supply pressure (Pa).
        supply_pa: f64,
        /// Return pressure (Pa).
        return_pa: f64,
    },
    /// Forces that give an area ≤ 0.
    #[error(
        "forces {f_ext_n} N extension, {f_ret_n} N retraction give S1 = {:.4} mm², \
         S2 = {:.4} mm²: both must be positive",
        .s1_m2 * 1e6,
        .s2_m2 * 1e6
    )]
    Areas {
        /// Extension force (N).
        f_ext_n: f64,
        /// Retraction force (N).
        f_ret_n: f64,
        /// The extension area it gives (m²).
        s1_m2: f64,
        /// The retraction area it gives (m²).
        s2_m2: f64,
    },
}

/// Which branch of E13 holds at an operating point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionRegime {
    /// v > 0, `P1·S1 − P2·S2 − F_L = F_ext`.
    Extending,
    /// v < 0, `P1·S1 − P2·S2 − F_L = −F_ret`.
    Retracting,
    /// The stall force lies within [−F_ret, F_ext]: v = 0 (friction dead band).
    Stalled,
    /// A chamber is sealed (both edges zero area): the jack cannot move.
    Locked,
}

/// Steady motion of the jack at one spool opening and load (SPEC §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Speed `v` (m/s), positive extension.
    pub speed_m_s: f64,
    /// Valve supply node pressure `Ps` (Pa).
    pub ps_pa: f64,
    /// Chamber 1 pressure (Pa).
    pub p1_pa: f64,
    /// Chamber 2 pressure (Pa).
    pub p2_pa: f64,
    /// Branch of E13.
    pub regime: MotionRegime,
    /// A chamber is below −1 bar gauge at the solution (a warning, SPEC §7).
    pub cavitation: bool,
    /// Convergence report.
    pub report: SolveReport,
}

/// The node rows of one moving body (see [`Bridge::moving_rows`]).
pub(crate) struct MovingRows {
    /// Supply node, chamber 1, chamber 2 residuals (m³/s).
    pub residual: [f64; 3],
    /// Their derivatives in `(Ps, P1, P2, v)`.
    pub jacobian: [[f64; 4]; 3],
    /// Their tolerances (m³/s).
    pub tolerance: [f64; 3],
    /// Largest pressure magnitude around the bridge (Pa).
    pub pressure_magnitude_pa: f64,
}

/// Newton iterations before the bracketed fallback takes over.
const NEWTON_MAX_ITER: u32 = 60;

impl Bridge {
    /// Steady motion of `jack` under `load_n` (N), SPEC E12–E13. `stall` is the ports-blocked
    /// solution at the same opening (it gives the stall force); `warm` a previous moving
    /// solution (Ps, P1, P2, v) in the same direction.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if even the bracketed fallback fails.
    pub fn solve_motion(
        &self,
        jack: &Jack,
        load_n: f64,
        stall: &BlockedPorts,
        warm: Option<[f64; 4]>,
    ) -> Result<Motion, BridgeError> {
        self.motion(jack, load_n, stall, warm, true)
    }

    /// Steady motion by the nested bracketed solves alone (the fallback of
    /// [`Bridge::solve_motion`]), public so that tests can cross-check the Newton path.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if a bracketed solve fails.
    pub fn solve_motion_bracketed(
        &self,
        jack: &Jack,
        load_n: f64,
        stall: &BlockedPorts,
    ) -> Result<Motion, BridgeError> {
        self.motion(jack, load_n, stall, None, false)
    }

    fn motion(
        &self,
        jack: &Jack,
        load_n: f64,
        stall: &BlockedPorts,
        warm: Option<[f64; 4]>,
        use_newton: bool,
    ) -> Result<Motion, BridgeError> {
        super::calls::count();
        if self.chamber_sealed(1) || self.chamber_sealed(2) {
            return Ok(at_rest(stall, MotionRegime::Locked));
        }
        let Some((regime, target_n)) = moving_regime(jack, load_n, stall) else {
            return Ok(at_rest(stall, MotionRegime::Stalled));
        };
        let direction = if regime == MotionRegime::Extending {
            1.0
        } else {
            -1.0
        };
        let start = warm.filter(|w| w[3] * direction >= 0.0).unwrap_or([
            stall.ps_pa,
            stall.p1_pa,
            stall.p2_pa,
            0.0,
        ]);

        let q_scale = self.flow_scale_m3_s();
        let drop = (self.supply_pa - self.return_pa).abs().max(1.0);
        let force_scale_n = drop * jack.s1_m2.max(jack.s2_m2) + load_n.abs() + target_n.abs();
        let force = ForceRow {
            load_n,
            target_n,
            force_scale_n,
            // Force row scaled into flow units so that one merit weighs every row alike.
            force_to_flow: q_scale / force_scale_n,
        };
        let eval = |z: &Vector4<f64>| self.motion_system(jack, &force, z);
        let weight = Vector4::repeat(1.0 / q_scale);
        // Without restriction the supply node is the supply: Ps = P exactly.
        let pinned = self.restriction.is_none().then_some(self.supply_pa);
        let project = |z: &mut Vector4<f64>| {
            if let Some(p) = pinned {
                z[0] = p;
            }
            if z[3] * direction < 0.0 {
                z[3] = 0.0;
            }
        };
        let newton = if use_newton {
            solver::newton(
                Vector4::from(start),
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
                [
                    rep.solution[0],
                    rep.solution[1],
                    rep.solution[2],
                    rep.solution[3],
                ],
                rep.iterations,
                SolveMethod::Newton,
                rep.termination,
            ),
            None => {
                let (z, evals) = self.motion_bracketed(jack, load_n, target_n, direction)?;
                (z, evals, SolveMethod::Bracketed, Termination::Converged)
            }
        };
        let e = eval(&Vector4::from(z));
        let report = report_of(&e.residual, &e.tolerance, method, iterations, termination);
        debug_assert!(
            report.residual_ratio <= 2.0,
            "motion solve residual {report:?}"
        );
        Ok(Motion {
            speed_m_s: z[3],
            ps_pa: z[0],
            p1_pa: z[1],
            p2_pa: z[2],
            regime,
            cavitation: z[1] < CAVITATION_GAUGE_PA || z[2] < CAVITATION_GAUGE_PA,
            report,
        })
    }

    /// The three node rows of E12 for a body moving at `v` (m/s) — supply node
    /// `Q_σ − Q_b − Q_c`, chamber 1 `Q_b − Q_a − v·S1`, chamber 2 `Q_c − Q_d + v·S2` — with
    /// their derivatives in `(Ps, P1, P2, v)` and tolerances. The one place these rows are
    /// written: the single-body motion and the tandem (E15) both assemble them.
    pub(crate) fn moving_rows(&self, jack: &Jack, ps: f64, p1: f64, p2: f64, v: f64) -> MovingRows {
        let (s1, s2) = (jack.s1_m2, jack.s2_m2);
        let f = self.flows(ps, p1, p2);
        let (r0, g_sigma, tol0) = self.supply_row(&f, ps);
        let (ga, gb, gc, gd) = (f.g(Edge::A), f.g(Edge::B), f.g(Edge::C), f.g(Edge::D));
        MovingRows {
            residual: [
                r0,
                f.q(Edge::B) - f.q(Edge::A) - v * s1,
                f.q(Edge::C) - f.q(Edge::D) + v * s2,
            ],
            jacobian: [
                [g_sigma - gb - gc, gb, gc, 0.0],
                [gb, -gb - ga, 0.0, -s1],
                [gc, 0.0, -gc - gd, s2],
            ],
            tolerance: [
                tol0,
                Self::flow_tolerance(&f, &[Edge::A, Edge::B], false)
                    + 4.0 * f64::EPSILON * (v * s1).abs(),
                Self::flow_tolerance(&f, &[Edge::C, Edge::D], false)
                    + 4.0 * f64::EPSILON * (v * s2).abs(),
            ],
            pressure_magnitude_pa: self.pressure_magnitude(&[ps, p1, p2]),
        }
    }

    /// The node pressures `[Ps, P1, P2]` (Pa) with the jack moving at `v` (m/s), SPEC E12
    /// (`Q_b − Q_a = v·S1`, `Q_c − Q_d = −v·S2`, `Q_σ = Q_b + Q_c`), by nested bracketed
    /// solves of the monotone node residuals; `evals` counts the flow evaluations. At
    /// `v = 0` this is the ports-blocked solution.
    ///
    /// # Errors
    /// [`BridgeError::NotConverged`] if a bracketed solve fails.
    pub fn pressures_at_speed(
        &self,
        jack: &Jack,
        v: f64,
        evals: &mut u32,
    ) -> Result<[f64; 3], BridgeError> {
        let mut inner = |ps: f64| -> Result<(f64, f64), BridgeError> {
            let p1 = self.chamber_pressure(Edge::B, Edge::A, ps, v * jack.s1_m2, evals)?;
            let p2 = self.chamber_pressure(Edge::C, Edge::D, ps, -v * jack.s2_m2, evals)?;
            Ok((p1, p2))
        };
        let ps = self.supply_node_pressure(&mut inner, true)?;
        let (p1, p2) = inner(ps)?;
        Ok([ps, p1, p2])
    }

    /// The motion system at `z` = (Ps, P1, P2, v): the bridge's flow rows and the force
    /// balance (E12 and E13), the force row scaled into flow units, with its Jacobian and
    /// tolerances.
    fn motion_system(&self, jack: &Jack, force: &ForceRow, z: &Vector4<f64>) -> SystemEval<4> {
        let (s1, s2) = (jack.s1_m2, jack.s2_m2);
        let (load_n, target_n, force_to_flow) = (force.load_n, force.target_n, force.force_to_flow);
        let (p1, p2, v) = (z[1], z[2], z[3]);
        let rows = self.moving_rows(jack, z[0], p1, p2, v);
        let force_tol = super::bridge::FLOW_REL_TOL * force.force_scale_n
            + 64.0 * f64::EPSILON * rows.pressure_magnitude_pa * (s1 + s2);
        let (r, j, t) = (rows.residual, rows.jacobian, rows.tolerance);
        SystemEval {
            // E12 and E13.
            residual: Vector4::new(
                r[0],
                r[1],
                r[2],
                (jack.net_force_n(p1, p2, load_n) - target_n) * force_to_flow,
            ),
            jacobian: Matrix4::new(
                j[0][0],
                j[0][1],
                j[0][2],
                j[0][3],
                j[1][0],
                j[1][1],
                j[1][2],
                j[1][3],
                j[2][0],
                j[2][1],
                j[2][2],
                j[2][3],
                0.0,
                s1 * force_to_flow,
                -s2 * force_to_flow,
                0.0,
            ),
            tolerance: Vector4::new(t[0], t[1], t[2], force_tol * force_to_flow),
        }
    }

    /// Nested bracketed motion solve: outer speed v (the net force is decreasing in v),
    /// inner supply node and chambers with the jack's flow demands.
    fn motion_bracketed(
        &self,
        jack: &Jack,
        load_n: f64,
        target_n: f64,
        direction: f64,
    ) -> Result<([f64; 4], u32), BridgeError> {
        let mut evals = 0;
        let state = |v: f64, evals: &mut u32| self.pressures_at_speed(jack, v, evals);
        let mut failure = None;
        let mut force = |v: f64| match state(v, &mut evals) {
            Ok([_, p1, p2]) => jack.net_force_n(p1, p2, load_n) - target_n,
            Err(e) => {
                failure = Some(e);
                f64::NAN
            }
        };
        let v_guess = self.flow_scale_m3_s() / jack.s1_m2.min(jack.s2_m2);
        let (lo, hi) = if direction > 0.0 {
            (0.0, v_guess)
        } else {
            (-v_guess, 0.0)
        };
        let result = solver::expand_bracket(&mut force, lo, hi, true).and_then(|(lo, hi)| {
            solver::brent(
                &mut force,
                lo,
                hi,
                0.0,
                1e-12 * (target_n.abs() + load_n.abs() + 1.0),
            )
        });
        if let Some(e) = failure {
            return Err(e);
        }
        let v = result
            .map_err(|source| BridgeError::NotConverged {
                what: "jack speed",
                source,
            })?
            .root;
        let [ps, p1, p2] = state(v, &mut evals)?;
        Ok(([ps, p1, p2, v], evals))
    }
}

/// The jack at rest at the stall pressures (`regime`: locked or stalled).
fn at_rest(stall: &BlockedPorts, regime: MotionRegime) -> Motion {
    Motion {
        speed_m_s: 0.0,
        ps_pa: stall.ps_pa,
        p1_pa: stall.p1_pa,
        p2_pa: stall.p2_pa,
        regime,
        cavitation: false,
        report: SolveReport {
            method: SolveMethod::Direct,
            ..stall.report
        },
    }
}

/// The force row of the motion system: the load, the friction the net force balances
/// in motion, and the scales that bring the row to flow units.
struct ForceRow {
    load_n: f64,
    /// The seal friction the net force equals in motion, signed as the motion (N).
    target_n: f64,
    force_scale_n: f64,
    /// The force row's scale into flow units, q_scale / force_scale_n (m³/s per N).
    force_to_flow: f64,
}

/// The direction the jack moves from the stall pressures, with the friction the net
/// force balances then (N); `None` when the net force is within the seals' friction.
fn moving_regime(jack: &Jack, load_n: f64, stall: &BlockedPorts) -> Option<(MotionRegime, f64)> {
    let stall_force = jack.net_force_n(stall.p1_pa, stall.p2_pa, load_n);
    if stall_force > jack.friction_ext_n {
        Some((MotionRegime::Extending, jack.friction_ext_n))
    } else if stall_force < -jack.friction_ret_n {
        Some((MotionRegime::Retracting, -jack.friction_ret_n))
    } else {
        None
    }
}
