//! A save that fails in the window (the file it must replace cannot be kept, as when the
//! disk is full or the folder refuses the write) says so, with the path, and keeps the
//! design open and unsaved; the file on disk stays as it was. The writer stopped at each
//! of its steps, and a writer failing with a full disk, are tested in `export`'s unit
//! tests (`interrupted_saves`).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{menu, pick_file, shows};
use egui_kittest::kittest::Queryable as _;
use valve_designer::design::{Design, presets};

#[test]
fn a_failed_save_says_so_and_keeps_the_design_open_and_the_file_whole() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("valve.toml");
    let mut valve = presets::default_design();
    valve.name = "Valve".into();
    let on_disk = valve.to_toml_string();
    std::fs::write(&path, &on_disk).unwrap();
    // The backup's place is taken by a folder that is not empty: keeping the file it
    // replaces fails, so the save must fail before it touches the file.
    let blocker = valve_designer::export::backup_path(&path);
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("keep"), "x").unwrap();

    let folder = dir.path().to_path_buf();
    let mut h = common::harness_with(move |app| app.dialogs.last_folder = Some(folder));
    menu(&mut h, &["File", "Open…"]);
    pick_file(&mut h, "Open design", "valve.toml");
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "overlap c")
        .set_value_accesskit(12.5);
    h.run();
    assert!(h.state().title().contains('*'));

    menu(&mut h, &["File", "Save"]);
    assert!(shows(&h, "cannot write"), "the failure is said");
    assert!(shows(&h, "valve.toml"), "with the path");
    assert!(h.state().unsaved() && h.state().title().contains('*'));
    assert_eq!(
        h.state().store.design.edges.overlap_um[2],
        12.5,
        "the design stays open"
    );
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        on_disk,
        "the file is whole"
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["valve.toml", "valve.toml.bak"],
        "no temporary file stays"
    );

    // The cause gone, the same Save writes the design.
    std::fs::remove_dir_all(&blocker).unwrap();
    menu(&mut h, &["File", "Save"]);
    assert!(!h.state().unsaved());
    let saved = Design::from_toml_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(saved.edges.overlap_um[2], 12.5);
}
