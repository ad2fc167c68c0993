//! `grinding-campaign`: the grinding campaign of SPEC §16, simulated.

use clap::Args;

use super::failure::{Failure, input};
use super::formats::ReportFormat;
use crate::analysis::bench::campaign::{ASSUMPTIONS, Campaign, CampaignOptions, grinding_campaign};

/// Arguments of `grinding-campaign`.
#[derive(Args, Clone, Copy)]
pub struct GrindingCampaignArgs {
    /// Valves simulated (1…1 000 000).
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub valves: usize,
    /// Safety margin left on each flank at each grinding (µm).
    #[arg(long, value_name = "UM", default_value_t = 5.0)]
    pub margin_um: f64,
    /// The asymptotic method's estimation error on each pair's overlap sum, standard
    /// deviation σ_e (µm; 2 µm is the study's figure for sharp edges).
    #[arg(long, value_name = "UM", default_value_t = 2.0)]
    pub estimate_sd_um: f64,
    /// Machined overlap of each flank, u_0 (µm).
    #[arg(long, value_name = "UM", default_value_t = 100.0)]
    pub start_um: f64,
    /// Half-width of the machined overlaps, t_u (µm): uniform in u_0 ± t_u.
    #[arg(long, value_name = "UM", default_value_t = 20.0)]
    pub start_tol_um: f64,
    /// Target overlap of each flank, u_target (µm).
    #[arg(long, value_name = "UM", default_value_t = 20.0)]
    pub target_um: f64,
    /// Acceptance half-width, tol (µm): done when every overlap is within u_target ± tol.
    #[arg(long, value_name = "UM", default_value_t = 5.0)]
    pub target_tol_um: f64,
    /// What a scrapped valve costs, in tests (an assumption; the margin sweep minimises
    /// tests per valve + this × scrap share).
    #[arg(long, value_name = "TESTS", default_value_t = 10.0)]
    pub scrap_cost_tests: f64,
    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// See the flattened arguments (the bench's part of σ_e).
    #[command(flatten)]
    pub accuracy: super::shared_args::BenchAccuracyArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: ReportFormat,
}

/// Runs the campaign and prints it.
///
/// # Errors
/// An option out of its range (exit code 2), named with its value and range.
pub fn grinding_campaign_command(a: GrindingCampaignArgs) -> Result<String, Failure> {
    let accuracy = a.accuracy.accuracy().map_err(input)?;
    // The bench's part at the target ramp width (two flanks), on the default design's
    // supply and return.
    let servo = crate::design::presets::default_design()
        .to_servo()
        .map_err(|e| super::failure::internal(anyhow::anyhow!(e)))?;
    let options = CampaignOptions {
        bench_sd_um: accuracy.campaign_bench_sd_um(
            2.0 * a.target_um,
            servo.supply_pa,
            servo.return_pa,
        ),
        valves: a.valves,
        start_um: [a.start_um; 4],
        start_tolerance_um: a.start_tol_um,
        target_um: [a.target_um; 4],
        target_tolerance_um: a.target_tol_um,
        estimate_sd_um: a.estimate_sd_um,
        margin_um: a.margin_um,
        scrap_cost_tests: a.scrap_cost_tests,
        seed: a.seed,
    };
    let c = grinding_campaign(&options).map_err(|e| {
        let flag = match e.field {
            "start_tolerance_um" => "start-tol-um".to_string(),
            "target_tolerance_um" => "target-tol-um".to_string(),
            f => f.replace('_', "-"),
        };
        input(anyhow::anyhow!("--{flag} = {}: {}", e.value, e.requirement))
    })?;
    Ok(match a.format {
        ReportFormat::Text => text(&c),
        ReportFormat::Json => format!("{}\n", json(&c)),
    })
}

/// The JSON: the figures at the margin given at the top level, the options, the sweep
/// and the best margin.
#[must_use]
pub fn json(c: &Campaign) -> serde_json::Value {
    serde_json::json!({
        "margin_um": c.at_margin.margin_um,
        "tests_per_valve_mean": c.at_margin.tests_per_valve_mean,
        "tests_per_valve_p95": c.at_margin.tests_per_valve_p95,
        "scrap_pct": c.at_margin.scrap_pct,
        "cost_tests": c.at_margin.cost_tests,
        "best_margin_um": c.best.margin_um,
        "best": c.best,
        "sweep": c.sweep,
        "options": c.options,
        "sigma_e_um": c.options.sigma_e_um(),
        "assumptions": ASSUMPTIONS,
        "bench_accuracy_assumption": crate::analysis::bench::accuracy::ASSUMPTION,
    })
}

fn text(c: &Campaign) -> String {
    use std::fmt::Write as _;
    let o = &c.options;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Grinding campaign (SPEC §16): {} valves, machined {} ± {} µm, target {} ± {} µm, σ_e {:.2} µm (the method's {} µm with the bench's {:.2} µm)",
        o.valves,
        o.start_um[0],
        o.start_tolerance_um,
        o.target_um[0],
        o.target_tolerance_um,
        o.sigma_e_um(),
        o.estimate_sd_um,
        o.bench_sd_um
    );
    let f = &c.at_margin;
    let _ = writeln!(
        s,
        "  margin {:.1} µm: {:.2} tests per valve (95 % need at most {}), scrap {:.1} %, cost {:.2} tests per valve",
        f.margin_um, f.tests_per_valve_mean, f.tests_per_valve_p95, f.scrap_pct, f.cost_tests
    );
    let _ = writeln!(
        s,
        "  best margin {:.1} µm: {:.2} tests per valve, scrap {:.1} %, cost {:.2} (a scrap costs {} tests)",
        c.best.margin_um,
        c.best.tests_per_valve_mean,
        c.best.scrap_pct,
        c.best.cost_tests,
        o.scrap_cost_tests
    );
    let _ = writeln!(
        s,
        "  margin_um  tests_mean  tests_p95  scrap_pct  cost_tests"
    );
    for p in &c.sweep {
        let _ = writeln!(
            s,
            "  {:>9.2}  {:>10.3}  {:>9}  {:>9.2}  {:>10.3}",
            p.margin_um, p.tests_per_valve_mean, p.tests_per_valve_p95, p.scrap_pct, p.cost_tests
        );
    }
    let _ = writeln!(s, "  assumptions: {ASSUMPTIONS}");
    s
}
