//! The design-of-experiments view: factors and levels, plan, responses with their goals,
//! and the results (surfaces, optimum, desirability curve and contour).

use super::form::{ExplorePanel, field, levels_text};
use crate::analysis::explore::doe::{
    self, Desirability, DoeStudy as DoeOutput, Factor, Goal, Optimum, Plan,
};
use crate::design::{Design, Param};
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, markers, show_recorded};
use crate::ui::tools::exploration::ExploreAction;
use crate::ui::tools::explore::Tool;
use crate::ui::widgets::ERROR;
use egui::{Grid, RichText, Ui};
use egui_plot::{Corner, Heatmap, Legend, Plot, PlotPoint};

impl ExplorePanel {
    pub(super) fn doe_controls(&mut self, ui: &mut Ui, design: &Design) {
        let params: Vec<Param> = Param::ALL
            .into_iter()
            .filter(|&p| design.gives(p))
            .collect();
        let mut remove = None;
        for (i, f) in self.factors.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                egui::ComboBox::new(("factor", i), format!("factor {}", i + 1))
                    .selected_text(f.param.key())
                    .width(220.0)
                    .show_ui(ui, |ui| {
                        for &p in &params {
                            ui.selectable_value(&mut f.param, p, p.key());
                        }
                    });
                let l = ui.label("levels");
                let text = &mut self.level_text[i];
                if ui
                    .add(egui::TextEdit::singleline(text).desired_width(180.0))
                    .labelled_by(l.id)
                    .changed()
                {
                    let parsed: Option<Vec<f64>> = text
                        .split(',')
                        .map(|v| v.trim().parse::<f64>().ok())
                        .collect();
                    if let Some(levels) =
                        parsed.filter(|v| v.len() >= 2 && v.windows(2).all(|w| w[1] > w[0]))
                    {
                        f.levels = levels;
                    }
                }
                ui.checkbox(&mut f.discrete, "discrete");
                if ui
                    .small_button("x")
                    .on_hover_text("remove this factor")
                    .clicked()
                {
                    remove = Some(i);
                }
            });
        }
        if let Some(i) = remove {
            self.factors.remove(i);
            self.level_text.remove(i);
        }
        ui.horizontal(|ui| {
            if ui.button("Add factor").clicked() {
                let f = Factor {
                    param: Param::ClearanceUm,
                    levels: vec![4.0, 6.0, 8.0],
                    discrete: false,
                };
                self.level_text.push(levels_text(&f.levels));
                self.factors.push(f);
            }
            ui.radio_value(&mut self.plan, Plan::FullFactorial, "full factorial");
            ui.radio_value(&mut self.plan, Plan::HalfFraction, "half fraction 2^(k-1)");
            ui.radio_value(&mut self.plan, Plan::CentralComposite, "central composite");
            match doe::run_count(&self.factors, self.plan) {
                Ok(n) => ui.label(format!("{n} runs")),
                Err(e) => ui.label(RichText::new(e.to_string()).color(ERROR)),
            };
        });
        for c in &mut self.responses {
            ui.horizontal(|ui| {
                ui.checkbox(&mut c.used, c.response.label());
                if c.used && goal_ui(ui, &mut c.goal) {
                    // An edited goal is the user's: it no longer follows the spec limits.
                    c.from_spec = false;
                }
            });
        }
    }

    /// The study's results: the optimum (and Apply), the surfaces, the desirability
    /// curve along the factor chosen and the contour over the first two factors; what
    /// it asks for.
    pub(super) fn doe_results(
        &mut self,
        ui: &mut Ui,
        d: &DoeOutput,
        design: &Design,
        height: f32,
    ) -> Option<ExploreAction> {
        let optimum = d.optimum.as_ref()?;
        let mut action = None;
        optimum_ui(ui, d, optimum);
        if ui.button("Apply optimum to design").clicked() {
            let optimum = doe::run_design(design, &d.factors, &optimum.values);
            action = Some(ExploreAction::Apply(Tool::Doe, Box::new(optimum)));
        }
        surfaces_ui(ui, d, optimum);
        confirmation_ui(ui, d);
        flat_ui(ui, d);
        ui.horizontal(|ui| {
            ui.label("desirability curve against");
            for (i, f) in d.factors.iter().enumerate() {
                ui.selectable_value(&mut self.curve_factor, i, f.param.key());
            }
        });
        let i = self.curve_factor.min(d.factors.len().saturating_sub(1));
        let plot_h = ((height - 40.0) / 2.0).max(140.0);
        ui.columns(2, |cols| {
            curve_ui(
                &mut cols[0],
                d,
                i,
                [optimum.values[i], optimum.overall],
                plot_h,
            );
            if let Some(values) = d.contour.clone() {
                contour_ui(&mut cols[1], d, values, optimum, plot_h);
            }
        });
        action
    }
}

