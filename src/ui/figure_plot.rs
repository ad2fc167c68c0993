//! The window's one renderer of figures (SPEC §19): a [`Figure`] of
//! `export::figure` drawn into an egui plot as lines, markers and filled bands (a log
//! axis through log10, as the window's log plots are), so that the window, `plot` and
//! `review` draw the same series from the same numbers. A [`Recorder`] draws a plot's
//! series and keeps them as its figure, for the plots without a builder of their own.

use egui_plot::{FilledArea, Line, LineStyle, MarkerShape, PlotPoints, PlotUi, Points};

use super::widgets::color;
use crate::export::figure::model::{Axis, Figure, Mark, Series};

/// How much of its colour a band's fill keeps (the band behind the curves).
const AREA_ALPHA: f32 = 0.2;

/// A point in the plot's coordinates: log10 on a log axis; `None` where the axis cannot
/// show it (non-finite, or not above 0 on a log axis).
fn to_plot(x_log: bool, y_log: bool, [x, y]: [f64; 2]) -> Option<[f64; 2]> {
    let axis = |v: f64, log: bool| match (log, v.is_finite()) {
        (_, false) => None,
        (true, true) => (v > 0.0).then(|| v.log10()),
        (false, true) => Some(v),
    };
    Some([axis(x, x_log)?, axis(y, y_log)?])
}

/// The runs of drawable points of a line (a non-drawable point breaks it).
fn runs(points: &[[f64; 2]], x_log: bool, y_log: bool) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
    for p in points {
        match to_plot(x_log, y_log, *p) {
            Some(q) => {
                if let Some(run) = out.last_mut() {
                    run.push(q);
                }
            }
            None => {
                if out.last().is_some_and(|r| !r.is_empty()) {
                    out.push(Vec::new());
                }
            }
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Draws one series on axes `x`, `y` (their scales).
pub fn draw_series(plot_ui: &mut PlotUi<'_>, x: &Axis, y: &Axis, s: &Series) {
    let c = color(s.color);
    match s.mark {
        Mark::Line { width, dashed } => {
            for run in runs(&s.points, x.log, y.log) {
                let mut line = Line::new(s.name.clone(), PlotPoints::from(run))
                    .color(c)
                    .width(width);
                if dashed {
                    line = line.style(LineStyle::dashed_dense());
                }
                plot_ui.line(line);
            }
        }
        Mark::Points { radius, filled } => {
            let pts: Vec<[f64; 2]> = s
                .points
                .iter()
                .filter_map(|p| to_plot(x.log, y.log, *p))
                .collect();
            let shape = if filled {
                MarkerShape::Circle
            } else {
                MarkerShape::Square
            };
            plot_ui.points(
                Points::new(s.name.clone(), pts)
                    .color(c)
                    .radius(radius)
                    .shape(shape)
                    .filled(filled),
            );
        }
        Mark::Area => {
            // Along the lower edge, then back along the upper edge.
            let n = s.points.len() / 2;
            let (along, back) = s.points.split_at(n);
            let mut xs = Vec::with_capacity(n);
            let (mut lo, mut hi) = (Vec::with_capacity(n), Vec::with_capacity(n));
            for (a, b) in along.iter().zip(back.iter().rev()) {
                if let (Some(a), Some(b)) = (to_plot(x.log, y.log, *a), to_plot(x.log, y.log, *b)) {
                    xs.push(a[0]);
                    lo.push(a[1]);
                    hi.push(b[1]);
                }
            }
            if !xs.is_empty() {
                plot_ui.add(
                    FilledArea::new(s.name.clone(), &xs, &lo, &hi)
                        .fill_color(c.gamma_multiply(AREA_ALPHA)),
                );
            }
        }
    }
}

/// Draws every series of `figure`, first below.
pub fn draw(plot_ui: &mut PlotUi<'_>, figure: &Figure) {
    for s in &figure.series {
        draw_series(plot_ui, &figure.x, &figure.y, s);
    }
}

/// A plot's figure as it is drawn: each series is drawn and recorded, so that a plot
/// has one list of series, the one its *Save plot as* writes.
#[derive(Clone, Debug)]
pub struct Recorder {
    /// What has been drawn so far.
    pub figure: Figure,
}

impl Recorder {
    /// An empty figure with these title and axes.
    #[must_use]
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            figure: Figure::new(title, x, y),
        }
    }

    /// Draws `series` and records it.
    pub fn add(&mut self, plot_ui: &mut PlotUi<'_>, series: Series) {
        draw_series(plot_ui, &self.figure.x, &self.figure.y, &series);
        self.figure.series.push(series);
    }

    /// Draws and records a vertical line at `x` over `y_range` (the figure has no
    /// unbounded lines: a segment where the data are).
    pub fn vline(&mut self, plot_ui: &mut PlotUi<'_>, series: Series, x: f64, y_range: [f64; 2]) {
        self.add(
            plot_ui,
            Series {
                points: vec![[x, y_range[0]], [x, y_range[1]]],
                ..series
            },
        );
    }

    /// The y range of what has been recorded (for [`Self::vline`]), `[0, 1]` when empty.
    #[must_use]
    pub fn y_range(&self) -> [f64; 2] {
        self.figure
            .data_bounds()
            .map_or([0.0, 1.0], |b| [b[2], b[3]])
    }

    /// The x range of what has been recorded, `[0, 1]` when empty.
    #[must_use]
    pub fn x_range(&self) -> [f64; 2] {
        self.figure
            .data_bounds()
            .map_or([0.0, 1.0], |b| [b[0], b[1]])
    }
}
