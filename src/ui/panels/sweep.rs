//! The Trapezoid sweep tab, the base study (§18.1): the small base swept at constant
//! S_max on a worker (progress, cancel, cancelled when the design it started from
//! changes), each base through the workflow; the two rules' picks with why, the speed-gain
//! family, one criterion against a, the picks' Bodes and the table, whose rows make that
//! base the design (one undoable edit).

use egui::{RichText, Ui};

use super::sweep_plots::{self, Criterion};
use crate::analysis::base_study::{BaseRule, BaseStudy, BaseStudyOptions};
use crate::analysis::statics::sweep::with_small_base;
use crate::design::Design;
use crate::model::closed_loop::ModelKind;
use crate::ui::app::{Command, Store};
use crate::ui::apply::DesignResult;
use crate::ui::plots::PlotInputs;
use crate::ui::tools::Tools;
use crate::ui::widgets::{WARNING, number, run_or_cancel};

pub use crate::ui::tools::sweep::SweepState;

/// The Sweep tab: the study's settings (as an intent), run/cancel, progress, and the
/// store's last study.
#[must_use]
pub fn sweep_panel(
    ui: &mut Ui,
    store: &Store,
    tools: &Tools,
    inputs: &PlotInputs<'_>,
    height: f32,
) -> Vec<Command> {
    let sweep = &tools.sweep;
    let (spec, mut commands) = super::edited(&store.settings.sweep, |spec| {
        settings_ui(ui, spec, sweep, &store.design)
    });
    commands.extend(spec.map(Command::SetSweep));
    if let Some(m) = &sweep.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    match &sweep.last {
        Some((swept, study)) => {
            if swept != &store.design {
                ui.label(
                    RichText::new("study of an earlier design — run again for the current one")
                        .color(WARNING),
                );
            }
            picks_ui(ui, study, inputs);
            let h = (height - 120.0).max(400.0);
            ui.columns(2, |c| {
                sweep_plots::family_ui(
                    &mut c[0],
                    study,
                    inputs.reference,
                    inputs.x_max_mm,
                    h * 0.36,
                );
                criterion_selector_ui(&mut c[1], study, h * 0.36 - 24.0);
            });
            sweep_plots::picks_bode_ui(ui, study, &store.template, h * 0.22);
            commands.extend(table_ui(ui, swept, study));
        }
        None => {
            ui.weak(
                "no study yet: Run sweep takes each base through the workflow on a worker thread",
            );
        }
    }
    commands
}

/// The range, rule, margin and Bode model; edits `spec` in place. Run / Cancel.
fn settings_ui(
    ui: &mut Ui,
    spec: &mut BaseStudyOptions,
    sweep: &SweepState,
    design: &Design,
) -> Vec<Command> {
    let mut commands = Vec::new();
    let idle = sweep.running.is_none();
    if design.slot.chamber2.is_some() {
        ui.label(
            egui::RichText::new(crate::ui::widgets::CHAMBER2_KEPT)
                .color(crate::ui::widgets::WARNING),
        );
    }
    ui.horizontal_wrapped(|ui| {
        ui.label(format!(
            "S_max kept at {:.3} mm² ·",
            design.full_open_area_mm2()
        ));
        ui.add_enabled_ui(idle, |ui| {
            let s = &mut spec.sweep;
            number(
                ui,
                "small base a from",
                &mut s.from_mm,
                0.1..=3.0,
                0.01,
                " mm",
                3,
            );
            number(ui, "to", &mut s.to_mm, 0.1..=3.0, 0.01, " mm", 3);
            let l = ui.label("steps");
            ui.add(egui::DragValue::new(&mut s.steps).range(2..=101))
                .labelled_by(l.id);
            ui.separator();
            egui::ComboBox::new("base_rule", "rule")
                .selected_text(rule_label(spec.rule))
                .show_ui(ui, |ui| {
                    for r in [BaseRule::Control, BaseRule::Mixability] {
                        ui.selectable_value(&mut spec.rule, r, rule_label(r));
                    }
                });
            number(
                ui,
                "|Δv| margin",
                &mut spec.dv_margin_mm_s,
                0.0..=10.0,
                0.1,
                " mm/s",
                1,
            )
            .on_hover_text("the control rule keeps the bases whose worst |Δv| ≤ limit − margin");
            egui::ComboBox::new("base_bode_model", "Bode model")
                .selected_text(spec.bode_model.label())
                .show_ui(ui, |ui| {
                    for m in [ModelKind::QuasiStatic, ModelKind::Dynamic] {
                        ui.selectable_value(&mut spec.bode_model, m, m.label());
                    }
                });
        });
        match run_or_cancel(ui, sweep, "Run sweep", "Cancel sweep", "bases") {
            Some(true) => commands.push(Command::StartSweep),
            Some(false) => commands.push(Command::CancelSweep),
            None => {}
        }
    });
    commands
}

