//! The study's decisions reproduced (SPEC §18.1): the choice of the small base, against
//! what is true of it (E1–E2: at fixed S_max a larger base opens more area at small
//! openings; the stand-in is the a = 0.6 mm design, so the mixability rule must find it),
//! and the command as a user runs it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::fmt::Write as _;
use std::process::Command;

use valve_designer::analysis::base_study::{BaseRule, BaseStudy, BaseStudyOptions, base_study};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::statics::sweep::SweepSpec;
use valve_designer::analysis::{
    EvaluateOptions, Progress, ReferenceKind, SpecLimits, SpeedReference,
};
use valve_designer::design::{Design, presets};

fn reference_of(preset: &str) -> SpeedReference {
    SpeedReference::from_design(
        &presets::load(preset).unwrap(),
        ReferenceKind::ModelStandIn,
        401,
    )
    .unwrap()
}

fn study(design: &Design, reference: &SpeedReference, margin_mm_s: f64) -> BaseStudy {
    // No closed loop asked: the base study computes each base's own.
    let options = EvaluateOptions::statics(&SpecLimits::default());
    base_study(
        design,
        reference,
        &Template::provisional_default(),
        &options,
        &BaseStudyOptions {
            sweep: SweepSpec::default(),
            rule: BaseRule::Control,
            dv_margin_mm_s: margin_mm_s,
            ..BaseStudyOptions::default()
        },
        &Progress::default(),
    )
    .unwrap()
}

fn picked(s: &BaseStudy, rule: BaseRule) -> f64 {
    let p = match rule {
        BaseRule::Mixability => &s.mixability,
        BaseRule::Control => &s.control,
    };
    s.rows[p.row.unwrap_or_else(|| panic!("{rule:?}: {}", p.why))].small_base_mm
}

#[test]
fn the_speed_at_small_openings_rises_with_the_small_base_at_fixed_area() {
    let design = presets::default_design();
    let s = study(
        &design,
        &reference_of(presets::REFERENCE_STAND_IN_PRESET),
        5.0,
    );
    assert_eq!(s.rows.len(), 17);
    for pair in s.rows.windows(2) {
        let (narrow, wide) = (&pair[0], &pair[1]);
        assert!(wide.small_base_mm > narrow.small_base_mm);
        for (n, w) in narrow.small_openings.iter().zip(&wide.small_openings) {
            // E2: near the edge the wider base uncovers more area at the same opening.
            assert!(
                w.extension_mm_s > n.extension_mm_s && w.retraction_mm_s > n.retraction_mm_s,
                "a = {} → {} at {} %: {:?} → {:?}",
                narrow.small_base_mm,
                wide.small_base_mm,
                n.opening_pct,
                n,
                w
            );
        }
        // The full-open area is kept, so the full-open speeds agree within a few %.
        let ratio = wide.full_speed_mm_s[0] / narrow.full_speed_mm_s[0];
        assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
    }
}

#[test]
fn the_mixability_rule_finds_the_stand_in_and_the_control_rule_a_larger_base() {
    let design = presets::default_design();
    let s = study(
        &design,
        &reference_of(presets::REFERENCE_STAND_IN_PRESET),
        5.0,
    );
    // The stand-in is the a = 0.6 mm design at the same S_max: |Δv| = 0 there.
    assert!((picked(&s, BaseRule::Mixability) - 0.6).abs() < 1e-9);
    let mix = &s.rows[s.mixability.row.unwrap()];
    assert!(mix.worst_dv_mm_s < 1e-3, "{}", mix.worst_dv_mm_s);
    // The study's choice: 0.8 mm, the largest base within 10 − 5 mm/s (|Δv| rises about
    // 2.1 mm/s per 0.1 mm of base).
    let control = picked(&s, BaseRule::Control);
    assert!((control - 0.8).abs() < 1e-9, "{}", s.control.why);
    let row = &s.rows[s.control.row.unwrap()];
    assert!(row.worst_dv_mm_s <= 5.0);
    assert_eq!(row.inside_templates(), Some(true));
    for other in &s.rows {
        if other.worst_dv_mm_s <= 5.0 {
            assert!(other.control_speed_mm_s() <= row.control_speed_mm_s());
        }
    }
    // And 0.8 is more linear than 0.6, the study's other reason.
    assert!(row.linearity_pct < mix.linearity_pct);
    assert!(s.control.why.contains("0.800 mm") && s.control.why.contains("5.0 margin"));
    assert!(s.mixability.why.contains("0.600 mm"));
}

