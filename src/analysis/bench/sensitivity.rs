//! The grinding method's sensitivity to the edge radius and the clearance (§18.1, the
//! study's Figs 43–44; the method of §10, eq 49): the asymptotic estimate of each pair's
//! apparent overlap sum (a + b, c + d) minus the true sum, from model-made pressure
//! gains, with the offsets calibrated once at the design's own radii and clearance — the
//! study's reason to grind the edges sharp. Its RMS over a tolerance file's radius and
//! clearance distributions is the σ_e the grinding campaign (§16) can take.
//!
//! The apparent overlap of an edge is `u + 2r` (E10): the metrology of the calibration
//! and the truth of every point. Every edge of a point has the same radius `r`; the
//! σ_e draws give each edge its own (the file's distributions are per edge).

use rayon::prelude::*;

use super::asymptotic::{AsymptoticError, AsymptoticFit, Calibration, fit_asymptotes};
use crate::analysis::explore::montecarlo::inputs::{Dist, Tolerance};
use crate::analysis::statics::curves::{AnalysisError, curves_at, opening_grid};
use crate::design::{Design, EdgeIndex, Param, ValidationErrors};

/// Edge radii of the table (µm): 0…10 µm by 1 µm (the study's Figs 43–44, and the
/// manufacturing rule's sharp-edge limit).
pub const RADII_UM: [f64; 11] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];

/// Clearances of the table, as steps from the design's diametral clearance (µm); a
/// clearance below [`MIN_CLEARANCE_UM`] is left out.
pub const CLEARANCE_STEPS_UM: [f64; 5] = [-2.0, -1.0, 0.0, 1.0, 2.0];

/// The smallest diametral clearance a point or a draw is given (µm).
pub const MIN_CLEARANCE_UM: f64 = 0.5;

/// Openings of each model-made pressure gain over ±x_max (the tests' bench grid).
pub const CURVE_POINTS: usize = 1601;

/// Draws of the σ_e figure: a Latin hypercube over the four radii and the clearance,
/// each stratum at its midpoint, the strata shuffled with a fixed seed.
pub const SIGMA_E_DRAWS: usize = 64;

/// Seed of the Latin hypercube's shuffles.
pub const SIGMA_E_SEED: u64 = 1;

/// One point of the table: every edge at `radius_um`, the clearance `clearance_um`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SensitivityPoint {
    /// Edge radius of all four edges (µm).
    pub radius_um: f64,
    /// Diametral clearance (µm).
    pub clearance_um: f64,
    /// Estimate − true apparent sum (µm): a + b, c + d.
    pub error_um: [f64; 2],
    /// Quality of the asymptotic fit (%).
    pub quality_pct: f64,
}

impl SensitivityPoint {
    /// The larger |error| of the two pairs (µm).
    #[must_use]
    pub fn worst_um(&self) -> f64 {
        self.error_um[0].abs().max(self.error_um[1].abs())
    }
}

/// σ_e over the tolerance file's radius and clearance distributions.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SigmaE {
    /// `√(mean of e²)` over the draws and both pairs (µm): the campaign's σ_e.
    pub sigma_e_um: f64,
    /// The RMS of each pair's error (µm): a + b, c + d.
    pub pair_rms_um: [f64; 2],
    /// The mean of each pair's error (µm): the bias inside the RMS.
    pub pair_mean_um: [f64; 2],
    /// Draws made (the Latin hypercube's size).
    pub draws: usize,
    /// Each edge's radius deviation (µm), `None` when the file has none.
    pub radius_dist: [Option<Dist>; 4],
    /// The clearance's deviation (µm), `None` when the file has none.
    pub clearance_dist: Option<Dist>,
}

/// The study: the calibration, the table against r and the clearance, and σ_e.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sensitivity {
    /// The design's radii, where the offsets were calibrated (µm).
    pub calibration_radius_um: [f64; 4],
    /// The design's clearance, where the offsets were calibrated (µm).
    pub calibration_clearance_um: f64,
    /// The calibrated offsets (µm): ramp width − apparent sum, a + b and c + d.
    pub offsets_um: [f64; 2],
    /// The table's clearances (µm), increasing.
    pub clearances_um: Vec<f64>,
    /// The table, clearance by clearance, each over [`RADII_UM`].
    pub points: Vec<SensitivityPoint>,
    /// σ_e over the tolerances' distributions.
    pub sigma_e: SigmaE,
}

