//! The Compare tab (SPEC §17), a design review: the current design against a pin, a
//! preset, a file or its own adapted valve, both through the one workflow on a worker;
//! the figures side by side with B − A, the speed gains overlaid with their difference,
//! the parameters that differ and both spec sheets item by item. The view is built on the
//! worker once; the tab only draws it.

use std::path::PathBuf;
use std::sync::Arc;

use egui::{RichText, Ui};
use egui_plot::{Legend, Line, Plot};

use crate::analysis::compare::{CompareError, Comparison, compare};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::export::compare::CompareReport;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::{ERROR, color, run_or_cancel};
use crate::ui::worker::{DesignTool, Wake};
use crate::units::{format_sig, m_s_to_mm_s};

/// What the current design is compared with.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareWith {
    /// Pin `k` (A), the current design (B).
    Pin(usize),
    /// A shipped preset (A), the current design (B).
    Preset(String),
    /// A design file (A), the current design (B).
    File(PathBuf),
    /// The current design (A) and its adapted valve (B, *adapt to the jack*, SPEC E20).
    Adapted,
}

/// The comparison with what the tab draws, built on the worker once.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareView {
    /// What the current design was compared with.
    pub with: CompareWith,
    /// The comparison.
    pub comparison: Comparison,
    /// Its report (the text and the rows the tab shows).
    pub report: CompareReport,
    /// Speed gains of A and B `[opening %, mm/s]`.
    pub speeds: [Vec<[f64; 2]>; 2],
    /// `B − A` of the speed gain `[opening %, mm/s]`.
    pub speed_difference: Vec<[f64; 2]>,
}

impl CompareView {
    /// The view of `comparison`, made against `with`.
    #[must_use]
    pub fn new(comparison: Comparison, with: CompareWith) -> Self {
        let curve = |v: &[f64], x: &[f64]| -> Vec<[f64; 2]> {
            x.iter()
                .zip(v)
                .map(|(x, v)| [*x, m_s_to_mm_s(*v)])
                .collect()
        };
        let (ca, cb) = (
            &comparison.a.evaluation.analysis.curves,
            &comparison.b.evaluation.analysis.curves,
        );
        let x = &ca.opening_pct;
        let speeds = [curve(&ca.speed_m_s, x), curve(&cb.speed_m_s, x)];
        let speed_difference = speeds[0]
            .iter()
            .zip(&speeds[1])
            .map(|(a, b)| [a[0], b[1] - a[1]])
            .collect();
        Self {
            with,
            report: CompareReport::new(&comparison),
            comparison,
            speeds,
            speed_difference,
        }
    }
}

/// The comparison tool: the job and the last view.
pub type CompareState = DesignTool<CompareView, CompareError>;

impl Default for CompareState {
    fn default() -> Self {
        Self::new("comparison")
    }
}

/// What a comparison needs besides the two designs.
pub struct CompareInputs {
    /// The mixability reference in use.
    pub reference: Arc<SpeedReference>,
    /// The Bode template in force.
    pub template: Template,
    /// The spec limits in force.
    pub limits: SpecLimits,
}

impl CompareState {
    /// Compares `a` with `b` for the window's `current` design (cancelled if it changes),
    /// both with the closed loop and the redundancy analysis, as `compare` does.
    pub fn start_compare(
        &mut self,
        current: &Design,
        (a, b, with): (Design, Design, CompareWith),
        inputs: CompareInputs,
        wake: Wake,
    ) {
        self.start(current, 2, wake, move |p| {
            let options = EvaluateOptions {
                closed_loop: Some(crate::analysis::closed_loop_options(&a)),
                ..EvaluateOptions::statics(&inputs.limits)
            };
            compare(&a, &b, &inputs.reference, &inputs.template, &options, p)
                .map(|c| CompareView::new(c, with))
        });
    }
}

