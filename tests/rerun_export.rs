//! Rerun recordings: what an export and a session log, checked in memory, and the .rrd
//! files checked by the real Rerun command-line tool (`rerun rrd verify` / `rrd print`).

// Test code: a failed unwrap is a failed test.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::cast_possible_truncation
)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use rerun::log::{Chunk, LogMsg};
use rerun::{Scalars, StoreKind};
use valve_designer::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_analysis};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::{self, AnalysisOptions};
use valve_designer::design::{Design, presets};
use valve_designer::export::rerun::{self as rr, DesignExport, PinExport, SessionRecorder};
use valve_designer::io::reference::default_reference;

/// Entity paths and, per entity and timeline, the logged (time, value) scalars.
struct Recorded {
    paths: BTreeSet<String>,
    scalars: BTreeMap<(String, String), Vec<(i64, f64)>>,
    rows: BTreeMap<String, usize>,
}

fn read_back(msgs: &[LogMsg], timelines: &[&'static str]) -> Recorded {
    let mut r = Recorded {
        paths: BTreeSet::new(),
        scalars: BTreeMap::new(),
        rows: BTreeMap::new(),
    };
    let id = Scalars::descriptor_scalars().component;
    for msg in msgs {
        let LogMsg::ArrowMsg(store_id, arrow) = msg else {
            continue;
        };
        if store_id.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string();
        *r.rows.entry(path.clone()).or_default() += chunk.num_rows();
        r.paths.insert(path.clone());
        for &tl in timelines {
            let times: Vec<i64> = chunk
                .iter_component_indices(tl.into(), id)
                .map(|(t, _)| t.as_i64())
                .collect();
            let values: Vec<f64> = chunk
                .iter_slices::<f64>(id)
                .flat_map(<[f64]>::to_vec)
                .collect();
            if times.is_empty() {
                continue;
            }
            // A chunk on this timeline carries one scalar per row: anything else is a
            // malformed recording, not something to skip.
            assert_eq!(
                times.len(),
                values.len(),
                "{path} on {tl}: {} times, {} scalars",
                times.len(),
                values.len()
            );
            r.scalars
                .entry((path.clone(), tl.to_string()))
                .or_default()
                .extend(times.into_iter().zip(values));
        }
    }
    r
}

fn fixture() -> (
    Design,
    analysis::Analysis,
    valve_designer::analysis::SpeedReference,
) {
    let design = presets::default_design();
    let servo = design.to_servo().unwrap();
    let reference = default_reference();
    let a = analysis::analyze(
        &servo,
        design.oil_temperature_c(),
        Some(&reference),
        &AnalysisOptions::default(),
    )
    .unwrap();
    (design, a, reference)
}

#[test]
fn export_logs_every_panel_and_the_speed_curve_matches_the_model() {
    let (design, a, reference) = fixture();
    let servo = design.to_servo().unwrap();
    let template = Template::provisional_default();
    let cl = closed_loop_analysis(
        &servo,
        &ClosedLoopOptions::default(),
        &template,
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    let pin_design = presets::load("trapezoid-a0.6").unwrap();
    let pin_curves =
        analysis::statics::curves::static_curves(&pin_design.to_servo().unwrap(), 201).unwrap();
    let pins = [PinExport {
        name: "a 0.6",
        design: &pin_design,
        curves: &pin_curves,
        bode: None,
    }];
    let modes = analysis::redundancy::redundancy(
        &design,
        &analysis::redundancy::RedundancyOptions {
            points: 41,
            ..Default::default()
        },
    )
    .unwrap();
    // A tolerance allocation (SPEC §16) goes in as a document of the review.
    let allocation = analysis::explore::allocate::allocate(
        &design,
        &reference,
        &analysis::explore::allocate::AllocateOptions {
            target_yield_pct: 90.0,
            mc: analysis::explore::montecarlo::McOptions {
                samples: 12,
                ..Default::default()
            },
            check_seed: 2,
            set: analysis::explore::tolerances::ToleranceSet::default(),
            curve_targets_pct: vec![90.0],
            importance: valve_designer::analysis::explore::allocate::Importance::OFF,
        },
        &AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
    )
    .unwrap();
    let export = DesignExport {
        design: &design,
        analysis: &a,
        spec: &a.spec,
        reference: &reference,
        closed_loop: Some((&cl, &template)),
        pins: &pins,
        redundancy: Some(&modes),
        allocation: Some(&allocation),
        comparison: None,
    };
    let storage = rr::export_to_memory(&export).unwrap();
    let r = read_back(
        &storage.take(),
        &["opening_um", "load_dan", "freq_mhz", "edit", "desync_um"],
    );
    let root = "/design/trapezoid_a_0.8_mm";
    for p in [
        "curves/flow_gain",
        "curves/pressure_gain/p1",
        "curves/pressure_gain/p2",
        "curves/pressure_gain/dp",
        "curves/leakage",
        "curves/speed_gain/design",
        "curves/speed_gain/reference",
        "curves/speed_gain/band_upper",
        "curves/speed_gain/band_lower",
        "load_speed/extension",
        "load_speed/retraction",
        "bode/gain_db",
        "bode/phase_deg",
        "spec",
        "parameters",
        "design_toml",
        "parameters/slot/small_base_mm",
        "parameters/edges/overlap_um/b",
        "modes/speed_gain/tandem",
        "modes/speed_gain/single_body",
        "modes/speed_gain/body1_lost",
        "modes/speed_gain/body2_lost",
        "modes/speed_gain/seized",
        "modes/fight_force",
        "modes/summary",
        "allocation",
    ] {
        assert!(
            r.paths.contains(&format!("{root}/{p}")),
            "{p} missing: {:?}",
            r.paths
        );
    }
    for p in [
        "/template/gain_lower_db",
        "/template/phase_upper_deg",
        "/pins/a_0.6/curves/speed_gain/design",
        "/pins/a_0.6/design_toml",
    ] {
        assert!(r.paths.contains(p), "{p} missing");
    }
    // The speed-gain strip is the model's curve, in mm/s against the opening in µm.
    let logged = &r.scalars[&(
        format!("{root}/curves/speed_gain/design"),
        "opening_um".to_string(),
    )];
    assert_eq!(logged.len(), a.curves.len());
    for (k, (x_um, v)) in logged.iter().enumerate() {
        assert_eq!(*x_um, (a.curves.opening_m[k] * 1e6).round() as i64);
        assert!((v - a.curves.speed_m_s[k] * 1e3).abs() < 1e-9, "k = {k}");
    }
    // The modes part: the tandem's speed gain and the fight force against δ in µm.
    let tandem = &r.scalars[&(
        format!("{root}/modes/speed_gain/tandem"),
        "opening_um".to_string(),
    )];
    assert_eq!(tandem.len(), 41);
    assert!((tandem[40].1 - modes.tandem_speed_m_s[40] * 1e3).abs() < 1e-9);
    let fight = &r.scalars[&(format!("{root}/modes/fight_force"), "desync_um".to_string())];
    assert_eq!(fight.first().map(|p| p.0), Some(-100));
    assert_eq!(fight.last().map(|p| p.0), Some(100));
    assert!(
        fight[0].1 > 0.0 && fight[fight.len() - 1].1 < 0.0,
        "{fight:?}"
    );
    let gain = &r.scalars[&(format!("{root}/bode/gain_db"), "freq_mhz".to_string())];
    assert_eq!(gain.len(), 21);
    assert_eq!(gain[0].0, 100);
    assert!((gain[0].1 - cl.points[0].gain_db).abs() < 1e-12);
    let a_mm = &r.scalars[&(
        format!("{root}/parameters/slot/small_base_mm"),
        "edit".to_string(),
    )];
    assert_eq!(a_mm, &vec![(0, 0.8)]);
}

#[test]
fn exported_toml_rebuilds_the_design() {
    let (design, a, reference) = fixture();
    let export = DesignExport {
        design: &design,
        analysis: &a,
        spec: &a.spec,
        reference: &reference,
        closed_loop: None,
        pins: &[],
        redundancy: None,
        allocation: None,
        comparison: None,
    };
    let storage = rr::export_to_memory(&export).unwrap();
    let doc_id = rerun::TextDocument::descriptor_text().component;
    let mut toml = None;
    for msg in storage.take() {
        let LogMsg::ArrowMsg(store_id, arrow) = &msg else {
            continue;
        };
        if store_id.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        if chunk.entity_path().to_string() == "/design/trapezoid_a_0.8_mm/design_toml" {
            toml = chunk
                .iter_slices::<String>(doc_id)
                .next()
                .and_then(|v| v.first().map(ToString::to_string));
        }
    }
    let rebuilt = Design::from_toml_str(&toml.expect("the TOML document is logged")).unwrap();
    assert_eq!(rebuilt, design);
}

#[test]
fn a_session_has_one_entry_per_edit() {
    let mut session = SessionRecorder::start(None).unwrap();
    let reference = default_reference();
    let mut design = presets::default_design();
    let edits: [fn(&mut Design); 4] = [
        |_| {},
        |d| d.edges.overlap_um[1] = 30.0,
        |d| d.slot.small_base_mm = 0.7,
        |d| d.restriction.diameter_mm = 1.2,
    ];
    for edit in edits {
        edit(&mut design);
        let servo = design.to_servo().unwrap();
        let a = analysis::analyze(
            &servo,
            None,
            Some(&reference),
            &AnalysisOptions {
                points: 41,
                ..AnalysisOptions::default()
            },
        )
        .unwrap();
        assert!(session.record(&design, &a, None).unwrap());
        // Recording the same design again adds nothing.
        assert!(!session.record(&design, &a, None).unwrap());
    }
    assert_eq!(session.edits(), 4);
    let r = read_back(&session.storage().take(), &["edit"]);
    assert_eq!(r.rows["/session/edits"], 4, "one text-log entry per edit");
    let speeds = &r.scalars[&(
        "/session/figures/no_load_speed_extension_mm_s".to_string(),
        "edit".to_string(),
    )];
    assert_eq!(
        speeds.iter().map(|(t, _)| *t).collect::<Vec<_>>(),
        vec![0, 1, 2, 3]
    );
    let changed = &r.scalars[&(
        "/session/changed/edges/overlap_um/b".to_string(),
        "edit".to_string(),
    )];
    assert_eq!(changed, &vec![(1, 30.0)]);
    assert!(
        r.paths
            .contains("/session/steps/0003/curves/speed_gain/design")
    );
    assert!(r.paths.contains("/session/design_toml"));
}

#[test]
fn unwritable_paths_give_a_clear_error_and_leave_nothing() {
    let (design, a, reference) = fixture();
    let export = DesignExport {
        design: &design,
        analysis: &a,
        spec: &a.spec,
        reference: &reference,
        closed_loop: None,
        pins: &[],
        redundancy: None,
        allocation: None,
        comparison: None,
    };
    let e = rr::export_design(&export, std::path::Path::new("/nonexistent-dir/x.rrd")).unwrap_err();
    assert!(
        e.to_string()
            .contains("cannot write /nonexistent-dir/x.rrd"),
        "{e}"
    );
    // A directory in the way: the rename fails and no temporary file stays behind.
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("review.rrd");
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("keep"), "x").unwrap();
    let e = rr::export_design(&export, &blocker).unwrap_err();
    assert!(e.to_string().contains("review.rrd"), "{e}");
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "only the blocking directory: {left:?}");
}

