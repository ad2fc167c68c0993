//! The keys of the design file as a type: a [`DesignKey`] names one value (or table) of
//! the file — a [`Field`], an array index where the key has one, and whether it is body
//! 2's own (`tandem.body2.`) — and writes itself as the file's key path
//! (`edges.overlap_um[1]`, `stability.cases[2].name`, `tandem.body2.flow.cq`), so that
//! every message and file reads as before while the code names keys by type.

use std::fmt;

/// A `[slot]`-like table of the design file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SlotTable {
    /// `[slot]`, chamber 1's (and chamber 2's without its own).
    Slot,
    /// `[slot.chamber2]`, chamber 2's own slot (SPEC E20).
    Chamber2,
    /// `[backup.slot]`, the back-up spool's.
    Backup,
    /// `[backup.slot.chamber2]`.
    BackupChamber2,
}

impl SlotTable {
    /// Every table, the longest path first (what [`DesignKey::parse`] tries in order).
    const LONGEST_FIRST: [Self; 4] = [
        Self::BackupChamber2,
        Self::Backup,
        Self::Chamber2,
        Self::Slot,
    ];

    /// Its path in the file, e.g. `slot.chamber2`.
    #[must_use]
    pub fn path(self) -> &'static str {
        match self {
            Self::Slot => "slot",
            Self::Chamber2 => "slot.chamber2",
            Self::Backup => "backup.slot",
            Self::BackupChamber2 => "backup.slot.chamber2",
        }
    }

    /// Its `chamber2` table (itself for a chamber 2 table: there is no deeper one).
    #[must_use]
    pub fn chamber2(self) -> Self {
        match self {
            Self::Slot | Self::Chamber2 => Self::Chamber2,
            Self::Backup | Self::BackupChamber2 => Self::BackupChamber2,
        }
    }
}

/// A key of a `[slot]`-like table, or the table itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SlotField {
    /// The table as a whole (a combination of its keys).
    Table,
    /// `count`.
    Count,
    /// `small_base_mm`.
    SmallBaseMm,
    /// `large_base_mm`.
    LargeBaseMm,
    /// `full_open_area_mm2`.
    FullOpenAreaMm2,
    /// `length_mm`.
    LengthMm,
    /// `profile_mm` (a vertex with an index).
    ProfileMm,
}

impl SlotField {
    /// Every key of a table (not the table itself).
    const KEYS: [Self; 6] = [
        Self::Count,
        Self::SmallBaseMm,
        Self::LargeBaseMm,
        Self::FullOpenAreaMm2,
        Self::LengthMm,
        Self::ProfileMm,
    ];

    /// Its name in the table; empty for the table itself.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Table => "",
            Self::Count => "count",
            Self::SmallBaseMm => "small_base_mm",
            Self::LargeBaseMm => "large_base_mm",
            Self::FullOpenAreaMm2 => "full_open_area_mm2",
            Self::LengthMm => "length_mm",
            Self::ProfileMm => "profile_mm",
        }
    }
}

