//! The sheet read as the source study reads it (SPEC §18, issue 32): the dead stroke per
//! side (E21) against its closed form, the small-amplitude bound against the dynamic
//! model, the reversibility readings against the seal arithmetic, the readings followed
//! by the Monte Carlo, and what would make a failing item pass checked by applying it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use valve_designer::analysis::dynamics::bode;
use valve_designer::analysis::spec::reading_items::lost_motion_bound_pct;
use valve_designer::analysis::spec::readings::ReversibilityReading;
use valve_designer::analysis::spec::{DeadStrokeReading, SmallAmplitudeReading, SpecItem, Verdict};
use valve_designer::analysis::statics::dead_stroke;
use valve_designer::analysis::{self, EvaluateOptions, Progress, SpecLimits};
use valve_designer::design::{Design, presets};
use valve_designer::io::reference::default_reference;
use valve_designer::model::closed_loop::{ClosedLoop, Dynamics, ModelKind};

fn selected() -> Design {
    presets::load("trapezoid-a0.8").unwrap()
}

fn sheet(design: &Design, limits: &SpecLimits, closed: bool, to_pass: bool) -> Vec<SpecItem> {
    let options = EvaluateOptions {
        closed_loop: closed.then(|| analysis::closed_loop_options(design)),
        to_pass,
        ..EvaluateOptions::statics(limits)
    };
    analysis::evaluate(
        design,
        &default_reference(),
        &valve_designer::analysis::dynamics::templates::Template::provisional_default(),
        &options,
        &Progress::default(),
    )
    .unwrap()
    .analysis
    .spec
}

fn item<'a>(s: &'a [SpecItem], id: &str) -> &'a SpecItem {
    s.iter().find(|i| i.id == id).unwrap()
}

fn with(text: &str) -> Design {
    Design::from_toml_str(&format!("{}\n{text}", selected().to_toml_string())).unwrap()
}

#[test]
fn e21_unequal_overlaps_an_underlap_and_backlash_by_the_closed_form() {
    // a 10, b 25, c −8 (underlap), d 22 µm, G = 2.5, backlash 30 µm at the lever:
    // d_ext = 2.5·max(25, 22) + 15 = 77.5 µm, d_ret = 2.5·max(0, max(10, −8)) + 15 = 40 µm.
    let mut d = selected();
    d.edges.overlap_um = [10.0, 25.0, -8.0, 22.0];
    d.stroke.lever_ratio = 2.5;
    let mut dy = d.dynamics_or_default();
    dy.lever_backlash_um = 30.0;
    d.dynamics = Some(dy);
    let s = dead_stroke::of_design(&d);
    assert!((s.extension_m - 77.5e-6).abs() < 1e-12, "{s:?}");
    assert!((s.retraction_m - 40.0e-6).abs() < 1e-12, "{s:?}");
    // Every lapped edge of a side under: that side is the backlash alone.
    d.edges.overlap_um = [-5.0, 25.0, -8.0, 22.0];
    let s = dead_stroke::of_design(&d);
    assert!((s.retraction_m - 15.0e-6).abs() < 1e-12, "{s:?}");
    // The sheet's item: the larger side against half the limit, both sides shown.
    let items = sheet(&d, &SpecLimits::default(), false, false);
    let it = item(&items, "dead_stroke");
    assert!((it.value.unwrap() - 0.0775).abs() < 1e-12);
    let [e, r] = it.sides.unwrap();
    assert!((e - 0.0775).abs() < 1e-12 && (r - 0.015).abs() < 1e-12);
    assert_eq!(it.verdict, Verdict::Pass);
    assert!(
        it.value_text.contains("total 0.0925 mm"),
        "{}",
        it.value_text
    );
}

