//! The sheet at the temperature corners: its view and its job.

use crate::analysis::corners::CornerSheet;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::spec::Verdict;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};
use crate::units::format_sig;
use std::sync::Arc;

/// The corners' table, built on the worker.
#[derive(Clone, Debug, PartialEq)]
pub struct CornersView {
    /// Column headings (`−40.0 °C`, `+24.6 °C (design)`, `+110.0 °C`).
    pub headings: Vec<String>,
    /// Per item: its text and, per corner, the verdict and the value with its unit.
    pub rows: Vec<(String, Vec<(Verdict, String)>)>,
    /// Per corner: no item fails.
    pub pass: Vec<bool>,
}

impl CornersView {
    /// The table of `corners` (the first corner's items, in the sheet's order).
    #[must_use]
    pub fn new(corners: &[CornerSheet]) -> Self {
        let rows = corners.first().map_or_else(Vec::new, |first| {
            first
                .spec
                .iter()
                .map(|item| {
                    let cells = corners
                        .iter()
                        .map(|c| {
                            c.spec.iter().find(|i| i.id == item.id).map_or(
                                (Verdict::NotComputed, "—".to_string()),
                                |i| {
                                    let v = i.value.map_or_else(
                                        || "—".to_string(),
                                        |v| format!("{} {}", format_sig(v, 3), i.unit),
                                    );
                                    (i.verdict, v.trim_end().to_string())
                                },
                            )
                        })
                        .collect();
                    (item.item.clone(), cells)
                })
                .collect()
        });
        Self {
            headings: corners.iter().map(CornerSheet::heading).collect(),
            rows,
            pass: corners.iter().map(CornerSheet::passes).collect(),
        }
    }
}

/// The corners tool: the job and the last table.
pub type CornersState = DesignTool<CornersView, EvaluateError>;

impl Default for CornersState {
    fn default() -> Self {
        Self::new("temperature corners")
    }
}

impl CornersState {
    /// Computes the corners of `design` with the limits, reference and template in force
    /// (cancelling a run in progress).
    pub fn start_corners(
        &mut self,
        design: &Design,
        limits: &SpecLimits,
        reference: Arc<SpeedReference>,
        template: Template,
        wake: Wake,
    ) {
        let d = design.clone();
        // The workflow times the lone body at the limits' maximum load itself.
        let mut options = EvaluateOptions::statics(limits);
        options.closed_loop = Some(crate::analysis::closed_loop_options(design));
        options.corners = true;
        self.start(design, 2, wake, move |p| {
            let e = crate::analysis::evaluate(&d, &reference, &template, &options, p)?;
            Ok(CornersView::new(e.corners.as_deref().unwrap_or_default()))
        });
    }
}

super::design_tool!(CornersState);
