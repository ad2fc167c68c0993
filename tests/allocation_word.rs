//! The allocation keeps its word (SPEC §16): `allocate` answers *met* only when its
//! answer, re-checked on an independent seed, holds the target; an independent
//! 20 000-sample `montecarlo --tolerances` of a met answer then reaches the target within
//! 1 point. A target the answer reaches only on the samples it was chosen on is *not
//! met*, with the figures. The designs here are new to the allocation's tests (the
//! earlier ones use the default design with 6 µm overlaps): the a = 0.8 mm valve with
//! 5 µm overlaps and a 7 µm clearance, and the a = 0.6 mm valve with 4 µm overlaps (both
//! pass every item at their nominal).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::{Command, Output};

use valve_designer::analysis::explore::allocate::{HALF_WIDTH, MAX_ROUNDS};
use valve_designer::design::{Design, EdgeIndex, Param, presets};
use valve_designer::numerics::stats::{wilson_half_width_95, wilson_samples_for_half_width_95};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn with_overlaps(mut d: Design, overlap_um: f64) -> Design {
    for e in EdgeIndex::ALL {
        Param::Overlap(e).set(&mut d, overlap_um);
    }
    d
}

/// The a = 0.8 mm valve with 5 µm overlaps and a 7 µm diametral clearance.
fn five_um() -> Design {
    let mut d = with_overlaps(presets::default_design(), 5.0);
    Param::ClearanceUm.set(&mut d, 7.0);
    d
}

/// The a = 0.6 mm valve (S_max kept) with 4 µm overlaps.
fn a06_four_um() -> Design {
    with_overlaps(presets::load("trapezoid-a0.6").unwrap(), 4.0)
}

