//! The tolerance allocation in the Monte Carlo tool (SPEC §16): the target, *Allocate
//! tolerances* on a worker with its progress and cancel, the tolerance file, and the
//! answer as the analysis gave it — current against allocated tolerances, the cost–yield
//! curve, *Apply*. Nothing here computes: the table and curve are the result's.

use egui_plot::{HoverPosition, Legend, Plot};

use super::form::ExplorePanel;
use crate::analysis::explore::allocate::{Allocation, Importance};
use crate::analysis::explore::tolerances::COST_ASSUMPTION;
use crate::export::figure::model::Axis;
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, markers, show_recorded};
use crate::ui::tools::exploration::AllocateRequest;
use crate::ui::tools::exploration::ExploreAction;
use crate::ui::widgets::color;
use crate::ui::widgets::{ERROR, WARNING, hover_text};
use crate::units::format_sig;
use egui::{Grid, RichText, Ui};

impl ExplorePanel {
    /// The allocation's row: target, *Allocate tolerances* (or its progress and *Cancel
    /// allocation*), *Save tolerances…*, *Open tolerances…*.
    pub(super) fn allocation_controls(
        &mut self,
        ui: &mut Ui,
        results: &super::Exploration,
    ) -> Option<ExploreAction> {
        let mut action = None;
        ui.horizontal_wrapped(|ui| {
            let l = ui.label("target yield");
            ui.add(
                egui::DragValue::new(&mut self.target_yield_pct)
                    .range(1.0..=99.99)
                    .speed(0.1)
                    .max_decimals(2)
                    .suffix(" %"),
            )
            .labelled_by(l.id)
            .on_hover_text("the share of valves that pass every item of the sheet in force");
            let l = ui.label("importance widening");
            ui.add(
                egui::DragValue::new(&mut self.importance_widening)
                    .range(1.0..=Importance::MAX_WIDENING)
                    .speed(0.05)
                    .max_decimals(2)
                    .prefix("× "),
            )
            .labelled_by(l.id)
            .on_hover_text(
                "importance sampling near the failure boundary: half the samples drawn from \
                 tolerances this many times wider, each weighted by its likelihood ratio; \
                 × 1 is the plain Monte Carlo. The answer gives the effective sample size.",
            );
            if let Some((done, total)) = results.allocation_progress() {
                if ui.button("Cancel allocation").clicked() {
                    action = Some(ExploreAction::CancelAllocation);
                }
                #[allow(clippy::cast_precision_loss)]
                let fraction = (done as f32 / total.max(1) as f32).min(1.0);
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .text(format!("{done} / about {total} sheets"))
                        .desired_width(240.0),
                );
            } else if ui
                .button("Allocate tolerances")
                .on_hover_text(
                    "the cheapest manufacturing tolerances (cost A + B/t each) whose yield \
                     reaches the target, with the samples and seed above",
                )
                .clicked()
            {
                action = Some(ExploreAction::Allocate(Box::new(AllocateRequest {
                    samples: self.samples,
                    seed: self.seed,
                    set: self.tolerances.clone(),
                    target_yield_pct: self.target_yield_pct,
                    importance: Importance::widened(self.importance_widening),
                })));
            }
            if ui.button("Save tolerances…").clicked() {
                action = Some(ExploreAction::SaveTolerances);
            }
            if ui.button("Open tolerances…").clicked() {
                action = Some(ExploreAction::OpenTolerances);
            }
        });
        action
    }
}

