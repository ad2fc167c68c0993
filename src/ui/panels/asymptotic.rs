//! The Test bench tab's asymptotic pressure-gain method (SPEC §10, eq 49 of §18): the
//! fitted abscissae with the study's letters beside ours, the calibration from one
//! metrology, the sums, the opposite chambers' differences and the flank to grind, each
//! overlap alone with one edge's metrology, the grinding plan and its history.

use egui::{Grid, RichText, Ui};
use egui_plot::{Corner, Legend, Plot};

use super::test_bench::{BenchAction, BenchPanel, BenchState, pct};
use crate::analysis::bench::asymptotic::{AsymptoticFit, grind_plan};
use crate::analysis::bench::measured::MeasuredData;
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, markers, show_recorded};
use crate::ui::widgets::{ERROR, color};

impl BenchPanel {
    /// The asymptotic method's section: the fit, its plot, the calibration, the
    /// opposite chambers, the grinding plan and the history; what the engineer asks for
    /// goes to `action`.
    pub(super) fn asymptotic_ui(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        x_max_mm: f64,
        height: f32,
        action: &mut Option<BenchAction>,
    ) {
        ui.heading("Asymptotic pressure-gain method");
        let Some(f) = bench.asymptotic else {
            ui.weak("needs a measured pressure gain (p1_bar and p2_bar)");
            return;
        };
        fit_summary_ui(ui, &f);
        if let Some(m) = &bench.measured {
            asymptote_plot(ui, m, &f, x_max_mm, (height * 0.35).max(160.0));
        }
        self.calibration_ui(ui, bench, action);
        self.cross_ui(ui, bench);
        self.grind_plan_ui(ui, bench);
        if ui.button("Add step to the history").clicked() {
            *action = Some(BenchAction::AddStep(
                self.metrology_measured.then_some(self.metrology_um),
            ));
            // The next step's metrology is not measured yet.
            self.metrology_measured = false;
        }
        if !bench.history.is_empty() {
            history_ui(ui, bench);
        }
    }

    /// The metrology form (the four apparent overlaps, "measured in this step", the
    /// Calibrate button) and the offsets it calibrated.
    fn calibration_ui(
        &mut self,
        ui: &mut Ui,
        bench: &BenchState,
        action: &mut Option<BenchAction>,
    ) {
        let um = crate::units::m_to_um;
        ui.horizontal_wrapped(|ui| {
            ui.label("metrology (apparent, µm)");
            for (v, l) in self.metrology_um.iter_mut().zip(["a", "b", "c", "d"]) {
                let label = ui.label(l);
                if ui
                    .add(
                        egui::DragValue::new(v)
                            .range(-50.0..=200.0)
                            .speed(0.1)
                            .suffix(" µm"),
                    )
                    .labelled_by(label.id)
                    .changed()
                {
                    // Typing a metrology means one was measured in this step.
                    self.metrology_measured = true;
                }
            }
            ui.checkbox(&mut self.metrology_measured, "measured in this step")
                .on_hover_text("a step records the metrology only when one was measured in it");
            if ui.button("Calibrate offsets").clicked() {
                // Calibrating says the metrology was measured in this step.
                self.metrology_measured = true;
                *action = Some(BenchAction::Calibrate(self.metrology_um));
            }
        });
        if let Some(c) = bench.calibration {
            ui.label(format!(
                "offsets: (a+b) {:.2} µm, (c+d) {:.2} µm, (a+d) {:.2} µm, (b+c) {:.2} µm",
                um(c.offset_ab_m),
                um(c.offset_cd_m),
                c.offset_ad_m.map_or(f64::NAN, um),
                c.offset_bc_m.map_or(f64::NAN, um)
            ));
        }
    }

