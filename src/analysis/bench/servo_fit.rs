//! Servo-level model update (SPEC §17, the study's Tables 14–15): a bounded
//! Levenberg–Marquardt fit of the seal frictions, the supply pressure of each body, the
//! lever ratio and the moving mass to servo-bench speeds (E12–E13, E15 for a tandem) and
//! a time response (the dynamic loop, §15), with the valve's overlaps held to a metrology
//! (`u = m − 2r`, the apparent overlap `m` of E10).
//!
//! What speeds can tell apart: in steady motion the force balance reads
//! `P·S1 − R·S2 − Δ(v, X) = F_L + F_ext` (extending), the pressure drops `Δ` set by the
//! flow, hence by the speed, alone (up to the leakages). So one body's speeds fix
//! `P·S1 − F_ext` and `P·S2 − F_ret`, not the supply and the frictions apart. A tandem
//! tested with each body alone and both separates them: both bodies give
//! `(P₁ + P₂)·S1 − ΣF`, each alone `P_k·S1 − ΣF` (the seals of both rub). The fit says
//! which parameters trade against each other (their correlation), and why.

use super::servo_data::{Bodies, MeasuredResponse, ServoAxis, ServoSpeeds};
pub use super::servo_model::ServoFitParam;
use super::servo_model::{ServoModelError, model_response, model_speeds, with_dynamics};
use crate::analysis::progress::Progress;
use crate::design::{Design, ranges};
use crate::numerics::lm::{LmOptions, LmReport, LmTermination, levenberg_marquardt};
use std::fmt::Write as _;

/// What the fit is asked.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoFitOptions {
    /// Parameters to fit.
    pub params: Vec<ServoFitParam>,
    /// Apparent overlaps a–d measured on body 1's valve (µm), and on body 2's for a
    /// tandem whose body 2 has a valve of its own; the overlaps are held to
    /// `u = m − 2r` (SPEC E10).
    pub metrology_um: Option<Vec<f64>>,
    /// The solver's options.
    pub lm: LmOptions,
}

/// One fitted parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoFittedValue {
    /// Parameter.
    pub param: ServoFitParam,
    /// Value before the fit (file units).
    pub initial: f64,
    /// Fitted value (file units).
    pub value: f64,
    /// Standard uncertainty from the residuals' scatter, `s²·(JᵀJ)⁻¹` (file units); NaN
    /// when the data cannot tell it.
    pub std_error: f64,
    /// The value sits on a bound.
    pub at_bound: bool,
}

/// Two parameters the data cannot tell apart well.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TradeOff {
    /// The pair.
    pub params: (ServoFitParam, ServoFitParam),
    /// Their correlation at the solution (±1: indistinguishable).
    pub correlation: f64,
}

/// One speed row after the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedResidual {
    /// The row's input (% or mm, the axis').
    pub input: f64,
    /// Its load (N).
    pub load_n: f64,
    /// Its driving bodies.
    pub bodies: Bodies,
    /// Measured speed (mm/s).
    pub measured_mm_s: f64,
    /// The model's before the fit (mm/s).
    pub before_mm_s: f64,
    /// The model's after the fit (mm/s).
    pub after_mm_s: f64,
}

/// One time-response sample after the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResponseResidual {
    /// Time (s).
    pub t_s: f64,
    /// Measured rod position (mm).
    pub measured_mm: f64,
    /// The model's before the fit (mm).
    pub before_mm: f64,
    /// The model's after the fit (mm).
    pub after_mm: f64,
}

/// The result of a servo fit.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoFitResult {
    /// The fitted design: the input design with the metrology's overlaps and the fitted
    /// values.
    pub design: Design,
    /// Per parameter.
    pub values: Vec<ServoFittedValue>,
    /// The overlaps the metrology set, body 1's then body 2's (µm).
    pub overlaps_um: Option<Vec<f64>>,
    /// What the speed rows' input is.
    pub input_axis: Option<ServoAxis>,
    /// Speed rows.
    pub speeds: Vec<SpeedResidual>,
    /// Time-response samples.
    pub response: Vec<ResponseResidual>,
    /// RMS of the speed residuals before and after (mm/s).
    pub rms_speed_mm_s: Option<(f64, f64)>,
    /// RMS of the rod-position residuals before and after (mm).
    pub rms_rod_mm: Option<(f64, f64)>,
    /// Pairs whose correlation exceeds 0.98 in magnitude.
    pub trade_offs: Vec<TradeOff>,
    /// Iterations.
    pub iterations: usize,
    /// Why it stopped.
    pub termination: LmTermination,
}

