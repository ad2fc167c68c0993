//! How the sheet reads a requirement (SPEC §18): the source study's reading by default,
//! every other reading a named option, and each item's one-sentence definition with its
//! SPEC reference. The readings are limits of the user's sheet (`dead_stroke_reading`,
//! `small_amplitude_reading`, `reversibility_reading` in a limits file, or
//! `--dead-stroke-reading` … on the command line).

use std::fmt;
use std::str::FromStr;

/// A reading option: its key (limits file and command line) and its label.
pub trait Reading: Copy + Eq + Default + 'static {
    /// Every reading, the default first.
    const ALL: &'static [Self];
    /// The limits-file key of the option, e.g. `dead_stroke_reading`.
    const OPTION: &'static str;
    /// Its key, e.g. `overlap`.
    fn key(self) -> &'static str;
    /// What it reads, as the sheet says it.
    fn label(self) -> &'static str;
    /// The keys, for help texts and errors: `overlap | flow-threshold | …`.
    #[must_use]
    fn keys() -> String {
        Self::ALL
            .iter()
            .map(|r| r.key())
            .collect::<Vec<_>>()
            .join(" | ")
    }
    /// The reading of `key`.
    ///
    /// # Errors
    /// The option, the key and the keys allowed.
    fn parse_key(key: &str) -> Result<Self, ReadingError> {
        Self::ALL
            .iter()
            .copied()
            .find(|r| r.key() == key)
            .ok_or_else(|| ReadingError {
                option: Self::OPTION,
                key: key.to_string(),
                allowed: Self::keys(),
            })
    }
}

/// A reading's key that names none of its options.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{option} = '{key}': must be one of {allowed}")]
pub struct ReadingError {
    /// The option, e.g. `dead_stroke_reading`.
    pub option: &'static str,
    /// The key given.
    pub key: String,
    /// The keys allowed: `overlap | flow-threshold | …`.
    pub allowed: String,
}

macro_rules! reading_enum {
    ($(#[$doc:meta])* $name:ident, $option:literal, { $($(#[$vdoc:meta])* $variant:ident => $key:literal, $label:literal;)+ }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)+
        }

        impl Reading for $name {
            const ALL: &'static [Self] = &[$(Self::$variant),+];
            const OPTION: &'static str = $option;
            fn key(self) -> &'static str {
                match self { $(Self::$variant => $key),+ }
            }
            fn label(self) -> &'static str {
                match self { $(Self::$variant => $label),+ }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.pad(self.key())
            }
        }

        impl FromStr for $name {
            type Err = ReadingError;
            fn from_str(s: &str) -> Result<Self, ReadingError> {
                Self::parse_key(s)
            }
        }

        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.key())
            }
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let key = String::deserialize(d)?;
                Self::parse_key(&key).map_err(serde::de::Error::custom)
            }
        }
    };
}

reading_enum!(
    /// The dead stroke's reading (SPEC §18).
    DeadStrokeReading, "dead_stroke_reading", {
        /// The study's: the overlap per side, E21 (default), against half the limit.
        #[default]
        Overlap => "overlap", "overlap per side (E21, the study's)";
        /// The lever band where |Q_L| is under the flow threshold (SPEC §6), against
        /// the whole limit.
        FlowThreshold => "flow-threshold", "flow-threshold band (SPEC §6)";
        /// The lever band where |v| is under the speed threshold at the design load,
        /// seals included, against the whole limit.
        SpeedThreshold => "speed-threshold", "speed-threshold band at the design load";
    }
);

reading_enum!(
    /// The small-amplitude response's reading (SPEC §18).
    SmallAmplitudeReading, "small_amplitude_reading", {
        /// Rod peak-to-peak over lever peak-to-peak after settling (default).
        #[default]
        PeakToPeak => "peak-to-peak", "rod p-p / lever p-p after settling";
        /// The ratio of the fundamentals (the transferometer's gain).
        Fundamental => "fundamental", "ratio of the fundamentals";
    }
);

reading_enum!(
    /// The reversibility load's reading (SPEC §18).
    ReversibilityReading, "reversibility_reading", {
        /// The study's: the blocked hydraulic force at full opening, seal-free
        /// `(P1·S1 − P2·S2)(±x_max, v = 0)` (default).
        #[default]
        Hydraulic => "hydraulic", "blocked hydraulic force at full opening, seal-free (the study's)";
        /// Less the seal that opposes the motion: the load the servo can still drive.
        LessSeals => "less-seals", "less the seal opposing the motion (the load still driven)";
        /// Plus the opposite seal: the load that back-drives the servo.
        BackDriving => "back-driving", "plus the opposite seal (the load that back-drives it)";
    }
);

