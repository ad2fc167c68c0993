//! Interaction tests of the window through kittest queries: act on widgets by label,
//! assert on the app's state.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::presets;

#[test]
fn small_base_slider_changes_the_design_and_the_speed_curve() {
    let mut h = common::harness();
    let before = h
        .state()
        .results
        .as_ref()
        .unwrap()
        .analysis
        .curves
        .speed_m_s
        .clone();
    h.get_by_role_and_label(Role::Slider, "small base a")
        .set_value_accesskit(1.1);
    h.run();
    let app = h.state();
    assert!((app.design.slot.small_base_mm - 1.1).abs() < 1e-12);
    assert!(!app.stale(), "the results belong to the new design");
    let after = &app.results.as_ref().unwrap().analysis.curves.speed_m_s;
    let k = before.len() * 3 / 5; // 20 % opening
    assert!(
        (after[k] - before[k]).abs() > 1e-3,
        "{} vs {}",
        after[k],
        before[k]
    );
    assert!(app.title().contains('*'), "unsaved mark: {}", app.title());
}

#[test]
fn restriction_toggle_changes_the_report() {
    let mut h = common::harness();
    let seized = |h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>| {
        h.state()
            .results
            .as_ref()
            .unwrap()
            .analysis
            .figures
            .seized_consumption_m3_s
    };
    let with = seized(&h);
    assert!(
        h.query_all_by_label_contains("%pilot (slot area")
            .next()
            .is_some()
    );
    h.get_by_label("restriction fitted").click();
    h.run();
    assert!(!h.state().design.restriction.enabled);
    assert!(
        seized(&h) > with * 1.2,
        "no restriction: the seized consumption rises"
    );
    assert!(h.query_by_label("%pilot: no restriction").is_some());
    assert!(
        h.state()
            .results
            .as_ref()
            .unwrap()
            .analysis
            .figures
            .pct_pilot
            .is_none()
    );
}

#[test]
fn broken_file_shows_an_error_and_leaves_the_design() {
    let mut h = common::harness();
    let before = h.state().design.clone();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.toml");
    std::fs::write(&path, "format_version = 1\nname = \"x\"\n[slot\n").unwrap();
    h.state_mut().open_path(&path);
    h.run();
    assert_eq!(h.state().design, before);
    let banner = h.state().error_banner.clone().unwrap();
    assert!(
        banner.contains("cannot open") && banner.contains("line 3"),
        "{banner}"
    );
    assert!(
        h.query_all_by_label_contains("cannot open")
            .next()
            .is_some(),
        "the error is shown"
    );
    // An invalid value names the key too.
    let bad = presets::PRESETS[0].toml.replace("cq = 0.7", "cq = 3.0");
    std::fs::write(&path, bad).unwrap();
    h.state_mut().open_path(&path);
    h.run();
    assert_eq!(h.state().design, before);
    assert!(
        h.state()
            .error_banner
            .as_ref()
            .unwrap()
            .contains("flow.cq = 3: must be in 0.5…1")
    );
}

#[test]
fn undo_restores_the_previous_value_and_redo_repeats_it() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "overlap b")
        .set_value_accesskit(35.0);
    h.run();
    assert_eq!(h.state().design.edges.overlap_um[1], 35.0);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design.edges.overlap_um[1], 20.0);
    assert!(!h.state().stale(), "results follow the undo");
    h.key_press_modifiers(
        egui::Modifiers::COMMAND.plus(egui::Modifiers::SHIFT),
        egui::Key::Z,
    );
    h.run();
    assert_eq!(h.state().design.edges.overlap_um[1], 35.0);
}

#[test]
fn invalid_combination_is_shown_next_to_the_field_and_keeps_the_last_result() {
    let mut h = common::harness();
    let last = h
        .state()
        .results
        .as_ref()
        .unwrap()
        .analysis
        .curves
        .speed_m_s
        .clone();
    // a = 0.8 mm over h = 0.93 mm needs S_max ≥ 0.372 mm² (b ≥ 0, SPEC E2).
    h.get_by_role_and_label(Role::Slider, "S_max (all slots)")
        .set_value_accesskit(0.3);
    h.run();
    let app = h.state();
    assert!(
        app.errors
            .as_ref()
            .unwrap()
            .for_key("slot.full_open_area_mm2")
            .is_some()
    );
    assert!(app.stale());
    assert_eq!(
        app.results.as_ref().unwrap().analysis.curves.speed_m_s,
        last,
        "last valid result kept"
    );
    assert!(
        h.query_all_by_label_contains("invalid: slot.full_open_area_mm2 = 0.3")
            .next()
            .is_some()
    );
    assert!(
        h.query_all_by_label_contains("showing the last valid result")
            .next()
            .is_some()
    );
}