impl Sensitivity {
    /// The table's points at one clearance (of `clearances_um`), over [`RADII_UM`].
    #[must_use]
    pub fn at_clearance(&self, clearance_um: f64) -> Vec<SensitivityPoint> {
        self.points
            .iter()
            .filter(|p| (p.clearance_um - clearance_um).abs() < 1e-9)
            .copied()
            .collect()
    }

    /// The points at the design's clearance, over [`RADII_UM`].
    #[must_use]
    pub fn at_design_clearance(&self) -> Vec<SensitivityPoint> {
        self.at_clearance(self.calibration_clearance_um)
    }
}

/// Why the study could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SensitivityError {
    /// The design (or a point's variant of it) is invalid.
    #[error("the design at r = {radius_um:?} µm, clearance {clearance_um} µm: {error}")]
    Design {
        /// The edge radii (µm).
        radius_um: [f64; 4],
        /// The clearance (µm).
        clearance_um: f64,
        /// What is wrong.
        error: ValidationErrors,
    },
    /// The model's pressure gain could not be solved.
    #[error("the pressure gain at r = {radius_um:?} µm, clearance {clearance_um} µm: {error}")]
    Model {
        /// The edge radii (µm).
        radius_um: [f64; 4],
        /// The clearance (µm).
        clearance_um: f64,
        /// The solver's error.
        error: AnalysisError,
    },
    /// The asymptotes could not be fitted to it.
    #[error("the asymptotes at r = {radius_um:?} µm, clearance {clearance_um} µm: {error}")]
    Fit {
        /// The edge radii (µm).
        radius_um: [f64; 4],
        /// The clearance (µm).
        clearance_um: f64,
        /// The fit's error.
        error: AsymptoticError,
    },
    /// Cancelled from the window.
    #[error("cancelled")]
    Cancelled,
}

/// The asymptotic fit of the model-made pressure gain of `design` with its radii and
/// clearance replaced.
fn fitted(
    design: &Design,
    radius_um: [f64; 4],
    clearance_um: f64,
) -> Result<AsymptoticFit, SensitivityError> {
    let mut d = design.clone();
    d.edges.radius_um = radius_um;
    d.edges.diametral_clearance_um = clearance_um;
    let servo = d.to_servo().map_err(|error| SensitivityError::Design {
        radius_um,
        clearance_um,
        error,
    })?;
    let c =
        curves_at(&servo, opening_grid(servo.valve.x_max_m, CURVE_POINTS)).map_err(|error| {
            SensitivityError::Model {
                radius_um,
                clearance_um,
                error,
            }
        })?;
    fit_asymptotes(
        &c.opening_m,
        &c.p1_pa,
        &c.p2_pa,
        servo.supply_pa,
        servo.return_pa,
    )
    .map_err(|error| SensitivityError::Fit {
        radius_um,
        clearance_um,
        error,
    })
}

/// The apparent overlaps `u + 2r` (E10) of `design` with these radii (m).
fn apparent_m(design: &Design, radius_um: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| crate::units::um_to_m(design.edges.overlap_um[i] + 2.0 * radius_um[i]))
}

/// Estimate − true apparent sum of each pair (µm) and the fit's quality, at these radii
/// and clearance, with the calibrated offsets.
fn error_at(
    design: &Design,
    calibration: &Calibration,
    radius_um: [f64; 4],
    clearance_um: f64,
) -> Result<([f64; 2], f64), SensitivityError> {
    let f = fitted(design, radius_um, clearance_um)?;
    let (ab, cd) = calibration.estimate(&f);
    let [a, b, c, d] = apparent_m(design, radius_um);
    let um = crate::units::m_to_um;
    Ok(([um(ab - (a + b)), um(cd - (c + d))], f.quality_pct))
}

