//! The README's promises about the window, one test per feature of its "Every window
//! feature" table: each test clicks the widget by its label (or presses its shortcut), as a
//! user would, answers the in-window file dialog where there is one, and checks the effect.
//! Every test names its feature in a `// README: <where> → <feature>` line; the last test
//! checks that this file and the README's table name the same features.

// Test code: a failed unwrap is a failed test.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::too_many_lines,
    clippy::format_push_string
)]

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use common::plot_files::{self, Saved, read_svg};
use common::{click, menu, pick_file, save_file, shortcut, shows};
use egui::accesskit::Role;
use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use rerun::log::{Chunk, LogMsg};
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::{Design, presets};
use valve_designer::export::csv;
use valve_designer::ui::{DesignerApp, Tab};

type H = Harness<'static, DesignerApp>;

const SHIFT_COMMAND: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);

/// A folder of input files, and the window starting its dialogs there.
struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        let mut valve = presets::default_design();
        valve.name = "Valve 78".into();
        valve.edges.overlap_um[0] = 78.0;
        std::fs::write(dir.path().join("valve.toml"), valve.to_toml_string()).unwrap();
        let rect = presets::load("rectangular-1.38").unwrap();
        std::fs::write(dir.path().join("reference.toml"), rect.to_toml_string()).unwrap();
        let curves = static_curves(&rect.to_servo().unwrap(), 81).unwrap();
        let mut speed = String::from("opening_pct,speed_mm_s\n");
        for (x, v) in curves.opening_pct.iter().zip(&curves.speed_m_s) {
            speed.push_str(&format!("{x},{}\n", v * 1e3));
        }
        std::fs::write(dir.path().join("speed.csv"), speed).unwrap();
        std::fs::write(
            dir.path().join("broken.csv"),
            "opening_pct,speed_mm_s\n0,1\n5,oops\n",
        )
        .unwrap();
        Self { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// The window with `valve.toml` opened through File → Open… and the dialog.
    fn opened(&self) -> H {
        let mut h = self.harness(|_| {});
        menu(&mut h, &["File", "Open…"]);
        pick_file(&mut h, "Open design", "valve.toml");
        h
    }

    /// The window with its dialogs starting in this folder.
    fn harness(&self, setup: impl FnOnce(&mut DesignerApp) + 'static) -> H {
        let dir = self.dir.path().to_path_buf();
        common::harness_with(move |app| {
            app.dialogs.last_folder = Some(dir);
            setup(app);
        })
    }
}

fn slider(h: &mut H, label: &str, value: f64) {
    h.get_by_role_and_label(Role::Slider, label)
        .set_value_accesskit(value);
    h.run();
}

/// A design key by the path a message writes.
fn key(path: &str) -> valve_designer::design::DesignKey {
    valve_designer::design::DesignKey::parse(path).unwrap()
}

fn design_from(path: &Path) -> Design {
    Design::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every message of an .rrd file.
fn read_rrd(path: &Path) -> Vec<LogMsg> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    rerun::external::re_log_encoding::DecoderApp::decode_eager(file)
        .unwrap()
        .map(Result::unwrap)
        .collect()
}

/// Entity paths with their row counts, and every text logged under `session/edits`.
fn entities(msgs: &[LogMsg]) -> (BTreeSet<String>, Vec<String>) {
    let mut paths = BTreeSet::new();
    let mut edits = Vec::new();
    let text = rerun::TextLog::descriptor_text().component;
    for m in msgs {
        let LogMsg::ArrowMsg(id, arrow) = m else {
            continue;
        };
        if id.kind() != rerun::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string();
        if path == "/session/edits" {
            edits.extend(
                chunk
                    .iter_slices::<String>(text)
                    .flat_map(|v| v.iter().map(ToString::to_string).collect::<Vec<_>>()),
            );
        }
        paths.insert(path);
    }
    (paths, edits)
}

// ----- File ---------------------------------------------------------------------------

#[test]
fn file_new_starts_from_the_default_design() {
    // README: File → New (default design)
    let mut h = common::harness();
    menu(&mut h, &["File", "Presets", "rectangular-1.38"]);
    assert_eq!(h.state().store.design.name, "Rectangular slot 1.38 mm");
    menu(&mut h, &["File", "New (default design)"]);
    assert_eq!(h.state().store.design, presets::default_design());
    assert!(h.state().store.path.is_none());
    assert!(shows(&h, "not saved to a file"));
}

#[test]
fn file_open_by_menu_and_by_ctrl_o_through_the_in_window_dialog() {
    // README: File → Open… (Ctrl+O)
    let f = Fixture::new();
    let mut h = f.opened();
    assert_eq!(h.state().store.design.edges.overlap_um[0], 78.0);
    assert_eq!(
        h.state().store.path.as_deref(),
        Some(f.path("valve.toml").as_path())
    );
    assert!(shows(&h, &f.path("valve.toml").display().to_string()));
    assert!(!h.state().title().contains('*'));
    // The shortcut opens the same dialog, in the folder of the last file.
    menu(&mut h, &["File", "Presets", "trapezoid-a0.6"]);
    shortcut(&mut h, Modifiers::COMMAND, Key::O);
    pick_file(&mut h, "Open design", "valve.toml");
    assert_eq!(h.state().store.design.name, "Valve 78");
    // Cancel leaves everything as it is.
    shortcut(&mut h, Modifiers::COMMAND, Key::O);
    click(&mut h, "Cancel");
    assert!(!h.state().dialogs.is_open());
    assert_eq!(h.state().store.design.name, "Valve 78");
}

#[test]
fn file_open_recent_reopens_a_file() {
    // README: File → Open recent
    let f = Fixture::new();
    let mut h = f.opened();
    menu(&mut h, &["File", "Presets", "rectangular-1.38"]);
    assert_eq!(h.state().store.design.name, "Rectangular slot 1.38 mm");
    let recent = f.path("valve.toml").display().to_string();
    menu(&mut h, &["File", "Open recent", &recent]);
    assert_eq!(h.state().store.design.name, "Valve 78");
}

#[test]
fn file_presets_load_each_shipped_design() {
    // README: File → Presets
    let mut h = common::harness();
    for p in presets::PRESETS {
        menu(&mut h, &["File", "Presets", p.name]);
        assert_eq!(h.state().store.design, presets::load(p.name).unwrap());
        assert!(!h.state().unsaved());
        assert!(!h.state().stale(), "the results follow the preset");
    }
}

#[test]
fn file_save_asks_for_a_file_once_then_writes_to_it() {
    // README: File → Save (Ctrl+S)
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    slider(&mut h, "overlap c", 12.5);
    assert!(h.state().title().contains('*'));
    shortcut(&mut h, Modifiers::COMMAND, Key::S);
    save_file(&mut h, "Save design");
    let path = f.path("Trapezoid_a_0.8_mm.toml");
    assert_eq!(design_from(&path), h.state().store.design);
    assert!(!h.state().title().contains('*'));
    // Now the design has a file: Save writes it without asking.
    slider(&mut h, "overlap c", 14.0);
    menu(&mut h, &["File", "Save"]);
    assert!(!h.state().dialogs.is_open());
    assert_eq!(design_from(&path).edges.overlap_um[2], 14.0);
    assert!(!h.state().unsaved());
    // The file it replaced is kept beside it.
    let bak = valve_designer::export::backup_path(&path);
    assert_eq!(design_from(&bak).edges.overlap_um[2], 12.5);
}

#[test]
fn file_save_as_writes_a_new_file() {
    // README: File → Save as… (Ctrl+Shift+S)
    let f = Fixture::new();
    let mut h = f.opened();
    slider(&mut h, "overlap d", 30.0);
    shortcut(&mut h, SHIFT_COMMAND, Key::S);
    save_file(&mut h, "Save design");
    let copy = f.path("Valve_78.toml");
    assert_eq!(design_from(&copy).edges.overlap_um[3], 30.0);
    assert_eq!(h.state().store.path.as_deref(), Some(copy.as_path()));
    assert_eq!(
        design_from(&f.path("valve.toml")).edges.overlap_um[3],
        20.0,
        "the original is untouched"
    );
    menu(&mut h, &["File", "Save as…"]);
    assert!(
        shows(&h, "Save design"),
        "the menu item opens the dialog too"
    );
}

#[test]
fn file_export_curves_writes_the_curves_command_columns() {
    // README: File → Export curves as CSV…
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    menu(&mut h, &["File", "Export curves as CSV…"]);
    save_file(&mut h, "Export curves");
    let text = std::fs::read_to_string(f.path("Trapezoid_a_0.8_mm-curves.csv")).unwrap();
    assert!(
        text.starts_with(&csv::CURVE_COLUMNS.join(",")),
        "{}",
        &text[..80]
    );
    assert_eq!(text.lines().count(), 402, "header + 401 openings");
}

#[test]
fn file_export_review_writes_the_windows_design_review() {
    // README: File → Export review…
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().to_path_buf();
    let mut h = common::harness_with(move |app| {
        app.dialogs.last_folder = Some(folder);
        app.set_tab(valve_designer::ui::Tab::Bode);
    });
    assert!(
        h.state().closed_loop_result().is_some(),
        "the closed loop ran"
    );
    // A recording first: the review names it.
    menu(&mut h, &["Recording", "Export design to Rerun (.rrd)…"]);
    save_file(&mut h, "Export design recording");
    menu(&mut h, &["File", "Export review…"]);
    save_file(&mut h, "Export design review");
    let status = h.state().status.clone().expect("a status line");
    assert!(!status.error, "{}", status.text);
    assert!(
        status.text.starts_with("wrote the review"),
        "{}",
        status.text
    );
    let html = std::fs::read_to_string(dir.path().join("Trapezoid_a_0.8_mm-review.html"))
        .or_else(|_| {
            let found = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().path())
                .find(|p| p.extension().is_some_and(|e| e == "html"))
                .expect("an .html file");
            std::fs::read_to_string(found)
        })
        .unwrap();
    for id in [
        "fig-flow",
        "fig-pressure",
        "fig-leakage",
        "fig-speed-gain",
        "fig-load-speed",
        "fig-bode-gain",
        "fig-bode-phase",
        "fig-small-amplitude",
        "fig-slot",
    ] {
        assert!(
            html.contains(&format!("id=\"{id}\"")),
            "{id} is in the review"
        );
    }
    assert!(html.contains(".rrd"), "the recording's file name");
    // Each sheet row of the review carries the window's verdict for that item.
    let items = &h.state().store.spec_items;
    assert!(!items.is_empty());
    for item in items {
        let pass = match item.verdict.passed() {
            Some(true) => "true",
            Some(false) => "false",
            None => "null",
        };
        let row = format!(
            "data-id=\"{}\" data-status=\"{}\" data-pass=\"{pass}\"",
            item.id,
            item.verdict.badge()
        );
        assert!(html.contains(&row), "{row}");
    }
    assert_eq!(html.matches("<tr class=\"item\"").count(), items.len());
}

#[test]
fn file_dialogs_choose_the_system_picker_or_the_in_window_dialog() {
    // README: File → File dialogs
    let mut h = common::harness();
    menu(&mut h, &["File", "File dialogs", "system picker"]);
    assert_eq!(
        h.state().dialogs.backend,
        valve_designer::ui::dialogs::Backend::System
    );
    assert_eq!(
        h.state().persisted().file_dialogs,
        valve_designer::ui::dialogs::Backend::System,
        "kept for the next session"
    );
    menu(&mut h, &["File", "File dialogs", "in-window dialog"]);
    assert_eq!(
        h.state().dialogs.backend,
        valve_designer::ui::dialogs::Backend::InWindow
    );
    menu(&mut h, &["File", "Open…"]);
    assert!(h.state().dialogs.is_open(), "the in-window dialog opens");
    click(&mut h, "Cancel");
    // Automatic, on a machine where the probe found no system picker: the in-window
    // dialog, and the status bar says why.
    let mut h = common::harness_with(|app| {
        app.dialogs.backend = valve_designer::ui::dialogs::Backend::Automatic;
        app.dialogs.system_available = Some(false);
    });
    menu(&mut h, &["File", "Open…"]);
    assert!(h.state().dialogs.is_open());
    assert!(shows(&h, "no system file picker here"));
}

/// The session as eframe would store it at exit, and the window restarted from it.
fn restart(h: &mut H) -> H {
    let settings = h.state().persisted();
    common::harness_with(move |app| {
        *app = DesignerApp::with_settings(&egui::Context::default(), settings);
        app.budget =
            valve_designer::ui::FrameBudget::every_stage(std::time::Duration::from_secs(20));
        app.show_timings = false;
    })
}

#[test]
fn file_quit_discard_throws_the_edits_away_for_good() {
    // README: File → Quit
    // README: Unsaved changes → Discard
    let f = Fixture::new();
    let mut h = f.opened();
    slider(&mut h, "overlap a", 25.0);
    assert!(h.state().title().contains('*'));
    menu(&mut h, &["File", "Quit"]);
    assert!(shows(&h, "Unsaved changes"), "asks before discarding");
    click(&mut h, "Discard");
    assert_eq!(
        h.state().store.design.edges.overlap_um[0],
        78.0,
        "the file as on disk"
    );
    assert!(!h.state().unsaved());
    assert_eq!(
        design_from(&f.path("valve.toml")).edges.overlap_um[0],
        78.0,
        "the file is untouched"
    );
    // Start again: the window shows the file, not the discarded edit.
    let h2 = restart(&mut h);
    assert_eq!(h2.state().store.design.edges.overlap_um[0], 78.0);
    assert!(!h2.state().title().contains('*'));
    assert!(shows(&h2, &f.path("valve.toml").display().to_string()));
    assert!(!shows(&h2, "unsaved changes"));
}

#[test]
fn discarding_an_unsaved_new_design_goes_back_to_its_last_saved_state() {
    // README: Unsaved changes → Discard
    let mut h = common::harness();
    menu(&mut h, &["File", "Presets", "trapezoid-a0.6"]);
    slider(&mut h, "overlap b", 44.0);
    // The session is stored and restored with the edit (eframe saves it periodically).
    let mut h = restart(&mut h);
    assert_eq!(h.state().store.design.edges.overlap_um[1], 44.0);
    menu(&mut h, &["File", "Quit"]);
    click(&mut h, "Discard");
    assert_eq!(
        h.state().store.design,
        presets::load("trapezoid-a0.6").unwrap()
    );
    let h2 = restart(&mut h);
    assert_eq!(
        h2.state().store.design,
        presets::load("trapezoid-a0.6").unwrap()
    );
    assert!(!h2.state().unsaved());
}

#[test]
fn file_quit_save_writes_the_file_then_closes() {
    // README: Unsaved changes → Save
    let f = Fixture::new();
    let mut h = f.opened();
    slider(&mut h, "overlap a", 25.0);
    menu(&mut h, &["File", "Quit"]);
    assert!(!h.state().closing());
    click(&mut h, "Save");
    assert_eq!(design_from(&f.path("valve.toml")).edges.overlap_um[0], 25.0);
    assert!(!h.state().unsaved());
    assert!(h.state().closing(), "then the window closes");
}

#[test]
fn file_quit_save_without_a_file_asks_for_one_and_a_cancel_keeps_the_window() {
    // README: Unsaved changes → Save
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    slider(&mut h, "overlap a", 33.0);
    menu(&mut h, &["File", "Quit"]);
    click(&mut h, "Save");
    assert!(shows(&h, "Save design"), "asks for a file");
    click(&mut h, "Cancel");
    assert!(h.state().unsaved());
    assert_eq!(h.state().store.design.edges.overlap_um[0], 33.0);
    assert!(!h.state().closing(), "the window stays");
    // Asked again, saved through the dialog: then it closes.
    menu(&mut h, &["File", "Quit"]);
    click(&mut h, "Save");
    save_file(&mut h, "Save design");
    assert!(!h.state().unsaved());
    assert_eq!(
        design_from(&f.path("Trapezoid_a_0.8_mm.toml"))
            .edges
            .overlap_um[0],
        33.0
    );
    h.run();
    assert!(h.state().closing());
}

#[test]
fn file_quit_cancel_keeps_the_edits() {
    // README: Unsaved changes → Cancel
    let mut h = common::harness();
    slider(&mut h, "overlap a", 31.0);
    menu(&mut h, &["File", "Quit"]);
    click(&mut h, "Cancel");
    assert!(!shows(&h, "Unsaved changes"));
    assert_eq!(h.state().store.design.edges.overlap_um[0], 31.0);
    assert!(h.state().unsaved());
}

#[test]
fn closing_the_window_with_unsaved_edits_asks_first() {
    // README: Window → close (title shows * while unsaved)
    let mut h = common::harness();
    assert!(!h.state().title().contains('*'));
    slider(&mut h, "overlap a", 31.0);
    assert!(h.state().title().contains('*'));
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.run();
    assert!(shows(&h, "Unsaved changes"));
    click(&mut h, "Cancel");
    assert_eq!(h.state().store.design.edges.overlap_um[0], 31.0);
}

#[test]
fn the_last_session_is_restored_at_start() {
    // README: Window → last session restored at start
    let mut h = common::harness();
    slider(&mut h, "overlap a", 33.0);
    click(&mut h, "Leakage");
    let h2 = restart(&mut h);
    assert_eq!(h2.state().store.design.edges.overlap_um[0], 33.0);
    assert!(h2.state().unsaved(), "still marked unsaved");
    assert_eq!(h2.state().store.settings.tab, Tab::Leakage);
}

// ----- Edit ---------------------------------------------------------------------------

#[test]
fn edit_undo_and_redo_by_menu_and_shortcut() {
    // README: Edit → Undo (Ctrl+Z)
    // README: Edit → Redo (Ctrl+Shift+Z)
    let mut h = common::harness();
    slider(&mut h, "overlap b", 35.0);
    menu(&mut h, &["Edit", "Undo"]);
    assert_eq!(h.state().store.design.edges.overlap_um[1], 20.0);
    assert!(!h.state().stale(), "results follow the undo");
    menu(&mut h, &["Edit", "Redo"]);
    assert_eq!(h.state().store.design.edges.overlap_um[1], 35.0);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design.edges.overlap_um[1], 20.0);
    shortcut(&mut h, SHIFT_COMMAND, Key::Z);
    assert_eq!(h.state().store.design.edges.overlap_um[1], 35.0);
}

// ----- Recording ----------------------------------------------------------------------

#[test]
fn recording_export_design_writes_a_recording_with_pins() {
    // README: Recording → Export design to Rerun (.rrd)… (Ctrl+Shift+E)
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    click(&mut h, "Pin design");
    menu(&mut h, &["Recording", "Export design to Rerun (.rrd)…"]);
    save_file(&mut h, "Export design recording");
    let path = f.path("Trapezoid_a_0.8_mm.rrd");
    let (paths, _) = entities(&read_rrd(&path));
    for p in [
        "/design/trapezoid_a_0.8_mm/design_toml",
        "/design/trapezoid_a_0.8_mm/curves/speed_gain/design",
    ] {
        assert!(paths.contains(p), "{p} in {paths:?}");
    }
    assert!(
        paths.iter().any(|p| p.starts_with("/pins/")),
        "the pin is exported: {paths:?}"
    );
    // The shortcut opens the same dialog.
    shortcut(&mut h, SHIFT_COMMAND, Key::E);
    assert!(shows(&h, "Export design recording"));
}

