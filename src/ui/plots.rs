//! The plots: they only read analysis results. Opening plots share a cursor and hover
//! readout; every axis has a title with its unit.

use egui::{Color32, Ui};
use egui_plot::{
    Corner, FilledArea, HLine, HoverPosition, Legend, Line, LineStyle, MarkerShape, Plot,
    PlotBounds, PlotPoints, Points, VLine,
};

use super::widgets::{color, hover_parts, hover_text};
use crate::analysis::bench::measured::Quantity;
use crate::analysis::{Analysis, CurveSet, LoadSpeed, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::palette::{self, Rgb};
use crate::units::{m_s_to_mm_s, m3_s_to_l_min, n_to_dan, pa_to_bar};

/// A design pinned as a ghost overlay.
#[derive(Clone, Debug)]
pub struct Pin {
    /// Name in legends (editable).
    pub name: String,
    /// Shown or hidden.
    pub visible: bool,
    /// Colour.
    pub color: Rgb,
    /// The design as pinned.
    pub design: Design,
    /// Its curves.
    pub curves: CurveSet,
    /// Its load/speed diagram.
    pub load_speed: LoadSpeed,
    /// Its Bode points, when the closed-loop result was there at pinning.
    pub bode: Option<Vec<crate::analysis::dynamics::bode::BodePoint>>,
}

/// What a one-click zoom asks of the opening plots on the next frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoomRequest {
    /// ±5 % of opening around null.
    Null,
    /// The whole stroke.
    Full,
}

/// Everything the plots read.
pub struct PlotInputs<'a> {
    /// The last valid analysis.
    pub analysis: &'a Analysis,
    /// Stroke of that analysis (mm), for mm readouts.
    pub x_max_mm: f64,
    /// The mixability reference.
    pub reference: &'a SpeedReference,
    /// Name of the design the analysis belongs to.
    pub design_name: &'a str,
    /// Pinned designs.
    pub pins: &'a [Pin],
    /// Specification requirements (for the load/speed spec domain).
    pub spec: &'a SpecLimits,
    /// Bodies of the jack (the spec's loads are for all bodies).
    pub bodies: u32,
    /// Cursor opening (%).
    pub cursor_pct: f64,
    /// One-shot zoom request.
    pub zoom: Option<ZoomRequest>,
    /// Measured test-bench curves to overlay.
    pub measured: Option<&'a crate::analysis::bench::measured::MeasuredData>,
    /// The reference ± the mixability band at the analysis' openings.
    pub band: &'a ReferenceBand,
}

fn measured_overlay(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    p: &PlotInputs<'_>,
    q: Quantity,
    rgb: Rgb,
) {
    if let Some(m) = p.measured
        && let Some(pts) = measured_points(m, q, p.x_max_mm)
    {
        plot_ui.points(
            Points::new(format!("measured {} ({})", q.label(), m.name), pts)
                .color(color(rgb))
                .radius(2.5)
                .shape(MarkerShape::Square)
                .filled(false),
        );
    }
}

const LINK: &str = "opening-plots";
const NULL_HALF_WIDTH_PCT: f64 = 5.0;

pub(crate) fn series(x: &[f64], y: impl Iterator<Item = f64>) -> PlotPoints<'static> {
    x.iter().copied().zip(y).map(|(a, b)| [a, b]).collect()
}

pub(crate) fn opening_plot(
    id: &'static str,
    y_label: &'static str,
    unit: &'static str,
    x_max_mm: f64,
    height: f32,
) -> Plot<'static> {
    Plot::new(id)
        // A fixed id (the same plot in the Overview and in its own tab), so that its
        // memory (bounds) can be found again.
        .id(egui::Id::unique(("plot", id)))
        .height(height)
        .x_axis_label("spool opening X [% of x_max]")
        .y_axis_label(y_label)
        .legend(Legend::default().position(Corner::LeftTop))
        .link_cursor(egui::Id::unique(LINK), [true, false])
        .allow_scroll(false)
        .label_formatter(move |pos: &HoverPosition<'_>| {
            Some(hover_text(pos, |p| {
                format!(
                    "X = {:.2} % ({:.4} mm)\n{:.4} {unit}",
                    p.x,
                    p.x / 100.0 * x_max_mm,
                    p.y
                )
            }))
        })
}

