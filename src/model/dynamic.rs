//! The dynamic closed loop (SPEC §9 and §15): body position and speed, chamber pressures
//! with compressibility (`dP/dt = β/V·(Q ∓ S·ė)`), each body's supply node behind its
//! restriction with a small volume, the moving mass, the seals' friction smoothed over
//! ~1 mm/s, the external load and spring, the anchorage and the end stops, the lever
//! backlash.
//!
//! Two forms share one body's hydraulics ([`LoopBody`]) and the rod's mechanics
//! ([`mechanics`]):
//! - [`Dynamic`]: one body on the rod, state `[y, ẏ, P1, P2, Ps]` (SPEC §9; also a lost
//!   circuit's driver and a seized main spool, SPEC §15);
//! - [`DynamicTandem`]: both bodies on one rod, state
//!   `[y, ẏ, P1₁, P2₁, Ps₁, P1₂, P2₂, Ps₂]`, body 2's valve at `clamp(X + δ, ±x_max)`
//!   (SPEC §15 with E15's conventions: the rod load is body 1's `jack.load_n`; `M`, the
//!   spring, the anchorage and the stops are the rod's).

use std::cell::Cell;

use nalgebra::{SMatrix, SVector};

use super::bridge::{Bridge, BridgeError};
use super::input::{Input, LeverPlay, LoopState};
use super::integrator::OdeSystem;
use super::loop_parameters::{Dynamics, spool_opening_m};
use super::{Edge, Jack, Servo, Tandem};

/// How a body's valve meters at the opening `X` the lever and the rod give.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Metering {
    /// The main spool at `X`, the back-up spool centred (E14 at `Y = 0`).
    Primary,
    /// The main spool seized in its back-up spool at `X_s` (SPEC §13): the lever moves
    /// both, the back-up spool to `Y = clamp(X − X_s, ±Y_max)` (E14).
    Seized { at_m: f64, y_max_m: f64 },
}

/// One body's hydraulics in the loop: its servo, how its valve meters, and the bridge at
/// `X = 0` (what does not move with the spool, computed once).
#[derive(Clone, Debug, PartialEq)]
struct LoopBody {
    servo: Servo,
    metering: Metering,
    rest_bridge: Bridge,
}

/// One body's flows at a state: the chambers' net inflows and the supply node's rate.
#[derive(Clone, Copy, Debug)]
struct BodyRates {
    /// `Q_b − Q_a` into chamber 1 (m³/s).
    q1: f64,
    /// `Q_c − Q_d` into chamber 2 (m³/s).
    q2: f64,
    /// `dPs/dt = β/Vs·(Q_σ − Q_b − Q_c)` (Pa/s); 0 without restriction.
    dps: f64,
}

impl LoopBody {
    fn new(servo: &Servo, metering: Metering) -> Self {
        let rest_bridge = match metering {
            Metering::Primary => servo.bridge_at(0.0),
            Metering::Seized { at_m, y_max_m } => {
                servo.two_stage_bridge_at(0.0, (-at_m).clamp(-y_max_m, y_max_m))
            }
        };
        Self {
            servo: *servo,
            metering,
            rest_bridge,
        }
    }

    /// The bridge at spool opening `x`: `Servo::bridge_at(x)` (only the primary edges
    /// computed anew), or the seized valve's E14 bridge.
    fn bridge_at(&self, x: f64) -> Bridge {
        match self.metering {
            Metering::Primary => {
                let primary = self.servo.valve.bridge_coeffs(x, &self.servo.fluid);
                let mut b = self.rest_bridge;
                for (arm, p) in b.edges.iter_mut().zip(primary) {
                    arm.primary = p;
                }
                b
            }
            // Without a back-up stage nothing meters around the seized spool: the valve
            // stays where it seized.
            Metering::Seized { at_m, .. } if self.servo.backup.is_none() => {
                self.servo.bridge_at(at_m)
            }
            Metering::Seized { at_m, y_max_m } => self
                .servo
                .two_stage_bridge_at(x, (x - at_m).clamp(-y_max_m, y_max_m)),
        }
    }

