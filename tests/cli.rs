//! Command-line tests: they run the built `valve-designer` binary.

// Test code: a failed unwrap is a failed test.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::default_trait_access,
    clippy::format_push_string
)]

#[path = "common/answers.rs"]
mod answers;

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn temp_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

#[test]
fn presets_lists_every_name() {
    let o = run(&["presets"]);
    assert!(o.status.success());
    let out = stdout(&o);
    for name in [
        "trapezoid-a0.8",
        "trapezoid-a0.6",
        "rectangular-1.38",
        "measured-edges",
    ] {
        assert!(out.contains(name), "{out}");
    }
}

#[test]
fn curves_csv_has_the_fixed_columns_and_one_row_per_opening() {
    let o = run(&["curves", "--preset", "rectangular-1.38", "--points", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "opening_pct,opening_mm,flow_l_min,p1_bar,p2_bar,dp_bar,leakage_l_min,speed_mm_s"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 11);
    assert!((rows[0][0] + 100.0).abs() < 1e-9 && (rows[10][0] - 100.0).abs() < 1e-9);
    assert!((rows[10][1] - 0.93).abs() < 1e-9);
    // Extension positive, retraction negative; ΔP = P1 − P2.
    assert!(rows[10][7] > 90.0 && rows[0][7] < -90.0);
    for r in &rows {
        assert!((r[5] - (r[3] - r[4])).abs() < 1e-6);
    }
}

#[test]
fn curves_json_rows_carry_the_same_keys() {
    let o = run(&["curves", "--points", "5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    for key in [
        "opening_pct",
        "opening_mm",
        "flow_l_min",
        "p1_bar",
        "p2_bar",
        "dp_bar",
        "leakage_l_min",
        "speed_mm_s",
    ] {
        assert!(rows[2][key].is_number(), "{key}");
    }
}

#[test]
fn report_json_has_the_fixed_keys() {
    let o = run(&["report", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for path in [
        "/no_load_speed_mm_s/extension",
        "/no_load_speed_mm_s/retraction",
        "/restriction_flow_l_min",
        "/pct_pilot",
        "/max_leakage_l_min",
        "/hydraulic_null_pct",
        "/equilibrium_pressure_bar",
        "/dead_stroke_lever_mm",
        "/seized_consumption_l_min",
        "/reversibility_load_dan/extension",
        "/reversibility_load_dan/retraction",
        "/mixability/max_abs_dv_mm_s",
        "/mixability/at_opening_pct",
    ] {
        assert!(
            v.pointer(path).is_some_and(serde_json::Value::is_number),
            "{path}"
        );
    }
    assert!(v.pointer("/mixability/pass").unwrap().is_boolean());
    assert_eq!(
        v["mixability"]["reference_kind"],
        "model stand-in (not measured)"
    );
    let spec = v["spec"].as_array().unwrap();
    assert_eq!(
        spec.len(),
        24,
        "SPEC §11, the three §13 items, %pilot, the three §15 servo items, the two input loads, the rated flow and the three declared items (§18)"
    );
    for item in spec {
        for key in ["item", "value", "requirement", "pass"] {
            assert!(item.get(key).is_some(), "{key} in {item}");
        }
    }
    let bode = spec.iter().find(|s| s["id"] == "bode").unwrap();
    assert!(bode["pass"].is_boolean() && bode["value"].is_number());
    assert!(v["bode"]["template_provisional"].as_bool().unwrap());
    let small = spec.iter().find(|s| s["id"] == "small_amplitude").unwrap();
    assert!(small["value"].as_f64().unwrap() > 0.0);
    // The restriction alone at 35 bar: the SPEC §5 check value.
    let q = v["restriction_flow_l_min"].as_f64().unwrap();
    assert!((q - 4.0).abs() < 0.12, "{q}");
}

#[test]
fn report_text_names_figures_and_spec_items() {
    let o = run(&[
        "report",
        "--preset",
        "rectangular-1.38",
        "--reference-preset",
        "trapezoid-a0.8",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for text in [
        "no-load speed",
        "dead stroke at the lever",
        "Specification sheet",
        "PASS",
        "mixability reference",
        "computed from a design",
    ] {
        assert!(out.contains(text), "{text} in\n{out}");
    }
}

#[test]
fn restriction_toggle_changes_the_report() {
    let text = valve_designer::design::presets::PRESETS[0]
        .toml
        .replace("enabled = true", "enabled = false");
    let (_dir, path) = temp_file("open.toml", &text);
    let o = run(&[
        "report",
        "--format",
        "json",
        "--design",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["restriction_flow_l_min"].is_null() && v["pct_pilot"].is_null());
    let with = run(&["report", "--format", "json"]);
    let w: serde_json::Value = serde_json::from_str(&stdout(&with)).unwrap();
    assert!(
        v["no_load_speed_mm_s"]["extension"].as_f64()
            > w["no_load_speed_mm_s"]["extension"].as_f64()
    );
}

#[test]
fn measured_reference_csv_is_used_and_labelled_measured() {
    let csv = "opening_pct;speed_mm_s\n-100;-104,2\n0;0\n100;100,9\n";
    let (_dir, path) = temp_file("ref.csv", csv);
    let o = run(&[
        "report",
        "--format",
        "json",
        "--reference-csv",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["mixability"]["reference_kind"], "measured");
    assert_eq!(v["mixability"]["reference"], "ref.csv");
}

#[test]
fn own_curves_export_reads_back_as_a_reference() {
    let curves = run(&["curves", "--preset", "trapezoid-a0.6"]);
    let (_dir, path) = temp_file("curves.csv", &stdout(&curves));
    let o = run(&[
        "report",
        "--format",
        "json",
        "--preset",
        "trapezoid-a0.6",
        "--reference-csv",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["mixability"]["max_abs_dv_mm_s"].as_f64().unwrap() < 1e-6);
}

fn assert_input_error(o: &Output, needle: &str) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    assert!(o.stdout.is_empty(), "no partial output: {}", stdout(o));
    assert!(stderr(o).contains(needle), "{needle} in {}", stderr(o));
}

#[test]
fn invalid_design_file_exits_2_naming_the_key() {
    let text = valve_designer::design::presets::PRESETS[0]
        .toml
        .replace("small_base_mm = 0.8", "small_base_mm = -0.2");
    let (_dir, path) = temp_file("bad.toml", &text);
    for cmd in ["curves", "report"] {
        let o = run(&[cmd, "--design", path.to_str().unwrap()]);
        assert_input_error(&o, "slot.small_base_mm = -0.2: must be in 0.1…3 mm");
    }
}

#[test]
fn syntax_error_exits_2_with_line_and_column() {
    let (_dir, path) = temp_file("broken.toml", "format_version = 1\nname = \"x\"\n[fluid\n");
    let o = run(&["report", "--design", path.to_str().unwrap()]);
    assert_input_error(&o, "line 3, column");
}

#[test]
fn missing_file_unknown_preset_and_bad_points_exit_2() {
    assert_input_error(
        &run(&["curves", "--design", "/nonexistent/x.toml"]),
        "cannot read /nonexistent/x.toml",
    );
    assert_input_error(
        &run(&["report", "--preset", "nope"]),
        "unknown preset 'nope'",
    );
    assert_input_error(
        &run(&["curves", "--points", "1"]),
        "--points = 1: must be in 3…100001",
    );
    assert_input_error(&run(&["curves", "--format", "xml"]), "invalid value 'xml'");
}

#[test]
fn bad_reference_csv_exits_2_naming_the_line() {
    let (_dir, path) = temp_file("ref.csv", "opening_pct,speed_mm_s\n-100,-100\n0,abc\n");
    assert_input_error(
        &run(&["report", "--reference-csv", path.to_str().unwrap()]),
        "line 3, column 'speed_mm_s': 'abc' is not a finite number",
    );
    let (_dir, path) = temp_file("ref.csv", "opening_pct,velocity\n-100,-100\n");
    assert_input_error(
        &run(&["report", "--reference-csv", path.to_str().unwrap()]),
        "unknown column 'velocity'",
    );
    let (_dir, path) = temp_file("ref.csv", "opening_pct,speed_mm_s\n0,0\n-10,5\n");
    assert_input_error(
        &run(&["report", "--reference-csv", path.to_str().unwrap()]),
        "line 3: opening_pct = -10 does not increase",
    );
}

#[test]
fn help_lists_the_commands() {
    let o = run(&["--help"]);
    assert!(o.status.success());
    for cmd in ["presets", "curves", "report", "screenshot"] {
        assert!(stdout(&o).contains(cmd), "{cmd}");
    }
}

#[test]
fn screenshot_size_is_checked() {
    assert_input_error(
        &run(&["screenshot", "--out", "/tmp/x.png", "--size", "10x10"]),
        "--size = 10x10",
    );
}

#[test]
fn bode_csv_has_the_columns_and_the_verdict() {
    let o = run(&["bode", "--freqs-hz", "0.1,1,10"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // Plain RFC 4180 on stdout: the header first, no comment lines.
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "freq_hz,gain_db,phase_deg,gain_lower_db,gain_upper_db,phase_lower_deg,phase_upper_deg,inside"
    );
    assert!(!out.contains('#'), "{out}");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    let gain: f64 = rows[0][1].parse().unwrap();
    assert!(gain.abs() < 1.0, "{gain}");
    assert_eq!(rows[0][7], "true");
    // The verdict behind --comments.
    let o = run(&["bode", "--freqs-hz", "0.1,1,10", "--comments"]);
    let out = stdout(&o);
    assert!(out.starts_with("# design: "), "{out}");
    assert!(
        out.contains("# template: SPEC §9 default template (provisional): PASS"),
        "{out}"
    );
    assert!(out.contains("\nfreq_hz,gain_db,"), "{out}");
}

#[test]
fn bode_json_dynamic_model() {
    let o = run(&[
        "bode",
        "--model",
        "dynamic",
        "--freqs-hz",
        "0.5,5",
        "--amplitude-mm",
        "0.5",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["summary"]["model"], "dynamic");
    assert_eq!(v["summary"]["amplitude_mm"], 0.5);
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    assert!(
        v["points"][1]["phase_deg"].as_f64().unwrap()
            < v["points"][0]["phase_deg"].as_f64().unwrap()
    );
}

#[test]
fn bode_bad_input_exits_2() {
    assert_input_error(
        &run(&["bode", "--freqs-hz", "1,0.5"]),
        "--freqs-hz[1] = 0.5: frequencies must increase",
    );
    assert_input_error(&run(&["bode", "--amplitude-mm=-1"]), "--amplitude-mm = -1");
    let (_dir, path) = temp_file(
        "t.csv",
        "freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg\n1,0,0,0\n2,0,0,0\n",
    );
    assert_input_error(
        &run(&["bode", "--template", path.to_str().unwrap()]),
        "missing column 'phase_upper_deg'",
    );
    let (_dir, path) = temp_file(
        "t.toml",
        "name = \"t\"\nfreq_hz = [1.0, 2.0]\ngain_lower_db = [1.0, 0.0]\ngain_upper_db = [0.0, 0.0]\nphase_lower_deg = [0.0, 0.0]\nphase_upper_deg = [0.0, 0.0]\n",
    );
    assert_input_error(
        &run(&["bode", "--template", path.to_str().unwrap()]),
        "at 1 Hz: gain_lower = 1 is above gain_upper = 0",
    );
}

#[test]
fn fit_and_asymptotic_commands() {
    let curves = run(&["curves", "--preset", "measured-edges", "--points", "161"]);
    let (dir, path) = temp_file("bench.csv", &stdout(&curves));
    let out = dir.path().join("fitted.toml");
    let o = run(&[
        "fit",
        "--measured",
        path.to_str().unwrap(),
        "--params",
        "cq,overlap_a,overlap_b,overlap_c,overlap_d",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["converged"], true);
    assert_eq!(v["values"].as_array().unwrap().len(), 5);
    assert!(
        v["rms_pct_fs"]["after"].as_f64().unwrap() < v["rms_pct_fs"]["before"].as_f64().unwrap()
    );
    let fitted =
        valve_designer::design::Design::from_toml_str(&std::fs::read_to_string(&out).unwrap())
            .unwrap();
    assert!(
        (fitted.edges.overlap_um[1] - 25.0).abs() < 2.0,
        "{:?}",
        fitted.edges.overlap_um
    );
    let o = run(&[
        "asymptotic",
        "--measured",
        path.to_str().unwrap(),
        "--offsets-um",
        "18,12",
        "--target-um",
        "20,20,20,20",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["trusted"], true);
    assert!(v["quality_pct"].as_f64().unwrap() > 90.0);
    assert_eq!(v["grind_um"].as_array().unwrap().len(), 4);
}

#[test]
fn fit_and_asymptotic_refuse_bad_input() {
    let (_dir, path) = temp_file("flow.csv", "opening_pct,flow_l_min\n-100,-2\n0,0\n100,2\n");
    assert_input_error(
        &run(&[
            "fit",
            "--measured",
            path.to_str().unwrap(),
            "--params",
            "cq,nope",
        ]),
        "unknown parameter 'nope'",
    );
    assert_input_error(
        &run(&["asymptotic", "--measured", path.to_str().unwrap()]),
        "needs p1_bar and p2_bar",
    );
    let (_dir, bad) = temp_file("bad.csv", "opening_pct;p1_bar;p2_bar\n0;1;x\n");
    assert_input_error(
        &run(&["asymptotic", "--measured", bad.to_str().unwrap()]),
        "line 2, column 'p2_bar': 'x' is not a finite number",
    );
    assert_input_error(
        &run(&[
            "asymptotic",
            "--measured",
            path.to_str().unwrap(),
            "--target-um",
            "1,2",
        ]),
        "needs p1_bar",
    );
}

#[test]
fn exploration_commands() {
    let o = run(&["predesign", "--preset", "rectangular-1.38"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The command prints the workflow's answer (whose properties tests/exploration.rs
    // checks on the model), not a number of its own.
    let answer = answers::rectangular_predesign("rectangular-1.38");
    let line = format!("result: slot a = {:.2} mm", answer.slot.small_base_mm);
    assert!(stdout(&o).contains(&line), "{line} in\n{}", stdout(&o));
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("doe.csv");
    let o = run(&[
        "doe",
        "--factor",
        "slot.small_base_mm=0.6,0.8,1.0",
        "--factor",
        "restriction.diameter_mm=1.1,1.2",
        "--responses",
        "speed_ext_mm_s,worst_dv_mm_s",
        "--goal",
        "speed_ext_mm_s=target:90,106,130",
        "--goal",
        "worst_dv_mm_s=min:0,10@2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("optimum (overall desirability"));
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        1 + 6
    );
    let mc = dir.path().join("mc.csv");
    let o = run(&[
        "montecarlo",
        "--samples",
        "50",
        "--seed",
        "4",
        "--tolerance",
        "flow.cq=uniform:-0.01,0.01",
        "--csv",
        mc.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("overall pass rate"));
    assert_eq!(std::fs::read_to_string(&mc).unwrap().lines().count(), 51);
    let again = run(&[
        "montecarlo",
        "--samples",
        "50",
        "--seed",
        "4",
        "--tolerance",
        "flow.cq=uniform:-0.01,0.01",
    ]);
    assert_eq!(stdout(&o), stdout(&again), "same seed, same result");
    // Every item of the sheet per sample, the closed-loop ones included, against the
    // user's limits; --statics-only leaves the closed-loop and redundancy columns empty.
    let table = std::fs::read_to_string(&mc).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = table.lines().nth(1).unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for name in ["small_amplitude_pct", "bode_db", "desync_lever_um"] {
        assert!(
            row[column(name)].parse::<f64>().is_ok(),
            "{name}: {}",
            row[column(name)]
        );
    }
    // The item names its reading (SPEC §18) and its pass rate in the table.
    let rate = |out: &str| -> String {
        out.lines()
            .find_map(|l| {
                l.trim()
                    .strip_prefix("small-amplitude response (0.35 mm p-p) [peak-to-peak]")
            })
            .map(|rest| {
                rest.split_whitespace()
                    .take(2)
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .unwrap_or_default()
    };
    assert_eq!(rate(&stdout(&o)), "0.0 %", "{}", stdout(&o));
    let spec = dir.path().join("low-band.toml");
    std::fs::write(&spec, "small_amplitude_min_pct = 40.0\n").unwrap();
    let low = run(&[
        "montecarlo",
        "--samples",
        "20",
        "--spec",
        spec.to_str().unwrap(),
    ]);
    assert_eq!(rate(&stdout(&low)), "100.0 %", "{}", stdout(&low));
    let statics = dir.path().join("statics.csv");
    let o = run(&[
        "montecarlo",
        "--samples",
        "5",
        "--statics-only",
        "--csv",
        statics.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o)
            .lines()
            .any(|l| l.trim_start().starts_with("Bode response") && l.ends_with("not computed")),
        "{}",
        stdout(&o)
    );
    let table = std::fs::read_to_string(&statics).unwrap();
    let row: Vec<&str> = table.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[column("small_amplitude_pct")], "");
    assert!(row[column("dead_stroke_mm")].parse::<f64>().is_ok());
    let o = run(&["optimize-trapezoid"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("constraints met"), "{}", stdout(&o));
    // The speed band is the user's: a faster band moves the optimum into it.
    let (_dir, band) = temp_file(
        "band.toml",
        "no_load_speed_min_mm_s = 112.0\nno_load_speed_max_mm_s = 130.0\n",
    );
    let o = run(&["optimize-trapezoid", "--spec", band.to_str().unwrap()]);
    let out = stdout(&o);
    assert!(
        out.contains("no-load speeds 112.") && out.contains("constraints met"),
        "{out}"
    );
}

#[test]
fn report_uses_the_spec_limits_of_a_file() {
    // The flow-threshold reading of the dead stroke (SPEC §18's option), from a limits
    // file: the selected design's 0.204 mm band fails 0.2 mm, passes 0.25 mm.
    let (_d, flow) = temp_file("flow.toml", "dead_stroke_reading = \"flow-threshold\"\n");
    let default = stdout(&run(&[
        "report",
        "--format",
        "json",
        "--no-to-pass",
        "--spec",
        flow.to_str().unwrap(),
    ]));
    let dead = |json: &str| -> bool {
        let v: serde_json::Value = serde_json::from_str(json).unwrap();
        v["spec"]
            .as_array()
            .unwrap()
            .iter()
            .find(|i| i["item"] == "dead stroke at the lever")
            .unwrap()["pass"]
            .as_bool()
            .unwrap()
    };
    assert!(!dead(&default), "0.204 mm fails the SPEC's 0.2 mm");
    let (_dir, path) = temp_file(
        "limits.toml",
        "dead_stroke_max_mm = 0.25\ndead_stroke_reading = \"flow-threshold\"\n",
    );
    let o = run(&[
        "report",
        "--format",
        "json",
        "--spec",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dead(&stdout(&o)), "passes the user's 0.25 mm");
    let text = stdout(&run(&["report", "--spec", path.to_str().unwrap()]));
    assert!(text.contains("required ≤ 0.25 mm"), "{text}");
    // A limit that makes no sense, or an unknown key: exit 2 naming it.
    let (_d2, bad) = temp_file("bad.toml", "temperature_min_c = 120.0\n");
    assert_input_error(
        &run(&["report", "--spec", bad.to_str().unwrap()]),
        "temperature_min_c = 120: must not exceed temperature_max_c = 110",
    );
    let (_d3, unknown) = temp_file("unknown.toml", "dead_stroke_mm = 0.3\n");
    assert_input_error(
        &run(&["report", "--spec", unknown.to_str().unwrap()]),
        "unknown field `dead_stroke_mm`",
    );
}

#[test]
fn doe_from_real_test_results() {
    let mut text =
        String::from("run;slot.small_base_mm;restriction.diameter_mm;speed_bench_mm_s\n");
    let mut k = 0;
    for a in [0.6, 0.8, 1.0] {
        for s in [1.1, 1.15, 1.2] {
            k += 1;
            // An exact quadratic in the coded factors: the surface must fit it (R² = 1).
            let v = 80.0 + 30.0 * a + 20.0 * s - 5.0 * a * a;
            text.push_str(&format!("{k};{a};{s};{v}\n").replace('.', ","));
        }
    }
    let (_dir, path) = temp_file("tests.csv", &text);
    let o = run(&[
        "doe",
        "--results-csv",
        path.to_str().unwrap(),
        "--goal",
        "speed_bench_mm_s=target:110,125,140",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("9 runs (tests from"), "{out}");
    assert!(out.contains("speed_bench_mm_s: R² = 1.00000"), "{out}");
    assert!(
        out.contains("optimum (overall desirability 1.0000)"),
        "{out}"
    );
    // No response column: refused, naming what is missing.
    let (_d2, bad) = temp_file("bad.csv", "run,slot.small_base_mm\n1,0.6\n2,0.8\n");
    assert_input_error(
        &run(&["doe", "--results-csv", bad.to_str().unwrap()]),
        "a response",
    );
}

#[test]
fn exploration_commands_refuse_bad_input() {
    assert_input_error(
        &run(&["doe", "--factor", "slot.nope=1,2"]),
        "--factor slot.nope: not a numeric design parameter",
    );
    assert_input_error(
        &run(&["doe", "--factor", "flow.cq=0.8,0.7"]),
        "give at least 2 increasing levels",
    );
    assert_input_error(
        &run(&["doe", "--factor", "flow.cq=0.6,0.7", "--responses", "bogus"]),
        "unknown response 'bogus'",
    );
    assert_input_error(
        &run(&["montecarlo", "--tolerance", "flow.cq=uniform:1,-1"]),
        "expected uniform:LO,HI",
    );
    assert_input_error(&run(&["montecarlo", "--samples", "0"]), "--samples = 0");
    assert_input_error(
        &run(&["montecarlo", "--tolerance", "jack.nope=normal:1"]),
        "not a numeric design parameter",
    );
}

#[test]
fn an_error_is_said_once() {
    let o = run(&["report", "--design", "/nonexistent/x.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o).matches("No such file").count(),
        1,
        "{}",
        stderr(&o)
    );
    let bad = valve_designer::design::presets::PRESETS[0]
        .toml
        .replace("count = 1", "count = 0");
    let (_dir, path) = temp_file("bad.toml", &bad);
    let o = run(&["curves", "--design", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert_eq!(
        e.matches("slot.count = 0: must be in 1…4").count(),
        1,
        "{e}"
    );
}

#[test]
fn report_corners_give_the_sheet_at_each_oil_temperature() {
    // The middle column is the report's own sheet; the others are the report of the design
    // with its oil at −40 °C and +110 °C (MIL-H-83282), by the same command.
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let json = |args: &[&str]| -> serde_json::Value {
        let o = std::process::Command::new(bin).args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    // The corner sheets carry no search for what would pass: compared without it.
    let v = json(&["report", "--corners", "--format", "json", "--no-to-pass"]);
    let corners = v["corners"].as_array().unwrap();
    assert_eq!(corners.len(), 3);
    assert_eq!(corners[0]["temperature_c"], -40.0);
    assert_eq!(corners[2]["temperature_c"], 110.0);
    assert_eq!(corners[1]["design_oil"], true);
    assert_eq!(corners[1]["spec"], v["spec"]);
    let dir = tempfile::tempdir().unwrap();
    let mut design = valve_designer::design::presets::default_design();
    design.fluid = valve_designer::design::FluidSection {
        temperature_c: Some(-40.0),
        density_kg_m3: None,
        viscosity_cst: None,
    };
    let path = dir.path().join("cold.toml");
    std::fs::write(&path, toml::to_string(&design).unwrap()).unwrap();
    let cold = json(&[
        "report",
        "--format",
        "json",
        "--no-to-pass",
        "--design",
        path.to_str().unwrap(),
    ]);
    assert_eq!(corners[0]["spec"], cold["spec"]);
    assert_eq!(
        corners[0]["pass"], false,
        "the cold oil slows the servo below its band"
    );
    // Without --corners the JSON has no corners key (the report is as before).
    assert!(
        json(&["report", "--format", "json"])
            .get("corners")
            .is_none()
    );
}

#[test]
fn a_reader_that_stops_early_is_not_an_error() {
    // `valve-designer curves | head -1`: the pipe closes before the output is written.
    let mut child = bin()
        .args(["curves", "--points", "2001"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
}
