//! The Reachable domain tab (SPEC §15, E17; the source study's Figure 20): the rod's
//! amplitude–frequency domain on log–log axes — the stroke, speed and acceleration
//! limits, the low-amplitude limit, the hydraulic natural frequency — with the Bode test
//! amplitudes and the small-amplitude test as points inside or outside, and the boundary
//! the dynamic model finds (on a worker: progress, cancel, cancelled when the design
//! changes).

use crate::ui::tools::Tools;
use egui::{RichText, Ui};
use egui_plot::{Corner, HoverPosition, Legend, Plot};

use crate::analysis::dynamics::bode::SWEEP_AMPLITUDES_M;
use crate::analysis::dynamics::reachable::{BoundaryPoint, Reachable};
use crate::design::Design;
use crate::export::figure::curves::{reachable, reachable_test_points};
use crate::ui::app::{Command, Store};
use crate::ui::closed_loop::ClosedLoopSettings;
use crate::ui::figure_plot;
use crate::ui::plot_save;
pub use crate::ui::reachable_view::ReachableView;
pub use crate::ui::tools::reachable::{BoundaryState, boundary_freqs_hz};
use crate::ui::widgets::{WARNING, hover_text, run_or_cancel};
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
        (&design.name, view),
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

/// The Bode test's lever amplitudes at its frequencies as `(Hz, mm)` points inside the
/// domain `r` and outside it (the figure's builder; it adds the small-amplitude test).
fn bode_test_points(
    settings: &ClosedLoopSettings,
    r: &Reachable,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut amplitudes_m = vec![settings.amplitude_mm * 1e-3];
    if settings.amplitude_sweep {
        amplitudes_m.extend(SWEEP_AMPLITUDES_M);
    }
    reachable_test_points(r, &settings.freqs_hz(), &amplitudes_m)
}

/// The log–log domain plot, `height_pt` points high, drawn from the figure
/// `export::figure::curves::reachable` builds: the limits, the reachable domain, the
/// dynamic boundary `found` (if searched) and the test points `(inside, outside)`.
fn domain_plot_ui(
    ui: &mut Ui,
    (name, view): (&str, &ReachableView),
    found: Option<&[BoundaryPoint]>,
    (inside, outside): (Vec<[f64; 2]>, Vec<[f64; 2]>),
    height_pt: f32,
) {
    let figure = reachable(name, &view.reachable, found, (&inside, &outside));
    let shown = Plot::new("reachable")
        .height(height_pt)
        .x_axis_label(figure.x.label.clone())
        .y_axis_label(figure.y.label.clone())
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
        .show(ui, |plot_ui| figure_plot::draw(plot_ui, &figure));
    plot_save::offer(ui, &shown.response, "reachable domain", &figure);
}
