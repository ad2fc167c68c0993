//! The Reachable domain tab (SPEC §15, E17; the source study's Figure 20): the rod's
//! amplitude–frequency domain on log–log axes — the stroke, speed and acceleration
//! limits, the low-amplitude limit, the hydraulic natural frequency — with the Bode test
//! amplitudes and the small-amplitude test as points inside or outside, and the boundary
//! the dynamic model finds (on a worker: progress, cancel, cancelled when the design
//! changes).

use crate::ui::tools::Tools;
use egui::{RichText, Ui};
use egui_plot::{
    Corner, HoverPosition, Legend, Line, LineStyle, MarkerShape, Plot, PlotUi, Points, VLine,
};

use crate::analysis::dynamics::bode::SWEEP_AMPLITUDES_M;
use crate::analysis::dynamics::closed_loop::{SMALL_AMPLITUDE_FREQ_HZ, SMALL_AMPLITUDE_PP_M};
use crate::analysis::dynamics::reachable::{BoundaryPoint, Reachable};
use crate::design::Design;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::closed_loop::ClosedLoopSettings;
pub use crate::ui::reachable_view::ReachableView;
pub use crate::ui::tools::reachable::{BoundaryState, boundary_freqs_hz};
use crate::ui::widgets::{WARNING, color, hover_text, run_or_cancel};
use crate::units::format_sig;

fn log_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    format_sig(10f64.powf(mark.value), 2)
}

/// The Reachable domain tab.
#[must_use]
pub fn reachable_panel(ui: &mut Ui, store: &Store, tools: &Tools, height: f32) -> Vec<Command> {
    let mut commands = Vec::new();
    let results = store.results.as_ref();
    let Some(view) = results
        .and_then(|r| r.current_reachable())
        .or_else(|| results.and_then(|r| r.reachable.as_ref()).map(|(_, v)| v))
    else {
        match &store.reachable_message {
            Some(e) => {
                ui.label(RichText::new(e).color(crate::ui::widgets::ERROR));
            }
            None => {
                ui.weak("the reachable domain is computed with the redundancy stage: not yet");
            }
        }
        return commands;
    };
    let r = &view.reachable;
    let design = &store.design;
    ui.label(format!(
        "Rod amplitude against frequency (SPEC §15, E17): both bodies on the rod, δ = {} µm, load {} N",
        format_sig(design.desync_um(), 3),
        format_sig(design.jack.load_n, 4)
    ));
    limits_ui(ui, r);
    let boundary = &tools.boundary;
    boundary_ui(ui, boundary, design, &mut commands);
    let found = boundary.last.as_ref().map(|(_, points)| points.as_slice());
    let (inside, outside) = bode_test_points(&store.settings.closed_loop, r);
    domain_plot_ui(
        ui,
        view,
        found,
        (inside, outside),
        (height - 90.0).max(200.0),
    );
    commands
}

/// The domain's limits in one wrapped line: the stroke, the speed and acceleration
/// limits, the low-amplitude limit and the hydraulic natural frequency.
fn limits_ui(ui: &mut Ui, r: &Reachable) {
    ui.horizontal_wrapped(|ui| {
        ui.label(format!(
            "stroke L = {} mm",
            format_sig(1e3 * r.position_limit_m, 4)
        ));
        ui.separator();
        ui.label(format!(
            "speed limit v_lim = {} mm/s",
            format_sig(1e3 * r.speed_limit_m_s, 4)
        ));
        ui.separator();
        ui.label(format!(
            "acceleration limit a_lim = {} m/s²",
            format_sig(r.acceleration_limit_m_s2, 4)
        ));
        ui.separator();
        ui.label(format!(
            "low-amplitude limit A_min = {} mm",
            format_sig(1e3 * r.low_amplitude_limit_m, 3)
        ));
        ui.separator();
        ui.label(format!(
            "natural frequency f_h = {} Hz",
            format_sig(r.natural_frequency_hz, 4)
        ));
    });
}

/// The dynamic boundary's Find/Cancel button (into `commands`), its message and the
/// last boundary's line, flagged when it was found for an earlier design.
fn boundary_ui(
    ui: &mut Ui,
    boundary: &BoundaryState,
    design: &Design,
    commands: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        let clicked = run_or_cancel(
            ui,
            boundary,
            "Find the dynamic boundary",
            "Cancel boundary search",
            "frequencies",
        );
        match clicked {
            Some(true) => commands.push(Command::StartBoundary),
            Some(false) => commands.push(Command::CancelBoundary),
            None => {}
        }
    });
    if let Some(m) = &boundary.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    if let Some((searched, points)) = boundary.last.as_ref() {
        let text = format!(
            "dynamic boundary at {} frequencies: the rod amplitude where the response falls 3 dB below its 1 mm one",
            points.len()
        );
        if searched == design {
            ui.label(text);
        } else {
            ui.label(
                RichText::new(format!("{text} — of an earlier design: find it again"))
                    .color(WARNING),
            );
        }
    }
}

