//! The manufacturing rules (SPEC §16): each rule warns exactly when its limit is crossed,
//! the limits are the user's (`[manufacturing]` in the limits file), `report` lists the
//! warnings.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::spec::manufacturing::ManufacturingRules;
use valve_designer::design::presets;

fn rules_of(d: &valve_designer::design::Design, r: &ManufacturingRules) -> Vec<&'static str> {
    r.check(d).iter().map(|w| w.rule).collect()
}

#[test]
fn each_rule_warns_exactly_past_its_limit() {
    let r = ManufacturingRules::default();
    let base = presets::default_design();
    // The study's valve: one slot per edge, the rest within the shop's rules.
    assert_eq!(rules_of(&base, &r), vec!["single_slot"]);
    let mut d = base.clone();
    d.slot.count = 2;
    assert!(rules_of(&d, &r).is_empty(), "{:?}", r.check(&d));

    let mut e = d.clone();
    e.edges.radius_um[1] = 10.0;
    assert!(rules_of(&e, &r).is_empty(), "10 µm is still sharp");
    e.edges.radius_um[1] = 12.0;
    let w = r.check(&e);
    assert_eq!(w.len(), 1);
    assert_eq!(w[0].rule, "sharp_edge");
    assert!(w[0].text.contains("edge b: radius 12 µm"), "{}", w[0].text);

    let mut e = d.clone();
    e.edges.overlap_um[3] = -3.0;
    let w = r.check(&e);
    assert_eq!(w[0].rule, "underlap");
    assert!(w[0].text.contains("edge d: overlap -3 µm"), "{}", w[0].text);
    e.edges.overlap_um[3] = 0.0;
    assert!(
        rules_of(&e, &r).is_empty(),
        "a zero overlap is not an underlap"
    );

    for (c, warned) in [(3.9, true), (4.0, false), (8.0, false), (8.5, true)] {
        let mut e = d.clone();
        e.edges.diametral_clearance_um = c;
        assert_eq!(rules_of(&e, &r) == ["lapping_clearance"], warned, "{c} µm");
    }

    let mut e = d.clone();
    e.slot.count = 4;
    assert!(rules_of(&e, &r).is_empty());
    e.slot.count = 5;
    assert_eq!(rules_of(&e, &r), vec!["slot_count"]);

    let mut e = d.clone();
    for ok in [1.15, 1.2, 0.85, 2.0] {
        e.restriction.diameter_mm = ok;
        assert!(
            rules_of(&e, &r).is_empty(),
            "{ok} mm is a multiple of 0.05 mm"
        );
    }
    e.restriction.diameter_mm = 1.153;
    let w = r.check(&e);
    assert_eq!(w[0].rule, "restriction_step");
    assert!(
        w[0].text.contains("either side are 1.15 and 1.2 mm"),
        "{}",
        w[0].text
    );
    e.restriction.enabled = false;
    assert!(
        rules_of(&e, &r).is_empty(),
        "no restriction, no size to build"
    );
    // The σ sized for the seized consumption rounds down: the consumption stays below.
    assert_eq!(r.buildable_diameter_mm(1.176), 1.15);
    assert_eq!(r.buildable_diameter_mm(1.124), 1.1);
    assert_eq!(r.buildable_diameter_mm(1.15), 1.15);
    assert_eq!(r.buildable_diameters_mm(1.176), (1.15, 1.2));
}

#[test]
fn the_limits_are_the_users_and_named_when_wrong() {
    let limits = valve_designer::io::limits::from_toml(
        "[manufacturing]\nsharp_edge_max_um = 15.0\nrestriction_step_mm = 0.1\n",
    )
    .unwrap();
    let mut d = presets::default_design();
    d.slot.count = 2;
    d.edges.radius_um[0] = 12.0;
    d.restriction.diameter_mm = 1.15;
    let w = limits.manufacturing.check(&d);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].text.contains("steps of 0.1 mm"), "{}", w[0].text);
    assert!(
        w[0].text.contains("either side are 1.1 and 1.2 mm"),
        "{}",
        w[0].text
    );
    // Saved and read back with the spec limits.
    let text = valve_designer::export::limits_toml(&limits).unwrap();
    assert_eq!(
        valve_designer::io::limits::from_toml(&text).unwrap(),
        limits
    );
    let e =
        valve_designer::io::limits::from_toml("[manufacturing]\nlapping_clearance_min_um = 9.0\n")
            .unwrap_err()
            .to_string();
    assert!(
        e.contains("manufacturing.lapping_clearance_min_um = 9: must not exceed"),
        "{e}"
    );
    let e = valve_designer::io::limits::from_toml("[manufacturing]\nsharp_edges = 1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("sharp_edges"), "{e}");
}

#[test]
fn report_lists_the_warnings_with_the_limits_in_force() {
    let bin = env!("CARGO_BIN_EXE_valve-designer");
    let dir = tempfile::tempdir().unwrap();
    let mut d = presets::default_design();
    d.edges.radius_um[2] = 14.0;
    let design = dir.path().join("d.toml");
    std::fs::write(&design, d.to_toml_string()).unwrap();
    let run = |extra: &[&str]| {
        let o = std::process::Command::new(bin)
            .args([
                "report",
                "--format",
                "json",
                "--design",
                design.to_str().unwrap(),
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["manufacturing_warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["rule"].as_str().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(&[]), ["sharp_edge", "single_slot"]);
    let spec = dir.path().join("limits.toml");
    std::fs::write(&spec, "[manufacturing]\nsharp_edge_max_um = 20.0\n").unwrap();
    assert_eq!(run(&["--spec", spec.to_str().unwrap()]), ["single_slot"]);
}

/// Pre-design gives the buildable design beside the exact one: σ on the rules' step,
/// the step below the exact σ, with that design's own figures.
#[test]
fn predesign_gives_the_buildable_design_and_its_figures() {
    use valve_designer::analysis::explore::predesign;
    let design = presets::load("rectangular-1.38").unwrap();
    let targets = predesign::Targets::default();
    let p = predesign::rectangular(
        &design,
        &targets,
        design.slot.small_base_mm,
        300,
        &valve_designer::analysis::Progress::default(),
    )
    .unwrap();
    let exact = p.design.unwrap().restriction.diameter_mm;
    let (b, row) = p.buildable.unwrap();
    let sigma = b.restriction.diameter_mm;
    assert!(
        (sigma / 0.05 - (sigma / 0.05).round()).abs() < 1e-9,
        "{sigma}"
    );
    // The step below the exact σ: the seized consumption it was sized for holds.
    assert!(sigma <= exact && exact - sigma < 0.05, "{sigma} vs {exact}");
    assert!(row.seized_m3_s <= targets.q_max_m3_s * (1.0 + 1e-9));
    assert!(
        ManufacturingRules::default()
            .check(&b)
            .iter()
            .all(|w| w.rule != "restriction_step")
    );
    // Its figures are that design's (the static analysis, independently).
    let a = valve_designer::analysis::analyze(
        &b.to_servo().unwrap(),
        None,
        None,
        &valve_designer::analysis::AnalysisOptions::default(),
    )
    .unwrap();
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(
        rel(
            row.speed_extension_m_s,
            a.figures.no_load_speed_extension_m_s
        ) < 1e-6
    );
    assert!(
        rel(
            row.speed_retraction_m_s,
            a.figures.no_load_speed_retraction_m_s
        ) < 1e-6
    );
    assert!(
        rel(
            row.seized_m3_s,
            b.to_servo().unwrap().seized_consumption_closed_m3_s()
        ) < 1e-12
    );
}
