//! Allowed ranges of every design parameter, in the file's engineering units. One table
//! serves file validation, the window's sliders and the property tests. Where SPEC §12
//! gives a slider range it is used as is; elsewhere the range is what the model is
//! physically meaningful and tested over.

use super::key::{DesignKey, Field, SlotField, SlotTable};

/// A closed range `min…max` of a design key, in the key's unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Its key in the design file, e.g. `slot.small_base_mm` (an array's without index).
    pub key: DesignKey,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Unit shown after numbers (may be empty).
    pub unit: &'static str,
}

impl Range {
    /// True when `value` is finite and inside the range.
    #[must_use]
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }

    /// Human text of the range, e.g. `0.1…3 mm`.
    #[must_use]
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{}…{}{unit}", self.min, self.max)
    }
}

macro_rules! range {
    ($name:ident, $field:expr, $min:expr, $max:expr, $unit:literal, $doc:literal) => {
        #[doc = $doc]
        pub const $name: Range = Range {
            key: DesignKey::of($field),
            min: $min,
            max: $max,
            unit: $unit,
        };
    };
}

range!(
    TEMPERATURE_C,
    Field::TemperatureC,
    -40.0,
    110.0,
    "°C",
    "Oil temperature, SPEC §12."
);
range!(
    DENSITY,
    Field::DensityKgM3,
    600.0,
    1200.0,
    "kg/m³",
    "Fluid density override."
);
range!(
    VISCOSITY,
    Field::ViscosityCst,
    0.5,
    5000.0,
    "cSt",
    "Kinematic viscosity override (covers −40…110 °C of MIL-H-83282)."
);
range!(
    SUPPLY_BAR,
    Field::SupplyBar,
    1.0,
    400.0,
    "bar",
    "Supply pressure (gauge)."
);
range!(
    RETURN_BAR,
    Field::ReturnBar,
    0.0,
    50.0,
    "bar",
    "Return pressure (gauge)."
);
range!(
    SLOT_COUNT,
    Field::Slot(SlotTable::Slot, SlotField::Count),
    1.0,
    4.0,
    "",
    "Number of slots, SPEC §12."
);
range!(
    SMALL_BASE_MM,
    Field::Slot(SlotTable::Slot, SlotField::SmallBaseMm),
    0.1,
    3.0,
    "mm",
    "Slot width at the edge `a`, SPEC §12."
);
range!(
    LARGE_BASE_MM,
    Field::Slot(SlotTable::Slot, SlotField::LargeBaseMm),
    0.0,
    6.0,
    "mm",
    "Slot width at full opening `b` (0 allowed: a triangle)."
);
range!(
    FULL_OPEN_AREA_MM2,
    Field::Slot(SlotTable::Slot, SlotField::FullOpenAreaMm2),
    0.01,
    30.0,
    "mm²",
    "Total full-open area of all slots `S_max`."
);
range!(
    LENGTH_MM,
    Field::Slot(SlotTable::Slot, SlotField::LengthMm),
    0.1,
    5.0,
    "mm",
    "Slot length `h`."
);
range!(
    OVERLAP_UM,
    Field::OverlapUm,
    -50.0,
    100.0,
    "µm",
    "Effective overlap per edge, SPEC §12."
);
range!(
    RADIUS_UM,
    Field::RadiusUm,
    0.0,
    100.0,
    "µm",
    "Rounded-edge radius per edge, SPEC §12."
);
range!(
    CLEARANCE_UM,
    Field::ClearanceUm,
    0.0,
    20.0,
    "µm",
    "Diametral clearance, SPEC §12."
);
range!(
    CQ,
    Field::Cq,
    0.5,
    1.0,
    "",
    "Limit flow coefficient, SPEC §12."
);
range!(
    LAMBDA_T,
    Field::LambdaT,
    20.0,
    500.0,
    "",
    "Transition flow number, SPEC §12."
);
range!(
    DIAMETER_MM,
    Field::DiameterMm,
    0.5,
    3.0,
    "mm",
    "Restriction diameter σ, SPEC §12."
);
range!(
    X_MAX_MM,
    Field::XMaxMm,
    0.1,
    5.0,
    "mm",
    "Maximum spool opening."
);
range!(
    LEVER_RATIO,
    Field::LeverRatio,
    0.5,
    20.0,
    "",
    "Lever ratio G."
);
range!(
    JET_ANGLE_DEG,
    Field::JetAngleDeg,
    0.0,
    90.0,
    "°",
    "Jet angle θ of the metering edges' flow force (SPEC E22; an assumption, default 69°)."
);
range!(
    SPOOL_FRICTION_N,
    Field::SpoolFrictionN,
    0.0,
    50.0,
    "N",
    "Friction of each main spool in its back-up spool (SPEC E22; an assumption, default 1 N)."
);
range!(
    S1_MM2,
    Field::S1Mm2,
    10.0,
    10000.0,
    "mm²",
    "Extension chamber area."
);
range!(
    S2_MM2,
    Field::S2Mm2,
    10.0,
    10000.0,
    "mm²",
    "Retraction chamber area."
);
range!(
    FRICTION_EXT_N,
    Field::FrictionExtN,
    0.0,
    5000.0,
    "N",
    "Seal friction in extension."
);
range!(
    FRICTION_RET_N,
    Field::FrictionRetN,
    0.0,
    5000.0,
    "N",
    "Seal friction in retraction."
);
range!(
    LOAD_N,
    Field::LoadN,
    -50000.0,
    50000.0,
    "N",
    "External load, positive opposes extension."
);
range!(
    BULK_MODULUS_BAR,
    Field::BulkModulusBar,
    1000.0,
    30000.0,
    "bar",
    "Effective bulk modulus (oil with entrained air to stiff pipes)."
);
range!(
    DEAD_VOLUME_CM3,
    Field::DeadVolumeCm3,
    0.01,
    1000.0,
    "cm³",
    "Dead volume per chamber."
);
range!(
    STROKE_HALF_MM,
    Field::StrokeHalfMm,
    1.0,
    500.0,
    "mm",
    "Half stroke of the jack."
);
range!(MASS_KG, Field::MassKg, 0.01, 1000.0, "kg", "Moving mass.");
range!(
    FRICTION_SMOOTHING_MM_S,
    Field::FrictionSmoothingMmS,
    0.01,
    100.0,
    "mm/s",
    "Speed over which friction is smoothed."
);
range!(
    SPRING_N_PER_MM,
    Field::SpringNPerMm,
    0.0,
    100_000.0,
    "N/mm",
    "Spring on the body."
);
range!(
    SUPPLY_VOLUME_CM3,
    Field::SupplyVolumeCm3,
    0.01,
    100.0,
    "cm³",
    "Volume of the valve supply node."
);

