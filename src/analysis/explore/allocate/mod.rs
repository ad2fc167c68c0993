//! Tolerance allocation (SPEC §16): the cheapest manufacturing tolerances (E18,
//! `Σ a_i + b_i/t_i` within each process capability) whose yield — the share of valves
//! that pass every item of the sheet in force, closed loop and redundancy included, as
//! the Monte Carlo evaluates them — reaches a target.
//!
//! **Common random numbers.** One fixed set of draws (the Monte Carlo's at the baseline
//! tolerances, `options.mc.seed`): a tolerance of width `t_i` moves a sample by its
//! baseline deviation times `t_i / t_base,i`, the same random numbers at every `t`, so
//! the yield is a smooth function of `t` up to the sampling's granularity.
//!
//! **The search.** Along a path `t(s) = clamp(s·w, t_min, t_max)`, nondecreasing in the
//! scale `s`, the largest `s` whose yield holds the target is found by bisection; the
//! cheapest of two paths is kept: the baseline's own proportions (`w = t_base`: when the
//! baseline exceeds the target, this answer costs no more than the baseline), and the
//! proportions that minimise `Σ b_i/t_i` for a root-sum-square stack-up,
//! `w_i = (b_i / g_i²)^⅓`, with `g_i` the share of the tightest item's margin that a unit
//! of `t_i` takes at the nominal design (finite differences to the ends of the baseline
//! deviation). **Assumption**: a sample that passes at a scale passes at every smaller one
//! along the path (the passing region is star-shaped around the nominal), so a sample
//! already seen passing at a larger, or failing at a smaller scale, is not evaluated
//! again. The answer is then re-checked without that assumption: every sample of an
//! independent seed is evaluated at the allocated tolerances, with the 95 % Wilson lower
//! bound.
//!
//! **Importance sampling** (optional, [`Importance`]): the draws, of the common random
//! numbers and of the re-check, come from a defensive mixture widened towards the failure
//! boundary; every yield is then weighted, and the Wilson bound takes the effective sample
//! size in place of N. Off, the draws are the Monte Carlo's and every weight is 1.

mod evaluator;
mod path;
mod sensitivity;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

pub use super::importance::Importance;
use super::importance::{
    effective_sample_size, weighted_pct, weighted_share, yield_effective_sample_size,
};
use super::montecarlo::{McOptions, Sample, evaluate_sample, prepare};
use super::tolerances::{CostModel, ToleranceSet};
use crate::analysis::spec::Verdict;
use crate::analysis::statics::mixability::SpeedReference;
use crate::design::Design;
use crate::numerics::stats::wilson_lower_95_of;
pub use evaluator::AllocateError;
use evaluator::Evaluator;
use path::{Path, ranked};
use sensitivity::{round_down_3, sensitivities, uncertainty_holding};

/// The targets of the cost–yield curve (%).
pub const CURVE_TARGETS_PCT: [f64; 4] = [90.0, 95.0, 99.0, 99.9];

/// Options of an allocation.
#[derive(Clone, Debug, PartialEq)]
pub struct AllocateOptions {
    /// The yield to reach (%).
    pub target_yield_pct: f64,
    /// The Monte Carlo of each yield estimate: samples, seed (of the common random
    /// numbers), limits, closed loop, redundancy. Its `tolerances` are ignored: the set's
    /// are used.
    pub mc: McOptions,
    /// The seed of the independent re-check.
    pub check_seed: u64,
    /// The tolerances it starts from, with their classes and costs.
    pub set: ToleranceSet,
    /// The cost–yield curve's targets (%); empty: no curve.
    pub curve_targets_pct: Vec<f64>,
    /// The proposal of the draws ([`Importance::OFF`]: plain Monte Carlo).
    pub importance: Importance,
}

/// One point of the cost–yield curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// The target (%).
    pub target_yield_pct: f64,
    /// The target can be reached.
    pub feasible: bool,
    /// The cheapest cost found for it (cost units); the tightest tolerances' when not
    /// feasible.
    pub cost: f64,
    /// Its yield on the common random numbers (%).
    pub yield_pct: f64,
}

