//! One rule for every *Apply* of a tool's design (the curve fit, the servo fit, the
//! exploration tools, Compare's adapted valve): a result carries the design it was
//! computed for, taken when its job *started*. It is applied at once when the design has
//! not changed since; otherwise the window asks first, listing the design keys that
//! differ between then and now, since applying would undo those edits. A stale result is
//! drawn as stale ([`stale_note`]).

use egui::{RichText, Ui};

use crate::analysis::compare::{ParameterChange, parameter_changes};
use crate::design::Design;

/// A tool's design to put in the window's design, with the design it was computed for.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignResult {
    /// The tool, as the messages name it ("curve fit").
    pub tool: &'static str,
    /// The design the tool's job started from.
    pub computed_for: Design,
    /// The design it proposes.
    pub result: Design,
}

/// Equal as designs: the name does not count (an Apply keeps the current name).
#[must_use]
pub fn same_design(a: &Design, b: &Design) -> bool {
    if a.name == b.name {
        return a == b;
    }
    let mut b = b.clone();
    b.name.clone_from(&a.name);
    *a == b
}

impl DesignResult {
    /// `tool`'s `result`, computed for `computed_for`.
    #[must_use]
    pub fn new(tool: &'static str, computed_for: &Design, result: &Design) -> Self {
        Self {
            tool,
            computed_for: computed_for.clone(),
            result: result.clone(),
        }
    }

    /// True when the design has not changed since the result's job started.
    #[must_use]
    pub fn is_current(&self, current: &Design) -> bool {
        same_design(&self.computed_for, current)
    }

    /// The design keys edited since the job started, with their value then (`a`) and now
    /// (`b`); a change no numeric key shows (the slot's shape, say) is one entry `slot or
    /// other settings`. Empty when the result is current.
    #[must_use]
    pub fn edits_since(&self, current: &Design) -> Vec<ParameterChange> {
        if self.is_current(current) {
            return Vec::new();
        }
        let mut keys = parameter_changes(&self.computed_for, current);
        if keys.is_empty() {
            keys.push(ParameterChange {
                key: "slot or other settings".into(),
                a: None,
                b: None,
            });
        }
        keys
    }
}

/// What a result is current against: the design, and the last applied result's start
/// design with the design it made (applying a second result of the same run, as the
/// inverse design's rectangle after its profile, is not an edit since that run).
#[derive(Clone, Copy, Debug)]
pub struct Baseline<'a> {
    /// The design now.
    pub current: &'a Design,
    /// The last applied result's start design and the design it made.
    pub last_applied: Option<&'a (Design, Design)>,
}

impl Baseline<'_> {
    /// True when a result computed for `computed_for` applies without asking.
    #[must_use]
    pub fn is_current(&self, computed_for: &Design) -> bool {
        same_design(computed_for, self.current)
            || self.last_applied.is_some_and(|(from, to)| {
                same_design(from, computed_for) && same_design(to, self.current)
            })
    }
}

/// One line per edited key: `key: then → now`.
#[must_use]
pub fn edits_text(edits: &[ParameterChange]) -> Vec<String> {
    let v = |x: Option<f64>| x.map_or_else(|| "—".to_string(), |x| format!("{x}"));
    edits
        .iter()
        .map(|c| {
            if c.a.is_none() && c.b.is_none() {
                c.key.clone()
            } else {
                format!("{}: {} -> {}", c.key, v(c.a), v(c.b))
            }
        })
        .collect()
}

/// Under a tool's result: when it was computed for an earlier design, says so (in the
/// warning colour) with the keys edited since. True when stale.
pub fn stale_note(ui: &mut Ui, computed_for: &Design, baseline: Baseline<'_>) -> bool {
    if baseline.is_current(computed_for) {
        return false;
    }
    let edits = parameter_changes(computed_for, baseline.current);
    let what = match edits.len() {
        0 => "the slot or other settings changed".to_string(),
        1 => format!("{} changed", edits[0].key),
        n => format!("{n} keys changed"),
    };
    ui.label(
        RichText::new(format!(
            "Stale: computed for an earlier design ({what} since); Apply asks first"
        ))
        .color(ui.visuals().warn_fg_color),
    )
    .on_hover_text(edits_text(&edits).join("\n"));
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_is_current_until_the_design_changes_and_lists_the_edits() {
        let start = Design::default();
        let mut fitted = start.clone();
        fitted.flow.cq += 0.01;
        let r = DesignResult::new("curve fit", &start, &fitted);
        let mut renamed = start.clone();
        renamed.name = "other".into();
        assert!(r.is_current(&start) && r.is_current(&renamed));
        assert!(r.edits_since(&renamed).is_empty());
        let mut edited = start.clone();
        edited.slot.small_base_mm += 0.1;
        assert!(!r.is_current(&edited));
        let edits = r.edits_since(&edited);
        assert_eq!(edits.len(), 1, "{edits:?}");
        assert_eq!(edits[0].key, "slot.small_base_mm");
        assert_eq!(edits[0].a, Some(start.slot.small_base_mm));
        assert_eq!(edits[0].b, Some(edited.slot.small_base_mm));
    }
}