/// A value or table of the design file, without its index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Field {
    /// `format_version`.
    FormatVersion,
    /// `name`.
    Name,
    /// `fluid`.
    Fluid,
    /// `fluid.temperature_c`.
    TemperatureC,
    /// `fluid.density_kg_m3`.
    DensityKgM3,
    /// `fluid.viscosity_cst`.
    ViscosityCst,
    /// `supply.supply_bar`.
    SupplyBar,
    /// `supply.return_bar`.
    ReturnBar,
    /// A key of a `[slot]`-like table (or the table).
    Slot(SlotTable, SlotField),
    /// `edges.overlap_um`.
    OverlapUm,
    /// `edges.radius_um`.
    RadiusUm,
    /// `edges.diametral_clearance_um`.
    ClearanceUm,
    /// `flow.cq`.
    Cq,
    /// `flow.lambda_t`.
    LambdaT,
    /// `flow.jet_angle_deg`.
    JetAngleDeg,
    /// `restriction.enabled`.
    RestrictionEnabled,
    /// `restriction.diameter_mm`.
    DiameterMm,
    /// `restriction.cq`.
    RestrictionCq,
    /// `stroke.x_max_mm`.
    XMaxMm,
    /// `stroke.lever_ratio`.
    LeverRatio,
    /// `stroke.spool_friction_n`.
    SpoolFrictionN,
    /// `jack.s1_mm2`.
    S1Mm2,
    /// `jack.s2_mm2`.
    S2Mm2,
    /// `jack.friction_ext_n`.
    FrictionExtN,
    /// `jack.friction_ret_n`.
    FrictionRetN,
    /// `jack.load_n`.
    LoadN,
    /// `dynamics.dynamic_model`.
    DynamicModel,
    /// `dynamics.bulk_modulus_bar`.
    BulkModulusBar,
    /// `dynamics.dead_volume_cm3`.
    DeadVolumeCm3,
    /// `dynamics.stroke_half_mm`.
    StrokeHalfMm,
    /// `dynamics.mass_kg`.
    MassKg,
    /// `dynamics.friction_smoothing_mm_s`.
    FrictionSmoothingMmS,
    /// `dynamics.spring_n_per_mm`.
    SpringNPerMm,
    /// `dynamics.supply_volume_cm3`.
    SupplyVolumeCm3,
    /// `dynamics.lever_backlash_um`.
    LeverBacklashUm,
    /// `dynamics.anchorage_stiffness_n_per_mm`.
    AnchorageStiffnessNPerMm,
    /// `dynamics.end_stop_stiffness_n_per_mm`.
    EndStopStiffnessNPerMm,
    /// `stability.anchorage_factors`.
    AnchorageFactors,
    /// `stability.mass_factors`.
    MassFactors,
    /// `stability.load_fractions`.
    LoadFractions,
    /// `stability.hold_s`.
    HoldS,
    /// `stability.cases`.
    Cases,
    /// `stability.cases[i].name` (a case's index sits after `stability.cases`).
    CaseName,
    /// `stability.cases[i].amplitude_mm`.
    CaseAmplitudeMm,
    /// `stability.cases[i].rise_s`.
    CaseRiseS,
    /// `stability.cases[i].freq_hz`.
    CaseFreqHz,
    /// `stability.cases[i].cycles`.
    CaseCycles,
    /// `stability.cases[i].beyond_mm`.
    CaseBeyondMm,
    /// `backup.overlap_um`.
    BackupOverlapUm,
    /// `backup.radius_um`.
    BackupRadiusUm,
    /// `backup.diametral_clearance_um`.
    BackupClearanceUm,
    /// `backup.stroke_mm`.
    BackupStrokeMm,
    /// `backup.spring_preload_n`.
    SpringPreloadN,
    /// `backup.spring_rate_n_per_mm`.
    SpringRateNPerMm,
    /// `tandem.desync_um`.
    DesyncUm,
}

impl Field {
    /// Every field outside the slot tables, in file order.
    const PLAIN: [Self; 54] = [
        Self::FormatVersion,
        Self::Name,
        Self::Fluid,
        Self::TemperatureC,
        Self::DensityKgM3,
        Self::ViscosityCst,
        Self::SupplyBar,
        Self::ReturnBar,
        Self::OverlapUm,
        Self::RadiusUm,
        Self::ClearanceUm,
        Self::Cq,
        Self::LambdaT,
        Self::JetAngleDeg,
        Self::RestrictionEnabled,
        Self::DiameterMm,
        Self::RestrictionCq,
        Self::XMaxMm,
        Self::LeverRatio,
        Self::SpoolFrictionN,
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
        Self::LeverBacklashUm,
        Self::AnchorageStiffnessNPerMm,
        Self::EndStopStiffnessNPerMm,
        Self::AnchorageFactors,
        Self::MassFactors,
        Self::LoadFractions,
        Self::HoldS,
        Self::Cases,
        Self::CaseName,
        Self::CaseAmplitudeMm,
        Self::CaseRiseS,
        Self::CaseFreqHz,
        Self::CaseCycles,
        Self::CaseBeyondMm,
        Self::BackupOverlapUm,
        Self::BackupRadiusUm,
        Self::BackupClearanceUm,
        Self::BackupStrokeMm,
        Self::SpringPreloadN,
        Self::SpringRateNPerMm,
        Self::DesyncUm,
    ];

