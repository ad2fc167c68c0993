//! Our bounded Levenberg–Marquardt and box Nelder–Mead against the crates, on the
//! problems of the fit and DOE tests: wall time, model evaluations, result.

use std::cell::Cell;
use std::time::Instant;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use valve_designer::analysis::bench::fit::FitParam;
use valve_designer::analysis::statics::curves::{curves_at, opening_grid};
use valve_designer::design::{Design, presets};
use valve_designer::numerics::lm::{LmOptions, levenberg_marquardt};
use valve_designer::numerics::nelder_mead;

const PARAMS: [FitParam; 5] = [
    FitParam::Cq,
    FitParam::Overlap(0),
    FitParam::Overlap(1),
    FitParam::Overlap(2),
    FitParam::Overlap(3),
];

/// The fit test's problem: flow, P1 and P2 of a truth design on 81 openings, 0.3 % noise.
struct FitProblem {
    start: Design,
    openings: Vec<f64>,
    data: Vec<Vec<f64>>,
    scale: Vec<f64>,
    evaluations: Cell<usize>,
}

impl FitProblem {
    fn new(start: Design) -> Self {
        let mut truth = presets::default_design();
        truth.flow.cq = 0.72;
        truth.edges.overlap_um = [12.0, 27.0, 15.0, 22.0];
        let servo = truth.to_servo().expect("valid");
        let openings = opening_grid(servo.valve.x_max_m, 81);
        let c = curves_at(&servo, openings.clone()).expect("solves");
        let mut seed = 42u64;
        let mut noise = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 0.003
        };
        let data: Vec<Vec<f64>> = [c.load_flow_m3_s, c.p1_pa, c.p2_pa]
            .into_iter()
            .map(|v| {
                let fs = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                v.iter().map(|x| x + fs * noise()).collect()
            })
            .collect();
        let scale = data
            .iter()
            .map(|v| v.iter().fold(0.0f64, |m, x| m.max(x.abs())))
            .collect();
        Self {
            start,
            openings,
            data,
            scale,
            evaluations: Cell::new(0),
        }
    }

    fn residuals(&self, p: &[f64]) -> Option<Vec<f64>> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut d = self.start.clone();
        for (param, v) in PARAMS.iter().zip(p) {
            param.set(&mut d, *v);
        }
        let c = curves_at(&d.to_servo().ok()?, self.openings.clone()).ok()?;
        let model = [c.load_flow_m3_s, c.p1_pa, c.p2_pa];
        Some(
            model
                .iter()
                .zip(&self.data)
                .zip(&self.scale)
                .flat_map(|((m, d), s)| m.iter().zip(d).map(move |(a, b)| (a - b) / s))
                .collect(),
        )
    }

    fn p0(&self) -> Vec<f64> {
        PARAMS.iter().map(|p| p.get(&self.start)).collect()
    }
}

/// The crate's problem: our residuals, a forward-difference Jacobian like ours.
struct CrateProblem<'a> {
    fit: &'a FitProblem,
    p: DVector<f64>,
    width: Vec<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for CrateProblem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.p.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.fit.residuals(self.p.as_slice()).map(DVector::from_vec)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r = self.fit.residuals(self.p.as_slice())?;
        let n = self.p.len();
        let mut j = DMatrix::zeros(r.len(), n);
        for c in 0..n {
            let mut q = self.p.as_slice().to_vec();
            let h = 1e-5 * self.width[c];
            q[c] += h;
            let rq = self.fit.residuals(&q)?;
            for (k, (a, b)) in rq.iter().zip(&r).enumerate() {
                j[(k, c)] = (a - b) / h;
            }
        }
        Some(j)
    }
}

fn fit_case(name: &str, start: Design) {
    let lower: Vec<f64> = PARAMS.iter().map(|p| p.range().min).collect();
    let upper: Vec<f64> = PARAMS.iter().map(|p| p.range().max).collect();
    let width: Vec<f64> = lower.iter().zip(&upper).map(|(l, u)| u - l).collect();
    let ours = FitProblem::new(start.clone());
    let t = Instant::now();
    let r = levenberg_marquardt(
        |p| ours.residuals(p),
        &ours.p0(),
        &lower,
        &upper,
        &LmOptions::default(),
        || false,
    )
    .expect("starts");
    println!(
        "{name}: ours      {:>7.1} ms {:>4} evaluations {:>3} iterations cost {:.3e} params {:.4?} ({:?})",
        t.elapsed().as_secs_f64() * 1e3,
        ours.evaluations.get(),
        r.iterations,
        r.final_cost,
        r.params,
        r.termination
    );
    let theirs = FitProblem::new(start);
    let problem = CrateProblem {
        p: DVector::from_vec(theirs.p0()),
        fit: &theirs,
        width,
    };
    let t = Instant::now();
    let (solved, report) = LevenbergMarquardt::new().minimize(problem);
    let inside = solved
        .p
        .iter()
        .zip(lower.iter().zip(&upper))
        .all(|(v, (l, u))| v >= l && v <= u);
    println!(
        "{name}: crate     {:>7.1} ms {:>4} evaluations                cost {:.3e} params {:.4?} ({:?}, inside the bounds: {inside})",
        t.elapsed().as_secs_f64() * 1e3,
        theirs.evaluations.get(),
        2.0 * report.objective_function,
        solved.p.as_slice(),
        report.termination
    );
}

struct Rosenbrock;

static ARGMIN_EVALUATIONS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

impl CostFunction for Rosenbrock {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        ARGMIN_EVALUATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let x: Vec<f64> = x.iter().map(|v| v.clamp(-5.0, 5.0)).collect();
        Ok((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2))
    }
}

fn nm_case() {
    let evals = Cell::new(0);
    let t = Instant::now();
    let (x, f, n) = nelder_mead(
        |x| {
            evals.set(evals.get() + 1);
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
        },
        &[-1.2, 1.0],
        0.5,
        &[-5.0, -5.0],
        &[5.0, 5.0],
        10_000,
        1e-16,
    );
    println!(
        "Rosenbrock: ours  {:>7.3} ms {n:>5} evaluations f {f:.2e} at {x:.6?}",
        t.elapsed().as_secs_f64() * 1e3
    );
    let solver = NelderMead::new(vec![vec![-1.2, 1.0], vec![-0.7, 1.0], vec![-1.2, 1.5]])
        .with_sd_tolerance(1e-16)
        .expect("tolerance");
    let t = Instant::now();
    let res = Executor::new(Rosenbrock, solver)
        .configure(|s| s.max_iters(10_000))
        .run()
        .expect("runs");
    let state = res.state();
    println!(
        "Rosenbrock: argmin {:>6.3} ms {:>5} evaluations f {:.2e} at {:.6?}",
        t.elapsed().as_secs_f64() * 1e3,
        ARGMIN_EVALUATIONS.load(std::sync::atomic::Ordering::Relaxed),
        state.best_cost,
        state.best_param
    );
}

fn main() {
    fit_case("fit from the default design", presets::default_design());
    let mut far = presets::default_design();
    far.flow.cq = 0.98;
    far.edges.overlap_um = [90.0, -45.0, 85.0, -40.0];
    fit_case("fit from far away         ", far);
    nm_case();
}
