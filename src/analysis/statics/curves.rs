//! Static characteristic curves on an opening grid (SPEC §6–7): flow gain (ports
//! shorted), pressure gain and internal leakage (ports blocked), speed gain, and the
//! load/speed diagram at full opening. Solves are warm-started along the grid.

use crate::model::bridge::BridgeError;
use crate::model::{MotionRegime, Servo, SolveMethod};

/// Default number of grid openings over ±x_max (SPEC §6).
pub const DEFAULT_POINTS: usize = 401;
/// Fewest grid points accepted.
pub const MIN_POINTS: usize = 3;
/// Most grid points accepted.
pub const MAX_POINTS: usize = 100_001;

/// Errors of a curve computation.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// An operating-point solve failed (not expected on a valid design).
    #[error("solve failed at opening {opening_m:e} m: {cause}")]
    Solve {
        /// Spool opening (m).
        opening_m: f64,
        /// Cause.
        cause: BridgeError,
    },
    /// A grid size outside the accepted range.
    #[error("points = {0}: must be in {MIN_POINTS}…{MAX_POINTS}")]
    Points(usize),
}

/// Convergence summary of a batch of solves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Operating points solved.
    pub solves: usize,
    /// Solves that needed the bracketed fallback.
    pub bracketed: usize,
    /// Largest residual ratio met (≤ 1 converged; up to ~2 at the rounding floor).
    pub worst_residual_ratio: f64,
    /// Total Newton iterations.
    pub newton_iterations: u64,
}

impl SolveStats {
    fn add(&mut self, report: &crate::model::SolveReport) {
        self.solves += 1;
        if report.method == SolveMethod::Bracketed {
            self.bracketed += 1;
        }
        if report.method == SolveMethod::Newton {
            self.newton_iterations += u64::from(report.iterations);
        }
        self.worst_residual_ratio = self.worst_residual_ratio.max(report.residual_ratio);
    }
}

/// The static curves of one design on one grid. SI units; index `k` of every vector is
/// the same opening.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurveSet {
    /// Spool opening `X` (m), increasing from −x_max to +x_max.
    pub opening_m: Vec<f64>,
    /// Opening in % of x_max.
    pub opening_pct: Vec<f64>,
    /// Flow gain: load flow `Q_L` with ports shorted (m³/s).
    pub load_flow_m3_s: Vec<f64>,
    /// Pressure gain: chamber 1 pressure with ports blocked (Pa).
    pub p1_pa: Vec<f64>,
    /// Pressure gain: chamber 2 pressure with ports blocked (Pa).
    pub p2_pa: Vec<f64>,
    /// Internal leakage `Q_s` with ports blocked (m³/s).
    pub leakage_m3_s: Vec<f64>,
    /// Valve supply node pressure with ports blocked (Pa).
    pub blocked_ps_pa: Vec<f64>,
    /// Valve supply node pressure with ports shorted (Pa).
    pub shorted_ps_pa: Vec<f64>,
    /// Common port pressure with ports shorted (Pa).
    pub shorted_pm_pa: Vec<f64>,
    /// Supply node, chamber 1 and chamber 2 pressures in steady motion (Pa).
    pub motion_pressures_pa: Vec<[f64; 3]>,
    /// Speed gain `v(X)` at the design load (m/s), positive extension.
    pub speed_m_s: Vec<f64>,
    /// Which branch of E13 holds at each opening.
    pub regime: Vec<MotionRegime>,
    /// A chamber below −1 bar gauge in motion at that opening.
    pub cavitation: Vec<bool>,
    /// Convergence of all solves.
    pub stats: SolveStats,
}

impl CurveSet {
    /// `ΔP = P1 − P2` at each opening (Pa).
    #[must_use]
    pub fn dp_pa(&self) -> Vec<f64> {
        self.p1_pa
            .iter()
            .zip(&self.p2_pa)
            .map(|(a, b)| a - b)
            .collect()
    }

    /// Number of grid points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.opening_m.len()
    }

    /// True when there are no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.opening_m.is_empty()
    }
}

