//! The exploration tab's inverse slot design (SPEC §14): segments, free or equally
//! spaced vertices, the manufacturing limits; on a worker with progress in model
//! evaluations and cancel; the best rectangle, trapezoid and m-segment profile side by
//! side with their curves over the reference band, each applicable as one undoable edit.

use egui::{Grid, RichText, Ui};

use crate::analysis::SpecLimits;
use crate::analysis::explore::inverse::{
    Candidate, InverseOptions, InverseResult, MAX_SEGMENTS, Manufacturing,
};
use crate::export::figure::curves::OPENING_AXIS;
use crate::export::figure::model::{Axis, Series};
use crate::palette;
use crate::ui::figure_plot::{Recorder, line_of_width, show_recorded, zip};
use crate::ui::plots::{ReferenceBand, opening_plot};
use crate::ui::tools::exploration::ExploreAction;
use crate::ui::tools::explore::Tool;
pub use crate::ui::tools::inverse::InverseOutput;
use crate::ui::widgets::color;
use crate::units::m_s_to_mm_s;

/// The inverse design's settings (the spec limits in force give its targets).
pub struct InversePanel {
    /// Segments m of the profile.
    pub segments: usize,
    /// Inner vertices free along s.
    pub free_vertices: bool,
    /// Manufacturing limits.
    pub manufacturing: Manufacturing,
    /// Design the adapted pair (SPEC §17, E20): chamber 2's slot = each candidate / α.
    pub adapted: bool,
}

impl Default for InversePanel {
    fn default() -> Self {
        Self {
            segments: 3,
            free_vertices: false,
            manufacturing: Manufacturing::default(),
            adapted: false,
        }
    }
}

impl InversePanel {
    /// The options of a run with these settings under the spec `limits`.
    #[must_use]
    pub fn options(&self, limits: &SpecLimits) -> InverseOptions {
        InverseOptions {
            free_vertices: self.free_vertices,
            limits: self.manufacturing,
            adapted: self.adapted,
            ..InverseOptions::from_limits(limits, self.segments)
        }
    }

    /// The settings row.
    pub fn controls_ui(&mut self, ui: &mut Ui, limits: &SpecLimits) {
        ui.horizontal_wrapped(|ui| {
            let l = ui.label("segments m");
            ui.add(egui::DragValue::new(&mut self.segments).range(1..=MAX_SEGMENTS))
                .labelled_by(l.id);
            ui.checkbox(
                &mut self.free_vertices,
                "free vertices (else equally spaced)",
            );
            ui.checkbox(
                &mut self.adapted,
                "adapted pair (chamber 2 = chamber 1 / α)",
            )
            .on_hover_text(
                "SPEC §17, E20: each candidate is chamber 1's slot and chamber 2's is it with \
                     every width divided by α = S1/S2; the min width holds for chamber 2's",
            );
            let m = &mut self.manufacturing;
            let l = ui.label("min width");
            ui.add(
                egui::DragValue::new(&mut m.min_width_mm)
                    .range(0.01..=2.0)
                    .speed(0.005)
                    .suffix(" mm"),
            )
            .labelled_by(l.id);
            let l = ui.label("max |dw/ds|");
            ui.add(
                egui::DragValue::new(&mut m.max_slope)
                    .range(0.1..=50.0)
                    .speed(0.05),
            )
            .labelled_by(l.id);
            let l = ui.label("min segment");
            ui.add(
                egui::DragValue::new(&mut m.min_segment_mm)
                    .range(0.0..=1.0)
                    .speed(0.005)
                    .suffix(" mm"),
            )
            .labelled_by(l.id);
        });
        ui.weak(format!(
            "σ sized for the seized consumption {:.1} L/min; no-load speeds in {:.0}…{:.0} mm/s (the spec limits)",
            limits.seized_consumption_max_l_min,
            limits.no_load_speed_min_mm_s,
            limits.no_load_speed_max_mm_s
        ));
    }
}

/// The three candidates side by side and their curves over the reference band.
pub fn results_ui(
    ui: &mut Ui,
    o: &InverseOutput,
    limits: &SpecLimits,
    x_max_mm: f64,
    height: f32,
) -> Option<ExploreAction> {
    let r = &o.result;
    let action = candidates_ui(ui, r, limits.mixability_max_mm_s);
    ui.label(format!(
        "profile vertices [s, w] (mm): {} · {} model evaluations{}",
        r.profile
            .profile_mm
            .iter()
            .map(|v| format!("[{:.3}, {:.3}]", v[0], v[1]))
            .collect::<Vec<_>>()
            .join(" "),
        r.evaluations,
        crate::analysis::explore::solve_failures_note(r.solve_failures)
    ));
    plot_ui(
        ui,
        o,
        x_max_mm,
        ui.available_height().min(height).max(200.0),
    );
    action
}

