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
    /// Pass rate (%) of each item over the samples where it was computed.
    #[must_use]
    pub fn pass_rates(&self) -> Vec<(String, Option<f64>)> {
        self.items
            .iter()
            .enumerate()
            .map(|(k, item)| {
                let (pass, n) = self.pass_count(k);
                (
                    item.id.clone(),
                    (n > 0).then(|| 100.0 * pass as f64 / n as f64),
                )
            })
            .collect()
    }

    /// (passing, computed) samples of item `k`.
    #[must_use]
    pub fn pass_count(&self, k: usize) -> (usize, usize) {
        let (mut pass, mut n) = (0usize, 0usize);
        for s in &self.samples {
            match s.verdicts.get(k) {
                Some(Verdict::Pass) => {
                    pass += 1;
                    n += 1;
                }
                Some(Verdict::Fail) => n += 1,
                _ => {}
            }
        }
        (pass, n)
    }

    /// Overall pass rate (%).
    #[must_use]
    pub fn overall_pass_rate(&self) -> f64 {
        if self.samples.is_empty() {
            return 0.0;
        }
        100.0 * self.samples.iter().filter(|s| s.passes()).count() as f64
            / self.samples.len() as f64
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

    /// Spearman rank correlation of each tolerance with failing (1) / passing (0): the
    /// tolerances that drive failures most, strongest first.
    #[must_use]
    pub fn failure_drivers(&self) -> Vec<(Param, f64)> {
        let fail: Vec<f64> = self
            .samples
            .iter()
            .map(|s| f64::from(u8::from(!s.passes())))
            .collect();
        let mut v: Vec<(Param, f64)> = self
            .tolerances
            .iter()
            .enumerate()
            .filter(|(_, t)| !t.dist.is_zero())
            .map(|(i, t)| {
                let x: Vec<f64> = self.samples.iter().map(|s| s.deviations[i]).collect();
                (t.param, spearman(&x, &fail))
            })
            .collect();
        v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        v
    }
}