/// y range of series within the null window, padded.
fn null_window(x: &[f64], ys: &[&[f64]]) -> PlotBounds {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for y in ys {
        for (xi, yi) in x.iter().zip(y.iter()) {
            if xi.abs() <= NULL_HALF_WIDTH_PCT {
                lo = lo.min(*yi);
                hi = hi.max(*yi);
            }
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    PlotBounds::from_min_max(
        [-NULL_HALF_WIDTH_PCT, lo - pad],
        [NULL_HALF_WIDTH_PCT, hi + pad],
    )
}

fn apply_zoom(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    zoom: Option<ZoomRequest>,
    null: impl FnOnce() -> PlotBounds,
) {
    match zoom {
        Some(ZoomRequest::Null) => plot_ui.set_plot_bounds(null()),
        Some(ZoomRequest::Full) => plot_ui.set_auto_bounds(true),
        None => {}
    }
}

pub(crate) fn hovered_x(plot_ui: &egui_plot::PlotUi<'_>) -> Option<f64> {
    if plot_ui.response().hovered() {
        plot_ui.pointer_coordinate().map(|p| p.x)
    } else {
        None
    }
}

pub(crate) fn cursor_line(plot_ui: &mut egui_plot::PlotUi<'_>, cursor_pct: f64) {
    plot_ui.vline(
        VLine::new("", cursor_pct)
            .color(Color32::from_gray(120))
            .style(LineStyle::dotted_dense()),
    );
}

fn pin_lines(plot_ui: &mut egui_plot::PlotUi<'_>, pins: &[Pin], y: impl Fn(&CurveSet) -> Vec<f64>) {
    for pin in pins.iter().filter(|p| p.visible) {
        let values = y(&pin.curves);
        plot_ui.line(
            Line::new(
                format!("pin: {}", pin.name),
                series(&pin.curves.opening_pct, values.into_iter()),
            )
            .color(color(pin.color).gamma_multiply(0.7))
            .width(1.0)
            .style(LineStyle::dashed_loose()),
        );
    }
}

/// The reference speed gain ± the mixability tolerance (mm/s) at the openings (% of
/// x_max) where the reference has data: a view built once with the result it goes with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceBand {
    /// The tolerance (mm/s).
    pub tol_mm_s: f64,
    /// Openings (% of x_max).
    pub xs: Vec<f64>,
    /// Reference − tolerance (mm/s).
    pub lo: Vec<f64>,
    /// Reference + tolerance (mm/s).
    pub hi: Vec<f64>,
}

impl ReferenceBand {
    /// The band of `reference` at `opening_pct` (%), ± `tol_mm_s`.
    #[must_use]
    pub fn new(reference: &SpeedReference, opening_pct: &[f64], tol_mm_s: f64) -> Self {
        let mut band = Self {
            tol_mm_s,
            xs: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
        };
        for &x in opening_pct {
            if let Some(r) = reference.speed_at(x) {
                let r = m_s_to_mm_s(r);
                band.xs.push(x);
                band.lo.push(r - tol_mm_s);
                band.hi.push(r + tol_mm_s);
            }
        }
        band
    }
}

/// Flow gain: load flow with ports shorted.
pub fn flow_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let c = &p.analysis.curves;
    let q: Vec<f64> = c.load_flow_m3_s.iter().map(|v| m3_s_to_l_min(*v)).collect();
    opening_plot(
        "flow_gain",
        "load flow Q_L [L/min]",
        "L/min",
        p.x_max_mm,
        height,
    )
    .show(ui, |plot_ui| {
        apply_zoom(plot_ui, p.zoom, || null_window(&c.opening_pct, &[&q]));
        pin_lines(plot_ui, p.pins, |s| {
            s.load_flow_m3_s.iter().map(|v| m3_s_to_l_min(*v)).collect()
        });
        plot_ui.line(
            Line::new(
                "flow gain (ports shorted)",
                series(&c.opening_pct, q.iter().copied()),
            )
            .color(color(palette::FLOW))
            .width(2.0),
        );
        measured_overlay(plot_ui, p, Quantity::Flow, palette::FLOW);
        cursor_line(plot_ui, p.cursor_pct);
        hovered_x(plot_ui)
    })
    .inner
}

/// Pressure gain: P1, P2 and ΔP with ports blocked.
pub fn pressure_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let c = &p.analysis.curves;
    let p1: Vec<f64> = c.p1_pa.iter().map(|v| pa_to_bar(*v)).collect();
    let p2: Vec<f64> = c.p2_pa.iter().map(|v| pa_to_bar(*v)).collect();
    let dp: Vec<f64> = p1.iter().zip(&p2).map(|(a, b)| a - b).collect();
    opening_plot("pressure_gain", "pressure [bar]", "bar", p.x_max_mm, height)
        .show(ui, |plot_ui| {
            apply_zoom(plot_ui, p.zoom, || {
                null_window(&c.opening_pct, &[&p1, &p2, &dp])
            });
            pin_lines(plot_ui, p.pins, |s| {
                s.p1_pa
                    .iter()
                    .zip(&s.p2_pa)
                    .map(|(a, b)| pa_to_bar(a - b))
                    .collect()
            });
            plot_ui.line(
                Line::new("P1 (chamber 1)", series(&c.opening_pct, p1.iter().copied()))
                    .color(color(palette::P1))
                    .width(2.0),
            );
            plot_ui.line(
                Line::new("P2 (chamber 2)", series(&c.opening_pct, p2.iter().copied()))
                    .color(color(palette::P2))
                    .width(2.0),
            );
            plot_ui.line(
                Line::new("ΔP = P1 − P2", series(&c.opening_pct, dp.iter().copied()))
                    .color(color(palette::DP))
                    .width(2.0),
            );
            measured_overlay(plot_ui, p, Quantity::P1, palette::P1);
            measured_overlay(plot_ui, p, Quantity::P2, palette::P2);
            if let Some(x) = p.analysis.figures.hydraulic_null_m {
                plot_ui.vline(
                    VLine::new(
                        "hydraulic null",
                        100.0 * x / (crate::units::mm_to_m(p.x_max_mm)),
                    )
                    .color(color(palette::DP).gamma_multiply(0.6))
                    .style(LineStyle::dashed_dense()),
                );
            }
            cursor_line(plot_ui, p.cursor_pct);
            hovered_x(plot_ui)
        })
        .inner
}