/// The tab.
pub fn compare_panel(ui: &mut Ui, store: &Store, height: f32) -> Vec<Command> {
    let mut commands = Vec::new();
    ui.label(
        "Two designs side by side (SPEC §17), what a design review does: both through the whole \
         workflow (sheet, closed loop, redundancy), the changes B − A.",
    );
    ui.horizontal_wrapped(|ui| {
        ui.label("compare the current design (B) with:");
        for (k, pin) in store.pins.iter().enumerate() {
            if ui.button(format!("pin: {}", pin.name)).clicked() {
                commands.push(Command::Compare(CompareWith::Pin(k)));
            }
        }
        ui.menu_button("a preset", |ui| {
            for name in crate::design::presets::names() {
                if ui.button(name).clicked() {
                    commands.push(Command::Compare(CompareWith::Preset(name.to_string())));
                    ui.close();
                }
            }
        });
        if ui.button("a file…").clicked() {
            commands.push(Command::PickCompareFile);
        }
        if ui
            .button("its adapted valve")
            .on_hover_text(
                "A = the current design, B = it with chamber 2's slot at chamber 1's / α \
                 (adapt to the jack, SPEC E20): symmetric against adapted",
            )
            .clicked()
        {
            commands.push(Command::Compare(CompareWith::Adapted));
        }
    });
    let tool = &store.compare;
    if tool.running.is_some()
        && run_or_cancel(ui, tool, "", "Cancel comparison", "designs") == Some(false)
    {
        commands.push(Command::CancelCompare);
    }
    if let Some(m) = &tool.message {
        ui.label(RichText::new(m).color(ERROR));
    }
    let Some((design, view)) = &tool.last else {
        ui.weak("no comparison yet: choose what to compare with");
        return commands;
    };
    if design != &store.design {
        ui.label(RichText::new("made for an earlier design: compare again").color(ERROR));
    }
    // Only a comparison with its own adapted valve; asked first when made for an
    // earlier design.
    if view.with == CompareWith::Adapted
        && ui
            .button("Apply B (the adapted valve)")
            .on_hover_text("B becomes the current design: one undoable edit")
            .clicked()
    {
        commands.push(Command::ApplyResult(Box::new(
            crate::ui::apply::DesignResult::new("adapted valve", design, &view.comparison.b.design),
        )));
    }
    egui::ScrollArea::vertical()
        .id_salt("compare")
        .max_height(height)
        .show(ui, |ui| view_ui(ui, view, height));
    commands
}

