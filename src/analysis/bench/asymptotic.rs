//! The asymptotic pressure-gain method for low-cost grinding (SPEC §10): four abscissae
//! fitted to P1(X) and P2(X) (straight lines between flat asymptotes), the hydraulic null
//! and equilibrium pressure where the lines cross, a quality figure, and overlap-sum
//! estimates after an offset calibrated from one metrology of the same valve.

use crate::numerics::lm::{LmOptions, levenberg_marquardt};

/// Below this quality (%) the fit is not trusted (SPEC §10).
pub const TRUSTED_QUALITY_PCT: f64 = 90.0;

/// The fitted asymptotes. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsymptoticFit {
    /// P1 leaves the return pressure at x11 (m).
    pub x11_m: f64,
    /// P1 reaches the supply pressure at x12 (m).
    pub x12_m: f64,
    /// P2 leaves the supply pressure at x21 (m).
    pub x21_m: f64,
    /// P2 reaches the return pressure at x22 (m).
    pub x22_m: f64,
    /// Hydraulic null where the lines cross (m): `(x12·x22 − x11·x21)/(x12 − x11 + x22 − x21)`.
    pub x_eq_m: f64,
    /// Equilibrium pressure there (Pa): `R + (P − R)·(x_eq − x11)/(x12 − x11)`.
    pub p_eq_pa: f64,
    /// `100·(1 − RMS(fit − data)/RMS(data))` over both curves (%).
    pub quality_pct: f64,
    /// Supply pressure of the asymptotes (Pa).
    pub supply_pa: f64,
    /// Return pressure of the asymptotes (Pa).
    pub return_pa: f64,
}

impl AsymptoticFit {
    /// True when the quality is at least 90 %.
    #[must_use]
    pub fn trusted(&self) -> bool {
        self.quality_pct >= TRUSTED_QUALITY_PCT
    }

    /// Width of the P1 ramp `x12 − x11` (m): tracks `X_a,app + X_b,app`.
    #[must_use]
    pub fn width_ab_m(&self) -> f64 {
        self.x12_m - self.x11_m
    }

    /// Width of the P2 ramp `x22 − x21` (m): tracks `X_c,app + X_d,app`.
    #[must_use]
    pub fn width_cd_m(&self) -> f64 {
        self.x22_m - self.x21_m
    }

    /// Cross width `x22 − x11` (m): tracks `X_a,app + X_d,app` (eq 49, SPEC §18).
    #[must_use]
    pub fn width_ad_m(&self) -> f64 {
        self.x22_m - self.x11_m
    }

    /// Cross width `x12 − x21` (m): tracks `X_b,app + X_c,app` (eq 49, SPEC §18).
    #[must_use]
    pub fn width_bc_m(&self) -> f64 {
        self.x12_m - self.x21_m
    }

    /// The four widths of eq 49 (m): a+b, c+d, a+d, b+c.
    #[must_use]
    pub fn widths_m(&self) -> [f64; 4] {
        [
            self.width_ab_m(),
            self.width_cd_m(),
            self.width_ad_m(),
            self.width_bc_m(),
        ]
    }

    /// The asymptote of P1 at `x` (Pa).
    #[must_use]
    pub fn p1_at(&self, x: f64) -> f64 {
        ramp(x, self.x11_m, self.x12_m, self.return_pa, self.supply_pa)
    }

    /// The asymptote of P2 at `x` (Pa).
    #[must_use]
    pub fn p2_at(&self, x: f64) -> f64 {
        ramp(x, self.x21_m, self.x22_m, self.supply_pa, self.return_pa)
    }
}

fn ramp(x: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let t = if x1 > x0 {
        ((x - x0) / (x1 - x0)).clamp(0.0, 1.0)
    } else if x < x0 {
        0.0
    } else {
        1.0
    };
    y0 + t * (y1 - y0)
}

/// Errors of the asymptotic fit.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum AsymptoticError {
    /// Too few points.
    #[error("{0} points: the asymptotic fit needs at least 6")]
    TooFew(usize),
    /// The curve never crosses the middle pressure: no ramp to fit.
    #[error("{0} never crosses the mid pressure: no ramp to fit")]
    NoRamp(&'static str),
    /// Openings or pressures that are not a curve (not finite, not increasing).
    #[error(transparent)]
    Data(Box<super::data_check::DataError>),
    /// A supply not above the return.
    #[error(
        "supply_pa = {supply_pa}, return_pa = {return_pa}: both must be finite, the supply above the return"
    )]
    Pressures {
        /// Supply pressure (Pa).
        supply_pa: f64,
        /// Return pressure (Pa).
        return_pa: f64,
    },
}