#[test]
fn e21_in_the_tandem_takes_each_side_over_both_bodies_with_delta() {
    // Body 2 overlaps 30 µm each, δ = +12 µm: its extension laps 30 − 12 = 18 µm (body
    // 1's 20 hold), its retraction laps 30 + 12 = 42 µm: d_ext = 60, d_ret = 126 µm.
    let d = with(
        "[tandem]\ndesync_um = 12.0\n[tandem.body2.edges]\noverlap_um = [30.0, 30.0, 30.0, 30.0]\n",
    );
    let s = dead_stroke::of_design(&d);
    assert!((s.extension_m - 60e-6).abs() < 1e-12, "{s:?}");
    assert!((s.retraction_m - 126e-6).abs() < 1e-12, "{s:?}");
    assert_eq!(s.bodies, 2);
    // δ = −12: the extension side now takes body 2's 30 + 12 = 42 µm.
    let d = with(
        "[tandem]\ndesync_um = -12.0\n[tandem.body2.edges]\noverlap_um = [30.0, 30.0, 30.0, 30.0]\n",
    );
    let s = dead_stroke::of_design(&d);
    assert!((s.extension_m - 126e-6).abs() < 1e-12, "{s:?}");
    assert!((s.retraction_m - 60e-6).abs() < 1e-12, "{s:?}");
    // And the sheet fails it: 0.126 mm > 0.1 mm per side.
    let items = sheet(&d, &SpecLimits::default(), false, false);
    assert_eq!(item(&items, "dead_stroke").verdict, Verdict::Fail);
}

#[test]
fn the_lost_motion_bound_is_what_the_dynamic_model_reaches_slowly() {
    // The bound is a valve sealed while lapped: with no clearance (E5: a covered edge's
    // metering length is c = 0, no leakage) a slow sine (0.1 Hz) through the selected
    // design's lost motion moves the dynamic loop's rod (pp − L)/pp within 1 % of the
    // input.
    let mut d = selected();
    d.edges.diametral_clearance_um = 0.0;
    let servo = d.to_servo().unwrap();
    let model = ClosedLoop::new(&servo, ModelKind::Dynamic, Dynamics::default()).unwrap();
    let p = bode::small_amplitude_point(&model, 0.35e-3, 0.1).unwrap();
    let bound = lost_motion_bound_pct(dead_stroke::of_design(&d).total_m(), 0.35e-3);
    assert!((bound - 65.714).abs() < 1e-3, "{bound}");
    assert!(
        (p.pp_ratio_pct - bound).abs() < 1.0,
        "dynamic {} % vs bound {bound} %",
        p.pp_ratio_pct
    );
    // At the sheet's 1 Hz the selected design (6 µm clearance) stays under its bound, and
    // the reason says the bound and the overlap that would reach 80 %.
    let d = selected();
    let items = sheet(&d, &SpecLimits::default(), true, false);
    let sa = item(&items, "small_amplitude");
    assert!(sa.value.unwrap() < bound);
    assert!(sa.reason.contains("65.7 %"), "{}", sa.reason);
    assert!(sa.reason.contains("11.7 µm"), "{}", sa.reason);
    assert!(sa.reason.contains("by geometry"), "{}", sa.reason);
    // Slower, the clearance's leakage lets the rod creep through the laps: above the
    // sealed valve's bound, which the reason then says instead.
    let servo = d.to_servo().unwrap();
    let model = ClosedLoop::new(&servo, ModelKind::Dynamic, Dynamics::default()).unwrap();
    let slow = bode::small_amplitude_point(&model, 0.35e-3, 0.1).unwrap();
    assert!(slow.pp_ratio_pct > bound + 5.0, "{}", slow.pp_ratio_pct);
}

