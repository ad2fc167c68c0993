//! Command-line tests of the redundancy commands (SPEC §13): `tandem`, `degraded`,
//! `curves --mode`, and the new report items. They run the built binary.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn num(v: &Value, path: &str) -> f64 {
    let mut at = v;
    for key in path.split('.') {
        at = at
            .get(key)
            .unwrap_or_else(|| panic!("{path}: no {key} in {v}"));
    }
    at.as_f64()
        .unwrap_or_else(|| panic!("{path} is not a number: {at}"))
}

fn temp_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

fn assert_input_error(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(o.stdout.is_empty(), "no partial output");
    assert!(err.contains(needle), "{needle} in {err}");
}

#[test]
fn tandem_json_has_the_fixed_keys_and_desync_is_g_delta() {
    let v = json(&["tandem", "--desync-um", "30", "--format", "json"]);
    for key in [
        "desync_lever_um",
        "fight_force_n",
        "no_load_speed_mm_s.extension",
        "no_load_speed_mm_s.retraction",
        "one_body_lost.no_load_speed_mm_s.extension",
        "one_body_lost.no_load_speed_mm_s.retraction",
        "one_body_lost.reversibility_load_dan.extension",
        "one_body_lost.reversibility_load_dan.retraction",
    ] {
        assert!(num(&v, key).is_finite(), "{key}");
    }
    // Identical bodies shifted by δ: the bench desync is G·|δ| = 3 × 30 µm.
    assert!((num(&v, "desync_lever_um") - 90.0).abs() < 1e-6, "{v}");
    assert!((num(&v, "desync_um") - 30.0).abs() < 1e-12);
    let curve = v["fight_force_curve"].as_array().unwrap();
    assert_eq!(curve.len(), 21);
    let point = |k: usize| {
        let p = curve[k].as_array().unwrap();
        (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())
    };
    assert_eq!(point(0).0, -100.0);
    assert_eq!(point(20).0, 100.0);
    for k in 0..10 {
        let (d, f) = point(k);
        let (dm, fm) = point(20 - k);
        assert!((d + dm).abs() < 1e-9 && (f + fm).abs() < 1e-6 * f.abs().max(1.0));
    }
    // δ = 30 µm is a grid point: the design's fight force lies on the curve.
    let (_, f30) = point(13);
    assert!(
        (num(&v, "fight_force_n") - f30).abs() < 1e-6 * f30.abs(),
        "{v}"
    );
    // One body lost is slower than both: the lost body's seals still rub.
    assert!(
        num(&v, "one_body_lost.no_load_speed_mm_s.extension")
            < num(&v, "no_load_speed_mm_s.extension")
    );
}

