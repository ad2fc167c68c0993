//! The bench's measurement uncertainty (SPEC §16, the study's Table 8): pressure and flow
//! 0.3 % of full scale, displacement < 5 µm, metrology 3 µm — editable — carried into the
//! asymptotic estimate's ±, the model update's ±1σ and the grinding campaign's σ_e.
//!
//! Assumptions ([`ASSUMPTION`], shown wherever a figure uses them): each figure of
//! Table 8 bounds its error, read as rectangular (standard uncertainty = bound/√3, GUM
//! type B); full scale is the supply pressure for pressures and the largest measured value
//! for flows, leakage and speeds (the study gives no sensor ranges); each abscissa the
//! asymptotic method fits errs independently by the displacement and by the pressure
//! error over the ramp's slope; a sensor's error is the same on every point of a curve (a
//! calibration error), so it moves a fit as a whole rather than averaging out.

use crate::units::{m_to_um, um_to_m};

/// Where the figures' assumptions are stated.
pub const ASSUMPTION: &str = "bench accuracy (Table 8 bounds, rectangular: σ = bound/√3; full scale = supply pressure for pressures, the largest measured value for flows and speeds; in the fit a sensor errs alike on every point of a curve; in the asymptotic method each fitted abscissa errs by its own reading, so a width takes two; an estimate calibrated on the same test is its metrology)";

/// The bench's accuracy: Table 8's bounds.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BenchAccuracy {
    /// Pressure transducers (% of full scale).
    pub pressure_pct_fs: f64,
    /// Flowmeter (% of full scale).
    pub flow_pct_fs: f64,
    /// Spool displacement (µm).
    pub displacement_um: f64,
    /// Metrology of the overlaps (µm).
    pub metrology_um: f64,
}

impl Default for BenchAccuracy {
    /// The study's Table 8.
    fn default() -> Self {
        Self {
            pressure_pct_fs: 0.3,
            flow_pct_fs: 0.3,
            displacement_um: 5.0,
            metrology_um: 3.0,
        }
    }
}

/// A figure of the bench's accuracy out of its range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{name} = {value} {unit}: must be in 0…{max} {unit}")]
pub struct AccuracyError {
    /// Which figure, e.g. `pressure accuracy`.
    pub name: &'static str,
    /// Its value, in `unit`.
    pub value: f64,
    /// The widest accepted, in `unit`.
    pub max: f64,
    /// `% FS` or `µm`.
    pub unit: &'static str,
}

/// `bound/√3`: the standard uncertainty of a rectangular error within ±bound.
fn rectangular(bound: f64) -> f64 {
    bound / 3f64.sqrt()
}

impl BenchAccuracy {
    /// A perfect bench: every figure 0.
    pub const EXACT: Self = Self {
        pressure_pct_fs: 0.0,
        flow_pct_fs: 0.0,
        displacement_um: 0.0,
        metrology_um: 0.0,
    };
    /// The widest accepted percentage of full scale.
    pub const MAX_PCT_FS: f64 = 10.0;
    /// The widest accepted displacement or metrology bound (µm).
    pub const MAX_UM: f64 = 50.0;