#[test]
fn recording_a_session_then_saving_it_gives_one_step_per_edit() {
    // README: Recording → Record session / Stop recording (Ctrl+R)
    // README: Recording → Save session recording…
    let f = Fixture::new();
    let sessions = f.path("sessions");
    let s2 = sessions.clone();
    let mut h = f.harness(move |app| app.session_dir = Some(s2));
    menu(&mut h, &["Recording", "Save session recording…"]);
    assert!(
        !h.state().dialogs.is_open(),
        "nothing to save before recording"
    );
    menu(&mut h, &["Recording", "Record session"]);
    common::settle(&mut h);
    h.run();
    assert!(
        shows(&h, "REC 1 edits"),
        "the status bar shows the recording"
    );
    for (label, value) in [
        ("overlap a", 25.0),
        ("overlap b", 28.0),
        ("small base a", 0.9),
    ] {
        slider(&mut h, label, value);
        common::settle(&mut h);
        h.run();
    }
    assert!(shows(&h, "REC 4 edits"));
    // An exploration tool's summary goes into the recording too.
    click(&mut h, "Exploration");
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    menu(&mut h, &["Recording", "Save session recording…"]);
    save_file(&mut h, "Save session recording");
    let (paths, edits) = entities(&read_rrd(&f.path("session.rrd")));
    assert_eq!(edits.len(), 5, "four edits and the tool: {edits:?}");
    assert_eq!(edits[4], "predesign finished");
    assert!(
        edits[0].starts_with("start: Trapezoid a=0.8 mm"),
        "{edits:?}"
    );
    assert!(edits[1].contains("edges.overlap_um"), "{edits:?}");
    assert!(edits[3].contains("slot.small_base_mm"), "{edits:?}");
    assert!(paths.contains("/session/steps/0003/curves/speed_gain/design"));
    assert!(paths.contains("/session/tools/predesign"), "{paths:?}");
    // Stop: the recording is also kept in the session folder.
    menu(&mut h, &["Recording", "Stop recording"]);
    assert!(h.state().recorder.is_none());
    assert!(!shows(&h, "REC "));
    let kept: Vec<_> = std::fs::read_dir(&sessions).unwrap().collect();
    assert_eq!(kept.len(), 1);
    // The shortcut starts a new one.
    shortcut(&mut h, Modifiers::COMMAND, Key::R);
    assert!(h.state().recorder.is_some());
}

#[test]
fn a_recorded_session_is_saved_on_exit() {
    // README: Recording → saved on exit
    let f = Fixture::new();
    let sessions = f.path("sessions");
    let s2 = sessions.clone();
    let mut h = f.harness(move |app| app.session_dir = Some(s2));
    menu(&mut h, &["Recording", "Record session"]);
    common::settle(&mut h);
    slider(&mut h, "overlap a", 25.0);
    common::settle(&mut h);
    h.run();
    // What eframe calls when the window closes.
    eframe::App::on_exit(h.state_mut());
    let kept: Vec<PathBuf> = std::fs::read_dir(&sessions)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(kept.len(), 1);
    let (_, edits) = entities(&read_rrd(&kept[0]));
    assert_eq!(edits.len(), 2, "{edits:?}");
}

#[test]
fn recording_streams_live_to_a_viewer_listening_at_the_address() {
    // README: Recording → Stream live to a running Rerun viewer
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = std::net::SocketAddr::from(([127, 0, 0, 1], port));
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap();
    let (rx, _server) = {
        let _guard = runtime.enter();
        rerun::external::re_grpc_server::spawn_with_recv(
            addr,
            rerun::ServerOptions::default(),
            rerun::external::re_grpc_server::shutdown::never(),
        )
    };
    let start = std::time::Instant::now();
    while std::net::TcpStream::connect(addr).is_err() {
        assert!(start.elapsed().as_secs() < 10, "the gRPC sink listens");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let mut h = common::harness();
    click(&mut h, "Recording");
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    h.get_by_label("viewer address")
        .set_text_value_accesskit(&url);
    h.run();
    assert_eq!(h.state().store.settings.recording.viewer_url, url);
    assert!(h.state().store.settings.recording.stream);
    click(&mut h, "Record session");
    common::settle(&mut h);
    h.run();
    assert!(shows(&h, "· live"), "the status bar says it streams");
    for (label, value) in [("overlap a", 26.0), ("overlap d", 27.0)] {
        slider(&mut h, label, value);
        common::settle(&mut h);
        h.run();
    }
    // Flushes the live stream (saving flushes every stream).
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().save_session(&dir.path().join("s.rrd"));
    let mut edits = Vec::new();
    let start = std::time::Instant::now();
    while edits.len() < 3 {
        assert!(
            start.elapsed().as_secs() < 20,
            "edits arrived live: {edits:?}"
        );
        let Ok(msg) = rx.recv_timeout(std::time::Duration::from_millis(200)) else {
            continue;
        };
        if let Some(re_log_channel::DataSourceMessage::LogMsg(m)) = msg.into_data() {
            edits.extend(entities(&[m]).1);
        }
    }
    assert!(edits[0].starts_with("start: "), "{edits:?}");
    assert!(edits[1].contains("edges.overlap_um"), "{edits:?}");
    assert!(edits[2].contains("edges.overlap_um"), "{edits:?}");
}

// ----- Reference ----------------------------------------------------------------------

#[test]
fn reference_menu_switches_between_shipped_preset_design_file_and_measured_curve() {
    // README: Reference → Existing servo (shipped, model stand-in)
    // README: Reference → Preset
    // README: Reference → Design file…
    // README: Reference → Measured CSV (opening_pct, speed_mm_s)…
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    let worst = |h: &H| {
        h.state()
            .store
            .analysis()
            .unwrap()
            .mixability
            .as_ref()
            .unwrap()
            .max_abs_dv_m_s
    };
    let shipped = worst(&h);
    assert!(shows(&h, "MODEL STAND-IN"));
    menu(&mut h, &["Reference", "Preset", "rectangular-1.38"]);
    assert_eq!(h.state().reference().name, "Rectangular slot 1.38 mm");
    assert!(shows(&h, "computed from a design by this model"));
    let rect = worst(&h);
    assert!((rect - shipped).abs() > 1e-4, "{rect} vs {shipped}");
    menu(
        &mut h,
        &["Reference", "Existing servo (shipped, model stand-in)"],
    );
    assert_eq!(worst(&h), shipped);
    menu(&mut h, &["Reference", "Design file…"]);
    pick_file(&mut h, "Reference design", "reference.toml");
    assert!((worst(&h) - rect).abs() < 1e-12, "same design, same curve");
    menu(
        &mut h,
        &["Reference", "Measured CSV (opening_pct, speed_mm_s)…"],
    );
    pick_file(&mut h, "Measured reference curve", "speed.csv");
    assert!(shows(&h, "measured curve"));
    assert_eq!(h.state().reference().name, "speed.csv");
    // A broken CSV names its line and keeps the measured reference.
    menu(
        &mut h,
        &["Reference", "Measured CSV (opening_pct, speed_mm_s)…"],
    );
    pick_file(&mut h, "Measured reference curve", "broken.csv");
    let banner = h.state().error_banner.clone().unwrap();
    assert!(banner.contains("line 3"), "{banner}");
    assert_eq!(h.state().reference().name, "speed.csv");
}

#[test]
fn reference_panel_buttons_do_what_the_menu_does() {
    // README: Reference panel → shipped, design file…, measured CSV…
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    click(&mut h, "design file…");
    pick_file(&mut h, "Reference design", "reference.toml");
    assert_eq!(h.state().reference().name, "Rectangular slot 1.38 mm");
    click(&mut h, "measured CSV…");
    pick_file(&mut h, "Measured reference curve", "speed.csv");
    assert_eq!(h.state().reference().name, "speed.csv");
    click(&mut h, "shipped");
    assert_eq!(
        h.state().reference().name,
        valve_designer::io::reference::default_reference().name
    );
}

#[test]
fn manufacturing_rules_warn_beside_the_design_with_the_users_limits() {
    // README: Design panel → manufacturing rules: warnings
    let mut h = common::harness();
    common::settle(&mut h);
    // The study's valve has one slot per edge: the one warning.
    click(&mut h, "manufacturing rules: 1 warning(s)");
    assert!(shows(&h, "1 slot per edge"));
    slider(&mut h, "radius b", 12.0);
    common::settle(&mut h);
    assert!(shows(&h, "manufacturing rules: 2 warning(s)"));
    assert!(shows(&h, "edge b: radius 12 µm is not a sharp edge"));
    // The limit is the user's: with sharp edges up to 15 µm the warning goes.
    click(&mut h, "Limits (editable)");
    h.get_by_label("sharp edge: radius max")
        .set_value_accesskit(15.0);
    h.run();
    assert_eq!(
        h.state()
            .store
            .settings
            .limits
            .manufacturing
            .sharp_edge_max_um,
        15.0
    );
    assert!(shows(&h, "manufacturing rules: 1 warning(s)"));
    assert!(!shows(&h, "is not a sharp edge"));
}

#[test]
fn declared_items_are_stated_and_cleared_in_the_specification_panel() {
    // README: Specification → Declared items (SPEC §18): State protection filter / Clear protection filter
    use valve_designer::analysis::Verdict;
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    let verdict = |h: &H, id: &str| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.id == id)
            .map(|i| i.verdict)
    };
    assert_eq!(verdict(&h, "filter"), Some(Verdict::Declared));
    assert!(shows(&h, "DECLARED"));
    click(&mut h, "Declared items (SPEC §18)");
    common::find(&h, "protection filter — 100 µm (Table 2)").focus();
    h.run();
    common::find(&h, "protection filter — 100 µm (Table 2)")
        .type_text("Pall HC9600, 100 µm absolute");
    h.run();
    click(&mut h, "State protection filter");
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "filter" && i.verdict == Verdict::Stated)
    });
    assert_eq!(
        h.state().store.settings.limits.declared["filter"].text,
        "Pall HC9600, 100 µm absolute"
    );
    assert!(shows(&h, "STATED"));
    assert_eq!(verdict(&h, "lever_loads"), Some(Verdict::Declared));
    click(&mut h, "Clear protection filter");
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "filter" && i.verdict == Verdict::Declared)
    });
    assert!(h.state().store.settings.limits.declared.is_empty());
}

#[test]
fn the_pump_budget_takes_a_measured_seized_flow_and_the_rated_flow_a_limit() {
    // README: Specification → seized consumption measured / rated flow min / input load max
    use valve_designer::analysis::Verdict;
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    let item = |h: &H, id: &str| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.id == id)
            .cloned()
            .unwrap()
    };
    assert_eq!(item(&h, "rated_flow_70bar").verdict, Verdict::Info);
    click(&mut h, "Limits (editable)");
    click(&mut h, "seized consumption measured");
    assert_eq!(
        h.state()
            .store
            .settings
            .limits
            .seized_consumption_measured_l_min,
        Some(4.7)
    );
    common::run_until(&mut h, 120, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "pump_flow_budget" && i.value_text.contains("4.70 measured"))
    });
    click(&mut h, "rated flow min");
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "rated_flow_70bar" && i.verdict == Verdict::Pass)
    });
    // 5.49 L/min against the 5 L/min a new limit starts at.
    assert!(shows(&h, "≥ 5 L/min"));
    h.get_by_label("input load max").set_value_accesskit(1.0);
    h.run();
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "input_load" && i.verdict == Verdict::Fail)
    });
    assert_eq!(h.state().store.settings.limits.input_load_max_n, 1.0);
}

#[test]
fn the_input_load_assumptions_are_design_fields() {
    // README: Design panel → Input load (assumptions, E22): jet angle θ (assumed), spool friction (assumed)
    let mut h = common::harness_with(|_| {});
    let before = h
        .state()
        .store
        .spec_items
        .iter()
        .find(|i| i.id == "input_load")
        .unwrap()
        .value
        .unwrap();
    click(&mut h, "Input load (assumptions, E22)");
    h.get_by_label("jet angle θ (assumed)")
        .set_value_accesskit(45.0);
    h.get_by_label("spool friction (assumed)")
        .set_value_accesskit(3.0);
    h.run();
    let d = &h.state().store.design;
    assert_eq!(
        (d.flow.jet_angle_deg, d.stroke.spool_friction_n),
        (45.0, 3.0)
    );
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "input_load" && i.value.is_some_and(|v| v > before + 1.0))
    });
    assert!(shows(&h, "assumed θ = 45"));
}

