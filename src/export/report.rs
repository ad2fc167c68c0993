//! The report of `valve-designer report`: every derived figure and the spec sheet in
//! engineering units, as JSON (stable keys) or text.

use std::fmt::Write as _;

use serde::Serialize;

pub use super::bode::{BodeRow, BodeSummary, BodeTable};

use super::bode::opt_at;
use crate::analysis::{Analysis, SpeedReference};
use crate::units::{m_s_to_mm_s, m_to_mm, m_to_um, m3_s_to_l_min, n_to_dan, pa_to_bar};

pub use super::Directions;

/// Mixability part of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MixabilityReport {
    /// Reference name.
    pub reference: String,
    /// Where the reference comes from (a model stand-in is never called measured).
    pub reference_kind: String,
    /// Worst |Δv| (mm/s).
    pub max_abs_dv_mm_s: f64,
    /// Opening of the worst |Δv| (% of x_max).
    pub at_opening_pct: f64,
    /// |Δv| below the bound at every compared opening.
    pub pass: bool,
    /// The bound (mm/s).
    pub tolerance_mm_s: f64,
    /// Openings compared.
    pub compared_points: usize,
}

/// One spec sheet line.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpecRow {
    /// Stable identifier.
    pub id: String,
    /// Item text.
    pub item: String,
    /// Value in `unit`, `null` when not computed.
    pub value: Option<f64>,
    /// Unit of `value`.
    pub unit: String,
    /// Value as shown, with unit.
    pub value_text: String,
    /// Requirement text.
    pub requirement: String,
    /// `true`/`false`, `null` when not computed.
    pub pass: Option<bool>,
    /// `PASS`, `FAIL` or `not computed`.
    pub status: String,
}

/// Solver health of the analysis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolverReport {
    /// Operating points solved on the grid.
    pub solves: usize,
    /// Of which by the bracketed fallback.
    pub bracketed: usize,
    /// Largest residual / tolerance (≤ 1 converged).
    pub worst_residual_ratio: f64,
}

/// The whole report, one body unless a key says otherwise. Keys carry their units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Design name.
    pub design: String,
    /// Bodies of the tandem jack counted in the spec sheet's 2-body items.
    pub bodies: u32,
    /// No-load speeds at full opening (mm/s).
    pub no_load_speed_mm_s: Directions,
    /// Load flow at full opening, ports shorted (L/min).
    pub full_open_flow_l_min: Directions,
    /// Mean flow gain `Q_L(x_max)/x_max` (L/min per mm of opening).
    pub flow_gain_l_min_per_mm: f64,
    /// Restriction alone at the full supply drop (L/min), `null` without restriction.
    pub restriction_flow_l_min: Option<f64>,
    /// %pilot (SPEC E11), `null` without restriction.
    pub pct_pilot: Option<f64>,
    /// Largest internal leakage, one body (L/min).
    pub max_leakage_l_min: f64,
    /// Opening of the largest leakage (%).
    pub max_leakage_at_pct: f64,
    /// Hydraulic null (% of x_max).
    pub hydraulic_null_pct: Option<f64>,
    /// Pressure in both chambers at the null (bar).
    pub equilibrium_pressure_bar: Option<f64>,
    /// Pressure-gain slope at null (bar/µm).
    pub pressure_gain_slope_bar_per_um: Option<f64>,
    /// Pressure-gain slope at null (% ΔP_max per % opening).
    pub pressure_gain_pct_per_pct: Option<f64>,
    /// Flow dead band at the spool (µm).
    pub flow_dead_band_um: f64,
    /// Dead-band threshold on |Q_L| (L/min).
    pub dead_band_threshold_l_min: f64,
    /// Dead stroke at the lever (mm).
    pub dead_stroke_lever_mm: f64,
    /// Its overlap part (mm): the lapped travel × G; the rest is the threshold part.
    pub dead_stroke_overlap_lever_mm: f64,
    /// Speed-based dead stroke at the lever (mm): the band where |v| is below the spec
    /// limits' speed threshold at the design load.
    pub speed_dead_stroke_lever_mm: f64,
    /// Seized-spool consumption (L/min).
    pub seized_consumption_l_min: f64,
    /// Load at which the jack is back-driven at full opening, one body (daN).
    pub reversibility_load_dan: Directions,
    /// Load at which the jack stops at full opening, one body (daN).
    pub stall_load_dan: Directions,
    /// A chamber drops below −1 bar gauge somewhere on the speed curve.
    pub cavitation_warning: bool,
    /// Mixability against the reference.
    pub mixability: Option<MixabilityReport>,
    /// The closed-loop summary (Bode against the template, small amplitude).
    pub bode: Option<BodeSummary>,
    /// The tandem and its degraded modes (SPEC §13).
    pub redundancy: Option<super::redundancy::RedundancySummary>,
    /// The slot's shape (set with [`Report::with_slot`]).
    pub slot: Option<SlotReport>,
    /// The specification sheet.
    pub spec: Vec<SpecRow>,
    /// The sheet at the temperature corners (SPEC §15), when asked for
    /// ([`Report::with_corners`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corners: Option<Vec<CornerReport>>,
    /// The manufacturing rules the design breaks (SPEC §16; warnings, not sheet items):
    /// `rule` and `text`.
    pub manufacturing_warnings: Vec<crate::analysis::spec::manufacturing::RuleWarning>,
    /// The tolerance allocation (SPEC §16), when asked for (`report --allocate`): the keys
    /// of `allocate --format json`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allocation: Option<super::allocation::AllocationReport>,
    /// Solver health.
    pub solver: SolverReport,
}

