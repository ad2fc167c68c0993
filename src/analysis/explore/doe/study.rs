//! A finished design of experiments, whoever ran it (the window on a worker, the
//! command line inline): the runs and responses (virtual or real tests), one quadratic
//! surface per response and, with goals, the optimum of the overall desirability and
//! what its plots draw.

use std::sync::atomic::{AtomicBool, AtomicUsize};

use super::desirability::{
    Desirability, LevelCurve, Optimum, curves_by_level, desirability_curve, desirability_map,
    flat_interval, optimize, overall,
};
use super::plan::{DoeError, Factor, Plan, run_count, runs};
use super::response::{Response, virtual_tests};
use super::surface::{Surface, fit_all};
use crate::analysis::SpeedReference;
use crate::design::Design;

/// Cells per side of the desirability map.
pub const CONTOUR_CELLS: usize = 40;

/// Points of each desirability curve.
pub const CURVE_POINTS: usize = 101;

/// The flatness share of the study (§4.3.1: D within 1.5 % of its optimum).
pub const DEFAULT_FLAT_SHARE: f64 = 0.015;

/// The model run at the optimum (SPEC §18.1): what the surfaces predicted there and what
/// the model gives, per response, and both overall desirabilities.
#[derive(Clone, Debug, PartialEq)]
pub struct Confirmation {
    /// The surfaces' predictions at the optimum (display units), per response.
    pub predicted: Vec<f64>,
    /// The model's value there (NaN for a response the model does not compute, or when
    /// the optimum makes no valid geometry).
    pub obtained: Vec<f64>,
    /// The overall desirability predicted.
    pub predicted_overall: f64,
    /// The overall desirability of the obtained responses (over those the model computes).
    pub obtained_overall: f64,
}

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
    /// The desirability curves along each factor, one per level of each discrete factor.
    pub level_curves: Vec<Vec<LevelCurve>>,
    /// The flatness share (D ≥ (1 − share)·D*).
    pub flat_share: f64,
    /// Per factor, the interval around the optimum where D ≥ (1 − share)·D* (the others
    /// at the optimum); `None` for a discrete factor or without an optimum.
    pub flat: Vec<Option<[f64; 2]>>,
    /// The model run at the optimum, once confirmed ([`DoeStudy::confirm`]).
    pub confirmation: Option<Confirmation>,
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
        let level_curves = optimum.as_ref().map_or_else(Vec::new, |o| {
            (0..factors.len())
                .map(|i| curves_by_level(&factors, &surfaces, &goals, o, i, CURVE_POINTS))
                .collect()
        });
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
            level_curves,
            flat_share: DEFAULT_FLAT_SHARE,
            flat: Vec::new(),
            confirmation: None,
        }
        .with_flat_share(DEFAULT_FLAT_SHARE)
    }

    /// The study with its flat intervals at `share` (e.g. 0.015).
    #[must_use]
    pub fn with_flat_share(mut self, share: f64) -> Self {
        self.flat_share = share;
        self.flat = match &self.optimum {
            Some(o) => (0..self.factors.len())
                .map(|i| flat_interval(&self.factors, &self.surfaces, &self.goals, o, i, share))
                .collect(),
            None => vec![None; self.factors.len()],
        };
        self
    }

    /// Confirms the optimum by a run of the model there (SPEC §18.1): the design `base`
    /// with the optimum's factor values, its responses by the static analysis against
    /// `reference` under `limits`. Nothing without an optimum or when the model computes
    /// none of the responses (real tests' own columns: a test confirms them).
    pub fn confirm(
        &mut self,
        base: &Design,
        reference: &SpeedReference,
        limits: &crate::analysis::SpecLimits,
    ) {
        let Some(o) = &self.optimum else {
            return;
        };
        let responses: Vec<Option<Response>> = self
            .response_keys
            .iter()
            .map(|k| Response::parse(k))
            .collect();
        let known: Vec<Response> = responses.iter().flatten().copied().collect();
        if known.is_empty() {
            // Responses of real tests the model does not compute: a test confirms them.
            return;
        }
        let design = super::plan::run_design(base, &self.factors, &o.values);
        let values = super::response::model_responses(&design, &known, reference, limits);
        let mut next = values.into_iter();
        let obtained: Vec<f64> = responses
            .iter()
            .map(|r| r.and_then(|_| next.next()).unwrap_or(f64::NAN))
            .collect();
        // Over the responses the model computes.
        let (d, importance): (Vec<f64>, Vec<f64>) = obtained
            .iter()
            .zip(&self.goals)
            .filter(|(y, _)| y.is_finite())
            .map(|(y, g)| (g.of(*y), g.importance))
            .unzip();
        self.confirmation = Some(Confirmation {
            predicted: o.predicted.clone(),
            obtained,
            predicted_overall: o.overall,
            obtained_overall: overall(&d, &importance),
        });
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
    let mut study = DoeStudy::new(factors, (keys, labels), source, runs, y, goals);
    study.confirm(base, reference, limits);
    Ok(study)
}