/// Intervals of the mass's log-spaced starting scan (each a factor 1.27 over
/// 0.01…1000 kg).
const MASS_SCAN_POINTS: usize = 48;

/// Correlation above which two parameters are said to trade against each other.
pub const TRADE_OFF_CORRELATION: f64 = 0.98;

impl ServoFitResult {
    /// A sentence saying whether the fit can be trusted, and why not.
    #[must_use]
    pub fn verdict(&self) -> String {
        let mut s = match self.termination {
            LmTermination::Converged => format!("converged in {} iterations", self.iterations),
            LmTermination::MaxIterations => {
                format!("did NOT converge within {} iterations", self.iterations)
            }
            LmTermination::Stalled => "stopped: no step reduces the error further".to_string(),
            LmTermination::Cancelled => "cancelled".to_string(),
        };
        let bound: Vec<&str> = self
            .values
            .iter()
            .filter(|v| v.at_bound)
            .map(|v| v.param.key())
            .collect();
        if !bound.is_empty() {
            s.push_str("; at a bound: ");
            s.push_str(&bound.join(", "));
        }
        if self.values.iter().any(|v| !v.std_error.is_finite()) {
            s.push_str("; some values cannot be told from these data (± 1σ not finite)");
        }
        for t in &self.trade_offs {
            let _ = write!(
                s,
                "; {} and {} trade against each other (correlation {:+.3})",
                t.params.0.key(),
                t.params.1.key(),
                t.correlation
            );
        }
        let supply =
            |p: ServoFitParam| matches!(p, ServoFitParam::Supply | ServoFitParam::SupplyBody2);
        let friction =
            |p: ServoFitParam| matches!(p, ServoFitParam::FrictionExt | ServoFitParam::FrictionRet);
        if self.trade_offs.iter().any(|t| {
            (supply(t.params.0) && friction(t.params.1))
                || (friction(t.params.0) && supply(t.params.1))
        }) {
            s.push_str(SUPPLY_FRICTION_HINT);
        }
        s
    }
}

/// Why supply and friction trade, and what separates them.
pub const SUPPLY_FRICTION_HINT: &str = ": a body's speeds fix P·S1 − F_ext and P·S2 − F_ret only (E12–E13); hold the supply at the bench gauge's reading, or test a tandem with each body alone and both (`body` column 1, 2, 0)";

