//! Derived figures of SPEC §6, §7 and §10: no-load speeds, hydraulic null, pressure-gain
//! slope, leakage, flow dead band and dead stroke, %pilot (E11), seized-spool
//! consumption, reversibility loads.

use crate::analysis::spec::readings::{ReversibilityLoads, ReversibilityReading};
use crate::analysis::statics::curves::{AnalysisError, CurveSet};
use crate::model::solver::{self, SolveError};
use crate::model::{Edge, Servo};

/// Options of the derived figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureOptions {
    /// Flow dead band threshold as a fraction of the largest |Q_L| (SPEC §6: 1 %).
    pub dead_band_fraction: f64,
    /// Speed threshold of the speed-based dead band (m/s): the openings where the body
    /// moves slower than this at the design load, seal friction included.
    pub dead_band_speed_m_s: f64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self::from_limits(&crate::analysis::SpecLimits::default())
    }
}

impl FigureOptions {
    /// The dead-band thresholds of the user's specification limits.
    #[must_use]
    pub fn from_limits(limits: &crate::analysis::SpecLimits) -> Self {
        Self {
            dead_band_fraction: limits.dead_stroke_threshold_pct / 100.0,
            dead_band_speed_m_s: crate::units::mm_s_to_m_s(limits.dead_stroke_speed_mm_s),
        }
    }
}

