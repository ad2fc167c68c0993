//! Markdown documents of the recordings: the spec sheet with each item's reading and
//! reason, and the summaries of the exploration tools.

use std::fmt::Write as _;

use crate::analysis::explore::doe::DoeStudy;
use crate::analysis::explore::montecarlo::McResult;
use crate::analysis::explore::predesign::PreDesign;
use crate::analysis::spec::SpecItem;

/// The spec sheet in Markdown: a table of every item (verdict, value, requirement, the
/// reading in force and the figure that decides it), then each item's definition, its
/// other readings and, for a failing item once searched, what would make it pass
/// (SPEC §18).
#[must_use]
pub fn spec_markdown(name: &str, spec: &[SpecItem]) -> String {
    // A `|` inside a cell (|Q_L|, |Δv|) would end it.
    let cell = |t: &str| t.replace('|', "\\|");
    let mut s = format!(
        "# Specification sheet — {name}\n\n| | item | value | requirement | reading | why |\n|---|---|---|---|---|---|\n"
    );
    for i in spec {
        let _ = writeln!(
            s,
            "| **{}** | {} | {} | {} | {} | {} |",
            i.verdict.badge(),
            cell(&i.item),
            cell(&i.value_text),
            cell(&i.requirement),
            cell(&i.reading),
            cell(&i.reason)
        );
    }
    s.push_str("\n## Each item\n");
    for i in spec {
        let _ = writeln!(
            s,
            "\n**{}** ({}): {}",
            i.item,
            i.verdict.badge(),
            i.definition
        );
        for o in &i.other_readings {
            let _ = writeln!(
                s,
                "- other reading, {}: {} ({})",
                o.reading,
                o.value_text,
                o.verdict.badge()
            );
        }
        if let Some(t) = &i.to_pass {
            let _ = writeln!(s, "- to pass: {}", t.summary());
        }
    }
    s
}

/// The pre-design iteration table.
#[must_use]
pub fn predesign_markdown(p: &PreDesign) -> String {
    let mut s = String::from(
        "# Pre-design\n\n| width a [mm] | S_max [mm²] | σ [mm] | v_ext [mm/s] | v_ret [mm/s] | in band |\n|---|---|---|---|---|---|\n",
    );
    for r in &p.rows {
        let _ = writeln!(
            s,
            "| {:.2} | {:.3} | {} | {:.1} | {:.1} | {} |",
            r.width_mm,
            r.full_open_area_mm2,
            r.sigma_mm.map_or("none".into(), |v| format!("{v:.3}")),
            crate::units::m_s_to_mm_s(r.speed_extension_m_s),
            crate::units::m_s_to_mm_s(r.speed_retraction_m_s),
            r.in_band
        );
    }
    if let Some(stop) = &p.stop {
        let _ = writeln!(s, "\nno step put both speeds in the band: {stop}");
    }
    s
}

/// The DOE: R² and the prediction at the optimum per response.
#[must_use]
pub fn doe_markdown(d: &DoeStudy) -> String {
    let mut s = format!(
        "# Design of experiments: {} runs ({})\n\n| response | R² | predicted at optimum |\n|---|---|---|\n",
        d.runs.len(),
        d.source
    );
    for (k, label) in d.response_labels.iter().enumerate() {
        let predicted = d
            .optimum
            .as_ref()
            .map_or("—".to_string(), |o| format!("{:.4}", o.predicted[k]));
        let _ = writeln!(s, "| {label} | {:.4} | {predicted} |", d.surfaces[k].r2);
    }
    if let Some(o) = &d.optimum {
        let _ = writeln!(s, "\noverall desirability at the optimum: {:.3}", o.overall);
    }
    s
}

/// The Monte Carlo pass rates.
#[must_use]
pub fn mc_markdown(m: &McResult) -> String {
    let mut s = format!(
        "# Tolerance Monte Carlo: {} samples, overall pass rate {:.1} %\n\n| item | pass rate |\n|---|---|\n",
        m.samples.len(),
        m.overall_pass_rate()
    );
    for ((_, rate), text) in m.pass_rates().iter().zip(m.items.iter().map(|i| &i.text)) {
        let _ = writeln!(
            s,
            "| {text} | {} |",
            rate.map_or("not computed".into(), |r| format!("{r:.1} %"))
        );
    }
    s
}

/// The tolerance allocation (SPEC §16): verdict, yields, costs, the table and the curve.
#[must_use]
pub fn allocation_markdown(a: &crate::analysis::explore::allocate::Allocation) -> String {
    let mut s = format!(
        "# Tolerance allocation for a {} % yield: {}\n\nYield {:.2} % (95 % lower bound \
         {:.2} %) on an independent seed ({} samples), {:.2} % on the common random numbers \
         it was searched on (internal target {:.2} %, {} round(s)); cost \
         {:.2} against {:.2} for the starting tolerances (yield {:.2} %); {}.\n\n_{}_\n\n",
        a.target_yield_pct,
        crate::export::allocation::verdict_text(a),
        a.yield_pct,
        a.yield_lower_pct,
        a.recheck_samples,
        a.crn_yield_pct,
        a.internal_target_pct,
        a.rounds,
        a.cost,
        a.baseline_cost,
        a.baseline_yield_pct,
        a.sampling_text(),
        crate::analysis::explore::tolerances::COST_ASSUMPTION
    );
    if let Some(r) = &a.reason {
        let _ = writeln!(s, "{r}\n");
    }
    s.push_str("| tolerance | t now | t allocated | cost now | cost allocated | drives |\n|---|---|---|---|---|---|\n");
    for t in &a.table {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.2} | {} |",
            t.key,
            crate::units::format_sig(t.t_baseline, 3),
            crate::units::format_sig(t.t, 3),
            t.cost_baseline,
            t.cost,
            t.drives.as_deref().unwrap_or("—")
        );
    }
    let _ = writeln!(
        s,
        "\nBinding items: {}\n\n| target yield | cost | yield (searched on) | re-check | lower bound | verdict |\n|---|---|---|---|---|---|",
        if a.binding_items.is_empty() {
            "none".to_string()
        } else {
            a.binding_items.join(", ")
        }
    );
    for p in &a.curve {
        let _ = writeln!(
            s,
            "| {} % | {} | {:.2} % | {} | {} | {} |",
            p.target_yield_pct,
            if p.feasible {
                format!("{:.2}", p.cost)
            } else {
                "not reachable".to_string()
            },
            p.yield_pct,
            p.recheck_yield_pct
                .map_or("—".to_string(), |v| format!("{v:.2} %")),
            p.recheck_lower_pct
                .map_or("—".to_string(), |v| format!("{v:.2} %")),
            crate::export::allocation::curve_verdict(p)
        );
    }
    s
}