/// Errors of a servo fit, each naming what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum ServoFitError {
    /// Nothing to fit.
    #[error("no parameter chosen")]
    NoParams,
    /// No data.
    #[error(
        "no servo-bench data: give the measured speeds (CSV with opening_pct or lever_mm, speed_mm_s) or a time response (t_s, lever_mm, rod_mm)"
    )]
    NoData,
    /// A parameter the data cannot move, or the design does not have.
    #[error("{param}: {why}")]
    Unusable {
        /// Its key.
        param: &'static str,
        /// Why.
        why: &'static str,
    },
    /// Rows for body 2 or both bodies on a one-body design.
    #[error(
        "line {line}: body = {code} needs a tandem design ([tandem]); this design has one body (use 1, or no body column)"
    )]
    NotTandem {
        /// Line in the file.
        line: usize,
        /// The code.
        code: u8,
    },
    /// A metrology that gives an overlap outside its range.
    #[error(
        "metrology: {which} edge {edge}: apparent overlap {measured_um} µm − 2 × radius {radius_um} µm = {overlap_um} µm: the overlap must be in {min}…{max} µm"
    )]
    Metrology {
        /// Body 1 or body 2.
        which: &'static str,
        /// The edge letter.
        edge: char,
        /// The measured apparent overlap (µm).
        measured_um: f64,
        /// The edge radius (µm).
        radius_um: f64,
        /// The overlap it gives (µm).
        overlap_um: f64,
        /// Allowed range.
        min: f64,
        /// Allowed range.
        max: f64,
    },
    /// A metrology of the wrong length for the design.
    #[error("metrology: {got} values given: {design_has}")]
    MetrologyLength {
        /// Values given.
        got: usize,
        /// What this design needs.
        design_has: &'static str,
    },
    /// The starting design makes no servo.
    #[error("the starting design is invalid: {0}")]
    Invalid(#[from] crate::design::ValidationErrors),
    /// The model fails at the start (or at the fitted values).
    #[error("the model fails at the starting values: {0}")]
    Solve(ServoModelError),
    /// The model fails at the start once clamped into the parameters' ranges.
    #[error(
        "the model fails at the starting values: the model fails at the start clamped into \
         the ranges: {values}"
    )]
    ClampedStart {
        /// Each parameter's clamped value, `key = value`, joined by commas.
        values: String,
    },
    /// Data with nothing to fit to.
    #[error("{0}")]
    NoSignal(&'static str),
    /// A cancel was asked for.
    #[error("cancelled")]
    Cancelled,
    /// Speeds or a response whose fields disagree or hold unusable values.
    #[error(transparent)]
    Data(#[from] super::data_check::DataError),
}

/// The overlaps of `design` held to a metrology: `u = m − 2r` per edge (SPEC E10), body 1
/// from the first four values, body 2 (its own overlaps) from the next four.
///
/// # Errors
/// [`ServoFitError::Metrology`] naming the edge; [`ServoFitError::MetrologyLength`].
pub fn hold_to_metrology(
    design: &Design,
    metrology_um: &[f64],
) -> Result<(Design, Vec<f64>), ServoFitError> {
    let mut d = design.clone();
    let held = |which: &'static str, m: &[f64], r: [f64; 4]| -> Result<[f64; 4], ServoFitError> {
        let mut u = [0.0; 4];
        for i in 0..4 {
            u[i] = m[i] - 2.0 * r[i];
            let range = ranges::OVERLAP_UM;
            if !(range.min..=range.max).contains(&u[i]) {
                return Err(ServoFitError::Metrology {
                    which,
                    edge: ['a', 'b', 'c', 'd'][i],
                    measured_um: m[i],
                    radius_um: r[i],
                    overlap_um: u[i],
                    min: range.min,
                    max: range.max,
                });
            }
        }
        Ok(u)
    };
    let mut overlaps = Vec::new();
    let body2_own = design
        .tandem
        .as_ref()
        .and_then(|t| t.body2.as_ref())
        .and_then(|b| b.edges.as_ref())
        .is_some_and(|e| e.overlap_um.is_some());
    match metrology_um.len() {
        4 if !body2_own => {
            d.edges.overlap_um = held("body 1", metrology_um, d.edges.radius_um)?;
            overlaps.extend(d.edges.overlap_um);
        }
        8 if design.tandem.is_some() => {
            d.edges.overlap_um = held("body 1", &metrology_um[..4], d.edges.radius_um)?;
            overlaps.extend(d.edges.overlap_um);
            let r2 = design.body2().edges.radius_um;
            let u2 = held("body 2", &metrology_um[4..], r2)?;
            let body2 = d
                .tandem
                .get_or_insert_with(Default::default)
                .body2
                .get_or_insert_with(Default::default);
            body2.edges.get_or_insert_with(Default::default).overlap_um = Some(u2);
            overlaps.extend(u2);
        }
        n => {
            let design_has = if body2_own {
                "this tandem's body 2 has overlaps of its own: give 8 values, body 1's a–d then body 2's"
            } else if design.tandem.is_some() {
                "give 4 values a–d (body 2 shares body 1's overlaps)"
            } else {
                "this design has one body: give 4 values a–d"
            };
            return Err(ServoFitError::MetrologyLength { got: n, design_has });
        }
    }
    Ok((d, overlaps))
}

