//! A stiff ODE integrator with error control: the modified Rosenbrock formula of order
//! 2(3) of Shampine & Reichelt (MATLAB's ode23s), L-stable, one LU of `W = I − h·d·J` per
//! step (nalgebra), embedded error estimate, step-size control. Used by the closed-loop
//! models (SPEC §9), whose dynamic form is stiff (hydraulic stiffness, smoothed friction).

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// A system `dy/dt = f(t, y)` of `N` states.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// The Jacobian `∂f/∂y`; by default forward differences.
    fn jacobian(&self, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let mut j = SMatrix::<f64, N, N>::zeros();
        for c in 0..N {
            let h = 1e-7 * y[c].abs().max(self.typical(c));
            let mut yp = *y;
            yp[c] += h;
            let fp = self.rhs(t, &yp);
            j.set_column(c, &((fp - f0) / h));
        }
        j
    }

    /// `∂f/∂t` at `(t, y)`, where `f0 = f(t, y)` (the lever input depends on time); by
    /// default a forward difference.
    fn time_derivative(
        &self,
        t: f64,
        y: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        step: f64,
    ) -> SVector<f64, N> {
        let dt = 1e-7 * step.max(1e-9);
        (self.rhs(t + dt, y) - f0) / dt
    }

    /// Typical magnitude of state `c` (absolute error scale and difference step).
    fn typical(&self, c: usize) -> f64;
}

/// Tolerances and limits of a solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance as a fraction of each state's typical magnitude.
    pub atol_fraction: f64,
    /// Largest step (s).
    pub h_max: f64,
    /// Most steps before giving up.
    pub max_steps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-5,
            atol_fraction: 1e-6,
            h_max: f64::INFINITY,
            max_steps: 2_000_000,
        }
    }
}

/// Counters of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Why a solve stopped early.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The step size fell below the rounding of t.
    #[error("step size underflow at t = {t} s")]
    StepUnderflow {
        /// Time reached.
        t: f64,
    },
    /// Too many steps.
    #[error("more than {max_steps} steps before t = {t} s")]
    TooManySteps {
        /// Limit.
        max_steps: usize,
        /// Time reached.
        t: f64,
    },
    /// A singular iteration matrix or a non-finite state.
    #[error("singular or non-finite step at t = {t} s")]
    Singular {
        /// Time reached.
        t: f64,
    },
}

/// Integrates from `t0` to `t1`, calling `observe(t, y)` after every accepted step (and
/// once at `t0`). `h` is the initial step guess, updated to the last step size so that a
/// following call continues smoothly.
///
/// # Errors
/// [`IntegrationError`] on step underflow, too many steps or a singular step.
pub fn integrate<const N: usize, S: OdeSystem<N>>(
    system: &S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    h: &mut f64,
    tol: &Tolerances,
    mut observe: impl FnMut(f64, &SVector<f64, N>),
) -> Result<(SVector<f64, N>, Stats), IntegrationError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let d = 1.0 / (2.0 + std::f64::consts::SQRT_2);
    let e32 = 6.0 + std::f64::consts::SQRT_2;
    let mut stats = Stats::default();
    let mut t = t0;
    let mut y = y0;
    let span = t1 - t0;
    if span <= 0.0 {
        observe(t, &y);
        return Ok((y, stats));
    }
    let h_max = tol.h_max.min(span);
    let mut step = if h.is_finite() && *h > 0.0 {
        h.min(h_max)
    } else {
        span.min(h_max) * 1e-3
    };
    let scale = SVector::<f64, N>::from_fn(|c, _| tol.atol_fraction * system.typical(c));
    let mut f0 = system.rhs(t, &y);
    stats.evaluations += 1;
    observe(t, &y);
    while t < t1 {
        if stats.accepted + stats.rejected >= tol.max_steps {
            return Err(IntegrationError::TooManySteps {
                max_steps: tol.max_steps,
                t,
            });
        }
        let last = t + step >= t1 - 1e-12 * span.abs();
        if last {
            step = t1 - t;
        }
        if step <= 4.0 * f64::EPSILON * t.abs().max(span) {
            return Err(IntegrationError::StepUnderflow { t });
        }
        let jac = system.jacobian(t, &y, &f0);
        stats.evaluations += N;
        let ft = system.time_derivative(t, &y, &f0, step);
        stats.evaluations += 1;
        let solve = solver(SMatrix::<f64, N, N>::identity() - jac * (step * d));
        let Some(k1) = solve(f0 + ft * (step * d)) else {
            return Err(IntegrationError::Singular { t });
        };
        let f1 = system.rhs(t + 0.5 * step, &(y + k1 * (0.5 * step)));
        let Some(k2) = solve(f1 - k1).map(|k| k + k1) else {
            return Err(IntegrationError::Singular { t });
        };
        let y_new = y + k2 * step;
        let f2 = system.rhs(t + step, &y_new);
        let Some(k3) = solve(f2 - (k2 - f1) * e32 - (k1 - f0) * 2.0 + ft * (step * d)) else {
            return Err(IntegrationError::Singular { t });
        };
        stats.evaluations += 2;
        let err = (k1 - k2 * 2.0 + k3) * (step / 6.0);
        let ratio = (0..N)
            .map(|c| {
                let sc = scale[c] + tol.rtol * y[c].abs().max(y_new[c].abs());
                (err[c] / sc).abs()
            })
            .fold(0.0, f64::max);
        if !ratio.is_finite() || !y_new.iter().all(|v| v.is_finite()) {
            stats.rejected += 1;
            step *= 0.25;
            continue;
        }
        if ratio <= 1.0 {
            t = if last { t1 } else { t + step };
            y = y_new;
            f0 = f2;
            stats.accepted += 1;
            observe(t, &y);
            *h = step;
        } else {
            stats.rejected += 1;
        }
        // Third-order error estimate: factor 0.8·(1/ratio)^(1/3), safeguarded. At the
        // step limit with the factor ≥ 1 (ratio ≤ 0.8³) the step stays at the limit: no
        // cube root (a closed-loop run takes most of its steps there).
        step = if step >= h_max && ratio <= 0.512 {
            h_max
        } else {
            let factor = if ratio > 0.0 { 0.8 / ratio.cbrt() } else { 5.0 };
            (step * factor.clamp(0.2, 5.0)).min(h_max)
        };
    }
    Ok((y, stats))
}

