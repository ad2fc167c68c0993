//! The stability matrix (SPEC §15): a limit cycle provoked on purpose (a soft anchorage
//! under a large mass) and detected at the anchorage–mass resonance, none on the default
//! design; with a stiff anchorage, the chambers' resonance (SPEC's k_h in series with k_a)
//! and the verdict it decides; the anchorage and the end stops against their exact
//! limits; the `stability` command.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::Progress;
use valve_designer::analysis::dynamics::bode::time_response;
use valve_designer::analysis::dynamics::reachable::reachable;
use valve_designer::analysis::dynamics::stability::{
    Verdict, series_natural_frequency_hz, stability_matrix,
};
use valve_designer::design::{CaseInput, CaseSection, Design, StabilitySection, presets};
use valve_designer::model::closed_loop::{ClosedLoop, Input, ModelKind};

fn one_case(design: &mut Design, input: CaseInput) {
    design.stability = Some(StabilitySection {
        anchorage_factors: vec![1.0],
        mass_factors: vec![1.0],
        load_fractions: vec![0.0],
        hold_s: 2.0,
        cases: vec![CaseSection {
            name: "probe".into(),
            input,
        }],
    });
}

fn with_dynamics(anchorage_n_per_mm: Option<f64>, mass_kg: f64) -> Design {
    let mut design = presets::default_design();
    let mut d = design.dynamics_or_default();
    d.anchorage_stiffness_n_per_mm = anchorage_n_per_mm;
    d.mass_kg = mass_kg;
    design.dynamics = Some(d);
    design
}

#[test]
fn a_soft_anchorage_under_a_large_mass_holds_a_limit_cycle_at_its_resonance() {
    // The matrix runs the whole servo: both bodies' chambers in series with the
    // anchorage, the reachable domain's k_h.
    let k_h = reachable(&presets::default_design())
        .unwrap()
        .hydraulic_stiffness_n_m;
    for (k_a_n_per_mm, mass_kg) in [(1000.0, 500.0), (1000.0, 100.0), (300.0, 500.0)] {
        let mut design = with_dynamics(Some(k_a_n_per_mm), mass_kg);
        one_case(
            &mut design,
            CaseInput::Step {
                amplitude_mm: 1.0,
                rise_s: 1e-3,
            },
        );
        let m = stability_matrix(&design, &Progress::new(0)).unwrap();
        let Verdict::LimitCycle {
            amplitude_m,
            freq_hz,
        } = m.runs[0].verdict
        else {
            panic!("{k_a_n_per_mm} N/mm, {mass_kg} kg: {:?}", m.runs[0].verdict);
        };
        // The mass on the anchorage in series with the chambers: the loop's phase lag
        // and damping pull the cycle a little below that resonance.
        let f_n = series_natural_frequency_hz(k_h, k_a_n_per_mm * 1e3, mass_kg);
        assert!(
            freq_hz < f_n && freq_hz > 0.85 * f_n,
            "{k_a_n_per_mm} N/mm, {mass_kg} kg: cycle at {freq_hz} Hz, resonance {f_n} Hz"
        );
        assert!(amplitude_m > 1e-4, "{amplitude_m}");
        assert_eq!(m.limit_cycles(), 1);
    }
}

/// SPEC §15's `k_h = Σ_bodies β·(S1²/V1 + S2²/V2)` at mid-stroke (`V = V0 + S·L`), from
/// the design file's own numbers (β bar → Pa, V0 cm³ → m³, S mm² → m², L mm → m), both
/// bodies the design's.
fn hydraulic_stiffness_of(design: &Design) -> f64 {
    let d = design.dynamics_or_default();
    let (beta, v0, l) = (
        d.bulk_modulus_bar * 1e5,
        d.dead_volume_cm3 * 1e-6,
        d.stroke_half_mm * 1e-3,
    );
    let (s1, s2) = (design.jack.s1_mm2 * 1e-6, design.jack.s2_mm2 * 1e-6);
    2.0 * beta * (s1 * s1 / (v0 + s1 * l) + s2 * s2 / (v0 + s2 * l))
}

