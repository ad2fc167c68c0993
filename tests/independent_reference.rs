//! The model against independent implementations of docs/model.md §2–§7 (written apart
//! from this code base, in another language): six design files and their curves at 41
//! openings in `tests/reference/` (see its README), and four adapted valves (E20, a slot
//! of chamber 2's own) in `tests/reference_adapted/`, made by a second implementation in
//! Python (`tools/reference-adapted/curves.py`; its README gives how it reproduces the
//! first's six files, to 4.4e-9 of full scale). Every curve of every design file must
//! agree within 1e-8 of its full scale (the largest |value| of the reference column) at
//! every opening: the files print 9 significant digits, so their rounding alone is up to
//! 5e-9 of full scale, and the model's solvers converge far below that. Measured when
//! this test was tightened (worst over the 41 openings, of full scale; flow, p1, p2,
//! leakage, speed):
//!
//! | design | flow | p1 | p2 | leakage | speed |
//! |---|---|---|---|---|---|
//! | base | 1.41e-9 | 1.37e-9 | 1.37e-9 | 1.43e-9 | 2.34e-9 |
//! | random-1 | 2.14e-9 | 5.34e-10 | 5.00e-10 | 1.75e-9 | 2.72e-9 |
//! | random-2 | 1.98e-9 | 1.67e-9 | 1.94e-9 | 6.06e-10 | 3.36e-9 |
//! | random-3 | 1.45e-9 | 7.10e-10 | 6.16e-10 | 2.13e-9 | 2.86e-9 |
//! | random-4 | 1.35e-9 | 1.30e-9 | 1.42e-9 | 1.07e-9 | 3.39e-9 |
//! | random-5 | 1.16e-9 | 8.96e-10 | 9.50e-10 | 1.35e-9 | 3.15e-9 |
//! | study-adapted | 1.99e-9 | 1.39e-9 | 1.36e-9 | 2.31e-9 | 5.42e-10 |
//! | adapted-1 | 1.85e-9 | 4.79e-10 | 5.39e-10 | 9.24e-10 | 5.41e-10 |
//! | adapted-2 | 8.87e-10 | 7.10e-10 | 6.64e-10 | 3.26e-9 | 2.94e-9 |
//! | adapted-3 | 1.27e-9 | 8.96e-10 | 9.28e-10 | 9.83e-10 | 2.56e-9 |
//!
//! 3.4e-9 at worst (the speed of random-4): the printing's rounding. A failure here is a
//! mistake in one of the two implementations, not rounding; a change of 1 ppm in C_q
//! fails it (a test below).

use valve_designer::analysis::statics::curves::curves_at;
use valve_designer::design::Design;
use valve_designer::units::{m_s_to_mm_s, m3_s_to_l_min, pa_to_bar};

/// The designs of `tests/reference/`.
const DESIGNS: [&str; 6] = [
    "base", "random-1", "random-2", "random-3", "random-4", "random-5",
];

/// The adapted designs of `tests/reference_adapted/` (SPEC E20).
const ADAPTED: [&str; 4] = ["study-adapted", "adapted-1", "adapted-2", "adapted-3"];

/// Allowed disagreement: 1e-8 of each curve's full scale, twice the files' rounding (9
/// significant digits: ≤ 5e-9 of full scale); 3.4e-9 measured at worst (see above).
const TOLERANCE_OF_FULL_SCALE: f64 = 1e-8;

/// The reference columns, in the file's order after the two opening columns.
const COLUMNS: [&str; 5] = [
    "flow_l_min",
    "p1_bar",
    "p2_bar",
    "leakage_l_min",
    "speed_mm_s",
];

/// The directory of a reference design's files.
fn directory(name: &str) -> &'static str {
    if ADAPTED.contains(&name) {
        "tests/reference_adapted"
    } else {
        "tests/reference"
    }
}