#[test]
fn loading_a_preset_with_unsaved_edits_asks_first() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "overlap a")
        .set_value_accesskit(30.0);
    h.run();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Presets").hover();
    h.run();
    h.get_by_label("rectangular-1.38").click();
    h.run();
    assert!(
        h.query_by_label("Unsaved changes").is_some(),
        "asks before discarding"
    );
    assert_eq!(h.state().design.edges.overlap_um[0], 30.0);
    h.get_by_label("Discard").click();
    h.run();
    assert_eq!(h.state().design.name, "Rectangular slot 1.38 mm");
    assert!(!h.state().unsaved());
}

#[test]
fn save_writes_the_design_and_clears_the_unsaved_mark() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "overlap c")
        .set_value_accesskit(12.5);
    h.run();
    assert!(h.state().unsaved());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.toml");
    h.state_mut().save_to(&path);
    h.run();
    assert!(!h.state().unsaved());
    assert!(!h.state().title().contains('*'));
    let back =
        valve_designer::design::Design::from_toml_str(&std::fs::read_to_string(&path).unwrap())
            .unwrap();
    assert_eq!(back, h.state().design);
    assert_eq!(h.state().settings.recent.first(), Some(&path));
    // Saving to an unwritable place says why and changes nothing.
    h.get_by_role_and_label(Role::Slider, "overlap c")
        .set_value_accesskit(14.0);
    h.run();
    h.state_mut()
        .save_to(std::path::Path::new("/nonexistent-dir/x.toml"));
    h.run();
    assert!(h.state().unsaved());
    assert!(
        h.state()
            .error_banner
            .as_ref()
            .unwrap()
            .contains("cannot write /nonexistent-dir/x.toml")
    );
}

#[test]
fn exported_curves_read_back_as_a_reference() {
    let mut h = common::harness();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("curves.csv");
    h.state_mut().export_csv(&path);
    h.run();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("opening_pct,opening_mm,flow_l_min"));
    h.state_mut()
        .set_reference(&valve_designer::ui::ReferenceChoice::MeasuredCsv(path))
        .unwrap();
    h.run();
    let mix = h
        .state()
        .results
        .as_ref()
        .unwrap()
        .analysis
        .mixability
        .clone()
        .unwrap();
    assert!(
        mix.max_abs_dv_m_s < 1e-9,
        "the design against its own curve"
    );
    assert!(h.query_by_label("measured curve").is_some());
}

#[test]
fn sweep_runs_on_a_worker_and_is_cancelled_by_a_design_change() {
    let mut h = common::harness();
    h.state_mut().settings.sweep.steps = 5;
    h.state_mut().set_tab(valve_designer::ui::Tab::Sweep);
    h.run();
    h.get_by_label("Run sweep").click();
    h.run_ok();
    common::run_until(&mut h, 60, |app| app.sweep.running.is_none());
    let (_, result) = h.state().sweep.last.clone().unwrap();
    assert_eq!(result.points.len(), 5);
    assert!(h.query_all_by_label_contains("best a =").next().is_some());
    // Restart, then change the design: the sweep is cancelled.
    h.state_mut().settings.sweep.steps = 40;
    h.get_by_label("Run sweep").click();
    h.step();
    assert!(h.state().sweep.running.is_some());
    h.get_by_role_and_label(Role::Slider, "overlap d")
        .set_value_accesskit(25.0);
    h.run_ok();
    assert!(h.state().sweep.running.is_none());
    assert!(
        h.state()
            .sweep
            .message
            .as_ref()
            .unwrap()
            .contains("design changed")
    );
}

#[test]
fn pins_are_added_named_and_removed() {
    let mut h = common::harness();
    h.get_by_label("Pin design").click();
    h.run();
    assert_eq!(h.state().pins.len(), 1);
    h.get_by_role_and_label(Role::Slider, "small base a")
        .set_value_accesskit(0.6);
    h.run();
    h.get_by_label("Pin design").click();
    h.run();
    assert_eq!(h.state().pins.len(), 2);
    assert!(h.state().pins[1].name.contains("#2"));
    assert!(
        h.query_all_by_label_contains("pin: Trapezoid a=0.8 mm #1")
            .next()
            .is_some(),
        "legend entry"
    );
    h.get_all_by_label("x").next().unwrap().click();
    h.run();
    assert_eq!(h.state().pins.len(), 1);
}