/// The three candidates' table (each with its buildable σ when it has one), a
/// worst |Δv| under `tol_mm_s` green; the candidate asked to be applied.
fn candidates_ui(ui: &mut Ui, r: &InverseResult, tol_mm_s: f64) -> Option<ExploreAction> {
    let mut action = None;
    let rows: [(&str, &str, &Candidate); 3] = [
        ("rectangle", "Apply rectangle", &r.rectangle),
        ("trapezoid", "Apply trapezoid", &r.trapezoid),
        ("profile", "Apply profile", &r.profile),
    ];
    Grid::new("inverse-results")
        .striped(true)
        .num_columns(7)
        .show(ui, |ui| {
            for h in [
                "slot",
                "worst |Δv| [mm/s]",
                "at [%]",
                "S_max [mm²]",
                "σ [mm]",
                "no-load ext / ret [mm/s]",
                "",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for (name, apply, c) in rows {
                let label = if name == "profile" {
                    format!("{}-segment profile", r.segments)
                } else {
                    name.to_string()
                };
                ui.label(label);
                if candidate_row(ui, c, tol_mm_s, apply) {
                    action = Some(ExploreAction::Apply(
                        Tool::Inverse,
                        Box::new(c.design.clone()),
                    ));
                }
                if let Some(b) = &c.buildable
                    && buildable_row(ui, b, tol_mm_s, name)
                {
                    action = Some(ExploreAction::Apply(
                        Tool::Inverse,
                        Box::new(b.design.clone()),
                    ));
                }
            }
        });
    action
}

/// One candidate's cells after its name: worst |Δv| (green under `tol_mm_s`), where,
/// S_max, σ, the no-load speeds (red out of the band) and its Apply button (labelled
/// `apply`), then the row's end; true when Apply was clicked.
fn candidate_row(ui: &mut Ui, c: &Candidate, tol_mm_s: f64, apply: &str) -> bool {
    let dv = RichText::new(format!("{:.2}", c.worst_dv_mm_s));
    ui.label(if c.worst_dv_mm_s < tol_mm_s {
        dv.color(color(palette::PASS))
    } else {
        dv.color(color(palette::FAIL))
    });
    ui.label(format!("{:.1}", c.at_opening_pct));
    ui.label(format!("{:.3}", c.design.full_open_area_mm2()));
    ui.label(c.sigma_mm.map_or("none".to_string(), |s| format!("{s:.3}")));
    let speeds = RichText::new(format!("{:.1} / {:.1}", c.speeds_mm_s.0, c.speeds_mm_s.1));
    ui.label(if c.in_band {
        speeds
    } else {
        speeds.color(color(palette::FAIL))
    });
    let clicked = ui
        .button(apply)
        .on_hover_text("Make this slot (and its σ) the design: one undoable edit")
        .clicked();
    ui.end_row();
    clicked
}

/// The row under candidate `name` with σ rounded to the manufacturing step (`b`):
/// the same cells (σ's bore for σ) and its own Apply; true when Apply was clicked.
fn buildable_row(ui: &mut Ui, b: &Candidate, tol_mm_s: f64, name: &str) -> bool {
    ui.weak("  with σ buildable");
    let dv = RichText::new(format!("{:.2}", b.worst_dv_mm_s));
    ui.label(if b.worst_dv_mm_s < tol_mm_s {
        dv.color(color(palette::PASS))
    } else {
        dv.color(color(palette::FAIL))
    });
    ui.label(format!("{:.1}", b.at_opening_pct));
    ui.label(format!("{:.3}", b.design.full_open_area_mm2()));
    ui.label(format!("{}", b.design.restriction.diameter_mm))
        .on_hover_text("σ rounded to the manufacturing rules' step (Limits)");
    let speeds = RichText::new(format!("{:.1} / {:.1}", b.speeds_mm_s.0, b.speeds_mm_s.1));
    ui.label(if b.in_band {
        speeds
    } else {
        speeds.color(color(palette::FAIL))
    });
    let clicked = ui
        .button(format!("Apply buildable {name}"))
        .on_hover_text("this slot with the buildable σ: one undoable edit")
        .clicked();
    ui.end_row();
    clicked
}

fn plot_ui(ui: &mut Ui, o: &InverseOutput, x_max_mm: f64, height: f32) {
    let ReferenceBand {
        xs,
        lo,
        hi,
        tol_mm_s: tol,
    } = &o.band;
    let tol = *tol;
    let names = [
        "rectangle".to_string(),
        "trapezoid".to_string(),
        format!("{}-segment profile", o.result.segments),
    ];
    let colours = [palette::RETRACTION, palette::DP, palette::SPEED];
    let plot = opening_plot(
        "inverse",
        "jack speed v [mm/s]  (+ extension)",
        "mm/s",
        x_max_mm,
        height,
    );
    let recorder = Recorder::new(
        format!("Inverse design against {}", o.reference.name),
        Axis::linear(OPENING_AXIS),
        Axis::linear("jack speed v [mm/s]  (+ extension)"),
    );
    show_recorded(ui, plot, recorder, "inverse design", |plot_ui, rec| {
        rec.add(
            plot_ui,
            Series::band(
                format!("±{tol} mm/s mixability band"),
                palette::BAND,
                xs,
                lo,
                hi,
            ),
        );
        let mid: Vec<f64> = lo.iter().map(|l| l + tol).collect();
        rec.add(
            plot_ui,
            Series::dashed(
                format!("reference: {}", o.reference.name),
                palette::REFERENCE,
                zip(xs, &mid),
            ),
        );
        for k in 0..3 {
            let v: Vec<f64> = o.speeds_m_s[k].iter().map(|v| m_s_to_mm_s(*v)).collect();
            rec.add(
                plot_ui,
                line_of_width(
                    names[k].clone(),
                    colours[k],
                    zip(&o.opening_pct, &v),
                    if k == 2 { 2.0 } else { 1.2 },
                ),
            );
        }
    });
}
