//! The Stability tab (SPEC §15, the source study's stability tests): the matrix of
//! dynamic-model runs of the design's `[stability]` (each case under each anchorage,
//! mass and load) on a worker (progress, cancel, cancelled when the design changes),
//! the table of verdicts, and the time trace of the run clicked.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};
use egui_plot::{Corner, HoverPosition, Legend, Plot};

use crate::analysis::dynamics::stability::{CaseRun, StabilityMatrix, Verdict, run_count};
use crate::design::{CaseInput, Design, DynamicsSection, StabilitySection, StrokeEnd, ranges};
use crate::export::figure::model::Axis;
use crate::export::stability::verdict_detail;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::figure_plot::{Recorder, line_of_width, show_recorded};
use crate::ui::widgets::{WARNING, color, hover_text, number, run_or_cancel};
use crate::units::format_sig;

pub use crate::ui::tools::stability::{StabilityState, StabilityView};

fn case_text(input: &CaseInput) -> String {
    match *input {
        CaseInput::Step {
            amplitude_mm,
            rise_s,
        } => format!(
            "step {} mm in {} s",
            format_sig(amplitude_mm, 3),
            format_sig(rise_s, 3)
        ),
        CaseInput::Sine {
            amplitude_mm,
            freq_hz,
            cycles,
        } => format!(
            "sine ±{} mm at {} Hz, {cycles} periods",
            format_sig(amplitude_mm, 3),
            format_sig(freq_hz, 3)
        ),
        CaseInput::Stop { end, beyond_mm } => format!(
            "onto the {} stop, {} mm past it",
            match end {
                StrokeEnd::Extension => "extension",
                StrokeEnd::Retraction => "retraction",
            },
            format_sig(beyond_mm, 3)
        ),
    }
}

fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format_sig(*v, 3))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The Stability tab.
#[must_use]
pub fn stability_panel(ui: &mut Ui, store: &Store, tools: &Tools, height: f32) -> Vec<Command> {
    let mut commands = Vec::new();
    let design = &store.design;
    let section = design.stability_or_default();
    let dynamics = design.dynamics_or_default();
    ui.label(
        "Stability matrix (SPEC §15): the dynamic model of the whole servo (both bodies on the rod, the design's δ) under each case of the design's [stability] \
         with each anchorage, mass and load. A run settles (within 2 % of its move), holds a limit cycle \
         (above 1 µm, sustained over 10 periods) or creeps (no oscillation, still moving at the end).",
    );
    settings_ui(ui, design, (&section, &dynamics), &mut commands);
    matrix_ui(ui, &section, &dynamics);
    let tool = &tools.stability;
    ui.horizontal(|ui| {
        let clicked = run_or_cancel(
            ui,
            tool,
            "Run the stability matrix",
            "Cancel stability matrix",
            "runs",
        );
        match clicked {
            Some(true) => commands.push(Command::StartStability),
            Some(false) => commands.push(Command::CancelStability),
            None => {}
        }
    });
    if let Some(m) = &tool.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    let Some((ran, view)) = tool.last.as_ref() else {
        ui.weak("not run yet for this design: about 2.5 s on two cores");
        return commands;
    };
    let m = &view.matrix;
    verdicts_summary_ui(ui, m, ran == design);
    let selected = tools.stability_run.min(m.runs.len().saturating_sub(1));
    runs_table_ui(ui, m, selected, (height * 0.4).max(160.0), &mut commands);
    if let Some((lines, input_end)) = view.traces.get(selected) {
        trace_ui(ui, &m.runs[selected], selected, lines, *input_end);
    }
    commands
}

/// The settings the matrix runs with: the nominal anchorage (or back to rigid) and
/// the watch after the input; each change is a new design in `commands`.
fn settings_ui(
    ui: &mut Ui,
    design: &Design,
    (section, dynamics): (&StabilitySection, &DynamicsSection),
    commands: &mut Vec<Command>,
) {
    ui.horizontal_wrapped(|ui| {
        let mut k = dynamics
            .anchorage_stiffness_n_per_mm
            .unwrap_or(crate::design::DEFAULT_ANCHORAGE_N_PER_MM);
        if number(
            ui,
            "nominal anchorage k_a",
            &mut k,
            ranges::ANCHORAGE_N_PER_MM.min..=ranges::ANCHORAGE_N_PER_MM.max,
            1000.0,
            " N/mm",
            0,
        )
        .changed()
        {
            let mut d = design.clone();
            let mut dy = dynamics.clone();
            dy.anchorage_stiffness_n_per_mm = Some(k);
            d.dynamics = Some(dy);
            commands.push(Command::SetDesign(Box::new(d)));
        }
        if dynamics.anchorage_stiffness_n_per_mm.is_some() {
            ui.weak("(the dynamic Bode and time response take it too)");
            if ui.button("Rigid anchorage").clicked() {
                let mut d = design.clone();
                let mut dy = dynamics.clone();
                dy.anchorage_stiffness_n_per_mm = None;
                d.dynamics = Some(dy);
                commands.push(Command::SetDesign(Box::new(d)));
            }
        } else {
            ui.weak("(SPEC default; the Bode keeps a rigid anchorage)");
        }
        ui.separator();
        let mut hold = section.hold_s;
        if number(
            ui,
            "watch after the input",
            &mut hold,
            ranges::STABILITY_HOLD_S.min..=ranges::STABILITY_HOLD_S.max,
            0.05,
            " s",
            2,
        )
        .changed()
        {
            let mut d = design.clone();
            let mut st = section.clone();
            st.hold_s = hold;
            d.stability = Some(st);
            commands.push(Command::SetDesign(Box::new(d)));
        }
    });
}

