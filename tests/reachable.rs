//! The reachable amplitude–frequency domain (SPEC §15, E17) against closed forms worked
//! from the design's own numbers and against other paths of the model (the single body's
//! stall forces, the redundancy analysis' tandem speeds), and the `reachable` command.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;
use std::process::Command;

use valve_designer::analysis::dynamics::reachable::reachable;
use valve_designer::analysis::redundancy::{RedundancyOptions, redundancy};
use valve_designer::analysis::{AnalysisOptions, analyze};
use valve_designer::design::presets;

#[test]
fn the_asymptotes_are_the_closed_forms_of_e17() {
    for name in ["trapezoid-a0.8", "rectangular-1.38"] {
        let design = presets::load(name).unwrap();
        let r = reachable(&design).unwrap();
        let d = design.dynamics_or_default();
        let j = &design.jack;
        // L, M and f_h from the file's numbers: β (bar → Pa), V0 (cm³ → m³), S (mm² → m²).
        let l = d.stroke_half_mm * 1e-3;
        assert_eq!(r.position_limit_m, l);
        assert_eq!(r.mass_kg, d.mass_kg);
        let (beta, v0) = (d.bulk_modulus_bar * 1e5, d.dead_volume_cm3 * 1e-6);
        let (s1, s2) = (j.s1_mm2 * 1e-6, j.s2_mm2 * 1e-6);
        let k_body = beta * (s1 * s1 / (v0 + s1 * l) + s2 * s2 / (v0 + s2 * l));
        let f_h = (2.0 * k_body / d.mass_kg).sqrt() / (2.0 * PI);
        assert!(
            (r.natural_frequency_hz - f_h).abs() < 1e-9 * f_h,
            "{name}: f_h {} vs {f_h}",
            r.natural_frequency_hz
        );
        // Identical bodies, δ = 0: each body's ports-blocked force at full opening is the
        // single body's stall force (figures), so F_d = 2·stall − 2·friction ∓ F_L.
        assert_eq!(design.desync_um(), 0.0);
        let servo = design.to_servo().unwrap();
        let a = analyze(&servo, None, None, &AnalysisOptions::default()).unwrap();
        let f = &a.figures;
        let load = j.load_n;
        let ext = 2.0 * f.stall_force_extension_n - 2.0 * j.friction_ext_n - load;
        let ret = -2.0 * f.stall_force_retraction_n - 2.0 * j.friction_ret_n + load;
        assert!(
            (r.drive_forces_n.0 - ext).abs() < 1e-9 * ext.abs(),
            "{name}: {:?} vs {ext}",
            r.drive_forces_n
        );
        assert!(
            (r.drive_forces_n.1 - ret).abs() < 1e-9 * ret.abs(),
            "{name}: {:?} vs {ret}",
            r.drive_forces_n
        );
        assert_eq!(r.acceleration_limit_m_s2, ext.min(ret) / d.mass_kg);
        // The speeds are the tandem's at full opening (the redundancy analysis' no-load
        // speeds, at the design load of 0 N), and A_min half the dead stroke.
        let red = redundancy(&design, &RedundancyOptions::default()).unwrap();
        assert_eq!(load, 0.0);
        let (v_ext, v_ret) = red.no_load_speed_m_s;
        assert!(
            (r.speeds_m_s.0 - v_ext).abs() < 1e-9 * v_ext,
            "{name}: {:?} vs {v_ext}",
            r.speeds_m_s
        );
        assert!(
            (-r.speeds_m_s.1 - v_ret).abs() < 1e-9 * v_ret,
            "{name}: {:?} vs {v_ret}",
            r.speeds_m_s
        );
        assert_eq!(r.speed_limit_m_s, v_ext.min(v_ret));
        assert_eq!(r.low_amplitude_limit_m, f.dead_stroke_lever_m / 2.0);
    }
}