/// First opening where `y` crosses `level` (linear interpolation).
fn crossing(x: &[f64], y: &[f64], level: f64) -> Option<f64> {
    (1..x.len()).find_map(|k| {
        let (a, b) = (y[k - 1] - level, y[k] - level);
        (a == 0.0 || a.signum() != b.signum()).then(|| {
            if b == a {
                x[k]
            } else {
                x[k - 1] + (x[k] - x[k - 1]) * a / (a - b)
            }
        })
    })
}

/// Fits one ramp (two abscissae) by least squares.
fn fit_ramp(
    x: &[f64],
    y: &[f64],
    y0: f64,
    y1: f64,
    name: &'static str,
) -> Result<(f64, f64), AsymptoticError> {
    let lo = x[0];
    let hi = x[x.len() - 1];
    let mid = crossing(x, y, 0.5 * (y0 + y1)).ok_or(AsymptoticError::NoRamp(name))?;
    let a = crossing(x, y, y0 + 0.1 * (y1 - y0)).unwrap_or(mid);
    let b = crossing(x, y, y0 + 0.9 * (y1 - y0)).unwrap_or(mid);
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let (mut s0, mut s1) = (a.min(b), a.max(b));
    // Extrapolate the 10–90 % ramp to 0–100 %.
    let w = (s1 - s0).max(1e-6 * span);
    s0 -= 0.125 * w;
    s1 += 0.125 * w;
    let scale = (y1 - y0).abs().max(f64::MIN_POSITIVE);
    let report = levenberg_marquardt(
        |p| {
            Some(
                x.iter()
                    .zip(y)
                    .map(|(xi, yi)| (ramp(*xi, p[0], p[1], y0, y1) - yi) / scale)
                    .collect(),
            )
        },
        &[s0, s1],
        &[lo - span, lo - span],
        &[hi + span, hi + span],
        &LmOptions {
            fd_step: 1e-7,
            ..LmOptions::default()
        },
        || false,
    );
    Ok(report.map_or((s0, s1), |r| {
        (r.params[0].min(r.params[1]), r.params[0].max(r.params[1]))
    }))
}

/// Fits the asymptotes to a pressure-gain curve (openings increasing, m; pressures Pa).
///
/// # Errors
/// [`AsymptoticError`] for too few points or a curve without a ramp.
pub fn fit_asymptotes(
    opening_m: &[f64],
    p1_pa: &[f64],
    p2_pa: &[f64],
    supply_pa: f64,
    return_pa: f64,
) -> Result<AsymptoticFit, AsymptoticError> {
    let n = opening_m.len().min(p1_pa.len()).min(p2_pa.len());
    if n < 6 {
        return Err(AsymptoticError::TooFew(n));
    }
    let (x, p1, p2) = (&opening_m[..n], &p1_pa[..n], &p2_pa[..n]);
    if !(supply_pa.is_finite() && return_pa.is_finite() && supply_pa > return_pa) {
        return Err(AsymptoticError::Pressures {
            supply_pa,
            return_pa,
        });
    }
    let curve = super::data_check::Table {
        data: "pressure-gain curve",
        rows_field: "opening_m",
        rows: n,
    };
    curve
        .increasing("opening_m", x, 0.0, "m")
        .and_then(|()| curve.finite("p1_pa", p1))
        .and_then(|()| curve.finite("p2_pa", p2))
        .map_err(|e| AsymptoticError::Data(Box::new(e)))?;
    let (x11, x12) = fit_ramp(x, p1, return_pa, supply_pa, "P1")?;
    let (x21, x22) = fit_ramp(x, p2, supply_pa, return_pa, "P2")?;
    let denominator = x12 - x11 + x22 - x21;
    let x_eq = if denominator.abs() > 0.0 {
        (x12 * x22 - x11 * x21) / denominator
    } else {
        0.5 * (x11 + x22)
    };
    let p_eq = if x12 > x11 {
        return_pa + (supply_pa - return_pa) * (x_eq - x11) / (x12 - x11)
    } else {
        0.5 * (supply_pa + return_pa)
    };
    let mut fit = AsymptoticFit {
        x11_m: x11,
        x12_m: x12,
        x21_m: x21,
        x22_m: x22,
        x_eq_m: x_eq,
        p_eq_pa: p_eq,
        quality_pct: 0.0,
        supply_pa,
        return_pa,
    };
    let (mut e2, mut d2) = (0.0, 0.0);
    for k in 0..n {
        e2 += (fit.p1_at(x[k]) - p1[k]).powi(2) + (fit.p2_at(x[k]) - p2[k]).powi(2);
        d2 += p1[k].powi(2) + p2[k].powi(2);
    }
    fit.quality_pct = 100.0 * (1.0 - (e2 / d2.max(f64::MIN_POSITIVE)).sqrt());
    Ok(fit)
}

