//! Tolerance classes, the cost model E18, the tolerance file and the allocation (SPEC §16),
//! through the library and as a user runs them (`allocate`, `montecarlo --tolerances`).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Output};
use std::sync::atomic::{AtomicBool, AtomicUsize};

use valve_designer::analysis::explore::allocate::{AllocateOptions, allocate};
use valve_designer::analysis::explore::montecarlo::{self, Dist, McOptions};
use valve_designer::analysis::explore::tolerances::{CostModel, ToleranceClass, ToleranceSet};
use valve_designer::analysis::spec::Verdict;
use valve_designer::analysis::statics::mixability::SpeedReference;
use valve_designer::design::{Design, EdgeIndex, Param, presets};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// The default design with 6 µm overlaps: its nominal passes every item.
fn six_um() -> Design {
    let mut d = presets::default_design();
    for e in EdgeIndex::ALL {
        Param::Overlap(e).set(&mut d, 6.0);
    }
    d
}

fn reference() -> SpeedReference {
    valve_designer::io::reference::load(
        &valve_designer::io::reference::ReferenceChoice::default(),
        201,
    )
    .unwrap()
}

/// E18 by hand over the shipped set: 4 overlaps 10/5, 4 radii 5/1.5 (uniform 0…3: half-width
/// 1.5), the clearance 8/1, the restriction 0.04/0.01; C_q, λ_t and the temperature are
/// uncertainties and cost nothing.
#[test]
fn the_cost_of_a_set_is_the_sum_of_the_model() {
    let set = ToleranceSet::default();
    let by_hand = 4.0 * 10.0 / 5.0 + 4.0 * 5.0 / 1.5 + 8.0 / 1.0 + 0.04 / 0.01;
    assert!((set.cost() - by_hand).abs() < 1e-12, "{}", set.cost());
    let classes: Vec<(Param, ToleranceClass)> = set
        .entries
        .iter()
        .map(|e| (e.tolerance.param, e.class))
        .collect();
    for (p, c) in classes {
        let uncertainty = matches!(p, Param::Cq | Param::LambdaT | Param::TemperatureC);
        assert_eq!(c == ToleranceClass::Uncertainty, uncertainty, "{p}");
    }
    // A fixed cost A adds once per tolerance, and moving a parameter to the uncertainties
    // takes its cost out.
    let mut moved = set.clone();
    moved.entries[0].cost = Some(CostModel {
        a: 3.0,
        ..moved.entries[0].cost.unwrap()
    });
    assert!((moved.cost() - by_hand - 3.0).abs() < 1e-12);
    moved.entries[0].class = ToleranceClass::Uncertainty;
    assert!((moved.cost() - (by_hand - 2.0)).abs() < 1e-12);
}

/// A distribution scaled to half-width t draws its baseline's numbers times t/t₀: the
/// common random numbers of the allocation.
#[test]
fn a_scaled_distribution_draws_the_same_numbers_scaled() {
    let set = ToleranceSet::default();
    let base = set.tolerances();
    let half: Vec<montecarlo::Tolerance> = base
        .iter()
        .map(|t| montecarlo::Tolerance {
            param: t.param,
            dist: t.dist.with_half_width(0.5 * t.dist.half_width()),
        })
        .collect();
    for k in [0, 1, 17, 999] {
        let a = montecarlo::draw_deviations(5, k, &base);
        let b = montecarlo::draw_deviations(5, k, &half);
        for (x, y) in a.iter().zip(&b) {
            assert!((0.5 * x - y).abs() <= 1e-15 * x.abs().max(1.0), "{x} {y}");
        }
    }
    assert_eq!(Dist::Normal { sd: 2.0 }.half_width(), 6.0);
    assert_eq!(
        Dist::TruncatedNormal {
            sd: 2.0,
            limit: 5.0
        }
        .half_width(),
        5.0
    );
    assert_eq!(Dist::Uniform { lo: 0.0, hi: 3.0 }.half_width(), 1.5);
}