#[test]
fn the_largest_amplitude_follows_the_stroke_then_the_speed_then_the_acceleration() {
    let design = presets::default_design();
    let r = reachable(&design).unwrap();
    let (l, v, a) = (
        r.position_limit_m,
        r.speed_limit_m_s,
        r.acceleration_limit_m_s2,
    );
    // Corner frequencies where two asymptotes meet: stroke/speed at v/(2πL), speed/
    // acceleration at a/(2πv).
    let f_lv = v / (2.0 * PI * l);
    let f_va = a / (2.0 * PI * v);
    assert!(f_lv < f_va, "{f_lv} Hz vs {f_va} Hz");
    assert_eq!(r.max_amplitude_m(0.5 * f_lv), l);
    let f = (f_lv * f_va).sqrt();
    assert!((r.max_amplitude_m(f) - v / (2.0 * PI * f)).abs() < 1e-15);
    let w = 2.0 * PI * 2.0 * f_va;
    assert!((r.max_amplitude_m(2.0 * f_va) - a / (w * w)).abs() < 1e-15);
    // Continuous at the corners, decreasing in frequency.
    let mut previous = f64::INFINITY;
    for k in 0..200 {
        let f = 0.01 * 1.06_f64.powi(k);
        let m = r.max_amplitude_m(f);
        assert!(m <= previous, "{f} Hz");
        previous = m;
    }
    // The Bode test (1 mm at the lever, 0.1…10 Hz) lies inside; the small-amplitude test
    // (0.175 mm amplitude at 1 Hz) above the low-amplitude limit.
    for f in [0.1, 1.0, 10.0] {
        assert!(r.contains(f, 1e-3), "{f} Hz");
    }
    assert!(r.contains(1.0, 0.175e-3));
    assert!(!r.contains(1.0, 0.5 * r.low_amplitude_limit_m));
}

#[test]
fn a_stiffer_oil_and_a_lighter_rod_raise_the_limits_as_e17_says() {
    let design = presets::default_design();
    let base = reachable(&design).unwrap();
    let mut stiff = design.clone();
    let mut d = stiff.dynamics_or_default();
    d.bulk_modulus_bar *= 2.0;
    d.mass_kg /= 2.0;
    stiff.dynamics = Some(d);
    let r = reachable(&stiff).unwrap();
    // f_h ∝ √(β/M): ×2; a_lim ∝ 1/M: ×2; speeds and stroke do not change.
    assert!((r.natural_frequency_hz / base.natural_frequency_hz - 2.0).abs() < 1e-12);
    assert!((r.acceleration_limit_m_s2 / base.acceleration_limit_m_s2 - 2.0).abs() < 1e-12);
    assert_eq!(r.speeds_m_s, base.speeds_m_s);
    assert_eq!(r.position_limit_m, base.position_limit_m);
}