    /// Its path in the file outside the slot tables, e.g. `edges.overlap_um`; a
    /// stability case's as `stability.cases.name` (without the case's index).
    fn plain_path(self) -> &'static str {
        match self {
            Self::FormatVersion => "format_version",
            Self::Name => "name",
            Self::Fluid => "fluid",
            Self::TemperatureC => "fluid.temperature_c",
            Self::DensityKgM3 => "fluid.density_kg_m3",
            Self::ViscosityCst => "fluid.viscosity_cst",
            Self::SupplyBar => "supply.supply_bar",
            Self::ReturnBar => "supply.return_bar",
            Self::Slot(..) => "",
            Self::OverlapUm => "edges.overlap_um",
            Self::RadiusUm => "edges.radius_um",
            Self::ClearanceUm => "edges.diametral_clearance_um",
            Self::Cq => "flow.cq",
            Self::LambdaT => "flow.lambda_t",
            Self::JetAngleDeg => "flow.jet_angle_deg",
            Self::RestrictionEnabled => "restriction.enabled",
            Self::DiameterMm => "restriction.diameter_mm",
            Self::RestrictionCq => "restriction.cq",
            Self::XMaxMm => "stroke.x_max_mm",
            Self::LeverRatio => "stroke.lever_ratio",
            Self::SpoolFrictionN => "stroke.spool_friction_n",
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
            Self::LeverBacklashUm => "dynamics.lever_backlash_um",
            Self::AnchorageStiffnessNPerMm => "dynamics.anchorage_stiffness_n_per_mm",
            Self::EndStopStiffnessNPerMm => "dynamics.end_stop_stiffness_n_per_mm",
            Self::AnchorageFactors => "stability.anchorage_factors",
            Self::MassFactors => "stability.mass_factors",
            Self::LoadFractions => "stability.load_fractions",
            Self::HoldS => "stability.hold_s",
            Self::Cases => "stability.cases",
            Self::CaseName => "stability.cases.name",
            Self::CaseAmplitudeMm => "stability.cases.amplitude_mm",
            Self::CaseRiseS => "stability.cases.rise_s",
            Self::CaseFreqHz => "stability.cases.freq_hz",
            Self::CaseCycles => "stability.cases.cycles",
            Self::CaseBeyondMm => "stability.cases.beyond_mm",
            Self::BackupOverlapUm => "backup.overlap_um",
            Self::BackupRadiusUm => "backup.radius_um",
            Self::BackupClearanceUm => "backup.diametral_clearance_um",
            Self::BackupStrokeMm => "backup.stroke_mm",
            Self::SpringPreloadN => "backup.spring_preload_n",
            Self::SpringRateNPerMm => "backup.spring_rate_n_per_mm",
            Self::DesyncUm => "tandem.desync_um",
        }
    }

    /// A stability case's key name (`name`, `amplitude_mm` …): its index goes after
    /// `stability.cases`; `None` for any other field.
    fn case_key(self) -> Option<&'static str> {
        self.plain_path().strip_prefix("stability.cases.")
    }

    /// A key body 2 may give of its own under `[tandem.body2]` (its edges, flow,
    /// restriction, supply, areas and seal friction).
    #[must_use]
    pub fn body2_overridable(self) -> bool {
        matches!(
            self,
            Self::OverlapUm
                | Self::RadiusUm
                | Self::ClearanceUm
                | Self::Cq
                | Self::LambdaT
                | Self::JetAngleDeg
                | Self::RestrictionEnabled
                | Self::DiameterMm
                | Self::RestrictionCq
                | Self::SupplyBar
                | Self::ReturnBar
                | Self::S1Mm2
                | Self::S2Mm2
                | Self::FrictionExtN
                | Self::FrictionRetN
        )
    }

    /// A key of `[backup]` (the back-up spool serves both bodies).
    #[must_use]
    pub fn is_backup(self) -> bool {
        matches!(
            self,
            Self::BackupOverlapUm
                | Self::BackupRadiusUm
                | Self::BackupClearanceUm
                | Self::BackupStrokeMm
                | Self::SpringPreloadN
                | Self::SpringRateNPerMm
                | Self::Slot(SlotTable::Backup | SlotTable::BackupChamber2, _)
        )
    }

    /// The field of a path without index (`edges.overlap_um`, `slot.chamber2.count`,
    /// `stability.cases.name`).
    fn parse(path: &str) -> Option<Self> {
        for table in SlotTable::LONGEST_FIRST {
            if path == table.path() {
                return Some(Self::Slot(table, SlotField::Table));
            }
            if let Some(name) = path
                .strip_prefix(table.path())
                .and_then(|r| r.strip_prefix('.'))
                && let Some(f) = SlotField::KEYS.into_iter().find(|f| f.name() == name)
            {
                return Some(Self::Slot(table, f));
            }
        }
        Self::PLAIN.into_iter().find(|f| f.plain_path() == path)
    }
}

impl fmt::Display for Field {
    /// Its path in the file without index, e.g. `slot.chamber2.count`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Slot(table, SlotField::Table) => f.write_str(table.path()),
            Self::Slot(table, field) => write!(f, "{}.{}", table.path(), field.name()),
            other => f.write_str(other.plain_path()),
        }
    }
}

/// A key path of the design file: a [`Field`], an array index where the key has one (an
/// edge, a profile vertex, a stability factor or case), and whether it is body 2's own
/// value under `[tandem.body2]`. Written as the file's path, e.g. `edges.overlap_um[1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DesignKey {
    /// The value or table.
    pub field: Field,
    /// Its array index, if any.
    pub index: Option<usize>,
    /// Under `[tandem.body2]`: body 2's own value.
    pub tandem_body2: bool,
}

