//! Levenberg–Marquardt least squares with box bounds (projected steps, Nielsen's damping
//! update), finite-difference Jacobian, and parameter uncertainties from the Jacobian at
//! the solution. nalgebra dense normal equations: problems here have ≤ 12 parameters.
//!
//! Kept rather than the `levenberg-marquardt` crate (0.15), after comparing both on the fit
//! test's problem (C_q and four overlaps, 243 residuals; `tools/numerics-compare`): from
//! the default start ours takes 53 model evaluations / 9.8 ms, the crate 54 / 10.0 ms;
//! from far away (C_q 0.98, overlaps off by 60–80 µm) 60 / 11.1 ms against 61 / 11.3 ms;
//! both reach the same parameters and cost. The crate has no bounds, and the fit must stay
//! in the SPEC ranges (C_q ≤ 1, overlaps within ±x_max…), reports no uncertainties and
//! cannot be cancelled mid-way; it would also pull a second nalgebra (0.34).

use nalgebra::{DMatrix, DVector};

/// Why the fit stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LmTermination {
    /// The relative decrease of the cost or the step fell below tolerance.
    Converged,
    /// The iteration limit was reached before convergence.
    MaxIterations,
    /// No step could reduce the cost (a flat or inconsistent problem).
    Stalled,
    /// The caller cancelled.
    Cancelled,
}

/// Options of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmOptions {
    /// Most iterations.
    pub max_iterations: usize,
    /// Relative cost decrease that counts as converged.
    pub cost_tolerance: f64,
    /// Step, relative to the bound width, that counts as converged.
    pub step_tolerance: f64,
    /// Finite-difference step, relative to the bound width.
    pub fd_step: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            cost_tolerance: 1e-10,
            step_tolerance: 1e-9,
            fd_step: 1e-5,
        }
    }
}

/// Result of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct LmReport {
    /// Fitted parameters.
    pub params: Vec<f64>,
    /// Standard uncertainty of each parameter (from s²·(JᵀJ)⁻¹); NaN when not identifiable.
    pub std_errors: Vec<f64>,
    /// Parameters at a bound at the end.
    pub at_bound: Vec<bool>,
    /// Sum of squared residuals at the start.
    pub initial_cost: f64,
    /// Sum of squared residuals at the end.
    pub final_cost: f64,
    /// Iterations done.
    pub iterations: usize,
    /// Why it stopped.
    pub termination: LmTermination,
    /// Residuals at the end.
    pub residuals: Vec<f64>,
    /// How a change of the residuals moves the solution: `(JᵀJ)⁻¹Jᵀ` (parameters ×
    /// residuals), so that a systematic error `e` of the data moves the parameters by
    /// `gain·e`; `None` when not identifiable.
    pub gain: Option<nalgebra::DMatrix<f64>>,
}

/// Minimises `Σ r(p)²` over `lower ≤ p ≤ upper` from `p0`. `residuals(p)` returns `None`
/// when the model cannot be evaluated there (the step is then rejected); `cancel()` is
/// polled every iteration.
#[must_use]
pub fn levenberg_marquardt(
    mut residuals: impl FnMut(&[f64]) -> Option<Vec<f64>>,
    p0: &[f64],
    lower: &[f64],
    upper: &[f64],
    options: &LmOptions,
    mut cancel: impl FnMut() -> bool,
) -> Option<LmReport> {
    let n = p0.len();
    let width: Vec<f64> = (0..n)
        .map(|i| (upper[i] - lower[i]).abs().max(1e-300))
        .collect();
    let mut p = p0.to_vec();
    clamp(&mut p, lower, upper);
    let r = DVector::from_vec(residuals(&p)?);
    let bounds = Bounds {
        lower,
        upper,
        width,
        options,
        m: r.len(),
    };
    let initial_cost = r.norm_squared();
    let mut state = State {
        p,
        r,
        cost: initial_cost,
        lambda: 1e-3,
        nu: 2.0,
    };
    let mut iterations = 0;
    let mut termination = LmTermination::MaxIterations;
    while iterations < options.max_iterations {
        if cancel() {
            termination = LmTermination::Cancelled;
            break;
        }
        iterations += 1;
        let Some(j) = bounds.jacobian(&state.p, &state.r, &mut residuals) else {
            termination = LmTermination::Stalled;
            break;
        };
        let (accepted, tiny_step) = bounds.damped_step(&mut state, &j, &mut residuals);
        if tiny_step {
            termination = LmTermination::Converged;
            break;
        }
        if !accepted {
            termination = LmTermination::Stalled;
            break;
        }
    }
    let State { p, r, cost, .. } = state;
    // Uncertainties from the Jacobian at the solution.
    let at_bound: Vec<bool> = (0..n)
        .map(|i| {
            let width = &bounds.width;
            (p[i] - lower[i]).abs() <= 1e-9 * width[i] || (upper[i] - p[i]).abs() <= 1e-9 * width[i]
        })
        .collect();
    let j = bounds.jacobian(&p, &r, &mut residuals);
    let (std_errors, gain) = uncertainties(j.as_ref(), cost, bounds.m, n);
    Some(LmReport {
        params: p,
        std_errors,
        at_bound,
        initial_cost,
        final_cost: cost,
        iterations,
        termination,
        residuals: r.iter().copied().collect(),
        gain,
    })
}

/// Each parameter clamped into its bounds.
fn clamp(p: &mut [f64], lower: &[f64], upper: &[f64]) {
    for (i, x) in p.iter_mut().enumerate() {
        *x = x.clamp(lower[i], upper[i]);
    }
}

