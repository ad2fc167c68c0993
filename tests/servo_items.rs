//! The servo-level items of the sheet (SPEC §15) against closed forms worked from the
//! design file's own numbers and against other paths of the model: the end-stop design
//! load, the pump's flow budget, the speed ratio with one body failed (against the
//! lost circuit's load/speed diagram, and its exact limit 1 at no load), %pilot.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::redundancy::{RedundancyOptions, redundancy};
use valve_designer::analysis::spec::{SpecItem, SpecLimits};
use valve_designer::analysis::{AnalysisOptions, analyze, spec_sheet};
use valve_designer::design::{Design, presets};

/// The sheet with the redundancy analysis timed at `limits`' maximum load, as the
/// workflow runs it.
fn sheet(design: &Design, limits: &SpecLimits) -> Vec<SpecItem> {
    let servo = design.to_servo().unwrap();
    let a = analyze(&servo, None, None, &AnalysisOptions::default()).unwrap();
    let options = RedundancyOptions {
        one_body_max_load_n: 10.0 * limits.one_body_max_load_dan,
        ..RedundancyOptions::default()
    };
    let r = redundancy(design, &options).unwrap();
    spec_sheet(limits, design, &a, None, Some(&r))
}

fn value(items: &[SpecItem], id: &str) -> f64 {
    items
        .iter()
        .find(|i| i.id == id)
        .unwrap_or_else(|| panic!("no item {id}"))
        .value
        .unwrap_or_else(|| panic!("{id} has no value"))
}

#[test]
fn the_end_stop_load_is_1_2_times_the_bodies_stall_force_and_the_spring_box() {
    let design = presets::default_design();
    let limits = SpecLimits::default();
    let items = sheet(&design, &limits);
    // The servo's force at nominal pressure: both bodies' ports-blocked force at full
    // opening (the larger direction); the pilot load: the spring box (SPEC §13 defaults
    // 50 N + 10 N/mm) at the back-up spool's full stroke 2·x_max.
    let servo = design.to_servo().unwrap();
    let f = analyze(&servo, None, None, &AnalysisOptions::default())
        .unwrap()
        .figures;
    let force = 2.0
        * f.stall_force_extension_n
            .abs()
            .max(f.stall_force_retraction_n.abs());
    let pilot = 50.0 + 10.0 * 2.0 * design.stroke.x_max_mm;
    let want_dan = 1.2 * (force + pilot) / 10.0;
    let got = value(&items, "end_stop_load");
    assert!(
        (got - want_dan).abs() < 1e-9 * want_dan,
        "{got} vs {want_dan}"
    );
    // The rating is the user's: below the load it fails.
    let tight = SpecLimits {
        end_stop_rating_dan: want_dan - 1.0,
        ..SpecLimits::default()
    };
    let it = sheet(&design, &tight);
    let stop = it.iter().find(|i| i.id == "end_stop_load").unwrap();
    assert_eq!(stop.verdict.passed(), Some(false));
}

#[test]
fn the_pump_budget_is_the_flow_left_over_the_other_servos_through_s1() {
    let design = presets::default_design();
    let items = sheet(&design, &SpecLimits::default());
    let r = redundancy(&design, &RedundancyOptions::default()).unwrap();
    // 6 L/min for 4 servos (the study's §4.5.2: three main and the tail), one seized at
    // the mean of cases 3 and 4: the three others share the rest, each body's flow moving
    // the rod at Q/S1 in extension.
    let seized_l_min = r.seized_consumption.mean_m3_s * 60_000.0;
    let each_l_min = (6.0 - seized_l_min) / 3.0;
    let s1_mm2 = design.jack.s1_mm2;
    let want = each_l_min * 1e6 / 60.0 / s1_mm2; // (cm³/s → mm³/s) / mm² = mm/s
    let got = value(&items, "pump_flow_budget");
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    // A pump that the seized servo exhausts leaves nothing: the item fails.
    let small = SpecLimits {
        pump_flow_l_min: seized_l_min * 0.9,
        ..SpecLimits::default()
    };
    let it = sheet(&design, &small);
    let pump = it.iter().find(|i| i.id == "pump_flow_budget").unwrap();
    assert_eq!(pump.value, Some(0.0));
    assert_eq!(pump.verdict.passed(), Some(false));
}

