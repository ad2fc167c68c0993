//! Jack sizing (SPEC §17, E19, the study's eqs 5–9): the closed form, its defining
//! equations substituted back, the study's jack, the window's check against the spec, and
//! the command as a user runs it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::spec::SpecLimits;
use valve_designer::analysis::statics::jack_sizing::jack_check;
use valve_designer::design::presets;
use valve_designer::model::jack::size_jack;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The areas solve `S1·P − S2·R = F_ext`, `S2·P − S1·R = F_ret` to rounding, over a grid
/// of forces and pressures.
#[test]
fn the_areas_give_back_the_required_forces() {
    for (f_ext, f_ret) in [(1750.0, 1100.0), (3000.0, 900.0), (500.0, 2500.0)] {
        for (p, r) in [(35e5, 0.0), (35e5, 2e5), (210e5, 5e5), (20e5, -0.5e5)] {
            let s = size_jack(f_ext, f_ret, p, r).unwrap();
            assert!(rel(s.s1_m2 * p - s.s2_m2 * r, f_ext) < 1e-12, "{s:?}");
            assert!(rel(s.s2_m2 * p - s.s1_m2 * r, f_ret) < 1e-12, "{s:?}");
        }
    }
}

/// The study's jack: the spec's 350 / 220 daN over two bodies at 35 bar and no return
/// pressure need S1 = 1750 N / 35 bar = 500 mm² (the design's, exactly) and
/// S2 = 1100 N / 35 bar = 314.29 mm² (the design has 317).
#[test]
fn the_spec_loads_need_the_studys_large_chamber() {
    let s = size_jack(1750.0, 1100.0, 35e5, 0.0).unwrap();
    assert!(rel(s.s1_m2, 500e-6) < 1e-12);
    assert!(rel(s.s2_m2, 1100.0 / 35e5) < 1e-12);
    // The window's check of the default design: those areas, and margins equal to the
    // spec sheet's reversibility values less their limits.
    let design = presets::default_design();
    let a = valve_designer::analysis::analyze(
        &design.to_servo().unwrap(),
        design.oil_temperature_c(),
        None,
        &valve_designer::analysis::AnalysisOptions::default(),
    )
    .unwrap();
    let limits = SpecLimits::default();
    let j = jack_check(&design, &a.figures, &limits).unwrap();
    assert_eq!(j.needed, s);
    assert!(rel(j.design.s1_m2, 500e-6) < 1e-12 && rel(j.design.s2_m2, 317e-6) < 1e-12);
    let value = |id: &str| {
        a.spec
            .iter()
            .find(|i| i.id == id)
            .and_then(|i| i.value)
            .unwrap()
    };
    assert!(
        (j.margin_extension_dan - (value("reversibility_extension") - 350.0)).abs() < 1e-9,
        "{j:?}"
    );
    assert!((j.margin_retraction_dan - (value("reversibility_retraction") - 220.0)).abs() < 1e-9);
}

#[test]
fn impossible_requirements_are_named() {
    let e = size_jack(1750.0, 1100.0, 1e5, 2e5).unwrap_err().to_string();
    assert!(e.contains("supply 1 bar, return 2 bar"), "{e}");
    let e = size_jack(-1750.0, 1100.0, 35e5, 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("-1750 N") && e.contains("must be positive"),
        "{e}"
    );
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap()
}

/// `jack-size`: the keys, forces shared by the bodies; bad input exits 2 naming
/// the value.
#[test]
fn the_command_sizes_a_body() {
    let o = run(&[
        "jack-size",
        "--ext-dan",
        "350",
        "--ret-dan",
        "220",
        "--bodies",
        "2",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(rel(v["s1_mm2"].as_f64().unwrap(), 500.0) < 1e-12, "{v}");
    assert!(
        rel(v["s2_mm2"].as_f64().unwrap(), 1100.0 / 3.5) < 1e-12,
        "{v}"
    );
    assert!(rel(v["alpha"].as_f64().unwrap(), 1750.0 / 1100.0) < 1e-12);
    assert_eq!(v["per_body"]["ext_dan"], 175.0);
    let o = run(&[
        "jack-size",
        "--ext-dan",
        "350",
        "--ret-dan",
        "220",
        "--bodies",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--bodies = 0: must be in 1…4"));
    let o = run(&[
        "jack-size",
        "--ext-dan",
        "350",
        "--ret-dan",
        "220",
        "--supply-bar",
        "1",
        "--return-bar",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("supply 1 bar, return 2 bar"));
}
