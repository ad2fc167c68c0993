//! One sample of a Monte Carlo run: its design (the nominal plus its deviations, drawn
//! from the sample's own stream) and its whole specification sheet.

use rand::SeedableRng as _;
use rand_chacha::ChaCha8Rng;

use crate::analysis::dynamics::closed_loop::closed_loop_with_model;
use crate::analysis::redundancy::redundancy_figures;
use crate::analysis::spec::{SheetInputs, SpecItem, Verdict};
use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{AnalysisOptions, analyze_design};
use crate::design::{Design, Param};
use crate::model::closed_loop::{ClosedLoop, ModelKind, QuasiStatic};
use std::sync::atomic::AtomicBool;

use super::inputs::{McOptions, Tolerance};
use super::result::{McItem, Sample};

/// The closed loop's speed table is the static grid's refined this many times (201
/// points → 801, the table of the workflow's quasi-static model).
const REFINE_FACTOR: usize = 4;
/// Where linear interpolation of the static grid could be off by more than this, the
/// refined table is solved (m/s): 0.01 mm/s.
const REFINE_TOLERANCE_M_S: f64 = 1e-5;
/// The Monte Carlo's closed loop measures each Bode cycle at most this many steps
/// (the sheet's Bode takes 200): on the presets the gains move by ≤ 0.0024 dB and the
/// phases by ≤ 0.006°, at 55 % of the time — a departure said in the output and in
/// docs/model.md §10.7, bounded by `tests/montecarlo_full.rs`.
pub const MC_BODE_SAMPLES_PER_CYCLE: u32 = 100;
// Each frequency's measured cycle is also made periodic by a Newton step on the loop's
// cycle map (`RunOptions::newton_cycle`): one measured cycle where two or more were run
// until they agreed, the same Bode to the integrator's spread (`tests/closed_loop.rs`).

/// The design of a sample: nominal plus the deviations.
///
/// # Errors
/// A tolerance on a parameter the nominal design does not give (a large base of a slot
/// given by its area, a dynamic parameter of a design without `[dynamics]`).
pub fn sample_design(
    nominal: &Design,
    tolerances: &[Tolerance],
    deviations: &[f64],
) -> Result<Design, McError> {
    let mut d = nominal.clone();
    for (t, dev) in tolerances.iter().zip(deviations) {
        let base = if t.param == Param::TemperatureC {
            nominal.oil_temperature_c().unwrap_or(25.0)
        } else {
            t.param.get(nominal).ok_or(McError::NotInDesign(t.param))?
        };
        t.param.set(&mut d, base + dev);
    }
    Ok(d)
}

