//! The numeric design parameters as one enum: each one's file key, label, unit and
//! allowed range, and how to read and write it in a [`Design`]. The design panel, the
//! Monte Carlo, the DOE, the recordings and the slider marks name parameters through it,
//! so that a misspelt key in the code is a compile error; text keys (a CSV column, a
//! `--factor` argument) are parsed once at the edge with [`Param::from_key`].

use super::file::Design;
use super::ranges::{self, Range};
use super::sections::{DynamicsSection, FluidSection};
use super::slot::SlotSection;
use crate::model::closed_loop::ModelKind;

/// One of the four metering edges a–d (the index of `edges.overlap_um[i]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EdgeIndex {
    /// Edge a: chamber 1 to return.
    A,
    /// Edge b: supply to chamber 1.
    B,
    /// Edge c: supply to chamber 2.
    C,
    /// Edge d: chamber 2 to return.
    D,
}

impl EdgeIndex {
    /// All four, in file order.
    pub const ALL: [Self; 4] = [Self::A, Self::B, Self::C, Self::D];

    /// The array index in the file (0…3).
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A numeric design parameter (booleans as 0/1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Param {
    /// Oil temperature (°C); the fluid by temperature.
    TemperatureC,
    /// Oil density (kg/m³); the fluid by density and viscosity.
    DensityKgM3,
    /// Oil kinematic viscosity (cSt).
    ViscosityCst,
    /// Supply pressure upstream of the restriction (bar, gauge).
    SupplyBar,
    /// Return pressure (bar, gauge).
    ReturnBar,
    /// Identical slots per edge.
    SlotCount,
    /// Slot width at the metering edge, small base a (mm).
    SmallBaseMm,
    /// Slot width at full opening, large base b (mm); the slot given by its bases.
    LargeBaseMm,
    /// Full-open area of all slots S_max (mm²); the slot given by its area.
    FullOpenAreaMm2,
    /// Slot length along the stroke h (mm).
    LengthMm,
    /// Chamber 2's own slot (SPEC E20): identical slots per edge c, d.
    Chamber2SlotCount,
    /// Chamber 2's slot width at the metering edge a (mm).
    Chamber2SmallBaseMm,
    /// Chamber 2's slot width at full opening b (mm); its slot given by its bases.
    Chamber2LargeBaseMm,
    /// Chamber 2's full-open area of all slots S_max (mm²); its slot given by its area.
    Chamber2FullOpenAreaMm2,
    /// Chamber 2's slot length h (mm).
    Chamber2LengthMm,
    /// Overlap u of an edge (µm).
    Overlap(EdgeIndex),
    /// Edge radius r of an edge (µm).
    Radius(EdgeIndex),
    /// Diametral clearance (µm).
    ClearanceUm,
    /// Limit flow coefficient C_q.
    Cq,
    /// Transition flow number λ_t.
    LambdaT,
    /// Restriction fitted (0/1).
    RestrictionEnabled,
    /// Restriction diameter σ (mm).
    DiameterMm,
    /// Maximum spool opening x_max (mm).
    XMaxMm,
    /// Lever ratio G.
    LeverRatio,
    /// Extension chamber area S1 (mm²).
    S1Mm2,
    /// Retraction chamber area S2 (mm²).
    S2Mm2,
    /// Seal friction opposing extension (N).
    FrictionExtN,
    /// Seal friction opposing retraction (N).
    FrictionRetN,
    /// External load (N), positive opposes extension.
    LoadN,
    /// The closed loop's dynamic model (1) or quasi-static (0).
    DynamicModel,
    /// Bulk modulus (bar).
    BulkModulusBar,
    /// Dead volume per chamber (cm³).
    DeadVolumeCm3,
    /// Half stroke of the jack (mm).
    StrokeHalfMm,
    /// Moving mass (kg).
    MassKg,
    /// Friction smoothing speed (mm/s).
    FrictionSmoothingMmS,
    /// Load spring rate (N/mm).
    SpringNPerMm,
    /// Supply line volume (cm³).
    SupplyVolumeCm3,
}

use EdgeIndex::{A, B, C, D};

/// Written as its file key (`"edges.overlap_um[1]"`), so that a plan or a tolerance list
/// in JSON or a recording reads as the design file does.
impl serde::Serialize for Param {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

impl<'de> serde::Deserialize<'de> for Param {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let key = String::deserialize(d)?;
        Self::parse(&key).map_err(serde::de::Error::custom)
    }
}

/// A text key that names no numeric design parameter.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("'{key}' is not a numeric design parameter")]
pub struct UnknownParam {
    /// The key given.
    pub key: String,
}

impl std::fmt::Display for Param {
    /// Its file key.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.key())
    }
}

impl Param {
    /// Every parameter, in file order.
    pub const ALL: [Self; 43] = [
        Self::TemperatureC,
        Self::DensityKgM3,
        Self::ViscosityCst,
        Self::SupplyBar,
        Self::ReturnBar,
        Self::SlotCount,
        Self::SmallBaseMm,
        Self::LargeBaseMm,
        Self::FullOpenAreaMm2,
        Self::LengthMm,
        Self::Chamber2SlotCount,
        Self::Chamber2SmallBaseMm,
        Self::Chamber2LargeBaseMm,
        Self::Chamber2FullOpenAreaMm2,
        Self::Chamber2LengthMm,
        Self::Overlap(A),
        Self::Overlap(B),
        Self::Overlap(C),
        Self::Overlap(D),
        Self::Radius(A),
        Self::Radius(B),
        Self::Radius(C),
        Self::Radius(D),
        Self::ClearanceUm,
        Self::Cq,
        Self::LambdaT,
        Self::RestrictionEnabled,
        Self::DiameterMm,
        Self::XMaxMm,
        Self::LeverRatio,
        Self::S1Mm2,
        Self::S2Mm2,
        Self::FrictionExtN,
        Self::FrictionRetN,
        Self::LoadN,
        Self::DynamicModel,
        Self::BulkModulusBar,
        Self::DeadVolumeCm3,
        Self::StrokeHalfMm,
        Self::MassKg,
        Self::FrictionSmoothingMmS,
        Self::SpringNPerMm,
        Self::SupplyVolumeCm3,
    ];

