//! The whole servo in the dynamic loop (SPEC §15): both bodies' chambers on one rod, a
//! lost circuit, a seized main spool, and the lever backlash. Exact limits: identical
//! bodies with δ = 0 and no load are one body carrying half the rod (its right-hand side
//! to rounding, its Bode to the integrator's noise); stiff oil and a small mass give the
//! quasi-static mode loop; the backlash takes `b_L/2` off a step; `bode --mode --model
//! dynamic` is the library's loop.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;
use std::sync::atomic::AtomicBool;

use nalgebra::SVector;
use valve_designer::analysis::dynamics::bode::{RunOptions, time_response, transferometer_point};
use valve_designer::analysis::dynamics::closed_loop::{
    ClosedLoopOptions, ClosedLoopResult, closed_loop_with_model,
};
use valve_designer::analysis::dynamics::modes::{ServoMode, mode_dynamic, mode_model};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::redundancy::tandem_of;
use valve_designer::design::{Design, presets};
use valve_designer::model::closed_loop::{
    ClosedLoop, Dynamic, DynamicTandem, Dynamics, Input, ModelKind,
};

fn bode(model: &ClosedLoop) -> ClosedLoopResult {
    closed_loop_with_model(
        model,
        model.kind(),
        &ClosedLoopOptions {
            freqs_hz: vec![0.1, 1.0, 3.0, 10.0],
            ..ClosedLoopOptions::default()
        },
        &Template::provisional_default(),
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap()
}

/// The rod of two identical bodies that each carry `per_body`: twice its mass, spring,
/// anchorage and stops.
fn rod_of_two(per_body: Dynamics) -> Dynamics {
    Dynamics {
        mass_kg: 2.0 * per_body.mass_kg,
        spring_n_m: 2.0 * per_body.spring_n_m,
        anchorage_stiffness_n_m: 2.0 * per_body.anchorage_stiffness_n_m,
        end_stop_stiffness_n_m: 2.0 * per_body.end_stop_stiffness_n_m,
        ..per_body
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * (a.abs().max(b.abs()) + scale)
}

#[test]
fn identical_bodies_without_load_are_one_body_carrying_half_the_rod() {
    // The base design has the back-up stage and the restriction (Ps a state of each body).
    for name in ["trapezoid-a0.8", "rectangular-1.38"] {
        let design = presets::load(name).unwrap();
        assert_eq!(design.jack.load_n, 0.0);
        let servo = design.to_servo().unwrap();
        let mut tandem = tandem_of(&design).unwrap();
        tandem.desync_m = 0.0;
        for per_body in [
            Dynamics::default(),
            Dynamics {
                anchorage_stiffness_n_m: 3e7,
                spring_n_m: 2e4,
                ..Dynamics::default()
            },
        ] {
            let one = Dynamic::new(&servo, per_body).unwrap();
            let both = DynamicTandem::new(&tandem, rod_of_two(per_body)).unwrap();
            let (p, l) = (servo.supply_pa, per_body.stroke_half_m);
            // States across the stroke and onto a stop, both directions, unequal pressures.
            for (lever, z) in [
                (0.0, [0.0, 0.0, 0.5 * p, 0.6 * p, 0.95 * p]),
                (1e-3, [2e-4, 0.01, 0.7 * p, 0.3 * p, 0.9 * p]),
                (-2e-3, [-0.03, -0.05, 0.2 * p, 0.8 * p, 0.8 * p]),
                (5e-3, [l + 2e-5, 0.02, 0.9 * p, 0.1 * p, p]),
            ] {
                let z5 = SVector::<f64, 5>::from(z);
                let z8 = SVector::<f64, 8>::from([z[0], z[1], z[2], z[3], z[4], z[2], z[3], z[4]]);
                let a = one.derivative(lever, &z5);
                let b = both.derivative(lever, &z8);
                let scale = [1e-3, 1.0, p * 1e3, p * 1e3, p * 1e3];
                for k in 0..5 {
                    assert!(
                        close(a[k], b[k], scale[k]),
                        "{name} state {k}: {} vs {}",
                        a[k],
                        b[k]
                    );
                }
                for k in 2..5 {
                    assert!(close(a[k], b[k + 3], scale[k]), "{name} body 2 state {k}");
                }
            }
        }
        // The loop: the integrator sees the same trajectory twice over (its error norm over
        // eight states instead of five), so only its noise separates the two.
        let one = bode(&ClosedLoop::Dynamic(
            Dynamic::new(&servo, Dynamics::default()).unwrap(),
        ));
        let both = bode(&ClosedLoop::DynamicTandem(
            DynamicTandem::new(&tandem, rod_of_two(Dynamics::default())).unwrap(),
        ));
        for (a, b) in one.points.iter().zip(&both.points) {
            assert!(
                (a.gain_db - b.gain_db).abs() < 1e-3 && (a.phase_deg - b.phase_deg).abs() < 1e-2,
                "{name} {} Hz: {} dB {}° vs {} dB {}°",
                a.freq_hz,
                a.gain_db,
                a.phase_deg,
                b.gain_db,
                b.phase_deg
            );
        }
    }
}

/// Stiff oil and a light rod: the dynamic loop tends to the quasi-static (beyond the
/// design file's ranges, so given to the loop directly).
fn stiff(design: &Design) -> Dynamics {
    Dynamics {
        bulk_modulus_pa: 1e11,
        mass_kg: 0.05,
        ..design.dynamics_or_default().to_model()
    }
}

#[test]
fn every_dynamic_mode_tends_to_its_quasi_static_loop() {
    let design = presets::default_design();
    for mode in [
        ServoMode::Tandem { desync_m: 30e-6 },
        ServoMode::Body1Lost,
        ServoMode::Seized { at_m: Some(0.3e-3) },
    ] {
        let qs = bode(&mode_model(&design, mode, ModelKind::QuasiStatic).unwrap());
        let dy = bode(&mode_dynamic(&design, mode, stiff(&design)).unwrap());
        for (a, b) in qs.points.iter().zip(&dy.points) {
            eprintln!(
                "{} {} Hz: qs {} dB {}°, dyn {} dB {}°",
                mode.key(),
                a.freq_hz,
                a.gain_db,
                a.phase_deg,
                b.gain_db,
                b.phase_deg
            );
            assert!(
                (a.gain_db - b.gain_db).abs() < 0.3 && (a.phase_deg - b.phase_deg).abs() < 3.0,
                "{} {} Hz: {} dB {}° vs {} dB {}°",
                mode.key(),
                a.freq_hz,
                a.gain_db,
                a.phase_deg,
                b.gain_db,
                b.phase_deg
            );
        }
    }
}

#[test]
fn the_modes_differ_where_the_physics_says() {
    let design = presets::default_design();
    let run = |mode| bode(&mode_model(&design, mode, ModelKind::Dynamic).unwrap());
    // Identical bodies: either lost circuit is the same loop.
    assert_eq!(
        run(ServoMode::Body1Lost).points,
        run(ServoMode::Body2Lost).points
    );
    // One body moving the whole rod is slower than two: more lag at every frequency.
    let both = run(ServoMode::Tandem { desync_m: 0.0 });
    let lost = run(ServoMode::Body2Lost);
    for (a, b) in both.points.iter().zip(&lost.points) {
        assert!(
            b.phase_deg < a.phase_deg,
            "{} Hz: {} vs {}",
            a.freq_hz,
            b.phase_deg,
            a.phase_deg
        );
    }
    // Body 2 at X + δ fights body 1 around null: the small-amplitude travel shrinks.
    let s = |d_um: f64| {
        run(ServoMode::Tandem {
            desync_m: d_um * 1e-6,
        })
        .small_amplitude_pct
    };
    assert!(s(0.0) > s(30.0), "{} vs {}", s(0.0), s(30.0));
}

#[test]
fn the_lever_backlash_takes_half_its_width_off_a_step_in_the_dynamic_loop() {
    let servo = presets::default_design().to_servo().unwrap();
    let b = 60e-6;
    let a = 0.5e-3;
    let with = ClosedLoop::Dynamic(
        Dynamic::new(
            &servo,
            Dynamics {
                lever_backlash_m: b,
                ..Dynamics::default()
            },
        )
        .unwrap(),
    );
    let without = ClosedLoop::Dynamic(Dynamic::new(&servo, Dynamics::default()).unwrap());
    let end = |m: &ClosedLoop, height: f64| {
        let input = Input::Step {
            amplitude_m: height,
            at_s: 0.01,
        };
        time_response(m, &input, 0.6, 2000)
            .unwrap()
            .samples
            .last()
            .unwrap()
            .body_m
    };
    // From rest with the play centred, the spool sees the lever less b_L/2 once it is
    // taken up: the step of A with play ends where the step of A − b_L/2 without it does.
    let (played, short, full) = (end(&with, a), end(&without, a - b / 2.0), end(&without, a));
    assert!((played - short).abs() < 1e-3 * a, "{played} vs {short}");
    assert!(
        (full - played - b / 2.0).abs() < 0.02 * b,
        "{full} − {played}"
    );
    // And the small-amplitude test loses travel.
    let small = |m: &ClosedLoop| {
        transferometer_point(m, 1.0, 0.175e-3, &RunOptions::default())
            .unwrap()
            .pp_ratio_pct
    };
    assert!(
        small(&with) < small(&without) - 5.0,
        "{} vs {}",
        small(&with),
        small(&without)
    );
}

#[test]
fn bode_mode_with_the_dynamic_model_on_the_command_line() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let o = Command::new(bin)
        .args([
            "bode",
            "--mode",
            "tandem",
            "--desync-um",
            "30",
            "--model",
            "dynamic",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["summary"]["mode"], "tandem");
    assert_eq!(v["summary"]["model"], "dynamic");
    let expected = closed_loop_with_model(
        &mode_model(
            &presets::default_design(),
            // As the command line converts it: the integrator's step choices follow δ's
            // last bit, and the small-amplitude test its rtol.
            ServoMode::Tandem {
                desync_m: valve_designer::units::um_to_m(30.0),
            },
            ModelKind::Dynamic,
        )
        .unwrap(),
        ModelKind::Dynamic,
        &ClosedLoopOptions::default(),
        &Template::provisional_default(),
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    let got = v["summary"]["small_amplitude_pct"].as_f64().unwrap();
    assert!(
        (got - expected.small_amplitude_pct).abs() < 1e-9,
        "{got} vs {}",
        expected.small_amplitude_pct
    );
    let gain = v["points"][0]["gain_db"].as_f64().unwrap();
    assert!((gain - expected.points[0].gain_db).abs() < 1e-9);
}

#[test]
fn a_seized_valve_without_a_back_up_stage_stays_where_it_seized() {
    let mut design = presets::default_design();
    design.backup = None;
    let servo = design.to_servo().unwrap();
    let at = 0.3e-3;
    let seized = Dynamic::seized(&servo, Dynamics::default(), at).unwrap();
    let healthy = Dynamic::new(&servo, Dynamics::default()).unwrap();
    let p = servo.supply_pa;
    let z = SVector::<f64, 5>::from([1e-4, 0.01, 0.6 * p, 0.4 * p, 0.9 * p]);
    // Whatever the lever does, the valve meters at X_s: the healthy valve's derivative
    // where the lever and the rod give X = X_s.
    let at_x_s = healthy.derivative(z[0] + servo.lever_ratio * at, &z);
    for lever in [-3e-3, 0.0, 2e-3] {
        let d = seized.derivative(lever, &z);
        for k in 0..5 {
            assert!(
                close(d[k], at_x_s[k], [1e-3, 1.0, p * 1e3, p * 1e3, p * 1e3][k]),
                "lever {lever}: state {k}"
            );
        }
    }
}
