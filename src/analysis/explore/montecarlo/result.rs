//! What a Monte Carlo run gives: the sheet's items, the samples, and what is read from
//! them (pass rates, histograms by verdict, the tolerances that drive failures).

use crate::analysis::spec::Verdict;
use crate::design::Param;
use crate::numerics::{Bins, spearman};

use super::inputs::{McClosedLoop, Tolerance};

/// One item of the sheet as the Monte Carlo shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct McItem {
    /// Stable identifier, e.g. `dead_stroke`.
    pub id: String,
    /// Item text as on the sheet.
    pub text: String,
    /// Unit of the values.
    pub unit: String,
    /// The limits as lines on its histogram: (lowest allowed, highest allowed) in `unit`;
    /// `None` where the item has no numeric bound (the Bode template: pass/fail only).
    pub bounds: Option<(Option<f64>, Option<f64>)>,
}

/// One sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Deviations drawn, one per tolerance.
    pub deviations: Vec<f64>,
    /// Value per spec item in its unit (same order as [`McResult::items`]); NaN when not
    /// computed or the sample made no valid geometry.
    pub values: Vec<f64>,
    /// Verdict per spec item (same order); `Fail` for an invalid sample.
    pub verdicts: Vec<Verdict>,
    /// The sample failed validation (a combination that makes no geometry), with why.
    pub invalid: Option<String>,
}

impl Sample {
    /// True when no computed item failed.
    #[must_use]
    pub fn passes(&self) -> bool {
        self.invalid.is_none() && self.verdicts.iter().all(|v| *v != Verdict::Fail)
    }
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct McResult {
    /// Spec items, in sheet order.
    pub items: Vec<McItem>,
    /// Samples in index order.
    pub samples: Vec<Sample>,
    /// The index of the first sample in the whole run (0 unless a shard).
    pub first_sample: usize,
    /// The tolerances used.
    pub tolerances: Vec<Tolerance>,
    /// The closed loop the samples ran (transferometer and template), when they did.
    pub closed_loop: Option<McClosedLoop>,
}

impl McResult {
    /// What is read of the samples, in one pass (see [`McSummary`]).
    #[must_use]
    pub fn summary(&self) -> McSummary {
        let mut summary = McSummary::new(self.items.len(), self.tolerances.len());
        for s in &self.samples {
            summary.push(s);
        }
        summary
    }

    /// Pass rate (%) of each item over the samples where it was computed.
    #[must_use]
    pub fn pass_rates(&self) -> Vec<(String, Option<f64>)> {
        let summary = self.summary();
        self.items
            .iter()
            .enumerate()
            .map(|(k, item)| (item.id.clone(), summary.pass_rate(k)))
            .collect()
    }

    /// (passing, computed) samples of item `k`.
    #[must_use]
    pub fn pass_count(&self, k: usize) -> (usize, usize) {
        self.summary().pass_count(k)
    }

    /// Overall pass rate (%).
    #[must_use]
    pub fn overall_pass_rate(&self) -> f64 {
        self.summary().overall_pass_rate()
    }

    /// Values of item `k` over the samples where it was computed.
    #[must_use]
    pub fn values(&self, k: usize) -> Vec<f64> {
        self.samples
            .iter()
            .filter_map(|s| s.values.get(k).copied())
            .filter(|v| v.is_finite())
            .collect()
    }

    /// Histogram of item `k` over `bins` equal bins spanning its values, split by the
    /// samples' verdicts: (bin centres, passing counts, failing counts). Empty when no
    /// sample has a value.
    #[must_use]
    pub fn histogram_by_verdict(
        &self,
        k: usize,
        bins: usize,
    ) -> (Vec<f64>, Vec<usize>, Vec<usize>) {
        let Some(edges) = (bins > 0)
            .then(|| Bins::spanning(&self.values(k), bins))
            .flatten()
        else {
            return (Vec::new(), Vec::new(), Vec::new());
        };
        let (mut pass, mut fail) = (vec![0; bins], vec![0; bins]);
        for s in &self.samples {
            let (Some(&v), Some(&verdict)) = (s.values.get(k), s.verdicts.get(k)) else {
                continue;
            };
            if !v.is_finite() {
                continue;
            }
            let b = edges.index(v);
            match verdict {
                Verdict::Pass => pass[b] += 1,
                Verdict::Fail => fail[b] += 1,
                Verdict::NotComputed | Verdict::Info | Verdict::Declared | Verdict::Stated => {}
            }
        }
        (edges.centres(), pass, fail)
    }

