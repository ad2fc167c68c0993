//! The tolerance Monte Carlo view: samples, seed, tolerances, pass rates, drivers and
//! histograms. What it draws is an [`McView`], built once on the worker that ran the
//! samples (the drivers' rank sorts, the pass counts and every histogram), never in a
//! frame.

use super::form::{ExplorePanel, field};
use crate::analysis::explore::montecarlo::Dist;
use crate::analysis::explore::tolerances::{COST_ASSUMPTION, ToleranceClass, ToleranceEntry};
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, show_recorded};
use crate::ui::widgets::color;
use crate::units::format_sig;
use egui::{Grid, RichText, ScrollArea, Ui};
use egui_plot::{Bar, BarChart, Corner, Legend, Plot};
use egui_plot::{Span, VLine};

pub use crate::ui::tools::montecarlo::{ItemView, McView};

impl ExplorePanel {
    pub(super) fn mc_controls(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let l = ui.label("samples");
            ui.add(egui::DragValue::new(&mut self.samples).range(1..=100_000))
                .labelled_by(l.id);
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.seed))
                .labelled_by(l.id);
        });
        egui::CollapsingHeader::new(format!(
            "Tolerances (deviation from nominal, file units): cost {:.2}",
            self.tolerances.cost()
        ))
        .default_open(false)
        .show(ui, |ui| {
            ui.label(RichText::new(COST_ASSUMPTION).weak());
            ScrollArea::horizontal()
                .id_salt("tolerances-scroll")
                .show(ui, |ui| {
                    Grid::new("tolerances")
                        .striped(true)
                        .num_columns(5)
                        .show(ui, |ui| {
                            for h in ["parameter", "deviation", "", "t [file unit]", "cost"] {
                                ui.strong(h);
                            }
                            ui.end_row();
                            for (i, e) in self.tolerances.entries.iter_mut().enumerate() {
                                ui.label(e.tolerance.param.key());
                                ui.horizontal(|ui| dist_ui(ui, i, &mut e.tolerance.dist));
                                class_ui(ui, i, e);
                                ui.label(format_sig(e.t(), 3));
                                match e.manufacturing_cost() {
                                    Some(c) => ui
                                        .label(format!("{:.2}", c.cost(e.t())))
                                        .on_hover_text(format!(
                                            "A + B/t = {} + {}/t, capability t {}…{}",
                                            c.a, c.b, c.t_min, c.t_max
                                        )),
                                    None => ui.label(RichText::new("—").weak()),
                                };
                                ui.end_row();
                            }
                        });
                });
        });
    }
}

/// A tolerance's class: a parameter with a cost model can be either; one without stays
/// an uncertainty (its cost would have to come from a tolerance file).
fn class_ui(ui: &mut Ui, i: usize, e: &mut ToleranceEntry) {
    if e.cost.is_none() {
        ui.label(ToleranceClass::Uncertainty.key());
        return;
    }
    egui::ComboBox::new(("tolerance-class", i), "class")
        .width(110.0)
        .selected_text(e.class.key())
        .show_ui(ui, |ui| {
            for c in [ToleranceClass::Manufacturing, ToleranceClass::Uncertainty] {
                ui.selectable_value(&mut e.class, c, c.key());
            }
        });
}

/// The Monte Carlo's result as its view says: pass rates, drivers, every histogram.
pub(super) fn mc_results(ui: &mut Ui, v: &McView, height: f32) {
    ui.label(RichText::new(&v.header).strong());
    ui.columns(2, |cols| {
        Grid::new("mc-rates")
            .striped(true)
            .num_columns(2)
            .show(&mut cols[0], |ui| {
                for (text, rate) in &v.rates {
                    ui.label(text);
                    ui.label(rate.map_or(RichText::new("not computed").weak(), |r| {
                        RichText::new(format!("{r:.1} %")).color(if r >= 99.9 {
                            color(palette::PASS)
                        } else {
                            color(palette::FAIL)
                        })
                    }));
                    ui.end_row();
                }
            });
        cols[0].separator();
        cols[0].strong("what drives failures (Spearman rank correlation with failing)");
        if v.failing == 0 || v.failing == v.samples {
            cols[0].label(
                RichText::new(format!(
                    "{} samples fail: no tolerance can be ranked against the others",
                    if v.failing == 0 { "no" } else { "all" }
                ))
                .weak(),
            );
        }
        Grid::new("mc-drivers")
            .striped(true)
            .num_columns(2)
            .show(&mut cols[0], |ui| {
                for (key, rho) in &v.drivers {
                    ui.label(key.key());
                    ui.label(format!("{rho:+.3}"));
                    ui.end_row();
                }
            });
        ScrollArea::vertical()
            .id_salt("mc-histograms")
            .max_height((height - 24.0).max(200.0))
            .show(&mut cols[1], |ui| {
                for (k, item) in v.items.iter().enumerate() {
                    item_plot(ui, k, item);
                }
            });
    });
}