/// One manufacturing tolerance: baseline against allocated.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AllocatedTolerance {
    /// The parameter's file key.
    pub key: String,
    /// Baseline tolerance t (file unit).
    pub t_baseline: f64,
    /// Allocated tolerance t (file unit).
    pub t: f64,
    /// Baseline cost (cost units).
    pub cost_baseline: f64,
    /// Allocated cost (cost units).
    pub cost: f64,
    /// The spec item whose margin this tolerance takes most of at the nominal design.
    pub drives: Option<String>,
}

/// The answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    /// The target is reached (on the common random numbers).
    pub feasible: bool,
    /// The target (%).
    pub target_yield_pct: f64,
    /// The allocated tolerances' yield on the common random numbers (%).
    pub crn_yield_pct: f64,
    /// The allocated tolerances' yield on the independent seed (%).
    pub yield_pct: f64,
    /// Its 95 % lower confidence bound (Wilson on the effective sample size, %).
    pub yield_lower_pct: f64,
    /// The re-check yield's effective sample size, `p̂(1 − p̂)/V̂` (the plain samples of
    /// the same variance; the samples themselves when not importance sampled).
    pub effective_sample_size: f64,
    /// The common random numbers' effective sample size (Kish, `(Σ w)²/Σ w²`: of the
    /// weights alone, the yield changing along the search).
    pub crn_effective_sample_size: f64,
    /// The proposal the draws came from.
    pub importance: Importance,
    /// The allocated cost (cost units).
    pub cost: f64,
    /// The baseline's cost (cost units).
    pub baseline_cost: f64,
    /// The baseline's yield on the common random numbers (%).
    pub baseline_yield_pct: f64,
    /// The allocated set; when infeasible, the tightest one (every manufacturing
    /// tolerance at t_min), the best yield reachable.
    pub set: ToleranceSet,
    /// Manufacturing tolerances, baseline against allocated.
    pub table: Vec<AllocatedTolerance>,
    /// Spec item ids that fail at the allocation, most failures first.
    pub binding_items: Vec<String>,
    /// Why the target cannot be reached.
    pub reason: Option<String>,
    /// The cost–yield curve.
    pub curve: Vec<CurvePoint>,
    /// Sheets evaluated.
    pub evaluations: usize,
    /// Samples per yield estimate.
    pub samples: usize,
    /// Seed of the common random numbers.
    pub seed: u64,
    /// Seed of the independent re-check.
    pub check_seed: u64,
}

impl Allocation {
    /// How the yields were sampled: plain, or importance sampling with the effective
    /// sample sizes, of `samples` each.
    #[must_use]
    pub fn sampling_text(&self) -> String {
        if self.importance.is_off() {
            format!(
                "plain Monte Carlo: {:.0} samples per yield estimate",
                self.effective_sample_size
            )
        } else {
            format!(
                "importance sampling ({:.0} % of the samples {} times wider, weighted): \
                 effective sample size {:.0} on the independent seed (the plain samples of \
                 its variance), {:.0} on the common random numbers (Kish)",
                100.0 * self.importance.share,
                self.importance.widening,
                self.effective_sample_size,
                self.crn_effective_sample_size
            )
        }
    }
}

