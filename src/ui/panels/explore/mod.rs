//! The exploration tab: pre-design, design of experiments, tolerance Monte Carlo and the
//! trapezoid optimiser, each on a worker thread with progress and cancel, results as CSV.

mod doe_view;
mod inverse_view;
mod montecarlo_view;

pub use inverse_view::{InverseOutput, InverseState};
pub use montecarlo_view::{Histogram, ItemView, McView};

use crate::export::markdown::{doe_markdown, mc_markdown, predesign_markdown};
use std::sync::Arc;

use egui::{Grid, RichText, ScrollArea, Ui};
use egui_plot::{Bar, BarChart, Corner, Heatmap, Legend, Line, Plot, PlotPoint, Points};

use crate::analysis::SpeedReference;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::explore::doe::{self, Desirability, Factor, Goal, Plan, Response};
use crate::analysis::explore::montecarlo::{self, Dist, McOptions, McResult, Tolerance};
use crate::analysis::explore::predesign::{self, PreDesign, Targets, TrapezoidOptimum};
use crate::design::{Design, Param};
use crate::palette;
use crate::ui::widgets::{ERROR, WARNING, color};
use crate::ui::worker::{Job, Wake};

/// Most model evaluations of the trapezoid optimiser.
pub const OPTIMIZER_EVALUATIONS: usize = 300;

/// Which tool is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Pre-design.
    #[default]
    PreDesign,
    /// Design of experiments.
    Doe,
    /// Tolerance Monte Carlo.
    MonteCarlo,
    /// Trapezoid optimiser.
    Optimizer,
    /// Inverse slot design (SPEC §14).
    Inverse,
}

/// A finished DOE (the analysis' study).
pub use crate::analysis::explore::doe::DoeStudy as DoeOutput;

/// What the tab asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum ExploreAction {
    /// Start the selected tool.
    Run,
    /// Cancel it.
    Cancel,
    /// Make this the design (one undoable edit).
    Apply(Box<Design>),
    /// Export the last result of the selected tool as CSV.
    ExportCsv,
    /// Import real test results for the DOE (CSV).
    ImportDoeResults,
}

/// State of the exploration tab.
pub struct ExploreState {
    /// Shown tool.
    pub tool: Tool,
    /// Pre-design: trapezoid (with `a_mm`) instead of a rectangle.
    pub trapezoid: bool,
    /// Pre-design: small base of the trapezoid (mm).
    pub a_mm: f64,
    /// Pre-design: seized consumption target (L/min).
    pub q_max_l_min: f64,
    /// DOE factors.
    pub factors: Vec<Factor>,
    /// Level text being edited per factor.
    pub level_text: Vec<String>,
    /// DOE plan.
    pub plan: Plan,
    /// DOE responses with their goals (None: not used).
    pub responses: Vec<ResponseChoice>,
    /// Monte Carlo samples.
    pub samples: usize,
    /// Monte Carlo seed.
    pub seed: u64,
    /// Tolerances.
    pub tolerances: Vec<Tolerance>,
    /// Optimiser: keep the Bode diagram inside the template.
    pub with_bode: bool,
    /// Factor shown on the desirability curve.
    pub curve_factor: usize,
    /// Running jobs.
    pub predesign_job: Option<Job<PreDesign, predesign::PreDesignError>>,
    /// DOE job.
    pub doe_job: Option<Job<DoeOutput, doe::DoeError>>,
    /// Monte Carlo job: the result and its view, built on the worker.
    pub mc_job: Option<Job<(McResult, McView)>>,
    /// Optimiser job.
    pub opt_job: Option<Job<TrapezoidOptimum, predesign::OptimizeError>>,
    /// Results.
    pub predesign: Option<PreDesign>,
    /// DOE result.
    pub doe: Option<DoeOutput>,
    /// Monte Carlo result.
    pub mc: Option<McResult>,
    /// What the Monte Carlo view draws, built once with the result.
    pub mc_view: Option<McView>,
    /// Optimiser result.
    pub optimum: Option<TrapezoidOptimum>,
    /// Inverse slot design.
    pub inverse: InverseState,
    /// Last error or cancellation.
    pub message: Option<String>,
}

