//! Test-bench data: the model update recovers known parameters from noisy synthetic
//! measurements; the asymptotic grinding method tracks the overlap sums.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::Progress;

use valve_designer::analysis::bench::accuracy::BenchAccuracy;
use valve_designer::analysis::bench::asymptotic::{Calibration, fit_asymptotes};
use valve_designer::analysis::bench::fit::{FitParam, fit};
use valve_designer::analysis::bench::measured::{MeasuredData, OpeningUnit};
use valve_designer::analysis::statics::curves::{curves_at, opening_grid};
use valve_designer::design::{Design, presets};
use valve_designer::numerics::lm::{LmOptions, LmTermination};

/// SplitMix64 + Box–Muller: a fixed-seed normal generator (reproducible on any machine).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Openings of a bench run: fine around null, coarse over the stroke (mm).
fn bench_openings_mm(x_max_mm: f64) -> Vec<f64> {
    let mut x: Vec<f64> = (0..=80)
        .map(|k| -0.1 * x_max_mm + 0.2 * x_max_mm * f64::from(k) / 80.0)
        .collect();
    x.extend((0..=20).map(|k| -x_max_mm + 2.0 * x_max_mm * f64::from(k) / 20.0));
    x.sort_by(f64::total_cmp);
    x.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    x
}

/// Flow gain and pressure gain of `truth` at the bench openings, with gaussian noise of
/// `noise_fs` of each curve's full scale.
fn synthetic(truth: &Design, noise_fs: f64, seed: u64) -> MeasuredData {
    let servo = truth.to_servo().unwrap();
    let mm = bench_openings_mm(truth.stroke.x_max_mm);
    let c = curves_at(&servo, mm.iter().map(|v| v * 1e-3).collect()).unwrap();
    let mut rng = Noise(seed);
    let mut noisy = |v: &[f64]| {
        let fs = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        v.iter()
            .map(|x| x + noise_fs * fs * rng.normal())
            .collect::<Vec<f64>>()
    };
    MeasuredData {
        name: "synthetic".into(),
        opening: mm,
        opening_unit: Some(OpeningUnit::Mm),
        flow_m3_s: Some(noisy(&c.load_flow_m3_s)),
        p1_pa: Some(noisy(&c.p1_pa)),
        p2_pa: Some(noisy(&c.p2_pa)),
        leakage_m3_s: None,
        speed_m_s: None,
    }
}

/// The fit of C_q and the four overlaps of `start` to `measured`, default options.
fn fit_default(
    start: &Design,
    measured: &MeasuredData,
) -> valve_designer::analysis::bench::fit::FitResult {
    fit(
        start,
        measured,
        &params(),
        &LmOptions::default(),
        &BenchAccuracy::default(),
        &Progress::default(),
    )
    .unwrap()
}

fn params() -> Vec<FitParam> {
    vec![
        FitParam::Cq,
        FitParam::Overlap(0),
        FitParam::Overlap(1),
        FitParam::Overlap(2),
        FitParam::Overlap(3),
    ]
}

#[test]
fn fit_recovers_cq_and_overlaps_from_noisy_measurements() {
    let mut truth = presets::default_design();
    truth.flow.cq = 0.72;
    // The restriction's own C_q (its flow test) stays 0.7: the fit holds it.
    truth.restriction.cq = Some(0.7);
    truth.edges.overlap_um = [12.0, 27.0, 15.0, 22.0];
    let measured = synthetic(&truth, 0.003, 42);
    let start = presets::default_design();
    let r = fit_default(&start, &measured);
    assert_eq!(r.termination, LmTermination::Converged, "{}", r.verdict());
    let cq = r.values[0].value;
    assert!((cq - 0.72).abs() < 0.01 * 0.72, "C_q = {cq}");
    for (i, v) in r.values[1..].iter().enumerate() {
        assert!(
            (v.value - truth.edges.overlap_um[i]).abs() < 1.0,
            "overlap {i}: {} vs {}",
            v.value,
            truth.edges.overlap_um[i]
        );
        assert!(
            v.std_error_fit.is_finite() && v.std_error_fit < 1.0,
            "σ of overlap {i}: {}",
            v.std_error_fit
        );
        assert!(
            v.std_error > v.std_error_fit,
            "the bench's accuracy adds to the ±"
        );
    }
    assert!(r.rms_pct_fs.1 < r.rms_pct_fs.0 / 3.0, "{:?}", r.rms_pct_fs);
    // The residual left is the noise: ~0.3 % of full scale.
    assert!(r.rms_pct_fs.1 < 0.5, "{:?}", r.rms_pct_fs);
    assert_eq!(r.design.flow.cq, cq);
}

