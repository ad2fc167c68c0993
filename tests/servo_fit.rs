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
    // Body 2's valve 15 µm ahead (δ): body 2's rows are at its own opening X + δ.
    truth.tandem = Some(TandemSection {
        desync_um: 15.0,
        ..TandemSection::default()
    });
    let p = [
        ServoFitParam::FrictionExt,
        ServoFitParam::FrictionRet,
        ServoFitParam::Supply,
        ServoFitParam::SupplyBody2,
    ];
    ServoFitParam::SupplyBody2.set(&mut truth, 35.6);
    let data = speeds(&truth, &[Bodies::Both, Bodies::Body1, Bodies::Body2], 0.1);
    let start = Design {
        tandem: truth.tandem.clone(),
        ..Design::default()
    };
    let mut start = start;
    ServoFitParam::SupplyBody2.set(&mut start, 35.0);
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

#[test]
fn the_lever_ratio_is_recovered_from_speeds_against_the_lever() {
    let mut truth = truth_one_body();
    truth.stroke.lever_ratio = 3.3;
    let mut data = speeds(&truth, &[Bodies::Both], 0.1);
    // The same rows, read at the lever: lever = G·X, beyond full opening the spool stops.
    let x_max_mm = truth.stroke.x_max_mm;
    data.axis = ServoAxis::LeverMm;
    data.input = data
        .input
        .iter()
        .map(|pct| pct / 100.0 * x_max_mm * 3.3)
        .collect();
    // Beyond G·x_max the spool stops: the lever at 1.25 × full opening gives full speed.
    for k in 0..data.len() {
        if (data.input[k].abs() - x_max_mm * 3.3).abs() < 1e-9 {
            data.input.push(data.input[k] * 1.25);
            data.speed_m_s.push(data.speed_m_s[k]);
            let load = data.load_at(k);
            data.load_n.as_mut().unwrap().push(load);
            data.line.push(data.line.len() + 2);
        }
    }
    let mut start = truth.clone();
    start.stroke.lever_ratio = 4.0;
    let p = [ServoFitParam::LeverRatio];
    let r = fit_servo(
        &start,
        Some(&data),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!((value(&r, p[0]) - 3.3).abs() < 0.01, "{:?}", r.values);
    // With openings, the lever does not enter: refused, naming why.
    let e = fit_servo(
        &start,
        Some(&speeds(&truth, &[Bodies::Both], 0.1)),
        None,
        &options(&p),
        &Progress::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("lever_ratio: needs lever positions"), "{e}");
}

#[test]
fn the_overlaps_are_held_to_the_metrology_while_the_frictions_are_fitted() {
    let truth = truth_one_body();
    let data = speeds(&truth, &[Bodies::Both], 0.1);
    // The metrology of the true valve: m = u + 2r.
    let m: Vec<f64> = (0..4)
        .map(|i| truth.edges.overlap_um[i] + 2.0 * truth.edges.radius_um[i])
        .collect();
    let mut start = truth.clone();
    start.edges.overlap_um = [40.0; 4];
    start.jack.friction_ext_n = 300.0;
    let mut o = options(&[ServoFitParam::FrictionExt]);
    o.metrology_um = Some(m);
    let r = fit_servo(&start, Some(&data), None, &o, &Progress::default()).unwrap();
    assert_eq!(r.design.edges.overlap_um, truth.edges.overlap_um);
    assert!(
        (value(&r, ServoFitParam::FrictionExt) - 180.0).abs() < 2.0,
        "{:?}",
        r.values
    );
    // Without it, the wrong overlaps pull the friction away.
    let wrong = fit_servo(
        &start,
        Some(&data),
        None,
        &options(&[ServoFitParam::FrictionExt]),
        &Progress::default(),
    )
    .unwrap();
    assert!(
        (value(&wrong, ServoFitParam::FrictionExt) - 180.0).abs() > 2.0,
        "{:?}",
        wrong.values
    );
}

#[test]
fn a_one_body_design_refuses_rows_of_body_2() {
    let truth = truth_one_body();
    let mut data = speeds(&truth, &[Bodies::Both], 0.1);
    let n = data.len();
    let mut b = vec![Bodies::Body1; n];
    b[3] = Bodies::Body2;
    data.bodies = Some(b);
    let e = fit_servo(
        &truth,
        Some(&data),
        None,
        &options(&[ServoFitParam::FrictionExt]),
        &Progress::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("line 5: body = 2 needs a tandem design"), "{e}");
    let e = fit_servo(
        &truth,
        Some(&data),
        None,
        &options(&[ServoFitParam::SupplyBody2]),
        &Progress::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("supply_body2: needs a tandem design"), "{e}");
}

/// A model-made time response of `truth` to `lever` (m) at times `t` (s): the loop left
/// to settle for 0.3 s with the lever held (its rest force moves the rod to where the
/// spool balances it), then driven; the rod from where it settled, with noise `sd_m`.
fn model_made_response(truth: &Design, t: &[f64], lever: &[f64], sd_m: f64) -> Vec<f64> {
    use valve_designer::model::closed_loop::{ClosedLoop, Input, ModelKind};
    let settle = 0.3;
    let input = Input::Samples(
        t.iter()
            .map(|t| t + settle)
            .zip(lever.iter().copied())
            .collect(),
    );
    let model = ClosedLoop::new(
        &truth.to_servo().unwrap(),
        ModelKind::Dynamic,
        truth.dynamics_or_default().to_model(),
    )
    .unwrap();
    let end = settle + t[t.len() - 1];
    let response =
        valve_designer::analysis::dynamics::bode::time_response(&model, &input, end, 1_000_000)
            .unwrap();
    let s = &response.samples;
    let at = |time: f64| {
        let k = s.partition_point(|x| x.t_s <= time).clamp(1, s.len() - 1);
        let (a, b) = (s[k - 1], s[k]);
        a.body_m + (b.body_m - a.body_m) * (time - a.t_s) / (b.t_s - a.t_s).max(1e-15)
    };
    let rest = at(settle);
    // Settled: only the leakage-limited creep is left, under 0.5 µm over the last 50 ms
    // of the hold.
    assert!((at(settle - 0.05) - rest).abs() < 5e-7, "not settled");
    let mut noise = Noise(11);
    t.iter()
        .map(|&time| at(time + settle) - rest + noise.next(sd_m))
        .collect()
}

/// A lever step of 1 mm ramped over 2 ms at 5 ms, sampled at 2 kHz for 60 ms.
fn step_lever() -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..=120).map(|k| f64::from(k) * 5e-4).collect();
    let lever = t
        .iter()
        .map(|t| 1e-3 * ((t - 5e-3) / 2e-3).clamp(0.0, 1.0))
        .collect();
    (t, lever)
}

