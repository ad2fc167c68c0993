//! A numeric parameter's [`DesignKey`]: the key a [`Param`] writes (`Param::key`) as a
//! typed key, for the validation errors and the slider marks of its field.

use super::key::{DesignKey, Field, SlotField, SlotTable};
use super::param::{EdgeIndex, Param};

impl From<Param> for DesignKey {
    /// The key of a numeric parameter (`Param::key`'s path).
    fn from(p: Param) -> Self {
        let slot = |table, field| Self::slot(table, field);
        let edge = |field, e: EdgeIndex| Self::of(field).at(e.index());
        match p {
            Param::TemperatureC => Field::TemperatureC.into(),
            Param::DensityKgM3 => Field::DensityKgM3.into(),
            Param::ViscosityCst => Field::ViscosityCst.into(),
            Param::SupplyBar => Field::SupplyBar.into(),
            Param::ReturnBar => Field::ReturnBar.into(),
            Param::SlotCount => slot(SlotTable::Slot, SlotField::Count),
            Param::SmallBaseMm => slot(SlotTable::Slot, SlotField::SmallBaseMm),
            Param::LargeBaseMm => slot(SlotTable::Slot, SlotField::LargeBaseMm),
            Param::FullOpenAreaMm2 => slot(SlotTable::Slot, SlotField::FullOpenAreaMm2),
            Param::LengthMm => slot(SlotTable::Slot, SlotField::LengthMm),
            Param::Chamber2SlotCount => slot(SlotTable::Chamber2, SlotField::Count),
            Param::Chamber2SmallBaseMm => slot(SlotTable::Chamber2, SlotField::SmallBaseMm),
            Param::Chamber2LargeBaseMm => slot(SlotTable::Chamber2, SlotField::LargeBaseMm),
            Param::Chamber2FullOpenAreaMm2 => slot(SlotTable::Chamber2, SlotField::FullOpenAreaMm2),
            Param::Chamber2LengthMm => slot(SlotTable::Chamber2, SlotField::LengthMm),
            Param::Overlap(e) => edge(Field::OverlapUm, e),
            Param::Radius(e) => edge(Field::RadiusUm, e),
            Param::ClearanceUm => Field::ClearanceUm.into(),
            Param::Cq => Field::Cq.into(),
            Param::LambdaT => Field::LambdaT.into(),
            Param::RestrictionEnabled => Field::RestrictionEnabled.into(),
            Param::DiameterMm => Field::DiameterMm.into(),
            Param::XMaxMm => Field::XMaxMm.into(),
            Param::LeverRatio => Field::LeverRatio.into(),
            Param::S1Mm2 => Field::S1Mm2.into(),
            Param::S2Mm2 => Field::S2Mm2.into(),
            Param::FrictionExtN => Field::FrictionExtN.into(),
            Param::FrictionRetN => Field::FrictionRetN.into(),
            Param::LoadN => Field::LoadN.into(),
            Param::DynamicModel => Field::DynamicModel.into(),
            Param::BulkModulusBar => Field::BulkModulusBar.into(),
            Param::DeadVolumeCm3 => Field::DeadVolumeCm3.into(),
            Param::StrokeHalfMm => Field::StrokeHalfMm.into(),
            Param::MassKg => Field::MassKg.into(),
            Param::FrictionSmoothingMmS => Field::FrictionSmoothingMmS.into(),
            Param::SpringNPerMm => Field::SpringNPerMm.into(),
            Param::SupplyVolumeCm3 => Field::SupplyVolumeCm3.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_key_is_its_design_key_and_parses_back() {
        for p in Param::ALL {
            let k = DesignKey::from(p);
            assert_eq!(k.to_string(), p.key());
            assert_eq!(DesignKey::parse(p.key()), Some(k), "{}", p.key());
        }
        for r in crate::design::ranges::ALL {
            assert_eq!(
                DesignKey::parse(&r.key.to_string()),
                Some(r.key),
                "{}",
                r.key
            );
        }
    }
}
