//! Model update to test-bench data (as in the source study: first the dead stroke, by the
//! effective overlaps and edge radii; then the slope, by C_q): a bounded
//! Levenberg–Marquardt fit of chosen design parameters to one or more measured curves.

use super::accuracy::BenchAccuracy;
use crate::analysis::bench::measured::{CurveError, MeasuredData, Quantity, model_errors};
use crate::analysis::progress::Progress;
use crate::analysis::statics::curves::curves_at;
use crate::design::{Design, ranges};
use crate::numerics::lm::{LmOptions, LmReport, LmTermination, levenberg_marquardt};

/// A design parameter the fit may move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FitParam {
    /// Limit flow coefficient of the metering edges (`flow.cq`); also the restriction's
    /// when the design gives the restriction no C_q of its own (SPEC §5).
    Cq,
    /// The restriction's own limit flow coefficient (`restriction.cq`).
    RestrictionCq,
    /// Transition flow number.
    LambdaT,
    /// Effective overlap of an edge (0 = a … 3 = d).
    Overlap(usize),
    /// Rounded-edge radius of an edge.
    Radius(usize),
    /// Diametral clearance.
    Clearance,
}

impl FitParam {
    /// Every fittable parameter.
    pub const ALL: [Self; 12] = [
        Self::Cq,
        Self::RestrictionCq,
        Self::Overlap(0),
        Self::Overlap(1),
        Self::Overlap(2),
        Self::Overlap(3),
        Self::Radius(0),
        Self::Radius(1),
        Self::Radius(2),
        Self::Radius(3),
        Self::Clearance,
        Self::LambdaT,
    ];

    /// Name used on the command line, e.g. `overlap_b`.
    #[must_use]
    pub fn key(self) -> String {
        let letter = |i: usize| ['a', 'b', 'c', 'd'][i.min(3)];
        match self {
            Self::Cq => "cq".into(),
            Self::RestrictionCq => "restriction_cq".into(),
            Self::LambdaT => "lambda_t".into(),
            Self::Overlap(i) => format!("overlap_{}", letter(i)),
            Self::Radius(i) => format!("radius_{}", letter(i)),
            Self::Clearance => "clearance".into(),
        }
    }

    /// Parses a command-line name.
    #[must_use]
    pub fn parse(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The bounds (SPEC slider ranges), in the design file's unit.
    #[must_use]
    pub fn range(self) -> ranges::Range {
        match self {
            Self::Cq | Self::RestrictionCq => ranges::CQ,
            Self::LambdaT => ranges::LAMBDA_T,
            Self::Overlap(_) => ranges::OVERLAP_UM,
            Self::Radius(_) => ranges::RADIUS_UM,
            Self::Clearance => ranges::CLEARANCE_UM,
        }
    }

    /// Value in the design (file units).
    #[must_use]
    pub fn get(self, d: &Design) -> f64 {
        match self {
            Self::Cq => d.flow.cq,
            Self::RestrictionCq => d.restriction.cq.unwrap_or(d.flow.cq),
            Self::LambdaT => d.flow.lambda_t,
            Self::Overlap(i) => d.edges.overlap_um[i],
            Self::Radius(i) => d.edges.radius_um[i],
            Self::Clearance => d.edges.diametral_clearance_um,
        }
    }

    /// Sets the value in the design (file units).
    pub fn set(self, d: &mut Design, v: f64) {
        match self {
            // A design without `restriction.cq` says the restriction shares the edges'
            // C_q: it moves with them. One with its own keeps it (SPEC §5).
            Self::Cq => d.flow.cq = v,
            Self::RestrictionCq => d.restriction.cq = Some(v),
            Self::LambdaT => d.flow.lambda_t = v,
            Self::Overlap(i) => d.edges.overlap_um[i] = v,
            Self::Radius(i) => d.edges.radius_um[i] = v,
            Self::Clearance => d.edges.diametral_clearance_um = v,
        }
    }
}

/// One fitted parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FittedValue {
    /// Parameter.
    pub param: FitParam,
    /// Value before the fit (file units).
    pub initial: f64,
    /// Fitted value (file units).
    pub value: f64,
    /// Standard uncertainty (file units), `√(fit² + bench²)`; NaN when not identifiable
    /// from the data.
    pub std_error: f64,
    /// Its part from the residuals' scatter, `s²·(JᵀJ)⁻¹` (file units).
    pub std_error_fit: f64,
    /// Its part from the bench's accuracy (file units): each sensor's error, the same on
    /// every point of a curve, moves the solution by `(JᵀJ)⁻¹Jᵀ·e`.
    pub std_error_bench: f64,
    /// The value sits on a bound.
    pub at_bound: bool,
}

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitResult {
    /// The fitted design (the input design with the fitted values).
    pub design: Design,
    /// Per parameter.
    pub values: Vec<FittedValue>,
    /// Model errors before the fit.
    pub before: Vec<CurveError>,
    /// Model errors after the fit.
    pub after: Vec<CurveError>,
    /// Residuals after the fit per quantity: (opening m, model − measured in % FS).
    pub residuals: Vec<(Quantity, Vec<(f64, f64)>)>,
    /// Iterations.
    pub iterations: usize,
    /// Why it stopped.
    pub termination: LmTermination,
    /// RMS of all residuals before and after (% of full scale).
    pub rms_pct_fs: (f64, f64),
}

