//! Built on the model: the static characteristics, the closed loop, the test bench and the
//! exploration tools, by topic, and here the one workflow that the command line and the
//! window both run for a design:
//!
//! ```text
//! design ─► servo ─► analyze (curves, load/speed, figures, mixability)   stage 1
//!                 └► closed_loop (Bode vs template, small amplitude)      stage 2
//!                    spec_sheet(limits, stage 1, stage 2?)               the checklist
//! ```
//!
//! [`evaluate`] runs both stages inline (the CLI); the window runs stage 1 and stage 2 on
//! its workers and joins them with [`spec_sheet`]. A new capability adds a field to
//! [`EvaluateOptions`] and [`Evaluation`], not a second pipeline.

pub mod bench;
pub mod dynamics;
pub mod explore;
pub mod progress;
pub mod redundancy;
pub mod spec;
pub mod statics;

pub use progress::{Cancelled, Progress};
pub use spec::{SpecItem, SpecLimits, Verdict};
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
    /// Derived-figure options.
    pub figures: FigureOptions,
    /// The specification sheet's limits (the user's; SPEC §11 by default).
    pub limits: SpecLimits,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            points: statics::curves::DEFAULT_POINTS,
            load_points: 81,
            figures: FigureOptions::default(),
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
    let figures = statics::figures::figures(servo, &curves, &options.figures)?;
    let tolerance_m_s = crate::units::mm_s_to_m_s(options.limits.mixability_max_mm_s);
    let mixability = reference.map(|r| statics::mixability::mixability(&curves, r, tolerance_m_s));
    let spec = options.limits.check(
        &figures,
        &spec::SheetInputs {
            mixability: mixability.as_ref(),
            oil_temperature_c,
            closed_loop: None,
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

/// What [`evaluate`] computes beyond the static suite.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct EvaluateOptions {
    /// Grid, figures and the spec limits.
    pub analysis: AnalysisOptions,
    /// The closed loop (`None`: the Bode and small-amplitude items stay "not computed").
    pub closed_loop: Option<dynamics::closed_loop::ClosedLoopOptions>,
}

/// Everything known about one design: the static analysis (its `spec` is the whole
/// sheet, with the closed-loop items when computed) and the closed loop when asked.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The static analysis and the whole specification sheet.
    pub analysis: Analysis,
    /// The closed-loop result, when asked for.
    pub closed_loop: Option<dynamics::closed_loop::ClosedLoopResult>,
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
) -> Vec<SpecItem> {
    limits.check(
        &analysis.figures,
        &spec::SheetInputs {
            mixability: analysis.mixability.as_ref(),
            oil_temperature_c: design.oil_temperature_c(),
            closed_loop,
        },
    )
}

/// The one workflow: validates the design, runs the static suite against `reference`,
/// the closed loop against `template` when [`EvaluateOptions::closed_loop`] asks, and the
/// specification sheet. `progress` can cancel the closed loop.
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
    let servo = design.to_servo()?;
    let mut analysis = analyze(
        &servo,
        design.oil_temperature_c(),
        Some(reference),
        &options.analysis,
    )?;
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
        );
    }
    Ok(Evaluation {
        analysis,
        closed_loop,
    })
}
