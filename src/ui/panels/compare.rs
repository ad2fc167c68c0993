//! The Compare tab (SPEC §17), a design review: the current design against a pin, a
//! preset, a file or its own adapted valve, both through the one workflow on a worker;
//! the figures side by side with B − A, the speed gains overlaid with their difference,
//! the parameters that differ and both spec sheets item by item. The view is built on the
//! worker once; the tab only draws it.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};
use egui_plot::{Legend, Plot};

use crate::export::compare::CompareReport;
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::Axis;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::figure_plot::{Recorder, line_of_width, show_recorded};
use crate::ui::widgets::{ERROR, run_or_cancel};
use crate::units::format_sig;

pub use crate::ui::tools::compare::{CompareInputs, CompareState, CompareView, CompareWith};

/// The tab.
pub fn compare_panel(ui: &mut Ui, store: &Store, tools: &Tools, height: f32) -> Vec<Command> {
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
    let tool = &tools.compare;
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
    figures_ui(ui, r);
    speed_plots_ui(ui, view, (height * 0.35).max(160.0));
    parameters_ui(ui, r);
    sheets_ui(ui, r);
}

/// The figures side by side: A, B and B − A, and each sheet's items passing.
fn figures_ui(ui: &mut Ui, r: &CompareReport) {
    egui::Grid::new("compare_figures")
        .striped(true)
        .show(ui, |ui| {
            for h in ["", "A", "B", "B − A"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            let (a, b) = (&r.a, &r.b);
            figure_row(
                ui,
                "no-load speed, extension",
                Some(a.no_load_speed_mm_s.extension),
                Some(b.no_load_speed_mm_s.extension),
                "mm/s",
                2,
            );
            figure_row(
                ui,
                "no-load speed, retraction",
                Some(a.no_load_speed_mm_s.retraction),
                Some(b.no_load_speed_mm_s.retraction),
                "mm/s",
                2,
            );
            figure_row(
                ui,
                "|v_ext| − |v_ret| (symmetry)",
                Some(a.speed_symmetry_mm_s),
                Some(b.speed_symmetry_mm_s),
                "mm/s",
                2,
            );
            figure_row(
                ui,
                "rest force at null",
                Some(a.rest_force_at_null_n),
                Some(b.rest_force_at_null_n),
                "N",
                1,
            );
            figure_row(
                ui,
                "zero-force opening",
                a.zero_force_opening_um,
                b.zero_force_opening_um,
                "µm",
                3,
            );
            figure_row(
                ui,
                "max internal leakage",
                Some(a.max_leakage_l_min),
                Some(b.max_leakage_l_min),
                "L/min",
                5,
            );
            figure_row(
                ui,
                "seized-spool consumption",
                Some(a.seized_consumption_l_min),
                Some(b.seized_consumption_l_min),
                "L/min",
                3,
            );
            #[allow(clippy::cast_precision_loss)]
            figure_row(
                ui,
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
}

/// One figure's row: its `label`, A's and B's values in `unit` with `digits`
/// decimals, and B − A (a dash where a value is missing or not finite).
fn figure_row(ui: &mut Ui, label: &str, a: Option<f64>, b: Option<f64>, unit: &str, digits: usize) {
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
}

/// The speed gains of A and B overlaid, and their difference B − A beside them, both
/// `plot_height_pt` points high.
fn speed_plots_ui(ui: &mut Ui, view: &CompareView, plot_height_pt: f32) {
    let r = &view.report;
    ui.columns(2, |cols| {
        let plot = Plot::new("compare_speeds")
            .height(plot_height_pt)
            .legend(Legend::default())
            .x_axis_label(OPENING_AXIS)
            .y_axis_label("jack speed v [mm/s]");
        let recorder = Recorder::new(
            format!("Speed gain: A {} and B {}", r.a.design, r.b.design),
            Axis::linear(OPENING_AXIS),
            Axis::linear("jack speed v [mm/s]"),
        );
        show_recorded(&mut cols[0], plot, recorder, "A and B", |p, rec| {
            rec.add(
                p,
                line_of_width(
                    format!("A: {}", r.a.design),
                    palette::REFERENCE,
                    view.speeds[0].clone(),
                    1.5,
                ),
            );
            rec.add(
                p,
                line_of_width(
                    format!("B: {}", r.b.design),
                    palette::SPEED,
                    view.speeds[1].clone(),
                    1.5,
                ),
            );
        });
        let plot = Plot::new("compare_speed_difference")
            .height(plot_height_pt)
            .legend(Legend::default())
            .x_axis_label(OPENING_AXIS)
            .y_axis_label("B − A [mm/s]");
        let recorder = Recorder::new(
            format!("Speed gain B − A: {} − {}", r.b.design, r.a.design),
            Axis::linear(OPENING_AXIS),
            Axis::linear("B − A [mm/s]"),
        );
        show_recorded(&mut cols[1], plot, recorder, "B − A", |p, rec| {
            rec.add(
                p,
                line_of_width(
                    "speed gain B − A",
                    palette::DP,
                    view.speed_difference.clone(),
                    1.5,
                ),
            );
        });
    });
}

/// The parameters that differ (file keys and units), A beside B.
fn parameters_ui(ui: &mut Ui, r: &CompareReport) {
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
}

/// Both specification sheets item by item: each side's verdict and value, and the
/// change B − A; an item whose verdict changed is red.
fn sheets_ui(ui: &mut Ui, r: &CompareReport) {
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
