//! A [`Figure`] as SVG: vectors built from the figure's own numbers, one vertex per
//! point, each series' points also as `data-x`/`data-y` attributes (Rust's shortest
//! round-trip decimals, so that a reader gets the very values back). Axes with their
//! titles and units, ticks, a grid, the title and a legend. No external reference: no
//! font file, no `href`, no `url()` — the document opens with the network off.

use std::fmt::Write as _;

use super::model::{Figure, Mark, Series};
use crate::palette::Rgb;
use crate::units::format_sig;

/// The figure's size in CSS px (the PNG's at 1×).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Size {
    /// Width (px).
    pub width: f64,
    /// Height (px).
    pub height: f64,
}

impl Default for Size {
    fn default() -> Self {
        Self {
            width: 900.0,
            height: 520.0,
        }
    }
}

const MARGIN_LEFT: f64 = 78.0;
const MARGIN_TOP: f64 = 34.0;
const MARGIN_BOTTOM: f64 = 52.0;
const LEGEND_WIDTH: f64 = 270.0;
const FONT: &str = "Ubuntu, 'Ubuntu Light', 'DejaVu Sans', Arial, sans-serif";

/// The plot area in px and the data range it maps.
struct Frame {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    /// `[x_min, x_max, y_min, y_max]` in axis units (log10 of the value on a log axis).
    range: [f64; 4],
    log: [bool; 2],
}

impl Frame {
    fn px(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        let u = if self.log[0] { x.log10() } else { x };
        let v = if self.log[1] { y.log10() } else { y };
        let [x0, x1, y0, y1] = self.range;
        [
            self.left + (u - x0) / (x1 - x0) * self.width,
            self.top + (1.0 - (v - y0) / (y1 - y0)) * self.height,
        ]
    }
}

/// Escapes text for XML content and attribute values.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The colour on white paper: the window's colour, but the pale ones (made for its dark
/// background: the reference's grey, a pin's yellow) darkened until they read on white.
#[must_use]
pub fn ink(rgb: Rgb) -> String {
    let luminance =
        0.299 * f64::from(rgb[0]) + 0.587 * f64::from(rgb[1]) + 0.114 * f64::from(rgb[2]);
    let k = if luminance > 150.0 {
        150.0 / luminance
    } else {
        1.0
    };
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let c = rgb.map(|v| (f64::from(v) * k).round() as u8);
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Round numbers across `lo…hi` (about six), for a linear axis.
fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span <= 0.0 || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / 6.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * decade);
    // Finite and ≤ about six steps apart: the casts keep every value.
    #[allow(clippy::cast_possible_truncation)]
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    #[allow(clippy::cast_precision_loss)]
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Decades (and 2, 5 within a range under two decades) across `lo…hi` (log10 units).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    // Decades of finite plotted values: well inside i32.
    #[allow(clippy::cast_possible_truncation)]
    let (first, last) = (lo.floor() as i32, hi.ceil() as i32);
    let mantissas: &[f64] = if hi - lo < 2.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    (first..=last)
        .flat_map(|k| mantissas.iter().map(move |m| (m * 10f64.powi(k)).log10()))
        .filter(|t| *t >= lo - 1e-9 && *t <= hi + 1e-9)
        .collect()
}

/// The padded axis range of `[lo, hi]` (5 % each side; a flat curve gets ±1 or ±5 %).
fn padded(lo: f64, hi: f64) -> [f64; 2] {
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        [lo - pad, hi + pad]
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        [lo - pad, hi + pad]
    }
}

