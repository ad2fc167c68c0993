//! The adapted valve (SPEC §17, E20): chamber 2's own slot `[slot.chamber2]` — the file,
//! its validation, the model's identity with the one-slot valve when the two slots are
//! equal, the study's jack with a symmetric and an adapted valve, the rest force at null
//! and the DOE keys. Its curves against an independent implementation are in
//! `independent_reference.rs`.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::analysis::statics::figures::{FigureOptions, Figures, figures};
use valve_designer::design::{Design, DesignError, DesignKey, presets};
use valve_designer::model::Edge;

fn design_file(path: &str) -> Design {
    Design::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn figures_of(d: &Design) -> Figures {
    let servo = d.to_servo().unwrap();
    let curves = static_curves(&servo, 101).unwrap();
    figures(&servo, &curves, &FigureOptions::default()).unwrap()
}

/// Chamber 2's slot equal to `[slot]`: exactly (bit for bit) the one-slot valve's curves
/// and figures, on the SPEC base, the random designs of the independent reference and a
/// profile slot.
#[test]
fn a_chamber_2_slot_equal_to_the_slot_gives_exactly_the_one_slot_curves() {
    let mut designs: Vec<Design> = [
        "base", "random-1", "random-2", "random-3", "random-4", "random-5",
    ]
    .iter()
    .map(|n| design_file(&format!("tests/reference/{n}.toml")))
    .collect();
    let mut profile = presets::default_design();
    profile
        .slot
        .set_profile(vec![[0.0, 0.8], [0.4, 1.5], [0.93, 2.4]]);
    designs.push(profile);
    for one in designs {
        let mut two = one.clone();
        two.slot.chamber2 = Some(Box::new(one.slot.with_widths_scaled(1.0)));
        let (s1, s2) = (one.to_servo().unwrap(), two.to_servo().unwrap());
        assert!(s2.valve.chamber2_slot.is_some());
        let (c1, c2) = (
            static_curves(&s1, 101).unwrap(),
            static_curves(&s2, 101).unwrap(),
        );
        assert_eq!(c1, c2, "{}", one.name);
        assert_eq!(figures_of(&one), figures_of(&two), "{}", one.name);
    }
}

/// The model meters c and d through chamber 2's slot and a and b through chamber 1's.
#[test]
fn each_edge_takes_its_chambers_slot() {
    let mut d = presets::default_design();
    let symmetric = d.to_servo().unwrap();
    d.adapt_chamber2_to_jack();
    let adapted = d.to_servo().unwrap();
    let alpha = d.jack.s1_mm2 / d.jack.s2_mm2;
    let x = 0.5e-3;
    for edge in Edge::ALL {
        let a0 = symmetric.valve.edge_geometry(edge, x).area_m2;
        let a1 = adapted.valve.edge_geometry(edge, x).area_m2;
        let expected = match edge {
            Edge::A | Edge::B => a0,
            Edge::C | Edge::D => a0 / alpha,
        };
        assert!(
            (a1 - expected).abs() <= 1e-12 * a0,
            "{edge:?}: {a1} vs {expected}"
        );
    }
    let [s1max, s2max] = adapted.valve.full_open_areas_m2();
    assert!((s1max / s2max - alpha).abs() < 1e-12);
}

/// The study's jack (S1/S2 = 1.58): the adapted valve's no-load speeds are closer to
/// symmetric than the symmetric valve's, and after centring on its zero-force opening its
/// rest force at null is 0 (it is (Ps/2)·(S1 − S2) before: each chamber's null pressure
/// is set by its own pair of edges, whatever their slot).
#[test]
fn the_adapted_valve_of_the_studys_jack_is_more_symmetric_and_pushes_nothing_at_rest() {
    let symmetric = presets::default_design();
    let mut adapted = symmetric.clone();
    adapted.adapt_chamber2_to_jack();
    let (fs, fa) = (figures_of(&symmetric), figures_of(&adapted));
    let asym = |f: &Figures| (f.no_load_speed_extension_m_s - f.no_load_speed_retraction_m_s).abs();
    assert!(
        asym(&fa) < 0.5 * asym(&fs),
        "|v_ext| − |v_ret|: adapted {:.2} mm/s, symmetric {:.2} mm/s",
        asym(&fa) * 1e3,
        asym(&fs) * 1e3
    );
    // Both rest on a force: the slots alone do not move the null pressures.
    for f in [&fs, &fa] {
        assert!(f.rest_force_n > 100.0, "rest force {} N", f.rest_force_n);
        assert!(f.zero_force_opening_m.unwrap() < 0.0);
    }
    // Centred on its zero-force opening, the adapted valve pushes nothing at rest.
    let x0_mm = fa.zero_force_opening_m.unwrap() * 1e3;
    adapted.centre_on_opening(x0_mm);
    let centred = figures_of(&adapted);
    assert!(
        centred.rest_force_n.abs() < 1e-3,
        "rest force {} N after centring on {x0_mm} mm",
        centred.rest_force_n
    );
    assert!(centred.zero_force_opening_m.unwrap().abs() < 1e-9);
    // Centring trades some of the speeds' symmetry for the null: with Table 4's seals
    // (30 / 60 N) 2.83 mm/s apart against the symmetric valve's 5.51 (1.04 uncentred).
    assert!(
        asym(&centred) < 0.6 * asym(&fs),
        "centred {} vs symmetric {} mm/s (adapted {})",
        asym(&centred) * 1e3,
        asym(&fs) * 1e3,
        asym(&fa) * 1e3
    );
}

/// The rest force at null is the blocked-ports force at X = 0: with equal overlaps and
/// a sharp symmetric bridge, P1 = P2 = Ps/2 there, so it is (Ps/2)·(S1 − S2).
#[test]
fn the_rest_force_of_a_symmetric_bridge_is_half_the_supply_on_the_area_difference() {
    let d = presets::default_design();
    let servo = d.to_servo().unwrap();
    let blocked = servo.bridge_at(0.0).solve_blocked(None).unwrap();
    let f = figures_of(&d);
    let expected = 0.5 * blocked.ps_pa * (servo.jack.s1_m2 - servo.jack.s2_m2);
    assert!(
        (f.rest_force_n - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        f.rest_force_n
    );
}

/// `[slot.chamber2]` reads and writes back, after `[slot]`.
#[test]
fn the_chamber_2_table_round_trips_through_the_file() {
    for path in [
        "tests/reference_adapted/study-adapted.toml",
        "tests/reference_adapted/adapted-3.toml",
    ] {
        let d = design_file(path);
        let text = d.to_toml_string();
        assert!(text.contains("[slot.chamber2]"), "{text}");
        assert_eq!(Design::from_toml_str(&text).unwrap(), d, "{path}");
    }
}

/// Chamber 2's table is validated as `[slot]` is, each problem named by its key.
#[test]
fn a_bad_chamber_2_slot_is_refused_by_key_value_and_range() {
    let base = std::fs::read_to_string("tests/reference_adapted/study-adapted.toml").unwrap();
    let cases = [
        (
            "small_base_mm = 0.5072",
            "small_base_mm = 4.0",
            "slot.chamber2.small_base_mm",
        ),
        (
            "count = 1\nsmall_base_mm = 0.5072",
            "count = 7\nsmall_base_mm = 0.5072",
            "slot.chamber2.count",
        ),
        (
            "full_open_area_mm2 = 0.943392",
            "full_open_area_mm2 = 40.0",
            "slot.chamber2.full_open_area_mm2",
        ),
    ];
    for (from, to, key) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let Err(DesignError::Invalid(errors)) = Design::from_toml_str(&text) else {
            panic!("{key}: accepted");
        };
        let e = errors
            .for_key(DesignKey::parse(key).unwrap())
            .unwrap_or_else(|| panic!("{key}: {errors}"));
        let line = e.to_string();
        assert!(line.contains(key), "{line}");
        // Chamber 1's keys are not blamed.
        assert!(
            errors
                .for_key(DesignKey::parse(&key.replace("chamber2.", "")).unwrap())
                .is_none(),
            "{errors}"
        );
    }
    // A nested table, and an unknown key, are refused when the file is read.
    let nested = format!(
        "{base}\n[slot.chamber2.chamber2]\ncount = 1\nsmall_base_mm = 0.5\nlarge_base_mm = 0.5\nlength_mm = 0.93\n"
    );
    let err = Design::from_toml_str(&nested).unwrap_err().to_string();
    assert!(err.contains("chamber2"), "{err}");
    let unknown = base.replacen(
        "length_mm = 0.93\n\n[edges]",
        "length_mm = 0.93\nwidth_mm = 1.0\n\n[edges]",
        1,
    );
    assert_ne!(unknown, base);
    let err = Design::from_toml_str(&unknown).unwrap_err().to_string();
    assert!(err.contains("width_mm"), "{err}");
}

/// The DOE and Monte Carlo keys `slot.chamber2.*`: absent from a one-slot design, and
/// setting one gives chamber 2 its own slot, a copy of `[slot]` with that value.
#[test]
fn the_chamber_2_keys_are_design_parameters() {
    use valve_designer::design::Param;
    let mut d = presets::default_design();
    assert!(!d.gives(Param::Chamber2SmallBaseMm));
    d.set_parameter("slot.chamber2.small_base_mm", 0.6).unwrap();
    let c2 = d.slot.chamber2.as_deref().unwrap();
    assert_eq!(c2.small_base_mm, 0.6);
    assert_eq!(c2.full_open_area_mm2, d.slot.full_open_area_mm2);
    assert_eq!(
        d.slot.small_base_mm,
        presets::default_design().slot.small_base_mm
    );
    assert!(d.gives(Param::Chamber2SmallBaseMm));
    assert!(d.validate().is_ok());
    let keys: Vec<String> = d.numeric_parameters().into_iter().map(|(k, _)| k).collect();
    assert!(
        keys.contains(&"slot.chamber2.small_base_mm".to_string()),
        "{keys:?}"
    );
}

/// Chamber 2's slot in the rest of the tools: the shop's slot-count rule, the
/// parameters a recording and a comparison name (a profile's vertices), and the centring
/// of both bodies of a tandem.
#[test]
fn chamber_2_counts_in_the_rules_the_parameters_and_the_centring() {
    use valve_designer::analysis::spec::manufacturing::ManufacturingRules;
    let mut d = presets::default_design();
    d.adapt_chamber2_to_jack();
    let c2 = d.slot.chamber2.as_deref_mut().unwrap();
    c2.count = 6;
    let warnings = ManufacturingRules::default().check(&d);
    assert!(
        warnings
            .iter()
            .any(|w| w.rule == "slot_count" && w.text.starts_with("chamber 2: 6 slots")),
        "{warnings:?}"
    );
    // A profile of chamber 2's: its vertices are named parameters.
    let c2 = d.slot.chamber2.as_deref_mut().unwrap();
    c2.count = 2;
    c2.set_profile(vec![[0.0, 0.5], [0.5, 0.9], [0.93, 1.5]]);
    let keys: Vec<String> = d.numeric_parameters().into_iter().map(|(k, _)| k).collect();
    assert!(
        keys.contains(&"slot.chamber2.profile_mm.v1.w_mm".to_string()),
        "{keys:?}"
    );
    // Centring moves body 2's own overlaps by the same X0.
    let mut t = presets::default_design();
    let text = format!(
        "{}\n[tandem]\ndesync_um = 0.0\n[tandem.body2.edges]\noverlap_um = [22.0, 22.0, 22.0, 22.0]\n",
        t.to_toml_string()
    );
    t = Design::from_toml_str(&text).unwrap();
    t.centre_on_opening(-0.005);
    assert_eq!(t.edges.overlap_um, [15.0, 25.0, 15.0, 25.0]);
    let body2 = t.tandem.as_ref().unwrap().body2.as_ref().unwrap();
    assert_eq!(
        body2.edges.as_ref().unwrap().overlap_um,
        Some([17.0, 27.0, 17.0, 27.0])
    );
}