/// The problem's box, its widths, the options and the number of residuals `m`.
struct Bounds<'a> {
    lower: &'a [f64],
    upper: &'a [f64],
    width: Vec<f64>,
    options: &'a LmOptions,
    m: usize,
}

/// The iterate: parameters, residuals and cost, and the damping (λ, ν).
struct State {
    p: Vec<f64>,
    r: DVector<f64>,
    cost: f64,
    lambda: f64,
    nu: f64,
}

impl Bounds<'_> {
    /// The finite-difference Jacobian (m × n) at `p`, whose residuals are `r`; `None`
    /// when the model cannot be evaluated at a step or returns another number of
    /// residuals.
    fn jacobian(
        &self,
        p: &[f64],
        r: &DVector<f64>,
        residuals: &mut dyn FnMut(&[f64]) -> Option<Vec<f64>>,
    ) -> Option<DMatrix<f64>> {
        let (m, n) = (self.m, p.len());
        let mut j = DMatrix::zeros(m, n);
        for c in 0..n {
            let mut q = p.to_vec();
            let h = self.options.fd_step * self.width[c];
            // Step away from the nearer bound so that the difference stays inside.
            let h = if q[c] + h > self.upper[c] { -h } else { h };
            q[c] += h;
            let rq = DVector::from_vec(residuals(&q)?);
            if rq.len() != m {
                return None;
            }
            j.set_column(c, &((rq - r) / h));
        }
        Some(j)
    }

    /// One iteration's damped step from the Jacobian `j`: up to 30 dampings until the
    /// cost decreases (the state then moves). Returns (accepted, converged: the step or
    /// the cost's relative decrease below tolerance).
    fn damped_step(
        &self,
        state: &mut State,
        j: &DMatrix<f64>,
        residuals: &mut dyn FnMut(&[f64]) -> Option<Vec<f64>>,
    ) -> (bool, bool) {
        let (n, width, options) = (state.p.len(), &self.width, self.options);
        let jtj = j.transpose() * j;
        let g = j.transpose() * &state.r;
        let mut accepted = false;
        let mut tiny_step = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += state.lambda * jtj[(i, i)].max(1e-12 / (width[i] * width[i]));
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                state.lambda *= state.nu;
                state.nu *= 2.0;
                continue;
            };
            let p = &state.p;
            let mut q: Vec<f64> = (0..n).map(|i| p[i] + step[i]).collect();
            clamp(&mut q, self.lower, self.upper);
            let moved = (0..n)
                .map(|i| ((q[i] - p[i]) / width[i]).abs())
                .fold(0.0, f64::max);
            if moved < options.step_tolerance {
                tiny_step = true;
                break;
            }
            let Some(rq) = residuals(&q) else {
                state.lambda *= state.nu;
                state.nu *= 2.0;
                continue;
            };
            let rq = DVector::from_vec(rq);
            let new_cost = rq.norm_squared();
            if new_cost < state.cost {
                let decrease = (state.cost - new_cost) / state.cost.max(1e-300);
                state.p = q;
                state.r = rq;
                state.cost = new_cost;
                state.lambda = (state.lambda / 3.0).max(1e-12);
                state.nu = 2.0;
                accepted = true;
                if decrease < options.cost_tolerance {
                    tiny_step = true;
                }
                break;
            }
            state.lambda *= state.nu;
            state.nu *= 2.0;
        }
        (accepted, tiny_step)
    }
}

/// The parameters' standard uncertainties from `s²·(JᵀJ)⁻¹` (NaN when not identifiable)
/// and the gain `(JᵀJ)⁻¹Jᵀ`, from the Jacobian `j` (m × n) at the solution of `cost`.
fn uncertainties(
    j: Option<&DMatrix<f64>>,
    cost: f64,
    m: usize,
    n: usize,
) -> (Vec<f64>, Option<DMatrix<f64>>) {
    let cov = j.and_then(|j| (j.transpose() * j).try_inverse());
    let gain = j.zip(cov.as_ref()).map(|(j, c)| c * j.transpose());
    let std_errors = cov.map_or_else(
        || vec![f64::NAN; n],
        |cov| {
            let dof = (m as f64 - n as f64).max(1.0);
            let s2 = cost / dof;
            (0..n).map(|i| (s2 * cov[(i, i)]).max(0.0).sqrt()).collect()
        },
    );
    (std_errors, gain)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_an_exponential_and_reports_uncertainty() {
        // y = 2·exp(−0.7 t) on 30 points, exact data.
        let t: Vec<f64> = (0..30).map(|k| f64::from(k) * 0.2).collect();
        let y: Vec<f64> = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        let r = levenberg_marquardt(
            |p| {
                Some(
                    t.iter()
                        .zip(&y)
                        .map(|(t, y)| p[0] * (-p[1] * t).exp() - y)
                        .collect(),
                )
            },
            &[1.0, 0.1],
            &[0.0, 0.0],
            &[10.0, 10.0],
            &LmOptions::default(),
            || false,
        )
        .unwrap();
        assert_eq!(r.termination, LmTermination::Converged);
        assert!(
            (r.params[0] - 2.0).abs() < 1e-6 && (r.params[1] - 0.7).abs() < 1e-6,
            "{:?}",
            r.params
        );
        assert!(r.std_errors.iter().all(|s| *s < 1e-6));
    }

    #[test]
    fn bounds_hold() {
        // Minimum at p = 5 outside [0, 2]: the fit stops at the bound and says so.
        let r = levenberg_marquardt(
            |p| Some(vec![p[0] - 5.0]),
            &[1.0],
            &[0.0],
            &[2.0],
            &LmOptions::default(),
            || false,
        )
        .unwrap();
        assert!((r.params[0] - 2.0).abs() < 1e-12);
        assert!(r.at_bound[0]);
    }
}