/// Derived figures of one design, one body. SI units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figures {
    /// No-load speed at X = +x_max (m/s).
    pub no_load_speed_extension_m_s: f64,
    /// No-load speed at X = −x_max (m/s, positive magnitude).
    pub no_load_speed_retraction_m_s: f64,
    /// Flow of the restriction alone at the full supply drop (m³/s); `None` without one.
    pub restriction_flow_m3_s: Option<f64>,
    /// %pilot, SPEC E11: % of stroke at which edge b's open area equals `πσ²/4`
    /// (> 100 when never reached: `100·(πσ²/4)/A(x_max)`); `None` without restriction.
    pub pct_pilot: Option<f64>,
    /// Largest internal leakage on the grid (m³/s).
    pub max_leakage_m3_s: f64,
    /// Opening of the largest leakage (m).
    pub max_leakage_at_m: f64,
    /// Hydraulic null: opening where P1 = P2 with ports blocked (m); `None` if ΔP does not
    /// change sign over the stroke, or if the solve that refines it failed
    /// ([`Self::hydraulic_null_error`] then says why).
    pub hydraulic_null_m: Option<f64>,
    /// Why the hydraulic null (and its pressure and slope) is missing although ΔP changes
    /// sign on the grid: the refining root search failed (not expected on a valid
    /// design). `None` when the null was found or ΔP keeps one sign.
    pub hydraulic_null_error: Option<SolveError>,
    /// Chamber pressure at the hydraulic null (Pa).
    pub equilibrium_pressure_pa: Option<f64>,
    /// Pressure-gain slope dΔP/dX at the null (Pa/m).
    pub pressure_gain_slope_pa_m: Option<f64>,
    /// The same in % of ΔP_max per % of opening (ΔP_max = largest |ΔP| on the grid).
    pub pressure_gain_pct_per_pct: Option<f64>,
    /// Dead band threshold on |Q_L| (m³/s).
    pub dead_band_threshold_m3_s: f64,
    /// Lower end of the flow dead band (m): where Q_L = −threshold.
    pub dead_band_lower_m: f64,
    /// Upper end of the flow dead band (m): where Q_L = +threshold.
    pub dead_band_upper_m: f64,
    /// Width of the flow dead band at the spool (m).
    pub flow_dead_band_m: f64,
    /// Dead stroke at the lever = dead band × lever ratio (m), SPEC §6.
    pub dead_stroke_lever_m: f64,
    /// The overlap part of the dead stroke at the lever (m): the spool travel over which
    /// an edge of each flow path is still lapped, `(max(u_b, u_d) + max(u_a, u_c))⁺ × G`
    /// (SPEC E4, effective overlaps). The rest of the dead stroke,
    /// `dead_stroke_lever_m − this`, is the threshold part: the travel beyond the laps
    /// before |Q_L| reaches the threshold (negative when the clearance and the radii pass
    /// the threshold's flow before the edges open).
    pub dead_stroke_overlap_lever_m: f64,
    /// Speed-based dead stroke at the lever (m): the lever band where the body moves
    /// slower than [`FigureOptions::dead_band_speed_m_s`] at the design load, seal
    /// friction included (E13).
    pub speed_dead_stroke_lever_m: f64,
    /// Lower end of the speed-based dead band at the spool (m).
    pub speed_dead_band_lower_m: f64,
    /// Upper end of the speed-based dead band at the spool (m).
    pub speed_dead_band_upper_m: f64,
    /// Seized-spool consumption (m³/s), SPEC §10.
    pub seized_consumption_m3_s: f64,
    /// Stall force `P1·S1 − P2·S2` at X = +x_max, no load (N).
    pub stall_force_extension_n: f64,
    /// Stall force at X = −x_max, no load (N, negative: pulls towards retraction).
    pub stall_force_retraction_n: f64,
    /// Load that stops extension at full opening (N): stall force − F_ext.
    pub stall_load_extension_n: f64,
    /// Load magnitude that stops retraction at full opening (N).
    pub stall_load_retraction_n: f64,
    /// Reversibility load in extension (N): the opposing load that back-drives the jack
    /// at full opening, stall force + F_ret (friction resists being back-driven).
    pub reversibility_load_extension_n: f64,
    /// Reversibility load in retraction (N, magnitude): |stall force| + F_ext.
    pub reversibility_load_retraction_n: f64,
    /// The reversibility loads of one body in every reading (SPEC §18).
    pub reversibility: ReversibilityLoads,
    /// The dead stroke per side at the lever, SPEC E21: of the servo alone here
    /// ([`super::dead_stroke::of_servo`]); the design's ([`super::dead_stroke::of_design`],
    /// with the tandem's body 2 and the lever backlash) once the workflow has the design.
    pub dead_stroke_sides: super::dead_stroke::DeadStrokeSides,
    /// Body 2's own reversibility loads when the design gives body 2 values of its own
    /// (`[tandem.body2]`, e.g. the study's Table 3 areas): the sheet's all-body items
    /// then add both bodies' instead of counting body 1 twice. Set by the workflow
    /// ([`crate::analysis::analyze_design`]); `None` otherwise.
    pub body2_reversibility: Option<ReversibilityLoads>,
    /// The force at the input lever against opening (SPEC E22), nominal and with one
    /// circuit lost: set by the workflow ([`crate::analysis::analyze_design`], which has
    /// the design's tandem and assumptions); `None` for a servo alone.
    pub input_load: Option<super::input_load::InputLoad>,
    /// Rated flow `Q_N` (m³/s): the load flow at `X = +x_max` under a 70 bar valve
    /// pressure drop, ports shorted, no restriction — the valve's catalogue figure
    /// (SPEC §18, the study's §2.4.1).
    pub rated_flow_70bar_m3_s: f64,
    /// Load flow at X = +x_max, ports shorted (m³/s).
    pub full_open_flow_extension_m3_s: f64,
    /// Load flow magnitude at X = −x_max, ports shorted (m³/s).
    pub full_open_flow_retraction_m3_s: f64,
    /// Mean flow-gain slope `Q_L(x_max)/x_max` (m³/s per m).
    pub flow_gain_slope_m2_s: f64,
    /// A chamber cavitates (below −1 bar gauge) somewhere on the speed curve.
    pub cavitation: bool,
    /// Rest force at null `P1·S1 − P2·S2` at X = 0, ports blocked, no load (N), SPEC
    /// §17: what the jack pushes with at rest; 0 for an ideally adapted valve.
    pub rest_force_n: f64,
    /// Zero-force opening (m): where `P1·S1 − P2·S2 = 0` with ports blocked, SPEC §17;
    /// `None` if the force does not change sign over the stroke, or if the solve that
    /// refines it failed ([`Self::zero_force_opening_error`] then says why).
    pub zero_force_opening_m: Option<f64>,
    /// Why the zero-force opening is missing although the force changes sign on the grid:
    /// the refining root search failed (not expected on a valid design). `None` when the
    /// opening was found or the force keeps one sign.
    pub zero_force_opening_error: Option<SolveError>,
}

fn solve_err(opening_m: f64) -> impl Fn(crate::model::bridge::BridgeError) -> AnalysisError {
    move |cause| AnalysisError::Solve { opening_m, cause }
}

