//! The test-bench tab: measured curves overlaid with the model's error, the model update
//! (a fit on a worker thread, applied as one undoable edit) and the asymptotic
//! pressure-gain method with its grinding assistant.

use crate::analysis::bench::accuracy::BenchAccuracy;
use egui::{Grid, RichText, Ui};
use egui_plot::{Corner, Legend, Plot, Points};

use crate::analysis::CurveSet;
use crate::analysis::bench::asymptotic::{AsymptoticFit, Calibration};
use crate::analysis::bench::fit::{FitParam, FitResult, fit};
use crate::analysis::bench::measured::{CurveError, MeasuredData};
use crate::design::Design;
use crate::numerics::lm::LmOptions;
use crate::palette;
use crate::ui::recompute::BenchOutput;
use crate::ui::widgets::{ERROR, WARNING, color};
use crate::ui::worker::{Job, Wake};
use std::sync::Arc;

/// One grinding step of the history table.
#[derive(Clone, Debug, PartialEq)]
pub struct GrindStep {
    /// Label (step number and the curve's name).
    pub label: String,
    /// Estimated a+b and c+d (µm).
    pub estimate_um: Option<(f64, f64)>,
    /// Metrology a, b, c, d (µm) of that step, if measured.
    pub metrology_um: Option<[f64; 4]>,
    /// Quality of the asymptotic fit (%).
    pub quality_pct: f64,
}

/// The test bench's data (held by the store): the measurement, the model at its
/// openings, the fit's job and result, the asymptotic fit, the calibration and the
/// grinding history.
#[derive(Default)]
pub struct BenchState {
    /// The loaded measured curves.
    pub measured: Option<Arc<MeasuredData>>,
    /// Loads so far (the recompute pipeline's input revision follows it).
    measured_revision: u64,
    /// The model at the measured openings, of the current design (from the recompute
    /// worker).
    pub model: Option<CurveSet>,
    /// Why the model could not be computed at the measured openings.
    pub model_error: Option<String>,
    /// Model errors against the measurement.
    pub errors: Vec<CurveError>,
    running: Option<Job<FitResult, crate::analysis::bench::fit::FitError>>,
    /// The design the running fit started from: its result's design.
    running_for: Option<Design>,
    /// The last fit and the design it started from.
    pub fit: Option<(Design, FitResult)>,
    /// Why the last fit failed.
    pub fit_message: Option<String>,
    /// The asymptotic fit of the measured (or computed) pressure gain.
    pub asymptotic: Option<AsymptoticFit>,
    /// Offsets calibrated from a metrology.
    pub calibration: Option<Calibration>,
    /// The measurement the calibration was made on (its `measured_revision`).
    calibrated_on: Option<u64>,
    /// Grinding history.
    pub history: Vec<GrindStep>,
    /// The last grinding campaign simulated (SPEC §16), or why it could not be.
    pub campaign: Option<Result<crate::analysis::bench::campaign::Campaign, String>>,
    /// The campaign being simulated, on a worker.
    campaign_job: Option<
        Job<
            crate::analysis::bench::campaign::Campaign,
            crate::analysis::bench::campaign::CampaignError,
        >,
    >,
}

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

/// What the tab asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum BenchAction {
    /// Pick a measured CSV.
    Load,
    /// Start the fit of these parameters, its ±1σ with this bench accuracy.
    RunFit(Vec<FitParam>, BenchAccuracy),
    /// Cancel the running fit.
    CancelFit,
    /// Put the fitted values in the design.
    ApplyFit,
    /// Calibrate the offsets from this metrology (apparent overlaps a–d, µm).
    Calibrate([f64; 4]),
    /// Record the current step in the history, with its metrology when one was measured
    /// in it.
    AddStep(Option<[f64; 4]>),
    /// Simulate the grinding campaign with these options (SPEC §16).
    Campaign(Box<crate::analysis::bench::campaign::CampaignOptions>),
}

impl BenchState {
    /// True while a fit runs.
    #[must_use]
    pub fn fitting(&self) -> bool {
        self.running.is_some()
    }

    /// Uses a new measurement (model errors follow from the recompute worker).
    pub fn set_measured(&mut self, data: MeasuredData) {
        self.measured = Some(Arc::new(data));
        self.measured_revision += 1;
        self.model = None;
        self.model_error = None;
        self.errors.clear();
        self.fit = None;
        self.asymptotic = None;
    }

    /// Loads so far: the recompute pipeline recomputes the model when it changes.
    #[must_use]
    pub fn measured_revision(&self) -> u64 {
        self.measured_revision
    }