#[test]
fn each_reversibility_reading_is_the_hydraulic_force_with_or_without_a_seal() {
    let d = selected();
    let (f_ext, f_ret) = (d.jack.friction_ext_n, d.jack.friction_ret_n);
    let read = |r: ReversibilityReading| {
        let limits = SpecLimits {
            reversibility_reading: r,
            ..SpecLimits::default()
        };
        let items = sheet(&d, &limits, false, false);
        (
            item(&items, "reversibility_extension").clone(),
            item(&items, "reversibility_retraction").clone(),
        )
    };
    let (he, hr) = read(ReversibilityReading::Hydraulic);
    let (le, lr) = read(ReversibilityReading::LessSeals);
    let (be, br) = read(ReversibilityReading::BackDriving);
    // The study's sizing: 35 bar on 500 and 317 mm², two bodies.
    assert!((he.value.unwrap() - 350.0).abs() < 0.01, "{:?}", he.value);
    assert!((hr.value.unwrap() - 221.9).abs() < 0.01, "{:?}", hr.value);
    assert_eq!((he.verdict, hr.verdict), (Verdict::Pass, Verdict::Pass));
    // Two bodies' seals, in daN.
    let two = |n: f64| 2.0 * n / 10.0;
    assert!((le.value.unwrap() - (he.value.unwrap() - two(f_ext))).abs() < 1e-9);
    assert!((lr.value.unwrap() - (hr.value.unwrap() - two(f_ret))).abs() < 1e-9);
    assert!((be.value.unwrap() - (he.value.unwrap() + two(f_ret))).abs() < 1e-9);
    assert!((br.value.unwrap() - (hr.value.unwrap() + two(f_ext))).abs() < 1e-9);
    assert_eq!(le.verdict, Verdict::Fail);
    // The reading in force names itself, the other two stand beside it.
    assert!(he.reading.contains("hydraulic"), "{}", he.reading);
    let keys: Vec<&str> = he.other_readings.iter().map(|o| o.key).collect();
    assert_eq!(keys, ["less-seals", "back-driving"]);
    assert_eq!(he.other_readings[0].value, le.value);
}