/// Computes the derived figures from a curve set of the same design.
///
/// # Errors
/// [`AnalysisError::Solve`] if a refining solve fails (not expected on a valid design).
pub fn figures(
    servo: &Servo,
    curves: &CurveSet,
    options: &FigureOptions,
) -> Result<Figures, AnalysisError> {
    let x_max = servo.valve.x_max_m;
    let jack = &servo.jack;
    let mut f = Figures::default();

    let full = full_opening(servo)?;
    f.no_load_speed_extension_m_s = full.no_load_speed_extension_m_s;
    f.no_load_speed_retraction_m_s = full.no_load_speed_retraction_m_s;
    f.stall_force_extension_n = full.stall_force_extension_n;
    f.stall_force_retraction_n = full.stall_force_retraction_n;
    f.full_open_flow_extension_m3_s = full.full_open_flow_extension_m3_s;
    f.full_open_flow_retraction_m3_s = full.full_open_flow_retraction_m3_s;
    f.stall_load_extension_n = f.stall_force_extension_n - jack.friction_ext_n;
    f.reversibility_load_extension_n = full.reversibility_load_n.0;
    f.stall_load_retraction_n = -f.stall_force_retraction_n - jack.friction_ret_n;
    f.reversibility_load_retraction_n = full.reversibility_load_n.1;
    f.reversibility = full.reversibility;
    f.dead_stroke_sides = super::dead_stroke::of_servo(servo);
    f.flow_gain_slope_m2_s = f.full_open_flow_extension_m3_s / x_max;

    // Restriction alone, and %pilot (E11).
    let drop = servo.supply_pa - servo.return_pa;
    if let Some(r) = servo.restriction {
        let coeffs = r.coeffs(r.cq, servo.valve.lambda_t, &servo.fluid);
        f.restriction_flow_m3_s = Some(coeffs.flow(drop, servo.fluid.density_kg_m3).flow_m3_s);
        f.pct_pilot = Some(pct_pilot(servo, r.area_m2()));
    }

    // Leakage peak.
    let (k_max, q_max) = curves.leakage_m3_s.iter().copied().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |best, (k, q)| {
            if q > best.1 { (k, q) } else { best }
        },
    );
    f.max_leakage_m3_s = q_max;
    f.max_leakage_at_m = curves.opening_m[k_max];

    hydraulic_null(servo, curves, &mut f)?;
    rest_force(servo, curves, &mut f)?;
    dead_band(servo, curves, *options, &mut f)?;
    speed_dead_band(servo, curves, options.dead_band_speed_m_s, &mut f)?;

    f.seized_consumption_m3_s = servo.seized_consumption_closed_m3_s();
    f.rated_flow_70bar_m3_s = rated_flow_m3_s(servo)?;
    f.cavitation = curves.cavitation.iter().any(|&c| c);
    Ok(f)
}

/// The valve pressure drop of the catalogue's rated flow (Pa): 70 bar.
pub const RATED_FLOW_DROP_PA: f64 = 70e5;

/// Rated flow `Q_N` (m³/s), SPEC §18: the load flow at `X = +x_max`, ports shorted,
/// with `P − R` = 70 bar across the valve and no restriction (the same edges, fluid and
/// flow law as every curve).
///
/// # Errors
/// [`AnalysisError::Solve`] if the shorted solve fails.
pub fn rated_flow_m3_s(servo: &Servo) -> Result<f64, AnalysisError> {
    let mut catalogue = *servo;
    catalogue.restriction = None;
    catalogue.supply_pa = servo.return_pa + RATED_FLOW_DROP_PA;
    let x = servo.valve.x_max_m;
    let shorted = catalogue
        .bridge_at(x)
        .solve_shorted(None)
        .map_err(solve_err(x))?;
    Ok(shorted.load_flow_m3_s())
}

/// The figures at full opening `X = ±x_max`: what needs no curve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FullOpening {
    /// No-load speed at `+x_max` (m/s).
    pub no_load_speed_extension_m_s: f64,
    /// No-load speed at `−x_max` (m/s, magnitude).
    pub no_load_speed_retraction_m_s: f64,
    /// Stall force at `+x_max`, no load (N).
    pub stall_force_extension_n: f64,
    /// Stall force at `−x_max`, no load (N, negative).
    pub stall_force_retraction_n: f64,
    /// Load flow at `+x_max`, ports shorted (m³/s).
    pub full_open_flow_extension_m3_s: f64,
    /// Load flow magnitude at `−x_max`, ports shorted (m³/s).
    pub full_open_flow_retraction_m3_s: f64,
    /// Reversibility loads (extension, retraction magnitude) (N): the stall force plus
    /// the friction that resists being back-driven (SPEC §7; the back-driving reading).
    pub reversibility_load_n: (f64, f64),
    /// The reversibility loads in every reading (SPEC §18): the blocked hydraulic force
    /// and the seals.
    pub reversibility: ReversibilityLoads,
}

