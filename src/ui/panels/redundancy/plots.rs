//! The Redundancy tab's plots (SPEC §13): tandem against one body, the fight force against
//! δ, a lost circuit's speed gain and load/speed diagram, the degraded speed gain of a
//! seized main spool with its stalled band. They only read the worker's result.

use egui::{Color32, Ui};
use egui_plot::{Corner, HLine, HoverPosition, Legend, Plot, Span};

use crate::analysis::SpecLimits;
use crate::analysis::redundancy::Redundancy;
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::{Axis, Mark, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, markers, show_recorded};
use crate::ui::plots::{cursor_line, hovered_x, opening_plot};
use crate::ui::widgets::{color, hover_parts};
use crate::units::{m_s_to_mm_s, n_to_dan};

/// Points of openings `x` and speeds `v` (m/s) in mm/s.
fn mm_s(x: &[f64], v: &[f64]) -> Vec<[f64; 2]> {
    x.iter()
        .zip(v)
        .map(|(a, s)| [*a, m_s_to_mm_s(*s)])
        .collect()
}

/// A speed gain against the opening with a second curve behind it (dashed, grey).
struct SpeedPlot<'a> {
    id: &'static str,
    save_name: &'static str,
    behind: (String, &'a [f64], &'a [f64]),
    front: (String, &'a [f64], &'a [f64]),
}

