//! The Redundancy tab's plots (SPEC §13): tandem against one body, the fight force against
//! δ, a lost circuit's speed gain and load/speed diagram, the degraded speed gain of a
//! seized main spool with its stalled band. They only read the worker's result.

use egui::{Color32, Ui};
use egui_plot::{
    Corner, HLine, HoverPosition, Legend, Line, LineStyle, MarkerShape, Plot, Points, Span, VLine,
};

use crate::analysis::SpecLimits;
use crate::analysis::redundancy::Redundancy;
use crate::palette;
use crate::ui::plots::{cursor_line, hovered_x, load_speed_lines, opening_plot, series};
use crate::ui::widgets::{color, hover_parts};
use crate::units::{m_s_to_mm_s, n_to_dan};

fn mm_s(v: &[f64]) -> impl Iterator<Item = f64> + '_ {
    v.iter().map(|s| m_s_to_mm_s(*s))
}

/// A speed gain against the opening with a second curve behind it (dashed, grey).
struct SpeedPlot<'a> {
    id: &'static str,
    behind: (String, &'a [f64], &'a [f64]),
    front: (String, &'a [f64], &'a [f64]),
}

impl SpeedPlot<'_> {
    /// Draws it; returns the hovered opening (% of x_max).
    fn show(self, ui: &mut Ui, x_max_mm: f64, cursor_pct: f64, height: f32) -> Option<f64> {
        let (back_name, back_x, back_v) = self.behind;
        let (name, x, v) = self.front;
        opening_plot(
            self.id,
            "rod speed v [mm/s]  (+ extension)",
            "mm/s",
            x_max_mm,
            height,
        )
        .show(ui, |plot_ui| {
            plot_ui.line(
                Line::new(back_name, series(back_x, mm_s(back_v)))
                    .color(color(palette::REFERENCE))
                    .width(1.2)
                    .style(LineStyle::dashed_dense()),
            );
            plot_ui.line(
                Line::new(name, series(x, mm_s(v)))
                    .color(color(palette::SPEED))
                    .width(2.0),
            );
            cursor_line(plot_ui, cursor_pct);
            hovered_x(plot_ui)
        })
        .inner
    }
}

/// The tandem's speed gain (both bodies, E15) over one body's alone; returns the hovered
/// opening (% of x_max).
pub fn tandem_speed_ui(
    ui: &mut Ui,
    r: &Redundancy,
    x_max_mm: f64,
    cursor_pct: f64,
    height: f32,
) -> Option<f64> {
    SpeedPlot {
        id: "tandem_speed",
        behind: ("one body alone".into(), &r.opening_pct, &r.single_speed_m_s),
        front: (
            format!("tandem, both bodies (δ = {:.1} µm)", r.desync_m * 1e6),
            &r.opening_pct,
            &r.tandem_speed_m_s,
        ),
    }
    .show(ui, x_max_mm, cursor_pct, height)
}

/// The fight force `(F1 − F2)/2` against δ over ±100 µm, with the design's point.
pub fn fight_ui(ui: &mut Ui, r: &Redundancy, height: f32) {
    let curve: Vec<[f64; 2]> = r.fight_curve.iter().map(|(d, f)| [d * 1e6, *f]).collect();
    Plot::new("fight")
        .id(egui::Id::unique(("plot", "fight")))
        .height(height)
        .x_axis_label("desynchronisation δ [µm]  (body 2 sees X + δ)")
        .y_axis_label("fight force (F1 − F2)/2 [N]")
        .legend(Legend::default().position(Corner::RightTop))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            let (name, q) = hover_parts(pos);
            Some(format!("{name}\nδ = {:.1} µm\nfight {:.1} N", q.x, q.y))
        })
        .show(ui, |plot_ui| {
            plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
            plot_ui.line(
                Line::new("fight force, rod at rest", curve)
                    .color(color(palette::DP))
                    .width(2.0),
            );
            if let Some(f) = &r.fight {
                let d_um = r.desync_m * 1e6;
                plot_ui.points(
                    Points::new(
                        format!("design: δ = {d_um:.1} µm, {:.1} N", f.fight_n),
                        vec![[d_um, f.fight_n]],
                    )
                    .color(color(palette::FAIL))
                    .radius(5.0)
                    .shape(MarkerShape::Circle),
                );
            }
        });
}

/// One circuit lost (`k = 0`: body 1 lost, body 2 drives): the driving body's speed gain
/// against both bodies' seals, with the nominal tandem as a ghost.
pub fn lost_speed_ui(
    ui: &mut Ui,
    r: &Redundancy,
    k: usize,
    x_max_mm: f64,
    cursor_pct: f64,
    height: f32,
) -> Option<f64> {
    let lost = &r.lost[k];
    SpeedPlot {
        id: "lost_speed",
        behind: (
            "nominal tandem (ghost)".into(),
            &r.opening_pct,
            &r.tandem_speed_m_s,
        ),
        front: (
            format!("body {} lost: body {} drives", k + 1, 2 - k),
            &lost.curves.opening_pct,
            &lost.curves.speed_m_s,
        ),
    }
    .show(ui, x_max_mm, cursor_pct, height)
}

