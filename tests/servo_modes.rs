//! The closed loop of the whole servo in each mode (SPEC §15), quasi-static model: exact
//! limits (identical bodies with δ = 0 and no load are today's one-body loop; the two
//! lost circuits of identical bodies are one), the mode's table is the model's rod speed
//! (E15) at its openings, and `bode --mode`.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;
use std::sync::atomic::AtomicBool;

use valve_designer::analysis::dynamics::closed_loop::{
    ClosedLoopOptions, ClosedLoopResult, closed_loop_analysis, closed_loop_with_model,
};
use valve_designer::analysis::dynamics::modes::{MODE_TABLE_POINTS, ServoMode, mode_loop};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::redundancy::tandem_of;
use valve_designer::design::{Design, presets};
use valve_designer::model::closed_loop::{ClosedLoop, ModelKind};

fn in_mode(design: &Design, mode: ServoMode) -> ClosedLoopResult {
    let model = ClosedLoop::QuasiStatic(mode_loop(design, mode).unwrap());
    closed_loop_with_model(
        &model,
        ModelKind::QuasiStatic,
        &ClosedLoopOptions::default(),
        &Template::provisional_default(),
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap()
}

#[test]
fn identical_bodies_in_step_without_load_are_the_one_body_loop() {
    for name in ["trapezoid-a0.8", "rectangular-1.38"] {
        let design = presets::load(name).unwrap();
        assert_eq!(design.jack.load_n, 0.0);
        assert!(design.tandem.as_ref().is_none_or(|t| t.body2.is_none()));
        let one = closed_loop_analysis(
            &design.to_servo().unwrap(),
            &ClosedLoopOptions::default(),
            &Template::provisional_default(),
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .unwrap();
        let both = in_mode(&design, ServoMode::Tandem { desync_m: 0.0 });
        // Each body meets the same force balance as the body alone (F_L = 0): the rod
        // speeds agree to the solves' tolerance, the loop to the integrator's noise on it.
        for (a, b) in one.points.iter().zip(&both.points) {
            assert!(
                (a.gain_db - b.gain_db).abs() < 1e-6,
                "{name} {} Hz: {} vs {}",
                a.freq_hz,
                a.gain_db,
                b.gain_db
            );
            assert!(
                (a.phase_deg - b.phase_deg).abs() < 1e-5,
                "{name} {} Hz",
                a.freq_hz
            );
        }
        assert!(
            (one.small_amplitude_pct - both.small_amplitude_pct).abs() < 1e-6,
            "{name}"
        );
        assert_eq!(one.check.pass, both.check.pass);
    }
}

#[test]
fn a_mode_table_is_the_rod_speed_of_that_mode() {
    let design = presets::default_design();
    let delta = 30e-6;
    let qs = mode_loop(&design, ServoMode::Tandem { desync_m: delta }).unwrap();
    let mut tandem = tandem_of(&design).unwrap();
    tandem.desync_m = delta;
    let x_max = tandem.body1.valve.x_max_m;
    let step = 2.0 * x_max / (MODE_TABLE_POINTS - 1) as f64;
    for k in [0_u32, 100, 390, 400, 410, 700, 800] {
        let x = if k == 400 {
            0.0
        } else {
            -x_max + step * f64::from(k)
        };
        let v = tandem.motion(x).unwrap().speed_m_s;
        assert!(
            (qs.speed_at(x).0 - v).abs() <= 1e-12 + 1e-9 * v.abs(),
            "at {x:e} m"
        );
    }
    // The two lost circuits of identical bodies are the same loop.
    let a = in_mode(&design, ServoMode::Body1Lost);
    let b = in_mode(&design, ServoMode::Body2Lost);
    assert_eq!(a.points, b.points);
}

#[test]
fn desynchronisation_costs_the_small_amplitude_test_travel() {
    // Body 2 at X + δ fights body 1 around null: the rod's dead band widens with |δ|
    // (SPEC §13's desynchronisation at the lever), so the 0.35 mm p-p test loses travel.
    let design = presets::default_design();
    let small = |d_um: f64| {
        in_mode(
            &design,
            ServoMode::Tandem {
                desync_m: d_um * 1e-6,
            },
        )
        .small_amplitude_pct
    };
    let (s0, s15, s30, m30) = (small(0.0), small(15.0), small(30.0), small(-30.0));
    assert!(s0 > s15 && s15 > s30, "{s0} {s15} {s30}");
    // Identical bodies: −δ is +δ with the bodies swapped, the speed gain shifted by δ
    // along X (v₋δ(X) = v₊δ(X − δ)), which moves the body's mean and not its travel;
    // only the table's interpolation differs (30 µm is not a whole number of its 2.3 µm
    // steps): 0.004 %-points here.
    assert!((s30 - m30).abs() < 0.01, "{s30} vs {m30}");
}

#[test]
fn bode_mode_on_the_command_line() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let json = |args: &[&str]| -> serde_json::Value {
        let o = Command::new(bin).args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let plain = json(&["bode", "--format", "json"]);
    assert!(plain["summary"].get("mode").is_none());
    let t = json(&[
        "bode",
        "--mode",
        "tandem",
        "--desync-um",
        "30",
        "--format",
        "json",
    ]);
    assert_eq!(t["summary"]["mode"], "tandem");
    let expected = in_mode(
        &presets::default_design(),
        ServoMode::Tandem { desync_m: 30e-6 },
    );
    let got = t["summary"]["small_amplitude_pct"].as_f64().unwrap();
    assert!((got - expected.small_amplitude_pct).abs() < 1e-9, "{got}");
    let s = json(&[
        "bode",
        "--mode",
        "seized",
        "--seized-mm",
        "0.3",
        "--format",
        "json",
    ]);
    assert_eq!(s["summary"]["mode"], "seized");
    for (args, named) in [
        (
            vec!["bode", "--mode", "tandem", "--desync-um", "150"],
            "--desync-um = 150",
        ),
        (
            vec!["bode", "--mode", "seized", "--seized-mm", "5"],
            "X_s = 5 mm",
        ),
        (
            vec!["bode", "--mode", "body1-lost", "--seized-mm", "0.1"],
            "--seized-mm goes with --mode seized",
        ),
    ] {
        let o = Command::new(bin).args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(named), "{args:?}: {err}");
    }
}
