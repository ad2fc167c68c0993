//! Closed loop of the moving-body servo with mechanical feedback (SPEC §9), two models
//! behind one interface:
//!
//! - **quasi-static**: `dy/dt = v(X)`, the speed gain of §7 tabulated once per design;
//! - **dynamic**: body position and speed, chamber pressures with compressibility
//!   (`dP/dt = β/V·(Q ∓ S·ẏ)`), the supply node behind the restriction with a small
//!   volume, moving mass, friction smoothed over ~1 mm/s, external load and spring.
//!
//! Both integrate with the stiff Rosenbrock solver of [`super::integrator`].

use nalgebra::{SMatrix, SVector, Vector1};

use super::bridge::BridgeError;
use super::integrator::{self, IntegrationError, OdeSystem, Tolerances};
use super::{Edge, Servo};

/// Spool opening from the lever input and the body position, SPEC §9:
/// `X = clamp((x_e − y)/G, ±x_max)`.
#[must_use]
pub fn spool_opening_m(lever_m: f64, body_m: f64, lever_ratio: f64, x_max_m: f64) -> f64 {
    ((lever_m - body_m) / lever_ratio).clamp(-x_max_m, x_max_m)
}

/// Parameters of the dynamic model, SI (defaults of SPEC §9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Effective bulk modulus β (Pa).
    pub bulk_modulus_pa: f64,
    /// Dead volume per chamber (m³).
    pub dead_volume_m3: f64,
    /// Half stroke of the jack (m): y ∈ [−L, L], chambers equal at y = 0.
    pub stroke_half_m: f64,
    /// Moving mass (kg).
    pub mass_kg: f64,
    /// Speed over which the seal friction is smoothed (m/s).
    pub friction_smoothing_m_s: f64,
    /// Spring stiffness on the body (N/m).
    pub spring_n_m: f64,
    /// Volume of the valve supply node behind the restriction (m³).
    pub supply_volume_m3: f64,
    /// Lever backlash `b_L` at the lever (m, SPEC §15): the quasi-static loop's play
    /// (the dynamic model does not take it yet).
    pub lever_backlash_m: f64,
    /// Anchorage stiffness `k_a` (N/m, SPEC §15): a spring between the jack's rod and the
    /// structure; `f64::INFINITY` is a rigid anchorage (the model of SPEC §9).
    pub anchorage_stiffness_n_m: f64,
    /// Stiffness of the end stops at `|y| = L` (N/m, SPEC §15: the stroke ends as stiff
    /// stops, between the moving mass and the structure), damped at
    /// [`END_STOP_DAMPING_RATIO`] on the moving mass.
    pub end_stop_stiffness_n_m: f64,
}

impl Dynamics {
    /// The end stops' damper (N·s/m): [`END_STOP_DAMPING_RATIO`] of the critical damping
    /// of the moving mass on the stop, `2·ζ·√(k_stop·M)`.
    #[must_use]
    pub fn end_stop_damping_n_s_m(&self) -> f64 {
        2.0 * END_STOP_DAMPING_RATIO * (self.end_stop_stiffness_n_m * self.mass_kg).sqrt()
    }
}

/// Damping ratio of the end stops on the moving mass (an assumption: a stop that does
/// not bounce back more than a few per cent of the impact speed).
pub const END_STOP_DAMPING_RATIO: f64 = 0.7;
/// Default end-stop stiffness (N/m): steel on steel over a few mm² of contact.
pub const DEFAULT_END_STOP_STIFFNESS_N_M: f64 = 1e9;
/// The anchorage stiffness of the stability matrix when the design gives none (N/m,
/// SPEC §15).
pub const DEFAULT_ANCHORAGE_STIFFNESS_N_M: f64 = 1e8;

impl Default for Dynamics {
    fn default() -> Self {
        Self {
            bulk_modulus_pa: 1.0e9,
            dead_volume_m3: 3.0e-6,
            stroke_half_m: 50e-3,
            mass_kg: 5.0,
            friction_smoothing_m_s: 1e-3,
            spring_n_m: 0.0,
            supply_volume_m3: 0.5e-6,
            lever_backlash_m: 0.0,
            anchorage_stiffness_n_m: f64::INFINITY,
            end_stop_stiffness_n_m: DEFAULT_END_STOP_STIFFNESS_N_M,
        }
    }
}