/// Checks the chosen parameters against the data and the design.
fn check(
    design: &Design,
    speeds: Option<&ServoSpeeds>,
    response: Option<&MeasuredResponse>,
    params: &[ServoFitParam],
) -> Result<(), ServoFitError> {
    if params.is_empty() {
        return Err(ServoFitError::NoParams);
    }
    if speeds.is_none() && response.is_none() {
        return Err(ServoFitError::NoData);
    }
    speeds.map(ServoSpeeds::validate).transpose()?;
    response.map(MeasuredResponse::validate).transpose()?;
    if speeds.is_some_and(|s| s.speed_m_s.iter().all(|v| *v == 0.0)) {
        return Err(ServoFitError::NoSignal(
            "the servo speeds are all 0: nothing to fit to",
        ));
    }
    if let Some(r) = response
        && r.rod_m.iter().all(|y| *y == r.rod_m[0])
    {
        return Err(ServoFitError::NoSignal(
            "the time response's rod never moves: nothing to fit to",
        ));
    }
    let lever = speeds.is_some_and(|s| s.axis == ServoAxis::LeverMm) || response.is_some();
    for (i, p) in params.iter().enumerate() {
        if params[..i].contains(p) {
            return Err(ServoFitError::Unusable {
                param: p.key(),
                why: "given twice in the params (each parameter is fitted once)",
            });
        }
        let why = match p {
            ServoFitParam::LeverRatio if !lever => {
                "needs lever positions: speeds against lever_mm, or a time response (with opening_pct the lever does not enter)"
            }
            ServoFitParam::Mass if response.is_none() => {
                "needs a time response (t_s, lever_mm, rod_mm): steady speeds do not depend on the mass"
            }
            ServoFitParam::SupplyBody2 if design.tandem.is_none() => {
                "needs a tandem design ([tandem]): this design has one body"
            }
            _ => continue,
        };
        return Err(ServoFitError::Unusable {
            param: p.key(),
            why,
        });
    }
    if design.tandem.is_none()
        && let Some(s) = speeds
        && let Some(k) = (0..s.len()).find(|&k| {
            s.bodies_at(k) == Bodies::Body2
                || (s.bodies.is_some() && s.bodies_at(k) == Bodies::Both)
        })
    {
        return Err(ServoFitError::NotTandem {
            line: s.line[k],
            code: s.bodies_at(k).code(),
        });
    }
    Ok(())
}

/// Fits `options.params` of `design` to the servo bench's `speeds` and `response`
/// (either or both), each residual scaled by its data's full scale, within the SPEC
/// ranges. `progress` counts the mass scan's runs (when the mass is fitted), then the
/// iterations; a cancel stops it within one model evaluation.
///
/// # Errors
/// [`ServoFitError`], naming the parameter, the row or the edge.
pub fn fit_servo(
    design: &Design,
    speeds: Option<&ServoSpeeds>,
    response: Option<&MeasuredResponse>,
    options: &ServoFitOptions,
    progress: &Progress,
) -> Result<ServoFitResult, ServoFitError> {
    let params = &options.params;
    check(design, speeds, response, params)?;
    let (start, overlaps_um) = fit_start(design, options)?;
    let evaluate = |d: &Design| model_outputs(d, speeds, response);
    let (v0, y0) = evaluate(&start).map_err(ServoFitError::Solve)?;
    let fs_speed = speeds.map_or(1.0, |s| full_scale(&s.speed_m_s));
    let fs_rod = response.map_or(1.0, rod_span_m);
    let with = |p: &[f64]| {
        let mut d = start.clone();
        for (param, v) in params.iter().zip(p) {
            param.set(&mut d, *v);
        }
        d
    };
    let scaled = |v: &[f64], y: &[f64]| -> Vec<f64> {
        let mut r: Vec<f64> = speeds.map_or_else(Vec::new, |s| {
            v.iter()
                .zip(&s.speed_m_s)
                .map(|(m, d)| (m - d) / fs_speed)
                .collect()
        });
        if let Some(resp) = response {
            r.extend(y.iter().zip(&resp.rod_m).map(|(m, d)| (m - d) / fs_rod));
        }
        r
    };
    let residuals = |p: &[f64]| -> Option<Vec<f64>> {
        if progress.cancelled() {
            return None;
        }
        let (v, y) = evaluate(&with(p)).ok()?;
        Some(scaled(&v, &y))
    };
    let initial: Vec<f64> = params.iter().map(|p| p.get(&start)).collect();
    let mut p0 = initial.clone();
    // The response rings at the hydraulic natural frequency, whose period moves with the
    // mass: the cost has a valley per ringing phase. The mass starts at the best of a
    // log-spaced scan over its range (the other parameters at their start).
    let mass = params.iter().position(|p| *p == ServoFitParam::Mass);
    let scan_steps = if mass.is_some() {
        MASS_SCAN_POINTS + 2
    } else {
        0
    };
    progress.set_total(scan_steps + options.lm.max_iterations);
    if let Some(i) = mass {
        p0[i] = scanned_mass_kg(&p0, i, &residuals, progress);
    }
    let lower: Vec<f64> = params.iter().map(|p| p.range().min).collect();
    let upper: Vec<f64> = params.iter().map(|p| p.range().max).collect();
    let report = levenberg_marquardt(residuals, &p0, &lower, &upper, &options.lm, || {
        progress.advance();
        progress.cancelled()
    });
    if progress.cancelled() {
        return Err(ServoFitError::Cancelled);
    }
    // The start was evaluated above; a start the bounds moved may not be.
    let report = report.ok_or_else(|| ServoFitError::ClampedStart {
        values: params
            .iter()
            .zip(&p0)
            .map(|(p, v)| format!("{} = {v}", p.key()))
            .collect::<Vec<_>>()
            .join(", "),
    })?;
    progress.set_total(progress.get().0);
    let fitted = with(&report.params);
    let (v1, y1) = evaluate(&fitted).map_err(ServoFitError::Solve)?;
    Ok(ServoFitResult {
        values: fitted_values(params, &initial, &report),
        trade_offs: trade_offs(params, report.gain.as_ref()),
        design: fitted,
        overlaps_um,
        rms_speed_mm_s: speeds.map(|s| (rms(&v0, &s.speed_m_s, 1e3), rms(&v1, &s.speed_m_s, 1e3))),
        rms_rod_mm: response.map(|r| (rms(&y0, &r.rod_m, 1e3), rms(&y1, &r.rod_m, 1e3))),
        input_axis: speeds.map(|s| s.axis),
        speeds: speed_rows(speeds, &v0, &v1),
        response: response_rows(response, &y0, &y1),
        iterations: report.iterations,
        termination: report.termination,
    })
}

