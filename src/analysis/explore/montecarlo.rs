//! Tolerance Monte Carlo: manufacturing and operating tolerances as distributions around
//! the nominal design, N samples spread over the cores (rayon), the spec sheet of each
//! sample, pass rates, histograms and which tolerance drives failures (Spearman rank
//! correlation). Reproducible: sample k draws from its own ChaCha stream seeded by
//! (seed, k), so the result does not depend on the number of threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rand::{RngExt as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::analysis::spec::Verdict;
use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::{AnalysisOptions, analyze};
use crate::design::Design;
use crate::numerics::spearman;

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

/// A tolerance on a design parameter (file key and unit).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// Design key, e.g. `edges.overlap_um[1]`; `fluid.temperature_c` moves the oil
    /// temperature (MIL-H-83282) around the design's.
    pub key: String,
    /// Deviation from nominal.
    pub dist: Dist,
}

/// Typical tolerances of the source study's valve (file units).
#[must_use]
pub fn default_tolerances() -> Vec<Tolerance> {
    let t = |key: &str, dist| Tolerance {
        key: key.to_string(),
        dist,
    };
    let mut v = Vec::new();
    for i in 0..4 {
        v.push(t(
            &format!("edges.overlap_um[{i}]"),
            Dist::TruncatedNormal {
                sd: 2.0,
                limit: 5.0,
            },
        ));
    }
    for i in 0..4 {
        v.push(t(
            &format!("edges.radius_um[{i}]"),
            Dist::Uniform { lo: 0.0, hi: 3.0 },
        ));
    }
    v.push(t(
        "edges.diametral_clearance_um",
        Dist::Uniform { lo: -1.0, hi: 1.0 },
    ));
    v.push(t(
        "flow.cq",
        Dist::TruncatedNormal {
            sd: 0.02,
            limit: 0.05,
        },
    ));
    v.push(t(
        "flow.lambda_t",
        Dist::Uniform {
            lo: -20.0,
            hi: 20.0,
        },
    ));
    v.push(t(
        "fluid.temperature_c",
        Dist::Uniform {
            lo: -10.0,
            hi: 10.0,
        },
    ));
    v.push(t(
        "restriction.diameter_mm",
        Dist::Uniform {
            lo: -0.01,
            hi: 0.01,
        },
    ));
    v
}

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
}

impl Default for McOptions {
    fn default() -> Self {
        Self {
            samples: 1000,
            seed: 1,
            tolerances: default_tolerances(),
            points: 201,
        }
    }
}

/// Outputs kept per sample (display units; NaN when the sample made no valid geometry).
pub const OUTPUTS: [&str; 5] = [
    "no-load speed ext [mm/s]",
    "no-load speed ret [mm/s]",
    "worst |Δv| [mm/s]",
    "dead stroke [mm]",
    "max leakage [L/min]",
];

/// One sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Deviations drawn, one per tolerance.
    pub deviations: Vec<f64>,
    /// Outputs, see [`OUTPUTS`].
    pub outputs: [f64; 5],
    /// Verdict per spec item (same order as the nominal sheet); `Fail` for an invalid sample.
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
    /// Spec item ids and texts, in sheet order.
    pub items: Vec<(String, String)>,
    /// Samples in index order.
    pub samples: Vec<Sample>,
    /// The tolerances used.
    pub tolerances: Vec<Tolerance>,
}

