//! The grinding method's sensitivity (SPEC §18.1, the study's Figs 43–44): the asymptotic
//! estimate's error is nil where the offsets were calibrated and grows with the edge
//! radius; σ_e over a tolerance file's distributions is nil without deviations, small
//! with the radius held, and grows as the radius spreads; a campaign fed from it needs
//! more tests per valve; the commands print it and say where σ_e came from.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::Progress;
use valve_designer::analysis::bench::campaign::{CampaignOptions, SigmaESource, grinding_campaign};
use valve_designer::analysis::bench::sensitivity::{RADII_UM, Sensitivity, grinding_sensitivity};
use valve_designer::analysis::explore::montecarlo::{Dist, Tolerance};
use valve_designer::design::{Design, EdgeIndex, Param, presets};

fn study(design: &Design, tolerances: &[Tolerance]) -> Sensitivity {
    grinding_sensitivity(design, tolerances, &Progress::default()).unwrap()
}

/// Each edge's radius uniform in `0…hi` µm above the design's, the clearance ± 1 µm.
fn radius_spread(hi: f64) -> Vec<Tolerance> {
    let mut t: Vec<Tolerance> = EdgeIndex::ALL
        .iter()
        .map(|e| Tolerance {
            param: Param::Radius(*e),
            dist: Dist::Uniform { lo: 0.0, hi },
        })
        .collect();
    t.push(Tolerance {
        param: Param::ClearanceUm,
        dist: Dist::Uniform { lo: -1.0, hi: 1.0 },
    });
    t
}

#[test]
fn the_error_is_nil_at_the_calibration_point_and_grows_with_the_radius() {
    let d = presets::default_design();
    let s = study(&d, &[]);
    let at = s.at_design_clearance();
    assert_eq!(at.len(), RADII_UM.len());
    // The calibration point (r = 0, the design's clearance) is the calibrated curve itself.
    assert!(at[0].worst_um() < 0.01, "{:?}", at[0]);
    // Every larger radius errs more, the same way: the rounded part counts in the apparent
    // overlap (u + 2r) but meters like an opening, so the ramps see less of it.
    for w in at.windows(2) {
        assert!(w[1].error_um[0] < w[0].error_um[0], "{w:?}");
        assert!(w[1].error_um[1] < w[0].error_um[1], "{w:?}");
        assert!(w[1].worst_um() > w[0].worst_um(), "{w:?}");
    }
    // At the sharp-edge limit (10 µm) the sums are off by about three quarters of the 4r
    // they moved by: far beyond the study's 2 µm for sharp edges.
    let ten = at[RADII_UM.len() - 1];
    assert!((20.0..40.0).contains(&ten.worst_um()), "{ten:?}");
    // The table covers the design's clearance ± 2 µm, each over every radius.
    assert_eq!(s.clearances_um, vec![4.0, 5.0, 6.0, 7.0, 8.0]);
    assert_eq!(s.points.len(), 5 * RADII_UM.len());
    assert!(s.points.iter().all(|p| p.quality_pct > 90.0));
}

#[test]
fn calibrated_at_a_rounded_edge_the_error_is_nil_there_and_changes_sign_across_it() {
    // Calibrated at r = 2 µm: the offsets hold there, a sharper valve reads high and a
    // rounder one low (the truth is u + 2r at each point: E10).
    let mut d = presets::default_design();
    d.edges.radius_um = [2.0; 4];
    let at = study(&d, &[]).at_design_clearance();
    assert!(at[2].worst_um() < 0.01, "{:?}", at[2]);
    assert!(
        at[0].error_um[0] > 1.0 && at[0].error_um[1] > 1.0,
        "{:?}",
        at[0]
    );
    assert!(at[10].error_um[0] < -10.0, "{:?}", at[10]);
}

