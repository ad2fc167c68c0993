//! Closed-loop tests (SPEC §9): the linear limit against a first-order lag, the dynamic
//! model's limit, the effect of overlap at small amplitude, templates on real results.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::atomic::AtomicBool;

use valve_designer::analysis::dynamics::bode::{
    self, RunOptions, default_freqs_hz, transferometer_point,
};
use valve_designer::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_analysis};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::design::presets;
use valve_designer::model::closed_loop::{ClosedLoop, Dynamics, ModelKind, QuasiStatic};
use valve_designer::model::{Fluid, Servo};

fn preset(name: &str) -> Servo {
    presets::load(name).unwrap().to_servo().unwrap()
}

fn no_cancel() -> AtomicBool {
    AtomicBool::new(false)
}

#[test]
fn linear_limit_is_a_first_order_lag() {
    // Zero lap, sharp edges, no clearance, turbulent flow, rectangular slot, no friction,
    // symmetric jack, no restriction: v = K·X exactly, so y/x_e = 1/(1 + jωτ), τ = G/K.
    let mut s = preset("rectangular-1.38");
    s.valve.overlap_m = [0.0; 4];
    s.valve.radius_m = [0.0; 4];
    s.valve.diametral_clearance_m = 0.0;
    s.fluid = Fluid {
        density_kg_m3: 850.0,
        viscosity_m2_s: 1e-12,
    };
    s.restriction = None;
    s.jack.s2_m2 = s.jack.s1_m2;
    s.jack.friction_ext_n = 0.0;
    s.jack.friction_ret_n = 0.0;
    let qs = QuasiStatic::new(&s, 801).unwrap();
    let tau = s.lever_ratio / qs.slope_at_null();
    let model = ClosedLoop::QuasiStatic(qs);
    // The transferometer (fundamental of the settled cycles, SPEC §9.5) agrees with the
    // exact lag to 6.9e-4 dB and 1.2e-3° at worst over the 21 frequencies (measured when
    // this test was written): the bounds are about three times that.
    for f in default_freqs_hz() {
        let p = transferometer_point(&model, f, 0.05e-3, &RunOptions::default()).unwrap();
        let wt = 2.0 * std::f64::consts::PI * f * tau;
        let gain = -10.0 * (1.0 + wt * wt).log10();
        let phase = -wt.atan().to_degrees();
        assert!(
            (p.gain_db - gain).abs() < 0.002,
            "{f} Hz: {} dB vs {gain} dB",
            p.gain_db
        );
        assert!(
            (p.phase_deg - phase).abs() < 0.005,
            "{f} Hz: {}° vs {phase}°",
            p.phase_deg
        );
        assert!(p.settled, "{f} Hz did not settle");
    }
}