/// The inverse distribution function of a deviation at `p` in (0, 1) (file unit).
#[must_use]
pub fn quantile(dist: &Dist, p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF as _, Normal};
    let Ok(n) = Normal::new(0.0, 1.0) else {
        return 0.0;
    };
    match *dist {
        Dist::Uniform { lo, hi } => lo + (hi - lo) * p,
        Dist::Normal { sd } => sd * n.inverse_cdf(p),
        Dist::TruncatedNormal { sd, limit } => {
            if sd <= 0.0 {
                return 0.0;
            }
            let lo = n.cdf(-limit / sd);
            let hi = n.cdf(limit / sd);
            (sd * n.inverse_cdf(lo + (hi - lo) * p)).clamp(-limit, limit)
        }
    }
}

/// The Latin hypercube's probabilities: `draws` rows of five (radius a, b, c, d, the
/// clearance), each column the strata midpoints `(k + ½)/n` in a shuffled order.
fn hypercube(draws: usize) -> Vec<[f64; 5]> {
    use rand::SeedableRng as _;
    use rand::seq::SliceRandom as _;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(SIGMA_E_SEED);
    #[allow(clippy::cast_precision_loss)]
    let n = draws as f64;
    let columns: Vec<Vec<usize>> = (0..5)
        .map(|_| {
            let mut order: Vec<usize> = (0..draws).collect();
            order.shuffle(&mut rng);
            order
        })
        .collect();
    #[allow(clippy::cast_precision_loss)]
    (0..draws)
        .map(|k| std::array::from_fn(|j| (columns[j][k] as f64 + 0.5) / n))
        .collect()
}

/// The deviation of `param` in `tolerances`, if any.
fn dist_of(tolerances: &[Tolerance], param: Param) -> Option<Dist> {
    tolerances
        .iter()
        .find(|t| t.param == param)
        .map(|t| t.dist)
        .filter(|d| !d.is_zero())
}

/// σ_e: the RMS of the error over [`SIGMA_E_DRAWS`] draws of the radii and the clearance
/// from `tolerances` around the design's (radii held ≥ 0, clearance ≥
/// [`MIN_CLEARANCE_UM`]).
fn sigma_e(
    design: &Design,
    calibration: &Calibration,
    tolerances: &[Tolerance],
    progress: &crate::analysis::Progress,
) -> Result<SigmaE, SensitivityError> {
    let radius_dist = EdgeIndex::ALL.map(|e| dist_of(tolerances, Param::Radius(e)));
    let clearance_dist = dist_of(tolerances, Param::ClearanceUm);
    let nominal_r = design.edges.radius_um;
    let nominal_c = design.edges.diametral_clearance_um;
    let draws = if radius_dist.iter().all(Option::is_none) && clearance_dist.is_none() {
        1
    } else {
        SIGMA_E_DRAWS
    };
    let errors: Vec<[f64; 2]> = hypercube(draws)
        .into_par_iter()
        .map(|p| {
            if progress.cancelled() {
                return Err(SensitivityError::Cancelled);
            }
            let deviation = |d: &Option<Dist>, q: f64| d.as_ref().map_or(0.0, |d| quantile(d, q));
            let r: [f64; 4] =
                std::array::from_fn(|i| (nominal_r[i] + deviation(&radius_dist[i], p[i])).max(0.0));
            let c = (nominal_c + deviation(&clearance_dist, p[4])).max(MIN_CLEARANCE_UM);
            let e = error_at(design, calibration, r, c).map(|(e, _)| e);
            progress.advance();
            e
        })
        .collect::<Result<_, _>>()?;
    #[allow(clippy::cast_precision_loss)]
    let n = errors.len() as f64;
    let pair = |f: &dyn Fn(f64) -> f64, k: usize| errors.iter().map(|e| f(e[k])).sum::<f64>() / n;
    let pair_rms_um = [0, 1].map(|k| pair(&|e| e * e, k).sqrt());
    let pair_mean_um = [0, 1].map(|k| pair(&|e| e, k));
    Ok(SigmaE {
        sigma_e_um: (0.5 * (pair_rms_um[0].powi(2) + pair_rms_um[1].powi(2))).sqrt(),
        pair_rms_um,
        pair_mean_um,
        draws,
        radius_dist,
        clearance_dist,
    })
}

