//! The exploration tab: pre-design, design of experiments, tolerance Monte Carlo, the
//! trapezoid optimiser and the inverse slot design. The tab ([`ExplorePanel`]) holds the
//! forms and returns intents; Run starts the tool on a worker held by the store
//! ([`Exploration`]) with progress and cancel; results export as CSV.

mod allocation_view;
mod doe_view;
mod form;
mod inverse_view;
mod montecarlo_view;

use crate::ui::tools::Tools;
pub use crate::ui::tools::exploration::{AllocateRequest, Exploration, ExploreRequest, RunContext};
pub use crate::ui::tools::inverse::InverseOutput;
pub use crate::ui::tools::montecarlo::{Histogram, ItemView, McView};
use form::levels_text;
pub use form::{ExplorePanel, ResponseChoice};
pub use inverse_view::InversePanel;

use egui::{Grid, RichText, ScrollArea, Ui};

use crate::analysis::explore::doe::{self, Desirability, Factor, Goal, Response};
use crate::analysis::explore::predesign::PreDesign;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::{ERROR, WARNING, color};

pub use crate::ui::tools::exploration::ExploreAction;
pub use crate::ui::tools::explore::{OPTIMIZER_EVALUATIONS, Tool};

/// A finished DOE (the analysis' study).
pub use crate::analysis::explore::doe::DoeStudy as DoeOutput;

/// Why Run refuses the forms' settings.
#[derive(Debug, thiserror::Error)]
pub enum RequestError {
    /// A DOE without a factor or a response.
    #[error("choose at least one factor and one response")]
    NoFactorOrResponse,
    /// A plan too large to run.
    #[error(transparent)]
    Plan(#[from] doe::DoeError),
}

impl ExplorePanel {
    /// The spec limits changed: the DOE goals that follow them are derived again.
    pub fn limits_changed(&mut self, limits: &crate::analysis::SpecLimits) {
        for c in self.responses.iter_mut().filter(|c| c.from_spec) {
            c.goal = doe::default_goal(c.response, limits);
        }
    }

    /// What Run starts: the shown tool with the forms' settings (`limits`: the spec
    /// limits in force, for the inverse design's targets).
    ///
    /// # Errors
    /// A DOE without a factor or a response, or a plan too large to run.
    pub fn request(
        &self,
        limits: &crate::analysis::SpecLimits,
    ) -> Result<ExploreRequest, RequestError> {
        Ok(match self.tool {
            Tool::PreDesign => ExploreRequest::PreDesign {
                trapezoid: self.trapezoid,
                a_mm: self.a_mm,
                q_max_l_min: self.q_max_l_min,
            },
            Tool::Doe => {
                let used: Vec<(Response, Desirability)> = self
                    .responses
                    .iter()
                    .filter(|c| c.used)
                    .map(|c| (c.response, c.goal))
                    .collect();
                if used.is_empty() || self.factors.is_empty() {
                    return Err(RequestError::NoFactorOrResponse);
                }
                doe::run_count(&self.factors, self.plan)?;
                ExploreRequest::Doe {
                    factors: self.factors.clone(),
                    plan: self.plan,
                    used,
                }
            }
            Tool::MonteCarlo => ExploreRequest::MonteCarlo {
                samples: self.samples,
                seed: self.seed,
                tolerances: self.tolerances.tolerances(),
            },
            Tool::Optimizer => ExploreRequest::Optimizer {
                with_bode: self.with_bode,
            },
            Tool::Inverse => ExploreRequest::Inverse(self.inverse.options(limits)),
        })
    }

    /// Takes the factors of imported test results into the DOE form (their levels as
    /// text); the goals of the responses whose names match the model's.
    pub fn imported(&mut self, factors: &[Factor]) {
        self.level_text = factors.iter().map(|f| levels_text(&f.levels)).collect();
        self.factors = factors.to_vec();
    }

    /// The goal of each imported response: the model response's of the same name, else
    /// "keep within the observed range".
    #[must_use]
    pub fn imported_goals(
        &self,
        results: &crate::io::doe_results::DoeResults,
    ) -> Vec<Desirability> {
        results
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
            .collect()
    }