/// Height of one item's histogram or pass/fail bar (points).
const ITEM_PLOT_HEIGHT: f32 = 120.0;

/// Item `k`'s plot, as its view says.
fn item_plot(ui: &mut Ui, k: usize, item: &ItemView) {
    let h = match item {
        ItemView::NotComputed(text) => {
            ui.label(RichText::new(text).weak());
            return;
        }
        ItemView::PassFail { text, pass, fail } => {
            pass_fail_bar(ui, k, text, *pass, *fail);
            return;
        }
        ItemView::Histogram(h) => h,
    };
    let ok_bars: Vec<Bar> = h
        .pass
        .iter()
        .map(|(c, n)| Bar::new(*c, *n).width(h.bar_width))
        .collect();
    let bad_bars: Vec<Bar> = h
        .fail
        .iter()
        .map(|(c, n, p)| Bar::new(*c, *n).width(h.bar_width).base_offset(*p))
        .collect();
    let unit = h.unit.as_str();
    let shade = egui::Color32::from_rgba_unmultiplied(
        palette::FAIL[0],
        palette::FAIL[1],
        palette::FAIL[2],
        40,
    );
    let (view_lo, view_hi) = h.view;
    let top = h
        .pass
        .iter()
        .map(|(_, n)| *n)
        .chain(h.fail.iter().map(|(_, n, b)| n + b))
        .fold(0.0, f64::max);
    let plot = Plot::new(("mc-hist", k))
        .height(ITEM_PLOT_HEIGHT)
        .x_axis_label(format!("{} [{unit}]", h.text))
        .y_axis_label("samples")
        .include_x(view_lo)
        .include_x(view_hi)
        .include_y(0.0)
        .allow_scroll(false)
        .legend(Legend::default().position(Corner::RightTop))
        .label_formatter(move |pos: &egui_plot::HoverPosition<'_>| {
            let (name, q) = crate::ui::widgets::hover_parts(pos);
            Some(if name.is_empty() {
                format!("{} {unit}", format_sig(q.x, 4))
            } else {
                format!(
                    "{name}: {} samples at {} {unit}",
                    q.y.round(),
                    format_sig(q.x, 4)
                )
            })
        });
    let recorder = Recorder::new(
        format!("Monte Carlo: {}", h.text),
        Axis::linear(format!("{} [{unit}]", h.text)),
        Axis::linear("samples"),
    );
    let pass_steps: Vec<(f64, f64, f64)> = h.pass.iter().map(|(c, n)| (*c, *n, 0.0)).collect();
    let fail_steps: Vec<(f64, f64, f64)> = h.fail.iter().map(|(c, n, b)| (*c, *n, *b)).collect();
    show_recorded(ui, plot, recorder, &h.text, |p, rec| {
        if let Some(b) = h.bounds.0 {
            p.span(Span::new("", view_lo..=b).fill(shade));
            p.vline(VLine::new("limit", b).color(color(palette::SPEC)));
            rec.record(Series::dashed(
                "limit",
                palette::SPEC,
                vec![[b, 0.0], [b, top]],
            ));
        }
        if let Some(b) = h.bounds.1 {
            p.span(Span::new("", b..=view_hi).fill(shade));
            p.vline(VLine::new("limit", b).color(color(palette::SPEC)));
            rec.record(Series::dashed(
                "limit",
                palette::SPEC,
                vec![[b, 0.0], [b, top]],
            ));
        }
        p.bar_chart(BarChart::new("pass", ok_bars).color(color(palette::PASS)));
        p.bar_chart(BarChart::new("fail", bad_bars).color(color(palette::FAIL)));
        rec.record(bars("pass", palette::PASS, &pass_steps, h.bar_width));
        rec.record(bars("fail", palette::FAIL, &fail_steps, h.bar_width));
    });
}
/// Bars `(centre, height, base)` of `width` as one filled outline (bar by bar, each from
/// its base to its top): what a saved figure shows of a bar chart.
fn bars(name: &str, rgb: palette::Rgb, bars: &[(f64, f64, f64)], width: f64) -> Series {
    let mut xs = Vec::with_capacity(2 * bars.len());
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    for (c, n, base) in bars {
        for x in [c - width / 2.0, c + width / 2.0] {
            xs.push(x);
            lo.push(*base);
            hi.push(base + n);
        }
    }
    Series::band(name, rgb, &xs, &lo, &hi)
}

