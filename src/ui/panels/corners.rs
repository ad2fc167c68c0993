//! The sheet at the temperature corners (SPEC §15) beside the checklist: when its box is
//! ticked, the whole sheet at −40 °C, the design's oil and +110 °C is computed by the one
//! workflow on a worker (again each time the design has changed and no slider is held),
//! one column each.

use std::sync::Arc;

use egui::{RichText, Ui};

use crate::analysis::corners::CornerSheet;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::spec::Verdict;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::{WARNING, color};
use crate::ui::worker::{DesignTool, Wake};
use crate::units::format_sig;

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

fn badge(ui: &mut Ui, verdict: Verdict, value: &str) {
    let c = match verdict {
        Verdict::Pass => color(palette::PASS),
        Verdict::Fail => color(palette::FAIL),
        Verdict::NotComputed | Verdict::Info | Verdict::Declared | Verdict::Stated => {
            ui.visuals().weak_text_color()
        }
    };
    ui.label(RichText::new(value).color(c));
}

/// The tick box and, when ticked, the table.
pub fn corners_ui(ui: &mut Ui, store: &Store, commands: &mut Vec<Command>) {
    let mut shown = store.corners_shown;
    if ui
        .checkbox(&mut shown, "sheet at the temperature corners")
        .on_hover_text("the whole sheet at −40 °C, the design's oil and +110 °C (MIL-H-83282)")
        .changed()
    {
        commands.push(Command::ShowCorners(shown));
    }
    if !shown {
        return;
    }
    let tool = &store.corners;
    if let Some((done, total)) = tool.progress() {
        #[allow(clippy::cast_possible_truncation)]
        let fraction = (done as f64 / total.max(1) as f64) as f32;
        ui.add(egui::ProgressBar::new(fraction).text(format!("corners {done}/{total}")));
    }
    if let Some(m) = &tool.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    let Some((computed, view)) = &tool.last else {
        return;
    };
    if computed != &store.design || tool.running.is_some() {
        ui.label(RichText::new("of an earlier design or limits: computing again").color(WARNING));
    }
    // Its own horizontal scroll: the table never widens the panel.
    egui::ScrollArea::horizontal()
        .id_salt("corners-scroll")
        .show(ui, |ui| corners_grid(ui, view));
}

fn corners_grid(ui: &mut Ui, view: &CornersView) {
    egui::Grid::new("corners")
        .striped(true)
        .num_columns(1 + view.headings.len())
        .show(ui, |ui| {
            ui.strong("item");
            for h in &view.headings {
                ui.strong(h);
            }
            ui.end_row();
            for (item, cells) in &view.rows {
                ui.label(RichText::new(item).small());
                for (verdict, value) in cells {
                    badge(ui, *verdict, value);
                }
                ui.end_row();
            }
            ui.label("whole sheet");
            for &pass in &view.pass {
                if pass {
                    badge(ui, Verdict::Pass, "PASS");
                } else {
                    badge(ui, Verdict::Fail, "FAIL");
                }
            }
            ui.end_row();
        });
}
