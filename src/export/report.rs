//! The report of `valve-designer report`: every derived figure and the spec sheet in
//! engineering units, as JSON (stable keys) or text.

use serde::Serialize;

pub use super::bode::{BodeRow, BodeSummary, BodeTable};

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
    /// The item's definition, one sentence with its SPEC reference (§18).
    pub definition: String,
    /// The reading in force.
    pub reading: String,
    /// The figure that decides the verdict.
    pub reason: String,
    /// The item's other readings, each with its value and verdict.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub other_readings: Vec<OtherReadingRow>,
    /// The dead stroke's sides `[extension, retraction]` (mm, E21).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sides_mm: Option<[f64; 2]>,
    /// For a failing item: the changes that would make it pass, each parameter alone
    /// (empty: none within the slider range).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_pass: Option<Vec<PassRow>>,
    /// The same in words ("none within the slider range" when empty).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_pass_text: Option<String>,
}

/// Another reading of a sheet item (SPEC §18).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OtherReadingRow {
    /// The reading's key (the limits file's and the command line's).
    pub reading: String,
    /// What it reads.
    pub label: String,
    /// Its value in the item's unit, `null` when not computed.
    pub value: Option<f64>,
    /// Its value as shown, with its own limit.
    pub value_text: String,
    /// `true`/`false` against its own limit, `null` when not computed.
    pub pass: Option<bool>,
}

/// One change that makes a failing item pass (SPEC §18).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassRow {
    /// The parameter's design-file key (`edges.overlap_um` alone: the four together).
    pub param: String,
    /// Its label in the window.
    pub label: String,
    /// The value nearest the current one at which the item passes.
    pub value: f64,
    /// The current value (the four together: their mean).
    pub current: f64,
    /// The file unit.
    pub unit: String,
    /// The items that value makes fail.
    pub breaks: Vec<String>,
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
    /// Hydraulic null (% of x_max); `null` if ΔP keeps one sign, or if its solve failed
    /// (then `hydraulic_null_error` says why).
    pub hydraulic_null_pct: Option<f64>,
    /// Why the hydraulic null could not be found although ΔP changes sign (the refining
    /// solve failed); absent from the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hydraulic_null_error: Option<String>,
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
    /// Rest force at null `P1·S1 − P2·S2` at X = 0, ports blocked, no load, one body (N),
    /// SPEC §17.
    pub rest_force_at_null_n: f64,
    /// Zero-force opening: where `P1·S1 − P2·S2 = 0` with ports blocked (µm of spool
    /// opening), SPEC §17; `null` if the force keeps one sign over the stroke, or if its
    /// solve failed (then `zero_force_opening_error` says why).
    pub zero_force_opening_um: Option<f64>,
    /// Why the zero-force opening could not be found although the force changes sign
    /// (the refining solve failed); absent from the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zero_force_opening_error: Option<String>,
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
    /// The jack of each body and the input-load assumptions (set with
    /// [`Report::with_slot`]).
    pub jack: Option<JackReport>,
    /// Rated flow `Q_N` at 70 bar, ports shorted, no restriction (L/min, SPEC §18).
    pub rated_flow_70bar_l_min: f64,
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
            definition: s.definition.to_string(),
            reading: s.reading.clone(),
            reason: s.reason.clone(),
            other_readings: s
                .other_readings
                .iter()
                .map(|o| OtherReadingRow {
                    reading: o.key.to_string(),
                    label: o.reading.to_string(),
                    value: o.value,
                    value_text: o.value_text.clone(),
                    pass: o.verdict.passed(),
                })
                .collect(),
            sides_mm: s.sides.filter(|_| s.unit == "mm"),
            to_pass: s.to_pass.as_ref().map(|t| {
                t.changes
                    .iter()
                    .map(|c| PassRow {
                        param: c.param.clone(),
                        label: c.label.clone(),
                        value: c.value,
                        current: c.current,
                        unit: c.unit.to_string(),
                        breaks: c.breaks.iter().map(|b| (*b).to_string()).collect(),
                    })
                    .collect()
            }),
            to_pass_text: s.to_pass.as_ref().map(crate::analysis::ToPass::summary),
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
    /// Chamber 2's own slot (the adapted valve, SPEC E20); `null`: this slot meters
    /// every edge.
    pub chamber2: Option<Box<SlotReport>>,
}

/// One body's jack: its areas and seals (SPEC §7; the study's Tables 3–4).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyJack {
    /// Extension chamber area `S1` (mm²).
    pub s1_mm2: f64,
    /// Retraction chamber area `S2` (mm²).
    pub s2_mm2: f64,
    /// Seal friction, extension and retraction (N).
    pub seal_friction_n: Directions,
}