/// The Bode test's lever amplitudes at its frequencies as log–log points `[log10 Hz,
/// log10 mm]`, split into those inside the domain `r` and those outside.
fn bode_test_points(
    settings: &ClosedLoopSettings,
    r: &Reachable,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut amplitudes_m = vec![settings.amplitude_mm * 1e-3];
    if settings.amplitude_sweep {
        amplitudes_m.extend(SWEEP_AMPLITUDES_M);
    }
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    for f in settings.freqs_hz() {
        for &a in &amplitudes_m {
            let p = [f.log10(), (1e3 * a).log10()];
            if r.contains(f, a) {
                inside.push(p);
            } else {
                outside.push(p);
            }
        }
    }
    (inside, outside)
}

/// The log–log domain plot, `height_pt` points high: the limits, the reachable
/// domain, the dynamic boundary `found` (if searched) and the Bode test points
/// `(inside, outside)` with the small-amplitude test.
fn domain_plot_ui(
    ui: &mut Ui,
    view: &ReachableView,
    found: Option<&[BoundaryPoint]>,
    (inside, outside): (Vec<[f64; 2]>, Vec<[f64; 2]>),
    height_pt: f32,
) {
    let r = &view.reachable;
    Plot::new("reachable")
        .height(height_pt)
        .x_axis_label("frequency [Hz] (log)")
        .y_axis_label("rod amplitude [mm] (log)")
        .x_axis_formatter(log_label)
        .y_axis_formatter(log_label)
        .legend(Legend::default().position(Corner::RightTop))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            Some(hover_text(pos, |p| {
                format!(
                    "f = {} Hz\nA = {} mm",
                    format_sig(10f64.powf(p.x), 3),
                    format_sig(10f64.powf(p.y), 3)
                )
            }))
        })
        .show(ui, |plot_ui| {
            limit_lines(plot_ui, view);
            if let Some(points) = found {
                boundary_lines(plot_ui, points);
            }
            test_points(plot_ui, r, inside, outside);
        });
}

/// The domain's limits (faint, dashed), the reachable domain's upper limit and the
/// hydraulic natural frequency (when within 1 kHz).
fn limit_lines(plot_ui: &mut PlotUi<'_>, view: &ReachableView) {
    let r = &view.reachable;
    let faint = |c: [u8; 3]| color(c).gamma_multiply(0.6);
    plot_ui.line(
        Line::new("stroke limit L", view.stroke.clone())
            .color(faint(palette::REFERENCE))
            .style(LineStyle::dashed_loose()),
    );
    plot_ui.line(
        Line::new("speed limit v_lim/(2πf)", view.speed.clone())
            .color(faint(palette::SPEED))
            .style(LineStyle::dashed_loose()),
    );
    plot_ui.line(
        Line::new("acceleration limit a_lim/(2πf)²", view.acceleration.clone())
            .color(faint(palette::DP))
            .style(LineStyle::dashed_loose()),
    );
    plot_ui.line(
        Line::new("low-amplitude limit A_min", view.low.clone())
            .color(faint(palette::LEAKAGE))
            .style(LineStyle::dashed_loose()),
    );
    plot_ui.line(
        Line::new("reachable (least upper limit)", view.max.clone())
            .color(color(palette::SPEED))
            .width(2.0),
    );
    if r.natural_frequency_hz <= 1000.0 {
        plot_ui.vline(
            VLine::new(
                "hydraulic natural frequency f_h",
                r.natural_frequency_hz.log10(),
            )
            .color(color(palette::FAIL)),
        );
    }
}

/// The dynamic boundary (−3 dB) the model found, as a line through its points.
fn boundary_lines(plot_ui: &mut PlotUi<'_>, points: &[BoundaryPoint]) {
    let line: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [p.freq_hz.log10(), (1e3 * p.amplitude_m).log10()])
        .collect();
    plot_ui.line(
        Line::new("dynamic boundary (−3 dB)", line.clone())
            .color(color(palette::PASS))
            .width(1.5),
    );
    plot_ui.points(
        Points::new("dynamic boundary (−3 dB)", line)
            .color(color(palette::PASS))
            .radius(3.0),
    );
}

/// The Bode test points `inside` and `outside` the domain `r`, and the small-amplitude
/// test's point, green inside, red outside.
fn test_points(
    plot_ui: &mut PlotUi<'_>,
    r: &Reachable,
    inside: Vec<[f64; 2]>,
    outside: Vec<[f64; 2]>,
) {
    let small = [
        SMALL_AMPLITUDE_FREQ_HZ.log10(),
        (1e3 * SMALL_AMPLITUDE_PP_M / 2.0).log10(),
    ];
    let small_inside = r.contains(SMALL_AMPLITUDE_FREQ_HZ, SMALL_AMPLITUDE_PP_M / 2.0);
    if !inside.is_empty() {
        plot_ui.points(
            Points::new("Bode test points, inside", inside)
                .color(color(palette::PASS))
                .shape(MarkerShape::Diamond)
                .radius(3.5),
        );
    }
    if !outside.is_empty() {
        plot_ui.points(
            Points::new("Bode test points, outside", outside)
                .color(color(palette::FAIL))
                .shape(MarkerShape::Cross)
                .radius(4.5),
        );
    }
    plot_ui.points(
        Points::new(
            if small_inside {
                "small-amplitude test (0.35 mm p-p, 1 Hz), inside"
            } else {
                "small-amplitude test (0.35 mm p-p, 1 Hz), outside"
            },
            vec![small],
        )
        .color(color(if small_inside {
            palette::PASS
        } else {
            palette::FAIL
        }))
        .shape(MarkerShape::Square)
        .radius(5.0),
    );
}