#[test]
fn every_plot_saves_as_png_or_svg() {
    // README: Plots → Save plot as PNG / SVG
    // (Every plot of the window, one by one, in tests/plot_export.rs.)
    let f = Fixture::new();
    let mut h = f.harness(|app| app.set_tab(Tab::SpeedGain));
    click(&mut h, "Save speed gain…");
    click(&mut h, "Save plot as SVG…");
    save_file(&mut h, "Save plot as SVG");
    let svg = std::fs::read_to_string(f.path("speed-gain-trapezoid-a-0-8-mm.svg")).unwrap();
    assert!(svg.contains("data-name=\"speed gain: Trapezoid a=0.8 mm\""));
    click(&mut h, "Save speed gain…");
    click(&mut h, "Save plot as PNG…");
    save_file(&mut h, "Save plot as PNG");
    let png = std::fs::read(f.path("speed-gain-trapezoid-a-0-8-mm.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// The series of the SVG plot saved by the button `button` (the file the status line
/// names).
fn saved_series(h: &mut H, button: &str) -> Vec<Saved> {
    read_svg(&plot_files::save(h, button, "SVG"))
}

fn has(series: &[Saved], prefix: &str) -> bool {
    series.iter().any(|s| s.name.starts_with(prefix))
}

fn points_of<'a>(series: &'a [Saved], prefix: &str) -> &'a [[f64; 2]] {
    &series
        .iter()
        .find(|s| s.name.starts_with(prefix))
        .unwrap_or_else(|| {
            panic!(
                "no {prefix:?} in {:?}",
                series.iter().map(|s| &s.name).collect::<Vec<_>>()
            )
        })
        .points
}

/// The numbers of a CSV file's rows after its first `skip` lines.
fn csv_rows(path: &Path, skip: usize) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(skip)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn the_overlays_list_switches_every_overlay_of_the_curve_tabs() {
    // README: Plots → Overlays: reference / compared design / bench curves / flow test / servo bench / measured Bode / pin …
    let f = Fixture::new();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in [
        "bench.csv",
        "flow_test.csv",
        "servo_bench.csv",
        "measured_bode.csv",
    ] {
        std::fs::copy(examples.join(name), f.path(name)).unwrap();
    }
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "bench.csv");
    click(&mut h, "Speed gain from flow test…");
    pick_file(&mut h, "Valve flow-gain test", "flow_test.csv");
    click(&mut h, "Servo bench (servo-level model update)");
    click(&mut h, "Load servo speeds CSV…");
    pick_file(&mut h, "Servo-bench speeds", "servo_bench.csv");
    click(&mut h, "Bode");
    click(&mut h, "Measured Bode CSV…");
    pick_file(&mut h, "Measured frequency response", "measured_bode.csv");
    click(&mut h, "Pin design");
    click(&mut h, "Compare");
    click(&mut h, "a preset");
    click(&mut h, "rectangular-1.38");
    common::run_until(&mut h, 60, |app| app.tools.compare.running.is_none());
    let x_max_mm = h.state().store.design.stroke.x_max_mm;

    // The speed gain: every overlay that applies, each with its legend entry.
    click(&mut h, "Speed gain");
    let all = saved_series(&mut h, "Save speed gain…");
    let entries = [
        ("reference", "reference ("),
        ("compared design", "A: Rectangular slot 1.38 mm"),
        ("bench curves", "measured speed gain [mm/s] (bench.csv)"),
        ("flow test", "flow test: predicted speed (flow_test.csv)"),
        (
            "servo bench",
            "servo bench: rod speed, no load (servo_bench.csv)",
        ),
        ("pin Trapezoid a=0.8 mm #1", "pin: Trapezoid a=0.8 mm #1"),
    ];
    for (_, legend) in entries {
        assert!(
            has(&all, legend),
            "{legend} in {:?}",
            all.iter().map(|s| &s.name).collect::<Vec<_>>()
        );
    }
    // The servo bench's points are the file's no-load rows (both bodies drive there).
    let rows: Vec<[f64; 2]> = csv_rows(&f.path("servo_bench.csv"), 2)
        .into_iter()
        .filter(|r| r[1] == 0.0)
        .map(|r| [r[0], r[2]])
        .collect();
    assert_eq!(rows.len(), 20);
    let drawn = points_of(&all, "servo bench: ");
    assert_eq!(drawn.len(), rows.len());
    for (a, b) in drawn.iter().zip(&rows) {
        assert!(
            (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
            "{a:?} vs {b:?}"
        );
    }
    // Each box takes its overlay off (and only it) and puts it back.
    for (label, legend) in entries {
        click(&mut h, label);
        let off = saved_series(&mut h, "Save speed gain…");
        assert!(!has(&off, legend), "{label} off hides {legend}");
        for (_, other) in entries.iter().filter(|(l, _)| *l != label) {
            assert!(has(&off, other), "{label} off keeps {other}");
        }
        click(&mut h, label);
    }
    assert!(h.state().store.settings.overlays.flow_test, "back on");

    // The flow gain: the flowmeter test's Q_c at its openings (mm → % of x_max).
    click(&mut h, "Flow gain");
    let flow = saved_series(&mut h, "Save flow gain…");
    let test: Vec<[f64; 2]> = csv_rows(&f.path("flow_test.csv"), 1)
        .into_iter()
        .map(|r| [r[0] / x_max_mm * 100.0, r[1]])
        .collect();
    let drawn = points_of(&flow, "flow test: measured Q_c (flow_test.csv)");
    assert_eq!(drawn.len(), test.len());
    for (a, b) in drawn.iter().zip(&test) {
        assert!(
            (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
            "{a:?} vs {b:?}"
        );
    }
    assert!(has(&flow, "A: Rectangular slot 1.38 mm") && has(&flow, "measured flow gain"));

    // The Bode tab: the measured response and the compared design's, switched off.
    click(&mut h, "Bode");
    let shown = saved_series(&mut h, "Save Bode gain…");
    assert!(has(&shown, "measured: measured_bode.csv"));
    click(&mut h, "measured Bode");
    let hidden = saved_series(&mut h, "Save Bode gain…");
    assert!(!has(&hidden, "measured: "));
    click(&mut h, "measured Bode");

    // The review draws what the tabs show: here with the flow test off.
    click(&mut h, "flow test");
    menu(&mut h, &["File", "Export review…"]);
    save_file(&mut h, "Export design review");
    let html = std::fs::read_dir(f.path(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "html"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .expect("the review");
    let figure = &html[html.find("id=\"fig-speed-gain\"").unwrap()..];
    let svg = &figure[figure.find("<svg").unwrap()..];
    let fig = plot_files::parse_svg(&svg[..svg.find("</svg>").unwrap() + "</svg>".len()]);
    for legend in [
        "pin: Trapezoid a=0.8 mm #1",
        "servo bench: ",
        "measured speed gain",
        "A: Rectangular slot 1.38 mm",
    ] {
        assert!(has(&fig, legend), "{legend} in the review");
    }
    assert!(!has(&fig, "flow test: "), "the flow test is off");
    // Kept with the session.
    assert!(!h.state().persisted().overlays.flow_test);
}

#[test]
fn the_flow_gain_tab_draws_the_force_at_the_input_lever() {
    // README: Plots → Flow gain: force at the input lever (E22)
    let mut h = common::harness_with(|_| {});
    click(&mut h, "Flow gain");
    assert!(shows(
        &h,
        "both bodies (assumed: jet angle 69°, spool friction 1 N each)"
    ));
    assert!(shows(&h, "body 1 lost"));
    assert!(shows(&h, "spec ≤ 3 N"));
}

#[test]
fn spec_limits_are_edited_saved_loaded_and_drive_the_checklist_and_the_doe_goals() {
    // README: Specification → Limits (editable): every limit, Reset to SPEC defaults, Save limits…, Load limits…
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    let dead_item = |h: &H| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.id == "dead_stroke")
            .unwrap()
            .clone()
    };
    let dead = |h: &H| dead_item(h).verdict;
    // The study's reading (the overlap per side) passes; the flow-threshold band, chosen
    // in the readings (SPEC §18), is 0.204 mm > 0.2 mm.
    assert_eq!(dead(&h), valve_designer::analysis::Verdict::Pass);
    click(&mut h, "dead stroke reading");
    click(&mut h, "flow-threshold");
    assert_eq!(
        h.state().store.settings.limits.dead_stroke_reading,
        valve_designer::analysis::spec::DeadStrokeReading::FlowThreshold
    );
    assert_eq!(
        dead(&h),
        valve_designer::analysis::Verdict::Fail,
        "0.204 mm > 0.2 mm"
    );
    click(&mut h, "Limits (editable)");
    h.get_by_label("dead stroke max").set_value_accesskit(0.25);
    h.run();
    assert_eq!(h.state().store.settings.limits.dead_stroke_max_mm, 0.25);
    assert_eq!(dead(&h), valve_designer::analysis::Verdict::Pass);
    assert!(shows(&h, "required ≤ 0.25 mm (band at 1 % of max |Q_L|)"));
    // The dead band's flow threshold is the user's too: a lower one, a shorter dead stroke
    // (the overlap part stays).
    let dead_value = |h: &H| dead_item(h).value.unwrap();
    let at_1_pct = dead_value(&h);
    h.get_by_label("dead band flow threshold")
        .set_value_accesskit(0.5);
    h.run();
    assert_eq!(
        h.state().store.settings.limits.dead_stroke_threshold_pct,
        0.5
    );
    // The figures are computed again on the recompute worker.
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "dead_stroke" && i.value.is_some_and(|v| v < at_1_pct - 0.01))
    });
    assert!(shows(&h, "required ≤ 0.25 mm (band at 0.5 % of max |Q_L|)"));
    h.get_by_label("dead band flow threshold")
        .set_value_accesskit(1.0);
    h.run();
    // The servo-level speed ratio (SPEC §15) is timed at the maximum load in force: a
    // lighter one, the redundancy stage runs again on its worker and the ratio falls.
    let ratio = |h: &H| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.id == "one_body_speed_ratio")
            .and_then(|i| i.value)
    };
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "one_body_speed_ratio" && i.value.is_some())
    });
    let at_150 = ratio(&h).unwrap();
    h.get_by_label("one body failed: maximum load")
        .set_value_accesskit(130.0);
    h.run();
    common::run_until(&mut h, 60, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "one_body_speed_ratio" && i.value.is_some_and(|v| v < at_150 - 0.5))
    });
    assert!(shows(&h, "required 3…4 at 130 daN"));
    h.get_by_label("one body failed: maximum load")
        .set_value_accesskit(150.0);
    h.run();
    // The DOE goal of the dead stroke follows the limit.
    let goal = h
        .state()
        .explore
        .responses
        .iter()
        .find(|c| c.response == valve_designer::analysis::explore::doe::Response::DeadStroke)
        .unwrap()
        .goal;
    assert_eq!(
        goal.goal,
        valve_designer::analysis::explore::doe::Goal::Minimize {
            target: 0.125,
            upper: 0.25
        }
    );
    // A band upside down is named and not applied.
    h.get_by_label("oil temperature min")
        .set_value_accesskit(150.0);
    h.run();
    assert!(shows(&h, "not applied: temperature_min_c = 150"));
    assert_eq!(h.state().store.settings.limits.temperature_min_c, -40.0);
    h.get_by_label("oil temperature min")
        .set_value_accesskit(-40.0);
    h.run();
    // Saved, reset, loaded back.
    click(&mut h, "Save limits…");
    save_file(&mut h, "Save spec limits");
    let saved = f.path("spec-limits.toml");
    assert!(
        std::fs::read_to_string(&saved)
            .unwrap()
            .contains("dead_stroke_max_mm = 0.25")
    );
    click(&mut h, "Reset to SPEC defaults");
    assert_eq!(
        h.state().store.settings.limits,
        valve_designer::analysis::SpecLimits::default()
    );
    // Back to the study's reading: 0.060 mm per side passes.
    assert_eq!(dead(&h), valve_designer::analysis::Verdict::Pass);
    click(&mut h, "Load limits…");
    pick_file(&mut h, "Load spec limits", "spec-limits.toml");
    assert_eq!(h.state().store.settings.limits.dead_stroke_max_mm, 0.25);
    assert_eq!(
        h.state().store.settings.limits.dead_stroke_reading,
        valve_designer::analysis::spec::DeadStrokeReading::FlowThreshold,
        "the reading is saved with the limits"
    );
    // Kept with the session.
    let h2 = restart(&mut h);
    assert_eq!(h2.state().store.settings.limits.dead_stroke_max_mm, 0.25);
}

#[test]
fn the_checklist_reads_the_selected_design_as_the_study_does_and_finds_what_would_pass() {
    // README: Specification → Readings (SPEC §18): dead stroke reading, small amplitude reading, reversibility reading / an item's name (its why) / Find what would pass / Cancel search
    use valve_designer::analysis::Verdict;
    let mut h = common::harness();
    let item = |h: &H, id: &str| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.id == id)
            .unwrap()
            .clone()
    };
    // The expected figures from their sources (the design's numbers and SPEC §18's
    // closed forms), not copied from the window.
    let d = presets::default_design();
    let [ua, ub, uc, ud] = d.edges.overlap_um;
    let backlash_um = d.dynamics_or_default().lever_backlash_um;
    // E21: d_ext = G·max(0, u_b, u_d) + b_L/2, d_ret = G·max(0, u_a, u_c) + b_L/2 (mm).
    let g = d.stroke.lever_ratio;
    let d_ext = 1e-3 * (g * ub.max(ud).max(0.0) + 0.5 * backlash_um);
    let d_ret = 1e-3 * (g * ua.max(uc).max(0.0) + 0.5 * backlash_um);
    // The dead stroke per side, found by its row: 0.060 mm each way, PASS.
    assert_eq!(item(&h, "dead_stroke").verdict, Verdict::Pass);
    assert!(shows(
        &h,
        &format!(
            "{:.4} mm per side (extension {d_ext:.4}, retraction {d_ret:.4}",
            d_ext.max(d_ret)
        )
    ));
    // Its why, opened by clicking the row's name: the definition, the reading, the figure,
    // and the flow-threshold band beside it (FAIL).
    click(&mut h, "dead stroke at the lever");
    assert!(shows(&h, "reading: overlap per side (E21, the study's)"));
    assert!(shows(
        &h,
        "other reading, flow-threshold band (SPEC §6): 0.2041 mm"
    ));
    // The reversibility loads read as the study's hydraulic force, both bodies' P·S1 and
    // P·S2 (bar·mm² = 0.1 N; daN): 350.0 / 221.9 daN.
    assert_eq!(item(&h, "reversibility_extension").verdict, Verdict::Pass);
    let hydraulic_dan = |s_mm2: f64| 2.0 * d.supply.supply_bar * s_mm2 * 0.1 / 10.0;
    assert!(shows(
        &h,
        &format!("{:.1} daN", hydraulic_dan(d.jack.s1_mm2))
    ));
    assert!(shows(
        &h,
        &format!("{:.1} daN", hydraulic_dan(d.jack.s2_mm2))
    ));
    // The small-amplitude response fails, and its why says the lost-motion bound.
    common::run_until(&mut h, 120, |app| {
        app.store
            .spec_items
            .iter()
            .any(|i| i.id == "small_amplitude" && i.verdict == Verdict::Fail)
    });
    click(&mut h, "small-amplitude response (0.35 mm p-p)");
    // SPEC §18: through a lost motion L = d_ext + d_ret, at most (0.35 − L)/0.35.
    let bound_pct = 100.0 * (0.35 - (d_ext + d_ret)) / 0.35;
    assert!(shows(
        &h,
        &format!("lost-motion bound (pp − L)/pp = {bound_pct:.1} %")
    ));
    // Find what would pass, on a worker with its progress; a cancel keeps the sheet as it
    // was, a second run finds the four overlaps together, breaking nothing.
    click(&mut h, "Find what would pass");
    assert!(h.state().tools.to_pass.running.is_some());
    click(&mut h, "Cancel search");
    assert!(h.state().tools.to_pass.running.is_none());
    assert!(shows(&h, "search for what would pass cancelled"));
    assert!(item(&h, "small_amplitude").to_pass.is_none());
    click(&mut h, "Find what would pass");
    common::run_until(&mut h, 300, |app| app.tools.to_pass.running.is_none());
    let sa = item(&h, "small_amplitude");
    let found = sa.to_pass.expect("searched");
    let overlaps = found
        .changes
        .iter()
        .find(|c| c.param == "edges.overlap_um")
        .expect("the overlaps reach 80 %");
    assert!(overlaps.value < 11.7, "{overlaps:?}");
    assert!(shows(&h, "to pass: overlaps (all four) = "));
    // Searched against another reference, it is not shown as current.
    menu(&mut h, &["Reference", "Preset", "rectangular-1.38"]);
    common::settle(&mut h);
    assert!(item(&h, "small_amplitude").to_pass.is_none());
    menu(
        &mut h,
        &["Reference", "Existing servo (shipped, model stand-in)"],
    );
    common::settle(&mut h);
    assert!(
        item(&h, "small_amplitude").to_pass.is_none(),
        "a new reference is a new sheet: search again"
    );
    click(&mut h, "Find what would pass");
    common::run_until(&mut h, 300, |app| app.tools.to_pass.running.is_none());
    assert!(item(&h, "small_amplitude").to_pass.is_some());
    // The readings are the user's: less the seals, the extension load fails.
    click(&mut h, "reversibility reading");
    click(&mut h, "less-seals");
    assert_eq!(item(&h, "reversibility_extension").verdict, Verdict::Fail);
    assert!(
        !shows(&h, "to pass: overlaps (all four)"),
        "a search of other limits is not shown as current"
    );
    assert!(shows(
        &h,
        "the last search was of another design, limits, reference"
    ));
}

// ----- Toolbar, pins, tabs ------------------------------------------------------------

#[test]
fn pin_design_draws_the_pin_on_every_plot_including_load_speed() {
    // README: Toolbar → Pin design
    let mut h = common::harness();
    click(&mut h, "Pin design");
    assert_eq!(h.state().store.pins.len(), 1);
    slider(&mut h, "small base a", 0.6);
    let legend = "pin: Trapezoid a=0.8 mm #1";
    for tab in [
        "Speed gain",
        "Flow gain",
        "Pressure gain",
        "Leakage",
        "Load/speed",
    ] {
        click(&mut h, tab);
        assert!(shows(&h, legend), "{tab} shows the pin");
    }
    let pin = &h.state().store.pins[0];
    assert_ne!(
        pin.load_speed,
        h.state().store.analysis().unwrap().load_speed,
        "the pinned load/speed diagram is the pinned design's"
    );
}

#[test]
fn pinned_designs_can_be_hidden_renamed_and_removed() {
    // README: Pinned designs → show, name, x (remove)
    let mut h = common::harness();
    click(&mut h, "Pin design");
    click(&mut h, "Speed gain");
    assert!(shows(&h, "pin: Trapezoid a=0.8 mm #1"));
    h.get_by_label("pin name")
        .set_text_value_accesskit("first try");
    h.run();
    assert_eq!(h.state().store.pins[0].name, "first try");
    assert!(shows(&h, "pin: first try"));
    click(&mut h, "show");
    assert!(!h.state().store.pins[0].visible);
    assert!(!shows(&h, "pin: first try"), "hidden pins leave the legend");
    click(&mut h, "x");
    assert!(h.state().store.pins.is_empty());
}

#[test]
fn zoom_around_null_and_back_to_the_full_stroke() {
    // README: Toolbar → Zoom ±5 % around null / Full stroke
    let mut h = common::harness();
    click(&mut h, "Speed gain");
    let bounds = |h: &H| {
        egui_plot::PlotMemory::load(&h.ctx, egui::Id::unique(("plot", "speed_gain")))
            .expect("plot memory")
            .bounds()
            .range_x()
    };
    let full = bounds(&h);
    assert!(*full.start() < -99.0 && *full.end() > 99.0, "{full:?}");
    click(&mut h, "Zoom ±5 % around null");
    let zoomed = bounds(&h);
    assert!(
        (*zoomed.start() + 5.0).abs() < 0.01 && (*zoomed.end() - 5.0).abs() < 0.01,
        "{zoomed:?}"
    );
    click(&mut h, "Full stroke");
    let back = bounds(&h);
    assert!(*back.start() < -99.0 && *back.end() > 99.0, "{back:?}");
    assert!(shows(&h, "Zoom ±5 % around null"));
}

#[test]
fn every_tab_shows_its_view() {
    // README: Tabs → Overview, Speed gain, Flow gain, Pressure gain, Leakage, Load/speed, Redundancy, Trapezoid sweep, Bode, Time response, Reachable domain, Stability, Test bench, Exploration
    let mut h = common::harness();
    let views: [(&str, Tab, &str); 14] = [
        ("Speed gain", Tab::SpeedGain, "mixability band"),
        ("Flow gain", Tab::FlowGain, "flow gain (ports shorted)"),
        ("Pressure gain", Tab::PressureGain, "P1 (chamber 1)"),
        ("Leakage", Tab::Leakage, "leakage (ports blocked)"),
        ("Load/speed", Tab::LoadSpeed, "extension, X = +x_max"),
        ("Redundancy", Tab::Redundancy, "fight force, rod at rest"),
        ("Trapezoid sweep", Tab::Sweep, "Run sweep"),
        ("Bode", Tab::Bode, "Template file…"),
        ("Time response", Tab::TimeResponse, "amplitude at the lever"),
        (
            "Reachable domain",
            Tab::Reachable,
            "Find the dynamic boundary",
        ),
        ("Stability", Tab::Stability, "Run the stability matrix"),
        ("Test bench", Tab::TestBench, "Load measured CSV…"),
        ("Exploration", Tab::Exploration, "Pre-design"),
        ("Overview", Tab::Overview, "extension, X = +x_max"),
    ];
    for (label, tab, content) in views {
        click(&mut h, label);
        assert_eq!(h.state().store.settings.tab, tab);
        assert!(shows(&h, content), "{label} shows {content}");
    }
    assert!(
        shows(&h, "flow gain (ports shorted)"),
        "overview: all plots"
    );
}

// ----- Design panel -------------------------------------------------------------------

#[test]
fn design_sliders_take_typed_values_and_the_curves_follow() {
    // README: Design panel → sliders (drag or type a value)
    let mut h = common::harness();
    let before = h.state().store.analysis().unwrap().curves.speed_m_s.clone();
    slider(&mut h, "small base a", 1.1);
    assert_eq!(h.state().store.design.slot.small_base_mm, 1.1);
    let after = &h.state().store.analysis().unwrap().curves.speed_m_s;
    assert!((after[240] - before[240]).abs() > 1e-3);
    // An impossible combination is named at its field and the last result stays.
    slider(&mut h, "S_max (all slots)", 0.3);
    assert!(shows(&h, "invalid: slot.full_open_area_mm2 = 0.3"));
    assert!(h.state().stale());
}

#[test]
fn slot_shape_rectangular_or_trapezoid_given_by_b_or_s_max() {
    // README: Design panel → rectangular / trapezoid, large base b / full-open area S_max
    let mut h = common::harness();
    click(&mut h, "rectangular");
    let s = &h.state().store.design.slot;
    assert_eq!(s.large_base_mm, Some(s.small_base_mm), "a = b");
    click(&mut h, "trapezoid");
    slider(&mut h, "S_max (all slots)", 1.488);
    click(&mut h, "large base b");
    assert!(h.state().store.design.slot.large_base_mm.is_some());
    assert!(h.state().store.design.slot.full_open_area_mm2.is_none());
    click(&mut h, "full-open area S_max");
    assert!(h.state().store.design.slot.full_open_area_mm2.is_some());
}

#[test]
fn locked_radii_move_together() {
    // README: Design panel → lock the four radii
    let mut h = common::harness();
    if !h.state().store.settings.panel.lock_radii {
        click(&mut h, "lock the four radii");
    }
    assert!(h.state().store.settings.panel.lock_radii);
    slider(&mut h, "edge radius (all)", 4.0);
    assert_eq!(h.state().store.design.edges.radius_um, [4.0; 4]);
    click(&mut h, "lock the four radii");
    slider(&mut h, "radius b", 7.0);
    assert_eq!(h.state().store.design.edges.radius_um, [4.0, 7.0, 4.0, 4.0]);
}