/// The reference CSV of `name`: the openings (mm) and the five curves, column by column.
fn reference(name: &str) -> (Vec<f64>, Vec<Vec<f64>>) {
    let path = format!("{}/{name}.csv", directory(name));
    let mut reader = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let header: Vec<String> = reader
        .headers()
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .iter()
        .map(str::to_string)
        .collect();
    let index = |column: &str| {
        header
            .iter()
            .position(|h| h == column)
            .unwrap_or_else(|| panic!("{path}: no column {column} in {header:?}"))
    };
    let opening = index("opening_mm");
    let columns: Vec<usize> = COLUMNS.iter().map(|c| index(c)).collect();
    let mut opening_mm = Vec::new();
    let mut curves = vec![Vec::new(); COLUMNS.len()];
    for row in reader.records() {
        let row = row.unwrap_or_else(|e| panic!("{path}: {e}"));
        let value = |i: usize| -> f64 {
            row[i]
                .trim()
                .parse()
                .unwrap_or_else(|e| panic!("{path}: '{}': {e}", &row[i]))
        };
        opening_mm.push(value(opening));
        for (curve, &i) in curves.iter_mut().zip(&columns) {
            curve.push(value(i));
        }
    }
    (opening_mm, curves)
}

/// The design file `name` of `tests/reference/` or `tests/reference_adapted/`.
fn design(name: &str) -> Design {
    let path = format!("{}/{name}.toml", directory(name));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Design::from_toml_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The model's five curves of `name`'s design at `opening_mm`, in the reference's units.
fn model(name: &str, opening_mm: &[f64]) -> Vec<Vec<f64>> {
    curves_of(&design(name), opening_mm)
}

/// The five curves of `design` at `opening_mm`, in the reference's units.
fn curves_of(design: &Design, opening_mm: &[f64]) -> Vec<Vec<f64>> {
    let path = &design.name;
    let servo = design.to_servo().unwrap_or_else(|e| panic!("{path}: {e}"));
    let openings = opening_mm.iter().map(|x| x * 1e-3).collect();
    let c = curves_at(&servo, openings).unwrap_or_else(|e| panic!("{path}: {e}"));
    vec![
        c.load_flow_m3_s.iter().map(|q| m3_s_to_l_min(*q)).collect(),
        c.p1_pa.iter().map(|p| pa_to_bar(*p)).collect(),
        c.p2_pa.iter().map(|p| pa_to_bar(*p)).collect(),
        c.leakage_m3_s.iter().map(|q| m3_s_to_l_min(*q)).collect(),
        c.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)).collect(),
    ]
}

#[test]
fn every_curve_of_the_six_reference_designs_agrees_within_1e_8_of_full_scale() {
    agree_within_tolerance(&DESIGNS);
}

#[test]
fn every_curve_of_the_four_adapted_valves_agrees_within_1e_8_of_full_scale() {
    // SPEC §17 asks 0.5 % of full scale of the flow and speed gains; this holds all five
    // curves to 1e-8 (the files' rounding). Each design gives chamber 2 a slot of its own (E20).
    for name in ADAPTED {
        let d = design(name);
        let c2 = d.slot.chamber2.as_deref().expect("a [slot.chamber2] table");
        assert_ne!(
            c2,
            &d.slot.with_widths_scaled(1.0),
            "{name}: chamber 2 differs"
        );
    }
    agree_within_tolerance(&ADAPTED);
}

/// Every curve of every design of `designs` within [`TOLERANCE_OF_FULL_SCALE`], each
/// curve of each file on its own full scale; prints the worst of each.
fn agree_within_tolerance(designs: &[&str]) {
    let mut worst = Vec::new();
    let mut failures = Vec::new();
    for &name in designs {
        let (opening_mm, expected) = reference(name);
        assert_eq!(opening_mm.len(), 41, "{name}: 41 openings");
        let got = model(name, &opening_mm);
        for ((column, want), have) in COLUMNS.iter().zip(&expected).zip(&got) {
            let full_scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(full_scale > 0.0, "{name} {column}: an all-zero reference");
            let (k, err) = want
                .iter()
                .zip(have)
                .map(|(w, h)| (h - w).abs() / full_scale)
                .enumerate()
                .fold(
                    (0, 0.0f64),
                    |(kb, eb), (k, e)| if e > eb { (k, e) } else { (kb, eb) },
                );
            worst.push(format!("{name} {column}: {err:.2e} of FS"));
            if err > TOLERANCE_OF_FULL_SCALE {
                failures.push(format!(
                    "{name} {column} at {} mm: model {} vs reference {} ({err:.2e} of FS {full_scale})",
                    opening_mm[k],
                    have[k],
                    want[k]
                ));
            }
        }
    }
    eprintln!("worst disagreement per curve: {}", worst.join(", "));
    assert!(
        failures.is_empty(),
        "outside {TOLERANCE_OF_FULL_SCALE:e} of full scale:\n{}\n(worst of each curve: {})",
        failures.join("\n"),
        worst.join(", ")
    );
}

