//! The tolerance file (SPEC §16) as the window and `allocate` write it; `io::tolerances`
//! reads it back to the same set.

use std::fmt::Write as _;

use crate::analysis::explore::tolerances::{COST_ASSUMPTION, ToleranceSet, shipped_cost};

/// The set as TOML: `[tolerances]` in the set's order, then each entry's `[cost.KEY]`
/// (its class, and its cost model when it has one). `comment` opens the file, one `#`
/// line per line.
#[must_use]
pub fn to_toml(set: &ToleranceSet, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let shipped = set
        .entries
        .iter()
        .any(|e| e.cost.is_some() && e.cost == shipped_cost(e.tolerance.param));
    if shipped {
        let _ = writeln!(s, "# {COST_ASSUMPTION}");
    }
    s.push_str("[tolerances]\n");
    for e in &set.entries {
        let _ = writeln!(
            s,
            "\"{}\" = \"{}\"",
            e.tolerance.param.key(),
            e.tolerance.dist
        );
    }
    for e in &set.entries {
        let _ = write!(
            s,
            "\n[cost.\"{}\"]\nclass = \"{}\"\n",
            e.tolerance.param.key(),
            e.class.key()
        );
        if let Some(c) = &e.cost {
            let _ = writeln!(
                s,
                "a = {:?}\nb = {:?}\nt_min = {:?}\nt_max = {:?}",
                c.a, c.b, c.t_min, c.t_max
            );
        }
    }
    s
}
