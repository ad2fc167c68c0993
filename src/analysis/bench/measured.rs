//! Measured curves from the valve test bench (flow gain, pressure gain, leakage, speed
//! gain), and the error of the model against them.

use super::data_check::{DataError, Table};
use crate::analysis::statics::curves::{AnalysisError, CurveSet, curves_at};
use crate::model::Servo;

/// Unit of the measured openings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpeningUnit {
    /// Spool opening in mm.
    Mm,
    /// Opening in % of x_max (converted with the design's stroke).
    Pct,
}

/// Which measured quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Quantity {
    /// Load flow, ports shorted.
    Flow,
    /// Chamber 1 pressure, ports blocked.
    P1,
    /// Chamber 2 pressure, ports blocked.
    P2,
    /// Internal leakage, ports blocked.
    Leakage,
    /// Jack speed.
    Speed,
}

impl Quantity {
    /// All quantities.
    pub const ALL: [Self; 5] = [Self::Flow, Self::P1, Self::P2, Self::Leakage, Self::Speed];

    /// Short name with the display unit.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Flow => "flow gain [L/min]",
            Self::P1 => "P1 [bar]",
            Self::P2 => "P2 [bar]",
            Self::Leakage => "leakage [L/min]",
            Self::Speed => "speed gain [mm/s]",
        }
    }

    /// The model's value (SI) at grid index `k`.
    #[must_use]
    pub fn model_value(self, c: &CurveSet, k: usize) -> f64 {
        match self {
            Self::Flow => c.load_flow_m3_s[k],
            Self::P1 => c.p1_pa[k],
            Self::P2 => c.p2_pa[k],
            Self::Leakage => c.leakage_m3_s[k],
            Self::Speed => c.speed_m_s[k],
        }
    }
}

/// A measured data set. SI units except the openings, whose unit is `opening_unit`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeasuredData {
    /// File name or label.
    pub name: String,
    /// Openings as written (mm or %), strictly increasing.
    pub opening: Vec<f64>,
    /// Their unit.
    pub opening_unit: Option<OpeningUnit>,
    /// Load flow (m³/s).
    pub flow_m3_s: Option<Vec<f64>>,
    /// Chamber 1 pressure (Pa).
    pub p1_pa: Option<Vec<f64>>,
    /// Chamber 2 pressure (Pa).
    pub p2_pa: Option<Vec<f64>>,
    /// Internal leakage (m³/s).
    pub leakage_m3_s: Option<Vec<f64>>,
    /// Jack speed (m/s).
    pub speed_m_s: Option<Vec<f64>>,
}

impl MeasuredData {
    /// Openings in m for a stroke of `x_max_m`.
    #[must_use]
    pub fn opening_m(&self, x_max_m: f64) -> Vec<f64> {
        match self.opening_unit {
            Some(OpeningUnit::Pct) => self.opening.iter().map(|p| p / 100.0 * x_max_m).collect(),
            _ => self.opening.iter().map(|mm| mm * 1e-3).collect(),
        }
    }

    /// The measured values of `q`, if present.
    #[must_use]
    pub fn values(&self, q: Quantity) -> Option<&[f64]> {
        match q {
            Quantity::Flow => self.flow_m3_s.as_deref(),
            Quantity::P1 => self.p1_pa.as_deref(),
            Quantity::P2 => self.p2_pa.as_deref(),
            Quantity::Leakage => self.leakage_m3_s.as_deref(),
            Quantity::Speed => self.speed_m_s.as_deref(),
        }
    }

    /// Checks the fields built in code (the reader's checks): at least 2 rows, openings
    /// finite and strictly increasing, one finite value of each quantity per opening.
    ///
    /// # Errors
    /// [`DataError`] naming the field, the row's value and what is allowed.
    pub fn validate(&self) -> Result<(), DataError> {
        let data = format!("measured curves '{}'", self.name);
        let t = Table {
            data: &data,
            rows_field: "opening",
            rows: self.opening.len(),
        };
        t.at_least(2)?;
        t.increasing(
            "opening",
            &self.opening,
            0.0,
            self.opening_unit.map_or("mm", |u| match u {
                OpeningUnit::Mm => "mm",
                OpeningUnit::Pct => "%",
            }),
        )?;
        for (field, values) in [
            ("flow_m3_s", &self.flow_m3_s),
            ("p1_pa", &self.p1_pa),
            ("p2_pa", &self.p2_pa),
            ("leakage_m3_s", &self.leakage_m3_s),
            ("speed_m_s", &self.speed_m_s),
        ] {
            if let Some(v) = values {
                t.finite(field, v)?;
            }
        }
        Ok(())
    }

    /// Quantities present.
    #[must_use]
    pub fn quantities(&self) -> Vec<Quantity> {
        Quantity::ALL
            .into_iter()
            .filter(|q| self.values(*q).is_some())
            .collect()
    }
}

/// Error of the model against one measured quantity, in % of its full scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveError {
    /// Quantity.
    pub quantity: Quantity,
    /// Full scale: the largest |measured value| (SI).
    pub full_scale: f64,
    /// Largest |model − measured| in % of full scale.
    pub max_pct_fs: f64,
    /// RMS of model − measured in % of full scale.
    pub rms_pct_fs: f64,
    /// Opening of the largest error (m).
    pub worst_at_m: f64,
}

/// The model at the measured openings.
///
/// # Errors
/// [`AnalysisError`] if a solve fails.
pub fn model_at_measured(
    servo: &Servo,
    measured: &MeasuredData,
) -> Result<CurveSet, AnalysisError> {
    curves_at(servo, measured.opening_m(servo.valve.x_max_m))
}

/// Errors of `model` (evaluated at the measured openings) against `measured`.
#[must_use]
pub fn model_errors(measured: &MeasuredData, model: &CurveSet) -> Vec<CurveError> {
    measured
        .quantities()
        .into_iter()
        .filter_map(|q| {
            let data = measured.values(q)?;
            let fs = data
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(f64::MIN_POSITIVE);
            let (mut worst, mut at, mut sum2) = (0.0f64, 0.0, 0.0);
            for (k, d) in data.iter().enumerate() {
                let e = q.model_value(model, k) - d;
                sum2 += e * e;
                if e.abs() > worst {
                    worst = e.abs();
                    at = model.opening_m[k];
                }
            }
            Some(CurveError {
                quantity: q,
                full_scale: fs,
                max_pct_fs: 100.0 * worst / fs,
                rms_pct_fs: 100.0 * (sum2 / data.len().max(1) as f64).sqrt() / fs,
                worst_at_m: at,
            })
        })
        .collect()
}
