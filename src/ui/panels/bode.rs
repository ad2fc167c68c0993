//! The Bode and time-response views: log-frequency plots with the template bands shaded,
//! failing points marked, pins and the amplitude sweep overlaid.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};
use egui_plot::{
    Corner, GridInput, GridMark, HoverPosition, Legend, MarkerShape, Plot, PlotUi, Points,
};

use crate::analysis::dynamics::bode::BodePoint;
use crate::analysis::dynamics::modes::ServoMode;
use crate::analysis::dynamics::templates::Template;
use crate::export::figure::curves;
use crate::export::figure::model::{Axis, Mark, Series};
use crate::model::closed_loop::ModelKind;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::closed_loop::{ClosedLoopSettings, TimeInputKind};
use crate::ui::figure_plot::{self, Recorder};
use crate::ui::overlays::Compared;
use crate::ui::panels::redundancy::Mode;
use crate::ui::plot_save;
use crate::ui::plots::{Pin, with_ghosts};
use crate::ui::tools::closed_loop::ClosedLoopOutput;
use crate::ui::widgets::{WARNING, color, hover_parts, hover_text, number};
use crate::units::{format_sig, m_to_mm, pa_to_bar};

/// Grid marks at 1…9 × 10^k for an axis in log10 units.
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot's grid spacer takes
fn log_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    #[allow(clippy::cast_possible_truncation)]
    let (d0, d1) = (lo.floor() as i32, hi.ceil() as i32);
    for d in d0..=d1 {
        for k in 1..=9 {
            let v = f64::from(d) + f64::from(k).log10();
            if v >= lo && v <= hi {
                let step_size = match k {
                    1 => 1.0,
                    2 | 5 => 0.3,
                    _ => 0.1,
                };
                marks.push(GridMark {
                    value: v,
                    step_size,
                });
            }
        }
    }
    marks
}

fn hz_label(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let f = 10f64.powf(mark.value);
    let lead = f / 10f64.powf(mark.value.floor());
    if (lead - 1.0).abs() < 1e-6 || (lead - 2.0).abs() < 1e-6 || (lead - 5.0).abs() < 1e-6 {
        format_sig(f, 2)
    } else {
        String::new()
    }
}

pub(crate) fn bode_plot(
    id: &'static str,
    y_label: &'static str,
    unit: &'static str,
    height: f32,
) -> Plot<'static> {
    Plot::new(id)
        .height(height)
        .x_axis_label("frequency [Hz] (log)")
        .y_axis_label(y_label)
        .x_grid_spacer(log_marks)
        .x_axis_formatter(hz_label)
        .legend(Legend::default().position(Corner::LeftBottom))
        .link_cursor(egui::Id::unique("bode-plots"), [true, false])
        .allow_scroll(false)
        .label_formatter(move |pos: &HoverPosition<'_>| {
            Some(hover_text(pos, |p| {
                format!(
                    "f = {} Hz\n{:.2} {unit}",
                    format_sig(10f64.powf(p.x), 3),
                    p.y
                )
            }))
        })
}

/// What the Bode view reads.
pub struct BodeInputs<'a> {
    /// The design's name (legends, the saved figure's title).
    pub name: &'a str,
    /// Finished result of the current design, if any.
    pub output: Option<&'a ClosedLoopOutput>,
    /// Points of the running job.
    pub partial: &'a [Option<BodePoint>],
    /// The template.
    pub template: Option<&'a Template>,
    /// Pins (with their Bode points if they have some).
    pub pins: &'a [Pin],
    /// The compared design, when shown (with its Bode points if it has some).
    pub compared: Option<&'a Compared<'a>>,
    /// A measured frequency response, drawn as points.
    pub measured: Option<&'a crate::analysis::dynamics::measured::MeasuredBode>,
}

/// One Bode pane: its plot id, unit, save name and the value of a point.
type Pane = (
    &'static str,
    &'static str,
    &'static str,
    fn(&BodePoint) -> f64,
);

/// Gain and phase plots, drawn from `export::figure::curves::bode` (the figure `plot`
/// and `review` draw), the points outside the template crossed.
pub fn bode_ui(ui: &mut Ui, inputs: &BodeInputs<'_>, height: f32) {
    let main: Vec<BodePoint> = match inputs.output {
        Some(o) => o.main.points.clone(),
        None => inputs.partial.iter().flatten().copied().collect(),
    };
    let failing = failing_rows(inputs.output);
    let figures = with_ghosts(inputs.pins, inputs.compared, |ghosts| {
        curves::bode(&curves::BodeInputs {
            name: inputs.name,
            points: &main,
            template: inputs.template,
            amplitude_sweep: inputs.output.map_or(&[], |o| o.amplitude_sweep.as_slice()),
            ghosts,
            measured: inputs.measured,
        })
    });
    let each = (height - 8.0) / 2.0;
    let panes: [Pane; 2] = [
        ("bode_gain", "dB", "Bode gain", |p| p.gain_db),
        ("bode_phase", "deg", "Bode phase", |p| p.phase_deg),
    ];
    for ((id, unit, name, value), figure) in panes.into_iter().zip(&figures) {
        let y_label = figure.y.label.clone();
        let shown = bode_plot(id, "", unit, each)
            .y_axis_label(y_label)
            .show(ui, |plot_ui| {
                figure_plot::draw(plot_ui, figure);
                failing_points(plot_ui, &main, &failing, value);
            });
        plot_save::offer(ui, &shown.response, name, figure);
    }
}

