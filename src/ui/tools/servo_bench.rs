//! The servo-bench tool (SPEC §17): its files, the servo fit's job and view, the section's actions.

use crate::analysis::bench::servo_data::{MeasuredResponse, ServoSpeeds};
use crate::analysis::bench::servo_fit::{
    ServoFitError, ServoFitOptions, ServoFitResult, fit_servo,
};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};
use std::sync::Arc;

/// What the section asks of the app.
#[derive(Clone, Debug, PartialEq)]
pub enum ServoBenchAction {
    /// Pick a servo-speed CSV.
    LoadSpeeds,
    /// Pick a time-response CSV.
    LoadResponse,
    /// Fit with these options.
    Fit(ServoFitOptions),
    /// Cancel the running fit.
    Cancel,
    /// Put the fitted values in the design.
    Apply,
}

/// One plotted series `[x, y]`: measured points and the fitted model's line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Measured points.
    pub measured: Vec<[f64; 2]>,
    /// The model after the fit, at the same inputs.
    pub model: Vec<[f64; 2]>,
}

/// A fit with what the section draws.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoFitView {
    /// The fit.
    pub result: ServoFitResult,
    /// Speed against input, one series per (bodies, load).
    pub speeds: Vec<Series>,
    /// The input axis' label.
    pub input_axis: String,
    /// Rod position against time (ms, mm).
    pub response: Option<Series>,
}

impl ServoFitView {
    /// The view of `result`, the speeds' input axis named by `speeds`.
    #[must_use]
    pub fn new(result: ServoFitResult, speeds: Option<&ServoSpeeds>) -> Self {
        let mut series: Vec<Series> = Vec::new();
        for p in &result.speeds {
            let label = format!("{}, {} N", p.bodies.label(), p.load_n);
            let i = series
                .iter()
                .position(|s| s.label == label)
                .unwrap_or_else(|| {
                    series.push(Series {
                        label,
                        measured: vec![],
                        model: vec![],
                    });
                    series.len() - 1
                });
            series[i].measured.push([p.input, p.measured_mm_s]);
            series[i].model.push([p.input, p.after_mm_s]);
        }
        for s in &mut series {
            s.model.sort_by(|a, b| a[0].total_cmp(&b[0]));
        }
        let response = (!result.response.is_empty()).then(|| Series {
            label: "rod".into(),
            measured: result
                .response
                .iter()
                .map(|r| [r.t_s * 1e3, r.measured_mm])
                .collect(),
            model: result
                .response
                .iter()
                .map(|r| [r.t_s * 1e3, r.after_mm])
                .collect(),
        });
        Self {
            input_axis: speeds.map_or_else(String::new, |s| {
                format!("{} [{}]", s.axis.column(), s.axis.unit())
            }),
            speeds: series,
            response,
            result,
        }
    }
}

/// The section's data (held by the store): the loaded files and the fit.
pub struct ServoBenchState {
    /// Loaded speeds.
    pub speeds: Option<Arc<ServoSpeeds>>,
    /// Loaded time response.
    pub response: Option<Arc<MeasuredResponse>>,
    /// The fit's worker and last result (with the design it started from).
    pub tool: DesignTool<ServoFitView, ServoFitError>,
}

impl Default for ServoBenchState {
    fn default() -> Self {
        Self {
            speeds: None,
            response: None,
            tool: DesignTool::new("servo fit"),
        }
    }
}

impl ServoBenchState {
    /// Starts the fit of `options` on `design` (cancelled if the design changes).
    pub fn start(&mut self, design: &Design, options: ServoFitOptions, wake: Wake) {
        let (speeds, response, d) = (self.speeds.clone(), self.response.clone(), design.clone());
        self.tool
            .start(design, options.lm.max_iterations, wake, move |p| {
                fit_servo(&d, speeds.as_deref(), response.as_deref(), &options, p)
                    .map(|r| ServoFitView::new(r, speeds.as_deref()))
            });
    }
}

impl super::WindowTool for ServoBenchState {
    fn name(&self) -> &'static str {
        self.tool.what()
    }
    fn poll(&mut self, tick: &super::Tick<'_>) -> Vec<super::ToolEvent> {
        self.tool.update(tick.design);
        Vec::new()
    }
    fn busy(&self) -> bool {
        self.tool.running.is_some()
    }
    fn progress(&self) -> Option<(usize, usize)> {
        self.tool.progress()
    }
    fn cancel(&mut self) {
        self.tool.cancel("stopped");
    }
}