/// The jack of each body, and the assumptions of the input load (SPEC E22).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JackReport {
    /// Body 1.
    pub body1: BodyJack,
    /// Body 2 (its own with `[tandem.body2.jack]`, else body 1's).
    pub body2: BodyJack,
    /// The input load's assumed jet angle θ (°) — an assumption.
    pub assumed_jet_angle_deg: f64,
    /// The input load's assumed friction of each main spool (N) — an assumption.
    pub assumed_spool_friction_n: f64,
}

impl JackReport {
    /// The jack of `design`.
    #[must_use]
    pub fn new(design: &crate::design::Design) -> Self {
        let body = |d: &crate::design::Design| BodyJack {
            s1_mm2: d.jack.s1_mm2,
            s2_mm2: d.jack.s2_mm2,
            seal_friction_n: Directions {
                extension: d.jack.friction_ext_n,
                retraction: d.jack.friction_ret_n,
            },
        };
        Self {
            body1: body(design),
            body2: body(&design.body2()),
            assumed_jet_angle_deg: design.flow.jet_angle_deg,
            assumed_spool_friction_n: design.stroke.spool_friction_n,
        }
    }
}

impl SlotReport {
    /// The slot of `design`, and chamber 2's when it has its own.
    #[must_use]
    pub fn new(design: &crate::design::Design) -> Self {
        let mut r = Self::of(&design.slot);
        r.chamber2 = design
            .slot
            .chamber2
            .as_deref()
            .map(|c| Box::new(Self::of(c)));
        r
    }

    /// One slot table's shape, without its chamber 2.
    fn of(slot: &crate::design::SlotSection) -> Self {
        let p = slot.as_profile();
        let shape = if slot.profile_mm.is_some() {
            "profile"
        } else if p.len() == 2 && p[0][1] == p[1][1] {
            "rectangle"
        } else {
            "trapezoid"
        };
        Self {
            shape,
            count: slot.count,
            profile_mm: p,
            full_open_area_mm2: crate::design::slot_full_open_area_mm2(slot),
            chamber2: None,
        }
    }
}

impl Report {
    /// The report with the slot and the jack of `design`.
    #[must_use]
    pub fn with_slot(mut self, design: &crate::design::Design) -> Self {
        self.slot = Some(SlotReport::new(design));
        self.jack = Some(JackReport::new(design));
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
            hydraulic_null_error: f.hydraulic_null_error.as_ref().map(ToString::to_string),
            equilibrium_pressure_bar: f.equilibrium_pressure_pa.map(pa_to_bar),
            pressure_gain_slope_bar_per_um: f.pressure_gain_slope_pa_m.map(|s| pa_to_bar(s) * 1e-6),
            pressure_gain_pct_per_pct: f.pressure_gain_pct_per_pct,
            flow_dead_band_um: m_to_um(f.flow_dead_band_m),
            dead_band_threshold_l_min: m3_s_to_l_min(f.dead_band_threshold_m3_s),
            dead_stroke_lever_mm: m_to_mm(f.dead_stroke_lever_m),
            dead_stroke_overlap_lever_mm: m_to_mm(f.dead_stroke_overlap_lever_m),
            speed_dead_stroke_lever_mm: m_to_mm(f.speed_dead_stroke_lever_m),
            seized_consumption_l_min: m3_s_to_l_min(f.seized_consumption_m3_s),
            rest_force_at_null_n: f.rest_force_n,
            zero_force_opening_um: f.zero_force_opening_m.map(m_to_um),
            zero_force_opening_error: f.zero_force_opening_error.as_ref().map(ToString::to_string),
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
            jack: None,
            rated_flow_70bar_l_min: m3_s_to_l_min(f.rated_flow_70bar_m3_s),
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
        let mut values = self.figure_values();
        values.extend(self.spec_values());
        values
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| k)
    }

    /// The figures' values, each with its JSON key: the figures, the optional ones that
    /// are there, the closed loop's and the mixability's.
    fn figure_values(&self) -> Vec<(String, f64)> {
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
            ("rest_force_at_null_n".into(), self.rest_force_at_null_n),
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
            ("zero_force_opening_um", self.zero_force_opening_um),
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
        values
    }

    /// The sheet's values, each with its JSON key: every item's value, other readings,
    /// dead-stroke sides and values to pass.
    fn spec_values(&self) -> Vec<(String, f64)> {
        let mut values = Vec::new();
        for r in &self.spec {
            if let Some(v) = r.value {
                values.push((format!("spec.{}", r.id), v));
            }
            for o in &r.other_readings {
                if let Some(v) = o.value {
                    values.push((format!("spec.{}.other_readings.{}", r.id, o.reading), v));
                }
            }
            for (k, v) in r.sides_mm.iter().flatten().enumerate() {
                values.push((format!("spec.{}.sides_mm[{k}]", r.id), *v));
            }
            for p in r.to_pass.iter().flatten() {
                values.push((format!("spec.{}.to_pass.{}", r.id, p.param), p.value));
            }
        }
        values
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