#[test]
fn the_command_prints_the_domain_and_refuses_a_bad_frequency() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let o = Command::new(bin)
        .args(["reachable", "--format", "json", "--freqs-hz", "0.1,1,10"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = reachable(&presets::default_design()).unwrap();
    for (key, value) in [
        ("position_limit_mm", 1e3 * r.position_limit_m),
        ("speed_limit_mm_s", 1e3 * r.speed_limit_m_s),
        ("acceleration_limit_m_s2", r.acceleration_limit_m_s2),
        ("low_amplitude_limit_mm", 1e3 * r.low_amplitude_limit_m),
        ("natural_frequency_hz", r.natural_frequency_hz),
    ] {
        // As printed and read back (serde_json's parse may differ in the last bit).
        let got = v[key].as_f64().unwrap();
        assert!(
            (got - value).abs() <= 1e-15 * value.abs(),
            "{key}: {got} vs {value}"
        );
    }
    let max = v["max_amplitude_mm"].as_array().unwrap();
    assert_eq!(max.len(), 3);
    for (row, f) in max.iter().zip([0.1, 1.0, 10.0]) {
        assert_eq!(row[0].as_f64(), Some(f));
        let want = 1e3 * r.max_amplitude_m(f);
        assert!(
            (row[1].as_f64().unwrap() - want).abs() <= 1e-15 * want,
            "{row}"
        );
    }
    assert!(v.get("boundary").is_none(), "no --boundary, no boundary");
    let o = Command::new(bin)
        .args([
            "reachable",
            "--boundary",
            "--format",
            "json",
            "--freqs-hz",
            "2",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let b = &v["boundary"][0];
    assert_eq!(b["freq_hz"].as_f64(), Some(2.0));
    assert_eq!(b["stroke_limited"].as_bool(), Some(false));
    assert!(
        b["amplitude_mm"].as_f64().unwrap() > 1e3 * r.max_amplitude_m(2.0),
        "{b}"
    );
    assert!(b["input_amplitude_mm"].as_f64().unwrap() > b["amplitude_mm"].as_f64().unwrap());
    let text = Command::new(bin).args(["reachable"]).output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("natural frequency f_h") && text.contains("100.000"),
        "{text}"
    );
    let bad = Command::new(bin)
        .args(["reachable", "--freqs-hz", "1,0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--freqs-hz[1] = 0"), "{err}");
}

/// The dynamic model's boundary against what a rate limit allows: a rod whose speed
/// never exceeds `v` has a fundamental of at most `(4/π)·v/(2πf)` (the triangle wave's),
/// so where the speed limit sets the domain, below f_h (≤ 50 Hz here, f_h ≈ 380 Hz),
/// the −3 dB point lies between the asymptote and 4/π of it, with `v` the mean of the two
/// full-opening speeds (the wave runs both ways), up to 50 Hz (0.97…0.99 of the triangle
/// from 10 to 50 Hz measured). At low frequency the stroke ends the search: the rod
/// follows ±L within its small-signal gain.
#[test]
fn the_dynamic_boundary_lies_between_the_speed_asymptote_and_the_triangle_wave() {
    use std::sync::atomic::{AtomicBool, AtomicUsize};
    use valve_designer::analysis::dynamics::reachable::{Limit, dynamic_boundary};
    let design = presets::default_design();
    let r = reachable(&design).unwrap();
    let freqs = [0.1, 1.0, 3.0, 10.0, 20.0, 30.0, 50.0];
    let progress = AtomicUsize::new(0);
    let b = dynamic_boundary(&design, &freqs, &AtomicBool::new(false), &progress).unwrap();
    assert_eq!(progress.into_inner(), freqs.len());
    assert!(b[0].stroke_limited, "{:?}", b[0]);
    let l = r.position_limit_m;
    assert!(
        b[0].amplitude_m <= l && b[0].amplitude_m > 0.99 * l,
        "{:?}",
        b[0]
    );
    let v_mean = 0.5 * (r.speeds_m_s.0 - r.speeds_m_s.1);
    for p in &b[1..] {
        assert!(!p.stroke_limited, "{p:?}");
        assert_eq!(r.limit_at(p.freq_hz), Limit::Speed);
        let asymptote = r.max_amplitude_m(p.freq_hz);
        let triangle = 4.0 / PI * v_mean / (2.0 * PI * p.freq_hz);
        assert!(
            p.amplitude_m > asymptote && p.amplitude_m < 1.01 * triangle,
            "{p:?}: asymptote {asymptote:e}, triangle {triangle:e}"
        );
        // The output, not the lever input: the input is larger (the gain fell 3 dB).
        assert!(p.input_amplitude_m > p.amplitude_m, "{p:?}");
    }
    // Past 20 Hz the chambers' compressibility lifts the rate-limited response as a
    // spring–mass below its resonance, 1/(1 − (f/f_h)²) (f_h of E17, ≈ 380 Hz): A·f,
    // constant where the speed alone decides, follows that factor from 10 Hz to 50 Hz
    // within 1 % (0.46 % at 50 Hz measured when this was written, A·f up 2.2 %).
    let lift = |f: f64| 1.0 / (1.0 - (f / r.natural_frequency_hz).powi(2));
    let at_10 = b.iter().find(|p| p.freq_hz == 10.0).unwrap();
    for p in b.iter().filter(|p| p.freq_hz > 10.0) {
        let got = p.amplitude_m * p.freq_hz / (at_10.amplitude_m * at_10.freq_hz);
        let want = lift(p.freq_hz) / lift(10.0);
        assert!(
            (got - want).abs() < 0.01,
            "{} Hz: A·f ×{got:.4} of 10 Hz's, the compressibility's ×{want:.4}",
            p.freq_hz
        );
    }
    let cancel = AtomicBool::new(true);
    assert!(dynamic_boundary(&design, &freqs, &cancel, &AtomicUsize::new(0)).is_err());
}

#[test]
fn a_load_beyond_the_drive_force_draws_no_acceleration_line() {
    use valve_designer::ui::panels::reachable::ReachableView;
    let mut r = reachable(&presets::default_design()).unwrap();
    r.drive_forces_n.1 = -100.0;
    r.acceleration_limit_m_s2 = r.drive_forces_n.1 / r.mass_kg;
    let view = ReachableView::new(r);
    assert!(view.acceleration.is_empty());
    // The least upper limit is then ≤ 0 everywhere: nothing reachable, nothing drawn.
    assert!(view.max.is_empty());
    assert!(
        view.stroke
            .iter()
            .chain(&view.speed)
            .all(|p| p[1].is_finite())
    );
}
