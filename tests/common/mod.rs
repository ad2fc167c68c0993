//! The one harness factory of the UI tests: fixed size, pixels per point and theme, wgpu
//! rendering (lavapipe on CPU in CI), results computed within the frame.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::time::Duration;

use egui_kittest::Harness;
use valve_designer::ui::DesignerApp;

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
            app.compute_budget = Duration::from_secs(20);
            app.show_timings = false;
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
    run_until(h, 120, |app| !app.closed_loop.is_running());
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