/// The rows of the finished result's check (`output`) outside the template.
fn failing_rows(output: Option<&ClosedLoopOutput>) -> Vec<usize> {
    output
        .map(|o| {
            o.main
                .check
                .rows
                .iter()
                .enumerate()
                .filter(|(_, r)| r.pass == Some(false))
                .map(|(k, _)| k)
                .collect()
        })
        .unwrap_or_default()
}

/// The points of the `failing` rows of `main` crossed as outside the template.
fn failing_points(
    plot_ui: &mut PlotUi<'_>,
    main: &[BodePoint],
    failing: &[usize],
    value: fn(&BodePoint) -> f64,
) {
    let bad: Vec<[f64; 2]> = failing
        .iter()
        .filter_map(|&k| main.get(k))
        .map(|p| [p.freq_hz.log10(), value(p)])
        .collect();
    if !bad.is_empty() {
        plot_ui.points(
            Points::new("outside the template", bad)
                .color(color(palette::FAIL))
                .radius(5.0)
                .shape(MarkerShape::Cross),
        );
    }
}

/// What the Bode controls ask about the template.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TemplateAction {
    /// Pick a template file.
    Pick,
    /// Go back to the shipped one.
    Shipped,
    /// Load a measured frequency response.
    PickMeasured,
    /// Take it off the plots.
    ClearMeasured,
    /// Build the template's lower limit from it.
    LowerFromMeasured,
}

/// Bode controls; returns what to do with the template (or the measured response), if
/// anything.
pub fn bode_controls_ui(
    ui: &mut Ui,
    s: &mut ClosedLoopSettings,
    measured: bool,
) -> Option<TemplateAction> {
    let mut pick = None;
    ui.horizontal_wrapped(|ui| {
        number(
            ui,
            "lever amplitude",
            &mut s.amplitude_mm,
            0.01..=10.0,
            0.01,
            " mm",
            3,
        );
        number(
            ui,
            "frequencies from",
            &mut s.freq_min_hz,
            0.01..=100.0,
            0.01,
            " Hz",
            3,
        );
        number(ui, "to", &mut s.freq_max_hz, 0.02..=200.0, 0.1, " Hz", 2);
        let l = ui.label("points");
        ui.add(egui::DragValue::new(&mut s.freq_count).range(2..=101))
            .labelled_by(l.id);
        ui.checkbox(
            &mut s.amplitude_sweep,
            "amplitude sweep (0.1, 0.35, 1, 3 mm)",
        );
        mode_selector(ui, s);
        if ui.button("Template file…").clicked() {
            pick = Some(TemplateAction::Pick);
        }
        if s.template != crate::ui::closed_loop::TemplateChoice::Shipped
            && ui.button("Shipped template").clicked()
        {
            pick = Some(TemplateAction::Shipped);
        }
        if ui.button("Measured Bode CSV…").clicked() {
            pick = Some(TemplateAction::PickMeasured);
        }
        if measured && ui.button("Clear measured").clicked() {
            pick = Some(TemplateAction::ClearMeasured);
        }
        if measured
            && ui
                .button("Lower limit from measured")
                .on_hover_text(
                    "The template in force with its lower limits at the measured gain and phase \
                     (the source study's lower limit is the existing servo's response)",
                )
                .clicked()
        {
            pick = Some(TemplateAction::LowerFromMeasured);
        }
    });
    pick
}

/// Which servo the loop runs: body 1 alone, or a mode of the whole servo (SPEC §15), with
/// the design's closed-loop model.
fn mode_ui(ui: &mut Ui, mode: Option<ServoMode>, model: ModelKind) {
    match mode {
        None => {
            ui.weak("servo: body 1 alone (the valve's own loop, the design's closed-loop model)")
        }
        Some(m) => {
            let loop_of = match model {
                ModelKind::QuasiStatic => "quasi-static loop on the mode's rod speed gain",
                ModelKind::Dynamic => "dynamic loop of the whole servo's rod",
            };
            ui.label(
                RichText::new(format!(
                    "servo: {} (SPEC §15, {loop_of}; the spec sheet keeps body 1 alone)",
                    m.describe()
                ))
                .color(WARNING),
            )
        }
    };
}