impl From<&crate::analysis::spec::SpecItem> for SpecRow {
    fn from(s: &crate::analysis::spec::SpecItem) -> Self {
        Self {
            id: s.id.to_string(),
            item: s.item.clone(),
            value: s.value,
            unit: s.unit.to_string(),
            value_text: s.value_text.clone(),
            requirement: s.requirement.clone(),
            pass: s.verdict.passed(),
            status: s.verdict.badge().to_string(),
        }
    }
}

/// The sheet at one temperature corner (SPEC §15).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CornerReport {
    /// Oil temperature (°C); `null` for a design oil outside MIL-H-83282's table.
    pub temperature_c: Option<f64>,
    /// Whether this is the design's own oil.
    pub design_oil: bool,
    /// Every item that passes.
    pub pass: bool,
    /// The whole sheet.
    pub spec: Vec<SpecRow>,
}

/// The slot: its shape, count, vertices `[s, w]` (mm) and full-open area.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlotReport {
    /// `rectangle`, `trapezoid` or `profile` (SPEC §3, §14).
    pub shape: &'static str,
    /// Slots per edge.
    pub count: u32,
    /// Vertices `[s, w]` (mm): a trapezoid's two, a profile's all.
    pub profile_mm: Vec<[f64; 2]>,
    /// Full-open area of all slots (mm²).
    pub full_open_area_mm2: f64,
}

impl SlotReport {
    /// The slot of `design`.
    #[must_use]
    pub fn new(design: &crate::design::Design) -> Self {
        let p = design.slot.as_profile();
        let shape = if design.slot.profile_mm.is_some() {
            "profile"
        } else if p.len() == 2 && p[0][1] == p[1][1] {
            "rectangle"
        } else {
            "trapezoid"
        };
        Self {
            shape,
            count: design.slot.count,
            profile_mm: p,
            full_open_area_mm2: design.full_open_area_mm2(),
        }
    }
}

impl Report {
    /// The report with the slot of `design`.
    #[must_use]
    pub fn with_slot(mut self, design: &crate::design::Design) -> Self {
        self.slot = Some(SlotReport::new(design));
        self
    }

