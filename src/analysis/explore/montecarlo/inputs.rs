//! What a Monte Carlo run is given: the tolerances as distributions around the nominal
//! design, the closed loop each sample runs, the options.

use rand::RngExt as _;
use rand_chacha::ChaCha8Rng;

use crate::analysis::dynamics::closed_loop::ClosedLoopOptions;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::spec::SpecLimits;
use crate::design::Param;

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
    pub(super) fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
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
