//! The design file's one-body tables: `[dynamics]`, `[fluid]`, `[supply]`, `[edges]`,
//! `[flow]`, `[restriction]`, `[stroke]` and `[jack]`, in engineering units, with their
//! defaults.

use serde::{Deserialize, Serialize};

use crate::model::closed_loop::{Dynamics, ModelKind};
use crate::units::{bar_to_pa, mm_s_to_m_s, mm_to_m};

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