/// The verdict line under the Bode plots.
pub fn verdict_ui(ui: &mut Ui, output: Option<&ClosedLoopOutput>, template: Option<&Template>) {
    if let Some(t) = template.filter(|t| t.provisional) {
        ui.label(
            RichText::new(format!(
                "template “{}” is PROVISIONAL (SPEC §9): replace it with the program's own",
                t.name
            ))
            .color(WARNING),
        );
    }
    let Some(o) = output else { return };
    let c = &o.main.check;
    let text = format!(
        "{}: worst gain margin {} dB at {} Hz, worst phase margin {}° at {} Hz; small-amplitude response {:.1} %",
        if c.pass {
            "inside the template"
        } else {
            "OUTSIDE the template"
        },
        c.worst_gain_margin
            .map_or_else(|| "—".into(), |m| format_sig(m.0, 3)),
        c.worst_gain_margin
            .map_or_else(|| "—".into(), |m| format_sig(m.1, 3)),
        c.worst_phase_margin
            .map_or_else(|| "—".into(), |m| format_sig(m.0, 3)),
        c.worst_phase_margin
            .map_or_else(|| "—".into(), |m| format_sig(m.1, 3)),
        o.main.small_amplitude_pct
    );
    ui.label(
        RichText::new(text)
            .color(if c.pass {
                color(palette::PASS)
            } else {
                color(palette::FAIL)
            })
            .strong(),
    );
}

/// The servo-mode selector's entry for the valve's own loop.
const ONE_BODY: &str = "body 1 alone";

/// The servo-mode selector, shared by the Bode and Time response controls: body 1 alone
/// or one of the Redundancy tab's modes.
fn mode_selector(ui: &mut Ui, s: &mut ClosedLoopSettings) {
    egui::ComboBox::new("servo-mode", "servo mode")
        .selected_text(s.mode.map_or(ONE_BODY, Mode::label))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.mode, None, ONE_BODY);
            for (mode, label) in Mode::ALL {
                ui.selectable_value(&mut s.mode, Some(mode), label);
            }
        });
}

/// Time-response controls.
pub fn time_controls_ui(ui: &mut Ui, s: &mut ClosedLoopSettings) {
    ui.horizontal_wrapped(|ui| {
        mode_selector(ui, s);
        ui.selectable_value(&mut s.time_input, TimeInputKind::Step, "step");
        ui.selectable_value(&mut s.time_input, TimeInputKind::Sine, "sine");
        number(
            ui,
            "amplitude at the lever",
            &mut s.time_amplitude_mm,
            0.01..=10.0,
            0.01,
            " mm",
            3,
        );
        if s.time_input == TimeInputKind::Sine {
            number(
                ui,
                "frequency",
                &mut s.time_freq_hz,
                0.01..=100.0,
                0.05,
                " Hz",
                2,
            );
        }
        number(
            ui,
            "duration",
            &mut s.time_duration_s,
            0.01..=60.0,
            0.01,
            " s",
            3,
        );
    });
}

fn time_plot(
    id: &'static str,
    y_label: &'static str,
    unit: &'static str,
    height: f32,
) -> Plot<'static> {
    Plot::new(id)
        .height(height)
        .x_axis_label("time [s]")
        .y_axis_label(y_label)
        .legend(Legend::default().position(Corner::RightBottom))
        .link_cursor(egui::Id::unique("time-plots"), [true, false])
        .link_axis(egui::Id::unique("time-plots"), [true, false])
        .allow_scroll(false)
        .label_formatter(move |pos: &HoverPosition<'_>| {
            let (name, p) = hover_parts(pos);
            Some(format!("{name}\nt = {:.4} s\n{:.4} {unit}", p.x, p.y))
        })
}

