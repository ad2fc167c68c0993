//! Snapshot tests of the whole window, rendered off-screen with wgpu (lavapipe on CPU): a
//! guard against *unintended* change of what the user sees (each test also asserts what
//! the picture must show). Update with `UPDATE_SNAPSHOTS=1 cargo test --release --test
//! ui_snapshots` (refused on CI), naming each regenerated snapshot and why in the commit.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::format_push_string)]

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::presets;
use valve_designer::ui::Tab;

/// True when some widget's label contains `text`.
fn shows(h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>, text: &str) -> bool {
    h.query_all_by_label_contains(text).next().is_some()
}

/// The checklist's verdict of `id`, as the window shows it.
fn verdict(
    h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>,
    id: &str,
) -> valve_designer::analysis::Verdict {
    h.state()
        .store
        .spec_items
        .iter()
        .find(|i| i.id == id)
        .unwrap_or_else(|| panic!("no spec item {id}"))
        .verdict
}

/// The sheet's header says the counts of its own items: what the window shows, counted
/// from the items it shows, and the ids of those that fail.
fn header_counts_its_items(
    h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>,
) -> Vec<String> {
    use valve_designer::analysis::Verdict;
    let items = &h.state().store.spec_items;
    let count = |v: Verdict| items.iter().filter(|i| i.verdict == v).count();
    let header = format!(
        "{} pass · {} fail · {} pending",
        count(Verdict::Pass),
        count(Verdict::Fail),
        count(Verdict::NotComputed)
    );
    assert!(shows(h, &header), "the header {header}");
    items
        .iter()
        .filter(|i| i.verdict == Verdict::Fail)
        .map(|i| i.id.to_string())
        .collect()
}

fn options() -> egui_kittest::SnapshotOptions {
    // Snapshots are never rewritten on CI.
    let _ = common::guard::update_requested("UPDATE_SNAPSHOTS");
    // CPU rasterisers agree to the pixel on the same machine kind; allow a sliver of
    // antialiasing noise across Mesa versions.
    egui_kittest::SnapshotOptions::new()
        .threshold(1.0)
        .max_failed_pixels(400)
}

#[test]
fn window_on_the_default_design() {
    use valve_designer::analysis::Verdict::{Fail, Pass};
    let mut h = common::harness();
    // What the picture must show: the checklist read as the study reads it (the dead
    // stroke 0.060 mm per side passes, the small amplitude fails), the readings above it,
    // the speed gain with the stand-in reference, all five plots.
    assert_eq!(header_counts_its_items(&h), ["small_amplitude"]);
    assert_eq!(verdict(&h, "dead_stroke"), Pass);
    assert_eq!(verdict(&h, "small_amplitude"), Fail);
    assert_eq!(verdict(&h, "mixability"), Pass);
    for legend in [
        "speed gain: Trapezoid a=0.8 mm",
        "reference (model stand-in (not measured))",
        "±10 mm/s mixability band",
        "extension, X = +x_max",
        "flow gain (ports shorted)",
        "P1 (chamber 1)",
        "leakage (ports blocked)",
    ] {
        assert!(shows(&h, legend), "{legend}");
    }
    assert!(shows(&h, "MODEL STAND-IN"));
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
    // A round trip, true by construction: the shipped stand-in reference is computed from
    // this very preset, so its speed gain lies on the reference to rounding. It checks
    // that the window compares the shown design with the reference in force (the
    // pipeline), not the model (tests/independent_reference.rs does that).
    assert!(shows(&h, "speed gain: Trapezoid a=0.6 mm"));
    assert_eq!(
        verdict(&h, "mixability"),
        valve_designer::analysis::Verdict::Pass
    );
    assert!(
        h.state()
            .store
            .analysis()
            .unwrap()
            .mixability
            .as_ref()
            .unwrap()
            .max_abs_dv_m_s
            < 1e-9
    );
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
    // The first valve does not mix: |Δv| 13.5 mm/s at 34.5 %, failing openings in red.
    assert_eq!(
        verdict(&h, "mixability"),
        valve_designer::analysis::Verdict::Fail
    );
    assert_eq!(
        verdict(&h, "dead_stroke"),
        valve_designer::analysis::Verdict::Pass
    );
    assert!(
        shows(&h, "|Δv| ≥ 10 mm/s"),
        "the failing openings are marked"
    );
    let failing = header_counts_its_items(&h);
    assert!(failing.iter().any(|id| id == "mixability"), "{failing:?}");
    h.snapshot_options("window_rectangular", &options());
}

#[test]
fn window_with_the_small_base_sweep() {
    let mut h = common::harness_with(|app| {
        app.store.settings.sweep.sweep.steps = 9;
        app.set_tab(Tab::Sweep);
        app.run_sweep();
    });
    common::run_until(&mut h, 120, |app| app.tools.sweep.running.is_none());
    assert!(h.state().tools.sweep.last.is_some());
    assert!(shows(&h, "control rule:"));
    h.snapshot_options("window_sweep", &options());
}