/// The mechanics of the dynamic model at one state, SPEC §9 and §15: the jack's
/// extension rate under the anchorage's deflection, the chambers' stiffnesses, the stops.
#[derive(Clone, Copy, Debug)]
struct Mechanics {
    /// `ė` (m/s).
    extension_rate_m_s: f64,
    /// `β/V1`, `β/V2` (Pa/m³).
    k1: f64,
    k2: f64,
    /// The end stops' force on the moving mass, opposing the penetration (N).
    stop_n: f64,
}

pub use super::input::{Input, LoopState};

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

pub use super::quasi_static::QuasiStatic;
use super::quasi_static::QuasiStaticOde;

/// Dynamic loop of one body.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamic {
    servo: Servo,
    dynamics: Dynamics,
    initial: SVector<f64, 5>,
    /// The bridge at X = 0: what does not move with the spool (the safety stage at
    /// Y = 0, the restriction, the supply), computed once.
    rest_bridge: super::bridge::Bridge,
}

impl Dynamic {
    /// The model at rest at y = 0 with the blocked-port pressures of X = 0.
    ///
    /// # Errors
    /// A failed static solve for the initial pressures.
    pub fn new(servo: &Servo, dynamics: Dynamics) -> Result<Self, BridgeError> {
        let rest_bridge = servo.bridge_at(0.0);
        let b = rest_bridge.solve_blocked(None)?;
        Ok(Self {
            servo: *servo,
            dynamics,
            initial: SVector::<f64, 5>::new(0.0, 0.0, b.p1_pa, b.p2_pa, b.ps_pa),
            rest_bridge,
        })
    }

    /// The bridge at spool opening `x`: `Servo::bridge_at(x)` (E14 at Y = 0, the back-up
    /// spool centred), with only the primary edges computed anew.
    fn bridge_at(&self, x: f64) -> super::bridge::Bridge {
        let primary = self.servo.valve.bridge_coeffs(x, &self.servo.fluid);
        let mut b = self.rest_bridge;
        for (arm, p) in b.edges.iter_mut().zip(primary) {
            arm.primary = p;
        }
        b
    }

    /// Time derivative of the state `[y, ẏ, P1, P2, Ps]` under lever input `lever_m`.
    #[must_use]
    pub fn derivative(&self, lever_m: f64, z: &SVector<f64, 5>) -> SVector<f64, 5> {
        self.derivative_with(lever_m, z, &|x| self.bridge_at(x))
    }

    /// `∂f/∂z` of [`Self::derivative`] in the velocity and the three pressures (columns
    /// 1–4), from the orifices' own conductances `dQ/dΔp`; column 0 (the rod position,
    /// which moves the spool and the chamber volumes) is left to the caller.
    fn jacobian_columns_1_to_4(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        bridge_at: &dyn Fn(f64) -> super::bridge::Bridge,
    ) -> SMatrix<f64, 5, 5> {
        let s = &self.servo;
        let d = &self.dynamics;
        let (y, u, p1, p2) = (z[0], z[1], z[2], z[3]);
        let restricted = s.restriction.is_some();
        let ps = if restricted { z[4] } else { s.supply_pa };
        let x = spool_opening_m(lever_m, y, s.lever_ratio, s.valve.x_max_m);
        let f = bridge_at(x).flows(ps, p1, p2);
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
        self.jacobian_with(lever_m, z, f0, &|x| self.bridge_at(x))
    }

