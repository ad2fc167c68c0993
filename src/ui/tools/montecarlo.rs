//! The tolerance Monte Carlo's view model: the drivers' rank sorts, the pass counts and
//! every histogram, built once on the worker that ran the samples, never in a frame.

use std::time::Duration;

use crate::analysis::Progress;
use crate::analysis::SpeedReference;
use crate::analysis::explore::montecarlo::{self, McError, McOptions, McResult, Threads};
use crate::design::Design;

/// Bins of each item's histogram.
const HISTOGRAM_BINS: usize = 30;
/// Tolerances shown in the drivers table.
const DRIVERS_SHOWN: usize = 8;

/// How often a running Monte Carlo's result so far is rebuilt for the tab (within the
/// 250 ms the window promises).
pub const GROWING_EVERY: Duration = Duration::from_millis(200);

/// Runs the Monte Carlo of `nominal` on every core but one (the window keeps one to draw),
/// handing `growing` the view of the samples so far every [`GROWING_EVERY`] (built here,
/// on the worker, never in a frame); the whole result and its view at the end.
///
/// # Errors
/// The run's ([`montecarlo::stream`]), [`McError::Cancelled`] when cancelled.
pub fn run_growing(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
    progress: &Progress,
    growing: &dyn Fn(McView),
) -> Result<(McResult, McView), McError> {
    let m = montecarlo::stream(
        nominal,
        reference,
        options,
        Threads::all_but_one(),
        &progress.cancel,
        &progress.done,
        |prepared, rows| {
            montecarlo::collect(
                prepared,
                options,
                rows,
                Some(GROWING_EVERY),
                &mut |so_far| growing(McView::new(so_far)),
            )
        },
    )?;
    let view = McView::new(&m);
    Ok((m, view))
}

/// Everything the Monte Carlo view draws, built once from a result.
#[derive(Clone, Debug, PartialEq)]
pub struct McView {
    /// The heading line (samples, overall pass rate).
    pub header: String,
    /// (item text, pass rate % or `None` where never computed), in sheet order.
    pub rates: Vec<(String, Option<f64>)>,
    /// Samples that fail at least one item.
    pub failing: usize,
    /// All samples.
    pub samples: usize,
    /// The tolerances that drive failures most (Spearman ρ), strongest first; empty
    /// when no tolerance can be ranked (all or no samples fail).
    pub drivers: Vec<(crate::design::Param, f64)>,
    /// One plot per item, in sheet order.
    pub items: Vec<ItemView>,
}

/// One item's plot.
#[derive(Clone, Debug, PartialEq)]
pub enum ItemView {
    /// No sample computed it.
    NotComputed(String),
    /// No numeric bound, or a value that does not vary: passing / failing samples.
    PassFail {
        /// Item text.
        text: String,
        /// Passing samples.
        pass: usize,
        /// Failing samples.
        fail: usize,
    },
    /// A histogram with its limits.
    Histogram(Histogram),
}

/// An item's histogram, split by the samples' own verdicts, with its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// Item text.
    pub text: String,
    /// Unit of the values.
    pub unit: String,
    /// Passing bars: (bin centre, count).
    pub pass: Vec<(f64, f64)>,
    /// Failing bars: (bin centre, count, stacked on this many passing samples).
    pub fail: Vec<(f64, f64, f64)>,
    /// Drawn width of a bar (value units).
    pub bar_width: f64,
    /// The view's span: the samples and the limits, with a margin.
    pub view: (f64, f64),
    /// Lowest and highest allowed value.
    pub bounds: (Option<f64>, Option<f64>),
}

impl McView {
    /// The view of `m`: pass rates, drivers and every item's histogram.
    #[must_use]
    pub fn new(m: &McResult) -> Self {
        let summary = m.summary();
        let failing = m.samples.iter().filter(|s| !s.passes()).count();
        let rankable = failing > 0 && failing < m.samples.len();
        let mut drivers = if rankable {
            summary.failure_drivers(&m.tolerances)
        } else {
            Vec::new()
        };
        drivers.truncate(DRIVERS_SHOWN);
        Self {
            header: format!(
                "{} samples: overall pass rate {:.1} % (every item of the sheet; the closed loop with the quasi-static model)",
                m.samples.len(),
                summary.overall_pass_rate()
            ),
            rates: m
                .items
                .iter()
                .enumerate()
                .map(|(k, item)| (item.text.clone(), summary.pass_rate(k)))
                .collect(),
            failing,
            samples: m.samples.len(),
            drivers,
            items: (0..m.items.len())
                .map(|k| ItemView::new(m, summary.pass_count(k), k))
                .collect(),
        }
    }
}

impl ItemView {
    /// Item `k` of the sheet over the samples: a histogram with its limits, or — for an
    /// item without a numeric bound (the Bode template) or whose value does not vary — a
    /// pass/fail bar.
    fn new(m: &McResult, (pass, computed): (usize, usize), k: usize) -> Self {
        let item = &m.items[k];
        if computed == 0 {
            return Self::NotComputed(format!("{}: not computed", item.text));
        }
        let values = m.values(k);
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        // A value that does not vary (to rounding) has no histogram: a pass/fail bar.
        let varies = hi - lo > 1e-9 * hi.abs().max(lo.abs()).max(1e-12);
        let Some((min, max)) = item.bounds.filter(|_| varies) else {
            return Self::PassFail {
                text: item.text.clone(),
                pass,
                fail: computed - pass,
            };
        };
        // Each bin split by the samples' own verdicts (a bin may straddle a limit).
        let (centres, pass_counts, fail_counts) = m.histogram_by_verdict(k, HISTOGRAM_BINS);
        let width = if centres.len() > 1 {
            centres[1] - centres[0]
        } else {
            1.0
        };
        let span_lo = min.map_or(lo, |b| b.min(lo));
        let span_hi = max.map_or(hi, |b| b.max(hi));
        let margin = 0.08 * (span_hi - span_lo).max(f64::EPSILON);
        let view = (span_lo - margin, span_hi + margin);
        Self::Histogram(Histogram {
            text: item.text.clone(),
            unit: item.unit.clone(),
            pass: centres
                .iter()
                .zip(&pass_counts)
                .filter(|(_, n)| **n > 0)
                .map(|(c, n)| (*c, *n as f64))
                .collect(),
            fail: centres
                .iter()
                .zip(pass_counts.iter().zip(&fail_counts))
                .filter(|(_, (_, n))| **n > 0)
                .map(|(c, (p, n))| (*c, *n as f64, *p as f64))
                .collect(),
            // Bars stay visible when the samples are narrow beside a distant limit.
            bar_width: (width * 0.95).max((view.1 - view.0) / 150.0),
            view,
            bounds: (min, max),
        })
    }
}