fn frame(figure: &Figure, size: Size) -> Frame {
    let legend = figure.series.iter().any(|s| !s.name.is_empty());
    let right = if legend { LEGEND_WIDTH } else { 20.0 };
    let b = figure.data_bounds().unwrap_or([0.0, 1.0, 0.0, 1.0]);
    let axis = |lo: f64, hi: f64, log: bool| {
        if log {
            let [a, b] = [lo.log10(), hi.log10()];
            if b > a {
                [a - 0.02 * (b - a), b + 0.02 * (b - a)]
            } else {
                [a - 0.5, b + 0.5]
            }
        } else {
            padded(lo, hi)
        }
    };
    let [x0, x1] = axis(b[0], b[1], figure.x.log);
    let [y0, y1] = axis(b[2], b[3], figure.y.log);
    Frame {
        left: MARGIN_LEFT,
        top: MARGIN_TOP,
        width: (size.width - MARGIN_LEFT - right).max(40.0),
        height: (size.height - MARGIN_TOP - MARGIN_BOTTOM).max(40.0),
        range: [x0, x1, y0, y1],
        log: [figure.x.log, figure.y.log],
    }
}

/// A tick's label: decades by their value; linear ticks with the decimals their
/// spacing `step` needs (50 → "50", 0.05 → "0.05", 2.5 → "2.5").
fn tick_label(t: f64, log: bool, step: f64) -> String {
    if log {
        return format_sig(10f64.powf(t), 2);
    }
    if t.abs() < 1e-9 * step.abs().max(f64::MIN_POSITIVE) {
        return "0".to_string();
    }
    if !(1e-5..1e7).contains(&t.abs()) {
        return format!("{t:.2e}");
    }
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let decimals = (-(step.abs().log10()) + 0.999).floor().clamp(0.0, 10.0) as usize;
    format!("{t:.decimals$}")
}

/// The spacing of `ticks` (1 when fewer than two).
fn spacing(ticks: &[f64]) -> f64 {
    match ticks {
        [a, b, ..] => b - a,
        _ => 1.0,
    }
}

/// A legend entry's text: at most 34 characters, so that it fits its column in any
/// sans-serif font (the full name stays in the series' `data-name`).
fn legend_text(name: &str) -> String {
    if name.chars().count() > 34 {
        format!("{}…", name.chars().take(33).collect::<String>())
    } else {
        name.to_string()
    }
}

fn axes(out: &mut String, f: &Frame, figure: &Figure) {
    let (right, bottom) = (f.left + f.width, f.top + f.height);
    let _ = write!(
        out,
        "<rect class=\"plot-area\" x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"#ffffff\" stroke=\"#444444\" stroke-width=\"1\"/>",
        f.left, f.top, f.width, f.height
    );
    let [x0, x1, y0, y1] = f.range;
    let xt = if f.log[0] {
        log_ticks(x0, x1)
    } else {
        linear_ticks(x0, x1)
    };
    let yt = if f.log[1] {
        log_ticks(y0, y1)
    } else {
        linear_ticks(y0, y1)
    };
    out.push_str("<g class=\"ticks\" font-size=\"11\" fill=\"#333333\">");
    let (xs, ys) = (spacing(&xt), spacing(&yt));
    for t in xt {
        let x = f.left + (t - x0) / (x1 - x0) * f.width;
        let _ = write!(
            out,
            "<line x1=\"{x:.2}\" y1=\"{:.2}\" x2=\"{x:.2}\" y2=\"{bottom:.2}\" stroke=\"#e0e0e0\"/><text x=\"{x:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>",
            f.top,
            bottom + 15.0,
            escape(&tick_label(t, f.log[0], xs))
        );
    }
    for t in yt {
        let y = f.top + (1.0 - (t - y0) / (y1 - y0)) * f.height;
        let _ = write!(
            out,
            "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{right:.2}\" y2=\"{y:.2}\" stroke=\"#e0e0e0\"/><text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{}</text>",
            f.left,
            f.left - 6.0,
            y + 4.0,
            escape(&tick_label(t, f.log[1], ys))
        );
    }
    out.push_str("</g>");
    let _ = write!(
        out,
        "<text class=\"x-label\" x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\" font-size=\"13\">{}</text>",
        f.left + f.width / 2.0,
        bottom + 38.0,
        escape(&figure.x.label)
    );
    let (cx, cy) = (16.0, f.top + f.height / 2.0);
    let _ = write!(
        out,
        "<text class=\"y-label\" x=\"{cx}\" y=\"{cy:.2}\" text-anchor=\"middle\" font-size=\"13\" transform=\"rotate(-90 {cx} {cy:.2})\">{}</text>",
        escape(&figure.y.label)
    );
}