    /// The supply node's pressure: the state `ps_state` behind a restriction, else `P`.
    fn supply_node_pa(&self, ps_state: f64) -> f64 {
        if self.servo.restriction.is_some() {
            ps_state
        } else {
            self.servo.supply_pa
        }
    }

    /// `[P1, P2, Ps]` with the ports blocked at opening `x` (the loop at rest).
    fn rest_pressures(&self, x: f64) -> Result<[f64; 3], BridgeError> {
        let b = self.bridge_at(x).solve_blocked(None)?;
        Ok([b.p1_pa, b.p2_pa, b.ps_pa])
    }

    /// The flows of `bridge` at `(Ps, P1, P2)`, SPEC §9.
    fn rates(bridge: &Bridge, d: &Dynamics, ps: f64, p1: f64, p2: f64) -> BodyRates {
        let f = bridge.flows(ps, p1, p2);
        let dps = match f.restriction {
            Some(sigma) => {
                d.bulk_modulus_pa / d.supply_volume_m3
                    * (sigma.flow_m3_s - f.q(Edge::B) - f.q(Edge::C))
            }
            None => 0.0,
        };
        BodyRates {
            q1: f.q(Edge::B) - f.q(Edge::A),
            q2: f.q(Edge::C) - f.q(Edge::D),
            dps,
        }
    }
}

/// One body's chambers as the rod's mechanics sees them.
#[derive(Clone, Copy, Debug)]
struct Chambers {
    s1_m2: f64,
    s2_m2: f64,
    p1_pa: f64,
    p2_pa: f64,
    q1_m3_s: f64,
    q2_m3_s: f64,
}

impl Chambers {
    fn of(jack: &Jack, p1_pa: f64, p2_pa: f64, r: &BodyRates) -> Self {
        Self {
            s1_m2: jack.s1_m2,
            s2_m2: jack.s2_m2,
            p1_pa,
            p2_pa,
            q1_m3_s: r.q1,
            q2_m3_s: r.q2,
        }
    }

    /// `P1·S1 − P2·S2` (N).
    fn force_n(&self) -> f64 {
        self.p1_pa * self.s1_m2 - self.p2_pa * self.s2_m2
    }
}

/// The rod's mechanics at one state, SPEC §9 and §15.
#[derive(Clone, Copy, Debug)]
struct Mechanics<const N: usize> {
    /// The jacks' extension rate `ė` (m/s).
    extension_rate_m_s: f64,
    /// Each body's `[β/V1, β/V2]` (Pa/m³).
    k: [[f64; 2]; N],
    /// The end stops' force on the moving mass, opposing the penetration (N).
    stop_n: f64,
}

