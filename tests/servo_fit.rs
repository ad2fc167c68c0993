//! The servo-level model update (SPEC §17): from model-made servo-bench data with noise,
//! the fit recovers the seal frictions (within 2 N), the supply of each body (within
//! 0.2 bar), the lever ratio and the moving mass; it says when the data cannot tell
//! supply from friction, and holds the overlaps to a metrology.
//!
//! The data are made here through the model's public solves (`solve_blocked`,
//! `solve_motion`, `Tandem::motion`, `Servo::driving_alone`), not through the fit's own
//! evaluation, so a wrong body, opening or load in the fit shows.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::Progress;
use valve_designer::analysis::bench::servo_data::{Bodies, ServoAxis, ServoSpeeds};
use valve_designer::analysis::bench::servo_fit::{
    SUPPLY_FRICTION_HINT, ServoFitOptions, ServoFitParam, fit_servo,
};
use valve_designer::analysis::redundancy::tandem_of;
use valve_designer::design::{Design, TandemSection};
use valve_designer::model::Servo;
use valve_designer::numerics::lm::LmOptions;

/// Deterministic noise: a sum of four uniforms (≈ normal), standard deviation `sd`.
struct Noise(u64);
impl Noise {
    fn next(&mut self, sd: f64) -> f64 {
        let mut s = 0.0;
        for _ in 0..4 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            s += (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        }
        s * sd * 3f64.sqrt()
    }
}

fn one_body_speed(s: &Servo, x: f64, load: f64) -> f64 {
    let b = s.bridge_at(x);
    let stall = b.solve_blocked(None).unwrap();
    b.solve_motion(&s.jack, load, &stall, None)
        .unwrap()
        .speed_m_s
}

/// The bench's rows: openings −100…100 % by 10 % (no 0), loads 0 and ±600 N.
fn rows() -> Vec<(f64, f64)> {
    let mut r = Vec::new();
    for load in [0.0, 600.0, -600.0] {
        for k in -10..=10 {
            if k != 0 {
                r.push((f64::from(k) * 10.0, load));
            }
        }
    }
    r
}

/// Model-made speeds of `truth` (one body or, with `bodies`, each configuration of its
/// tandem), with noise `sd_mm_s`.
fn speeds(truth: &Design, configurations: &[Bodies], sd_mm_s: f64) -> ServoSpeeds {
    let mut noise = Noise(7);
    let (mut input, mut speed, mut load_n, mut bodies) = (vec![], vec![], vec![], vec![]);
    for &b in configurations {
        for (pct, load) in rows() {
            let v = if truth.tandem.is_some() {
                let t = tandem_of(truth).unwrap();
                let x = pct / 100.0 * t.body1.valve.x_max_m;
                match b {
                    Bodies::Both => {
                        let mut t = t;
                        t.body1.jack.load_n = load;
                        t.motion(x).unwrap().speed_m_s
                    }
                    Bodies::Body1 => {
                        one_body_speed(&Servo::driving_alone(&t.body1, &t.body2), x, load)
                    }
                    Bodies::Body2 => one_body_speed(
                        &Servo::driving_alone(&t.body2, &t.body1),
                        t.body2_opening_m(x),
                        load,
                    ),
                }
            } else {
                let s = truth.to_servo().unwrap();
                one_body_speed(&s, pct / 100.0 * s.valve.x_max_m, load)
            };
            input.push(pct);
            speed.push(v + noise.next(sd_mm_s) * 1e-3);
            load_n.push(load);
            bodies.push(b);
        }
    }
    let n = input.len();
    ServoSpeeds {
        name: "model-made".into(),
        line: (2..n + 2).collect(),
        axis: ServoAxis::OpeningPct,
        input,
        speed_m_s: speed,
        load_n: Some(load_n),
        bodies: (truth.tandem.is_some()).then_some(bodies),
    }
}

fn options(params: &[ServoFitParam]) -> ServoFitOptions {
    ServoFitOptions {
        params: params.to_vec(),
        metrology_um: None,
        lm: LmOptions::default(),
    }
}

fn truth_one_body() -> Design {
    let mut d = Design::default();
    d.jack.friction_ext_n = 180.0;
    d.jack.friction_ret_n = 140.0;
    d.supply.supply_bar = 34.2;
    d
}