#[test]
fn the_pick_follows_the_margin_and_the_reference() {
    let design = presets::default_design();
    let stand_in = reference_of(presets::REFERENCE_STAND_IN_PRESET);
    let tight = study(&design, &stand_in, 7.5);
    let control = picked(&tight, BaseRule::Control);
    assert!(control < 0.8 - 1e-9 && control > 0.6 - 1e-9, "{control}");
    assert!(tight.rows[tight.control.row.unwrap()].worst_dv_mm_s <= 2.5);
    // Against the a = 0.8 mm design as reference, both rules move up.
    let other = study(&design, &reference_of("trapezoid-a0.8"), 5.0);
    assert!((picked(&other, BaseRule::Mixability) - 0.8).abs() < 1e-9);
    assert!(picked(&other, BaseRule::Control) > 0.8 + 1e-9);
    // A margin nothing satisfies picks nothing, and says why.
    let none = study(&design, &stand_in, 10.0);
    assert!(none.control.row.is_none());
    assert!(none.control.why.contains("no base"), "{}", none.control.why);
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn sweep_base_gives_every_column_for_each_base_and_both_picks_with_why() {
    let out = cli(&[
        "sweep-base",
        "--preset",
        "trapezoid-a0.8",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["rule"], "control");
    assert_eq!(j["margin_mm_s"], 5.0);
    assert_eq!(j["reference"]["kind"], "model_stand_in");
    assert!(
        j["reference"]["label"]
            .as_str()
            .unwrap()
            .contains("stand-in")
    );
    assert_eq!(j["picked"], 0.8);
    assert!(j["why"].as_str().unwrap().contains("0.800 mm"));
    assert_eq!(j["picks"]["mixability"]["small_base_mm"], 0.6);
    let bases = j["bases"].as_array().unwrap();
    assert_eq!(bases.len(), 17);
    for b in bases {
        for key in [
            "small_base_mm",
            "large_base_mm",
            "worst_dv_mm_s",
            "worst_dv_opening_pct",
            "linearity_pct",
            "gain_margin_db",
            "gain_margin_at_hz",
            "phase_margin_deg",
            "phase_margin_at_hz",
            "small_amplitude_pct",
        ] {
            assert!(b[key].as_f64().unwrap().is_finite(), "{key}: {b}");
        }
        assert!(b["inside_templates"].is_boolean());
        let small = b["small_openings"].as_array().unwrap();
        let at: Vec<f64> = small
            .iter()
            .map(|s| s["opening_pct"].as_f64().unwrap())
            .collect();
        assert_eq!(at, [5.0, 10.0, 20.0]);
        for s in small {
            for k in ["speed_mm_s", "slope_mm_s_per_pct"] {
                for d in ["extension", "retraction"] {
                    assert!(s[k][d].as_f64().unwrap() > 0.0, "{k}.{d}: {s}");
                }
            }
        }
        assert!(b["verdicts"]["mixability"].is_string(), "{b}");
    }
    // The mixability rule by flag, and the CSV has one row per base and the picks.
    let out = cli(&[
        "sweep-base",
        "--preset",
        "trapezoid-a0.8",
        "--rule",
        "mixability",
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["picked"], 0.6);
    let out = cli(&[
        "sweep-base",
        "--preset",
        "trapezoid-a0.8",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 18);
    assert!(
        text.lines()
            .next()
            .unwrap()
            .contains("speed_ext_mm_s_at_10pct")
    );
    assert!(
        text.lines()
            .any(|l| l.starts_with("0.8,") && l.ends_with(",control"))
    );
}

#[test]
fn sweep_base_names_a_bad_flag_its_value_and_range() {
    for (args, needle) in [
        (&["--dv-margin-mm-s", "12"][..], "--dv-margin-mm-s = 12"),
        (&["--from", "1.0", "--to", "0.5"][..], "--to = 0.5"),
        (&["--steps", "1"][..], "--steps = 1"),
        (&["--from", "-1"][..], "--from = -1"),
    ] {
        let mut all = vec!["sweep-base"];
        all.extend_from_slice(args);
        let out = cli(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

// ----- The DOE: confirmation at the optimum, flatness, discrete factors ---------------

use valve_designer::analysis::explore::doe::{
    self, Desirability, DropReason, Factor, Goal, Surface, Term,
};
use valve_designer::design::Param;

/// D = 1 − (x − 0.3)² in coded x over levels 0, 1, 2 (x = v − 1): a quadratic surface
/// y = (x − 0.3)² minimised from 0 to 1.
fn parabola() -> (Vec<Factor>, Vec<Surface>, Vec<Desirability>) {
    let factors = vec![Factor {
        param: Param::SmallBaseMm,
        levels: vec![0.0, 1.0, 2.0],
        discrete: false,
    }];
    let surface = Surface {
        terms: vec![Term::Intercept, Term::Linear(0), Term::Square(0)],
        coefficients: vec![0.09, -0.6, 1.0],
        r2: 1.0,
        adjusted_r2: 1.0,
        anova: Vec::new(),
        runs_used: 3,
        dropped: Vec::new(),
    };
    let goal = Desirability {
        goal: Goal::Minimize {
            target: 0.0,
            upper: 1.0,
        },
        shape: 1.0,
        importance: 1.0,
    };
    (factors, vec![surface], vec![goal])
}

#[test]
fn the_flat_interval_of_a_known_desirability_is_its_closed_form() {
    let (f, s, g) = parabola();
    let o = doe::optimize(&f, &s, &g);
    assert!((o.values[0] - 1.3).abs() < 1e-4, "{:?}", o.values);
    for share in [0.015, 0.1] {
        // 1 − (x − 0.3)² ≥ (1 − share)·1  ⇔  |x − 0.3| ≤ √share.
        let [lo, hi] = doe::flat_interval(&f, &s, &g, &o, 0, share).unwrap();
        let half = share.sqrt();
        assert!((lo - (1.3 - half)).abs() < 1e-4, "{share}: {lo}");
        assert!((hi - (1.3 + half)).abs() < 1e-4, "{share}: {hi}");
    }
    // Past the range's end on one side: the interval stops there (1.3 + √0.99 > 2).
    let [lo, hi] = doe::flat_interval(&f, &s, &g, &o, 0, 0.99).unwrap();
    assert!((lo - (1.3 - 0.99f64.sqrt())).abs() < 1e-4, "{lo}");
    assert_eq!(hi, 2.0);
    // A discrete factor has none.
    let mut discrete = f.clone();
    discrete[0].discrete = true;
    assert!(doe::flat_interval(&discrete, &s, &g, &o, 0, 0.015).is_none());
}

#[test]
fn a_surface_drops_the_terms_its_runs_cannot_estimate_and_says_why() {
    let factors = vec![
        Factor {
            param: Param::SmallBaseMm,
            levels: vec![0.6, 0.8, 1.0],
            discrete: false,
        },
        Factor {
            param: Param::DiameterMm,
            levels: vec![1.15, 1.25],
            discrete: true,
        },
    ];
    let runs: Vec<Vec<f64>> = [0.6, 0.8, 1.0]
        .iter()
        .flat_map(|&a| [1.15, 1.25].map(|d| vec![a, d]))
        .collect();
    let truth =
        |a: f64, d: f64| 100.0 + 50.0 * (a - 0.8) - 20.0 * (d - 1.2) + 30.0 * (a - 0.8).powi(2);
    let y: Vec<Vec<f64>> = runs.iter().map(|r| vec![truth(r[0], r[1])]).collect();
    let s = &doe::fit_all(&factors, &runs, &y)[0];
    assert_eq!(s.dropped, [(Term::Square(1), DropReason::TwoLevels)]);
    assert!((s.r2 - 1.0).abs() < 1e-12);
    // A half fraction of three two-level factors aliases every interaction.
    let three: Vec<Factor> = [Param::SmallBaseMm, Param::DiameterMm, Param::LengthMm]
        .into_iter()
        .map(|param| Factor {
            param,
            levels: vec![0.0, 1.0],
            discrete: false,
        })
        .collect();
    let half = doe::runs(&three, doe::Plan::HalfFraction);
    let y: Vec<Vec<f64>> = half
        .iter()
        .map(|r| vec![r[0] + 2.0 * r[1] - r[2]])
        .collect();
    let s = &doe::fit_all(&three, &half, &y)[0];
    let aliased: Vec<Term> = s
        .dropped
        .iter()
        .filter(|(_, why)| *why == DropReason::Aliased)
        .map(|(t, _)| *t)
        .collect();
    assert_eq!(aliased.len(), 3, "{:?}", s.dropped);
    assert!(aliased.iter().all(|t| matches!(t, Term::Interaction(..))));
}

#[test]
fn doe_confirms_its_optimum_by_a_model_run_and_gives_the_flat_interval() {
    let out = cli(&[
        "doe",
        "--factor",
        "slot.small_base_mm=0.6,0.8,1.0",
        "--factor",
        "restriction.diameter_mm=1.15,1.20,1.25",
        "--discrete",
        "restriction.diameter_mm",
        "--responses",
        "speed_ext_mm_s,speed_ret_mm_s,worst_dv_mm_s,pressure_gain_pct_per_pct",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["plan"]["factors"][1]["discrete"], true);
    assert_eq!(j["plan"]["runs"].as_array().unwrap().len(), 9);
    // The discrete factor's optimum is one of its levels.
    let d = j["optimum"]["factors"]["restriction.diameter_mm"]
        .as_f64()
        .unwrap();
    assert!(
        [1.15, 1.20, 1.25].iter().any(|l| (d - l).abs() < 1e-12),
        "{d}"
    );
    let a = j["optimum"]["factors"]["slot.small_base_mm"]
        .as_f64()
        .unwrap();
    // The model run at the optimum: predicted against obtained for every response; the
    // speeds' surfaces fit the model to far better than 1 %.
    for key in [
        "speed_ext_mm_s",
        "speed_ret_mm_s",
        "worst_dv_mm_s",
        "pressure_gain_pct_per_pct",
    ] {
        let c = &j["confirmation"][key];
        let (p, o) = (
            c["predicted"].as_f64().unwrap(),
            c["obtained"].as_f64().unwrap(),
        );
        assert!(o.is_finite() && p.is_finite(), "{key}: {c}");
        if key.starts_with("speed") {
            assert!((p - o).abs() < 0.01 * o, "{key}: {p} vs {o}");
        }
    }
    assert!(j["confirmation_overall"]["obtained"].as_f64().unwrap() > 0.0);
    // The flat interval holds the optimum, only for the continuous factor.
    let flat = j["flat_interval"]["slot.small_base_mm"].as_array().unwrap();
    let (lo, hi) = (flat[0].as_f64().unwrap(), flat[1].as_f64().unwrap());
    assert!(lo <= a + 1e-9 && a <= hi + 1e-9 && hi > lo, "{lo} {a} {hi}");
    assert!(j["flat_interval"].get("restriction.diameter_mm").is_none());
    assert_eq!(j["flat_share_pct"], 1.5);
    // The pressure-gain slope is a response with its surface.
    assert!(
        j["surfaces"][3]["r2"].as_f64().unwrap() > 0.9,
        "{}",
        j["surfaces"][3]
    );
}

#[test]
fn doe_with_real_tests_at_two_levels_says_which_terms_it_left_out() {
    let dir = std::env::temp_dir().join(format!("doe-two-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("tests.csv");
    let mut text = String::from("slot.small_base_mm,restriction.diameter_mm,speed_ext_mm_s\n");
    for (a, d, v) in [
        (0.6, 1.15, 101.0),
        (0.8, 1.15, 103.5),
        (1.0, 1.15, 104.9),
        (0.6, 1.25, 104.0),
        (0.8, 1.25, 106.1),
        (1.0, 1.25, 107.9),
    ] {
        let _ = writeln!(text, "{a},{d},{v}");
    }
    std::fs::write(&csv, text).unwrap();
    let path = csv.to_str().unwrap();
    let out = cli(&["doe", "--results-csv", path, "--format", "json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let dropped = j["surfaces"][0]["dropped"].as_array().unwrap();
    assert_eq!(dropped.len(), 1, "{dropped:?}");
    assert_eq!(dropped[0]["term"], "restriction.diameter_mm²");
    assert!(
        dropped[0]["why"]
            .as_str()
            .unwrap()
            .contains("fewer than three levels")
    );
    let out = cli(&["doe", "--results-csv", path]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("term restriction.diameter_mm² left out"),
        "{text}"
    );
    // A discrete key that is not a factor is named with the factors.
    let out = cli(&["doe", "--results-csv", path, "--discrete", "slot.count"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--discrete slot.count") && err.contains("restriction.diameter_mm"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
