//! The window's one renderer of figures (SPEC §19): a [`Figure`] of
//! `export::figure` drawn into an egui plot as lines, markers and filled bands (a log
//! axis through log10, as the window's log plots are), so that the window, `plot` and
//! `review` draw the same series from the same numbers. A [`Recorder`] draws a plot's
//! series and keeps them as its figure, for the plots without a builder of their own.

use egui_plot::{
    FilledArea, HLine, Line, LineStyle, MarkerShape, Plot, PlotPoints, PlotUi, Points, VLine,
};

use egui::Ui;

use super::plot_save;
use super::widgets::color;
use crate::export::figure::model::{Axis, Figure, Mark, Series};
use crate::palette::Rgb;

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

/// Points `[x, y]` of two columns.
#[must_use]
pub fn zip(x: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    x.iter().zip(y).map(|(a, b)| [*a, *b]).collect()
}

fn plot_x(figure: &Figure, x: f64) -> f64 {
    if figure.x.log { x.log10() } else { x }
}

/// A line of `width` (a [`Series::line`] of another width).
#[must_use]
pub fn line_of_width(
    name: impl Into<String>,
    rgb: Rgb,
    points: Vec<[f64; 2]>,
    width: f32,
) -> Series {
    Series {
        mark: Mark::Line {
            width,
            dashed: false,
        },
        ..Series::line(name, rgb, points)
    }
}

/// Markers of `radius`, filled discs or open squares.
#[must_use]
pub fn markers(
    name: impl Into<String>,
    rgb: Rgb,
    points: Vec<[f64; 2]>,
    radius: f32,
    filled: bool,
) -> Series {
    Series {
        mark: Mark::Points { radius, filled },
        ..Series::line(name, rgb, points)
    }
}

/// Draws every series of `figure`, first below.
pub fn draw(plot_ui: &mut PlotUi<'_>, figure: &Figure) {
    for s in &figure.series {
        draw_series(plot_ui, &figure.x, &figure.y, s);
    }
}

/// Shows `plot`, its series drawn and recorded by `add` into `recorder`, then offers
/// *Save {name}…* of what was recorded; returns what `add` returns.
pub fn show_recorded<R>(
    ui: &mut Ui,
    plot: Plot<'_>,
    mut recorder: Recorder,
    name: &str,
    add: impl FnOnce(&mut PlotUi<'_>, &mut Recorder) -> R,
) -> R {
    let shown = plot.show(ui, |plot_ui| add(plot_ui, &mut recorder));
    plot_save::offer(ui, &shown.response, name, &recorder.figure);
    shown.inner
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

    /// Records `series` for an item the plot draws itself (a heatmap's cells as
    /// markers): the figure holds what the item shows.
    pub fn record(&mut self, series: Series) {
        self.figure.series.push(series);
    }

    /// Draws a dashed vertical line at `x` across the plot and records it as a dashed
    /// segment over the y range recorded so far (a figure has no unbounded line: call it
    /// after the data).
    pub fn vline(&mut self, plot_ui: &mut PlotUi<'_>, name: impl Into<String>, rgb: Rgb, x: f64) {
        let name = name.into();
        let [y0, y1] = self.y_range();
        plot_ui.vline(
            VLine::new(name.clone(), plot_x(&self.figure, x))
                .color(color(rgb))
                .style(LineStyle::dashed_dense()),
        );
        self.figure
            .series
            .push(Series::dashed(name, rgb, vec![[x, y0], [x, y1]]));
    }

    /// Draws a dashed horizontal line at `y` across the plot and records it as a dashed
    /// segment over the x range recorded so far (call it after the data).
    pub fn hline(&mut self, plot_ui: &mut PlotUi<'_>, name: impl Into<String>, rgb: Rgb, y: f64) {
        let name = name.into();
        let [x0, x1] = self.x_range();
        let on_plot = if self.figure.y.log { y.log10() } else { y };
        plot_ui.hline(
            HLine::new(name.clone(), on_plot)
                .color(color(rgb))
                .style(LineStyle::dashed_dense()),
        );
        self.figure
            .series
            .push(Series::dashed(name, rgb, vec![[x0, y], [x1, y]]));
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