/// The Rerun CLI: `$RERUN_CLI`, `.venv/bin/rerun` (what `.ci/run` installs) or `rerun` on
/// PATH. CI sets `VALVE_DESIGNER_REQUIRE_RERUN_CLI=1`, so it fails there when missing.
fn rerun_cli() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("RERUN_CLI").map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/rerun")),
        Some(PathBuf::from("rerun")),
    ];
    let found = candidates.into_iter().flatten().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("VALVE_DESIGNER_REQUIRE_RERUN_CLI").is_none(),
            "the Rerun CLI (rerun-sdk==0.36.3) is required here but was not found"
        );
        let why = "rerun_export: the .rrd checks against the real Rerun CLI (no `rerun` found: \
                   pip install rerun-sdk==0.36.3, or set RERUN_CLI)";
        eprintln!("\n*** SKIPPING {why} ***\n");
        // libtest swallows a passing test's stderr: scripts/test.sh lists what this log
        // holds after the run, so a skipped check is seen.
        if let Some(log) = std::env::var_os("VALVE_DESIGNER_SKIPPED_LOG") {
            use std::io::Write as _;
            let appended = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&log)
                .and_then(|mut f| writeln!(f, "{why}"));
            let log = std::path::PathBuf::from(log);
            assert!(
                appended.is_ok(),
                "the skipped-checks log {}: {appended:?}",
                log.display()
            );
        }
    }
    found
}

