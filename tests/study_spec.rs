//! The study's whole specification and its defaults (SPEC §18, issue 33): Tables 3–4 in
//! the presets, the rated flow against its closed form, the input-load items, the
//! declared items stated from a limits file and never counted by the Monte Carlo, and
//! the pump budget as the study counts it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use valve_designer::analysis::explore::montecarlo::{McOptions, sample_sheet};
use valve_designer::analysis::spec::{SpecItem, Verdict};
use valve_designer::analysis::statics::figures::{RATED_FLOW_DROP_PA, rated_flow_m3_s};
use valve_designer::analysis::{self, EvaluateOptions, Progress, SpecLimits};
use valve_designer::design::{Design, presets};
use valve_designer::io::reference::default_reference;

fn sheet(design: &Design, limits: &SpecLimits) -> Vec<SpecItem> {
    analysis::evaluate(
        design,
        &default_reference(),
        &valve_designer::analysis::dynamics::templates::Template::provisional_default(),
        &EvaluateOptions::statics(limits),
        &Progress::default(),
    )
    .unwrap()
    .analysis
    .spec
}

fn item<'a>(s: &'a [SpecItem], id: &str) -> &'a SpecItem {
    s.iter()
        .find(|i| i.id == id)
        .unwrap_or_else(|| panic!("no item {id}"))
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap()
}

