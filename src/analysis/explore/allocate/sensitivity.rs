//! What the allocation's search starts from: each tolerance's sensitivity at the
//! nominal, the uncertainty that holds an infeasible yield down, and the rounding of the
//! answer.

use std::sync::atomic::Ordering;

use rayon::prelude::*;

use super::evaluator::{AllocateError, Evaluator};
use super::path::Path;
use crate::analysis::explore::montecarlo::{Dist, evaluate_sample};
use crate::analysis::explore::tolerances::{ToleranceClass, ToleranceSet};
use crate::design::Param;
use crate::numerics::spearman;

/// The uncertainty most correlated with failing at scale `s` of `path`.
pub(super) fn uncertainty_holding(
    ev: &Evaluator<'_>,
    set: &ToleranceSet,
    path: &Path,
    s: f64,
) -> Option<(Param, f64)> {
    let fail: Vec<f64> = path
        .known
        .iter()
        .map(|k| f64::from(u8::from(s >= k.fail_at)))
        .collect();
    set.entries
        .iter()
        .enumerate()
        .filter(|(_, e)| e.class == ToleranceClass::Uncertainty && !e.tolerance.dist.is_zero())
        .map(|(i, e)| {
            let x: Vec<f64> = ev.base.iter().map(|d| d[i]).collect();
            (e.tolerance.param, spearman(&x, &fail))
        })
        .filter(|(_, rho)| rho.is_finite() && rho.abs() >= 0.05)
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
}

/// Per allocatable tolerance: the largest share of an item's margin at the nominal that
/// one unit of t takes (the nominal moved alone to each end of the baseline deviation),
/// and that item.
pub(super) fn sensitivities(
    ev: &Evaluator<'_>,
    allocatable: &[(usize, f64)],
) -> Result<(Vec<f64>, Vec<Option<usize>>), AllocateError> {
    let nominal = &ev.prepared.nominal_sheet;
    let margins: Vec<Option<f64>> = nominal
        .iter()
        .zip(&ev.prepared.items)
        .map(|(s, item)| {
            let v = s.value?;
            let (lo, hi) = item.bounds?;
            let m = [lo.map(|l| v - l), hi.map(|h| h - v)]
                .into_iter()
                .flatten()
                .fold(f64::INFINITY, f64::min);
            let scale = [lo, hi]
                .into_iter()
                .flatten()
                .map(f64::abs)
                .fold(0.0, f64::max);
            m.is_finite().then(|| m.max(1e-3 * scale.max(1e-12)))
        })
        .collect();
    let results: Result<Vec<(f64, Option<usize>)>, AllocateError> = allocatable
        .par_iter()
        .map(|&(i, t0)| {
            let (lo, hi) = deviation_ends(&ev.tolerances[i].dist);
            let mut worst = (0.0, None);
            for end in [lo, hi] {
                if end == 0.0 {
                    continue;
                }
                let mut d = vec![0.0; ev.tolerances.len()];
                d[i] = end;
                let s = evaluate_sample(
                    ev.nominal,
                    ev.reference,
                    ev.options,
                    &ev.prepared,
                    &ev.tolerances,
                    d,
                )
                .map_err(AllocateError::MonteCarlo)?;
                ev.progress.fetch_add(1, Ordering::Relaxed);
                if s.invalid.is_some() {
                    // No valve at that end: the whole margin, whichever item.
                    if 1.0 / t0 > worst.0 {
                        worst = (1.0 / t0, None);
                    }
                    continue;
                }
                for (k, m) in margins.iter().enumerate() {
                    let (Some(m), Some(v0), v) = (m, nominal[k].value, s.values[k]) else {
                        continue;
                    };
                    if !v.is_finite() {
                        continue;
                    }
                    let share = (v - v0).abs() / m / t0;
                    if share > worst.0 {
                        worst = (share, Some(k));
                    }
                }
            }
            Ok(worst)
        })
        .collect();
    Ok(results?.into_iter().unzip())
}

/// The ends of a deviation: a uniform's `lo, hi`, ± the half-width of a normal one.
fn deviation_ends(d: &Dist) -> (f64, f64) {
    match *d {
        Dist::Uniform { lo, hi } => (lo, hi),
        Dist::Normal { .. } | Dist::TruncatedNormal { .. } => {
            let t = d.half_width();
            (-t, t)
        }
    }
}

/// `t` rounded down to three significant digits (a value that has three already stays).
pub(super) fn round_down_3(t: f64) -> f64 {
    if t <= 0.0 || !t.is_finite() {
        return t;
    }
    let step = 10f64.powf(t.log10().floor() - 2.0);
    let q = t / step;
    let q = if (q - q.round()).abs() < 1e-9 * q {
        q.round()
    } else {
        q.floor()
    };
    // Through its decimal text, so that it prints as the three digits it is.
    crate::units::format_sig(q * step, 3)
        .parse()
        .unwrap_or(q * step)
}

#[cfg(test)]
mod tests {
    #[test]
    fn three_digits_stay_and_more_round_down() {
        for (t, r) in [
            (0.7, 0.7),
            (1.15, 1.15),
            (2.3, 2.3),
            (4.1, 4.1),
            (0.005, 0.005),
            (1.2396, 1.23),
            (19.99, 19.9),
            (0.012_345, 0.0123),
        ] {
            assert_eq!(super::round_down_3(t), r, "{t}");
        }
    }
}