/// The optimum's line: its overall desirability and each factor's value.
fn optimum_ui(ui: &mut Ui, d: &DoeOutput, optimum: &Optimum) {
    ui.horizontal_wrapped(|ui| {
        let values: Vec<String> = d
            .factors
            .iter()
            .zip(&optimum.values)
            .map(|(f, v)| format!("{} = {v:.4}", f.param))
            .collect();
        ui.label(
            RichText::new(format!(
                "optimum (overall desirability {:.3}): {}",
                optimum.overall,
                values.join(", ")
            ))
            .strong(),
        );
    });
}

/// The model run at the optimum (a collapsing section): per response the surface's
/// prediction, the model's value and their difference; both overall desirabilities.
fn confirmation_ui(ui: &mut Ui, d: &DoeOutput) {
    let Some(c) = &d.confirmation else {
        return;
    };
    egui::CollapsingHeader::new("Confirmation: a model run at the optimum")
        .default_open(false)
        .show(ui, |ui| {
            Grid::new("doe-confirmation")
                .striped(true)
                .num_columns(4)
                .show(ui, |ui| {
                    for h in [
                        "response",
                        "predicted",
                        "obtained (model)",
                        "obtained − predicted",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for (k, label) in d.response_labels.iter().enumerate() {
                        let (p, o) = (c.predicted[k], c.obtained[k]);
                        ui.label(label);
                        ui.label(format!("{p:.4}"));
                        ui.label(if o.is_finite() {
                            format!("{o:.4}")
                        } else {
                            "not computed".into()
                        });
                        ui.label(if o.is_finite() {
                            format!("{:+.4}", o - p)
                        } else {
                            "—".into()
                        });
                        ui.end_row();
                    }
                    ui.label("overall desirability D");
                    ui.label(format!("{:.4}", c.predicted_overall));
                    ui.label(format!("{:.4}", c.obtained_overall));
                    ui.label(format!("{:+.4}", c.obtained_overall - c.predicted_overall));
                    ui.end_row();
                });
        });
}

/// The flat interval of each continuous factor, in one line.
fn flat_ui(ui: &mut Ui, d: &DoeOutput) {
    let parts: Vec<String> = d
        .factors
        .iter()
        .zip(&d.flat)
        .map(|(f, i)| match i {
            Some([lo, hi]) => format!("{} {lo:.4} … {hi:.4}", f.param),
            None => format!("{} discrete", f.param),
        })
        .collect();
    ui.label(format!(
        "flat (D ≥ (1 − {:.1} %)·D*, the others at the optimum): {}",
        100.0 * d.flat_share,
        parts.join(" · ")
    ));
}

/// The fitted surfaces, one row a response: R² (adjusted), the prediction and its
/// desirability at the optimum, the regression's ANOVA F and p, the terms left out.
fn surfaces_ui(ui: &mut Ui, d: &DoeOutput, optimum: &Optimum) {
    Grid::new("doe-surfaces")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in [
                "response",
                "R² (adjusted)",
                "predicted at optimum",
                "ANOVA F / p",
                "terms left out",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for (k, label) in d.response_labels.iter().enumerate() {
                let s = &d.surfaces[k];
                ui.label(label);
                ui.label(format!("{:.4} ({:.4})", s.r2, s.adjusted_r2));
                ui.label(format!(
                    "{:.4} (d = {:.3})",
                    optimum.predicted[k], optimum.desirability[k]
                ));
                let reg = &s.anova[0];
                ui.label(format!(
                    "{} / {}",
                    reg.f.map_or("—".into(), |v| format!("{v:.3}")),
                    reg.p.map_or("—".into(), |v| format!("{v:.2e}"))
                ));
                let dropped: Vec<String> =
                    s.dropped.iter().map(|(t, _)| t.name(&d.factors)).collect();
                let cell = ui.label(if dropped.is_empty() {
                    "none".into()
                } else {
                    dropped.join(", ")
                });
                if let Some((_, why)) = s.dropped.first() {
                    cell.on_hover_text(why.text());
                }
                ui.end_row();
            }
        });
}

