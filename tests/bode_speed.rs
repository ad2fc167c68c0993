//! The faster transferometer (issue 14: the settling cycles at a looser tolerance, the
//! measured cycles until two agree) gives the Bode diagrams of before the change on every
//! preset with either model: gains within 0.01 dB, phases within 0.1°, the same template
//! verdicts. `tests/golden/bode_before/` holds the results of the slower sweep at commit
//! 042a6b2 (`bode --model dynamic --format json`, and the quasi-static CSV of
//! `tests/golden/bode-<preset>.out`). Those presets had 60 / 120 N seals: the designs
//! here keep them ([`as_recorded`]), since the seals of today's presets (Table 4's 30 /
//! 60 N) are not what the comparison is about.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::atomic::AtomicBool;

use valve_designer::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_analysis};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::design::presets;
use valve_designer::model::closed_loop::ModelKind;

/// The preset as `tests/golden/bode_before/` recorded it: with 60 / 120 N seals.
fn as_recorded(name: &str) -> valve_designer::design::Design {
    let mut d = presets::load(name).unwrap();
    d.jack.friction_ext_n = 60.0;
    d.jack.friction_ret_n = 120.0;
    d
}

#[test]
fn the_dynamic_sweep_gives_todays_gains_phases_and_verdicts_on_every_preset() {
    let mut worst = (0.0f64, 0.0f64);
    for name in [
        "measured-edges",
        "rectangular-1.38",
        "trapezoid-a0.6",
        "trapezoid-a0.8",
    ] {
        let before: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(format!("tests/golden/bode_before/dynamic-{name}.json"))
                .unwrap(),
        )
        .unwrap();
        let design = as_recorded(name);
        let options = ClosedLoopOptions {
            model: ModelKind::Dynamic,
            dynamics: design.dynamics_or_default().to_model(),
            ..ClosedLoopOptions::default()
        };
        let r = closed_loop_analysis(
            &design.to_servo().unwrap(),
            &options,
            &Template::provisional_default(),
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .unwrap();
        let points = before["points"].as_array().unwrap();
        assert_eq!(points.len(), r.points.len());
        for (p, b) in r.points.iter().zip(points) {
            assert!(p.settled, "{name} at {} Hz", p.freq_hz);
            let dg = (p.gain_db - b["gain_db"].as_f64().unwrap()).abs();
            let dp = (p.phase_deg - b["phase_deg"].as_f64().unwrap()).abs();
            worst = (worst.0.max(dg), worst.1.max(dp));
            assert!(dg <= 0.01, "{name} at {} Hz: gain {dg} dB off", p.freq_hz);
            assert!(dp <= 0.1, "{name} at {} Hz: phase {dp}° off", p.freq_hz);
        }
        for (check, b) in r.check.rows.iter().zip(points) {
            assert_eq!(
                check.pass,
                b["inside"].as_bool(),
                "{name} at {} Hz",
                check.freq_hz
            );
        }
        let summary = &before["summary"];
        assert_eq!(r.check.pass, summary["pass"].as_bool().unwrap(), "{name}");
        let small = summary["small_amplitude_pct"].as_f64().unwrap();
        assert!(
            (r.small_amplitude_pct - small).abs() < 0.05,
            "{name}: small amplitude {} vs {small} %",
            r.small_amplitude_pct
        );
    }
    eprintln!("worst: {:.5} dB, {:.4}°", worst.0, worst.1);
}

#[test]
fn the_quasi_static_sweep_gives_todays_gains_phases_and_verdicts_on_every_preset() {
    for name in [
        "measured-edges",
        "rectangular-1.38",
        "trapezoid-a0.6",
        "trapezoid-a0.8",
    ] {
        let before =
            std::fs::read_to_string(format!("tests/golden/bode_before/quasi-static-{name}.csv"))
                .unwrap();
        let design = as_recorded(name);
        let r = closed_loop_analysis(
            &design.to_servo().unwrap(),
            &ClosedLoopOptions::default(),
            &Template::provisional_default(),
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .unwrap();
        let rows: Vec<Vec<&str>> = before
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows.len(), r.points.len());
        for ((p, row), check) in r.points.iter().zip(&rows).zip(&r.check.rows) {
            let gain: f64 = row[1].parse().unwrap();
            let phase: f64 = row[2].parse().unwrap();
            assert!(
                (p.gain_db - gain).abs() <= 0.01,
                "{name} at {} Hz",
                p.freq_hz
            );
            assert!(
                (p.phase_deg - phase).abs() <= 0.1,
                "{name} at {} Hz",
                p.freq_hz
            );
            assert_eq!(
                check.pass,
                Some(row[7] == "true"),
                "{name} at {} Hz",
                p.freq_hz
            );
        }
    }
}