fn report_json(args: &[&str]) -> serde_json::Value {
    let o = cli(&[&["report", "--format", "json", "--no-to-pass"], args].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn row<'a>(r: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    r["spec"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["id"] == id)
        .unwrap_or_else(|| panic!("no row {id}"))
}

#[test]
fn every_preset_carries_table_4s_seals_and_the_tandem_as_built_table_3s_areas() {
    for p in presets::PRESETS {
        let d = presets::load(p.name).unwrap();
        for body in [&d, &d.body2()] {
            assert_eq!(
                (body.jack.friction_ext_n, body.jack.friction_ret_n),
                (30.0, 60.0),
                "{}: Table 4 gives 3 / 6 daN per body",
                p.name
            );
        }
    }
    let t = presets::load("tandem-as-built").unwrap();
    assert_eq!(
        (t.jack.s1_mm2, t.jack.s2_mm2),
        (497.57, 317.0),
        "upper body"
    );
    let lower = t.body2();
    assert_eq!((lower.jack.s1_mm2, lower.jack.s2_mm2), (506.53, 317.06));
    // The 2-body reversibility is both bodies' own blocked force, P·(S1 upper + S1 lower)
    // at full opening (the covered edges' leakage takes a few mN off it).
    let s = sheet(&t, &SpecLimits::default());
    let ext = item(&s, "reversibility_extension").value.unwrap();
    let by_hand_dan = 35e5 * (497.57 + 506.53) * 1e-6 / 10.0;
    assert!((ext - by_hand_dan).abs() < 0.01, "{ext} vs {by_hand_dan}");
    // With one circuit lost the upper body alone gives 174.1 daN: short of the study's
    // per-body half, 175 daN.
    let lost = item(&s, "one_body_reversibility_extension");
    assert!(
        (lost.value.unwrap() - 35e5 * 497.57e-6 / 10.0).abs() < 0.01,
        "{lost:?}"
    );
    assert_eq!(lost.verdict, Verdict::Fail);
    let o = cli(&["presets"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("tandem-as-built"));
}

#[test]
fn the_rated_flow_of_a_sharp_clearance_free_valve_is_the_closed_form() {
    // Rectangular slot, no overlap, no clearance, sharp: at +x_max edges b and d are
    // open over the whole slot, a and c covered and sealed. Two equal orifices in series
    // share the 70 bar: Q = C_q·w·x_max·sqrt(ΔP/ρ) (fully turbulent there: 2λ/λ_t ≈ 80).
    let mut d = presets::load("rectangular-1.38").unwrap();
    d.edges.overlap_um = [0.0; 4];
    d.edges.radius_um = [0.0; 4];
    d.edges.diametral_clearance_um = 0.0;
    d.backup = None;
    let servo = d.to_servo().unwrap();
    let area_m2 = f64::from(d.slot.count) * 1.38e-3 * servo.valve.x_max_m;
    let closed = 0.7 * area_m2 * (RATED_FLOW_DROP_PA / servo.fluid.density_kg_m3).sqrt();
    let q = rated_flow_m3_s(&servo).unwrap();
    assert!((q - closed).abs() < 1e-9 * closed, "{q} vs {closed}");
    // The supply restriction takes no part: the same with it switched off.
    let mut open = d.clone();
    open.restriction.enabled = false;
    assert_eq!(rated_flow_m3_s(&open.to_servo().unwrap()).unwrap(), q);
}

#[test]
fn the_report_carries_the_input_load_the_rated_flow_the_declared_rows_and_the_seals() {
    let r = report_json(&["--preset", "trapezoid-a0.8"]);
    for id in ["input_load", "one_body_input_load"] {
        let i = row(&r, id);
        assert_eq!(i["unit"], "N", "{i}");
        let v = i["value"].as_f64().unwrap();
        // Both spools' jets at 69° and 1 N each, over G = 3: about 1 N, under the 3 N.
        assert!(v > 2.0 / 3.0 && v < 3.0, "{id}: {v}");
        assert_eq!(i["status"], "PASS", "{i}");
        assert!(i["value_text"].as_str().unwrap().contains("assumed θ = 69"));
    }
    let q = row(&r, "rated_flow_70bar");
    assert_eq!(q["status"], "INFO");
    assert!(q["pass"].is_null());
    assert!(
        (q["value"].as_f64().unwrap() - r["rated_flow_70bar_l_min"].as_f64().unwrap()).abs() < 1e-9
    );
    for id in ["filter", "external_leakage", "lever_loads"] {
        let i = row(&r, id);
        assert_eq!(i["status"], "DECLARED", "{i}");
        assert!(i["pass"].is_null());
    }
    let j = &r["jack"];
    for b in ["body1", "body2"] {
        assert_eq!(j[b]["seal_friction_n"]["extension"], 30.0);
        assert_eq!(j[b]["seal_friction_n"]["retraction"], 60.0);
    }
    assert_eq!(j["assumed_jet_angle_deg"], 69.0);
}

#[test]
fn a_statement_turns_a_declared_row_stated_and_a_wrong_one_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let limits = dir.path().join("limits.toml");
    std::fs::write(
        &limits,
        "[declared.filter]\ntext = \"Pall HC9600, 100 µm absolute\"\nvalue = 100.0\nunit = \"µm\"\n",
    )
    .unwrap();
    let r = report_json(&[
        "--preset",
        "trapezoid-a0.8",
        "--spec",
        limits.to_str().unwrap(),
    ]);
    let f = row(&r, "filter");
    assert_eq!(f["status"], "STATED", "{f}");
    assert!(f["pass"].is_null());
    assert!(f["value_text"].as_str().unwrap().starts_with("Pall HC9600"));
    assert_eq!(row(&r, "lever_loads")["status"], "DECLARED");
    std::fs::write(&limits, "[declared.pump]\ntext = \"x\"\n").unwrap();
    let o = cli(&[
        "report",
        "--preset",
        "trapezoid-a0.8",
        "--spec",
        limits.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("declared.pump") && e.contains("filter | external_leakage | lever_loads"),
        "{e}"
    );
}

#[test]
fn the_monte_carlo_never_counts_the_unjudged_rows() {
    let mut limits = SpecLimits::default();
    limits.declared.insert(
        "filter".into(),
        valve_designer::analysis::spec::declared::Statement {
            text: "100 µm".into(),
            ..Default::default()
        },
    );
    let options = McOptions {
        limits,
        ..McOptions::default()
    };
    let s = sample_sheet(&presets::default_design(), &default_reference(), &options).unwrap();
    assert!(
        s.iter().all(|i| i.verdict.is_judged()),
        "{:?}",
        s.iter().map(|i| i.id).collect::<Vec<_>>()
    );
    assert!(s.iter().any(|i| i.id == "input_load"));
    assert!(!s.iter().any(|i| {
        [
            "rated_flow_70bar",
            "filter",
            "external_leakage",
            "lever_loads",
        ]
        .contains(&i.id)
    }));
}

#[test]
fn the_pump_budget_as_the_study_counts_it() {
    // §4.5.2: σ 1.25 mm, 4.7 L/min measured when seized, four servos on the 6 L/min pump
    // (three main and the tail): 1.3 L/min left, 0.433 L/min and ≈ 14.4 mm/s each.
    let mut d = presets::default_design();
    d.restriction.diameter_mm = 1.25;
    let limits = SpecLimits {
        seized_consumption_measured_l_min: Some(4.7),
        ..SpecLimits::default()
    };
    assert_eq!(limits.servos_per_pump, 4);
    let s = sheet(&d, &limits);
    let p = item(&s, "pump_flow_budget");
    let each_l_min = (6.0 - 4.7) / 3.0;
    let speed = each_l_min / 60e3 / (d.jack.s1_mm2 * 1e-6) * 1e3;
    assert!((p.value.unwrap() - speed).abs() < 1e-9, "{p:?}");
    assert!((14.0..15.0).contains(&speed), "{speed}");
    assert!(
        p.value_text.contains("1.30 L/min left") && p.value_text.contains("0.433 L/min each"),
        "{}",
        p.value_text
    );
    assert!(p.value_text.contains("measured"), "{}", p.value_text);
}

#[test]
fn the_re_tuned_one_body_load_puts_the_selected_design_inside_the_studys_ratio() {
    let s = sheet(&presets::default_design(), &SpecLimits::default());
    let r = item(&s, "one_body_speed_ratio");
    assert_eq!(r.verdict, Verdict::Pass, "{r:?}");
    let v = r.value.unwrap();
    assert!((3.3..3.7).contains(&v), "the middle of 3…4: {v}");
}

/// E22 by hand on one open edge pair: a sharp, clearance-free valve with the restriction
/// off, at full opening, where edge b meters Ps → P1 and edge d P2 → R (a and c covered
/// and sealed); each jet gives `F = 2·C_qi·A·|Δp|·cos θ = ρ·|Q|·u·cos θ`, towards −X.
#[test]
fn the_flow_force_of_the_open_edges_is_e22_by_hand() {
    use valve_designer::model::orifice::Edge;
    let mut d = presets::default_design();
    d.edges.diametral_clearance_um = 0.0;
    d.restriction.enabled = false;
    d.backup = None;
    let servo = d.to_servo().unwrap();
    let x = servo.valve.x_max_m;
    let bridge = servo.bridge_at(x);
    let stall = bridge.solve_blocked(None).unwrap();
    let m = bridge.solve_motion(&servo.jack, 0.0, &stall, None).unwrap();
    let rho = servo.fluid.density_kg_m3;
    let cos = 69f64.to_radians().cos();
    let jet = |edge: Edge, dp: f64| {
        let q = bridge.edges[edge as usize].flow(dp, rho).flow_m3_s;
        rho * q.abs() * (2.0 * dp.abs() / rho).sqrt() * cos
    };
    let f_b = jet(Edge::B, m.ps_pa - m.p1_pa);
    let f_d = jet(Edge::D, m.p2_pa - servo.return_pa);
    let f = servo.spool_flow_force_n(x, 69.0).unwrap();
    assert!(
        (f + f_b + f_d).abs() < 1e-9 * f.abs(),
        "{f} vs {}",
        -(f_b + f_d)
    );
    // The textbook form with the limit coefficient: 2·C_q·A·Δp·cos θ (fully turbulent
    // there, so C_qi = C_q).
    let a = servo.valve.edge_geometry(Edge::B, x).area_m2;
    let textbook = 2.0 * 0.7 * a * (m.ps_pa - m.p1_pa) * cos;
    assert!(
        (f_b - textbook).abs() < 1e-6 * textbook,
        "{f_b} vs {textbook}"
    );
    // At rest every edge is covered: no jet force.
    assert_eq!(servo.spool_flow_force_n(0.0, 69.0).unwrap(), 0.0);
    // The lever sees the two spools' jets and frictions over G (the workflow's curve).
    let load = valve_designer::analysis::statics::input_load::input_load(&d, 21).unwrap();
    let full = load.nominal_n.last().copied().unwrap();
    assert!((full - (2.0 * f.abs() + 2.0) / 3.0).abs() < 1e-9, "{full}");
}

/// The shipped stand-in reference is the a = 0.6 mm preset's own speed gain at today's
/// seals (SPEC §8): regenerated with Table 4's, it must not drift from the preset.
#[test]
fn the_shipped_stand_in_is_the_a06_presets_own_curve() {
    use valve_designer::analysis::statics::curves::static_curves;
    let r = default_reference();
    let d = presets::load(presets::REFERENCE_STAND_IN_PRESET).unwrap();
    let c = static_curves(&d.to_servo().unwrap(), r.opening_pct.len()).unwrap();
    assert_eq!(c.opening_pct.len(), r.opening_pct.len());
    for k in 0..c.opening_pct.len() {
        assert!((c.opening_pct[k] - r.opening_pct[k]).abs() < 1e-6);
        // The CSV keeps 10 significant figures.
        assert!(
            (c.speed_m_s[k] - r.speed_m_s[k]).abs() < 1e-9,
            "at {} %: {} vs {} m/s",
            c.opening_pct[k],
            c.speed_m_s[k],
            r.speed_m_s[k]
        );
    }
}
