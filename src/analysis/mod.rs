//! Built on the model: the static characteristics, the closed loop, the test bench and the
//! exploration tools, by topic, and here the one workflow that the command line and the
//! window both run for a design:
//!
//! ```text
//! design ─► servo ─► analyze (curves, load/speed, figures, mixability) ┐ stage 1
//!        └► tandem ─► redundancy (tandem, fight, lost, seized; §13)   ┘ (statics)
//!                 └► closed_loop (Bode vs template, small amplitude)      stage 2
//!                    spec_sheet(limits, stage 1, stage 2?)               the checklist
//! ```
//!
//! [`evaluate`] runs both stages inline (the CLI); the window runs stage 1 ([`statics`])
//! and stage 2 on its workers and joins them with [`spec_sheet`]. A new capability adds a field to
//! [`EvaluateOptions`] and [`Evaluation`], not a second pipeline.

pub mod bench;
pub mod compare;
pub mod corners;
pub mod dynamics;
pub mod explore;
pub mod progress;
pub mod redundancy;
pub mod spec;
pub mod statics;
pub mod to_pass;

pub use progress::{Cancelled, Progress};
pub use spec::{SpecItem, SpecLimits, ToPass, Verdict};
pub use statics::curves::{AnalysisError, CurveSet, LoadSpeed, SolveStats};
pub use statics::figures::{FigureOptions, Figures};
pub use statics::mixability::{Mixability, ReferenceKind, SpeedReference};

use crate::model::Servo;

/// Options of a full static analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalysisOptions {
    /// Grid openings over ±x_max.
    pub points: usize,
    /// Loads of the load/speed diagram.
    pub load_points: usize,
    /// The specification sheet's limits (the user's; SPEC §11 by default), the dead-band
    /// thresholds of the figures among them.
    pub limits: SpecLimits,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            points: statics::curves::DEFAULT_POINTS,
            load_points: 81,
            limits: SpecLimits::default(),
        }
    }
}

/// Everything the static model says about one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// Static curves on the grid.
    pub curves: CurveSet,
    /// Load/speed diagram at full opening.
    pub load_speed: LoadSpeed,
    /// Derived figures.
    pub figures: Figures,
    /// Mixability against the reference, when one is given.
    pub mixability: Option<Mixability>,
    /// Specification sheet.
    pub spec: Vec<SpecItem>,
}

/// Runs the static suite, the derived figures, mixability and the spec sheet.
/// `oil_temperature_c` is the design's oil temperature for the temperature item.
///
/// # Errors
/// [`AnalysisError`] if a solve fails or the grid size is out of range.
pub fn analyze(
    servo: &Servo,
    oil_temperature_c: Option<f64>,
    reference: Option<&SpeedReference>,
    options: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    let curves = statics::curves::static_curves(servo, options.points)?;
    let load_speed = statics::curves::load_speed(servo, options.load_points)?;
    let figures =
        statics::figures::figures(servo, &curves, &FigureOptions::from_limits(&options.limits))?;
    let tolerance_m_s = crate::units::mm_s_to_m_s(options.limits.mixability_max_mm_s);
    let mixability = reference.map(|r| statics::mixability::mixability(&curves, r, tolerance_m_s));
    let spec = options.limits.check(
        &figures,
        &spec::SheetInputs {
            mixability: mixability.as_ref(),
            oil_temperature_c,
            closed_loop: None,
            redundancy: None,
        },
    );
    Ok(Analysis {
        curves,
        load_speed,
        figures,
        mixability,
        spec,
    })
}

/// [`analyze`] of a design on its servo, with what only the design knows: the dead
/// stroke per side (E21) of both bodies of a `[tandem]` and of the lever backlash
/// (`[dynamics] lever_backlash_um`). The workflow, the Monte Carlo and the DOE read a
/// design through it, so that the sheet is the same wherever it is made.
///
/// # Errors
/// [`AnalysisError`] if a solve fails or the grid size is out of range.
pub fn analyze_design(
    design: &crate::design::Design,
    servo: &Servo,
    reference: Option<&SpeedReference>,
    options: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    let mut a = analyze(servo, design.oil_temperature_c(), reference, options)?;
    a.figures.dead_stroke_sides = statics::dead_stroke::of_design(design);
    a.figures.input_load = Some(statics::input_load::input_load(
        design,
        statics::input_load::POINTS,
    )?);
    if design.tandem.as_ref().is_some_and(|t| t.body2.is_some()) {
        let body2 = statics::figures::full_opening(&design.body2().to_servo_unchecked())?;
        a.figures.body2_reversibility = Some(body2.reversibility);
    }
    a.spec = spec_sheet(&options.limits, design, &a, None, None);
    Ok(a)
}

/// What [`evaluate`] computes beyond the static suite.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct EvaluateOptions {
    /// Grid, figures and the spec limits.
    pub analysis: AnalysisOptions,
    /// The closed loop (`None`: the Bode and small-amplitude items stay "not computed").
    pub closed_loop: Option<dynamics::closed_loop::ClosedLoopOptions>,
    /// The tandem and its degraded modes, SPEC §13 (`None`: the desynchronisation and
    /// one-circuit-lost items stay "not computed", the seized item is the closed formula).
    pub redundancy: Option<redundancy::RedundancyOptions>,
    /// Also the whole sheet at the temperature corners, −40 °C and +110 °C (SPEC §15).
    pub corners: bool,
    /// Also the tolerance allocation (SPEC §16; tens of seconds).
    pub allocation: Option<explore::allocate::AllocateOptions>,
    /// Also what would make each failing item pass (SPEC §18, [`to_pass`]): each failing
    /// item's `to_pass`.
    pub to_pass: bool,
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
            redundancy: Some(redundancy::RedundancyOptions::default()),
            corners: false,
            allocation: None,
            to_pass: false,
        }
    }
}

