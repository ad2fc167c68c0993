//! Two bodies in tandem on one rod (SPEC §13): each on its own hydraulic circuit and
//! metered by its own valve, body 2's valve offset by the desynchronisation `δ`. The
//! common speed (E15), the zero-force openings, the force fighting of a rod at rest, and a
//! lost circuit.

use nalgebra::{SMatrix, SVector};

use super::bridge::{Bridge, BridgeError, FLOW_REL_TOL};
use super::jack::{Jack, MotionRegime};
use super::servo::Servo;
use super::solver::{self, SystemEval};

/// Newton iterations before the bracketed fallback takes over.
const NEWTON_MAX_ITER: u32 = 60;

/// The tandem servo: body 1 (the design), body 2 (the same design unless overridden) and
/// the desynchronisation at the spool `δ` (m): body 2's valve sees `clamp(X + δ, ±x_max)`.
/// The load acts on the common rod: it is body 1's `jack.load_n` (body 2's is ignored).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tandem {
    /// Body 1.
    pub body1: Servo,
    /// Body 2.
    pub body2: Servo,
    /// Desynchronisation at the spool `δ` (m).
    pub desync_m: f64,
}

/// The common steady motion of the rod (E15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TandemMotion {
    /// Rod speed (m/s), positive extension.
    pub speed_m_s: f64,
    /// Extending, retracting, or at rest inside the seals' friction.
    pub regime: MotionRegime,
    /// Each body's chamber pressures `[P1, P2]` (Pa).
    pub pressures_pa: [[f64; 2]; 2],
    /// Each body's hydraulic force `P1·S1 − P2·S2` (N).
    pub forces_n: [f64; 2],
}

/// The rod at rest with no motion: where the bodies balance and how hard they fight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FightPoint {
    /// Body 1's spool opening `X` at which `F1(X) + F2(X + δ) = F_L` (m).
    pub opening_m: f64,
    /// Each body's ports-blocked force there (N).
    pub forces_n: [f64; 2],
    /// What each body pushes against the other, `(F1 − F2)/2` (N).
    pub fight_n: f64,
}

impl Servo {
    /// Ports-blocked force of the body at spool opening `X`, `P1·S1 − P2·S2` (N): increasing
    /// in `X`.
    ///
    /// # Errors
    /// [`BridgeError`] if the blocked solve fails.
    pub fn blocked_force_n(&self, x_m: f64) -> Result<f64, BridgeError> {
        let b = self.bridge_at(x_m).solve_blocked(None)?;
        Ok(b.p1_pa * self.jack.s1_m2 - b.p2_pa * self.jack.s2_m2)
    }

    /// The zero-force opening `x_F0` (m) of the body: where its ports-blocked force equals
    /// `load_n` (the rest point of a frictionless loop). `None` when the force does not
    /// reach `load_n` within ±x_max.
    ///
    /// # Errors
    /// [`BridgeError`] if a solve fails.
    pub fn zero_force_opening_m(&self, load_n: f64) -> Result<Option<f64>, BridgeError> {
        let x_max = self.valve.x_max_m;
        opening_where(|x| Ok(self.blocked_force_n(x)? - load_n), -x_max, x_max)
    }

    /// The body with its circuit lost (SPEC §13): its test piston bypasses the chambers to
    /// return, so it gives no force, but its seals still rub on the rod — the other body
    /// `driver` then moves the rod against both bodies' seals.
    #[must_use]
    pub fn driving_alone(driver: &Servo, lost: &Servo) -> Servo {
        let mut s = *driver;
        s.jack = Jack {
            friction_ext_n: driver.jack.friction_ext_n + lost.jack.friction_ext_n,
            friction_ret_n: driver.jack.friction_ret_n + lost.jack.friction_ret_n,
            ..driver.jack
        };
        s
    }
}