/// Allocates the tolerances. `progress` counts the sheets evaluated.
///
/// # Errors
/// [`AllocateError::Input`]: a target outside 0…100, a set without an allocatable
/// tolerance, a manufacturing tolerance of zero width, the nominal design's evaluation
/// failing; [`AllocateError::Tolerances`]: a cost model missing or out of range;
/// [`AllocateError::Importance`]: a proposal out of range; [`AllocateError::Cancelled`].
pub fn allocate(
    nominal: &Design,
    reference: &SpeedReference,
    options: &AllocateOptions,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<Allocation, AllocateError> {
    let (allocatable, costs) = allocatable_tolerances(options)?;
    let importance = options.importance;
    let tolerances = options.set.tolerances();
    let mc = McOptions {
        tolerances: tolerances.clone(),
        first_sample: 0,
        ..options.mc.clone()
    };
    let prepared = prepare(nominal, reference, &mc)?;
    let n = mc.samples;
    let (base, weights): (Vec<Vec<f64>>, Vec<f64>) = (0..n)
        .map(|k| importance.draw(mc.seed, k, &tolerances))
        .unzip();
    let ev = Evaluator {
        nominal,
        reference,
        options: &mc,
        prepared,
        tolerances: tolerances.clone(),
        base,
        weights,
        allocatable,
        cancel,
        progress,
    };
    allocate_on(&ev, options, &costs)
}

/// The allocation on the common random numbers of `ev`: the baseline's yield, the
/// search along both paths, the cost–yield curve, the independent re-check, the table.
fn allocate_on(
    ev: &Evaluator<'_>,
    options: &AllocateOptions,
    costs: &[CostModel],
) -> Result<Allocation, AllocateError> {
    let target = options.target_yield_pct;
    let importance = options.importance;
    let (n, allocatable, progress) = (ev.options.samples, &ev.allocatable, ev.progress);
    let crn_effective_sample_size = effective_sample_size(&ev.weights);
    let items = ev.prepared.items.len();
    let bounds: Vec<(f64, f64)> = costs.iter().map(|c| (c.t_min, c.t_max)).collect();
    let t_base: Vec<f64> = allocatable.iter().map(|a| a.1).collect();
    let baseline_cost = options.set.cost();

    // The baseline's yield: every sample at the baseline tolerances.
    let baseline_samples: Result<Vec<Sample>, AllocateError> = (0..n)
        .into_par_iter()
        .map(|k| ev.sample(k, &t_base))
        .collect();
    let baseline_yield_pct = ev.yield_pct(baseline_samples?.iter().map(Sample::passes));

    // Sensitivities at the nominal: the share of the tightest item's margin per unit t.
    let (g, drives) = sensitivities(ev, allocatable)?;
    let w_rss = rss_weights(costs, &g, &bounds);
    let mut paths = [
        Path::new(t_base.clone(), bounds.clone(), n),
        Path::new(w_rss, bounds.clone(), n),
    ];
    let best = cheapest_path(&mut paths, ev, costs, target)?;

    let (feasible, t_alloc, crn_yield_pct, binding, reason) = match best {
        Some((p, s, y, _)) => {
            // Three significant digits, rounded towards tighter (never wider than found).
            let t: Vec<f64> = paths[p]
                .t(s)
                .iter()
                .zip(&bounds)
                .map(|(&t, b)| round_down_3(t).clamp(b.0, b.1))
                .collect();
            let counts = paths[p].failure_counts(s, items);
            (true, t, y, ranked(&counts), None)
        }
        None => {
            let (t, y, binding, why) = tightest_set(&paths[1], ev, &options.set, target);
            (false, t, y, binding, Some(why))
        }
    };
    // Infeasible: the answer is the tightest set, the best it can do.
    let set = set_with(&options.set, allocatable, &t_alloc);

    let curve = cost_yield_curve(&mut paths, ev, costs, &options.curve_targets_pct)?;

    // The answer's own yield on the common random numbers: every sample at the rounded
    // tolerances (off the paths, so without the cache).
    let crn_yield_pct = if feasible {
        let rounded: Result<Vec<bool>, AllocateError> = (0..n)
            .into_par_iter()
            .map(|k| ev.sample(k, &t_alloc).map(|s| s.passes()))
            .collect();
        ev.yield_pct(rounded?.into_iter())
    } else {
        crn_yield_pct
    };

    let (check_weights, check_passes) =
        independent_check(ev, importance, options.check_seed, &set)?;
    let check_share = weighted_share(&check_weights, check_passes.iter().copied());
    let check_pct = weighted_pct(&check_weights, check_passes.iter().copied());
    let effective_sample_size = yield_effective_sample_size(&check_weights, &check_passes);

    let table = tolerance_table(ev, &options.set, costs, &t_alloc, &drives);
    Ok(Allocation {
        feasible,
        target_yield_pct: target,
        crn_yield_pct,
        yield_pct: check_pct,
        yield_lower_pct: 100.0 * wilson_lower_95_of(check_share, effective_sample_size),
        effective_sample_size,
        crn_effective_sample_size,
        importance,
        cost: cost_of(costs, &t_alloc),
        baseline_cost,
        baseline_yield_pct,
        set,
        table,
        binding_items: binding
            .iter()
            .map(|&i| ev.prepared.items[i].id.clone())
            .collect(),
        reason,
        curve,
        evaluations: progress.load(Ordering::Relaxed),
        samples: n,
        seed: ev.options.seed,
        check_seed: options.check_seed,
    })
}

/// An allocatable tolerance: its index in the set and its baseline t (file unit).
type Allocatable = (usize, f64);

/// The options checked, and the allocatable tolerances: (index in the set, baseline t)
/// with their cost models.
fn allocatable_tolerances(
    options: &AllocateOptions,
) -> Result<(Vec<Allocatable>, Vec<CostModel>), AllocateError> {
    let input = AllocateError::Input;
    let target = options.target_yield_pct;
    if !(target > 0.0 && target < 100.0) {
        return Err(input(format!(
            "target yield = {target} %: must be in 0…100 % (both excluded)"
        )));
    }
    if options.mc.samples == 0 {
        return Err(input("samples = 0: must be at least 1".to_string()));
    }
    options.set.validate()?;
    options.importance.validate()?;
    let mut allocatable = Vec::new();
    let mut costs = Vec::new();
    for (i, e) in options.set.entries.iter().enumerate() {
        if let Some(c) = e.manufacturing_cost() {
            let t0 = e.t();
            if t0 <= 0.0 {
                return Err(input(format!(
                    "tolerance on {}: {} has no width; give it a shape (e.g. normal:1) to \
                     allocate it, or make it an uncertainty",
                    e.tolerance.param, e.tolerance.dist
                )));
            }
            allocatable.push((i, t0));
            costs.push(*c);
        }
    }
    if allocatable.is_empty() {
        return Err(input(
            "no manufacturing tolerance to allocate: every tolerance is an uncertainty".into(),
        ));
    }
    Ok((allocatable, costs))
}

/// The cost (cost units) of the allocatable tolerances at widths `t`.
fn cost_of(costs: &[CostModel], t: &[f64]) -> f64 {
    costs.iter().zip(t).map(|(c, &t)| c.cost(t)).sum()
}

/// The root-sum-square path's proportions, `w_i = (b_i / g_i²)^⅓`.
fn rss_weights(costs: &[CostModel], g: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    let w_rss: Vec<f64> = costs
        .iter()
        .zip(g)
        .map(|(c, &g)| {
            if g > 0.0 {
                (c.b.max(1e-12) / (g * g)).cbrt()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    // An infinite weight (no sensitivity) is the widest tolerance at every scale.
    w_rss
        .iter()
        .zip(bounds)
        .map(|(&w, b)| if w.is_finite() { w } else { b.1 * 1e9 })
        .collect()
}

/// The cheapest of the paths whose yield reaches the target: (path, scale, crn yield %,
/// cost).
fn cheapest_path(
    paths: &mut [Path],
    ev: &Evaluator<'_>,
    costs: &[CostModel],
    target: f64,
) -> Result<Option<(usize, f64, f64, f64)>, AllocateError> {
    let mut best: Option<(usize, f64, f64, f64)> = None; // (path, scale, crn yield, cost)
    for (p, path) in paths.iter_mut().enumerate() {
        if let Some((s, y)) = path.largest_scale(ev, target)? {
            let c = cost_of(costs, &path.t(s));
            if best.is_none_or(|b| c < b.3) {
                best = Some((p, s, y, c));
            }
        }
    }
    Ok(best)
}

/// The infeasible answer, the path's smallest scale: its tolerances, crn yield (%), the
/// items binding it, and why the target cannot be reached.
fn tightest_set(
    path: &Path,
    ev: &Evaluator<'_>,
    set: &ToleranceSet,
    target: f64,
) -> (Vec<f64>, f64, Vec<usize>, String) {
    let n = ev.options.samples;
    let items_text = |i: usize| ev.prepared.items[i].text.clone();
    // The smallest scale: every manufacturing tolerance at its tightest.
    let s = path.span().0;
    let t = path.t(s);
    let y = path.known_yield_pct(ev, s);
    let counts = path.failure_counts(s, ev.prepared.items.len());
    let binding = ranked(&counts);
    let nominal_fails: Vec<String> = ev
        .prepared
        .nominal_sheet
        .iter()
        .filter(|i| i.verdict == Verdict::Fail)
        .map(|i| format!("'{}'", i.item))
        .collect();
    let why = if nominal_fails.is_empty() {
        let holder = uncertainty_holding(ev, set, path, s);
        let item = binding.first().map_or_else(
            || "no item".to_string(),
            |&i| format!("'{}' ({} of {n} samples fail it)", items_text(i), counts[i]),
        );
        format!(
            "the target {target} % cannot be reached: with every manufacturing \
             tolerance at its tightest (t_min) the yield is {y:.2} %, the best \
             reachable; {item} holds it down{}",
            holder.map_or(String::new(), |(key, rho)| format!(
                ", driven by the uncertainty {key} (Spearman ρ = {rho:+.2} with failing)"
            ))
        )
    } else {
        format!(
            "the target {target} % cannot be reached: the nominal design itself fails \
             {}; no tolerance makes it pass (the best yield reachable, every \
             manufacturing tolerance at its tightest: {y:.2} %). Change the design.",
            nominal_fails.join(" and ")
        )
    };
    (t, y, binding, why)
}

/// The set with the allocatable tolerances at widths `t` (rounded).
fn set_with(set: &ToleranceSet, allocatable: &[(usize, f64)], t: &[f64]) -> ToleranceSet {
    let mut set = set.clone();
    for (&(i, _), &ti) in allocatable.iter().zip(t) {
        let e = &mut set.entries[i];
        e.tolerance.dist = e.tolerance.dist.with_half_width(ti).rounded();
    }
    set
}

/// The cost–yield curve: per target the cheaper of the two paths (their knowledge is
/// reused).
fn cost_yield_curve(
    paths: &mut [Path],
    ev: &Evaluator<'_>,
    costs: &[CostModel],
    targets_pct: &[f64],
) -> Result<Vec<CurvePoint>, AllocateError> {
    let mut curve = Vec::new();
    for &target in targets_pct {
        let mut point: Option<CurvePoint> = None;
        for path in paths.iter_mut() {
            let p = match path.largest_scale(ev, target)? {
                Some((s, y)) => CurvePoint {
                    target_yield_pct: target,
                    feasible: true,
                    cost: cost_of(costs, &path.t(s)),
                    yield_pct: y,
                },
                None => {
                    let s = path.span().0;
                    CurvePoint {
                        target_yield_pct: target,
                        feasible: false,
                        cost: cost_of(costs, &path.t(s)),
                        yield_pct: path.known_yield_pct(ev, s),
                    }
                }
            };
            let better = point.as_ref().is_none_or(|q| {
                (p.feasible && !q.feasible) || (p.feasible == q.feasible && p.cost < q.cost)
            });
            if better {
                point = Some(p);
            }
        }
        curve.extend(point);
    }
    Ok(curve)
}

/// The independent re-check: every sample of another seed at the set's tolerances, no
/// assumption; each sample's importance weight and verdict.
fn independent_check(
    ev: &Evaluator<'_>,
    importance: Importance,
    check_seed: u64,
    set: &ToleranceSet,
) -> Result<(Vec<f64>, Vec<bool>), AllocateError> {
    let check_tolerances = set.tolerances();
    let check: Result<Vec<(f64, bool)>, AllocateError> = (0..ev.options.samples)
        .into_par_iter()
        .map(|k| {
            if ev.cancel.load(Ordering::Relaxed) {
                return Err(AllocateError::Cancelled);
            }
            let (d, w) = importance.draw(check_seed, k, &check_tolerances);
            let s = evaluate_sample(
                ev.nominal,
                ev.reference,
                ev.options,
                &ev.prepared,
                &check_tolerances,
                d,
            )
            .map_err(AllocateError::MonteCarlo)?;
            ev.progress.fetch_add(1, Ordering::Relaxed);
            Ok((w, s.passes()))
        })
        .collect();
    Ok(check?.into_iter().unzip())
}

/// The manufacturing tolerances' table, baseline against allocated (`t`), with the item
/// each drives.
fn tolerance_table(
    ev: &Evaluator<'_>,
    set: &ToleranceSet,
    costs: &[CostModel],
    t: &[f64],
    drives: &[Option<usize>],
) -> Vec<AllocatedTolerance> {
    ev.allocatable
        .iter()
        .zip(costs)
        .zip(t.iter().zip(drives))
        .map(|((&(i, t0), c), (&t, d))| AllocatedTolerance {
            key: set.entries[i].tolerance.param.key().to_string(),
            t_baseline: t0,
            t,
            cost_baseline: c.cost(t0),
            cost: c.cost(t),
            drives: d.map(|k| ev.prepared.items[k].id.clone()),
        })
        .collect()
}
