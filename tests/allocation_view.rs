//! The tolerance allocation's view on an answer that is not met: what *Apply allocated
//! tolerances* says when hovered, through the window's widgets.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use common::{click, shows};
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::presets;
use valve_designer::ui::Tab;

/// A 6 µm valve, 60 samples, a 90 % target: reachable on its own 60 samples, not on the
/// independent re-check (82.65 %, lower bound 81.47 % when this test was written). Its
/// Apply is still offered, and its hover says the answer is below the target.
#[test]
fn a_not_met_allocations_apply_says_it_is_below_the_target() {
    let mut six = presets::default_design();
    six.name = "Six".into();
    six.edges.overlap_um = [6.0; 4];
    let mut h = common::harness_with(move |app| {
        app.load_design(six, "the test");
        app.set_tab(Tab::Exploration);
    });
    click(&mut h, "Tolerance Monte Carlo");
    h.get_by_label("samples").set_value_accesskit(60.0);
    h.get_by_label("target yield").set_value_accesskit(90.0);
    h.run();
    click(&mut h, "Allocate tolerances");
    common::run_until(&mut h, 300, |app| !app.tools.explore.running());
    let a = h.state().tools.explore.allocation.clone().unwrap();
    assert!(a.feasible && !a.met, "{a:?}");
    assert!(shows(&h, "this allocation (90 %, not met)"));
    assert!(!shows(
        &h,
        "NOT MET on an independent seed: these are the best found"
    ));
    h.get_by_label("Apply allocated tolerances").hover();
    h.run();
    assert!(shows(
        &h,
        "NOT MET on an independent seed: these are the best found, below the target"
    ));
}