/// Everything known about one design: the static analysis (its `spec` is the whole
/// sheet, with the closed-loop items when computed) and the closed loop when asked.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The static analysis and the whole specification sheet.
    pub analysis: Analysis,
    /// The closed-loop result, when asked for.
    pub closed_loop: Option<dynamics::closed_loop::ClosedLoopResult>,
    /// The redundancy analysis, when asked for.
    pub redundancy: Option<redundancy::Redundancy>,
    /// The sheet at −40 °C, the design's oil and +110 °C, when asked for.
    pub corners: Option<Vec<corners::CornerSheet>>,
    /// The manufacturing rules the design breaks, with the limits in force (SPEC §16).
    pub manufacturing: Vec<spec::manufacturing::RuleWarning>,
    /// The tolerance allocation, when asked for (SPEC §16).
    pub allocation: Option<explore::allocate::Allocation>,
}

/// Stage 1 of the workflow: the static analysis and, when asked, the redundancy analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct Statics {
    /// The design's model, as converted once for the stage.
    pub servo: Servo,
    /// The static analysis; its `spec` includes the redundancy items when computed.
    pub analysis: Analysis,
    /// The redundancy analysis (SPEC §13).
    pub redundancy: Option<redundancy::Redundancy>,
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
    ClosedLoop(#[from] dynamics::bode::BodeError),
    /// The redundancy analysis failed.
    #[error("redundancy analysis: {0}")]
    Redundancy(#[from] redundancy::RedundancyError),
    /// The tolerance allocation failed or was cancelled.
    #[error("tolerance allocation: {0}")]
    Allocation(#[from] explore::allocate::AllocateError),
    /// The search for what would pass was cancelled.
    #[error("what would pass: cancelled")]
    ToPassCancelled,
}

/// The closed-loop options of `design`: its `[dynamics]` model and parameters, the
/// default transferometer.
#[must_use]
pub fn closed_loop_options(
    design: &crate::design::Design,
) -> dynamics::closed_loop::ClosedLoopOptions {
    let d = design.dynamics_or_default();
    dynamics::closed_loop::ClosedLoopOptions {
        model: d.model,
        dynamics: d.to_model(),
        ..dynamics::closed_loop::ClosedLoopOptions::default()
    }
}

/// The specification sheet of a design from its static analysis and, once computed, its
/// closed loop, against `limits`: the one place the checklist is put together.
#[must_use]
pub fn spec_sheet(
    limits: &SpecLimits,
    design: &crate::design::Design,
    analysis: &Analysis,
    closed_loop: Option<&dynamics::closed_loop::ClosedLoopResult>,
    redundancy: Option<&redundancy::Redundancy>,
) -> Vec<SpecItem> {
    let redundancy = redundancy.map(redundancy::Redundancy::figures);
    limits.check(
        &analysis.figures,
        &spec::SheetInputs {
            mixability: analysis.mixability.as_ref(),
            oil_temperature_c: design.oil_temperature_c(),
            closed_loop,
            redundancy: redundancy.as_ref(),
        },
    )
}

/// Stage 1 of the one workflow: validates the design, runs the static suite against
/// `reference` and, when [`EvaluateOptions::redundancy`] asks, the redundancy analysis
/// (SPEC §13); the spec sheet without the closed-loop items. The window runs this on its
/// recompute worker, [`evaluate`] inline.
///
/// # Errors
/// [`EvaluateError`].
pub fn statics(
    design: &crate::design::Design,
    reference: &SpeedReference,
    options: &EvaluateOptions,
) -> Result<Statics, EvaluateError> {
    let servo = design.to_servo()?;
    let mut analysis = analyze_design(design, &servo, Some(reference), &options.analysis)?;
    let redundancy = match &options.redundancy {
        // The lone body is timed at the maximum load of the limits in force.
        Some(o) => Some(redundancy::redundancy(
            design,
            &redundancy::RedundancyOptions {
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

/// The one workflow: [`statics`] (stage 1), then the closed loop against `template` when
/// [`EvaluateOptions::closed_loop`] asks, and the whole specification sheet. `progress`
/// can cancel the closed loop.
///
/// # Errors
/// [`EvaluateError`].
pub fn evaluate(
    design: &crate::design::Design,
    reference: &SpeedReference,
    template: &dynamics::templates::Template,
    options: &EvaluateOptions,
    progress: &Progress,
) -> Result<Evaluation, EvaluateError> {
    let Statics {
        servo,
        mut analysis,
        redundancy,
    } = statics(design, reference, options)?;
    let closed_loop = match &options.closed_loop {
        Some(o) => Some(dynamics::closed_loop::closed_loop_analysis(
            &servo,
            o,
            template,
            &progress.cancel,
            &|_, _| {},
        )?),
        None => None,
    };
    if closed_loop.is_some() {
        analysis.spec = spec_sheet(
            &options.analysis.limits,
            design,
            &analysis,
            closed_loop.as_ref(),
            redundancy.as_ref(),
        );
    }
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
        Some(o) => Some(explore::allocate::allocate(
            design,
            reference,
            o,
            &progress.cancel,
            // Its own count: `evaluations` are the allocation's sheets alone.
            &std::sync::atomic::AtomicUsize::new(0),
        )?),
        None => None,
    };
    Ok(Evaluation {
        analysis,
        closed_loop,
        redundancy,
        corners,
        manufacturing: options.analysis.limits.manufacturing.check(design),
        allocation,
    })
}
