//! What would make a failing item pass (SPEC §18): for each design parameter that moves
//! it — the four overlaps together and each alone, the four radii together, the
//! clearance, the slot's small base and full-open area, the restriction σ and the lever
//! ratio — the value nearest the current one at which the item passes, the others held,
//! and the items that value makes fail.
//!
//! Method: 41 values over the parameter's slider range, then on each side of the current
//! value a bisection of the pass/fail change nearest it down to 1e-4 of the range, the
//! nearer of the two kept; the value given is the bracket's passing end, so applying it
//! passes. The scan
//! evaluates only the stages the failing items need (the static suite always; the
//! redundancy figures for the tandem's items; the small-amplitude test or the Bode sweep
//! of the closed loop in force — the quasi-static loop unless the design's dynamic model
//! is), and the value found is checked by the whole workflow, whose sheet gives `breaks`.

use std::sync::atomic::Ordering;

use rayon::prelude::*;

use super::analyze::spec_sheet;
use super::dynamics::bode::BodeError;
use super::dynamics::closed_loop::{build_model, closed_loop_with_model, small_amplitude_only};
use super::dynamics::templates::Template;
use super::progress::{Cancelled, Progress};
use super::spec::{PassChange, SpecItem, ToPass, Verdict};
use super::statics::mixability::SpeedReference;
use super::workflow::{EvaluateError, EvaluateOptions, both_stages, statics};
use crate::design::{Design, EdgeIndex, Param};

/// Values of the scan over each parameter's range.
pub const SCAN_POINTS: usize = 41;

/// The bisection stops when the bracket is narrower than this share of the range.
pub const BISECT_TOLERANCE: f64 = 1e-4;

/// Bisection steps from a scan step (1/40 of the range) to [`BISECT_TOLERANCE`]:
/// `⌈log2(250)⌉` (the progress bar's estimate).
const BISECT_STEPS: usize = 8;

/// A design parameter the search moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    /// One parameter alone.
    One(Param),
    /// The four overlaps set to one value.
    AllOverlaps,
    /// The four edge radii set to one value.
    AllRadii,
}

impl Knob {
    /// The key: the design-file key, or `edges.overlap_um` / `edges.radius_um` for the
    /// four together.
    #[must_use]
    pub fn key(self) -> String {
        match self {
            Self::One(p) => p.key().to_string(),
            Self::AllOverlaps => "edges.overlap_um".to_string(),
            Self::AllRadii => "edges.radius_um".to_string(),
        }
    }

    /// The label, as the design panel names it.
    #[must_use]
    pub fn label(self) -> String {
        match self {
            Self::One(p) => p.label().to_string(),
            Self::AllOverlaps => "overlaps (all four)".to_string(),
            Self::AllRadii => "radii (all four)".to_string(),
        }
    }

    fn param(self) -> Param {
        match self {
            Self::One(p) => p,
            Self::AllOverlaps => Param::Overlap(EdgeIndex::A),
            Self::AllRadii => Param::Radius(EdgeIndex::A),
        }
    }

    /// Its slider range and file unit.
    #[must_use]
    pub fn range(self) -> Option<crate::design::ranges::Range> {
        self.param().range()
    }

    /// Its value in `d` (the mean of the four for the four together).
    #[must_use]
    pub fn get(self, d: &Design) -> Option<f64> {
        match self {
            Self::One(p) => p.get(d),
            Self::AllOverlaps => Some(d.edges.overlap_um.iter().sum::<f64>() / 4.0),
            Self::AllRadii => Some(d.edges.radius_um.iter().sum::<f64>() / 4.0),
        }
    }

    /// Sets it in `d`.
    pub fn set(self, d: &mut Design, v: f64) {
        match self {
            Self::One(p) => p.set(d, v),
            Self::AllOverlaps => d.edges.overlap_um = [v; 4],
            Self::AllRadii => d.edges.radius_um = [v; 4],
        }
    }
}

/// The parameters the search moves on `design` (those it gives).
#[must_use]
pub fn knobs(design: &Design) -> Vec<Knob> {
    let mut k = vec![Knob::AllOverlaps];
    k.extend(EdgeIndex::ALL.map(|e| Knob::One(Param::Overlap(e))));
    k.push(Knob::AllRadii);
    for p in [
        Param::ClearanceUm,
        Param::SmallBaseMm,
        Param::FullOpenAreaMm2,
        Param::DiameterMm,
        Param::LeverRatio,
    ] {
        let given = design.gives(p) && p.get(design).is_some();
        let restriction = p != Param::DiameterMm || design.restriction.enabled;
        if given && restriction {
            k.push(Knob::One(p));
        }
    }
    k
}

