//! The test-bench tab: measured curves overlaid with the model's error, the model update
//! (a fit on a worker thread, applied as one undoable edit) and the asymptotic
//! pressure-gain method with its grinding assistant.

use crate::analysis::bench::accuracy::BenchAccuracy;
use crate::ui::tools::Tools;
use egui::{Grid, RichText, Ui};
use egui_plot::{Corner, Legend, Plot};

use crate::analysis::bench::fit::{FitParam, FitResult};
use crate::design::Design;
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::Axis;
use crate::palette;
use crate::ui::figure_plot::{Recorder, markers, show_recorded};
use crate::ui::widgets::{ERROR, WARNING};

pub use crate::ui::tools::test_bench::{BenchAction, BenchState, GrindStep};

/// The test-bench tab's forms: the parameters ticked for the fit, the typed metrology
/// and the target overlaps.
pub struct BenchPanel {
    /// Parameters ticked for the fit.
    pub selected: Vec<(FitParam, bool)>,
    /// Apparent overlaps typed from a metrology (µm).
    pub metrology_um: [f64; 4],
    /// The typed metrology was measured in the current grinding step (calibrating says
    /// so; loading the next test or adding the step clears it): a step records a metrology
    /// only when one was measured in it.
    pub metrology_measured: bool,
    /// Target apparent overlaps (µm).
    pub target_um: [f64; 4],
    /// One edge's apparent overlap measured in this step (edge 0…3, µm): with eq 49 it
    /// gives each overlap alone (SPEC §18).
    pub edge_known_um: Option<(usize, f64)>,
    /// The grinding campaign's form.
    pub campaign: super::campaign::CampaignForm,
    /// The bench's accuracy (Table 8; SPEC §16).
    pub accuracy: BenchAccuracy,
    /// The servo bench's form (SPEC §17).
    pub servo: super::servo_bench::ServoBenchForm,
}

impl Default for BenchPanel {
    fn default() -> Self {
        Self {
            selected: FitParam::ALL
                .iter()
                .map(|p| (*p, matches!(p, FitParam::Cq | FitParam::Overlap(_))))
                .collect(),
            metrology_um: [20.0; 4],
            metrology_measured: false,
            target_um: [20.0; 4],
            edge_known_um: None,
            campaign: super::campaign::CampaignForm::default(),
            accuracy: BenchAccuracy::default(),
            servo: super::servo_bench::ServoBenchForm::default(),
        }
    }
}

