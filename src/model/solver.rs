//! Numerical building blocks in argmin's shape: a residual you can test alone, a solver
//! that returns a report (root, iterations, residual, termination), never a panic.
//!
//! - [`brent`]: bracketed root of a scalar function (Brent–Dekker), always converges on a
//!   sign change.
//! - [`expand_bracket`]: grows an interval geometrically until the function changes sign.
//! - [`newton`]: damped, projected Newton for small dense systems (nalgebra LU), used as
//!   the fast path of the bridge solves; the callers fall back on nested [`brent`] solves
//!   when it does not converge, so every solve is bracketed in the end.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// Why an iterative solve stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// The residual met its tolerance.
    Converged,
    /// The step fell to the rounding level of the unknowns: the residual is as small as
    /// f64 arithmetic allows.
    StepAtRoundoff,
}

/// Errors of the scalar and system solvers.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The two ends of the interval do not bracket a root.
    #[error("no sign change between {lo} and {hi} (f = {f_lo:e}, {f_hi:e})")]
    NotBracketed {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Function value at the lower end.
        f_lo: f64,
        /// Function value at the upper end.
        f_hi: f64,
    },
    /// The iteration limit was reached.
    #[error("no convergence after {iterations} iterations (residual {residual:e})")]
    MaxIterations {
        /// Iterations done.
        iterations: u32,
        /// Last residual.
        residual: f64,
    },
    /// A function value was not finite.
    #[error("non-finite value while solving")]
    NotFinite,
}

/// Result of a scalar root search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootReport {
    /// The root.
    pub root: f64,
    /// Function value at the root.
    pub residual: f64,
    /// Function evaluations used.
    pub iterations: u32,
    /// Why it stopped.
    pub termination: Termination,
}

/// Brent–Dekker root of `f` on `[lo, hi]`, which must bracket a sign change. Stops when
/// `|f| ≤ f_tol` or the bracket is narrower than `x_tol` (plus rounding of the root).
///
/// # Errors
/// [`SolveError::NotBracketed`] without a sign change, [`SolveError::NotFinite`] on NaN.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    lo: f64,
    hi: f64,
    x_tol: f64,
    f_tol: f64,
) -> Result<RootReport, SolveError> {
    const MAX_ITER: u32 = 200;
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if !fa.is_finite() || !fb.is_finite() {
        return Err(SolveError::NotFinite);
    }
    let done = |x: f64, fx: f64, iterations, termination| {
        Ok(RootReport {
            root: x,
            residual: fx,
            iterations,
            termination,
        })
    };
    if fa.abs() <= f_tol {
        return done(a, fa, 2, Termination::Converged);
    }
    if fb.abs() <= f_tol {
        return done(b, fb, 2, Termination::Converged);
    }
    if fa.signum() == fb.signum() {
        return Err(SolveError::NotBracketed {
            lo,
            hi,
            f_lo: fa,
            f_hi: fb,
        });
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for iteration in 0..MAX_ITER {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * x_tol;
        let xm = 0.5 * (c - b);
        if fb.abs() <= f_tol {
            return done(b, fb, iteration + 3, Termination::Converged);
        }
        if xm.abs() <= tol1 {
            return done(b, fb, iteration + 3, Termination::StepAtRoundoff);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let (p, q) = interpolation_step((a, fa), (b, fb), (c, fc), xm);
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(SolveError::NotFinite);
        }
    }
    Err(SolveError::MaxIterations {
        iterations: MAX_ITER,
        residual: fb,
    })
}

/// Brent's interpolation step from `b` as `p / q`, `p ≥ 0`: the secant through `a` and
/// `b` when `a == c`, the inverse quadratic through the three points otherwise (`xm` the
/// half-interval from `b` towards `c`).
fn interpolation_step(
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    (c, fc): (f64, f64),
    xm: f64,
) -> (f64, f64) {
    let s = fb / fa;
    let (mut p, mut q);
    if a == c {
        p = 2.0 * xm * s;
        q = 1.0 - s;
    } else {
        let qq = fa / fc;
        let r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
    }
    if p > 0.0 {
        q = -q;
    }
    p = p.abs();
    (p, q)
}

/// Grows `[lo, hi]` (moving the end whose value has the same sign as the other end's,
/// doubling the width each time) until `f` changes sign. Returns the bracket.
///
/// # Errors
/// [`SolveError::NotBracketed`] after 200 doublings, [`SolveError::NotFinite`] on NaN.
pub fn expand_bracket<F: FnMut(f64) -> f64>(
    mut f: F,
    mut lo: f64,
    mut hi: f64,
    decreasing: bool,
) -> Result<(f64, f64), SolveError> {
    let mut width = (hi - lo).abs().max(f64::MIN_POSITIVE);
    let (mut f_lo, mut f_hi) = (f(lo), f(hi));
    for _ in 0..200 {
        if !f_lo.is_finite() || !f_hi.is_finite() {
            return Err(SolveError::NotFinite);
        }
        if f_lo == 0.0 || f_hi == 0.0 || f_lo.signum() != f_hi.signum() {
            return Ok((lo, hi));
        }
        width *= 2.0;
        // For a decreasing function both values positive means the root lies above.
        let root_above = (f_hi > 0.0) == decreasing;
        if root_above {
            lo = hi;
            f_lo = f_hi;
            hi += width;
            f_hi = f(hi);
        } else {
            hi = lo;
            f_hi = f_lo;
            lo -= width;
            f_lo = f(lo);
        }
    }
    Err(SolveError::NotBracketed { lo, hi, f_lo, f_hi })
}

/// One evaluation of a system for [`newton`].
pub struct SystemEval<const N: usize> {
    /// Residual vector.
    pub residual: SVector<f64, N>,
    /// Jacobian of the residual.
    pub jacobian: SMatrix<f64, N, N>,
    /// Per-component tolerance on the residual at this point.
    pub tolerance: SVector<f64, N>,
}

/// Result of a [`newton`] solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonReport<const N: usize> {
    /// The solution.
    pub solution: SVector<f64, N>,
    /// Newton iterations (Jacobian solves) used.
    pub iterations: u32,
    /// Largest `|residual_i| / tolerance_i` at the solution (≤ 1 when converged).
    pub residual_ratio: f64,
    /// Why it stopped.
    pub termination: Termination,
}

