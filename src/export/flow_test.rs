//! `valve-designer speed-from-flow` (SPEC E16): the speed gain predicted from a valve
//! flow-gain test, as CSV (one row per tested opening) or JSON (fixed keys).

use serde::Serialize;

use super::csv::{NonFiniteError, table_to_csv};
use crate::analysis::bench::flow_test::SpeedFromFlow;
use crate::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min, pa_to_bar};

/// Columns of `speed-from-flow --format csv`.
pub const SPEED_FROM_FLOW_COLUMNS: [&str; 7] = [
    "opening_mm",
    "opening_pct",
    "flow_l_min",
    "pv_bar",
    "pc_bar",
    "speed_mm_s",
    "model_speed_mm_s",
];

/// The CSV table: tested opening, measured flow, the pressures used (measured or
/// assumed), the predicted and the model's speed.
///
/// # Errors
/// [`NonFiniteError`] if a value is not finite (an internal error).
pub fn to_csv(r: &SpeedFromFlow) -> Result<String, NonFiniteError> {
    let rows: Vec<Vec<f64>> = (0..r.opening_m.len())
        .map(|k| {
            vec![
                m_to_mm(r.opening_m[k]),
                r.opening_pct[k],
                m3_s_to_l_min(r.flow_m3_s[k]),
                pa_to_bar(r.points[k].valve_supply_pa),
                pa_to_bar(r.points[k].port_pa),
                m_s_to_mm_s(r.speed_m_s[k]),
                m_s_to_mm_s(r.model_speed_m_s[k]),
            ]
        })
        .collect();
    table_to_csv(&SPEED_FROM_FLOW_COLUMNS, &rows)
}

/// Mixability of the predicted speed gain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MixabilityReport {
    /// Largest |v − v_ref| at the tested openings (mm/s).
    pub max_abs_dv_mm_s: f64,
    /// Where (% of x_max).
    pub at_opening_pct: f64,
    /// The limit (mm/s).
    pub tolerance_mm_s: f64,
    /// Every compared opening within it.
    pub pass: bool,
    /// Openings compared (inside the reference's range).
    pub compared_points: usize,
}

/// The JSON report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpeedFromFlowReport {
    /// The design.
    pub design: String,
    /// The test file.
    pub test: String,
    /// `[[opening_mm, speed_mm_s], …]` predicted at the tested openings.
    pub speed_gain: Vec<[f64; 2]>,
    /// `[[opening_mm, speed_mm_s], …]` of the model at the same openings.
    pub model_speed_gain: Vec<[f64; 2]>,
    /// Mixability of the prediction against the reference.
    pub mixability: MixabilityReport,
    /// Which pressures were measured (the others assumed as SPEC E16 says).
    pub measured_pressures: Vec<&'static str>,
}

impl SpeedFromFlowReport {
    /// The report of `r` for `design` and the test's pressures.
    #[must_use]
    pub fn new(design: &str, r: &SpeedFromFlow, measured_pressures: Vec<&'static str>) -> Self {
        let pairs = |v: &[f64]| {
            r.opening_m
                .iter()
                .zip(v)
                .map(|(x, s)| [m_to_mm(*x), m_s_to_mm_s(*s)])
                .collect()
        };
        let m = &r.mixability;
        Self {
            design: design.to_string(),
            test: r.name.clone(),
            speed_gain: pairs(&r.speed_m_s),
            model_speed_gain: pairs(&r.model_speed_m_s),
            mixability: MixabilityReport {
                max_abs_dv_mm_s: m_s_to_mm_s(m.max_abs_dv_m_s),
                at_opening_pct: m.at_opening_pct,
                tolerance_mm_s: m_s_to_mm_s(m.tolerance_m_s),
                pass: m.pass,
                compared_points: m.compared_points,
            },
            measured_pressures,
        }
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a SpeedFromFlowReport always serialises")
    }
}