/// No-load speeds, stall forces, full-open flows and reversibility loads at `X = ±x_max`.
///
/// # Errors
/// [`AnalysisError::Solve`] if a solve fails.
pub fn full_opening(servo: &Servo) -> Result<FullOpening, AnalysisError> {
    let x_max = servo.valve.x_max_m;
    let jack = &servo.jack;
    let mut f = FullOpening::default();
    for sign in [1.0, -1.0] {
        let x = sign * x_max;
        let bridge = servo.bridge_at(x);
        let stall = bridge.solve_blocked(None).map_err(solve_err(x))?;
        let motion = bridge
            .solve_motion(jack, 0.0, &stall, None)
            .map_err(solve_err(x))?;
        let stall_force = jack.net_force_n(stall.p1_pa, stall.p2_pa, 0.0);
        let shorted = bridge.solve_shorted(None).map_err(solve_err(x))?;
        if sign > 0.0 {
            f.no_load_speed_extension_m_s = motion.speed_m_s;
            f.stall_force_extension_n = stall_force;
            f.full_open_flow_extension_m3_s = shorted.load_flow_m3_s();
        } else {
            f.no_load_speed_retraction_m_s = -motion.speed_m_s;
            f.stall_force_retraction_n = stall_force;
            f.full_open_flow_retraction_m3_s = -shorted.load_flow_m3_s();
        }
    }
    f.reversibility = ReversibilityLoads {
        hydraulic_n: (f.stall_force_extension_n, -f.stall_force_retraction_n),
        seals_n: (jack.friction_ext_n, jack.friction_ret_n),
    };
    f.reversibility_load_n = f.reversibility.read(ReversibilityReading::BackDriving);
    Ok(f)
}

/// The rod speed at `X = +x_max` under `load_n` opposing extension (m/s; ≤ 0 when the
/// load holds or back-drives the rod), SPEC E12–E13.
///
/// # Errors
/// [`AnalysisError::Solve`] if a solve fails.
pub fn extension_speed_at_load(servo: &Servo, load_n: f64) -> Result<f64, AnalysisError> {
    let x = servo.valve.x_max_m;
    let bridge = servo.bridge_at(x);
    let stall = bridge.solve_blocked(None).map_err(solve_err(x))?;
    let motion = bridge
        .solve_motion(&servo.jack, load_n, &stall, None)
        .map_err(solve_err(x))?;
    Ok(motion.speed_m_s)
}

/// %pilot, SPEC E11: % of stroke where edge b's open area reaches `area_m2`.
fn pct_pilot(servo: &Servo, area_m2: f64) -> f64 {
    let v = &servo.valve;
    let x_max = v.x_max_m;
    let edge_area = |x: f64| v.edge_geometry(Edge::B, x).area_m2;
    let a_max = edge_area(x_max);
    if a_max <= area_m2 {
        return 100.0 * area_m2 / a_max.max(f64::MIN_POSITIVE);
    }
    let lo = (-x_max).max(v.overlap_m[Edge::B as usize].min(0.0));
    if edge_area(lo) >= area_m2 {
        return 100.0 * lo / x_max;
    }
    solver::brent(|x| edge_area(x) - area_m2, lo, x_max, x_max * 1e-12, 0.0)
        .map_or(100.0, |r| 100.0 * r.root / x_max)
}