/// One horizontal bar: the passing and the failing samples of an item.
fn pass_fail_bar(ui: &mut Ui, k: usize, text: &str, pass: usize, fail: usize) {
    let plot = Plot::new(("mc-passfail", k))
        .height(ITEM_PLOT_HEIGHT * 0.55)
        .x_axis_label(format!("{text}: samples passing / failing"))
        .show_y(false)
        .y_axis_formatter(|_, _| String::new())
        .include_x(0.0)
        .include_x((pass + fail) as f64)
        .allow_scroll(false)
        .legend(Legend::default().position(Corner::RightTop));
    let recorder = Recorder::new(
        format!("Monte Carlo: {text}"),
        Axis::linear(format!("{text}: samples passing / failing")),
        Axis::linear(""),
    );
    #[allow(clippy::cast_precision_loss)]
    let (pass_n, fail_n) = (pass as f64, fail as f64);
    show_recorded(ui, plot, recorder, text, |p, rec| {
        for (name, rgb, from, to) in [
            (format!("pass {pass}"), palette::PASS, 0.0, pass_n),
            (
                format!("fail {fail}"),
                palette::FAIL,
                pass_n,
                pass_n + fail_n,
            ),
        ] {
            rec.record(Series::band(
                name,
                rgb,
                &[from, to],
                &[-0.3, -0.3],
                &[0.3, 0.3],
            ));
        }
        p.bar_chart(
            BarChart::new(
                format!("pass {pass}"),
                vec![Bar::new(0.0, pass as f64).width(0.6).horizontal()],
            )
            .color(color(palette::PASS)),
        );
        p.bar_chart(
            BarChart::new(
                format!("fail {fail}"),
                vec![
                    Bar::new(0.0, fail as f64)
                        .width(0.6)
                        .base_offset(pass as f64)
                        .horizontal(),
                ],
            )
            .color(color(palette::FAIL)),
        );
    });
}

pub(super) fn dist_ui(ui: &mut Ui, i: usize, d: &mut Dist) {
    let kind = match d {
        Dist::Uniform { .. } => 0,
        Dist::Normal { .. } => 1,
        Dist::TruncatedNormal { .. } => 2,
    };
    let mut k = kind;
    egui::ComboBox::new(("dist", i), "distribution")
        .selected_text(["uniform", "normal", "truncated normal"][k])
        .width(120.0)
        .show_ui(ui, |ui| {
            for (j, name) in ["uniform", "normal", "truncated normal"].iter().enumerate() {
                ui.selectable_value(&mut k, j, *name);
            }
        });
    if k != kind {
        *d = match k {
            0 => Dist::Uniform { lo: -1.0, hi: 1.0 },
            1 => Dist::Normal { sd: 1.0 },
            _ => Dist::TruncatedNormal {
                sd: 1.0,
                limit: 2.0,
            },
        };
    }
    match d {
        Dist::Uniform { lo, hi } => {
            field(ui, "from", lo);
            field(ui, "to", hi);
        }
        Dist::Normal { sd } => field(ui, "sd", sd),
        Dist::TruncatedNormal { sd, limit } => {
            field(ui, "sd", sd);
            field(ui, "±", limit);
        }
    }
}