/// What the stages of an item are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Needs {
    redundancy: bool,
    small_amplitude: bool,
    bode: bool,
}

impl Needs {
    fn of(ids: &[&str], design_has_backup: bool) -> Self {
        let mut n = Self::default();
        for id in ids {
            match *id {
                "desync_lever"
                | "one_body_reversibility_extension"
                | "one_body_reversibility_retraction"
                | "one_body_speed_ratio"
                | "end_stop_load"
                | "pump_flow_budget" => n.redundancy = true,
                "seized_consumption" if design_has_backup => n.redundancy = true,
                "small_amplitude" => n.small_amplitude = true,
                "bode" => n.bode = true,
                _ => {}
            }
        }
        n
    }
}

/// The sheet of `design` with only the stages `needs` asks for (the others pending).
fn partial_sheet(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    needs: Needs,
) -> Option<Vec<SpecItem>> {
    let stage_options = EvaluateOptions {
        redundancy: if needs.redundancy {
            Some(options.redundancy.unwrap_or_default())
        } else {
            None
        },
        closed_loop: None,
        corners: false,
        allocation: None,
        to_pass: false,
        base_study: None,
        ..options.clone()
    };
    let statics = statics(design, reference, &stage_options).ok()?;
    let closed = match &options.closed_loop {
        Some(o) if needs.bode => {
            let model = build_model(&statics.servo, o.model, o.dynamics).ok()?;
            let never = std::sync::atomic::AtomicBool::new(false);
            Some(closed_loop_with_model(&model, o.model, o, template, &never, &|_, _| {}).ok()?)
        }
        Some(o) if needs.small_amplitude => {
            let model = build_model(&statics.servo, o.model, o.dynamics).ok()?;
            Some(small_amplitude_only(&model, o.model, o, template).ok()?)
        }
        _ => None,
    };
    Some(spec_sheet(
        &options.analysis.limits,
        design,
        &statics.analysis,
        closed.as_ref(),
        statics.redundancy.as_ref(),
    ))
}

fn passes(sheet: Option<&Vec<SpecItem>>, id: &str) -> bool {
    sheet.is_some_and(|s| s.iter().any(|i| i.id == id && i.verdict == Verdict::Pass))
}

/// The passing value nearest `current` from a scan `(value, passes)`: on each side of
/// `current`, the passing scan value nearest it is bisected against the scan value before
/// it towards `current` (`current` itself when there is none) down to `tolerance`, and
/// the closer of the two sides' boundaries is kept — the passing end of its bracket, so
/// that it passes. `passes_at` evaluates a value the scan does not hold. `None` when no
/// scan value passes.
///
/// # Errors
/// What `passes_at` returns (a cancel).
pub fn nearest_pass<E>(
    scan: &[(f64, bool)],
    current: f64,
    tolerance: f64,
    mut passes_at: impl FnMut(f64) -> Result<bool, E>,
) -> Result<Option<f64>, E> {
    let mut best: Option<f64> = None;
    for above in [false, true] {
        let side = |v: f64| if above { v >= current } else { v < current };
        let Some(mut pass_v) = scan
            .iter()
            .filter(|(v, p)| *p && side(*v))
            .map(|(v, _)| *v)
            .min_by(|a, b| (a - current).abs().total_cmp(&(b - current).abs()))
        else {
            continue;
        };
        let mut fail_v = scan
            .iter()
            .map(|(v, _)| *v)
            .filter(|v| side(*v) && (*v - current).abs() < (pass_v - current).abs())
            .min_by(|a, b| (a - pass_v).abs().total_cmp(&(b - pass_v).abs()))
            .unwrap_or(current);
        // A side whose nearest boundary cannot beat the best found needs no bisection.
        if best.is_some_and(|b| (b - current).abs() <= (fail_v - current).abs()) {
            continue;
        }
        while (pass_v - fail_v).abs() > tolerance {
            let mid = 0.5 * (pass_v + fail_v);
            if passes_at(mid)? {
                pass_v = mid;
            } else {
                fail_v = mid;
            }
        }
        if best.is_none_or(|b| (pass_v - current).abs() < (b - current).abs()) {
            best = Some(pass_v);
        }
    }
    Ok(best)
}

