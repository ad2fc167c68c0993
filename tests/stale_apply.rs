//! The one Apply rule, by clicking: a tool's result knows the design its job started
//! from; applied at once while the design is unchanged, otherwise the window asks
//! first, listing the keys edited since, and *Keep my edits* keeps them. And a job that
//! panics is reported with its name, not left running.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{click, pick_file, shows};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::presets;
use valve_designer::export::csv;
use valve_designer::ui::Tab;

type H = egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>;

fn slider(h: &mut H, label: &str, value: f64) {
    h.get_by_role_and_label(Role::Slider, label)
        .set_value_accesskit(value);
    h.run();
}

/// The Test bench tab with the measured-edges valve's curves loaded.
fn bench_loaded() -> (tempfile::TempDir, H) {
    let dir = tempfile::tempdir().unwrap();
    let measured = presets::load("measured-edges").unwrap();
    let curves = static_curves(&measured.to_servo().unwrap(), 401).unwrap();
    std::fs::write(
        dir.path().join("bench.csv"),
        csv::curves_to_csv(&curves).unwrap(),
    )
    .unwrap();
    let folder = dir.path().to_path_buf();
    let mut h = common::harness_with(move |app| {
        app.dialogs.last_folder = Some(folder);
        app.set_tab(Tab::TestBench);
    });
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "bench.csv");
    (dir, h)
}

#[test]
fn fit_edit_apply_keeps_the_edit_until_the_user_says_otherwise() {
    let (_dir, mut h) = bench_loaded();
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    let fitted = h.state().tools.bench.fit.as_ref().unwrap().1.design.clone();
    let fitted_b = fitted.edges.overlap_um[1];
    assert!((fitted_b - 25.0).abs() < 2.0, "{fitted_b}");
    // The user edits overlap c after the fit: the fit is drawn as stale.
    let before_fit_c = h.state().store.design.edges.overlap_um[2];
    slider(&mut h, "overlap c", before_fit_c + 3.0);
    let edited = h.state().store.design.clone();
    assert!(shows(&h, "Stale: computed for an earlier design"));
    // Apply asks first; Keep my edits keeps them and applies nothing.
    click(&mut h, "Apply to design");
    assert!(shows(&h, "Apply a stale curve fit?"));
    assert!(shows(&h, "edges.overlap_um[2]"), "the edited key is listed");
    assert_eq!(
        h.state().store.design,
        edited,
        "nothing applied before the answer"
    );
    click(&mut h, "Keep my edits");
    assert_eq!(h.state().store.design, edited, "the edit survives");
    assert!(!shows(&h, "Apply a stale curve fit?"));
    // Apply anyway: the fit's values, as one undoable edit.
    click(&mut h, "Apply to design");
    click(&mut h, "Apply anyway");
    let d = h.state().store.design.clone();
    assert_eq!(d.edges.overlap_um[1], fitted_b);
    assert_eq!(
        d.edges.overlap_um[2], fitted.edges.overlap_um[2],
        "the fit's design replaces the edit"
    );
    common::shortcut(&mut h, egui::Modifiers::COMMAND, egui::Key::Z);
    assert_eq!(
        h.state().store.design,
        edited,
        "one undo brings the edit back"
    );
}

#[test]
fn a_current_fit_applies_at_once() {
    let (_dir, mut h) = bench_loaded();
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    assert!(!shows(&h, "Stale: computed for an earlier design"));
    click(&mut h, "Apply to design");
    assert!(!shows(&h, "Apply a stale curve fit?"));
    let b = h.state().store.design.edges.overlap_um[1];
    assert!((b - 25.0).abs() < 2.0, "{b}");
}

#[test]
fn an_edit_while_the_fit_runs_makes_its_result_stale() {
    // The fit is tagged with the design at its start, not when it is collected.
    let (_dir, mut h) = bench_loaded();
    click(&mut h, "Run fit");
    let c = h.state().store.design.edges.overlap_um[2];
    slider(&mut h, "overlap c", c + 2.0);
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    let (computed_for, _) = h.state().tools.bench.fit.clone().unwrap();
    assert_eq!(computed_for.edges.overlap_um[2], c);
    assert!(shows(&h, "Stale: computed for an earlier design"));
    click(&mut h, "Apply to design");
    click(&mut h, "Keep my edits");
    assert_eq!(h.state().store.design.edges.overlap_um[2], c + 2.0);
}

#[test]
fn exploration_apply_follows_the_same_rule() {
    let mut h = common::harness_with(|app| {
        app.load_design(presets::load("rectangular-1.38").unwrap(), "rectangular");
        app.set_tab(Tab::Exploration);
    });
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    let a = h.state().store.design.edges.overlap_um[0];
    slider(&mut h, "overlap a", a + 4.0);
    let edited = h.state().store.design.clone();
    assert!(shows(&h, "Stale: computed for an earlier design"));
    click(&mut h, "Apply to design");
    assert!(shows(&h, "Apply a stale pre-design result?"));
    click(&mut h, "Keep my edits");
    assert_eq!(h.state().store.design, edited);
}

#[test]
fn a_panicking_job_is_an_error_with_its_name_not_a_run_that_never_ends() {
    let (_dir, mut h) = bench_loaded();
    // The test hook: the next "fit" job started from this (the window's) thread panics.
    valve_designer::ui::worker::inject_panic("fit");
    click(&mut h, "Run fit");
    common::run_until(&mut h, 20, |app| !app.tools.bench.fitting());
    assert!(shows(
        &h,
        "the fit job stopped on an internal error: injected panic (test hook)"
    ));
    assert!(h.state().tools.bench.fit.is_none());
    // The window goes on: the next fit runs.
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    assert!(h.state().tools.bench.fit.is_some());
}