#[test]
fn a_fit_started_far_away_stays_in_bounds_and_says_how_it_ended() {
    let mut truth = presets::default_design();
    truth.flow.cq = 0.72;
    // The restriction's own C_q (its flow test) stays 0.7: the fit holds it.
    truth.restriction.cq = Some(0.7);
    truth.edges.overlap_um = [12.0, 27.0, 15.0, 22.0];
    let measured = synthetic(&truth, 0.003, 7);
    let mut far = presets::default_design();
    far.flow.cq = 0.98;
    far.restriction.cq = Some(0.7);
    far.edges.overlap_um = [90.0, -45.0, 85.0, -40.0];
    let r = fit(
        &far,
        &measured,
        &params(),
        &LmOptions::default(),
        &BenchAccuracy::default(),
        &Progress::default(),
    )
    .unwrap();
    for v in &r.values {
        let range = v.param.range();
        assert!(v.value >= range.min && v.value <= range.max, "{v:?}");
    }
    let recovered = (r.values[0].value - 0.72).abs() < 0.0072
        && r.values[1..]
            .iter()
            .enumerate()
            .all(|(i, v)| (v.value - truth.edges.overlap_um[i]).abs() < 1.0);
    // From C_q 0.98 and overlaps off by 60–80 µm (two of them underlaps) it still finds
    // the truth: within 1 % on C_q and 1 µm on each overlap, and says it converged.
    assert_eq!(r.termination, LmTermination::Converged, "{}", r.verdict());
    assert!(recovered, "missed the truth: {:?}", r.values);
    assert!(r.verdict().starts_with("converged in "), "{}", r.verdict());
}

/// The pressure-gain curve of `design` on a fine grid.
fn pressure_curve(design: &Design) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let servo = design.to_servo().unwrap();
    let c = curves_at(&servo, opening_grid(servo.valve.x_max_m, 1601)).unwrap();
    (c.opening_m, c.p1_pa, c.p2_pa)
}

/// Runs a grinding sequence; returns the worst |estimate − true apparent sum| (µm).
fn grinding_error(radii: impl Fn(usize) -> [f64; 4]) -> f64 {
    let overlaps = [100.0, 80.0, 60.0, 40.0, 20.0];
    let mut calibration = None;
    let mut worst = 0.0f64;
    for (step, u) in overlaps.iter().enumerate() {
        let mut d = presets::default_design();
        // The metering stage alone, as ground: the safety stage's clearance leakage in
        // parallel moves the asymptotes (the worst error grows to ~47 µm with the
        // presets' [backup]), so the calibration would have to be made with it in place.
        d.backup = None;
        d.edges.overlap_um = [*u; 4];
        d.edges.radius_um = radii(step);
        let apparent: [f64; 4] =
            std::array::from_fn(|i| (d.edges.overlap_um[i] + 2.0 * d.edges.radius_um[i]) * 1e-6);
        let (x, p1, p2) = pressure_curve(&d);
        let f = fit_asymptotes(&x, &p1, &p2, d.supply.supply_bar * 1e5, 0.0).unwrap();
        assert!(f.trusted(), "quality {} at step {step}", f.quality_pct);
        let cal = *calibration.get_or_insert_with(|| Calibration::from_metrology(&f, apparent));
        let (ab, cd) = cal.estimate(&f);
        worst = worst.max(((ab - apparent[0] - apparent[1]) * 1e6).abs());
        worst = worst.max(((cd - apparent[2] - apparent[3]) * 1e6).abs());
    }
    worst
}