/// The mechanics at rod position `y`, speed `u` with the bodies' chambers (SPEC §15): a
/// massless anchorage of stiffness `k_a` carries the chambers' force,
/// `z_a = −Σ(P1·S1 − P2·S2)/k_a`, so `ė = u − ż_a` solves
/// `ė·(k_a + K) = u·k_a + Σ(β/V1·S1·q1 − β/V2·S2·q2)` with `K = Σ β·(S1²/V1 + S2²/V2)`
/// (the seals' friction is not carried by the anchorage: its share of the deflection,
/// a few per cent of the chambers' force, is neglected). A rigid anchorage gives `e = y`,
/// `ė = u`. The end stops at `|y| = L` hold the moving mass against the structure.
fn mechanics<const N: usize>(d: &Dynamics, y: f64, u: f64, bodies: &[Chambers; N]) -> Mechanics<N> {
    let k_a = d.anchorage_stiffness_n_m;
    let rigid = !k_a.is_finite();
    let extension = if rigid {
        y
    } else {
        let force = bodies[1..]
            .iter()
            .fold(bodies[0].force_n(), |f, b| f + b.force_n());
        y + force / k_a
    };
    let travel = extension.clamp(-d.stroke_half_m, d.stroke_half_m);
    let k = bodies.map(|b| {
        let v1 = d.dead_volume_m3 + b.s1_m2 * (d.stroke_half_m + travel);
        let v2 = d.dead_volume_m3 + b.s2_m2 * (d.stroke_half_m - travel);
        [d.bulk_modulus_pa / v1, d.bulk_modulus_pa / v2]
    });
    let rate = if rigid {
        u
    } else {
        let stiffness_of =
            |b: &Chambers, [k1, k2]: [f64; 2]| k1 * b.s1_m2 * b.s1_m2 + k2 * b.s2_m2 * b.s2_m2;
        let mut stiffness = stiffness_of(&bodies[0], k[0]);
        let mut numerator = u * k_a;
        for (i, b) in bodies.iter().enumerate() {
            if i > 0 {
                stiffness += stiffness_of(b, k[i]);
            }
            let [k1, k2] = k[i];
            numerator = numerator + k1 * b.s1_m2 * b.q1_m3_s - k2 * b.s2_m2 * b.q2_m3_s;
        }
        numerator / (k_a + stiffness)
    };
    let penetration = y.abs() - d.stroke_half_m;
    let stop_n = if penetration > 0.0 {
        let damping = d.end_stop_damping_n_s_m();
        let outward = y.signum();
        outward * (d.end_stop_stiffness_n_m * penetration + damping * outward * u).max(0.0)
    } else {
        0.0
    };
    Mechanics {
        extension_rate_m_s: rate,
        k,
        stop_n,
    }
}

/// A body's seal friction at extension rate `rate` (N), smoothed over `smoothing_m_s`.
fn seal_friction_n(jack: &Jack, rate: f64, smoothing_m_s: f64) -> f64 {
    let seal = if rate >= 0.0 {
        jack.friction_ext_n
    } else {
        jack.friction_ret_n
    };
    seal * (rate / smoothing_m_s).tanh()
}

/// A dynamic loop of `N` states, as its ODE wrapper [`DynamicOde`] drives it.
pub(super) trait LoopModel<const N: usize> {
    /// The bridge of body `body` at spool opening `x`.
    fn bridge_at(&self, body: usize, x: f64) -> Bridge;
    /// `dz/dt` under the lever input the spool sees, `lever_m`, with the bridges from
    /// `bridge_at` (a cache).
    fn derivative_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, N>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SVector<f64, N>;
    /// `∂f/∂z` at `z` (`f0` = the derivative there).
    fn jacobian_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SMatrix<f64, N, N>;
    /// Typical magnitude of state `c`.
    fn typical(&self, c: usize) -> f64;
    /// The loop's parameters.
    fn dynamics(&self) -> &Dynamics;
    /// Body 1: its lever ratio and stroke give the spool opening.
    fn body1(&self) -> &Servo;
    /// The state at rest at t = 0.
    fn initial(&self) -> SVector<f64, N>;
}

/// The forward-difference Jacobian of `f` at `z` (`f0 = f(z)`), the step of column `c`
/// `1e-7·max(|z_c|, scale(c))`.
fn forward_jacobian<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    z: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    scale: impl Fn(usize) -> f64,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for c in 0..N {
        let h = 1e-7 * z[c].abs().max(scale(c));
        let mut zp = *z;
        zp[c] += h;
        j.set_column(c, &((f(&zp) - f0) / h));
    }
    j
}

/// Dynamic loop of one body: state `[y, ẏ, P1, P2, Ps]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamic {
    body: LoopBody,
    dynamics: Dynamics,
    initial: SVector<f64, 5>,
}

impl Dynamic {
    /// The model at rest at y = 0 with the blocked-port pressures of X = 0.
    ///
    /// # Errors
    /// A failed static solve for the initial pressures.
    pub fn new(servo: &Servo, dynamics: Dynamics) -> Result<Self, BridgeError> {
        Self::with_metering(servo, dynamics, Metering::Primary)
    }