range!(
    LEVER_BACKLASH_UM,
    Field::LeverBacklashUm,
    0.0,
    500.0,
    "µm",
    "Lever backlash at the lever (SPEC §15; default 0)."
);
range!(
    ANCHORAGE_N_PER_MM,
    Field::AnchorageStiffnessNPerMm,
    100.0,
    1.0e7,
    "N/mm",
    "Anchorage stiffness between rod and structure (SPEC §15; absent: rigid, 1e5 N/mm in the stability matrix)."
);
range!(
    END_STOP_N_PER_MM,
    Field::EndStopStiffnessNPerMm,
    1000.0,
    1.0e8,
    "N/mm",
    "End-stop stiffness at the stroke's ends (SPEC §15; default 1e6 N/mm)."
);

range!(
    STABILITY_FACTOR,
    Field::AnchorageFactors,
    0.01,
    100.0,
    "",
    "A factor of the stability matrix on the nominal anchorage or mass (SPEC §15)."
);
range!(
    STABILITY_LOAD_FRACTION,
    Field::LoadFractions,
    -1.0,
    1.0,
    "",
    "A load of the stability matrix, as a fraction of one body's reversibility load."
);
range!(
    STABILITY_HOLD_S,
    Field::HoldS,
    0.1,
    20.0,
    "s",
    "How long the stability matrix watches the response once the input has stopped."
);
range!(
    CASE_AMPLITUDE_MM,
    Field::CaseAmplitudeMm,
    0.001,
    1000.0,
    "mm",
    "A stability case's step height or sine amplitude at the lever (its magnitude)."
);
range!(
    CASE_RISE_S,
    Field::CaseRiseS,
    1e-4,
    10.0,
    "s",
    "A stability case's rise time."
);
range!(
    CASE_FREQ_HZ,
    Field::CaseFreqHz,
    0.01,
    200.0,
    "Hz",
    "A stability case's sine frequency."
);
range!(
    CASE_CYCLES,
    Field::CaseCycles,
    1.0,
    100.0,
    "",
    "A stability case's whole sine periods."
);
range!(
    CASE_BEYOND_MM,
    Field::CaseBeyondMm,
    0.1,
    100.0,
    "mm",
    "How far past the stop a stability case's lever asks."
);

