//! The design file (TOML, engineering units in the keys), presets and validation.
//!
//! [`Design`] is both what the window edits and what the file holds; [`Design::to_servo`]
//! validates it and converts it to the model's SI [`Servo`] — the only door into the model.

mod param;
pub mod presets;
pub mod ranges;
mod redundancy;
mod slot;
mod stability;
mod validate;

use serde::{Deserialize, Serialize};

pub use param::{EdgeIndex, Param};
pub use redundancy::{
    BackupSection, Body2Section, EdgesOverride, FlowOverride, JackOverride, RestrictionOverride,
    SupplyOverride, TandemSection,
};
pub use slot::{SlotSection, slot_full_open_area_mm2, slot_large_base_mm};
use slot::{model_chamber2_slot, model_slot};
pub use stability::{CaseInput, CaseSection, StabilitySection, StrokeEnd};
pub use validate::{FieldError, ValidationErrors};

use crate::model::closed_loop::{Dynamics, ModelKind};
use crate::model::{BackupStage, Fluid, Jack, Restriction, Servo, Valve};
use crate::units::{bar_to_pa, cst_to_m2_s, mm_s_to_m_s, mm_to_m, mm2_to_m2, um_to_m};

/// The only design file format version this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// A complete valve and servo design, as in the design file. Engineering units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// File format version, [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Design name shown in titles and reports.
    pub name: String,
    /// Fluid state.
    pub fluid: FluidSection,
    /// Supply and return pressures.
    pub supply: SupplySection,
    /// Metering slot geometry.
    pub slot: SlotSection,
    /// Metering edges a, b, c, d.
    pub edges: EdgesSection,
    /// Flow constants of the orifice model.
    pub flow: FlowSection,
    /// Flow-limiting restriction.
    pub restriction: RestrictionSection,
    /// Spool stroke and lever.
    pub stroke: StrokeSection,
    /// Jack (one body).
    pub jack: JackSection,
    /// Closed-loop model and its dynamic parameters (SPEC §9); optional, defaults apply.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<DynamicsSection>,
    /// The back-up (safety) stage of a two-stage valve (SPEC §13); absent: single stage.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backup: Option<BackupSection>,
    /// The second body of the tandem jack (SPEC §13); absent: the same design, δ = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tandem: Option<TandemSection>,
    /// The stability matrix's conditions and cases (SPEC §15); absent: the SPEC's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability: Option<StabilitySection>,
}

/// `[dynamics]`: which closed-loop model, and the dynamic model's parameters (SPEC §9).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsSection {
    /// `quasi_static` (dy/dt = v(X)) or `dynamic`.
    pub model: ModelKind,
    /// Effective bulk modulus (bar).
    pub bulk_modulus_bar: f64,
    /// Dead volume per chamber (cm³).
    pub dead_volume_cm3: f64,
    /// Half stroke of the jack (mm).
    pub stroke_half_mm: f64,
    /// Moving mass (kg).
    pub mass_kg: f64,
    /// Speed over which the seal friction is smoothed (mm/s).
    pub friction_smoothing_mm_s: f64,
    /// Spring on the body (N/mm).
    pub spring_n_per_mm: f64,
    /// Volume of the valve supply node behind the restriction (cm³).
    pub supply_volume_cm3: f64,
    /// Lever backlash `b_L` at the lever (µm, SPEC §15; default 0): the play in the
    /// lever's input linkage, in both closed-loop models. Written only when set.
    #[serde(skip_serializing_if = "is_zero")]
    pub lever_backlash_um: f64,
    /// Anchorage stiffness `k_a` between the rod and the structure (N/mm, SPEC §15).
    /// Absent: a rigid anchorage in the Bode and the time response, and
    /// [`DEFAULT_ANCHORAGE_N_PER_MM`] as the stability matrix's nominal one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub anchorage_stiffness_n_per_mm: Option<f64>,
    /// Stiffness of the end stops at the stroke's ends (N/mm, SPEC §15; default
    /// 10⁶ N/mm). Written only when changed.
    #[serde(skip_serializing_if = "is_default_end_stop")]
    pub end_stop_stiffness_n_per_mm: f64,
}

/// The stability matrix's nominal anchorage when the design gives none (N/mm): SPEC
/// §15's 1e8 N/m.
pub const DEFAULT_ANCHORAGE_N_PER_MM: f64 =
    crate::model::closed_loop::DEFAULT_ANCHORAGE_STIFFNESS_N_M * 1e-3;
const DEFAULT_END_STOP_N_PER_MM: f64 =
    crate::model::closed_loop::DEFAULT_END_STOP_STIFFNESS_N_M * 1e-3;

