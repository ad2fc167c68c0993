//! The Test bench's grinding campaign (SPEC §16): the asymptotic method as a process,
//! simulated for the design's overlaps as targets — tests per valve, scrap, and the
//! safety margin that minimises their cost.

use egui::{RichText, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::analysis::bench::campaign::{ASSUMPTIONS, Campaign, CampaignOptions};
use crate::palette;
use crate::ui::tools::test_bench::CampaignRunError;
use crate::ui::widgets::{ERROR, color};

/// The most valves the window simulates (on a worker: 100 000 take about 0.1 s), as many
/// as the command line takes.
pub const WINDOW_MAX_VALVES: usize = 1_000_000;

/// The campaign's form (µm): what the process gives; the targets are the design's
/// overlaps.
#[derive(Clone, Debug, PartialEq)]
pub struct CampaignForm {
    /// Valves simulated.
    pub valves: usize,
    /// Machined overlap of each flank `u_0` (µm).
    pub start_um: f64,
    /// Its half-width `t_u` (µm).
    pub start_tolerance_um: f64,
    /// Acceptance half-width around the design's overlaps (µm).
    pub target_tolerance_um: f64,
    /// The method's estimation error σ_e (µm).
    pub estimate_sd_um: f64,
    /// Safety margin m (µm).
    pub margin_um: f64,
}

impl Default for CampaignForm {
    fn default() -> Self {
        let o = CampaignOptions::default();
        Self {
            valves: o.valves,
            start_um: o.start_um[0],
            start_tolerance_um: o.start_tolerance_um,
            target_tolerance_um: o.target_tolerance_um,
            estimate_sd_um: o.estimate_sd_um,
            margin_um: o.margin_um,
        }
    }
}

impl CampaignForm {
    /// The campaign's options with the design's overlaps `target_um` as targets.
    #[must_use]
    /// `bench_sd_um`: the bench's part of σ_e (µm).
    pub fn options(&self, target_um: [f64; 4], bench_sd_um: f64) -> CampaignOptions {
        CampaignOptions {
            valves: self.valves,
            start_um: [self.start_um; 4],
            start_tolerance_um: self.start_tolerance_um,
            target_um,
            target_tolerance_um: self.target_tolerance_um,
            estimate_sd_um: self.estimate_sd_um,
            bench_sd_um,
            margin_um: self.margin_um,
            ..CampaignOptions::default()
        }
    }

    /// The section: the form, *Simulate the grinding campaign*, the last result. Returns
    /// the options to simulate when the button is clicked.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        target_um: [f64; 4],
        bench_sd_um: f64,
        (last, simulating): (Option<&Result<Campaign, CampaignRunError>>, bool),
        height: f32,
    ) -> Option<CampaignOptions> {
        ui.heading("Grinding campaign");
        ui.label(format!(
            "valves machined with oversized overlaps, ground by the asymptotic method to the design's overlaps \
             (a {:.1}, b {:.1}, c {:.1}, d {:.1} µm) ± the acceptance band",
            target_um[0], target_um[1], target_um[2], target_um[3]
        ));
        let mut run = None;
        ui.horizontal_wrapped(|ui| {
            let l = ui.label("valves");
            ui.add(egui::DragValue::new(&mut self.valves).range(1..=WINDOW_MAX_VALVES))
                .labelled_by(l.id);
            field(ui, "machined u_0", &mut self.start_um, 0.0..=500.0);
            field(ui, "±", &mut self.start_tolerance_um, 0.0..=100.0);
            field(ui, "acceptance ±", &mut self.target_tolerance_um, 0.1..=50.0);
            field(ui, "estimation error σ_e", &mut self.estimate_sd_um, 0.0..=20.0)
                .on_hover_text("the asymptotic estimate's error on each pair's sum (2 µm: the study's figure for sharp edges)");
            field(ui, "margin m", &mut self.margin_um, 0.0..=50.0)
                .on_hover_text("left on each flank at each grinding, against an overestimate");
            ui.label(format!(
                "σ_e in force {:.2} µm (the bench's part {bench_sd_um:.2} µm: one test's ramp width, bench accuracy)",
                self.estimate_sd_um.hypot(bench_sd_um)
            ));
            if simulating {
                ui.spinner();
                ui.label("simulating the campaign…");
            } else if ui.button("Simulate the grinding campaign").clicked() {
                run = Some(self.options(target_um, bench_sd_um));
            }
        });
        match last {
            Some(Ok(c)) => {
                if c.options != self.options(target_um, bench_sd_um) {
                    ui.weak("the form or the design's overlaps changed since: simulate again");
                }
                result_ui(ui, c, height);
            }
            Some(Err(e)) => {
                ui.label(RichText::new(e.to_string()).color(ERROR));
            }
            None => {}
        }
        run
    }
}

fn field(
    ui: &mut Ui,
    label: &str,
    v: &mut f64,
    range: std::ops::RangeInclusive<f64>,
) -> egui::Response {
    let l = ui.label(label);
    ui.add(
        egui::DragValue::new(v)
            .range(range)
            .speed(0.1)
            .suffix(" µm"),
    )
    .labelled_by(l.id)
}

fn result_ui(ui: &mut Ui, c: &Campaign, height: f32) {
    let f = &c.at_margin;
    ui.label(
        RichText::new(format!(
            "margin {:.1} µm: {:.2} tests per valve (95 % need at most {}), scrap {:.1} %",
            f.margin_um, f.tests_per_valve_mean, f.tests_per_valve_p95, f.scrap_pct
        ))
        .strong(),
    );
    ui.label(format!(
        "least cost at margin {:.1} µm: {:.2} tests per valve, scrap {:.1} % (cost {:.2} tests per valve; a scrapped valve counted as {} tests, an assumption)",
        c.best.margin_um, c.best.tests_per_valve_mean, c.best.scrap_pct, c.best.cost_tests, c.options.scrap_cost_tests
    ));
    ui.weak(format!("assumptions: {ASSUMPTIONS}"));
    let tests: PlotPoints = c
        .sweep
        .iter()
        .map(|p| [p.margin_um, p.tests_per_valve_mean])
        .collect();
    let scrap: PlotPoints = c.sweep.iter().map(|p| [p.margin_um, p.scrap_pct]).collect();
    Plot::new("campaign-sweep")
        .height((height * 0.25).max(140.0))
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("safety margin m [µm]")
        .y_axis_label("tests per valve · scrap [%]")
        .show(ui, |p| {
            p.line(Line::new("tests per valve (mean)", tests).color(color(palette::FLOW)));
            p.line(Line::new("scrap [%]", scrap).color(color(palette::LEAKAGE)));
        });
}