range!(
    BACKUP_OVERLAP_UM,
    Field::BackupOverlapUm,
    0.0,
    2000.0,
    "µm",
    "Safety-stage overlap of the back-up spool in the sleeve (SPEC §13; default 250 µm)."
);
range!(
    BACKUP_STROKE_MM,
    Field::BackupStrokeMm,
    0.1,
    10.0,
    "mm",
    "Stroke `Y_max` of the back-up spool (default 2·x_max)."
);
range!(
    SPRING_PRELOAD_N,
    Field::SpringPreloadN,
    0.0,
    1000.0,
    "N",
    "Spring box preload (assumption, default 50 N)."
);
range!(
    SPRING_RATE_N_PER_MM,
    Field::SpringRateNPerMm,
    0.0,
    1000.0,
    "N/mm",
    "Spring box rate (assumption, default 10 N/mm)."
);
range!(
    DESYNC_UM,
    Field::DesyncUm,
    -100.0,
    100.0,
    "µm",
    "Desynchronisation at the spool `δ`: body 2's valve sees X + δ (SPEC §13)."
);

/// Every range, in file order.
pub const ALL: [Range; 40] = [
    TEMPERATURE_C,
    DENSITY,
    VISCOSITY,
    SUPPLY_BAR,
    RETURN_BAR,
    SLOT_COUNT,
    SMALL_BASE_MM,
    LARGE_BASE_MM,
    FULL_OPEN_AREA_MM2,
    LENGTH_MM,
    OVERLAP_UM,
    RADIUS_UM,
    CLEARANCE_UM,
    CQ,
    LAMBDA_T,
    DIAMETER_MM,
    X_MAX_MM,
    LEVER_RATIO,
    JET_ANGLE_DEG,
    SPOOL_FRICTION_N,
    S1_MM2,
    S2_MM2,
    FRICTION_EXT_N,
    FRICTION_RET_N,
    LOAD_N,
    BULK_MODULUS_BAR,
    DEAD_VOLUME_CM3,
    STROKE_HALF_MM,
    MASS_KG,
    FRICTION_SMOOTHING_MM_S,
    SPRING_N_PER_MM,
    SUPPLY_VOLUME_CM3,
    LEVER_BACKLASH_UM,
    ANCHORAGE_N_PER_MM,
    END_STOP_N_PER_MM,
    BACKUP_OVERLAP_UM,
    BACKUP_STROKE_MM,
    SPRING_PRELOAD_N,
    SPRING_RATE_N_PER_MM,
    DESYNC_UM,
];

/// The range of a design key; an array element (`edges.overlap_um[1]`) has its array's.
#[must_use]
pub fn for_key(key: DesignKey) -> Option<Range> {
    // Chamber 2's slot (SPEC E20) has `[slot]`'s ranges.
    let base = match key.field {
        Field::Slot(SlotTable::Chamber2, f) => DesignKey {
            field: Field::Slot(SlotTable::Slot, f),
            ..key
        },
        _ => key,
    };
    ALL.iter().copied().find(|r| r.key == base.whole())
}