    /// Eq 49's fourth datum (one edge measured in this step) and what it gives: the
    /// opposite chambers' differences, the flank to grind first, each overlap alone.
    fn cross_ui(&mut self, ui: &mut Ui, bench: &BenchState) {
        let um = crate::units::m_to_um;
        ui.horizontal_wrapped(|ui| {
            let mut on = self.edge_known_um.is_some();
            ui.checkbox(&mut on, "one edge measured in this step")
                .on_hover_text("eq 49's fourth datum: with it, each apparent overlap alone");
            if on {
                let (k, v) = self.edge_known_um.get_or_insert((1, 20.0));
                let edge_label = ui.label("edge");
                egui::ComboBox::from_id_salt("eq49-edge")
                    .selected_text(crate::analysis::bench::asymptotic::with_study_letter(*k))
                    .show_ui(ui, |ui| {
                        for e in 0..4 {
                            ui.selectable_value(
                                k,
                                e,
                                crate::analysis::bench::asymptotic::with_study_letter(e),
                            );
                        }
                    })
                    .response
                    .labelled_by(edge_label.id);
                let l = ui.label("its apparent overlap");
                ui.add(
                    egui::DragValue::new(v)
                        .range(-50.0..=200.0)
                        .speed(0.1)
                        .suffix(" µm"),
                )
                .labelled_by(l.id);
            } else {
                self.edge_known_um = None;
            }
        });
        if let (Some(c), Some(f)) = (bench.calibration, bench.asymptotic)
            && let Some(x) = c.cross_estimate(
                &f,
                self.edge_known_um
                    .map(|(k, v)| (k, crate::units::um_to_m(v))),
            )
        {
            let target = self.target_um.map(crate::units::um_to_m);
            let flank = |pair| x.flank_text(pair, target);
            ui.label(format!(
                "opposite chambers (eq 49): b − d = {:.1} µm: grind {} first; a − c = {:.1} µm: grind {} first (against the targets)",
                um(x.b_minus_d_m),
                flank(0),
                um(x.a_minus_c_m),
                flank(1)
            ));
            if let Some(v) = x.individual_m {
                ui.label(
                    RichText::new(format!(
                        "each apparent overlap (eq 49): a {:.1}, b {:.1}, c {:.1}, d {:.1} µm",
                        um(v[0]),
                        um(v[1]),
                        um(v[2]),
                        um(v[3])
                    ))
                    .strong(),
                );
            }
        }
    }

    /// The target overlaps' form, the estimated sums with their ±1σ and the grinding
    /// plan towards the targets.
    fn grind_plan_ui(&mut self, ui: &mut Ui, bench: &BenchState) {
        let um = crate::units::m_to_um;
        ui.horizontal_wrapped(|ui| {
            ui.label("target (apparent, µm)");
            for (v, l) in self.target_um.iter_mut().zip(["a", "b", "c", "d"]) {
                let label = ui.label(format!("target {l}"));
                ui.add(
                    egui::DragValue::new(v)
                        .range(-50.0..=200.0)
                        .speed(0.1)
                        .suffix(" µm"),
                )
                .labelled_by(label.id);
            }
        });
        if let Some((ab, cd)) = bench.estimate_um() {
            let sd = bench
                .estimate_sd_m(&self.accuracy)
                .unwrap_or((f64::NAN, f64::NAN));
            ui.label(
                RichText::new(format!(
                    "estimated apparent sums: a+b = {ab:.1} ± {:.1} µm, c+d = {cd:.1} ± {:.1} µm (±1σ, bench accuracy)",
                    um(sd.0),
                    um(sd.1),
                ))
                .strong(),
            )
            .on_hover_text(crate::analysis::bench::accuracy::ASSUMPTION);
            let plan = grind_plan(
                (crate::units::um_to_m(ab), crate::units::um_to_m(cd)),
                self.target_um.map(crate::units::um_to_m),
                Some(self.metrology_um.map(crate::units::um_to_m)),
            );
            ui.label(
                RichText::new(format!(
                    "grind: a {:.1} µm, b {:.1} µm, c {:.1} µm, d {:.1} µm",
                    um(plan[0]),
                    um(plan[1]),
                    um(plan[2]),
                    um(plan[3])
                ))
                .color(color(palette::LEAKAGE))
                .strong(),
            );
        } else {
            ui.weak("calibrate the offsets from one metrology of this valve to get estimates");
        }
    }
}

/// The fit's abscissae (with the study's letters), its cross widths, the hydraulic
/// null and the fit's quality.
fn fit_summary_ui(ui: &mut Ui, f: &AsymptoticFit) {
    let um = crate::units::m_to_um;
    ui.label(format!(
        "P1 ramp x11 {:.1} to x12 {:.1} µm (width {:.1} µm ~ a+b apparent; the study's edges c, d), P2 ramp x21 {:.1} to x22 {:.1} µm (width {:.1} µm ~ c+d; the study's a, b)",
        um(f.x11_m), um(f.x12_m), um(f.width_ab_m()), um(f.x21_m), um(f.x22_m), um(f.width_cd_m())
    ))
    .on_hover_text(
        "the study names the abscissae by its own edge letters: its x11, x12 belong to \
         the edges it calls c and d (ours a, b)",
    );
    ui.label(format!(
        "cross widths (eq 49): x22 − x11 {:.1} µm ~ a+d, x12 − x21 {:.1} µm ~ b+c",
        um(f.width_ad_m()),
        um(f.width_bc_m())
    ));
    ui.label(format!(
        "hydraulic null {:.2} µm, equilibrium pressure {:.2} bar",
        um(f.x_eq_m),
        crate::units::pa_to_bar(f.p_eq_pa)
    ));
    let q = RichText::new(format!("quality {:.1} %", f.quality_pct));
    if f.trusted() {
        ui.label(q.color(color(palette::PASS)));
    } else {
        ui.label(q.color(ERROR).strong());
        ui.label(RichText::new("fit not trusted (below 90 %): measure the flow gain").color(ERROR));
    }
}