/// Each fitted parameter: its start, value, uncertainty, and whether it sits on a bound.
fn fitted_values(
    params: &[ServoFitParam],
    initial: &[f64],
    report: &LmReport,
) -> Vec<ServoFittedValue> {
    params
        .iter()
        .enumerate()
        .map(|(i, p)| ServoFittedValue {
            param: *p,
            initial: initial[i],
            value: report.params[i],
            std_error: report.std_errors[i],
            at_bound: report.at_bound[i],
        })
        .collect()
}

/// The fit's start: the design held to the metrology (with the overlaps it sets, µm),
/// with dynamics when the mass is fitted, body 2 keeping its supply when only body 1's
/// moves; validated.
fn fit_start(
    design: &Design,
    options: &ServoFitOptions,
) -> Result<(Design, Option<Vec<f64>>), ServoFitError> {
    let params = &options.params;
    let (start, overlaps_um) = match &options.metrology_um {
        Some(m) => {
            let (d, u) = hold_to_metrology(design, m)?;
            (d, Some(u))
        }
        None => (design.clone(), None),
    };
    let mut start = if params.contains(&ServoFitParam::Mass) {
        with_dynamics(&start)
    } else {
        start
    };
    // Body 1's supply is body 1's: on a tandem whose body 2 takes body 1's, body 2 keeps
    // its value as its own while body 1's moves.
    if start.tandem.is_some()
        && params.contains(&ServoFitParam::Supply)
        && !params.contains(&ServoFitParam::SupplyBody2)
    {
        let p2 = ServoFitParam::SupplyBody2.get(&start);
        ServoFitParam::SupplyBody2.set(&mut start, p2);
    }
    start.validate()?;
    Ok((start, overlaps_um))
}

/// The model's outputs for design `d`: the speeds at the speed rows (m/s) and the rod
/// at the response's times (m), each empty without its data.
fn model_outputs(
    d: &Design,
    speeds: Option<&ServoSpeeds>,
    response: Option<&MeasuredResponse>,
) -> Result<(Vec<f64>, Vec<f64>), ServoModelError> {
    let v = speeds
        .map(|s| model_speeds(d, s))
        .transpose()?
        .unwrap_or_default();
    let y = response
        .map(|r| model_response(d, r))
        .transpose()?
        .unwrap_or_default();
    Ok((v, y))
}