/// The study's own letters for our edges a, b, c, d (SPEC §18): its x11, x12 (our P1
/// ramp, edges a and b) belong to the edges it calls c and d.
pub const STUDY_LETTERS: [char; 4] = ['c', 'd', 'a', 'b'];

/// Our edge letters with the study's beside them, e.g. `"a (study c)"`.
#[must_use]
pub fn with_study_letter(edge: usize) -> String {
    format!(
        "{} (study {})",
        crate::model::Edge::ALL[edge].letter(),
        STUDY_LETTERS[edge]
    )
}

/// The offsets between ramp widths and apparent-overlap sums, from one metrology.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// `(x12 − x11) − (X_a,app + X_b,app)` (m).
    pub offset_ab_m: f64,
    /// `(x22 − x21) − (X_c,app + X_d,app)` (m).
    pub offset_cd_m: f64,
    /// `(x22 − x11) − (X_a,app + X_d,app)` (m), eq 49's cross width; `None` when the
    /// calibration was given as the two within-chamber offsets only.
    pub offset_ad_m: Option<f64>,
    /// `(x12 − x21) − (X_b,app + X_c,app)` (m), eq 49's other cross width.
    pub offset_bc_m: Option<f64>,
}

/// What eq 49's four relations give beyond the two sums (SPEC §18): the four sums have
/// rank 3 (`(a+b) + (c+d) = (a+d) + (b+c)`), so they tell the difference between
/// opposite chambers' edges — which flank to grind — and, with one edge's metrology,
/// each apparent overlap alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossEstimate {
    /// Estimated sums (m): a+b, c+d, a+d, b+c.
    pub sums_m: [f64; 4],
    /// `X_b − X_d` (m): the edges that open for X > 0, chamber 1's against chamber 2's.
    pub b_minus_d_m: f64,
    /// `X_a − X_c` (m): the edges that open for X < 0.
    pub a_minus_c_m: f64,
    /// Each apparent overlap a, b, c, d (m), when one edge's metrology was given.
    pub individual_m: Option<[f64; 4]>,
}

/// Below this (m) an opposite-chamber difference is said to be balanced.
pub const BALANCED_M: f64 = 0.1e-6;

impl CrossEstimate {
    /// The flank [`Self::flank_to_grind`] names, with the study's letter, or "balanced".
    #[must_use]
    pub fn flank_text(&self, pair: usize, target_m: [f64; 4]) -> String {
        self.flank_to_grind(pair, target_m)
            .map_or("balanced".to_string(), with_study_letter)
    }

    /// The flank an opposite-chamber difference points to against the targets: the one
    /// whose apparent overlap exceeds its target by more (grinding lowers an overlap);
    /// `None` when balanced within [`BALANCED_M`]. `pair` 0: b against d, 1: a against c.
    #[must_use]
    pub fn flank_to_grind(&self, pair: usize, target_m: [f64; 4]) -> Option<usize> {
        let (first, second, diff) = if pair == 0 {
            (1, 3, self.b_minus_d_m)
        } else {
            (0, 2, self.a_minus_c_m)
        };
        let excess = diff - (target_m[first] - target_m[second]);
        if excess.abs() < BALANCED_M {
            None
        } else if excess > 0.0 {
            Some(first)
        } else {
            Some(second)
        }
    }
}

impl Calibration {
    /// Calibrates from a fit and the measured apparent overlaps a, b, c, d (m) of the same
    /// valve: the four offsets of eq 49.
    #[must_use]
    pub fn from_metrology(fit: &AsymptoticFit, apparent_m: [f64; 4]) -> Self {
        let [a, b, c, d] = apparent_m;
        Self {
            offset_ab_m: fit.width_ab_m() - (a + b),
            offset_cd_m: fit.width_cd_m() - (c + d),
            offset_ad_m: Some(fit.width_ad_m() - (a + d)),
            offset_bc_m: Some(fit.width_bc_m() - (b + c)),
        }
    }