/// The search for every failing item of `sheet` (the workflow's sheet of `design` with
/// `options`): fills each failing item's `to_pass`. `progress` counts evaluations and can
/// cancel.
///
/// # Errors
/// [`Cancelled`]; a value the whole workflow cannot evaluate is dropped, not an error.
pub fn find_to_pass(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    sheet: &mut [SpecItem],
    progress: &Progress,
) -> Result<(), Cancelled> {
    let failing: Vec<&'static str> = sheet
        .iter()
        .filter(|i| i.verdict == Verdict::Fail)
        .map(|i| i.id)
        .collect();
    if failing.is_empty() {
        return Ok(());
    }
    let needs = Needs::of(&failing, design.backup.is_some());
    let knobs = knobs(design);
    // The scan, both sides' bisections and the whole workflow's check of each value.
    progress.set_total(knobs.len() * (SCAN_POINTS + failing.len() * (2 * BISECT_STEPS + 1)));
    let model = options
        .closed_loop
        .as_ref()
        .filter(|_| needs.small_amplitude || needs.bode)
        .map(|o| o.model.label());
    let trial = Trial {
        design,
        reference,
        template,
        options,
        needs,
        progress,
    };
    let mut found: Vec<Vec<PassChange>> = vec![Vec::new(); failing.len()];
    for &knob in &knobs {
        trial.scan_knob(knob, &failing, &mut found)?;
    }
    // Each value found, through the whole workflow: it must pass there, and the items
    // that pass now and fail there are what it breaks.
    let whole = EvaluateOptions {
        corners: false,
        allocation: None,
        to_pass: false,
        base_study: None,
        ..options.clone()
    };
    for (k, id) in failing.iter().enumerate() {
        found[k] = trial.checked(&whole, sheet, &knobs, id, std::mem::take(&mut found[k]))?;
    }
    let tried: Vec<String> = knobs.iter().map(|k| k.key()).collect();
    for (k, id) in failing.iter().enumerate() {
        if let Some(item) = sheet.iter_mut().find(|i| i.id == *id) {
            item.to_pass = Some(ToPass {
                changes: std::mem::take(&mut found[k]),
                tried: tried.clone(),
                closed_loop_model: model,
            });
        }
    }
    Ok(())
}

/// What every trial of a knob's value shares: the design, its speed reference and
/// template, the options, the stages the failing items need, the progress.
struct Trial<'a> {
    design: &'a Design,
    reference: &'a SpeedReference,
    template: &'a Template,
    options: &'a EvaluateOptions,
    needs: Needs,
    progress: &'a Progress,
}