#[test]
fn profile_slot_vertices_are_dragged_added_removed_and_undone() {
    // README: Design panel → profile: drag a vertex, vertex table, Add vertex, remove
    let mut h = common::harness();
    let speeds = |h: &H| h.state().store.analysis().unwrap().curves.speed_m_s.clone();
    let trapezoid = speeds(&h);
    click(&mut h, "profile");
    let p = h.state().store.design.slot.profile_mm.clone().unwrap();
    assert_eq!(p.len(), 2);
    // The trapezoid as two vertices: the same valve, the same curves.
    assert_eq!(speeds(&h), trapezoid);
    click(&mut h, "Add vertex");
    let p = h.state().store.design.slot.profile_mm.clone().unwrap();
    assert_eq!(p.len(), 3);
    assert!(
        (p[1][0] - 0.465).abs() < 1e-12 && (p[1][1] - 1.6).abs() < 1e-9,
        "{p:?}"
    );
    let three = speeds(&h);
    for (a, b) in three.iter().zip(&trapezoid) {
        assert!((a - b).abs() < 1e-9, "a vertex on the line changes nothing");
    }
    // Drag the middle vertex up and to the right: wider there, further along.
    let centre = h.get_by_label("profile vertex 1").rect().center();
    h.hover_at(centre);
    h.run();
    h.drag_at(centre);
    h.run();
    let to = centre + egui::vec2(12.0, -20.0);
    h.hover_at(to);
    h.run();
    h.drop_at(to);
    h.run();
    let moved = h.state().store.design.slot.profile_mm.clone().unwrap();
    assert!(moved[1][1] > p[1][1] + 0.05, "{moved:?}");
    assert!(moved[1][0] > p[1][0], "{moved:?}");
    assert_eq!(
        (moved[0], moved[2]),
        (p[0], p[2]),
        "only the dragged vertex moves"
    );
    assert!(
        speeds(&h)[300] > three[300] + 1e-3,
        "a wider slot is faster at +50 %"
    );
    // Undo: the whole drag is one step.
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design.slot.profile_mm.clone().unwrap(), p);
    // Remove the inner vertex, then back to a trapezoid of the first and last widths.
    click(&mut h, "remove 1");
    assert_eq!(
        h.state()
            .store
            .design
            .slot
            .profile_mm
            .clone()
            .unwrap()
            .len(),
        2
    );
    click(&mut h, "trapezoid");
    assert_eq!(h.state().store.design.slot.profile_mm, None);
    assert!((h.state().store.design.large_base_mm() - 2.4).abs() < 1e-9);
    assert_eq!(speeds(&h), trapezoid);
}

#[test]
fn restriction_fitted_switches_the_restriction() {
    // README: Design panel → restriction fitted
    let mut h = common::harness();
    let with = h
        .state()
        .store
        .analysis()
        .unwrap()
        .figures
        .seized_consumption_m3_s;
    click(&mut h, "restriction fitted");
    assert!(!h.state().store.design.restriction.enabled);
    let without = h
        .state()
        .store
        .analysis()
        .unwrap()
        .figures
        .seized_consumption_m3_s;
    assert!(without > with * 1.2, "{without} vs {with}");
    assert!(shows(&h, "%pilot: no restriction"));
}

#[test]
fn the_restriction_gets_its_own_flow_coefficient() {
    // README: Design panel → own C_q (else the edges' flow C_q), restriction C_q
    let mut h = common::harness();
    let figure = |h: &H| {
        let f = &h.state().store.analysis().unwrap().figures;
        (f.restriction_flow_m3_s.unwrap(), f.seized_consumption_m3_s)
    };
    let (q0, seized0) = figure(&h);
    click(&mut h, "own C_q (else the edges' flow C_q)");
    assert_eq!(h.state().store.design.restriction.cq, Some(0.7));
    assert_eq!(
        figure(&h),
        (q0, seized0),
        "the same coefficient: the same valve"
    );
    slider(&mut h, "restriction C_q", 0.8);
    let (q1, seized1) = figure(&h);
    // The restriction alone passes in proportion to its C_q; the seized flow grows less.
    assert!((q1 / q0 - 0.8 / 0.7).abs() < 1e-9, "{q1} vs {q0}");
    assert!(seized1 > seized0 && seized1 / seized0 < 0.8 / 0.7);
    // The edges' C_q no longer moves the restriction.
    click(&mut h, "Flow constants");
    slider(&mut h, "C_q", 0.65);
    assert!((figure(&h).0 - q1).abs() < 1e-15);
    slider(&mut h, "restriction C_q", 2.0);
    let e = h.state().store.errors.clone().unwrap();
    assert!(
        e.for_key(valve_designer::design::Field::RestrictionCq)
            .is_some(),
        "{e}"
    );
}

#[test]
fn fluid_by_temperature_or_by_density_and_viscosity() {
    // README: Design panel → temperature (MIL-H-83282) / density + viscosity
    let mut h = common::harness();
    // Fold the sections above so that the fluid's fields are in view.
    for section in ["Slot", "Edges", "Restriction", "Fluid"] {
        click(&mut h, section);
    }
    click(&mut h, "temperature (MIL-H-83282)");
    let t = h.state().store.design.fluid.temperature_c.unwrap();
    assert!(
        (t - 25.0).abs() < 1.0,
        "25 cSt is about 25 °C (Walther): {t}"
    );
    let servo = h.state().store.design.to_servo().unwrap();
    slider(&mut h, "oil temperature", -40.0);
    let cold = h.state().store.design.to_servo().unwrap();
    assert!(
        cold.fluid.viscosity_m2_s > 50.0 * servo.fluid.viscosity_m2_s,
        "Walther: about 2000 cSt at −40 °C"
    );
    click(&mut h, "density + viscosity");
    let fluid = &h.state().store.design.fluid;
    assert!(fluid.temperature_c.is_none());
    assert!(
        (fluid.viscosity_cst.unwrap() - 2000.0).abs() < 1.0,
        "{fluid:?}"
    );
    assert!(
        (fluid.density_kg_m3.unwrap() - 894.0).abs() < 0.1,
        "{fluid:?}"
    );
}

#[test]
fn closed_loop_model_quasi_static_or_dynamic() {
    // README: Design panel → closed-loop model quasi-static / dynamic
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    let quasi = h.state().closed_loop_result().unwrap().main.points[10].phase_deg;
    for section in ["Slot", "Edges", "Restriction", "Closed loop"] {
        click(&mut h, section);
    }
    click(&mut h, "dynamic");
    assert_eq!(
        h.state().store.design.dynamics.as_ref().unwrap().model,
        valve_designer::model::closed_loop::ModelKind::Dynamic
    );
    common::settle(&mut h);
    let dynamic = h.state().closed_loop_result().unwrap().main.points[10].phase_deg;
    assert!((dynamic - quasi).abs() > 0.01, "{dynamic} vs {quasi}");
}

#[test]
fn the_jack_section_shows_the_areas_the_spec_needs() {
    // README: Design panel → Jack (one body)
    let mut h = common::harness_with(|_| {});
    for section in ["Slot", "Edges", "Restriction", "Jack (one body)"] {
        click(&mut h, section);
    }
    let Some(Ok(j)) = h.state().store.jack_check else {
        panic!("no jack check");
    };
    // E19 for 350 / 220 daN over 2 bodies at 35 bar: S = F/(2·P), S1 500 mm² exactly.
    let d = presets::default_design();
    let limits = valve_designer::analysis::spec::SpecLimits::default();
    // daN → N over 2 bodies and bar → Pa, in mm².
    let needed_mm2 = |f_dan: f64| 10.0 * f_dan / (2.0 * d.supply.supply_bar * 1e5) * 1e6;
    let (s1, s2) = (
        needed_mm2(limits.reversibility_extension_min_dan),
        needed_mm2(limits.reversibility_retraction_min_dan),
    );
    assert!((j.needed.s1_m2 - s1 * 1e-6).abs() < 1e-15);
    assert!(shows(&h, "needed for the spec loads"));
    assert!(shows(&h, &format!("S1 {s1:.1} mm², S2 {s2:.1} mm²")));
    assert!(shows(
        &h,
        &format!(
            "this design: S1 {:.1} mm², S2 {:.1} mm²",
            d.jack.s1_mm2, d.jack.s2_mm2
        )
    ));
    assert!(shows(&h, &format!("{:+.1} daN", j.margin_extension_dan)));
}

#[test]
fn the_adapted_valve_section_gives_chamber_2_its_slot_and_nulls_the_rest_force() {
    // README: Design panel → Adapted valve (chamber 2)
    let mut h = common::harness_with(|_| {});
    for section in ["Slot", "Edges", "Restriction", "Adapted valve (chamber 2)"] {
        click(&mut h, section);
    }
    // Its own slot: a copy of chamber 1's, then edited by its own fields.
    click(&mut h, "chamber 2 has its own slot");
    let one = h.state().store.design.slot.clone();
    let c2 = one.chamber2.as_deref().expect("chamber 2's slot");
    assert_eq!(c2.small_base_mm, one.small_base_mm);
    slider(&mut h, "chamber 2 small base a", 0.6);
    let c2 = h.state().store.design.slot.chamber2.clone().unwrap();
    assert_eq!(c2.small_base_mm, 0.6);
    // Adapt to the jack: every width of chamber 1's slot over α = S1/S2.
    click(&mut h, "adapt to the jack");
    let d = h.state().store.design.clone();
    let alpha = d.jack.s1_mm2 / d.jack.s2_mm2;
    let c2 = d.slot.chamber2.as_deref().unwrap();
    assert!((c2.small_base_mm - d.slot.small_base_mm / alpha).abs() < 1e-12);
    let settled = |app: &DesignerApp, d: &valve_designer::design::Design| {
        app.store.results.as_ref().is_some_and(|r| &r.design == d)
    };
    let target = d.clone();
    common::run_until(&mut h, 60, move |app| settled(app, &target));
    let f = h
        .state()
        .store
        .results
        .as_ref()
        .unwrap()
        .analysis
        .figures
        .clone();
    assert!(f.rest_force_n > 100.0);
    assert!(shows(&h, &format!("{:.1} N", f.rest_force_n)));
    // Null the rest force: the overlaps move by the zero-force opening, and the new
    // result pushes nothing at X = 0.
    let x0_um = f.zero_force_opening_m.unwrap() * 1e6;
    click(&mut h, "null the rest force");
    let d = h.state().store.design.clone();
    assert!(
        (d.edges.overlap_um[1] - (20.0 - x0_um)).abs() < 1e-9,
        "{:?}",
        d.edges.overlap_um
    );
    let target = d.clone();
    common::run_until(&mut h, 60, move |app| settled(app, &target));
    let f = &h.state().store.results.as_ref().unwrap().analysis.figures;
    assert!(f.rest_force_n.abs() < 1e-3, "{} N", f.rest_force_n);
    // The tools that vary chamber 1's slot alone say they keep chamber 2's.
    click(&mut h, "Trapezoid sweep");
    assert!(shows(
        &h,
        "this tool varies chamber 1's slot and keeps chamber 2's"
    ));
    // Off again: one slot meters all four edges.
    click(&mut h, "chamber 2 has its own slot");
    assert!(h.state().store.design.slot.chamber2.is_none());
}

#[test]
fn the_compare_tab_sets_the_design_beside_a_pin_a_preset_a_file_and_its_adapted_valve() {
    // README: Compare → pin / a preset / a file… / its adapted valve / Apply B (the adapted valve)
    let f = Fixture::new();
    let mut h = f.harness(|_| {});
    let done = |app: &DesignerApp| app.tools.compare.running.is_none();
    // A pin of the design, then an edit: the comparison names the overlap that moved.
    click(&mut h, "Pin design");
    slider(&mut h, "overlap a", 25.0);
    click(&mut h, "Compare");
    click(&mut h, "pin: Trapezoid a=0.8 mm #1");
    common::run_until(&mut h, 60, done);
    let view = &h
        .state()
        .tools
        .compare
        .last
        .as_ref()
        .expect("a comparison")
        .1;
    let keys: Vec<&str> = view
        .report
        .parameters
        .iter()
        .map(|p| p.key.as_str())
        .collect();
    assert_eq!(keys, ["edges.overlap_um[0]"]);
    assert_eq!(view.report.parameters[0].a, Some(20.0));
    assert_eq!(view.report.parameters[0].b, Some(25.0));
    assert!(shows(&h, "edges.overlap_um[0]"));
    // A preset, from its menu.
    click(&mut h, "a preset");
    click(&mut h, "rectangular-1.38");
    common::run_until(&mut h, 60, done);
    let view = &h.state().tools.compare.last.as_ref().unwrap().1;
    assert_eq!(view.report.a.design, "Rectangular slot 1.38 mm");
    // A file, through the dialog.
    click(&mut h, "a file…");
    pick_file(&mut h, "Compare with design", "valve.toml");
    common::run_until(&mut h, 60, done);
    let view = &h.state().tools.compare.last.as_ref().unwrap().1;
    assert_eq!(view.report.a.design, "Valve 78");
    // Its adapted valve: A the design, B adapted; more symmetric speeds, two slots.
    click(&mut h, "its adapted valve");
    common::run_until(&mut h, 60, done);
    let view = h.state().tools.compare.last.as_ref().unwrap().1.clone();
    assert_eq!(
        (view.report.a.slot_geometries, view.report.b.slot_geometries),
        (1, 2)
    );
    assert!(view.report.b.speed_symmetry_mm_s.abs() < view.report.a.speed_symmetry_mm_s.abs());
    assert!(shows(&h, "slot geometries to make"));
    assert!(shows(
        &h,
        &format!("{:.2} mm/s", view.report.b.no_load_speed_mm_s.extension)
    ));
    // The design review's recording carries it as its Review tab.
    menu(&mut h, &["Recording", "Export design to Rerun (.rrd)…"]);
    save_file(&mut h, "Export design recording");
    let (paths, _) = entities(&read_rrd(&f.path("Trapezoid_a_0.8_mm.rrd")));
    for p in [
        "/design/trapezoid_a_0.8_mm/review/document",
        "/design/trapezoid_a_0.8_mm/review/speed/difference",
    ] {
        assert!(paths.contains(p), "{p} in {paths:?}");
    }
    // One click to the adapted valve, one undo back.
    let before = h.state().store.design.clone();
    click(&mut h, "Apply B (the adapted valve)");
    assert_eq!(h.state().store.design.slot, view.comparison.b.design.slot);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, before);
}

#[test]
fn an_error_banner_is_dismissed_by_its_button() {
    // README: Error banner → dismiss
    let f = Fixture::new();
    f.write("broken.toml", "format_version = 1\nname = \"x\"\n[slot\n");
    let mut h = f.harness(|_| {});
    let before = h.state().store.design.clone();
    menu(&mut h, &["File", "Open…"]);
    pick_file(&mut h, "Open design", "broken.toml");
    assert_eq!(h.state().store.design, before, "the open design stays");
    assert!(shows(&h, "cannot open"));
    click(&mut h, "dismiss");
    assert!(h.state().error_banner.is_none());
    assert!(!shows(&h, "Error: cannot open"));
}

// ----- Sweep and closed loop ----------------------------------------------------------

#[test]
fn a_base_study_row_makes_that_base_the_design_in_one_undoable_edit() {
    // README: Trapezoid sweep → use a = … (a row of the table)
    let mut h = common::harness_with(|app| {
        app.store.settings.sweep.sweep.steps = 5;
        app.set_tab(Tab::Sweep);
    });
    click(&mut h, "Run sweep");
    common::run_until(&mut h, 60, |app| app.tools.sweep.running.is_none());
    h.run();
    let before = h.state().store.design.clone();
    assert!((before.slot.small_base_mm - 0.8).abs() < 1e-12);
    // The bases are 0.4, 0.6, 0.8, 1.0 and 1.2 mm; take 1.0 at the same S_max.
    click(&mut h, "use a = 1.000 mm");
    h.run();
    let after = h.state().store.design.clone();
    assert!((after.slot.small_base_mm - 1.0).abs() < 1e-12);
    assert!((after.full_open_area_mm2() - before.full_open_area_mm2()).abs() < 1e-12);
    assert_eq!(after.name, before.name);
    // One edit: one undo brings the study's design back.
    menu(&mut h, &["Edit", "Undo"]);
    h.run();
    assert_eq!(h.state().store.design, before);
}

#[test]
fn the_base_studys_rule_margin_and_bode_model_are_its_settings() {
    // README: Trapezoid sweep → rule / Δv margin / Bode model / criterion
    let mut h = common::harness_with(|app| {
        app.store.settings.sweep.sweep.steps = 5;
        app.set_tab(Tab::Sweep);
    });
    click(&mut h, "rule");
    click(&mut h, "mixability (smallest |Δv|)");
    click(&mut h, "Bode model");
    click(&mut h, "dynamic");
    h.get_by_role_and_label(Role::SpinButton, "|Δv| margin")
        .set_value_accesskit(2.5);
    h.run();
    let settings = h.state().store.settings.sweep;
    assert_eq!(
        settings.rule,
        valve_designer::analysis::base_study::BaseRule::Mixability
    );
    assert_eq!(
        settings.bode_model,
        valve_designer::model::closed_loop::ModelKind::Dynamic
    );
    assert!((settings.dv_margin_mm_s - 2.5).abs() < 1e-12);
    click(&mut h, "Run sweep");
    common::run_until(&mut h, 120, |app| app.tools.sweep.running.is_none());
    h.run();
    // The asked-for rule comes first; the dynamic loop gave each base its Bode.
    let (_, study) = h.state().tools.sweep.last.clone().unwrap();
    assert!(study.rows.iter().all(|r| {
        r.closed_loop
            .as_ref()
            .is_some_and(|c| c.model == valve_designer::model::closed_loop::ModelKind::Dynamic)
    }));
    assert!(shows(&h, "mixability rule: a = 0.600 mm"));
    // The criterion plot follows the selector.
    click(&mut h, "criterion");
    click(
        &mut h,
        "linearity: largest deviation from a line [% of full speed]",
    );
    h.run();
    assert!(shows(
        &h,
        "linearity: largest deviation from a line [% of full speed]"
    ));
}

#[test]
fn trapezoid_sweep_runs_and_cancels() {
    // README: Trapezoid sweep → Run sweep / Cancel sweep
    let mut h = common::harness_with(|app| {
        app.store.settings.sweep.sweep.steps = 5;
        app.set_tab(Tab::Sweep);
    });
    click(&mut h, "Run sweep");
    common::run_until(&mut h, 60, |app| app.tools.sweep.running.is_none());
    assert_eq!(h.state().tools.sweep.last.as_ref().unwrap().1.rows.len(), 5);
    assert!(shows(&h, "control rule:"));
    h.state_mut().store.settings.sweep.sweep.steps = 101;
    common::find(&h, "Run sweep").click();
    h.step();
    h.step();
    common::find(&h, "Cancel sweep").click();
    h.run();
    assert!(h.state().tools.sweep.running.is_none());
    assert!(shows(&h, "cancelled"));
    assert_eq!(
        h.state().tools.sweep.last.as_ref().unwrap().1.rows.len(),
        5,
        "the previous sweep stays"
    );
}