    /// Eq 49's estimate from a new fit: the four sums, the opposite-chamber differences
    /// and, with `known` = (edge 0…3, its apparent overlap in m), each overlap alone.
    /// `None` without the cross offsets.
    #[must_use]
    pub fn cross_estimate(
        &self,
        fit: &AsymptoticFit,
        known: Option<(usize, f64)>,
    ) -> Option<CrossEstimate> {
        let (o_ad, o_bc) = (self.offset_ad_m?, self.offset_bc_m?);
        let [w_ab, w_cd, w_ad, w_bc] = fit.widths_m();
        let sums_m = [
            w_ab - self.offset_ab_m,
            w_cd - self.offset_cd_m,
            w_ad - o_ad,
            w_bc - o_bc,
        ];
        let [ab, cd, ad, bc] = sums_m;
        // The two pairs add to the same total (rank 3): take each difference as the
        // mean of its two expressions, exact when the offsets are one metrology's.
        let b_minus_d_m = 0.5 * ((ab - ad) + (bc - cd));
        let a_minus_c_m = 0.5 * ((ab - bc) + (ad - cd));
        let individual_m = known.filter(|(k, _)| *k < 4).map(|(k, v)| {
            // Edge a from the known one, then the others from the sums through a.
            let a = match k {
                0 => v,
                1 => ab - v,
                2 => v + a_minus_c_m,
                _ => ad - v,
            };
            [a, ab - a, a - a_minus_c_m, ad - a]
        });
        Some(CrossEstimate {
            sums_m,
            b_minus_d_m,
            a_minus_c_m,
            individual_m,
        })
    }

    /// Estimated apparent-overlap sums (a + b, c + d) (m) from a new pressure-gain fit.
    #[must_use]
    pub fn estimate(&self, fit: &AsymptoticFit) -> (f64, f64) {
        (
            fit.width_ab_m() - self.offset_ab_m,
            fit.width_cd_m() - self.offset_cd_m,
        )
    }
}

/// How much to grind on each flank (a, b, c, d; m, ≥ 0) to bring the estimated sums to the
/// targets. Each pair's excess is split in proportion to each flank's own excess over its
/// target, as known from `individual_m` (the last metrology minus what was ground since);
/// equally when that is not known.
#[must_use]
pub fn grind_plan(
    estimate_m: (f64, f64),
    target_m: [f64; 4],
    individual_m: Option<[f64; 4]>,
) -> [f64; 4] {
    let mut plan = [0.0; 4];
    for (pair, sum) in [(0usize, estimate_m.0), (2, estimate_m.1)] {
        let excess = (sum - target_m[pair] - target_m[pair + 1]).max(0.0);
        let (wa, wb) = individual_m.map_or((1.0, 1.0), |ind| {
            (
                (ind[pair] - target_m[pair]).max(0.0),
                (ind[pair + 1] - target_m[pair + 1]).max(0.0),
            )
        });
        let total = wa + wb;
        let (fa, fb) = if total > 0.0 {
            (wa / total, wb / total)
        } else {
            (0.5, 0.5)
        };
        plan[pair] = excess * fa;
        plan[pair + 1] = excess * fb;
    }
    plan
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_ramps_are_recovered_with_full_quality() {
        let (r, p) = (0.0, 35e5);
        let x: Vec<f64> = (0..201).map(|k| -100e-6 + 1e-6 * f64::from(k)).collect();
        let p1: Vec<f64> = x.iter().map(|&x| ramp(x, -30e-6, 10e-6, r, p)).collect();
        let p2: Vec<f64> = x.iter().map(|&x| ramp(x, -20e-6, 40e-6, p, r)).collect();
        let f = fit_asymptotes(&x, &p1, &p2, p, r).unwrap();
        assert!(
            (f.x11_m + 30e-6).abs() < 1e-8 && (f.x12_m - 10e-6).abs() < 1e-8,
            "{f:?}"
        );
        assert!(
            (f.x21_m + 20e-6).abs() < 1e-8 && (f.x22_m - 40e-6).abs() < 1e-8,
            "{f:?}"
        );
        assert!(f.quality_pct > 99.99 && f.trusted());
        // Lines cross where R + (P−R)(x+30)/40 = P − (P−R)(x+20)/60 → x = −2 µm.
        assert!((f.x_eq_m + 2e-6).abs() < 1e-8, "{}", f.x_eq_m);
        assert!((f.p_eq_pa - 0.7 * p).abs() < 1.0);
    }

    #[test]
    fn grinding_plan_splits_the_excess() {
        let plan = grind_plan(
            (60e-6, 40e-6),
            [20e-6; 4],
            Some([40e-6, 20e-6, 20e-6, 20e-6]),
        );
        assert!((plan[0] - 20e-6).abs() < 1e-12 && plan[1] == 0.0);
        assert!(plan[2] == 0.0 && plan[3] == 0.0);
        let plan = grind_plan((60e-6, 30e-6), [20e-6; 4], None);
        assert!((plan[0] - 10e-6).abs() < 1e-12 && (plan[1] - 10e-6).abs() < 1e-12);
        assert!(plan[2] == 0.0, "no material can be added");
    }
}
