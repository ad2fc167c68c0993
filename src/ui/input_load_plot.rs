//! The force at the input lever against opening (SPEC E22), drawn in the Flow gain tab
//! beside the valve's curves. It only reads the analysis.

use egui::Ui;
use egui_plot::{HLine, Line, LineStyle};

use super::plots::{PlotInputs, cursor_line, hovered_x, opening_plot, series};
use super::widgets::color;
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
    opening_plot(
        "input-load",
        "force at the input lever [N]",
        "N",
        p.x_max_mm,
        height,
    )
    .show(ui, |plot_ui| {
        plot_ui.line(
            Line::new(
                format!(
                    "both bodies (assumed: jet angle {}°, spool friction {} N each)",
                    l.jet_angle_deg, l.spool_friction_n
                ),
                series(&pct, l.nominal_n.iter().copied()),
            )
            .color(color(palette::FLOW))
            .width(2.0),
        );
        for (k, rgb) in [(0, palette::RETRACTION), (1, palette::LEAKAGE)] {
            plot_ui.line(
                Line::new(
                    format!("body {} lost", k + 1),
                    series(&pct, l.lost_n[k].iter().copied()),
                )
                .color(color(rgb))
                .style(LineStyle::dashed_dense()),
            );
        }
        plot_ui.hline(
            HLine::new(format!("spec ≤ {limit} N"), limit)
                .color(color(palette::SPEC))
                .style(LineStyle::dashed_dense()),
        );
        cursor_line(plot_ui, p.cursor_pct);
        hovered_x(plot_ui)
    })
    .inner
}