#[test]
fn asymptotic_method_tracks_the_overlap_sums_over_a_grinding_sequence() {
    let sharp = grinding_error(|_| [0.0; 4]);
    assert!(sharp < 3.0, "sharp edges: worst error {sharp} µm");
    // Edge radii varying by ±2 µm around 2 µm between steps (a wheel that rounds the
    // flanks unevenly): the rounded part counts in the apparent overlap but meters like
    // an opening, so the error grows. Pinned.
    let worn = grinding_error(|step| [[0.0, 4.0, 2.0, 1.0, 3.0][step]; 4]);
    eprintln!("grinding sequence: sharp {sharp:.2} µm, radii ±2 µm {worn:.2} µm");
    // Pinned: about 14 µm, nearly all of the 2·Δr per edge the apparent sums move by.
    assert!(
        (13.0..15.5).contains(&worn),
        "radii ±2 µm: worst error {worn} µm"
    );
}

/// The flow and speed gains of `truth` at the bench openings, noise-free.
fn bench_curves(truth: &Design) -> MeasuredData {
    let opening_mm = bench_openings_mm(truth.stroke.x_max_mm);
    let servo = truth.to_servo().unwrap();
    let c = curves_at(&servo, opening_mm.iter().map(|x| x * 1e-3).collect()).unwrap();
    MeasuredData {
        name: "bench".into(),
        opening: opening_mm,
        opening_unit: Some(OpeningUnit::Mm),
        flow_m3_s: Some(c.load_flow_m3_s.clone()),
        p1_pa: Some(c.p1_pa.clone()),
        p2_pa: Some(c.p2_pa.clone()),
        speed_m_s: Some(c.speed_m_s.clone()),
        ..MeasuredData::default()
    }
}

/// The restriction's flow alone at supply pressure (m³/s).
fn restriction_flow(d: &Design) -> f64 {
    use valve_designer::analysis::statics::curves::static_curves;
    use valve_designer::analysis::statics::figures::{FigureOptions, figures};
    let s = d.to_servo().unwrap();
    let c = static_curves(&s, 21).unwrap();
    figures(&s, &c, &FigureOptions::default())
        .unwrap()
        .restriction_flow_m3_s
        .unwrap()
}

/// A design without `restriction.cq` is exactly the one with it equal to `flow.cq`
/// (SPEC §5): the restriction shares the edges' C_q.
#[test]
fn a_design_without_restriction_cq_is_the_one_with_it_equal_to_flow_cq() {
    use valve_designer::analysis::statics::curves::static_curves;
    use valve_designer::analysis::statics::figures::{FigureOptions, figures};
    let start = presets::default_design();
    assert_eq!(start.restriction.cq, None);
    let mut explicit = start.clone();
    explicit.restriction.cq = Some(explicit.flow.cq);
    let (a, b) = (start.to_servo().unwrap(), explicit.to_servo().unwrap());
    let (ca, cb) = (
        static_curves(&a, 81).unwrap(),
        static_curves(&b, 81).unwrap(),
    );
    assert_eq!(ca.speed_m_s, cb.speed_m_s);
    assert_eq!(
        figures(&a, &ca, &FigureOptions::default()).unwrap(),
        figures(&b, &cb, &FigureOptions::default()).unwrap()
    );
}

