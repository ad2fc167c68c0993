//! The Test bench's grinding campaign (SPEC §16): the asymptotic method as a process,
//! simulated for the design's overlaps as targets — tests per valve, scrap, and the
//! safety margin that minimises their cost; and the method's sensitivity to the edge
//! radius and the clearance (SPEC §18.1), whose σ_e the campaign can take.

use egui::{RichText, Ui};
use egui_plot::{Corner, HoverPosition, Legend, Plot};

use crate::analysis::bench::campaign::{ASSUMPTIONS, Campaign, CampaignOptions, SigmaESource};
use crate::analysis::bench::sensitivity::{SIGMA_E_DRAWS, Sensitivity};
use crate::design::Design;
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, show_recorded};
use crate::ui::tools::test_bench::{CampaignRunError, SensitivityRunError};
use crate::ui::widgets::{ERROR, hover_parts};

/// The tolerances the window's sensitivity study samples σ_e from.
pub const WINDOW_TOLERANCES: &str = "the shipped tolerances";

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
    /// Where `estimate_sd_um` came from: typed, or the sensitivity study.
    pub estimate_sd_source: SigmaESource,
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
            estimate_sd_source: SigmaESource::Typed,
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
            estimate_sd_source: self.estimate_sd_source.clone(),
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
            if field(ui, "estimation error σ_e", &mut self.estimate_sd_um, 0.0..=20.0)
                .on_hover_text("the asymptotic estimate's error on each pair's sum (2 µm: the study's figure for sharp edges)")
                .changed()
            {
                self.estimate_sd_source = SigmaESource::Typed;
            }
            field(ui, "margin m", &mut self.margin_um, 0.0..=50.0)
                .on_hover_text("left on each flank at each grinding, against an overestimate");
            ui.label(format!(
                "σ_e in force {:.2} µm (the method's σ_e {}; the bench's part {bench_sd_um:.2} µm: one test's ramp width, bench accuracy)",
                self.estimate_sd_um.hypot(bench_sd_um),
                self.estimate_sd_source.describe(self.estimate_sd_um)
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

/// A sensitivity study and whether it runs, with its progress (curves solved of all).
pub type SensitivityView<'a> = (
    Option<&'a Result<(Design, Sensitivity), SensitivityRunError>>,
    Option<(usize, usize)>,
);

impl CampaignForm {
    /// The grinding method's sensitivity (SPEC §18.1): *Grinding sensitivity*, the error
    /// against r per pair and clearance, σ_e and *Use this σ_e in the campaign*. True when
    /// the study is asked for.
    pub fn sensitivity_ui(
        &mut self,
        ui: &mut Ui,
        design: &Design,
        (last, running): SensitivityView<'_>,
        height: f32,
    ) -> bool {
        ui.heading("Grinding method's sensitivity");
        ui.label(
            "the asymptotic estimate of each pair's apparent sum minus the true sum (u + 2r), from the model's \
             pressure gains, the offsets calibrated at the design's radii and clearance (the study's Figs 43–44)",
        );
        let mut asked = false;
        ui.horizontal_wrapped(|ui| {
            if let Some((done, total)) = running {
                ui.spinner();
                ui.label(format!("solving the model's curves… {done} of {total}"));
            } else if ui
                .button("Grinding sensitivity")
                .on_hover_text(format!(
                    "every edge at r = 0…10 µm, the clearance ± 2 µm, and σ_e over {SIGMA_E_DRAWS} draws of {WINDOW_TOLERANCES}' radius and clearance"
                ))
                .clicked()
            {
                asked = true;
            }
        });
        match last {
            Some(Ok((studied, s))) => self.sensitivity_result_ui(ui, design, studied, s, height),
            Some(Err(e)) => {
                ui.label(RichText::new(e.to_string()).color(ERROR));
            }
            None => {}
        }
        asked
    }

    /// The study's plot, its σ_e and *Use this σ_e in the campaign* (only while the study
    /// is of the current design).
    fn sensitivity_result_ui(
        &mut self,
        ui: &mut Ui,
        design: &Design,
        studied: &Design,
        s: &Sensitivity,
        height: f32,
    ) {
        let current = studied == design;
        if !current {
            ui.weak("the design changed since: study again");
        }
        sensitivity_plot(ui, s, (height * 0.3).max(160.0));
        let g = &s.sigma_e;
        ui.label(
            RichText::new(format!(
                "σ_e {:.2} µm from the model's sensitivity at the design's tolerances",
                g.sigma_e_um
            ))
            .strong(),
        )
        .on_hover_text(format!(
            "the RMS over {} Latin-hypercube draws of {WINDOW_TOLERANCES}' radius and clearance: a+b RMS {:.2} µm (mean {:.2}), c+d RMS {:.2} µm (mean {:.2})",
            g.draws, g.pair_rms_um[0], g.pair_mean_um[0], g.pair_rms_um[1], g.pair_mean_um[1]
        ));
        let use_it = ui
            .add_enabled(current, egui::Button::new("Use this σ_e in the campaign"))
            .on_hover_text("the campaign's estimation error σ_e becomes this figure, and says so");
        if use_it.clicked() {
            self.estimate_sd_um = g.sigma_e_um;
            self.estimate_sd_source = SigmaESource::Model {
                design: studied.name.clone(),
                tolerances: WINDOW_TOLERANCES.to_string(),
            };
        }
    }
}

/// The error against the edge radius, one line per pair and clearance (a+b solid, c+d
/// dashed), with hover readouts.
fn sensitivity_plot(ui: &mut Ui, s: &Sensitivity, height: f32) {
    let n = s.clearances_um.len();
    let plot = Plot::new("grinding-sensitivity")
        .height(height)
        .x_axis_label("edge radius r, all four edges [µm]")
        .y_axis_label("estimate − true apparent sum [µm]")
        .legend(Legend::default().position(Corner::LeftBottom))
        .allow_scroll(false)
        .label_formatter(|pos: &HoverPosition<'_>| {
            let (name, q) = hover_parts(pos);
            Some(format!("{name}\nr {:.1} µm\nerror {:.2} µm", q.x, q.y))
        });
    let recorder = Recorder::new(
        "Grinding: the asymptotic estimate's error against the edge radius",
        Axis::linear("edge radius r, all four edges [µm]"),
        Axis::linear("estimate − true apparent sum [µm]"),
    );
    show_recorded(ui, plot, recorder, "sensitivity", |p, rec| {
        for (k, c) in s.clearances_um.iter().enumerate() {
            let points = s.at_clearance(*c);
            let rgb = palette::ramp(k, n);
            let design = if (c - s.calibration_clearance_um).abs() < 1e-9 {
                " (the design's)"
            } else {
                ""
            };
            for (pair, name) in [(0, "a+b"), (1, "c+d")] {
                let pts: Vec<[f64; 2]> = points
                    .iter()
                    .map(|q| [q.radius_um, q.error_um[pair]])
                    .collect();
                let name = format!("{name}, clearance {c:.1} µm{design}");
                let series = if pair == 1 {
                    Series::dashed(name, rgb, pts)
                } else {
                    line_of_width(name, rgb, pts, 1.5)
                };
                rec.add(p, series);
            }
        }
    });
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
    let tests: Vec<[f64; 2]> = c
        .sweep
        .iter()
        .map(|p| [p.margin_um, p.tests_per_valve_mean])
        .collect();
    let scrap: Vec<[f64; 2]> = c.sweep.iter().map(|p| [p.margin_um, p.scrap_pct]).collect();
    let plot = Plot::new("campaign-sweep")
        .height((height * 0.25).max(140.0))
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("safety margin m [µm]")
        .y_axis_label("tests per valve · scrap [%]");
    let recorder = Recorder::new(
        "Grinding campaign: tests per valve and scrap against the margin",
        Axis::linear("safety margin m [µm]"),
        Axis::linear("tests per valve · scrap [%]"),
    );
    show_recorded(ui, plot, recorder, "campaign", |p, rec| {
        rec.add(
            p,
            line_of_width("tests per valve (mean)", palette::FLOW, tests, 1.5),
        );
        rec.add(p, line_of_width("scrap [%]", palette::LEAKAGE, scrap, 1.5));
    });
}