/// A response of the DOE, whether it is used, and its desirability goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResponseChoice {
    /// The response.
    pub response: Response,
    /// Used in the DOE.
    pub used: bool,
    /// Its goal.
    pub goal: Desirability,
    /// The goal is the spec limits' default and follows them (false once edited).
    pub from_spec: bool,
}

impl Default for ExploreState {
    fn default() -> Self {
        let factors = vec![
            Factor {
                param: Param::SmallBaseMm,
                levels: vec![0.6, 0.8, 1.0],
                discrete: false,
            },
            Factor {
                param: Param::DiameterMm,
                levels: vec![1.1, 1.15, 1.2],
                discrete: false,
            },
        ];
        let level_text = factors.iter().map(|f| levels_text(&f.levels)).collect();
        Self {
            tool: Tool::PreDesign,
            trapezoid: false,
            a_mm: 0.8,
            q_max_l_min: 4.0,
            factors,
            level_text,
            plan: Plan::FullFactorial,
            responses: Response::ALL
                .iter()
                .map(|r| ResponseChoice {
                    response: *r,
                    used: matches!(
                        r,
                        Response::NoLoadSpeedExtension
                            | Response::NoLoadSpeedRetraction
                            | Response::WorstDv
                            | Response::DeadStroke
                    ),
                    goal: doe::default_goal(*r, &crate::analysis::SpecLimits::default()),
                    from_spec: true,
                })
                .collect(),
            samples: 1000,
            seed: 1,
            tolerances: montecarlo::default_tolerances(),
            with_bode: false,
            curve_factor: 0,
            predesign_job: None,
            doe_job: None,
            mc_job: None,
            opt_job: None,
            predesign: None,
            doe: None,
            mc: None,
            mc_view: None,
            optimum: None,
            inverse: InverseState::default(),
            message: None,
        }
    }
}

