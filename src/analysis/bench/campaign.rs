//! The grinding campaign (SPEC §16): the asymptotic method of §10 as a production
//! process. Valves leave machining with their four overlaps drawn uniformly in
//! `u_0 ± t_u`; one metrology of each valve calibrates the method and gives its
//! individual overlaps. Each step is one pressure-gain test — the asymptotic estimate of
//! each pair's overlap sum (a + b, c + d) with an error of standard deviation `σ_e` — and
//! the grinding of [`grind_plan`]'s split of the estimated excess, less a safety margin
//! `m` on each flank. A valve is done when every overlap is within `u_target ± tol`; it
//! is scrap when one goes below `u_target − tol` (material cannot be added back). The
//! campaign's cost is in tests per valve and scrap, and the margin that minimises it.
//!
//! Assumptions (stated where the figures are shown): grinding removes exactly what is
//! planned; the estimation errors of the two pairs are independent and normal; the
//! acceptance is checked on the true overlaps (the final metrology); a valve still not
//! done after [`MAX_TESTS`] tests is scrapped.

use rand::RngExt as _;
use rand::SeedableRng as _;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, StandardNormal};
use rayon::prelude::*;

use super::asymptotic::grind_plan;

/// What the simulation assumes, printed and shown with it.
pub const ASSUMPTIONS: &str = "grinding removes exactly what is planned; each pair's estimate errs independently (normal, σ_e); one metrology per valve gives its individual overlaps; acceptance on the true overlaps; a valve not done after 30 tests is scrap; a scrapped valve costs scrap_cost_tests";

/// Tests after which a valve still not done is given up (scrapped).
pub const MAX_TESTS: u32 = 30;

/// The campaign's process, in µm (the file and command unit of overlaps).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CampaignOptions {
    /// Valves simulated.
    pub valves: usize,
    /// Machined overlap `u_0` of each flank a, b, c, d (µm).
    pub start_um: [f64; 4],
    /// Its half-width `t_u` (µm): each overlap uniform in `u_0 ± t_u`.
    pub start_tolerance_um: f64,
    /// Target overlap `u_target` of each flank (µm).
    pub target_um: [f64; 4],
    /// Acceptance half-width `tol` (µm): done when every overlap is within
    /// `u_target ± tol`.
    pub target_tolerance_um: f64,
    /// The method's own estimation error on each pair's sum, standard deviation (µm).
    pub estimate_sd_um: f64,
    /// The bench's part of each test's error (µm; 0: none): one test's ramp-width
    /// uncertainty from the bench's accuracy (`BenchAccuracy::width_sd_m`). The
    /// campaign's σ_e is `√(estimate_sd² + bench_sd²)` ([`CampaignOptions::sigma_e_um`]).
    pub bench_sd_um: f64,
    /// Safety margin `m` left on each flank at each grinding (µm).
    pub margin_um: f64,
    /// What a scrapped valve costs, in tests (the margin sweep's objective: tests per
    /// valve + this × scrap share). An assumption.
    pub scrap_cost_tests: f64,
    /// Seed of the draws.
    pub seed: u64,
    /// Where `estimate_sd_um` came from: typed, or the model's sensitivity (§18.1).
    pub estimate_sd_source: SigmaESource,
}

/// Where the method's σ_e of a campaign came from.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SigmaESource {
    /// Typed by the user (or the default, the study's 2 µm for sharp edges).
    #[default]
    Typed,
    /// The RMS of the asymptotic estimate's error over a tolerance file's radius and
    /// clearance distributions, from the model's sensitivity study
    /// (`analysis::bench::sensitivity`).
    Model {
        /// The design studied.
        design: String,
        /// The tolerances whose distributions were sampled.
        tolerances: String,
    },
}

impl SigmaESource {
    /// One phrase for the figures: `typed: 2 µm` or `from the model's sensitivity at the
    /// design's tolerances (…): 3.41 µm`; `estimate_sd_um` in µm.
    #[must_use]
    pub fn describe(&self, estimate_sd_um: f64) -> String {
        match self {
            Self::Typed => format!("typed: {estimate_sd_um} µm"),
            Self::Model { design, tolerances } => format!(
                "from the model's sensitivity at the design's tolerances ({design}, {tolerances}): {estimate_sd_um:.2} µm"
            ),
        }
    }
}