    /// The key in the design file, e.g. `slot.small_base_mm`, `edges.overlap_um[1]`.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::TemperatureC => "fluid.temperature_c",
            Self::DensityKgM3 => "fluid.density_kg_m3",
            Self::ViscosityCst => "fluid.viscosity_cst",
            Self::SupplyBar => "supply.supply_bar",
            Self::ReturnBar => "supply.return_bar",
            Self::SlotCount => "slot.count",
            Self::SmallBaseMm => "slot.small_base_mm",
            Self::LargeBaseMm => "slot.large_base_mm",
            Self::FullOpenAreaMm2 => "slot.full_open_area_mm2",
            Self::LengthMm => "slot.length_mm",
            Self::Chamber2SlotCount => "slot.chamber2.count",
            Self::Chamber2SmallBaseMm => "slot.chamber2.small_base_mm",
            Self::Chamber2LargeBaseMm => "slot.chamber2.large_base_mm",
            Self::Chamber2FullOpenAreaMm2 => "slot.chamber2.full_open_area_mm2",
            Self::Chamber2LengthMm => "slot.chamber2.length_mm",
            Self::Overlap(A) => "edges.overlap_um[0]",
            Self::Overlap(B) => "edges.overlap_um[1]",
            Self::Overlap(C) => "edges.overlap_um[2]",
            Self::Overlap(D) => "edges.overlap_um[3]",
            Self::Radius(A) => "edges.radius_um[0]",
            Self::Radius(B) => "edges.radius_um[1]",
            Self::Radius(C) => "edges.radius_um[2]",
            Self::Radius(D) => "edges.radius_um[3]",
            Self::ClearanceUm => "edges.diametral_clearance_um",
            Self::Cq => "flow.cq",
            Self::LambdaT => "flow.lambda_t",
            Self::RestrictionEnabled => "restriction.enabled",
            Self::DiameterMm => "restriction.diameter_mm",
            Self::XMaxMm => "stroke.x_max_mm",
            Self::LeverRatio => "stroke.lever_ratio",
            Self::S1Mm2 => "jack.s1_mm2",
            Self::S2Mm2 => "jack.s2_mm2",
            Self::FrictionExtN => "jack.friction_ext_n",
            Self::FrictionRetN => "jack.friction_ret_n",
            Self::LoadN => "jack.load_n",
            Self::DynamicModel => "dynamics.dynamic_model",
            Self::BulkModulusBar => "dynamics.bulk_modulus_bar",
            Self::DeadVolumeCm3 => "dynamics.dead_volume_cm3",
            Self::StrokeHalfMm => "dynamics.stroke_half_mm",
            Self::MassKg => "dynamics.mass_kg",
            Self::FrictionSmoothingMmS => "dynamics.friction_smoothing_mm_s",
            Self::SpringNPerMm => "dynamics.spring_n_per_mm",
            Self::SupplyVolumeCm3 => "dynamics.supply_volume_cm3",
        }
    }

    /// The parameter of a file key; `None` for a key that names none.
    #[must_use]
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The parameter of a file key.
    ///
    /// # Errors
    /// [`UnknownParam`] for a key that names none.
    pub fn parse(key: &str) -> Result<Self, UnknownParam> {
        Self::from_key(key).ok_or_else(|| UnknownParam {
            key: key.to_string(),
        })
    }

    /// The short label of its field in the design panel (what a test clicks by).
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::TemperatureC => "oil temperature",
            Self::DensityKgM3 => "density ρ",
            Self::ViscosityCst => "viscosity ν",
            Self::SupplyBar => "supply",
            Self::ReturnBar => "return",
            Self::SlotCount => "slots n",
            Self::SmallBaseMm => "small base a",
            Self::LargeBaseMm => "large base b",
            Self::FullOpenAreaMm2 => "S_max (all slots)",
            Self::LengthMm => "slot length h",
            Self::Chamber2SlotCount => "chamber 2 slots n",
            Self::Chamber2SmallBaseMm => "chamber 2 small base a",
            Self::Chamber2LargeBaseMm => "chamber 2 large base b",
            Self::Chamber2FullOpenAreaMm2 => "chamber 2 S_max (all slots)",
            Self::Chamber2LengthMm => "chamber 2 slot length h",
            Self::Overlap(A) => "overlap a",
            Self::Overlap(B) => "overlap b",
            Self::Overlap(C) => "overlap c",
            Self::Overlap(D) => "overlap d",
            Self::Radius(A) => "radius a",
            Self::Radius(B) => "radius b",
            Self::Radius(C) => "radius c",
            Self::Radius(D) => "radius d",
            Self::ClearanceUm => "diametral clearance",
            Self::Cq => "C_q",
            Self::LambdaT => "λ_t",
            Self::RestrictionEnabled => "restriction fitted",
            Self::DiameterMm => "diameter σ",
            Self::XMaxMm => "x_max",
            Self::LeverRatio => "lever ratio G",
            Self::S1Mm2 => "S1 (extension)",
            Self::S2Mm2 => "S2 (retraction)",
            Self::FrictionExtN => "friction, extension",
            Self::FrictionRetN => "friction, retraction",
            Self::LoadN => "load",
            Self::DynamicModel => "dynamic model",
            Self::BulkModulusBar => "bulk modulus β",
            Self::DeadVolumeCm3 => "dead volume per chamber",
            Self::StrokeHalfMm => "half stroke",
            Self::MassKg => "moving mass",
            Self::FrictionSmoothingMmS => "friction smoothing",
            Self::SpringNPerMm => "spring",
            Self::SupplyVolumeCm3 => "supply node volume",
        }
    }

    /// Its allowed range (SPEC §12 where it gives one); `None` for the booleans.
    #[must_use]
    pub fn range(self) -> Option<Range> {
        Some(match self {
            Self::TemperatureC => ranges::TEMPERATURE_C,
            Self::DensityKgM3 => ranges::DENSITY,
            Self::ViscosityCst => ranges::VISCOSITY,
            Self::SupplyBar => ranges::SUPPLY_BAR,
            Self::ReturnBar => ranges::RETURN_BAR,
            Self::SlotCount | Self::Chamber2SlotCount => ranges::SLOT_COUNT,
            Self::SmallBaseMm | Self::Chamber2SmallBaseMm => ranges::SMALL_BASE_MM,
            Self::LargeBaseMm | Self::Chamber2LargeBaseMm => ranges::LARGE_BASE_MM,
            Self::FullOpenAreaMm2 | Self::Chamber2FullOpenAreaMm2 => ranges::FULL_OPEN_AREA_MM2,
            Self::LengthMm | Self::Chamber2LengthMm => ranges::LENGTH_MM,
            Self::Overlap(_) => ranges::OVERLAP_UM,
            Self::Radius(_) => ranges::RADIUS_UM,
            Self::ClearanceUm => ranges::CLEARANCE_UM,
            Self::Cq => ranges::CQ,
            Self::LambdaT => ranges::LAMBDA_T,
            Self::DiameterMm => ranges::DIAMETER_MM,
            Self::XMaxMm => ranges::X_MAX_MM,
            Self::LeverRatio => ranges::LEVER_RATIO,
            Self::S1Mm2 => ranges::S1_MM2,
            Self::S2Mm2 => ranges::S2_MM2,
            Self::FrictionExtN => ranges::FRICTION_EXT_N,
            Self::FrictionRetN => ranges::FRICTION_RET_N,
            Self::LoadN => ranges::LOAD_N,
            Self::BulkModulusBar => ranges::BULK_MODULUS_BAR,
            Self::DeadVolumeCm3 => ranges::DEAD_VOLUME_CM3,
            Self::StrokeHalfMm => ranges::STROKE_HALF_MM,
            Self::MassKg => ranges::MASS_KG,
            Self::FrictionSmoothingMmS => ranges::FRICTION_SMOOTHING_MM_S,
            Self::SpringNPerMm => ranges::SPRING_N_PER_MM,
            Self::SupplyVolumeCm3 => ranges::SUPPLY_VOLUME_CM3,
            Self::RestrictionEnabled | Self::DynamicModel => return None,
        })
    }

    /// Its unit as shown after numbers (empty for a pure number).
    #[must_use]
    pub fn unit(self) -> &'static str {
        self.range().map_or("", |r| r.unit)
    }

    /// Its value in `d` (file units); `None` where `d` does not give it (the fluid by
    /// temperature has no density, the slot by its area no large base, a profile slot no
    /// bases, area or length — its vertices are its shape —, a design without
    /// `[dynamics]` no dynamic parameters).
    #[must_use]
    pub fn get(self, d: &Design) -> Option<f64> {
        let dy = d.dynamics.as_ref();
        let bool01 = |b: bool| if b { 1.0 } else { 0.0 };
        let profile = d.slot.profile_mm.is_some();
        let chamber2 = d.slot.chamber2.as_deref();
        let chamber2_profile = chamber2.is_some_and(|c| c.profile_mm.is_some());
        match self {
            Self::SmallBaseMm | Self::LargeBaseMm | Self::FullOpenAreaMm2 | Self::LengthMm
                if profile =>
            {
                None
            }
            Self::Chamber2SmallBaseMm
            | Self::Chamber2LargeBaseMm
            | Self::Chamber2FullOpenAreaMm2
            | Self::Chamber2LengthMm
                if chamber2_profile =>
            {
                None
            }
            Self::Chamber2SlotCount => chamber2.map(|c| f64::from(c.count)),
            Self::Chamber2SmallBaseMm => chamber2.map(|c| c.small_base_mm),
            Self::Chamber2LargeBaseMm => chamber2.and_then(|c| c.large_base_mm),
            Self::Chamber2FullOpenAreaMm2 => chamber2.and_then(|c| c.full_open_area_mm2),
            Self::Chamber2LengthMm => chamber2.map(|c| c.length_mm),
            Self::TemperatureC => d.fluid.temperature_c,
            Self::DensityKgM3 => d.fluid.density_kg_m3,
            Self::ViscosityCst => d.fluid.viscosity_cst,
            Self::SupplyBar => Some(d.supply.supply_bar),
            Self::ReturnBar => Some(d.supply.return_bar),
            Self::SlotCount => Some(f64::from(d.slot.count)),
            Self::SmallBaseMm => Some(d.slot.small_base_mm),
            Self::LargeBaseMm => d.slot.large_base_mm,
            Self::FullOpenAreaMm2 => d.slot.full_open_area_mm2,
            Self::LengthMm => Some(d.slot.length_mm),
            Self::Overlap(e) => Some(d.edges.overlap_um[e.index()]),
            Self::Radius(e) => Some(d.edges.radius_um[e.index()]),
            Self::ClearanceUm => Some(d.edges.diametral_clearance_um),
            Self::Cq => Some(d.flow.cq),
            Self::LambdaT => Some(d.flow.lambda_t),
            Self::RestrictionEnabled => Some(bool01(d.restriction.enabled)),
            Self::DiameterMm => Some(d.restriction.diameter_mm),
            Self::XMaxMm => Some(d.stroke.x_max_mm),
            Self::LeverRatio => Some(d.stroke.lever_ratio),
            Self::S1Mm2 => Some(d.jack.s1_mm2),
            Self::S2Mm2 => Some(d.jack.s2_mm2),
            Self::FrictionExtN => Some(d.jack.friction_ext_n),
            Self::FrictionRetN => Some(d.jack.friction_ret_n),
            Self::LoadN => Some(d.jack.load_n),
            Self::DynamicModel => dy.map(|y| bool01(y.model == ModelKind::Dynamic)),
            Self::BulkModulusBar => dy.map(|y| y.bulk_modulus_bar),
            Self::DeadVolumeCm3 => dy.map(|y| y.dead_volume_cm3),
            Self::StrokeHalfMm => dy.map(|y| y.stroke_half_mm),
            Self::MassKg => dy.map(|y| y.mass_kg),
            Self::FrictionSmoothingMmS => dy.map(|y| y.friction_smoothing_mm_s),
            Self::SpringNPerMm => dy.map(|y| y.spring_n_per_mm),
            Self::SupplyVolumeCm3 => dy.map(|y| y.supply_volume_cm3),
        }
    }

    /// Sets it in `d` (file units). `LargeBaseMm` / `FullOpenAreaMm2` switch the slot to
    /// that form, `TemperatureC` the fluid to the temperature form; a small base of a
    /// rectangular slot moves both bases; a dynamic parameter adds `[dynamics]` with the
    /// SPEC's defaults if `d` had none, a chamber 2 parameter `[slot.chamber2]` as a copy
    /// of `[slot]`. Validation is the design's, afterwards.
    pub fn set(self, d: &mut Design, v: f64) {
        fn dynamics(d: &mut Design) -> &mut DynamicsSection {
            d.dynamics.get_or_insert_with(DynamicsSection::default)
        }
        fn chamber2(d: &mut Design) -> &mut SlotSection {
            let shared = d.slot.with_widths_scaled(1.0);
            d.slot.chamber2.get_or_insert_with(|| Box::new(shared))
        }
        match self {
            Self::Chamber2SlotCount => set_slot_count(chamber2(d), v),
            Self::Chamber2SmallBaseMm => set_small_base(chamber2(d), v),
            Self::Chamber2LargeBaseMm => set_large_base(chamber2(d), v),
            Self::Chamber2FullOpenAreaMm2 => set_full_open_area(chamber2(d), v),
            Self::Chamber2LengthMm => chamber2(d).length_mm = v,
            Self::TemperatureC => {
                d.fluid = FluidSection {
                    temperature_c: Some(v),
                    density_kg_m3: None,
                    viscosity_cst: None,
                };
            }
            Self::DensityKgM3 => d.fluid.density_kg_m3 = Some(v),
            Self::ViscosityCst => d.fluid.viscosity_cst = Some(v),
            Self::SupplyBar => d.supply.supply_bar = v,
            Self::ReturnBar => d.supply.return_bar = v,
            Self::SlotCount => set_slot_count(&mut d.slot, v),
            Self::SmallBaseMm => set_small_base(&mut d.slot, v),
            Self::LargeBaseMm => set_large_base(&mut d.slot, v),
            Self::FullOpenAreaMm2 => set_full_open_area(&mut d.slot, v),
            Self::LengthMm => d.slot.length_mm = v,
            Self::Overlap(e) => d.edges.overlap_um[e.index()] = v,
            Self::Radius(e) => d.edges.radius_um[e.index()] = v,
            Self::ClearanceUm => d.edges.diametral_clearance_um = v,
            Self::Cq => d.flow.cq = v,
            Self::LambdaT => d.flow.lambda_t = v,
            Self::RestrictionEnabled => d.restriction.enabled = v >= 0.5,
            Self::DiameterMm => d.restriction.diameter_mm = v,
            Self::XMaxMm => d.stroke.x_max_mm = v,
            Self::LeverRatio => d.stroke.lever_ratio = v,
            Self::S1Mm2 => d.jack.s1_mm2 = v,
            Self::S2Mm2 => d.jack.s2_mm2 = v,
            Self::FrictionExtN => d.jack.friction_ext_n = v,
            Self::FrictionRetN => d.jack.friction_ret_n = v,
            Self::LoadN => d.jack.load_n = v,
            Self::DynamicModel => {
                dynamics(d).model = if v >= 0.5 {
                    ModelKind::Dynamic
                } else {
                    ModelKind::QuasiStatic
                };
            }
            Self::BulkModulusBar => dynamics(d).bulk_modulus_bar = v,
            Self::DeadVolumeCm3 => dynamics(d).dead_volume_cm3 = v,
            Self::StrokeHalfMm => dynamics(d).stroke_half_mm = v,
            Self::MassKg => dynamics(d).mass_kg = v,
            Self::FrictionSmoothingMmS => dynamics(d).friction_smoothing_mm_s = v,
            Self::SpringNPerMm => dynamics(d).spring_n_per_mm = v,
            Self::SupplyVolumeCm3 => dynamics(d).supply_volume_cm3 = v,
        }
    }
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn set_slot_count(s: &mut SlotSection, v: f64) {
    s.count = v.round().clamp(0.0, 64.0) as u32;
}

