//! Two designs side by side (SPEC §17): the comparison against what is true of it (a
//! design against itself changes nothing; the adapted valve differs by exactly its
//! chamber 2 keys; each change is B − A of the two sheets), and the command as a user
//! runs it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::compare::{Comparison, compare};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::{
    EvaluateOptions, Progress, ReferenceKind, SpecLimits, SpeedReference,
};
use valve_designer::design::{Design, presets};

fn compared(a: &Design, b: &Design) -> Comparison {
    let reference = SpeedReference::from_design(
        &presets::load("trapezoid-a0.6").unwrap(),
        ReferenceKind::ModelStandIn,
        401,
    )
    .unwrap();
    compare(
        a,
        b,
        &reference,
        &Template::provisional_default(),
        &EvaluateOptions::statics(&SpecLimits::default()),
        &Progress::default(),
    )
    .unwrap()
}

#[test]
fn a_design_against_itself_changes_nothing() {
    let d = presets::default_design();
    let c = compared(&d, &d);
    assert!(c.parameters.is_empty(), "{:?}", c.parameters);
    assert_eq!(c.speed.difference, 0.0);
    assert_eq!(c.flow.difference, 0.0);
    assert_eq!(c.pressure.difference, 0.0);
    assert_eq!(c.leakage.difference, 0.0);
    assert!(!c.sheet.is_empty());
    for item in &c.sheet {
        assert!(!item.verdict_changed(), "{}", item.id);
        assert!(item.change().is_none_or(|v| v == 0.0), "{}", item.id);
    }
}

#[test]
fn the_adapted_valve_differs_by_its_chamber_2_and_is_more_symmetric() {
    let a = presets::default_design();
    let mut b = a.clone();
    b.adapt_chamber2_to_jack();
    let c = compared(&a, &b);
    let keys: Vec<&str> = c.parameters.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "slot.chamber2.count",
            "slot.chamber2.small_base_mm",
            "slot.chamber2.full_open_area_mm2",
            "slot.chamber2.length_mm"
        ]
    );
    assert!(c.parameters.iter().all(|p| p.a.is_none() && p.b.is_some()));
    assert_eq!((c.a.slot_geometries(), c.b.slot_geometries()), (1, 2));
    assert!(c.b.speed_symmetry_m_s().abs() < c.a.speed_symmetry_m_s().abs());
    // The sheet's speed items against the speeds of each design's own analysis, made
    // apart from the comparison.
    let figures = |d: &Design| {
        let servo = d.to_servo().unwrap();
        let curves = valve_designer::analysis::statics::curves::static_curves(&servo, 401).unwrap();
        valve_designer::analysis::statics::figures::figures(
            &servo,
            &curves,
            &valve_designer::analysis::statics::figures::FigureOptions::default(),
        )
        .unwrap()
    };
    let (fa, fb) = (figures(&a), figures(&b));
    let item = c
        .sheet
        .iter()
        .find(|i| i.id == "no_load_speed_extension")
        .expect("the item");
    let expected = (fb.no_load_speed_extension_m_s - fa.no_load_speed_extension_m_s) * 1e3;
    assert!(
        (item.change().unwrap() - expected).abs() < 1e-9,
        "{:?} vs {expected}",
        item.change()
    );
    // The largest speed difference against a fresh ±x_max solve of each design: at full
    // retraction the adapted valve's narrower supply edge c slows the rod most.
    assert_eq!(c.speed.at_opening_pct, -100.0);
    let expected = fb.no_load_speed_retraction_m_s - fa.no_load_speed_retraction_m_s;
    assert!(
        (c.speed.difference - (-expected)).abs() < 1e-12,
        "{} vs {}",
        c.speed.difference,
        -expected
    );
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_command_compares_two_files_or_presets_in_text_and_json() {
    let out = run(&[
        "compare",
        "--design",
        "preset:trapezoid-a0.8",
        "--design",
        "examples/adapted_valve.toml",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["a"]["slot_geometries"], 1);
    assert_eq!(j["b"]["slot_geometries"], 2);
    assert_eq!(j["parameters"].as_array().unwrap().len(), 4);
    let sym = |s: &str| j[s]["speed_symmetry_mm_s"].as_f64().unwrap().abs();
    assert!(sym("b") < sym("a"));
    // The closed loop is computed for both: the Bode item has a verdict on each side.
    let bode = j["sheet"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "bode")
        .expect("the Bode item");
    assert_ne!(bode["a_verdict"], "not computed");
    assert_ne!(bode["b_verdict"], "not computed");
    let text = run(&[
        "compare",
        "--design",
        "preset:trapezoid-a0.8",
        "--design",
        "examples/adapted_valve.toml",
    ]);
    let text = String::from_utf8(text.stdout).unwrap();
    for line in [
        "rest force at null (X = 0, ports blocked)",
        "slot geometries to make",
        "slot.chamber2.small_base_mm",
        "specification sheet:",
    ] {
        assert!(text.contains(line), "{line} in\n{text}");
    }
}

#[test]
fn the_command_refuses_other_than_two_designs_and_names_a_bad_one() {
    let one = run(&["compare", "--design", "preset:trapezoid-a0.8"]);
    assert_eq!(one.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&one.stderr).contains("exactly two designs"));
    let missing = run(&[
        "compare",
        "--design",
        "preset:trapezoid-a0.8",
        "--design",
        "no/such.toml",
    ]);
    assert_ne!(missing.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no/such.toml"));
    let preset = run(&[
        "compare",
        "--design",
        "preset:nope",
        "--design",
        "preset:trapezoid-a0.8",
    ]);
    assert_ne!(preset.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&preset.stderr).contains("nope"));
}

/// `export --compare-with`: the recording carries the comparison as its Review tab.
#[test]
fn export_compare_with_writes_the_review_into_the_recording() {
    use rerun::log::{Chunk, LogMsg};
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("review.rrd");
    let out = run(&[
        "export",
        "--rrd",
        rrd.to_str().unwrap(),
        "--design",
        "examples/adapted_valve.toml",
        "--compare-with",
        "preset:trapezoid-a0.8",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::io::BufReader::new(std::fs::File::open(&rrd).unwrap());
    let doc = rerun::TextDocument::descriptor_text().component;
    let mut review = None;
    for m in rerun::external::re_log_encoding::DecoderApp::decode_eager(file).unwrap() {
        let LogMsg::ArrowMsg(id, arrow) = m.unwrap() else {
            continue;
        };
        if id.kind() != rerun::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        if chunk
            .entity_path()
            .to_string()
            .ends_with("/review/document")
        {
            review = chunk
                .iter_slices::<String>(doc)
                .next()
                .and_then(|v| v.first().map(ToString::to_string));
        }
    }
    let review = review.expect("the review document");
    assert!(
        review.contains("A = Trapezoid a=0.8 mm, B = Trapezoid a=0.8 mm, adapted"),
        "{review}"
    );
    assert!(review.contains("slot.chamber2.small_base_mm"), "{review}");
    // A design that cannot be read is named, and nothing is written.
    let bad = dir.path().join("bad.rrd");
    let out = run(&[
        "export",
        "--rrd",
        bad.to_str().unwrap(),
        "--compare-with",
        "no/such.toml",
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such.toml"));
    assert!(!bad.exists());
}
