//! `plot` (SPEC §19): every `--what` as SVG and PNG. The SVG parses as XML and its series
//! hold the very numbers the other commands print (`curves`, `bode`) within 1e-9, or the
//! closed forms they are drawn from (the reachable domain's asymptotes, the small-amplitude
//! test's sine); the PNG has the asked pixel size.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
}

fn run(args: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The series of an SVG by name: `(x, y)`.
fn series(svg: &str) -> Vec<(String, Vec<f64>, Vec<f64>)> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses as XML");
    let nums = |s: &str| -> Vec<f64> {
        s.split_whitespace()
            .map(|v| v.parse().expect("a number"))
            .collect()
    };
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .map(|n| {
            (
                n.attribute("data-name").unwrap_or("").to_string(),
                nums(n.attribute("data-x").unwrap()),
                nums(n.attribute("data-y").unwrap()),
            )
        })
        .collect()
}

fn named<'a>(
    all: &'a [(String, Vec<f64>, Vec<f64>)],
    name: &str,
) -> &'a (String, Vec<f64>, Vec<f64>) {
    all.iter().find(|(n, _, _)| n == name).unwrap_or_else(|| {
        panic!(
            "no series {name:?} in {:?}",
            all.iter().map(|s| &s.0).collect::<Vec<_>>()
        )
    })
}

fn close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-9 * y.abs().max(1.0),
            "{what}[{k}]: {x} vs {y}"
        );
    }
}

fn plot(dir: &Path, what: &str, ext: &str, extra: &[&str]) -> std::path::PathBuf {
    let out = dir.join(format!("{what}.{ext}"));
    let mut args = vec![
        "plot",
        "--what",
        what,
        "--preset",
        "trapezoid-a0.8",
        "--out",
    ];
    let o = out.to_str().unwrap().to_string();
    args.push(&o);
    args.extend_from_slice(extra);
    run(&args);
    out
}

#[test]
fn each_static_figure_holds_the_curves_that_curves_prints() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<serde_json::Value> = serde_json::from_str(&run(&[
        "curves",
        "--preset",
        "trapezoid-a0.8",
        "--format",
        "json",
    ]))
    .unwrap();
    let col = |k: &str| {
        rows.iter()
            .map(|r| r[k].as_f64().unwrap())
            .collect::<Vec<_>>()
    };
    let x = col("opening_pct");
    for (what, name, key) in [
        ("speed-gain", "speed gain: Trapezoid a=0.8 mm", "speed_mm_s"),
        ("flow", "flow gain (ports shorted)", "flow_l_min"),
        ("pressure", "P1 (chamber 1)", "p1_bar"),
        ("pressure", "ΔP = P1 − P2", "dp_bar"),
        ("leakage", "leakage (ports blocked)", "leakage_l_min"),
    ] {
        let svg = std::fs::read_to_string(plot(dir.path(), what, "svg", &[])).unwrap();
        let all = series(&svg);
        let (_, sx, sy) = named(&all, name);
        close(sx, &x, &format!("{what} x"));
        close(sy, &col(key), &format!("{what} {key}"));
        assert!(
            svg.contains("spool opening X [% of x_max]"),
            "{what}: the x axis and its unit"
        );
    }
    // The compared design is overlaid, dashed, with its own curve.
    let svg = std::fs::read_to_string(plot(
        dir.path(),
        "speed-gain",
        "svg",
        &["--compare-with", "preset:trapezoid-a0.6"],
    ))
    .unwrap();
    let other: Vec<serde_json::Value> = serde_json::from_str(&run(&[
        "curves",
        "--preset",
        "trapezoid-a0.6",
        "--format",
        "json",
    ]))
    .unwrap();
    let all = series(&svg);
    let (_, _, ay) = named(&all, "A: Trapezoid a=0.6 mm");
    close(
        ay,
        &other
            .iter()
            .map(|r| r["speed_mm_s"].as_f64().unwrap())
            .collect::<Vec<_>>(),
        "A's speed",
    );
    // Load/speed: both branches at full opening.
    let svg = std::fs::read_to_string(plot(dir.path(), "load-speed", "svg", &[])).unwrap();
    let all = series(&svg);
    assert!(!named(&all, "extension, X = +x_max").1.is_empty());
    assert!(svg.contains("external load [daN]"));
}

#[test]
fn the_bode_figure_holds_the_points_that_bode_prints_and_its_template() {
    let dir = tempfile::tempdir().unwrap();
    let bode: serde_json::Value = serde_json::from_str(&run(&[
        "bode",
        "--preset",
        "trapezoid-a0.8",
        "--format",
        "json",
    ]))
    .unwrap();
    let points = bode["points"].as_array().unwrap();
    let f: Vec<f64> = points
        .iter()
        .map(|p| p["freq_hz"].as_f64().unwrap())
        .collect();
    let svg = std::fs::read_to_string(plot(dir.path(), "bode", "svg", &[])).unwrap();
    let all = series(&svg);
    // Two panes: gain, then phase, each with the design's line.
    let design: Vec<_> = all
        .iter()
        .filter(|s| s.0 == "design: Trapezoid a=0.8 mm")
        .collect();
    assert_eq!(design.len(), 2);
    close(&design[0].1, &f, "frequencies");
    close(
        &design[0].2,
        &points
            .iter()
            .map(|p| p["gain_db"].as_f64().unwrap())
            .collect::<Vec<_>>(),
        "gain",
    );
    close(
        &design[1].2,
        &points
            .iter()
            .map(|p| p["phase_deg"].as_f64().unwrap())
            .collect::<Vec<_>>(),
        "phase",
    );
    assert!(
        all.iter().any(|s| s.0.starts_with("template: ")),
        "the template's band"
    );
}