    /// The loop of `servo` with its main spool seized in its back-up spool at `at_m`
    /// (SPEC §13 and §15): the lever drives the back-up spool through the seized main
    /// spool, `Y = clamp(X − X_s, ±Y_max)` (E14). A servo without a back-up stage keeps
    /// its valve where it seized, `X_s`, whatever the lever does.
    ///
    /// # Errors
    /// A failed static solve for the initial pressures.
    pub fn seized(servo: &Servo, dynamics: Dynamics, at_m: f64) -> Result<Self, BridgeError> {
        let y_max_m = servo.backup.map_or(0.0, |b| b.stroke_m());
        Self::with_metering(servo, dynamics, Metering::Seized { at_m, y_max_m })
    }

    fn with_metering(
        servo: &Servo,
        dynamics: Dynamics,
        metering: Metering,
    ) -> Result<Self, BridgeError> {
        let body = LoopBody::new(servo, metering);
        let [p1, p2, ps] = body.rest_pressures(0.0)?;
        Ok(Self {
            body,
            dynamics,
            initial: SVector::<f64, 5>::new(0.0, 0.0, p1, p2, ps),
        })
    }

    /// Time derivative of the state `[y, ẏ, P1, P2, Ps]` under lever input `lever_m`.
    #[must_use]
    pub fn derivative(&self, lever_m: f64, z: &SVector<f64, 5>) -> SVector<f64, 5> {
        self.derivative_with(lever_m, z, &|_, x| self.body.bridge_at(x))
    }

    /// `∂f/∂z` of [`Self::derivative`] at `z` (`f0` = the derivative there): the rod
    /// position's column (it moves the spool and the chamber volumes) by a forward
    /// difference, the others from the orifices' conductances.
    #[must_use]
    pub fn jacobian(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        f0: &SVector<f64, 5>,
    ) -> SMatrix<f64, 5, 5> {
        self.jacobian_with(lever_m, z, f0, &|_, x| self.body.bridge_at(x))
    }

    /// `∂f/∂z` of [`Self::derivative`] in the velocity and the three pressures (columns
    /// 1–4), from the orifices' own conductances `dQ/dΔp`; column 0 (the rod position,
    /// which moves the spool and the chamber volumes) is left to the caller.
    fn jacobian_columns_1_to_4(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SMatrix<f64, 5, 5> {
        let s = &self.body.servo;
        let d = &self.dynamics;
        let (y, u, p1, p2) = (z[0], z[1], z[2], z[3]);
        let ps = self.body.supply_node_pa(z[4]);
        let x = spool_opening_m(lever_m, y, s.lever_ratio, s.valve.x_max_m);
        let f = bridge_at(0, x).flows(ps, p1, p2);
        let (ga, gb, gc, gd) = (f.g(Edge::A), f.g(Edge::B), f.g(Edge::C), f.g(Edge::D));
        let j = &s.jack;
        let travel = y.clamp(-d.stroke_half_m, d.stroke_half_m);
        let v1 = d.dead_volume_m3 + j.s1_m2 * (d.stroke_half_m + travel);
        let v2 = d.dead_volume_m3 + j.s2_m2 * (d.stroke_half_m - travel);
        let (k1, k2) = (d.bulk_modulus_pa / v1, d.bulk_modulus_pa / v2);
        let seal = if u >= 0.0 {
            j.friction_ext_n
        } else {
            j.friction_ret_n
        };
        let t = (u / d.friction_smoothing_m_s).tanh();
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        // ẏ = u
        m[(0, 1)] = 1.0;
        // u̇ = (P1·S1 − P2·S2 − F·tanh(u/v_s) − F_stop − F_L − k·y)/m
        m[(1, 1)] = -seal * (1.0 - t * t) / d.friction_smoothing_m_s / d.mass_kg;
        if y.abs() > d.stroke_half_m {
            let damping = d.end_stop_damping_n_s_m();
            m[(1, 1)] -= damping / d.mass_kg;
        }
        m[(1, 2)] = j.s1_m2 / d.mass_kg;
        m[(1, 3)] = -j.s2_m2 / d.mass_kg;
        // Ṗ1 = β/V1·(Q_b − Q_a − S1·u): Q_b = Q(Ps − P1), Q_a = Q(P1 − R)
        m[(2, 1)] = -k1 * j.s1_m2;
        m[(2, 2)] = -k1 * (gb + ga);
        // Ṗ2 = β/V2·(Q_c − Q_d + S2·u): Q_c = Q(Ps − P2), Q_d = Q(P2 − R)
        m[(3, 1)] = k2 * j.s2_m2;
        m[(3, 3)] = -k2 * (gc + gd);
        if let Some(sigma) = f.restriction {
            // Ṗs = β/Vs·(Q_σ(P − Ps) − Q_b − Q_c)
            let ks = d.bulk_modulus_pa / d.supply_volume_m3;
            m[(2, 4)] = k1 * gb;
            m[(3, 4)] = k2 * gc;
            m[(4, 2)] = ks * gb;
            m[(4, 3)] = ks * gc;
            m[(4, 4)] = -ks * (sigma.conductance_m3_s_pa + gb + gc);
        }
        m
    }
}

impl LoopModel<5> for Dynamic {
    fn bridge_at(&self, _body: usize, x: f64) -> Bridge {
        self.body.bridge_at(x)
    }