/// Hydraulic null, equilibrium pressure and pressure-gain slope (SPEC §6).
fn hydraulic_null(servo: &Servo, curves: &CurveSet, f: &mut Figures) -> Result<(), AnalysisError> {
    let dp = curves.dp_pa();
    let x = &curves.opening_m;
    let Some(k) = (1..dp.len()).find(|&k| dp[k - 1] <= 0.0 && dp[k] >= 0.0) else {
        return Ok(());
    };
    let blocked = |xi: f64| servo.bridge_at(xi).solve_blocked(None);
    let mut failure = None;
    let mut dp_at = |xi: f64| match blocked(xi) {
        Ok(b) => b.dp_pa(),
        Err(e) => {
            failure = Some((xi, e));
            f64::NAN
        }
    };
    let x_tol = servo.valve.x_max_m * 1e-12;
    let root = if dp[k - 1] == 0.0 && dp[k] == 0.0 {
        // A flat ΔP = 0 stretch (sealed chambers): its middle.
        let end = (k..dp.len())
            .find(|&j| dp[j] != 0.0)
            .unwrap_or(dp.len() - 1);
        Ok(0.5 * (x[k - 1] + x[end.saturating_sub(1).max(k - 1)]))
    } else {
        solver::brent(&mut dp_at, x[k - 1], x[k], x_tol, 0.0).map(|r| r.root)
    };
    if let Some((xi, e)) = failure {
        return Err(solve_err(xi)(e));
    }
    let x_eq = match root {
        Ok(x) => x,
        Err(e) => {
            f.hydraulic_null_error = Some(e);
            return Ok(());
        }
    };
    let at_null = blocked(x_eq).map_err(solve_err(x_eq))?;
    let h = servo.valve.x_max_m * 1e-4;
    let plus = blocked(x_eq + h).map_err(solve_err(x_eq + h))?;
    let minus = blocked(x_eq - h).map_err(solve_err(x_eq - h))?;
    let slope = (plus.dp_pa() - minus.dp_pa()) / (2.0 * h);
    let dp_max = dp.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    f.hydraulic_null_m = Some(x_eq);
    f.equilibrium_pressure_pa = Some(0.5 * (at_null.p1_pa + at_null.p2_pa));
    f.pressure_gain_slope_pa_m = Some(slope);
    f.pressure_gain_pct_per_pct = (dp_max > 0.0).then(|| slope * servo.valve.x_max_m / dp_max);
    Ok(())
}

/// Rest force at null and the zero-force opening (SPEC §17): the blocked-ports force
/// `P1·S1 − P2·S2` at X = 0, and its root on the first grid interval where it passes
/// from ≤ 0 to ≥ 0, refined by Brent on fresh ports-blocked solves.
fn rest_force(servo: &Servo, curves: &CurveSet, f: &mut Figures) -> Result<(), AnalysisError> {
    let jack = &servo.jack;
    let force_at = |xi: f64| {
        servo
            .bridge_at(xi)
            .solve_blocked(None)
            .map(|b| jack.net_force_n(b.p1_pa, b.p2_pa, 0.0))
    };
    f.rest_force_n = force_at(0.0).map_err(solve_err(0.0))?;
    let x = &curves.opening_m;
    let force: Vec<f64> = curves
        .p1_pa
        .iter()
        .zip(&curves.p2_pa)
        .map(|(p1, p2)| jack.net_force_n(*p1, *p2, 0.0))
        .collect();
    let Some(k) = (1..force.len()).find(|&k| force[k - 1] <= 0.0 && force[k] >= 0.0) else {
        return Ok(());
    };
    let mut failure = None;
    let mut g = |xi: f64| match force_at(xi) {
        Ok(v) => v,
        Err(e) => {
            failure = Some((xi, e));
            f64::NAN
        }
    };
    let root = if force[k - 1] == 0.0 {
        Ok(x[k - 1])
    } else if force[k] == 0.0 {
        Ok(x[k])
    } else {
        solver::brent(&mut g, x[k - 1], x[k], servo.valve.x_max_m * 1e-12, 0.0).map(|r| r.root)
    };
    if let Some((xi, e)) = failure {
        return Err(solve_err(xi)(e));
    }
    match root {
        Ok(x) => f.zero_force_opening_m = Some(x),
        Err(e) => f.zero_force_opening_error = Some(e),
    }
    Ok(())
}

/// Flow dead band: the opening interval where |Q_L| < threshold (SPEC §6), refined by
/// bracketed solves between grid points.
fn dead_band(
    servo: &Servo,
    curves: &CurveSet,
    options: FigureOptions,
    f: &mut Figures,
) -> Result<(), AnalysisError> {
    let q = &curves.load_flow_m3_s;
    let q_max = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let threshold = options.dead_band_fraction * q_max;
    f.dead_band_threshold_m3_s = threshold;
    let (lower, upper) = band_below(servo, &curves.opening_m, q, threshold, |xi| {
        Ok(servo.bridge_at(xi).solve_shorted(None)?.load_flow_m3_s())
    })?;
    f.dead_band_lower_m = lower;
    f.dead_band_upper_m = upper;
    f.flow_dead_band_m = (upper - lower).max(0.0);
    f.dead_stroke_lever_m = f.flow_dead_band_m * servo.lever_ratio;
    let u = servo.valve.overlap_m;
    let lapped =
        u[Edge::B as usize].max(u[Edge::D as usize]) + u[Edge::A as usize].max(u[Edge::C as usize]);
    f.dead_stroke_overlap_lever_m = lapped.max(0.0) * servo.lever_ratio;
    Ok(())
}

