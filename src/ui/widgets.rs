//! Small shared widgets: a parameter slider with unit and its error line, colours.

use egui::{Color32, RichText, SliderClamping, Ui};

use crate::design::ranges::Range;
use crate::design::{DesignKey, Param, ValidationErrors};
use crate::palette::Rgb;

/// egui colour of a palette entry.
#[must_use]
pub fn color(rgb: Rgb) -> Color32 {
    Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

/// Colour of error text.
pub const ERROR: Color32 = Color32::from_rgb(235, 90, 80);

/// What the slot tools that vary chamber 1's slot alone (pre-design, the trapezoid
/// optimiser, the small-base sweep) say of an adapted valve (SPEC E20).
pub const CHAMBER2_KEPT: &str = "this design's chamber 2 has its own slot: this tool varies chamber 1's \
     slot and keeps chamber 2's as it is (after Apply, press adapt to the jack again to keep \
     the pair adapted, or use the inverse design's adapted pair)";

/// Colour of warnings (e.g. the model stand-in reference).
pub const WARNING: Color32 = Color32::from_rgb(235, 170, 60);

/// What the parameter widgets show beside the value: the design's validation errors and,
/// per key, the parts of the slider's range that make no valid design with the other
/// parameters as they are (marked red under the track).
#[derive(Clone, Copy, Default)]
pub struct Fields<'a> {
    /// Validation errors of the design, if any.
    pub errors: Option<&'a ValidationErrors>,
    /// Invalid parts of a slider's range, by key.
    pub invalid: Option<&'a crate::ui::marks::Marks>,
}

/// Marks under the slider track of `response` the parts of `min…max` in `invalid`.
fn mark_invalid(ui: &Ui, response: &egui::Response, min: f64, max: f64, invalid: &[(f64, f64)]) {
    if invalid.is_empty() || max <= min {
        return;
    }
    let rail = ui.spacing().slider_width;
    let handle = ui.spacing().interact_size.y / 2.0;
    let left = response.rect.left() + handle;
    let width = (rail - 2.0 * handle).max(1.0);
    let y = response.rect.center().y + 5.0;
    #[allow(clippy::cast_possible_truncation)]
    let x = |v: f64| left + width * ((v - min) / (max - min)).clamp(0.0, 1.0) as f32;
    for (lo, hi) in invalid {
        ui.painter().line_segment(
            [egui::pos2(x(*lo), y), egui::pos2(x(*hi), y)],
            egui::Stroke::new(2.5, ERROR.gamma_multiply(0.8)),
        );
    }
}

/// A slider over `range` with the range's unit, accepting typed values (also outside the
/// range, so that the validation error can say what is allowed). The parts of the range
/// that make no valid design are marked red under the track; the error of `key` is shown
/// below the slider (so that the slider itself never moves while dragged). Returns true
/// when the value changed.
pub fn slider(
    ui: &mut Ui,
    label: &str,
    value: &mut f64,
    range: &Range,
    key: &str,
    fields: &Fields<'_>,
    hover: &str,
) -> bool {
    // A key by its text (the panels that name keys so): parsed once, here.
    keyed_slider(
        ui,
        label,
        value,
        range,
        key,
        DesignKey::parse(key),
        fields,
        hover,
    )
}

/// [`slider`] with its key typed (`None`: a text that names no key, neither marks nor
/// error), `shown` in the hover text.
#[allow(clippy::too_many_arguments)]
fn keyed_slider(
    ui: &mut Ui,
    label: &str,
    value: &mut f64,
    range: &Range,
    shown: &str,
    key: Option<DesignKey>,
    fields: &Fields<'_>,
    hover: &str,
) -> bool {
    let suffix = if range.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", range.unit)
    };
    let response = ui
        .add(
            egui::Slider::new(value, range.min..=range.max)
                .text(label)
                .suffix(suffix)
                .clamping(SliderClamping::Never)
                .max_decimals(4),
        )
        .on_hover_text(format!("{hover}\n{shown}, allowed {}", range.describe()));
    if let Some(bad) = key.zip(fields.invalid).and_then(|(k, m)| m.get(&k)) {
        mark_invalid(ui, &response, range.min, range.max, bad);
    }
    if let Some(key) = key {
        key_error_line(ui, key, fields);
    }
    response.changed()
}

/// A parameter's range on its slider (a boolean's is 0…1).
fn slider_range(p: Param) -> Range {
    p.range().unwrap_or(Range {
        key: p.into(),
        min: 0.0,
        max: 1.0,
        unit: "",
    })
}