/// Openings of an `n`-point grid over ±x_max (m).
#[must_use]
pub fn opening_grid(x_max_m: f64, points: usize) -> Vec<f64> {
    let n = points.max(2);
    #[allow(clippy::cast_precision_loss)]
    let step = 2.0 * x_max_m / (n - 1) as f64;
    #[allow(clippy::cast_precision_loss)]
    (0..n)
        .map(|k| {
            if 2 * k + 1 == n {
                0.0
            } else {
                -x_max_m + step * k as f64
            }
        })
        .collect()
}

/// Warm start along a uniform grid: linear extrapolation from the last two solutions
/// (the previous one alone after a restart).
#[derive(Clone, Copy, Default)]
struct Predictor<const N: usize> {
    last: Option<[f64; N]>,
    before: Option<[f64; N]>,
}

impl<const N: usize> Predictor<N> {
    fn push(&mut self, z: [f64; N]) {
        self.before = self.last;
        self.last = Some(z);
    }

    fn guess(&self) -> Option<[f64; N]> {
        match (self.last, self.before) {
            (Some(a), Some(b)) => Some(std::array::from_fn(|i| 2.0 * a[i] - b[i])),
            (a, _) => a,
        }
    }
}

/// Flow gain, pressure gain, leakage and speed gain at `points` openings over ±x_max.
///
/// # Errors
/// [`AnalysisError::Points`] for a grid size outside 3…100 001; [`AnalysisError::Solve`]
/// if a solve fails.
pub fn static_curves(servo: &Servo, points: usize) -> Result<CurveSet, AnalysisError> {
    if !(MIN_POINTS..=MAX_POINTS).contains(&points) {
        return Err(AnalysisError::Points(points));
    }
    curves_at(servo, opening_grid(servo.valve.x_max_m, points))
}

/// The static curves at given openings (m), which should increase (warm starts follow
/// them); e.g. the openings of a measured curve.
///
/// # Errors
/// [`AnalysisError::Solve`] if a solve fails.
pub fn curves_at(servo: &Servo, opening_m: Vec<f64>) -> Result<CurveSet, AnalysisError> {
    curves_with(servo, opening_m, |x| servo.bridge_at(x))
}

/// The static curves at given openings with the bridge of each opening from `bridge_at`
/// (e.g. a two-stage valve with its main spool seized, SPEC §13), the jack of `servo`.
///
/// # Errors
/// [`AnalysisError::Solve`] if a solve fails.
pub fn curves_with(
    servo: &Servo,
    opening_m: Vec<f64>,
    bridge_at: impl Fn(f64) -> crate::model::Bridge,
) -> Result<CurveSet, AnalysisError> {
    let points = opening_m.len();
    let mut set = CurveSet {
        opening_pct: opening_m
            .iter()
            .map(|x| 100.0 * x / servo.valve.x_max_m)
            .collect(),
        load_flow_m3_s: Vec::with_capacity(points),
        p1_pa: Vec::with_capacity(points),
        p2_pa: Vec::with_capacity(points),
        leakage_m3_s: Vec::with_capacity(points),
        blocked_ps_pa: Vec::with_capacity(points),
        shorted_ps_pa: Vec::with_capacity(points),
        shorted_pm_pa: Vec::with_capacity(points),
        motion_pressures_pa: Vec::with_capacity(points),
        speed_m_s: Vec::with_capacity(points),
        regime: Vec::with_capacity(points),
        cavitation: Vec::with_capacity(points),
        stats: SolveStats::default(),
        opening_m: Vec::new(),
    };
    let mut warm_blocked = Predictor::<3>::default();
    let mut warm_shorted = Predictor::<2>::default();
    let mut warm_motion = Predictor::<4>::default();
    let fail = |opening_m| move |cause| AnalysisError::Solve { opening_m, cause };
    for &x in &opening_m {
        let bridge = bridge_at(x);
        let shorted = bridge
            .solve_shorted(warm_shorted.guess())
            .map_err(fail(x))?;
        warm_shorted.push([shorted.ps_pa, shorted.pm_pa]);
        let blocked = bridge
            .solve_blocked(warm_blocked.guess())
            .map_err(fail(x))?;
        warm_blocked.push([blocked.ps_pa, blocked.p1_pa, blocked.p2_pa]);
        let motion = bridge
            .solve_motion(
                &servo.jack,
                servo.jack.load_n,
                &blocked,
                warm_motion.guess(),
            )
            .map_err(fail(x))?;
        if matches!(
            motion.regime,
            MotionRegime::Extending | MotionRegime::Retracting
        ) {
            warm_motion.push([motion.ps_pa, motion.p1_pa, motion.p2_pa, motion.speed_m_s]);
        } else {
            warm_motion = Predictor::default();
        }
        set.stats.add(&shorted.report);
        set.stats.add(&blocked.report);
        set.stats.add(&motion.report);
        set.load_flow_m3_s.push(shorted.load_flow_m3_s());
        set.p1_pa.push(blocked.p1_pa);
        set.p2_pa.push(blocked.p2_pa);
        set.leakage_m3_s.push(blocked.leakage_m3_s());
        set.blocked_ps_pa.push(blocked.ps_pa);
        set.shorted_ps_pa.push(shorted.ps_pa);
        set.shorted_pm_pa.push(shorted.pm_pa);
        set.motion_pressures_pa
            .push([motion.ps_pa, motion.p1_pa, motion.p2_pa]);
        set.speed_m_s.push(motion.speed_m_s);
        set.regime.push(motion.regime);
        set.cavitation.push(motion.cavitation);
    }
    set.opening_m = opening_m;
    Ok(set)
}

