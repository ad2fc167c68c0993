//! A figure as plain data (SPEC §19): what a plot shows — its title, its axes with their
//! units, its series with their names, colours and points — so that the window's *Save
//! plot as PNG / SVG*, the `plot` command and the `review` document draw the same
//! curves from the same numbers. No UI crate here.

use crate::palette::Rgb;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mark {
    /// A polyline through the points, in order.
    Line {
        /// Stroke width (px at 1×).
        width: f32,
        /// Dashed (limits, references, ghosts) or solid.
        dashed: bool,
    },
    /// One marker per point.
    Points {
        /// Marker radius (px at 1×).
        radius: f32,
        /// Filled disc, or an open square (measurements).
        filled: bool,
    },
    /// A filled region: the points run along its lower edge and back along its upper
    /// edge (a band around a curve), closed.
    Area,
}

/// One series of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Its legend entry.
    pub name: String,
    /// Its colour.
    pub color: Rgb,
    /// How it is drawn.
    pub mark: Mark,
    /// Its points `[x, y]` in the axes' units (a log axis holds the values, not their
    /// logarithms). Non-finite points break a line and are never drawn.
    pub points: Vec<[f64; 2]>,
}

impl Series {
    /// A solid line of width 2.
    #[must_use]
    pub fn line(name: impl Into<String>, color: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            name: name.into(),
            color,
            mark: Mark::Line {
                width: 2.0,
                dashed: false,
            },
            points,
        }
    }

    /// A dashed line of width 1.5 (references, limits, ghosts).
    #[must_use]
    pub fn dashed(name: impl Into<String>, color: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            mark: Mark::Line {
                width: 1.5,
                dashed: true,
            },
            ..Self::line(name, color, points)
        }
    }

    /// Open square markers (measured data).
    #[must_use]
    pub fn measured(name: impl Into<String>, color: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            mark: Mark::Points {
                radius: 2.5,
                filled: false,
            },
            ..Self::line(name, color, points)
        }
    }

    /// Filled disc markers.
    #[must_use]
    pub fn points(name: impl Into<String>, color: Rgb, points: Vec<[f64; 2]>) -> Self {
        Self {
            mark: Mark::Points {
                radius: 3.0,
                filled: true,
            },
            ..Self::line(name, color, points)
        }
    }

    /// A band between `lower` and `upper` over the same `x`.
    #[must_use]
    pub fn band(
        name: impl Into<String>,
        color: Rgb,
        x: &[f64],
        lower: &[f64],
        upper: &[f64],
    ) -> Self {
        let along = x.iter().zip(lower).map(|(&a, &b)| [a, b]);
        let back = x.iter().zip(upper).rev().map(|(&a, &b)| [a, b]);
        Self {
            name: name.into(),
            color,
            mark: Mark::Area,
            points: along.chain(back).collect(),
        }
    }
}

/// An axis: its title with the unit, and its scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The title, unit included: `"spool opening X [% of x_max]"`.
    pub label: String,
    /// Logarithmic (decades) or linear.
    pub log: bool,
}

impl Axis {
    /// A linear axis.
    #[must_use]
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: false,
        }
    }

    /// A logarithmic axis.
    #[must_use]
    pub fn log(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: true,
        }
    }
}

/// A whole figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Its title (the design's name or the plot's subject).
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// The series, drawn in order (the first below).
    pub series: Vec<Series>,
}

impl Figure {
    /// An empty figure with these axes.
    #[must_use]
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
        }
    }

    /// Adds a series (builder style).
    #[must_use]
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The smallest and largest drawable x and y (`[x_min, x_max, y_min, y_max]`), with
    /// log axes' non-positive values left out; `None` when nothing is drawable.
    #[must_use]
    pub fn data_bounds(&self) -> Option<[f64; 4]> {
        let mut b = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in self.series.iter().flat_map(|s| &s.points) {
            if self.drawable(*p) {
                b = [
                    b[0].min(p[0]),
                    b[1].max(p[0]),
                    b[2].min(p[1]),
                    b[3].max(p[1]),
                ];
            }
        }
        (b[0] <= b[1] && b[2] <= b[3]).then_some(b)
    }

    /// Whether a point can be drawn on these axes.
    #[must_use]
    pub fn drawable(&self, [x, y]: [f64; 2]) -> bool {
        x.is_finite() && y.is_finite() && (!self.x.log || x > 0.0) && (!self.y.log || y > 0.0)
    }
}