/// A rectangular slot's small base moves both bases.
fn set_small_base(s: &mut SlotSection, v: f64) {
    let rectangular = s.large_base_mm == Some(s.small_base_mm);
    s.small_base_mm = v;
    if rectangular {
        s.large_base_mm = Some(v);
    }
}

fn set_large_base(s: &mut SlotSection, v: f64) {
    s.large_base_mm = Some(v);
    s.full_open_area_mm2 = None;
}

fn set_full_open_area(s: &mut SlotSection, v: f64) {
    s.full_open_area_mm2 = Some(v);
    s.large_base_mm = None;
}

impl Design {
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

    /// Whether the design gives `p` (a value to read, or the oil temperature, which a
    /// design given by its viscosity has too): what a DOE factor or a tolerance may move.
    #[must_use]
    pub fn gives(&self, p: Param) -> bool {
        p == Param::TemperatureC || p.get(self).is_some()
    }

    /// Sets a numeric parameter by its file key (a [`Param`]'s; see [`Param::set`]).
    ///
    /// # Errors
    /// [`UnknownParam`]: the key is not a numeric design parameter.
    pub fn set_parameter(&mut self, key: &str, v: f64) -> Result<(), UnknownParam> {
        Param::parse(key)?.set(self, v);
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_names_one_parameter_and_reads_back() {
        let mut d = crate::design::presets::default_design();
        d.dynamics = Some(DynamicsSection::default());
        for p in Param::ALL {
            assert_eq!(Param::from_key(p.key()), Some(p), "{}", p.key());
            if let Some(r) = p.range() {
                // Its range is the one the file validation uses for that key.
                assert_eq!(ranges::for_key(p.into()), Some(r), "{}", p.key());
                let v = 0.5 * (r.min + r.max);
                let mut e = d.clone();
                p.set(&mut e, v);
                let back = p.get(&e).unwrap_or(f64::NAN);
                let expected = if matches!(p, Param::SlotCount | Param::Chamber2SlotCount) {
                    v.round()
                } else {
                    v
                };
                assert_eq!(back, expected, "{}", p.key());
            }
        }
        assert_eq!(Param::from_key("slot.small_base"), None);
    }

    #[test]
    fn a_profile_slot_gives_no_bases_so_no_tool_moves_them_for_nothing() {
        // The model meters a profile slot through its vertices: a DOE factor or a
        // tolerance on a base would change nothing, so the design does not give them.
        let mut d = crate::design::presets::default_design();
        assert!(d.gives(Param::SmallBaseMm));
        d.slot
            .set_profile(vec![[0.0, 0.8], [0.5, 1.4], [0.93, 2.4]]);
        for p in [
            Param::SmallBaseMm,
            Param::LargeBaseMm,
            Param::FullOpenAreaMm2,
            Param::LengthMm,
        ] {
            assert_eq!(p.get(&d), None, "{}", p.key());
            assert!(!d.gives(p), "{}", p.key());
        }
        assert!(d.gives(Param::SlotCount));
    }
}