#[test]
fn the_reachable_domain_shows_its_limits_and_finds_the_dynamic_boundary() {
    // README: Reachable domain → Find the dynamic boundary / Cancel boundary search
    use valve_designer::analysis::dynamics::reachable::{dynamic_boundary, reachable};
    let mut h = common::harness();
    click(&mut h, "Reachable domain");
    // The limits shown are the analysis' own (SPEC E17), in the panel's units.
    let design = h.state().store.design.clone();
    let r = reachable(&design).unwrap();
    let f_h = valve_designer::units::format_sig(r.natural_frequency_hz, 4);
    assert!(
        shows(&h, &format!("natural frequency f_h = {f_h} Hz")),
        "f_h {f_h}"
    );
    assert!(shows(
        &h,
        "small-amplitude test (0.35 mm p-p, 1 Hz), inside"
    ));
    click(&mut h, "Find the dynamic boundary");
    common::run_until(&mut h, 60, |app| app.tools.boundary.running.is_none());
    let (searched, points) = h.state().tools.boundary.last.clone().unwrap();
    assert_eq!(searched, design);
    let freqs = valve_designer::ui::panels::reachable::boundary_freqs_hz();
    let expected = dynamic_boundary(
        &design,
        &freqs,
        &std::sync::atomic::AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
    )
    .unwrap();
    assert_eq!(points, expected, "the window's boundary is the analysis'");
    assert!(shows(&h, "dynamic boundary at 10 frequencies"));
    // Cancel: the search stops and the previous boundary stays.
    common::find(&h, "Find the dynamic boundary").click();
    h.step();
    h.step();
    common::find(&h, "Cancel boundary search").click();
    h.run();
    assert!(h.state().tools.boundary.running.is_none());
    assert!(shows(&h, "boundary search cancelled"));
    assert_eq!(h.state().tools.boundary.last.as_ref().unwrap().1, expected);
}

#[test]
fn the_stability_tab_runs_the_matrix_and_shows_a_run_clicked() {
    // README: Stability → Run the stability matrix / Cancel stability matrix / nominal anchorage k_a
    use valve_designer::analysis::Progress;
    use valve_designer::analysis::dynamics::stability::stability_matrix;
    let mut h = common::harness();
    click(&mut h, "Stability");
    assert!(shows(&h, "not run yet for this design"));
    // A soft anchorage, typed in the tab's field, under a heavy mass: a limit cycle.
    let mut soft = h.state().store.design.clone();
    let mut d = soft.dynamics_or_default();
    d.mass_kg = 500.0;
    soft.dynamics = Some(d);
    soft.stability = Some(valve_designer::design::StabilitySection {
        anchorage_factors: vec![1.0],
        mass_factors: vec![1.0],
        load_fractions: vec![0.0],
        hold_s: 1.0,
        cases: vec![valve_designer::design::CaseSection {
            name: "probe step".into(),
            input: valve_designer::design::CaseInput::Step {
                amplitude_mm: 1.0,
                rise_s: 1e-3,
            },
        }],
    });
    h.state_mut().load_design(soft, "soft");
    h.run();
    // Click the field (it opens for typing with its text selected), type, Enter.
    common::find(&h, "nominal anchorage k_a").click();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.event(egui::Event::Text("1000".into()));
    h.key_press(egui::Key::Enter);
    h.run();
    let design = h.state().store.design.clone();
    assert_eq!(
        design
            .dynamics
            .as_ref()
            .unwrap()
            .anchorage_stiffness_n_per_mm,
        Some(1000.0)
    );
    click(&mut h, "Run the stability matrix");
    common::run_until(&mut h, 60, |app| app.tools.stability.running.is_none());
    let (ran, view) = h.state().tools.stability.last.clone().unwrap();
    assert_eq!(ran, design);
    let expected = stability_matrix(&design, &Progress::new(0)).unwrap();
    assert_eq!(
        view.matrix, expected,
        "the window's matrix is the analysis'"
    );
    assert!(shows(&h, "1 runs: 1 limit cycle(s)"));
    assert!(shows(&h, "limit cycle"));
    // Its trace is drawn: the run's label above the plot.
    click(&mut h, "probe step");
    assert!(shows(&h, "run 1: probe step"));
    // Back to the default design: the whole matrix, then a cancel keeps the last one.
    h.state_mut()
        .load_design(valve_designer::design::presets::default_design(), "default");
    h.run();
    common::find(&h, "Run the stability matrix").click();
    h.step();
    h.step();
    common::find(&h, "Cancel stability matrix").click();
    h.run();
    assert!(h.state().tools.stability.running.is_none());
    assert!(shows(&h, "stability matrix cancelled"));
    assert_eq!(
        h.state().tools.stability.last.as_ref().unwrap().1.matrix,
        expected
    );
}

#[test]
fn the_sheet_at_the_temperature_corners_follows_the_design() {
    // README: Specification → sheet at the temperature corners
    use valve_designer::analysis::corners::at_temperature;
    let mut h = common::harness();
    click(&mut h, "sheet at the temperature corners");
    common::run_until(&mut h, 60, |app| {
        app.tools.corners.running.is_none() && app.tools.corners.last.is_some()
    });
    assert!(shows(&h, "-40.0 °C"));
    assert!(shows(&h, "+110.0 °C"));
    // The cold column is the one workflow's sheet of the design with its oil at −40 °C.
    let design = h.state().store.design.clone();
    let cold = valve_designer::analysis::evaluate(
        &at_temperature(&design, -40.0),
        h.state().store.reference(),
        &valve_designer::analysis::dynamics::templates::Template::provisional_default(),
        &{
            let mut o = valve_designer::analysis::EvaluateOptions::statics(
                &valve_designer::analysis::SpecLimits::default(),
            );
            o.closed_loop = Some(valve_designer::analysis::closed_loop_options(&design));
            o
        },
        &valve_designer::analysis::Progress::default(),
    )
    .unwrap();
    let v_ext = cold.analysis.spec[0].value.unwrap();
    let (_, view) = h.state().tools.corners.last.clone().unwrap();
    assert_eq!(
        view.rows[0].1[0].1,
        format!("{} mm/s", valve_designer::units::format_sig(v_ext, 3))
    );
    assert!(shows(&h, &view.rows[0].1[0].1));
    // A new design: computed again once the slider is let go.
    h.state_mut().store.design.slot.small_base_mm = 0.9;
    h.run();
    common::run_until(&mut h, 60, |app| {
        app.tools.corners.running.is_none()
            && app
                .tools
                .corners
                .last
                .as_ref()
                .is_some_and(|(d, _)| d.slot.small_base_mm == 0.9)
    });
    // Hidden: the table goes.
    click(&mut h, "sheet at the temperature corners");
    assert!(!shows(&h, "+110.0 °C"));
}

#[test]
fn the_bode_tab_runs_the_servo_mode_chosen() {
    // README: Bode → servo mode
    use valve_designer::analysis::dynamics::closed_loop::{
        ClosedLoopOptions, closed_loop_with_model,
    };
    use valve_designer::analysis::dynamics::modes::{ServoMode, mode_loop};
    use valve_designer::model::closed_loop::{ClosedLoop, ModelKind};
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    common::run_until(&mut h, 60, |app| app.tools.closed_loop.current().is_some());
    h.run();
    assert!(shows(&h, "servo: body 1 alone"));
    let small_item = |h: &H| {
        h.state()
            .store
            .spec_items
            .iter()
            .find(|i| i.item.contains("small-amplitude"))
            .unwrap()
            .value
    };
    let one_body = h
        .state()
        .tools
        .closed_loop
        .current()
        .unwrap()
        .main
        .small_amplitude_pct;
    assert_eq!(small_item(&h), Some(one_body));
    click(&mut h, "servo mode");
    click(&mut h, "body 1 lost");
    common::run_until(&mut h, 60, |app| app.tools.closed_loop.current().is_some());
    h.run();
    assert!(shows(&h, "servo: body 1's circuit lost (SPEC §15"));
    // The window's loop is the analysis' loop of that mode.
    let design = h.state().store.design.clone();
    let expected = closed_loop_with_model(
        &ClosedLoop::QuasiStatic(mode_loop(&design, ServoMode::Body1Lost).unwrap()),
        ModelKind::QuasiStatic,
        &ClosedLoopOptions::default(),
        h.state().store.template(),
        &std::sync::atomic::AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    let got = &h.state().tools.closed_loop.current().unwrap().main;
    assert_eq!(got.points, expected.points);
    assert_eq!(got.small_amplitude_pct, expected.small_amplitude_pct);
    // The spec sheet keeps the valve's own loop, not the degraded mode's.
    assert_ne!(one_body, expected.small_amplitude_pct);
    assert_eq!(small_item(&h), Some(one_body));
}

#[test]
fn the_servo_mode_runs_in_the_dynamic_model_when_the_design_asks() {
    // README: Bode → servo mode (dynamic model)
    use valve_designer::analysis::dynamics::closed_loop::{
        ClosedLoopOptions, closed_loop_with_model,
    };
    use valve_designer::analysis::dynamics::modes::{ServoMode, mode_model};
    use valve_designer::model::closed_loop::{ClosedLoop, ModelKind};
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    for section in ["Slot", "Edges", "Restriction", "Closed loop"] {
        click(&mut h, section);
    }
    click(&mut h, "dynamic");
    click(&mut h, "servo mode");
    click(&mut h, "body 1 lost");
    common::run_until(&mut h, 120, |app| {
        app.tools.closed_loop.current().is_some() && !app.tools.closed_loop.is_running()
    });
    h.run();
    assert!(shows(&h, "dynamic loop of the whole servo's rod"));
    // The window's loop is the analysis' dynamic loop of that mode: the driver's chambers
    // on the whole rod, against both bodies' seals.
    let design = h.state().store.design.clone();
    let model = mode_model(&design, ServoMode::Body1Lost, ModelKind::Dynamic).unwrap();
    assert!(matches!(model, ClosedLoop::Dynamic(_)));
    let expected = closed_loop_with_model(
        &model,
        ModelKind::Dynamic,
        &ClosedLoopOptions::default(),
        h.state().store.template(),
        &std::sync::atomic::AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    let got = &h.state().tools.closed_loop.current().unwrap().main;
    assert_eq!(got.model, ModelKind::Dynamic);
    assert_eq!(got.points, expected.points);
    // Not the quasi-static loop of the same mode.
    let quasi = mode_model(&design, ServoMode::Body1Lost, ModelKind::QuasiStatic).unwrap();
    let q = valve_designer::analysis::dynamics::bode::small_amplitude_pct(&quasi, 0.35e-3, 1.0)
        .unwrap();
    assert_ne!(got.small_amplitude_pct, q);
}

#[test]
fn bode_template_from_a_file_and_back_to_the_shipped_one() {
    // README: Bode → Template file… / Shipped template
    let f = Fixture::new();
    let shipped = std::fs::read_to_string("assets/templates/provisional-default.toml").unwrap();
    f.write(
        "program.toml",
        &shipped
            .replace("SPEC §9 default template", "program template")
            .replace("provisional = true", "provisional = false"),
    );
    let mut h = f.harness(|app| app.set_tab(Tab::Bode));
    assert!(shows(&h, "PROVISIONAL"));
    click(&mut h, "Template file…");
    pick_file(&mut h, "Bode template", "program.toml");
    assert_eq!(h.state().template().name, "program template");
    assert!(!shows(&h, "PROVISIONAL"));
    click(&mut h, "Shipped template");
    assert_eq!(h.state().template().name, "SPEC §9 default template");
    assert!(shows(&h, "PROVISIONAL"));
}

#[test]
fn a_measured_frequency_response_is_loaded_over_the_bode_plots_and_cleared() {
    // README: Bode → Measured Bode CSV… / Clear measured
    let f = Fixture::new();
    f.write(
        "servo.csv",
        "freq_hz,gain_db,phase_deg\n0.1,-0.15,-5.5\n1,-0.32,-12.3\n10,-5.4,-57.6\n",
    );
    f.write("wrong.csv", "freq_hz,gain\n0.1,-0.15\n1,-0.3\n");
    let mut h = f.harness(|app| app.set_tab(Tab::Bode));
    click(&mut h, "Measured Bode CSV…");
    pick_file(&mut h, "Measured frequency response", "servo.csv");
    let m = h.state().store.measured_bode.clone().unwrap();
    assert_eq!(m.freq_hz, vec![0.1, 1.0, 10.0]);
    assert_eq!(m.phase_deg, vec![-5.5, -12.3, -57.6]);
    assert!(shows(&h, "measured: servo.csv"));
    // A wrong file is named with its column and the loaded response stays.
    click(&mut h, "Measured Bode CSV…");
    pick_file(&mut h, "Measured frequency response", "wrong.csv");
    assert!(shows(&h, "unknown column 'gain'"));
    assert_eq!(h.state().store.measured_bode.as_ref(), Some(&m));
    click(&mut h, "Clear measured");
    assert!(h.state().store.measured_bode.is_none());
    assert!(!shows(&h, "measured: servo.csv"));
}

#[test]
fn the_templates_lower_limit_is_built_from_the_measured_response() {
    // README: Bode → Lower limit from measured
    use valve_designer::analysis::dynamics::measured::template_with_lower_from;
    use valve_designer::analysis::dynamics::templates::Template;
    let f = Fixture::new();
    // The existing servo's response, inside the shipped template's upper limits.
    f.write(
        "servo.csv",
        "freq_hz,gain_db,phase_deg\n0.1,-0.6,-12\n1,-1.2,-25\n3,-2.5,-45\n10,-8,-80\n",
    );
    // Above the shipped upper limit (+0.5 dB) at 1 Hz: refused, named with its frequency.
    f.write(
        "hot.csv",
        "freq_hz,gain_db,phase_deg\n0.1,-0.6,-12\n1,2.0,-25\n10,-8,-80\n",
    );
    let mut h = f.harness(|app| app.set_tab(Tab::Bode));
    assert!(
        !shows(&h, "Lower limit from measured"),
        "only with a measured response"
    );
    click(&mut h, "Measured Bode CSV…");
    pick_file(&mut h, "Measured frequency response", "servo.csv");
    click(&mut h, "Lower limit from measured");
    let measured = h.state().store.measured_bode.clone().unwrap();
    let expected = template_with_lower_from(&Template::provisional_default(), &measured).unwrap();
    assert_eq!(h.state().template(), &expected);
    assert!(shows(&h, "with the lower limit from servo.csv"));
    // The Bode check runs again against it.
    common::run_until(&mut h, 120, |app| {
        app.tools.closed_loop.current().is_some() && !app.tools.closed_loop.is_running()
    });
    let got = &h.state().tools.closed_loop.current().unwrap().main;
    assert_eq!(got.template_name, expected.name);
    assert_eq!(got.check, expected.check(&got.points));
    // A measurement the template cannot take is named; the template in force stays.
    click(&mut h, "Measured Bode CSV…");
    pick_file(&mut h, "Measured frequency response", "hot.csv");
    click(&mut h, "Lower limit from measured");
    assert!(shows(&h, "1 Hz"), "the refused frequency is named");
    assert_eq!(h.state().template(), &expected);
    // Back to the shipped template.
    click(&mut h, "Shipped template");
    assert_eq!(h.state().template(), &Template::provisional_default());
}

#[test]
fn bode_amplitude_sweep_overlays_four_amplitudes() {
    // README: Bode → amplitude sweep (0.1, 0.35, 1, 3 mm)
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    click(&mut h, "amplitude sweep (0.1, 0.35, 1, 3 mm)");
    common::settle(&mut h);
    assert_eq!(
        h.state()
            .closed_loop_result()
            .unwrap()
            .amplitude_sweep
            .len(),
        4
    );
    assert!(shows(&h, "amplitude 0.35 mm"));
}

#[test]
fn bode_amplitude_frequencies_and_points_are_the_ones_the_transferometer_runs() {
    // README: Bode → lever amplitude, frequencies from / to, points
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    h.get_by_label("points").set_value_accesskit(5.0);
    h.get_by_role_and_label(Role::SpinButton, "frequencies from")
        .set_value_accesskit(0.2);
    h.get_by_role_and_label(Role::SpinButton, "to")
        .set_value_accesskit(5.0);
    h.run();
    common::settle(&mut h);
    let out = h.state().closed_loop_result().unwrap();
    let freqs: Vec<f64> = out.main.points.iter().map(|p| p.freq_hz).collect();
    assert_eq!(freqs.len(), 5);
    assert!((freqs[0] - 0.2).abs() < 1e-12, "{freqs:?}");
    assert!((freqs[4] - 5.0).abs() < 1e-9, "{freqs:?}");
    // Log-spaced: equal ratios between neighbours.
    let ratio = (5.0f64 / 0.2).powf(0.25);
    for w in freqs.windows(2) {
        assert!((w[1] / w[0] - ratio).abs() < 1e-9, "{freqs:?}");
    }
    let gain_at_1mm: Vec<f64> = out.main.points.iter().map(|p| p.gain_db).collect();
    h.get_by_role_and_label(Role::SpinButton, "lever amplitude")
        .set_value_accesskit(0.35);
    h.run();
    common::settle(&mut h);
    let out = h.state().closed_loop_result().unwrap();
    assert!(
        (out.main.amplitude_m - 0.35e-3).abs() < 1e-15,
        "the run's amplitude"
    );
    let gain_at_035: Vec<f64> = out.main.points.iter().map(|p| p.gain_db).collect();
    // The loop is not linear (dead zone, saturation): another amplitude, another gain.
    assert_ne!(gain_at_1mm, gain_at_035);
}

#[test]
fn time_response_follows_a_step_or_a_sine_for_the_duration_asked() {
    // README: Time response → step / sine, amplitude, duration
    let mut h = common::harness_with(|app| app.set_tab(Tab::TimeResponse));
    click(&mut h, "sine");
    h.get_by_role_and_label(Role::SpinButton, "duration")
        .set_value_accesskit(2.0);
    h.run();
    common::settle(&mut h);
    let response = |h: &egui_kittest::Harness<'static, valve_designer::ui::DesignerApp>| {
        h.state()
            .closed_loop_result()
            .unwrap()
            .time
            .clone()
            .unwrap()
    };
    let sine = response(&h);
    let last = sine.samples.last().unwrap().t_s;
    assert!((last - 2.0).abs() < 0.05, "{last}");
    // A sine at the lever: it goes both ways, up to the amplitude (1 mm by default).
    let lever = |t: &valve_designer::analysis::dynamics::bode::TimeResponse| {
        t.samples
            .iter()
            .map(|s| s.lever_m)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let (lo, hi) = lever(&sine);
    assert!(
        lo < -0.9e-3 && hi > 0.9e-3 && hi <= 1.0e-3 + 1e-12,
        "{lo} … {hi}"
    );
    click(&mut h, "step");
    h.run();
    common::settle(&mut h);
    let step = response(&h);
    // A step: the lever goes one way and stays; the body follows it to the end.
    let (lo, hi) = lever(&step);
    assert!(lo >= -1e-12 && (hi - 1.0e-3).abs() < 1e-12, "{lo} … {hi}");
    let end = step.samples.last().unwrap();
    assert!(
        (end.body_m - end.lever_m).abs() < 0.05 * end.lever_m,
        "the body reached the lever: {} vs {}",
        end.body_m,
        end.lever_m
    );
}

// ----- Test bench ---------------------------------------------------------------------

/// Measured curves: the model of `design` on 81 openings, as the curves export writes them.
fn bench_csv(design: &Design) -> String {
    let curves = static_curves(&design.to_servo().unwrap(), 401).unwrap();
    csv::curves_to_csv(&curves).unwrap()
}

/// The fit parameters beyond the default (C_q and the overlaps).
const EXTRA_FIT_PARAMS: [&str; 6] = [
    "lambda_t",
    "clearance",
    "radius_a",
    "radius_b",
    "radius_c",
    "radius_d",
];

#[test]
fn test_bench_load_fit_cancel_and_apply() {
    // README: Test bench → Load measured CSV…
    // README: Test bench → Run fit / Cancel fit / Apply to design
    let f = Fixture::new();
    f.write(
        "bench.csv",
        &bench_csv(&presets::load("measured-edges").unwrap()),
    );
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "bench.csv");
    assert_eq!(h.state().tools.bench.errors.len(), 5);
    assert!(shows(&h, "bench.csv: 401 openings"));
    // Every parameter: a long fit, cancelled at once; nothing is applied.
    for p in EXTRA_FIT_PARAMS {
        click(&mut h, p);
    }
    common::find(&h, "Run fit").click();
    h.step();
    h.step();
    assert!(h.state().tools.bench.fitting());
    assert!(shows(&h, "iteration"), "progress by iterations");
    common::find(&h, "Cancel fit").click();
    common::run_until(&mut h, 10, |app| !app.tools.bench.fitting());
    assert!(shows(&h, "cancelled"));
    assert!(
        h.state().tools.bench.fit.is_none(),
        "a cancelled fit gives no result"
    );
    // The dead stroke and slope parameters only: it converges and applies as one edit.
    for p in EXTRA_FIT_PARAMS {
        click(&mut h, p);
    }
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    let before = h.state().store.design.clone();
    click(&mut h, "Apply to design");
    assert!((h.state().store.design.edges.overlap_um[1] - 25.0).abs() < 2.0);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, before, "one undo");
}

