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
    // The definition (SPEC §6), checked on the flow gain itself rather than on the number
    // printed: the threshold is 1 % of max |Q_L| over the stroke, Q_L crosses ∓threshold
    // at the band's ends, and the dead stroke is the band × G.
    let curves = valve_designer::analysis::statics::curves::static_curves(&servo, 2001).unwrap();
    let max_ql = curves
        .load_flow_m3_s
        .iter()
        .fold(0.0f64, |m, q| m.max(q.abs()));
    assert!(
        (f.dead_band_threshold_m3_s - 0.01 * max_ql).abs() < 1e-6 * max_ql,
        "threshold {} vs 1 % of {max_ql}",
        f.dead_band_threshold_m3_s
    );
    let at = valve_designer::analysis::statics::curves::curves_at(
        &servo,
        vec![f.dead_band_lower_m, f.dead_band_upper_m],
    )
    .unwrap();
    let t = f.dead_band_threshold_m3_s;
    assert!(
        (at.load_flow_m3_s[0] + t).abs() < 1e-3 * t,
        "{:?}",
        at.load_flow_m3_s
    );
    assert!(
        (at.load_flow_m3_s[1] - t).abs() < 1e-3 * t,
        "{:?}",
        at.load_flow_m3_s
    );
    let band = f.dead_band_upper_m - f.dead_band_lower_m;
    assert!((f.dead_stroke_lever_m - band * servo.lever_ratio).abs() < 1e-12);
    // Inside the band |Q_L| stays under the threshold (monotone flow gain).
    let inside: Vec<f64> = (1..10)
        .map(|k| f.dead_band_lower_m + band * f64::from(k) / 10.0)
        .collect();
    let q = valve_designer::analysis::statics::curves::curves_at(&servo, inside).unwrap();
    assert!(
        q.load_flow_m3_s.iter().all(|v| v.abs() < t),
        "{:?}",
        q.load_flow_m3_s
    );
    // Overlap part: the lapped travel of both flow paths × G.
    let u = servo.valve.overlap_m;
    let lapped =
        u[Edge::B as usize].max(u[Edge::D as usize]) + u[Edge::A as usize].max(u[Edge::C as usize]);
    assert_eq!(f.dead_stroke_overlap_lever_m, lapped * servo.lever_ratio);
    assert!((f.dead_stroke_overlap_lever_m - 0.12e-3).abs() < 1e-12);
    // Read as the flow-threshold band (SPEC §18's option), the item says both parts, and
    // the speed-threshold band stands beside it.
    let flow = SpecLimits {
        dead_stroke_reading: valve_designer::analysis::spec::DeadStrokeReading::FlowThreshold,
        ..SpecLimits::default()
    };
    let items = flow.check(&f, &valve_designer::analysis::spec::SheetInputs::default());
    let item = items.iter().find(|i| i.id == "dead_stroke").unwrap();
    // The item says the figures' own values: the total, its two parts and the speed
    // reading (each formatted from the figures, not copied from a run).
    let mm = |m: f64| m * 1e3;
    let text = format!(
        "{:.4} mm (overlaps {:.3} + threshold {:.4})",
        mm(f.dead_stroke_lever_m),
        mm(f.dead_stroke_overlap_lever_m),
        mm(f.dead_stroke_lever_m - f.dead_stroke_overlap_lever_m),
    );
    assert_eq!(item.value_text, text);
    assert_eq!(item.requirement, "≤ 0.2 mm (band at 1 % of max |Q_L|)");
    let speed = item
        .other_readings
        .iter()
        .find(|o| o.key == "speed-threshold")
        .unwrap();
    assert_eq!(speed.value, Some(mm(f.speed_dead_stroke_lever_m)));
    assert!(
        speed
            .value_text
            .starts_with(&format!("{:.4} mm", mm(f.speed_dead_stroke_lever_m))),
        "{}",
        speed.value_text
    );
    // The study's reading, per side, beside it: the overlaps × G each way (E21).
    let overlap = item
        .other_readings
        .iter()
        .find(|o| o.key == "overlap")
        .unwrap();
    assert!((overlap.value.unwrap() - 0.06).abs() < 1e-12);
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
        let e = limits.validate().unwrap_err().to_string();
        assert!(e.contains("dead_stroke_"), "{e}");
    }
}
