//! The one harness factory of the UI tests: fixed size, pixels per point and theme, wgpu
//! rendering (lavapipe on CPU in CI), results computed within the frame.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

pub mod answers;
pub mod guard;
pub mod plot_files;

use std::time::Duration;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use valve_designer::ui::dialogs::Backend;
use valve_designer::ui::{DesignerApp, FrameBudget};

/// Window size of every UI test (the README's 1600×1000).
pub const SIZE: [f32; 2] = [1600.0, 1000.0];

/// The window on the default design, frames run until it settles.
pub fn harness() -> Harness<'static, DesignerApp> {
    harness_with(|_| {})
}

/// The window after `setup` changed the app.
pub fn harness_with(
    setup: impl FnOnce(&mut DesignerApp) + 'static,
) -> Harness<'static, DesignerApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(SIZE[0], SIZE[1]))
        .with_pixels_per_point(1.0)
        .with_theme(egui::Theme::Dark)
        .with_max_steps(24)
        .with_render_cursor(false)
        .wgpu()
        .build_eframe(move |cc| {
            let mut app = DesignerApp::fresh(&cc.egui_ctx);
            // Deterministic: every recompute lands in the frame that asked for it.
            app.budget = FrameBudget::every_stage(Duration::from_secs(20));
            app.show_timings = false;
            // Tests answer the in-window file dialog (no system picker here), and a
            // session recording saved on exit goes to a throw-away folder.
            app.dialogs.backend = Backend::InWindow;
            app.session_dir = Some(std::env::temp_dir().join("valve-designer-test-sessions"));
            setup(&mut app);
            app
        });
    h.run();
    settle(&mut h);
    h
}

/// Runs frames until the worker threads (closed-loop job) have finished, so that what
/// is shown no longer changes.
pub fn settle(h: &mut Harness<'static, DesignerApp>) {
    run_until(h, 120, |app| !app.tools.closed_loop.is_running());
}

/// Steps frames until `done` holds (worker threads), at most `seconds`.
pub fn run_until(
    h: &mut Harness<'static, DesignerApp>,
    seconds: u64,
    done: impl Fn(&DesignerApp) -> bool,
) {
    let start = std::time::Instant::now();
    while !done(h.state()) {
        assert!(
            start.elapsed().as_secs() < seconds,
            "condition not reached within {seconds} s"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    h.run();
}

/// The one widget (not a plain text label) labelled `label`, or — for a button that
/// shows its shortcut — labelled `label` followed by the shortcut ("Open… Ctrl+O").
pub fn find<'a>(h: &'a Harness<'static, DesignerApp>, label: &'a str) -> egui_kittest::Node<'a> {
    use egui_kittest::kittest::{By, NodeT as _};
    let widget = |n: &egui_kittest::kittest::AccessKitNode<'_>| n.role() != Role::Label;
    let exact: Vec<_> = h
        .query_all(By::new().label(label).predicate(widget))
        .collect();
    let found: Vec<_> = if exact.is_empty() {
        let prefix = format!("{label} ");
        h.query_all(By::new().predicate(move |n| {
            widget(n)
                && n.label().is_some_and(|l| {
                    l.strip_prefix(&prefix).is_some_and(|shortcut| {
                        shortcut.starts_with("Ctrl") || shortcut.starts_with('⌘')
                    })
                })
        }))
        .collect()
    } else {
        exact
    };
    assert!(
        found.len() == 1,
        "{} widgets labelled {label:?}: {:?}",
        found.len(),
        found
            .iter()
            .map(|n| n.accesskit_node().label())
            .collect::<Vec<_>>()
    );
    found.into_iter().next().expect("one widget")
}

/// Scrolls the widget labelled `label` into view (as a user scrolls a panel to reach
/// it), clicks it and runs the frames that follow.
pub fn click(h: &mut Harness<'static, DesignerApp>, label: &str) {
    find(h, label).scroll_to_me();
    h.run();
    find(h, label).click();
    h.run();
}

/// Opens the menu `path[0]`, hovers the submenus between, clicks the last item.
pub fn menu(h: &mut Harness<'static, DesignerApp>, path: &[&str]) {
    for (k, label) in path.iter().enumerate() {
        if k == 0 || k + 1 == path.len() {
            find(h, label).click();
        } else {
            find(h, label).hover();
        }
        h.run();
    }
}

/// Presses a shortcut.
pub fn shortcut(h: &mut Harness<'static, DesignerApp>, modifiers: egui::Modifiers, key: egui::Key) {
    h.key_press_modifiers(modifiers, key);
    h.run();
}

/// Answers the open in-window file dialog (titled `title`) by picking `file` from the
/// folder it lists and clicking Open.
pub fn pick_file(h: &mut Harness<'static, DesignerApp>, title: &str, file: &str) {
    assert!(
        h.query_all_by_label_contains(title).next().is_some(),
        "the {title} dialog is open"
    );
    find(h, &format!("file {file}")).click();
    h.run();
    find(h, "Open").click();
    h.run();
    assert!(!h.state().dialogs.is_open(), "the dialog closed");
}

/// Answers the open in-window save dialog (titled `title`) with its proposed file name
/// in the folder it shows.
pub fn save_file(h: &mut Harness<'static, DesignerApp>, title: &str) {
    assert!(
        h.query_all_by_label_contains(title).next().is_some(),
        "the {title} dialog is open"
    );
    find(h, "Save").click();
    h.run();
    assert!(!h.state().dialogs.is_open(), "the dialog closed");
}

/// True when some widget's label contains `text`.
pub fn shows(h: &Harness<'static, DesignerApp>, text: &str) -> bool {
    h.query_all_by_label_contains(text).next().is_some()
}
