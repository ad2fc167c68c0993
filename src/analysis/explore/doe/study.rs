//! A finished design of experiments, whoever ran it (the window on a worker, the
//! command line inline): the runs and responses (virtual or real tests), one quadratic
//! surface per response and, with goals, the optimum of the overall desirability and
//! what its plots draw.

use std::sync::atomic::{AtomicBool, AtomicUsize};

use super::desirability::{Desirability, Optimum, desirability_curve, desirability_map, optimize};
use super::plan::{DoeError, Factor, Plan, run_count, runs};
use super::response::{Response, virtual_tests};
use super::surface::{Surface, fit_all};
use crate::analysis::SpeedReference;
use crate::design::Design;

/// Cells per side of the desirability map.
pub const CONTOUR_CELLS: usize = 40;

/// Points of each desirability curve.
pub const CURVE_POINTS: usize = 101;

/// A finished DOE.
#[derive(Clone, Debug)]
pub struct DoeStudy {
    /// Factors.
    pub factors: Vec<Factor>,
    /// Response keys (file columns).
    pub response_keys: Vec<String>,
    /// Response labels with units.
    pub response_labels: Vec<String>,
    /// Where the responses come from (virtual tests or a file).
    pub source: String,
    /// Runs (actual values).
    pub runs: Vec<Vec<f64>>,
    /// Responses per run.
    pub y: Vec<Vec<f64>>,
    /// One surface per response.
    pub surfaces: Vec<Surface>,
    /// The goals used (empty: no optimum).
    pub goals: Vec<Desirability>,
    /// The optimum of the overall desirability, when there are goals.
    pub optimum: Option<Optimum>,
    /// The desirability curve along each factor, others at the optimum.
    pub curves: Vec<Vec<[f64; 2]>>,
    /// The desirability map over the first two factors (`CONTOUR_CELLS`²), when there are
    /// two factors and an optimum.
    pub contour: Option<Vec<f64>>,
}

impl DoeStudy {
    /// The study of these runs and responses: surfaces, and with `goals` (one per
    /// response) the optimum, its curves and map — computed once, so that a view only
    /// reads them.
    #[must_use]
    pub fn new(
        factors: Vec<Factor>,
        (response_keys, response_labels): (Vec<String>, Vec<String>),
        source: String,
        runs: Vec<Vec<f64>>,
        y: Vec<Vec<f64>>,
        goals: Vec<Desirability>,
    ) -> Self {
        let surfaces = fit_all(&factors, &runs, &y);
        let optimum = (!goals.is_empty()).then(|| optimize(&factors, &surfaces, &goals));
        let (curves, contour) = match &optimum {
            Some(o) => (
                (0..factors.len())
                    .map(|i| desirability_curve(&factors, &surfaces, &goals, o, i, CURVE_POINTS))
                    .collect(),
                (factors.len() >= 2).then(|| {
                    desirability_map(&factors, &surfaces, &goals, o, (0, 1), CONTOUR_CELLS)
                }),
            ),
            None => (Vec::new(), None),
        };
        Self {
            factors,
            response_keys,
            response_labels,
            source,
            runs,
            y,
            surfaces,
            goals,
            optimum,
            curves,
            contour,
        }
    }
}

/// Virtual tests of `plan` over `factors` by the model, then the study.
///
/// # Errors
/// [`DoeError`]: a plan over the limit, a factor that is not a design key, a cancel.
#[allow(clippy::too_many_arguments)]
pub fn virtual_study(
    base: &Design,
    factors: Vec<Factor>,
    plan: Plan,
    responses: &[Response],
    goals: Vec<Desirability>,
    reference: &SpeedReference,
    limits: &crate::analysis::SpecLimits,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<DoeStudy, DoeError> {
    run_count(&factors, plan)?;
    let runs = runs(&factors, plan);
    let y = virtual_tests(
        base, &factors, &runs, responses, reference, limits, cancel, progress,
    )?;
    let keys = responses.iter().map(|r| r.key().to_string()).collect();
    let labels = responses.iter().map(|r| r.label_in(limits)).collect();
    let source = format!("virtual tests ({} runs)", runs.len());
    Ok(DoeStudy::new(
        factors,
        (keys, labels),
        source,
        runs,
        y,
        goals,
    ))
}
