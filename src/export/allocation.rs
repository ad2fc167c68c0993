//! The tolerance allocation (SPEC §16) as text and JSON: `allocate`'s output and the
//! allocation section of `report`.

use std::fmt::Write as _;

use crate::analysis::explore::allocate::Allocation;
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
        "target_yield_pct": a.target_yield_pct,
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

/// The allocation as text: the verdict, yields and costs, the table, the curve.
#[must_use]
pub fn to_text(a: &Allocation) -> String {
    let mut s = format!(
        "Tolerance allocation for a {} % yield (every item of the sheet; the closed loop \
         quasi-static): {}\n",
        a.target_yield_pct,
        if a.feasible {
            "feasible"
        } else {
            "NOT FEASIBLE"
        }
    );
    if let Some(r) = &a.reason {
        let _ = writeln!(s, "  {r}");
    }
    if a.feasible && a.yield_pct < a.target_yield_pct {
        let _ = writeln!(
            s,
            "  WARNING: below the target on the independent seed; more --samples make the \
             estimate surer"
        );
    }
    let _ = writeln!(
        s,
        "  yield {:.2} % (95 % lower bound {:.2} %) on an independent seed ({}), {:.2} % on \
         the common random numbers (seed {}), {} samples each\n  cost {:.2}, the starting \
         tolerances {:.2} (yield {:.2} %)\n  {}\n  {COST_ASSUMPTION}\n",
        a.yield_pct,
        a.yield_lower_pct,
        a.check_seed,
        a.crn_yield_pct,
        a.seed,
        a.samples,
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
        "\n  cost–yield curve\n  {:>8} {:>10} {:>10}",
        "target", "cost", "yield"
    );
    for p in &a.curve {
        let _ = writeln!(
            s,
            "  {:>6} % {:>10} {:>8.2} %",
            p.target_yield_pct,
            if p.feasible {
                format!("{:.2}", p.cost)
            } else {
                "infeasible".to_string()
            },
            p.yield_pct
        );
    }
    let _ = writeln!(s, "\n  {} sheets evaluated", a.evaluations);
    s
}

/// An allocation in a report: serialised as [`to_json`].
#[derive(Clone, Debug, PartialEq)]
pub struct AllocationReport(pub Allocation);

impl serde::Serialize for AllocationReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        to_json(&self.0).serialize(serializer)
    }
}