#[test]
fn the_speed_ratio_is_the_lost_circuits_load_speed_diagram_and_1_at_no_load() {
    let design = presets::default_design();
    let r = redundancy(
        &design,
        &RedundancyOptions {
            load_points: 2001,
            ..RedundancyOptions::default()
        },
    )
    .unwrap();
    let limits = SpecLimits::default();
    let items = sheet(&design, &limits);
    // The driving body's load/speed diagram at full opening (its own grid of loads):
    // the speed at the maximum load by linear interpolation, over its no-load speed.
    let ls = &r.lost[0].load_speed;
    let load_n = 10.0 * limits.one_body_max_load_dan;
    let k = ls.load_n.iter().position(|&l| l >= load_n).unwrap();
    let t = (load_n - ls.load_n[k - 1]) / (ls.load_n[k] - ls.load_n[k - 1]);
    let v = ls.speed_extension_m_s[k - 1]
        + t * (ls.speed_extension_m_s[k] - ls.speed_extension_m_s[k - 1]);
    let want = r.lost[0].no_load_speed_m_s.0 / v;
    let got = value(&items, "one_body_speed_ratio");
    assert!(
        (got - want).abs() < 2e-3 * want,
        "{got} vs {want} (diagram)"
    );
    // At (almost) no load the ratio is 1.
    let light = SpecLimits {
        one_body_max_load_dan: 1e-6,
        ..SpecLimits::default()
    };
    let got = value(&sheet(&design, &light), "one_body_speed_ratio");
    assert!((got - 1.0).abs() < 1e-6, "{got}");
    // Figures timed at another load than the limit in force: pending, never a stale value.
    let servo = design.to_servo().unwrap();
    let a = analyze(&servo, None, None, &AnalysisOptions::default()).unwrap();
    let stale = spec_sheet(&light, &design, &a, None, Some(&r));
    let ratio = stale
        .iter()
        .find(|i| i.id == "one_body_speed_ratio")
        .unwrap();
    assert_eq!(ratio.verdict.passed(), None, "{ratio:?}");
    // Beyond the lone body's stall load the rod does not move: a fail without a value.
    let heavy = SpecLimits {
        one_body_max_load_dan: 400.0,
        ..SpecLimits::default()
    };
    let it = sheet(&design, &heavy);
    let ratio = it.iter().find(|i| i.id == "one_body_speed_ratio").unwrap();
    assert_eq!(ratio.value, None);
    assert_eq!(ratio.verdict.passed(), Some(false));
    assert!(
        ratio.value_text.contains("stalls at 400 daN"),
        "{}",
        ratio.value_text
    );
}

#[test]
fn pct_pilot_is_the_figure_against_its_limit_and_absent_without_a_restriction() {
    let design = presets::default_design();
    let servo = design.to_servo().unwrap();
    let f = analyze(&servo, None, None, &AnalysisOptions::default())
        .unwrap()
        .figures;
    let items = sheet(&design, &SpecLimits::default());
    assert_eq!(value(&items, "pct_pilot"), f.pct_pilot.unwrap());
    let strict = SpecLimits {
        pilot_min_pct: f.pct_pilot.unwrap() + 1.0,
        ..SpecLimits::default()
    };
    let it = sheet(&design, &strict);
    let pilot = it.iter().find(|i| i.id == "pct_pilot").unwrap();
    assert_eq!(pilot.verdict.passed(), Some(false));
    let mut open = design.clone();
    open.restriction.enabled = false;
    assert!(
        sheet(&open, &SpecLimits::default())
            .iter()
            .all(|i| i.id != "pct_pilot")
    );
}

#[test]
fn the_new_limits_are_read_from_a_limits_file_and_checked() {
    let limits: SpecLimits =
        toml::from_str("pump_flow_l_min = 9.0\nservos_per_pump = 4\n").unwrap();
    assert_eq!(limits.pump_flow_l_min, 9.0);
    assert_eq!(limits.servos_per_pump, 4);
    assert_eq!(limits.one_body_max_load_dan, 155.0);
    assert!(limits.validate().is_ok());
    let bad = SpecLimits {
        servos_per_pump: 1,
        ..SpecLimits::default()
    };
    assert_eq!(
        bad.validate().unwrap_err().to_string(),
        "servos_per_pump = 1: must be in 2…20"
    );
    let bad = SpecLimits {
        one_body_speed_ratio_min: 5.0,
        ..SpecLimits::default()
    };
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .starts_with("one_body_speed_ratio_min = 5")
    );
}