/// At fixed draws, every tolerance → 0 gives every sample the nominal design's verdict:
/// 100 % for a passing nominal (6 µm overlaps), 0 % for a failing one (the default
/// design fails its dead stroke and small-amplitude items).
#[test]
fn tolerances_to_zero_give_every_sample_the_nominal_verdict() {
    let reference = reference();
    let tiny: Vec<montecarlo::Tolerance> = ToleranceSet::default()
        .tolerances()
        .into_iter()
        .map(|t| montecarlo::Tolerance {
            param: t.param,
            dist: t.dist.with_half_width(1e-9 * t.dist.half_width()),
        })
        .collect();
    for (design, expected) in [(six_um(), 100.0), (presets::default_design(), 0.0)] {
        let options = McOptions {
            samples: 24,
            tolerances: tiny.clone(),
            ..McOptions::default()
        };
        let prepared = montecarlo::prepare(&design, &reference, &options).unwrap();
        let r = montecarlo::monte_carlo(
            &design,
            &reference,
            &options,
            &AtomicBool::new(false),
            &AtomicUsize::new(0),
        )
        .unwrap();
        assert_eq!(r.overall_pass_rate(), expected);
        for s in &r.samples {
            let nominal: Vec<Verdict> = prepared.nominal_sheet.iter().map(|i| i.verdict).collect();
            assert_eq!(s.verdicts, nominal);
        }
    }
}

#[test]
fn a_tolerance_file_reads_back_to_the_same_set_and_names_what_is_wrong() {
    let mut set = ToleranceSet::default();
    set.entries[2].class = ToleranceClass::Uncertainty;
    set.entries[9].cost = Some(CostModel {
        a: 1.5,
        b: 0.5,
        t_min: 0.25,
        t_max: 4.0,
    });
    let text = valve_designer::export::tolerances::to_toml(&set, "a test");
    let back = valve_designer::io::tolerances::from_toml(&text).unwrap();
    assert_eq!(back, set);

    let bad = |text: &str, needle: &str| {
        let e = valve_designer::io::tolerances::from_toml(text)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{e}");
    };
    bad(
        "[tolerances]\n\"edges.nope\" = \"normal:1\"\n",
        "edges.nope: not a numeric design parameter",
    );
    bad(
        "[tolerances]\n\"flow.cq\" = \"normal:-1\"\n",
        "[tolerances] flow.cq = 'normal:-1'",
    );
    bad(
        "[tolerances]\n\"edges.overlap_um[0]\" = \"normal:1\"\n[cost.\"edges.overlap_um[0]\"]\nt_min = 5.0\nt_max = 2.0\n",
        "[cost.\"edges.overlap_um[0]\"] t_max = 2: must be ≥ t_min = 5",
    );
    bad(
        "[tolerances]\n\"flow.cq\" = \"normal:0.01\"\n[cost.\"flow.cq\"]\nclass = \"manufacturing\"\n",
        "[cost.\"flow.cq\"]: a manufacturing tolerance needs its cost",
    );
    bad(
        "[tolerances]\n\"flow.cq\" = \"normal:0.01\"\n[cost.\"flow.cq\"]\nclass = \"manufacturing\"\nb = 0.1\n",
        "[cost.\"flow.cq\"] t_min: missing",
    );
    bad(
        "[tolerances]\n\"flow.cq\" = \"normal:0.01\"\n[cost.\"flow.cq\"]\nclass = \"cheap\"\n",
        "class = \"cheap\": must be \"manufacturing\" or \"uncertainty\"",
    );
    bad(
        "[tolerances]\n\"flow.cq\" = \"normal:0.01\"\n[cost.\"jack.s1_mm2\"]\nb = 1.0\n",
        "jack.s1_mm2 has no tolerance in [tolerances]",
    );
    // A parameter moved to the manufacturing class with its own cost is allocatable.
    let moved = valve_designer::io::tolerances::from_toml(
        "[tolerances]\n\"flow.cq\" = \"normal:0.01\"\n[cost.\"flow.cq\"]\nclass = \"manufacturing\"\nb = 0.1\nt_min = 0.01\nt_max = 0.1\n",
    )
    .unwrap();
    assert!((moved.cost() - 0.1 / 0.03).abs() < 1e-12);
}

