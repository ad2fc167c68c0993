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
//! again.
//!
//! **The word kept** ([`recheck`]): the answer is re-checked without that assumption and
//! on draws it was not chosen on — every sample of an independent seed, as many as a
//! 1-point Wilson half-width takes — and is *met* only when the re-check's 95 % lower
//! bound reaches the target; otherwise the search runs again for a target raised by the
//! shortfall, at most [`MAX_ROUNDS`] rounds, and answers *not met* with the figures.
//!
//! **Importance sampling** (optional, [`Importance`]): the draws, of the common random
//! numbers and of the re-check, come from a defensive mixture widened towards the failure
//! boundary; every yield is then weighted, and the Wilson bound takes the effective sample
//! size in place of N. Off, the draws are the Monte Carlo's and every weight is 1.

mod evaluator;
mod path;
pub mod recheck;
mod sensitivity;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

pub use super::importance::Importance;
use super::importance::effective_sample_size;
use super::montecarlo::{McOptions, prepare};
use super::tolerances::{CostModel, ToleranceSet};
use crate::analysis::spec::Verdict;
use crate::analysis::statics::mixability::SpeedReference;
use crate::design::Design;
pub use evaluator::AllocateError;
use evaluator::Evaluator;
use path::{Path, ranked};
pub use recheck::{HALF_WIDTH, MAX_ROUNDS, Recheck};
use recheck::{Kept, Search, cost_of, set_with};
use sensitivity::{sensitivities, uncertainty_holding};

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

/// One point of the cost–yield curve, its word kept as the answer's is ([`recheck`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// The target (%).
    pub target_yield_pct: f64,
    /// The target can be reached on the common random numbers.
    pub feasible: bool,
    /// The re-check's lower bound reaches the target (false when not feasible).
    pub met: bool,
    /// The cheapest cost found for it (cost units); the tightest tolerances' when not
    /// feasible.
    pub cost: f64,
    /// Its yield on the common random numbers (%).
    pub yield_pct: f64,
    /// The same: its yield on the samples it was searched on (%).
    pub internal_yield_pct: f64,
    /// The internal target of the round kept (%); the target when not feasible.
    pub internal_target_pct: f64,
    /// The re-check's yield on an independent seed (%); `None` when not feasible.
    pub recheck_yield_pct: Option<f64>,
    /// Its 95 % lower bound (%); `None` when not feasible.
    pub recheck_lower_pct: Option<f64>,
    /// The re-check's draws; 0 when not feasible.
    pub recheck_samples: usize,
    /// Searches run for this target (0 when not feasible).
    pub rounds: usize,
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
    /// The target can be reached at all (on the common random numbers).
    pub feasible: bool,
    /// The answer keeps its word: its independent re-check's 95 % lower bound reaches the
    /// target ([`recheck`]).
    pub met: bool,
    /// The target (%).
    pub target_yield_pct: f64,
    /// The internal target the answer was searched for (%): the target, raised by each
    /// round's shortfall.
    pub internal_target_pct: f64,
    /// The allocated tolerances' yield on the common random numbers (%): the internal
    /// yield, on the samples it was chosen on.
    pub crn_yield_pct: f64,
    /// The allocated tolerances' yield on the independent seed (%): the re-check's.
    pub yield_pct: f64,
    /// Its 95 % lower confidence bound (Wilson on the effective sample size, %).
    pub yield_lower_pct: f64,
    /// The re-check's draws: `max(samples, the n of a 1-point Wilson half-width)`.
    pub recheck_samples: usize,
    /// Searches run (1…[`MAX_ROUNDS`]).
    pub rounds: usize,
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
    /// Samples per yield estimate on the common random numbers.
    pub samples: usize,
    /// Seed of the common random numbers.
    pub seed: u64,
    /// Seed of the independent re-check of the answer (the options' `check_seed` plus
    /// the rounds before its own).
    pub check_seed: u64,
}