/// What the matrix runs: its factors, its run count and its cases (folded).
fn matrix_ui(ui: &mut Ui, section: &StabilitySection, dynamics: &DynamicsSection) {
    ui.label(format!(
        "anchorage × {} · mass × {} (of {} kg) · load × {} of the servo's reversibility load · {} cases: {} runs",
        list(&section.anchorage_factors),
        list(&section.mass_factors),
        format_sig(dynamics.mass_kg, 4),
        list(&section.load_fractions),
        section.cases.len(),
        run_count(section)
    ));
    egui::CollapsingHeader::new("Cases (the design file's [[stability.cases]])")
        .default_open(false)
        .show(ui, |ui| {
            for c in &section.cases {
                ui.label(format!("{}: {}", c.name, case_text(&c.input)));
            }
        });
}

/// The last matrix's one line: runs and limit cycles, green when none cycles,
/// flagged when it was run on an earlier design (`current` false).
fn verdicts_summary_ui(ui: &mut Ui, m: &StabilityMatrix, current: bool) {
    let cycles = m.limit_cycles();
    let summary = format!(
        "{} runs: {} limit cycle(s) · nominal anchorage {} N/mm · load base {} N",
        m.runs.len(),
        cycles,
        format_sig(1e-3 * m.nominal_anchorage_n_m, 4),
        format_sig(m.reversibility_load_n, 4)
    );
    let tint = if cycles == 0 {
        color(palette::PASS)
    } else {
        color(palette::FAIL)
    };
    if current {
        ui.label(RichText::new(summary).color(tint));
    } else {
        ui.label(
            RichText::new(format!("{summary} — of an earlier design: run it again")).color(WARNING),
        );
    }
}

/// The table of runs in `max_height_pt` points (scrolled): each run's condition,
/// verdict and figures; clicking a run selects it (`commands`).
fn runs_table_ui(
    ui: &mut Ui,
    m: &StabilityMatrix,
    selected: usize,
    max_height_pt: f32,
    commands: &mut Vec<Command>,
) {
    egui::ScrollArea::both()
        .max_height(max_height_pt)
        .auto_shrink([false, true])
        .show(ui, |ui| {
            egui::Grid::new("stability-table")
                .striped(true)
                .num_columns(7)
                .show(ui, |ui| {
                    for h in [
                        "run",
                        "case",
                        "anchorage [N/mm]",
                        "mass [kg]",
                        "load [N]",
                        "verdict",
                        "figures",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for (k, r) in m.runs.iter().enumerate() {
                        if ui
                            .selectable_label(k == selected, format!("{}", k + 1))
                            .clicked()
                        {
                            commands.push(Command::SelectStabilityRun(k));
                        }
                        if ui.selectable_label(k == selected, &r.name).clicked() {
                            commands.push(Command::SelectStabilityRun(k));
                        }
                        let c = &r.condition;
                        ui.label(format_sig(1e-3 * c.anchorage_n_m, 4));
                        ui.label(format_sig(c.mass_kg, 4));
                        ui.label(format_sig(c.load_n, 4));
                        let verdict_color = match r.verdict {
                            Verdict::LimitCycle { .. } => color(palette::FAIL),
                            Verdict::Settles { .. } => color(palette::PASS),
                            Verdict::Creeps { .. } => WARNING,
                        };
                        ui.label(RichText::new(r.verdict.label()).color(verdict_color));
                        ui.label(verdict_detail(&r.verdict));
                        ui.end_row();
                    }
                });
        });
}

/// The selected run (number `selected`, from 0): its line and its lever and rod
/// traces `lines` `[t s, mm]`, with where the input stops (`input_end_s`).
fn trace_ui(
    ui: &mut Ui,
    run: &CaseRun,
    selected: usize,
    lines: &[Vec<[f64; 2]>; 2],
    input_end_s: f64,
) {
    ui.label(format!(
        "run {}: {} — anchorage {} N/mm, mass {} kg, load {} N: {} {}",
        selected + 1,
        run.name,
        format_sig(1e-3 * run.condition.anchorage_n_m, 4),
        format_sig(run.condition.mass_kg, 4),
        format_sig(run.condition.load_n, 4),
        run.verdict.label(),
        verdict_detail(&run.verdict)
    ));
    let plot = Plot::new("stability-trace")
        .height(ui.available_height().max(160.0))
        .x_axis_label("time [s]")
        .y_axis_label("position [mm]")
        .legend(Legend::default().position(Corner::RightBottom))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            Some(hover_text(pos, |p| {
                format!("t = {:.4} s\n{:.4} mm", p.x, p.y)
            }))
        });
    let recorder = Recorder::new(
        format!("Stability run {}: {}", selected + 1, run.name),
        Axis::linear("time [s]"),
        Axis::linear("position [mm]"),
    );
    show_recorded(ui, plot, recorder, "stability trace", |plot_ui, rec| {
        rec.add(
            plot_ui,
            line_of_width("lever input x_e", palette::REFERENCE, lines[0].clone(), 1.0),
        );
        rec.add(
            plot_ui,
            line_of_width("rod position y", palette::SPEED, lines[1].clone(), 1.5),
        );
        if input_end_s.is_finite() {
            rec.vline(
                plot_ui,
                "input stops: the watch begins",
                palette::SPEC,
                input_end_s,
            );
        }
    });
}
