//! The quasi-static closed loop (SPEC §9.2): `dy/dt = v(X)` on the tabulated speed gain,
//! with the lever's backlash (SPEC §15).

use std::cell::Cell;

use nalgebra::{SMatrix, Vector1};

use super::bridge::BridgeError;
use super::input::{Input, LeverPlay, LoopState};
use super::integrator::OdeSystem;
use super::servo::Servo;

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
    backlash_m: f64,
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
            backlash_m: 0.0,
        }
    }

    /// The same loop with a lever backlash `b_L` (m at the lever, SPEC §15): the spool
    /// follows the error `x_e − y` only once the play is taken up — a backlash element
    /// of width `b_L`, centred. 0: none (the loop as without it, bit for bit).
    #[must_use]
    pub fn with_backlash(mut self, backlash_m: f64) -> Self {
        self.backlash_m = backlash_m.max(0.0);
        self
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

    /// `∂(dy/dt)/∂y` at the loop's state `s` (1/s): `−v'(X)/G` where the opening is not
    /// stopped at ±x_max, 0 where it is (the body's motion does not move the spool
    /// there). The lever's play does not depend on the body (it is in the input
    /// linkage), so this is the whole of the one state's variational equation,
    /// `dΦ/dt = J·Φ`: what a cycle's sensitivity to its starting body is made of.
    #[must_use]
    pub fn state_jacobian_per_s(&self, s: &LoopState) -> f64 {
        if s.opening_m.abs() < self.x_max_m {
            -self.speed_at(s.opening_m).1 / self.lever_ratio
        } else {
            0.0
        }
    }

    /// Slope of the speed gain at null (1/s): central difference over one grid step.
    #[must_use]
    pub fn slope_at_null(&self) -> f64 {
        let (a, _) = self.speed_at(-self.step_m);
        let (b, _) = self.speed_at(self.step_m);
        (b - a) / (2.0 * self.step_m)
    }
}

pub(super) struct QuasiStaticOde<'a> {
    model: &'a QuasiStatic,
    input: Input,
    /// The input at the last time asked, `(t, x_e, ẋ_e)`: a step asks for the same time
    /// up to four times (its end, the next step's Jacobian and ∂f/∂t, the observer).
    last_input: Cell<(f64, f64, f64)>,
    /// The lever backlash and its memory.
    play: LeverPlay,
}

impl<'a> QuasiStaticOde<'a> {
    /// The loop of `model` under `input`, the backlash's memory at `played_m`.
    pub(super) fn new(model: &'a QuasiStatic, input: Input, played_m: f64) -> Self {
        Self {
            model,
            input,
            last_input: Cell::new((f64::NAN, 0.0, 0.0)),
            play: LeverPlay::new(model.backlash_m, played_m),
        }
    }

    /// The lever input the spool sees for the lever at `x_e` (m), and whether the play is
    /// taken up.
    fn transmitted(&self, x_e: f64) -> (f64, bool) {
        self.play.transmitted(x_e)
    }

    /// Keeps the backlash's memory at an accepted step.
    pub(super) fn accept(&self, t: f64) {
        self.play.accept(self.input_at(t).0);
    }

    /// The backlash's memory: the lever input the spool saw last (m).
    pub(super) fn played(&self) -> f64 {
        self.play.played()
    }

    /// The spool opening at lever `lever_m` and body `body_m` (m).
    fn opening(&self, lever_m: f64, body_m: f64) -> f64 {
        let m = self.model;
        ((self.transmitted(lever_m).0 - body_m) / m.lever_ratio).clamp(-m.x_max_m, m.x_max_m)
    }

    /// The state at `t` with body `body_m`.
    pub(super) fn view(&self, t: f64, body_m: f64) -> LoopState {
        let lever_m = self.input_at(t).0;
        let x = self.opening(lever_m, body_m);
        LoopState {
            t_s: t,
            lever_m,
            body_m,
            speed_m_s: self.model.speed_at(x).0,
            opening_m: x,
            p1_pa: 0.0,
            p2_pa: 0.0,
            has_pressures: false,
        }
    }

    /// `(x_e(t), ẋ_e(t))`, from the cache when `t` was the last time asked.
    pub(super) fn input_at(&self, t: f64) -> (f64, f64) {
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
        let raw = (self.transmitted(lever_m).0 - body_m) / m.lever_ratio;
        if raw.abs() < m.x_max_m {
            m.speed_at(raw).1
        } else {
            0.0
        }
    }
}

impl OdeSystem<1> for QuasiStaticOde<'_> {
    fn rhs(&self, t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        let x = self.opening(self.input_at(t).0, y[0]);
        Vector1::new(self.model.speed_at(x).0)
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
        // Inside the play the spool does not follow the lever.
        let rate = if self.transmitted(lever).1 { rate } else { 0.0 };
        Vector1::new(self.slope(lever, y[0]) * rate / self.model.lever_ratio)
    }

    fn typical(&self, _c: usize) -> f64 {
        self.model.x_max_m * self.model.lever_ratio
    }
}
