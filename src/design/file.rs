//! The design file's whole: [`Design`], its format version and tables, its TOML text,
//! body 2 as a design of its own, and the conversion to the model's SI
//! [`Servo`](crate::model::Servo). Its validation is in `validate.rs`, its numeric
//! parameters in `param.rs`, its default (the selected preset) in `presets.rs`.

use serde::{Deserialize, Serialize};

use super::errors::{DesignError, ValidationErrors};
use super::redundancy::{
    BackupSection, Body2Section, EdgesOverride, FlowOverride, JackOverride, RestrictionOverride,
    SupplyOverride, TandemSection,
};
use super::sections::{
    DynamicsSection, EdgesSection, FlowSection, FluidSection, JackSection, RestrictionSection,
    StrokeSection, SupplySection,
};
use super::slot::{
    SlotSection, model_chamber2_slot, model_slot, slot_full_open_area_mm2, slot_large_base_mm,
};
use super::stability::StabilitySection;
use crate::model::{BackupStage, Fluid, Jack, Restriction, Servo, Valve};
use crate::units::{bar_to_pa, cst_to_m2_s, mm_to_m, mm2_to_m2, um_to_m};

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

impl Body2Section {
    /// Every body-2 key from another design (its edges, flow, restriction, supply and its
    /// jack's areas and seals).
    #[must_use]
    pub fn from_design(other: &Design) -> Self {
        Self {
            edges: Some(EdgesOverride {
                overlap_um: Some(other.edges.overlap_um),
                radius_um: Some(other.edges.radius_um),
                diametral_clearance_um: Some(other.edges.diametral_clearance_um),
            }),
            flow: Some(FlowOverride {
                cq: Some(other.flow.cq),
                lambda_t: Some(other.flow.lambda_t),
            }),
            restriction: Some(RestrictionOverride {
                enabled: Some(other.restriction.enabled),
                diameter_mm: Some(other.restriction.diameter_mm),
            }),
            supply: Some(SupplyOverride {
                supply_bar: Some(other.supply.supply_bar),
                return_bar: Some(other.supply.return_bar),
            }),
            jack: Some(JackOverride {
                s1_mm2: Some(other.jack.s1_mm2),
                s2_mm2: Some(other.jack.s2_mm2),
                friction_ext_n: Some(other.jack.friction_ext_n),
                friction_ret_n: Some(other.jack.friction_ret_n),
            }),
        }
    }
}