impl BenchPanel {
    /// The tab: the store's measurement, model errors, fit and grinding history; the
    /// forms; what it asks for.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        store: &crate::ui::app::Store,
        tools: &Tools,
        height: f32,
    ) -> Vec<crate::ui::app::Command> {
        self.ui_bench(ui, &tools.bench, store.baseline(), height)
            .map(crate::ui::app::Command::Bench)
            .into_iter()
            .collect()
    }

    /// The tab's body: the measurement's line, the bench accuracy and, with a
    /// measurement, the model's errors and its update beside the asymptotic method and
    /// the campaign (without one, the campaign alone); what it asks for.
    fn ui_bench(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        baseline: crate::ui::apply::Baseline<'_>,
        height: f32,
    ) -> Option<BenchAction> {
        let design = baseline.current;
        let x_max_mm = design.stroke.x_max_mm;
        let mut action = None;
        measurement_ui(ui, bench, &mut action);
        super::bench_accuracy::ui(ui, &mut self.accuracy);
        if bench.measured.is_none() {
            // The campaign needs no measurement: the process from the design's overlaps.
            ui.separator();
            self.campaign_ui(ui, bench, design, height, &mut action);
            return action;
        }
        if let Some(e) = &bench.model_error {
            ui.label(RichText::new(e).color(ERROR));
        }
        ui.columns(2, |cols| {
            let ui = &mut cols[0];
            ui.heading("Model against the measurement");
            model_errors_ui(ui, bench);
            ui.separator();
            self.fit_ui(ui, bench, baseline, (x_max_mm, height), &mut action);
            let ui = &mut cols[1];
            self.asymptotic_ui(ui, bench, x_max_mm, height, &mut action);
            ui.separator();
            self.campaign_ui(ui, bench, design, height, &mut action);
        });
        action
    }

    /// The model update (Levenberg-Marquardt): its parameters and buttons, whether the
    /// fit is stale against `baseline`, its message and its result (`x_max_mm` and the
    /// tab's `height` size the residuals' plot).
    fn fit_ui(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        baseline: crate::ui::apply::Baseline<'_>,
        (x_max_mm, height): (f64, f32),
        action: &mut Option<BenchAction>,
    ) {
        ui.heading("Model update (Levenberg-Marquardt)");
        ui.label("first the dead stroke (overlaps, radii), then the slope (C_q); bounds are the SPEC ranges");
        self.fit_controls_ui(ui, bench, action);
        if let Some((computed_for, _)) = &bench.fit {
            crate::ui::apply::stale_note(ui, computed_for, baseline);
        }
        if let Some(m) = &bench.fit_message {
            ui.label(RichText::new(m).color(ERROR));
        }
        if let Some((_, r)) = &bench.fit {
            fit_result_ui(ui, r, x_max_mm, height);
        }
    }

    /// The parameters ticked for the fit, Run fit (or Cancel with its progress) and
    /// Apply to design.
    fn fit_controls_ui(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        action: &mut Option<BenchAction>,
    ) {
        ui.horizontal_wrapped(|ui| {
            for (p, on) in &mut self.selected {
                ui.checkbox(on, p.key());
            }
        });
        ui.horizontal(|ui| {
            if let Some(job) = bench.running_fit() {
                if ui.button("Cancel fit").clicked() {
                    *action = Some(BenchAction::CancelFit);
                }
                let (done, most) = job.progress();
                ui.add(
                    egui::ProgressBar::new(job.fraction())
                        .text(format!("iteration {done} of at most {most}"))
                        .desired_width(220.0),
                );
            } else if ui.button("Run fit").clicked() {
                let params = self
                    .selected
                    .iter()
                    .filter(|(_, on)| *on)
                    .map(|(p, _)| *p)
                    .collect();
                *action = Some(BenchAction::RunFit(params, self.accuracy));
            }
            if bench.fit.is_some()
                && ui
                    .button("Apply to design")
                    .on_hover_text(
                        "One undoable edit; asks first when the design changed since the fit started",
                    )
                    .clicked()
            {
                *action = Some(BenchAction::ApplyFit);
            }
        });
    }

    /// The grinding campaign, beside the grinding assistant: the design's overlaps are its
    /// targets.
    fn campaign_ui(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        design: &Design,
        height: f32,
        action: &mut Option<BenchAction>,
    ) {
        let target = design.edges.overlap_um;
        // The bench's part of σ_e at the target ramp width (the wider pair).
        let width_um = (target[0] + target[1]).max(target[2] + target[3]);
        let bench_sd_um = self.accuracy.campaign_bench_sd_um(
            width_um,
            crate::units::bar_to_pa(design.supply.supply_bar),
            crate::units::bar_to_pa(design.supply.return_bar),
        );
        let sensitivity = (bench.sensitivity.as_ref(), bench.sensitivity_progress());
        if self
            .campaign
            .sensitivity_ui(ui, design, sensitivity, height)
        {
            *action = Some(BenchAction::Sensitivity);
        }
        ui.separator();
        if let Some(o) = self.campaign.ui(
            ui,
            target,
            bench_sd_um,
            (bench.campaign.as_ref(), bench.simulating()),
            height,
        ) {
            *action = Some(BenchAction::Campaign(Box::new(o)));
        }
    }
}

