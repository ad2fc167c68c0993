//! The trapezoid sweep tab: the small base swept at constant S_max on a worker (progress,
//! cancel, cancelled when the design it started from changes), the family of speed-gain
//! curves and the summary plots.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};

use crate::analysis::statics::sweep::SweepSpec;
use crate::design::Design;
use crate::ui::app::{Command, Store};
use crate::ui::plots::{self, PlotInputs};
use crate::ui::widgets::{WARNING, number, run_or_cancel};

pub use crate::ui::tools::sweep::SweepState;

/// The Sweep tab: the range (as an intent), run/cancel, progress, the family and the
/// summary plots of the store's last sweep.
#[must_use]
pub fn sweep_panel(
    ui: &mut Ui,
    store: &Store,
    tools: &Tools,
    inputs: &PlotInputs<'_>,
    height: f32,
) -> Vec<Command> {
    let (spec, mut commands) = super::edited(&store.settings.sweep, |spec| {
        sweep_view(ui, spec, &tools.sweep, &store.design, inputs, height)
    });
    commands.extend(spec.map(Command::SetSweep));
    commands
}

/// The sweep view; edits `spec` in place.
fn sweep_view(
    ui: &mut Ui,
    spec: &mut SweepSpec,
    sweep: &SweepState,
    design: &Design,
    inputs: &PlotInputs<'_>,
    height: f32,
) -> Vec<Command> {
    let mut commands = Vec::new();
    let idle = sweep.running.is_none();
    if design.slot.chamber2.is_some() {
        ui.label(
            egui::RichText::new(crate::ui::widgets::CHAMBER2_KEPT)
                .color(crate::ui::widgets::WARNING),
        );
    }
    ui.horizontal(|ui| {
        ui.add_enabled_ui(idle, |ui| {
            number(
                ui,
                "small base a from",
                &mut spec.from_mm,
                0.1..=3.0,
                0.01,
                " mm",
                3,
            );
            number(ui, "to", &mut spec.to_mm, 0.1..=3.0, 0.01, " mm", 3);
            let l = ui.label("steps");
            ui.add(egui::DragValue::new(&mut spec.steps).range(2..=101))
                .labelled_by(l.id);
        });
        ui.label(format!(
            "S_max kept at {:.3} mm²",
            design.full_open_area_mm2()
        ));
        match run_or_cancel(ui, sweep, "Run sweep", "Cancel sweep", "values") {
            Some(true) => commands.push(Command::StartSweep),
            Some(false) => commands.push(Command::CancelSweep),
            None => {}
        }
    });
    if let Some(m) = &sweep.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    match &sweep.last {
        Some((swept, result)) => {
            if swept != design {
                ui.label(
                    RichText::new("sweep of an earlier design — run again for the current one")
                        .color(WARNING),
                );
            }
            if let Some(best) = result.best.map(|k| &result.points[k]) {
                ui.label(RichText::new(format!(
                    "best a = {:.3} mm (b = {:.3} mm): worst |Δv| = {:.2} mm/s at {:.1} %, no-load speeds {:.1} / {:.1} mm/s",
                    best.small_base_mm,
                    best.large_base_mm,
                    crate::units::m_s_to_mm_s(best.max_abs_dv_m_s),
                    best.at_opening_pct,
                    crate::units::m_s_to_mm_s(best.no_load_speed_extension_m_s),
                    crate::units::m_s_to_mm_s(best.no_load_speed_retraction_m_s),
                )).strong());
            }
            let h = ((height - 80.0) * 0.6).max(160.0);
            plots::sweep_family_ui(ui, result, inputs.reference, inputs.x_max_mm, h);
            plots::sweep_summary_ui(
                ui,
                result,
                inputs.spec,
                ((height - 80.0) * 0.4 - 10.0).max(120.0),
            );
        }
        None => {
            ui.weak("no sweep yet: Run sweep computes the speed-gain family on a worker thread");
        }
    }
    commands
}
