//! Flow-limiting restriction upstream of the valve supply port (SPEC §5) and the
//! seized-spool consumption it caps (SPEC §10).

use super::fluid::Fluid;
use super::orifice::OrificeCoeffs;

/// A sharp orifice of diameter σ in the supply line. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Restriction {
    /// Diameter σ (m).
    pub diameter_m: f64,
    /// Its limit flow coefficient `C_q` (its own flow test, SPEC §5; by default the
    /// metering edges').
    pub cq: f64,
}

impl Restriction {
    /// Bore area `πσ²/4` (m²).
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }

    /// Orifice coefficients, SPEC §5: `Q_σ = C_q·tanh(2λ_σ/λ_t)·(πσ²/4)·sqrt(2|P − Ps|/ρ)`,
    /// with `λ_σ` from E7 using `D_h = σ` (sharp, no laminar length).
    #[must_use]
    pub fn coeffs(&self, cq: f64, lambda_t: f64, fluid: &Fluid) -> OrificeCoeffs {
        OrificeCoeffs {
            effective_area_m2: cq * self.area_m2(),
            transition_s_m: 2.0 * self.diameter_m / (fluid.viscosity_m2_s * lambda_t),
        }
    }
}

/// Equivalent area of sections in series (m²), SPEC §10: `1/S_eq² = Σ 1/S_k²`.
/// A zero section closes the path.
#[must_use]
pub fn series_area_m2(areas_m2: &[f64]) -> f64 {
    if areas_m2.iter().any(|&a| a <= 0.0) {
        return 0.0;
    }
    let inv: f64 = areas_m2.iter().map(|a| 1.0 / (a * a)).sum();
    1.0 / inv.sqrt()
}

/// The valve's section of the seized spool (m²), SPEC §10 with E20: two parallel paths,
/// each through one chamber's own two full-open edges in series (P → b → chamber 1 → a →
/// R, and P → c → chamber 2 → d → R), `S_valve = S1max/√2 + S2max/√2` (`√2·S_max` when
/// they are equal). `full_open_areas_m2` is one edge's full-open slot area (all slots)
/// per chamber.
#[must_use]
pub fn seized_valve_area_m2(full_open_areas_m2: [f64; 2]) -> f64 {
    full_open_areas_m2
        .iter()
        .map(|&a| series_area_m2(&[a, a]))
        .sum()
}

/// Seized-spool consumption (m³/s), SPEC §10: spool seized at full opening, lever at
/// neutral; supply → restriction → the valve's two parallel paths
/// ([`seized_valve_area_m2`]) → return. `Q = C_q·S_eq·sqrt(2(P − R)/ρ)`.
/// `full_open_areas_m2` is one edge's full-open slot area (all slots) of chamber 1 and of
/// chamber 2, `restriction_area_m2` is `None` without restriction.
#[must_use]
pub fn seized_consumption_m3_s(
    cq: f64,
    full_open_areas_m2: [f64; 2],
    restriction_area_m2: Option<f64>,
    supply_minus_return_pa: f64,
    density_kg_m3: f64,
) -> f64 {
    let parallel = seized_valve_area_m2(full_open_areas_m2);
    let total = match restriction_area_m2 {
        Some(area) => series_area_m2(&[area, parallel]),
        None => parallel,
    };
    cq * total * (2.0 * supply_minus_return_pa.max(0.0) / density_kg_m3).sqrt()
}

/// Seized-spool consumption (m³/s) when the restriction has its own flow coefficient
/// `cq_restriction`: the same paths with effective areas `C_q·A` in series,
/// `Q = S_eq·sqrt(2(P − R)/ρ)`, `1/S_eq² = 1/(C_qσ·A_σ)² + 1/(C_q·2·S_path)²`. Equal
/// coefficients give [`seized_consumption_m3_s`] exactly (it is what runs then).
#[must_use]
pub fn seized_consumption_two_cq_m3_s(
    cq_valve: f64,
    full_open_areas_m2: [f64; 2],
    restriction: Option<(f64, f64)>,
    supply_minus_return_pa: f64,
    density_kg_m3: f64,
) -> f64 {
    match restriction {
        Some((area, cq_restriction)) if cq_restriction != cq_valve => {
            let parallel = seized_valve_area_m2(full_open_areas_m2);
            let total = series_area_m2(&[cq_restriction * area, cq_valve * parallel]);
            total * (2.0 * supply_minus_return_pa.max(0.0) / density_kg_m3).sqrt()
        }
        other => seized_consumption_m3_s(
            cq_valve,
            full_open_areas_m2,
            other.map(|(area, _)| area),
            supply_minus_return_pa,
            density_kg_m3,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn series_of_two_equal_sections_is_area_over_root_two() {
        assert_relative_eq!(
            series_area_m2(&[2.0, 2.0]),
            2f64.sqrt(),
            max_relative = 1e-12
        );
        assert_eq!(series_area_m2(&[1.0, 0.0]), 0.0);
    }

    #[test]
    fn the_restrictions_own_cq_enters_as_an_effective_area() {
        let (cq, a, ar, dp, rho) = (0.7, [1.2e-6; 2], 1.0e-6, 35e5, 850.0);
        let same = seized_consumption_two_cq_m3_s(cq, a, Some((ar, cq)), dp, rho);
        assert_eq!(same, seized_consumption_m3_s(cq, a, Some(ar), dp, rho));
        // A restriction twice as good a nozzle is a restriction of twice the area.
        let better = seized_consumption_two_cq_m3_s(cq, a, Some((ar, 2.0 * cq)), dp, rho);
        assert_relative_eq!(
            better,
            seized_consumption_m3_s(cq, a, Some(2.0 * ar), dp, rho),
            max_relative = 1e-12
        );
    }

    #[test]
    fn seized_consumption_without_restriction_is_two_paths() {
        let q = seized_consumption_m3_s(0.7, [1e-6; 2], None, 35e5, 850.0);
        let expected = 0.7 * 2f64.sqrt() * 1e-6 * (2.0 * 35e5 / 850.0f64).sqrt();
        assert_relative_eq!(q, expected, max_relative = 1e-12);
    }

    #[test]
    fn an_adapted_valves_paths_are_each_chambers_two_edges_in_series() {
        // S1max = 3, S2max = 4: each chamber's path is its area over √2, 7/√2 in all.
        assert_relative_eq!(
            seized_valve_area_m2([3.0, 4.0]),
            7.0 / 2f64.sqrt(),
            max_relative = 1e-15
        );
        assert_relative_eq!(
            seized_valve_area_m2([2.0, 2.0]),
            2.0 * 2f64.sqrt(),
            max_relative = 1e-15
        );
    }
}