impl FitResult {
    /// Which C_q the fit moved, when it fitted one: the edges' alone, the edges' and the
    /// restriction's (a design whose restriction has no C_q of its own), the
    /// restriction's.
    #[must_use]
    pub fn cq_moved(&self) -> Option<String> {
        let fitted = |p: FitParam| self.values.iter().any(|v| v.param == p);
        let d = &self.design;
        let (edges, restriction) = (fitted(FitParam::Cq), fitted(FitParam::RestrictionCq));
        let text = match (edges, restriction, d.restriction.enabled, d.restriction.cq) {
            (false, false, ..) => return None,
            (true, false, false, _) => "C_q of the edges (no restriction fitted)".to_string(),
            (true, false, true, None) => "C_q of the edges and of the restriction (the design gives the restriction no C_q of its own)".to_string(),
            (true, false, true, Some(cq)) => {
                format!("C_q of the edges; the restriction keeps its own C_q {cq}")
            }
            (false, true, ..) => "C_q of the restriction alone".to_string(),
            (true, true, ..) => "C_q of the edges and, on its own, of the restriction".to_string(),
        };
        Some(text)
    }

    /// A sentence saying whether the fit can be trusted.
    #[must_use]
    pub fn verdict(&self) -> String {
        let bound: Vec<String> = self
            .values
            .iter()
            .filter(|v| v.at_bound)
            .map(|v| v.param.key())
            .collect();
        let mut s = match self.termination {
            LmTermination::Converged => format!("converged in {} iterations", self.iterations),
            LmTermination::MaxIterations => format!("did NOT converge within {} iterations", self.iterations),
            LmTermination::Stalled => "stopped: no step reduces the error further (check the data and the chosen parameters)".to_string(),
            LmTermination::Cancelled => "cancelled".to_string(),
        };
        if !bound.is_empty() {
            s.push_str("; at a bound: ");
            s.push_str(&bound.join(", "));
            s.push_str(" (the data may need a parameter outside the SPEC range)");
        }
        s
    }
}

