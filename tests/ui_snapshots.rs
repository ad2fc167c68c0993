//! Snapshot tests of the whole window, rendered off-screen with wgpu (lavapipe on CPU).
//! Update with `UPDATE_SNAPSHOTS=1 cargo test --release --test ui_snapshots`.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::presets;
use valve_designer::ui::Tab;

fn options() -> egui_kittest::SnapshotOptions {
    // CPU rasterisers agree to the pixel on the same machine kind; allow a sliver of
    // antialiasing noise across Mesa versions.
    egui_kittest::SnapshotOptions::new()
        .threshold(1.0)
        .max_failed_pixels(400)
}

#[test]
fn window_on_the_default_design() {
    let mut h = common::harness();
    h.snapshot_options("window_default", &options());
}

#[test]
fn window_on_the_trapezoid_a0_6_preset_speed_gain() {
    let mut h = common::harness_with(|app| {
        app.load_design(
            presets::load("trapezoid-a0.6").unwrap(),
            "preset trapezoid-a0.6",
        );
        app.set_tab(Tab::SpeedGain);
    });
    h.snapshot_options("window_trapezoid_a0_6", &options());
}

#[test]
fn window_on_the_rectangular_preset() {
    let mut h = common::harness_with(|app| {
        app.load_design(
            presets::load("rectangular-1.38").unwrap(),
            "preset rectangular-1.38",
        );
    });
    h.snapshot_options("window_rectangular", &options());
}

#[test]
fn window_with_the_small_base_sweep() {
    let mut h = common::harness_with(|app| {
        app.settings.sweep.steps = 9;
        app.set_tab(Tab::Sweep);
        app.run_sweep();
    });
    common::run_until(&mut h, 120, |app| app.sweep.running.is_none());
    assert!(h.state().sweep.last.is_some());
    h.snapshot_options("window_sweep", &options());
}

#[test]
fn window_in_an_error_state() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "S_max (all slots)")
        .set_value_accesskit(0.3);
    h.run();
    assert!(h.state().errors.is_some());
    h.snapshot_options("window_error_state", &options());
}

#[test]
fn bode_panel_on_the_default_design() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    assert!(h.state().closed_loop_result().is_some());
    h.snapshot_options("bode_panel", &options());
}

#[test]
fn time_response_on_the_dynamic_model() {
    let mut h = common::harness_with(|app| {
        let mut d = presets::default_design();
        d.dynamics = Some(valve_designer::design::DynamicsSection {
            model: valve_designer::model::closed_loop::ModelKind::Dynamic,
            ..Default::default()
        });
        app.load_design(d, "dynamic");
        app.set_tab(Tab::TimeResponse);
    });
    assert!(h.state().closed_loop_result().is_some());
    h.snapshot_options("time_response_dynamic", &options());
}

/// A bench measurement of the measured-edges preset (the model's own curves, as a bench
/// would give them), written where the app can load it.
fn bench_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let servo = presets::load("measured-edges").unwrap().to_servo().unwrap();
    let curves = valve_designer::analysis::statics::curves::static_curves(&servo, 81).unwrap();
    let path = dir.join("bench.csv");
    std::fs::write(
        &path,
        valve_designer::export::csv::curves_to_csv(&curves).unwrap(),
    )
    .unwrap();
    path
}

#[test]
fn measured_overlay_on_the_plots() {
    let dir = tempfile::tempdir().unwrap();
    let path = bench_csv(dir.path());
    let mut h = common::harness_with(move |app| app.load_measured_path(&path));
    assert!(h.state().bench.measured.is_some());
    h.snapshot_options("measured_overlay", &options());
}

#[test]
fn test_bench_panel_with_fit_and_asymptotic_method() {
    let dir = tempfile::tempdir().unwrap();
    let path = bench_csv(dir.path());
    let mut h = common::harness_with(move |app| {
        app.load_measured_path(&path);
        app.set_tab(Tab::TestBench);
    });
    h.get_by_label("Run fit").click();
    h.run_ok();
    common::run_until(&mut h, 60, |app| !app.bench.fitting());
    assert!(h.state().bench.fit.is_some());
    h.get_by_label("Calibrate offsets").click();
    h.run();
    h.get_by_label("Add step to the history").click();
    h.run();
    assert_eq!(h.state().bench.history.len(), 1);
    h.snapshot_options("test_bench_panel", &options());
}

#[test]
fn exploration_doe_and_monte_carlo() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    h.get_by_label("Design of experiments").click();
    h.run();
    h.get_by_label("Run").click();
    h.run_ok();
    common::run_until(&mut h, 120, |app| !app.explore.running());
    assert!(h.state().explore.doe.is_some());
    h.snapshot_options("exploration_doe", &options());
    h.get_by_label("Tolerance Monte Carlo").click();
    h.run();
    h.state_mut().explore.samples = 200;
    h.get_by_label("Run").click();
    h.run_ok();
    common::run_until(&mut h, 120, |app| !app.explore.running());
    assert_eq!(h.state().explore.mc.as_ref().unwrap().samples.len(), 200);
    h.snapshot_options("exploration_monte_carlo", &options());
}
