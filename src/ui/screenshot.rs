//! Headless rendering of the window through the same wgpu path as the tests
//! (egui_kittest), for `valve-designer screenshot` and the README images.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context as _, anyhow};

use super::{DesignerApp, Tab};
use crate::design::Design;

/// What to render.
pub struct ScreenshotSpec {
    /// The design shown.
    pub design: Design,
    /// Window size in logical points (pixels at 1 pixel per point).
    pub size: [f32; 2],
    /// Central view.
    pub tab: Tab,
    /// Run the small-base sweep first and show its result.
    pub sweep: bool,
}

/// A harness showing the app on `spec` with results computed, ready to render.
///
/// # Errors
/// When no wgpu adapter is available or the sweep does not finish in time.
pub fn harness(
    spec: &ScreenshotSpec,
) -> anyhow::Result<egui_kittest::Harness<'static, DesignerApp>> {
    let design = spec.design.clone();
    let tab = spec.tab;
    let builder = egui_kittest::Harness::builder()
        .with_size(egui::vec2(spec.size[0], spec.size[1]))
        .with_pixels_per_point(1.0)
        .with_theme(egui::Theme::Dark)
        .with_render_cursor(false)
        .with_max_steps(16);
    let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || {
        builder.wgpu().build_eframe(move |cc| {
            let mut app = DesignerApp::fresh(&cc.egui_ctx);
            app.budget = crate::ui::FrameBudget::every_stage(Duration::from_secs(10));
            app.show_timings = false;
            let name = design.name.clone();
            app.load_design(design, &name);
            app.set_tab(tab);
            app
        })
    }));
    let mut h = built.map_err(|_| {
        anyhow!("no wgpu adapter for headless rendering (install mesa-vulkan-drivers)")
    })?;
    h.run_steps(3);
    if spec.sweep {
        h.state_mut().run_sweep();
        let start = Instant::now();
        while h.state().tools.sweep.running.is_some() {
            if start.elapsed() > Duration::from_mins(2) {
                return Err(anyhow!("the sweep did not finish within 120 s"));
            }
            std::thread::sleep(Duration::from_millis(20));
            h.step();
        }
    }
    let start = Instant::now();
    while h.state().tools.closed_loop.is_running() {
        if start.elapsed() > Duration::from_mins(2) {
            return Err(anyhow!(
                "the closed-loop analysis did not finish within 120 s"
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run_steps(3);
    Ok(h)
}

/// Renders the window to a PNG at `out`, written atomically.
///
/// # Errors
/// Rendering or file errors, with the path.
pub fn screenshot(spec: &ScreenshotSpec, out: &Path) -> anyhow::Result<()> {
    let mut h = harness(spec)?;
    let image = h.render().map_err(|e| anyhow!("rendering failed: {e}"))?;
    let dir = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .suffix(".png")
        .tempfile_in(dir)
        .with_context(|| format!("cannot write {}", out.display()))?;
    image
        .save(tmp.path())
        .with_context(|| format!("cannot write {}", out.display()))?;
    crate::export::persist(tmp, out)?;
    Ok(())
}