/// The overall desirability along factor `i` (the others at the optimum), one curve per
/// level of a discrete factor, `plot_height_pt` points high, with the optimum `[value, D]`
/// marked and its flat interval drawn (where D ≥ (1 − share)·D*).
fn curve_ui(ui: &mut Ui, d: &DoeOutput, i: usize, at_optimum: [f64; 2], plot_height_pt: f32) {
    let f = &d.factors[i];
    let curves = d.level_curves.get(i).cloned().unwrap_or_default();
    let n = curves.len();
    let flat = d.flat.get(i).copied().flatten();
    let threshold = (1.0 - d.flat_share) * at_optimum[1];
    let plot = Plot::new("doe-curve")
        .height(plot_height_pt)
        .x_axis_label(format!("{} (others at the optimum)", f.param))
        .y_axis_label("overall desirability D")
        .legend(Legend::default().position(Corner::LeftTop))
        .include_y(0.0)
        .include_y(1.0)
        .allow_scroll(false);
    let recorder = Recorder::new(
        format!("DOE: overall desirability along {}", f.param),
        Axis::linear(format!("{} (others at the optimum)", f.param)),
        Axis::linear("overall desirability D"),
    );
    show_recorded(ui, plot, recorder, "desirability curve", |p, rec| {
        for (k, c) in curves.into_iter().enumerate() {
            let name = match c.level {
                Some((j, level)) => format!("D at {} = {level}", d.factors[j].param),
                None => "D".to_string(),
            };
            let rgb = if n > 1 {
                palette::ramp(k, n)
            } else {
                palette::SPEED
            };
            rec.add(p, Series::line(name, rgb, c.points));
        }
        if let Some([lo, hi]) = flat {
            let name = format!("flat: D ≥ (1 − {:.1} %)·D*", 100.0 * d.flat_share);
            rec.add(
                p,
                line_of_width(
                    name.clone(),
                    palette::PASS,
                    vec![[lo, threshold], [hi, threshold]],
                    4.0,
                ),
            );
            for x in [lo, hi] {
                rec.vline(p, name.clone(), palette::PASS, x);
            }
        }
        rec.add(
            p,
            markers("optimum", palette::PASS, vec![at_optimum], 5.0, true),
        );
    });
}

/// The overall desirability map `values` over the first two factors,
/// `plot_height_pt` points high, with the optimum marked.
fn contour_ui(
    ui: &mut Ui,
    d: &DoeOutput,
    values: Vec<f64>,
    optimum: &Optimum,
    plot_height_pt: f32,
) {
    let (a, b) = (0usize, 1usize);
    let n = doe::CONTOUR_CELLS;
    let (ca, ha) = d.factors[a].coding();
    let (cb, hb) = d.factors[b].coding();
    let recorder = Recorder::new(
        "DOE: overall desirability map",
        Axis::linear(d.factors[a].param.key()),
        Axis::linear(d.factors[b].param.key()),
    );
    let cells = map_cells(&values, n, (ca, ha), (cb, hb));
    #[allow(clippy::cast_possible_truncation)]
    let map = Heatmap::new(values, n)
        .range(0.0, 1.0)
        .show_labels(false)
        .palette(&MAP_PALETTE.map(|c| egui::Color32::from_rgb(c[0], c[1], c[2])))
        .at(PlotPoint::new(ca - ha, cb - hb))
        .size((2.0 * ha) as f32, (2.0 * hb) as f32)
        .name("overall desirability D");
    let plot = Plot::new("doe-contour")
        .height(plot_height_pt)
        .x_axis_label(d.factors[a].param.key())
        .y_axis_label(d.factors[b].param.key())
        .allow_scroll(false);
    show_recorded(ui, plot, recorder, "desirability map", |p, rec| {
        p.heatmap(map);
        for s in cells {
            rec.record(s);
        }
        rec.add(
            p,
            markers(
                "optimum",
                [255, 255, 255],
                vec![[optimum.values[a], optimum.values[b]]],
                5.0,
                true,
            ),
        );
    });
}