/// The comparison: figures, the speed gains and their difference, parameters, sheets.
fn view_ui(ui: &mut Ui, view: &CompareView, height: f32) {
    let r = &view.report;
    ui.label(RichText::new(format!("A = {}   B = {}", r.a.design, r.b.design)).strong());
    egui::Grid::new("compare_figures")
        .striped(true)
        .show(ui, |ui| {
            for h in ["", "A", "B", "B − A"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            let mut row =
                |label: &str, a: Option<f64>, b: Option<f64>, unit: &str, digits: usize| {
                    let cell = |v: Option<f64>| {
                        v.filter(|v| v.is_finite())
                            .map_or_else(|| "—".to_string(), |v| format!("{v:.digits$} {unit}"))
                    };
                    ui.label(label);
                    ui.label(cell(a));
                    ui.label(cell(b));
                    ui.label(
                        a.zip(b)
                            .map(|(a, b)| b - a)
                            .filter(|v| v.is_finite())
                            .map_or_else(|| "—".to_string(), |d| format!("{d:+.digits$} {unit}")),
                    );
                    ui.end_row();
                };
            let (a, b) = (&r.a, &r.b);
            row(
                "no-load speed, extension",
                Some(a.no_load_speed_mm_s.extension),
                Some(b.no_load_speed_mm_s.extension),
                "mm/s",
                2,
            );
            row(
                "no-load speed, retraction",
                Some(a.no_load_speed_mm_s.retraction),
                Some(b.no_load_speed_mm_s.retraction),
                "mm/s",
                2,
            );
            row(
                "|v_ext| − |v_ret| (symmetry)",
                Some(a.speed_symmetry_mm_s),
                Some(b.speed_symmetry_mm_s),
                "mm/s",
                2,
            );
            row(
                "rest force at null",
                Some(a.rest_force_at_null_n),
                Some(b.rest_force_at_null_n),
                "N",
                1,
            );
            row(
                "zero-force opening",
                a.zero_force_opening_um,
                b.zero_force_opening_um,
                "µm",
                3,
            );
            row(
                "max internal leakage",
                Some(a.max_leakage_l_min),
                Some(b.max_leakage_l_min),
                "L/min",
                5,
            );
            row(
                "seized-spool consumption",
                Some(a.seized_consumption_l_min),
                Some(b.seized_consumption_l_min),
                "L/min",
                3,
            );
            #[allow(clippy::cast_precision_loss)]
            row(
                "slot geometries to make",
                Some(a.slot_geometries as f64),
                Some(b.slot_geometries as f64),
                "",
                0,
            );
            ui.label("sheet: items passing");
            ui.label(format!("{} of {}", a.sheet_pass, a.sheet_computed));
            ui.label(format!("{} of {}", b.sheet_pass, b.sheet_computed));
            ui.end_row();
        });
    let plot_h = (height * 0.35).max(160.0);
    ui.columns(2, |cols| {
        Plot::new("compare_speeds")
            .height(plot_h)
            .legend(Legend::default())
            .x_axis_label("spool opening X [% of x_max]")
            .y_axis_label("jack speed v [mm/s]")
            .show(&mut cols[0], |p| {
                p.line(
                    Line::new(format!("A: {}", r.a.design), view.speeds[0].clone())
                        .color(color(palette::REFERENCE)),
                );
                p.line(
                    Line::new(format!("B: {}", r.b.design), view.speeds[1].clone())
                        .color(color(palette::SPEED)),
                );
            });
        Plot::new("compare_speed_difference")
            .height(plot_h)
            .legend(Legend::default())
            .x_axis_label("spool opening X [% of x_max]")
            .y_axis_label("B − A [mm/s]")
            .show(&mut cols[1], |p| {
                p.line(
                    Line::new("speed gain B − A", view.speed_difference.clone())
                        .color(color(palette::DP)),
                );
            });
    });
    egui::CollapsingHeader::new(format!("parameters that differ ({})", r.parameters.len()))
        .id_salt("compare_parameters_header")
        .default_open(true)
        .show(ui, |ui| {
            let cell = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format_sig(v, 6));
            egui::Grid::new("compare_parameters")
                .striped(true)
                .show(ui, |ui| {
                    for h in ["key (file units)", "A", "B"] {
                        ui.label(RichText::new(h).strong());
                    }
                    ui.end_row();
                    for p in &r.parameters {
                        ui.label(&p.key);
                        ui.label(cell(p.a));
                        ui.label(cell(p.b));
                        ui.end_row();
                    }
                });
        });
    egui::CollapsingHeader::new("both specification sheets")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("compare_sheet")
                .striped(true)
                .show(ui, |ui| {
                    for h in ["item", "A", "B", "B − A"] {
                        ui.label(RichText::new(h).strong());
                    }
                    ui.end_row();
                    let value = |v: Option<f64>, unit: &str| {
                        v.map_or_else(
                            || "—".to_string(),
                            |v| format!("{} {unit}", format_sig(v, 4)),
                        )
                    };
                    for row in &r.sheet {
                        let changed = row.a_verdict != row.b_verdict;
                        let item = RichText::new(&row.item);
                        ui.label(if changed { item.color(ERROR) } else { item });
                        ui.label(format!(
                            "{} {}",
                            row.a_verdict,
                            value(row.a_value, row.unit)
                        ));
                        ui.label(format!(
                            "{} {}",
                            row.b_verdict,
                            value(row.b_value, row.unit)
                        ));
                        ui.label(row.change.map_or_else(
                            || "—".to_string(),
                            |c| format!("{} {}", format_sig(c, 4), row.unit),
                        ));
                        ui.end_row();
                    }
                });
        });
}