impl Default for CampaignOptions {
    /// SPEC §16's process: 100 ± 20 µm machined, 20 ± 5 µm target, σ_e 2 µm (the study's
    /// figure for sharp edges), m 5 µm; 1000 valves; a scrapped valve costs 10 tests.
    fn default() -> Self {
        Self {
            valves: 1000,
            start_um: [100.0; 4],
            start_tolerance_um: 20.0,
            target_um: [20.0; 4],
            target_tolerance_um: 5.0,
            estimate_sd_um: 2.0,
            bench_sd_um: 0.0,
            margin_um: 5.0,
            scrap_cost_tests: 10.0,
            seed: 1,
            estimate_sd_source: SigmaESource::Typed,
        }
    }
}

impl CampaignOptions {
    /// The σ_e in force (µm): the method's own error with the bench's part.
    #[must_use]
    pub fn sigma_e_um(&self) -> f64 {
        self.estimate_sd_um.hypot(self.bench_sd_um)
    }
}

/// A campaign's figures at one margin.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CampaignFigures {
    /// The margin `m` (µm).
    pub margin_um: f64,
    /// Mean pressure-gain tests per valve.
    pub tests_per_valve_mean: f64,
    /// 95th percentile of the tests per valve.
    pub tests_per_valve_p95: f64,
    /// Share of valves scrapped (%).
    pub scrap_pct: f64,
    /// Tests per valve + scrap cost × scrap share (tests).
    pub cost_tests: f64,
}

/// The campaign at the options' margin, and swept over margins.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Campaign {
    /// What was simulated.
    pub options: CampaignOptions,
    /// At `options.margin_um`.
    pub at_margin: CampaignFigures,
    /// At each margin of [`margin_sweep_um`], the same valves and draws.
    pub sweep: Vec<CampaignFigures>,
    /// The swept margin of least cost.
    pub best: CampaignFigures,
}

/// A parameter out of its range, named.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {requirement}")]
pub struct CampaignError {
    /// The option.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

impl CampaignOptions {
    /// Checks every field against its range.
    ///
    /// # Errors
    /// [`CampaignError`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), CampaignError> {
        let check = |field, value: f64, ok: bool, requirement| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(CampaignError {
                    field,
                    value,
                    requirement,
                })
            }
        };
        #[allow(clippy::cast_precision_loss)]
        let valves = self.valves as f64;
        check(
            "valves",
            valves,
            (1..=1_000_000).contains(&self.valves),
            "must be in 1…1 000 000",
        )?;
        for &u in &self.start_um {
            check(
                "start_um",
                u,
                (0.0..=500.0).contains(&u),
                "must be in 0…500 µm",
            )?;
        }
        let t = self.start_tolerance_um;
        check(
            "start_tolerance_um",
            t,
            (0.0..=100.0).contains(&t),
            "must be in 0…100 µm",
        )?;
        for &u in &self.target_um {
            check(
                "target_um",
                u,
                (0.0..=200.0).contains(&u),
                "must be in 0…200 µm",
            )?;
        }
        let t = self.target_tolerance_um;
        check(
            "target_tolerance_um",
            t,
            t > 0.0 && t <= 50.0,
            "must be in (0, 50] µm",
        )?;
        let s = self.estimate_sd_um;
        check(
            "estimate_sd_um",
            s,
            (0.0..=20.0).contains(&s),
            "must be in 0…20 µm",
        )?;
        let b = self.bench_sd_um;
        check(
            "bench_sd_um",
            b,
            (0.0..=50.0).contains(&b),
            "must be in 0…50 µm (the bench's accuracy)",
        )?;
        let m = self.margin_um;
        check(
            "margin_um",
            m,
            (0.0..=50.0).contains(&m),
            "must be in 0…50 µm",
        )?;
        let c = self.scrap_cost_tests;
        check(
            "scrap_cost_tests",
            c,
            (0.0..=1000.0).contains(&c),
            "must be in 0…1000 tests",
        )
    }
}