/// A stiff anchorage (1e7 N/mm, the range's top: k_a ≈ 1750·k_h) and a soft oil (β =
/// 2000 bar, k_h ≈ 5.7e6 N/m), so that the chambers, not the anchorage, set the rod's
/// resonance: `f_n = √(k/M)/2π` with `k = k_a·k_h/(k_a + k_h)` ≈ 0.9994·k_h (the closed
/// form of SPEC §15, `k_h` from the file's numbers, not from the program). The loop holds
/// a 1 mm step while f_n is above ≈ 30 Hz (50 and 100 kg: 53.7 and 38.0 Hz settle) and
/// cycles at its resonance below (200, 400, 1000 kg: 26.9, 19.0, 12.0 Hz; the cycles
/// measured 0.3 %, 0.5 %, 1.5 % below f_n when this was written). With `k_h` halved in
/// the dynamic model (tried: β/V ×½ in `model::dynamic::mechanics`) every f_n falls by
/// √2 and 100 kg cycles too: both the frequencies and the verdicts fail.
#[test]
fn with_a_stiff_anchorage_the_chambers_set_the_resonance_and_the_verdict() {
    let k_a_n_per_mm = 1e7;
    let mut failures = Vec::new();
    for (mass_kg, cycles) in [
        (50.0, false),
        (100.0, false),
        (200.0, true),
        (400.0, true),
        (1000.0, true),
    ] {
        let mut design = with_dynamics(Some(k_a_n_per_mm), mass_kg);
        design.dynamics.as_mut().unwrap().bulk_modulus_bar = 2000.0;
        one_case(
            &mut design,
            CaseInput::Step {
                amplitude_mm: 1.0,
                rise_s: 1e-3,
            },
        );
        let k_h = hydraulic_stiffness_of(&design);
        let k_a = k_a_n_per_mm * 1e3;
        assert!(
            k_a > 1000.0 * k_h,
            "the anchorage dominates: {k_a} vs {k_h}"
        );
        let f_n = series_natural_frequency_hz(k_h, k_a, mass_kg);
        let k = k_a * k_h / (k_a + k_h);
        assert!((f_n - (k / mass_kg).sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-12 * f_n);
        let m = stability_matrix(&design, &Progress::new(0)).unwrap();
        let verdict = m.runs[0].verdict;
        match (cycles, verdict) {
            (true, Verdict::LimitCycle { freq_hz, .. }) => {
                // The loop's phase lag and damping pull the cycle a little below f_n.
                if !(freq_hz <= f_n && freq_hz > 0.97 * f_n) {
                    failures.push(format!(
                        "{mass_kg} kg: cycle at {freq_hz} Hz, f_n {f_n} Hz (0.97…1)"
                    ));
                }
            }
            (false, Verdict::Settles { final_m, .. }) => {
                assert!((final_m - 1e-3).abs() < 0.05e-3, "{mass_kg} kg: {final_m}");
            }
            _ => failures.push(format!(
                "{mass_kg} kg (f_n {f_n:.1} Hz): {verdict:?}, expected {}",
                if cycles { "a limit cycle" } else { "settles" }
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_default_design_holds_no_limit_cycle_in_the_whole_matrix() {
    let design = presets::default_design();
    let progress = Progress::new(0);
    let m = stability_matrix(&design, &progress).unwrap();
    // 10 cases × anchorage 2 × mass 2 × load 2 (SPEC §15).
    assert_eq!(m.runs.len(), 80);
    assert_eq!(progress.done.load(std::sync::atomic::Ordering::Relaxed), 80);
    assert_eq!(m.limit_cycles(), 0, "{:?}", m.runs);
    // The nominal anchorage is SPEC §15's 1e8 N/m when the design gives none.
    assert_eq!(m.nominal_anchorage_n_m, 1e8);
    // The load base is the whole servo's: two identical bodies' reversibility loads.
    let one_body =
        valve_designer::analysis::statics::figures::full_opening(&design.to_servo().unwrap())
            .unwrap()
            .reversibility_load_n
            .0;
    assert!((m.reversibility_load_n - 2.0 * one_body).abs() < 1e-9 * one_body);
    // Every large step settles within 2 % of its move near the lever's 10 mm (the dead
    // band and the load keep it short by a few tens of µm).
    for r in m.runs.iter().filter(|r| r.name == "large fast step") {
        let Verdict::Settles { final_m, .. } = r.verdict else {
            panic!("{r:?}");
        };
        assert!((final_m - 10e-3).abs() < 0.2e-3, "{final_m}");
    }
}

#[test]
fn a_stiff_anchorage_is_the_rigid_one_and_the_stop_yields_by_force_over_stiffness() {
    // k_a → ∞: the step response tends to the rigid anchorage's as k_h/k_a.
    let step = Input::Step {
        amplitude_m: 5e-3,
        at_s: 0.0,
    };
    let trace = |design: &Design| {
        let servo = design.to_servo().unwrap();
        let d = design.dynamics_or_default().to_model();
        let model = ClosedLoop::new(&servo, ModelKind::Dynamic, d).unwrap();
        time_response(&model, &step, 0.3, 600).unwrap().samples
    };
    let rigid = trace(&with_dynamics(None, 5.0));
    let stiff = trace(&with_dynamics(Some(1e7), 5.0));
    let final_of = |s: &[valve_designer::model::closed_loop::LoopState]| s.last().unwrap().body_m;
    assert!(
        (final_of(&rigid) - final_of(&stiff)).abs() < 1e-6,
        "{} vs {}",
        final_of(&rigid),
        final_of(&stiff)
    );
    // The anchorage in series with the chambers softens the loop: a soft one rings.
    let soft = trace(&with_dynamics(Some(2000.0), 50.0));
    let overshoot = |s: &[valve_designer::model::closed_loop::LoopState]| {
        s.iter().map(|p| p.body_m).fold(f64::MIN, f64::max) - final_of(s)
    };
    assert!(overshoot(&soft) > 10.0 * overshoot(&rigid).max(1e-6));

    // Onto the extension stop at rest: the stop carries the chambers' force, so the
    // rod sits at L + (P1·S1 − P2·S2)/k_stop, the force of the valve's opening there.
    let mut design = with_dynamics(None, 5.0);
    let mut d = design.dynamics_or_default();
    d.end_stop_stiffness_n_per_mm = 1e4;
    design.dynamics = Some(d.clone());
    let servo = design.to_servo().unwrap();
    let model = d.to_model();
    let lever = model.stroke_half_m + 1e-3;
    let loop_model = ClosedLoop::new(&servo, ModelKind::Dynamic, model).unwrap();
    let ramp = Input::Ramp {
        amplitude_m: lever,
        at_s: 0.0,
        rise_s: 1e-3,
    };
    let s = time_response(&loop_model, &ramp, 1.5, 2000)
        .unwrap()
        .samples;
    let last = s.last().unwrap();
    let force = last.p1_pa * servo.jack.s1_m2 - last.p2_pa * servo.jack.s2_m2;
    let penetration = last.body_m - model.stroke_half_m;
    let want = force / model.end_stop_stiffness_n_m;
    assert!(
        (penetration - want).abs() < 0.01 * want,
        "penetration {penetration} vs force/stiffness {want}"
    );
    // And that force is the blocked force of the opening the lever leaves.
    let x = ((lever - last.body_m) / servo.lever_ratio).min(servo.valve.x_max_m);
    let blocked = servo.blocked_force_n(x).unwrap();
    assert!(
        (force - blocked).abs() < 0.01 * blocked,
        "{force} vs {blocked}"
    );
}

#[test]
fn the_command_prints_the_matrix_a_trace_and_refuses_a_bad_case() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let dir = tempfile::tempdir().unwrap();
    let mut design = with_dynamics(Some(1000.0), 500.0);
    one_case(
        &mut design,
        CaseInput::Step {
            amplitude_mm: 1.0,
            rise_s: 1e-3,
        },
    );
    let path = dir.path().join("soft.toml");
    std::fs::write(&path, toml::to_string(&design).unwrap()).unwrap();
    let o = Command::new(bin)
        .args(["stability", "--format", "json", "--design"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["runs_count"], 1);
    assert_eq!(v["limit_cycles"], 1);
    assert_eq!(v["nominal_anchorage_n_per_mm"], 1000.0);
    let run = &v["runs"][0];
    assert_eq!(run["verdict"], "limit_cycle");
    assert!(run["freq_hz"].as_f64().unwrap() > 5.0);
    assert!(run["amplitude_um"].as_f64().unwrap() > 100.0);
    // The trace of run 1 as CSV: the lever's step and the rod swinging about it.
    let o = Command::new(bin)
        .args(["stability", "--trace", "1", "--design"])
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,lever_mm,rod_mm"));
    let rods: Vec<f64> = lines
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert!(rods.len() > 100);
    assert!(rods.iter().copied().fold(f64::MIN, f64::max) > 1.1);
    let o = Command::new(bin)
        .args(["stability", "--trace", "2", "--design"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--trace = 2: must be a run number in 1…1")
    );
    // A case out of range names its key, value and range; nothing is run.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("rise_s = 0.001", "rise_s = 50.0");
    std::fs::write(&path, text).unwrap();
    let o = Command::new(bin)
        .args(["stability", "--design"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("stability.cases[0].rise_s = 50: must be in 0.0001…10 s"),
        "{err}"
    );
}