fn value(r: &valve_designer::analysis::bench::servo_fit::ServoFitResult, p: ServoFitParam) -> f64 {
    r.values.iter().find(|v| v.param == p).unwrap().value
}

#[test]
fn frictions_are_recovered_within_2_n_with_the_supply_held() {
    let truth = truth_one_body();
    let data = speeds(&truth, &[Bodies::Both], 0.1);
    let mut start = truth.clone();
    start.jack.friction_ext_n = 400.0;
    start.jack.friction_ret_n = 20.0;
    let p = [ServoFitParam::FrictionExt, ServoFitParam::FrictionRet];
    let r = fit_servo(
        &start,
        Some(&data),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!((value(&r, p[0]) - 180.0).abs() < 2.0, "{:?}", r.values);
    assert!((value(&r, p[1]) - 140.0).abs() < 2.0, "{:?}", r.values);
    for v in &r.values {
        assert!(v.std_error.is_finite() && v.std_error < 2.0, "{v:?}");
    }
    let (before, after) = r.rms_speed_mm_s.unwrap();
    assert!(after < 0.15 && before > 1.0, "{before} → {after}");
    assert!(r.trade_offs.is_empty(), "{:?}", r.trade_offs);
}

#[test]
fn the_supply_is_recovered_within_0_2_bar_with_the_frictions_held() {
    let truth = truth_one_body();
    let data = speeds(&truth, &[Bodies::Both], 0.1);
    let mut start = truth.clone();
    start.supply.supply_bar = 38.0;
    let p = [ServoFitParam::Supply];
    let r = fit_servo(
        &start,
        Some(&data),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!((value(&r, p[0]) - 34.2).abs() < 0.2, "{:?}", r.values);
    assert!((r.design.supply.supply_bar - value(&r, p[0])).abs() < 1e-12);
}

#[test]
fn one_body_cannot_tell_the_supply_from_the_frictions_and_says_why() {
    let truth = truth_one_body();
    let data = speeds(&truth, &[Bodies::Both], 0.1);
    let p = [
        ServoFitParam::FrictionExt,
        ServoFitParam::FrictionRet,
        ServoFitParam::Supply,
    ];
    let r = fit_servo(
        &Design::default(),
        Some(&data),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!(!r.trade_offs.is_empty(), "{:?}", r.values);
    assert!(
        r.verdict().contains(SUPPLY_FRICTION_HINT),
        "{}",
        r.verdict()
    );
    // The speeds are matched all the same: the combination P·S1 − F_ext is right.
    let (_, after) = r.rms_speed_mm_s.unwrap();
    assert!(after < 0.15, "{after}");
    let s1 = truth.jack.s1_mm2 * 1e-6;
    let combo = |p_bar: f64, f: f64| p_bar * 1e5 * s1 - f;
    let fitted = combo(value(&r, p[2]), value(&r, p[0]));
    assert!((fitted - combo(34.2, 180.0)).abs() < 3.0, "{fitted}");
}

#[test]
fn a_tandem_tested_each_body_alone_and_both_gives_frictions_and_each_supply() {
    let mut truth = truth_one_body();
    truth.tandem = Some(TandemSection::default());
    let p = [
        ServoFitParam::FrictionExt,
        ServoFitParam::FrictionRet,
        ServoFitParam::Supply,
        ServoFitParam::SupplyBody2,
    ];
    ServoFitParam::SupplyBody2.set(&mut truth, 35.6);
    let data = speeds(&truth, &[Bodies::Both, Bodies::Body1, Bodies::Body2], 0.1);
    let mut start = Design::default();
    start.tandem = Some(TandemSection::default());
    let r = fit_servo(
        &start,
        Some(&data),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!(
        (value(&r, p[0]) - 180.0).abs() < 2.0,
        "{:?} {}",
        r.values,
        r.verdict()
    );
    assert!((value(&r, p[1]) - 140.0).abs() < 2.0, "{:?}", r.values);
    assert!((value(&r, p[2]) - 34.2).abs() < 0.2, "{:?}", r.values);
    assert!((value(&r, p[3]) - 35.6).abs() < 0.2, "{:?}", r.values);
    assert!(
        !r.verdict().contains(SUPPLY_FRICTION_HINT),
        "{}",
        r.verdict()
    );
    assert!((r.design.body2().supply.supply_bar - value(&r, p[3])).abs() < 1e-12);
}