/// The model-made curves the study needs: the table's and σ_e's, and the calibration's.
#[must_use]
pub fn curves_needed(design: &Design) -> usize {
    RADII_UM.len() * table_clearances_um(design).len() + SIGMA_E_DRAWS + 1
}

/// The table's clearances (µm): the design's ± [`CLEARANCE_STEPS_UM`], at least
/// [`MIN_CLEARANCE_UM`].
#[must_use]
pub fn table_clearances_um(design: &Design) -> Vec<f64> {
    let c = design.edges.diametral_clearance_um;
    CLEARANCE_STEPS_UM
        .iter()
        .map(|s| c + s)
        .filter(|v| *v >= MIN_CLEARANCE_UM)
        .collect()
}

/// The study (§18.1, Figs 43–44): the offsets calibrated on the model-made pressure gain
/// of `design` itself (its radii and clearance; metrology `u + 2r`, E10), then the error
/// of eq 49's within-chamber sums at every edge radius of [`RADII_UM`] and every clearance
/// of [`table_clearances_um`], and σ_e over `tolerances`' radius and clearance
/// distributions. The curves are solved over the cores; `progress` counts them and can
/// cancel.
///
/// # Errors
/// [`SensitivityError`] naming the point whose design, model or fit failed, or a cancel.
pub fn grinding_sensitivity(
    design: &Design,
    tolerances: &[Tolerance],
    progress: &crate::analysis::Progress,
) -> Result<Sensitivity, SensitivityError> {
    progress.set_total(curves_needed(design));
    let r0 = design.edges.radius_um;
    let c0 = design.edges.diametral_clearance_um;
    let calibration = Calibration::from_metrology(&fitted(design, r0, c0)?, apparent_m(design, r0));
    progress.advance();
    let clearances_um = table_clearances_um(design);
    let grid: Vec<(f64, f64)> = clearances_um
        .iter()
        .flat_map(|c| RADII_UM.iter().map(move |r| (*r, *c)))
        .collect();
    let points: Vec<SensitivityPoint> = grid
        .into_par_iter()
        .map(|(radius_um, clearance_um)| {
            if progress.cancelled() {
                return Err(SensitivityError::Cancelled);
            }
            let (error_um, quality_pct) =
                error_at(design, &calibration, [radius_um; 4], clearance_um)?;
            progress.advance();
            Ok(SensitivityPoint {
                radius_um,
                clearance_um,
                error_um,
                quality_pct,
            })
        })
        .collect::<Result<_, _>>()?;
    let sigma_e = sigma_e(design, &calibration, tolerances, progress)?;
    let um = crate::units::m_to_um;
    Ok(Sensitivity {
        calibration_radius_um: r0,
        calibration_clearance_um: c0,
        offsets_um: [um(calibration.offset_ab_m), um(calibration.offset_cd_m)],
        clearances_um,
        points,
        sigma_e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quantiles_span_each_distribution() {
        let u = Dist::Uniform { lo: 0.0, hi: 3.0 };
        assert!((quantile(&u, 0.5) - 1.5).abs() < 1e-12);
        let n = Dist::Normal { sd: 2.0 };
        assert!(quantile(&n, 0.5).abs() < 1e-9);
        assert!((quantile(&n, 0.841_344_746) - 2.0).abs() < 1e-6);
        let t = Dist::TruncatedNormal {
            sd: 2.0,
            limit: 1.0,
        };
        assert!(quantile(&t, 0.999).abs() <= 1.0 && quantile(&t, 0.001) >= -1.0);
        // Every stratum once per column.
        let h = hypercube(8);
        for j in 0..5 {
            let mut col: Vec<f64> = h.iter().map(|r| r[j]).collect();
            col.sort_by(f64::total_cmp);
            for (k, v) in col.iter().enumerate() {
                assert!((v - (k as f64 + 0.5) / 8.0).abs() < 1e-12);
            }
        }
    }
}
