//! A guard against *unintended* change, not a proof of correctness: every command's output
//! on the presets, byte for byte, against files the program itself wrote
//! (`tests/golden/*.out`), so that moving code cannot change a number or a space unseen.
//! What the numbers should be is tested elsewhere, against what is true (the independent
//! reference curves, closed forms, limits, the source study). Regenerate only when an
//! output is meant to change, naming each file and why in the commit, with
//! `UPDATE_GOLDEN=1 cargo test --release --test golden` (refused on CI: `CI` set).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "common/guard.rs"]
mod guard;

use std::path::PathBuf;
use std::process::Command;

const PRESETS: [&str; 4] = [
    "rectangular-1.38",
    "trapezoid-a0.8",
    "trapezoid-a0.6",
    "measured-edges",
];

/// (file name, arguments) of every captured run.
fn cases() -> Vec<(String, Vec<String>)> {
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    let mut add = |name: &str, args: &[&str]| {
        cases.push((
            name.to_string(),
            args.iter().map(ToString::to_string).collect(),
        ));
    };
    add("presets", &["presets"]);
    for p in PRESETS {
        add(&format!("curves-{p}"), &["curves", "--preset", p]);
        add(
            &format!("curves-json-{p}"),
            &[
                "curves", "--preset", p, "--points", "41", "--format", "json",
            ],
        );
        add(&format!("report-{p}"), &["report", "--preset", p]);
        add(
            &format!("report-json-{p}"),
            &["report", "--preset", p, "--format", "json"],
        );
        add(&format!("bode-{p}"), &["bode", "--preset", p]);
        add(&format!("predesign-{p}"), &["predesign", "--preset", p]);
        add(
            &format!("optimize-trapezoid-{p}"),
            &["optimize-trapezoid", "--preset", p],
        );
    }
    add(
        "bode-dynamic-json",
        &[
            "bode",
            "--model",
            "dynamic",
            "--amplitude-mm",
            "0.35",
            "--freqs-hz",
            "0.1,1,10",
            "--format",
            "json",
        ],
    );
    add(
        "report-reference-preset",
        &["report", "--reference-preset", "rectangular-1.38"],
    );
    add(
        "report-reference-csv-json",
        &[
            "report",
            "--reference-csv",
            "tests/golden/inputs/speed.csv",
            "--format",
            "json",
        ],
    );
    add(
        "fit",
        &[
            "fit",
            "--measured",
            "tests/golden/inputs/bench.csv",
            "--params",
            "cq,overlap_a,overlap_b,overlap_c,overlap_d",
        ],
    );
    add(
        "fit-json",
        &[
            "fit",
            "--measured",
            "tests/golden/inputs/bench.csv",
            "--params",
            "cq,radius_c",
            "--format",
            "json",
        ],
    );
    add(
        "asymptotic-calibrate",
        &[
            "asymptotic",
            "--measured",
            "tests/golden/inputs/pgain.csv",
            "--metrology-um",
            "22,41,20,38",
        ],
    );
    add(
        "asymptotic-estimate-json",
        &[
            "asymptotic",
            "--measured",
            "tests/golden/inputs/pgain.csv",
            "--offsets-um",
            "18,12",
            "--target-um",
            "20,20,20,20",
            "--format",
            "json",
        ],
    );
    add(
        "doe",
        &[
            "doe",
            "--factor",
            "slot.small_base_mm=0.6,0.8,1.0",
            "--factor",
            "restriction.diameter_mm=1.1,1.15,1.2",
            "--responses",
            "speed_ext_mm_s,worst_dv_mm_s",
            "--goal",
            "speed_ext_mm_s=target:90,106,130",
            "--goal",
            "worst_dv_mm_s=min:0,10@2",
        ],
    );
    add(
        "doe-ccd",
        &[
            "doe",
            "--factor",
            "slot.small_base_mm=0.6,1.0",
            "--factor",
            "edges.diametral_clearance_um=4,8",
            "--plan",
            "ccd",
        ],
    );
    add(
        "doe-results",
        &[
            "doe",
            "--results-csv",
            "tests/golden/inputs/doe_results.csv",
            "--goal",
            "speed_bench_mm_s=target:110,125,140",
        ],
    );
    add(
        "montecarlo",
        &["montecarlo", "--samples", "200", "--seed", "1"],
    );
    add("predesign-trapezoid", &["predesign", "--a-mm", "0.8"]);
    add(
        "optimize-trapezoid-bode",
        &["optimize-trapezoid", "--with-bode"],
    );
    cases
}

#[test]
fn every_command_prints_what_it_printed_before_the_restructure() {
    let dir = PathBuf::from("tests/golden");
    let update = guard::update_requested("UPDATE_GOLDEN");
    let mut differ = Vec::new();
    for (name, args) in cases() {
        let out = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let path = dir.join(format!("{name}.out"));
        if update {
            std::fs::write(&path, &out.stdout).unwrap();
        } else {
            let want = std::fs::read(&path).unwrap_or_else(|e| {
                panic!("{}: {e} (UPDATE_GOLDEN=1 captures it)", path.display())
            });
            if want != out.stdout {
                differ.push(format!("{name}: valve-designer {}", args.join(" ")));
            }
        }
    }
    assert!(differ.is_empty(), "outputs changed:\n{}", differ.join("\n"));
}

#[test]
fn an_update_asked_for_on_ci_fails_with_a_message() {
    let env = |ci: Option<&str>, update: Option<&str>| {
        let (ci, update) = (ci.map(String::from), update.map(String::from));
        move |k: &str| match k {
            "CI" => ci.clone(),
            "UPDATE_GOLDEN" => update.clone(),
            _ => None,
        }
    };
    let e = guard::update_requested_in("UPDATE_GOLDEN", env(Some("1"), Some("1")))
        .expect_err("refused on CI");
    assert!(e.contains("never rewritten on CI"), "{e}");
    assert_eq!(
        guard::update_requested_in("UPDATE_GOLDEN", env(Some("true"), None)),
        Ok(false),
        "CI without an update: the test compares"
    );
    assert_eq!(
        guard::update_requested_in("UPDATE_GOLDEN", env(None, Some("1"))),
        Ok(true),
        "an update on a developer's machine"
    );
    assert_eq!(
        guard::update_requested_in("UPDATE_GOLDEN", env(Some("1"), Some("0"))),
        Ok(false)
    );
}
