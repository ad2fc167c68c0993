//! The sheet's rows no computation judges (SPEC §18): the rated flow `Q_N`, a catalogue
//! figure shown as INFO unless the user sets a limit, and the study's declared items
//! (Table 2: the protection filter, the external leakage, the lever and stop loads),
//! DECLARED until the designer states them, then STATED with the statement. None of them
//! passes or fails by computation, and the Monte Carlo and the allocation never count
//! them. The input load at the lever (SPEC E22) is built here too.

use super::declared::DECLARED;
use super::item::{SpecItem, Verdict, item, pending};
use super::limits::SpecLimits;
use crate::analysis::statics::figures::Figures;
use crate::units::{format_sig, m3_s_to_l_min};

impl SpecLimits {
    /// The rated flow `Q_N` at 70 bar (SPEC §18): INFO without a limit, judged against
    /// `rated_flow_min_l_min` when one is set.
    pub(super) fn rated_flow_item(&self, f: &Figures) -> SpecItem {
        let q = m3_s_to_l_min(f.rated_flow_70bar_m3_s);
        let text = "rated flow Q_N (70 bar, ports shorted, no restriction)";
        match self.rated_flow_min_l_min {
            Some(min) => item(
                "rated_flow_70bar",
                text,
                q,
                "L/min",
                format!("≥ {min} L/min"),
                q >= min,
            ),
            None => {
                let mut it = item(
                    "rated_flow_70bar",
                    text,
                    q,
                    "L/min",
                    "no limit (a catalogue figure; set one in the limits)".to_string(),
                    true,
                );
                it.verdict = Verdict::Info;
                it.reason = format!(
                    "{} L/min: the valve's catalogue figure, no limit set",
                    format_sig(q, 4)
                );
                it
            }
        }
    }

    /// The input load at the lever (SPEC E22): nominal (`one_body` false) or with one
    /// circuit lost, the worse body; its assumptions said beside the value.
    pub(super) fn input_load_item(&self, f: &Figures, one_body: bool) -> SpecItem {
        let (id, text) = if one_body {
            (
                "one_body_input_load",
                "input load at the lever (one circuit lost)",
            )
        } else {
            ("input_load", "input load at the lever")
        };
        let requirement = format!("≤ {} N", self.input_load_max_n);
        let Some(l) = &f.input_load else {
            return pending(id, text, "N", requirement);
        };
        let (w, lost) = if one_body {
            let (w, k) = l.worst_lost();
            (w, format!("body {} lost, ", k + 1))
        } else {
            (l.worst_nominal(), String::new())
        };
        let mut it = item(
            id,
            text,
            w.force_n,
            "N",
            requirement,
            w.force_n <= self.input_load_max_n,
        );
        it.value_text = format!(
            "{} N ({lost}at {} % opening; assumed θ = {}°, spool friction {} N)",
            format_sig(w.force_n, 3),
            format_sig(
                100.0 * w.opening_m / l.opening_m.last().copied().unwrap_or(1.0),
                3
            ),
            format_sig(l.jet_angle_deg, 3),
            format_sig(l.spool_friction_n, 3)
        );
        it
    }

    /// The declared items, DECLARED until stated, then STATED with the statement.
    pub(super) fn declared_items(&self) -> Vec<SpecItem> {
        DECLARED
            .iter()
            .map(|&(id, text, requirement)| {
                let (verdict, value_text, reason, value) = match self.declared.get(id) {
                    Some(s) => {
                        let figure = match (s.value, s.unit.as_deref()) {
                            (Some(v), Some(u)) => format!(" ({} {u})", format_sig(v, 4)),
                            (Some(v), None) => format!(" ({})", format_sig(v, 4)),
                            _ => String::new(),
                        };
                        (
                            Verdict::Stated,
                            format!("{}{figure}", s.text),
                            "stated by the designer; not judged by computation".to_string(),
                            s.value,
                        )
                    }
                    None => (
                        Verdict::Declared,
                        "to be stated by the designer".to_string(),
                        format!(
                            "not computable: state it as [declared.{id}] in the limits file or in the Specification panel"
                        ),
                        None,
                    ),
                };
                SpecItem {
                    id,
                    item: format!("{text} (declared)"),
                    value,
                    unit: "",
                    value_text,
                    requirement: requirement.to_string(),
                    verdict,
                    reason,
                    ..SpecItem::default()
                }
            })
            .collect()
    }
}