/// The reversibility loads of one driving body (or the bodies together) at full
/// opening, each reading, `(extension, retraction)` (N, magnitudes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReversibilityLoads {
    /// The blocked hydraulic force `|P1·S1 − P2·S2|` at `±x_max`, `v = 0`.
    pub hydraulic_n: (f64, f64),
    /// The seals that oppose extension and retraction (N).
    pub seals_n: (f64, f64),
}

impl ReversibilityLoads {
    /// The loads as `reading` reads them: hydraulic; less `F_ext` extending, `F_ret`
    /// retracting; or plus `F_ret` extending, `F_ext` retracting (N).
    #[must_use]
    pub fn read(&self, reading: ReversibilityReading) -> (f64, f64) {
        let (h_ext, h_ret) = self.hydraulic_n;
        let (f_ext, f_ret) = self.seals_n;
        match reading {
            ReversibilityReading::Hydraulic => (h_ext, h_ret),
            ReversibilityReading::LessSeals => (h_ext - f_ext, h_ret - f_ret),
            ReversibilityReading::BackDriving => (h_ext + f_ret, h_ret + f_ext),
        }
    }

    /// Two bodies side by side, each its own (the tandem adding forces and seals).
    #[must_use]
    pub fn plus(&self, other: &Self) -> Self {
        Self {
            hydraulic_n: (
                self.hydraulic_n.0 + other.hydraulic_n.0,
                self.hydraulic_n.1 + other.hydraulic_n.1,
            ),
            seals_n: (
                self.seals_n.0 + other.seals_n.0,
                self.seals_n.1 + other.seals_n.1,
            ),
        }
    }

    /// `k` of them side by side (the bodies of the tandem adding their forces and seals).
    #[must_use]
    pub fn times(&self, k: f64) -> Self {
        Self {
            hydraulic_n: (k * self.hydraulic_n.0, k * self.hydraulic_n.1),
            seals_n: (k * self.seals_n.0, k * self.seals_n.1),
        }
    }
}

/// Each item's definition: one sentence with its SPEC reference (§18 gives the
/// study's). An unknown id has none.
#[must_use]
pub fn definition(id: &str) -> &'static str {
    match id {
        "no_load_speed_extension" => {
            "The jack's steady speed at full opening X = +x_max with no load, seals included (SPEC §7, E12–E13)."
        }
        "no_load_speed_retraction" => {
            "The jack's steady speed at full opening X = −x_max with no load, seals included (SPEC §7, E12–E13)."
        }
        "dead_stroke" => {
            "The largest lever travel that moves no load (study Table 2, AIR 8520: 0.2 mm, i.e. 0.1 mm each way; SPEC §18, E21)."
        }
        "mixability" => {
            "The largest |v_new − v_ref| over every opening of both directions against the existing servo's speed gain (SPEC §8)."
        }
        "reversibility_extension" | "reversibility_retraction" => {
            "The load to obtain a null speed with a full-opening valve, all bodies (study Table 2; SPEC §7, §18)."
        }
        "small_amplitude" => {
            "The rod's displacement over a 0.35 mm peak-to-peak lever input, in % of the input (SPEC §9, §18)."
        }
        "internal_leakage" => {
            "The largest supply-to-return flow with the ports blocked over the stroke, all bodies (SPEC §6)."
        }
        "seized_consumption" => {
            "The supply flow with the main spool seized at full opening, through the restriction (SPEC §10, §13)."
        }
        "pct_pilot" => {
            "The share of the stroke at which the slot's open area equals the restriction's (study eq 55, SPEC E11, §18)."
        }
        "desync_lever" => {
            "The lever distance between the two bodies' zero-force openings, as the bench measures it (SPEC §13)."
        }
        "one_body_reversibility_extension" | "one_body_reversibility_retraction" => {
            "The reversibility load with one circuit lost, the other body driving alone against both bodies' seals: the study's per-body halves (SPEC §7, §13, §18)."
        }
        "one_body_speed_ratio" => {
            "The no-load speed over the speed at the maximum load, one body failed (study 3…4; SPEC §15)."
        }
        "end_stop_load" => {
            "The end stops' design load, 1.2 × (servo force at nominal pressure + pilot load) (SPEC §15)."
        }
        "pump_flow_budget" => {
            "With one servo seized at its seized consumption, the speed the pump's flow leaves each other servo (SPEC §15)."
        }
        "bode" => {
            "The closed-loop frequency response to a sine on the lever, gain and phase inside the templates (SPEC §9)."
        }
        "oil_temperature" => {
            "The design's oil temperature against the qualified range, MIL-H-83282 (SPEC §2, §11)."
        }
        "input_load" => {
            "The force to move the input lever, both bodies working (study Table 2: ≤ 3 N; problems above 5 N; SPEC E22, §18)."
        }
        "one_body_input_load" => {
            "The force to move the input lever with one circuit lost, the worse body (study Table 2: ≤ 3 N; SPEC E22, §18)."
        }
        "rated_flow_70bar" => {
            "The load flow at full opening under a 70 bar valve pressure drop, ports shorted, no restriction: the valve's catalogue figure (study §2.4.1; SPEC §18)."
        }
        "filter" => {
            "The protection filter of the servo's supply (study Table 2: 100 µm), stated by the designer (SPEC §18)."
        }
        "external_leakage" => {
            "The external leakage at the rod seals (study Table 2: 1 drop per 100 full-stroke movements new, 1 per 25 in use), stated by the designer (SPEC §18)."
        }
        "lever_loads" => {
            "The input lever's and the stops' strength loads per FAR/JAR (study Table 2), stated by the designer (SPEC §18)."
        }
        _ => "",
    }
}

