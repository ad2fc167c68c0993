//! The limits of the specification sheet (SPEC §11): the user's requirements, their
//! defaults (the SPEC's), their check and the bounds each item is held to. The figures'
//! thresholds are read from them; the sheet (`sheet.rs`) judges the figures against them.

use super::declared;
use super::manufacturing;
use super::readings::{DeadStrokeReading, ReversibilityReading, SmallAmplitudeReading};

/// The reversibility loads are held to their limits at the sheet's resolution (daN):
/// half the 0.1 daN it shows. The study sized its chambers to give the loads exactly
/// (S1 = 1750 N / 35 bar = 500 mm², E19), and the model's blocked force at full opening
/// falls short of `P·S1` by what the covered edges leak (0.016 N of 1750 N on the
/// selected design), which must not turn a sizing that meets the load into a FAIL.
pub const REVERSIBILITY_RESOLUTION_DAN: f64 = 0.05;

/// The limits of the specification sheet, SPEC §11 (engineering units, as written on
/// the sheet). They belong to the user: edited in the window, kept with the session,
/// saved to and read from a TOML file (`report --spec FILE`); the defaults are the SPEC's.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpecLimits {
    /// Bodies of the tandem jack that the 2-body items add up.
    pub bodies: u32,
    /// No-load speed band, both directions (mm/s).
    pub no_load_speed_min_mm_s: f64,
    /// Upper end of the no-load speed band (mm/s).
    pub no_load_speed_max_mm_s: f64,
    /// Target no-load speed (mm/s).
    pub no_load_speed_target_mm_s: f64,
    /// Largest dead stroke at the lever, both ways together (mm; study Table 2: 0.2 mm,
    /// i.e. 0.1 mm per side in the study's reading).
    pub dead_stroke_max_mm: f64,
    /// How the dead stroke is read (SPEC §18): the study's overlap per side (E21, against
    /// half the limit) by default, or a flow- or speed-threshold band.
    pub dead_stroke_reading: DeadStrokeReading,
    /// How the small-amplitude response is read (SPEC §18): peak to peak by default, or
    /// the fundamentals' ratio.
    pub small_amplitude_reading: SmallAmplitudeReading,
    /// How the reversibility loads are read (SPEC §18): the study's seal-free hydraulic
    /// force by default, less the seals, or plus the opposite seal (back-driving).
    pub reversibility_reading: ReversibilityReading,
    /// Flow threshold that defines the dead band: |Q_L| below this % of its largest value
    /// (SPEC §6: 1 %).
    pub dead_stroke_threshold_pct: f64,
    /// Speed threshold of the speed-based dead-stroke reading shown beside the item: the
    /// lever band where the body moves slower than this at the design load (mm/s).
    pub dead_stroke_speed_mm_s: f64,
    /// Mixability bound on |Δv| (mm/s, strict).
    pub mixability_max_mm_s: f64,
    /// Smallest reversibility load in extension, all bodies (daN).
    pub reversibility_extension_min_dan: f64,
    /// Smallest reversibility load in retraction, all bodies (daN).
    pub reversibility_retraction_min_dan: f64,
    /// Small-amplitude response band (% of input).
    pub small_amplitude_min_pct: f64,
    /// Upper end of the small-amplitude band (%).
    pub small_amplitude_max_pct: f64,
    /// Largest internal leakage, all bodies (L/min).
    pub leakage_max_l_min: f64,
    /// Largest seized-spool consumption (L/min).
    pub seized_consumption_max_l_min: f64,
    /// Largest desynchronisation of the two bodies at the lever (µm, SPEC §13).
    pub desync_lever_max_um: f64,
    /// Smallest reversibility load in extension with one circuit lost, the other body
    /// driving alone (daN): the per-body requirement of SPEC §7.
    pub one_body_reversibility_extension_min_dan: f64,
    /// The same in retraction (daN), SPEC §7 per body.
    pub one_body_reversibility_retraction_min_dan: f64,
    /// Qualified oil temperature range (°C).
    pub temperature_min_c: f64,
    /// Upper end of the oil temperature range (°C).
    pub temperature_max_c: f64,
    /// The largest rod load in extension with one body failed (daN, SPEC §15). An
    /// assumption: the study gives the ratio (3…4), not the load. 155 daN is where a body
    /// like the study's, driving alone against both bodies' Table 4 seals (2 × 3 daN:
    /// stall ≈ 169 daN), gives the middle of that band (≈ 3.5); at the earlier 150 daN
    /// (tuned for 60/120 N seals) the selected design read 2.98, just outside it.
    pub one_body_max_load_dan: f64,
    /// Ratio of the no-load speed to the speed at that load, one body failed (study 3…4).
    pub one_body_speed_ratio_min: f64,
    /// Upper end of the ratio.
    pub one_body_speed_ratio_max: f64,
    /// The end stops' rated load (daN; an assumption): the end-stop design load
    /// `1.2 × (servo force + pilot load)` must not exceed it (SPEC §15).
    pub end_stop_rating_dan: f64,
    /// Pump flow (L/min, SPEC §15: 6 L/min).
    pub pump_flow_l_min: f64,
    /// Servos on the pump, the seized one included (one circuit of each): the study's
    /// §4.5.2 counts 4, the three main servos and the tail servo.
    pub servos_per_pump: u32,
    /// The seized consumption measured on the bench (L/min), used by the pump budget in
    /// place of the computed one when given (the study's §4.5.2: 4.7 L/min at σ 1.25 mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seized_consumption_measured_l_min: Option<f64>,
    /// The speed the pump must leave each other servo when one is seized (mm/s; 0: the
    /// pump is not exhausted).
    pub pump_speed_min_mm_s: f64,
    /// Smallest %pilot (SPEC E11; the study's limit, its eq. 55).
    pub pilot_min_pct: f64,
    /// Smallest rated flow `Q_N` at 70 bar (L/min, SPEC §18); `None`: no limit, the row
    /// is INFO (the catalogue figure).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rated_flow_min_l_min: Option<f64>,
    /// Largest force at the input lever (N, SPEC E22: the study's 3 N; problems above
    /// 5 N), nominal and with one circuit lost.
    pub input_load_max_n: f64,
    /// The designer's statements of the declared items (`[declared.<id>]`: filter,
    /// external_leakage, lever_loads; SPEC §18). An item without one stays DECLARED.
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub declared: declared::Statements,
    /// The manufacturing rules' limits (SPEC §16; warnings, not sheet items).
    pub manufacturing: manufacturing::ManufacturingRules,
}

