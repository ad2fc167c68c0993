//! The one workflow whole ([`evaluate`]): stages 1 and 2, then what is built on the
//! sheet when asked: what would make each failing item pass, the sheet at the
//! temperature corners and the tolerance allocation.

use std::sync::atomic::AtomicUsize;

use super::analyze::Analysis;
use super::base_study::{BaseStudy, base_study};
use super::corners::{self, CornerSheet};
use super::dynamics::bode::TimeResponse;
use super::dynamics::closed_loop::{ClosedLoopResult, small_amplitude_trace};
use super::dynamics::reachable::{Reachable, reachable};
use super::dynamics::templates::Template;
use super::explore::allocate::{self, Allocation};
use super::progress::{Cancelled, Progress};
use super::redundancy::Redundancy;
use super::spec::manufacturing::RuleWarning;
use super::statics::mixability::SpeedReference;
use super::to_pass;
use super::workflow::{EvaluateError, EvaluateOptions, Statics, both_stages};
use crate::design::Design;

/// Everything known about one design: the static analysis (its `spec` is the whole
/// sheet, with the closed-loop items when computed) and the closed loop when asked.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The static analysis and the whole specification sheet.
    pub analysis: Analysis,
    /// The closed-loop result, when asked for.
    pub closed_loop: Option<ClosedLoopResult>,
    /// The redundancy analysis, when asked for.
    pub redundancy: Option<Redundancy>,
    /// The sheet at −40 °C, the design's oil and +110 °C, when asked for.
    pub corners: Option<Vec<CornerSheet>>,
    /// The manufacturing rules the design breaks, with the limits in force (SPEC §16).
    pub manufacturing: Vec<RuleWarning>,
    /// The tolerance allocation, when asked for (SPEC §16).
    pub allocation: Option<Allocation>,
    /// The base study, when asked for (SPEC §18.1).
    pub base_study: Option<BaseStudy>,
    /// The small-amplitude test's time response, when the review's figures are asked
    /// for with the closed loop (SPEC §19).
    pub small_amplitude_trace: Option<TimeResponse>,
    /// The reachable domain (E17), when the review's figures are asked for.
    pub reachable: Option<Reachable>,
}

/// The one workflow: [`statics`](super::statics()) (stage 1), then the closed loop against
/// `template` when [`EvaluateOptions::closed_loop`] asks, and the whole specification
/// sheet. `progress` can cancel the closed loop.
///
/// # Errors
/// [`EvaluateError`].
pub fn evaluate(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    progress: &Progress,
) -> Result<Evaluation, EvaluateError> {
    let (
        Statics {
            mut analysis,
            redundancy,
            ..
        },
        closed_loop,
    ) = both_stages(design, reference, template, options, progress)?;
    if options.to_pass {
        to_pass::find_to_pass(
            design,
            reference,
            template,
            options,
            &mut analysis.spec,
            progress,
        )
        .map_err(|Cancelled| EvaluateError::ToPassCancelled)?;
    }
    let corners = if options.corners {
        Some(corners::corner_sheets(
            design,
            reference,
            template,
            options,
            progress,
            &analysis.spec,
        )?)
    } else {
        None
    };
    let allocation = match &options.allocation {
        Some(o) => Some(allocate::allocate(
            design,
            reference,
            o,
            &progress.cancel,
            // Its own count: `evaluations` are the allocation's sheets alone.
            &AtomicUsize::new(0),
        )?),
        None => None,
    };
    let base_study = match &options.base_study {
        Some(study) => Some(base_study(
            design, reference, template, options, study, progress,
        )?),
        None => None,
    };
    let (small_amplitude_trace, reachable) = if options.review_figures {
        review_figures(design, options)?
    } else {
        (None, None)
    };
    Ok(Evaluation {
        small_amplitude_trace,
        reachable,
        analysis,
        closed_loop,
        redundancy,
        corners,
        manufacturing: options.analysis.limits.manufacturing.check(design),
        allocation,
        base_study,
    })
}

/// The review's figure data (SPEC §19): the small-amplitude trace when the closed loop
/// is asked for, and the reachable domain.
fn review_figures(
    design: &Design,
    options: &EvaluateOptions,
) -> Result<(Option<TimeResponse>, Option<Reachable>), EvaluateError> {
    let trace = match &options.closed_loop {
        Some(c) => Some(small_amplitude_trace(&design.to_servo()?, c)?),
        None => None,
    };
    Ok((trace, Some(reachable(design)?)))
}