/// eframe storage kept in memory, as the real one keeps it in a RON file.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn the_last_session_is_remembered() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "overlap a")
        .set_value_accesskit(33.0);
    h.run();
    h.state_mut().settings.tab = valve_designer::ui::Tab::Leakage;
    let mut storage = MemoryStorage::default();
    eframe::App::save(h.state_mut(), &mut storage);
    let settings: valve_designer::ui::Settings =
        eframe::get_value(&storage, eframe::APP_KEY).unwrap();
    let restored =
        valve_designer::ui::DesignerApp::with_settings(&egui::Context::default(), settings);
    assert_eq!(restored.design, h.state().design);
    assert!(
        restored.unsaved(),
        "the unsaved edit is still marked unsaved"
    );
    assert_eq!(restored.settings.tab, valve_designer::ui::Tab::Leakage);
    // A corrupt stored design falls back to the default instead of failing.
    let s = valve_designer::ui::Settings {
        design_toml: Some("not toml".into()),
        ..Default::default()
    };
    let fallback = valve_designer::ui::DesignerApp::with_settings(&egui::Context::default(), s);
    assert_eq!(fallback.design, presets::default_design());
}

#[test]
fn closing_with_unsaved_edits_asks_first() {
    let mut h = common::harness();
    h.get_by_role_and_label(Role::Slider, "overlap a")
        .set_value_accesskit(31.0);
    h.run();
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.run();
    assert!(h.query_by_label("Unsaved changes").is_some());
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(h.state().design.edges.overlap_um[0], 31.0);
}

#[test]
fn zoom_around_null_is_one_click_and_back() {
    let mut h = common::harness();
    h.get_by_label("Zoom ±5 % around null").click();
    h.run();
    assert!(h.query_by_label("Full stroke").is_some());
    h.get_by_label("Full stroke").click();
    h.run();
    assert!(h.query_by_label("Zoom ±5 % around null").is_some());
}

#[test]
fn bode_sweep_restarts_on_a_design_change_and_finishes_with_new_values() {
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::Bode));
    let before = h.state().closed_loop_result().unwrap().main.clone();
    assert!(
        h.state()
            .spec_items
            .iter()
            .all(|i| i.verdict != valve_designer::analysis::Verdict::NotComputed)
    );
    h.get_by_role_and_label(Role::Slider, "overlap b")
        .set_value_accesskit(45.0);
    h.step();
    assert!(h.state().closed_loop.is_running() || h.state().closed_loop_result().is_some());
    common::settle(&mut h);
    let after = h.state().closed_loop_result().unwrap().main.clone();
    assert!((after.small_amplitude_pct - before.small_amplitude_pct).abs() > 1.0);
    assert_ne!(after.points[0].phase_deg, before.points[0].phase_deg);
    let item = h
        .state()
        .spec_items
        .iter()
        .find(|i| i.id == "small_amplitude")
        .unwrap()
        .clone();
    assert!(
        (item.value.unwrap() - after.small_amplitude_pct).abs() < 1e-9,
        "the checklist follows"
    );
    assert!(
        h.query_all_by_label_contains("small-amplitude response")
            .next()
            .is_some()
    );
}

#[test]
fn a_bad_template_file_is_refused_and_the_shipped_one_stays() {
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::Bode));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    std::fs::write(&path, "freq_hz,gain_lower_db\n1,0\n2,0\n").unwrap();
    h.state_mut()
        .set_template(valve_designer::ui::closed_loop::TemplateChoice::File(path));
    h.run();
    assert_eq!(
        h.state().settings.closed_loop.template,
        valve_designer::ui::closed_loop::TemplateChoice::Shipped
    );
    assert!(
        h.state()
            .error_banner
            .as_ref()
            .unwrap()
            .contains("missing column")
    );
}

#[test]
fn amplitude_sweep_adds_four_amplitudes() {
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::Bode));
    h.get_by_label("amplitude sweep (0.1, 0.35, 1, 3 mm)")
        .click();
    h.run_ok();
    common::settle(&mut h);
    let out = h.state().closed_loop_result().unwrap();
    assert_eq!(out.amplitude_sweep.len(), 4);
    assert!(
        h.query_all_by_label_contains("amplitude 0.35 mm")
            .next()
            .is_some(),
        "legend entry"
    );
}