impl Default for SpecLimits {
    fn default() -> Self {
        Self {
            bodies: 2,
            no_load_speed_min_mm_s: 90.0,
            no_load_speed_max_mm_s: 130.0,
            no_load_speed_target_mm_s: 106.0,
            dead_stroke_max_mm: 0.2,
            dead_stroke_reading: DeadStrokeReading::default(),
            small_amplitude_reading: SmallAmplitudeReading::default(),
            reversibility_reading: ReversibilityReading::default(),
            dead_stroke_threshold_pct: 1.0,
            dead_stroke_speed_mm_s: 1.0,
            mixability_max_mm_s: 10.0,
            reversibility_extension_min_dan: 350.0,
            reversibility_retraction_min_dan: 220.0,
            small_amplitude_min_pct: 80.0,
            small_amplitude_max_pct: 100.0,
            leakage_max_l_min: 0.4,
            seized_consumption_max_l_min: 4.0,
            desync_lever_max_um: 100.0,
            one_body_reversibility_extension_min_dan: 175.0,
            one_body_reversibility_retraction_min_dan: 110.0,
            temperature_min_c: -40.0,
            temperature_max_c: 110.0,
            one_body_max_load_dan: 155.0,
            one_body_speed_ratio_min: 3.0,
            one_body_speed_ratio_max: 4.0,
            end_stop_rating_dan: 1000.0,
            pump_flow_l_min: 6.0,
            servos_per_pump: 4,
            seized_consumption_measured_l_min: None,
            pump_speed_min_mm_s: 0.0,
            pilot_min_pct: 70.0,
            rated_flow_min_l_min: None,
            input_load_max_n: 3.0,
            declared: declared::Statements::new(),
            manufacturing: manufacturing::ManufacturingRules::default(),
        }
    }
}