#[test]
fn flow_gain_tab_with_the_input_load() {
    // The valve tab: the flow gain over the force at the input lever (SPEC E22).
    let mut h = common::harness_with(|app| app.set_tab(Tab::FlowGain));
    assert!(shows(&h, "body 2 lost"));
    assert!(shows(&h, "spec ≤ 3 N"));
    h.snapshot_options("flow_gain_input_load", &options());
}

#[test]
fn window_in_an_error_state() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "S_max (all slots)")
        .set_value_accesskit(0.3);
    h.run();
    assert!(h.state().store.errors.is_some());
    assert!(shows(&h, "invalid: slot.full_open_area_mm2 = 0.3"));
    assert!(shows(&h, "showing the last valid result"));
    h.snapshot_options("window_error_state", &options());
}

#[test]
fn bode_panel_on_the_default_design() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    assert!(h.state().closed_loop_result().is_some());
    assert!(shows(&h, "PROVISIONAL"));
    assert!(shows(&h, "inside the template: worst gain margin"));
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

#[test]
fn reachable_domain_with_the_dynamic_boundary() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Reachable));
    common::find(&h, "Find the dynamic boundary").click();
    h.run();
    common::run_until(&mut h, 60, |app| app.tools.boundary.running.is_none());
    assert!(h.state().tools.boundary.last.is_some());
    h.run();
    h.snapshot_options("reachable_domain", &options());
}

#[test]
fn stability_matrix_with_a_run_selected() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Stability));
    common::find(&h, "Run the stability matrix").click();
    h.run();
    common::run_until(&mut h, 120, |app| app.tools.stability.running.is_none());
    assert!(h.state().tools.stability.last.is_some());
    // The small fast step without load, anchorage ⅓, mass ×2: a creep into the dead band.
    common::find(&h, "23").scroll_to_me();
    h.run();
    common::find(&h, "23").click();
    h.run();
    h.snapshot_options("stability_matrix", &options());
}

#[test]
fn compare_tab_against_the_adapted_valve() {
    // The design review of SPEC §17: the default design against its adapted valve.
    let mut h = common::harness_with(|app| app.set_tab(Tab::Compare));
    common::find(&h, "its adapted valve").click();
    h.run();
    common::run_until(&mut h, 120, |app| app.tools.compare.running.is_none());
    assert!(h.state().tools.compare.last.is_some());
    h.run();
    h.snapshot_options("compare_adapted", &options());
}

#[test]
fn sheet_at_the_temperature_corners() {
    let mut h = common::harness();
    common::click(&mut h, "sheet at the temperature corners");
    common::run_until(&mut h, 120, |app| {
        app.tools.corners.running.is_none() && app.tools.corners.last.is_some()
    });
    h.run();
    h.snapshot_options("sheet_temperature_corners", &options());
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
    assert!(h.state().tools.bench.measured.is_some());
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
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    assert!(h.state().tools.bench.fit.is_some());
    h.get_by_label("Calibrate offsets").click();
    h.run();
    h.get_by_label("Add step to the history").click();
    h.run();
    assert_eq!(h.state().tools.bench.history.len(), 1);
    h.snapshot_options("test_bench_panel", &options());
}

#[test]
fn exploration_doe_and_monte_carlo() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    h.get_by_label("Design of experiments").click();
    h.run();
    h.get_by_label("Run").click();
    h.run_ok();
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    assert!(h.state().tools.explore.doe.is_some());
    h.snapshot_options("exploration_doe", &options());
    h.get_by_label("Tolerance Monte Carlo").click();
    h.run();
    h.state_mut().explore.samples = 200;
    h.get_by_label("Run").click();
    h.run_ok();
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    assert_eq!(
        h.state().tools.explore.mc.as_ref().unwrap().samples.len(),
        200
    );
    h.snapshot_options("exploration_monte_carlo", &options());
}

/// The Redundancy tab in each of its modes, reached by clicking as a user does.
#[test]
fn redundancy_tab_in_each_mode() {
    let mut h = common::harness();
    common::click(&mut h, "Redundancy");
    let modes = [
        ("nominal tandem", "redundancy_tandem", "tandem, both bodies"),
        (
            "body 1 lost",
            "redundancy_body1_lost",
            "body 1 lost: body 2 drives",
        ),
        (
            "body 2 lost",
            "redundancy_body2_lost",
            "body 2 lost: body 1 drives",
        ),
        (
            "main spool seized",
            "redundancy_seized",
            "degraded, seized at X_s",
        ),
    ];
    for (label, name, legend) in modes {
        common::click(&mut h, label);
        assert!(shows(&h, legend), "{label}: {legend}");
        h.snapshot_options(name, &options());
    }
}

