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
}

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
        }
    }
}

pub use super::input::Input;

/// A common view of the state of either model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopState {
    /// Time (s).
    pub t_s: f64,
    /// Lever input x_e (m).
    pub lever_m: f64,
    /// Body position y (m).
    pub body_m: f64,
    /// Body speed (m/s).
    pub speed_m_s: f64,
    /// Spool opening X (m).
    pub opening_m: f64,
    /// Chamber 1 pressure (Pa); the quasi-static model gives none (NaN is never used:
    /// see [`LoopState::has_pressures`]).
    pub p1_pa: f64,
    /// Chamber 2 pressure (Pa).
    pub p2_pa: f64,
    /// Whether p1/p2 are meaningful (dynamic model).
    pub has_pressures: bool,
}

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

/// Steady speed at the design load (E13) at successive openings, each solve warm-started
/// from the previous one: the tabulation of [`QuasiStatic`].
#[derive(Default)]
struct WarmSpeed {
    blocked: Option<[f64; 3]>,
    motion: Option<[f64; 4]>,
}

impl WarmSpeed {
    fn at(&mut self, servo: &Servo, x: f64) -> Result<f64, BridgeError> {
        let bridge = servo.bridge_at(x);
        let blocked = bridge.solve_blocked(self.blocked)?;
        self.blocked = Some([blocked.ps_pa, blocked.p1_pa, blocked.p2_pa]);
        let m = bridge.solve_motion(&servo.jack, servo.jack.load_n, &blocked, self.motion)?;
        self.motion = (m.speed_m_s != 0.0).then_some([m.ps_pa, m.p1_pa, m.p2_pa, m.speed_m_s]);
        Ok(m.speed_m_s)
    }
}

/// Quasi-static loop: the speed gain v(X) on a uniform opening grid.
#[derive(Clone, Debug, PartialEq)]
pub struct QuasiStatic {
    x_max_m: f64,
    lever_ratio: f64,
    step_m: f64,
    speed_m_s: Vec<f64>,
}

impl QuasiStatic {
    /// Tabulates `v(X)` at `points` openings (warm-started static motion solves).
    ///
    /// # Errors
    /// A failed static solve.
    pub fn new(servo: &Servo, points: usize) -> Result<Self, BridgeError> {
        let n = points.max(3);
        let x_max = servo.valve.x_max_m;
        let step = 2.0 * x_max / (n - 1) as f64;
        let mut speed = Vec::with_capacity(n);
        let mut warm = WarmSpeed::default();
        for k in 0..n {
            let x = if 2 * k + 1 == n {
                0.0
            } else {
                -x_max + step * k as f64
            };
            speed.push(warm.at(servo, x)?);
        }
        Ok(Self::from_table(x_max, servo.lever_ratio, speed))
    }

