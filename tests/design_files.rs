//! Design file format: round trip, presets, and every error path names the key, the value
//! and the allowed range.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::default_trait_access)]

use valve_designer::design::{Design, DesignError, EdgeIndex, Field, Param, presets};

fn default_text() -> String {
    presets::PRESETS[0].toml.to_string()
}

fn error_of(text: &str) -> String {
    match Design::from_toml_str(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from} not in the file");
    text.replacen(from, to, 1)
}

#[test]
fn every_preset_loads_and_validates() {
    assert_eq!(presets::PRESETS.len(), 5);
    for p in presets::PRESETS {
        let d = presets::load(p.name).unwrap();
        d.to_servo().unwrap();
    }
    assert_eq!(presets::default_design().name, "Trapezoid a=0.8 mm");
    let trapezoid = presets::load("trapezoid-a0.8").unwrap();
    assert!((trapezoid.large_base_mm() - 2.4).abs() < 1e-12);
}

#[test]
fn unknown_preset_lists_the_names() {
    let e = presets::load("nope").unwrap_err().to_string();
    assert!(
        e.contains("nope") && e.contains("trapezoid-a0.8") && e.contains("rectangular-1.38"),
        "{e}"
    );
}

#[test]
fn design_round_trips_through_toml() {
    for p in presets::PRESETS {
        let d = presets::load(p.name).unwrap();
        let text = d.to_toml_string();
        let back = Design::from_toml_str(&text).unwrap();
        assert_eq!(d, back, "{}", p.name);
    }
    let mut d = presets::default_design();
    d.fluid.density_kg_m3 = None;
    d.fluid.viscosity_cst = None;
    d.fluid.temperature_c = Some(-12.5);
    d.restriction.enabled = false;
    d.edges.overlap_um = [-5.0, 12.25, 30.0, 0.0];
    let back = Design::from_toml_str(&d.to_toml_string()).unwrap();
    assert_eq!(d, back);
}

#[test]
fn the_fixed_key_names_are_what_the_file_uses() {
    let text = presets::default_design().to_toml_string();
    for key in [
        "format_version",
        "name",
        "[fluid]",
        "density_kg_m3",
        "viscosity_cst",
        "[supply]",
        "supply_bar",
        "return_bar",
        "[slot]",
        "count",
        "small_base_mm",
        "full_open_area_mm2",
        "length_mm",
        "[edges]",
        "overlap_um",
        "radius_um",
        "diametral_clearance_um",
        "[flow]",
        "cq",
        "lambda_t",
        "[restriction]",
        "enabled",
        "diameter_mm",
        "[stroke]",
        "x_max_mm",
        "lever_ratio",
        "[jack]",
        "s1_mm2",
        "s2_mm2",
        "friction_ext_n",
        "friction_ret_n",
        "load_n",
    ] {
        assert!(text.contains(key), "{key} missing from\n{text}");
    }
}

#[test]
fn negative_width_names_key_value_and_range() {
    let e = error_of(&replace(
        &default_text(),
        "small_base_mm = 0.8",
        "small_base_mm = -0.2",
    ));
    assert!(
        e.contains("slot.small_base_mm = -0.2: must be in 0.1…3 mm"),
        "{e}"
    );
}

#[test]
fn large_base_below_zero_from_the_area_is_refused() {
    let e = error_of(&replace(
        &default_text(),
        "full_open_area_mm2 = 1.488",
        "full_open_area_mm2 = 0.2",
    ));
    assert!(e.contains("slot.full_open_area_mm2 = 0.2"), "{e}");
    assert!(e.contains("b = -0.3699"), "{e}");
    assert!(e.contains("0.3720"), "minimum area named: {e}");
}

#[test]
fn negative_clearance_is_refused() {
    let e = error_of(&replace(
        &default_text(),
        "diametral_clearance_um = 6.0",
        "diametral_clearance_um = -1.0",
    ));
    assert!(
        e.contains("edges.diametral_clearance_um = -1: must be in 0…20 µm"),
        "{e}"
    );
}

#[test]
fn zero_slot_length_is_refused() {
    let e = error_of(&replace(
        &default_text(),
        "length_mm = 0.93",
        "length_mm = 0.0",
    ));
    assert!(e.contains("slot.length_mm = 0: must be in 0.1…5 mm"), "{e}");
}

