//! The responses a virtual test reads from the model ([`Response`]) and the virtual
//! tests themselves: every run of a plan through the static analysis.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use super::plan::{DoeError, Factor, run_design};
use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{Analysis, AnalysisOptions, analyze_design};
use crate::design::Design;

/// A response the model computes (a virtual test).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Response {
    /// No-load speed in extension (mm/s).
    NoLoadSpeedExtension,
    /// No-load speed in retraction (mm/s).
    NoLoadSpeedRetraction,
    /// Dead stroke at the lever (mm).
    DeadStroke,
    /// Mixability worst |Δv| (mm/s).
    WorstDv,
    /// Largest internal leakage, one body (L/min).
    MaxLeakage,
    /// Seized-spool consumption (L/min).
    SeizedConsumption,
    /// %pilot.
    PctPilot,
    /// Pressure-gain slope at the null, % of ΔP_max per % of opening (E9 through the
    /// static curves).
    PressureGain,
}

impl Response {
    /// Every response.
    pub const ALL: [Self; 8] = [
        Self::NoLoadSpeedExtension,
        Self::NoLoadSpeedRetraction,
        Self::DeadStroke,
        Self::WorstDv,
        Self::MaxLeakage,
        Self::SeizedConsumption,
        Self::PctPilot,
        Self::PressureGain,
    ];

    /// Name with unit.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::NoLoadSpeedExtension => "no-load speed ext [mm/s]",
            Self::NoLoadSpeedRetraction => "no-load speed ret [mm/s]",
            Self::DeadStroke => "dead stroke [mm]",
            Self::WorstDv => "worst |Δv| [mm/s]",
            Self::MaxLeakage => "max leakage [L/min]",
            Self::SeizedConsumption => "seized consumption [L/min]",
            Self::PctPilot => "%pilot [%]",
            Self::PressureGain => "pressure-gain slope at null [%/%]",
        }
    }

    /// Name with unit, and the reading in force for a response a sheet item reads
    /// (the dead stroke, SPEC §18).
    #[must_use]
    pub fn label_in(self, limits: &crate::analysis::SpecLimits) -> String {
        use crate::analysis::spec::readings::Reading as _;
        match self {
            Self::DeadStroke => format!("dead stroke, {} [mm]", limits.dead_stroke_reading.label()),
            other => other.label().to_string(),
        }
    }

    /// Short key for files and the command line.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::NoLoadSpeedExtension => "speed_ext_mm_s",
            Self::NoLoadSpeedRetraction => "speed_ret_mm_s",
            Self::DeadStroke => "dead_stroke_mm",
            Self::WorstDv => "worst_dv_mm_s",
            Self::MaxLeakage => "max_leakage_l_min",
            Self::SeizedConsumption => "seized_l_min",
            Self::PctPilot => "pct_pilot",
            Self::PressureGain => "pressure_gain_pct_per_pct",
        }
    }

    /// Parses [`Response::key`].
    #[must_use]
    pub fn parse(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.key() == key)
    }

    /// Its value in an analysis (display units); NaN when not defined (no reference,
    /// no restriction).
    #[must_use]
    pub fn value(self, a: &Analysis) -> f64 {
        use crate::units::{m_s_to_mm_s, m3_s_to_l_min};
        let f = &a.figures;
        match self {
            Self::NoLoadSpeedExtension => m_s_to_mm_s(f.no_load_speed_extension_m_s),
            Self::NoLoadSpeedRetraction => m_s_to_mm_s(f.no_load_speed_retraction_m_s),
            // The sheet's own item, so that the response follows the reading in force
            // (SPEC §18: the overlap per side by default).
            Self::DeadStroke => a
                .spec
                .iter()
                .find(|i| i.id == "dead_stroke")
                .and_then(|i| i.value)
                .unwrap_or(f64::NAN),
            Self::WorstDv => a
                .mixability
                .as_ref()
                .map_or(f64::NAN, |m| m_s_to_mm_s(m.max_abs_dv_m_s)),
            Self::MaxLeakage => m3_s_to_l_min(f.max_leakage_m3_s),
            Self::SeizedConsumption => m3_s_to_l_min(f.seized_consumption_m3_s),
            Self::PctPilot => f.pct_pilot.unwrap_or(f64::NAN),
            Self::PressureGain => f.pressure_gain_pct_per_pct.unwrap_or(f64::NAN),
        }
    }
}

/// Virtual tests: the model's responses at every run (rows × responses, display units;
/// NaN where a run makes no valid geometry), runs spread over the cores.
///
/// # Errors
/// [`DoeError`].
#[allow(clippy::too_many_arguments)]
pub fn virtual_tests(
    base: &Design,
    factors: &[Factor],
    plan_runs: &[Vec<f64>],
    responses: &[Response],
    reference: &SpeedReference,
    limits: &crate::analysis::SpecLimits,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<Vec<Vec<f64>>, DoeError> {
    plan_runs
        .par_iter()
        .map(|values| {
            if cancel.load(Ordering::Relaxed) {
                return Err(DoeError::Cancelled);
            }
            let row = model_responses(
                &run_design(base, factors, values),
                responses,
                reference,
                limits,
            );
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(row)
        })
        .collect()
}

/// One virtual test: `design`'s `responses` by the static analysis (display units; NaN
/// for all when the design makes no valid geometry or a solve fails).
#[must_use]
pub fn model_responses(
    design: &Design,
    responses: &[Response],
    reference: &SpeedReference,
    limits: &crate::analysis::SpecLimits,
) -> Vec<f64> {
    let options = AnalysisOptions {
        points: 201,
        load_points: 11,
        limits: limits.clone(),
    };
    match design.to_servo() {
        Ok(servo) => match analyze_design(design, &servo, Some(reference), &options) {
            Ok(a) => responses.iter().map(|r| r.value(&a)).collect(),
            Err(_) => vec![f64::NAN; responses.len()],
        },
        Err(_) => vec![f64::NAN; responses.len()],
    }
}