/// Speed vs external load at full opening, both directions (SPEC §7). SI units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadSpeed {
    /// External load (N), positive opposes extension.
    pub load_n: Vec<f64>,
    /// Speed at X = +x_max (m/s).
    pub speed_extension_m_s: Vec<f64>,
    /// Speed at X = −x_max (m/s).
    pub speed_retraction_m_s: Vec<f64>,
    /// A chamber cavitates at that load, extension branch.
    pub cavitation_extension: Vec<bool>,
    /// A chamber cavitates at that load, retraction branch.
    pub cavitation_retraction: Vec<bool>,
}

/// Load/speed diagram at full opening over ±1.3·(P − R)·S1, `points` loads.
///
/// # Errors
/// [`AnalysisError`] as for [`static_curves`].
pub fn load_speed(servo: &Servo, points: usize) -> Result<LoadSpeed, AnalysisError> {
    if !(MIN_POINTS..=MAX_POINTS).contains(&points) {
        return Err(AnalysisError::Points(points));
    }
    let span = 1.3 * (servo.supply_pa - servo.return_pa) * servo.jack.s1_m2.max(servo.jack.s2_m2);
    let load_n = opening_grid(span, points);
    let mut out = LoadSpeed {
        load_n: Vec::new(),
        ..LoadSpeed::default()
    };
    for (x, sign) in [(servo.valve.x_max_m, 1.0), (-servo.valve.x_max_m, -1.0)] {
        let bridge = servo.bridge_at(x);
        let fail = |cause| AnalysisError::Solve {
            opening_m: x,
            cause,
        };
        let stall = bridge.solve_blocked(None).map_err(fail)?;
        let mut warm = None;
        for &load in &load_n {
            let m = bridge
                .solve_motion(&servo.jack, load, &stall, warm)
                .map_err(fail)?;
            warm = (m.speed_m_s != 0.0).then_some([m.ps_pa, m.p1_pa, m.p2_pa, m.speed_m_s]);
            if sign > 0.0 {
                out.speed_extension_m_s.push(m.speed_m_s);
                out.cavitation_extension.push(m.cavitation);
            } else {
                out.speed_retraction_m_s.push(m.speed_m_s);
                out.cavitation_retraction.push(m.cavitation);
            }
        }
    }
    out.load_n = load_n;
    Ok(out)
}