/// A valve with one C_q (0.655 at the edges and the restriction, no `restriction.cq` in
/// its file): fitting `cq` moves both and finds it, with the overlaps. Before, fitting
/// `cq` pinned the restriction at the starting 0.7 and returned 0.6385.
#[test]
fn fitting_cq_of_a_one_cq_valve_moves_the_restriction_with_the_edges() {
    let mut truth = presets::default_design();
    truth.flow.cq = 0.655;
    truth.edges.overlap_um = [17.0, 23.0, 18.5, 21.0];
    let measured = bench_curves(&truth);
    let start = presets::default_design();
    let r = fit_default(&start, &measured);
    assert_eq!(r.termination, LmTermination::Converged, "{}", r.verdict());
    let fitted = &r.design;
    assert!(
        (fitted.flow.cq - 0.655).abs() < 0.005,
        "C_q {}",
        fitted.flow.cq
    );
    for i in 0..4 {
        let (got, want) = (fitted.edges.overlap_um[i], truth.edges.overlap_um[i]);
        assert!((got - want).abs() < 1.0, "overlap {i}: {got} vs {want}");
    }
    assert_eq!(fitted.restriction.cq, None, "still one C_q");
    let moved = r.cq_moved().unwrap();
    assert!(
        moved.contains("of the edges and of the restriction"),
        "{moved}"
    );
}

/// A restriction with its own C_q (its own flow test) stays where it is when the edges'
/// C_q is fitted; `restriction_cq` fits it.
#[test]
fn a_restriction_with_its_own_cq_stays_unless_restriction_cq_is_fitted() {
    // The valve on the bench: edges at C_q 0.64, the restriction at 0.7.
    let mut start = presets::default_design();
    start.restriction.cq = Some(0.7);
    let mut truth = start.clone();
    truth.flow.cq = 0.64;
    let r = fit(
        &start,
        &bench_curves(&truth),
        &[FitParam::Cq],
        &LmOptions::default(),
        &BenchAccuracy::default(),
        &Progress::default(),
    )
    .unwrap();
    let fitted = &r.design;
    assert!((fitted.flow.cq - 0.64).abs() < 1e-4, "{}", fitted.flow.cq);
    assert_eq!(fitted.restriction.cq, Some(0.7), "the restriction is held");
    assert_eq!(restriction_flow(fitted), restriction_flow(&start));
    assert!(r.cq_moved().unwrap().contains("keeps its own C_q 0.7"));
    // The restriction itself at 0.66: fitted on its own, beside the edges'.
    truth.restriction.cq = Some(0.66);
    let r = fit(
        &start,
        &bench_curves(&truth),
        &[FitParam::Cq, FitParam::RestrictionCq],
        &LmOptions::default(),
        &BenchAccuracy::default(),
        &Progress::default(),
    )
    .unwrap();
    let fitted = &r.design;
    assert!(
        (fitted.flow.cq - 0.64).abs() < 1e-3,
        "edges {}",
        fitted.flow.cq
    );
    let own = fitted.restriction.cq.unwrap();
    assert!((own - 0.66).abs() < 1e-3, "restriction {own}");
}

/// The bench's accuracy in the fit's ±1σ (SPEC §16), against closed forms: a perfect bench
/// adds nothing; a displacement error alone (a shift δ of every opening) moves each
/// fitted overlap by δ (one side's dead zone grows, the other's shrinks), so each
/// overlap's bench part is the displacement's standard uncertainty, 5 µm/√3.
#[test]
fn the_bench_accuracy_carries_into_the_fit_uncertainty() {
    let mut truth = presets::default_design();
    truth.edges.overlap_um = [12.0, 27.0, 15.0, 22.0];
    let measured = synthetic(&truth, 0.003, 42);
    let start = presets::default_design();
    let go = |accuracy: &BenchAccuracy| {
        fit(
            &start,
            &measured,
            &params(),
            &LmOptions::default(),
            accuracy,
            &Progress::default(),
        )
        .unwrap()
    };
    let exact = go(&BenchAccuracy::EXACT);
    for v in &exact.values {
        assert_eq!(v.std_error_bench, 0.0, "{v:?}");
        assert_eq!(v.std_error, v.std_error_fit);
    }
    let displacement = go(&BenchAccuracy {
        displacement_um: 5.0,
        ..BenchAccuracy::EXACT
    });
    let want = 5.0 / 3f64.sqrt();
    for v in &displacement.values[1..] {
        assert!(
            (v.std_error_bench - want).abs() < 0.1 * want,
            "{}: {} vs {want}",
            v.param.key(),
            v.std_error_bench
        );
    }
}