    /// The measurement, shared with the recompute worker.
    #[must_use]
    pub fn measured_shared(&self) -> Option<Arc<MeasuredData>> {
        self.measured.clone()
    }

    /// The recompute worker's model at the measured openings (of the current design).
    pub fn model_arrived(&mut self, result: Result<BenchOutput, crate::analysis::AnalysisError>) {
        match result {
            Ok(b) => {
                self.errors = b.errors;
                self.model = Some(b.model);
                self.model_error = None;
                self.asymptotic = b.asymptotic;
            }
            Err(e) => {
                self.model_error = Some(format!("the model at the measured openings failed: {e}"));
            }
        }
    }

    /// Collects a finished fit, tagged with the design it started from.
    pub fn update(&mut self) {
        if let Some(result) = self.running.as_ref().and_then(Job::poll) {
            self.running = None;
            let started_for = self.running_for.take();
            match result {
                Ok(r) => {
                    self.fit_message = None;
                    self.fit = started_for.map(|d| (d, r));
                }
                Err(e) => self.fit_message = Some(e.to_string()),
            }
        }
    }

    /// Starts the fit of `params` on a worker thread.
    pub fn start_fit(
        &mut self,
        design: &Design,
        params: Vec<FitParam>,
        accuracy: BenchAccuracy,
        wake: Wake,
    ) {
        let Some(measured) = self.measured.clone() else {
            self.fit_message = Some("load a measured CSV first".into());
            return;
        };
        self.running_for = Some(design.clone());
        let design = design.clone();
        let options = LmOptions::default();
        let spawned = Job::spawn("fit", options.max_iterations, wake, move |p| {
            fit(&design, &measured, &params, &options, &accuracy, p)
        });
        match spawned {
            Ok(job) => {
                self.fit_message = None;
                self.running = Some(job);
            }
            Err(e) => self.fit_message = Some(e.to_string()),
        }
    }

    /// Starts the grinding campaign on a worker (SPEC §16); the last one stays shown
    /// until it ends.
    pub fn start_campaign(
        &mut self,
        options: crate::analysis::bench::campaign::CampaignOptions,
        wake: Wake,
    ) {
        let spawned = Job::spawn("grinding campaign", options.valves, wake, move |_| {
            crate::analysis::bench::campaign::grinding_campaign(&options)
        });
        match spawned {
            Ok(job) => self.campaign_job = Some(job),
            Err(e) => self.campaign = Some(Err(e.to_string())),
        }
    }

    /// True while the campaign is simulated.
    #[must_use]
    pub fn simulating(&self) -> bool {
        self.campaign_job.is_some()
    }

    /// Collects a finished campaign.
    pub fn update_campaign(&mut self) {
        if let Some(r) = self.campaign_job.as_ref().and_then(Job::poll) {
            self.campaign_job = None;
            self.campaign = Some(r.map_err(|e| format!("grinding campaign: {e}")));
        }
    }

    /// Cancels the running fit: the previous fit stays, the tab says "cancelled".
    pub fn cancel_fit(&mut self) {
        if let Some(job) = &self.running {
            job.cancel();
        }
    }

    /// Calibrates the offsets from a metrology (apparent overlaps, µm) and the current
    /// asymptotic fit.
    pub fn calibrate(&mut self, metrology_um: [f64; 4]) {
        if let Some(f) = &self.asymptotic {
            self.calibration = Some(Calibration::from_metrology(
                f,
                metrology_um.map(crate::units::um_to_m),
            ));
            self.calibrated_on = Some(self.measured_revision);
        }
    }

    /// The estimate's standard uncertainty per pair (m) with the bench's `accuracy`: the
    /// calibrated method's on a later test, the metrology's on the test calibrated on.
    #[must_use]
    pub fn estimate_sd_m(
        &self,
        accuracy: &crate::analysis::bench::accuracy::BenchAccuracy,
    ) -> Option<(f64, f64)> {
        let f = self.asymptotic?;
        if self.calibrated_on == Some(self.measured_revision) {
            let m = accuracy.metrology_sum_sd_m();
            return Some((m, m));
        }
        let sd = |w: f64| accuracy.estimate_sd_m(w, f.supply_pa, f.return_pa);
        Some((sd(f.width_ab_m()), sd(f.width_cd_m())))
    }

    /// Estimated sums (µm) from the calibration and the current fit.
    #[must_use]
    pub fn estimate_um(&self) -> Option<(f64, f64)> {
        let (c, f) = (self.calibration?, self.asymptotic?);
        let (ab, cd) = c.estimate(&f);
        Some((crate::units::m_to_um(ab), crate::units::m_to_um(cd)))
    }