impl Trial<'_> {
    /// One knob: a scan over its range, then per failing item the passing value nearest
    /// the current one (bisected), pushed to that item's `found`.
    fn scan_knob(
        &self,
        knob: Knob,
        failing: &[&'static str],
        found: &mut [Vec<PassChange>],
    ) -> Result<(), Cancelled> {
        let (design, progress) = (self.design, self.progress);
        let (Some(range), Some(current)) = (knob.range(), knob.get(design)) else {
            return Ok(());
        };
        let at = |v: f64| {
            let mut d = design.clone();
            knob.set(&mut d, v);
            partial_sheet(&d, self.reference, self.template, self.options, self.needs)
        };
        let mut values: Vec<f64> = (0..SCAN_POINTS)
            .map(|k| range.min + (range.max - range.min) * k as f64 / (SCAN_POINTS - 1) as f64)
            .collect();
        let sheets: Vec<Option<Vec<SpecItem>>> = values
            .par_iter()
            .map(|&v| {
                if progress.cancel.load(Ordering::Relaxed) {
                    return None;
                }
                let s = at(v);
                progress.advance();
                s
            })
            .collect();
        progress.check()?;
        let scan: Vec<(f64, Option<Vec<SpecItem>>)> = values.drain(..).zip(sheets).collect();
        for (k, id) in failing.iter().enumerate() {
            let tolerance = BISECT_TOLERANCE * (range.max - range.min);
            let on_scan: Vec<(f64, bool)> = scan
                .iter()
                .map(|(v, s)| (*v, passes(s.as_ref(), id)))
                .collect();
            let found_value = nearest_pass(&on_scan, current, tolerance, |v| {
                progress.check()?;
                let s = at(v);
                progress.advance();
                Ok::<bool, Cancelled>(passes(s.as_ref(), id))
            })?;
            let Some(pass_v) = found_value else {
                continue;
            };
            found[k].push(PassChange {
                param: knob.key(),
                label: knob.label(),
                value: pass_v,
                current,
                unit: range.unit,
                breaks: Vec::new(),
            });
        }
        Ok(())
    }

    /// Item `id`'s changes that pass it through the whole workflow (`whole`), each with
    /// the items of `sheet` it breaks.
    fn checked(
        &self,
        whole: &EvaluateOptions,
        sheet: &[SpecItem],
        knobs: &[Knob],
        id: &str,
        changes: Vec<PassChange>,
    ) -> Result<Vec<PassChange>, Cancelled> {
        let progress = self.progress;
        let mut checked = Vec::new();
        for mut change in changes {
            progress.check()?;
            let knob = knobs
                .iter()
                .copied()
                .find(|n| n.key() == change.param)
                .unwrap_or(Knob::AllOverlaps);
            let mut d = self.design.clone();
            knob.set(&mut d, change.value);
            let checked_value = both_stages(&d, self.reference, self.template, whole, progress);
            progress.advance();
            let e = match checked_value {
                Ok(e) => e,
                Err(EvaluateError::ClosedLoop(BodeError::Cancelled)) => {
                    return Err(Cancelled);
                }
                Err(_) => continue,
            };
            let after = &e.0.analysis.spec;
            if !passes(Some(after), id) {
                continue;
            }
            change.breaks = sheet
                .iter()
                .filter(|i| i.verdict == Verdict::Pass)
                .filter(|i| {
                    after
                        .iter()
                        .any(|a| a.id == i.id && a.verdict == Verdict::Fail)
                })
                .map(|i| i.id)
                .collect();
            checked.push(change);
        }
        Ok(checked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan_of(pass: impl Fn(f64) -> bool) -> Vec<(f64, bool)> {
        (0..SCAN_POINTS)
            .map(|k| {
                let v = k as f64 / (SCAN_POINTS - 1) as f64;
                (v, pass(v))
            })
            .collect()
    }

    #[test]
    fn the_nearer_boundary_wins_though_the_other_sides_scan_point_is_nearer() {
        // Passes below 0.2999 and above 0.6999; at 0.49 the nearest passing scan values
        // are 0.275 (0.215 away) and 0.700 (0.210 away), but the true boundaries are
        // 0.2999 (0.1901 away) and 0.6999 (0.2099 away): the lower one is nearest.
        let pass = |v: f64| !(0.2999..0.6999).contains(&v);
        let found = nearest_pass(&scan_of(pass), 0.49, 1e-4, |v| Ok::<_, ()>(pass(v)))
            .unwrap()
            .unwrap();
        assert!((found - 0.2999).abs() <= 1e-4, "{found}");
        assert!(pass(found), "the passing end is given");
    }

    #[test]
    fn one_sided_empty_and_next_to_the_current_value() {
        let pass = |v: f64| v >= 0.6123;
        let found = nearest_pass(&scan_of(pass), 0.2, 1e-4, |v| Ok::<_, ()>(pass(v)))
            .unwrap()
            .unwrap();
        assert!(found >= 0.6123 && found - 0.6123 <= 1e-4, "{found}");
        // The boundary between the current value and its scan neighbour.
        let pass = |v: f64| v <= 0.4937;
        let found = nearest_pass(&scan_of(pass), 0.495, 1e-4, |v| Ok::<_, ()>(pass(v)))
            .unwrap()
            .unwrap();
        assert!(found <= 0.4937 && 0.4937 - found <= 1e-4, "{found}");
        let never = nearest_pass(&scan_of(|_: f64| false), 0.5, 1e-4, |_| Ok::<_, ()>(false));
        assert_eq!(never, Ok(None));
        // A cancel from the evaluation stops the search.
        let cancelled = nearest_pass(&scan_of(pass), 0.9, 1e-4, |_| Err::<bool, _>("cancelled"));
        assert_eq!(cancelled, Err("cancelled"));
    }
}