impl DesignKey {
    /// The key of `field`, without index, body 1's.
    #[must_use]
    pub const fn of(field: Field) -> Self {
        Self {
            field,
            index: None,
            tandem_body2: false,
        }
    }

    /// The key of a `[slot]`-like table's `field`.
    #[must_use]
    pub const fn slot(table: SlotTable, field: SlotField) -> Self {
        Self::of(Field::Slot(table, field))
    }

    /// Element `index` of this key's array.
    #[must_use]
    pub const fn at(self, index: usize) -> Self {
        Self {
            index: Some(index),
            ..self
        }
    }

    /// The same key under `[tandem.body2]`.
    #[must_use]
    pub const fn of_body2(self) -> Self {
        Self {
            tandem_body2: true,
            ..self
        }
    }

    /// The same key without its index (an array as a whole).
    #[must_use]
    pub const fn whole(self) -> Self {
        Self {
            index: None,
            ..self
        }
    }

    /// Whether `self` is `query`, or an element of it when `query` has no index (the
    /// whole array: `edges.radius_um` holds `edges.radius_um[2]`; `stability.cases`
    /// holds every key of every case).
    #[must_use]
    pub fn is_under(self, query: Self) -> bool {
        if self.tandem_body2 != query.tandem_body2 {
            return false;
        }
        if query.index.is_none()
            && query.field == Field::Cases
            && self.field.case_key().is_some()
            && self.index.is_some()
        {
            return true;
        }
        self.field == query.field && (query.index.is_none() || self.index == query.index)
    }

    /// The key of a path as the file and the messages write it; `None` for a path that
    /// names no key (parsed once at an edge that has text, as a test's or a panel's).
    #[must_use]
    pub fn parse(path: &str) -> Option<Self> {
        let (tandem_body2, rest) = match path.strip_prefix("tandem.body2.") {
            Some(rest) => (true, rest),
            None => (false, path),
        };
        let (base, index) = match rest.split_once('[') {
            None => (rest.to_string(), None),
            Some((head, tail)) => {
                let (digits, after) = tail.split_once(']')?;
                if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                    return None;
                }
                (format!("{head}{after}"), Some(digits.parse().ok()?))
            }
        };
        let key = Self {
            field: Field::parse(&base)?,
            index,
            tandem_body2,
        };
        // Only the form that writes back the same (the index where the file puts it).
        (key.to_string() == path).then_some(key)
    }
}

impl From<Field> for DesignKey {
    fn from(field: Field) -> Self {
        Self::of(field)
    }
}

impl fmt::Display for DesignKey {
    /// The file's path: `edges.overlap_um[1]`, `stability.cases[2].name`,
    /// `tandem.body2.flow.cq`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.tandem_body2 {
            f.write_str("tandem.body2.")?;
        }
        match (self.field.case_key(), self.index) {
            (Some(name), Some(i)) => write!(f, "stability.cases[{i}].{name}"),
            (_, Some(i)) => write!(f, "{}[{i}]", self.field),
            (_, None) => write!(f, "{}", self.field),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_with_an_index_a_table_or_body_2_write_as_the_file_does() {
        for path in [
            "edges.overlap_um[1]",
            "stability.cases[2].amplitude_mm",
            "stability.cases",
            "stability.anchorage_factors[0]",
            "slot.profile_mm[3]",
            "slot.chamber2",
            "backup.slot.chamber2.full_open_area_mm2",
            "tandem.body2.edges.overlap_um[0]",
            "tandem.body2.flow.cq",
            "fluid",
            "name",
        ] {
            let k = DesignKey::parse(path).unwrap_or_else(|| panic!("{path}"));
            assert_eq!(k.to_string(), path);
        }
        for wrong in [
            "edges.overlap",
            "edges.overlap_um[x]",
            "edges.overlap_um[]",
            "stability.cases.name[2]",
            "slot.chamber2.chamber2",
            "tandem.body2.",
        ] {
            assert_eq!(DesignKey::parse(wrong), None, "{wrong}");
        }
    }

    #[test]
    fn an_array_holds_its_elements_and_the_cases_every_case_key() {
        let radius = DesignKey::of(Field::RadiusUm);
        assert!(radius.at(2).is_under(radius));
        assert!(!radius.is_under(radius.at(2)));
        assert!(!radius.at(1).is_under(radius.at(2)));
        assert!(!radius.at(2).of_body2().is_under(radius));
        let cases = DesignKey::of(Field::Cases);
        assert!(DesignKey::of(Field::CaseName).at(1).is_under(cases));
        assert!(!DesignKey::of(Field::OverlapUm).is_under(cases));
    }
}
