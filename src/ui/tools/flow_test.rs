//! The valve flow-gain test (SPEC E16): its file, the prediction of the speed gain from it, and its actions.

use crate::analysis::CurveSet;
use crate::analysis::bench::flow_test::{FlowTest, SpeedFromFlow, SpeedFromFlowError};
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, markers, show_recorded, zip};
use crate::ui::plots::{ReferenceBand, opening_plot};
use crate::ui::widgets::ERROR;
use crate::units::m_s_to_mm_s;
use egui::{RichText, Ui};
use std::sync::Arc;

/// What the section asks of the app.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlowTestAction {
    /// Pick a flow-test CSV.
    Load,
}

/// The loaded test and its prediction.
#[derive(Default)]
pub struct FlowTestState {
    /// The loaded flow-gain test.
    pub test: Option<Arc<FlowTest>>,
    /// Loads so far (the recompute pipeline's input revision follows it).
    test_revision: u64,
    /// The prediction for the current design (or why there is none), from the recompute
    /// worker.
    pub result: Option<Result<SpeedFromFlow, SpeedFromFlowError>>,
}

impl FlowTestState {
    /// Uses a new test (the prediction follows from the recompute worker).
    pub fn set_test(&mut self, test: FlowTest) {
        self.test = Some(Arc::new(test));
        self.test_revision += 1;
        self.result = None;
    }

    /// Loads so far: the recompute pipeline predicts again when it changes.
    #[must_use]
    pub fn test_revision(&self) -> u64 {
        self.test_revision
    }

    /// The test, shared with the recompute worker.
    #[must_use]
    pub fn test_shared(&self) -> Option<Arc<FlowTest>> {
        self.test.clone()
    }

    /// The recompute worker's prediction for the current design, test, reference and
    /// band.
    pub fn prediction_arrived(&mut self, result: Result<SpeedFromFlow, SpeedFromFlowError>) {
        self.result = Some(result);
    }

    /// The section: the load button, the figures, the plot.
    pub(crate) fn ui(
        &self,
        ui: &mut Ui,
        model: &CurveSet,
        band: &ReferenceBand,
        x_max_mm: f64,
        height: f32,
    ) -> Option<FlowTestAction> {
        let mut action = None;
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("Speed gain from flow test…")
                .on_hover_text(
                    "A valve flow-gain test (ports joined through a flowmeter): CSV with opening_mm or opening_pct, flow_l_min (signed), optional pc_bar and pv_bar (SPEC E16)",
                )
                .clicked()
            {
                action = Some(FlowTestAction::Load);
            }
            match (&self.test, &self.result) {
                (None, _) => {
                    ui.weak("no flow-gain test loaded: predicts the servo's speed gain and mixability from the valve test alone");
                }
                (Some(t), Some(Ok(r))) => {
                    let m = &r.mixability;
                    let pressures = match (t.port_pa.is_some(), t.valve_supply_pa.is_some()) {
                        (true, true) => "P_c and P_v measured",
                        (true, false) => "P_c measured, P_v from the restriction",
                        (false, true) => "P_v measured, P_c = (P_v + R)/2",
                        (false, false) => "P_v from the restriction, P_c = (P_v + R)/2",
                    };
                    let verdict = if m.pass { "mixes" } else { "does not mix" };
                    ui.label(format!(
                        "{}: {} openings ({pressures}) · predicted worst |Δv| {:.2} mm/s at {:.1} %: {verdict} (limit {:.0} mm/s)",
                        t.name,
                        t.opening.len(),
                        m_s_to_mm_s(m.max_abs_dv_m_s),
                        m.at_opening_pct,
                        m_s_to_mm_s(m.tolerance_m_s),
                    ));
                }
                (Some(t), Some(Err(e))) => {
                    ui.label(RichText::new(format!("{}: {e}", t.name)).color(ERROR));
                }
                (Some(t), None) => {
                    ui.weak(format!("{}: waiting for a valid design", t.name));
                }
            }
        });
        if let Some(Ok(r)) = &self.result {
            prediction_plot(ui, r, model, band, x_max_mm, height);
        }
        action
    }
}

fn prediction_plot(
    ui: &mut Ui,
    r: &SpeedFromFlow,
    model: &CurveSet,
    band: &ReferenceBand,
    x_max_mm: f64,
    height: f32,
) {
    let ReferenceBand {
        tol_mm_s,
        xs,
        lo,
        hi,
    } = band;
    let predicted: Vec<[f64; 2]> = r
        .opening_pct
        .iter()
        .zip(&r.speed_m_s)
        .map(|(x, v)| [*x, m_s_to_mm_s(*v)])
        .collect();
    let plot = opening_plot(
        "speed_from_flow",
        "jack speed v [mm/s]  (+ extension)",
        "mm/s",
        x_max_mm,
        height,
    );
    let recorder = Recorder::new(
        "Speed gain predicted from the valve flow-gain test (E16)",
        Axis::linear(OPENING_AXIS),
        Axis::linear("jack speed v [mm/s]  (+ extension)"),
    );
    show_recorded(ui, plot, recorder, "speed from flow", |plot_ui, rec| {
        if !xs.is_empty() {
            rec.add(
                plot_ui,
                Series::band(
                    format!("±{tol_mm_s} mm/s mixability band"),
                    palette::BAND,
                    xs,
                    lo,
                    hi,
                ),
            );
        }
        let v: Vec<f64> = model.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)).collect();
        rec.add(
            plot_ui,
            Series::dashed(
                "model speed gain",
                palette::SPEED,
                zip(&model.opening_pct, &v),
            ),
        );
        rec.add(
            plot_ui,
            line_of_width(
                "predicted from the flow test (E16)",
                palette::LEAKAGE,
                predicted.clone(),
                1.0,
            ),
        );
        rec.add(
            plot_ui,
            markers("tested openings", palette::LEAKAGE, predicted, 3.0, true),
        );
    });
}