#[allow(clippy::trivially_copy_pass_by_ref)] // the signature serde's skip_serializing_if takes
fn is_default_end_stop(v: &f64) -> bool {
    *v == DEFAULT_END_STOP_N_PER_MM
}

#[allow(clippy::trivially_copy_pass_by_ref)] // the signature serde's skip_serializing_if takes
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Default for DynamicsSection {
    /// SPEC §9 defaults: β = 1.0e9 Pa, 3 cm³ dead volume, ±50 mm, 5 kg, ~1 mm/s.
    fn default() -> Self {
        Self {
            model: ModelKind::QuasiStatic,
            bulk_modulus_bar: 10_000.0,
            dead_volume_cm3: 3.0,
            stroke_half_mm: 50.0,
            mass_kg: 5.0,
            friction_smoothing_mm_s: 1.0,
            spring_n_per_mm: 0.0,
            supply_volume_cm3: 0.5,
            lever_backlash_um: 0.0,
            anchorage_stiffness_n_per_mm: None,
            end_stop_stiffness_n_per_mm: DEFAULT_END_STOP_N_PER_MM,
        }
    }
}

impl DynamicsSection {
    /// The model's SI parameters.
    #[must_use]
    pub fn to_model(&self) -> Dynamics {
        Dynamics {
            bulk_modulus_pa: bar_to_pa(self.bulk_modulus_bar),
            dead_volume_m3: self.dead_volume_cm3 * 1e-6,
            stroke_half_m: mm_to_m(self.stroke_half_mm),
            mass_kg: self.mass_kg,
            friction_smoothing_m_s: mm_s_to_m_s(self.friction_smoothing_mm_s),
            spring_n_m: self.spring_n_per_mm * 1e3,
            supply_volume_m3: self.supply_volume_cm3 * 1e-6,
            lever_backlash_m: crate::units::um_to_m(self.lever_backlash_um),
            anchorage_stiffness_n_m: self
                .anchorage_stiffness_n_per_mm
                .map_or(f64::INFINITY, |k| k * 1e3),
            end_stop_stiffness_n_m: self.end_stop_stiffness_n_per_mm * 1e3,
        }
    }
}

/// `[fluid]`: either `temperature_c` (MIL-H-83282, SPEC §2), or `density_kg_m3` and
/// `viscosity_cst` together.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSection {
    /// Oil temperature (°C).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_c: Option<f64>,
    /// Density (kg/m³).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Kinematic viscosity (cSt).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_cst: Option<f64>,
}

/// `[supply]`: gauge pressures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupplySection {
    /// Supply pressure upstream of the restriction (bar).
    pub supply_bar: f64,
    /// Return pressure (bar).
    pub return_bar: f64,
}

/// `[edges]`: per-edge values in the order a, b, c, d.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgesSection {
    /// Effective overlaps (µm), positive overlap, negative underlap.
    pub overlap_um: [f64; 4],
    /// Rounded-edge radii (µm).
    pub radius_um: [f64; 4],
    /// Diametral clearance (µm).
    pub diametral_clearance_um: f64,
}

/// `[flow]`: orifice model constants.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlowSection {
    /// Limit flow coefficient `C_q`.
    pub cq: f64,
    /// Transition flow number `λ_t`.
    pub lambda_t: f64,
    /// Jet angle θ of the open edges' steady flow force (°, SPEC E22): an assumption
    /// (the study gives no input-load model), 69° by default.
    #[serde(default = "default_jet_angle_deg")]
    pub jet_angle_deg: f64,
}

fn default_jet_angle_deg() -> f64 {
    69.0
}

fn default_spool_friction_n() -> f64 {
    1.0
}

/// `[restriction]`: the supply restriction; `enabled = false` removes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestrictionSection {
    /// Whether the restriction is fitted.
    pub enabled: bool,
    /// Diameter σ (mm).
    pub diameter_mm: f64,
    /// Its own limit flow coefficient (its flow test, SPEC §5); absent: `flow.cq`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cq: Option<f64>,
}

/// `[stroke]`: spool stroke and lever.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrokeSection {
    /// Maximum spool opening (mm).
    pub x_max_mm: f64,
    /// Lever ratio `G` (lever travel per spool travel).
    pub lever_ratio: f64,
    /// Friction of each main spool, opposing its motion (N, SPEC E22): an assumption,
    /// 1 N by default.
    #[serde(default = "default_spool_friction_n")]
    pub spool_friction_n: f64,
}