#[test]
fn session_recording_has_one_step_per_edit_and_saves() {
    let mut h = common::harness();
    h.state_mut().start_recording(false);
    h.run();
    common::settle(&mut h);
    h.run();
    assert_eq!(
        h.state().recorder.as_ref().unwrap().edits(),
        1,
        "the starting design"
    );
    for (label, value) in [
        ("overlap a", 25.0),
        ("overlap b", 28.0),
        ("small base a", 0.9),
    ] {
        h.get_by_role_and_label(Role::Slider, label)
            .set_value_accesskit(value);
        h.run();
        common::settle(&mut h);
        h.run();
    }
    assert_eq!(h.state().recorder.as_ref().unwrap().edits(), 4);
    assert!(
        h.query_all_by_label_contains("REC 4 edits")
            .next()
            .is_some()
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("session.rrd");
    h.state_mut().save_session(&path);
    assert!(std::fs::metadata(&path).unwrap().len() > 1000);
    // Export of the design with a pin, from the window.
    h.get_by_label("Pin design").click();
    h.run();
    let rrd = dir.path().join("design.rrd");
    h.state_mut().export_rrd(&rrd);
    assert!(h.state().status.as_ref().unwrap().text.contains("exported"));
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
    h.state_mut()
        .export_rrd(std::path::Path::new("/nonexistent-dir/d.rrd"));
    assert!(
        h.state()
            .error_banner
            .as_ref()
            .unwrap()
            .contains("cannot write /nonexistent-dir/d.rrd")
    );
}

#[test]
fn fit_is_applied_as_one_undoable_edit_and_bad_csv_keeps_the_previous_data() {
    let dir = tempfile::tempdir().unwrap();
    let servo = presets::load("measured-edges").unwrap().to_servo().unwrap();
    let curves = valve_designer::analysis::curves::static_curves(&servo, 81).unwrap();
    let path = dir.path().join("bench.csv");
    std::fs::write(
        &path,
        valve_designer::export::csv::curves_to_csv(&curves).unwrap(),
    )
    .unwrap();
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::TestBench));
    h.state_mut().load_measured_path(&path);
    h.run();
    let errors_before = h.state().bench.errors.clone();
    assert_eq!(errors_before.len(), 5);
    h.get_by_label("Run fit").click();
    h.run_ok();
    common::run_until(&mut h, 60, |app| !app.bench.fitting());
    let before = h.state().design.clone();
    h.get_by_label("Apply to design").click();
    h.run();
    assert!(
        (h.state().design.edges.overlap_um[1] - 25.0).abs() < 2.0,
        "{:?}",
        h.state().design.edges.overlap_um
    );
    assert_eq!(h.state().design.name, before.name);
    let after = h
        .state()
        .bench
        .errors
        .iter()
        .map(|e| e.rms_pct_fs)
        .sum::<f64>();
    assert!(
        after < errors_before.iter().map(|e| e.rms_pct_fs).sum::<f64>(),
        "the model error falls"
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design, before, "one undo restores the design");
    // A broken CSV names the line and keeps the loaded data.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "opening_pct,flow_l_min\n0,1\n1,oops\n").unwrap();
    h.state_mut().load_measured_path(&bad);
    h.run();
    assert!(h.state().error_banner.as_ref().unwrap().contains("line 3"));
    assert_eq!(h.state().bench.measured.as_ref().unwrap().name, "bench.csv");
}

#[test]
fn predesign_runs_on_a_worker_and_applies_as_one_edit() {
    let mut h = common::harness_with(|app| {
        app.load_design(presets::load("rectangular-1.38").unwrap(), "rectangular");
        app.set_tab(valve_designer::ui::Tab::Exploration);
    });
    h.get_by_label("Run").click();
    h.run_ok();
    common::run_until(&mut h, 60, |app| !app.explore.running());
    let p = h.state().explore.predesign.clone().unwrap();
    assert!(p.design.is_some());
    let before = h.state().design.clone();
    h.get_by_label("Apply to design").click();
    h.run();
    assert!((h.state().design.slot.small_base_mm - 1.40).abs() < 1e-9);
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("predesign.csv");
    h.state_mut().export_explore_csv(&csv);
    assert!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .starts_with("width_mm,")
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design, before);
}