    fn derivative_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SVector<f64, 5> {
        let s = &self.body.servo;
        let d = &self.dynamics;
        let (y, u, p1, p2) = (z[0], z[1], z[2], z[3]);
        let ps = self.body.supply_node_pa(z[4]);
        let x = spool_opening_m(lever_m, y, s.lever_ratio, s.valve.x_max_m);
        let r = LoopBody::rates(&bridge_at(0, x), d, ps, p1, p2);
        let j = &s.jack;
        let m = mechanics(d, y, u, &[Chambers::of(j, p1, p2, &r)]);
        let rate = m.extension_rate_m_s;
        let friction = seal_friction_n(j, rate, d.friction_smoothing_m_s);
        let force = p1 * j.s1_m2 - p2 * j.s2_m2 - friction - m.stop_n - j.load_n - d.spring_n_m * y;
        let [k1, k2] = m.k[0];
        SVector::<f64, 5>::new(
            u,
            force / d.mass_kg,
            k1 * (r.q1 - j.s1_m2 * rate),
            k2 * (r.q2 + j.s2_m2 * rate),
            r.dps,
        )
    }

    /// Column 0 (the rod position moves the spool and the volumes) by a forward
    /// difference; the others from the orifices' conductances: one right-hand side
    /// instead of five. With an anchorage, which couples every column through `ė`, all
    /// by forward differences.
    fn jacobian_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        f0: &SVector<f64, 5>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SMatrix<f64, 5, 5> {
        let typical = self.typical(0);
        let f = |zp: &SVector<f64, 5>| self.derivative_with(lever_m, zp, bridge_at);
        if self.dynamics.anchorage_stiffness_n_m.is_finite() {
            let scales = [typical, 0.1, 1e5, 1e5, 1e5];
            return forward_jacobian(f, z, f0, |c| scales[c]);
        }
        let mut j = self.jacobian_columns_1_to_4(lever_m, z, bridge_at);
        let h = 1e-7 * z[0].abs().max(typical);
        let mut zp = *z;
        zp[0] += h;
        j.set_column(0, &((f(&zp) - f0) / h));
        j
    }

    fn typical(&self, c: usize) -> f64 {
        state_typical(&self.body.servo, c)
    }

    fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }

    fn body1(&self) -> &Servo {
        &self.body.servo
    }

    fn initial(&self) -> SVector<f64, 5> {
        self.initial
    }
}

/// Typical magnitude of a dynamic state: the lever's stroke for the rod, 0.1 m/s for its
/// speed, the supply pressure (at least 1 bar) for a pressure.
fn state_typical(s: &Servo, c: usize) -> f64 {
    match c {
        0 => s.valve.x_max_m * s.lever_ratio,
        1 => 0.1,
        _ => (s.supply_pa - s.return_pa).abs().max(1e5),
    }
}