#[test]
fn the_moving_mass_is_recovered_from_a_time_response() {
    use valve_designer::analysis::bench::servo_data::MeasuredResponse;
    let mut truth = truth_one_body();
    let mut dynamics = truth.dynamics_or_default();
    dynamics.mass_kg = 40.0;
    truth.dynamics = Some(dynamics);
    let (t, lever) = step_lever();
    let rod = model_made_response(&truth, &t, &lever, 1e-6);
    let measured = MeasuredResponse {
        name: "step".into(),
        line: (2..t.len() + 2).collect(),
        t_s: t,
        lever_m: lever,
        rod_m: rod,
    };
    let mut start = truth.clone();
    start.dynamics.as_mut().unwrap().mass_kg = 10.0;
    let p = [ServoFitParam::Mass];
    let r = fit_servo(
        &start,
        None,
        Some(&measured),
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    let m = value(&r, p[0]);
    let sd = r.values[0].std_error;
    assert!(
        (m - 40.0).abs() < 0.5 && (m - 40.0).abs() < 3.0 * sd.max(0.1),
        "{m} ± {sd}: {}",
        r.verdict()
    );
    // Every other parameter true: the residuals are the noise's (1 µm).
    let (before, after) = r.rms_rod_mm.unwrap();
    assert!(
        after < 1.5e-3 && before > 10.0 * after,
        "{before} → {after} mm"
    );
}

fn cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// The shipped examples are model-made from the default design with frictions 180 N /
/// 140 N and a 40 kg moving mass (examples/README.md): the command finds them.
#[test]
fn fit_servo_finds_the_examples_truth_and_writes_the_fitted_design() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fitted.toml");
    let o = cli(&[
        "fit-servo",
        "--measured",
        "examples/servo_bench.csv",
        "--params",
        "friction_ext,friction_ret",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let got = |k: usize| v["values"][k]["value"].as_f64().unwrap();
    assert!(
        (got(0) - 180.0).abs() < 2.0 && (got(1) - 140.0).abs() < 2.0,
        "{v}"
    );
    assert_eq!(v["converged"], true);
    let fitted = valve_designer::io::design::load_file(&out).unwrap();
    assert!((fitted.jack.friction_ext_n - got(0)).abs() < 1e-9);

    let o = cli(&[
        "fit-servo",
        "--measured",
        "examples/servo_bench.csv",
        "--response",
        "examples/servo_step.csv",
        "--params",
        "friction_ext,friction_ret,mass",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mass_line = text.lines().find(|l| l.contains("(mass)")).unwrap();
    let mass: f64 = mass_line
        .split_whitespace()
        .nth(4)
        .unwrap()
        .parse()
        .unwrap();
    assert!((mass - 40.0).abs() < 0.5, "{text}");
    assert!(text.contains("rod position residuals RMS"), "{text}");
}

#[test]
fn fit_servo_refuses_bad_input_with_code_2_naming_it() {
    let bad = |args: &[&str], says: &str| {
        let o = cli(args);
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(says), "{args:?}: {e}");
    };
    let m = [
        "fit-servo",
        "--measured",
        "examples/servo_bench.csv",
        "--params",
    ];
    bad(
        &[&m[..], &["stiction"]].concat(),
        "unknown parameter 'stiction': choose from friction_ext",
    );
    bad(
        &[&m[..], &["lever_ratio"]].concat(),
        "lever_ratio: needs lever positions",
    );
    bad(&[&m[..], &["mass"]].concat(), "mass: needs a time response");
    bad(
        &[&m[..], &["supply_body2"]].concat(),
        "supply_body2: needs a tandem design",
    );
    bad(
        &[&m[..], &["friction_ext", "--metrology-um", "1,2,3"]].concat(),
        "metrology: 3 values given: this design has one body: give 4 values a–d",
    );
    bad(&["fit-servo", "--params", "mass"], "no servo-bench data");
    bad(
        &[
            "fit-servo",
            "--measured",
            "examples/flow_test.csv",
            "--params",
            "friction_ext",
        ],
        "unknown column",
    );
}

#[test]
fn the_response_is_taken_from_where_lever_and_rod_rest() {
    use valve_designer::analysis::bench::servo_data::MeasuredResponse;
    // The shipped step with the transducers' zeros elsewhere: lever +2 mm, rod −5 mm.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/servo_step.csv"
    ))
    .unwrap();
    let r = valve_designer::io::servo_bench::read_response(&text, "step").unwrap();
    let shifted = MeasuredResponse {
        lever_m: r.lever_m.iter().map(|x| x + 2e-3).collect(),
        rod_m: r.rod_m.iter().map(|y| y - 5e-3).collect(),
        ..r.clone()
    };
    let mut start = Design::default();
    start.jack.friction_ext_n = 180.0;
    start.jack.friction_ret_n = 140.0;
    let p = [ServoFitParam::Mass];
    let a = fit_servo(&start, None, Some(&r), &options(&p), &Progress::default()).unwrap();
    let b = fit_servo(
        &start,
        None,
        Some(&shifted),
        &options(&p),
        &Progress::default(),
    )
    .unwrap();
    assert!((value(&a, p[0]) - 40.0).abs() < 0.5, "{:?}", a.values);
    assert!(
        (value(&a, p[0]) - value(&b, p[0])).abs() < 0.01,
        "{:?} {:?}",
        a.values,
        b.values
    );
    let (_, after) = b.rms_rod_mm.unwrap();
    assert!(after < 2e-3, "{after} mm");
}