/// The Load button and the loaded measurement's line (its openings and quantities).
fn measurement_ui(ui: &mut Ui, bench: &BenchState, action: &mut Option<BenchAction>) {
    ui.horizontal_wrapped(|ui| {
        if ui.button("Load measured CSV…").clicked() {
            *action = Some(BenchAction::Load);
        }
        match &bench.measured {
            Some(m) => {
                let q: Vec<&str> = m.quantities().iter().map(|q| q.label()).collect();
                ui.label(format!("{}: {} openings; {}", m.name, m.opening.len(), q.join(", ")));
            }
            None => {
                ui.weak("no measurement loaded (CSV: opening_mm or opening_pct, and flow_l_min, p1_bar + p2_bar, leakage_l_min, speed_mm_s)");
            }
        }
    });
}

/// The model's error against the measurement, one row a quantity.
fn model_errors_ui(ui: &mut Ui, bench: &BenchState) {
    Grid::new("bench-errors")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            ui.strong("quantity");
            ui.strong("max error [% FS]");
            ui.strong("RMS [% FS]");
            ui.strong("worst at [mm]");
            ui.end_row();
            for e in &bench.errors {
                ui.label(e.quantity.label());
                ui.label(format!("{:.3}", e.max_pct_fs));
                ui.label(format!("{:.3}", e.rms_pct_fs));
                ui.label(format!("{:.4}", crate::units::m_to_mm(e.worst_at_m)));
                ui.end_row();
            }
        });
}

/// The fit's verdict, its values (start, fitted ± 1σ, at a bound), the RMS of its
/// residuals and their plot (`x_max_mm`; the tab's `height`).
fn fit_result_ui(ui: &mut Ui, r: &FitResult, x_max_mm: f64, height: f32) {
    ui.label(RichText::new(r.verdict()).strong());
    if let Some(cq) = r.cq_moved() {
        ui.label(format!("fitted: {cq}"));
    }
    Grid::new("fit-values")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            ui.strong("parameter");
            ui.strong("start");
            ui.strong("fitted ± 1σ");
            ui.strong("");
            ui.end_row();
            for v in &r.values {
                let unit = v.param.range().unit;
                ui.label(v.param.key());
                ui.label(format!("{:.4} {unit}", v.initial));
                ui.label(format!("{:.4} ± {:.4} {unit}", v.value, v.std_error))
                    .on_hover_text(format!(
                        "± 1σ = √(fit² + bench²): fit {:.4}, bench {:.4} {unit}",
                        v.std_error_fit, v.std_error_bench
                    ));
                ui.label(if v.at_bound {
                    RichText::new("at bound").color(WARNING)
                } else {
                    RichText::new("")
                });
                ui.end_row();
            }
        });
    ui.label(format!(
        "RMS of all residuals: {:.3} % to {:.3} % of full scale",
        r.rms_pct_fs.0, r.rms_pct_fs.1
    ));
    residual_plot(ui, r, x_max_mm, (height * 0.3).max(140.0));
}

pub(super) fn pct(x_m: f64, x_max_mm: f64) -> f64 {
    100.0 * x_m / (crate::units::mm_to_m(x_max_mm))
}

fn residual_plot(ui: &mut Ui, r: &FitResult, x_max_mm: f64, height: f32) {
    let plot = Plot::new("fit-residuals")
        .height(height)
        .x_axis_label(OPENING_AXIS)
        .y_axis_label("residual, model − measured [% FS]")
        .legend(Legend::default().position(Corner::LeftTop))
        .allow_scroll(false);
    let recorder = Recorder::new(
        "Model update: residuals after the fit",
        Axis::linear(OPENING_AXIS),
        Axis::linear("residual, model − measured [% FS]"),
    );
    show_recorded(ui, plot, recorder, "residuals", |p, rec| {
        for (k, (q, pts)) in r.residuals.iter().enumerate() {
            let pts: Vec<[f64; 2]> = pts.iter().map(|(x, v)| [pct(*x, x_max_mm), *v]).collect();
            rec.add(
                p,
                markers(
                    format!("{} after the fit", q.label()),
                    palette::ramp(k, r.residuals.len()),
                    pts,
                    2.0,
                    true,
                ),
            );
        }
    });
}
