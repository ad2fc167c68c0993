//! The sheet's rows no computation judges (SPEC §18): the rated flow `Q_N`, a catalogue
//! figure shown as INFO unless the user sets a limit, and the study's declared items
//! (Table 2: the protection filter, the external leakage, the lever and stop loads),
//! DECLARED until the designer states them, then STATED with the statement. None of them
//! passes or fails by computation, and the Monte Carlo and the allocation never count
//! them.

use std::collections::BTreeMap;

use super::{SpecItem, SpecLimits, Verdict, item};
use crate::analysis::statics::figures::Figures;
use crate::units::{format_sig, m3_s_to_l_min};

/// A designer's statement of a declared item: `[declared.<id>]` in the limits file.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Statement {
    /// What the designer states (the part, the test, the reference).
    pub text: String,
    /// A figure, when the statement has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Its unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

/// The declared items of the study's Table 2: (id, sheet text, the study's requirement).
pub const DECLARED: [(&str, &str, &str); 3] = [
    ("filter", "protection filter", "100 µm (Table 2)"),
    (
        "external_leakage",
        "external leakage",
        "1 drop per 100 full-stroke movements new, 1 per 25 in use (Table 2)",
    ),
    (
        "lever_loads",
        "lever and stop loads",
        "per FAR/JAR (Table 2)",
    ),
];

/// The statements of the declared items, by id.
pub type Statements = BTreeMap<String, Statement>;

/// Checks that every statement names a declared item and says something.
///
/// # Errors
/// The first statement that is wrong, named with its key.
pub fn validate(statements: &Statements) -> Result<(), String> {
    let ids: Vec<&str> = DECLARED.iter().map(|d| d.0).collect();
    for (id, s) in statements {
        if !ids.contains(&id.as_str()) {
            return Err(format!(
                "declared.{id}: not a declared item; must be one of {}",
                ids.join(" | ")
            ));
        }
        if s.text.trim().is_empty() {
            return Err(format!(
                "declared.{id}.text = '': must state the part or the test"
            ));
        }
        if let Some(v) = s.value
            && !v.is_finite()
        {
            return Err(format!(
                "declared.{id}.value = {v}: must be a finite number"
            ));
        }
    }
    Ok(())
}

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
            return super::pending(id, text, "N", requirement);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_statement_of_no_declared_item_or_of_nothing_is_named() {
        let mut s = Statements::new();
        s.insert(
            "filter".to_string(),
            Statement {
                text: "Pall 100 µm".to_string(),
                value: Some(100.0),
                unit: Some("µm".to_string()),
            },
        );
        assert_eq!(validate(&s), Ok(()));
        s.insert("pump".to_string(), Statement::default());
        assert_eq!(
            validate(&s).unwrap_err(),
            "declared.pump: not a declared item; must be one of filter | external_leakage | lever_loads"
        );
        s.remove("pump");
        s.insert("lever_loads".to_string(), Statement::default());
        assert!(
            validate(&s)
                .unwrap_err()
                .starts_with("declared.lever_loads.text")
        );
    }
}
