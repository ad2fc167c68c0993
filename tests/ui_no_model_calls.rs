//! The window computes nothing while drawing (issue 19): over frames of an unchanged
//! design — on every tab, with a measured CSV and a flow test loaded, a Monte Carlo result
//! shown, pins, and the cursor moving over the plots (which moves the drawings' open
//! part) — the UI thread makes no model call (no bridge solve, no closed-loop step, no
//! design conversion or validation). The counter is the model's own, per thread: the
//! workers' calls count on their threads.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::fmt::Write as _;

use common::{harness_with, run_until, settle};
use valve_designer::analysis::explore::montecarlo::McOptions;
use valve_designer::design::presets;
use valve_designer::model::calls;
use valve_designer::ui::panels::explore::Tool;
use valve_designer::ui::{Command, Tab};

/// A measured CSV and a flow test of the default design, in a folder that lives as long
/// as the returned guard.
fn bench_files() -> (tempfile::TempDir, std::path::PathBuf, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let servo = presets::default_design().to_servo().unwrap();
    let curves = valve_designer::analysis::statics::curves::static_curves(&servo, 41).unwrap();
    let measured = dir.path().join("bench.csv");
    std::fs::write(
        &measured,
        valve_designer::export::csv::curves_to_csv(&curves).unwrap(),
    )
    .unwrap();
    let mut flow = String::from("opening_pct,flow_l_min\n");
    for (x, q) in curves.opening_pct.iter().zip(&curves.load_flow_m3_s) {
        writeln!(flow, "{x},{}", valve_designer::units::m3_s_to_l_min(*q)).unwrap();
    }
    let flow_path = dir.path().join("flow.csv");
    std::fs::write(&flow_path, flow).unwrap();
    (dir, measured, flow_path)
}

#[test]
fn the_counter_counts_model_calls_on_this_thread() {
    // The guard below is only as good as its counter: a conversion and a solve count.
    let before = calls::on_this_thread();
    let servo = presets::default_design().to_servo().unwrap();
    let after_conversion = calls::on_this_thread();
    assert!(after_conversion > before);
    valve_designer::analysis::statics::curves::static_curves(&servo, 11).unwrap();
    assert!(calls::on_this_thread() > after_conversion);
    // A worker's calls count on the worker.
    let on_other = std::thread::spawn(|| {
        presets::default_design().to_servo().unwrap();
        calls::on_this_thread()
    })
    .join()
    .unwrap();
    assert!(on_other > 0);
}

#[test]
fn no_model_call_while_drawing_an_unchanged_design() {
    let (_dir, measured, flow) = bench_files();
    let mut h = harness_with(move |app| {
        app.load_measured_path(&measured);
        app.load_flow_test_path(&flow);
        app.explore.tool = Tool::MonteCarlo;
        app.explore.samples = 20;
        app.queue(Command::Pin);
    });
    // A Monte Carlo result on the Exploration tab.
    h.state_mut().set_tab(Tab::Exploration);
    h.run_ok();
    common::click(&mut h, "Run");
    h.step();
    run_until(&mut h, 120, |app| !app.tools.explore.running());
    assert_eq!(
        h.state().tools.explore.mc.as_ref().map(|m| m.samples.len()),
        Some(20),
        "the Monte Carlo ran ({} default samples otherwise)",
        McOptions::default().samples
    );
    assert!(
        h.state().tools.bench.model.is_some(),
        "the bench's model arrived"
    );
    assert!(
        h.state().tools.flow_test.result.is_some(),
        "the flow test's prediction arrived"
    );
    assert_eq!(h.state().store.pins.len(), 1);
    for (tab, _) in Tab::ALL {
        h.state_mut().set_tab(tab);
        h.step();
        settle(&mut h);
        // The first frames of the tab may start its job (the closed loop, on its worker).
        h.run_steps(2);
        let before = calls::on_this_thread();
        for k in 0..6 {
            // The cursor sweeps over the central area (plots, drawings follow it).
            h.hover_at(egui::pos2(500.0 + 90.0 * k as f32, 300.0 + 40.0 * k as f32));
            h.step();
        }
        h.run_steps(3);
        assert_eq!(
            calls::on_this_thread() - before,
            0,
            "the {tab:?} tab called the model while drawing"
        );
    }
}

#[test]
fn a_slider_change_is_computed_off_the_ui_thread() {
    // After an edit, the UI thread validates the new design once (to name its errors) and
    // nothing else: the curves, the slider marks, the redundancy, the bench's model and
    // the closed loop run on workers.
    let mut h = harness_with(|app| app.set_tab(Tab::Overview));
    let before = calls::on_this_thread();
    h.state_mut().store.design.slot.small_base_mm = 0.9;
    h.step();
    settle(&mut h);
    assert_eq!(calls::on_this_thread() - before, 1, "one validation");
    assert!(!h.state().stale());
}
