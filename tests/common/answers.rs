//! The workflow's own answers that tests compare a command's or the window's output with
//! (not numbers copied from an earlier run).

use valve_designer::design::{Design, presets};

/// The rectangular pre-design of preset `name` (SPEC §10.3) as the workflow gives it:
/// the default targets, starting from the preset's width, 300 steps at most.
#[must_use]
pub fn rectangular_predesign(name: &str) -> Design {
    let preset = presets::load(name).unwrap();
    valve_designer::analysis::explore::predesign::rectangular(
        &preset,
        &valve_designer::analysis::explore::predesign::Targets::default(),
        preset.slot.small_base_mm,
        300,
        &valve_designer::analysis::Progress::default(),
    )
    .unwrap()
    .design
    .unwrap()
}
