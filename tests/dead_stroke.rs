//! The dead stroke's definition belongs to the user (SPEC §6, issue 14): its flow
//! threshold is a spec limit, the item shows its overlap and threshold parts, and the
//! speed-based reading (|v| below a speed at the design load, seal friction included)
//! stands beside it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::{AnalysisOptions, SpecLimits, analyze};
use valve_designer::design::presets;
use valve_designer::model::Edge;

fn figures(limits: &SpecLimits) -> valve_designer::analysis::Figures {
    let servo = presets::default_design().to_servo().unwrap();
    let options = AnalysisOptions {
        limits: limits.clone(),
        ..AnalysisOptions::default()
    };
    analyze(&servo, None, None, &options).unwrap().figures
}

#[test]
fn the_default_threshold_gives_the_spec_dead_stroke_and_its_split() {
    let servo = presets::default_design().to_servo().unwrap();
    let f = figures(&SpecLimits::default());
    // The selected design fails by 4 µm at the lever with the SPEC's 1 %.
    assert!(
        (f.dead_stroke_lever_m - 0.2041e-3).abs() < 0.05e-6,
        "{}",
        f.dead_stroke_lever_m
    );
    // Overlap part: the lapped travel of both flow paths × G.
    let u = servo.valve.overlap_m;
    let lapped =
        u[Edge::B as usize].max(u[Edge::D as usize]) + u[Edge::A as usize].max(u[Edge::C as usize]);
    assert_eq!(f.dead_stroke_overlap_lever_m, lapped * servo.lever_ratio);
    assert!((f.dead_stroke_overlap_lever_m - 0.12e-3).abs() < 1e-12);
    // The item says both parts and the speed-based reading.
    let items =
        SpecLimits::default().check(&f, &valve_designer::analysis::spec::SheetInputs::default());
    let item = items.iter().find(|i| i.id == "dead_stroke").unwrap();
    assert!(
        item.value_text
            .starts_with("0.2041 mm (overlaps 0.120 + threshold 0.0841; |v| < 1 mm/s: 0.2057 mm)"),
        "{}",
        item.value_text
    );
    assert_eq!(item.requirement, "≤ 0.2 mm (dead band at 1 % of max |Q_L|)");
}

#[test]
fn the_flow_threshold_moves_the_dead_stroke_not_its_overlap_part() {
    let at = |pct: f64| {
        figures(&SpecLimits {
            dead_stroke_threshold_pct: pct,
            ..SpecLimits::default()
        })
    };
    let (half, one, two) = (at(0.5), at(1.0), at(2.0));
    assert!(half.dead_stroke_lever_m < one.dead_stroke_lever_m);
    assert!(one.dead_stroke_lever_m < two.dead_stroke_lever_m);
    assert_eq!(
        half.dead_stroke_overlap_lever_m,
        two.dead_stroke_overlap_lever_m
    );
    // At the band's ends |Q_L| is the threshold: 0.5 % of the largest flow.
    assert!(
        (half.dead_band_threshold_m3_s - 0.5 * one.dead_band_threshold_m3_s).abs()
            < 1e-9 * one.dead_band_threshold_m3_s
    );
    // With 0.5 % the selected design passes the SPEC's 0.2 mm.
    assert!(
        half.dead_stroke_lever_m < 0.2e-3,
        "{}",
        half.dead_stroke_lever_m
    );
}

#[test]
fn the_speed_based_dead_stroke_is_where_the_body_moves_slower_than_the_threshold() {
    let servo = presets::default_design().to_servo().unwrap();
    let f = figures(&SpecLimits::default());
    let speed = |x: f64| {
        let bridge = servo.bridge_at(x);
        let blocked = bridge.solve_blocked(None).unwrap();
        bridge
            .solve_motion(&servo.jack, servo.jack.load_n, &blocked, None)
            .unwrap()
            .speed_m_s
    };
    assert!((speed(f.speed_dead_band_upper_m) - 1e-3).abs() < 1e-7);
    assert!((speed(f.speed_dead_band_lower_m) + 1e-3).abs() < 1e-7);
    assert!(speed(0.5 * (f.speed_dead_band_upper_m + f.speed_dead_band_lower_m)).abs() < 1e-3);
    assert_eq!(
        f.speed_dead_stroke_lever_m,
        (f.speed_dead_band_upper_m - f.speed_dead_band_lower_m) * servo.lever_ratio
    );
    // A higher speed threshold, a wider band.
    let faster = figures(&SpecLimits {
        dead_stroke_speed_mm_s: 5.0,
        ..SpecLimits::default()
    });
    assert!(faster.speed_dead_stroke_lever_m > f.speed_dead_stroke_lever_m);
}

#[test]
fn a_threshold_out_of_range_is_named() {
    for (pct, speed) in [(0.0, 1.0), (100.0, 1.0), (f64::NAN, 1.0), (1.0, 0.0)] {
        let limits = SpecLimits {
            dead_stroke_threshold_pct: pct,
            dead_stroke_speed_mm_s: speed,
            ..SpecLimits::default()
        };
        let e = limits.validate().unwrap_err();
        assert!(e.contains("dead_stroke_"), "{e}");
    }
}
