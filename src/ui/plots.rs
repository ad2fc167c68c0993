//! The plots: they only read analysis results. Opening plots share a cursor and hover
//! readout; every axis has a title with its unit.

use egui::{Color32, Ui};
use egui_plot::{Corner, HLine, HoverPosition, Legend, LineStyle, Plot, PlotBounds, VLine};

use super::figure_plot;
use super::overlays::{Compared, Shown};
use super::plot_save;
use super::widgets::{hover_parts, hover_text};
use crate::analysis::{Analysis, CurveSet, LoadSpeed, SpecLimits, SpeedReference};
use crate::design::Design;
pub use crate::export::figure::curves::ReferenceBand;
use crate::export::figure::curves::{self, Ghost, StaticInputs};
use crate::export::figure::model::Figure;
use crate::palette::Rgb;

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
    /// The lever ratio G of that analysis' design (a servo bench's lever inputs).
    pub lever_ratio: f64,
    /// The overlays switched on: the reference, the compared design, the measurements.
    pub overlays: &'a Shown<'a>,
    /// The reference ± the mixability band at the analysis' openings.
    pub band: &'a ReferenceBand,
}

const LINK: &str = "opening-plots";
const NULL_HALF_WIDTH_PCT: f64 = 5.0;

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

/// y range of the figure's series within the null window, padded.
fn null_window(figure: &Figure) -> PlotBounds {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for [x, y] in figure.series.iter().flat_map(|s| &s.points) {
        if x.abs() <= NULL_HALF_WIDTH_PCT && y.is_finite() {
            lo = lo.min(*y);
            hi = hi.max(*y);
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

/// The compared design when shown, then the visible pins (named `pin: …`), as the
/// figures' ghosts, handed to `f`.
pub(crate) fn with_ghosts<R>(
    pins: &[Pin],
    compared: Option<&Compared<'_>>,
    f: impl FnOnce(&[Ghost<'_>]) -> R,
) -> R {
    let visible: Vec<&Pin> = pins.iter().filter(|pin| pin.visible).collect();
    let names: Vec<String> = visible
        .iter()
        .map(|pin| format!("pin: {}", pin.name))
        .collect();
    let ghosts: Vec<Ghost<'_>> = compared
        .map(Compared::ghost)
        .into_iter()
        .chain(visible.iter().zip(&names).map(|(pin, name)| Ghost {
            name,
            color: pin.color,
            curves: &pin.curves,
            load_speed: &pin.load_speed,
            bode: pin.bode.as_deref(),
        }))
        .collect();
    f(&ghosts)
}

/// The static figures' inputs (`export::figure::curves`) of these plot inputs, with
/// the overlays shown: the compared design and the visible pins as ghosts.
fn with_static<R>(p: &PlotInputs<'_>, f: impl FnOnce(&StaticInputs<'_>) -> R) -> R {
    with_ghosts(p.pins, p.overlays.compared.as_ref(), |ghosts| {
        f(&StaticInputs {
            name: p.design_name,
            analysis: p.analysis,
            reference: p
                .overlays
                .reference
                .then_some((p.reference, p.band.tol_mm_s)),
            limits: p.spec,
            bodies: p.bodies,
            x_max_m: crate::units::mm_to_m(p.x_max_mm),
            lever_ratio: p.lever_ratio,
            ghosts,
            measured: p.overlays.measured,
        })
    })
}

/// An opening plot drawn from `figure`, with the window's cursor, zoom and hover, and
/// its *Save {name}…*; returns the opening under the pointer.
fn opening_figure_ui(
    ui: &mut Ui,
    p: &PlotInputs<'_>,
    (id, unit, name): (&'static str, &'static str, &str),
    figure: &Figure,
    height: f32,
) -> Option<f64> {
    let y_label = figure.y.label.clone();
    let shown = opening_plot(id, "", unit, p.x_max_mm, height)
        .y_axis_label(y_label)
        .show(ui, |plot_ui| {
            apply_zoom(plot_ui, p.zoom, || null_window(figure));
            figure_plot::draw(plot_ui, figure);
            cursor_line(plot_ui, p.cursor_pct);
            hovered_x(plot_ui)
        });
    plot_save::offer(ui, &shown.response, name, figure);
    shown.inner
}

/// Flow gain: load flow with ports shorted.
pub fn flow_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let figure = with_static(p, curves::flow);
    opening_figure_ui(ui, p, ("flow_gain", "L/min", "flow gain"), &figure, height)
}

/// Pressure gain: P1, P2 and ΔP with ports blocked.
pub fn pressure_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let figure = with_static(p, curves::pressure);
    opening_figure_ui(
        ui,
        p,
        ("pressure_gain", "bar", "pressure gain"),
        &figure,
        height,
    )
}

/// Internal leakage with ports blocked.
pub fn leakage_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let figure = with_static(p, curves::leakage);
    opening_figure_ui(ui, p, ("leakage", "L/min", "leakage"), &figure, height)
}

/// Speed gain against the reference with the ±tolerance band and failing openings.
pub fn speed_gain_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) -> Option<f64> {
    let figure = with_static(p, curves::speed_gain);
    opening_figure_ui(ui, p, ("speed_gain", "mm/s", "speed gain"), &figure, height)
}

/// Load/speed diagram at full opening with the spec domain.
pub fn load_speed_ui(ui: &mut Ui, p: &PlotInputs<'_>, height: f32) {
    let figure = with_static(p, curves::load_speed);
    let shown = Plot::new("load_speed")
        .height(height)
        .x_axis_label(figure.x.label.clone())
        .y_axis_label(figure.y.label.clone())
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
            figure_plot::draw(plot_ui, &figure);
            plot_ui.hline(HLine::new("", 0.0).color(Color32::from_gray(110)));
        });
    plot_save::offer(ui, &shown.response, "load/speed", &figure);
}
