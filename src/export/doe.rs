//! `valve-designer doe --format json`: the plan, the surfaces (R², terms, the terms left
//! out and why), the optimum, its confirmation by a model run and the flat interval of
//! each continuous factor (SPEC §18.1).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::analysis::explore::doe::{DoeStudy, Term};

/// One factor of the plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FactorReport {
    /// Its design key.
    pub key: &'static str,
    /// Its levels (file units).
    pub levels: Vec<f64>,
    /// Only its levels are candidates of the optimum.
    pub discrete: bool,
}

/// The plan and its results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanReport {
    /// The factors.
    pub factors: Vec<FactorReport>,
    /// The runs: one value per factor (file units).
    pub runs: Vec<Vec<f64>>,
    /// The response keys.
    pub responses: Vec<String>,
    /// The responses per run (`null`: no valid geometry).
    pub results: Vec<Vec<Option<f64>>>,
}

/// One term of a surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TermReport {
    /// The term, with factor keys (`1`, `slot.small_base_mm`, `…²`, `a·b`).
    pub term: String,
    /// Its coefficient (coded variables).
    pub coefficient: f64,
}

/// A term left out of a surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DroppedReport {
    /// The term.
    pub term: String,
    /// Why it cannot be estimated.
    pub why: &'static str,
}

/// One response's surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SurfaceReport {
    /// The response key.
    pub response: String,
    /// Its label with unit.
    pub label: String,
    /// R².
    pub r2: f64,
    /// Adjusted R² (`null` without residual degrees of freedom).
    pub adjusted_r2: Option<f64>,
    /// Runs used.
    pub runs_used: usize,
    /// The terms and coefficients.
    pub terms: Vec<TermReport>,
    /// The full quadratic model's terms left out, and why.
    pub dropped: Vec<DroppedReport>,
}

/// The optimum on the surfaces.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OptimumReport {
    /// Factor values (file units), by key.
    pub factors: BTreeMap<&'static str, f64>,
    /// Predicted responses, by key.
    pub predicted: BTreeMap<String, f64>,
    /// Individual desirabilities, by key.
    pub desirability: BTreeMap<String, f64>,
    /// Overall desirability D*.
    pub overall: f64,
}

/// One response at the optimum: predicted by its surface, obtained by the model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConfirmedReport {
    /// The surface's prediction.
    pub predicted: f64,
    /// The model's value (`null` when the model does not compute it).
    pub obtained: Option<f64>,
}

/// The whole DOE.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DoeReport {
    /// Where the responses come from.
    pub source: String,
    /// The plan, its runs and responses.
    pub plan: PlanReport,
    /// One surface per response.
    pub surfaces: Vec<SurfaceReport>,
    /// The optimum, with goals.
    pub optimum: Option<OptimumReport>,
    /// Per response at the optimum: predicted and obtained.
    pub confirmation: Option<BTreeMap<String, ConfirmedReport>>,
    /// The overall desirability at the optimum: predicted and of the obtained responses.
    pub confirmation_overall: Option<ConfirmedReport>,
    /// The flatness share (%).
    pub flat_share_pct: f64,
    /// Per continuous factor: where D ≥ (1 − share)·D*, the others at the optimum.
    pub flat_interval: BTreeMap<&'static str, [f64; 2]>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl DoeReport {
    /// The report of `study`.
    #[must_use]
    pub fn new(study: &DoeStudy) -> Self {
        let keys = &study.response_keys;
        let by_key = |values: &[f64]| -> BTreeMap<String, f64> {
            keys.iter().cloned().zip(values.iter().copied()).collect()
        };
        let term = |t: Term| t.name(&study.factors);
        Self {
            source: study.source.clone(),
            plan: PlanReport {
                factors: study
                    .factors
                    .iter()
                    .map(|f| FactorReport {
                        key: f.param.key(),
                        levels: f.levels.clone(),
                        discrete: f.discrete,
                    })
                    .collect(),
                runs: study.runs.clone(),
                responses: keys.clone(),
                results: study
                    .y
                    .iter()
                    .map(|r| r.iter().map(|v| finite(*v)).collect())
                    .collect(),
            },
            surfaces: study
                .surfaces
                .iter()
                .zip(keys.iter().zip(&study.response_labels))
                .map(|(s, (key, label))| SurfaceReport {
                    response: key.clone(),
                    label: label.clone(),
                    r2: s.r2,
                    adjusted_r2: finite(s.adjusted_r2),
                    runs_used: s.runs_used,
                    terms: s
                        .terms
                        .iter()
                        .zip(&s.coefficients)
                        .map(|(t, c)| TermReport {
                            term: term(*t),
                            coefficient: *c,
                        })
                        .collect(),
                    dropped: s
                        .dropped
                        .iter()
                        .map(|(t, why)| DroppedReport {
                            term: term(*t),
                            why: why.text(),
                        })
                        .collect(),
                })
                .collect(),
            optimum: study.optimum.as_ref().map(|o| OptimumReport {
                factors: study
                    .factors
                    .iter()
                    .map(|f| f.param.key())
                    .zip(o.values.iter().copied())
                    .collect(),
                predicted: by_key(&o.predicted),
                desirability: by_key(&o.desirability),
                overall: o.overall,
            }),
            confirmation: study.confirmation.as_ref().map(|c| {
                keys.iter()
                    .zip(c.predicted.iter().zip(&c.obtained))
                    .map(|(k, (p, o))| {
                        (
                            k.clone(),
                            ConfirmedReport {
                                predicted: *p,
                                obtained: finite(*o),
                            },
                        )
                    })
                    .collect()
            }),
            confirmation_overall: study.confirmation.as_ref().map(|c| ConfirmedReport {
                predicted: c.predicted_overall,
                obtained: finite(c.obtained_overall),
            }),
            flat_share_pct: 100.0 * study.flat_share,
            flat_interval: study
                .factors
                .iter()
                .zip(&study.flat)
                .filter_map(|(f, i)| i.map(|i| (f.param.key(), i)))
                .collect(),
        }
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data (a non-finite value is written as `null`).
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a DoeReport always serialises")
    }
}