fn rule_label(r: BaseRule) -> &'static str {
    match r {
        BaseRule::Control => "control (the study's)",
        BaseRule::Mixability => "mixability (smallest |Δv|)",
    }
}

/// Both rules' picks with why, the asked-for rule first and strong.
fn picks_ui(ui: &mut Ui, study: &BaseStudy, inputs: &PlotInputs<'_>) {
    ui.label(format!(
        "against {} — {}",
        inputs.reference.name,
        inputs.reference.kind.label()
    ));
    let rules = match study.rule {
        BaseRule::Control => [BaseRule::Control, BaseRule::Mixability],
        BaseRule::Mixability => [BaseRule::Mixability, BaseRule::Control],
    };
    for (k, rule) in rules.into_iter().enumerate() {
        let pick = match rule {
            BaseRule::Control => &study.control,
            BaseRule::Mixability => &study.mixability,
        };
        let text = RichText::new(format!("{} rule: {}", rule.key(), pick.why));
        ui.label(if k == 0 { text.strong() } else { text.weak() });
    }
}

/// The criterion selector (kept in the window's memory) and its plot.
fn criterion_selector_ui(ui: &mut Ui, study: &BaseStudy, height: f32) {
    let id = egui::Id::unique("base_study_criterion");
    let mut criterion: Criterion = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    egui::ComboBox::new("base_criterion", "criterion")
        .selected_text(criterion.label())
        .width(300.0)
        .show_ui(ui, |ui| {
            for c in Criterion::ALL {
                ui.selectable_value(&mut criterion, c, c.label());
            }
        });
    ui.data_mut(|d| d.insert_temp(id, criterion));
    sweep_plots::criterion_ui(ui, study, criterion, height);
}

/// The table, one row per base; a row's button makes that base the design.
fn table_ui(ui: &mut Ui, swept: &Design, study: &BaseStudy) -> Vec<Command> {
    let mut commands = Vec::new();
    let opt = |v: Option<f64>, d: usize| v.map_or("—".to_string(), |v| format!("{v:.d$}"));
    egui::ScrollArea::both()
        .id_salt("base_table")
        .auto_shrink([false, true])
        .show(ui, |ui| {
            egui::Grid::new("base_study_table")
                .striped(true)
                .spacing([12.0, 2.0])
                .show(ui, |ui| {
                    for h in [
                        "small base",
                        "b [mm]",
                        "worst |Δv| [mm/s]",
                        "at [%]",
                        "v 5 % [mm/s]",
                        "v 10 % [mm/s]",
                        "v 20 % [mm/s]",
                        "slope 10 % [(mm/s)/%]",
                        "linearity [%]",
                        "GM [dB]",
                        "PM [deg]",
                        "small amp. [%]",
                        "templates",
                        "sheet pass/fail",
                        "pick",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for (k, r) in study.rows.iter().enumerate() {
                        let use_it = ui
                            .button(format!("use a = {:.3} mm", r.small_base_mm))
                            .on_hover_text("make this base the design (one undoable edit)");
                        if use_it.clicked()
                            && let Ok((d, _)) = with_small_base(swept, r.small_base_mm)
                        {
                            commands.push(Command::ApplyResult(Box::new(DesignResult::new(
                                "base study",
                                swept,
                                &d,
                            ))));
                        }
                        let check = r.closed_loop.as_ref().map(|c| &c.check);
                        let (pass, fail) = r.pass_fail();
                        for cell in [
                            format!("{:.3}", r.large_base_mm),
                            format!("{:.2}", r.worst_dv_mm_s),
                            format!("{:.1}", r.worst_dv_opening_pct),
                            format!("{:.2}", r.small_openings[0].slower_mm_s()),
                            format!("{:.2}", r.small_openings[1].slower_mm_s()),
                            format!("{:.2}", r.small_openings[2].slower_mm_s()),
                            format!("{:.3}", r.small_openings[1].extension_slope_mm_s_per_pct),
                            format!("{:.2}", r.linearity_pct),
                            opt(check.and_then(|c| c.worst_gain_margin).map(|g| g.0), 2),
                            opt(check.and_then(|c| c.worst_phase_margin).map(|p| p.0), 1),
                            opt(r.closed_loop.as_ref().map(|c| c.small_amplitude_pct), 1),
                            match r.inside_templates() {
                                Some(true) => "inside".into(),
                                Some(false) => "OUTSIDE".into(),
                                None => "—".into(),
                            },
                            format!("{pass} / {fail}"),
                            [
                                (study.control.row == Some(k)).then_some("control"),
                                (study.mixability.row == Some(k)).then_some("mixability"),
                            ]
                            .into_iter()
                            .flatten()
                            .collect::<Vec<_>>()
                            .join(" + "),
                        ] {
                            ui.label(cell);
                        }
                        ui.end_row();
                    }
                });
        });
    commands
}