/// The solver of `W·x = b`: for one state a division (the same arithmetic as nalgebra's
/// LU solve, without building the factors at every step), else an LU; `None` when `W` is
/// singular.
fn solver<const N: usize>(
    w: SMatrix<f64, N, N>,
) -> impl Fn(SVector<f64, N>) -> Option<SVector<f64, N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let lu = (N > 1).then(|| w.lu());
    let w00 = w[(0, 0)];
    move |b| match &lu {
        Some(lu) => lu.solve(&b),
        None => (w00 != 0.0).then(|| b / w00),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2};

    struct Decay(f64);
    impl OdeSystem<1> for Decay {
        fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
            Vector1::new(-self.0 * y[0])
        }
        fn typical(&self, _c: usize) -> f64 {
            1.0
        }
    }

    #[test]
    fn exponential_decay_to_tolerance() {
        let mut h = 1e-3;
        let tol = Tolerances {
            rtol: 1e-7,
            atol_fraction: 1e-10,
            ..Tolerances::default()
        };
        let (y, stats) = integrate(
            &Decay(2.0),
            0.0,
            Vector1::new(1.0),
            1.0,
            &mut h,
            &tol,
            |_, _| {},
        )
        .unwrap();
        assert!((y[0] - (-2.0f64).exp()).abs() < 1e-5, "{}", y[0]);
        assert!(stats.accepted > 10);
    }

    /// Very stiff linear pair: a fast mode of −1e7 /s beside a slow forced one. An
    /// explicit method would need ~1e7 steps; the L-stable Rosenbrock takes a few hundred.
    struct Stiff;
    impl OdeSystem<2> for Stiff {
        fn rhs(&self, t: f64, y: &Vector2<f64>) -> Vector2<f64> {
            Vector2::new(-1e7 * (y[0] - t.sin()), y[0] - y[1])
        }
        fn typical(&self, _c: usize) -> f64 {
            1.0
        }
    }

    #[test]
    fn stiff_system_takes_few_steps() {
        let mut h = 1e-6;
        let tol = Tolerances {
            rtol: 1e-6,
            atol_fraction: 1e-9,
            ..Tolerances::default()
        };
        let (y, stats) = integrate(
            &Stiff,
            0.0,
            Vector2::new(0.0, 0.0),
            3.0,
            &mut h,
            &tol,
            |_, _| {},
        )
        .unwrap();
        assert!((y[0] - 3f64.sin()).abs() < 1e-5);
        // y1' = sin t − y1 → y1 = (sin t − cos t + e^{−t})/2.
        let exact = 0.5 * (3f64.sin() - 3f64.cos() + (-3f64).exp());
        assert!((y[1] - exact).abs() < 1e-4, "{} vs {exact}", y[1]);
        assert!(stats.accepted < 5_000, "{stats:?}");
    }
}