/// The opening interval where |g| < `threshold` for `g` increasing in X (the load flow,
/// the speed): from its values `g_grid` on the grid `x`, refined by bracketed solves of
/// `g(X) = ±threshold` between grid points (`solve` gives `g` at an opening). An end that
/// is never reached is the end of the stroke.
fn band_below(
    servo: &Servo,
    x: &[f64],
    g_grid: &[f64],
    threshold: f64,
    mut solve: impl FnMut(f64) -> Result<f64, crate::model::bridge::BridgeError>,
) -> Result<(f64, f64), AnalysisError> {
    let mut failure = None;
    let mut crossing = |target: f64, lo: f64, hi: f64| {
        let mut g = |xi: f64| match solve(xi) {
            Ok(v) => v - target,
            Err(e) => {
                failure = Some((xi, e));
                f64::NAN
            }
        };
        solver::brent(&mut g, lo, hi, servo.valve.x_max_m * 1e-12, 0.0).map_or(lo, |r| r.root)
    };
    // First grid point at or above +threshold, last at or below −threshold; a curve
    // already beyond a threshold at the stroke's end puts the band's end there (an empty
    // band when g never comes within ±threshold, e.g. a load that back-drives the jack).
    let n = g_grid.len();
    let upper = match (0..n).find(|&k| g_grid[k] >= threshold) {
        None => x[n - 1],
        Some(0) => x[0],
        Some(k) => crossing(threshold, x[k - 1], x[k]),
    };
    let lower = match (0..n).rev().find(|&k| g_grid[k] <= -threshold) {
        None => x[0],
        Some(k) if k + 1 == n => x[n - 1],
        Some(k) => crossing(-threshold, x[k], x[k + 1]),
    };
    if let Some((xi, e)) = failure {
        return Err(solve_err(xi)(e));
    }
    Ok((lower, upper))
}

/// Speed-based dead band: the opening interval where |v| < `threshold_m_s` at the design
/// load (steady motion E13, seal friction included), from the speed gain on the grid and
/// refined by bracketed motion solves between grid points.
fn speed_dead_band(
    servo: &Servo,
    curves: &CurveSet,
    threshold_m_s: f64,
    f: &mut Figures,
) -> Result<(), AnalysisError> {
    let (lower, upper) = band_below(
        servo,
        &curves.opening_m,
        &curves.speed_m_s,
        threshold_m_s,
        |xi| {
            let bridge = servo.bridge_at(xi);
            let blocked = bridge.solve_blocked(None)?;
            Ok(bridge
                .solve_motion(&servo.jack, servo.jack.load_n, &blocked, None)?
                .speed_m_s)
        },
    )?;
    f.speed_dead_band_lower_m = lower;
    f.speed_dead_band_upper_m = upper;
    f.speed_dead_stroke_lever_m = (upper - lower).max(0.0) * servo.lever_ratio;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refining_solve_that_fails_is_said_not_dropped() {
        // A grid that says the force and ΔP change sign next to −x_max, where the fresh
        // ports-blocked solves keep one sign: the root searches fail, and the figures say
        // why instead of showing no zero-force opening and no hydraulic null.
        let servo = crate::design::presets::default_design()
            .to_servo()
            .expect("valid");
        let mut curves =
            crate::analysis::statics::curves::static_curves(&servo, 101).expect("computes");
        let f = figures(&servo, &curves, &FigureOptions::default()).expect("figures");
        assert!(f.zero_force_opening_m.is_some() && f.zero_force_opening_error.is_none());
        assert!(f.hydraulic_null_m.is_some() && f.hydraulic_null_error.is_none());
        curves.p1_pa[1] = servo.supply_pa;
        curves.p2_pa[1] = servo.return_pa;
        let f = figures(&servo, &curves, &FigureOptions::default()).expect("figures");
        assert_eq!(f.zero_force_opening_m, None);
        assert!(
            matches!(
                f.zero_force_opening_error,
                Some(SolveError::NotBracketed { .. })
            ),
            "{f:?}"
        );
        assert_eq!(f.hydraulic_null_m, None);
        assert!(
            matches!(
                f.hydraulic_null_error,
                Some(SolveError::NotBracketed { .. })
            ),
            "{:?}",
            f.hydraulic_null_error
        );
    }
}
