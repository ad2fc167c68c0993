//! Tolerance Monte Carlo: manufacturing and operating tolerances as distributions around
//! the nominal design, N samples spread over the cores (rayon), the spec sheet of each
//! sample — every item, the closed-loop and redundancy ones included — pass rates,
//! histograms and which tolerance drives failures (Spearman rank correlation). Reproducible: sample k draws from its own ChaCha stream seeded by
//! (seed, k), so the result does not depend on the number of threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rand::{RngExt as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_with_model};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::redundancy::redundancy_figures;
use crate::analysis::spec::{SheetInputs, SpecItem, SpecLimits, Verdict};
use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{AnalysisOptions, analyze_design};
use crate::design::{Design, Param};
use crate::model::closed_loop::{ClosedLoop, ModelKind, QuasiStatic};
use crate::numerics::{Bins, spearman};

/// A distribution of the deviation from nominal.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Dist {
    /// Uniform on [lo, hi].
    Uniform {
        /// Lowest deviation.
        lo: f64,
        /// Highest deviation.
        hi: f64,
    },
    /// Normal, mean 0.
    Normal {
        /// Standard deviation.
        sd: f64,
    },
    /// Normal, mean 0, truncated to ±limit.
    TruncatedNormal {
        /// Standard deviation.
        sd: f64,
        /// Truncation at ±limit.
        limit: f64,
    },
}

impl Dist {
    fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
        let normal = |rng: &mut ChaCha8Rng| {
            // Box–Muller on two uniforms in (0, 1].
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        match *self {
            Self::Uniform { lo, hi } => {
                if hi > lo {
                    lo + (hi - lo) * rng.random::<f64>()
                } else {
                    lo
                }
            }
            Self::Normal { sd } => sd * normal(rng),
            Self::TruncatedNormal { sd, limit } => {
                for _ in 0..64 {
                    let v = sd * normal(rng);
                    if v.abs() <= limit {
                        return v;
                    }
                }
                0.0
            }
        }
    }

    /// True when it never deviates.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        match *self {
            Self::Uniform { lo, hi } => lo == 0.0 && hi == 0.0,
            Self::Normal { sd } | Self::TruncatedNormal { sd, .. } => sd == 0.0,
        }
    }
}

/// A tolerance on a design parameter (in its file unit).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// The parameter, e.g. `Param::Overlap(EdgeIndex::B)` (written as its file key);
    /// `Param::TemperatureC` moves the oil temperature (MIL-H-83282) around the design's.
    #[serde(rename = "key")]
    pub param: Param,
    /// Deviation from nominal.
    pub dist: Dist,
}

/// Typical tolerances of the source study's valve (file units).
#[must_use]
pub fn default_tolerances() -> Vec<Tolerance> {
    use crate::design::EdgeIndex;
    let t = |param: Param, dist| Tolerance { param, dist };
    let mut v = Vec::new();
    for e in EdgeIndex::ALL {
        v.push(t(
            Param::Overlap(e),
            Dist::TruncatedNormal {
                sd: 2.0,
                limit: 5.0,
            },
        ));
    }
    for e in EdgeIndex::ALL {
        v.push(t(Param::Radius(e), Dist::Uniform { lo: 0.0, hi: 3.0 }));
    }
    v.push(t(Param::ClearanceUm, Dist::Uniform { lo: -1.0, hi: 1.0 }));
    v.push(t(
        Param::Cq,
        Dist::TruncatedNormal {
            sd: 0.02,
            limit: 0.05,
        },
    ));
    v.push(t(
        Param::LambdaT,
        Dist::Uniform {
            lo: -20.0,
            hi: 20.0,
        },
    ));
    v.push(t(
        Param::TemperatureC,
        Dist::Uniform {
            lo: -10.0,
            hi: 10.0,
        },
    ));
    v.push(t(
        Param::DiameterMm,
        Dist::Uniform {
            lo: -0.01,
            hi: 0.01,
        },
    ));
    v
}

/// The closed loop of each sample (SPEC §9): the quasi-static model on the sample's own
/// speed gain (the static grid's, no second tabulation), the Bode sweep at the design's
/// frequencies where `template` has limits (the others cannot change the verdict), the
/// small-amplitude test.
#[derive(Clone, Debug, PartialEq)]
pub struct McClosedLoop {
    /// Frequencies, amplitude, settling and the small-amplitude test (the model is
    /// always the quasi-static one, whatever `options.model` says).
    pub options: ClosedLoopOptions,
    /// The template in force.
    pub template: Template,
}

/// The closed loop's speed table is the static grid's refined this many times (201
/// points → 801, the table of the workflow's quasi-static model).
const REFINE_FACTOR: usize = 4;
/// Where linear interpolation of the static grid could be off by more than this, the
/// refined table is solved (m/s): 0.01 mm/s.
const REFINE_TOLERANCE_M_S: f64 = 1e-5;