#[test]
fn the_dynamic_figures_follow_their_closed_forms() {
    let dir = tempfile::tempdir().unwrap();
    let all = series(&std::fs::read_to_string(plot(dir.path(), "reachable", "svg", &[])).unwrap());
    // A ≤ v_lim/(2πf): A·f constant; A ≤ a_lim/(2πf)²: A·f² constant; the stroke flat.
    for (name, power) in [
        ("speed limit v_lim/(2πf)", 1),
        ("acceleration limit a_lim/(2πf)²", 2),
        ("stroke limit L", 0),
    ] {
        let (_, f, a) = named(&all, name);
        assert!(f.len() > 3, "{name}");
        let k: Vec<f64> = f.iter().zip(a).map(|(f, a)| a * f.powi(power)).collect();
        for v in &k {
            assert!((v / k[0] - 1.0).abs() < 1e-12, "{name}: {v} vs {}", k[0]);
        }
    }
    let all =
        series(&std::fs::read_to_string(plot(dir.path(), "small-amplitude", "svg", &[])).unwrap());
    // The lever input is the test's sine: 0.35 mm peak to peak at 1 Hz.
    let (_, t, x) = named(&all, "lever input x_e");
    // Four cycles from rest, thinned to ≤ 600 samples.
    assert!(t.len() > 100 && t.len() <= 600 && t[t.len() - 1] > 3.95 && t[t.len() - 1] <= 4.0);
    for (t, x) in t.iter().zip(x) {
        let expected = 0.175 * (2.0 * std::f64::consts::PI * t).sin();
        assert!(
            (x - expected).abs() < 1e-9,
            "x_e({t}) = {x}, not {expected}"
        );
    }
    assert!(!named(&all, "rod y").1.is_empty());
}

#[test]
fn every_figure_is_written_as_png_of_the_asked_size() {
    let dir = tempfile::tempdir().unwrap();
    for what in [
        "speed-gain",
        "flow",
        "pressure",
        "leakage",
        "load-speed",
        "bode",
        "small-amplitude",
        "reachable",
    ] {
        let png = std::fs::read(plot(
            dir.path(),
            what,
            "png",
            &["--width", "600", "--height", "400", "--scale", "1.5"],
        ))
        .unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{what}");
        let (w, h) = (
            u32::from_be_bytes(png[16..20].try_into().unwrap()),
            u32::from_be_bytes(png[20..24].try_into().unwrap()),
        );
        let panes = if what == "bode" { 2 } else { 1 };
        assert_eq!((w, h), (900, 600 * panes), "{what}");
    }
}

#[test]
fn a_wrong_extension_or_size_is_refused_naming_the_flag() {
    for (args, needle) in [
        (
            vec!["plot", "--what", "flow", "--out", "fig.jpg"],
            "--out fig.jpg",
        ),
        (
            vec!["plot", "--what", "flow", "--out", "fig.svg", "--width", "5"],
            "--width 5",
        ),
        (
            vec!["plot", "--what", "flow", "--out", "fig.png", "--scale", "0"],
            "--scale 0",
        ),
    ] {
        let out = bin().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!Path::new("fig.jpg").exists() && !Path::new("fig.svg").exists());
    }
}

#[test]
fn review_carries_the_monte_carlo_when_asked_and_refuses_a_bad_count() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.html");
    let o = out.to_str().unwrap();
    run(&[
        "review",
        "--montecarlo-samples",
        "40",
        "--recording",
        "session.rrd",
        "--out",
        o,
    ]);
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.contains("<section id=\"montecarlo\">"));
    assert!(
        html.contains("Tolerance Monte Carlo: 40 samples"),
        "the run's own count"
    );
    assert!(html.contains("session.rrd"), "the recording's name");
    assert!(
        !html.contains("<section id=\"allocation\">"),
        "no allocation unless asked"
    );
    // Every inline figure is well-formed SVG.
    let mut figures = 0;
    for part in html.split("<svg ").skip(1) {
        let end = part.find("</svg>").unwrap();
        let svg = format!("<svg {}</svg>", &part[..end]);
        if svg.contains("class=\"figure\"") {
            roxmltree::Document::parse(&svg).expect("an inline SVG parses");
            figures += 1;
        }
    }
    assert!(figures >= 9, "{figures} figures");
    let bad = bin()
        .args(["review", "--montecarlo-samples", "5", "--out", o])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--montecarlo-samples 5"));
}
