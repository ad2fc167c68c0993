//! The checklist's view model: its counts line and one row per item, every text formatted
//! once when a result arrives (not per frame).

use crate::analysis::{SpecItem, Verdict};

/// The checklist as drawn: its counts line and one row per item, every text formatted
/// once when a result arrives (not per frame).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpecView {
    /// "n pass · n fail · n pending".
    pub counts: String,
    /// One row per item, in sheet order.
    pub rows: Vec<SpecRow>,
}

/// One item of the checklist as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecRow {
    /// The item's id.
    pub id: &'static str,
    /// Its verdict.
    pub verdict: Verdict,
    /// The item's text.
    pub item: String,
    /// Hover text: the definition, the reading and the figure that decides it.
    pub hover: String,
    /// The value as text.
    pub value: String,
    /// "required …".
    pub required: String,
    /// The definition, with its SPEC reference.
    pub definition: String,
    /// "reading: …".
    pub reading: String,
    /// "why: …": the figure that decides the verdict.
    pub reason: String,
    /// The other readings, each "label: value (limit)" with its verdict.
    pub others: Vec<(String, Verdict)>,
    /// "to pass: …" once searched, for a failing item.
    pub to_pass: Option<String>,
}

impl SpecView {
    /// The rows of `items`.
    #[must_use]
    pub fn new(items: &[SpecItem]) -> Self {
        let passed = items.iter().filter(|i| i.verdict == Verdict::Pass).count();
        let failed = items.iter().filter(|i| i.verdict == Verdict::Fail).count();
        let unjudged = items.iter().filter(|i| !i.verdict.is_judged()).count();
        let pending = items.len() - passed - failed - unjudged;
        Self {
            counts: format!(
                "{passed} pass · {failed} fail · {pending} pending · {unjudged} info / declared"
            ),
            rows: items
                .iter()
                .map(|i| SpecRow {
                    id: i.id,
                    verdict: i.verdict,
                    item: i.item.clone(),
                    hover: format!(
                        "{}\nreading: {}\nwhy: {}\n({}: {})",
                        i.definition, i.reading, i.reason, i.id, i.requirement
                    ),
                    value: i.value_text.clone(),
                    required: format!("required {}", i.requirement),
                    definition: i.definition.to_string(),
                    reading: format!("reading: {}", i.reading),
                    reason: format!("why: {}", i.reason),
                    others: i
                        .other_readings
                        .iter()
                        .map(|o| (format!("{}: {}", o.reading, o.value_text), o.verdict))
                        .collect(),
                    to_pass: i
                        .to_pass
                        .as_ref()
                        .map(|t| format!("to pass: {}", t.summary())),
                })
                .collect(),
        }
    }
}
