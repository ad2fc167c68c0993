//! The Test bench tab's valve flow-gain section (SPEC E16): load a flowmeter test of the
//! valve alone and see the servo's speed gain and mixability it predicts, over the
//! model's speed gain and the reference band. Recomputed when the design, the test, the
//! reference or the band changes (a fraction of a millisecond), never while drawing.

use std::sync::Arc;

use egui::{RichText, Ui};
use egui_plot::{FilledArea, Line, LineStyle, MarkerShape, Points};

use crate::analysis::bench::flow_test::{FlowTest, SpeedFromFlow, speed_from_flow};
use crate::analysis::{CurveSet, SpeedReference};
use crate::design::Design;
use crate::palette;
use crate::ui::plots::{ReferenceBand, opening_plot, series};
use crate::ui::widgets::{ERROR, color};
use crate::units::m_s_to_mm_s;

/// What the section asks of the app.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlowTestAction {
    /// Pick a flow-test CSV.
    Load,
}

/// The inputs a prediction was computed for.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    design: Design,
    reference: usize,
    tolerance_m_s: f64,
}

/// The loaded test and its prediction.
#[derive(Default)]
pub struct FlowTestState {
    /// The loaded flow-gain test.
    pub test: Option<FlowTest>,
    /// The prediction for the current design (or why there is none).
    pub result: Option<Result<SpeedFromFlow, String>>,
    key: Option<Key>,
}

impl FlowTestState {
    /// Uses a new test (the prediction follows on the next update).
    pub fn set_test(&mut self, test: FlowTest) {
        self.test = Some(test);
        self.key = None;
        self.result = None;
    }

    /// Keeps the prediction current for `design`, `reference` and the band.
    pub fn update(&mut self, design: &Design, reference: &Arc<SpeedReference>, tolerance_m_s: f64) {
        let Some(test) = &self.test else { return };
        let key = Key {
            design: design.clone(),
            reference: Arc::as_ptr(reference) as usize,
            tolerance_m_s,
        };
        if self.key.as_ref() == Some(&key) {
            return;
        }
        let Ok(servo) = design.to_servo() else {
            // An invalid design keeps the last prediction (greyed like the plots).
            return;
        };
        self.result = Some(
            speed_from_flow(&servo, test, reference, tolerance_m_s).map_err(|e| e.to_string()),
        );
        self.key = Some(key);
    }

    /// The section: the load button, the figures, the plot.
    pub fn ui(
        &self,
        ui: &mut Ui,
        model: &CurveSet,
        reference: &SpeedReference,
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
            prediction_plot(ui, r, model, reference, x_max_mm, height);
        }
        action
    }
}

fn prediction_plot(
    ui: &mut Ui,
    r: &SpeedFromFlow,
    model: &CurveSet,
    reference: &SpeedReference,
    x_max_mm: f64,
    height: f32,
) {
    let tol_mm_s = m_s_to_mm_s(r.mixability.tolerance_m_s);
    let ReferenceBand { xs, lo, hi } = ReferenceBand::new(reference, &model.opening_pct, tol_mm_s);
    let predicted: Vec<[f64; 2]> = r
        .opening_pct
        .iter()
        .zip(&r.speed_m_s)
        .map(|(x, v)| [*x, m_s_to_mm_s(*v)])
        .collect();
    opening_plot(
        "speed_from_flow",
        "jack speed v [mm/s]  (+ extension)",
        "mm/s",
        x_max_mm,
        height,
    )
    .show(ui, |plot_ui| {
        if !xs.is_empty() {
            plot_ui.add(
                FilledArea::new(format!("±{tol_mm_s} mm/s mixability band"), &xs, &lo, &hi)
                    .fill_color(color(palette::BAND).gamma_multiply(0.18)),
            );
        }
        plot_ui.line(
            Line::new(
                "model speed gain",
                series(
                    &model.opening_pct,
                    model.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)),
                ),
            )
            .color(color(palette::SPEED))
            .width(1.5)
            .style(LineStyle::dashed_dense()),
        );
        plot_ui.line(
            Line::new("predicted from the flow test (E16)", predicted.clone())
                .color(color(palette::LEAKAGE).gamma_multiply(0.8))
                .width(1.0),
        );
        plot_ui.points(
            Points::new("tested openings", predicted)
                .color(color(palette::LEAKAGE))
                .radius(3.0)
                .shape(MarkerShape::Circle),
        );
    });
}