/// Options of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct McOptions {
    /// Samples.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// Tolerances.
    pub tolerances: Vec<Tolerance>,
    /// Grid points of each sample's curves.
    pub points: usize,
    /// The specification limits in force (the user's).
    pub limits: SpecLimits,
    /// The closed-loop items per sample; `None`: they stay "not computed".
    pub closed_loop: Option<McClosedLoop>,
    /// The redundancy items per sample (SPEC §13: desynchronisation, one circuit lost,
    /// seized consumption); `false`: not computed, the seized item is the closed formula.
    pub redundancy: bool,
    /// Where the main spool is seized for the seized-consumption cases (m); `None`:
    /// `+x_max`, as in the redundancy analysis.
    pub seized_at_m: Option<f64>,
    /// The run's first sample: a shard computes samples `first_sample ..` of the whole
    /// run, the same draws (`montecarlo --sample-range`).
    pub first_sample: usize,
}

impl Default for McOptions {
    fn default() -> Self {
        Self {
            samples: 1000,
            seed: 1,
            tolerances: default_tolerances(),
            points: 201,
            limits: SpecLimits::default(),
            closed_loop: Some(McClosedLoop {
                options: ClosedLoopOptions::default(),
                template: Template::provisional_default(),
            }),
            redundancy: true,
            seized_at_m: None,
            first_sample: 0,
        }
    }
}

/// One item of the sheet as the Monte Carlo shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct McItem {
    /// Stable identifier, e.g. `dead_stroke`.
    pub id: String,
    /// Item text as on the sheet.
    pub text: String,
    /// Unit of the values.
    pub unit: String,
    /// The limits as lines on its histogram: (lowest allowed, highest allowed) in `unit`;
    /// `None` where the item has no numeric bound (the Bode template: pass/fail only).
    pub bounds: Option<(Option<f64>, Option<f64>)>,
}

/// One sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Deviations drawn, one per tolerance.
    pub deviations: Vec<f64>,
    /// Value per spec item in its unit (same order as [`McResult::items`]); NaN when not
    /// computed or the sample made no valid geometry.
    pub values: Vec<f64>,
    /// Verdict per spec item (same order); `Fail` for an invalid sample.
    pub verdicts: Vec<Verdict>,
    /// The sample failed validation (a combination that makes no geometry), with why.
    pub invalid: Option<String>,
}

impl Sample {
    /// True when no computed item failed.
    #[must_use]
    pub fn passes(&self) -> bool {
        self.invalid.is_none() && self.verdicts.iter().all(|v| *v != Verdict::Fail)
    }
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct McResult {
    /// Spec items, in sheet order.
    pub items: Vec<McItem>,
    /// Samples in index order.
    pub samples: Vec<Sample>,
    /// The index of the first sample in the whole run (0 unless a shard).
    pub first_sample: usize,
    /// The tolerances used.
    pub tolerances: Vec<Tolerance>,
    /// The closed loop the samples ran (transferometer and template), when they did.
    pub closed_loop: Option<McClosedLoop>,
}

impl McResult {
    /// Pass rate (%) of each item over the samples where it was computed.
    #[must_use]
    pub fn pass_rates(&self) -> Vec<(String, Option<f64>)> {
        self.items
            .iter()
            .enumerate()
            .map(|(k, item)| {
                let (pass, n) = self.pass_count(k);
                (
                    item.id.clone(),
                    (n > 0).then(|| 100.0 * pass as f64 / n as f64),
                )
            })
            .collect()
    }

    /// (passing, computed) samples of item `k`.
    #[must_use]
    pub fn pass_count(&self, k: usize) -> (usize, usize) {
        let (mut pass, mut n) = (0usize, 0usize);
        for s in &self.samples {
            match s.verdicts.get(k) {
                Some(Verdict::Pass) => {
                    pass += 1;
                    n += 1;
                }
                Some(Verdict::Fail) => n += 1,
                _ => {}
            }
        }
        (pass, n)
    }

    /// Overall pass rate (%).
    #[must_use]
    pub fn overall_pass_rate(&self) -> f64 {
        if self.samples.is_empty() {
            return 0.0;
        }
        100.0 * self.samples.iter().filter(|s| s.passes()).count() as f64
            / self.samples.len() as f64
    }

    /// Values of item `k` over the samples where it was computed.
    #[must_use]
    pub fn values(&self, k: usize) -> Vec<f64> {
        self.samples
            .iter()
            .filter_map(|s| s.values.get(k).copied())
            .filter(|v| v.is_finite())
            .collect()
    }