/// How an item without reading options is read (its fixed reading).
#[must_use]
pub fn fixed_reading(id: &str) -> &'static str {
    match id {
        "no_load_speed_extension" | "no_load_speed_retraction" => {
            "one body at full opening, no load, its seals"
        }
        "mixability" => "worst |Δv| over the compared openings",
        "internal_leakage" => "largest ports-blocked consumption × bodies",
        "seized_consumption" => {
            "cases 3/4 mean with a back-up stage (as the study measured), else the closed formula"
        }
        "pct_pilot" => "edge b's open area against πσ²/4",
        "desync_lever" => "G·|x_F0,1 − (x_F0,2 − δ)|",
        "one_body_speed_ratio" => "the worse body driving alone, in extension",
        "end_stop_load" => "the larger direction's stall force × bodies",
        "pump_flow_budget" => "extension speed Q/S1, at most the no-load speed",
        "bode" => "worst gain and phase margins over the template's frequencies",
        "oil_temperature" => "given, or MIL-H-83282's temperature of the viscosity",
        "input_load" | "one_body_input_load" => {
            "the largest over the openings of both spools' flow forces (no-load steady motion) and frictions over G; θ and the spool friction are assumptions"
        }
        "rated_flow_70bar" => "Q_L at +x_max, P − R = 70 bar, ports shorted, no restriction",
        "filter" | "external_leakage" | "lever_loads" => {
            "stated by the designer, never judged by computation"
        }
        _ => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_and_a_wrong_key_names_the_option_and_the_choices() {
        for r in DeadStrokeReading::ALL {
            assert_eq!(r.key().parse::<DeadStrokeReading>(), Ok(*r));
        }
        let e = "band".parse::<DeadStrokeReading>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "dead_stroke_reading = 'band': must be one of overlap | flow-threshold | speed-threshold"
        );
        assert_eq!(
            ReversibilityReading::default(),
            ReversibilityReading::Hydraulic
        );
        assert_eq!(
            SmallAmplitudeReading::default(),
            SmallAmplitudeReading::PeakToPeak
        );
    }

    #[test]
    fn the_reversibility_readings_add_or_take_the_seals() {
        let l = ReversibilityLoads {
            hydraulic_n: (1750.0, 1109.5),
            seals_n: (30.0, 60.0),
        };
        assert_eq!(l.read(ReversibilityReading::Hydraulic), (1750.0, 1109.5));
        assert_eq!(l.read(ReversibilityReading::LessSeals), (1720.0, 1049.5));
        assert_eq!(l.read(ReversibilityReading::BackDriving), (1810.0, 1139.5));
        assert_eq!(
            l.times(2.0).read(ReversibilityReading::LessSeals),
            (3440.0, 2099.0)
        );
    }
}