/// A valve flow-gain test (ports joined through a flowmeter) of `design`'s valve.
fn flow_test_csv(design: &Design) -> String {
    let servo = design.to_servo().unwrap();
    let mut s = String::from("opening_pct,flow_l_min\n");
    for k in 0..=16 {
        let pct = -100.0 + 12.5 * f64::from(k);
        let shorted = servo
            .bridge_at(pct / 100.0 * servo.valve.x_max_m)
            .solve_shorted(None)
            .unwrap();
        s.push_str(&format!("{pct},{}\n", shorted.load_flow_m3_s() * 60_000.0));
    }
    s
}

#[test]
fn speed_gain_predicted_from_a_valve_flow_test() {
    // README: Test bench → Speed gain from flow test…
    let f = Fixture::new();
    let mut valve = presets::default_design();
    valve.backup = None;
    f.write("flow.csv", &flow_test_csv(&valve));
    f.write("broken-flow.csv", "opening_pct,flow_l_min\n0,0\n10,x\n");
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Speed gain from flow test…");
    pick_file(&mut h, "Valve flow-gain test", "flow.csv");
    let r = h
        .state()
        .tools
        .flow_test
        .result
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .clone();
    assert_eq!(r.speed_m_s.len(), 17);
    // The valve's own flow test gives the model's speed gain back at the open end.
    for k in 0..17 {
        if r.opening_pct[k].abs() >= 37.5 {
            let dv = (r.speed_m_s[k] - r.model_speed_m_s[k]) * 1e3;
            assert!(dv.abs() < 0.5, "{} %: {dv} mm/s", r.opening_pct[k]);
        }
    }
    let worst = r.mixability.max_abs_dv_m_s * 1e3;
    assert!(shows(&h, &format!("predicted worst |Δv| {worst:.2} mm/s")));
    assert!(shows(&h, "predicted from the flow test (E16)"));
    // P_v comes from the design's restriction: a smaller σ predicts a slower servo.
    slider(&mut h, "diameter σ", 1.05);
    let slower = h
        .state()
        .tools
        .flow_test
        .result
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .clone();
    assert!(slower.speed_m_s[16] < r.speed_m_s[16] - 1e-3);
    // One that cannot pass the measured flow from P at all is said so, with the row.
    slider(&mut h, "diameter σ", 0.9);
    let e = h
        .state()
        .tools
        .flow_test
        .result
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 2") && e.contains("restriction σ = 0.900 mm cannot pass"),
        "{e}"
    );
    assert!(shows(&h, "cannot pass"));
    // A broken file is named with its line; the loaded test stays.
    click(&mut h, "Speed gain from flow test…");
    pick_file(&mut h, "Valve flow-gain test", "broken-flow.csv");
    let banner = h.state().error_banner.clone().unwrap();
    assert!(banner.contains("line 3"), "{banner}");
    assert_eq!(
        h.state().tools.flow_test.test.as_ref().unwrap().name,
        "flow.csv"
    );
}

/// A pressure-gain test (P1, P2) of the default valve with these effective overlaps.
fn pgain_csv(overlaps_um: [f64; 4]) -> String {
    let mut d = presets::default_design();
    // The metering stage alone, as ground (the safety stage's clearance leak would move
    // the asymptotes: see tests/test_bench.rs).
    d.backup = None;
    d.edges.overlap_um = overlaps_um;
    let curves = static_curves(&d.to_servo().unwrap(), 161).unwrap();
    let mut s = String::from("opening_mm,p1_bar,p2_bar\n");
    for k in 0..curves.opening_pct.len() {
        s.push_str(&format!(
            "{},{},{}\n",
            curves.opening_pct[k] / 100.0 * 0.93,
            curves.p1_pa[k] / 1e5,
            curves.p2_pa[k] / 1e5
        ));
    }
    s
}

#[test]
fn the_grinding_campaign_is_simulated_for_the_designs_overlaps() {
    // README: Test bench → Simulate the grinding campaign
    use valve_designer::analysis::bench::campaign::grinding_campaign;
    let mut h = common::harness_with(|app| app.set_tab(Tab::TestBench));
    h.get_by_label("estimation error σ_e")
        .set_value_accesskit(4.0);
    h.run();
    click(&mut h, "Simulate the grinding campaign");
    common::run_until(&mut h, 20, |app| !app.tools.bench.simulating());
    let design = h.state().store.design.clone();
    let Some(Ok(got)) = h
        .state()
        .tools
        .bench
        .campaign
        .as_ref()
        .map(|r| r.as_ref().cloned())
    else {
        panic!("no campaign");
    };
    // The targets are the design's overlaps; the result is the analysis' campaign.
    assert_eq!(got.options.target_um, design.edges.overlap_um);
    assert_eq!(got.options.estimate_sd_um, 4.0);
    assert_eq!(got, grinding_campaign(&got.options).unwrap());
    assert!(shows(
        &h,
        &format!("{:.2} tests per valve", got.at_margin.tests_per_valve_mean)
    ));
    assert!(shows(&h, "least cost at margin"));
    // A design change leaves the result, marked as not of the design any more.
    slider(&mut h, "overlap a", 15.0);
    assert!(shows(&h, "simulate again"));
}

#[test]
fn the_grinding_methods_sensitivity_is_studied_on_a_worker_and_feeds_the_campaign() {
    // README: Test bench → Grinding sensitivity / Use this σ_e in the campaign
    use valve_designer::analysis::bench::campaign::SigmaESource;
    use valve_designer::analysis::bench::sensitivity::grinding_sensitivity;
    let mut h = common::harness_with(|app| app.set_tab(Tab::TestBench));
    // Clicked without waiting for the frames to settle: the spinner repaints while the
    // study runs.
    common::find(&h, "Grinding sensitivity").scroll_to_me();
    h.run();
    common::find(&h, "Grinding sensitivity").click();
    h.step();
    h.step();
    assert!(h.state().tools.bench.studying_sensitivity(), "on a worker");
    common::run_until(&mut h, 60, |app| !app.tools.bench.studying_sensitivity());
    let design = h.state().store.design.clone();
    let (studied, got) = h
        .state()
        .tools
        .bench
        .sensitivity
        .as_ref()
        .and_then(|r| r.as_ref().ok())
        .cloned()
        .expect("a sensitivity study");
    assert_eq!(studied, design);
    // The analysis' study over the shipped tolerances, drawn with its σ_e.
    let shipped = valve_designer::analysis::explore::tolerances::ToleranceSet::default();
    let lib = grinding_sensitivity(
        &design,
        &shipped.tolerances(),
        &valve_designer::analysis::Progress::default(),
    )
    .unwrap();
    assert_eq!(got, lib);
    let sigma = got.sigma_e.sigma_e_um;
    assert!(shows(
        &h,
        &format!("σ_e {sigma:.2} µm from the model's sensitivity")
    ));
    // The campaign takes it and says where it came from.
    click(&mut h, "Use this σ_e in the campaign");
    assert!(shows(&h, "the method's σ_e from the model's sensitivity"));
    click(&mut h, "Simulate the grinding campaign");
    common::run_until(&mut h, 20, |app| !app.tools.bench.simulating());
    let Some(Ok(c)) = h
        .state()
        .tools
        .bench
        .campaign
        .as_ref()
        .map(|r| r.as_ref().cloned())
    else {
        panic!("no campaign");
    };
    assert_eq!(c.options.estimate_sd_um, sigma);
    assert!(matches!(
        c.options.estimate_sd_source,
        SigmaESource::Model { .. }
    ));
    // Typing σ_e makes it typed again.
    h.get_by_label("estimation error σ_e")
        .set_value_accesskit(3.0);
    h.run();
    assert!(shows(&h, "the method's σ_e typed: 3 µm"));
    // A design change leaves the study, marked as not of the design any more.
    slider(&mut h, "overlap a", 15.0);
    assert!(shows(&h, "study again"));
}

#[test]
fn the_bench_accuracy_carries_into_the_campaign_and_the_fit() {
    // README: Test bench → Bench accuracy / Table 8
    let mut h = common::harness_with(|app| app.set_tab(Tab::TestBench));
    // A perfect displacement and pressure: the campaign's σ_e is the method's own.
    h.get_by_label("displacement accuracy")
        .set_value_accesskit(0.0);
    h.get_by_label("pressure accuracy").set_value_accesskit(0.0);
    h.run();
    click(&mut h, "Simulate the grinding campaign");
    common::run_until(&mut h, 20, |app| !app.tools.bench.simulating());
    let Some(Ok(got)) = h
        .state()
        .tools
        .bench
        .campaign
        .as_ref()
        .map(|r| r.as_ref().cloned())
    else {
        panic!("no campaign");
    };
    assert_eq!(got.options.bench_sd_um, 0.0);
    assert_eq!(got.options.sigma_e_um(), got.options.estimate_sd_um);
    // Table 8 again: one test's width, √2 · 5 µm/√3 at the design's overlaps (the
    // pressure's part, 6 kPa over the ramp's slope, adds about 0.002 µm).
    click(&mut h, "Table 8");
    click(&mut h, "Simulate the grinding campaign");
    common::run_until(&mut h, 20, |app| !app.tools.bench.simulating());
    let Some(Ok(got)) = h
        .state()
        .tools
        .bench
        .campaign
        .as_ref()
        .map(|r| r.as_ref().cloned())
    else {
        panic!("no campaign");
    };
    let want = 2f64.sqrt() * 5.0 / 3f64.sqrt();
    assert!(
        (got.options.bench_sd_um - want).abs() < 0.01,
        "{}",
        got.options.bench_sd_um
    );
    assert!(shows(&h, "σ_e in force"));
}

#[test]
fn grinding_history_records_a_metrology_only_in_the_step_that_measured_one() {
    // README: Test bench → Calibrate offsets / measured in this step / Add step to the history
    let f = Fixture::new();
    f.write("pgain1.csv", &pgain_csv([40.0, 40.0, 40.0, 40.0]));
    f.write("pgain2.csv", &pgain_csv([30.0, 30.0, 30.0, 30.0]));
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "pgain1.csv");
    for l in ["a", "b", "c", "d"] {
        h.get_by_label(l).set_value_accesskit(40.0);
    }
    h.run();
    click(&mut h, "Calibrate offsets");
    click(&mut h, "Add step to the history");
    // Step 2: ground, a pressure-gain test only.
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "pgain2.csv");
    click(&mut h, "Add step to the history");
    let history = &h.state().tools.bench.history;
    assert_eq!(history.len(), 2);
    assert_eq!(history[0].metrology_um, Some([40.0; 4]));
    assert_eq!(history[1].metrology_um, None, "step 2 had no metrology");
    let (ab1, _) = history[0].estimate_um.unwrap();
    let (ab2, _) = history[1].estimate_um.unwrap();
    assert!(
        (ab1 - ab2 - 20.0).abs() < 2.0,
        "10 µm ground per flank: {ab1} → {ab2}"
    );
    assert!(shows(&h, "—"), "the table shows no metrology for step 2");
    // A step with a new metrology ticks it and records it.
    click(&mut h, "measured in this step");
    click(&mut h, "Add step to the history");
    assert_eq!(
        h.state().tools.bench.history[2].metrology_um,
        Some([40.0; 4])
    );
}

#[test]
fn eq_49_says_which_flank_to_grind_and_each_overlap_with_one_edge_measured() {
    // README: Test bench → one edge measured in this step (eq 49)
    let f = Fixture::new();
    f.write("pgain1.csv", &pgain_csv([40.0, 40.0, 40.0, 40.0]));
    f.write("pgain2.csv", &pgain_csv([30.0, 38.0, 34.0, 26.0]));
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "pgain1.csv");
    for l in ["a", "b", "c", "d"] {
        h.get_by_label(l).set_value_accesskit(40.0);
    }
    h.run();
    click(&mut h, "Calibrate offsets");
    // Ground unevenly: b 12 µm above d, a 4 µm below c.
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "pgain2.csv");
    assert!(shows(&h, "cross widths (eq 49)"));
    assert!(
        shows(&h, "the study's edges c, d"),
        "the study's letters beside ours"
    );
    assert!(shows(&h, "µm: grind b (study d) first"));
    assert!(shows(&h, "µm: grind c (study a) first"));
    assert!(!shows(&h, "each apparent overlap (eq 49)"));
    click(&mut h, "one edge measured in this step");
    // Edge b by default: its metrology, 38 µm.
    h.get_by_label("its apparent overlap")
        .set_value_accesskit(38.0);
    h.run();
    assert!(shows(&h, "each apparent overlap (eq 49)"));
    let text = h
        .query_all_by_label_contains("each apparent overlap (eq 49)")
        .next()
        .and_then(|n| n.value())
        .unwrap();
    let values: Vec<f64> = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .filter_map(|t| t.parse().ok())
        .collect();
    let each = &values[values.len() - 4..];
    for (got, want) in each.iter().zip([30.0, 38.0, 34.0, 26.0]) {
        assert!((got - want).abs() < 3.0, "{text}");
    }
}

// ----- Exploration --------------------------------------------------------------------

#[test]
fn predesign_runs_and_applies_as_one_edit() {
    // README: Exploration → Pre-design: Run / Apply to design / Apply buildable design
    let mut h = common::harness_with(|app| {
        app.load_design(presets::load("rectangular-1.38").unwrap(), "rectangular");
        app.set_tab(Tab::Exploration);
    });
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    // The window shows and applies the workflow's answer (whose properties
    // tests/exploration.rs checks on the model), not a number of its own.
    let answer = common::answers::rectangular_predesign("rectangular-1.38");
    let a = answer.slot.small_base_mm;
    assert!(shows(&h, &format!("result: a = {a:.2} mm")));
    let before = h.state().store.design.clone();
    click(&mut h, "Apply to design");
    assert_eq!(h.state().store.design.slot.small_base_mm, a);
    assert_eq!(h.state().store.design.restriction, answer.restriction);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, before);
    // The answer's σ (1.275 mm) is not a drill size: the buildable design (the step of
    // the targets below it, so that the seized consumption stays within its target)
    // beside it, computed here from the answer and the step, not copied from the window.
    let step = valve_designer::analysis::explore::predesign::Targets::default().restriction_step_mm;
    let sigma = answer.restriction.diameter_mm;
    let q = sigma / step;
    assert!((q - q.round()).abs() > 1e-6, "σ = {sigma} mm is on a step");
    let buildable = q.floor() * step;
    assert!(shows(&h, &format!("buildable: σ = {buildable:.2} mm")));
    click(&mut h, "Apply buildable design");
    let applied = h.state().store.design.restriction.diameter_mm;
    assert!(
        (applied - buildable).abs() < 1e-12,
        "{applied} vs {buildable}"
    );
    assert_eq!(h.state().store.design.slot.small_base_mm, a);
}

#[test]
fn design_of_experiments_plans_runs_and_applies_the_optimum() {
    // README: Exploration → Design of experiments: Add factor / plans / responses / Run / Apply optimum to design
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    click(&mut h, "Design of experiments");
    assert!(shows(&h, "9 runs"));
    click(&mut h, "Add factor");
    assert_eq!(h.state().explore.factors.len(), 3);
    assert!(shows(&h, "27 runs"));
    click(&mut h, "half fraction 2^(k-1)");
    assert!(shows(&h, "4 runs"));
    h.get_all_by_label("x").last().unwrap().click();
    h.run();
    assert_eq!(h.state().explore.factors.len(), 2);
    click(&mut h, "full factorial");
    click(&mut h, "max leakage [L/min]");
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    let d = h.state().tools.explore.doe.clone().unwrap();
    assert_eq!(d.runs.len(), 9);
    assert_eq!(
        d.response_keys.len(),
        5,
        "four default responses and the leakage"
    );
    assert!(shows(&h, "optimum (overall desirability"));
    click(&mut h, "Apply optimum to design");
    assert!(
        (h.state().store.design.slot.small_base_mm - d.optimum.as_ref().unwrap().values[0]).abs()
            < 1e-9
    );
}