    fn jacobian_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        f0: &SVector<f64, 5>,
        bridge_at: &dyn Fn(f64) -> super::bridge::Bridge,
    ) -> SMatrix<f64, 5, 5> {
        let typical = self.servo.valve.x_max_m * self.servo.lever_ratio;
        let column = |c: usize, scale: f64| {
            let h = 1e-7 * z[c].abs().max(scale);
            let mut zp = *z;
            zp[c] += h;
            (self.derivative_with(lever_m, &zp, bridge_at) - f0) / h
        };
        if self.dynamics.anchorage_stiffness_n_m.is_finite() {
            // The anchorage couples every column through `ė`: forward differences.
            let scales = [typical, 0.1, 1e5, 1e5, 1e5];
            let mut j = SMatrix::<f64, 5, 5>::zeros();
            for (c, scale) in scales.into_iter().enumerate() {
                j.set_column(c, &column(c, scale));
            }
            return j;
        }
        let mut j = self.jacobian_columns_1_to_4(lever_m, z, bridge_at);
        j.set_column(0, &column(0, typical));
        j
    }

    /// The mechanics at `(y, u, P1, P2)` with the chambers' net inflows `q1`, `q2`
    /// (SPEC §15): a massless anchorage of stiffness `k_a` carries the chambers' force,
    /// `z_a = −(P1·S1 − P2·S2)/k_a`, so `ė = u − ż_a` solves
    /// `ė·(k_a + K) = u·k_a + β/V1·S1·q1 − β/V2·S2·q2` with `K = β·(S1²/V1 + S2²/V2)`
    /// (the seal friction is not carried by the anchorage: its share of the deflection,
    /// a few per cent of the chambers' force, is neglected). A rigid anchorage gives
    /// `e = y`, `ė = u`. The end stops at `|y| = L` hold the moving mass against the
    /// structure.
    fn mechanics(&self, y: f64, u: f64, p1: f64, p2: f64, q1: f64, q2: f64) -> Mechanics {
        let d = &self.dynamics;
        let j = &self.servo.jack;
        let k_a = d.anchorage_stiffness_n_m;
        let rigid = !k_a.is_finite();
        let extension = if rigid {
            y
        } else {
            y + (p1 * j.s1_m2 - p2 * j.s2_m2) / k_a
        };
        let travel = extension.clamp(-d.stroke_half_m, d.stroke_half_m);
        let v1 = d.dead_volume_m3 + j.s1_m2 * (d.stroke_half_m + travel);
        let v2 = d.dead_volume_m3 + j.s2_m2 * (d.stroke_half_m - travel);
        let (k1, k2) = (d.bulk_modulus_pa / v1, d.bulk_modulus_pa / v2);
        let rate = if rigid {
            u
        } else {
            let stiffness = k1 * j.s1_m2 * j.s1_m2 + k2 * j.s2_m2 * j.s2_m2;
            (u * k_a + k1 * j.s1_m2 * q1 - k2 * j.s2_m2 * q2) / (k_a + stiffness)
        };
        // The stops hold the moving mass at |y| = L against the structure, so the
        // anchorage carries the chambers' force there too.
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
            k1,
            k2,
            stop_n,
        }
    }

    /// [`Self::derivative`] with the bridge of an opening from `bridge_at` (a cache).
    fn derivative_with(
        &self,
        lever_m: f64,
        z: &SVector<f64, 5>,
        bridge_at: &dyn Fn(f64) -> super::bridge::Bridge,
    ) -> SVector<f64, 5> {
        let s = &self.servo;
        let d = &self.dynamics;
        let (y, u, p1, p2) = (z[0], z[1], z[2], z[3]);
        let ps = if s.restriction.is_some() {
            z[4]
        } else {
            s.supply_pa
        };
        let x = spool_opening_m(lever_m, y, s.lever_ratio, s.valve.x_max_m);
        let bridge = bridge_at(x);
        let f = bridge.flows(ps, p1, p2);
        let q1 = f.q(Edge::B) - f.q(Edge::A);
        let q2 = f.q(Edge::C) - f.q(Edge::D);
        let j = &s.jack;
        let m = self.mechanics(y, u, p1, p2, q1, q2);
        let rate = m.extension_rate_m_s;
        let friction = if rate >= 0.0 {
            j.friction_ext_n
        } else {
            j.friction_ret_n
        } * (rate / d.friction_smoothing_m_s).tanh();
        let force = p1 * j.s1_m2 - p2 * j.s2_m2 - friction - m.stop_n - j.load_n - d.spring_n_m * y;
        let dps = match f.restriction {
            Some(sigma) => {
                d.bulk_modulus_pa / d.supply_volume_m3
                    * (sigma.flow_m3_s - f.q(Edge::B) - f.q(Edge::C))
            }
            None => 0.0,
        };
        SVector::<f64, 5>::new(
            u,
            force / d.mass_kg,
            m.k1 * (q1 - j.s1_m2 * rate),
            m.k2 * (q2 + j.s2_m2 * rate),
            dps,
        )
    }
}

struct DynamicOde<'a> {
    model: &'a Dynamic,
    input: Input,
    /// The bridge of the last opening: the Jacobian's columns of the velocity and the
    /// pressures evaluate at the opening of the step's first evaluation.
    last_bridge: std::cell::Cell<Option<(u64, super::bridge::Bridge)>>,
}

