//! Inverse slot design (SPEC §14): it recovers a slot from the speed gain the model
//! computed for it, reports what a re-evaluation finds, and holds every limit.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::explore::inverse::{
    InverseOptions, InverseResult, inverse_slot, slope_and_shortest,
};
use valve_designer::analysis::explore::predesign::sigma_for_consumption;
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::analysis::statics::mixability::mixability;
use valve_designer::analysis::{Progress, ReferenceKind, SpecLimits, SpeedReference};
use valve_designer::design::{Design, presets};

/// The reference a servo with this slot gives, its σ sized for the spec's consumption as
/// the inverse design sizes it.
fn reference_of(profile: Vec<[f64; 2]>) -> (Design, SpeedReference) {
    let mut d = presets::default_design();
    d.slot.set_profile(profile);
    let servo = d.to_servo().unwrap();
    let q = SpecLimits::default().seized_consumption_max_l_min / 60_000.0;
    let sigma = sigma_for_consumption(&servo, servo.valve.full_open_areas_m2(), q).unwrap();
    d.restriction.diameter_mm = sigma * 1e3;
    let r = SpeedReference::from_design(&d, ReferenceKind::ModelStandIn, 401).unwrap();
    (d, r)
}

fn run(reference: &SpeedReference, segments: usize) -> InverseResult {
    let options = InverseOptions::from_limits(&SpecLimits::default(), segments);
    inverse_slot(
        &presets::default_design(),
        reference,
        &options,
        &Progress::new(0),
    )
    .unwrap()
}

/// What every output must hold: the limits, the consumption target, and a worst |Δv|
/// that a fresh analysis of its design confirms.
fn check_outputs(r: &InverseResult, reference: &SpeedReference) {
    let limits = SpecLimits::default();
    for c in [&r.rectangle, &r.trapezoid, &r.profile] {
        let p = &c.profile_mm;
        let (slope, shortest) = slope_and_shortest(p);
        assert!(slope <= 5.0 + 1e-9 && shortest >= 0.05 - 1e-12, "{p:?}");
        assert!(p.iter().all(|v| v[1] >= 0.1 - 1e-12), "{p:?}");
        assert!(c.design.validate().is_ok());
        assert!(
            (c.seized_l_min - limits.seized_consumption_max_l_min).abs() < 1e-6
                || c.sigma_mm.is_none()
        );
        let curves = static_curves(&c.design.to_servo().unwrap(), 401).unwrap();
        let m = mixability(&curves, reference, 0.01);
        assert!(
            (m.max_abs_dv_m_s * 1e3 - c.worst_dv_mm_s).abs() < 1e-9,
            "{} vs {}",
            m.max_abs_dv_m_s * 1e3,
            c.worst_dv_mm_s
        );
        assert!((m.at_opening_pct - c.at_opening_pct).abs() < 1e-9);
    }
    assert_eq!(r.rectangle.profile_mm.len(), 2);
    assert_eq!(r.rectangle.profile_mm[0][1], r.rectangle.profile_mm[1][1]);
    assert_eq!(r.trapezoid.profile_mm.len(), 2);
    assert_eq!(r.profile.profile_mm.len(), r.segments + 1);
    // Each freedom can only help.
    assert!(r.trapezoid.worst_dv_mm_s <= r.rectangle.worst_dv_mm_s + 1e-9);
}

#[test]
fn recovers_a_trapezoid_from_its_own_speed_gain() {
    let (_, reference) = reference_of(vec![[0.0, 0.6], [0.93, 2.2]]);
    let r = run(&reference, 1);
    check_outputs(&r, &reference);
    assert!(r.trapezoid.worst_dv_mm_s < 1.0, "{:?}", r.trapezoid);
    let p = &r.trapezoid.profile_mm;
    assert!(
        (p[0][1] - 0.6).abs() < 0.05 && (p[1][1] - 2.2).abs() < 0.1,
        "{p:?}"
    );
    // A rectangle cannot follow it: the price of that simplification.
    assert!(
        r.rectangle.worst_dv_mm_s > 5.0,
        "{}",
        r.rectangle.worst_dv_mm_s
    );
}

#[test]
fn recovers_a_three_segment_profile_from_its_own_speed_gain() {
    let (_, reference) = reference_of(vec![[0.0, 0.7], [0.31, 0.9], [0.62, 1.8], [0.93, 2.3]]);
    let start = std::time::Instant::now();
    let r = run(&reference, 3);
    eprintln!(
        "m = 3: {:?}, {} evaluations",
        start.elapsed(),
        r.evaluations
    );
    check_outputs(&r, &reference);
    assert!(r.profile.worst_dv_mm_s < 1.0, "{:?}", r.profile);
    assert!(r.profile.worst_dv_mm_s <= r.trapezoid.worst_dv_mm_s + 1e-9);
}