#[test]
fn a_one_ppm_change_of_the_flow_coefficient_is_outside_the_tolerance() {
    // The comparison can fail: C_q 1 ppm off moves the flow gain by ~1e-6 of full scale,
    // a hundred times the tolerance.
    let (opening_mm, expected) = reference("base");
    let mut d = design("base");
    d.flow.cq *= 1.0 + 1e-6;
    let got = curves_of(&d, &opening_mm);
    let full_scale = expected[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = expected[0]
        .iter()
        .zip(&got[0])
        .fold(0.0f64, |m, (w, h)| m.max((h - w).abs() / full_scale));
    assert!(worst > 50.0 * TOLERANCE_OF_FULL_SCALE, "{worst:.2e} of FS");
}

#[test]
fn the_reference_files_are_what_their_readme_says() {
    // The base design is the SPEC base design: a check that the files were not swapped.
    let base = design("base");
    assert_eq!(base.slot.small_base_mm, 0.8);
    assert_eq!(base.edges.overlap_um, [20.0; 4]);
    assert!((base.full_open_area_mm2() - 1.488).abs() < 1e-9);
    let (opening_mm, _) = reference("base");
    let x_max = base.stroke.x_max_mm;
    for (k, x) in opening_mm.iter().enumerate() {
        let pct = -100.0 + 5.0 * k as f64;
        assert!(
            (x - pct / 100.0 * x_max).abs() < 1e-6,
            "opening {k}: {x} mm"
        );
    }
}

#[test]
fn a_wrong_chamber_2_slot_is_outside_the_tolerance() {
    // The comparison sees chamber 2's slot: metering c and d through chamber 1's slot
    // (the adapted table ignored) is far off the study's adapted valve.
    let (opening_mm, expected) = reference("study-adapted");
    let mut d = design("study-adapted");
    d.slot.chamber2 = None;
    let got = curves_of(&d, &opening_mm);
    let speed = 4;
    let full_scale = expected[speed].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = expected[speed]
        .iter()
        .zip(&got[speed])
        .fold(0.0f64, |m, (w, h)| m.max((h - w).abs() / full_scale));
    assert!(worst > 0.05, "{worst:.2e} of FS");
}

/// The figures of SPEC §17 (rest force at null, zero-force opening, seized consumption by
/// the closed formula with each chamber's own area) against the second implementation's
/// `NAME.figures.csv`, on the four adapted designs and the symmetric base.
#[test]
fn the_rest_force_zero_force_opening_and_seized_consumption_agree_with_the_second_reference() {
    use valve_designer::analysis::statics::curves::static_curves;
    use valve_designer::analysis::statics::figures::{FigureOptions, figures};
    for name in [
        "base",
        "study-adapted",
        "adapted-1",
        "adapted-2",
        "adapted-3",
    ] {
        let path = format!("tests/reference_adapted/{name}.figures.csv");
        let mut reader = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let header: Vec<String> = reader
            .headers()
            .unwrap()
            .iter()
            .map(str::to_string)
            .collect();
        assert_eq!(
            header,
            [
                "rest_force_n",
                "zero_force_opening_um",
                "seized_consumption_l_min"
            ]
        );
        let row = reader.records().next().unwrap().unwrap();
        let want: Vec<f64> = row.iter().map(|v| v.trim().parse().unwrap()).collect();
        let d = design(name);
        let servo = d.to_servo().unwrap();
        let f = figures(
            &servo,
            &static_curves(&servo, 401).unwrap(),
            &FigureOptions::default(),
        )
        .unwrap();
        let rest = f.rest_force_n;
        let zero_um = f.zero_force_opening_m.unwrap() * 1e6;
        let seized = m3_s_to_l_min(f.seized_consumption_m3_s);
        assert!(
            (rest - want[0]).abs() < 1e-6 * want[0].abs().max(1.0),
            "{name}: rest force {rest} vs {}",
            want[0]
        );
        assert!(
            (zero_um - want[1]).abs() < 1e-4,
            "{name}: zero-force opening {zero_um} vs {} µm",
            want[1]
        );
        assert!(
            (seized - want[2]).abs() < 1e-9 * want[2],
            "{name}: seized {seized} vs {} L/min",
            want[2]
        );
    }
}