#[test]
fn tandem_text_and_another_body_2() {
    let o = run(&["tandem", "--body2-preset", "measured-edges"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    for needle in [
        "body 2: edges, flow, restriction, supply of",
        "desynchronisation at the lever",
        "fight force at δ",
        "body 1 lost (body 2 drives)",
        "fight force vs δ",
    ] {
        assert!(text.contains(needle), "{needle} in\n{text}");
    }
    // Different bodies fight at δ = 0 and are out of step at the lever.
    let v = json(&[
        "tandem",
        "--body2-preset",
        "measured-edges",
        "--format",
        "json",
    ]);
    assert!(num(&v, "fight_force_n").abs() > 1.0, "{v}");
    assert!(num(&v, "desync_lever_um") > 0.1, "{v}");
    let lost1 = num(&v, "body1_lost.no_load_speed_mm_s.extension");
    let lost2 = num(&v, "body2_lost.no_load_speed_mm_s.extension");
    assert!(
        (lost1 - lost2).abs() > 0.1,
        "the two bodies differ: {lost1} {lost2}"
    );
    assert!(
        (num(&v, "one_body_lost.no_load_speed_mm_s.extension") - lost1.min(lost2)).abs() < 1e-12
    );
}

#[test]
fn degraded_json_has_the_fixed_keys_and_the_mean_of_cases_3_and_4() {
    let v = json(&["degraded", "--format", "json"]);
    for key in [
        "seized_case3_l_min",
        "seized_case4_l_min",
        "seized_mean_l_min",
        "seized_simplified_l_min",
        "no_load_speed_mm_s.extension",
        "no_load_speed_mm_s.retraction",
        "pilot_force_n.spool",
        "pilot_force_n.lever",
    ] {
        assert!(num(&v, key).is_finite(), "{key}");
    }
    let mean = 0.5 * (num(&v, "seized_case3_l_min") + num(&v, "seized_case4_l_min"));
    assert!((num(&v, "seized_mean_l_min") - mean).abs() < 1e-12);
    assert!(v["null_exists"].is_boolean());
    let gain = v["speed_gain"].as_array().unwrap();
    assert!(gain.len() > 50);
    let first = gain[0].as_array().unwrap()[0].as_f64().unwrap();
    let last = gain[gain.len() - 1].as_array().unwrap()[0]
        .as_f64()
        .unwrap();
    assert!((first + 0.93).abs() < 1e-9 && (last - 0.93).abs() < 1e-9);
    // Pilot force at the lever is the spool's divided by G = 3.
    assert!((num(&v, "pilot_force_n.lever") * 3.0 - num(&v, "pilot_force_n.spool")).abs() < 1e-9);
    // Seized at the other end mirrors the degraded curve.
    let w = json(&["degraded", "--seized-mm", "-0.93", "--format", "json"]);
    assert!((num(&w, "seized_mm") + 0.93).abs() < 1e-12);
}

#[test]
fn degraded_says_when_it_assumes_the_spec_defaults() {
    let preset = valve_designer::design::presets::load("trapezoid-a0.8").unwrap();
    let mut bare = preset.clone();
    bare.backup = None;
    let (_d, path) = temp_file("bare.toml", &bare.to_toml_string());
    let o = run(&["degraded", "--design", path.to_str().unwrap()]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("SPEC §13 defaults assumed"), "{text}");
    let v = json(&[
        "degraded",
        "--design",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(v["backup_assumed"], Value::Bool(true));
    let mut own = preset;
    own.backup = Some(valve_designer::design::BackupSection::default());
    let (_e, path) = temp_file("own.toml", &own.to_toml_string());
    let v = json(&[
        "degraded",
        "--design",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(v["backup_assumed"], Value::Bool(false));
}

#[test]
fn curves_in_each_mode() {
    let header = |mode: &str| {
        let o = run(&["curves", "--mode", mode, "--points", "21"]);
        assert!(
            o.status.success(),
            "{mode}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let out = String::from_utf8(o.stdout).unwrap();
        assert_eq!(out.lines().count(), 22, "{mode}: header + 21 rows");
        out.lines().next().unwrap().to_string()
    };
    assert_eq!(
        header("tandem"),
        "opening_pct,opening_mm,body2_opening_mm,speed_mm_s,single_body_speed_mm_s,\
         p1_body1_bar,p2_body1_bar,p1_body2_bar,p2_body2_bar,force_body1_n,force_body2_n"
    );
    let curves = "opening_pct,opening_mm,flow_l_min,p1_bar,p2_bar,dp_bar,leakage_l_min,speed_mm_s";
    assert_eq!(header("body1-lost"), curves);
    assert_eq!(header("body2-lost"), curves);
    assert_eq!(header("seized"), format!("{curves},backup_mm"));
    // The tandem of identical bodies in step moves like one body.
    let rows = json(&[
        "curves", "--mode", "tandem", "--points", "21", "--format", "json",
    ]);
    for row in rows.as_array().unwrap() {
        let (v, single) = (num(row, "speed_mm_s"), num(row, "single_body_speed_mm_s"));
        assert!((v - single).abs() <= 1e-6 + 1e-7 * v.abs(), "{row}");
    }
    // Body lost: slower at full opening than the nominal body.
    let lost = json(&[
        "curves",
        "--mode",
        "body1-lost",
        "--points",
        "21",
        "--format",
        "json",
    ]);
    let nominal = json(&["curves", "--points", "21", "--format", "json"]);
    let end = |t: &Value| num(&t.as_array().unwrap()[20], "speed_mm_s");
    assert!(end(&lost) < end(&nominal));
}

#[test]
fn report_carries_the_redundancy_items() {
    let v = json(&["report", "--format", "json"]);
    let ids: Vec<&str> = v["spec"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    for id in [
        "desync_lever",
        "one_body_reversibility_extension",
        "one_body_reversibility_retraction",
        "seized_consumption",
    ] {
        assert!(ids.contains(&id), "{id} in {ids:?}");
    }
    for key in [
        "redundancy.desync_lever_um",
        "redundancy.one_body_lost.reversibility_load_dan.extension",
        "redundancy.seized_mean_l_min",
    ] {
        assert!(num(&v, key).is_finite(), "{key}");
    }
}

#[test]
fn bad_redundancy_input_exits_2_naming_the_key() {
    assert_input_error(
        &run(&["tandem", "--desync-um", "150"]),
        "tandem.desync_um = 150: must be in -100…100 µm",
    );
    assert_input_error(
        &run(&["degraded", "--seized-mm", "2"]),
        "X_s = 2 mm: must be in −0.93…0.93 mm",
    );
    assert_input_error(
        &run(&["curves", "--mode", "seized", "--seized-mm", "-1.5"]),
        "X_s = -1.5 mm",
    );
    assert_input_error(
        &run(&["curves", "--seized-mm", "0.5"]),
        "--seized-mm applies to --mode seized only",
    );
    let mut bare = valve_designer::design::presets::default_design();
    bare.backup = None;
    let base = bare.to_toml_string();
    let (_d, unknown) = temp_file(
        "unknown.toml",
        &format!("{base}\n[tandem.body2.edges]\noverlap_mm = [1.0, 1.0, 1.0, 1.0]\n"),
    );
    assert_input_error(
        &run(&["tandem", "--design", unknown.to_str().unwrap()]),
        "unknown field `overlap_mm`",
    );
    let (_e, below) = temp_file(
        "below.toml",
        &format!("{base}\n[backup]\noverlap_um = [250.0, 10.0, 250.0, 250.0]\n"),
    );
    assert_input_error(
        &run(&["degraded", "--design", below.to_str().unwrap()]),
        "backup.overlap_um[1] = 10: edge b: must be at least the primary overlap",
    );
    assert_input_error(
        &run(&["tandem", "--body2", "/nonexistent/body2.toml"]),
        "/nonexistent/body2.toml",
    );
}

/// The valve's own flow-gain test as `curves` prints it, as a flowmeter CSV.
fn flow_test_from_curves(preset: &str) -> String {
    let o = run(&["curves", "--preset", preset, "--points", "21"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (x, q) = (col("opening_mm"), col("flow_l_min"));
    let mut s = String::from("opening_mm,flow_l_min\n");
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        s.push_str(c[x]);
        s.push(',');
        s.push_str(c[q]);
        s.push('\n');
    }
    s
}

#[test]
fn speed_from_flow_gives_the_models_speed_gain_back_and_its_mixability() {
    let (_d, path) = temp_file("flow.csv", &flow_test_from_curves("rectangular-1.38"));
    let p = path.to_str().unwrap();
    let v = json(&[
        "speed-from-flow",
        "--preset",
        "rectangular-1.38",
        "--measured",
        p,
        "--format",
        "json",
    ]);
    let predicted = v["speed_gain"].as_array().unwrap();
    let model = v["model_speed_gain"].as_array().unwrap();
    assert_eq!(predicted.len(), 21);
    for (a, b) in predicted.iter().zip(model) {
        let x = a[0].as_f64().unwrap();
        let dv = a[1].as_f64().unwrap() - b[1].as_f64().unwrap();
        if x.abs() >= 0.35 {
            assert!(dv.abs() < 0.5, "at {x} mm: {dv} mm/s");
        }
    }
    // The rectangle does not mix with the existing servo: the prediction says so too,
    // with the same worst |Δv| as `report` within the grid difference.
    let worst = num(&v, "mixability.max_abs_dv_mm_s");
    let report = json(&["report", "--preset", "rectangular-1.38", "--format", "json"]);
    let report_worst = num(&report, "mixability.max_abs_dv_mm_s");
    assert!(worst > 10.0, "{worst}");
    assert!(
        (worst - report_worst).abs() < 0.1 * report_worst,
        "{worst} vs {report_worst}"
    );
    // CSV: one row per tested opening with the fixed columns.
    let o = run(&[
        "speed-from-flow",
        "--preset",
        "rectangular-1.38",
        "--measured",
        p,
    ]);
    let csv = String::from_utf8(o.stdout).unwrap();
    assert!(csv.starts_with(
        "opening_mm,opening_pct,flow_l_min,pv_bar,pc_bar,speed_mm_s,model_speed_mm_s\n"
    ));
    assert_eq!(csv.lines().count(), 22);
}

#[test]
fn speed_from_flow_names_a_bad_column_and_a_bad_row() {
    let (_d, path) = temp_file("flow.csv", "opening_mm,flow,pc_bar\n0,0,17\n0.5,2,17\n");
    let o = run(&["speed-from-flow", "--measured", path.to_str().unwrap()]);
    assert_input_error(&o, "unknown column 'flow'");
    // P_c above P_v: the row and its opening are named.
    let (_d, path) = temp_file(
        "flow.csv",
        "opening_mm,flow_l_min,pc_bar,pv_bar\n0.5,1.3,16,31\n0.9,2.7,30,18\n",
    );
    let o = run(&["speed-from-flow", "--measured", path.to_str().unwrap()]);
    assert_input_error(&o, "line 3 (opening 0.9): pressures out of order");
}

#[test]
fn inverse_slot_json_keys_and_the_written_design_reevaluates_to_the_same_worst() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("best.toml");
    let v = json(&[
        "inverse-slot",
        "--segments",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]);
    for key in [
        "worst_dv_mm_s",
        "at_opening_pct",
        "restriction_diameter_mm",
        "rectangle.worst_dv_mm_s",
        "trapezoid.worst_dv_mm_s",
        "trapezoid.small_base_mm",
        "trapezoid.full_open_area_mm2",
    ] {
        assert!(num(&v, key).is_finite(), "{key}");
    }
    assert_eq!(v["profile_mm"].as_array().unwrap().len(), 3);
    let worst = num(&v, "worst_dv_mm_s");
    assert!(worst <= num(&v, "trapezoid.worst_dv_mm_s") + 1e-9);
    // The written design is the 2-segment profile with its σ: `report` agrees.
    let report = json(&[
        "report",
        "--design",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let again = num(&report, "mixability.max_abs_dv_mm_s");
    assert!((again - worst).abs() < 1e-6, "{again} vs {worst}");
    assert!((num(&report, "seized_consumption_l_min") - 4.0).abs() < 1e-6);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("profile_mm"), "{text}");
}

#[test]
fn inverse_slot_names_bad_options() {
    assert_input_error(
        &run(&["inverse-slot", "--segments", "0"]),
        "segments = 0: must be in 1…8",
    );
    assert_input_error(
        &run(&["inverse-slot", "--segments", "8", "--min-segment-mm", "0.2"]),
        "do not fit in the slot length h = 0.93 mm",
    );
    assert_input_error(
        &run(&["inverse-slot", "--max-slope", "0"]),
        "max slope = 0: must be above 0",
    );
}