impl McResult {
    /// Pass rate (%) of each item over the samples where it was computed.
    #[must_use]
    pub fn pass_rates(&self) -> Vec<(String, Option<f64>)> {
        self.items
            .iter()
            .enumerate()
            .map(|(k, (id, _))| {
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
                (id.clone(), (n > 0).then(|| 100.0 * pass as f64 / n as f64))
            })
            .collect()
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

    /// Values of output `k` over the valid samples.
    #[must_use]
    pub fn output(&self, k: usize) -> Vec<f64> {
        self.samples
            .iter()
            .map(|s| s.outputs[k])
            .filter(|v| v.is_finite())
            .collect()
    }

    /// Spearman rank correlation of each tolerance with failing (1) / passing (0): the
    /// tolerances that drive failures most, strongest first.
    #[must_use]
    pub fn failure_drivers(&self) -> Vec<(String, f64)> {
        let fail: Vec<f64> = self
            .samples
            .iter()
            .map(|s| f64::from(u8::from(!s.passes())))
            .collect();
        let mut v: Vec<(String, f64)> = self
            .tolerances
            .iter()
            .enumerate()
            .filter(|(_, t)| !t.dist.is_zero())
            .map(|(i, t)| {
                let x: Vec<f64> = self.samples.iter().map(|s| s.deviations[i]).collect();
                (t.key.clone(), spearman(&x, &fail))
            })
            .collect();
        v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        v
    }
}

/// The design of a sample: nominal plus the deviations.
///
/// # Errors
/// A tolerance key that is not a design parameter.
pub fn sample_design(
    nominal: &Design,
    tolerances: &[Tolerance],
    deviations: &[f64],
) -> Result<Design, String> {
    let mut d = nominal.clone();
    let params: std::collections::HashMap<String, f64> =
        nominal.numeric_parameters().into_iter().collect();
    for (t, dev) in tolerances.iter().zip(deviations) {
        let base = if t.key == "fluid.temperature_c" {
            nominal.oil_temperature_c().unwrap_or(25.0)
        } else {
            *params.get(&t.key).ok_or_else(|| {
                format!("tolerance on '{}': not a numeric design parameter", t.key)
            })?
        };
        d.set_parameter(&t.key, base + dev)?;
    }
    Ok(d)
}

/// Runs the Monte Carlo. `progress` counts finished samples.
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
    sample_design(
        nominal,
        &options.tolerances,
        &vec![0.0; options.tolerances.len()],
    )?;
    let analysis_options = AnalysisOptions {
        points: options.points,
        load_points: 11,
        ..AnalysisOptions::default()
    };
    let nominal_servo = nominal.to_servo().map_err(|e| e.to_string())?;
    let nominal_analysis = analyze(
        &nominal_servo,
        nominal.oil_temperature_c(),
        Some(reference),
        &analysis_options,
    )
    .map_err(|e| e.to_string())?;
    let items: Vec<(String, String)> = nominal_analysis
        .spec
        .iter()
        .map(|s| (s.id.to_string(), s.item.clone()))
        .collect();
    let samples: Result<Vec<Sample>, String> = (0..options.samples)
        .into_par_iter()
        .map(|k| {
            if cancel.load(Ordering::Relaxed) {
                return Err("cancelled".to_string());
            }
            let mut rng = ChaCha8Rng::seed_from_u64(
                options.seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            );
            let deviations: Vec<f64> = options
                .tolerances
                .iter()
                .map(|t| t.dist.sample(&mut rng))
                .collect();
            let d = sample_design(nominal, &options.tolerances, &deviations)?;
            let sample = match d.to_servo() {
                Ok(servo) => match analyze(
                    &servo,
                    d.oil_temperature_c(),
                    Some(reference),
                    &analysis_options,
                ) {
                    Ok(a) => {
                        use crate::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min};
                        let f = &a.figures;
                        Sample {
                            deviations,
                            outputs: [
                                m_s_to_mm_s(f.no_load_speed_extension_m_s),
                                m_s_to_mm_s(f.no_load_speed_retraction_m_s),
                                a.mixability
                                    .as_ref()
                                    .map_or(f64::NAN, |m| m_s_to_mm_s(m.max_abs_dv_m_s)),
                                m_to_mm(f.dead_stroke_lever_m),
                                m3_s_to_l_min(f.max_leakage_m3_s),
                            ],
                            verdicts: a.spec.iter().map(|s| s.verdict).collect(),
                            invalid: None,
                        }
                    }
                    Err(e) => invalid(deviations, items.len(), e.to_string()),
                },
                Err(e) => invalid(deviations, items.len(), e.to_string()),
            };
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(sample)
        })
        .collect();
    Ok(McResult {
        items,
        samples: samples?,
        tolerances: options.tolerances.clone(),
    })
}

fn invalid(deviations: Vec<f64>, items: usize, why: String) -> Sample {
    Sample {
        deviations,
        outputs: [f64::NAN; 5],
        verdicts: vec![Verdict::Fail; items],
        invalid: Some(why),
    }
}
