//! The specification sheet at the temperature corners (SPEC §15): the whole sheet of the
//! one workflow at −40 °C, at the design's temperature and at +110 °C (MIL-H-83282, §2),
//! one column each. Only the oil changes: the geometry, the reference curve and the
//! template are the design's.

use super::dynamics::closed_loop::ClosedLoopResult;
use super::dynamics::templates::Template;
use super::progress::Progress;
use super::spec::SpecItem;
use super::statics::mixability::SpeedReference;
use super::workflow::{EvaluateError, EvaluateOptions, Statics, both_stages};
use crate::design::Design;

/// The corners beside the design's own temperature (°C): the qualified range's ends.
pub const CORNER_TEMPERATURES_C: [f64; 2] = [-40.0, 110.0];

/// The sheet at one corner.
#[derive(Clone, Debug, PartialEq)]
pub struct CornerSheet {
    /// The oil temperature (°C); `None` for the design's own oil when it is given by
    /// density and viscosity outside MIL-H-83282's table.
    pub temperature_c: Option<f64>,
    /// Whether this is the design's own oil.
    pub design_oil: bool,
    /// The whole sheet.
    pub spec: Vec<SpecItem>,
}

impl CornerSheet {
    /// The column's heading, [`corner_heading`].
    #[must_use]
    pub fn heading(&self) -> String {
        corner_heading(self.temperature_c, self.design_oil)
    }

    /// No item of the sheet fails (pending ones do not count).
    #[must_use]
    pub fn passes(&self) -> bool {
        self.spec.iter().all(|i| i.verdict.passed() != Some(false))
    }
}

/// A corner's column heading: `-40.0 °C`, `+24.6 °C (design)`, `+110.0 °C`, or
/// `design oil` when its temperature is not known.
#[must_use]
pub fn corner_heading(temperature_c: Option<f64>, design_oil: bool) -> String {
    match temperature_c {
        None => "design oil".to_string(),
        Some(t) if design_oil => format!("{t:+.1} °C (design)"),
        Some(t) => format!("{t:+.1} °C"),
    }
}

/// `design` with its oil at `temperature_c` (MIL-H-83282: density and viscosity from
/// the temperature).
#[must_use]
pub fn at_temperature(design: &Design, temperature_c: f64) -> Design {
    let mut d = design.clone();
    d.fluid.temperature_c = Some(temperature_c);
    d.fluid.density_kg_m3 = None;
    d.fluid.viscosity_cst = None;
    d
}

/// The sheets at −40 °C, at the design's oil (`design_sheet`, already computed) and at
/// +110 °C, by the one workflow with `options` (the corners asked again are not).
///
/// # Errors
/// [`EvaluateError`] of a corner (cancel included).
pub fn corner_sheets(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    progress: &Progress,
    design_sheet: &[SpecItem],
) -> Result<Vec<CornerSheet>, EvaluateError> {
    let options = EvaluateOptions {
        corners: false,
        allocation: None,
        to_pass: false,
        base_study: None,
        ..options.clone()
    };
    let at = |t: f64| -> Result<(Statics, Option<ClosedLoopResult>), EvaluateError> {
        let e = both_stages(
            &at_temperature(design, t),
            reference,
            template,
            &options,
            progress,
        );
        progress.advance();
        e
    };
    let (cold, hot) = rayon::join(
        || at(CORNER_TEMPERATURES_C[0]),
        || at(CORNER_TEMPERATURES_C[1]),
    );
    Ok(vec![
        CornerSheet {
            temperature_c: Some(CORNER_TEMPERATURES_C[0]),
            design_oil: false,
            spec: cold?.0.analysis.spec,
        },
        CornerSheet {
            temperature_c: design.oil_temperature_c(),
            design_oil: true,
            spec: design_sheet.to_vec(),
        },
        CornerSheet {
            temperature_c: Some(CORNER_TEMPERATURES_C[1]),
            design_oil: false,
            spec: hot?.0.analysis.spec,
        },
    ])
}
