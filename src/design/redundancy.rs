//! The redundancy tables of the design file (SPEC §13): `[backup]`, the safety stage of a
//! two-stage valve, and `[tandem]`, the second body with its desynchronisation and its
//! overrides. Both are optional: a design without them has one single-stage body (every
//! curve as before).

use serde::{Deserialize, Deserializer, Serialize};

use super::sections::{EdgesSection, FlowSection, JackSection, RestrictionSection, SupplySection};
use super::slot::SlotSection;

/// `[backup]`: the back-up spool's edges in the sleeve and its spring box (SPEC §13).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BackupSection {
    /// Safety-stage effective overlaps a, b, c, d (µm); one value sets all four.
    #[serde(deserialize_with = "one_or_four")]
    pub overlap_um: [f64; 4],
    /// Safety-stage rounded-edge radii (µm); one value sets all four.
    #[serde(deserialize_with = "one_or_four")]
    pub radius_um: [f64; 4],
    /// Back-up spool / sleeve diametral clearance (µm).
    pub diametral_clearance_um: f64,
    /// The back-up spool's slots (the `[slot]` keys); absent: the primary slot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slot: Option<SlotSection>,
    /// Stroke `Y_max` of the back-up spool in the sleeve (mm); absent: 2·x_max.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stroke_mm: Option<f64>,
    /// Spring box preload (N) — an assumption unless measured.
    pub spring_preload_n: f64,
    /// Spring box rate (N/mm) — an assumption unless measured.
    pub spring_rate_n_per_mm: f64,
}

impl Default for BackupSection {
    /// SPEC §13 defaults: 250 µm overlaps, sharp edges, 8 µm clearance, the primary slot,
    /// 2·x_max stroke, a 50 N / 10 N/mm spring box (assumptions).
    fn default() -> Self {
        Self {
            overlap_um: [250.0; 4],
            radius_um: [0.0; 4],
            diametral_clearance_um: 8.0,
            slot: None,
            stroke_mm: None,
            spring_preload_n: 50.0,
            spring_rate_n_per_mm: 10.0,
        }
    }
}

/// `[tandem]`: the second body on the rod (SPEC §13).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TandemSection {
    /// Desynchronisation at the spool `δ` (µm): body 2's valve sees `X + δ`.
    pub desync_um: f64,
    /// Body 2's own values; absent: the same as body 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body2: Option<Body2Section>,
}

/// `[tandem.body2]`: the keys of body 2 that differ from body 1 (any of its edges, flow,
/// restriction and supply keys, and its jack's areas and seals — the study's Table 3
/// gives each body its own areas, SPEC §18; the slot, stroke and rod load are body 1's).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Body2Section {
    /// Body 2's edges.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edges: Option<EdgesOverride>,
    /// Body 2's flow constants.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow: Option<FlowOverride>,
    /// Body 2's restriction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub restriction: Option<RestrictionOverride>,
    /// Body 2's supply (its own hydraulic circuit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub supply: Option<SupplyOverride>,
    /// Body 2's jack: its chamber areas and seals (the load is the rod's, body 1's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jack: Option<JackOverride>,
}

/// Body 2's `[jack]` keys (each optional; the rod load stays body 1's `load_n`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JackOverride {
    /// Extension chamber area `S1` (mm²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s1_mm2: Option<f64>,
    /// Retraction chamber area `S2` (mm²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s2_mm2: Option<f64>,
    /// Seal friction in extension (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_ext_n: Option<f64>,
    /// Seal friction in retraction (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_ret_n: Option<f64>,
}

/// Body 2's `[edges]` keys (each optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EdgesOverride {
    /// Effective overlaps a, b, c, d (µm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overlap_um: Option<[f64; 4]>,
    /// Rounded-edge radii (µm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius_um: Option<[f64; 4]>,
    /// Diametral clearance (µm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diametral_clearance_um: Option<f64>,
}

/// Body 2's `[flow]` keys.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowOverride {
    /// Limit flow coefficient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cq: Option<f64>,
    /// Transition flow number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_t: Option<f64>,
}

/// Body 2's `[restriction]` keys.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RestrictionOverride {
    /// Fitted or not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub enabled: Option<bool>,
    /// Diameter σ (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diameter_mm: Option<f64>,
}

/// Body 2's `[supply]` keys.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupplyOverride {
    /// Supply pressure (bar).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub supply_bar: Option<f64>,
    /// Return pressure (bar).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub return_bar: Option<f64>,
}

impl Body2Section {
    /// The tables it overrides, e.g. `"edges, restriction"`; empty when none.
    #[must_use]
    pub fn overridden(&self) -> String {
        [
            ("edges", self.edges.is_some()),
            ("flow", self.flow.is_some()),
            ("restriction", self.restriction.is_some()),
            ("supply", self.supply.is_some()),
            ("jack", self.jack.is_some()),
        ]
        .iter()
        .filter(|(_, on)| *on)
        .map(|(k, _)| *k)
        .collect::<Vec<_>>()
        .join(", ")
    }

    /// Applies the overrides to body 1's tables.
    pub(super) fn apply(
        &self,
        edges: &mut EdgesSection,
        flow: &mut FlowSection,
        restriction: &mut RestrictionSection,
        supply: &mut SupplySection,
        jack: &mut JackSection,
    ) {
        if let Some(j) = &self.jack {
            for (value, given) in [
                (&mut jack.s1_mm2, j.s1_mm2),
                (&mut jack.s2_mm2, j.s2_mm2),
                (&mut jack.friction_ext_n, j.friction_ext_n),
                (&mut jack.friction_ret_n, j.friction_ret_n),
            ] {
                if let Some(v) = given {
                    *value = v;
                }
            }
        }
        if let Some(e) = &self.edges {
            if let Some(v) = e.overlap_um {
                edges.overlap_um = v;
            }
            if let Some(v) = e.radius_um {
                edges.radius_um = v;
            }
            if let Some(v) = e.diametral_clearance_um {
                edges.diametral_clearance_um = v;
            }
        }
        if let Some(f) = &self.flow {
            if let Some(v) = f.cq {
                flow.cq = v;
            }
            if let Some(v) = f.lambda_t {
                flow.lambda_t = v;
            }
        }
        if let Some(r) = &self.restriction {
            if let Some(v) = r.enabled {
                restriction.enabled = v;
            }
            if let Some(v) = r.diameter_mm {
                restriction.diameter_mm = v;
            }
        }
        if let Some(s) = &self.supply {
            if let Some(v) = s.supply_bar {
                supply.supply_bar = v;
            }
            if let Some(v) = s.return_bar {
                supply.return_bar = v;
            }
        }
    }
}

/// One number for the four edges, or four.
fn one_or_four<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 4], D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum OneOrFour {
        One(f64),
        Four([f64; 4]),
    }
    Ok(match OneOrFour::deserialize(d)? {
        OneOrFour::One(v) => [v; 4],
        OneOrFour::Four(v) => v,
    })
}