#[test]
fn overlap_beyond_the_stroke_is_refused() {
    let text = replace(&default_text(), "x_max_mm = 0.93", "x_max_mm = 0.1");
    let text = replace(
        &text,
        "overlap_um = [20.0, 20.0, 20.0, 20.0]",
        "overlap_um = [20.0, 100.0, 20.0, 20.0]",
    );
    let e = error_of(&text);
    assert!(
        e.contains(
            "edges.overlap_um[1] = 100: edge b: |overlap| must be below the stroke x_max = 100 µm"
        ),
        "{e}"
    );
    let e = error_of(&replace(
        &default_text(),
        "overlap_um = [20.0, 20.0, 20.0, 20.0]",
        "overlap_um = [20.0, 20.0, 150.0, 20.0]",
    ));
    assert!(
        e.contains("edges.overlap_um[2] = 150: must be in -50…100 µm"),
        "{e}"
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    let e = error_of(&replace(&default_text(), "cq = 0.7", "cq = nan"));
    assert!(
        e.contains("flow.cq = NaN: must be a finite number in 0.5…1"),
        "{e}"
    );
    let e = error_of(&replace(&default_text(), "s1_mm2 = 500.0", "s1_mm2 = inf"));
    assert!(e.contains("jack.s1_mm2 = inf"), "{e}");
}

#[test]
fn missing_table_is_named() {
    let text = default_text();
    let start = text.find("[jack]").unwrap();
    let e = error_of(&text[..start]);
    assert!(e.contains("missing field `jack`"), "{e}");
}

#[test]
fn unknown_key_is_named_with_line_and_column() {
    let e = error_of(&replace(
        &default_text(),
        "cq = 0.7",
        "cq = 0.7\nbogus_key = 1.0",
    ));
    assert!(e.contains("unknown field `bogus_key`"), "{e}");
    assert!(e.contains("line "), "{e}");
}

#[test]
fn syntax_error_shows_line_and_column() {
    let e = error_of(&replace(&default_text(), "cq = 0.7", "cq = = 0.7"));
    assert!(e.contains("line 25, column"), "{e}");
}

#[test]
fn fluid_must_be_one_of_the_two_forms() {
    let text = replace(
        &default_text(),
        "viscosity_cst = 25.0",
        "viscosity_cst = 25.0\ntemperature_c = 20.0",
    );
    let e = error_of(&text);
    assert!(
        e.contains("fluid = { temperature_c = 20, density_kg_m3 = 850, viscosity_cst = 25 }"),
        "{e}"
    );
    assert!(
        e.contains("give either temperature_c, or density_kg_m3 and viscosity_cst"),
        "{e}"
    );
    let e = error_of(&replace(&default_text(), "viscosity_cst = 25.0", ""));
    assert!(e.contains("give either temperature_c"), "{e}");
}

#[test]
fn slot_needs_exactly_one_of_large_base_and_area() {
    let e = error_of(&replace(
        &default_text(),
        "full_open_area_mm2 = 1.488",
        "full_open_area_mm2 = 1.488\nlarge_base_mm = 2.4",
    ));
    assert!(e.contains("not both"), "{e}");
}

#[test]
fn supply_must_exceed_return_and_version_must_match() {
    let e = error_of(&replace(
        &default_text(),
        "return_bar = 0.0",
        "return_bar = 40.0",
    ));
    assert!(
        e.contains("supply.supply_bar = 35: must be above supply.return_bar = 40 bar"),
        "{e}"
    );
    let e = error_of(&replace(
        &default_text(),
        "format_version = 1",
        "format_version = 7",
    ));
    assert!(e.contains("format_version = 7: must be 1"), "{e}");
}

#[test]
fn all_problems_are_reported_at_once_and_located_by_key() {
    let text = replace(&default_text(), "cq = 0.7", "cq = 3.0");
    let text = replace(&text, "lever_ratio = 3.0", "lever_ratio = -1.0");
    match Design::from_toml_str(&text) {
        Err(DesignError::Invalid(errors)) => {
            assert_eq!(errors.0.len(), 2, "{errors}");
            assert!(errors.for_key(Param::Cq).is_some());
            assert!(errors.for_key(Param::LeverRatio).is_some());
            assert!(errors.for_key(Param::LoadN).is_none());
        }
        other => panic!("{other:?}"),
    }
    let text = replace(
        &default_text(),
        "radius_um = [0.0, 0.0, 0.0, 0.0]",
        "radius_um = [0.0, 0.0, -3.0, 0.0]",
    );
    match Design::from_toml_str(&text) {
        Err(DesignError::Invalid(errors)) => {
            assert_eq!(
                errors.for_key(Field::RadiusUm).unwrap().key.to_string(),
                "edges.radius_um[2]"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn temperature_form_uses_mil_h_83282() {
    let mut d = presets::default_design();
    d.fluid = valve_designer::design::FluidSection {
        temperature_c: Some(-40.0),
        ..Default::default()
    };
    let servo = d.to_servo().unwrap();
    assert!((servo.fluid.viscosity_m2_s - 2000e-6).abs() < 1e-9);
    assert!((servo.fluid.density_kg_m3 - 894.0).abs() < 1e-9);
    d.fluid.temperature_c = Some(120.0);
    let e = d.to_servo().unwrap_err().to_string();
    assert!(
        e.contains("fluid.temperature_c = 120: must be in -40…110 °C"),
        "{e}"
    );
}

#[test]
fn dynamics_table_is_optional_round_trips_and_is_validated() {
    let base = presets::default_design();
    assert!(base.dynamics.is_none());
    assert_eq!(
        base.dynamics_or_default().model,
        valve_designer::model::closed_loop::ModelKind::QuasiStatic
    );
    let text = format!(
        "{}\n[dynamics]\nmodel = \"dynamic\"\nmass_kg = 7.5\n",
        default_text()
    );
    let d = Design::from_toml_str(&text).unwrap();
    let dy = d.dynamics.clone().unwrap();
    assert_eq!(
        dy.model,
        valve_designer::model::closed_loop::ModelKind::Dynamic
    );
    assert_eq!(dy.mass_kg, 7.5);
    assert_eq!(
        dy.bulk_modulus_bar, 10_000.0,
        "unspecified keys take the SPEC defaults"
    );
    assert_eq!(Design::from_toml_str(&d.to_toml_string()).unwrap(), d);
    let e = error_of(&format!(
        "{}\n[dynamics]\nmodel = \"fast\"\n",
        default_text()
    ));
    assert!(e.contains("unknown variant `fast`"), "{e}");
    let e = error_of(&format!("{}\n[dynamics]\nmass_kg = 0.0\n", default_text()));
    assert!(
        e.contains("dynamics.mass_kg = 0: must be in 0.01…1000 kg"),
        "{e}"
    );
}

#[test]
fn invalid_intervals_mark_where_a_slider_makes_no_geometry() {
    // a = 0.8 mm over h = 0.93 mm (SPEC E2): S_max below n·a·h/2 = 0.372 mm² gives b < 0,
    // above (a + 6)·h/2 = 3.162 mm² b beyond its 6 mm.
    let d = presets::default_design();
    let r = valve_designer::design::ranges::FULL_OPEN_AREA_MM2;
    let bad = d.invalid_intervals(Param::FullOpenAreaMm2, r.min, r.max, 48);
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(
        (bad[0].0 - r.min).abs() < 1e-12 && (bad[0].1 - 0.372).abs() < 0.002,
        "{bad:?}"
    );
    assert!(
        (bad[1].0 - 3.162).abs() < 0.002 && (bad[1].1 - r.max).abs() < 1e-12,
        "{bad:?}"
    );
    // The current value is valid, and the small base is fine everywhere that keeps b ≥ 0.
    assert!(bad[0].1 < d.full_open_area_mm2() && d.full_open_area_mm2() < bad[1].0);
    let a = valve_designer::design::ranges::SMALL_BASE_MM;
    let bad_a = d.invalid_intervals(Param::SmallBaseMm, a.min, a.max, 200);
    // b = 2·S_max/(n·h) − a ≥ 0 ⇒ a ≤ 3.2 mm: inside the range, all valid.
    assert!(bad_a.is_empty(), "{bad_a:?}");
    // An overlap must stay below x_max = 930 µm: the whole overlap range is valid.
    let o = valve_designer::design::ranges::OVERLAP_UM;
    assert!(
        d.invalid_intervals(Param::Overlap(EdgeIndex::A), o.min, o.max, 50)
            .is_empty()
    );
}

#[test]
fn backup_and_tandem_tables_read_with_their_defaults_and_errors() {
    let mut bare = presets::load(presets::PRESETS[0].name).unwrap();
    bare.backup = None;
    let base = bare.to_toml_string();
    // One overlap for the four edges, the rest SPEC §13 defaults.
    let d = valve_designer::design::Design::from_toml_str(&format!(
        "{base}\n[backup]\noverlap_um = 300.0\n\n[tandem]\ndesync_um = 12.0\n\n[tandem.body2.flow]\ncq = 0.68\n"
    ))
    .unwrap();
    let b = d.backup.as_ref().unwrap();
    assert_eq!(b.overlap_um, [300.0; 4]);
    assert_eq!(b.diametral_clearance_um, 8.0);
    assert_eq!((b.spring_preload_n, b.spring_rate_n_per_mm), (50.0, 10.0));
    assert_eq!(d.desync_um(), 12.0);
    let body2 = d.body2();
    assert_eq!(body2.flow.cq, 0.68);
    assert_eq!(body2.edges, d.edges, "only what is overridden differs");
    let servo = d.to_servo().unwrap();
    let backup = servo.backup.unwrap();
    assert!((backup.stroke_m() - 2.0 * servo.valve.x_max_m).abs() < 1e-15);
    assert_eq!(
        backup.valve.slot, servo.valve.slot,
        "the primary slot by default"
    );
    // Round trip.
    let again = valve_designer::design::Design::from_toml_str(&d.to_toml_string()).unwrap();
    assert_eq!(again, d);
    // Errors name the key, the value and what is allowed.
    let err = |extra: &str| {
        valve_designer::design::Design::from_toml_str(&format!("{base}\n{extra}"))
            .unwrap_err()
            .to_string()
    };
    let e = err("[backup]\noverlap_um = [250.0, 10.0, 250.0, 250.0]\n");
    assert!(
        e.contains("backup.overlap_um[1] = 10: edge b: must be at least the primary overlap"),
        "{e}"
    );
    let e = err("[tandem]\ndesync_um = 150.0\n");
    assert!(
        e.contains("tandem.desync_um = 150: must be in -100…100 µm"),
        "{e}"
    );
    let e = err("[tandem.body2.edges]\noverlap_mm = [1.0, 1.0, 1.0, 1.0]\n");
    assert!(e.contains("unknown field `overlap_mm`"), "{e}");
    let e = err("[tandem.body2.flow]\ncq = 3.0\n");
    assert!(
        e.contains("tandem.body2.flow.cq = 3: must be in 0.5…1"),
        "{e}"
    );
    // The one back-up stage must suit body 2's own overlaps too.
    let e = err(
        "[backup]\noverlap_um = 60.0\n\n[tandem.body2.edges]\noverlap_um = [20.0, 20.0, 80.0, 20.0]\n",
    );
    assert!(
        e.contains("backup.overlap_um[2] = 60: edge c: must be at least the primary overlap edges.overlap_um[2] = 80 µm (body 2's"),
        "{e}"
    );
}

#[test]
fn a_profile_slot_reads_validates_and_equals_the_trapezoid_for_two_vertices() {
    use valve_designer::analysis::statics::curves::static_curves;
    let trapezoid = presets::default_design();
    let mut profile = trapezoid.clone();
    profile.slot.set_profile(vec![
        [0.0, 0.8],
        [trapezoid.slot.length_mm, trapezoid.large_base_mm()],
    ]);
    let text = profile.to_toml_string();
    assert!(text.contains("profile_mm = ["), "{text}");
    assert!(!text.contains("small_base_mm"), "one form only: {text}");
    let read = Design::from_toml_str(&text).unwrap();
    assert_eq!(read, profile);
    // The same valve: every curve equal to the last bit.
    let a = static_curves(&trapezoid.to_servo().unwrap(), 81).unwrap();
    let b = static_curves(&read.to_servo().unwrap(), 81).unwrap();
    assert_eq!(a.load_flow_m3_s, b.load_flow_m3_s);
    assert_eq!(a.leakage_m3_s, b.leakage_m3_s);
    assert_eq!(a.speed_m_s, b.speed_m_s);
    assert!((read.full_open_area_mm2() - trapezoid.full_open_area_mm2()).abs() < 1e-12);
    // A three-vertex profile is another valve.
    let mut three = profile.clone();
    three
        .slot
        .set_profile(vec![[0.0, 0.8], [0.4, 0.9], [0.93, 2.4]]);
    let c = static_curves(&three.to_servo().unwrap(), 81).unwrap();
    assert!(c.speed_m_s[60] < a.speed_m_s[60] - 1e-3);

    // Errors name the vertex, its value and the rule.
    // The preset's file with its bases replaced by a profile.
    let base = replace(
        &default_text(),
        "small_base_mm = 0.8\nfull_open_area_mm2 = 1.488\nlength_mm = 0.93\n",
        "PROFILE\n",
    );
    let written =
        Design::from_toml_str(&base.replace("PROFILE", "profile_mm = [[0.0, 0.8], [0.93, 2.4]]"))
            .unwrap();
    assert_eq!(written.slot.profile_mm.as_ref().unwrap().len(), 2);
    let err = |profile: &str| error_of(&base.replace("PROFILE", profile));
    let e = err("profile_mm = [[0.0, 0.8]]");
    assert!(
        e.contains("slot.profile_mm = 1 vertices: must have 2…9 vertices"),
        "{e}"
    );
    let e = err("profile_mm = [[0.1, 0.8], [0.93, 2.4]]");
    assert!(
        e.contains("slot.profile_mm[0] = [0.1, 0.8]: the first vertex is at s = 0"),
        "{e}"
    );
    let e = err("profile_mm = [[0.0, 0.8], [0.5, 1.0], [0.4, 2.4]]");
    assert!(
        e.contains("slot.profile_mm[2] = [0.4, 2.4]: s must increase"),
        "{e}"
    );
    let e = err("profile_mm = [[0.0, 0.8], [0.93, -0.1]]");
    assert!(
        e.contains("slot.profile_mm[1] = [0.93, -0.1]: width must be in 0…"),
        "{e}"
    );
    let e = err("profile_mm = [[0.0, 0.8], [0.93, 2.4]]\nsmall_base_mm = 0.8");
    assert!(e.contains("profile_mm replaces small_base_mm"), "{e}");
}