/// The shipped set written to a file gives the same Monte Carlo as no file (the file's
/// order is the draws' order).
#[test]
fn montecarlo_with_the_shipped_set_as_a_file_is_the_default_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("shipped.toml");
    std::fs::write(
        &file,
        valve_designer::export::tolerances::to_toml(&ToleranceSet::default(), "shipped"),
    )
    .unwrap();
    let args = ["montecarlo", "--samples", "30", "--statics-only"];
    let plain = run(&args);
    let mut with_file = args.to_vec();
    with_file.extend(["--tolerances", file.to_str().unwrap()]);
    let filed = run(&with_file);
    assert!(
        filed.status.success(),
        "{}",
        String::from_utf8_lossy(&filed.stderr)
    );
    assert_eq!(stdout(&plain), stdout(&filed));
    let o = run(&["montecarlo", "--tolerances", "/nonexistent/t.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/t.toml"));
}

/// The done-when of the allocation: on the 6 µm design, a 90 % target is met; the
/// allocated file re-run by `montecarlo --tolerances` on an independent seed with 20 000
/// samples gives 90 % within 1 point below.
#[test]
fn allocated_tolerances_reach_the_target_on_an_independent_seed() {
    let v = allocate_and_rerun(&[]);
    // Plain sampling: every sample of the re-check weighs 1 (its 1-point Wilson size,
    // above the 2 000 searched on at 90 %).
    assert_eq!(
        v["effective_sample_size"].as_f64().unwrap(),
        v["recheck_samples"].as_f64().unwrap(),
        "plain sampling: every sample weighs 1"
    );
    assert!(v["recheck_samples"].as_u64().unwrap() > 2000, "{v:#}");
}