/// A lost circuit's load/speed diagram at full opening, with the one-body reversibility
/// limits and the loads reached.
pub fn lost_load_speed_ui(ui: &mut Ui, r: &Redundancy, k: usize, limits: &SpecLimits, height: f32) {
    let lost = &r.lost[k];
    let ls = &lost.load_speed;
    let (ext, ret) = (
        limits.one_body_reversibility_extension_min_dan,
        limits.one_body_reversibility_retraction_min_dan,
    );
    Plot::new("lost_load_speed")
        .id(egui::Id::unique(("plot", "lost_load_speed")))
        .height(height)
        .x_axis_label("external load [daN]  (+ opposes extension)")
        .y_axis_label("rod speed [mm/s]")
        .legend(Legend::default().position(Corner::LeftBottom))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            let (name, q) = hover_parts(pos);
            Some(format!(
                "{name}\nload {:.1} daN\nspeed {:.2} mm/s",
                q.x, q.y
            ))
        })
        .show(ui, |plot_ui| {
            load_speed_lines(plot_ui, ls, (ext, ret), "one body");
            // The sheet's reading of the reversibility load (SPEC §18).
            let (fe, fr) = lost.reversibility.read(limits.reversibility_reading);
            plot_ui.points(
                Points::new(
                    format!(
                        "reversibility {:.0} / {:.0} daN ({})",
                        n_to_dan(fe),
                        n_to_dan(fr),
                        limits.reversibility_reading
                    ),
                    vec![[n_to_dan(fe), 0.0], [-n_to_dan(fr), 0.0]],
                )
                .color(color(palette::FAIL))
                .radius(4.0)
                .shape(MarkerShape::Diamond),
            );
        });
}

/// Runs of `true` in `flags` as `(first, last)` index pairs.
fn runs(flags: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, &f) in flags.iter().enumerate() {
        match (f, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((s, k - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, flags.len() - 1));
    }
    out
}

/// The degraded speed gain against the main-spool position with the stalled band shaded
/// and the nominal tandem as a ghost; returns the hovered position (% of x_max).
pub fn seized_speed_ui(
    ui: &mut Ui,
    r: &Redundancy,
    x_max_mm: f64,
    cursor_pct: f64,
    height: f32,
) -> Option<f64> {
    let s = &r.seized;
    let pct: Vec<f64> = s
        .main_spool_m
        .iter()
        .map(|x| x * 1e3 / x_max_mm * 100.0)
        .collect();
    let bands = runs(&s.stalled);
    opening_plot(
        "seized_speed",
        "rod speed v [mm/s]  (+ extension), main spool seized",
        "mm/s",
        x_max_mm,
        height,
    )
    // The stalled band is at the negative end and labelled at the top.
    .legend(Legend::default().position(Corner::RightBottom))
    .show(ui, |plot_ui| {
        for (a, b) in &bands {
            let (lo, hi) = (pct[*a], pct[*b]);
            plot_ui.span(
                Span::new(
                    format!(
                        "stalled {:.2}…{:.2} mm (within the seals' friction)",
                        lo / 100.0 * x_max_mm,
                        hi / 100.0 * x_max_mm
                    ),
                    lo..=hi,
                )
                .fill(color(palette::FAIL).gamma_multiply(0.15))
                .border_color(color(palette::FAIL).gamma_multiply(0.5)),
            );
        }
        plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
        plot_ui.line(
            Line::new(
                "nominal (ghost)",
                series(&r.opening_pct, mm_s(&r.tandem_speed_m_s)),
            )
            .color(color(palette::REFERENCE))
            .width(1.0)
            .style(LineStyle::dashed_loose()),
        );
        plot_ui.line(
            Line::new(
                format!("degraded, seized at X_s = {:.3} mm", s.seized_at_m * 1e3),
                series(&pct, mm_s(&s.curves.speed_m_s)),
            )
            .color(color(palette::SPEED))
            .width(2.0),
        );
        plot_ui.vline(
            VLine::new("X_s", s.seized_at_m * 1e3 / x_max_mm * 100.0)
                .color(color(palette::FAIL))
                .style(LineStyle::dashed_dense()),
        );
        cursor_line(plot_ui, cursor_pct);
        hovered_x(plot_ui)
    })
    .inner
}

#[cfg(test)]
mod tests {
    use super::runs;

    #[test]
    fn runs_of_flags() {
        assert_eq!(runs(&[]), vec![]);
        assert_eq!(
            runs(&[false, true, true, false, true]),
            vec![(1, 2), (4, 4)]
        );
        assert_eq!(runs(&[true, true]), vec![(0, 1)]);
    }
}
