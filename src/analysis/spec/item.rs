//! One line of the specification sheet: its value and verdict, and what explains the
//! verdict (SPEC §18): the item's definition, the reading in force, the figure that
//! decides it, its other readings, and — for a failing item, once searched — the changes
//! that would make it pass.

use crate::units::format_sig;

/// Outcome of one item.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Verdict {
    /// Requirement met.
    Pass,
    /// Requirement not met.
    Fail,
    /// Not computed yet (e.g. the Bode items before the closed-loop analysis).
    #[default]
    NotComputed,
    /// A figure shown without a limit (e.g. the rated flow until a limit is set).
    Info,
    /// A requirement the designer must state, not computable (SPEC §18): not stated yet.
    Declared,
    /// A declared requirement, stated by the designer (the statement is the value).
    Stated,
}

impl Verdict {
    pub(super) fn of(pass: bool) -> Self {
        if pass { Self::Pass } else { Self::Fail }
    }

    /// `Some(pass)`, or `None` when not computed or never judged by computation (INFO,
    /// DECLARED, STATED).
    #[must_use]
    pub fn passed(self) -> Option<bool> {
        match self {
            Self::Pass => Some(true),
            Self::Fail => Some(false),
            Self::NotComputed | Self::Info | Self::Declared | Self::Stated => None,
        }
    }

    /// Whether the item is a requirement the computation judges (pass, fail, or not
    /// computed yet): false for the INFO, DECLARED and STATED rows, which the Monte Carlo
    /// and the allocation never count.
    #[must_use]
    pub fn is_judged(self) -> bool {
        matches!(self, Self::Pass | Self::Fail | Self::NotComputed)
    }

    /// Short badge text.
    #[must_use]
    pub fn badge(self) -> &'static str {
        match self {
            Self::Pass => "PASS",
            Self::Fail => "FAIL",
            Self::NotComputed => "not computed",
            Self::Info => "INFO",
            Self::Declared => "DECLARED",
            Self::Stated => "STATED",
        }
    }
}

/// Another reading of an item than the one in force (SPEC §18), shown beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct OtherReading {
    /// The reading's key (`flow-threshold`, `less-seals`, …).
    pub key: &'static str,
    /// What it reads.
    pub reading: &'static str,
    /// Its value in the item's unit; `None` when not computed.
    pub value: Option<f64>,
    /// Its value as shown, with unit and its own limit.
    pub value_text: String,
    /// Its verdict against its own limit.
    pub verdict: Verdict,
}

/// One design change that makes a failing item pass, the others held (SPEC §18).
#[derive(Clone, Debug, PartialEq)]
pub struct PassChange {
    /// The parameter's key: a design-file key (`edges.overlap_um[1]`) or `edges.overlap_um`
    /// / `edges.radius_um` for the four together.
    pub param: String,
    /// Its label as the design panel names it.
    pub label: String,
    /// The value nearest the current one at which the item passes (file unit).
    pub value: f64,
    /// The design's current value (file unit; for the four together, their mean).
    pub current: f64,
    /// The file unit.
    pub unit: &'static str,
    /// The items that fail at that value and pass now.
    pub breaks: Vec<&'static str>,
}

/// What the search for a passing value found for one failing item.
#[derive(Clone, Debug, PartialEq)]
pub struct ToPass {
    /// One change per parameter that reaches a pass within its slider range.
    pub changes: Vec<PassChange>,
    /// The parameters tried (their keys).
    pub tried: Vec<String>,
    /// The closed-loop model the search ran its closed-loop items with.
    pub closed_loop_model: Option<&'static str>,
}