/// Errors of a fit.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// Nothing to fit.
    #[error("no parameter chosen")]
    NoParams,
    /// The starting design makes no valve.
    #[error("the starting design is invalid: {0}")]
    Invalid(#[from] crate::design::ValidationErrors),
    /// The model fails on the (valid) starting design: a solver failure, not a design
    /// space limit.
    #[error("the model fails at the starting values: {0}")]
    Solve(#[from] crate::analysis::AnalysisError),
    /// A cancel was asked for.
    #[error("cancelled")]
    Cancelled,
    /// Measured data whose fields disagree or hold unusable values.
    #[error(transparent)]
    Data(#[from] super::data_check::DataError),
    /// A parameter asked for twice.
    #[error("params: {0} given twice (each parameter is fitted once)")]
    Twice(String),
    /// A bench accuracy out of its range.
    #[error(transparent)]
    Accuracy(#[from] super::accuracy::AccuracyError),
    /// An overlap or radius of an edge that does not exist.
    #[error("params: {what} of edge index {index}: the valve has edges 0…3 (a, b, c, d)")]
    Edge {
        /// `overlap` or `radius`.
        what: &'static str,
        /// The index given.
        index: usize,
    },
}

/// Fits `params` of `design` to `measured` (every quantity it holds, each scaled by its
/// full scale), within the SPEC ranges; the ±1σ carries the bench's `accuracy` (SPEC §16,
/// [`BenchAccuracy`]). `progress` counts the iterations (of at most
/// `options.max_iterations`); a cancel stops it within one model evaluation.
///
/// # Errors
/// [`FitError`]; [`FitError::Cancelled`] after a cancel.
pub fn fit(
    design: &Design,
    measured: &MeasuredData,
    params: &[FitParam],
    options: &LmOptions,
    accuracy: &BenchAccuracy,
    progress: &Progress,
) -> Result<FitResult, FitError> {
    check_inputs(measured, params, accuracy)?;
    let start_servo = design.to_servo()?;
    let openings = measured.opening_m(start_servo.valve.x_max_m);
    // The model at the start, so that a failure there is named for what it is; during
    // the iterations a step the model cannot evaluate is a rejected step.
    curves_at(&start_servo, openings.clone())?;
    let quantities = measured.quantities();
    let full_scale = full_scales(measured, &quantities);
    let with = |p: &[f64]| {
        let mut d = design.clone();
        for (param, v) in params.iter().zip(p) {
            param.set(&mut d, *v);
        }
        d
    };
    let residuals = |p: &[f64]| -> Option<Vec<f64>> {
        if progress.cancelled() {
            return None;
        }
        let servo = with(p).to_servo().ok()?;
        let c = curves_at(&servo, openings.clone()).ok()?;
        let mut r = Vec::new();
        for (q, fs) in quantities.iter().zip(&full_scale) {
            let data = measured.values(*q)?;
            r.extend(
                data.iter()
                    .enumerate()
                    .map(|(k, d)| (q.model_value(&c, k) - d) / fs),
            );
        }
        Some(r)
    };
    let p0: Vec<f64> = params.iter().map(|p| p.get(design)).collect();
    let lower: Vec<f64> = params.iter().map(|p| p.range().min).collect();
    let upper: Vec<f64> = params.iter().map(|p| p.range().max).collect();
    progress.set_total(options.max_iterations);
    let report = levenberg_marquardt(residuals, &p0, &lower, &upper, options, || {
        progress.advance();
        progress.cancelled()
    });
    if progress.cancelled() {
        return Err(FitError::Cancelled);
    }
    // The start was evaluated above: only a cancel leaves no report.
    let report = report.ok_or(FitError::Cancelled)?;
    progress.set_total(progress.get().0);
    let fitted = with(&report.params);
    let errors_of = |d: &Design| -> Vec<CurveError> {
        d.to_servo()
            .ok()
            .and_then(|s| curves_at(&s, openings.clone()).ok())
            .map(|c| model_errors(measured, &c))
            .unwrap_or_default()
    };
    let before = errors_of(design);
    let after = errors_of(&fitted);
    let residuals_by_q =
        residuals_pct_by_quantity(measured, &quantities, &openings, &report.residuals);
    let m = report.residuals.len().max(1) as f64;
    let bench = bench_std_errors(
        report.gain.as_ref(),
        &bench_errors(
            measured,
            &quantities,
            &full_scale,
            &openings,
            accuracy,
            start_servo.supply_pa,
        ),
        params.len(),
    );
    Ok(FitResult {
        values: fitted_values(params, &p0, &report, &bench),
        design: fitted,
        before,
        after,
        residuals: residuals_by_q,
        iterations: report.iterations,
        termination: report.termination,
        rms_pct_fs: (
            100.0 * (report.initial_cost / m).sqrt(),
            100.0 * (report.final_cost / m).sqrt(),
        ),
    })
}

/// The fit's inputs checked: parameters (at least one, each once), the measured data
/// (built in code, [`MeasuredData::validate`]) and the bench's accuracy.
fn check_inputs(
    measured: &MeasuredData,
    params: &[FitParam],
    accuracy: &BenchAccuracy,
) -> Result<(), FitError> {
    if params.is_empty() {
        return Err(FitError::NoParams);
    }
    if let Some(e) = params.iter().find_map(|p| match *p {
        FitParam::Overlap(index) if index > 3 => Some(FitError::Edge {
            what: "overlap",
            index,
        }),
        FitParam::Radius(index) if index > 3 => Some(FitError::Edge {
            what: "radius",
            index,
        }),
        _ => None,
    }) {
        return Err(e);
    }
    if let Some(p) = params
        .iter()
        .enumerate()
        .find_map(|(i, p)| params[..i].contains(p).then_some(p))
    {
        return Err(FitError::Twice(p.key()));
    }
    measured.validate()?;
    accuracy.validate()?;
    Ok(())
}

/// Per quantity, the largest magnitude of its data (its unit, never zero); 1 without data.
fn full_scales(measured: &MeasuredData, quantities: &[Quantity]) -> Vec<f64> {
    quantities
        .iter()
        .map(|q| {
            measured.values(*q).map_or(1.0, |v| {
                v.iter()
                    .fold(0.0f64, |m, x| m.max(x.abs()))
                    .max(f64::MIN_POSITIVE)
            })
        })
        .collect()
}

/// The fit's residuals split per quantity: (opening (m), residual (% of full scale)).
fn residuals_pct_by_quantity(
    measured: &MeasuredData,
    quantities: &[Quantity],
    openings: &[f64],
    residuals: &[f64],
) -> Vec<(Quantity, Vec<(f64, f64)>)> {
    let mut residuals_by_q = Vec::new();
    let mut offset = 0;
    for q in quantities {
        let n = measured.values(*q).map_or(0, <[f64]>::len);
        let pts = (0..n)
            .map(|k| (openings[k], 100.0 * residuals[offset + k]))
            .collect();
        residuals_by_q.push((*q, pts));
        offset += n;
    }
    residuals_by_q
}

/// Each fitted parameter: start `p0`, value, and its uncertainty, the fit's and the
/// bench's (`bench`) combined.
fn fitted_values(
    params: &[FitParam],
    p0: &[f64],
    report: &LmReport,
    bench: &[f64],
) -> Vec<FittedValue> {
    params
        .iter()
        .enumerate()
        .map(|(i, p)| FittedValue {
            param: *p,
            initial: p0[i],
            value: report.params[i],
            std_error: report.std_errors[i].hypot(bench[i]),
            std_error_fit: report.std_errors[i],
            std_error_bench: bench[i],
            at_bound: report.at_bound[i],
        })
        .collect()
}

/// The bench's systematic errors, one vector of scaled residual changes per source: each
/// pressure transducer (its error over the curve's full scale on its rows), each flow-like
/// sensor (its share of full scale), and the displacement (each row's measured slope
/// times the displacement error, every curve at once).
fn bench_errors(
    measured: &MeasuredData,
    quantities: &[Quantity],
    full_scale: &[f64],
    openings: &[f64],
    accuracy: &BenchAccuracy,
    supply_pa: f64,
) -> Vec<Vec<f64>> {
    let rows: usize = quantities
        .iter()
        .map(|q| measured.values(*q).map_or(0, <[f64]>::len))
        .sum();
    let mut sources = Vec::new();
    let mut displacement = vec![0.0; rows];
    let mut offset = 0;
    for (q, fs) in quantities.iter().zip(full_scale) {
        let Some(data) = measured.values(*q) else {
            continue;
        };
        let sensor = match q {
            Quantity::P1 | Quantity::P2 => accuracy.pressure_sd_pa(supply_pa) / fs,
            // Their full scale is the curve's own (`fs`): the share itself.
            Quantity::Flow | Quantity::Leakage | Quantity::Speed => accuracy.flow_sd_fraction(),
        };
        let mut e = vec![0.0; rows];
        for k in 0..data.len() {
            e[offset + k] = sensor;
            // The measured slope (central differences, one-sided at the ends).
            let (a, b) = (k.saturating_sub(1), (k + 1).min(data.len() - 1));
            let dx = openings[b] - openings[a];
            if dx > 0.0 {
                displacement[offset + k] =
                    (data[b] - data[a]) / dx * accuracy.displacement_sd_m() / fs;
            }
        }
        sources.push(e);
        offset += data.len();
    }
    sources.push(displacement);
    sources
}

/// Per parameter, the root-sum-square over sources of `gain·e` (NaN when the fit is not
/// identifiable).
fn bench_std_errors(
    gain: Option<&nalgebra::DMatrix<f64>>,
    sources: &[Vec<f64>],
    n: usize,
) -> Vec<f64> {
    let Some(g) = gain else {
        return vec![f64::NAN; n];
    };
    (0..n)
        .map(|i| {
            sources
                .iter()
                .map(|e| {
                    e.iter()
                        .enumerate()
                        .map(|(k, v)| g[(i, k)] * v)
                        .sum::<f64>()
                        .powi(2)
                })
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}