/// The Test bench's flow-test section with a rectangular valve's flow-gain test: the
/// prediction says it does not mix.
#[test]
fn test_bench_speed_gain_from_a_flow_test() {
    let design = presets::load("rectangular-1.38").unwrap();
    let servo = design.to_servo().unwrap();
    let mut csv = String::from("opening_pct,flow_l_min\n");
    for k in 0..=20 {
        let pct = -100.0 + 10.0 * f64::from(k);
        let q = servo
            .bridge_at(pct / 100.0 * servo.valve.x_max_m)
            .solve_shorted(None)
            .unwrap()
            .load_flow_m3_s();
        csv.push_str(&format!("{pct},{}\n", q * 60_000.0));
    }
    let test = valve_designer::io::flow_test::read_flow_test(&csv, "rectangle-flow.csv").unwrap();
    let mut h = common::harness_with(move |app| {
        app.load_design(design, "preset rectangular-1.38");
        app.tools.flow_test.set_test(test);
        app.set_tab(Tab::TestBench);
    });
    h.run();
    assert!(shows(&h, "does not mix"));
    h.snapshot_options("test_bench_flow_test", &options());
}

/// A four-vertex profile slot in the design panel: its editable drawing and vertex table.
#[test]
fn window_with_a_profile_slot() {
    let mut design = presets::default_design();
    design.name = "Profile slot".into();
    design
        .slot
        .set_profile(vec![[0.0, 0.8], [0.3, 1.0], [0.6, 1.9], [0.93, 2.4]]);
    let mut h = common::harness_with(move |app| {
        app.load_design(design, "a profile slot");
        app.set_tab(Tab::SpeedGain);
    });
    h.run();
    assert!(shows(&h, "4 vertices (2…9)"));
    h.snapshot_options("window_profile_slot", &options());
}

/// The inverse slot design against the shipped stand-in: the three slots side by side.
#[test]
fn exploration_inverse_slot_design() {
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    common::click(&mut h, "Inverse slot design");
    common::click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    assert!(shows(&h, "3-segment profile"));
    h.snapshot_options("exploration_inverse", &options());
}

/// The README's pictures are the current window: each one rendered as its `screenshot`
/// command renders it (the same harness) and compared with `screenshots/` like any
/// snapshot. Stale pictures fail here; `UPDATE_SNAPSHOTS=1 cargo test --release --test
/// ui_snapshots readme` renders them again (name each in the commit).
#[test]
fn the_readme_screenshots_are_the_current_window() {
    use valve_designer::ui::screenshot::{ScreenshotSpec, harness};
    let spec = |design: valve_designer::design::Design, tab, sweep| ScreenshotSpec {
        design,
        size: common::SIZE,
        tab,
        sweep,
    };
    let default = presets::default_design;
    let mut stale = Vec::new();
    for (name, spec) in [
        ("main", spec(default(), Tab::Overview, false)),
        ("sweep", spec(default(), Tab::Sweep, true)),
        (
            "speed-gain-rectangular",
            spec(
                presets::load("rectangular-1.38").unwrap(),
                Tab::SpeedGain,
                false,
            ),
        ),
        ("bode", spec(default(), Tab::Bode, false)),
    ] {
        let mut h = harness(&spec).unwrap();
        if let Err(e) = h.try_snapshot_options(name, &options().output_path("screenshots")) {
            stale.push(format!("screenshots/{name}.png: {e}"));
        }
    }
    assert!(
        stale.is_empty(),
        "stale README pictures:\n{}",
        stale.join("\n")
    );
}

/// The Test bench's Servo bench section after a fit of the frictions and the mass to the
/// shipped examples (speeds and a time response).
#[test]
fn test_bench_servo_bench_fit() {
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let read = |n: &str| std::fs::read_to_string(examples.join(n)).unwrap();
    let speeds = valve_designer::io::servo_bench::read_servo_speeds(
        &read("servo_bench.csv"),
        "servo_bench.csv",
    )
    .unwrap();
    let response =
        valve_designer::io::servo_bench::read_response(&read("servo_step.csv"), "servo_step.csv")
            .unwrap();
    let mut h = common::harness_with(move |app| {
        app.tools.servo_bench.speeds = Some(std::sync::Arc::new(speeds));
        app.tools.servo_bench.response = Some(std::sync::Arc::new(response));
        app.set_tab(Tab::TestBench);
    });
    h.run();
    common::click(&mut h, "Servo bench (servo-level model update)");
    common::click(&mut h, "moving mass");
    common::click(&mut h, "Fit servo");
    common::run_until(&mut h, 120, |app| {
        app.tools.servo_bench.tool.running.is_none()
    });
    assert!(shows(&h, "rod position residuals RMS"));
    h.snapshot_options("test_bench_servo_fit", &options());
}
