//! Hydraulic fluid properties (SPEC §2): MIL-H-83282 density and kinematic viscosity,
//! either given directly or derived from the oil temperature.

/// Fluid properties used by every orifice equation. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Kinematic viscosity ν (m²/s).
    pub viscosity_m2_s: f64,
}

/// Reference points of the MIL-H-83282 correlations (SPEC §2): (temperature °C, value).
const WALTHER_COLD: (f64, f64) = (-40.0, 2000.0);
const WALTHER_HOT: (f64, f64) = (100.0, 3.7);
const DENSITY_COLD: (f64, f64) = (-40.0, 894.0);
const DENSITY_HOT: (f64, f64) = (100.0, 810.0);
const KELVIN_OFFSET: f64 = 273.15;
/// m²/s per cSt.
const M2_S_PER_CST: f64 = 1e-6;

impl Default for Fluid {
    /// SPEC §2 default at 25 °C: ρ = 850 kg/m³, ν = 25 cSt.
    fn default() -> Self {
        Self {
            density_kg_m3: 850.0,
            viscosity_m2_s: 25.0 * M2_S_PER_CST,
        }
    }
}

impl Fluid {
    /// MIL-H-83282 at the given temperature (°C): Walther viscosity and linear density.
    #[must_use]
    pub fn at_temperature(temperature_c: f64) -> Self {
        Self {
            density_kg_m3: density_at(temperature_c),
            viscosity_m2_s: walther_viscosity_cst(temperature_c) * M2_S_PER_CST,
        }
    }
}

/// Walther constants (A, B) of `log10(log10(ν_cSt + 0.7)) = A − B·log10(T_K)` through
/// the two SPEC §2 points.
fn walther_constants() -> (f64, f64) {
    let y = |nu_cst: f64| (nu_cst + 0.7).log10().log10();
    let t = |celsius: f64| (celsius + KELVIN_OFFSET).log10();
    let b = (y(WALTHER_COLD.1) - y(WALTHER_HOT.1)) / (t(WALTHER_HOT.0) - t(WALTHER_COLD.0));
    let a = y(WALTHER_COLD.1) + b * t(WALTHER_COLD.0);
    (a, b)
}

/// Kinematic viscosity (cSt) by Walther (ASTM D341), SPEC §2.
#[must_use]
pub fn walther_viscosity_cst(temperature_c: f64) -> f64 {
    let (a, b) = walther_constants();
    let log_log = a - b * (temperature_c + KELVIN_OFFSET).log10();
    10f64.powf(10f64.powf(log_log)) - 0.7
}

/// Density (kg/m³), linear in temperature through the SPEC §2 points.
#[must_use]
pub fn density_at(temperature_c: f64) -> f64 {
    let slope = (DENSITY_HOT.1 - DENSITY_COLD.1) / (DENSITY_HOT.0 - DENSITY_COLD.0);
    DENSITY_COLD.1 + slope * (temperature_c - DENSITY_COLD.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn walther_passes_through_its_reference_points() {
        assert_relative_eq!(walther_viscosity_cst(-40.0), 2000.0, max_relative = 1e-9);
        assert_relative_eq!(walther_viscosity_cst(100.0), 3.7, max_relative = 1e-9);
        // 25 °C lands close to the SPEC default of 25 cSt.
        let nu25 = walther_viscosity_cst(25.0);
        assert!((24.0..26.0).contains(&nu25), "{nu25}");
    }

    #[test]
    fn density_is_linear_between_reference_points() {
        assert_relative_eq!(density_at(-40.0), 894.0, max_relative = 1e-12);
        assert_relative_eq!(density_at(100.0), 810.0, max_relative = 1e-12);
        assert_relative_eq!(density_at(30.0), 852.0, max_relative = 1e-12);
    }
}

/// Temperature (°C) at which MIL-H-83282 has kinematic viscosity `viscosity_cst`: the
/// inverse of [`walther_viscosity_cst`]. `None` for a viscosity the correlation cannot
/// reach (≤ 0.3 cSt).
#[must_use]
pub fn temperature_for_viscosity_c(viscosity_cst: f64) -> Option<f64> {
    let log_log = (viscosity_cst + 0.7).log10().log10();
    if !log_log.is_finite() {
        return None;
    }
    let (a, b) = walther_constants();
    Some(10f64.powf((a - log_log) / b) - KELVIN_OFFSET)
}

#[cfg(test)]
mod inverse_tests {
    use super::*;

    #[test]
    fn walther_inverse_round_trips() {
        for t in [-40.0, 0.0, 25.0, 110.0] {
            let back = temperature_for_viscosity_c(walther_viscosity_cst(t)).unwrap();
            assert!((back - t).abs() < 1e-9, "{t} → {back}");
        }
        assert!(temperature_for_viscosity_c(0.2).is_none());
    }
}