/// Why a Monte Carlo run (or one of its samples' designs) could not be made.
#[derive(Debug, thiserror::Error)]
pub enum McError {
    /// A tolerance on a parameter the nominal design does not give (a large base of a
    /// slot given by its area, a dynamic parameter of a design without `[dynamics]`).
    #[error("tolerance on '{0}': the design does not give this parameter")]
    NotInDesign(Param),
    /// The limits in force do not make sense.
    #[error("spec limits: {0}")]
    Limits(crate::analysis::spec::limits::SpecLimitsError),
    /// The nominal design's own sheet could not be evaluated.
    #[error(transparent)]
    Nominal(#[from] SheetError),
    /// Stopped before its end.
    #[error("cancelled")]
    Cancelled,
    /// The operating system refused the run's worker threads.
    #[error("cannot start the Monte Carlo's worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

/// Why one design's sheet could not be evaluated (a sample then counts as invalid).
#[derive(Debug, thiserror::Error)]
pub enum SheetError {
    /// A value or combination that makes no valve.
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    /// The static suite.
    #[error(transparent)]
    Statics(#[from] crate::analysis::AnalysisError),
    /// The redundancy figures.
    #[error(transparent)]
    Redundancy(#[from] crate::analysis::redundancy::RedundancyError),
    /// The closed loop.
    #[error(transparent)]
    ClosedLoop(#[from] crate::analysis::dynamics::bode::BodeError),
    /// The closed loop's speed-gain table.
    #[error("speed gain table: {0}")]
    Table(#[from] crate::model::bridge::BridgeError),
}

/// The whole specification sheet of one design as the Monte Carlo evaluates it: the
/// static suite on `options.points`, the redundancy figures and the quasi-static closed
/// loop on the static speed gain (see [`McClosedLoop`]).
///
/// # Errors
/// The first stage that fails for this design.
pub fn sample_sheet(
    design: &Design,
    reference: &SpeedReference,
    options: &McOptions,
) -> Result<Vec<SpecItem>, SheetError> {
    let servo = design.to_servo()?;
    let analysis_options = AnalysisOptions {
        points: options.points,
        load_points: 11,
        limits: options.limits.clone(),
    };
    let a = analyze_design(design, &servo, Some(reference), &analysis_options)?;
    let redundancy = if options.redundancy {
        Some(redundancy_figures(
            design,
            options.seized_at_m,
            crate::units::dan_to_n(options.limits.one_body_max_load_dan),
        )?)
    } else {
        None
    };
    let closed = match &options.closed_loop {
        Some(c) => {
            let model = ClosedLoop::QuasiStatic(
                QuasiStatic::refined(
                    &servo,
                    &a.curves.speed_m_s,
                    REFINE_FACTOR,
                    REFINE_TOLERANCE_M_S,
                )?
                .with_backlash(c.options.dynamics.lever_backlash_m),
            );
            let mut o = c.options.clone();
            o.freqs_hz.retain(|&f| c.template.limits_at(f).is_some());
            o.run.samples_per_cycle = o.run.samples_per_cycle.min(MC_BODE_SAMPLES_PER_CYCLE);
            o.run.newton_cycle = true;
            Some(closed_loop_with_model(
                &model,
                ModelKind::QuasiStatic,
                &o,
                &c.template,
                &AtomicBool::new(false),
                &|_, _| {},
            )?)
        }
        None => None,
    };
    let mut items = options.limits.check(
        &a.figures,
        &SheetInputs {
            mixability: a.mixability.as_ref(),
            oil_temperature_c: design.oil_temperature_c(),
            closed_loop: closed.as_ref(),
            redundancy: redundancy.as_ref(),
        },
    );
    // The rows no computation judges (INFO, DECLARED, STATED) are never counted.
    items.retain(|i| i.verdict.is_judged());
    Ok(items)
}

/// The deviations of sample `k` of a run with `seed`: sample k draws from its own ChaCha
/// stream seeded by (seed, k), one draw per tolerance in order, so a sample does not
/// depend on the number of threads nor on which samples a shard computes.
#[must_use]
pub fn draw_deviations(seed: u64, k: usize, tolerances: &[Tolerance]) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    tolerances.iter().map(|t| t.dist.sample(&mut rng)).collect()
}

/// The run's sheet items, from the nominal design's sheet.
///
/// # Errors
/// A tolerance key that is not a design parameter, limits that make no sense, or the
/// nominal design's evaluation failing.
pub fn prepare(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
) -> Result<Prepared, McError> {
    sample_design(
        nominal,
        &options.tolerances,
        &vec![0.0; options.tolerances.len()],
    )?;
    options.limits.validate().map_err(McError::Limits)?;
    let nominal_sheet = sample_sheet(nominal, reference, options)?;
    let items = nominal_sheet
        .iter()
        .map(|s| McItem {
            id: s.id.to_string(),
            // An item with readings names the one in force (SPEC §18).
            text: if s.reading_key.is_empty() {
                s.item.clone()
            } else {
                format!("{} [{}]", s.item, s.reading_key)
            },
            unit: s.unit.to_string(),
            bounds: options.limits.bounds(s.id),
        })
        .collect();
    Ok(Prepared {
        items,
        nominal_sheet,
    })
}

/// What every sample of a run shares: the sheet's items and the nominal's sheet.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// Spec items, in sheet order.
    pub items: Vec<McItem>,
    /// The nominal design's sheet.
    pub nominal_sheet: Vec<SpecItem>,
}

/// One sample with the given deviations (of `tolerances`): its sheet, or an invalid
/// sample when its design makes no valve.
///
/// # Errors
/// A tolerance on a parameter the nominal design does not give.
pub fn evaluate_sample(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
    prepared: &Prepared,
    tolerances: &[Tolerance],
    deviations: Vec<f64>,
) -> Result<Sample, McError> {
    let d = sample_design(nominal, tolerances, &deviations)?;
    Ok(match sample_sheet(&d, reference, options) {
        Ok(sheet) => Sample {
            deviations,
            values: sheet.iter().map(|s| s.value.unwrap_or(f64::NAN)).collect(),
            verdicts: sheet.iter().map(|s| s.verdict).collect(),
            invalid: None,
        },
        Err(e) => invalid(deviations, &prepared.nominal_sheet, e.to_string()),
    })
}

/// A sample whose design made no valve: every item the run computes fails, the items
/// it does not compute (those of the nominal sheet) stay not computed.
fn invalid(deviations: Vec<f64>, nominal_sheet: &[SpecItem], why: String) -> Sample {
    Sample {
        deviations,
        values: vec![f64::NAN; nominal_sheet.len()],
        verdicts: nominal_sheet
            .iter()
            .map(|s| match s.verdict {
                Verdict::NotComputed => Verdict::NotComputed,
                _ => Verdict::Fail,
            })
            .collect(),
        invalid: Some(why),
    }
}
