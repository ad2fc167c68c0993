//! Curves first (issue 19): a slider change publishes the static curves in the frame that
//! asked for them, and the later stages (slider marks, redundancy, closed loop) after it,
//! each tagged with the revision it was computed for; an older stage never lands on a
//! newer design.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::time::Duration;

use common::{harness_with, run_until};
use valve_designer::analysis::Verdict;
use valve_designer::ui::{FrameBudget, Tab};

/// The window as a user has it: the frame waits for the curves only.
fn live(tab: Tab) -> egui_kittest::Harness<'static, valve_designer::ui::DesignerApp> {
    let mut h = harness_with(move |app| app.set_tab(tab));
    h.state_mut().budget = FrameBudget {
        compute: Duration::from_secs(20),
        every_stage: false,
    };
    h
}

#[test]
fn the_curves_of_a_slider_change_come_first_and_the_redundancy_follows() {
    let mut h = live(Tab::Overview);
    let before = h.state().store.revision();
    h.state_mut().store.design.slot.small_base_mm = 0.9;
    h.step();
    let app = h.state();
    let r = app.store.results.as_ref().unwrap();
    // The curves are of the new design, in the frame that changed it.
    assert!(!app.stale());
    assert_eq!(r.design.slot.small_base_mm, 0.9);
    assert_ne!(r.revision, before);
    assert!(app.store.is_current(r.revision));
    // The redundancy analysis waits for the design to be quiet: not there yet, and the
    // sheet says its items are pending rather than showing the previous design's.
    assert!(r.current_redundancy().is_none());
    assert!(app.computing());
    let pending = |id: &str| {
        app.store
            .spec_items
            .iter()
            .find(|i| i.id == id)
            .map(|i| i.verdict)
    };
    assert_eq!(pending("desync_lever"), Some(Verdict::NotComputed));
    // It arrives by itself, of the same revision, and the sheet takes it.
    run_until(&mut h, 60, |app| !app.computing());
    let app = h.state();
    let r = app.store.results.as_ref().unwrap();
    assert!(r.current_redundancy().is_some());
    let verdict = app
        .store
        .spec_items
        .iter()
        .find(|i| i.id == "desync_lever")
        .map(|i| i.verdict);
    assert!(
        matches!(verdict, Some(Verdict::Pass | Verdict::Fail)),
        "{verdict:?}"
    );
}

#[test]
fn a_drag_keeps_the_curves_current_and_the_last_design_gets_every_stage() {
    let mut h = live(Tab::Overview);
    // A drag: a new value every frame; each frame's curves are its own.
    for k in 0..12 {
        let a = 0.7 + 0.01 * f64::from(k);
        h.state_mut().store.design.slot.small_base_mm = a;
        h.step();
        let r = h.state().store.results.as_ref().unwrap();
        assert_eq!(r.design.slot.small_base_mm, a, "frame {k}");
        assert!(!h.state().stale(), "frame {k}");
    }
    // Released: the later stages of the last design arrive, and only of it.
    run_until(&mut h, 60, |app| !app.computing());
    let app = h.state();
    let r = app.store.results.as_ref().unwrap();
    assert_eq!(r.design.slot.small_base_mm, 0.7 + 0.11);
    let (revision, _) = r.redundancy.as_ref().unwrap();
    assert_eq!(*revision, r.revision);
    assert!(app.store.is_current(*revision));
}