/// Lever input, body position, spool opening and (dynamic model) chamber pressures.
pub fn time_ui(ui: &mut Ui, output: Option<&ClosedLoopOutput>, height: f32) {
    let Some(tr) = output.and_then(|o| o.time.as_ref()) else {
        ui.weak("computing the time response…");
        return;
    };
    let s = &tr.samples;
    let pressures = s.first().is_some_and(|x| x.has_pressures);
    let rows = if pressures { 3.0 } else { 2.0 };
    let each = (height - 12.0) / rows;
    let series = |f: fn(&crate::model::closed_loop::LoopState) -> f64| -> Vec<[f64; 2]> {
        s.iter().map(|x| [x.t_s, f(x)]).collect()
    };
    let time = || Axis::linear("time [s]");
    let mut position = Recorder::new(
        "Time response: position",
        time(),
        Axis::linear("position [mm]"),
    );
    let shown = time_plot("time_position", "position [mm]", "mm", each).show(ui, |p| {
        position.add(
            p,
            Series::dashed(
                "lever input x_e",
                palette::REFERENCE,
                series(|x| m_to_mm(x.lever_m)),
            ),
        );
        position.add(
            p,
            Series::line(
                "body position y",
                palette::SPEED,
                series(|x| m_to_mm(x.body_m)),
            ),
        );
    });
    plot_save::offer(ui, &shown.response, "position", &position.figure);
    let mut opening = Recorder::new(
        "Time response: spool opening",
        time(),
        Axis::linear("spool opening X [mm]"),
    );
    let shown = time_plot("time_opening", "spool opening X [mm]", "mm", each).show(ui, |p| {
        opening.add(
            p,
            Series {
                mark: Mark::Line {
                    width: 1.5,
                    dashed: false,
                },
                ..Series::line(
                    "spool opening X",
                    palette::FLOW,
                    series(|x| m_to_mm(x.opening_m)),
                )
            },
        );
    });
    plot_save::offer(ui, &shown.response, "spool opening", &opening.figure);
    if pressures {
        let mut chambers = Recorder::new(
            "Time response: chamber pressures",
            time(),
            Axis::linear("chamber pressure [bar]"),
        );
        let shown =
            time_plot("time_pressure", "chamber pressure [bar]", "bar", each).show(ui, |p| {
                chambers.add(
                    p,
                    Series::line(
                        "P1 (chamber 1)",
                        palette::P1,
                        series(|x| pa_to_bar(x.p1_pa)),
                    ),
                );
                chambers.add(
                    p,
                    Series::line(
                        "P2 (chamber 2)",
                        palette::P2,
                        series(|x| pa_to_bar(x.p2_pa)),
                    ),
                );
            });
        plot_save::offer(ui, &shown.response, "chamber pressures", &chambers.figure);
    }
}

/// The Bode tab: the transferometer's settings (as an intent), its progress, the verdict
/// against the template in force and the diagram with the pins.
#[must_use]
pub fn bode_panel(ui: &mut Ui, store: &Store, tools: &Tools) -> Vec<Command> {
    let mut out = Vec::new();
    let (settings, template_action) = super::edited(&store.settings.closed_loop, |s| {
        bode_controls_ui(ui, s, store.measured_bode.is_some())
    });
    out.extend(settings.map(|s| Command::SetClosedLoop(Box::new(s))));
    match template_action {
        Some(TemplateAction::Pick) => out.push(Command::PickTemplate),
        Some(TemplateAction::Shipped) => out.push(Command::ShippedTemplate),
        Some(TemplateAction::PickMeasured) => out.push(Command::PickMeasuredBode),
        Some(TemplateAction::ClearMeasured) => out.push(Command::ClearMeasuredBode),
        Some(TemplateAction::LowerFromMeasured) => out.push(Command::TemplateLowerFromMeasured),
        None => {}
    }
    let state = &tools.closed_loop;
    let output = state.current();
    mode_ui(
        ui,
        state.wanted_mode(),
        store.design.dynamics_or_default().model,
    );
    let template = Some(store.template());
    let partial = state.partial();
    if state.is_running() {
        let done = partial.iter().filter(|p| p.is_some()).count();
        #[allow(clippy::cast_precision_loss)]
        let fraction = done as f32 / partial.len().max(1) as f32;
        ui.add(egui::ProgressBar::new(fraction).text(format!(
            "transferometer {done}/{} frequencies",
            partial.len()
        )));
    }
    if let Some(m) = &state.message {
        ui.label(RichText::new(m).color(crate::ui::widgets::ERROR));
    }
    verdict_ui(ui, output, template);
    let h = ui.available_height();
    let shown = crate::ui::panels::overlays::shown(store, tools);
    bode_ui(
        ui,
        &BodeInputs {
            name: &store.design.name,
            output,
            partial: &partial,
            template,
            pins: &store.pins,
            compared: shown.compared.as_ref(),
            measured: shown.measured_bode,
        },
        h,
    );
    out
}

/// The Time response tab: its input (as an intent) and the response of the current
/// design.
#[must_use]
pub fn time_panel(ui: &mut Ui, store: &Store, tools: &Tools) -> Vec<Command> {
    let (settings, ()) = super::edited(&store.settings.closed_loop, |s| time_controls_ui(ui, s));
    let output = tools.closed_loop.current();
    mode_ui(
        ui,
        tools.closed_loop.wanted_mode(),
        store.design.dynamics_or_default().model,
    );
    let h = ui.available_height();
    time_ui(ui, output, h);
    settings
        .map(|s| Command::SetClosedLoop(Box::new(s)))
        .into_iter()
        .collect()
}
