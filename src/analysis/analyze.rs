//! The static analysis of one design (stage 1's core): the static suite, the derived
//! figures, mixability and the specification sheet ([`spec_sheet`], the one place the
//! checklist is put together). The Monte Carlo and the DOE read a design through
//! [`analyze_design`]; the workflow (`workflow.rs`) adds the redundancy analysis and the
//! closed loop.

use super::dynamics::closed_loop::ClosedLoopResult;
use super::redundancy::Redundancy;
use super::spec::{SheetInputs, SpecItem, SpecLimits};
use super::statics::curves::{self, AnalysisError, CurveSet, LoadSpeed};
use super::statics::figures::{self, FigureOptions, Figures};
use super::statics::mixability::{self, Mixability, SpeedReference};
use super::statics::{dead_stroke, input_load};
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
            points: curves::DEFAULT_POINTS,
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
    let mut a = unchecked(servo, reference, options)?;
    a.spec = options.limits.check(
        &a.figures,
        &SheetInputs {
            mixability: a.mixability.as_ref(),
            oil_temperature_c,
            closed_loop: None,
            redundancy: None,
        },
    );
    Ok(a)
}

/// [`analyze`] before its sheet is checked (`spec` empty): what [`analyze`] and
/// [`analyze_design`] check, each once.
fn unchecked(
    servo: &Servo,
    reference: Option<&SpeedReference>,
    options: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    let curves = curves::static_curves(servo, options.points)?;
    let load_speed = curves::load_speed(servo, options.load_points)?;
    let figures = figures::figures(servo, &curves, &FigureOptions::from_limits(&options.limits))?;
    let tolerance_m_s = crate::units::mm_s_to_m_s(options.limits.mixability_max_mm_s);
    let mixability = reference.map(|r| mixability::mixability(&curves, r, tolerance_m_s));
    Ok(Analysis {
        curves,
        load_speed,
        figures,
        mixability,
        spec: Vec::new(),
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
    let mut a = unchecked(servo, reference, options)?;
    a.figures.dead_stroke_sides = dead_stroke::of_design(design);
    a.figures.input_load = Some(input_load::input_load(design, input_load::POINTS)?);
    if design.tandem.as_ref().is_some_and(|t| t.body2.is_some()) {
        let body2 = figures::full_opening(&design.body2().to_servo_unchecked())?;
        a.figures.body2_reversibility = Some(body2.reversibility);
    }
    a.spec = spec_sheet(&options.limits, design, &a, None, None);
    Ok(a)
}

/// The specification sheet of a design from its static analysis and, once computed, its
/// closed loop, against `limits`: the one place the checklist is put together.
#[must_use]
pub fn spec_sheet(
    limits: &SpecLimits,
    design: &crate::design::Design,
    analysis: &Analysis,
    closed_loop: Option<&ClosedLoopResult>,
    redundancy: Option<&Redundancy>,
) -> Vec<SpecItem> {
    let redundancy = redundancy.map(Redundancy::figures);
    limits.check(
        &analysis.figures,
        &SheetInputs {
            mixability: analysis.mixability.as_ref(),
            oil_temperature_c: design.oil_temperature_c(),
            closed_loop,
            redundancy: redundancy.as_ref(),
        },
    )
}