    /// The tab: the shown tool's form, Run / Cancel with its progress, its last result
    /// (the store's) and what it asks for.
    pub fn ui(&mut self, ui: &mut Ui, store: &Store, tools: &Tools, height: f32) -> Vec<Command> {
        let design = &store.design;
        let results = &tools.explore;
        let limits = &store.settings.limits;
        let mut action = None;
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.tool, Tool::PreDesign, "Pre-design");
            ui.selectable_value(&mut self.tool, Tool::Doe, "Design of experiments");
            ui.selectable_value(&mut self.tool, Tool::MonteCarlo, "Tolerance Monte Carlo");
            ui.selectable_value(&mut self.tool, Tool::Optimizer, "Trapezoid optimiser");
            ui.selectable_value(&mut self.tool, Tool::Inverse, "Inverse slot design");
        });
        ui.separator();
        if design.slot.chamber2.is_some() && matches!(self.tool, Tool::PreDesign | Tool::Optimizer)
        {
            ui.label(
                egui::RichText::new(crate::ui::widgets::CHAMBER2_KEPT)
                    .color(crate::ui::widgets::WARNING),
            );
        }
        let progress = results.progress(self.tool);
        match self.tool {
            Tool::PreDesign => self.predesign_controls(ui),
            Tool::Doe => self.doe_controls(ui, design),
            Tool::MonteCarlo => {
                self.mc_controls(ui);
                if let Some(a) = self.allocation_controls(ui, results) {
                    action = Some(a);
                }
            }
            Tool::Inverse => self.inverse.controls_ui(ui, limits),
            Tool::Optimizer => {
                ui.checkbox(
                    &mut self.with_bode,
                    format!(
                        "keep the Bode diagram inside the template in force: {} (slower)",
                        store.template().name
                    ),
                );
            }
        }
        ui.horizontal(|ui| {
            if let Some((done, total, what)) = progress {
                if ui.button("Cancel").clicked() {
                    action = Some(ExploreAction::Cancel(self.tool));
                }
                #[allow(clippy::cast_precision_loss)]
                let fraction = (done as f32 / total.max(1) as f32).min(1.0);
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .text(format!("{done} / {total} {what}"))
                        .desired_width(240.0),
                );
            } else if ui.button("Run").clicked() {
                match self.request(limits) {
                    Ok(r) => {
                        self.refused = None;
                        action = Some(ExploreAction::Run(Box::new(r)));
                    }
                    Err(why) => self.refused = Some(why.to_string()),
                }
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
            if results.has_result(self.tool) && ui.button("Export results as CSV…").clicked() {
                action = Some(ExploreAction::ExportCsv(self.tool));
            }
        });
        if let Some(m) = self.refused.as_ref().or(results.message.as_ref()) {
            ui.label(RichText::new(m).color(WARNING));
        }
        if results.has_result(self.tool)
            && let Some(computed_for) = results.computed_for(self.tool)
        {
            crate::ui::apply::stale_note(ui, computed_for, store.baseline());
        }
        ui.separator();
        let rest = ui.available_height().min(height);
        if let Some(a) = self.results_ui(ui, results, progress, (design, limits), rest) {
            action = Some(a);
        }
        action.map(Command::Explore).into_iter().collect()
    }

    /// The shown tool's last result, drawn in `rest` points of height; what it asks for.
    fn results_ui(
        &mut self,
        ui: &mut Ui,
        results: &Exploration,
        progress: Option<(usize, usize, &'static str)>,
        (design, limits): (&crate::design::Design, &crate::analysis::SpecLimits),
        rest: f32,
    ) -> Option<ExploreAction> {
        let mut action = None;
        match self.tool {
            Tool::PreDesign => {
                if let Some(a) = results
                    .predesign
                    .as_ref()
                    .and_then(|p| predesign_results(ui, p))
                {
                    action = Some(a);
                }
            }
            Tool::Doe => {
                if let Some(a) = results
                    .doe
                    .as_ref()
                    .and_then(|d| self.doe_results(ui, d, design, rest))
                {
                    action = Some(a);
                }
            }
            Tool::MonteCarlo => {
                if let Some(a) = results.allocation.as_ref().and_then(|a| {
                    allocation_view::results_ui(ui, a, self.tolerances_before_apply.is_some())
                }) {
                    action = Some(a);
                }
                if let Some(v) = &results.mc_growing {
                    ui.label(
                        RichText::new(format!(
                            "so far ({} of {} samples; the view grows as they finish)",
                            v.samples,
                            progress.map_or(v.samples, |(_, total, _)| total)
                        ))
                        .color(WARNING),
                    );
                    montecarlo_view::mc_results(ui, v, rest);
                } else if let Some(v) = &results.mc_view {
                    montecarlo_view::mc_results(ui, v, rest);
                }
            }
            Tool::Inverse => {
                if let Some(a) = results.inverse.as_ref().and_then(|o| {
                    inverse_view::results_ui(ui, o, limits, design.stroke.x_max_mm, rest)
                }) {
                    action = Some(a);
                }
            }
            Tool::Optimizer => {
                if let Some(o) = &results.optimum {
                    ui.label(RichText::new(format!(
                        "a = {:.4} mm, S_max = {:.4} mm² (b = {:.4} mm): worst |Δv| {:.2} mm/s, no-load speeds {:.1} / {:.1} mm/s{}; constraints {}",
                        o.a_mm, o.s_max_mm2, o.design.large_base_mm(), o.worst_dv_mm_s, o.speeds_mm_s.0, o.speeds_mm_s.1,
                        o.bode_margins.zip(o.template.as_ref()).map_or(String::new(), |((g, p), t)| format!(", Bode margins {g:.2} dB / {p:.1}° against {t}")),
                        if o.feasible { "met" } else { "NOT met" }
                    )).strong());
                    if ui.button("Apply to design").clicked() {
                        action = Some(ExploreAction::Apply(
                            Tool::Optimizer,
                            Box::new(o.design.clone()),
                        ));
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
}

/// The pre-design's rows and its answer.
fn predesign_results(ui: &mut Ui, p: &PreDesign) -> Option<ExploreAction> {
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
                action = Some(ExploreAction::Apply(Tool::PreDesign, Box::new(d.clone())));
            }
            if let Some((b, row)) = &p.buildable {
                ui.label(
                    RichText::new(format!(
                        "buildable: σ = {} mm (manufacturing rules' step): seized {:.3} L/min, v_ext / v_ret {:.1} / {:.1} mm/s, {}",
                        b.restriction.diameter_mm,
                        crate::units::m3_s_to_l_min(row.seized_m3_s),
                        crate::units::m_s_to_mm_s(row.speed_extension_m_s),
                        crate::units::m_s_to_mm_s(row.speed_retraction_m_s),
                        if row.in_band { "in band" } else { "NOT in band" }
                    ))
                    .color(if row.in_band { color(palette::PASS) } else { WARNING }),
                );
                if ui.button("Apply buildable design").clicked() {
                    action = Some(ExploreAction::Apply(Tool::PreDesign, Box::new(b.clone())));
                }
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
