//! The designer's window (egui/eframe): design panel, plots, spec checklist. It only
//! reads analysis results; the recompute runs on a worker thread.

mod app;
pub mod apply;
pub mod closed_loop;
pub mod command;
pub mod dialogs;
pub(crate) mod drawings;
pub mod figure_plot;
mod history;
mod input_load_plot;
pub mod marks;
pub mod overlays;
pub mod panels;
pub mod plot_save;
mod plots;
pub mod reachable_view;
pub mod recompute;
pub mod redundancy;
#[cfg(feature = "screenshot")]
pub mod screenshot;
pub mod sheet_view;
pub mod store;
pub mod tools;
mod widgets;
pub mod worker;

pub use app::{
    Command, DesignerApp, FrameBudget, RecordingSettings, ReferenceChoice, Results, Settings,
    Status, Store, Tab, Timings,
};
pub use panels::design::DesignPanel;
pub use plots::Pin;

/// Default window size (logical points).
pub const WINDOW_SIZE: [f32; 2] = [1600.0, 1000.0];

/// Opens the window on the last session (or the default design).
///
/// # Errors
/// When eframe cannot create the window or its wgpu renderer.
pub fn run_native() -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(WINDOW_SIZE)
            .with_min_inner_size([900.0, 600.0])
            .with_title("Servo valve designer")
            .with_app_id("valve-designer"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "valve-designer",
        options,
        Box::new(|cc| Ok(Box::new(DesignerApp::new(cc)))),
    )?;
    Ok(())
}
