//! The text form of the report of `valve-designer report` (its JSON is `report.rs`).

use std::fmt::Write as _;

use super::bode::opt_at;
use super::report::{CornerReport, Report};

impl Report {
    /// Human-readable text.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Design: {}   (figures per body; spec items for {} bodies)",
            self.design, self.bodies
        );
        let _ = writeln!(s);
        self.geometry_rows(&mut s);
        self.flow_rows(&mut s);
        self.dead_band_and_force_rows(&mut s);
        self.bode_rows(&mut s);
        self.mixability_rows(&mut s);
        self.redundancy_rows(&mut s);
        let _ = writeln!(s);
        self.spec_sheet_text(&mut s);
        self.manufacturing_text(&mut s);
        if let Some(corners) = &self.corners {
            corners_text(&mut s, corners);
        }
        if let Some(a) = &self.allocation {
            let _ = writeln!(s);
            s.push_str(&super::allocation::to_text(&a.0));
        }
        s
    }

    /// The geometry rows: the slots' vertices and the jack's bodies and input load.
    fn geometry_rows(&self, s: &mut String) {
        if let Some(slot) = &self.slot {
            let shape = |slot: &super::report::SlotReport| {
                let vertices: Vec<String> = slot
                    .profile_mm
                    .iter()
                    .map(|v| format!("[{:.3}, {:.3}]", v[0], v[1]))
                    .collect();
                format!("{} × {}: {}", slot.count, slot.shape, vertices.join(" "))
            };
            match &slot.chamber2 {
                None => row(s, "slot, vertices [s, w] (mm)", &shape(slot)),
                Some(c2) => {
                    row(s, "slot of chamber 1 (a, b), [s, w] (mm)", &shape(slot));
                    row(s, "slot of chamber 2 (c, d), [s, w] (mm)", &shape(c2));
                }
            }
        }
        if let Some(j) = &self.jack {
            let body = |b: &super::report::BodyJack| {
                format!(
                    "S1 {} / S2 {} mm², seals {} / {} N",
                    crate::units::format_sig(b.s1_mm2, 5),
                    crate::units::format_sig(b.s2_mm2, 5),
                    crate::units::format_sig(b.seal_friction_n.extension, 3),
                    crate::units::format_sig(b.seal_friction_n.retraction, 3)
                )
            };
            if j.body1 == j.body2 {
                row(s, "jack, each body (ext / ret)", &body(&j.body1));
            } else {
                row(s, "jack, body 1 (ext / ret)", &body(&j.body1));
                row(s, "jack, body 2 (ext / ret)", &body(&j.body2));
            }
            row(
                s,
                "input load: ASSUMED jet angle, spool friction",
                &format!(
                    "{}°, {} N per spool",
                    crate::units::format_sig(j.assumed_jet_angle_deg, 3),
                    crate::units::format_sig(j.assumed_spool_friction_n, 3)
                ),
            );
        }
    }

    /// The flow and pressure rows: speeds, flows, leakage, null and pressure gain.
    fn flow_rows(&self, s: &mut String) {
        row(
            s,
            "no-load speed, extension / retraction",
            &format!(
                "{:.2} / {:.2} mm/s",
                self.no_load_speed_mm_s.extension, self.no_load_speed_mm_s.retraction
            ),
        );
        row(
            s,
            "rated flow Q_N (70 bar, no restriction)",
            &format!("{:.3} L/min", self.rated_flow_70bar_l_min),
        );
        row(
            s,
            "flow at full opening (ports shorted)",
            &format!(
                "{:.3} / {:.3} L/min",
                self.full_open_flow_l_min.extension, self.full_open_flow_l_min.retraction
            ),
        );
        row(
            s,
            "mean flow gain",
            &format!("{:.3} L/min/mm", self.flow_gain_l_min_per_mm),
        );
        row(
            s,
            "restriction alone at supply pressure",
            &opt(self.restriction_flow_l_min, 3, "L/min"),
        );
        row(
            s,
            "%pilot (slot area = restriction area)",
            &opt(self.pct_pilot, 1, "%"),
        );
        row(
            s,
            "max internal leakage",
            &format!(
                "{:.5} L/min at {:.1} %",
                self.max_leakage_l_min, self.max_leakage_at_pct
            ),
        );
        row(
            s,
            "hydraulic null",
            &match &self.hydraulic_null_error {
                Some(e) => format!("— (its solve failed: {e})"),
                None => opt(self.hydraulic_null_pct, 3, "%"),
            },
        );
        row(
            s,
            "equilibrium pressure",
            &opt(self.equilibrium_pressure_bar, 2, "bar"),
        );
        row(
            s,
            "pressure-gain slope at null",
            &opt(self.pressure_gain_slope_bar_per_um, 3, "bar/µm"),
        );
        row(
            s,
            "pressure-gain slope at null",
            &opt(self.pressure_gain_pct_per_pct, 1, "% ΔPmax per % opening"),
        );
    }

    /// The dead-band and force rows: dead bands, seized consumption, rest, back-driving
    /// and stall loads, and the cavitation warning.
    fn dead_band_and_force_rows(&self, s: &mut String) {
        row(
            s,
            "flow dead band (spool)",
            &format!(
                "{:.2} µm (|Q_L| < {:.4} L/min)",
                self.flow_dead_band_um, self.dead_band_threshold_l_min
            ),
        );
        row(
            s,
            "flow-threshold dead band at the lever",
            &format!(
                "{:.3} mm (overlaps {:.3} + threshold {:.3} mm)",
                self.dead_stroke_lever_mm,
                self.dead_stroke_overlap_lever_mm,
                self.dead_stroke_lever_mm - self.dead_stroke_overlap_lever_mm
            ),
        );
        row(
            s,
            "speed-threshold dead band",
            &format!("{:.3} mm at the lever", self.speed_dead_stroke_lever_mm),
        );
        row(
            s,
            "seized-spool consumption",
            &format!("{:.3} L/min", self.seized_consumption_l_min),
        );
        row(
            s,
            "rest force at null (X = 0, ports blocked)",
            &format!("{:.1} N", self.rest_force_at_null_n),
        );
        row(
            s,
            "zero-force opening",
            &match &self.zero_force_opening_error {
                Some(e) => format!("— (its solve failed: {e})"),
                None => opt(self.zero_force_opening_um, 3, "µm"),
            },
        );
        row(
            s,
            "back-driving load, extension / retraction",
            &format!(
                "{:.1} / {:.1} daN",
                self.reversibility_load_dan.extension, self.reversibility_load_dan.retraction
            ),
        );
        row(
            s,
            "stall load, extension / retraction",
            &format!(
                "{:.1} / {:.1} daN",
                self.stall_load_dan.extension, self.stall_load_dan.retraction
            ),
        );
        if self.cavitation_warning {
            row(
                s,
                "WARNING",
                "a chamber drops below −1 bar gauge (cavitation)",
            );
        }
    }

    /// The closed loop's rows: the Bode check against its template, margins, small
    /// amplitude.
    fn bode_rows(&self, s: &mut String) {
        let Some(b) = &self.bode else { return };
        row(s, "closed-loop model", &b.model);
        row(
            s,
            "Bode vs template",
            &format!(
                "{}{}: {}",
                b.template,
                if b.template_provisional {
                    " (provisional)"
                } else {
                    ""
                },
                if b.pass { "PASS" } else { "FAIL" }
            ),
        );
        row(
            s,
            "worst gain margin",
            &opt_at(b.worst_gain_margin_db, b.worst_gain_margin_at_hz, "dB"),
        );
        row(
            s,
            "worst phase margin",
            &opt_at(b.worst_phase_margin_deg, b.worst_phase_margin_at_hz, "°"),
        );
        row(
            s,
            "small-amplitude response (0.35 mm p-p, 1 Hz)",
            &format!("{:.1} %", b.small_amplitude_pct),
        );
    }

    /// The mixability rows: the speed reference and the worst speed difference.
    fn mixability_rows(&self, s: &mut String) {
        let Some(m) = &self.mixability else { return };
        // The shipped reference's name already says it is a model stand-in.
        let kind = m.reference_kind.as_str();
        let reference = match kind.strip_prefix("model stand-in ") {
            Some(rest) if m.reference.contains("model stand-in") => {
                format!("{} {rest}", m.reference)
            }
            _ => format!("{} ({kind})", m.reference),
        };
        row(s, "mixability reference", &reference);
        row(
            s,
            "mixability worst |Δv|",
            &format!(
                "{:.2} mm/s at {:.1} % → {}",
                m.max_abs_dv_mm_s,
                m.at_opening_pct,
                if m.pass { "PASS" } else { "FAIL" }
            ),
        );
    }

    /// The tandem's rows: desynchronisation, fight force, one circuit lost, seized cases.
    fn redundancy_rows(&self, s: &mut String) {
        let Some(r) = &self.redundancy else { return };
        row(
            s,
            "tandem: desynchronisation at the lever",
            &r.desync_lever_um.map_or_else(
                || "— (a body has no zero-force opening)".to_string(),
                |d| format!("{d:.2} µm (δ = {:.1} µm at the spool)", r.desync_um),
            ),
        );
        row(
            s,
            "tandem: fight force at δ",
            &r.fight_force_n
                .map_or_else(|| "—".to_string(), |f| format!("{f:.1} N")),
        );
        row(
            s,
            "tandem: no-load speed, extension / retraction",
            &format!(
                "{:.2} / {:.2} mm/s",
                r.tandem_no_load_speed_mm_s.extension, r.tandem_no_load_speed_mm_s.retraction
            ),
        );
        let l = &r.one_body_lost;
        row(
            s,
            "one circuit lost: no-load speed ext / ret",
            &format!(
                "{:.2} / {:.2} mm/s",
                l.no_load_speed_mm_s.extension, l.no_load_speed_mm_s.retraction
            ),
        );
        row(
            s,
            "one circuit lost: back-driving load ext / ret",
            &format!(
                "{:.1} / {:.1} daN",
                l.reversibility_load_dan.extension, l.reversibility_load_dan.retraction
            ),
        );
        row(
            s,
            "seized consumption, cases 3 / 4 / mean",
            &format!(
                "{:.3} / {:.3} / {:.3} L/min{}",
                r.seized_case3_l_min,
                r.seized_case4_l_min,
                r.seized_mean_l_min,
                if r.backup_assumed {
                    " (no [backup]: SPEC defaults assumed)"
                } else {
                    ""
                }
            ),
        );
        if !r.degraded_null_exists {
            row(
                s,
                "FINDING",
                "main spool seized: the degraded loop has no null (runs one way)",
            );
        }
    }

    /// The specification sheet: one entry per item, with its reading, reason, other
    /// readings and what it takes to pass.
    fn spec_sheet_text(&self, s: &mut String) {
        let _ = writeln!(s, "Specification sheet");
        for r in &self.spec {
            let _ = writeln!(
                s,
                "  [{:^12}] {:<44} {:<22} required {}",
                r.status, r.item, r.value_text, r.requirement
            );
            let _ = writeln!(s, "{:17}reading: {}", "", r.reading);
            let _ = writeln!(s, "{:17}why: {}", "", r.reason);
            for o in &r.other_readings {
                let _ = writeln!(
                    s,
                    "{:17}other reading, {}: {} {}",
                    "",
                    o.label,
                    o.value_text,
                    o.pass
                        .map_or("(not computed)", |p| if p { "PASS" } else { "FAIL" })
                );
            }
            if let Some(t) = &r.to_pass_text {
                let _ = writeln!(s, "{:17}to pass: {t}", "");
            }
        }
    }

    /// The manufacturing rules' warnings, or "all met".
    fn manufacturing_text(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "\nManufacturing rules (warnings; limits with the spec limits)"
        );
        if self.manufacturing_warnings.is_empty() {
            let _ = writeln!(s, "  all met");
        }
        for w in &self.manufacturing_warnings {
            let _ = writeln!(s, "  [  WARNING   ] {}", w.text);
        }
    }
}