fn levels_text(levels: &[f64]) -> String {
    levels
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

impl ExploreState {
    /// The spec limits changed: the DOE goals that follow them are derived again.
    pub fn limits_changed(&mut self, limits: &crate::analysis::SpecLimits) {
        for c in self.responses.iter_mut().filter(|c| c.from_spec) {
            c.goal = doe::default_goal(c.response, limits);
        }
        self.inverse.limits = limits.clone();
    }

    /// True while any tool runs.
    #[must_use]
    pub fn running(&self) -> bool {
        self.predesign_job.is_some()
            || self.doe_job.is_some()
            || self.mc_job.is_some()
            || self.opt_job.is_some()
            || self.inverse.job.is_some()
    }

    /// Collects finished jobs; returns a one-line summary of each for the session log.
    pub fn update(&mut self) -> Vec<(&'static str, String)> {
        let mut done = Vec::new();
        macro_rules! collect {
            ($job:ident, $slot:ident, $name:literal, $summary:expr) => {
                if let Some(r) = self.$job.as_ref().and_then(Job::poll) {
                    self.$job = None;
                    match r {
                        Ok(v) => {
                            let f: &dyn Fn(&_) -> String = &$summary;
                            done.push(($name, f(&v)));
                            self.$slot = Some(v);
                            self.message = None;
                        }
                        Err(e) => self.message = Some(e.to_string()),
                    }
                }
            };
        }
        collect!(predesign_job, predesign, "predesign", |p: &PreDesign| {
            predesign_markdown(p)
        });
        collect!(doe_job, doe, "doe", |d: &DoeOutput| doe_markdown(d));
        if let Some(r) = self.mc_job.as_ref().and_then(Job::poll) {
            self.mc_job = None;
            match r {
                Ok((m, view)) => {
                    done.push(("montecarlo", mc_markdown(&m)));
                    self.mc = Some(m);
                    self.mc_view = Some(view);
                    self.message = None;
                }
                Err(e) => self.message = Some(e.to_string()),
            }
        }
        collect!(
            opt_job,
            optimum,
            "trapezoid_optimizer",
            |o: &TrapezoidOptimum| format!(
                "optimum a = {:.4} mm, S_max = {:.4} mm², worst |Δv| {:.2} mm/s, feasible {}{}",
                o.a_mm,
                o.s_max_mm2,
                o.worst_dv_mm_s,
                o.feasible,
                crate::analysis::explore::solve_failures_note(o.solve_failures)
            )
        );
        if let Some(summary) = self.inverse.poll(&mut self.message) {
            done.push(("inverse_slot", summary));
        }
        done
    }

    /// Starts the selected tool; the optimiser's Bode constraint and the Monte Carlo use
    /// `template`, the template in force in the Bode tab; the Monte Carlo also the Bode
    /// tab's transferometer (`closed_loop`, run with the quasi-static model) and the
    /// Redundancy tab's seized position `seized_at_m`.
    pub fn start(
        &mut self,
        design: &Design,
        reference: &Arc<SpeedReference>,
        template: &Template,
        closed_loop: &crate::analysis::dynamics::closed_loop::ClosedLoopOptions,
        seized_at_m: Option<f64>,
        wake: Wake,
    ) {
        let d = design.clone();
        let r = reference.clone();
        let started = match self.tool {
            Tool::PreDesign => {
                let targets = Targets {
                    q_max_m3_s: crate::units::l_min_to_m3_s(self.q_max_l_min),
                    ..Targets::default()
                };
                let (trap, a) = (self.trapezoid, self.a_mm);
                Job::spawn("predesign", 2, wake, move |p| {
                    if trap {
                        predesign::trapezoid(&d, &targets, a, 2000, p)
                    } else {
                        predesign::rectangular(&d, &targets, d.slot.small_base_mm, 300, p)
                    }
                })
                .map(|j| self.predesign_job = Some(j))
            }
            Tool::Doe => {
                let factors = self.factors.clone();
                let used: Vec<(Response, Desirability)> = self
                    .responses
                    .iter()
                    .filter(|c| c.used)
                    .map(|c| (c.response, c.goal))
                    .collect();
                if used.is_empty() || factors.is_empty() {
                    self.message = Some("choose at least one factor and one response".into());
                    return;
                }
                let plan = self.plan;
                if let Err(e) = doe::run_count(&factors, plan) {
                    self.message = Some(e.to_string());
                    return;
                }
                let total = doe::run_count(&factors, plan).unwrap_or(0);
                Job::spawn("doe", total, wake, move |p| {
                    let responses: Vec<Response> = used.iter().map(|(r, _)| *r).collect();
                    let goals: Vec<Desirability> = used.iter().map(|(_, g)| *g).collect();
                    doe::virtual_study(&d, factors, plan, &responses, goals, &r, &p.cancel, &p.done)
                })
                .map(|j| self.doe_job = Some(j))
            }
            Tool::MonteCarlo => {
                // Every item of the sheet, against the user's limits and template.
                let options = McOptions {
                    samples: self.samples,
                    seed: self.seed,
                    tolerances: self.tolerances.clone(),
                    limits: self.inverse.limits.clone(),
                    closed_loop: Some(montecarlo::McClosedLoop {
                        options: closed_loop.clone(),
                        template: template.clone(),
                    }),
                    redundancy: true,
                    seized_at_m,
                    ..McOptions::default()
                };
                Job::spawn("montecarlo", self.samples, wake, move |p| {
                    montecarlo::monte_carlo(&d, &r, &options, &p.cancel, &p.done).map(|m| {
                        let view = McView::new(&m);
                        (m, view)
                    })
                })
                .map(|j| self.mc_job = Some(j))
            }
            Tool::Optimizer => {
                let template = self.with_bode.then(|| template.clone());
                // The spec limits' speed band (the user's).
                let l = &self.inverse.limits;
                let band = (
                    crate::units::mm_s_to_m_s(l.no_load_speed_min_mm_s),
                    crate::units::mm_s_to_m_s(l.no_load_speed_max_mm_s),
                );
                Job::spawn("optimiser", OPTIMIZER_EVALUATIONS, wake, move |p| {
                    predesign::optimize_trapezoid(
                        &d,
                        &r,
                        band,
                        template.as_ref(),
                        OPTIMIZER_EVALUATIONS,
                        p,
                    )
                })
                .map(|j| self.opt_job = Some(j))
            }
            Tool::Inverse => self.inverse.start(&d, r, wake),
        };
        match started {
            Ok(()) => self.message = None,
            Err(e) => self.message = Some(e),
        }
    }

    /// Uses real test results (typed or imported) for the DOE: surfaces, desirability
    /// (the model responses' goals where the column names match, else "keep within the
    /// observed range") and the optimum.
    pub fn import_doe_results(&mut self, results: crate::io::doe_results::DoeResults, name: &str) {
        let factors = doe::factors_from_runs(&results.factor_keys, &results.runs);
        let goals: Vec<Desirability> = results
            .response_keys
            .iter()
            .enumerate()
            .map(|(k, key)| {
                let matched = self
                    .responses
                    .iter()
                    .find(|c| c.response.key() == key)
                    .map(|c| c.goal);
                matched.unwrap_or_else(|| {
                    let column = results.y.iter().map(|row| row[k]).filter(|v| v.is_finite());
                    let (lo, hi) = column.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                    Desirability {
                        goal: Goal::Range {
                            lower: lo,
                            upper: hi,
                        },
                        shape: 1.0,
                        importance: 1.0,
                    }
                })
            })
            .collect();
        self.level_text = factors.iter().map(|f| levels_text(&f.levels)).collect();
        self.factors.clone_from(&factors);
        let source = format!("real tests from {name} ({} runs)", results.runs.len());
        let labels = results.response_keys.clone();
        self.doe = Some(DoeOutput::new(
            factors,
            (results.response_keys, labels),
            source,
            results.runs,
            results.y,
            goals,
        ));
        self.message = None;
    }

    /// Cancels the shown tool's job: it stops at its next step, then the tab says
    /// "cancelled" and keeps the previous result.
    pub fn cancel(&mut self) {
        match self.tool {
            Tool::PreDesign => self.predesign_job.as_ref().map(Job::cancel),
            Tool::Doe => self.doe_job.as_ref().map(Job::cancel),
            Tool::MonteCarlo => self.mc_job.as_ref().map(Job::cancel),
            Tool::Optimizer => self.opt_job.as_ref().map(Job::cancel),
            Tool::Inverse => self.inverse.job.as_ref().map(Job::cancel),
        };
        self.message = Some("cancelling…".into());
    }

    /// The shown tool's job progress: (done, total, what a step is), while it runs.
    #[must_use]
    pub fn progress(&self) -> Option<(usize, usize, &'static str)> {
        match self.tool {
            Tool::PreDesign => self.predesign_job.as_ref().map(|j| (j.progress(), "steps")),
            Tool::Doe => self.doe_job.as_ref().map(|j| (j.progress(), "runs")),
            Tool::MonteCarlo => self.mc_job.as_ref().map(|j| (j.progress(), "samples")),
            Tool::Optimizer => self.opt_job.as_ref().map(|j| (j.progress(), "evaluations")),
            Tool::Inverse => self
                .inverse
                .job
                .as_ref()
                .map(|j| (j.progress(), "model evaluations")),
        }
        .map(|((done, total), what)| (done, total, what))
    }

    /// True when the selected tool has a result to export (without building its CSV).
    #[must_use]
    pub fn has_result(&self) -> bool {
        match self.tool {
            Tool::PreDesign => self.predesign.is_some(),
            Tool::Doe => self.doe.is_some(),
            Tool::MonteCarlo => self.mc.is_some(),
            Tool::Optimizer => self.optimum.is_some(),
            Tool::Inverse => self.inverse.output.is_some(),
        }
    }

    /// CSV of the selected tool's last result.
    #[must_use]
    pub fn csv(&self) -> Option<String> {
        use crate::export::csv;
        match self.tool {
            Tool::PreDesign => self.predesign.as_ref().map(csv::predesign_to_csv),
            Tool::Doe => self.doe.as_ref().map(|d| csv::doe_to_csv(&d.factors, &d.response_keys, &d.runs, &d.y)),
            Tool::MonteCarlo => self.mc.as_ref().map(csv::montecarlo_to_csv),
            Tool::Optimizer => self.optimum.as_ref().map(|o| {
                format!(
                    "a_mm,s_max_mm2,worst_dv_mm_s,speed_ext_mm_s,speed_ret_mm_s,feasible\n{},{},{},{},{},{}\n",
                    o.a_mm, o.s_max_mm2, o.worst_dv_mm_s, o.speeds_mm_s.0, o.speeds_mm_s.1, o.feasible
                )
            }),
            Tool::Inverse => self
                .inverse
                .output
                .as_ref()
                .map(|o| crate::export::inverse::to_csv(&o.result)),
        }
    }

    /// The tab.
    /// `template_name`: the Bode template in force, for the optimiser's constraint.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        design: &Design,
        template_name: &str,
        height: f32,
    ) -> Option<ExploreAction> {
        let mut action = None;
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.tool, Tool::PreDesign, "Pre-design");
            ui.selectable_value(&mut self.tool, Tool::Doe, "Design of experiments");
            ui.selectable_value(&mut self.tool, Tool::MonteCarlo, "Tolerance Monte Carlo");
            ui.selectable_value(&mut self.tool, Tool::Optimizer, "Trapezoid optimiser");
            ui.selectable_value(&mut self.tool, Tool::Inverse, "Inverse slot design");
        });
        ui.separator();
        let progress = self.progress();
        match self.tool {
            Tool::PreDesign => self.predesign_controls(ui),
            Tool::Doe => self.doe_controls(ui, design),
            Tool::MonteCarlo => self.mc_controls(ui),
            Tool::Inverse => self.inverse.controls_ui(ui),
            Tool::Optimizer => {
                ui.checkbox(
                    &mut self.with_bode,
                    format!(
                        "keep the Bode diagram inside the template in force: {template_name} (slower)"
                    ),
                );
            }
        }
        ui.horizontal(|ui| {
            if let Some((done, total, what)) = progress {
                if ui.button("Cancel").clicked() {
                    action = Some(ExploreAction::Cancel);
                }
                #[allow(clippy::cast_precision_loss)]
                let fraction = (done as f32 / total.max(1) as f32).min(1.0);
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .text(format!("{done} / {total} {what}"))
                        .desired_width(240.0),
                );
            } else if ui.button("Run").clicked() {
                action = Some(ExploreAction::Run);
            }
            if self.tool == Tool::Doe
                && ui
                    .button("Import real test results (CSV)…")
                    .on_hover_text(
                        "columns: design keys (factors) and any responses, one row per test",
                    )
                    .clicked()
            {
                action = Some(ExploreAction::ImportDoeResults);
            }
            if self.has_result() && ui.button("Export results as CSV…").clicked() {
                action = Some(ExploreAction::ExportCsv);
            }
        });
        if let Some(m) = &self.message {
            ui.label(RichText::new(m).color(WARNING));
        }
        ui.separator();
        let rest = ui.available_height().min(height);
        match self.tool {
            Tool::PreDesign => {
                if let Some(a) = self.predesign_results(ui) {
                    action = Some(a);
                }
            }
            Tool::Doe => {
                if let Some(a) = self.doe_results(ui, design, rest) {
                    action = Some(a);
                }
            }
            Tool::MonteCarlo => self.mc_results(ui, rest),
            Tool::Inverse => {
                if let Some(a) = self.inverse.results_ui(ui, design.stroke.x_max_mm, rest) {
                    action = Some(a);
                }
            }
            Tool::Optimizer => {
                if let Some(o) = &self.optimum {
                    ui.label(RichText::new(format!(
                        "a = {:.4} mm, S_max = {:.4} mm² (b = {:.4} mm): worst |Δv| {:.2} mm/s, no-load speeds {:.1} / {:.1} mm/s{}; constraints {}",
                        o.a_mm, o.s_max_mm2, o.design.large_base_mm(), o.worst_dv_mm_s, o.speeds_mm_s.0, o.speeds_mm_s.1,
                        o.bode_margins.zip(o.template.as_ref()).map_or(String::new(), |((g, p), t)| format!(", Bode margins {g:.2} dB / {p:.1}° against {t}")),
                        if o.feasible { "met" } else { "NOT met" }
                    )).strong());
                    if ui.button("Apply to design").clicked() {
                        action = Some(ExploreAction::Apply(Box::new(o.design.clone())));
                    }
                }
            }
        }
        action
    }

    fn predesign_controls(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.radio_value(
                &mut self.trapezoid,
                false,
                "rectangular slot: step the width from the design's",
            );
            ui.radio_value(&mut self.trapezoid, true, "trapezoid: given a, step S_max");
            if self.trapezoid {
                let l = ui.label("small base a");
                ui.add(
                    egui::DragValue::new(&mut self.a_mm)
                        .range(0.1..=3.0)
                        .speed(0.01)
                        .suffix(" mm"),
                )
                .labelled_by(l.id);
            }
            let l = ui.label("seized consumption target");
            ui.add(
                egui::DragValue::new(&mut self.q_max_l_min)
                    .range(0.5..=20.0)
                    .speed(0.05)
                    .suffix(" L/min"),
            )
            .labelled_by(l.id);
        });
        ui.label("speeds must reach the band centre ±10 % (99…121 mm/s for 90…130); σ solved so that the seized-spool consumption equals the target");
    }

    fn predesign_results(&self, ui: &mut Ui) -> Option<ExploreAction> {
        let p = self.predesign.as_ref()?;
        let mut action = None;
        match &p.design {
            Some(d) => {
                ui.label(
                    RichText::new(format!(
                        "result: a = {:.2} mm, S_max = {:.3} mm², σ = {:.3} mm",
                        d.slot.small_base_mm,
                        d.full_open_area_mm2(),
                        d.restriction.diameter_mm
                    ))
                    .color(color(palette::PASS))
                    .strong(),
                );
                if ui.button("Apply to design").clicked() {
                    action = Some(ExploreAction::Apply(Box::new(d.clone())));
                }
            }
            None => {
                let why = p
                    .stop
                    .as_ref()
                    .map_or_else(String::new, |w| format!(": {w}"));
                ui.label(
                    RichText::new(format!("no step put both speeds in the band{why}")).color(ERROR),
                );
            }
        }
        ScrollArea::vertical()
            .id_salt("predesign-rows")
            .max_height(420.0)
            .show(ui, |ui| {
                Grid::new("predesign")
                    .striped(true)
                    .num_columns(6)
                    .show(ui, |ui| {
                        for h in [
                            "width a [mm]",
                            "S_max [mm²]",
                            "σ [mm]",
                            "seized [L/min]",
                            "v_ext / v_ret [mm/s]",
                            "",
                        ] {
                            ui.strong(h);
                        }
                        ui.end_row();
                        for r in &p.rows {
                            ui.label(format!("{:.2}", r.width_mm));
                            ui.label(format!("{:.3}", r.full_open_area_mm2));
                            ui.label(r.sigma_mm.map_or("none".into(), |v| format!("{v:.3}")));
                            ui.label(format!("{:.3}", crate::units::m3_s_to_l_min(r.seized_m3_s)));
                            ui.label(format!(
                                "{:.1} / {:.1}",
                                crate::units::m_s_to_mm_s(r.speed_extension_m_s),
                                crate::units::m_s_to_mm_s(r.speed_retraction_m_s)
                            ));
                            ui.label(if r.in_band {
                                RichText::new("in band").color(color(palette::PASS))
                            } else {
                                RichText::new("")
                            });
                            ui.end_row();
                        }
                    });
            });
        action
    }
}

/// A plain labelled number (goal limits, distribution parameters).
pub(super) fn field(ui: &mut Ui, name: &str, v: &mut f64) {
    let l = ui.label(name);
    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(4))
        .labelled_by(l.id);
}