/// Both bodies on one rod (SPEC §15): state `[y, ẏ, P1₁, P2₁, Ps₁, P1₂, P2₂, Ps₂]`; body
/// 2's valve at `clamp(X + δ, ±x_max)` (E15), `X` from body 1's lever ratio and stroke.
/// The rod carries the mass `M`, the spring, the anchorage (both bodies are one housing on
/// it) and the stops of [`Dynamics`]; the load is body 1's `jack.load_n` (body 2's is
/// ignored, as in E15). Identical bodies with δ = 0 are one body carrying half of
/// everything: `M/2`, half the spring, anchorage, stops and load.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicTandem {
    bodies: [LoopBody; 2],
    desync_m: f64,
    dynamics: Dynamics,
    initial: SVector<f64, 8>,
}

impl DynamicTandem {
    /// The model at rest at y = 0, each body with its ports blocked at its opening.
    ///
    /// # Errors
    /// A failed static solve for the initial pressures.
    pub fn new(tandem: &Tandem, dynamics: Dynamics) -> Result<Self, BridgeError> {
        let bodies = [
            LoopBody::new(&tandem.body1, Metering::Primary),
            LoopBody::new(&tandem.body2, Metering::Primary),
        ];
        let [a1, a2, a_s] = bodies[0].rest_pressures(0.0)?;
        let [b1, b2, b_s] = bodies[1].rest_pressures(tandem.body2_opening_m(0.0))?;
        Ok(Self {
            bodies,
            desync_m: tandem.desync_m,
            dynamics,
            initial: SVector::<f64, 8>::from([0.0, 0.0, a1, a2, a_s, b1, b2, b_s]),
        })
    }

    /// Each body's spool opening at lever `lever_m` and rod `y` (m).
    fn openings(&self, lever_m: f64, y: f64) -> [f64; 2] {
        let s = &self.bodies[0].servo;
        let x1 = spool_opening_m(lever_m, y, s.lever_ratio, s.valve.x_max_m);
        let x_max2 = self.bodies[1].servo.valve.x_max_m;
        [x1, (x1 + self.desync_m).clamp(-x_max2, x_max2)]
    }

    /// Time derivative of the state under lever input `lever_m`.
    #[must_use]
    pub fn derivative(&self, lever_m: f64, z: &SVector<f64, 8>) -> SVector<f64, 8> {
        self.derivative_with(lever_m, z, &|k, x| self.bodies[k].bridge_at(x))
    }
}

impl LoopModel<8> for DynamicTandem {
    fn bridge_at(&self, body: usize, x: f64) -> Bridge {
        self.bodies[body].bridge_at(x)
    }

    fn derivative_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 8>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SVector<f64, 8> {
        let d = &self.dynamics;
        let (y, u) = (z[0], z[1]);
        let x = self.openings(lever_m, y);
        let rates: [BodyRates; 2] = std::array::from_fn(|k| {
            let ps = self.bodies[k].supply_node_pa(z[4 + 3 * k]);
            LoopBody::rates(&bridge_at(k, x[k]), d, ps, z[2 + 3 * k], z[3 + 3 * k])
        });
        let chambers: [Chambers; 2] = std::array::from_fn(|k| {
            let jack = &self.bodies[k].servo.jack;
            Chambers::of(jack, z[2 + 3 * k], z[3 + 3 * k], &rates[k])
        });
        let m = mechanics(d, y, u, &chambers);
        let rate = m.extension_rate_m_s;
        let friction: f64 = self
            .bodies
            .iter()
            .map(|b| seal_friction_n(&b.servo.jack, rate, d.friction_smoothing_m_s))
            .sum();
        let load = self.bodies[0].servo.jack.load_n;
        let force = chambers[0].force_n() + chambers[1].force_n()
            - friction
            - m.stop_n
            - load
            - d.spring_n_m * y;
        let mut dz = SVector::<f64, 8>::zeros();
        dz[0] = u;
        dz[1] = force / d.mass_kg;
        for (k, (c, r)) in chambers.iter().zip(&rates).enumerate() {
            let [k1, k2] = m.k[k];
            dz[2 + 3 * k] = k1 * (c.q1_m3_s - c.s1_m2 * rate);
            dz[3 + 3 * k] = k2 * (c.q2_m3_s + c.s2_m2 * rate);
            dz[4 + 3 * k] = r.dps;
        }
        dz
    }