/// `[jack]`: one body of the tandem jack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JackSection {
    /// Extension chamber area `S1` (mm²).
    pub s1_mm2: f64,
    /// Retraction chamber area `S2` (mm²).
    pub s2_mm2: f64,
    /// Seal friction in extension (N).
    pub friction_ext_n: f64,
    /// Seal friction in retraction (N).
    pub friction_ret_n: f64,
    /// External load (N), positive opposes extension.
    pub load_n: f64,
}

/// Errors of reading a design.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// TOML syntax, a missing table or key, a wrong type or an unknown key.
    #[error("{0}")]
    Parse(String),
    /// A value or combination outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] ValidationErrors),
}

impl Default for Design {
    /// The selected design: trapezoid a = 0.8 mm (SPEC §12).
    fn default() -> Self {
        presets::default_design()
    }
}

impl Design {
    /// Parses and validates a design file.
    ///
    /// # Errors
    /// [`DesignError::Parse`] with line and column for syntax errors, missing tables and
    /// unknown keys; [`DesignError::Invalid`] for out-of-range values.
    pub fn from_toml_str(text: &str) -> Result<Self, DesignError> {
        let design: Self = toml::from_str(text).map_err(|e| DesignError::Parse(e.to_string()))?;
        design.validate()?;
        Ok(design)
    }