/// `allocate` on `design` for `target` %: its JSON and text (two runs, same seeds).
fn allocate(dir: &Path, design: &Design, target: &str, extra: &[&str]) -> serde_json::Value {
    let file = dir.join("design.toml");
    std::fs::write(&file, design.to_toml_string()).unwrap();
    let out = dir.join("allocated.toml");
    let mut args = vec![
        "allocate",
        "--design",
        file.to_str().unwrap(),
        "--target-yield-pct",
        target,
        "--out",
        out.to_str().unwrap(),
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The overall pass rate (%) of `montecarlo --tolerances` of the allocated file.
fn independent_rate(dir: &Path, samples: &str, seed: &str) -> f64 {
    let o = run(&[
        "montecarlo",
        "--design",
        dir.join("design.toml").to_str().unwrap(),
        "--tolerances",
        dir.join("allocated.toml").to_str().unwrap(),
        "--samples",
        samples,
        "--seed",
        seed,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout)
        .split("overall pass rate ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .unwrap()
        .parse()
        .unwrap()
}

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v:#}"))
}

/// The re-check's size is the 1-point Wilson n at the answer's own yield (at least the
/// samples), its bound is at most its yield, and the rounds are within their limit.
fn check_figures(v: &serde_json::Value, samples: usize) {
    let internal = f(v, "internal_yield_pct") / 100.0;
    let n = usize::try_from(v["recheck_samples"].as_u64().unwrap()).unwrap();
    let n1 = wilson_samples_for_half_width_95(internal, HALF_WIDTH);
    assert_eq!(n, n1.max(samples), "{v:#}");
    assert!(wilson_half_width_95(internal, n as f64) <= HALF_WIDTH);
    assert!(
        f(v, "recheck_lower_pct") < f(v, "recheck_yield_pct"),
        "{v:#}"
    );
    let rounds = usize::try_from(v["rounds"].as_u64().unwrap()).unwrap();
    assert!((1..=MAX_ROUNDS).contains(&rounds), "{rounds}");
    // Today's keys stay, equal to the new ones.
    assert_eq!(v["yield_pct"], v["recheck_yield_pct"]);
    assert_eq!(v["yield_lower_pct"], v["recheck_lower_pct"]);
    assert_eq!(v["crn_yield_pct"], v["internal_yield_pct"]);
    // The internal target starts at the target and is only ever raised.
    assert!(f(v, "internal_target_pct") >= f(v, "target_yield_pct"));
    for p in v["curve"].as_array().unwrap() {
        if p["feasible"] == true {
            assert!(
                usize::try_from(p["recheck_samples"].as_u64().unwrap()).unwrap() >= samples,
                "{p}"
            );
            let met = p["recheck_lower_pct"].as_f64().unwrap() >= f(p, "target_yield_pct");
            assert_eq!(p["met"], met, "{p}");
        } else {
            assert_eq!(p["met"], false, "{p}");
            assert!(p["recheck_yield_pct"].is_null(), "{p}");
        }
    }
}

/// Met: the re-check's lower bound holds 90 %, and an independent 20 000-sample Monte
/// Carlo of the answer gives at least 89 % (the target within 1 point) — and not much
/// more (a raised internal target pays for the shortfall only).
#[test]
fn a_met_allocation_holds_on_an_independent_monte_carlo() {
    let dir = tempfile::tempdir().unwrap();
    let v = allocate(
        dir.path(),
        &five_um(),
        "90",
        &["--samples", "1000", "--seed", "5"],
    );
    assert_eq!(v["feasible"], true, "{v:#}");
    assert_eq!(v["met"], true, "{v:#}");
    check_figures(&v, 1000);
    assert!(f(&v, "recheck_lower_pct") >= 90.0, "{v:#}");
    let rate = independent_rate(dir.path(), "20000", "424243");
    assert!(
        rate >= 89.0,
        "met, but {rate} % on 20 000 independent samples"
    );
    assert!(rate <= 95.0, "{rate} %: far above the target");
}

/// Not met: a target the search reaches on its own samples only. On 400 samples the
/// tightest tolerances of the a = 0.6 mm, 4 µm valve pass a share Y of them (a probe
/// for 99.9 %, not feasible, gives Y); a target ¼ point under Y is feasible there, but
/// its re-check (the 1-point Wilson size, ≈ 900 draws) has a lower bound about 0.8 point
/// under its yield, and the raised internal target is past Y: after its rounds the answer
/// is NOT MET, with the figures, in the JSON, the text and the file's comment.
#[test]
fn a_target_reached_only_on_its_own_samples_is_not_met_with_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let design = a06_four_um();
    let seeds = ["--samples", "400", "--seed", "3"];
    let probe = allocate(dir.path(), &design, "99.9", &seeds);
    assert_eq!(probe["feasible"], false, "{probe:#}");
    assert_eq!(probe["met"], false, "{probe:#}");
    let best = f(&probe, "crn_yield_pct");
    let target = format!("{:.2}", best - 0.25);
    let v = allocate(dir.path(), &design, &target, &seeds);
    assert_eq!(v["feasible"], true, "{v:#}");
    assert_eq!(v["met"], false, "{v:#}");
    check_figures(&v, 400);
    let target: f64 = target.parse().unwrap();
    assert!(f(&v, "recheck_lower_pct") < target, "{v:#}");
    // A raised round searched past what the common random numbers can reach, or the
    // rounds ran out.
    let rounds = usize::try_from(v["rounds"].as_u64().unwrap()).unwrap();
    assert!(
        rounds == MAX_ROUNDS || f(&v, "internal_target_pct") <= best,
        "{v:#}"
    );
    let reason = v["reason"].as_str().unwrap();
    assert!(reason.starts_with("not met: after "), "{reason}");
    assert!(
        reason.contains(&format!("{:.2} %", f(&v, "recheck_lower_pct"))),
        "{reason}"
    );
    let comment = std::fs::read_to_string(dir.path().join("allocated.toml")).unwrap();
    assert!(comment.contains("NOT MET"), "{comment}");
    // The text says the same.
    let target_text = format!("{target:.2}");
    let file = dir.path().join("design.toml");
    let again = dir.path().join("again.toml");
    let mut args = vec![
        "allocate",
        "--design",
        file.to_str().unwrap(),
        "--target-yield-pct",
        &target_text,
        "--out",
        again.to_str().unwrap(),
    ];
    args.extend_from_slice(&seeds);
    let o = run(&args);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains(": NOT MET"), "{text}");
    assert!(text.contains("re-checked on an independent seed"), "{text}");
}