/// The desirability map's colours, low to high.
const MAP_PALETTE: [palette::Rgb; 4] =
    [[25, 25, 60], [40, 90, 160], [60, 170, 110], [235, 220, 80]];

/// The map's cells (`values` row by row from the top, `n` a row, over the coded ranges
/// `(centre, half-width)` of the two factors) as markers at their centres, one series per
/// quarter of D in its colour: what a saved figure shows of the heatmap.
fn map_cells(values: &[f64], n: usize, (ca, ha): (f64, f64), (cb, hb): (f64, f64)) -> Vec<Series> {
    let mut quarters: [Vec<[f64; 2]>; 4] = Default::default();
    #[allow(clippy::cast_precision_loss)]
    let centre = |k: usize| -1.0 + 2.0 * (k as f64 + 0.5) / n as f64;
    for (k, v) in values.iter().enumerate() {
        let (row, col) = (k / n.max(1), k % n.max(1));
        let p = [ca + ha * centre(col), cb + hb * centre(n - 1 - row)];
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let q = ((v.clamp(0.0, 1.0) * 4.0) as usize).min(3);
        quarters[q].push(p);
    }
    quarters
        .into_iter()
        .enumerate()
        .filter(|(_, pts)| !pts.is_empty())
        .map(|(q, pts)| {
            #[allow(clippy::cast_precision_loss)]
            let (lo, hi) = (q as f64 / 4.0, (q + 1) as f64 / 4.0);
            markers(format!("D {lo:.2}…{hi:.2}"), MAP_PALETTE[q], pts, 3.0, true)
        })
        .collect()
}

/// The goal editor; true when the user changed it.
pub(super) fn goal_ui(ui: &mut Ui, g: &mut Desirability) -> bool {
    let before = *g;
    let kind = match g.goal {
        Goal::Minimize { .. } => 0,
        Goal::Maximize { .. } => 1,
        Goal::Target { .. } => 2,
        Goal::Range { .. } => 3,
    };
    let mut k = kind;
    egui::ComboBox::new(ui.next_auto_id(), "goal")
        .selected_text(["minimise", "maximise", "target", "range"][k])
        .width(90.0)
        .show_ui(ui, |ui| {
            for (i, name) in ["minimise", "maximise", "target", "range"]
                .iter()
                .enumerate()
            {
                ui.selectable_value(&mut k, i, *name);
            }
        });
    if k != kind {
        g.goal = match k {
            0 => Goal::Minimize {
                target: 0.0,
                upper: 1.0,
            },
            1 => Goal::Maximize {
                lower: 0.0,
                target: 1.0,
            },
            2 => Goal::Target {
                lower: 0.0,
                target: 0.5,
                upper: 1.0,
            },
            _ => Goal::Range {
                lower: 0.0,
                upper: 1.0,
            },
        };
    }
    match &mut g.goal {
        Goal::Minimize { target, upper } => {
            field(ui, "target", target);
            field(ui, "upper", upper);
        }
        Goal::Maximize { lower, target } => {
            field(ui, "lower", lower);
            field(ui, "target", target);
        }
        Goal::Target {
            lower,
            target,
            upper,
        } => {
            field(ui, "lower", lower);
            field(ui, "target", target);
            field(ui, "upper", upper);
        }
        Goal::Range { lower, upper } => {
            field(ui, "lower", lower);
            field(ui, "upper", upper);
        }
    }
    field(ui, "importance", &mut g.importance);
    *g != before
}
