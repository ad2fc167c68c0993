//! The grinding campaign (SPEC §16): exact limits (no estimation error and no margin: one
//! test per valve, no scrap; with a margin above the acceptance band, no valve is done),
//! the trends a process engineer expects (a larger σ_e costs tests; no margin under a
//! large σ_e scraps), common random numbers over the sweep, and the command (with the
//! bench's accuracy in σ_e; a perfect bench and method need one test per valve).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::bench::campaign::{CampaignOptions, MAX_TESTS, grinding_campaign};

fn run(estimate_sd_um: f64, margin_um: f64) -> valve_designer::analysis::bench::campaign::Campaign {
    grinding_campaign(&CampaignOptions {
        estimate_sd_um,
        margin_um,
        valves: 2000,
        ..CampaignOptions::default()
    })
    .unwrap()
}

#[test]
fn an_exact_method_without_margin_needs_one_test_per_valve_and_scraps_none() {
    let c = run(0.0, 0.0);
    assert_eq!(c.at_margin.tests_per_valve_mean, 1.0);
    assert_eq!(c.at_margin.tests_per_valve_p95, 1.0);
    assert_eq!(c.at_margin.scrap_pct, 0.0);
    // And an exact method with any margin inside the band: one grinding leaves every
    // flank at target + m, inside target ± tol.
    assert_eq!(run(0.0, 2.5).at_margin.tests_per_valve_mean, 1.0);
}

#[test]
fn a_larger_estimation_error_needs_more_tests_and_without_margin_scraps_more() {
    let means: Vec<f64> = [0.5, 2.0, 4.0, 6.0]
        .iter()
        .map(|&sd| run(sd, 2.5).at_margin.tests_per_valve_mean)
        .collect();
    assert!(means.windows(2).all(|w| w[1] > w[0]), "{means:?}");
    let scrap: Vec<f64> = [2.0, 4.0, 6.0]
        .iter()
        .map(|&sd| run(sd, 0.0).at_margin.scrap_pct)
        .collect();
    assert!(scrap.windows(2).all(|w| w[1] > w[0]), "{scrap:?}");
    // A margin trades scrap for tests: at σ_e = 6 µm, more margin, less scrap, more tests.
    let (tight, safe) = (run(6.0, 0.0).at_margin, run(6.0, 4.0).at_margin);
    assert!(
        safe.scrap_pct < tight.scrap_pct && safe.tests_per_valve_mean > tight.tests_per_valve_mean
    );
}

#[test]
fn a_margin_beyond_the_band_never_finishes_and_the_sweep_shares_its_draws() {
    // An exact method with m > tol: every grinding stops at target + m, above the band;
    // each valve is given up after the last test.
    let c = run(0.0, 6.0);
    assert_eq!(c.at_margin.scrap_pct, 100.0);
    assert_eq!(c.at_margin.tests_per_valve_mean, f64::from(MAX_TESTS));
    // The sweep runs the same valves: its point at the options' margin is the campaign's.
    let at = run(2.0, 2.5);
    let same = at
        .sweep
        .iter()
        .find(|p| (p.margin_um - 2.5).abs() < 1e-12)
        .unwrap();
    assert_eq!(*same, at.at_margin);
    // The best margin is the sweep's least cost: tests + scrap cost × scrap share.
    let least = at
        .sweep
        .iter()
        .map(|p| p.cost_tests)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(at.best.cost_tests, least);
    for p in &at.sweep {
        let cost = p.tests_per_valve_mean + 10.0 * p.scrap_pct / 100.0;
        assert!((p.cost_tests - cost).abs() < 1e-12);
    }
}

#[test]
fn the_command_prints_the_campaign_and_names_a_bad_option() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let o = Command::new(bin)
        .args([
            "grinding-campaign",
            "--valves",
            "500",
            "--estimate-sd-um",
            "4",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The bench's accuracy (Table 8 by default) is carried into σ_e: one test's ramp
    // width at the 40 µm target, √2 · 5 µm/√3 with the pressure's small part.
    let bench_sd_um = v["options"]["bench_sd_um"].as_f64().unwrap();
    assert!(
        (bench_sd_um - 2f64.sqrt() * 5.0 / 3f64.sqrt()).abs() < 0.01,
        "{bench_sd_um}"
    );
    assert!((v["sigma_e_um"].as_f64().unwrap() - 4f64.hypot(bench_sd_um)).abs() < 1e-12);
    let lib = grinding_campaign(&CampaignOptions {
        valves: 500,
        estimate_sd_um: 4.0,
        bench_sd_um,
        ..CampaignOptions::default()
    })
    .unwrap();
    assert_eq!(
        v["tests_per_valve_mean"].as_f64().unwrap(),
        lib.at_margin.tests_per_valve_mean
    );
    assert_eq!(
        v["tests_per_valve_p95"].as_f64().unwrap(),
        lib.at_margin.tests_per_valve_p95
    );
    assert_eq!(v["scrap_pct"].as_f64().unwrap(), lib.at_margin.scrap_pct);
    assert_eq!(v["best_margin_um"].as_f64().unwrap(), lib.best.margin_um);
    assert_eq!(v["sweep"].as_array().unwrap().len(), 11);
    for (args, named) in [
        (
            vec!["grinding-campaign", "--margin-um", "80"],
            "--margin-um = 80",
        ),
        (
            vec!["grinding-campaign", "--target-tol-um", "0"],
            "--target-tol-um = 0",
        ),
        (vec!["grinding-campaign", "--valves", "0"], "--valves = 0"),
    ] {
        let o = Command::new(bin).args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(named), "{args:?}: {err}");
    }
}

/// Through the command: a perfect method on a perfect bench, no margin: one test per valve.
#[test]
fn the_command_with_a_perfect_bench_and_method_needs_one_test_per_valve() {
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args([
            "grinding-campaign",
            "--estimate-sd-um",
            "0",
            "--margin-um",
            "0",
            "--displacement-accuracy-um",
            "0",
            "--pressure-accuracy-pct-fs",
            "0",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["sigma_e_um"], 0.0);
    assert_eq!(v["tests_per_valve_mean"], 1.0);
    assert_eq!(v["scrap_pct"], 0.0);
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["grinding-campaign", "--displacement-accuracy-um=-1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("displacement accuracy = -1 µm: must be in 0…50"),
        "{e}"
    );
}