/// The allocation's answer: its verdict, the table, the curve, *Apply allocated
/// tolerances* (when feasible) and *Undo apply* (when an apply can be undone).
pub(super) fn results_ui(ui: &mut Ui, a: &Allocation, can_undo: bool) -> Option<ExploreAction> {
    let mut action = None;
    let recheck = format!(
        "re-checked on an independent seed: {:.2} % (95 % lower bound {:.2} %, {} samples); {:.2} % on the {} samples searched on (internal target {:.2} %, {} round(s))",
        a.yield_pct,
        a.yield_lower_pct,
        a.recheck_samples,
        a.crn_yield_pct,
        a.samples,
        a.internal_target_pct,
        a.rounds
    );
    let verdict = if a.met {
        RichText::new(format!(
            "allocation for {} %: met. Cost {:.2} against {:.2} now (yield {:.2} %)",
            a.target_yield_pct, a.cost, a.baseline_cost, a.baseline_yield_pct
        ))
        .color(color(palette::PASS))
    } else if a.feasible {
        RichText::new(format!(
            "allocation for {} %: NOT MET on an independent seed (reachable on its own samples). Cost {:.2} against {:.2} now",
            a.target_yield_pct, a.cost, a.baseline_cost
        ))
        .color(WARNING)
    } else {
        RichText::new(format!(
            "allocation for {} %: NOT MET, not feasible; the tightest tolerances give {:.2} % on an independent seed ({:.2} % on the common random numbers)",
            a.target_yield_pct, a.yield_pct, a.crn_yield_pct
        ))
        .color(ERROR)
    };
    ui.label(verdict.strong());
    ui.label(recheck);
    if let Some(r) = &a.reason {
        ui.label(RichText::new(r).color(WARNING));
    }
    ui.label(a.sampling_text());
    ui.label(RichText::new(COST_ASSUMPTION).weak());
    {
        {
            Grid::new("allocation")
                .striped(true)
                .num_columns(6)
                .show(ui, |ui| {
                    for h in [
                        "tolerance",
                        "t now",
                        "t allocated",
                        "cost now",
                        "cost allocated",
                        "drives",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for t in &a.table {
                        ui.label(&t.key);
                        ui.label(format_sig(t.t_baseline, 3));
                        let opened = t.t > t.t_baseline;
                        ui.label(RichText::new(format_sig(t.t, 3)).color(if opened {
                            color(palette::PASS)
                        } else {
                            WARNING
                        }))
                        .on_hover_text(if opened {
                            "opened (cheaper)"
                        } else {
                            "closed"
                        });
                        ui.label(format!("{:.2}", t.cost_baseline));
                        ui.label(format!("{:.2}", t.cost));
                        ui.label(t.drives.as_deref().unwrap_or("—"));
                        ui.end_row();
                    }
                });
            if !a.binding_items.is_empty() {
                ui.label(format!("binding items: {}", a.binding_items.join(", ")));
            }
            ui.horizontal(|ui| {
                if a.feasible
                    && ui
                        .button("Apply allocated tolerances")
                        .on_hover_text(apply_hover(a.met))
                        .clicked()
                {
                    action = Some(ExploreAction::ApplyTolerances(Box::new(a.set.clone())));
                }
                if can_undo && ui.button("Undo apply").clicked() {
                    action = Some(ExploreAction::UndoTolerances);
                }
            });
        }
        curve_plot(ui, a);
    }
    ui.separator();
    action
}

/// What *Apply allocated tolerances* says on hover: a not-met answer is below the target.
fn apply_hover(met: bool) -> &'static str {
    if met {
        "the Monte Carlo's tolerances become these (Undo apply restores)"
    } else {
        "NOT MET on an independent seed: these are the best found, below the target (see \
         the re-check above); the Monte Carlo's tolerances become these (Undo apply restores)"
    }
}

/// The cost–yield curve's colour of a point met on an independent seed, or not.
fn verdict_color(met: bool) -> [u8; 3] {
    if met { palette::PASS } else { palette::LEAKAGE }
}

/// Cost against target yield (90, 95, 99, 99.9 %), the feasible targets joined.
fn curve_plot(ui: &mut Ui, a: &Allocation) {
    let feasible: Vec<[f64; 2]> = a
        .curve
        .iter()
        .filter(|p| p.feasible)
        .map(|p| [p.target_yield_pct, p.cost])
        .collect();
    let points_where = |keep: fn(&crate::analysis::explore::allocate::CurvePoint) -> bool| {
        a.curve
            .iter()
            .filter(|p| keep(p))
            .map(|p| [p.target_yield_pct, p.cost])
            .collect::<Vec<[f64; 2]>>()
    };
    let met = points_where(|p| p.met);
    let not_met = points_where(|p| p.feasible && !p.met);
    let plot = Plot::new("cost-yield")
        .height(170.0)
        .width(ui.available_width().min(640.0))
        .x_axis_label("target yield [%]")
        .y_axis_label("cost [cost units]")
        .legend(Legend::default())
        .label_formatter(|pos: &HoverPosition<'_>| {
            Some(hover_text(pos, |p| {
                format!("yield {:.2} %\ncost {:.2}", p.x, p.y)
            }))
        });
    let recorder = Recorder::new(
        "Tolerance allocation: cost against the target yield",
        Axis::linear("target yield [%]"),
        Axis::linear("cost [cost units]"),
    );
    show_recorded(ui, plot, recorder, "cost–yield", |p, rec| {
        if !feasible.is_empty() {
            rec.add(
                p,
                line_of_width("cost–yield curve", palette::SPEED, feasible.clone(), 1.5),
            );
        }
        if !met.is_empty() {
            rec.add(
                p,
                markers(
                    "met on an independent seed",
                    verdict_color(true),
                    met.clone(),
                    3.0,
                    true,
                ),
            );
        }
        if !not_met.is_empty() {
            rec.add(
                p,
                markers(
                    "reachable, not met on an independent seed",
                    verdict_color(false),
                    not_met.clone(),
                    3.0,
                    true,
                ),
            );
        }
        let infeasible: Vec<[f64; 2]> = a
            .curve
            .iter()
            .filter(|p| !p.feasible)
            .map(|p| [p.target_yield_pct, p.cost])
            .collect();
        if a.feasible {
            rec.add(
                p,
                markers(
                    format!(
                        "this allocation ({} %, {})",
                        a.target_yield_pct,
                        if a.met { "met" } else { "not met" }
                    ),
                    verdict_color(a.met),
                    vec![[a.target_yield_pct, a.cost]],
                    4.0,
                    true,
                ),
            );
        }
        if !infeasible.is_empty() {
            rec.add(
                p,
                markers(
                    "not reachable (tightest tolerances' cost)",
                    palette::FAIL,
                    infeasible,
                    3.0,
                    true,
                ),
            );
        }
    });
}