    /// All by forward differences (a body's pressures and the rod's state only).
    fn jacobian_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 8>,
        f0: &SVector<f64, 8>,
        bridge_at: &dyn Fn(usize, f64) -> Bridge,
    ) -> SMatrix<f64, 8, 8> {
        let f = |zp: &SVector<f64, 8>| self.derivative_with(lever_m, zp, bridge_at);
        forward_jacobian(f, z, f0, |c| self.typical(c))
    }

    fn typical(&self, c: usize) -> f64 {
        let body = usize::from(c >= 5);
        state_typical(&self.bodies[body].servo, c)
    }

    fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }

    fn body1(&self) -> &Servo {
        &self.bodies[0].servo
    }

    fn initial(&self) -> SVector<f64, 8> {
        self.initial
    }
}

/// A dynamic loop as the integrator drives it, under `input` through the lever's play,
/// with a bridge cache per body (the Jacobian's columns of the speed and the pressures
/// evaluate at the opening of the step's first evaluation).
pub(super) struct DynamicOde<'a, M> {
    model: &'a M,
    input: Input,
    cache: [Cell<Option<(u64, Bridge)>>; 2],
    play: LeverPlay,
}

impl<'a, M> DynamicOde<'a, M> {
    /// The loop of `model` under `input`, the lever's play at `played_m`.
    pub(super) fn new<const N: usize>(model: &'a M, input: Input, played_m: f64) -> Self
    where
        M: LoopModel<N>,
    {
        Self {
            model,
            input,
            cache: [Cell::new(None), Cell::new(None)],
            play: LeverPlay::new(model.dynamics().lever_backlash_m, played_m),
        }
    }

    /// The play's memory (m).
    pub(super) fn played(&self) -> f64 {
        self.play.played()
    }

    /// Keeps the play's memory at an accepted step at `t`, and returns the observed state.
    pub(super) fn accept<const N: usize>(&self, t: f64, z: &SVector<f64, N>) -> LoopState
    where
        M: LoopModel<N>,
    {
        let lever = self.input.value(t);
        self.play.accept(lever);
        let s = self.model.body1();
        LoopState {
            t_s: t,
            lever_m: lever,
            body_m: z[0],
            speed_m_s: z[1],
            opening_m: spool_opening_m(
                self.play.transmitted(lever).0,
                z[0],
                s.lever_ratio,
                s.valve.x_max_m,
            ),
            p1_pa: z[2],
            p2_pa: z[3],
            has_pressures: true,
        }
    }

    /// The bridge of body `k` at opening `x`, from the last one when the opening is the
    /// same.
    fn bridge<const N: usize>(&self, k: usize, x: f64) -> Bridge
    where
        M: LoopModel<N>,
    {
        match self.cache[k].get() {
            Some((bits, b)) if bits == x.to_bits() => b,
            _ => {
                let b = self.model.bridge_at(k, x);
                self.cache[k].set(Some((x.to_bits(), b)));
                b
            }
        }
    }

    /// The lever input the spool sees at `t`.
    fn lever(&self, t: f64) -> f64 {
        self.play.transmitted(self.input.value(t)).0
    }
}

impl<M: LoopModel<N>, const N: usize> OdeSystem<N> for DynamicOde<'_, M> {
    fn rhs(&self, t: f64, z: &SVector<f64, N>) -> SVector<f64, N> {
        let cached = |k: usize, x: f64| self.bridge::<N>(k, x);
        self.model.derivative_with(self.lever(t), z, &cached)
    }

    fn jacobian(&self, t: f64, z: &SVector<f64, N>, f0: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let cached = |k: usize, x: f64| self.bridge::<N>(k, x);
        self.model.jacobian_with(self.lever(t), z, f0, &cached)
    }

    fn typical(&self, c: usize) -> f64 {
        self.model.typical(c)
    }
}
