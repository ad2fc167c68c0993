//! The one workflow's stages: its options ([`EvaluateOptions`]), its errors, stage 1
//! ([`statics`]: the static analysis and the redundancy analysis) and stages 1 and 2
//! together (the closed loop and the whole sheet), which [`evaluate`](super::evaluate())
//! builds on.

use super::analyze::{Analysis, AnalysisOptions, analyze_design, spec_sheet};
use super::dynamics::bode::BodeError;
use super::dynamics::closed_loop::{ClosedLoopOptions, ClosedLoopResult, closed_loop_analysis};
use super::dynamics::templates::Template;
use super::explore::allocate::{AllocateError, AllocateOptions};
use super::progress::Progress;
use super::redundancy::{self, Redundancy, RedundancyError, RedundancyOptions};
use super::spec::SpecLimits;
use super::statics::curves::AnalysisError;
use super::statics::mixability::SpeedReference;
use crate::design::Design;
use crate::model::Servo;

/// What [`evaluate`](super::evaluate()) computes beyond the static suite.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct EvaluateOptions {
    /// Grid, figures and the spec limits.
    pub analysis: AnalysisOptions,
    /// The closed loop (`None`: the Bode and small-amplitude items stay "not computed").
    pub closed_loop: Option<ClosedLoopOptions>,
    /// The tandem and its degraded modes, SPEC §13 (`None`: the desynchronisation and
    /// one-circuit-lost items stay "not computed", the seized item is the closed formula).
    pub redundancy: Option<RedundancyOptions>,
    /// Also the whole sheet at the temperature corners, −40 °C and +110 °C (SPEC §15).
    pub corners: bool,
    /// Also the tolerance allocation (SPEC §16; tens of seconds).
    pub allocation: Option<AllocateOptions>,
    /// Also what would make each failing item pass (SPEC §18, [`to_pass`](super::to_pass)): each failing
    /// item's `to_pass`.
    pub to_pass: bool,
    /// Also the base study (SPEC §18.1): the small base swept at S_max and σ, each base
    /// through stages 1 and 2, and the rule's pick.
    pub base_study: Option<super::base_study::options::BaseStudyOptions>,
    /// Also the data of the review's figures that the sheet does not keep (SPEC §19):
    /// the small-amplitude test's time response (with the closed loop) and the reachable
    /// domain (E17).
    pub review_figures: bool,
}

impl EvaluateOptions {
    /// Stage 1 with the redundancy analysis at its default grids, `limits` in force, no
    /// closed loop.
    #[must_use]
    pub fn statics(limits: &SpecLimits) -> Self {
        Self {
            analysis: AnalysisOptions {
                limits: limits.clone(),
                ..AnalysisOptions::default()
            },
            closed_loop: None,
            redundancy: Some(RedundancyOptions::default()),
            corners: false,
            allocation: None,
            to_pass: false,
            base_study: None,
            review_figures: false,
        }
    }
}

/// Stage 1 of the workflow: the static analysis and, when asked, the redundancy analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct Statics {
    /// The design's model, as converted once for the stage.
    pub servo: Servo,
    /// The static analysis; its `spec` includes the redundancy items when computed.
    pub analysis: Analysis,
    /// The redundancy analysis (SPEC §13).
    pub redundancy: Option<Redundancy>,
}

/// Why a design could not be evaluated.
#[derive(Debug, thiserror::Error)]
pub enum EvaluateError {
    /// The design's values make no valve (each key, value and range named).
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// A static solve failed.
    #[error(transparent)]
    Statics(#[from] AnalysisError),
    /// The closed loop failed or was cancelled.
    #[error(transparent)]
    ClosedLoop(#[from] BodeError),
    /// The redundancy analysis failed.
    #[error("redundancy analysis: {0}")]
    Redundancy(#[from] RedundancyError),
    /// The tolerance allocation failed or was cancelled.
    #[error("tolerance allocation: {0}")]
    Allocation(#[from] AllocateError),
    /// The search for what would pass was cancelled.
    #[error("what would pass: cancelled")]
    ToPassCancelled,
    /// The base study was cancelled.
    #[error("base study: cancelled")]
    BaseStudyCancelled,
}

/// The closed-loop options of `design`: its `[dynamics]` model and parameters, the
/// default transferometer.
#[must_use]
pub fn closed_loop_options(design: &Design) -> ClosedLoopOptions {
    let d = design.dynamics_or_default();
    ClosedLoopOptions {
        model: d.model,
        dynamics: d.to_model(),
        ..ClosedLoopOptions::default()
    }
}

/// Stage 1 of the one workflow: validates the design, runs the static suite against
/// `reference` and, when [`EvaluateOptions::redundancy`] asks, the redundancy analysis
/// (SPEC §13); the spec sheet without the closed-loop items. The window runs this on its
/// recompute worker, [`evaluate`](super::evaluate()) inline.
///
/// # Errors
/// [`EvaluateError`].
pub fn statics(
    design: &Design,
    reference: &SpeedReference,
    options: &EvaluateOptions,
) -> Result<Statics, EvaluateError> {
    let servo = design.to_servo()?;
    let mut analysis = analyze_design(design, &servo, Some(reference), &options.analysis)?;
    let redundancy = match &options.redundancy {
        // The lone body is timed at the maximum load of the limits in force.
        Some(o) => Some(redundancy::redundancy(
            design,
            &RedundancyOptions {
                one_body_max_load_n: crate::units::dan_to_n(
                    options.analysis.limits.one_body_max_load_dan,
                ),
                ..*o
            },
        )?),
        None => None,
    };
    if redundancy.is_some() {
        analysis.spec = spec_sheet(
            &options.analysis.limits,
            design,
            &analysis,
            None,
            redundancy.as_ref(),
        );
    }
    Ok(Statics {
        servo,
        analysis,
        redundancy,
    })
}

/// Stages 1 and 2 of the one workflow: [`statics`], then the closed loop against
/// `template` when [`EvaluateOptions::closed_loop`] asks, and the whole specification
/// sheet. `progress` can cancel the closed loop. [`evaluate`](super::evaluate()) adds what
/// is built on the sheet (what would pass, the corners, the allocation); the corners and
/// the check of what would pass evaluate their designs through this, with those off.
///
/// # Errors
/// [`EvaluateError`].
pub(super) fn both_stages(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    progress: &Progress,
) -> Result<(Statics, Option<ClosedLoopResult>), EvaluateError> {
    let mut stage1 = statics(design, reference, options)?;
    let closed_loop = match &options.closed_loop {
        Some(o) => Some(closed_loop_analysis(
            &stage1.servo,
            o,
            template,
            &progress.cancel,
            &|_, _| {},
        )?),
        None => None,
    };
    if closed_loop.is_some() {
        stage1.analysis.spec = spec_sheet(
            &options.analysis.limits,
            design,
            &stage1.analysis,
            closed_loop.as_ref(),
            stage1.redundancy.as_ref(),
        );
    }
    Ok((stage1, closed_loop))
}