/// The root in `[lo, hi]` of an increasing `f`, `None` when `f` keeps one sign there.
///
/// # Errors
/// `f`'s own [`BridgeError`], or [`BridgeError::NotConverged`] when the root search
/// fails on a bracket that has a root (not expected).
fn opening_where(
    mut f: impl FnMut(f64) -> Result<f64, BridgeError>,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, BridgeError> {
    let (f_lo, f_hi) = (f(lo)?, f(hi)?);
    if f_lo > 0.0 || f_hi < 0.0 {
        return Ok(None);
    }
    let mut failure = None;
    let root = solver::brent(
        |x| match f(x) {
            Ok(v) => v,
            Err(e) => {
                failure = Some(e);
                f64::NAN
            }
        },
        lo,
        hi,
        1e-12 * (hi - lo).abs(),
        0.0,
    );
    if let Some(e) = failure {
        return Err(e);
    }
    root.map(|r| Some(r.root))
        .map_err(|source| BridgeError::NotConverged {
            what: "ports-blocked force balance",
            source,
        })
}

impl Tandem {
    /// Body 2's spool opening for body 1's `X` (m): `clamp(X + δ, ±x_max)`, each spool
    /// stopping on its own sleeve.
    #[must_use]
    pub fn body2_opening_m(&self, x_m: f64) -> f64 {
        let x_max = self.body2.valve.x_max_m;
        (x_m + self.desync_m).clamp(-x_max, x_max)
    }

    fn bodies(&self, x_m: f64) -> [(Servo, f64); 2] {
        [(self.body1, x_m), (self.body2, self.body2_opening_m(x_m))]
    }

    /// Both bodies' chamber pressures and forces with the rod moving at `v` (m/s).
    fn at_speed(&self, x_m: f64, v: f64) -> Result<([[f64; 2]; 2], [f64; 2]), BridgeError> {
        let mut pressures = [[0.0; 2]; 2];
        let mut forces = [0.0; 2];
        let mut evals = 0;
        for (k, (servo, x)) in self.bodies(x_m).into_iter().enumerate() {
            let [_, p1, p2] = servo
                .bridge_at(x)
                .pressures_at_speed(&servo.jack, v, &mut evals)?;
            pressures[k] = [p1, p2];
            forces[k] = p1 * servo.jack.s1_m2 - p2 * servo.jack.s2_m2;
        }
        Ok((pressures, forces))
    }

    /// The common steady motion at body 1's opening `X`, SPEC E15: the speed `v` at which
    /// `Σ_k (P1k·S1 − P2k·S2) − F_L = Σ_k F_ext,k` (extending) or `−Σ_k F_ret,k`
    /// (retracting), each body's pressures from E12 at its own opening with its own
    /// restriction; at rest when the total stall force lies inside the seals' friction.
    ///
    /// # Errors
    /// [`BridgeError`] if a solve fails.
    pub fn motion(&self, x_m: f64) -> Result<TandemMotion, BridgeError> {
        self.motion_with(x_m, true)
    }

    /// [`Tandem::motion`] by the nested bracketed solves alone (the fallback of the Newton
    /// path), public so that tests can cross-check the two.
    ///
    /// # Errors
    /// [`BridgeError`] if a solve fails.
    pub fn motion_bracketed(&self, x_m: f64) -> Result<TandemMotion, BridgeError> {
        self.motion_with(x_m, false)
    }

    fn motion_with(&self, x_m: f64, use_newton: bool) -> Result<TandemMotion, BridgeError> {
        let load = self.body1.jack.load_n;
        let (j1, j2) = (self.body1.jack, self.body2.jack);
        let friction_ext = j1.friction_ext_n + j2.friction_ext_n;
        let friction_ret = j1.friction_ret_n + j2.friction_ret_n;
        let bodies = self.bodies(x_m);
        let bridges = bodies.map(|(servo, x)| servo.bridge_at(x));
        let stalls = [
            bridges[0].solve_blocked(None)?,
            bridges[1].solve_blocked(None)?,
        ];
        let p0 = stalls.map(|b| [b.p1_pa, b.p2_pa]);
        let f0 =
            [0, 1].map(|k| p0[k][0] * bodies[k].0.jack.s1_m2 - p0[k][1] * bodies[k].0.jack.s2_m2);
        let stall = f0[0] + f0[1] - load;
        let at_rest = |regime| TandemMotion {
            speed_m_s: 0.0,
            regime,
            pressures_pa: p0,
            forces_n: f0,
        };
        if bridges
            .iter()
            .any(|b| b.chamber_sealed(1) || b.chamber_sealed(2))
        {
            return Ok(at_rest(MotionRegime::Locked));
        }
        let (regime, target, direction) = if stall > friction_ext {
            (MotionRegime::Extending, friction_ext, 1.0)
        } else if stall < -friction_ret {
            (MotionRegime::Retracting, -friction_ret, -1.0)
        } else {
            return Ok(at_rest(MotionRegime::Stalled));
        };
        let newton = if use_newton {
            let start = [
                stalls[0].ps_pa,
                stalls[0].p1_pa,
                stalls[0].p2_pa,
                stalls[1].ps_pa,
                stalls[1].p1_pa,
                stalls[1].p2_pa,
                0.0,
            ];
            self.motion_newton(&bodies, &bridges, start, target, direction)
        } else {
            None
        };
        let (speed_m_s, pressures_pa, forces_n) = match newton {
            Some(z) => {
                let pressures = [[z[1], z[2]], [z[4], z[5]]];
                let forces = [0, 1].map(|k| {
                    pressures[k][0] * bodies[k].0.jack.s1_m2
                        - pressures[k][1] * bodies[k].0.jack.s2_m2
                });
                (z[6], pressures, forces)
            }
            None => {
                let v = self.speed_bracketed(x_m, target, direction)?;
                let (pressures, forces) = self.at_speed(x_m, v)?;
                (v, pressures, forces)
            }
        };
        Ok(TandemMotion {
            speed_m_s,
            regime,
            pressures_pa,
            forces_n,
        })
    }

    /// Damped Newton on the seven unknowns `(Ps, P1, P2)` of each body and the common `v`:
    /// each body's three node rows of E12 and the summed force row of E15. `None` when it
    /// does not converge (the caller falls back to the bracketed solve).
    fn motion_newton(
        &self,
        bodies: &[(Servo, f64); 2],
        bridges: &[Bridge; 2],
        start: [f64; 7],
        target_n: f64,
        direction: f64,
    ) -> Option<[f64; 7]> {
        let load_n = self.body1.jack.load_n;
        let jacks = [bodies[0].0.jack, bodies[1].0.jack];
        let q_scale = bridges[0]
            .flow_scale_m3_s()
            .max(bridges[1].flow_scale_m3_s());
        let drop = bridges
            .iter()
            .map(|b| (b.supply_pa - b.return_pa).abs())
            .fold(1.0, f64::max);
        let area = jacks.iter().map(|j| j.s1_m2.max(j.s2_m2)).sum::<f64>();
        let force_scale = drop * area + load_n.abs() + target_n.abs();
        let force_to_flow = q_scale / force_scale;
        let eval = |z: &SVector<f64, 7>| {
            let mut residual = SVector::<f64, 7>::zeros();
            let mut jacobian = SMatrix::<f64, 7, 7>::zeros();
            let mut tolerance = SVector::<f64, 7>::zeros();
            let v = z[6];
            let mut force = -load_n - target_n;
            let mut p_mag = 0.0_f64;
            for k in 0..2 {
                let o = 3 * k;
                let (jack, b) = (&jacks[k], &bridges[k]);
                let rows = b.moving_rows(jack, z[o], z[o + 1], z[o + 2], v);
                for i in 0..3 {
                    residual[o + i] = rows.residual[i];
                    tolerance[o + i] = rows.tolerance[i];
                    for j in 0..3 {
                        jacobian[(o + i, o + j)] = rows.jacobian[i][j];
                    }
                    jacobian[(o + i, 6)] = rows.jacobian[i][3];
                }
                force += jack.net_force_n(z[o + 1], z[o + 2], 0.0);
                jacobian[(6, o + 1)] = jack.s1_m2 * force_to_flow;
                jacobian[(6, o + 2)] = -jack.s2_m2 * force_to_flow;
                p_mag = p_mag.max(rows.pressure_magnitude_pa);
            }
            residual[6] = force * force_to_flow;
            tolerance[6] =
                (FLOW_REL_TOL * force_scale + 64.0 * f64::EPSILON * p_mag * area) * force_to_flow;
            SystemEval {
                residual,
                jacobian,
                tolerance,
            }
        };
        let weight = SVector::<f64, 7>::repeat(1.0 / q_scale);
        // Without restriction a body's supply node is its supply: Ps = P exactly.
        let pinned = bridges.map(|b| b.restriction.is_none().then_some(b.supply_pa));
        let project = |z: &mut SVector<f64, 7>| {
            for (k, p) in pinned.iter().enumerate() {
                if let Some(p) = p {
                    z[3 * k] = *p;
                }
            }
            if z[6] * direction < 0.0 {
                z[6] = 0.0;
            }
        };
        let report = solver::newton(
            SVector::from(start),
            &weight,
            NEWTON_MAX_ITER,
            eval,
            project,
        )?;
        let z = report.solution;
        Some(std::array::from_fn(|i| z[i]))
    }

    /// The common speed by a bracketed Brent solve on `v` of the summed force, each body's
    /// pressures at `v` by its nested bracketed solves.
    fn speed_bracketed(&self, x_m: f64, target: f64, direction: f64) -> Result<f64, BridgeError> {
        let load = self.body1.jack.load_n;
        let j1 = self.body1.jack;
        let mut failure = None;
        let mut net = |v: f64| match self.at_speed(x_m, v) {
            Ok((_, f)) => f[0] + f[1] - load - target,
            Err(e) => {
                failure = Some(e);
                f64::NAN
            }
        };
        // A speed scale from body 1's full-open turbulent flow.
        let bridge = self.body1.bridge_at(x_m);
        let v_guess = bridge.flow_scale_m3_s() / j1.s1_m2.min(j1.s2_m2);
        let (lo, hi) = if direction > 0.0 {
            (0.0, v_guess)
        } else {
            (-v_guess, 0.0)
        };
        let root = solver::expand_bracket(&mut net, lo, hi, true).and_then(|(lo, hi)| {
            solver::brent(
                &mut net,
                lo,
                hi,
                0.0,
                1e-12 * (target.abs() + load.abs() + 1.0),
            )
        });
        if let Some(e) = failure {
            return Err(e);
        }
        Ok(root
            .map_err(|source| BridgeError::NotConverged {
                what: "tandem rod speed",
                source,
            })?
            .root)
    }

    /// The rod at rest, no load: the opening where the two bodies' ports-blocked forces
    /// balance, `F1(X) + F2(X + δ) = F_L`, and the fight force `(F1 − F2)/2` there. `None`
    /// when they do not balance within ±x_max.
    ///
    /// # Errors
    /// [`BridgeError`] if a solve fails.
    pub fn fight(&self) -> Result<Option<FightPoint>, BridgeError> {
        let load = self.body1.jack.load_n;
        let forces = |x: f64| -> Result<[f64; 2], BridgeError> {
            Ok([
                self.body1.blocked_force_n(x)?,
                self.body2.blocked_force_n(self.body2_opening_m(x))?,
            ])
        };
        let x_max = self.body1.valve.x_max_m;
        let Some(x) = opening_where(|x| forces(x).map(|f| f[0] + f[1] - load), -x_max, x_max)?
        else {
            return Ok(None);
        };
        let f = forces(x)?;
        Ok(Some(FightPoint {
            opening_m: x,
            forces_n: f,
            fight_n: 0.5 * (f[0] - f[1]),
        }))
    }

    /// Desynchronisation at the lever as measured on the bench (each body alone, the
    /// centres of the two slow cycles), `G·|x_F0,1 − (x_F0,2 − δ)|` (m); `None` when a body
    /// has no zero-force opening.
    ///
    /// # Errors
    /// [`BridgeError`] if a solve fails.
    pub fn desync_at_lever_m(&self) -> Result<Option<f64>, BridgeError> {
        let load = self.body1.jack.load_n;
        let x1 = self.body1.zero_force_opening_m(load)?;
        let x2 = self.body2.zero_force_opening_m(load)?;
        Ok(x1
            .zip(x2)
            .map(|(a, b)| self.body1.lever_ratio * (a - (b - self.desync_m)).abs()))
    }
}