/// The grinding history: one row a step, its estimate, its metrology, its quality;
/// scrolled sideways inside its column rather than widening it.
fn history_ui(ui: &mut Ui, bench: &BenchState) {
    egui::ScrollArea::horizontal()
        .id_salt("grind-history-scroll")
        .show(ui, |ui| {
            Grid::new("grind-history")
                .striped(true)
                .num_columns(4)
                .show(ui, |ui| {
                    ui.strong("step");
                    ui.strong("estimate a+b / c+d [µm]");
                    ui.strong("metrology a+b / c+d [µm]");
                    ui.strong("quality");
                    ui.end_row();
                    for s in &bench.history {
                        ui.label(&s.label);
                        ui.label(
                            s.estimate_um
                                .map_or("—".into(), |(ab, cd)| format!("{ab:.1} / {cd:.1}")),
                        );
                        ui.label(s.metrology_um.map_or("—".into(), |m| {
                            format!("{:.1} / {:.1}", m[0] + m[1], m[2] + m[3])
                        }));
                        ui.label(format!("{:.1} %", s.quality_pct));
                        ui.end_row();
                    }
                });
        });
}

fn asymptote_plot(ui: &mut Ui, m: &MeasuredData, f: &AsymptoticFit, x_max_mm: f64, height: f32) {
    let x = m.opening_m(crate::units::mm_to_m(x_max_mm));
    let (lo_ramp, hi_ramp) = (f.x11_m.min(f.x21_m), f.x12_m.max(f.x22_m));
    let margin = (hi_ramp - lo_ramp).max(1e-6);
    let plot = Plot::new("asymptotes")
        .height(height)
        .default_x_bounds(
            pct(lo_ramp - margin, x_max_mm),
            pct(hi_ramp + margin, x_max_mm),
        )
        .x_axis_label("spool opening X [% of x_max]")
        .y_axis_label("pressure [bar]")
        .legend(Legend::default().position(Corner::RightBottom))
        .allow_scroll(false);
    let recorder = Recorder::new(
        "Asymptotic method: pressure gain and its asymptotes",
        Axis::linear(OPENING_AXIS),
        Axis::linear("pressure [bar]"),
    );
    show_recorded(ui, plot, recorder, "asymptotes", |p, rec| {
        for (name, values, rgb) in [
            ("P1 measured", m.p1_pa.as_ref(), palette::P1),
            ("P2 measured", m.p2_pa.as_ref(), palette::P2),
        ] {
            if let Some(v) = values {
                let pts: Vec<[f64; 2]> = x
                    .iter()
                    .zip(v)
                    .map(|(x, v)| [pct(*x, x_max_mm), crate::units::pa_to_bar(*v)])
                    .collect();
                rec.add(p, markers(name, rgb, pts, 2.0, true));
            }
        }
        let lo = x.first().copied().unwrap_or(0.0);
        let hi = x.last().copied().unwrap_or(0.0);
        let line = |g: &dyn Fn(f64) -> f64| -> Vec<[f64; 2]> {
            let xs = [lo, f.x11_m, f.x12_m, f.x21_m, f.x22_m, hi];
            let mut xs: Vec<f64> = xs
                .iter()
                .copied()
                .filter(|v| *v >= lo && *v <= hi)
                .collect();
            xs.sort_by(f64::total_cmp);
            xs.iter()
                .map(|x| [pct(*x, x_max_mm), crate::units::pa_to_bar(g(*x))])
                .collect()
        };
        rec.add(
            p,
            Series::dashed("P1 asymptotes", palette::P1, line(&|x| f.p1_at(x))),
        );
        rec.add(
            p,
            Series::dashed("P2 asymptotes", palette::P2, line(&|x| f.p2_at(x))),
        );
        rec.add(
            p,
            markers(
                "hydraulic null",
                palette::DP,
                vec![[pct(f.x_eq_m, x_max_mm), crate::units::pa_to_bar(f.p_eq_pa)]],
                5.0,
                true,
            ),
        );
    });
}