    /// Builds the report of an analysis.
    #[must_use]
    pub fn new(
        design_name: &str,
        x_max_m: f64,
        bodies: u32,
        analysis: &Analysis,
        reference: Option<&SpeedReference>,
    ) -> Self {
        let f = &analysis.figures;
        let pct = |x: f64| 100.0 * x / x_max_m;
        Self {
            design: design_name.to_string(),
            bodies,
            no_load_speed_mm_s: Directions {
                extension: m_s_to_mm_s(f.no_load_speed_extension_m_s),
                retraction: m_s_to_mm_s(f.no_load_speed_retraction_m_s),
            },
            full_open_flow_l_min: Directions {
                extension: m3_s_to_l_min(f.full_open_flow_extension_m3_s),
                retraction: m3_s_to_l_min(f.full_open_flow_retraction_m3_s),
            },
            flow_gain_l_min_per_mm: m3_s_to_l_min(f.flow_gain_slope_m2_s) / 1e3,
            restriction_flow_l_min: f.restriction_flow_m3_s.map(m3_s_to_l_min),
            pct_pilot: f.pct_pilot,
            max_leakage_l_min: m3_s_to_l_min(f.max_leakage_m3_s),
            max_leakage_at_pct: pct(f.max_leakage_at_m),
            hydraulic_null_pct: f.hydraulic_null_m.map(pct),
            equilibrium_pressure_bar: f.equilibrium_pressure_pa.map(pa_to_bar),
            pressure_gain_slope_bar_per_um: f.pressure_gain_slope_pa_m.map(|s| pa_to_bar(s) * 1e-6),
            pressure_gain_pct_per_pct: f.pressure_gain_pct_per_pct,
            flow_dead_band_um: m_to_um(f.flow_dead_band_m),
            dead_band_threshold_l_min: m3_s_to_l_min(f.dead_band_threshold_m3_s),
            dead_stroke_lever_mm: m_to_mm(f.dead_stroke_lever_m),
            dead_stroke_overlap_lever_mm: m_to_mm(f.dead_stroke_overlap_lever_m),
            speed_dead_stroke_lever_mm: m_to_mm(f.speed_dead_stroke_lever_m),
            seized_consumption_l_min: m3_s_to_l_min(f.seized_consumption_m3_s),
            reversibility_load_dan: Directions {
                extension: n_to_dan(f.reversibility_load_extension_n),
                retraction: n_to_dan(f.reversibility_load_retraction_n),
            },
            stall_load_dan: Directions {
                extension: n_to_dan(f.stall_load_extension_n),
                retraction: n_to_dan(f.stall_load_retraction_n),
            },
            cavitation_warning: f.cavitation,
            mixability: analysis.mixability.as_ref().zip(reference).map(|(m, r)| {
                MixabilityReport {
                    reference: r.name.clone(),
                    reference_kind: r.kind.label().to_string(),
                    max_abs_dv_mm_s: m_s_to_mm_s(m.max_abs_dv_m_s),
                    at_opening_pct: m.at_opening_pct,
                    pass: m.pass,
                    tolerance_mm_s: m_s_to_mm_s(m.tolerance_m_s),
                    compared_points: m.compared_points,
                }
            }),
            bode: None,
            redundancy: None,
            slot: None,
            spec: analysis.spec.iter().map(SpecRow::from).collect(),
            corners: None,
            manufacturing_warnings: Vec::new(),
            allocation: None,
            solver: SolverReport {
                solves: analysis.curves.stats.solves,
                bracketed: analysis.curves.stats.bracketed,
                worst_residual_ratio: analysis.curves.stats.worst_residual_ratio,
            },
        }
    }