/// A spec limit that makes no sense, named with its key, its value and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecLimitsError {
    /// A limit that is not a number.
    #[error("{key} = {value}: must be a finite number")]
    NotFinite {
        /// Its key.
        key: &'static str,
        /// Its value.
        value: f64,
    },
    /// A `[manufacturing]` limit.
    #[error(transparent)]
    Manufacturing(#[from] super::manufacturing::ManufacturingLimitError),
    /// A `[declared.<id>]` statement.
    #[error(transparent)]
    Declared(#[from] super::declared::DeclaredError),
    /// A flow that is negative or not a number.
    #[error("{key} = {value_l_min}: must be a finite flow ≥ 0 L/min")]
    NegativeFlow {
        /// Its key.
        key: &'static str,
        /// Its value (L/min).
        value_l_min: f64,
    },
    /// A count outside its range.
    #[error("{key} = {value}: must be in {min}…{max}")]
    CountOutOfRange {
        /// Its key.
        key: &'static str,
        /// Its value.
        value: u32,
        /// Smallest allowed.
        min: u32,
        /// Largest allowed.
        max: u32,
    },
    /// A band whose lower end is above its upper end.
    #[error("{lo_key} = {lo}: must not exceed {hi_key} = {hi}")]
    Inverted {
        /// The lower end's key.
        lo_key: &'static str,
        /// The lower end.
        lo: f64,
        /// The upper end's key.
        hi_key: &'static str,
        /// The upper end.
        hi: f64,
    },
    /// The dead band's flow threshold outside (0, 100) %.
    #[error("dead_stroke_threshold_pct = {value_pct}: must be in (0, 100) % of the largest |Q_L|")]
    DeadStrokeThreshold {
        /// Its value (%).
        value_pct: f64,
    },
    /// A limit that must be positive and is not.
    #[error("{key} = {value}: must be > 0")]
    NotPositive {
        /// Its key.
        key: &'static str,
        /// Its value.
        value: f64,
    },
}

impl SpecLimits {
    /// Checks that every band has its lower end below its upper end and that every limit
    /// is a finite number.
    ///
    /// # Errors
    /// The first limit that is wrong, named with its value.
    pub fn validate(&self) -> Result<(), SpecLimitsError> {
        self.check_finite()?;
        self.manufacturing.validate()?;
        declared::validate(&self.declared)?;
        self.check_flows_and_counts()?;
        self.check_order_and_signs()
    }

    /// Every limit is a finite number.
    fn check_finite(&self) -> Result<(), SpecLimitsError> {
        let values = [
            ("no_load_speed_min_mm_s", self.no_load_speed_min_mm_s),
            ("no_load_speed_max_mm_s", self.no_load_speed_max_mm_s),
            ("no_load_speed_target_mm_s", self.no_load_speed_target_mm_s),
            ("dead_stroke_max_mm", self.dead_stroke_max_mm),
            ("dead_stroke_threshold_pct", self.dead_stroke_threshold_pct),
            ("dead_stroke_speed_mm_s", self.dead_stroke_speed_mm_s),
            ("mixability_max_mm_s", self.mixability_max_mm_s),
            (
                "reversibility_extension_min_dan",
                self.reversibility_extension_min_dan,
            ),
            (
                "reversibility_retraction_min_dan",
                self.reversibility_retraction_min_dan,
            ),
            ("small_amplitude_min_pct", self.small_amplitude_min_pct),
            ("small_amplitude_max_pct", self.small_amplitude_max_pct),
            ("leakage_max_l_min", self.leakage_max_l_min),
            (
                "seized_consumption_max_l_min",
                self.seized_consumption_max_l_min,
            ),
            ("desync_lever_max_um", self.desync_lever_max_um),
            (
                "one_body_reversibility_extension_min_dan",
                self.one_body_reversibility_extension_min_dan,
            ),
            (
                "one_body_reversibility_retraction_min_dan",
                self.one_body_reversibility_retraction_min_dan,
            ),
            ("temperature_min_c", self.temperature_min_c),
            ("temperature_max_c", self.temperature_max_c),
            ("one_body_max_load_dan", self.one_body_max_load_dan),
            ("one_body_speed_ratio_min", self.one_body_speed_ratio_min),
            ("one_body_speed_ratio_max", self.one_body_speed_ratio_max),
            ("end_stop_rating_dan", self.end_stop_rating_dan),
            ("pump_flow_l_min", self.pump_flow_l_min),
            ("pump_speed_min_mm_s", self.pump_speed_min_mm_s),
            ("pilot_min_pct", self.pilot_min_pct),
            ("input_load_max_n", self.input_load_max_n),
        ];
        for (key, value) in values {
            if !value.is_finite() {
                return Err(SpecLimitsError::NotFinite { key, value });
            }
        }
        Ok(())
    }

    /// The optional flows are not negative, the counts within their ranges.
    fn check_flows_and_counts(&self) -> Result<(), SpecLimitsError> {
        for (key, flow) in [
            ("rated_flow_min_l_min", self.rated_flow_min_l_min),
            (
                "seized_consumption_measured_l_min",
                self.seized_consumption_measured_l_min,
            ),
        ] {
            if let Some(value_l_min) = flow
                && !(value_l_min.is_finite() && value_l_min >= 0.0)
            {
                return Err(SpecLimitsError::NegativeFlow { key, value_l_min });
            }
        }
        for (key, value, min, max) in [
            ("bodies", self.bodies, 1, 4),
            ("servos_per_pump", self.servos_per_pump, 2, 20),
        ] {
            if !(min..=max).contains(&value) {
                return Err(SpecLimitsError::CountOutOfRange {
                    key,
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }

    /// Each min is at most its max, the dead-stroke threshold within 0…100 %, the
    /// maxima and ratings positive.
    fn check_order_and_signs(&self) -> Result<(), SpecLimitsError> {
        for (lo_key, lo, hi_key, hi) in [
            (
                "no_load_speed_min_mm_s",
                self.no_load_speed_min_mm_s,
                "no_load_speed_max_mm_s",
                self.no_load_speed_max_mm_s,
            ),
            (
                "small_amplitude_min_pct",
                self.small_amplitude_min_pct,
                "small_amplitude_max_pct",
                self.small_amplitude_max_pct,
            ),
            (
                "temperature_min_c",
                self.temperature_min_c,
                "temperature_max_c",
                self.temperature_max_c,
            ),
            (
                "one_body_speed_ratio_min",
                self.one_body_speed_ratio_min,
                "one_body_speed_ratio_max",
                self.one_body_speed_ratio_max,
            ),
        ] {
            if lo > hi {
                return Err(SpecLimitsError::Inverted {
                    lo_key,
                    lo,
                    hi_key,
                    hi,
                });
            }
        }
        if !(self.dead_stroke_threshold_pct > 0.0 && self.dead_stroke_threshold_pct < 100.0) {
            return Err(SpecLimitsError::DeadStrokeThreshold {
                value_pct: self.dead_stroke_threshold_pct,
            });
        }
        for (key, value) in [
            ("dead_stroke_max_mm", self.dead_stroke_max_mm),
            ("dead_stroke_speed_mm_s", self.dead_stroke_speed_mm_s),
            ("mixability_max_mm_s", self.mixability_max_mm_s),
            ("leakage_max_l_min", self.leakage_max_l_min),
            (
                "seized_consumption_max_l_min",
                self.seized_consumption_max_l_min,
            ),
            ("desync_lever_max_um", self.desync_lever_max_um),
            ("one_body_max_load_dan", self.one_body_max_load_dan),
            ("end_stop_rating_dan", self.end_stop_rating_dan),
            ("pump_flow_l_min", self.pump_flow_l_min),
            ("input_load_max_n", self.input_load_max_n),
        ] {
            if value <= 0.0 {
                return Err(SpecLimitsError::NotPositive { key, value });
            }
        }
        Ok(())
    }
}

impl SpecLimits {
    /// The bounds of item `id` in its sheet unit, (lowest allowed, highest allowed), to
    /// draw on its histogram; `None` for an item without a numeric bound (the Bode
    /// template) or an unknown id.
    #[must_use]
    pub fn bounds(&self, id: &str) -> Option<(Option<f64>, Option<f64>)> {
        let r = REVERSIBILITY_RESOLUTION_DAN;
        Some(match id {
            "no_load_speed_extension" | "no_load_speed_retraction" => (
                Some(self.no_load_speed_min_mm_s),
                Some(self.no_load_speed_max_mm_s),
            ),
            "dead_stroke" => (
                None,
                Some(self.dead_stroke_limit_mm(self.dead_stroke_reading)),
            ),
            "mixability" => (None, Some(self.mixability_max_mm_s)),
            // Held at the sheet's resolution (REVERSIBILITY_RESOLUTION_DAN).
            "reversibility_extension" => (Some(self.reversibility_extension_min_dan - r), None),
            "reversibility_retraction" => (Some(self.reversibility_retraction_min_dan - r), None),
            "small_amplitude" => (
                Some(self.small_amplitude_min_pct),
                Some(self.small_amplitude_max_pct),
            ),
            "internal_leakage" => (None, Some(self.leakage_max_l_min)),
            "seized_consumption" => (None, Some(self.seized_consumption_max_l_min)),
            "desync_lever" => (None, Some(self.desync_lever_max_um)),
            "one_body_reversibility_extension" => (
                Some(self.one_body_reversibility_extension_min_dan - r),
                None,
            ),
            "one_body_reversibility_retraction" => (
                Some(self.one_body_reversibility_retraction_min_dan - r),
                None,
            ),
            "oil_temperature" => (Some(self.temperature_min_c), Some(self.temperature_max_c)),
            "one_body_speed_ratio" => (
                Some(self.one_body_speed_ratio_min),
                Some(self.one_body_speed_ratio_max),
            ),
            "end_stop_load" => (None, Some(self.end_stop_rating_dan)),
            "pump_flow_budget" => (Some(self.pump_speed_min_mm_s), None),
            "pct_pilot" => (Some(self.pilot_min_pct), None),
            "rated_flow_70bar" => (self.rated_flow_min_l_min?.into(), None),
            "input_load" | "one_body_input_load" => (None, Some(self.input_load_max_n)),
            _ => return None,
        })
    }

    /// The limit the dead stroke's value is held to in `reading` (mm): half the limit
    /// per side for the study's overlap reading, the whole limit for a band.
    #[must_use]
    pub fn dead_stroke_limit_mm(&self, reading: DeadStrokeReading) -> f64 {
        match reading {
            DeadStrokeReading::Overlap => 0.5 * self.dead_stroke_max_mm,
            DeadStrokeReading::FlowThreshold | DeadStrokeReading::SpeedThreshold => {
                self.dead_stroke_max_mm
            }
        }
    }
}