    /// The design as TOML text (what [`Design::from_toml_str`] reads back).
    ///
    /// # Panics
    /// Never: every field serialises to TOML.
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        #[allow(clippy::expect_used)]
        toml::to_string_pretty(self).expect("a Design always serialises")
    }

    /// Checks every value and combination; returns all problems at once.
    ///
    /// # Errors
    /// [`ValidationErrors`] listing each offending key, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ValidationErrors> {
        crate::model::calls::count();
        validate::validate(self)
    }

    /// Large base `b` (mm), given directly or from the full-open area (SPEC E2).
    #[must_use]
    pub fn large_base_mm(&self) -> f64 {
        slot_large_base_mm(&self.slot)
    }

    /// Total full-open area of all slots `S_max` (mm²): given, or `n·(a + b)·h/2` (the
    /// model's E1 at full opening; for a profile, summed over its segments, §14).
    #[must_use]
    pub fn full_open_area_mm2(&self) -> f64 {
        slot_full_open_area_mm2(&self.slot)
    }

    /// Every numeric parameter as (file key, value) in the file's units, in file order
    /// (the [`Param`]s the design gives, the profile's vertices after the slot length);
    /// booleans as 0/1. Used for recordings and to name what an edit changed.
    #[must_use]
    pub fn numeric_parameters(&self) -> Vec<(String, f64)> {
        let mut p: Vec<(String, f64)> = Vec::new();
        for param in Param::ALL {
            if let Some(v) = param.get(self) {
                p.push((param.key().to_string(), v));
            }
            if param == Param::LengthMm {
                for (j, v) in self.slot.profile_mm.iter().flatten().enumerate() {
                    p.push((format!("slot.profile_mm.v{j}.s_mm"), v[0]));
                    p.push((format!("slot.profile_mm.v{j}.w_mm"), v[1]));
                }
            }
            if param == Param::Chamber2LengthMm {
                let c2 = self.slot.chamber2.as_deref();
                for (j, v) in c2
                    .and_then(|c| c.profile_mm.as_ref())
                    .into_iter()
                    .flatten()
                    .enumerate()
                {
                    p.push((format!("slot.chamber2.profile_mm.v{j}.s_mm"), v[0]));
                    p.push((format!("slot.chamber2.profile_mm.v{j}.w_mm"), v[1]));
                }
            }
        }
        p
    }

    /// The parts of `[min, max]` where setting `key` (the others as they are) makes the
    /// design invalid — an error on `key` itself, or on another key that is valid now:
    /// `samples` evenly spaced values, the invalid runs returned as `(from, to)` intervals
    /// (the window marks them on the slider's track).
    #[must_use]
    pub fn invalid_intervals(
        &self,
        key: &str,
        min: f64,
        max: f64,
        samples: usize,
    ) -> Vec<(f64, f64)> {
        // Errors that other values cause already (the slider's own key is never excused).
        let baseline: Vec<String> = match self.validate() {
            Ok(()) => Vec::new(),
            Err(e) => {
                e.0.into_iter()
                    .map(|f| f.key)
                    .filter(|k| k != key)
                    .collect()
            }
        };
        let mut trial = self.clone();
        let mut bad_at = |v: f64| {
            trial.set_parameter(key, v).is_err()
                || trial
                    .validate()
                    .err()
                    .is_some_and(|e| e.0.iter().any(|f| !baseline.contains(&f.key)))
        };
        let n = samples.max(2);
        let step = (max - min) / (n - 1) as f64;
        let values: Vec<f64> = (0..n).map(|k| min + step * k as f64).collect();
        let bad: Vec<bool> = values.iter().map(|&v| bad_at(v)).collect();
        // Each change between two samples located by bisection (a 1/1000 of a step).
        let mut edge = |lo: f64, hi: f64, bad_lo: bool| {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..10 {
                let mid = 0.5 * (a + b);
                if bad_at(mid) == bad_lo {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            0.5 * (a + b)
        };
        let mut out: Vec<(f64, f64)> = Vec::new();
        let mut start = bad[0].then_some(min);
        for k in 1..n {
            if bad[k] != bad[k - 1] {
                let x = edge(values[k - 1], values[k], bad[k - 1]);
                match start.take() {
                    Some(s0) => out.push((s0, x)),
                    None => start = Some(x),
                }
            }
        }
        if let Some(s0) = start {
            out.push((s0, max));
        }
        out
    }

    /// Whether the design gives `p` (a value to read, or the oil temperature, which a
    /// design given by its viscosity has too): what a DOE factor or a tolerance may move.
    #[must_use]
    pub fn gives(&self, p: Param) -> bool {
        p == Param::TemperatureC || p.get(self).is_some()
    }

    /// Sets a numeric parameter by its file key (a [`Param`]'s; see [`Param::set`]).
    ///
    /// # Errors
    /// The key is not a numeric design parameter.
    pub fn set_parameter(&mut self, key: &str, v: f64) -> Result<(), String> {
        let param = Param::from_key(key)
            .ok_or_else(|| format!("'{key}' is not a numeric design parameter"))?;
        param.set(self, v);
        Ok(())
    }

    /// What changed from `before` to `self`: (key, old value, new value), plus `name` when
    /// renamed (values NaN).
    #[must_use]
    pub fn changes_from(&self, before: &Self) -> Vec<(String, f64, f64)> {
        let old: std::collections::HashMap<String, f64> =
            before.numeric_parameters().into_iter().collect();
        let mut out: Vec<(String, f64, f64)> = self
            .numeric_parameters()
            .into_iter()
            .filter_map(|(k, v)| match old.get(&k) {
                Some(&o) if o == v => None,
                Some(&o) => Some((k, o, v)),
                None => Some((k, f64::NAN, v)),
            })
            .collect();
        if self.name != before.name {
            out.push(("name".to_string(), f64::NAN, f64::NAN));
        }
        out
    }

    /// The `[dynamics]` table, or its defaults when absent.
    #[must_use]
    pub fn dynamics_or_default(&self) -> DynamicsSection {
        self.dynamics.clone().unwrap_or_default()
    }

    /// The `[stability]` table, or the SPEC's matrix when absent.
    #[must_use]
    pub fn stability_or_default(&self) -> StabilitySection {
        self.stability.clone().unwrap_or_default()
    }

    /// The design's oil temperature (°C): given, or the MIL-H-83282 temperature of its
    /// viscosity; `None` when it has none.
    #[must_use]
    pub fn oil_temperature_c(&self) -> Option<f64> {
        self.fluid.temperature_c.or_else(|| {
            self.fluid
                .viscosity_cst
                .and_then(crate::model::fluid::temperature_for_viscosity_c)
        })
    }

    /// The model's fluid (SI).
    #[must_use]
    pub fn model_fluid(&self) -> Fluid {
        match (
            self.fluid.temperature_c,
            self.fluid.density_kg_m3,
            self.fluid.viscosity_cst,
        ) {
            (_, Some(rho), Some(nu)) => Fluid {
                density_kg_m3: rho,
                viscosity_m2_s: cst_to_m2_s(nu),
            },
            (Some(t), _, _) => Fluid::at_temperature(t),
            _ => Fluid::default(),
        }
    }

    /// Validates and converts to the model's SI servo description.
    ///
    /// # Errors
    /// [`ValidationErrors`] when any value or combination is invalid.
    pub fn to_servo(&self) -> Result<Servo, ValidationErrors> {
        self.validate()?;
        Ok(self.to_servo_unchecked())
    }

    /// Desynchronisation at the spool `δ` (µm), 0 without `[tandem]`.
    #[must_use]
    pub fn desync_um(&self) -> f64 {
        self.tandem.as_ref().map_or(0.0, |t| t.desync_um)
    }

    /// Body 2 as a design of its own: body 1 with `[tandem.body2]`'s overrides (its edges,
    /// flow, restriction, supply, jack areas and seals), the same slot, stroke, rod load
    /// and back-up stage.
    #[must_use]
    pub fn body2(&self) -> Design {
        let mut d = self.clone();
        d.tandem = None;
        if let Some(b2) = self.tandem.as_ref().and_then(|t| t.body2.as_ref()) {
            b2.apply(
                &mut d.edges,
                &mut d.flow,
                &mut d.restriction,
                &mut d.supply,
                &mut d.jack,
            );
        }
        d
    }

    /// *Adapt to the jack* (SPEC E20): chamber 2 gets its own slot, chamber 1's with every
    /// width divided by `α = S1/S2` (the same count and length), so that its open area
    /// is chamber 1's over α at every opening (the supply drop then splits alike over inlet and outlet edges).
    pub fn adapt_chamber2_to_jack(&mut self) {
        let alpha = self.jack.s1_mm2 / self.jack.s2_mm2;
        self.slot.chamber2 = Some(Box::new(self.slot.with_widths_scaled(1.0 / alpha)));
    }

    /// Moves the valve's zero so that it behaves at `X = 0` as it did at `opening_mm`:
    /// every overlap `u_i ← u_i − ε_i·X` (SPEC E4: each metering opening `ε_i·X − u_i` is
    /// then the one it had there). At the zero-force opening (SPEC §17) this nulls the
    /// rest force: the lap asymmetry that centres an unequal-area jack's force null.
    /// A tandem's body 2 with overlaps of its own (`[tandem.body2.edges]`) is shifted
    /// alike: both bodies' valves are centred by the same lever.
    pub fn centre_on_opening(&mut self, opening_mm: f64) {
        let x_um = opening_mm * 1e3;
        let shift = |overlaps: &mut [f64; 4]| {
            for (u, edge) in overlaps.iter_mut().zip(crate::model::Edge::ALL) {
                *u -= edge.sign() * x_um;
            }
        };
        shift(&mut self.edges.overlap_um);
        let body2 = self.tandem.as_mut().and_then(|t| t.body2.as_mut());
        if let Some(u) = body2
            .and_then(|b| b.edges.as_mut())
            .and_then(|e| e.overlap_um.as_mut())
        {
            shift(u);
        }
    }

    /// The design with a back-up stage: its own, or the SPEC §13 defaults (for the
    /// degraded modes of a design that does not say).
    #[must_use]
    pub fn with_backup_or_default(&self) -> Design {
        let mut d = self.clone();
        d.backup.get_or_insert_with(BackupSection::default);
        d
    }

    /// Conversion without validation, for callers that validated already.
    pub(crate) fn to_servo_unchecked(&self) -> Servo {
        let e = &self.edges;
        Servo {
            fluid: self.model_fluid(),
            supply_pa: bar_to_pa(self.supply.supply_bar),
            return_pa: bar_to_pa(self.supply.return_bar),
            valve: Valve {
                slot: model_slot(&self.slot),
                chamber2_slot: model_chamber2_slot(&self.slot),
                overlap_m: e.overlap_um.map(um_to_m),
                radius_m: e.radius_um.map(um_to_m),
                diametral_clearance_m: um_to_m(e.diametral_clearance_um),
                cq: self.flow.cq,
                lambda_t: self.flow.lambda_t,
                x_max_m: mm_to_m(self.stroke.x_max_mm),
            },
            restriction: self.restriction.enabled.then(|| Restriction {
                diameter_m: mm_to_m(self.restriction.diameter_mm),
                cq: self.restriction.cq.unwrap_or(self.flow.cq),
            }),
            jack: Jack {
                s1_m2: mm2_to_m2(self.jack.s1_mm2),
                s2_m2: mm2_to_m2(self.jack.s2_mm2),
                friction_ext_n: self.jack.friction_ext_n,
                friction_ret_n: self.jack.friction_ret_n,
                load_n: self.jack.load_n,
            },
            lever_ratio: self.stroke.lever_ratio,
            backup: self.backup.as_ref().map(|b| {
                let slot = b.slot.as_ref().unwrap_or(&self.slot);
                BackupStage {
                    valve: Valve {
                        slot: model_slot(slot),
                        chamber2_slot: model_chamber2_slot(slot),
                        overlap_m: b.overlap_um.map(um_to_m),
                        radius_m: b.radius_um.map(um_to_m),
                        diametral_clearance_m: um_to_m(b.diametral_clearance_um),
                        cq: self.flow.cq,
                        lambda_t: self.flow.lambda_t,
                        x_max_m: mm_to_m(b.stroke_mm.unwrap_or(2.0 * self.stroke.x_max_mm)),
                    },
                    spring_preload_n: b.spring_preload_n,
                    spring_rate_n_m: b.spring_rate_n_per_mm * 1e3,
                }
            }),
        }
    }
}