impl SpeedPlot<'_> {
    /// Draws it; returns the hovered opening (% of x_max).
    fn show(self, ui: &mut Ui, x_max_mm: f64, cursor_pct: f64, height: f32) -> Option<f64> {
        let (back_name, back_x, back_v) = self.behind;
        let (name, x, v) = self.front;
        let plot = opening_plot(
            self.id,
            "rod speed v [mm/s]  (+ extension)",
            "mm/s",
            x_max_mm,
            height,
        );
        let recorder = Recorder::new(
            format!("Redundancy: {name}"),
            Axis::linear(OPENING_AXIS),
            Axis::linear("rod speed v [mm/s]  (+ extension)"),
        );
        show_recorded(ui, plot, recorder, self.save_name, |plot_ui, rec| {
            rec.add(
                plot_ui,
                Series {
                    mark: Mark::Line {
                        width: 1.2,
                        dashed: true,
                    },
                    ..Series::line(back_name, palette::REFERENCE, mm_s(back_x, back_v))
                },
            );
            rec.add(
                plot_ui,
                Series::line(name.clone(), palette::SPEED, mm_s(x, v)),
            );
            cursor_line(plot_ui, cursor_pct);
            hovered_x(plot_ui)
        })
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
        save_name: "tandem speed",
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
    let plot = Plot::new("fight")
        .id(egui::Id::unique(("plot", "fight")))
        .height(height)
        .x_axis_label("desynchronisation δ [µm]  (body 2 sees X + δ)")
        .y_axis_label("fight force (F1 − F2)/2 [N]")
        .legend(Legend::default().position(Corner::RightTop))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            let (name, q) = hover_parts(pos);
            Some(format!("{name}\nδ = {:.1} µm\nfight {:.1} N", q.x, q.y))
        });
    let recorder = Recorder::new(
        "Redundancy: fight force against desynchronisation",
        Axis::linear("desynchronisation δ [µm]  (body 2 sees X + δ)"),
        Axis::linear("fight force (F1 − F2)/2 [N]"),
    );
    show_recorded(ui, plot, recorder, "fight force", |plot_ui, rec| {
        plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
        rec.add(
            plot_ui,
            Series::line("fight force, rod at rest", palette::DP, curve),
        );
        if let Some(f) = &r.fight {
            let d_um = r.desync_m * 1e6;
            rec.add(
                plot_ui,
                markers(
                    format!("design: δ = {d_um:.1} µm, {:.1} N", f.fight_n),
                    palette::FAIL,
                    vec![[d_um, f.fight_n]],
                    5.0,
                    true,
                ),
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
        save_name: "lost-circuit speed",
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
    let plot = Plot::new("lost_load_speed")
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
        });
    let recorder = Recorder::new(
        format!("Redundancy: load/speed, body {} lost", k + 1),
        Axis::linear("external load [daN]  (+ opposes extension)"),
        Axis::linear("rod speed [mm/s]"),
    );
    show_recorded(
        ui,
        plot,
        recorder,
        "lost-circuit load/speed",
        |plot_ui, rec| {
            plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
            let loads: Vec<f64> = ls.load_n.iter().map(|f| n_to_dan(*f)).collect();
            rec.add(
                plot_ui,
                Series::line(
                    "extension, X = +x_max",
                    palette::EXTENSION,
                    mm_s(&loads, &ls.speed_extension_m_s),
                ),
            );
            rec.add(
                plot_ui,
                Series::line(
                    "retraction, X = −x_max",
                    palette::RETRACTION,
                    mm_s(&loads, &ls.speed_retraction_m_s),
                ),
            );
            // The sheet's reading of the reversibility load (SPEC §18).
            let (fe, fr) = lost.reversibility.read(limits.reversibility_reading);
            rec.add(
                plot_ui,
                markers(
                    format!(
                        "reversibility {:.0} / {:.0} daN ({})",
                        n_to_dan(fe),
                        n_to_dan(fr),
                        limits.reversibility_reading
                    ),
                    palette::FAIL,
                    vec![[n_to_dan(fe), 0.0], [-n_to_dan(fr), 0.0]],
                    4.0,
                    true,
                ),
            );
            rec.vline(
                plot_ui,
                format!("spec: reversibility ≥ {ext:.0} daN ext (one body)"),
                palette::EXTENSION,
                ext,
            );
            rec.vline(
                plot_ui,
                format!("spec: reversibility ≥ {ret:.0} daN ret (one body)"),
                palette::RETRACTION,
                -ret,
            );
        },
    );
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
    let plot = opening_plot(
        "seized_speed",
        "rod speed v [mm/s]  (+ extension), main spool seized",
        "mm/s",
        x_max_mm,
        height,
    )
    // The stalled band is at the negative end and labelled at the top.
    .legend(Legend::default().position(Corner::RightBottom));
    let recorder = Recorder::new(
        "Redundancy: main spool seized",
        Axis::linear(OPENING_AXIS),
        Axis::linear("rod speed v [mm/s]  (+ extension), main spool seized"),
    );
    show_recorded(ui, plot, recorder, "seized speed", |plot_ui, rec| {
        plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
        rec.add(
            plot_ui,
            Series::dashed(
                "nominal (ghost)",
                palette::REFERENCE,
                mm_s(&r.opening_pct, &r.tandem_speed_m_s),
            ),
        );
        rec.add(
            plot_ui,
            Series::line(
                format!("degraded, seized at X_s = {:.3} mm", s.seized_at_m * 1e3),
                palette::SPEED,
                mm_s(&pct, &s.curves.speed_m_s),
            ),
        );
        let [y0, y1] = rec.y_range();
        for (a, b) in &bands {
            let (lo, hi) = (pct[*a], pct[*b]);
            let name = format!(
                "stalled {:.2}…{:.2} mm (within the seals' friction)",
                lo / 100.0 * x_max_mm,
                hi / 100.0 * x_max_mm
            );
            plot_ui.span(
                Span::new(name.clone(), lo..=hi)
                    .fill(color(palette::FAIL).gamma_multiply(0.15))
                    .border_color(color(palette::FAIL).gamma_multiply(0.5)),
            );
            rec.figure.series.push(Series::band(
                name,
                palette::FAIL,
                &[lo, hi],
                &[y0, y0],
                &[y1, y1],
            ));
        }
        rec.vline(
            plot_ui,
            "X_s",
            palette::FAIL,
            s.seized_at_m * 1e3 / x_max_mm * 100.0,
        );
        cursor_line(plot_ui, cursor_pct);
        hovered_x(plot_ui)
    })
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