/// The same with importance sampling (tolerances 1.6 times wider for half the samples,
/// weighted): a wrong weight biases the yield, and the plain re-run on another seed would
/// miss the target. The effective sample size is reported, below the samples.
#[test]
fn importance_sampled_allocation_reaches_the_target_on_an_independent_seed() {
    let v = allocate_and_rerun(&["--importance-widening", "1.6"]);
    let ess = v["effective_sample_size"].as_f64().unwrap();
    assert!(ess > 500.0 && ess.is_finite(), "{ess}");
    assert_eq!(v["importance"]["widening"], 1.6);
    let o = run(&[
        "allocate",
        "--importance-widening",
        "0.5",
        "--samples",
        "10",
        "--out",
        "/nonexistent/never.toml",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("importance widening = 0.5: must be in 1…5"),
        "{e}"
    );
}

/// Allocates for 90 % on the 6 µm design (`extra` arguments to `allocate`), re-runs the
/// file by `montecarlo --tolerances` on another seed with 20 000 samples; the JSON.
fn allocate_and_rerun(extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("six.toml");
    std::fs::write(&design, six_um().to_toml_string()).unwrap();
    let out = dir.path().join("allocated.toml");
    let o = run(&[
        "allocate",
        "--design",
        design.to_str().unwrap(),
        "--target-yield-pct",
        "90",
        "--out",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]
    .iter()
    .chain(extra)
    .copied()
    .collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["feasible"], true, "{v:#}");
    for key in [
        "target_yield_pct",
        "yield_pct",
        "yield_lower_pct",
        "cost",
        "baseline",
        "tolerances",
        "binding_items",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert!(v["yield_lower_pct"].as_f64().unwrap() < v["yield_pct"].as_f64().unwrap());
    assert!(
        v["binding_items"]
            .as_array()
            .unwrap()
            .iter()
            .any(|i| i == "small_amplitude")
    );
    let o = run(&[
        "montecarlo",
        "--design",
        design.to_str().unwrap(),
        "--tolerances",
        out.to_str().unwrap(),
        "--samples",
        "20000",
        "--seed",
        "424242",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let rate: f64 = text
        .split("overall pass rate ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    // Met means the re-check's lower bound holds the target: an independent run of the
    // answer is then at the target within 1 point (and not far above it).
    assert_eq!(v["met"], true, "{v:#}");
    assert!(v["recheck_lower_pct"].as_f64().unwrap() >= 90.0, "{v:#}");
    assert!((89.0..=95.0).contains(&rate), "{rate} %");
    v
}

/// Starting above the target, the allocation opens tolerances and costs less; a target
/// the uncertainties forbid, and a design whose nominal fails, say why.
#[test]
fn allocation_saves_when_it_can_and_says_why_when_it_cannot() {
    let reference = reference();
    let options = |target: f64| AllocateOptions {
        target_yield_pct: target,
        mc: McOptions {
            samples: 400,
            ..McOptions::default()
        },
        check_seed: 99,
        set: ToleranceSet::default(),
        curve_targets_pct: vec![],
        importance: valve_designer::analysis::explore::allocate::Importance::OFF,
    };
    let go = |design: &Design, target: f64| {
        allocate(
            design,
            &reference,
            &options(target),
            &AtomicBool::new(false),
            &AtomicUsize::new(0),
        )
        .unwrap()
    };
    let six = six_um();
    let cheap = go(&six, 50.0);
    assert!(
        cheap.baseline_yield_pct > 50.0,
        "{}",
        cheap.baseline_yield_pct
    );
    assert!(cheap.feasible);
    assert!(
        cheap.cost < cheap.baseline_cost,
        "{} ≥ {}",
        cheap.cost,
        cheap.baseline_cost
    );
    assert!(cheap.crn_yield_pct >= 50.0);
    // The allocated set is the answer's: its cost is the reported one.
    assert!((cheap.set.cost() - cheap.cost).abs() < 1e-9 * cheap.cost);

    let tight = go(&six, 99.5);
    assert!(!tight.feasible);
    let why = tight.reason.unwrap();
    assert!(why.contains("the best reachable"), "{why}");
    assert!(why.contains("small-amplitude"), "{why}");

    let failing = go(&presets::default_design(), 90.0);
    assert!(!failing.feasible);
    let why = failing.reason.unwrap();
    assert!(why.contains("the nominal design itself fails"), "{why}");
    assert!(why.contains("small-amplitude"), "{why}");
    assert_eq!(failing.yield_pct, 0.0);
}

/// `report --allocate` runs the allocation of the one workflow and reports it: JSON
/// `allocation` with `allocate`'s keys, and the text's closing section; without the flag
/// the report has none.
#[test]
fn report_carries_the_allocation_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("six.toml");
    std::fs::write(&design, six_um().to_toml_string()).unwrap();
    let d = design.to_str().unwrap();
    let args = [
        "report",
        "--design",
        d,
        "--allocate",
        "--samples",
        "200",
        "--target-yield-pct",
        "80",
    ];
    let o = run(&[&args[..], &["--format", "json"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let a = &v["allocation"];
    assert_eq!(a["target_yield_pct"], 80.0, "{a:#}");
    assert_eq!(a["samples"], 200);
    assert_eq!(a["feasible"], true, "{a:#}");
    let yield_pct = a["crn_yield_pct"].as_f64().unwrap();
    assert!(yield_pct >= 80.0, "{yield_pct}");
    assert!(a["tolerances"]["edges.overlap_um[0]"].is_string(), "{a:#}");
    let o = run(&args);
    let text = stdout(&o);
    assert!(
        text.contains("Tolerance allocation for a 80 % yield") && text.contains("cost–yield curve"),
        "{text}"
    );
    let o = run(&["report", "--design", d, "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v.get("allocation").is_none());
    // The allocation's arguments without --allocate are refused, not ignored.
    let o = run(&["report", "--design", d, "--samples", "10"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--samples: the allocation's arguments apply with --allocate only"),
        "{e}"
    );
}