/// Internal leakage with ports blocked.
pub fn leakage_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let c = &p.analysis.curves;
    let q: Vec<f64> = c.leakage_m3_s.iter().map(|v| m3_s_to_l_min(*v)).collect();
    let limit = p.spec.leakage_max_l_min / f64::from(p.bodies.max(1));
    opening_plot(
        "leakage",
        "internal leakage [L/min]",
        "L/min",
        p.x_max_mm,
        height,
    )
    .show(ui, |plot_ui| {
        apply_zoom(plot_ui, p.zoom, || null_window(&c.opening_pct, &[&q]));
        pin_lines(plot_ui, p.pins, |s| {
            s.leakage_m3_s.iter().map(|v| m3_s_to_l_min(*v)).collect()
        });
        plot_ui.line(
            Line::new(
                "leakage (ports blocked)",
                series(&c.opening_pct, q.iter().copied()),
            )
            .color(color(palette::LEAKAGE))
            .width(2.0),
        );
        measured_overlay(plot_ui, p, Quantity::Leakage, palette::LEAKAGE);
        let peak = q.iter().copied().fold(0.0, f64::max);
        if limit < 3.0 * peak.max(1e-12) {
            plot_ui.hline(
                HLine::new(format!("spec per body {limit:.2} L/min"), limit)
                    .color(color(palette::SPEC))
                    .style(LineStyle::dashed_dense()),
            );
        }
        cursor_line(plot_ui, p.cursor_pct);
        hovered_x(plot_ui)
    })
    .inner
}

/// Speed gain against the reference with the ±tolerance band and failing openings.
pub fn speed_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let c = &p.analysis.curves;
    let v: Vec<f64> = c.speed_m_s.iter().map(|s| m_s_to_mm_s(*s)).collect();
    let ReferenceBand {
        tol_mm_s: tol,
        xs,
        lo,
        hi,
    } = p.band;
    let tol = *tol;
    let reference: Vec<[f64; 2]> = xs.iter().zip(lo).map(|(x, l)| [*x, l + tol]).collect();
    let failing: Vec<[f64; 2]> = p
        .analysis
        .mixability
        .as_ref()
        .map(|m| {
            (0..c.len())
                .filter(|&k| m.fails_at(k))
                .map(|k| [c.opening_pct[k], v[k]])
                .collect()
        })
        .unwrap_or_default();
    let ref_label = format!("reference ({})", p.reference.kind.label());
    opening_plot(
        "speed_gain",
        "jack speed v [mm/s]  (+ extension)",
        "mm/s",
        p.x_max_mm,
        height,
    )
    .show(ui, |plot_ui| {
        apply_zoom(plot_ui, p.zoom, || {
            null_window(&c.opening_pct, &[&v, lo, hi])
        });
        if !xs.is_empty() {
            plot_ui.add(
                FilledArea::new(format!("±{tol} mm/s mixability band"), xs, lo, hi)
                    .fill_color(color(palette::BAND).gamma_multiply(0.18)),
            );
            plot_ui.line(
                Line::new(ref_label, reference)
                    .color(color(palette::REFERENCE))
                    .width(1.5)
                    .style(LineStyle::dashed_dense()),
            );
        }
        pin_lines(plot_ui, p.pins, |s| {
            s.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)).collect()
        });
        plot_ui.line(
            Line::new(
                format!("speed gain: {}", p.design_name),
                series(&c.opening_pct, v.iter().copied()),
            )
            .color(color(palette::SPEED))
            .width(2.0),
        );
        measured_overlay(plot_ui, p, Quantity::Speed, palette::SPEED);
        if !failing.is_empty() {
            plot_ui.points(
                Points::new(format!("|Δv| ≥ {tol} mm/s"), failing)
                    .color(color(palette::FAIL))
                    .radius(2.5)
                    .shape(MarkerShape::Circle),
            );
        }
        cursor_line(plot_ui, p.cursor_pct);
        hovered_x(plot_ui)
    })
    .inner
}