/// The margins swept (µm): 0 to the acceptance half-width `tol` in tenths of it (above
/// `tol` a grinding leaves the flank at `target + m − error`, above the band unless the
/// method overestimated by more than `m − tol`: only luck finishes a valve).
#[must_use]
pub fn margin_sweep_um(target_tolerance_um: f64) -> Vec<f64> {
    (0..=10)
        .map(|k| f64::from(k) * target_tolerance_um / 10.0)
        .collect()
}

/// Valve `k`'s own random stream: its machined overlaps, then a standard normal per test
/// and pair, drawn as the valve needs them. The same stream at every margin (common
/// random numbers) without storing it: a million valves draw no more memory than one.
fn valve_rng(o: &CampaignOptions, k: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    rng.set_stream(k as u64);
    rng
}

/// How valve `k` ends at `margin_um`: its tests and whether it is scrap.
fn one_valve(o: &CampaignOptions, margin_um: f64, k: usize) -> (u32, bool) {
    let mut rng = valve_rng(o, k);
    let mut overlap: [f64; 4] = std::array::from_fn(|i| {
        o.start_um[i] + o.start_tolerance_um * (2.0 * rng.random::<f64>() - 1.0)
    });
    let (lo, hi) = (-o.target_tolerance_um, o.target_tolerance_um);
    let within = |u: &[f64; 4]| (0..4).all(|i| (lo..=hi).contains(&(u[i] - o.target_um[i])));
    for tests in 1..=MAX_TESTS {
        let e: [f64; 2] = [
            StandardNormal.sample(&mut rng),
            StandardNormal.sample(&mut rng),
        ];
        let estimate = (
            overlap[0] + overlap[1] + o.sigma_e_um() * e[0],
            overlap[2] + overlap[3] + o.sigma_e_um() * e[1],
        );
        // The individual overlaps are the metrology's less what was ground since: known.
        let plan = grind_plan(estimate, o.target_um, Some(overlap));
        for i in 0..4 {
            overlap[i] -= (plan[i] - margin_um).max(0.0);
        }
        if (0..4).any(|i| overlap[i] - o.target_um[i] < lo) {
            return (tests, true);
        }
        if within(&overlap) {
            return (tests, false);
        }
    }
    (MAX_TESTS, true)
}

fn figures(o: &CampaignOptions, margin_um: f64) -> CampaignFigures {
    let mut tests: Vec<u32> = Vec::with_capacity(o.valves);
    let mut scrapped = 0usize;
    for k in 0..o.valves {
        let (t, scrap) = one_valve(o, margin_um, k);
        tests.push(t);
        scrapped += usize::from(scrap);
    }
    tests.sort_unstable();
    #[allow(clippy::cast_precision_loss)]
    let n = o.valves as f64;
    let mean = tests.iter().map(|&t| f64::from(t)).sum::<f64>() / n;
    // The 95th percentile: the smallest count at least 95 % of the valves need no more of.
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )]
    let rank = ((0.95 * n).ceil() as usize).clamp(1, o.valves) - 1;
    #[allow(clippy::cast_precision_loss)]
    let scrap_pct = 100.0 * scrapped as f64 / n;
    CampaignFigures {
        margin_um,
        tests_per_valve_mean: mean,
        tests_per_valve_p95: f64::from(tests[rank]),
        scrap_pct,
        cost_tests: mean + o.scrap_cost_tests * scrap_pct / 100.0,
    }
}

/// Simulates the campaign (SPEC §16) at the options' margin and over
/// [`margin_sweep_um`], the same valves and estimation errors at every margin (common
/// random numbers: the sweep's differences are the margin's, not the draws').
///
/// # Errors
/// [`CampaignError`] for an option out of its range.
pub fn grinding_campaign(options: &CampaignOptions) -> Result<Campaign, CampaignError> {
    options.validate()?;
    let at_margin = figures(options, options.margin_um);
    // The margins over the cores.
    let sweep: Vec<CampaignFigures> = margin_sweep_um(options.target_tolerance_um)
        .into_par_iter()
        .map(|m| figures(options, m))
        .collect();
    let best = *sweep
        .iter()
        .min_by(|a, b| a.cost_tests.total_cmp(&b.cost_tests))
        .unwrap_or(&at_margin);
    Ok(Campaign {
        options: options.clone(),
        at_margin,
        sweep,
        best,
    })
}
