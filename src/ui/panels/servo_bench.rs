//! The Test bench tab's *Servo bench* section (SPEC §17, the study's Tables 14–15): load
//! servo-bench speeds and a time response, fit the seal frictions, each body's supply,
//! the lever ratio and the moving mass on a worker (the overlaps held to a metrology),
//! see the values ± 1σ, the trade-offs and the residuals, and apply them as one undoable
//! edit. The plotted series are built on the worker once.

use egui::{Grid, RichText, Ui};
use egui_plot::{Corner, Legend, Plot};

use crate::analysis::bench::servo_fit::{ServoFitOptions, ServoFitParam};
use crate::export::figure::model::Axis;
use crate::numerics::lm::LmOptions;
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, markers, show_recorded};
use crate::ui::widgets::{ERROR, WARNING, color, run_or_cancel};

pub use crate::ui::tools::servo_bench::{Series, ServoBenchAction, ServoBenchState, ServoFitView};

/// The section's form: the parameters ticked, the metrology.
pub struct ServoBenchForm {
    /// Parameters ticked.
    pub selected: Vec<(ServoFitParam, bool)>,
    /// Hold the overlaps to the metrology.
    pub hold_overlaps: bool,
    /// Apparent overlaps a–d measured (µm).
    pub metrology_um: [f64; 4],
}

impl Default for ServoBenchForm {
    fn default() -> Self {
        Self {
            selected: ServoFitParam::ALL
                .iter()
                .map(|p| {
                    (
                        *p,
                        matches!(p, ServoFitParam::FrictionExt | ServoFitParam::FrictionRet),
                    )
                })
                .collect(),
            hold_overlaps: false,
            metrology_um: [40.0; 4],
        }
    }
}

impl ServoBenchForm {
    /// The section, collapsed until opened.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        state: &ServoBenchState,
        baseline: crate::ui::apply::Baseline<'_>,
        height: f32,
    ) -> Option<ServoBenchAction> {
        let mut action = None;
        egui::CollapsingHeader::new("Servo bench (servo-level model update)")
            .id_salt("servo-bench")
            .show(ui, |ui| action = self.body(ui, state, baseline, height));
        action
    }

    /// The section's body: the loaded data, the form, the fit's buttons, whether the
    /// fit is stale or applied, and its results; what it asks for.
    fn body(
        &mut self,
        ui: &mut Ui,
        state: &ServoBenchState,
        baseline: crate::ui::apply::Baseline<'_>,
        height: f32,
    ) -> Option<ServoBenchAction> {
        let design = baseline.current;
        let mut action = None;
        ui.label("Seal frictions, each body's supply, lever ratio and moving mass from servo-bench speeds and a time response (SPEC §17).");
        data_ui(ui, state, &mut action);
        self.form_ui(ui);
        self.fit_buttons_ui(ui, state, &mut action);
        if let Some((computed_for, _)) = &state.tool.last {
            crate::ui::apply::stale_note(ui, computed_for, baseline);
        }
        if let Some(m) = &state.tool.message {
            ui.label(RichText::new(m).color(ERROR));
        }
        if let Some((fitted_on, view)) = &state.tool.last {
            if *design == view.result.design {
                ui.label(RichText::new("applied to the design").color(color(palette::PASS)));
            } else if fitted_on != design {
                ui.label(
                    RichText::new("this fit was made on an earlier design: fit again to apply it")
                        .color(WARNING),
                );
            }
            results(ui, view, height);
        }
        action
    }

    /// The parameters ticked for the fit, and the metrology the overlaps are held to
    /// (when held).
    fn form_ui(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label("fit:");
            for (p, on) in &mut self.selected {
                ui.checkbox(on, p.label()).on_hover_text(format!(
                    "{} ({})",
                    p.key(),
                    p.range().unit
                ));
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.hold_overlaps, "hold the overlaps to the metrology")
                .on_hover_text("u = m − 2r on each edge (SPEC E10): the measured apparent overlap m less twice the edge's radius");
            for (v, l) in self.metrology_um.iter_mut().zip(["m_a", "m_b", "m_c", "m_d"]) {
                let label = ui.label(l);
                ui.add_enabled(self.hold_overlaps, egui::DragValue::new(v).range(-50.0..=200.0).speed(0.1).suffix(" µm"))
                    .labelled_by(label.id);
            }
        });
    }

    /// Fit servo (or Cancel with its progress) and Apply servo fit to design.
    fn fit_buttons_ui(
        &self,
        ui: &mut Ui,
        state: &ServoBenchState,
        action: &mut Option<ServoBenchAction>,
    ) {
        ui.horizontal(|ui| {
            match run_or_cancel(
                ui,
                &state.tool,
                "Fit servo",
                "Cancel servo fit",
                "iterations",
            ) {
                Some(true) => {
                    *action = Some(ServoBenchAction::Fit(ServoFitOptions {
                        params: self
                            .selected
                            .iter()
                            .filter(|(_, on)| *on)
                            .map(|(p, _)| *p)
                            .collect(),
                        metrology_um: self.hold_overlaps.then(|| self.metrology_um.to_vec()),
                        lm: LmOptions::default(),
                    }));
                }
                Some(false) => *action = Some(ServoBenchAction::Cancel),
                None => {}
            }
            if state.tool.last.is_some()
                && ui
                    .button("Apply servo fit to design")
                    .on_hover_text(
                        "One undoable edit; asks first when the design changed since the fit started",
                    )
                    .clicked()
            {
                *action = Some(ServoBenchAction::Apply);
            }
        });
    }
}