    /// Adds the current step to the history, with `metrology_um` (the one measured in
    /// this step, if any).
    pub fn add_step(&mut self, metrology_um: Option<[f64; 4]>) {
        let Some(f) = self.asymptotic else { return };
        let name = self
            .measured
            .as_ref()
            .map_or("computed", |m| m.name.as_str());
        self.history.push(GrindStep {
            label: format!("step {}: {name}", self.history.len() + 1),
            estimate_um: self.estimate_um(),
            metrology_um,
            quality_pct: f.quality_pct,
        });
    }
}

impl BenchPanel {
    /// The tab: the store's measurement, model errors, fit and grinding history; the
    /// forms; what it asks for.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        store: &crate::ui::app::Store,
        height: f32,
    ) -> Vec<crate::ui::app::Command> {
        self.ui_bench(ui, &store.bench, store.baseline(), height)
            .map(crate::ui::app::Command::Bench)
            .into_iter()
            .collect()
    }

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
        ui.horizontal_wrapped(|ui| {
            if ui.button("Load measured CSV…").clicked() {
                action = Some(BenchAction::Load);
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
            Grid::new("bench-errors").striped(true).num_columns(4).show(ui, |ui| {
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
            ui.separator();
            ui.heading("Model update (Levenberg-Marquardt)");
            ui.label("first the dead stroke (overlaps, radii), then the slope (C_q); bounds are the SPEC ranges");
            ui.horizontal_wrapped(|ui| {
                for (p, on) in &mut self.selected {
                    ui.checkbox(on, p.key());
                }
            });
            ui.horizontal(|ui| {
                if let Some(job) = &bench.running {
                    if ui.button("Cancel fit").clicked() {
                        action = Some(BenchAction::CancelFit);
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
                    action = Some(BenchAction::RunFit(params, self.accuracy));
                }
                if bench.fit.is_some()
                    && ui
                        .button("Apply to design")
                        .on_hover_text(
                            "One undoable edit; asks first when the design changed since the fit started",
                        )
                        .clicked()
                {
                    action = Some(BenchAction::ApplyFit);
                }
            });
            if let Some((computed_for, _)) = &bench.fit {
                crate::ui::apply::stale_note(ui, computed_for, baseline);
            }
            if let Some(m) = &bench.fit_message {
                ui.label(RichText::new(m).color(ERROR));
            }
            if let Some((_, r)) = &bench.fit {
                ui.label(RichText::new(r.verdict()).strong());
                if let Some(cq) = r.cq_moved() {
                    ui.label(format!("fitted: {cq}"));
                }
                Grid::new("fit-values").striped(true).num_columns(4).show(ui, |ui| {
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
                            .on_hover_text(format!("± 1σ = √(fit² + bench²): fit {:.4}, bench {:.4} {unit}", v.std_error_fit, v.std_error_bench));
                        ui.label(if v.at_bound { RichText::new("at bound").color(WARNING) } else { RichText::new("") });
                        ui.end_row();
                    }
                });
                ui.label(format!("RMS of all residuals: {:.3} % to {:.3} % of full scale", r.rms_pct_fs.0, r.rms_pct_fs.1));
                residual_plot(ui, r, x_max_mm, (height * 0.3).max(140.0));
            }
            let ui = &mut cols[1];
            self.asymptotic_ui(ui, bench, x_max_mm, height, &mut action);
            ui.separator();
            self.campaign_ui(ui, bench, design, height, &mut action);
        });
        action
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

pub(super) fn pct(x_m: f64, x_max_mm: f64) -> f64 {
    100.0 * x_m / (crate::units::mm_to_m(x_max_mm))
}

fn residual_plot(ui: &mut Ui, r: &FitResult, x_max_mm: f64, height: f32) {
    Plot::new("fit-residuals")
        .height(height)
        .x_axis_label("spool opening X [% of x_max]")
        .y_axis_label("residual, model − measured [% FS]")
        .legend(Legend::default().position(Corner::LeftTop))
        .allow_scroll(false)
        .show(ui, |p| {
            for (k, (q, pts)) in r.residuals.iter().enumerate() {
                let pts: Vec<[f64; 2]> = pts.iter().map(|(x, v)| [pct(*x, x_max_mm), *v]).collect();
                p.points(
                    Points::new(format!("{} after the fit", q.label()), pts)
                        .color(color(palette::ramp(k, r.residuals.len())))
                        .radius(2.0),
                );
            }
        });
}