    /// Histogram of item `k` over `bins` equal bins spanning its values, split by the
    /// samples' verdicts: (bin centres, passing counts, failing counts). Empty when no
    /// sample has a value.
    #[must_use]
    pub fn histogram_by_verdict(
        &self,
        k: usize,
        bins: usize,
    ) -> (Vec<f64>, Vec<usize>, Vec<usize>) {
        let Some(edges) = (bins > 0)
            .then(|| Bins::spanning(&self.values(k), bins))
            .flatten()
        else {
            return (Vec::new(), Vec::new(), Vec::new());
        };
        let (mut pass, mut fail) = (vec![0; bins], vec![0; bins]);
        for s in &self.samples {
            let (Some(&v), Some(&verdict)) = (s.values.get(k), s.verdicts.get(k)) else {
                continue;
            };
            if !v.is_finite() {
                continue;
            }
            let b = edges.index(v);
            match verdict {
                Verdict::Pass => pass[b] += 1,
                Verdict::Fail => fail[b] += 1,
                Verdict::NotComputed | Verdict::Info | Verdict::Declared | Verdict::Stated => {}
            }
        }
        (edges.centres(), pass, fail)
    }

    /// Spearman rank correlation of each tolerance with failing (1) / passing (0): the
    /// tolerances that drive failures most, strongest first.
    #[must_use]
    pub fn failure_drivers(&self) -> Vec<(Param, f64)> {
        let fail: Vec<f64> = self
            .samples
            .iter()
            .map(|s| f64::from(u8::from(!s.passes())))
            .collect();
        let mut v: Vec<(Param, f64)> = self
            .tolerances
            .iter()
            .enumerate()
            .filter(|(_, t)| !t.dist.is_zero())
            .map(|(i, t)| {
                let x: Vec<f64> = self.samples.iter().map(|s| s.deviations[i]).collect();
                (t.param, spearman(&x, &fail))
            })
            .collect();
        v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        v
    }
}

/// The design of a sample: nominal plus the deviations.
///
/// # Errors
/// A tolerance on a parameter the nominal design does not give (a large base of a slot
/// given by its area, a dynamic parameter of a design without `[dynamics]`).
pub fn sample_design(
    nominal: &Design,
    tolerances: &[Tolerance],
    deviations: &[f64],
) -> Result<Design, String> {
    let mut d = nominal.clone();
    for (t, dev) in tolerances.iter().zip(deviations) {
        let base = if t.param == Param::TemperatureC {
            nominal.oil_temperature_c().unwrap_or(25.0)
        } else {
            t.param.get(nominal).ok_or_else(|| {
                format!(
                    "tolerance on '{}': the design does not give this parameter",
                    t.param
                )
            })?
        };
        t.param.set(&mut d, base + dev);
    }
    Ok(d)
}

/// Why one sample's evaluation failed (the sample counts as invalid).
#[derive(Debug, thiserror::Error)]
enum SampleError {
    #[error(transparent)]
    Invalid(#[from] crate::design::ValidationErrors),
    #[error(transparent)]
    Statics(#[from] crate::analysis::AnalysisError),
    #[error(transparent)]
    Redundancy(#[from] crate::analysis::redundancy::RedundancyError),
    #[error(transparent)]
    ClosedLoop(#[from] crate::analysis::dynamics::bode::BodeError),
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
) -> Result<Vec<SpecItem>, String> {
    sheet(design, reference, options).map_err(|e| e.to_string())
}

fn sheet(
    design: &Design,
    reference: &SpeedReference,
    options: &McOptions,
) -> Result<Vec<SpecItem>, SampleError> {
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
) -> Result<Prepared, String> {
    sample_design(
        nominal,
        &options.tolerances,
        &vec![0.0; options.tolerances.len()],
    )?;
    options
        .limits
        .validate()
        .map_err(|e| format!("spec limits: {e}"))?;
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
) -> Result<Sample, String> {
    let d = sample_design(nominal, tolerances, &deviations)?;
    Ok(match sheet(&d, reference, options) {
        Ok(sheet) => Sample {
            deviations,
            values: sheet.iter().map(|s| s.value.unwrap_or(f64::NAN)).collect(),
            verdicts: sheet.iter().map(|s| s.verdict).collect(),
            invalid: None,
        },
        Err(e) => invalid(deviations, &prepared.nominal_sheet, e.to_string()),
    })
}

/// Runs the Monte Carlo: samples `options.first_sample ..` `+ options.samples` of the run
/// with `options.seed`. `progress` counts finished samples.
///
/// # Errors
/// A tolerance key that is not a design parameter, or cancellation.
pub fn monte_carlo(
    nominal: &Design,
    reference: &SpeedReference,
    options: &McOptions,
    cancel: &AtomicBool,
    progress: &AtomicUsize,
) -> Result<McResult, String> {
    let prepared = prepare(nominal, reference, options)?;
    let first = options.first_sample;
    let samples: Result<Vec<Sample>, String> = (first..first + options.samples)
        .into_par_iter()
        .map(|k| {
            if cancel.load(Ordering::Relaxed) {
                return Err("cancelled".to_string());
            }
            let deviations = draw_deviations(options.seed, k, &options.tolerances);
            let sample = evaluate_sample(
                nominal,
                reference,
                options,
                &prepared,
                &options.tolerances,
                deviations,
            )?;
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(sample)
        })
        .collect();
    Ok(McResult {
        items: prepared.items,
        samples: samples?,
        first_sample: first,
        tolerances: options.tolerances.clone(),
        closed_loop: options.closed_loop.clone(),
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