#[test]
fn the_doe_confirms_its_optimum_and_draws_its_flat_interval() {
    // README: Exploration → Design of experiments: discrete / Confirmation: a model run at the optimum / flat interval
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    click(&mut h, "Design of experiments");
    // The second factor (restriction diameter by default) made discrete: its levels only.
    h.get_all_by_label("discrete").nth(1).unwrap().click();
    h.run();
    assert!(h.state().explore.factors[1].discrete);
    click(&mut h, "pressure-gain slope at null [%/%]");
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    h.run();
    let d = h.state().tools.explore.doe.clone().unwrap();
    let o = d.optimum.clone().unwrap();
    assert!(d.factors[1].levels.contains(&o.values[1]), "{:?}", o.values);
    // One desirability curve per level of the discrete factor, and its flat interval.
    assert_eq!(d.level_curves[0].len(), d.factors[1].levels.len());
    let [lo, hi] = d.flat[0].unwrap();
    assert!(lo <= o.values[0] && o.values[0] <= hi);
    assert!(d.flat[1].is_none());
    assert!(shows(&h, "flat (D ≥ (1 − 1.5 %)·D*"));
    // The model run at the optimum, opened by its header.
    let c = d.confirmation.clone().unwrap();
    assert!(c.obtained.iter().all(|v| v.is_finite()));
    click(&mut h, "Confirmation: a model run at the optimum");
    assert!(shows(&h, "obtained (model)"));
}

#[test]
fn design_of_experiments_from_real_test_results() {
    // README: Exploration → Import real test results (CSV)…
    let f = Fixture::new();
    let mut text =
        String::from("run,slot.small_base_mm,restriction.diameter_mm,speed_bench_mm_s\n");
    let mut k = 0;
    for a in [0.6, 0.8, 1.0] {
        for s in [1.1, 1.15, 1.2] {
            k += 1;
            let v = 80.0 + 30.0 * a + 20.0 * s - 5.0 * a * a;
            text.push_str(&format!("{k},{a},{s},{v}\n"));
        }
    }
    f.write("tests.csv", &text);
    f.write("bad.csv", "run,slot.small_base_mm\n1,0.6\n2,0.8\n");
    let mut h = f.harness(|app| app.set_tab(Tab::Exploration));
    click(&mut h, "Design of experiments");
    click(&mut h, "Import real test results (CSV)…");
    pick_file(&mut h, "Real test results (DOE)", "tests.csv");
    let d = h.state().tools.explore.doe.clone().unwrap();
    assert_eq!(d.runs.len(), 9);
    assert_eq!(d.response_keys, vec!["speed_bench_mm_s".to_string()]);
    assert!(
        d.surfaces[0].r2 > 0.999_999,
        "an exact quadratic: R² {}",
        d.surfaces[0].r2
    );
    assert!(shows(&h, "speed_bench_mm_s"));
    // A file without a response column is refused, naming it; the result stays.
    click(&mut h, "Import real test results (CSV)…");
    pick_file(&mut h, "Real test results (DOE)", "bad.csv");
    let banner = h.state().error_banner.clone().unwrap();
    assert!(banner.contains("a response"), "{banner}");
    assert_eq!(h.state().tools.explore.doe.as_ref().unwrap().runs.len(), 9);
}

#[test]
fn tolerance_monte_carlo_runs_and_cancels_keeping_the_previous_result() {
    // README: Exploration → Tolerance Monte Carlo: Run / Cancel
    let mut h = common::harness_with(|app| app.set_tab(Tab::Bode));
    // The transferometer is the Bode tab's: 5 frequencies, 0.5 mm.
    h.get_by_label("points").set_value_accesskit(5.0);
    h.get_by_role_and_label(Role::SpinButton, "lever amplitude")
        .set_value_accesskit(0.5);
    h.run();
    click(&mut h, "Exploration");
    // The limits in force are the user's: a lower small-amplitude band lets samples pass.
    click(&mut h, "Limits (editable)");
    h.get_by_label("small amplitude min")
        .set_value_accesskit(50.0);
    h.run();
    click(&mut h, "Tolerance Monte Carlo");
    h.get_by_label("samples").set_value_accesskit(50.0);
    h.run();
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    let mc = h.state().tools.explore.mc.clone().unwrap();
    assert_eq!(mc.samples.len(), 50);
    let closed = mc.closed_loop.as_ref().unwrap();
    assert_eq!(
        closed.options.freqs_hz,
        h.state().store.settings.closed_loop.freqs_hz()
    );
    assert_eq!(closed.options.freqs_hz.len(), 5);
    assert!((closed.options.amplitude_m - 0.5e-3).abs() < 1e-12);
    assert!(shows(&h, "50 samples: overall pass rate"));
    // Every item of the sheet, the closed-loop and redundancy ones included.
    for (id, rate) in mc.pass_rates() {
        assert!(rate.is_some(), "{id} computed per sample");
    }
    let small = mc
        .items
        .iter()
        .position(|i| i.id == "small_amplitude")
        .unwrap();
    assert_eq!(mc.items[small].bounds, Some((Some(50.0), Some(100.0))));
    assert!(mc.pass_count(small).0 > 0, "the band in force (50…100 %)");
    // A histogram per item with its limits, a pass/fail bar for the Bode template.
    let bode = mc.items.iter().position(|i| i.id == "bode").unwrap();
    assert_eq!(
        mc.items[bode].bounds, None,
        "the template has no numeric bound"
    );
    let (pass, computed) = mc.pass_count(bode);
    assert_eq!(computed, 50);
    assert!(
        shows(&h, &format!("pass {pass}")) && shows(&h, &format!("fail {}", computed - pass)),
        "the Bode template's pass/fail bar"
    );
    h.get_by_label("samples").set_value_accesskit(100_000.0);
    h.run();
    common::find(&h, "Run").click();
    h.step();
    h.step();
    assert!(shows(&h, "/ 100000 samples"), "progress in samples");
    common::find(&h, "Cancel").click();
    common::run_until(&mut h, 10, |app| !app.tools.explore.running());
    assert!(shows(&h, "cancelled"));
    assert_eq!(
        h.state().tools.explore.mc.as_ref().unwrap().samples.len(),
        50
    );
}

#[test]
fn tolerance_allocation_runs_on_a_worker_applies_undoes_saves_and_opens() {
    // README: Exploration → Tolerance Monte Carlo: target yield / importance widening / Allocate tolerances / Cancel allocation / Apply allocated tolerances / Undo apply / Save tolerances… / Open tolerances…
    use valve_designer::analysis::explore::tolerances::ToleranceSet;
    let f = Fixture::new();
    let mut six = presets::default_design();
    six.name = "Six".into();
    six.edges.overlap_um = [6.0; 4];
    f.write("six.toml", &six.to_toml_string());
    let mut h = f.harness(|app| app.set_tab(Tab::Exploration));
    menu(&mut h, &["File", "Open…"]);
    pick_file(&mut h, "Open design", "six.toml");
    click(&mut h, "Tolerance Monte Carlo");
    h.get_by_label("samples").set_value_accesskit(60.0);
    h.get_by_label("target yield").set_value_accesskit(50.0);
    h.run();
    click(&mut h, "Allocate tolerances");
    common::run_until(&mut h, 300, |app| !app.tools.explore.running());
    let a = h.state().tools.explore.allocation.clone().unwrap();
    assert!(a.feasible, "{:?}", a.reason);
    assert_eq!(a.target_yield_pct, 50.0);
    // The shipped tolerances pass more than half of the 6 µm valves: the allocation
    // opens tolerances and costs less.
    assert!(a.baseline_yield_pct > 50.0 && a.cost < a.baseline_cost);
    // The verdict is the re-check's: met only when its lower bound holds 50 %, on a
    // 1-point Wilson re-check at the answer's own yield (9 604 samples at 50 %, fewer
    // above), not on the 60 searched on.
    assert_eq!(a.met, a.yield_lower_pct >= 50.0, "{a:?}");
    let n1 = valve_designer::numerics::stats::wilson_samples_for_half_width_95(
        a.crn_yield_pct / 100.0,
        valve_designer::analysis::explore::allocate::HALF_WIDTH,
    );
    assert_eq!(a.recheck_samples, n1.max(60), "{a:?}");
    assert!(a.recheck_samples > 9000, "{}", a.recheck_samples);
    assert!(shows(
        &h,
        if a.met {
            "allocation for 50 %: met"
        } else {
            "allocation for 50 %: NOT MET"
        }
    ));
    assert!(shows(&h, "re-checked on an independent seed"));
    assert!(shows(&h, "t allocated") && shows(&h, "cost allocated"));
    assert_eq!(
        a.curve.len(),
        4,
        "the cost–yield curve at 90, 95, 99, 99.9 %"
    );
    // The design review's recording carries it as a document.
    menu(&mut h, &["Recording", "Export design to Rerun (.rrd)…"]);
    save_file(&mut h, "Export design recording");
    let (paths, _) = entities(&read_rrd(&f.path("Six.rrd")));
    assert!(paths.contains("/design/six/allocation"), "{paths:?}");
    click(&mut h, "Apply allocated tolerances");
    assert_eq!(h.state().explore.tolerances, a.set);
    click(&mut h, "Undo apply");
    assert_eq!(h.state().explore.tolerances, ToleranceSet::default());
    // Ctrl+Z takes the apply back while it is the last edit, and then the design's edits.
    let design = h.state().store.design.clone();
    click(&mut h, "Apply allocated tolerances");
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().explore.tolerances, ToleranceSet::default());
    assert_eq!(h.state().store.design, design, "the design stays");
    // Saved as a tolerance file, opened back.
    click(&mut h, "Apply allocated tolerances");
    click(&mut h, "Save tolerances…");
    save_file(&mut h, "Save tolerances");
    let saved = f.path("tolerances.toml");
    assert_eq!(
        valve_designer::io::tolerances::load_file(&saved).unwrap(),
        a.set
    );
    click(&mut h, "Undo apply");
    click(&mut h, "Open tolerances…");
    pick_file(&mut h, "Open tolerances", "tolerances.toml");
    assert_eq!(h.state().explore.tolerances, a.set);
    // A broken file is refused with the key and value; the tolerances stay.
    f.write("broken.toml", "[tolerances]\n\"flow.cq\" = \"normal:-1\"\n");
    click(&mut h, "Open tolerances…");
    pick_file(&mut h, "Open tolerances", "broken.toml");
    let banner = h.state().error_banner.clone().unwrap_or_default();
    assert!(
        banner.contains("broken.toml") && banner.contains("flow.cq"),
        "{banner}"
    );
    assert_eq!(h.state().explore.tolerances, a.set);
    // A long allocation shows its progress and cancels, keeping the previous answer.
    h.get_by_label("samples").set_value_accesskit(100_000.0);
    h.run();
    click(&mut h, "Allocate tolerances");
    h.step();
    h.step();
    assert!(shows(&h, "sheets"), "progress in sheets evaluated");
    common::find(&h, "Cancel allocation").click();
    common::run_until(&mut h, 30, |app| !app.tools.explore.running());
    assert!(shows(&h, "cancelled"));
    assert_eq!(h.state().tools.explore.allocation, Some(a));
    // Importance sampling: the answer says its effective sample size.
    h.get_by_label("samples").set_value_accesskit(60.0);
    h.get_by_label("importance widening")
        .set_value_accesskit(1.5);
    h.run();
    click(&mut h, "Allocate tolerances");
    common::run_until(&mut h, 300, |app| !app.tools.explore.running());
    let b = h.state().tools.explore.allocation.clone().unwrap();
    assert_eq!(b.importance.widening, 1.5);
    assert!(b.effective_sample_size > 10.0 && b.effective_sample_size.is_finite());
    assert!(shows(&h, "effective sample size"));
}

#[test]
fn trapezoid_optimiser_uses_the_template_in_force_and_cancels() {
    // README: Exploration → Trapezoid optimiser: Bode inside the template in force / Run / Cancel / Apply to design
    let f = Fixture::new();
    let shipped = std::fs::read_to_string("assets/templates/provisional-default.toml").unwrap();
    f.write(
        "wide.toml",
        &shipped
            .replace("SPEC §9 default template", "wide program template")
            .replace(
                "gain_lower_db   = [-1.0, -1.5, -3.0, -6.0, -9.0, -14.0]",
                "gain_lower_db   = [-3.0, -3.5, -5.0, -8.0, -11.0, -16.0]",
            ),
    );
    let mut h = f.harness(|app| app.set_tab(Tab::Bode));
    click(&mut h, "Template file…");
    pick_file(&mut h, "Bode template", "wide.toml");
    click(&mut h, "Exploration");
    click(&mut h, "Trapezoid optimiser");
    // Without the Bode constraint first (quick).
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    let first = h.state().tools.explore.optimum.clone().unwrap();
    assert!(first.template.is_none());
    let label =
        "keep the Bode diagram inside the template in force: wide program template (slower)";
    click(&mut h, label);
    // With it: real progress (evaluations), and Cancel keeps the previous result.
    common::find(&h, "Run").click();
    h.step();
    std::thread::sleep(std::time::Duration::from_millis(200));
    h.step();
    let (done, total, what) = h
        .state()
        .tools
        .explore
        .progress(valve_designer::ui::panels::explore::Tool::Optimizer)
        .unwrap();
    assert_eq!(what, "evaluations");
    assert!(done >= 1 && done < total, "{done} / {total}");
    common::find(&h, "Cancel").click();
    // The optimiser's evaluations queue on the process's rayon pool, which the
    // allocation test of this binary fills with its re-checks (some 20 000 sheets): the
    // stop comes at the next evaluation, which may wait behind them.
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    assert!(shows(&h, "cancelled"));
    assert_eq!(h.state().tools.explore.optimum.as_ref().unwrap(), &first);
    // To the end: the result names the template it was held to.
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    let o = h.state().tools.explore.optimum.clone().unwrap();
    assert_eq!(o.template.as_deref(), Some("wide program template"));
    assert!(shows(&h, "against wide program template"));
    click(&mut h, "Apply to design");
    assert!((h.state().store.design.slot.small_base_mm - o.a_mm).abs() < 1e-12);
}

#[test]
fn exploration_inverse_slot_design_runs_cancels_and_applies() {
    // README: Exploration → Inverse slot design: segments, free vertices, limits / Run / Cancel / Apply rectangle / Apply trapezoid / Apply profile / Apply buildable profile
    let mut h = common::harness();
    click(&mut h, "Exploration");
    click(&mut h, "Inverse slot design");
    // Free vertices: a longer search, cancelled at once; nothing is kept.
    click(&mut h, "free vertices (else equally spaced)");
    common::find(&h, "Run").click();
    h.step();
    h.step();
    assert!(h.state().tools.explore.running());
    let (_, total, what) = h
        .state()
        .tools
        .explore
        .progress(valve_designer::ui::panels::explore::Tool::Inverse)
        .unwrap();
    assert_eq!((what, total), ("model evaluations", 1200));
    common::find(&h, "Cancel").click();
    common::run_until(&mut h, 10, |app| !app.tools.explore.running());
    assert!(shows(&h, "cancelled"));
    assert!(h.state().tools.explore.inverse.is_none());
    // Equally spaced: to the end, the three slots side by side.
    click(&mut h, "free vertices (else equally spaced)");
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    let r = h
        .state()
        .tools
        .explore
        .inverse
        .as_ref()
        .unwrap()
        .result
        .clone();
    assert_eq!(r.profile.profile_mm.len(), 4);
    assert!(r.profile.worst_dv_mm_s <= r.trapezoid.worst_dv_mm_s + 1e-9);
    assert!(r.trapezoid.worst_dv_mm_s < r.rectangle.worst_dv_mm_s);
    assert!(shows(&h, "3-segment profile"));
    assert!(shows(&h, &format!("{:.2}", r.rectangle.worst_dv_mm_s)));
    // Apply: one undoable edit each.
    let before = h.state().store.design.clone();
    click(&mut h, "Apply profile");
    assert_eq!(
        h.state().store.design.slot.profile_mm,
        Some(r.profile.profile_mm.clone())
    );
    assert_eq!(
        h.state().store.design.name,
        before.name,
        "the design keeps its name"
    );
    let worst = h
        .state()
        .store
        .analysis()
        .unwrap()
        .mixability
        .as_ref()
        .unwrap()
        .max_abs_dv_m_s
        * 1e3;
    assert!(
        (worst - r.profile.worst_dv_mm_s).abs() < 1e-9,
        "the window's analysis agrees: {worst}"
    );
    click(&mut h, "Apply rectangle");
    let rect = &h.state().store.design.slot;
    assert_eq!(
        rect.profile_mm.as_ref().unwrap()[0][1],
        rect.profile_mm.as_ref().unwrap()[1][1]
    );
    click(&mut h, "Apply trapezoid");
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, before);
    // The profile with σ rounded to the manufacturing rules' step (0.05 mm), its figures
    // beside the exact ones.
    let b = r.profile.buildable.as_ref().unwrap();
    let sigma = b.design.restriction.diameter_mm;
    assert!(
        (sigma / 0.05 - (sigma / 0.05).round()).abs() < 1e-9,
        "{sigma}"
    );
    assert!(shows(&h, &format!("{:.2}", b.worst_dv_mm_s)));
    click(&mut h, "Apply buildable profile");
    assert_eq!(h.state().store.design.restriction.diameter_mm, sigma);
    assert_eq!(
        h.state().store.design.slot.profile_mm,
        Some(r.profile.profile_mm.clone())
    );
}

#[test]
fn the_inverse_design_designs_the_adapted_pair() {
    // README: Exploration → Inverse slot design: adapted pair (chamber 2 = chamber 1 / α)
    let mut h = common::harness();
    click(&mut h, "Exploration");
    click(&mut h, "Inverse slot design");
    click(&mut h, "adapted pair (chamber 2 = chamber 1 / α)");
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    let r = h
        .state()
        .tools
        .explore
        .inverse
        .as_ref()
        .unwrap()
        .result
        .clone();
    let d = h.state().store.design.clone();
    let alpha = d.jack.s1_mm2 / d.jack.s2_mm2;
    let c2 = r.profile.design.slot.chamber2.as_deref().expect("the pair");
    assert!((c2.as_profile()[0][1] - r.profile.profile_mm[0][1] / alpha).abs() < 1e-12);
    // Apply: the pair in one edit.
    click(&mut h, "Apply profile");
    assert_eq!(h.state().store.design.slot, r.profile.design.slot);
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, d);
}

#[test]
fn exploration_results_export_as_csv() {
    // README: Exploration → Export results as CSV…
    let f = Fixture::new();
    let mut h = f.harness(|app| {
        app.load_design(presets::load("rectangular-1.38").unwrap(), "rectangular");
        app.set_tab(Tab::Exploration);
    });
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    click(&mut h, "Export results as CSV…");
    save_file(&mut h, "Export results");
    let text = std::fs::read_to_string(f.path("results.csv")).unwrap();
    assert!(text.starts_with("width_mm,"), "{text}");
}

// ----- Redundancy (SPEC §13) ---------------------------------------------------------

fn redundancy(h: &H) -> &valve_designer::analysis::redundancy::Redundancy {
    // The redundancy analysis of the design shown (its own stage, tagged with the
    // revision it was computed for).
    h.state()
        .store
        .results
        .as_ref()
        .unwrap()
        .current_redundancy()
        .unwrap()
}