#[test]
fn sigma_e_is_nil_without_deviations_and_grows_as_the_radius_spreads() {
    let d = presets::default_design();
    let none = study(&d, &[]).sigma_e;
    assert_eq!(none.sigma_e_um, 0.0);
    assert_eq!(none.draws, 1);
    // The radius held at the calibration radius, the clearance ± 1 µm: only the
    // clearance's small part.
    let held = study(&d, &radius_spread(0.0)[4..]).sigma_e;
    assert!(held.radius_dist.iter().all(Option::is_none));
    assert!(held.sigma_e_um < 1.5, "{held:?}");
    let sigma: Vec<f64> = [1.0, 3.0, 6.0]
        .iter()
        .map(|hi| study(&d, &radius_spread(*hi)).sigma_e.sigma_e_um)
        .collect();
    assert!(
        sigma[0] > held.sigma_e_um,
        "{sigma:?} vs {}",
        held.sigma_e_um
    );
    assert!(sigma.windows(2).all(|w| w[1] > w[0]), "{sigma:?}");
    // The shipped tolerances (radius 0…3 µm, clearance ± 1 µm) are the middle one's.
    let shipped = valve_designer::analysis::explore::montecarlo::default_tolerances();
    let s = study(&d, &shipped).sigma_e.sigma_e_um;
    assert!((s - sigma[1]).abs() < 1e-9, "{s} vs {}", sigma[1]);
}

#[test]
fn a_campaign_fed_from_the_model_needs_more_tests_as_the_radius_spreads() {
    let d = presets::default_design();
    let means: Vec<(f64, f64)> = [1.0, 3.0, 6.0]
        .iter()
        .map(|hi| {
            let sigma = study(&d, &radius_spread(*hi)).sigma_e.sigma_e_um;
            let c = grinding_campaign(&CampaignOptions {
                valves: 2000,
                margin_um: 2.5,
                estimate_sd_um: sigma,
                estimate_sd_source: SigmaESource::Model {
                    design: d.name.clone(),
                    tolerances: format!("radius 0…{hi} µm"),
                },
                ..CampaignOptions::default()
            })
            .unwrap();
            assert!(
                c.options
                    .estimate_sd_source
                    .describe(sigma)
                    .starts_with("from the model's sensitivity"),
            );
            (sigma, c.at_margin.tests_per_valve_mean)
        })
        .collect();
    eprintln!("σ_e and tests per valve against the radius spread: {means:?}");
    assert!(means.windows(2).all(|w| w[1].1 > w[0].1), "{means:?}");
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
}

#[test]
fn the_commands_print_the_sensitivity_and_say_where_sigma_e_came_from() {
    let o = bin()
        .args(["asymptotic", "--sensitivity", "--preset", "trapezoid-a0.8"])
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let lib = study(
        &presets::load("trapezoid-a0.8").unwrap(),
        &valve_designer::analysis::explore::montecarlo::default_tolerances(),
    );
    assert_eq!(v["points"].as_array().unwrap().len(), lib.points.len());
    assert_eq!(v["sigma_e_um"].as_f64().unwrap(), lib.sigma_e.sigma_e_um);
    assert_eq!(v["tolerances"], "the shipped tolerances");
    let o = bin()
        .args(["grinding-campaign", "--preset", "trapezoid-a0.8"])
        .args([
            "--sigma-e-from-model",
            "--valves",
            "200",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        c["options"]["estimate_sd_um"].as_f64().unwrap(),
        lib.sigma_e.sigma_e_um
    );
    let from = c["estimate_sd_from"].as_str().unwrap();
    assert!(
        from.starts_with("from the model's sensitivity at the design's tolerances"),
        "{from}"
    );
    assert_eq!(c["options"]["estimate_sd_source"]["kind"], "model");
    let o = bin()
        .args(["grinding-campaign", "--valves", "200"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("the method's σ_e typed: 2 µm"), "{text}");
}

#[test]
fn the_commands_name_a_bad_tolerance_file_and_a_flag_out_of_place() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[tolerances]\n\"edges.radius_um[0]\" = \"uniform:3,0\"\n",
    )
    .unwrap();
    let missing = dir.path().join("missing.toml");
    for (args, named) in [
        (
            vec![
                "asymptotic",
                "--sensitivity",
                "--tolerances",
                bad.to_str().unwrap(),
            ],
            "uniform:3,0",
        ),
        (
            vec![
                "asymptotic",
                "--sensitivity",
                "--tolerances",
                missing.to_str().unwrap(),
            ],
            "--tolerances",
        ),
        (
            vec![
                "grinding-campaign",
                "--sigma-e-from-model",
                "--estimate-sd-um",
                "3",
            ],
            "--estimate-sd-um",
        ),
        (
            vec!["grinding-campaign", "--tolerances", "t.toml"],
            "--sigma-e-from-model",
        ),
        (
            vec!["asymptotic", "--tolerances", "t.toml"],
            "--sensitivity",
        ),
    ] {
        let o = bin().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(named), "{args:?}: {err}");
    }
}
