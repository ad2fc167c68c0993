//! The sheet at the temperature corners (SPEC §15) beside the checklist: when its box is
//! ticked, the whole sheet at −40 °C, the design's oil and +110 °C is computed by the one
//! workflow on a worker (again each time the design has changed and no slider is held),
//! one column each.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};

use crate::analysis::spec::Verdict;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::{WARNING, color};

pub use crate::ui::tools::corners::{CornersState, CornersView};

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
pub fn corners_ui(ui: &mut Ui, store: &Store, tools: &Tools, commands: &mut Vec<Command>) {
    let mut shown = tools.corners_shown;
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
    let tool = &tools.corners;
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
