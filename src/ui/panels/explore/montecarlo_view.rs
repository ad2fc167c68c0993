//! The tolerance Monte Carlo view: samples, seed, tolerances, pass rates, drivers and
//! histograms.

#[allow(clippy::wildcard_imports)]
use super::*;

impl ExploreState {
    pub(super) fn mc_controls(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let l = ui.label("samples");
            ui.add(egui::DragValue::new(&mut self.samples).range(1..=100_000))
                .labelled_by(l.id);
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.seed))
                .labelled_by(l.id);
        });
        egui::CollapsingHeader::new("Tolerances (deviation from nominal, file units)")
            .default_open(false)
            .show(ui, |ui| {
                Grid::new("tolerances")
                    .striped(true)
                    .num_columns(2)
                    .show(ui, |ui| {
                        for (i, t) in self.tolerances.iter_mut().enumerate() {
                            ui.label(&t.key);
                            ui.horizontal(|ui| dist_ui(ui, i, &mut t.dist));
                            ui.end_row();
                        }
                    });
            });
    }

    pub(super) fn mc_results(&self, ui: &mut Ui, height: f32) {
        let Some(m) = &self.mc else { return };
        ui.label(
            RichText::new(format!(
                "{} samples: overall pass rate {:.1} %",
                m.samples.len(),
                m.overall_pass_rate()
            ))
            .strong(),
        );
        ui.columns(2, |cols| {
            Grid::new("mc-rates")
                .striped(true)
                .num_columns(2)
                .show(&mut cols[0], |ui| {
                    for ((_, rate), (_, text)) in m.pass_rates().iter().zip(&m.items) {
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
            Grid::new("mc-drivers")
                .striped(true)
                .num_columns(2)
                .show(&mut cols[0], |ui| {
                    for (key, rho) in m.failure_drivers().iter().take(8) {
                        ui.label(key);
                        ui.label(format!("{rho:+.3}"));
                        ui.end_row();
                    }
                });
            let each = ((height - 30.0) / 4.0).max(90.0);
            for (k, name) in montecarlo::OUTPUTS
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != 1)
            {
                let (centres, counts) = crate::numerics::histogram(&m.output(k), 30);
                let width = if centres.len() > 1 {
                    centres[1] - centres[0]
                } else {
                    1.0
                };
                let bars: Vec<Bar> = centres
                    .iter()
                    .zip(&counts)
                    .map(|(c, n)| Bar::new(*c, *n as f64).width(width * 0.95))
                    .collect();
                Plot::new(("mc-hist", k))
                    .height(each)
                    .x_axis_label(*name)
                    .y_axis_label("samples")
                    .allow_scroll(false)
                    .show(&mut cols[1], |p| {
                        p.bar_chart(BarChart::new(*name, bars).color(color(palette::ramp(k, 5))));
                    });
            }
        });
    }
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