/// One row of the figures: the label padded to its column, then the value.
fn row(s: &mut String, label: &str, value: &str) {
    let _ = writeln!(s, "  {label:<44} {value}");
}

/// An optional figure with `digits` decimals and its unit, or "—".
fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.digits$} {unit}"))
}

/// The corners' table: one row per item, one column per corner (verdict and value).
fn corners_text(s: &mut String, corners: &[CornerReport]) {
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Specification sheet at the temperature corners (MIL-H-83282)"
    );
    let _ = write!(s, "  {:<52}", "item");
    for c in corners {
        let head = crate::analysis::corners::corner_heading(c.temperature_c, c.design_oil);
        let _ = write!(s, " {head:<24}");
    }
    let _ = writeln!(s);
    let Some(first) = corners.first() else { return };
    for (k, row) in first.spec.iter().enumerate() {
        let _ = write!(s, "  {:<52}", row.item);
        for c in corners {
            let cell = c.spec.get(k).filter(|r| r.id == row.id).map_or_else(
                || "—".to_string(),
                |r| {
                    let value = r.value.map_or_else(
                        || "—".to_string(),
                        |v| format!("{} {}", crate::units::format_sig(v, 4), r.unit),
                    );
                    format!("{} {}", r.status, value.trim_end())
                },
            );
            let _ = write!(s, " {cell:<24}");
        }
        let _ = writeln!(s);
    }
    let verdicts: Vec<&str> = corners
        .iter()
        .map(|c| if c.pass { "PASS" } else { "FAIL" })
        .collect();
    let _ = writeln!(s, "  {:<52} {}", "whole sheet", verdicts.join(" / "));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::solver::SolveError;

    #[test]
    fn a_figure_whose_solve_failed_says_why_in_the_text_and_the_json() {
        let design = crate::design::presets::default_design();
        let servo = design.to_servo().expect("valid");
        let mut analysis = crate::analysis::analyze(
            &servo,
            None,
            None,
            &crate::analysis::AnalysisOptions::default(),
        )
        .expect("analyses");
        let report = |a: &crate::analysis::Analysis| {
            Report::new(&design.name, servo.valve.x_max_m, 2, a, None)
        };
        let plain = report(&analysis);
        assert!(!plain.to_text().contains("solve failed"));
        assert!(!plain.to_json().contains("_error"));
        analysis.figures.zero_force_opening_m = None;
        analysis.figures.zero_force_opening_error = Some(SolveError::NotFinite);
        analysis.figures.hydraulic_null_m = None;
        analysis.figures.hydraulic_null_error = Some(SolveError::NotFinite);
        let failed = report(&analysis);
        let text = failed.to_text();
        for label in ["zero-force opening", "hydraulic null"] {
            let line = text
                .lines()
                .find(|l| l.trim_start().starts_with(label))
                .unwrap_or_else(|| panic!("{label}: {text}"));
            assert!(
                line.ends_with("— (its solve failed: non-finite value while solving)"),
                "{line}"
            );
        }
        let json: serde_json::Value = serde_json::from_str(&failed.to_json()).expect("JSON");
        assert_eq!(
            json["zero_force_opening_error"],
            "non-finite value while solving"
        );
        assert_eq!(
            json["hydraulic_null_error"],
            "non-finite value while solving"
        );
    }
}
