//! Interaction tests of the window beyond the README's feature list (tests/readme_claims.rs):
//! workers cancelled by design changes, results following edits, stored sessions.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::presets;

#[test]
fn broken_file_shows_an_error_and_leaves_the_design() {
    let mut h = common::harness();
    let before = h.state().store.design.clone();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.toml");
    std::fs::write(&path, "format_version = 1\nname = \"x\"\n[slot\n").unwrap();
    h.state_mut().open_path(&path);
    h.run();
    assert_eq!(h.state().store.design, before);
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
    assert_eq!(h.state().store.design, before);
    assert!(
        h.state()
            .error_banner
            .as_ref()
            .unwrap()
            .contains("flow.cq = 3: must be in 0.5…1")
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
    assert_eq!(h.state().store.design.edges.overlap_um[0], 30.0);
    h.get_by_label("Discard").click();
    h.run();
    assert_eq!(h.state().store.design.name, "Rectangular slot 1.38 mm");
    assert!(!h.state().unsaved());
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
        .store
        .analysis()
        .unwrap()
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
    h.state_mut().store.settings.sweep.sweep.steps = 5;
    h.state_mut().set_tab(valve_designer::ui::Tab::Sweep);
    h.run();
    h.get_by_label("Run sweep").click();
    h.run_ok();
    common::run_until(&mut h, 60, |app| app.tools.sweep.running.is_none());
    let (_, result) = h.state().tools.sweep.last.clone().unwrap();
    assert_eq!(result.rows.len(), 5);
    assert!(
        h.query_all_by_label_contains("control rule:")
            .next()
            .is_some()
    );
    // Restart, then change the design: the sweep is cancelled.
    h.state_mut().store.settings.sweep.sweep.steps = 40;
    h.get_by_label("Run sweep").click();
    h.step();
    assert!(h.state().tools.sweep.running.is_some());
    h.get_by_role_and_label(Role::Slider, "overlap d")
        .set_value_accesskit(25.0);
    h.run_ok();
    assert!(h.state().tools.sweep.running.is_none());
    assert!(
        h.state()
            .tools
            .sweep
            .message
            .as_ref()
            .unwrap()
            .contains("design changed")
    );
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
    h.state_mut().store.settings.tab = valve_designer::ui::Tab::Leakage;
    let mut storage = MemoryStorage::default();
    eframe::App::save(h.state_mut(), &mut storage);
    let settings: valve_designer::ui::Settings =
        eframe::get_value(&storage, eframe::APP_KEY).unwrap();
    let restored =
        valve_designer::ui::DesignerApp::with_settings(&egui::Context::default(), settings);
    assert_eq!(restored.store.design, h.state().store.design);
    assert!(
        restored.unsaved(),
        "the unsaved edit is still marked unsaved"
    );
    assert_eq!(
        restored.store.settings.tab,
        valve_designer::ui::Tab::Leakage
    );
    // A corrupt stored design falls back to the default, is kept aside and said.
    let s = valve_designer::ui::Settings {
        design_toml: Some("not toml".into()),
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let fallback =
        valve_designer::ui::DesignerApp::with_settings_in(&egui::Context::default(), s, dir.path());
    assert_eq!(fallback.store.design, presets::default_design());
    let kept = dir.path().join("session-design.toml.corrupt");
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "not toml");
    let said = fallback.error_banner.clone().unwrap();
    assert!(
        said.contains("could not be read") && said.contains("session-design.toml.corrupt"),
        "{said}"
    );
}

#[test]
fn bode_sweep_restarts_on_a_design_change_and_finishes_with_new_values() {
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::Bode));
    let before = h.state().closed_loop_result().unwrap().main.clone();
    assert!(
        h.state()
            .store
            .spec_items
            .iter()
            .all(|i| i.verdict != valve_designer::analysis::Verdict::NotComputed)
    );
    h.get_by_role_and_label(Role::Slider, "overlap b")
        .set_value_accesskit(45.0);
    h.step();
    // The change restarts the job for the new design; the old result is not shown as its.
    assert!(
        h.state().tools.closed_loop.is_running(),
        "restarted for the new design"
    );
    assert!(
        h.state().closed_loop_result().is_none(),
        "no result of the new design yet"
    );
    common::settle(&mut h);
    let after = h.state().closed_loop_result().unwrap().main.clone();
    assert!((after.small_amplitude_pct - before.small_amplitude_pct).abs() > 1.0);
    assert_ne!(after.points[0].phase_deg, before.points[0].phase_deg);
    let item = h
        .state()
        .store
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
        .set_template(valve_designer::io::templates::TemplateChoice::File(path));
    h.run();
    assert_eq!(
        h.state().store.settings.closed_loop.template,
        valve_designer::io::templates::TemplateChoice::Shipped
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
fn a_ten_factor_full_factorial_is_refused_with_a_message_not_attempted() {
    let mut h = common::harness_with(|app| app.set_tab(valve_designer::ui::Tab::Exploration));
    common::click(&mut h, "Design of experiments");
    for _ in 0..8 {
        common::click(&mut h, "Add factor");
    }
    assert_eq!(h.state().explore.factors.len(), 10);
    assert!(common::shows(&h, "59049 runs: more than 10000 are refused"));
    common::click(&mut h, "Run");
    assert!(!h.state().tools.explore.running(), "not attempted");
    assert!(h.state().tools.explore.doe.is_none());
    assert!(
        h.state()
            .explore
            .refused
            .as_deref()
            .is_some_and(|m| m.contains("refused"))
    );
}

#[test]
fn the_design_panel_does_not_move_under_the_cursor_when_a_value_turns_invalid() {
    let mut h = common::harness();
    let rect = |h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>, l: &str| {
        h.get_by_role_and_label(Role::Slider, l).rect()
    };
    let (s_max, a) = (rect(&h, "S_max (all slots)"), rect(&h, "small base a"));
    // a = 0.8 mm over h = 0.93 mm needs S_max ≥ 0.372 mm² (b ≥ 0, SPEC E2).
    h.get_by_role_and_label(Role::Slider, "S_max (all slots)")
        .set_value_accesskit(0.3);
    h.run();
    assert!(h.state().store.errors.is_some());
    assert!(common::shows(&h, "1 invalid value(s)"));
    assert_eq!(
        rect(&h, "S_max (all slots)"),
        s_max,
        "the dragged slider stays put"
    );
    assert_eq!(rect(&h, "small base a"), a, "nothing above it moves");
}