    /// The first report key whose value is NaN or infinite, if any. The CLI refuses to
    /// print a report with one (no NaN may reach the user).
    #[must_use]
    pub fn non_finite_key(&self) -> Option<String> {
        let mut values: Vec<(String, f64)> = vec![
            (
                "no_load_speed_mm_s.extension".into(),
                self.no_load_speed_mm_s.extension,
            ),
            (
                "no_load_speed_mm_s.retraction".into(),
                self.no_load_speed_mm_s.retraction,
            ),
            (
                "full_open_flow_l_min.extension".into(),
                self.full_open_flow_l_min.extension,
            ),
            (
                "full_open_flow_l_min.retraction".into(),
                self.full_open_flow_l_min.retraction,
            ),
            ("flow_gain_l_min_per_mm".into(), self.flow_gain_l_min_per_mm),
            ("max_leakage_l_min".into(), self.max_leakage_l_min),
            ("max_leakage_at_pct".into(), self.max_leakage_at_pct),
            ("flow_dead_band_um".into(), self.flow_dead_band_um),
            (
                "dead_band_threshold_l_min".into(),
                self.dead_band_threshold_l_min,
            ),
            ("dead_stroke_lever_mm".into(), self.dead_stroke_lever_mm),
            (
                "dead_stroke_overlap_lever_mm".into(),
                self.dead_stroke_overlap_lever_mm,
            ),
            (
                "speed_dead_stroke_lever_mm".into(),
                self.speed_dead_stroke_lever_mm,
            ),
            (
                "seized_consumption_l_min".into(),
                self.seized_consumption_l_min,
            ),
            (
                "reversibility_load_dan.extension".into(),
                self.reversibility_load_dan.extension,
            ),
            (
                "reversibility_load_dan.retraction".into(),
                self.reversibility_load_dan.retraction,
            ),
            (
                "stall_load_dan.extension".into(),
                self.stall_load_dan.extension,
            ),
            (
                "stall_load_dan.retraction".into(),
                self.stall_load_dan.retraction,
            ),
        ];
        let optional = [
            ("restriction_flow_l_min", self.restriction_flow_l_min),
            ("pct_pilot", self.pct_pilot),
            ("hydraulic_null_pct", self.hydraulic_null_pct),
            ("equilibrium_pressure_bar", self.equilibrium_pressure_bar),
            (
                "pressure_gain_slope_bar_per_um",
                self.pressure_gain_slope_bar_per_um,
            ),
            ("pressure_gain_pct_per_pct", self.pressure_gain_pct_per_pct),
        ];
        values.extend(
            optional
                .iter()
                .filter_map(|(k, v)| v.map(|v| ((*k).to_string(), v))),
        );
        if let Some(b) = &self.bode {
            values.push(("bode.small_amplitude_pct".into(), b.small_amplitude_pct));
        }
        if let Some(m) = &self.mixability {
            values.push(("mixability.max_abs_dv_mm_s".into(), m.max_abs_dv_mm_s));
            values.push(("mixability.at_opening_pct".into(), m.at_opening_pct));
        }
        for r in &self.spec {
            if let Some(v) = r.value {
                values.push((format!("spec.{}", r.id), v));
            }
        }
        values
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| k)
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: the report is plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a Report always serialises")
    }

    /// Human-readable text.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let opt = |v: Option<f64>, digits: usize, unit: &str| {
            v.map_or_else(|| "—".to_string(), |v| format!("{v:.digits$} {unit}"))
        };
        let _ = writeln!(
            s,
            "Design: {}   (figures per body; spec items for {} bodies)",
            self.design, self.bodies
        );
        let _ = writeln!(s);
        let mut row = |label: &str, value: String| {
            let _ = writeln!(s, "  {label:<44} {value}");
        };
        if let Some(slot) = &self.slot {
            let vertices: Vec<String> = slot
                .profile_mm
                .iter()
                .map(|v| format!("[{:.3}, {:.3}]", v[0], v[1]))
                .collect();
            row(
                "slot, vertices [s, w] (mm)",
                format!("{} × {}: {}", slot.count, slot.shape, vertices.join(" ")),
            );
        }
        row(
            "no-load speed, extension / retraction",
            format!(
                "{:.2} / {:.2} mm/s",
                self.no_load_speed_mm_s.extension, self.no_load_speed_mm_s.retraction
            ),
        );
        row(
            "flow at full opening (ports shorted)",
            format!(
                "{:.3} / {:.3} L/min",
                self.full_open_flow_l_min.extension, self.full_open_flow_l_min.retraction
            ),
        );
        row(
            "mean flow gain",
            format!("{:.3} L/min/mm", self.flow_gain_l_min_per_mm),
        );
        row(
            "restriction alone at supply pressure",
            opt(self.restriction_flow_l_min, 3, "L/min"),
        );
        row(
            "%pilot (slot area = restriction area)",
            opt(self.pct_pilot, 1, "%"),
        );
        row(
            "max internal leakage",
            format!(
                "{:.5} L/min at {:.1} %",
                self.max_leakage_l_min, self.max_leakage_at_pct
            ),
        );
        row("hydraulic null", opt(self.hydraulic_null_pct, 3, "%"));
        row(
            "equilibrium pressure",
            opt(self.equilibrium_pressure_bar, 2, "bar"),
        );
        row(
            "pressure-gain slope at null",
            opt(self.pressure_gain_slope_bar_per_um, 3, "bar/µm"),
        );
        row(
            "pressure-gain slope at null",
            opt(self.pressure_gain_pct_per_pct, 1, "% ΔPmax per % opening"),
        );
        row(
            "flow dead band (spool)",
            format!(
                "{:.2} µm (|Q_L| < {:.4} L/min)",
                self.flow_dead_band_um, self.dead_band_threshold_l_min
            ),
        );
        row(
            "dead stroke at the lever",
            format!(
                "{:.3} mm (overlaps {:.3} + threshold {:.3} mm)",
                self.dead_stroke_lever_mm,
                self.dead_stroke_overlap_lever_mm,
                self.dead_stroke_lever_mm - self.dead_stroke_overlap_lever_mm
            ),
        );
        row(
            "speed-based dead stroke",
            format!("{:.3} mm at the lever", self.speed_dead_stroke_lever_mm),
        );
        row(
            "seized-spool consumption",
            format!("{:.3} L/min", self.seized_consumption_l_min),
        );
        row(
            "reversibility load, extension / retraction",
            format!(
                "{:.1} / {:.1} daN",
                self.reversibility_load_dan.extension, self.reversibility_load_dan.retraction
            ),
        );
        row(
            "stall load, extension / retraction",
            format!(
                "{:.1} / {:.1} daN",
                self.stall_load_dan.extension, self.stall_load_dan.retraction
            ),
        );
        if self.cavitation_warning {
            row(
                "WARNING",
                "a chamber drops below −1 bar gauge (cavitation)".to_string(),
            );
        }
        if let Some(b) = &self.bode {
            row("closed-loop model", b.model.clone());
            row(
                "Bode vs template",
                format!(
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
                "worst gain margin",
                opt_at(b.worst_gain_margin_db, b.worst_gain_margin_at_hz, "dB"),
            );
            row(
                "worst phase margin",
                opt_at(b.worst_phase_margin_deg, b.worst_phase_margin_at_hz, "°"),
            );
            row(
                "small-amplitude response (0.35 mm p-p, 1 Hz)",
                format!("{:.1} %", b.small_amplitude_pct),
            );
        }
        if let Some(m) = &self.mixability {
            // The shipped reference's name already says it is a model stand-in.
            let kind = m.reference_kind.as_str();
            let reference = match kind.strip_prefix("model stand-in ") {
                Some(rest) if m.reference.contains("model stand-in") => {
                    format!("{} {rest}", m.reference)
                }
                _ => format!("{} ({kind})", m.reference),
            };
            row("mixability reference", reference);
            row(
                "mixability worst |Δv|",
                format!(
                    "{:.2} mm/s at {:.1} % → {}",
                    m.max_abs_dv_mm_s,
                    m.at_opening_pct,
                    if m.pass { "PASS" } else { "FAIL" }
                ),
            );
        }
        if let Some(r) = &self.redundancy {
            row(
                "tandem: desynchronisation at the lever",
                r.desync_lever_um.map_or_else(
                    || "— (a body has no zero-force opening)".to_string(),
                    |d| format!("{d:.2} µm (δ = {:.1} µm at the spool)", r.desync_um),
                ),
            );
            row(
                "tandem: fight force at δ",
                r.fight_force_n
                    .map_or_else(|| "—".to_string(), |f| format!("{f:.1} N")),
            );
            row(
                "tandem: no-load speed, extension / retraction",
                format!(
                    "{:.2} / {:.2} mm/s",
                    r.tandem_no_load_speed_mm_s.extension, r.tandem_no_load_speed_mm_s.retraction
                ),
            );
            let l = &r.one_body_lost;
            row(
                "one circuit lost: no-load speed ext / ret",
                format!(
                    "{:.2} / {:.2} mm/s",
                    l.no_load_speed_mm_s.extension, l.no_load_speed_mm_s.retraction
                ),
            );
            row(
                "one circuit lost: reversibility ext / ret",
                format!(
                    "{:.1} / {:.1} daN",
                    l.reversibility_load_dan.extension, l.reversibility_load_dan.retraction
                ),
            );
            row(
                "seized consumption, cases 3 / 4 / mean",
                format!(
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
                    "FINDING",
                    "main spool seized: the degraded loop has no null (runs one way)".to_string(),
                );
            }
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "Specification sheet");
        for r in &self.spec {
            let _ = writeln!(
                s,
                "  [{:^12}] {:<44} {:<22} required {}",
                r.status, r.item, r.value_text, r.requirement
            );
        }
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
        if let Some(corners) = &self.corners {
            corners_text(&mut s, corners);
        }
        if let Some(a) = &self.allocation {
            let _ = writeln!(s);
            s.push_str(&super::allocation::to_text(&a.0));
        }
        s
    }

    /// Adds the sheet at the temperature corners.
    #[must_use]
    pub fn with_corners(mut self, corners: &[crate::analysis::corners::CornerSheet]) -> Self {
        self.corners = Some(
            corners
                .iter()
                .map(|c| CornerReport {
                    temperature_c: c.temperature_c,
                    design_oil: c.design_oil,
                    pass: c.passes(),
                    spec: c.spec.iter().map(SpecRow::from).collect(),
                })
                .collect(),
        );
        self
    }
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