fn join(values: impl Iterator<Item = f64>) -> String {
    let mut s = String::new();
    for (k, v) in values.enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{v}");
    }
    s
}

fn series(out: &mut String, f: &Frame, figure: &Figure, k: usize, s: &Series) {
    let finite: Vec<[f64; 2]> = s
        .points
        .iter()
        .copied()
        .filter(|p| figure.drawable(*p))
        .collect();
    let colour = ink(s.color);
    let _ = write!(
        out,
        "<g class=\"series\" id=\"series-{k}\" data-name=\"{}\" data-x=\"{}\" data-y=\"{}\">",
        escape(&s.name),
        join(finite.iter().map(|p| p[0])),
        join(finite.iter().map(|p| p[1]))
    );
    match s.mark {
        Mark::Line { width, dashed } => {
            let dash = if dashed {
                " stroke-dasharray=\"6 4\""
            } else {
                ""
            };
            // A non-finite point breaks the line.
            for run in s
                .points
                .split(|p| !figure.drawable(*p))
                .filter(|r| !r.is_empty())
            {
                let pts = run.iter().map(|p| {
                    let [x, y] = f.px(*p);
                    format!("{x:.2},{y:.2}")
                });
                let _ = write!(
                    out,
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"{dash}/>",
                    pts.collect::<Vec<_>>().join(" ")
                );
            }
        }
        Mark::Points { radius, filled } => {
            for p in &finite {
                let [x, y] = f.px(*p);
                if filled {
                    let _ = write!(
                        out,
                        "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{radius}\" fill=\"{colour}\"/>"
                    );
                } else {
                    let r = f64::from(radius);
                    let _ = write!(
                        out,
                        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.2\"/>",
                        x - r,
                        y - r,
                        2.0 * r,
                        2.0 * r
                    );
                }
            }
        }
        Mark::Area => {
            let pts = finite.iter().map(|p| {
                let [x, y] = f.px(*p);
                format!("{x:.2},{y:.2}")
            });
            let _ = write!(
                out,
                "<polygon points=\"{}\" fill=\"{colour}\" fill-opacity=\"0.22\" stroke=\"none\"/>",
                pts.collect::<Vec<_>>().join(" ")
            );
        }
    }
    out.push_str("</g>");
}

fn legend(out: &mut String, f: &Frame, figure: &Figure) {
    let x = f.left + f.width + 14.0;
    out.push_str("<g class=\"legend\" font-size=\"12\" fill=\"#222222\">");
    for (row, s) in figure
        .series
        .iter()
        .filter(|s| !s.name.is_empty())
        .enumerate()
    {
        let y = f.top + 10.0 + 18.0 * row as f64;
        let colour = ink(s.color);
        let swatch = match s.mark {
            Mark::Line { width, dashed } => format!(
                "<line x1=\"{x:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\" stroke=\"{colour}\" stroke-width=\"{width}\"{}/>",
                x + 22.0,
                if dashed {
                    " stroke-dasharray=\"6 4\""
                } else {
                    ""
                }
            ),
            Mark::Points { filled: true, .. } => {
                format!(
                    "<circle cx=\"{:.2}\" cy=\"{y:.2}\" r=\"3\" fill=\"{colour}\"/>",
                    x + 11.0
                )
            }
            Mark::Points { filled: false, .. } => format!(
                "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"6\" height=\"6\" fill=\"none\" stroke=\"{colour}\"/>",
                x + 8.0,
                y - 3.0
            ),
            Mark::Area => format!(
                "<rect x=\"{x:.2}\" y=\"{:.2}\" width=\"22\" height=\"8\" fill=\"{colour}\" fill-opacity=\"0.3\"/>",
                y - 4.0
            ),
        };
        let _ = write!(
            out,
            "{swatch}<text x=\"{:.2}\" y=\"{:.2}\">{}</text>",
            x + 28.0,
            y + 4.0,
            escape(&legend_text(&s.name))
        );
    }
    out.push_str("</g>");
}