/// The Monte Carlo's pass rate of `id` with `limits`, on tolerances that spread it.
fn pass_rate(limits: SpecLimits, id: &str, closed: bool) -> f64 {
    use valve_designer::analysis::explore::montecarlo::{self, McClosedLoop, McOptions};
    let d = selected();
    let options = McOptions {
        samples: 40,
        seed: 7,
        limits,
        redundancy: false,
        closed_loop: closed.then(|| McClosedLoop {
            options: analysis::closed_loop_options(&d),
            template: valve_designer::analysis::dynamics::templates::Template::provisional_default(
            ),
        }),
        ..McOptions::default()
    };
    let r = montecarlo::monte_carlo(
        &d,
        &default_reference(),
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    r.pass_rates()
        .into_iter()
        .find(|(i, _)| i == id)
        .and_then(|(_, rate)| rate)
        .unwrap()
}

#[test]
fn the_monte_carlo_follows_each_reading() {
    // The selected design's overlaps per side (60 µm, limit 100) hold under ±5 µm; its
    // flow-threshold band (0.204 mm, limit 0.2) fails in most samples.
    let reading = |r| SpecLimits {
        dead_stroke_reading: r,
        ..SpecLimits::default()
    };
    let overlap = pass_rate(reading(DeadStrokeReading::Overlap), "dead_stroke", false);
    let flow = pass_rate(
        reading(DeadStrokeReading::FlowThreshold),
        "dead_stroke",
        false,
    );
    assert_eq!(overlap, 100.0);
    assert!(flow < 50.0, "{flow}");
    // Seals taken off the 350 daN sizing fail every sample; the hydraulic force passes
    // where the bore tolerance is not at work (no tolerance on S1 or the supply).
    let rev = |r| SpecLimits {
        reversibility_reading: r,
        ..SpecLimits::default()
    };
    let less = pass_rate(
        rev(ReversibilityReading::LessSeals),
        "reversibility_extension",
        false,
    );
    let back = pass_rate(
        rev(ReversibilityReading::BackDriving),
        "reversibility_extension",
        false,
    );
    assert_eq!(less, 0.0);
    assert_eq!(back, 100.0);
    // The fundamental reads higher than p-p on a lapped valve; with the band's lower end
    // between the two, the pass rates part.
    let small = |r| SpecLimits {
        small_amplitude_reading: r,
        small_amplitude_min_pct: 65.0,
        ..SpecLimits::default()
    };
    let pp = pass_rate(
        small(SmallAmplitudeReading::PeakToPeak),
        "small_amplitude",
        true,
    );
    let fundamental = pass_rate(
        small(SmallAmplitudeReading::Fundamental),
        "small_amplitude",
        true,
    );
    assert!(fundamental > pp, "fundamental {fundamental} vs p-p {pp}");
}

#[test]
fn a_value_to_pass_applied_passes_and_breaks_exactly_what_it_says() {
    let d = selected();
    let limits = SpecLimits::default();
    let before = sheet(&d, &limits, true, true);
    let sa = item(&before, "small_amplitude");
    assert_eq!(sa.verdict, Verdict::Fail);
    let found = sa.to_pass.as_ref().unwrap();
    let overlaps = found
        .changes
        .iter()
        .find(|c| c.param == "edges.overlap_um")
        .expect("the four overlaps together reach a pass");
    // Below the lost-motion bound's 11.7 µm: the loop needs opening beyond the laps.
    assert!(
        overlaps.value < 11.7 && overlaps.value > 0.0,
        "{overlaps:?}"
    );
    for change in &found.changes {
        let mut e = d.clone();
        if change.param == "edges.overlap_um" {
            e.edges.overlap_um = [change.value; 4];
        } else if change.param == "edges.radius_um" {
            e.edges.radius_um = [change.value; 4];
        } else {
            valve_designer::design::Param::from_key(&change.param)
                .unwrap()
                .set(&mut e, change.value);
        }
        let after = sheet(&e, &limits, true, false);
        assert_eq!(
            item(&after, "small_amplitude").verdict,
            Verdict::Pass,
            "{change:?}"
        );
        let broken: Vec<&str> = before
            .iter()
            .filter(|b| b.verdict == Verdict::Pass)
            .filter(|b| item(&after, b.id).verdict == Verdict::Fail)
            .map(|b| b.id)
            .collect();
        assert_eq!(broken, change.breaks, "{change:?}");
    }
    // A value a hair back towards the current one fails: it is the nearest.
    let mut e = d.clone();
    e.edges.overlap_um = [overlaps.value + 0.05; 4];
    let after = sheet(&e, &limits, true, false);
    assert_eq!(item(&after, "small_amplitude").verdict, Verdict::Fail);
}

#[test]
fn a_to_pass_that_breaks_another_item_names_it() {
    // Narrow the leakage limit so that opening the laps (more leakage) breaks it.
    let d = selected();
    let limits = SpecLimits {
        leakage_max_l_min: 0.0055,
        ..SpecLimits::default()
    };
    let before = sheet(&d, &limits, true, true);
    assert_eq!(item(&before, "internal_leakage").verdict, Verdict::Pass);
    let found = item(&before, "small_amplitude").to_pass.clone().unwrap();
    let overlaps = found
        .changes
        .iter()
        .find(|c| c.param == "edges.overlap_um")
        .unwrap();
    assert!(
        overlaps.breaks.contains(&"internal_leakage"),
        "{overlaps:?}"
    );
}

fn report_json(args: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["report", "--preset", "trapezoid-a0.8", "--format", "json"])
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn row<'a>(r: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    r["spec"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["id"] == id)
        .unwrap()
}