#[test]
fn default_design_passes_the_provisional_template_and_both_models_agree() {
    let servo = preset("trapezoid-a0.8");
    let template = Template::provisional_default();
    let r = closed_loop_analysis(
        &servo,
        &ClosedLoopOptions::default(),
        &template,
        &no_cancel(),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(r.points.len(), 21);
    // Low frequency tracks: gain near 0 dB, small lag; gain falls and lag grows.
    assert!(r.points[0].gain_db.abs() < 0.5 && r.points[0].phase_deg > -10.0);
    assert!(r.points[20].gain_db < r.points[0].gain_db - 3.0);
    assert!(r.points.windows(2).all(|w| w[1].phase_deg < w[0].phase_deg));
    assert!(r.check.pass, "{:?}", r.check);
    assert_eq!(r.check.checked, 21);
    // The small-amplitude result is the test's own run at the SPEC's input (its limit
    // is checked in `small_amplitude_tends_to_the_travel_beyond_the_dead_band`).
    let m = ClosedLoop::new(&servo, ModelKind::QuasiStatic, Dynamics::default()).unwrap();
    assert_eq!(
        r.small_amplitude_pct,
        bode::small_amplitude_pct(&m, 0.35e-3, 1.0).unwrap()
    );
    let options = ClosedLoopOptions {
        model: ModelKind::Dynamic,
        ..ClosedLoopOptions::default()
    };
    let d = closed_loop_analysis(&servo, &options, &template, &no_cancel(), &|_, _| {}).unwrap();
    for (p, q) in d.points.iter().zip(&r.points) {
        // β = 1e9 Pa and 5 kg put the hydraulic resonance far above 10 Hz.
        assert!((p.gain_db - q.gain_db).abs() < 0.3, "{} Hz", p.freq_hz);
        assert!((p.phase_deg - q.phase_deg).abs() < 3.0, "{} Hz", p.freq_hz);
    }
}

#[test]
fn wider_overlap_lowers_small_amplitude_gain_and_adds_low_frequency_lag() {
    let narrow = preset("trapezoid-a0.8");
    let mut wide = narrow;
    wide.valve.overlap_m = [40e-6; 4];
    let run = |s: &Servo, amplitude: f64, f: f64| {
        let m = ClosedLoop::new(s, ModelKind::QuasiStatic, Dynamics::default()).unwrap();
        transferometer_point(&m, f, amplitude, &RunOptions::default()).unwrap()
    };
    let small = |s: &Servo| {
        let m = ClosedLoop::new(s, ModelKind::QuasiStatic, Dynamics::default()).unwrap();
        bode::small_amplitude_pct(&m, 0.35e-3, 1.0).unwrap()
    };
    assert!(
        small(&wide) < small(&narrow) - 10.0,
        "{} vs {}",
        small(&wide),
        small(&narrow)
    );
    let (n, w) = (run(&narrow, 0.35e-3, 0.1), run(&wide, 0.35e-3, 0.1));
    assert!(
        w.gain_db < n.gain_db - 0.5,
        "{} vs {}",
        w.gain_db,
        n.gain_db
    );
    assert!(
        w.phase_deg < n.phase_deg - 2.0,
        "{} vs {}",
        w.phase_deg,
        n.phase_deg
    );
    // The amplitude sweep shows it: at 0.1 Hz the gain rises with amplitude.
    let gains: Vec<f64> = bode::SWEEP_AMPLITUDES_M
        .iter()
        .map(|&a| run(&wide, a, 0.1).gain_db)
        .collect();
    assert!(gains.windows(2).all(|g| g[1] > g[0]), "{gains:?}");
}

#[test]
fn dynamic_model_tends_to_the_quasi_static_one() {
    let servo = preset("trapezoid-a0.8");
    let qs = ClosedLoop::new(&servo, ModelKind::QuasiStatic, Dynamics::default()).unwrap();
    let stiff = Dynamics {
        bulk_modulus_pa: 1e11,
        mass_kg: 0.05,
        ..Dynamics::default()
    };
    let dy = ClosedLoop::new(&servo, ModelKind::Dynamic, stiff).unwrap();
    for f in [0.1, 1.0, 3.0, 10.0] {
        let a = transferometer_point(&qs, f, 1e-3, &RunOptions::default()).unwrap();
        let b = transferometer_point(&dy, f, 1e-3, &RunOptions::default()).unwrap();
        eprintln!(
            "{f} Hz: qs {} dB {}°, dyn {} dB {}°",
            a.gain_db, a.phase_deg, b.gain_db, b.phase_deg
        );
        assert!(
            (a.gain_db - b.gain_db).abs() < 0.3,
            "{f} Hz: {} vs {} dB",
            a.gain_db,
            b.gain_db
        );
    }
}

/// The dynamic model's Jacobian (the velocity and pressure columns from the orifices'
/// conductances) against forward differences of its right-hand side, on the base design
/// (back-up stage and restriction) at states across the stroke, both directions of
/// motion and unequal pressures.
#[test]
fn the_dynamic_models_jacobian_agrees_with_forward_differences() {
    use nalgebra::{SMatrix, SVector};
    use valve_designer::model::closed_loop::Dynamic;
    let servo = preset("trapezoid-a0.8");
    assert!(servo.restriction.is_some() && servo.backup.is_some());
    let model = Dynamic::new(&servo, Dynamics::default()).unwrap();
    let lever = 1e-3;
    let typical = |c: usize| match c {
        0 => servo.valve.x_max_m * servo.lever_ratio,
        1 => 0.1,
        _ => (servo.supply_pa - servo.return_pa).abs().max(1e5),
    };
    let p = servo.supply_pa;
    for z in [
        SVector::<f64, 5>::new(0.0, 0.0, 0.5 * p, 0.5 * p, 0.9 * p),
        SVector::<f64, 5>::new(1e-3, 0.02, 0.7 * p, 0.2 * p, 0.8 * p),
        SVector::<f64, 5>::new(-2e-3, -0.05, 0.1 * p, 0.6 * p, 0.95 * p),
    ] {
        let f0 = model.derivative(lever, &z);
        let analytic = model.jacobian(lever, &z, &f0);
        let mut numeric = SMatrix::<f64, 5, 5>::zeros();
        for c in 0..5 {
            let h = 1e-7 * z[c].abs().max(typical(c));
            let mut zp = z;
            zp[c] += h;
            numeric.set_column(c, &((model.derivative(lever, &zp) - f0) / h));
        }
        for r in 0..5 {
            let scale = numeric.row(r).abs().max().max(1e-12);
            for c in 0..5 {
                let err = (analytic[(r, c)] - numeric[(r, c)]).abs() / scale;
                assert!(
                    err < 1e-4,
                    "∂f{r}/∂z{c} at {z:?}: {} vs {}",
                    analytic[(r, c)],
                    numeric[(r, c)]
                );
            }
        }
    }
}

/// A quasi-static loop with a pure dead band: a speed gain 0 for |X| ≤ u and
/// `K·(|X| − u)` beyond, K = 100 /s, on the 801 openings of ±0.93 mm (points at ±u, so the
/// interpolation is that function exactly), G = 3. Returns the loop, G and u.
fn pure_dead_band() -> (QuasiStatic, f64, f64) {
    let (x_max, points, lever_ratio, gain_per_s) = (0.93e-3, 801_u32, 3.0, 100.0);
    let step = 2.0 * x_max / f64::from(points - 1);
    let u = 8.0 * step;
    let table: Vec<f64> = (0..points)
        .map(|k| {
            let x = -x_max + step * f64::from(k);
            gain_per_s * (x.abs() - u).max(0.0) * x.signum()
        })
        .collect();
    (
        QuasiStatic::from_table(x_max, lever_ratio, table),
        lever_ratio,
        u,
    )
}

/// The small-amplitude test (SPEC §9) against its exact low-frequency limit, on a loop
/// with a pure dead band: a speed gain 0 for |X| ≤ u and `K·(|X| − u)` beyond (the table
/// has points at ±u, so its interpolation is that function exactly). As f → 0 the body
/// follows the lever up to the band at each turning point, so its travel is the input's
/// minus the band at the lever, `2·G·u`. At 0.01 Hz the lever moves at most 0.011 mm/s;
/// the body's lag behind a turning point is that speed × the loop's time constant
/// `G/K` = 30 ms, 3e-7 mm, < 0.001 % of the travel: the limit is met to 0.01 %-points.
/// Lag eats more of it as the frequency rises (checked at 0.1, 1 and 3 Hz, and on the
/// presets, whose leakage lets the body creep inside the laps).
#[test]
fn small_amplitude_tends_to_the_travel_beyond_the_dead_band() {
    let (plain, lever_ratio, u) = pure_dead_band();
    let m = ClosedLoop::QuasiStatic(plain);
    let pp = 0.35e-3;
    let limit_pct = 100.0 * (1.0 - 2.0 * lever_ratio * u / pp);
    // Integrated tightly, the limit to 0.01 %-points; as the test runs it (relative
    // tolerance 2e-3 of the measured cycles), to that tolerance of the travel.
    let tight = RunOptions {
        settle_cycles: 2,
        rtol: 1e-7,
        transient_rtol: 1e-5,
        ..RunOptions::default()
    };
    let exact = transferometer_point(&m, 0.01, pp / 2.0, &tight)
        .unwrap()
        .pp_ratio_pct;
    assert!(
        (exact - limit_pct).abs() < 0.01,
        "{exact} % at 0.01 Hz vs the limit {limit_pct} %"
    );
    let slow = bode::small_amplitude_pct(&m, pp, 0.01).unwrap();
    assert!(
        (slow - limit_pct).abs() < 0.2,
        "{slow} % at 0.01 Hz vs the limit {limit_pct} %"
    );
    let decreasing = |m: &ClosedLoop, what: &str| {
        let mut previous = f64::INFINITY;
        for f in [0.1, 1.0, 3.0] {
            let r = bode::small_amplitude_pct(m, pp, f).unwrap();
            assert!(r < previous, "{what}: {r} % at {f} Hz ≥ {previous} %");
            previous = r;
        }
    };
    decreasing(&m, "pure dead band");
    for name in ["trapezoid-a0.8", "rectangular-1.38"] {
        let servo = preset(name);
        let qs = ClosedLoop::new(&servo, ModelKind::QuasiStatic, Dynamics::default()).unwrap();
        decreasing(&qs, name);
    }
}

/// The lever backlash (SPEC §15) on the same pure dead band: the play `b_L` is taken up at
/// each turning point before the spool moves, so the low-frequency travel loses `b_L` more:
/// `pp − 2·G·u − b_L` (to 0.01 %-points integrated tightly). Without play the loop is the
/// one without backlash, bit for bit.
#[test]
fn the_lever_backlash_takes_its_width_off_the_small_amplitude_travel() {
    let (plain, lever_ratio, u) = pure_dead_band();
    let pp = 0.35e-3;
    let tight = RunOptions {
        settle_cycles: 2,
        rtol: 1e-7,
        transient_rtol: 1e-5,
        ..RunOptions::default()
    };
    for b_um in [20.0, 60.0] {
        let b = b_um * 1e-6;
        let m = ClosedLoop::QuasiStatic(plain.clone().with_backlash(b));
        let limit_pct = 100.0 * (1.0 - (2.0 * lever_ratio * u + b) / pp);
        let got = transferometer_point(&m, 0.01, pp / 2.0, &tight)
            .unwrap()
            .pp_ratio_pct;
        assert!(
            (got - limit_pct).abs() < 0.01,
            "b_L {b_um} µm: {got} % vs {limit_pct} %"
        );
    }
    let none = ClosedLoop::QuasiStatic(plain.clone().with_backlash(0.0));
    let without = ClosedLoop::QuasiStatic(plain);
    for f in [0.1, 1.0, 5.0] {
        assert_eq!(
            transferometer_point(&none, f, 1e-3, &RunOptions::default()).unwrap(),
            transferometer_point(&without, f, 1e-3, &RunOptions::default()).unwrap()
        );
    }
}

#[test]
fn the_design_files_lever_backlash_reaches_the_loop_and_the_domain() {
    use valve_designer::analysis::dynamics::reachable::reachable;
    let base = presets::default_design();
    let mut d = base.clone();
    let mut dy = d.dynamics_or_default();
    dy.lever_backlash_um = 50.0;
    d.dynamics = Some(dy.clone());
    // The low-amplitude limit gains half the play.
    let (r0, r1) = (reachable(&base).unwrap(), reachable(&d).unwrap());
    assert!((r1.low_amplitude_limit_m - r0.low_amplitude_limit_m - 25e-6).abs() < 1e-15);
    // The small-amplitude test loses travel; the file keeps the key; a value out of range
    // is named with the key and the range.
    let small = |d: &valve_designer::design::Design| {
        let m = ClosedLoop::new(
            &d.to_servo().unwrap(),
            ModelKind::QuasiStatic,
            d.dynamics_or_default().to_model(),
        )
        .unwrap();
        bode::small_amplitude_pct(&m, 0.35e-3, 1.0).unwrap()
    };
    assert!(
        small(&d) < small(&base) - 5.0,
        "{} vs {}",
        small(&d),
        small(&base)
    );
    assert!(d.to_toml_string().contains("lever_backlash_um = 50"));
    assert!(!base.to_toml_string().contains("lever_backlash_um"));
    dy.lever_backlash_um = 600.0;
    d.dynamics = Some(dy);
    let e = d.validate().unwrap_err().to_string();
    assert!(
        e.contains("dynamics.lever_backlash_um") && e.contains("500"),
        "{e}"
    );
}

/// The Monte Carlo's Newton cycle (`RunOptions::newton_cycle`) on a loop whose periodic
/// response is known exactly: a linear speed gain `v = K·X` over a wide stroke, the
/// first-order lag `1/(1 + jωτ)`, τ = G/K. Its cycle map is affine, so one Newton step
/// from anywhere lands on the periodic response: with no settling cycle at all (from
/// rest, the whole transient ahead), the first measured cycle's step is large and is
/// not taken; the second cycle starts on the periodic response and is taken. A wrong
/// sensitivity or step would land elsewhere and need more cycles, or read another gain.
/// (400 steps a cycle, integrated tightly, so that the lag is read to 0.002 dB at all.)
#[test]
fn the_newton_cycle_finds_the_periodic_response_of_a_lag_in_two_cycles() {
    let (x_max, points, lever_ratio, gain_per_s) = (5e-3, 201_u32, 3.0, 20.0);
    let table: Vec<f64> = (0..points)
        .map(|k| gain_per_s * (-x_max + 2.0 * x_max * f64::from(k) / f64::from(points - 1)))
        .collect();
    let model = ClosedLoop::QuasiStatic(QuasiStatic::from_table(x_max, lever_ratio, table));
    let tau = lever_ratio / gain_per_s;
    let newton = RunOptions {
        settle_cycles: 0,
        samples_per_cycle: 400,
        rtol: 1e-8,
        newton_cycle: true,
        ..RunOptions::default()
    };
    for f in default_freqs_hz() {
        let p = transferometer_point(&model, f, 0.05e-3, &newton).unwrap();
        // Cycles run until two agree to 1e-10 (or 80 of them, the integrator's spread):
        // the Newton cycle reads them to 1.3e-6 dB and 8e-6° (measured when this test was
        // written; the bounds are about a hundred times that).
        let settled = RunOptions {
            settle_tolerance: 1e-10,
            max_cycles: 80,
            newton_cycle: false,
            settle_cycles: 1,
            ..newton
        };
        let r = transferometer_point(&model, f, 0.05e-3, &settled).unwrap();
        assert!(
            (p.gain_db - r.gain_db).abs() < 1e-4 && (p.phase_deg - r.phase_deg).abs() < 1e-3,
            "{f} Hz: {} dB {}° against {} dB {}° settled",
            p.gain_db,
            p.phase_deg,
            r.gain_db,
            r.phase_deg
        );
        let wt = 2.0 * std::f64::consts::PI * f * tau;
        let gain = -10.0 * (1.0 + wt * wt).log10();
        let phase = -wt.atan().to_degrees();
        assert!(p.settled, "{f} Hz did not settle");
        assert_eq!(p.cycles, 2, "{f} Hz: {} cycles", p.cycles);
        assert!(
            (p.gain_db - gain).abs() < 0.002,
            "{f} Hz: {} dB vs {gain} dB",
            p.gain_db
        );
        assert!(
            (p.phase_deg - phase).abs() < 0.01,
            "{f} Hz: {}° vs {phase}°",
            p.phase_deg
        );
    }
}

/// On the presets the Newton cycle reads the same Bode as cycles run until two agree
/// (within the integrator's own spread: the reference is settled to 1e-9), in fewer
/// cycles.
#[test]
fn the_newton_cycle_reads_the_presets_bode_as_settled_cycles_do_in_fewer_cycles() {
    let base = RunOptions {
        samples_per_cycle: 100,
        ..RunOptions::default()
    };
    let settled = RunOptions {
        settle_tolerance: 1e-9,
        max_cycles: 60,
        ..base
    };
    let newton = RunOptions {
        newton_cycle: true,
        ..base
    };
    for name in presets::names() {
        let model =
            ClosedLoop::new(&preset(name), ModelKind::QuasiStatic, Dynamics::default()).unwrap();
        let (mut cycles_newton, mut cycles_base) = (0, 0);
        for f in default_freqs_hz() {
            let r = transferometer_point(&model, f, bode::DEFAULT_AMPLITUDE_M, &settled).unwrap();
            let n = transferometer_point(&model, f, bode::DEFAULT_AMPLITUDE_M, &newton).unwrap();
            let b = transferometer_point(&model, f, bode::DEFAULT_AMPLITUDE_M, &base).unwrap();
            assert!(n.settled, "{name} at {f} Hz");
            assert!(
                (n.gain_db - r.gain_db).abs() < 2e-3,
                "{name} at {f} Hz: {} dB vs {} dB",
                n.gain_db,
                r.gain_db
            );
            assert!(
                (n.phase_deg - r.phase_deg).abs() < 0.02,
                "{name} at {f} Hz: {}° vs {}°",
                n.phase_deg,
                r.phase_deg
            );
            cycles_newton += n.cycles;
            cycles_base += b.cycles;
        }
        assert!(
            4 * cycles_newton <= 3 * cycles_base,
            "{name}: {cycles_newton} cycles against {cycles_base}"
        );
    }
}