impl DynamicOde<'_> {
    /// The bridge at opening `x`, from the last one when the opening is the same.
    fn bridge(&self, x: f64) -> super::bridge::Bridge {
        match self.last_bridge.get() {
            Some((bits, b)) if bits == x.to_bits() => b,
            _ => {
                let b = self.model.bridge_at(x);
                self.last_bridge.set(Some((x.to_bits(), b)));
                b
            }
        }
    }
}

impl OdeSystem<5> for DynamicOde<'_> {
    fn rhs(&self, t: f64, z: &SVector<f64, 5>) -> SVector<f64, 5> {
        let cached = |x: f64| self.bridge(x);
        self.model.derivative_with(self.input.value(t), z, &cached)
    }

    /// Column 0 (the rod position moves the spool and the volumes) by a forward
    /// difference as the default does; the others from the orifices' conductances: one
    /// right-hand side instead of five.
    fn jacobian(&self, t: f64, z: &SVector<f64, 5>, f0: &SVector<f64, 5>) -> SMatrix<f64, 5, 5> {
        let cached = |x: f64| self.bridge(x);
        self.model
            .jacobian_with(self.input.value(t), z, f0, &cached)
    }

    fn typical(&self, c: usize) -> f64 {
        let s = &self.model.servo;
        match c {
            0 => s.valve.x_max_m * s.lever_ratio,
            1 => 0.1,
            _ => (s.supply_pa - s.return_pa).abs().max(1e5),
        }
    }
}

/// Either closed-loop model, behind one interface.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per simulation; boxing buys nothing
pub enum ClosedLoop {
    /// `dy/dt = v(X)`.
    QuasiStatic(QuasiStatic),
    /// Compressible chambers, mass, friction.
    Dynamic(Dynamic),
}

/// Where a simulation stands, to continue it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopRun {
    /// Time (s).
    pub t_s: f64,
    state: [f64; 5],
    step_s: f64,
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

    /// The state at rest at t = 0.
    #[must_use]
    pub fn start(&self) -> LoopRun {
        let state = match self {
            Self::QuasiStatic(_) => [0.0; 5],
            Self::Dynamic(d) => {
                let z = d.initial;
                [z[0], z[1], z[2], z[3], z[4]]
            }
        };
        LoopRun {
            t_s: 0.0,
            state,
            step_s: 1e-4,
        }
    }

    fn view(&self, input: &Input, t: f64, z: &[f64]) -> LoopState {
        match self {
            Self::QuasiStatic(m) => QuasiStaticOde::new(m, *input, z[1]).view(t, z[0]),
            Self::Dynamic(d) => {
                let lever = input.value(t);
                let s = &d.servo;
                LoopState {
                    t_s: t,
                    lever_m: lever,
                    body_m: z[0],
                    speed_m_s: z[1],
                    opening_m: spool_opening_m(lever, z[0], s.lever_ratio, s.valve.x_max_m),
                    p1_pa: z[2],
                    p2_pa: z[3],
                    has_pressures: true,
                }
            }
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
        let tol = *tol;
        match self {
            Self::QuasiStatic(m) => {
                // state[1]: the lever backlash's memory (SPEC §15).
                let ode = QuasiStaticOde::new(m, *input, run.state[1]);
                let (z, stats) = integrator::integrate(
                    &ode,
                    run.t_s,
                    Vector1::new(run.state[0]),
                    t_end,
                    &mut run.step_s,
                    &tol,
                    |t, z| {
                        ode.accept(t);
                        observe(&ode.view(t, z[0]));
                    },
                )?;
                run.state[0] = z[0];
                run.state[1] = ode.played();
                run.t_s = t_end;
                Ok(stats)
            }
            Self::Dynamic(d) => {
                let ode = DynamicOde {
                    model: d,
                    input: *input,
                    last_bridge: std::cell::Cell::new(None),
                };
                let (z, stats) = integrator::integrate(
                    &ode,
                    run.t_s,
                    SVector::<f64, 5>::from(run.state),
                    t_end,
                    &mut run.step_s,
                    &tol,
                    |t, z| observe(&self.view(input, t, z.as_slice())),
                )?;
                run.state = [z[0], z[1], z[2], z[3], z[4]];
                run.t_s = t_end;
                Ok(stats)
            }
        }
    }
}