    /// The tolerances that drive failures most, strongest first: see
    /// [`McSummary::failure_drivers`].
    #[must_use]
    pub fn failure_drivers(&self) -> Vec<(Param, f64)> {
        self.summary().failure_drivers(&self.tolerances)
    }
}

/// The failure drivers' rank correlations are taken over a run's first this many samples
/// (in index order): independent draws, so a random subset of the run, whose Spearman
/// coefficients have a standard error of about 1/√20 000 = 0.007; the memory of a
/// longer run's summary stays flat.
pub const DRIVER_SAMPLES: usize = 20_000;

/// What is read of a run's samples, gathered one row at a time ([`McSummary::push`]):
/// the pass counts, each item's mean and range, and the failure drivers over the first
/// [`DRIVER_SAMPLES`] samples. Its memory does not grow with the run past those: the
/// command line reads a run it streams through it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct McSummary {
    samples: usize,
    passing: usize,
    items: Vec<ItemTally>,
    /// The deviations of the first [`DRIVER_SAMPLES`] samples, one column per tolerance.
    deviations: Vec<Vec<f64>>,
    /// 1 for a failing sample, 0 for a passing one, beside `deviations`.
    failing: Vec<f64>,
}

/// One item's counts and values over the samples so far.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ItemTally {
    pass: usize,
    computed: usize,
    values: usize,
    sum: f64,
    min: f64,
    max: f64,
}

impl Default for ItemTally {
    fn default() -> Self {
        Self {
            pass: 0,
            computed: 0,
            values: 0,
            sum: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl McSummary {
    /// An empty summary of a run of `items` sheet items and `tolerances` tolerances.
    #[must_use]
    pub fn new(items: usize, tolerances: usize) -> Self {
        Self {
            items: vec![ItemTally::default(); items],
            deviations: vec![Vec::new(); tolerances],
            ..Self::default()
        }
    }

    /// Adds the next sample (in index order).
    pub fn push(&mut self, s: &Sample) {
        self.samples += 1;
        let passes = s.passes();
        self.passing += usize::from(passes);
        for (k, tally) in self.items.iter_mut().enumerate() {
            match s.verdicts.get(k) {
                Some(Verdict::Pass) => {
                    tally.pass += 1;
                    tally.computed += 1;
                }
                Some(Verdict::Fail) => tally.computed += 1,
                _ => {}
            }
            if let Some(&v) = s.values.get(k).filter(|v| v.is_finite()) {
                tally.values += 1;
                tally.sum += v;
                tally.min = tally.min.min(v);
                tally.max = tally.max.max(v);
            }
        }
        if self.failing.len() < DRIVER_SAMPLES {
            self.failing.push(f64::from(u8::from(!passes)));
            for (column, d) in self.deviations.iter_mut().zip(&s.deviations) {
                column.push(*d);
            }
        }
    }

    /// Samples summed.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Overall pass rate (%); 0 without samples.
    #[must_use]
    pub fn overall_pass_rate(&self) -> f64 {
        if self.samples == 0 {
            return 0.0;
        }
        100.0 * self.passing as f64 / self.samples as f64
    }

    /// (passing, computed) samples of item `k`.
    #[must_use]
    pub fn pass_count(&self, k: usize) -> (usize, usize) {
        self.items.get(k).map_or((0, 0), |t| (t.pass, t.computed))
    }

    /// Pass rate (%) of item `k` over the samples where it was computed; `None` where
    /// none was.
    #[must_use]
    pub fn pass_rate(&self, k: usize) -> Option<f64> {
        let (pass, n) = self.pass_count(k);
        (n > 0).then(|| 100.0 * pass as f64 / n as f64)
    }

    /// (mean, min, max) of item `k`'s finite values; `None` where it has none.
    #[must_use]
    pub fn value_stats(&self, k: usize) -> Option<(f64, f64, f64)> {
        let t = self.items.get(k).filter(|t| t.values > 0)?;
        Some((t.sum / t.values as f64, t.min, t.max))
    }

    /// How many samples the failure drivers are taken over: the first
    /// [`DRIVER_SAMPLES`] at most.
    #[must_use]
    pub fn driver_samples(&self) -> usize {
        self.failing.len()
    }

    /// Spearman rank correlation of each varying tolerance with failing (1) / passing (0)
    /// over [`McSummary::driver_samples`]: the tolerances that drive failures most,
    /// strongest first. `tolerances` are the run's, in the order of the deviations.
    #[must_use]
    pub fn failure_drivers(&self, tolerances: &[Tolerance]) -> Vec<(Param, f64)> {
        let mut v: Vec<(Param, f64)> = tolerances
            .iter()
            .zip(&self.deviations)
            .filter(|(t, _)| !t.dist.is_zero())
            .map(|(t, x)| (t.param, spearman(x, &self.failing)))
            .collect();
        v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        v
    }
}