#[test]
fn bad_options_are_named_and_a_cancel_stops_it() {
    let reference = SpeedReference::from_design(
        &presets::load("trapezoid-a0.6").unwrap(),
        ReferenceKind::ModelStandIn,
        401,
    )
    .unwrap();
    let d = presets::default_design();
    let mut o = InverseOptions::from_limits(&SpecLimits::default(), 9);
    let e = inverse_slot(&d, &reference, &o, &Progress::new(0)).unwrap_err();
    assert!(
        e.to_string().contains("segments = 9: must be in 1…8"),
        "{e}"
    );
    o.segments = 8;
    o.limits.min_segment_mm = 0.2;
    let e = inverse_slot(&d, &reference, &o, &Progress::new(0)).unwrap_err();
    assert!(
        e.to_string()
            .contains("do not fit in the slot length h = 0.93 mm"),
        "{e}"
    );
    let p = Progress::new(0);
    p.request_cancel();
    let o = InverseOptions::from_limits(&SpecLimits::default(), 3);
    let e = inverse_slot(&d, &reference, &o, &p).unwrap_err();
    assert_eq!(e.to_string(), "cancelled");
}

#[test]
fn the_text_gives_every_row_the_area_of_all_slots() {
    // Two slots per edge: each row's S_max is that of both (the profile row gave one
    // slot's area before).
    let (_, reference) = reference_of(vec![[0.0, 0.6], [0.93, 2.2]]);
    let mut d = presets::default_design();
    d.slot.count = 2;
    d.slot.small_base_mm = 0.4;
    d.slot.full_open_area_mm2 = Some(1.488);
    let options = InverseOptions::from_limits(&SpecLimits::default(), 1);
    let r = inverse_slot(&d, &reference, &options, &Progress::new(0)).unwrap();
    let report = valve_designer::export::inverse::InverseReport::new("d", "r", &r);
    let text = report.to_text();
    for (name, c) in [
        ("trapezoid", &r.trapezoid),
        ("1-segment profile", &r.profile),
    ] {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("no {name} row in\n{text}"));
        let area = format!("{:.3} mm²", c.design.full_open_area_mm2());
        assert!(line.contains(&area), "{name}: {line} (want {area})");
        let one_slot: f64 = c
            .profile_mm
            .windows(2)
            .map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]))
            .sum();
        assert!((c.design.full_open_area_mm2() - 2.0 * one_slot).abs() < 1e-9);
    }
}

/// `--adapted` designs the pair (SPEC §17, E20): every candidate's chamber 2 is its
/// chamber 1 with every width / α, chamber 2's widths hold the smallest width, and the
/// reported worst |Δv| is what a fresh analysis of the pair finds.
#[test]
fn the_adapted_pair_has_chamber_2_at_chamber_1_over_alpha_and_holds_the_limits() {
    let d = presets::default_design();
    let reference = SpeedReference::from_design(
        &presets::load("trapezoid-a0.6").unwrap(),
        ReferenceKind::ModelStandIn,
        401,
    )
    .unwrap();
    let options = InverseOptions {
        adapted: true,
        ..InverseOptions::from_limits(&SpecLimits::default(), 3)
    };
    let r = inverse_slot(&d, &reference, &options, &Progress::new(0)).unwrap();
    let alpha = d.jack.s1_mm2 / d.jack.s2_mm2;
    for c in [&r.rectangle, &r.trapezoid, &r.profile] {
        let c2 = c.design.slot.chamber2.as_deref().expect("the pair");
        let (p1, p2) = (c.design.slot.as_profile(), c2.as_profile());
        assert_eq!(p1.len(), p2.len());
        for (v1, v2) in p1.iter().zip(&p2) {
            assert_eq!(v1[0], v2[0]);
            assert!((v2[1] - v1[1] / alpha).abs() < 1e-12, "{v1:?} {v2:?}");
            assert!(v2[1] >= 0.1 - 1e-12, "chamber 2's width {} mm", v2[1]);
        }
        let curves = static_curves(&c.design.to_servo().unwrap(), 401).unwrap();
        let m = mixability(&curves, &reference, 0.01);
        assert!((m.max_abs_dv_m_s * 1e3 - c.worst_dv_mm_s).abs() < 1e-9);
    }
    // The command: the pair's chamber 2 in the JSON, and in the written design.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pair.toml");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["inverse-slot", "--adapted", "--format", "json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let c2 = json["chamber2_profile_mm"]
        .as_array()
        .expect("chamber2_profile_mm");
    let c1 = json["profile_mm"].as_array().unwrap();
    let w = |v: &serde_json::Value| v[1].as_f64().unwrap();
    assert!((w(&c2[0]) - w(&c1[0]) / alpha).abs() < 1e-9);
    let written = Design::from_toml_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(written.slot.chamber2.is_some());
    // Without the flag there is no chamber 2.
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["inverse-slot", "--format", "json"])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(json["chamber2_profile_mm"].is_null());
}