    /// The speed gain on a grid `factor`× finer than `coarse_m_s`, a table already
    /// computed on the uniform grid of `coarse_m_s.len()` openings over ±x_max (e.g. the
    /// static curves' speed gain): between two coarse points the fine points are solved
    /// (warm-started, as [`QuasiStatic::new`]) only where linear interpolation of the
    /// coarse table could be off by more than `tol_m_s` — the second difference / 8 of
    /// either end exceeds it, the dead band's knees and the restriction's saturation —
    /// and interpolated elsewhere. With `factor = 4` on a 201-point table this is the
    /// 801-point table of [`ClosedLoop::new`] where it matters, at a fraction of its cost.
    ///
    /// # Errors
    /// A failed static solve.
    pub fn refined(
        servo: &Servo,
        coarse_m_s: &[f64],
        factor: usize,
        tol_m_s: f64,
    ) -> Result<Self, BridgeError> {
        let n = coarse_m_s.len();
        let factor = factor.max(1);
        let x_max = servo.valve.x_max_m;
        if n < 3 {
            return Ok(Self::from_table(
                x_max,
                servo.lever_ratio,
                coarse_m_s.to_vec(),
            ));
        }
        let fine_n = (n - 1) * factor + 1;
        let step = 2.0 * x_max / (fine_n - 1) as f64;
        let curvature = |k: usize| {
            if k == 0 || k + 1 >= n {
                0.0
            } else {
                (coarse_m_s[k - 1] - 2.0 * coarse_m_s[k] + coarse_m_s[k + 1]).abs() / 8.0
            }
        };
        let mut fine = Vec::with_capacity(fine_n);
        let mut warm = WarmSpeed::default();
        for k in 0..n - 1 {
            let (v0, v1) = (coarse_m_s[k], coarse_m_s[k + 1]);
            fine.push(v0);
            let solve = curvature(k).max(curvature(k + 1)) > tol_m_s;
            for j in 1..factor {
                let i = k * factor + j;
                if solve {
                    fine.push(warm.at(servo, -x_max + step * i as f64)?);
                } else {
                    let t = j as f64 / factor as f64;
                    fine.push(v0 + t * (v1 - v0));
                }
            }
            if !solve {
                warm = WarmSpeed::default();
            }
        }
        fine.push(coarse_m_s[n - 1]);
        Ok(Self::from_table(x_max, servo.lever_ratio, fine))
    }

    /// From a speed table on a uniform grid over ±x_max.
    #[must_use]
    pub fn from_table(x_max_m: f64, lever_ratio: f64, speed_m_s: Vec<f64>) -> Self {
        let n = speed_m_s.len().max(2);
        Self {
            x_max_m,
            lever_ratio,
            step_m: 2.0 * x_max_m / (n - 1) as f64,
            speed_m_s,
        }
    }

    /// `v(X)` (m/s) and `dv/dX` (1/s) by linear interpolation.
    #[must_use]
    pub fn speed_at(&self, opening_m: f64) -> (f64, f64) {
        let n = self.speed_m_s.len();
        let s = ((opening_m + self.x_max_m) / self.step_m).clamp(0.0, (n - 1) as f64);
        // s ≥ 0: the cast truncates as floor() would (without a libm call per step).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let k = (s as usize).min(n - 2);
        let t = s - k as f64;
        let (v0, v1) = (self.speed_m_s[k], self.speed_m_s[k + 1]);
        (v0 + t * (v1 - v0), (v1 - v0) / self.step_m)
    }

    /// Slope of the speed gain at null (1/s): central difference over one grid step.
    #[must_use]
    pub fn slope_at_null(&self) -> f64 {
        let (a, _) = self.speed_at(-self.step_m);
        let (b, _) = self.speed_at(self.step_m);
        (b - a) / (2.0 * self.step_m)
    }
}

struct QuasiStaticOde<'a> {
    model: &'a QuasiStatic,
    input: Input,
    /// The input at the last time asked, `(t, x_e, ẋ_e)`: a step asks for the same time
    /// up to four times (its end, the next step's Jacobian and ∂f/∂t, the observer).
    last_input: std::cell::Cell<(f64, f64, f64)>,
}

impl<'a> QuasiStaticOde<'a> {
    fn new(model: &'a QuasiStatic, input: Input) -> Self {
        Self {
            model,
            input,
            last_input: std::cell::Cell::new((f64::NAN, 0.0, 0.0)),
        }
    }

    /// `(x_e(t), ẋ_e(t))`, from the cache when `t` was the last time asked.
    fn input_at(&self, t: f64) -> (f64, f64) {
        let (t0, x, v) = self.last_input.get();
        if t0 == t {
            return (x, v);
        }
        let (x, v) = self.input.value_and_rate(t);
        self.last_input.set((t, x, v));
        (x, v)
    }

    /// `dv/dX` at the opening of lever `lever_m` and body `body_m` (1/s), 0 where the
    /// opening is saturated.
    fn slope(&self, lever_m: f64, body_m: f64) -> f64 {
        let m = self.model;
        let raw = (lever_m - body_m) / m.lever_ratio;
        if raw.abs() < m.x_max_m {
            m.speed_at(raw).1
        } else {
            0.0
        }
    }
}

