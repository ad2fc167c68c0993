//! The force at the input lever against opening (SPEC E22), drawn in the Flow gain tab
//! beside the valve's curves. It only reads the analysis.

use egui::Ui;

use super::figure_plot::{Recorder, show_recorded, zip};
use super::plots::{PlotInputs, cursor_line, hovered_x, opening_plot};
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::{Axis, Series};
use crate::palette;

/// The force at the input lever against opening (SPEC E22): both bodies working and
/// each body's circuit lost, against the sheet's limit; the assumptions in the legend.
pub fn input_load_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let Some(l) = &p.analysis.figures.input_load else {
        ui.weak("input load: not computed for this analysis");
        return None;
    };
    let x_max_m = l
        .opening_m
        .last()
        .copied()
        .unwrap_or(1.0)
        .abs()
        .max(f64::MIN_POSITIVE);
    let pct: Vec<f64> = l.opening_m.iter().map(|x| 100.0 * x / x_max_m).collect();
    let limit = p.spec.input_load_max_n;
    let recorder = Recorder::new(
        format!("Force at the input lever: {}", p.design_name),
        Axis::linear(OPENING_AXIS),
        Axis::linear("force at the input lever [N]"),
    );
    let plot = opening_plot(
        "input-load",
        "force at the input lever [N]",
        "N",
        p.x_max_mm,
        height,
    );
    show_recorded(ui, plot, recorder, "input load", |plot_ui, rec| {
        rec.add(
            plot_ui,
            Series::line(
                format!(
                    "both bodies (assumed: jet angle {}°, spool friction {} N each)",
                    l.jet_angle_deg, l.spool_friction_n
                ),
                palette::FLOW,
                zip(&pct, &l.nominal_n),
            ),
        );
        for (k, rgb) in [(0, palette::RETRACTION), (1, palette::LEAKAGE)] {
            rec.add(
                plot_ui,
                Series::dashed(format!("body {} lost", k + 1), rgb, zip(&pct, &l.lost_n[k])),
            );
        }
        rec.hline(plot_ui, format!("spec ≤ {limit} N"), palette::SPEC, limit);
        cursor_line(plot_ui, p.cursor_pct);
        hovered_x(plot_ui)
    })
}
