//! The one workflow as the commands run it: their options (the default grid, the user's
//! limits, the redundancy analysis, the closed loop when asked) and the evaluation.

use super::failure::Failure;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{self, AnalysisOptions, SpeedReference};
use crate::design::Design;

/// The one workflow's options ([`analysis::EvaluateOptions`]) of the commands: the
/// default grid, the user's spec limits, the redundancy analysis and, when `closed`,
/// the design's closed loop; no corners, allocation or search for what would pass.
pub(super) fn workflow_options(
    design: &Design,
    limits: &crate::analysis::SpecLimits,
    closed: bool,
) -> analysis::EvaluateOptions {
    analysis::EvaluateOptions {
        analysis: AnalysisOptions {
            limits: limits.clone(),
            ..AnalysisOptions::default()
        },
        closed_loop: closed.then(|| analysis::closed_loop_options(design)),
        redundancy: Some(analysis::redundancy::RedundancyOptions::default()),
        corners: false,
        allocation: None,
        to_pass: false,
        base_study: None,
        review_figures: false,
    }
}

/// The one workflow ([`analysis::evaluate`]) with `options`.
pub(super) fn evaluate(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &analysis::EvaluateOptions,
) -> Result<analysis::Evaluation, Failure> {
    Ok(analysis::evaluate(
        design,
        reference,
        template,
        options,
        &analysis::Progress::default(),
    )?)
}