/// The figure as a standalone SVG document of `size`.
#[must_use]
pub fn to_svg(figure: &Figure, size: Size) -> String {
    let f = frame(figure, size);
    let mut out = String::new();
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\">",
        w = size.width,
        h = size.height
    );
    let _ = write!(out, "<title>{}</title>", escape(&figure.title));
    let _ = write!(
        out,
        "<rect width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>",
        size.width, size.height
    );
    let _ = write!(
        out,
        "<text class=\"title\" x=\"{:.2}\" y=\"22\" font-size=\"15\" font-weight=\"bold\" fill=\"#111111\">{}</text>",
        f.left,
        escape(&figure.title)
    );
    axes(&mut out, &f, figure);
    for (k, s) in figure.series.iter().enumerate() {
        series(&mut out, &f, figure, k, s);
    }
    legend(&mut out, &f, figure);
    out.push_str("</svg>\n");
    out
}

/// Figures stacked one above the other in one SVG (the Bode diagram's two panes): each
/// pane is the figure's own SVG, nested at its offset.
#[must_use]
pub fn stacked_svg(figures: &[Figure], pane: Size) -> String {
    if let [one] = figures {
        return to_svg(one, pane);
    }
    let height = pane.height * figures.len() as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\" width=\"{w}\" height=\"{height}\" viewBox=\"0 0 {w} {height}\">",
        w = pane.width
    );
    for (k, f) in figures.iter().enumerate() {
        let inner = to_svg(f, pane).replacen(
            "<svg ",
            &format!("<svg y=\"{}\" ", pane.height * k as f64),
            1,
        );
        s.push_str(inner.trim_end());
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::figure::model::{Axis, Series};

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            linear_ticks(-0.3, 10.2),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        let t = log_ticks(0.0, 1.5);
        let v: Vec<f64> = t
            .iter()
            .map(|t| (10f64.powf(*t) * 1e6).round() / 1e6)
            .collect();
        assert_eq!(v, vec![1.0, 2.0, 5.0, 10.0, 20.0]);
    }

    #[test]
    fn data_attributes_give_the_points_back_and_nan_breaks_the_line() {
        let fig =
            Figure::new("t", Axis::linear("x [mm]"), Axis::linear("y [bar]")).with(Series::line(
                "a <b>",
                [1, 2, 3],
                vec![[0.1, 1.0 / 3.0], [f64::NAN, 1.0], [2.0, -1e-7], [3.0, 4.0]],
            ));
        let svg = to_svg(&fig, Size::default());
        assert!(svg.contains("data-x=\"0.1 2 3\""), "{svg}");
        assert!(
            svg.contains(&format!("data-y=\"{} -0.0000001 4\"", 1.0 / 3.0)),
            "{svg}"
        );
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("a &lt;b&gt;"));
    }

    #[test]
    fn tick_labels_carry_the_decimals_of_their_spacing() {
        assert_eq!(tick_label(50.0, false, 50.0), "50");
        assert_eq!(tick_label(-100.0, false, 50.0), "-100");
        assert_eq!(tick_label(0.15, false, 0.05), "0.15");
        assert_eq!(tick_label(2.5, false, 0.5), "2.5");
        assert_eq!(tick_label(1e-17, false, 0.1), "0");
        assert_eq!(tick_label(1.0, true, 1.0), "10");
    }

    #[test]
    fn pale_colours_are_darkened_on_paper() {
        assert_eq!(ink([66, 135, 245]), "#4287f5");
        assert_ne!(ink([200, 200, 200]), "#c8c8c8");
    }
}