impl Allocation {
    /// How the yields were sampled: plain, or importance sampling with the effective
    /// sample sizes, of `samples` each.
    #[must_use]
    pub fn sampling_text(&self) -> String {
        if self.importance.is_off() {
            format!(
                "plain Monte Carlo: {} samples per yield estimate of the search, {} in the \
                 re-check",
                self.samples, self.recheck_samples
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

/// The sheets the re-checks are expected to evaluate, for a progress bar: one re-check
/// per target (the answer's and the curve's) at its Wilson size, `max(samples, n₁)` at
/// the target's yield (a repeated round adds one more).
#[must_use]
pub fn expected_recheck_sheets(options: &AllocateOptions) -> usize {
    let mut targets = options.curve_targets_pct.clone();
    if !targets.contains(&options.target_yield_pct) {
        targets.push(options.target_yield_pct);
    }
    targets
        .iter()
        .map(|t| {
            options
                .mc
                .samples
                .max(crate::numerics::stats::wilson_samples_for_half_width_95(
                    t / 100.0,
                    HALF_WIDTH,
                ))
        })
        .sum()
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
/// search along both paths with its word kept ([`recheck`]), the cost–yield curve, the
/// table.
fn allocate_on(
    ev: &Evaluator<'_>,
    options: &AllocateOptions,
    costs: &[CostModel],
) -> Result<Allocation, AllocateError> {
    let target = options.target_yield_pct;
    let (n, allocatable, progress) = (ev.options.samples, &ev.allocatable, ev.progress);
    let bounds: Vec<(f64, f64)> = costs.iter().map(|c| (c.t_min, c.t_max)).collect();
    let t_base: Vec<f64> = allocatable.iter().map(|a| a.1).collect();
    let search = Search {
        ev,
        costs,
        bounds: &bounds,
        set: &options.set,
        importance: options.importance,
        crn_effective_sample_size: effective_sample_size(&ev.weights),
    };

    // The baseline's yield: every sample at the baseline tolerances.
    let baseline_yield_pct = search.crn_yield_pct(&t_base)?;

    // Sensitivities at the nominal: the share of the tightest item's margin per unit t.
    let (g, drives) = sensitivities(ev, allocatable)?;
    let w_rss = rss_weights(costs, &g, &bounds);
    let mut paths = [
        Path::new(t_base, bounds.clone(), n),
        Path::new(w_rss, bounds.clone(), n),
    ];
    let kept = search.keep_word(&mut paths, target, options.check_seed)?;
    let answer = match &kept {
        Some(k) => Answer::found(&search, &paths, k),
        None => Answer::tightest(&search, &paths, options.check_seed, target)?,
    };
    let curve = cost_yield_curve(
        &search,
        &mut paths,
        &options.curve_targets_pct,
        kept.as_ref(),
        target,
        options.check_seed,
    )?;
    let table = tolerance_table(ev, &options.set, costs, &answer.t, &drives);
    let r = &answer.recheck;
    Ok(Allocation {
        feasible: kept.is_some(),
        met: kept.as_ref().is_some_and(|k| k.met),
        target_yield_pct: target,
        internal_target_pct: kept.as_ref().map_or(target, |k| k.internal_target_pct),
        crn_yield_pct: answer.internal_yield_pct,
        yield_pct: r.yield_pct,
        yield_lower_pct: r.lower_pct,
        recheck_samples: r.samples,
        rounds: kept.as_ref().map_or(1, |k| k.rounds),
        effective_sample_size: r.effective_sample_size,
        crn_effective_sample_size: search.crn_effective_sample_size,
        importance: options.importance,
        cost: cost_of(costs, &answer.t),
        baseline_cost: options.set.cost(),
        baseline_yield_pct,
        set: set_with(&options.set, allocatable, &answer.t),
        table,
        binding_items: answer
            .binding
            .iter()
            .map(|&i| ev.prepared.items[i].id.clone())
            .collect(),
        reason: answer.reason,
        curve,
        evaluations: progress.load(Ordering::Relaxed),
        samples: n,
        seed: ev.options.seed,
        check_seed: r.seed,
    })
}

/// The answer's tolerances and figures: the kept round's, or (not feasible) the tightest
/// set's with why.
struct Answer {
    t: Vec<f64>,
    internal_yield_pct: f64,
    recheck: Recheck,
    binding: Vec<usize>,
    reason: Option<String>,
}

impl Answer {
    fn found(search: &Search<'_, '_>, paths: &[Path], k: &Kept) -> Self {
        let counts = paths[k.path].failure_counts(k.scale, search.ev.prepared.items.len());
        let reason = (!k.met).then(|| not_met_reason(k));
        Self {
            t: k.t.clone(),
            internal_yield_pct: k.internal_yield_pct,
            recheck: k.recheck.clone(),
            binding: ranked(&counts),
            reason,
        }
    }

    /// Infeasible: the tightest set, the best it can do, re-checked all the same.
    fn tightest(
        search: &Search<'_, '_>,
        paths: &[Path],
        check_seed: u64,
        target: f64,
    ) -> Result<Self, AllocateError> {
        let (t, y, binding, why) = tightest_set(&paths[1], search.ev, search.set, target);
        let set = set_with(search.set, &search.ev.allocatable, &t);
        let recheck = search.recheck(&set, check_seed, search.recheck_samples(y))?;
        Ok(Self {
            t,
            internal_yield_pct: y,
            recheck,
            binding,
            reason: Some(why),
        })
    }
}

/// Why a feasible answer is not met: its figures after its rounds.
fn not_met_reason(k: &Kept) -> String {
    format!(
        "not met: after {} round(s) the best answer's yield on an independent seed is \
         {:.2} % (95 % lower bound {:.2} %, {} samples) against {:.2} % on the samples \
         it was searched on (internal target {:.2} %); more --samples make the search \
         surer",
        k.rounds,
        k.recheck.yield_pct,
        k.recheck.lower_pct,
        k.recheck.samples,
        k.internal_yield_pct,
        k.internal_target_pct
    )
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

/// The cost–yield curve: per target the cheaper of the two paths (their knowledge is
/// reused), its word kept as the answer's; the answer's own target is not searched again.
fn cost_yield_curve(
    search: &Search<'_, '_>,
    paths: &mut [Path],
    targets_pct: &[f64],
    answer: Option<&Kept>,
    answer_target: f64,
    check_seed: u64,
) -> Result<Vec<CurvePoint>, AllocateError> {
    let mut curve = Vec::new();
    for &target in targets_pct {
        let kept = if target == answer_target {
            answer.cloned()
        } else {
            search.keep_word(paths, target, check_seed)?
        };
        curve.push(match kept {
            Some(k) => CurvePoint {
                target_yield_pct: target,
                feasible: true,
                met: k.met,
                cost: cost_of(search.costs, &k.t),
                yield_pct: k.internal_yield_pct,
                internal_yield_pct: k.internal_yield_pct,
                internal_target_pct: k.internal_target_pct,
                recheck_yield_pct: Some(k.recheck.yield_pct),
                recheck_lower_pct: Some(k.recheck.lower_pct),
                recheck_samples: k.recheck.samples,
                rounds: k.rounds,
            },
            None => {
                // Every path: its tightest scale's known yield; the better one.
                let (cost, y) = paths
                    .iter()
                    .map(|p| {
                        let s = p.span().0;
                        (
                            cost_of(search.costs, &p.t(s)),
                            p.known_yield_pct(search.ev, s),
                        )
                    })
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |b, c| {
                        if c.1 > b.1 || (c.1 == b.1 && c.0 < b.0) {
                            c
                        } else {
                            b
                        }
                    });
                CurvePoint {
                    target_yield_pct: target,
                    feasible: false,
                    met: false,
                    cost,
                    yield_pct: y,
                    internal_yield_pct: y,
                    internal_target_pct: target,
                    recheck_yield_pct: None,
                    recheck_lower_pct: None,
                    recheck_samples: 0,
                    rounds: 0,
                }
            }
        });
    }
    Ok(curve)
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