/// Damped, projected Newton on `eval(z) = 0`. `weight` scales each residual in the merit
/// function `Σ (w_i·r_i)²` of the backtracking line search; `project` maps a trial point
/// into the admissible box. Returns `None` when it does not converge within `max_iter`,
/// the Jacobian is singular or a value is not finite: the caller then uses its bracketed
/// fallback.
pub fn newton<const N: usize>(
    start: SVector<f64, N>,
    weight: &SVector<f64, N>,
    max_iter: u32,
    mut eval: impl FnMut(&SVector<f64, N>) -> SystemEval<N>,
    project: impl Fn(&mut SVector<f64, N>),
) -> Option<NewtonReport<N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let merit = |r: &SVector<f64, N>| r.component_mul(weight).norm_squared();
    let mut z = start;
    project(&mut z);
    let mut current = eval(&z);
    for iteration in 0..=max_iter {
        let ratio = residual_ratio(&current);
        if !ratio.is_finite() {
            return None;
        }
        if ratio <= 1.0 {
            return Some(NewtonReport {
                solution: z,
                iterations: iteration,
                residual_ratio: ratio,
                termination: Termination::Converged,
            });
        }
        if iteration == max_iter {
            return None;
        }
        let step = current.jacobian.lu().solve(&(-current.residual))?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        // A step at the rounding level of the unknowns cannot improve the residual.
        let at_roundoff = step
            .iter()
            .zip(z.iter())
            .all(|(s, x)| s.abs() <= 8.0 * f64::EPSILON * x.abs());
        if at_roundoff {
            return Some(NewtonReport {
                solution: z,
                iterations: iteration,
                residual_ratio: ratio,
                termination: Termination::StepAtRoundoff,
            });
        }
        let merit0 = merit(&current.residual);
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..40 {
            let mut trial = z + step * alpha;
            project(&mut trial);
            let next = eval(&trial);
            if merit(&next.residual) <= (1.0 - 1e-4 * alpha) * merit0 {
                accepted = Some((trial, next));
                break;
            }
            alpha *= 0.5;
        }
        let (trial, next) = accepted?;
        z = trial;
        current = next;
    }
    None
}

fn residual_ratio<const N: usize>(e: &SystemEval<N>) -> f64 {
    e.residual
        .iter()
        .zip(e.tolerance.iter())
        .map(|(r, t)| r.abs() / t)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn brent_finds_cubic_root() {
        let r = brent(|x| x * x * x - 2.0, 0.0, 2.0, 1e-14, 0.0).unwrap();
        assert!((r.root - 2f64.cbrt()).abs() < 1e-12);
        assert!(r.iterations < 60);
    }

    #[test]
    fn brent_refuses_a_non_bracket() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12, 0.0),
            Err(SolveError::NotBracketed { .. })
        ));
    }

    #[test]
    fn bracket_expansion_finds_far_root() {
        let (lo, hi) = expand_bracket(|x| 1000.0 - x, 0.0, 1.0, true).unwrap();
        assert!(lo <= 1000.0 && hi >= 1000.0);
        let (lo, hi) = expand_bracket(|x| -1000.0 - x, 0.0, 1.0, true).unwrap();
        assert!(lo <= -1000.0 && hi >= -1000.0);
    }

    #[test]
    fn newton_solves_a_nonlinear_pair() {
        // x² + y² = 4, x = y  → x = y = √2.
        let report = newton(
            Vector2::new(3.0, 0.5),
            &Vector2::new(1.0, 1.0),
            50,
            |z| SystemEval {
                residual: Vector2::new(z[0] * z[0] + z[1] * z[1] - 4.0, z[0] - z[1]),
                jacobian: Matrix2::new(2.0 * z[0], 2.0 * z[1], 1.0, -1.0),
                tolerance: Vector2::new(1e-12, 1e-12),
            },
            |_| {},
        )
        .unwrap();
        assert!((report.solution[0] - 2f64.sqrt()).abs() < 1e-10);
        assert!(report.residual_ratio <= 1.0);
    }
}