    /// Checks each figure: 0…10 % of full scale, 0…50 µm.
    ///
    /// # Errors
    /// The field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), AccuracyError> {
        for (name, value, max, unit) in [
            (
                "pressure accuracy",
                self.pressure_pct_fs,
                Self::MAX_PCT_FS,
                "% FS",
            ),
            ("flow accuracy", self.flow_pct_fs, Self::MAX_PCT_FS, "% FS"),
            (
                "displacement accuracy",
                self.displacement_um,
                Self::MAX_UM,
                "µm",
            ),
            ("metrology accuracy", self.metrology_um, Self::MAX_UM, "µm"),
        ] {
            if !(0.0..=max).contains(&value) {
                return Err(AccuracyError {
                    name,
                    value,
                    max,
                    unit,
                });
            }
        }
        Ok(())
    }

    /// Standard uncertainty of a pressure (Pa), full scale `supply_pa`.
    #[must_use]
    pub fn pressure_sd_pa(&self, supply_pa: f64) -> f64 {
        rectangular(self.pressure_pct_fs / 100.0 * supply_pa.abs())
    }

    /// Standard uncertainty of a flow, leakage or speed as a share of its full scale.
    #[must_use]
    pub fn flow_sd_fraction(&self) -> f64 {
        rectangular(self.flow_pct_fs / 100.0)
    }

    /// Standard uncertainty of a spool displacement (m).
    #[must_use]
    pub fn displacement_sd_m(&self) -> f64 {
        rectangular(um_to_m(self.displacement_um))
    }

    /// Standard uncertainty of one metrology of an overlap (m).
    #[must_use]
    pub fn metrology_sd_m(&self) -> f64 {
        rectangular(um_to_m(self.metrology_um))
    }

    /// Standard uncertainty of one abscissa of the asymptotic fit (m): the displacement,
    /// and the pressure error over the slope `(P − R)/width` of a ramp `width_m` wide.
    #[must_use]
    pub fn abscissa_sd_m(&self, width_m: f64, supply_pa: f64, return_pa: f64) -> f64 {
        let span = (supply_pa - return_pa).abs().max(f64::MIN_POSITIVE);
        let from_pressure = self.pressure_sd_pa(supply_pa) * width_m.abs() / span;
        self.displacement_sd_m().hypot(from_pressure)
    }

    /// Standard uncertainty of one test's ramp width `x₂ − x₁` (m): its two abscissae.
    #[must_use]
    pub fn width_sd_m(&self, width_m: f64, supply_pa: f64, return_pa: f64) -> f64 {
        std::f64::consts::SQRT_2 * self.abscissa_sd_m(width_m, supply_pa, return_pa)
    }

    /// Standard uncertainty (m) of a calibrated estimate of a pair's apparent-overlap sum,
    /// `width − (width_cal − (u₁ + u₂)_metrology)`: this test's width, the calibration
    /// test's width (taken as wide) and the two overlaps' metrology.
    #[must_use]
    pub fn estimate_sd_m(&self, width_m: f64, supply_pa: f64, return_pa: f64) -> f64 {
        let w = self.width_sd_m(width_m, supply_pa, return_pa);
        (2.0 * w * w + 2.0 * self.metrology_sd_m().powi(2)).sqrt()
    }

    /// Standard uncertainty (m) of a pair's sum estimated on the test its calibration came
    /// from: the estimate is that metrology, `√2·σ_m`.
    #[must_use]
    pub fn metrology_sum_sd_m(&self) -> f64 {
        std::f64::consts::SQRT_2 * self.metrology_sd_m()
    }

    /// The bench's part of the grinding campaign's σ_e (µm): one test's width
    /// uncertainty at the target width `width_um` (the last tests, which decide
    /// acceptance). The calibration's own error is a bias of each valve, part of the
    /// method's own figure.
    #[must_use]
    pub fn campaign_bench_sd_um(&self, width_um: f64, supply_pa: f64, return_pa: f64) -> f64 {
        m_to_um(self.width_sd_m(um_to_m(width_um), supply_pa, return_pa))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 5 µm → 2.887 µm; 0.3 % of 35 bar → 6062 Pa, over a 40 µm ramp's slope
    /// (35 bar / 40 µm) → 0.069 µm; a width's two ends √2 times one; an estimate √2
    /// times a width with the two metrologies (3 µm → 1.732 µm).
    #[test]
    fn uncertainties_by_hand() {
        let a = BenchAccuracy::default();
        let (p, r) = (35e5, 0.0);
        assert!((a.displacement_sd_m() - 2.886_751e-6).abs() < 1e-12);
        assert!((a.pressure_sd_pa(p) - 6_062.178).abs() < 1e-3);
        let x = a.abscissa_sd_m(40e-6, p, r);
        let want = (2.886_751e-6f64).hypot(6_062.178 * 40e-6 / 35e5);
        assert!((x - want).abs() < 1e-12, "{x} {want}");
        let w = a.width_sd_m(40e-6, p, r);
        assert!((w - 2f64.sqrt() * x).abs() < 1e-18);
        let e = a.estimate_sd_m(40e-6, p, r);
        assert!((e - (2.0 * w * w + 2.0 * 1.732_050_8e-6f64.powi(2)).sqrt()).abs() < 1e-12);
        // The campaign: one width's 4.084 µm (√2 · hypot(2.887, 0.069)).
        let s = a.campaign_bench_sd_um(40.0, p, r);
        assert!(
            (s - w * 1e6).abs() < 1e-9 && (s - 4.0836).abs() < 1e-3,
            "{s}"
        );
        // A perfect bench adds nothing.
        assert_eq!(BenchAccuracy::EXACT.campaign_bench_sd_um(40.0, p, r), 0.0);
        assert_eq!(BenchAccuracy::EXACT.estimate_sd_m(40e-6, p, r), 0.0);
    }

    #[test]
    fn out_of_range_figures_are_named() {
        let e = BenchAccuracy {
            displacement_um: -1.0,
            ..BenchAccuracy::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("displacement accuracy = -1 µm") && e.contains("0…50"),
            "{e}"
        );
        assert!(BenchAccuracy::default().validate().is_ok());
    }
}