#[test]
fn the_report_reads_the_selected_design_as_the_study_does() {
    let r = report_json(&[]);
    let ds = row(&r, "dead_stroke");
    assert_eq!(ds["status"], "PASS");
    let sides = ds["sides_mm"].as_array().unwrap();
    for s in sides {
        assert!((s.as_f64().unwrap() - 0.060).abs() < 1e-9, "{ds}");
    }
    let sa = row(&r, "small_amplitude");
    assert_eq!(sa["status"], "FAIL");
    assert!(sa["reason"].as_str().unwrap().contains("65.7 %"), "{sa}");
    let to_pass = sa["to_pass"].as_array().unwrap();
    assert!(
        to_pass.iter().any(|c| c["param"] == "edges.overlap_um"),
        "{sa}"
    );
    for (id, v) in [
        ("reversibility_extension", 350.0),
        ("reversibility_retraction", 221.9),
    ] {
        let it = row(&r, id);
        assert_eq!(it["status"], "PASS", "{it}");
        assert!((it["value"].as_f64().unwrap() - v).abs() < 0.01, "{it}");
        assert!(it["reading"].as_str().unwrap().contains("hydraulic"));
    }
    for it in r["spec"].as_array().unwrap() {
        for key in ["definition", "reading", "reason"] {
            assert!(
                !it[key].as_str().unwrap().is_empty(),
                "{} has no {key}",
                it["id"]
            );
        }
        assert!(it["definition"].as_str().unwrap().contains("SPEC "), "{it}");
    }
    // Less the seals: 2 × (30 N, 60 N), Table 4's, off the hydraulic force.
    let less = report_json(&["--reversibility-reading", "less-seals", "--no-to-pass"]);
    let ext = row(&less, "reversibility_extension");
    assert!(
        (ext["value"].as_f64().unwrap()
            - (row(&r, "reversibility_extension")["value"]
                .as_f64()
                .unwrap()
                - 6.0))
            .abs()
            < 1e-9,
        "{ext}"
    );
    assert_eq!(ext["status"], "FAIL");
    assert!(ext["reading"].as_str().unwrap().contains("less the seal"));
}

#[test]
fn a_wrong_reading_is_refused_naming_the_choices() {
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["report", "--dead-stroke-reading", "band"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("overlap | flow-threshold | speed-threshold"),
        "{e}"
    );
    // And in a limits file, named with its key.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("limits.toml");
    std::fs::write(&path, "reversibility_reading = \"seal-free\"\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["report", "--no-to-pass", "--spec"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("reversibility_reading"), "{e}");
    assert!(e.contains("hydraulic | less-seals | back-driving"), "{e}");
}

#[test]
fn a_pending_small_amplitude_item_states_its_bound_but_no_verdict_of_its_own() {
    let items = sheet(&selected(), &SpecLimits::default(), false, false);
    let sa = item(&items, "small_amplitude");
    assert_eq!(sa.verdict, Verdict::NotComputed);
    assert!(sa.reason.contains("65.7 %"), "{}", sa.reason);
    assert!(!sa.reason.contains("by geometry"), "{}", sa.reason);
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn every_command_that_builds_the_sheet_takes_the_readings() {
    // A wrong reading is refused by each, naming the choices.
    for command in [
        &["report"][..],
        &["montecarlo"],
        &["allocate"],
        &["doe", "--factor", "slot.small_base_mm=0.6,1.0"],
        &[
            "compare",
            "--design",
            "preset:trapezoid-a0.8",
            "--design",
            "preset:trapezoid-a0.6",
        ],
        &["export", "--rrd", "never.rrd"],
    ] {
        let mut args = command.to_vec();
        args.extend(["--small-amplitude-reading", "rms"]);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{command:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("peak-to-peak | fundamental"), "{command:?}: {e}");
    }
    // And each follows a right one, naming it.
    let out = |args: &[&str]| {
        let o = run(args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout).unwrap()
    };
    let mc = out(&[
        "montecarlo",
        "--samples",
        "8",
        "--statics-only",
        "--dead-stroke-reading",
        "flow-threshold",
    ]);
    assert!(
        mc.contains("dead stroke at the lever [flow-threshold]"),
        "{mc}"
    );
    let doe = out(&[
        "doe",
        "--factor",
        "slot.small_base_mm=0.6,1.0",
        "--responses",
        "dead_stroke_mm",
        "--dead-stroke-reading",
        "speed-threshold",
    ]);
    assert!(
        doe.contains("dead stroke, speed-threshold band at the design load [mm]"),
        "{doe}"
    );
    let compare = out(&[
        "compare",
        "--design",
        "preset:trapezoid-a0.8",
        "--design",
        "preset:trapezoid-a0.6",
        "--reversibility-reading",
        "less-seals",
    ]);
    assert!(
        compare.contains("less the seal opposing the motion"),
        "{compare}"
    );
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("review.rrd");
    let o = run(&[
        "export",
        "--rrd",
        rrd.to_str().unwrap(),
        "--reversibility-reading",
        "back-driving",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(rrd.exists());
}
