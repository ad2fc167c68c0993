//! A measured frequency response (SPEC §15) beside the model's and as the template's lower
//! limit: exact interpolation, the template built from it, and `bode --measured-bode` /
//! `--template-lower-from` on the command line (a round trip through the model's own
//! Bode, named as one).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::format_push_string)]

use std::process::Command;

use valve_designer::analysis::dynamics::measured::{MeasuredBode, template_with_lower_from};
use valve_designer::analysis::dynamics::templates::Template;

fn measured(points: &[(f64, f64, f64)]) -> MeasuredBode {
    MeasuredBode {
        name: "m".into(),
        freq_hz: points.iter().map(|p| p.0).collect(),
        gain_db: points.iter().map(|p| p.1).collect(),
        phase_deg: points.iter().map(|p| p.2).collect(),
        amplitude_mm: None,
    }
}

#[test]
fn the_measurement_is_linear_in_log_frequency_between_its_points() {
    let m = measured(&[(0.1, -0.2, -6.0), (1.0, -0.6, -18.0), (10.0, -6.0, -60.0)]);
    assert_eq!(m.at(1.0), Some((-0.6, -18.0)));
    // √10 is halfway between 1 and 10 in log f.
    let (g, p) = m.at(10f64.sqrt()).unwrap();
    assert!(
        (g - (-3.3)).abs() < 1e-12 && (p - (-39.0)).abs() < 1e-12,
        "{g} {p}"
    );
    assert_eq!(m.at(0.05), None);
    assert_eq!(m.at(20.0), None);
}

#[test]
fn the_template_takes_the_measured_lower_limit_and_keeps_its_upper_one() {
    let shipped = Template::provisional_default();
    // 0.05 Hz lies outside the template (0.1…10 Hz): no breakpoint there.
    let m = measured(&[
        (0.05, -0.1, -3.0),
        (0.2, -0.2, -7.0),
        (1.0, -0.4, -14.0),
        (5.0, -3.0, -45.0),
    ]);
    let t = template_with_lower_from(&shipped, &m).unwrap();
    assert_eq!(t.points.len(), 3);
    for (p, k) in t.points.iter().zip(1..) {
        let upper = shipped.limits_at(m.freq_hz[k]).unwrap();
        assert_eq!(p.freq_hz, m.freq_hz[k]);
        assert_eq!(
            (p.gain_lower_db, p.phase_lower_deg),
            (m.gain_db[k], m.phase_deg[k])
        );
        assert_eq!(
            (p.gain_upper_db, p.phase_upper_deg),
            (upper.gain_upper_db, upper.phase_upper_deg)
        );
    }
    assert!(t.name.contains("lower limit from m"), "{}", t.name);
    // A measurement above the template's upper limit makes no template, named where.
    let high = measured(&[(0.2, 0.9, -7.0), (1.0, -0.4, -14.0)]);
    let e = template_with_lower_from(&shipped, &high)
        .unwrap_err()
        .to_string();
    assert!(e.contains("at 0.2 Hz") && e.contains("gain_lower"), "{e}");
}

#[test]
fn bode_prints_a_measurement_beside_the_model_and_builds_the_lower_limit_from_it() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| Command::new(bin).args(args).output().unwrap();
    // Round trip: the model's own Bode, written as a measurement, read back beside it.
    let freqs = "0.1,0.5,2,8";
    let o = run(&["bode", "--freqs-hz", freqs, "--format", "json"]);
    let model: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut csv = String::from("freq_hz,gain_db,phase_deg\n");
    for p in model["points"].as_array().unwrap() {
        csv.push_str(&format!(
            "{},{},{}\n",
            p["freq_hz"], p["gain_db"], p["phase_deg"]
        ));
    }
    let path = dir.path().join("self.csv");
    std::fs::write(&path, csv).unwrap();
    let p = path.to_str().unwrap();
    let o = run(&[
        "bode",
        "--freqs-hz",
        freqs,
        "--measured-bode",
        p,
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["measured"]["points"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        assert!(
            r["model_minus_measured_gain_db"].as_f64().unwrap().abs() < 1e-12,
            "{r}"
        );
        assert!(
            r["model_minus_measured_phase_deg"].as_f64().unwrap().abs() < 1e-12,
            "{r}"
        );
    }
    let o = run(&["bode", "--freqs-hz", freqs, "--measured-bode", p]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with(",inside,measured_gain_db,measured_phase_deg"),
        "{text}"
    );
    // Its own response as the lower limit: the design sits on it, every margin ≥ 0 to
    // the printed digits of the file.
    let o = run(&[
        "bode",
        "--freqs-hz",
        freqs,
        "--template-lower-from",
        p,
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["summary"]["template"]
            .as_str()
            .unwrap()
            .contains("lower limit from self.csv")
    );
    assert!(
        v["summary"]["worst_gain_margin_db"].as_f64().unwrap().abs() < 1e-12,
        "{v}"
    );
    // A CSV of another kind is refused, its wrong column named.
    let o = run(&["bode", "--measured-bode", "examples/bench.csv"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("unknown column 'opening_pct'"), "{err}");
}
