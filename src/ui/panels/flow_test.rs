//! The Test bench tab's valve flow-gain section (SPEC E16): load a flowmeter test of the
//! valve alone and see the servo's speed gain and mixability it predicts, over the
//! model's speed gain and the reference band. The recompute worker predicts it when the
//! design, the test, the reference or the band changes, never a frame.

use egui::Ui;

pub use crate::ui::tools::flow_test::{FlowTestAction, FlowTestState};

/// The test bench's flow-gain section of the store's test and prediction, against the
/// shown results' curves and band.
#[must_use]
pub fn flow_test_panel(
    ui: &mut Ui,
    store: &crate::ui::app::Store,
    tools: &crate::ui::tools::Tools,
    height: f32,
) -> Vec<crate::ui::app::Command> {
    let Some(results) = &store.results else {
        return Vec::new();
    };
    tools
        .flow_test
        .ui(
            ui,
            &results.analysis.curves,
            &results.band,
            results.design.stroke.x_max_mm,
            height,
        )
        .map(crate::ui::app::Command::FlowTest)
        .into_iter()
        .collect()
}