/// The largest magnitude of `v` (its unit), never zero.
fn full_scale(v: &[f64]) -> f64 {
    v.iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE)
}

/// The measured rod's span, max − min (m), never zero.
fn rod_span_m(r: &MeasuredResponse) -> f64 {
    let (lo, hi) = r
        .rod_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(*y), b.max(*y))
        });
    (hi - lo).max(f64::MIN_POSITIVE)
}

/// The mass (kg) of least cost on a log-spaced scan over its range, parameter `i` of
/// `p0` (the others held), `p0[i]` itself included; each run advances `progress`.
fn scanned_mass_kg(
    p0: &[f64],
    i: usize,
    residuals: &impl Fn(&[f64]) -> Option<Vec<f64>>,
    progress: &Progress,
) -> f64 {
    let range = ServoFitParam::Mass.range();
    let cost = |m: f64| {
        progress.advance();
        let mut p = p0.to_vec();
        p[i] = m;
        residuals(&p).map_or(f64::INFINITY, |r| r.iter().map(|x| x * x).sum())
    };
    let ratio = range.max / range.min;
    let scan =
        (0..=MASS_SCAN_POINTS).map(|k| range.min * ratio.powf(k as f64 / MASS_SCAN_POINTS as f64));
    scan.chain([p0[i]])
        .map(|m| (cost(m), m))
        .fold((f64::INFINITY, p0[i]), |a, b| if b.0 < a.0 { b } else { a })
        .1
}

/// The root-mean-square difference of `a` and `b`, times `scale`.
fn rms(a: &[f64], b: &[f64], scale: f64) -> f64 {
    (a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) * scale).powi(2))
        .sum::<f64>()
        / a.len().max(1) as f64)
        .sqrt()
}

/// The speed rows: measured, before and after the fit (`v0`, `v1` in m/s).
fn speed_rows(speeds: Option<&ServoSpeeds>, v0: &[f64], v1: &[f64]) -> Vec<SpeedResidual> {
    speeds.map_or_else(Vec::new, |s| {
        (0..s.len())
            .map(|k| SpeedResidual {
                input: s.input[k],
                load_n: s.load_at(k),
                bodies: s.bodies_at(k),
                measured_mm_s: s.speed_m_s[k] * 1e3,
                before_mm_s: v0[k] * 1e3,
                after_mm_s: v1[k] * 1e3,
            })
            .collect()
    })
}

/// The time response's rows: measured, before and after the fit (`y0`, `y1` in m).
fn response_rows(
    response: Option<&MeasuredResponse>,
    y0: &[f64],
    y1: &[f64],
) -> Vec<ResponseResidual> {
    response.map_or_else(Vec::new, |r| {
        (0..r.t_s.len())
            .map(|k| ResponseResidual {
                t_s: r.t_s[k],
                measured_mm: r.rod_m[k] * 1e3,
                before_mm: y0[k] * 1e3,
                after_mm: y1[k] * 1e3,
            })
            .collect()
    })
}

/// The pairs whose correlation `C_ij/√(C_ii·C_jj)`, `C = gain·gainᵀ ∝ (JᵀJ)⁻¹`, exceeds
/// [`TRADE_OFF_CORRELATION`]; without a gain (a singular problem) every pair is said
/// to trade, at correlation NaN.
fn trade_offs(params: &[ServoFitParam], gain: Option<&nalgebra::DMatrix<f64>>) -> Vec<TradeOff> {
    let mut out = Vec::new();
    let c = gain.map(|g| g * g.transpose());
    for i in 0..params.len() {
        for j in i + 1..params.len() {
            let rho = c
                .as_ref()
                .map_or(f64::NAN, |c| c[(i, j)] / (c[(i, i)] * c[(j, j)]).sqrt());
            if !rho.is_finite() || rho.abs() > TRADE_OFF_CORRELATION {
                out.push(TradeOff {
                    params: (params[i], params[j]),
                    correlation: rho,
                });
            }
        }
    }
    out
}

#[cfg(test)]
#[path = "servo_fit_tests.rs"]
mod tests;