/// The servo-bench data: Load buttons for the speeds and the time response, each
/// with the line of what is loaded.
fn data_ui(ui: &mut Ui, state: &ServoBenchState, action: &mut Option<ServoBenchAction>) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Load servo speeds CSV…")
            .on_hover_text("opening_pct or lever_mm, speed_mm_s (+ extension), optional load_n (+ opposes extension) and body (0 both, 1 body 1 alone, 2 body 2 alone)")
            .clicked()
        {
            *action = Some(ServoBenchAction::LoadSpeeds);
        }
        match &state.speeds {
            Some(s) => {
                let configurations: Vec<&str> = s.configurations().iter().map(|b| b.label()).collect();
                ui.label(format!("{}: {} rows against {}; {}", s.name, s.len(), s.axis.column(), configurations.join(", ")));
            }
            None => {
                ui.weak("no speeds loaded");
            }
        }
        if ui
            .button("Load time response CSV…")
            .on_hover_text("t_s, lever_mm, rod_mm: the dynamic loop (SPEC §15) is driven by the lever signal; for the moving mass")
            .clicked()
        {
            *action = Some(ServoBenchAction::LoadResponse);
        }
        match &state.response {
            Some(r) => {
                ui.label(format!("{}: {} samples over {:.1} ms", r.name, r.t_s.len(), (r.t_s[r.t_s.len() - 1] - r.t_s[0]) * 1e3));
            }
            None => {
                ui.weak("no time response loaded");
            }
        }
    });
}

fn results(ui: &mut Ui, view: &ServoFitView, height: f32) {
    let r = &view.result;
    let verdict = RichText::new(r.verdict()).strong();
    ui.label(if r.trade_offs.is_empty() {
        verdict
    } else {
        verdict.color(WARNING)
    });
    if let Some(u) = &r.overlaps_um {
        let list: Vec<String> = u.iter().map(|v| format!("{v:.2}")).collect();
        ui.label(format!(
            "overlaps held to the metrology: {} µm",
            list.join(", ")
        ));
    }
    Grid::new("servo-fit-values")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.strong("parameter");
            ui.strong("start");
            ui.strong("fitted ± 1σ");
            ui.end_row();
            for v in &r.values {
                let unit = v.param.range().unit;
                ui.label(v.param.label());
                ui.label(format!("{:.4} {unit}", v.initial));
                let text = format!(
                    "{:.4} ± {:.4} {unit}{}",
                    v.value,
                    v.std_error,
                    if v.at_bound { " (at a bound)" } else { "" }
                );
                ui.label(if v.at_bound {
                    RichText::new(text).color(WARNING)
                } else {
                    RichText::new(text)
                });
                ui.end_row();
            }
        });
    if let Some((b, a)) = r.rms_speed_mm_s {
        ui.label(format!("speed residuals RMS: {b:.3} to {a:.3} mm/s"));
    }
    if let Some((b, a)) = r.rms_rod_mm {
        ui.label(format!(
            "rod position residuals RMS: {:.2} to {:.2} µm",
            b * 1e3,
            a * 1e3
        ));
    }
    let plot_h = (height * 0.35).max(160.0);
    ui.columns(if view.response.is_some() { 2 } else { 1 }, |cols| {
        if !view.speeds.is_empty() {
            series_plot(
                &mut cols[0],
                ("servo-fit-speeds", "servo speeds"),
                &view.speeds,
                &view.input_axis,
                "speed [mm/s]",
                plot_h,
            );
        }
        if let Some(s) = &view.response {
            let k = cols.len() - 1;
            series_plot(
                &mut cols[k],
                ("servo-fit-response", "servo response"),
                std::slice::from_ref(s),
                "t [ms]",
                "rod [mm]",
                plot_h,
            );
        }
    });
}

/// Measured points and fitted lines, the plot `(id, save name)`; the legend where the
/// data are not (speeds rise to the right, the rod from the bottom left).
fn series_plot(
    ui: &mut Ui,
    (id, name): (&str, &str),
    series: &[Series],
    x: &str,
    y: &str,
    height: f32,
) {
    let plot = Plot::new(id)
        .height(height)
        .x_axis_label(x)
        .y_axis_label(y)
        .legend(Legend::default().position(if series.len() > 1 {
            Corner::LeftTop
        } else {
            Corner::RightBottom
        }));
    let recorder = Recorder::new(
        format!("Servo bench: {y} against {x}"),
        Axis::linear(x),
        Axis::linear(y),
    );
    show_recorded(ui, plot, recorder, name, |plot, rec| {
        for (k, s) in series.iter().enumerate() {
            let c = palette::PINS[k % palette::PINS.len()];
            rec.add(
                plot,
                markers(
                    format!("{} measured", s.label),
                    c,
                    s.measured.clone(),
                    2.5,
                    true,
                ),
            );
            rec.add(
                plot,
                line_of_width(format!("{} model", s.label), c, s.model.clone(), 1.5),
            );
        }
    });
}