#[test]
fn exported_file_passes_the_real_rerun_cli() {
    let Some(cli) = rerun_cli() else { return };
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("review.rrd");
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["export", "--with-bode", "--rrd", rrd.to_str().unwrap()])
        // The allocation (SPEC §16) as the review's document: few samples, any verdict.
        .args(["--allocate", "--samples", "40", "--target-yield-pct", "50"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let verify = Command::new(&cli)
        .args(["rrd", "verify"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        verify.status.success(),
        "verify: {}",
        String::from_utf8_lossy(&verify.stderr)
    );
    let print = Command::new(&cli)
        .args(["rrd", "print"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(print.status.success());
    let out = String::from_utf8_lossy(&print.stdout);
    for entity in [
        "/design/trapezoid_a_0.8_mm/curves/speed_gain/design",
        "/design/trapezoid_a_0.8_mm/curves/flow_gain",
        "/design/trapezoid_a_0.8_mm/load_speed/extension",
        "/design/trapezoid_a_0.8_mm/bode/gain_db",
        "/design/trapezoid_a_0.8_mm/spec",
        "/design/trapezoid_a_0.8_mm/design_toml",
        "/design/trapezoid_a_0.8_mm/allocation",
        "/template/gain_lower_db",
    ] {
        assert!(
            out.contains(&format!(" - {entity} - ")),
            "{entity} not listed by rerun rrd print"
        );
    }
    // A session file too.
    let mut session = SessionRecorder::start(None).unwrap();
    let (design, a, _) = fixture();
    session.record(&design, &a, None).unwrap();
    let srrd = dir.path().join("session.rrd");
    session.save(&srrd).unwrap();
    let verify = Command::new(&cli)
        .args(["rrd", "verify"])
        .arg(&srrd)
        .output()
        .unwrap();
    assert!(
        verify.status.success(),
        "session verify: {}",
        String::from_utf8_lossy(&verify.stderr)
    );
}

#[test]
fn a_profile_slot_is_drawn_and_tabled_in_the_recording() {
    let mut design = presets::default_design();
    design.name = "Profile".into();
    design
        .slot
        .set_profile(vec![[0.0, 0.8], [0.3, 1.1], [0.6, 1.8], [0.93, 2.4]]);
    let servo = design.to_servo().unwrap();
    let reference = default_reference();
    let a = analysis::analyze(&servo, None, Some(&reference), &AnalysisOptions::default()).unwrap();
    let export = DesignExport {
        design: &design,
        analysis: &a,
        spec: &a.spec,
        reference: &reference,
        closed_loop: None,
        pins: &[],
        redundancy: None,
        allocation: None,
        comparison: None,
    };
    let storage = rr::export_to_memory(&export).unwrap();
    let doc_id = rerun::TextDocument::descriptor_text().component;
    let strips_id = rerun::LineStrips2D::descriptor_strips().component;
    let (mut table, mut strip_points) = (None, None);
    for msg in storage.take() {
        let LogMsg::ArrowMsg(store_id, arrow) = &msg else {
            continue;
        };
        if store_id.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string();
        if path == "/design/profile/slot/table" {
            table = chunk
                .iter_slices::<String>(doc_id)
                .next()
                .and_then(|v| v.first().map(ToString::to_string));
        }
        if path == "/design/profile/slot/outline" {
            strip_points = Some(chunk.num_rows());
            assert!(chunk.components().contains_component(strips_id));
        }
    }
    let table = table.expect("the vertex table is logged");
    assert!(table.contains("profile (SPEC §14)"), "{table}");
    for row in ["| 1 | 0.3000 | 1.1000 |", "| 3 | 0.9300 | 2.4000 |"] {
        assert!(table.contains(row), "{row} in {table}");
    }
    assert_eq!(strip_points, Some(1), "one closed outline");
}

#[test]
fn an_adapted_valve_draws_and_tables_both_slots_in_the_recording() {
    // SPEC §17, E20: chamber 2's own slot beside chamber 1's.
    let mut design = presets::default_design();
    design.name = "Adapted".into();
    design.adapt_chamber2_to_jack();
    let servo = design.to_servo().unwrap();
    let reference = default_reference();
    let a = analysis::analyze(&servo, None, Some(&reference), &AnalysisOptions::default()).unwrap();
    let export = DesignExport {
        design: &design,
        analysis: &a,
        spec: &a.spec,
        reference: &reference,
        closed_loop: None,
        pins: &[],
        redundancy: None,
        allocation: None,
        comparison: None,
    };
    let storage = rr::export_to_memory(&export).unwrap();
    let doc_id = rerun::TextDocument::descriptor_text().component;
    let (mut table, mut outlines) = (None, Vec::new());
    for msg in storage.take() {
        let LogMsg::ArrowMsg(store_id, arrow) = &msg else {
            continue;
        };
        if store_id.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string();
        if path == "/design/adapted/slot/table" {
            table = chunk
                .iter_slices::<String>(doc_id)
                .next()
                .and_then(|v| v.first().map(ToString::to_string));
        }
        if path.ends_with("/outline") && path.starts_with("/design/adapted/slot") {
            outlines.push(path);
        }
    }
    outlines.sort();
    assert_eq!(
        outlines,
        [
            "/design/adapted/slot/chamber2/outline",
            "/design/adapted/slot/outline"
        ]
    );
    let table = table.expect("the vertex table is logged");
    assert!(table.contains("chamber 1 (edges a, b)"), "{table}");
    assert!(table.contains("chamber 2 (edges c, d)"), "{table}");
    // Chamber 2's small base is a / α = 0.8·317/500 mm.
    assert!(table.contains("| 0 | 0.0000 | 0.5072 |"), "{table}");
}