/// Eq 49 (SPEC §18): calibrated once on a metrology, the four relations recover a valve
/// ground to other, unequal overlaps — the four sums, the opposite-chamber differences
/// (which flank to grind) and, with one edge's metrology, each overlap alone — within the
/// method's error on sharp edges (the within-chamber sums' 3 µm above).
#[test]
fn eq_49_recovers_planted_overlaps_from_model_made_pressure_gains() {
    let fitted = |u: [f64; 4]| {
        let mut d = presets::default_design();
        d.backup = None;
        d.edges.overlap_um = u;
        d.edges.radius_um = [0.0; 4];
        let (x, p1, p2) = pressure_curve(&d);
        let f = fit_asymptotes(&x, &p1, &p2, d.supply.supply_bar * 1e5, 0.0).unwrap();
        assert!(f.trusted(), "{u:?}: quality {}", f.quality_pct);
        f
    };
    let m = |u: [f64; 4]| u.map(|v| v * 1e-6);
    let metrology = [40.0, 34.0, 30.0, 44.0];
    let cal = Calibration::from_metrology(&fitted(metrology), m(metrology));
    // Ground unevenly since: b now 9 µm above d, a 4 µm below c.
    let planted = [18.0, 27.0, 22.0, 18.0];
    let f = fitted(planted);
    let x = cal.cross_estimate(&f, Some((1, 27e-6))).unwrap();
    let [a, b, c, d] = planted;
    for (got, want, what) in [
        (x.sums_m[0], a + b, "a+b"),
        (x.sums_m[1], c + d, "c+d"),
        (x.sums_m[2], a + d, "a+d"),
        (x.sums_m[3], b + c, "b+c"),
        (x.b_minus_d_m, b - d, "b−d"),
        (x.a_minus_c_m, a - c, "a−c"),
    ] {
        assert!(
            (got * 1e6 - want).abs() < 3.0,
            "{what}: {} µm vs {want}",
            got * 1e6
        );
    }
    // The differences point to the flank to grind: b (not d) to reach equal targets,
    // c (not a).
    assert_eq!(x.flank_to_grind(0, [15e-6; 4]), Some(1));
    assert_eq!(x.flank_to_grind(1, [15e-6; 4]), Some(2));
    let each = x.individual_m.unwrap();
    for (k, (got, want)) in each.iter().zip(planted).enumerate() {
        assert!(
            (got * 1e6 - want).abs() < 3.0,
            "edge {k}: {} µm vs {want}",
            got * 1e6
        );
    }
    // The four sums have rank 3: the two pairs add to the same total.
    let s = x.sums_m;
    assert!(((s[0] + s[1]) - (s[2] + s[3])).abs() < 1e-12);
    // Without the cross offsets (a calibration typed as two values) there is no estimate.
    let two = Calibration {
        offset_ad_m: None,
        offset_bc_m: None,
        ..cal
    };
    assert!(two.cross_estimate(&f, None).is_none());
}

#[test]
fn an_edge_that_does_not_exist_is_refused_by_name_not_a_panic() {
    let design = presets::default_design();
    let measured = synthetic(&design, 0.0, 1);
    for (p, what) in [
        (FitParam::Overlap(4), "overlap"),
        (FitParam::Radius(9), "radius"),
    ] {
        let e = fit(
            &design,
            &measured,
            &[FitParam::Cq, p],
            &LmOptions::default(),
            &BenchAccuracy::default(),
            &Progress::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(what) && e.contains("edges 0…3"), "{e}");
    }
}
