//! Built on the model: curve sets on an opening grid, derived figures, mixability and the
//! specification sheet. Plain result structs that the UI and the exporters only read.

pub mod bench;
pub mod dynamics;
pub mod explore;
pub mod progress;
pub mod spec;
pub mod statics;

pub use progress::{Cancelled, Progress};
pub use spec::{SpecItem, SpecSheet, Verdict};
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
    /// Specification sheet requirements.
    pub spec: SpecSheet,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            points: statics::curves::DEFAULT_POINTS,
            load_points: 81,
            figures: FigureOptions::default(),
            spec: SpecSheet::default(),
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
    let tolerance_m_s = crate::units::mm_s_to_m_s(options.spec.mixability_max_mm_s);
    let mixability = reference.map(|r| statics::mixability::mixability(&curves, r, tolerance_m_s));
    let spec = options.spec.check(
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