impl ToPass {
    /// One line: each change, or "none within the slider range".
    #[must_use]
    pub fn summary(&self) -> String {
        if self.changes.is_empty() {
            return "none within the slider range".to_string();
        }
        self.changes
            .iter()
            .map(|c| {
                let breaks = if c.breaks.is_empty() {
                    "breaks none".to_string()
                } else {
                    format!("breaks {}", c.breaks.join(", "))
                };
                let unit = if c.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", c.unit)
                };
                format!(
                    "{} = {}{unit} (now {}; {breaks})",
                    c.label,
                    trimmed(c.value),
                    trimmed(c.current),
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// One line of the specification sheet.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpecItem {
    /// Stable identifier, e.g. `dead_stroke`.
    pub id: &'static str,
    /// Item text as on the sheet.
    pub item: String,
    /// Value in `unit`; `None` when not computed.
    pub value: Option<f64>,
    /// Unit of `value`.
    pub unit: &'static str,
    /// Value as shown, with unit.
    pub value_text: String,
    /// Requirement as shown, with unit.
    pub requirement: String,
    /// Outcome.
    pub verdict: Verdict,
    /// The item's definition: one sentence with its SPEC reference.
    pub definition: &'static str,
    /// The reading in force.
    pub reading: String,
    /// Its key when the item has reading options (`overlap`, `hydraulic`, …), else empty.
    pub reading_key: &'static str,
    /// The figure that decides the verdict.
    pub reason: String,
    /// The item's other readings, each with its value and verdict.
    pub other_readings: Vec<OtherReading>,
    /// The dead stroke's two sides `[extension, retraction]` in `unit` (E21).
    pub sides: Option<[f64; 2]>,
    /// For a failing item once searched: what would make it pass.
    pub to_pass: Option<ToPass>,
}

/// A computed item.
pub(super) fn item(
    id: &'static str,
    text: &str,
    value: f64,
    unit: &'static str,
    requirement: String,
    pass: bool,
) -> SpecItem {
    SpecItem {
        id,
        item: text.to_string(),
        value: Some(value),
        unit,
        value_text: format!("{} {unit}", format_sig(value, 4)),
        requirement,
        verdict: Verdict::of(pass),
        ..SpecItem::default()
    }
}

/// An item not computed yet.
pub(super) fn pending(
    id: &'static str,
    text: &str,
    unit: &'static str,
    requirement: String,
) -> SpecItem {
    SpecItem {
        id,
        item: text.to_string(),
        unit,
        value_text: "not computed".to_string(),
        requirement,
        verdict: Verdict::NotComputed,
        ..SpecItem::default()
    }
}

/// An item that could not be computed for a reason the sheet shows (a fail).
pub(super) fn failed(
    id: &'static str,
    text: &str,
    unit: &'static str,
    requirement: String,
    why: String,
) -> SpecItem {
    SpecItem {
        id,
        item: text.to_string(),
        unit,
        reason: why.clone(),
        value_text: why,
        requirement,
        verdict: Verdict::Fail,
        ..SpecItem::default()
    }
}

/// The item as another reading beside the one in force.
pub(super) fn as_other(key: &'static str, reading: &'static str, it: &SpecItem) -> OtherReading {
    OtherReading {
        key,
        reading,
        value: it.value,
        value_text: format!("{} ({})", it.value_text, it.requirement),
        verdict: it.verdict,
    }
}

/// `x` to 4 significant figures without trailing zeros (`90`, `0.4`, `100.9`).
pub(super) fn trimmed(x: f64) -> String {
    let t = format_sig(x, 4);
    if t.contains('.') && !t.contains('e') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// The figure that decides a verdict, from the item's value and its bounds `(lowest,
/// highest)` allowed: how far inside (the margin to the nearer bound) or outside.
#[must_use]
pub fn bound_reason(it: &SpecItem, bounds: Option<(Option<f64>, Option<f64>)>) -> String {
    let Some(v) = it.value else {
        return match it.verdict {
            Verdict::NotComputed => "not computed yet".to_string(),
            _ => it.value_text.clone(),
        };
    };
    let u = if it.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", it.unit)
    };
    let s = trimmed;
    match bounds {
        Some((Some(lo), Some(_))) if v < lo => {
            format!("{}{u} is below {}{u} by {}{u}", s(v), s(lo), s(lo - v))
        }
        Some((Some(_), Some(hi))) if v > hi => {
            format!("{}{u} is above {}{u} by {}{u}", s(v), s(hi), s(v - hi))
        }
        Some((Some(lo), Some(hi))) => format!(
            "{}{u} is inside {}…{}{u}, {}{u} from the nearer end",
            s(v),
            s(lo),
            s(hi),
            s((v - lo).min(hi - v))
        ),
        Some((Some(lo), None)) if it.verdict == Verdict::Fail => {
            format!("{}{u} is short of {}{u} by {}{u}", s(v), s(lo), s(lo - v))
        }
        Some((Some(lo), None)) => format!("{}{u} ≥ {}{u}, margin {}{u}", s(v), s(lo), s(v - lo)),
        Some((None, Some(hi))) if it.verdict == Verdict::Fail => {
            format!("{}{u} exceeds {}{u} by {}{u}", s(v), s(hi), s(v - hi))
        }
        Some((None, Some(hi))) => format!("{}{u} ≤ {}{u}, margin {}{u}", s(v), s(hi), s(hi - v)),
        _ => it.value_text.clone(),
    }
}