#[test]
fn redundancy_mode_selector_switches_the_views() {
    // README: Redundancy → nominal tandem / body 1 lost / body 2 lost / main spool seized
    use valve_designer::ui::panels::redundancy::Mode;
    let mut h = common::harness();
    click(&mut h, "Redundancy");
    assert_eq!(h.state().store.settings.tab, Tab::Redundancy);
    assert!(shows(&h, "tandem, both bodies (δ = 0.0 µm)"));
    assert!(shows(&h, "fight force, rod at rest"));
    let views = [
        ("body 1 lost", Mode::Body1Lost, "body 1 lost: body 2 drives"),
        ("body 2 lost", Mode::Body2Lost, "body 2 lost: body 1 drives"),
        ("main spool seized", Mode::Seized, "degraded, seized at X_s"),
        ("nominal tandem", Mode::Tandem, "fight force, rod at rest"),
    ];
    for (label, mode, legend) in views {
        click(&mut h, label);
        assert_eq!(h.state().store.settings.redundancy.mode, mode);
        assert!(shows(&h, legend), "{label} shows {legend}");
    }
    // The lost modes show their own load/speed diagram with the one-body limits.
    click(&mut h, "body 2 lost");
    assert!(shows(&h, "spec: reversibility ≥ 175 daN ext (one body)"));
    // The seized mode says where the servo stalls, and that this loop has no null: with
    // Table 4's seals (30/60 N) the selected design's degraded loop stalls nowhere.
    click(&mut h, "main spool seized");
    assert!(!redundancy(&h).seized.null_exists);
    assert!(!redundancy(&h).seized.stalled.iter().any(|&b| b));
    assert!(shows(&h, "finding: the degraded loop has no null"));
    assert!(shows(&h, "nor be stopped: stalled nowhere"));
}

#[test]
fn the_desync_slider_moves_the_fight_force_point() {
    // README: Redundancy → δ body 2 offset
    let mut h = common::harness();
    click(&mut h, "Redundancy");
    assert!(shows(&h, "design: δ = 0.0 µm, 0.0 N"));
    slider(&mut h, "δ body 2 offset", 30.0);
    h.run();
    assert!((h.state().store.design.desync_um() - 30.0).abs() < 1e-9);
    assert!(!h.state().stale());
    let r = redundancy(&h);
    let fight = r.fight.unwrap().fight_n;
    // The same number as the workflow computes for that design, and the curve's value.
    let alone = valve_designer::analysis::redundancy::redundancy(
        &h.state().store.design,
        &valve_designer::analysis::redundancy::RedundancyOptions::default(),
    )
    .unwrap();
    assert!((alone.fight.unwrap().fight_n - fight).abs() < 1e-6);
    let on_curve = r
        .fight_curve
        .iter()
        .find(|(d, _)| (d * 1e6 - 30.0).abs() < 1e-6)
        .unwrap()
        .1;
    assert!(
        fight < -100.0 && (fight - on_curve).abs() < 1.0,
        "{fight} vs {on_curve}"
    );
    assert!(shows(&h, &format!("design: δ = 30.0 µm, {fight:.1} N")));
    // Desynchronisation at the lever follows: G·|δ| for identical bodies, on the sheet.
    let lever = r.desync_lever_m.unwrap() * 1e6;
    let ratio = h.state().store.design.stroke.lever_ratio;
    assert!(
        (lever - ratio * 30.0).abs() < 0.5,
        "{lever} µm, G = {ratio}"
    );
    // Undo takes δ back.
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert!(h.state().store.design.desync_um().abs() < 1e-12);
}

#[test]
fn the_seized_position_slider_moves_the_degraded_curve() {
    // README: Redundancy → seized at X_s
    let mut h = common::harness();
    click(&mut h, "Redundancy");
    click(&mut h, "main spool seized");
    let x_max_mm = h.state().store.design.stroke.x_max_mm;
    assert!((redundancy(&h).seized.seized_at_m * 1e3 - x_max_mm).abs() < 1e-9);
    let before = redundancy(&h).seized.curves.speed_m_s.clone();
    slider(&mut h, "seized at X_s", 0.0);
    h.run();
    assert_eq!(h.state().store.settings.redundancy.seized_mm, Some(0.0));
    let s = &redundancy(&h).seized;
    assert!(s.seized_at_m.abs() < 1e-12);
    assert_ne!(s.curves.speed_m_s, before);
    // Seized at the centre the pilot still has both directions.
    assert!(s.null_exists);
    assert!(shows(&h, "degraded, seized at X_s = 0.000 mm"));
}

#[test]
fn body_2_gets_its_own_values() {
    // README: Redundancy → Body 2: own edges / own flow / own restriction / own supply
    let mut h = common::harness();
    click(&mut h, "Redundancy");
    click(&mut h, "own restriction");
    let body1 = h.state().store.design.restriction.diameter_mm;
    assert_eq!(
        h.state().store.design.body2().restriction.diameter_mm,
        body1
    );
    slider(&mut h, "body 2 diameter σ", 1.0);
    h.run();
    assert!((h.state().store.design.body2().restriction.diameter_mm - 1.0).abs() < 1e-12);
    assert!((h.state().store.design.restriction.diameter_mm - body1).abs() < 1e-12);
    // The bodies now differ: the tandem is no longer one body's speed gain.
    let r = redundancy(&h);
    let end = r.tandem_speed_m_s.len() - 1;
    assert!(r.tandem_speed_m_s[end] < r.single_speed_m_s[end] - 1e-4);
    for (label, table) in [
        ("own edges", "edges"),
        ("own flow", "flow"),
        ("own supply", "supply"),
    ] {
        click(&mut h, label);
        let b2 = h
            .state()
            .store
            .design
            .tandem
            .clone()
            .unwrap()
            .body2
            .unwrap();
        assert!(
            b2.overridden().contains(table),
            "{label}: {}",
            b2.overridden()
        );
    }
    // A body-2 value out of range is named by its key; the last valid result stays.
    slider(&mut h, "body 2 overlap a", 5000.0);
    let errors = h.state().store.errors.clone().unwrap();
    assert!(
        errors
            .for_key(key("tandem.body2.edges.overlap_um[0]"))
            .is_some(),
        "{errors}"
    );
    assert!(h.state().stale());
    slider(&mut h, "body 2 overlap a", 20.0);
    assert!(h.state().store.errors.is_none());
    // Dropping every override leaves no [tandem.body2].
    for label in ["own edges", "own flow", "own restriction", "own supply"] {
        click(&mut h, label);
    }
    assert_eq!(h.state().store.design.tandem.clone().unwrap().body2, None);
}

#[test]
fn the_back_up_stage_is_switched_and_edited_in_the_design_panel() {
    // README: Design panel → two-stage valve (back-up stage)
    let mut h = common::harness();
    assert!(h.state().store.design.backup.is_some());
    let leak_with = h.state().store.analysis().unwrap().figures.max_leakage_m3_s;
    click(&mut h, "Back-up stage");
    click(&mut h, "two-stage valve (back-up stage)");
    assert_eq!(h.state().store.design.backup, None);
    let leak_without = h.state().store.analysis().unwrap().figures.max_leakage_m3_s;
    // The safety stage's clearance leaks too (SPEC §13).
    assert!(leak_with > leak_without, "{leak_with} vs {leak_without}");
    assert!(redundancy(&h).backup_assumed);
    click(&mut h, "two-stage valve (back-up stage)");
    assert!(h.state().store.design.backup.is_some());
    slider(&mut h, "safety overlap a", 300.0);
    assert!((h.state().store.design.backup.as_ref().unwrap().overlap_um[0] - 300.0).abs() < 1e-12);
    // Below the primary overlap: named at its field, with the primary's value.
    slider(&mut h, "safety overlap a", 5.0);
    let errors = h.state().store.errors.clone().unwrap();
    let e = errors
        .for_key(key("backup.overlap_um[0]"))
        .unwrap()
        .to_string();
    assert!(e.contains("edges.overlap_um[0]"), "{e}");
}

// ----- The README and this file name the same features -----------------------------------

fn features_in_readme() -> BTreeSet<String> {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let start = readme
        .find("<!-- window-features -->")
        .expect("table start marker");
    let end = readme
        .find("<!-- /window-features -->")
        .expect("table end marker");
    readme[start..end]
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| Where") && !l.starts_with("|---"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            format!("{} → {}", cells[1], cells[2].replace('`', ""))
        })
        .collect()
}

fn features_in_tests() -> BTreeSet<String> {
    let source = std::fs::read_to_string("tests/readme_claims.rs").unwrap();
    let marker = ["// README", ": "].concat();
    source
        .lines()
        .filter_map(|l| l.trim().strip_prefix(marker.as_str()))
        .map(str::to_string)
        .collect()
}

#[test]
fn the_readme_and_these_tests_name_the_same_features() {
    let readme = features_in_readme();
    let tests = features_in_tests();
    assert!(readme.len() > 40, "{readme:?}");
    let untested: Vec<_> = readme.difference(&tests).collect();
    let unlisted: Vec<_> = tests.difference(&readme).collect();
    assert!(
        untested.is_empty() && unlisted.is_empty(),
        "in the README without a test: {untested:#?}\ntested but not in the README: {unlisted:#?}"
    );
}

/// The README's features that are a behaviour of the window rather than one labelled
/// widget: their tests close the window, restart it, stream, or drag every slider.
const BEHAVIOURS: [&str; 5] = [
    "Window → close (title shows * while unsaved)",
    "Window → last session restored at start",
    "Recording → saved on exit",
    "Recording → Stream live to a running Rerun viewer",
    "Design panel → sliders (drag or type a value)",
];

/// Each feature's test works the widget the README names and checks an effect: its body
/// (from the `README` line to the next test) quotes one of the feature's labels as a
/// string — the label it clicks, types into or picks from a menu — and asserts. A tag
/// on a test that never touches the widget, or checks nothing, fails here.
#[test]
fn each_features_test_works_its_widget_and_asserts() {
    let source = std::fs::read_to_string("tests/readme_claims.rs").unwrap();
    let marker = ["// README", ": "].concat();
    let lines: Vec<&str> = source.lines().collect();
    let mut failures = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        let Some(feature) = line.trim().strip_prefix(marker.as_str()) else {
            continue;
        };
        let end = lines[k + 1..]
            .iter()
            .position(|l| l.trim() == "#[test]")
            .map_or(lines.len(), |p| k + 1 + p);
        let body = lines[k + 1..end].join("\n");
        let (_, what) = feature.split_once(" → ").unwrap();
        let labels: Vec<String> = what
            .split([',', '/', ':', '(', ')'])
            .map(|l| l.trim().trim_end_matches('…').trim().to_string())
            .filter(|l| l.len() >= 2)
            .collect();
        let quoted = BEHAVIOURS.contains(&feature)
            || labels.iter().any(|l| body.contains(&format!("\"{l}")));
        let asserts = body.contains("assert");
        if !(quoted && asserts) {
            failures.push(format!(
                "{feature}: {}{}",
                if quoted {
                    ""
                } else {
                    "quotes none of its labels; "
                },
                if asserts { "" } else { "asserts nothing" }
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn servo_bench_fits_frictions_and_mass_and_applies_them_as_one_edit() {
    // README: Test bench → Servo bench: Load servo speeds CSV… / Load time response CSV… / Fit servo / Apply servo fit to design
    let f = Fixture::new();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in ["servo_bench.csv", "servo_step.csv"] {
        f.write(name, &std::fs::read_to_string(examples.join(name)).unwrap());
    }
    f.write(
        "broken-servo.csv",
        "opening_pct,speed_mm_s,body\n10,1,0\n20,2,7\n",
    );
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Servo bench (servo-level model update)");
    click(&mut h, "Load servo speeds CSV…");
    pick_file(&mut h, "Servo-bench speeds", "servo_bench.csv");
    assert!(shows(&h, "servo_bench.csv: 60 rows against opening_pct"));
    // A broken file is named with its line; the loaded one stays.
    click(&mut h, "Load servo speeds CSV…");
    pick_file(&mut h, "Servo-bench speeds", "broken-servo.csv");
    let banner = h.state().error_banner.clone().unwrap();
    assert!(banner.contains("line 3: body = 7"), "{banner}");
    assert_eq!(
        h.state().tools.servo_bench.speeds.as_ref().unwrap().name,
        "servo_bench.csv"
    );
    // The frictions (ticked by default) from the speeds.
    click(&mut h, "Fit servo");
    let done = |app: &DesignerApp| app.tools.servo_bench.tool.running.is_none();
    common::run_until(&mut h, 60, done);
    let r = h
        .state()
        .tools
        .servo_bench
        .tool
        .last
        .as_ref()
        .unwrap()
        .1
        .result
        .clone();
    assert!(
        (r.values[0].value - 180.0).abs() < 2.0 && (r.values[1].value - 140.0).abs() < 2.0,
        "{:?}",
        r.values
    );
    assert!(shows(
        &h,
        &format!("{:.4} ± {:.4} N", r.values[0].value, r.values[0].std_error)
    ));
    // With the time response, the moving mass too.
    click(&mut h, "Load time response CSV…");
    pick_file(&mut h, "Servo-bench time response", "servo_step.csv");
    click(&mut h, "moving mass");
    click(&mut h, "Fit servo");
    common::run_until(&mut h, 120, done);
    let view = h
        .state()
        .tools
        .servo_bench
        .tool
        .last
        .as_ref()
        .unwrap()
        .1
        .clone();
    let mass = view
        .result
        .values
        .iter()
        .find(|v| v.param.key() == "mass")
        .unwrap()
        .value;
    assert!((mass - 40.0).abs() < 0.5, "{mass}");
    assert!(view.response.is_some() && shows(&h, "rod position residuals RMS"));
    // One click applies every fitted value, one undo takes them back.
    let before = h.state().store.design.clone();
    click(&mut h, "Apply servo fit to design");
    let d = &h.state().store.design;
    assert_eq!(
        d.jack.friction_ext_n,
        view.result.design.jack.friction_ext_n
    );
    assert_eq!(d.dynamics.as_ref().unwrap().mass_kg, mass);
    assert_eq!(d.name, before.name);
    assert!(shows(&h, "applied to the design"));
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().store.design, before);
    // Holding the overlaps to a metrology: the fit says which ones it used.
    click(&mut h, "hold the overlaps to the metrology");
    click(&mut h, "Fit servo");
    common::run_until(&mut h, 120, done);
    let r = &h
        .state()
        .tools
        .servo_bench
        .tool
        .last
        .as_ref()
        .unwrap()
        .1
        .result;
    assert_eq!(r.overlaps_um.as_ref().unwrap().len(), 4);
    assert!(shows(&h, "overlaps held to the metrology"));
    // New data: the fit of the old ones can no longer be applied.
    click(&mut h, "Load servo speeds CSV…");
    pick_file(&mut h, "Servo-bench speeds", "servo_bench.csv");
    assert!(h.state().tools.servo_bench.tool.last.is_none());
    assert!(h.query_by_label("Apply servo fit to design").is_none());
}

#[test]
fn a_stale_apply_asks_and_keep_my_edits_keeps_them() {
    // README: Any tool's Apply → Apply a stale …?: Keep my edits / Apply anyway
    let f = Fixture::new();
    f.write(
        "bench.csv",
        &bench_csv(&presets::load("measured-edges").unwrap()),
    );
    let mut h = f.harness(|app| app.set_tab(Tab::TestBench));
    click(&mut h, "Load measured CSV…");
    pick_file(&mut h, "Measured test-bench curves", "bench.csv");
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    let fitted = h.state().tools.bench.fit.as_ref().unwrap().1.design.clone();
    // An edit after the fit: Apply asks, naming the edited key.
    let c = h.state().store.design.edges.overlap_um[2] + 3.0;
    h.get_by_role_and_label(Role::Slider, "overlap c")
        .set_value_accesskit(c);
    h.run();
    let edited = h.state().store.design.clone();
    click(&mut h, "Apply to design");
    assert!(shows(&h, "Apply a stale curve fit?"));
    assert!(shows(&h, "edges.overlap_um[2]"));
    click(&mut h, "Keep my edits");
    assert_eq!(h.state().store.design, edited, "the edit survives");
    click(&mut h, "Apply to design");
    click(&mut h, "Apply anyway");
    assert_eq!(
        h.state().store.design.edges.overlap_um,
        fitted.edges.overlap_um
    );
}

#[test]
fn the_status_bar_lists_running_tools_and_stop_jobs_stops_them() {
    // README: Status bar → running: tool n/N / Stop jobs
    let mut h = common::harness_with(|app| app.set_tab(Tab::Stability));
    common::settle(&mut h);
    assert!(!shows(&h, "running:"), "nothing runs at first");
    assert!(!shows(&h, "Stop jobs"));
    click(&mut h, "Run the stability matrix");
    assert!(
        h.state().tools.stability.running.is_some(),
        "the matrix runs"
    );
    assert!(
        shows(&h, "running: stability matrix"),
        "the status bar names the running tool"
    );
    click(&mut h, "Stop jobs");
    common::run_until(&mut h, 30, |app| app.tools.stability.running.is_none());
    assert_eq!(
        h.state().tools.stability.message.as_deref(),
        Some("stability matrix stopped")
    );
    assert!(shows(&h, "stability matrix stopped"), "the tab says so");
    assert!(!shows(&h, "Stop jobs"), "nothing left to stop");
    assert!(
        h.state().tools.stability.last.is_none(),
        "a stopped run leaves no result"
    );
}

#[test]
fn the_monte_carlo_shows_its_result_growing_while_it_runs() {
    // README: Exploration → Tolerance Monte Carlo: Run / Cancel
    let mut h = common::harness_with(|app| app.set_tab(Tab::Exploration));
    common::settle(&mut h);
    click(&mut h, "Tolerance Monte Carlo");
    h.get_by_label("samples").set_value_accesskit(4000.0);
    h.run();
    click(&mut h, "Run");
    // The view of the samples so far comes while the run goes on, and grows.
    common::run_until(&mut h, 60, |app| app.tools.explore.mc_growing.is_some());
    assert!(h.state().tools.explore.running(), "still running");
    let first = h.state().tools.explore.mc_growing.as_ref().unwrap().samples;
    assert!(first > 0 && first < 4000, "{first}");
    assert!(shows(&h, "so far ("), "the tab says the view is partial");
    assert!(
        shows(&h, "samples: overall pass rate"),
        "the partial view is drawn"
    );
    common::run_until(&mut h, 60, |app| {
        app.tools
            .explore
            .mc_growing
            .as_ref()
            .is_some_and(|v| v.samples > first)
    });
    // Cancel: no result is made of a cancelled run, and the partial view goes.
    click(&mut h, "Cancel");
    common::run_until(&mut h, 30, |app| !app.tools.explore.running());
    assert!(h.state().tools.explore.mc.is_none());
    assert!(h.state().tools.explore.mc_growing.is_none());
    assert!(!shows(&h, "so far ("));
    assert!(shows(&h, "cancelled"));
}
