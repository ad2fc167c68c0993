//! The tolerance allocation (SPEC §16) as text and JSON: `allocate`'s output and the
//! allocation section of `report`.

use std::fmt::Write as _;

use crate::analysis::explore::allocate::{Allocation, CurvePoint};
use crate::analysis::explore::tolerances::COST_ASSUMPTION;

/// The allocation as JSON: the keys of `allocate --format json` (and of `report`'s
/// `allocation`).
#[must_use]
pub fn to_json(a: &Allocation) -> serde_json::Value {
    let tolerances: serde_json::Map<String, serde_json::Value> = a
        .set
        .entries
        .iter()
        .map(|e| {
            (
                e.tolerance.param.key().to_string(),
                serde_json::Value::String(e.tolerance.dist.to_string()),
            )
        })
        .collect();
    let mut v = serde_json::json!({
        "feasible": a.feasible,
        "met": a.met,
        "target_yield_pct": a.target_yield_pct,
        "internal_target_pct": a.internal_target_pct,
        "internal_yield_pct": a.crn_yield_pct,
        "recheck_yield_pct": a.yield_pct,
        "recheck_lower_pct": a.yield_lower_pct,
        "recheck_samples": a.recheck_samples,
        "rounds": a.rounds,
        "yield_pct": a.yield_pct,
        "yield_lower_pct": a.yield_lower_pct,
        "crn_yield_pct": a.crn_yield_pct,
        "cost": a.cost,
        "baseline": {"cost": a.baseline_cost, "yield_pct": a.baseline_yield_pct},
        "tolerances": tolerances,
        "binding_items": a.binding_items,
        "table": a.table,
        "curve": a.curve,
        "samples": a.samples,
        "seed": a.seed,
        "check_seed": a.check_seed,
        "evaluations": a.evaluations,
        "effective_sample_size": a.effective_sample_size,
        "crn_effective_sample_size": a.crn_effective_sample_size,
        "importance": a.importance,
        "cost_assumption": COST_ASSUMPTION,
    });
    if let Some(reason) = &a.reason {
        v["reason"] = serde_json::Value::String(reason.clone());
    }
    v
}

/// The verdict of an allocation in words: *met* only when the independent re-check's
/// lower bound reaches the target.
#[must_use]
pub fn verdict_text(a: &Allocation) -> &'static str {
    match (a.feasible, a.met) {
        (true, true) => "met",
        (true, false) => "NOT MET (reachable on its own samples, not on an independent seed)",
        (false, _) => "NOT MET, NOT FEASIBLE",
    }
}

/// The allocation as text: the verdict, yields and costs, the table, the curve.
#[must_use]
pub fn to_text(a: &Allocation) -> String {
    let mut s = format!(
        "Tolerance allocation for a {} % yield (every item of the sheet; the closed loop \
         quasi-static): {}\n",
        a.target_yield_pct,
        verdict_text(a)
    );
    if let Some(r) = &a.reason {
        let _ = writeln!(s, "  {r}");
    }
    let _ = writeln!(
        s,
        "  re-checked on an independent seed ({}): yield {:.2} % (95 % lower bound {:.2} %), \
         {} samples (a 1-point Wilson half-width); {:.2} % on the {} samples it was searched \
         on (seed {}, internal target {:.2} %), {} round(s)\n  cost {:.2}, the starting \
         tolerances {:.2} (yield {:.2} %)\n  {}\n  {COST_ASSUMPTION}\n",
        a.check_seed,
        a.yield_pct,
        a.yield_lower_pct,
        a.recheck_samples,
        a.crn_yield_pct,
        a.samples,
        a.seed,
        a.internal_target_pct,
        a.rounds,
        a.cost,
        a.baseline_cost,
        a.baseline_yield_pct,
        a.sampling_text()
    );
    let _ = writeln!(
        s,
        "  {:<30} {:>10} {:>10} {:>9} {:>9}  drives",
        "tolerance (file unit)", "t start", "t", "cost 0", "cost"
    );
    for t in &a.table {
        let _ = writeln!(
            s,
            "  {:<30} {:>10.4} {:>10.4} {:>9.2} {:>9.2}  {}",
            t.key,
            t.t_baseline,
            t.t,
            t.cost_baseline,
            t.cost,
            t.drives.as_deref().unwrap_or("-")
        );
    }
    let _ = writeln!(s, "\n  binding items: {}", a.binding_items.join(", "));
    let _ = writeln!(
        s,
        "\n  cost–yield curve\n  {:>8} {:>10} {:>10} {:>10} {:>10}  verdict",
        "target", "cost", "internal", "re-check", "lower"
    );
    for p in &a.curve {
        let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2} %"));
        let _ = writeln!(
            s,
            "  {:>6} % {:>10} {:>8.2} % {:>10} {:>10}  {}",
            p.target_yield_pct,
            if p.feasible {
                format!("{:.2}", p.cost)
            } else {
                "infeasible".to_string()
            },
            p.yield_pct,
            pct(p.recheck_yield_pct),
            pct(p.recheck_lower_pct),
            curve_verdict(p)
        );
    }
    let _ = writeln!(s, "\n  {} sheets evaluated", a.evaluations);
    s
}

/// A curve point's verdict in words.
#[must_use]
pub fn curve_verdict(p: &CurvePoint) -> String {
    match (p.feasible, p.met) {
        (true, true) => format!("met ({} samples, {} round(s))", p.recheck_samples, p.rounds),
        (true, false) => format!(
            "NOT MET ({} samples, {} round(s))",
            p.recheck_samples, p.rounds
        ),
        (false, _) => "NOT MET, not reachable".to_string(),
    }
}

/// An allocation in a report: serialised as [`to_json`].
#[derive(Clone, Debug, PartialEq)]
pub struct AllocationReport(pub Allocation);

impl serde::Serialize for AllocationReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        to_json(&self.0).serialize(serializer)
    }
}