/// The slider of a design parameter: its label, unit, range and key from `p`.
pub fn param(ui: &mut Ui, p: Param, value: &mut f64, fields: &Fields<'_>, hover: &str) -> bool {
    param_as(ui, p, p.label(), value, fields, hover)
}

/// [`param`] under another label (the small base of a rectangular slot is its width).
pub fn param_as(
    ui: &mut Ui,
    p: Param,
    label: &str,
    value: &mut f64,
    fields: &Fields<'_>,
    hover: &str,
) -> bool {
    let range = slider_range(p);
    keyed_slider(
        ui,
        label,
        value,
        &range,
        p.key(),
        Some(p.into()),
        fields,
        hover,
    )
}

/// Integer slider variant of [`param`].
pub fn param_u32(ui: &mut Ui, p: Param, value: &mut u32, fields: &Fields<'_>, hover: &str) -> bool {
    let range = slider_range(p);
    let key = p.key();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (lo, hi) = (range.min as u32, range.max as u32);
    let changed = ui
        .add(egui::Slider::new(value, lo..=hi).text(p.label()).integer())
        .on_hover_text(format!("{hover}\n{key}, allowed {}", range.describe()))
        .changed();
    key_error_line(ui, p.into(), fields);
    changed
}

/// The validation error of the key written `key` (or of its array elements), in red, if
/// any.
pub fn error_line(ui: &mut Ui, key: &str, fields: &Fields<'_>) {
    if let Some(key) = DesignKey::parse(key) {
        key_error_line(ui, key, fields);
    }
}

/// The validation error of `key` (or of its array elements), in red, if any.
pub fn key_error_line(ui: &mut Ui, key: DesignKey, fields: &Fields<'_>) {
    if let Some(e) = fields.errors.and_then(|e| e.for_key(key)) {
        ui.label(RichText::new(format!("invalid: {e}")).color(ERROR).small());
    }
}

/// The series name and the point of a plot hover (empty name away from the data).
#[must_use]
pub fn hover_parts<'a>(
    pos: &'a egui_plot::HoverPosition<'a>,
) -> (&'a str, &'a egui_plot::PlotPoint) {
    match pos {
        egui_plot::HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => (plot_name, position),
        egui_plot::HoverPosition::Elsewhere { position } => ("", position),
    }
}

/// A plot's hover text: the curve's name on its own line (when the pointer is near one),
/// then `body` of the point.
pub fn hover_text(
    pos: &egui_plot::HoverPosition<'_>,
    body: impl FnOnce(&egui_plot::PlotPoint) -> String,
) -> String {
    let (name, p) = hover_parts(pos);
    if name.is_empty() {
        body(p)
    } else {
        format!("{name}\n{}", body(p))
    }
}

/// A typed number with its label (accessible name), range, unit suffix and decimals.
pub fn number<N: egui::emath::Numeric>(
    ui: &mut Ui,
    label: &str,
    value: &mut N,
    range: std::ops::RangeInclusive<N>,
    speed: f64,
    suffix: &str,
    decimals: usize,
) -> egui::Response {
    let l = ui.label(label);
    ui.add(
        egui::DragValue::new(value)
            .range(range)
            .speed(speed)
            .suffix(suffix)
            .max_decimals(decimals),
    )
    .labelled_by(l.id)
}

/// A design tool's run button, or its cancel button while it runs, with the progress bar
/// (`done/total unit`) beside: `Some(true)` when run was clicked, `Some(false)` cancel.
pub fn run_or_cancel<T, E>(
    ui: &mut Ui,
    tool: &crate::ui::worker::DesignTool<T, E>,
    run: &str,
    cancel: &str,
    unit: &str,
) -> Option<bool>
where
    T: Send + 'static,
    E: Send + std::fmt::Display + 'static,
{
    let mut clicked = None;
    if tool.running.is_none() {
        if ui.button(run).clicked() {
            clicked = Some(true);
        }
    } else if ui.button(cancel).clicked() {
        clicked = Some(false);
    }
    if let Some((done, total)) = tool.progress() {
        #[allow(clippy::cast_possible_truncation)]
        let fraction = (done as f64 / total.max(1) as f64) as f32;
        ui.add(
            egui::ProgressBar::new(fraction)
                .desired_width(200.0)
                .text(format!("{done}/{total} {unit}")),
        );
    }
    clicked
}