/// The reversibility limits (daN, `who` says for how many bodies), the zero-speed line
/// and both branches of a load/speed diagram.
pub(crate) fn load_speed_lines(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    ls: &LoadSpeed,
    (rev_ext, rev_ret): (f64, f64),
    who: &str,
) {
    plot_ui.vline(
        VLine::new(
            format!("spec: reversibility ≥ {rev_ext:.0} daN ext ({who})"),
            rev_ext,
        )
        .color(color(palette::EXTENSION).gamma_multiply(0.6))
        .style(LineStyle::dashed_dense()),
    );
    plot_ui.vline(
        VLine::new(
            format!("spec: reversibility ≥ {rev_ret:.0} daN ret ({who})"),
            -rev_ret,
        )
        .color(color(palette::RETRACTION).gamma_multiply(0.6))
        .style(LineStyle::dashed_dense()),
    );
    plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
    let loads: Vec<f64> = ls.load_n.iter().map(|f| n_to_dan(*f)).collect();
    for (name, speeds, rgb) in [
        (
            "extension, X = +x_max",
            &ls.speed_extension_m_s,
            palette::EXTENSION,
        ),
        (
            "retraction, X = −x_max",
            &ls.speed_retraction_m_s,
            palette::RETRACTION,
        ),
    ] {
        plot_ui.line(
            Line::new(name, series(&loads, speeds.iter().map(|v| m_s_to_mm_s(*v))))
                .color(color(rgb))
                .width(2.0),
        );
    }
}

/// Load/speed diagram at full opening with the spec domain.
pub fn load_speed_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) {
    let ls = &p.analysis.load_speed;
    let bodies = f64::from(p.bodies.max(1));
    let rev_ext = p.spec.reversibility_extension_min_dan / bodies;
    let rev_ret = p.spec.reversibility_retraction_min_dan / bodies;
    let (vmin, vmax) = (p.spec.no_load_speed_min_mm_s, p.spec.no_load_speed_max_mm_s);
    Plot::new("load_speed")
        .height(height)
        .x_axis_label("external load [daN]  (+ opposes extension)")
        .y_axis_label("jack speed [mm/s]")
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
            // Spec domain: the no-load speed bands and the reversibility loads per body.
            let w = rev_ext.max(rev_ret) * 0.04;
            plot_ui.add(
                FilledArea::new(
                    "spec: no-load speed",
                    &[-w, w],
                    &[vmin, vmin],
                    &[vmax, vmax],
                )
                .fill_color(color(palette::SPEC).gamma_multiply(0.35)),
            );
            plot_ui.add(
                FilledArea::new(
                    "spec: no-load speed",
                    &[-w, w],
                    &[-vmax, -vmax],
                    &[-vmin, -vmin],
                )
                .fill_color(color(palette::SPEC).gamma_multiply(0.35)),
            );
            load_speed_lines(plot_ui, ls, (rev_ext, rev_ret), "per body");
            // Pins: both directions as one ghost each (the legend entry toggles both).
            for pin in p.pins.iter().filter(|p| p.visible) {
                let ls = &pin.load_speed;
                let pin_loads: Vec<f64> = ls.load_n.iter().map(|f| n_to_dan(*f)).collect();
                for speeds in [&ls.speed_extension_m_s, &ls.speed_retraction_m_s] {
                    plot_ui.line(
                        Line::new(
                            format!("pin: {}", pin.name),
                            series(&pin_loads, speeds.iter().map(|v| m_s_to_mm_s(*v))),
                        )
                        .color(color(pin.color).gamma_multiply(0.7))
                        .width(1.0)
                        .style(LineStyle::dashed_loose()),
                    );
                }
            }
        });
}

/// Measured points of `q` in display units against the opening in %, for the overlays.
#[must_use]
pub fn measured_points(
    m: &crate::analysis::bench::measured::MeasuredData,
    q: crate::analysis::bench::measured::Quantity,
    x_max_mm: f64,
) -> Option<Vec<[f64; 2]>> {
    let v = m.values(q)?;
    let x = m.opening_m(crate::units::mm_to_m(x_max_mm));
    let scale = match q {
        Quantity::Flow | Quantity::Leakage => 1.0 / crate::units::M3_S_PER_L_MIN,
        Quantity::P1 | Quantity::P2 => 1.0 / crate::units::PA_PER_BAR,
        Quantity::Speed => crate::units::m_s_to_mm_s(1.0),
    };
    Some(
        x.iter()
            .zip(v)
            .map(|(x, v)| [100.0 * *x / crate::units::mm_to_m(x_max_mm), v * scale])
            .collect(),
    )
}