impl OdeSystem<1> for QuasiStaticOde<'_> {
    fn rhs(&self, t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        let m = self.model;
        let x = spool_opening_m(self.input_at(t).0, y[0], m.lever_ratio, m.x_max_m);
        Vector1::new(m.speed_at(x).0)
    }

    fn jacobian(&self, t: f64, y: &Vector1<f64>, _f0: &Vector1<f64>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(-self.slope(self.input_at(t).0, y[0]) / self.model.lever_ratio)
    }

    /// `∂f/∂t = v'(X)·ẋ_e/G` (0 where the opening is saturated), exact for the
    /// interpolated table (the forward difference of the default cost one more solve).
    fn time_derivative(
        &self,
        t: f64,
        y: &Vector1<f64>,
        _f0: &Vector1<f64>,
        _step: f64,
    ) -> Vector1<f64> {
        let (lever, rate) = self.input_at(t);
        Vector1::new(self.slope(lever, y[0]) * rate / self.model.lever_ratio)
    }

    fn typical(&self, _c: usize) -> f64 {
        self.model.x_max_m * self.model.lever_ratio
    }
}

/// The state of the quasi-static loop at `t` with lever `lever_m` and body `body_m`.
fn quasi_static_view(m: &QuasiStatic, lever_m: f64, t: f64, body_m: f64) -> LoopState {
    let x = spool_opening_m(lever_m, body_m, m.lever_ratio, m.x_max_m);
    LoopState {
        t_s: t,
        lever_m,
        body_m,
        speed_m_s: m.speed_at(x).0,
        opening_m: x,
        p1_pa: 0.0,
        p2_pa: 0.0,
        has_pressures: false,
    }
}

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
        // u̇ = (P1·S1 − P2·S2 − F·tanh(u/v_s) − F_L − k·y)/m
        m[(1, 1)] = -seal * (1.0 - t * t) / d.friction_smoothing_m_s / d.mass_kg;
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
        let mut j = self.jacobian_columns_1_to_4(lever_m, z, bridge_at);
        let typical = self.servo.valve.x_max_m * self.servo.lever_ratio;
        let h = 1e-7 * z[0].abs().max(typical);
        let mut zp = *z;
        zp[0] += h;
        let fp = self.derivative_with(lever_m, &zp, bridge_at);
        j.set_column(0, &((fp - f0) / h));
        j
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
        let travel = y.clamp(-d.stroke_half_m, d.stroke_half_m);
        let v1 = d.dead_volume_m3 + j.s1_m2 * (d.stroke_half_m + travel);
        let v2 = d.dead_volume_m3 + j.s2_m2 * (d.stroke_half_m - travel);
        let friction = if u >= 0.0 {
            j.friction_ext_n
        } else {
            j.friction_ret_n
        } * (u / d.friction_smoothing_m_s).tanh();
        let force = p1 * j.s1_m2 - p2 * j.s2_m2 - friction - j.load_n - d.spring_n_m * y;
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
            d.bulk_modulus_pa / v1 * (q1 - j.s1_m2 * u),
            d.bulk_modulus_pa / v2 * (q2 + j.s2_m2 * u),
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
            ModelKind::QuasiStatic => Self::QuasiStatic(QuasiStatic::new(servo, 801)?),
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
            Self::QuasiStatic(m) => quasi_static_view(m, input.value(t), t, z[0]),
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
                let ode = QuasiStaticOde::new(m, *input);
                let (z, stats) = integrator::integrate(
                    &ode,
                    run.t_s,
                    Vector1::new(run.state[0]),
                    t_end,
                    &mut run.step_s,
                    &tol,
                    |t, z| observe(&quasi_static_view(m, ode.input_at(t).0, t, z[0])),
                )?;
                run.state[0] = z[0];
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
