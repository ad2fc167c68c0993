//! `grinding-campaign`: the grinding campaign of SPEC §16, simulated; and `asymptotic
//! --sensitivity`, the method's error against the edge radius and the clearance (SPEC
//! §18.1) whose σ_e the campaign can take.

use std::path::{Path, PathBuf};

use clap::Args;

use super::failure::{Failure, input};
use super::formats::ReportFormat;
use crate::analysis::bench::campaign::{
    ASSUMPTIONS, Campaign, CampaignOptions, SigmaESource, grinding_campaign,
};
use crate::analysis::bench::sensitivity::{
    CURVE_POINTS, RADII_UM, Sensitivity, grinding_sensitivity,
};
use crate::design::Design;

/// Arguments of `grinding-campaign`.
#[derive(Args)]
pub struct GrindingCampaignArgs {
    /// See the flattened arguments (the design: its supply and return for the bench's
    /// part of σ_e, and the design studied with `--sigma-e-from-model`).
    #[command(flatten)]
    pub design: super::shared_args::DesignArgs,
    /// The method's σ_e from the model (SPEC §18.1): the RMS of the asymptotic estimate's
    /// error over the tolerances' radius and clearance distributions, the offsets
    /// calibrated at the design's radius and clearance (as `asymptotic --sensitivity`).
    #[arg(long, conflicts_with = "estimate_sd_um")]
    pub sigma_e_from_model: bool,
    /// With `--sigma-e-from-model`: the tolerance file whose radius and clearance
    /// distributions are sampled; default: the shipped tolerances.
    #[arg(long, value_name = "FILE", requires = "sigma_e_from_model")]
    pub tolerances: Option<PathBuf>,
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
    // The bench's part at the target ramp width (two flanks), on the design's supply and
    // return.
    let design = super::shared_args::load_design(&a.design)?;
    let servo = design.to_servo()?;
    let tolerance_file = a.tolerances;
    let (estimate_sd_um, estimate_sd_source) = if a.sigma_e_from_model {
        let (s, tolerances) = model_sensitivity(&design, tolerance_file.as_deref())?;
        (
            s.sigma_e.sigma_e_um,
            SigmaESource::Model {
                design: design.name.clone(),
                tolerances,
            },
        )
    } else {
        (a.estimate_sd_um, SigmaESource::Typed)
    };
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
        estimate_sd_um,
        estimate_sd_source,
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
        "estimate_sd_from": c.options.estimate_sd_source.describe(c.options.estimate_sd_um),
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
        "Grinding campaign (SPEC §16): {} valves, machined {} ± {} µm, target {} ± {} µm, σ_e {:.2} µm (the method's {:.2} µm with the bench's {:.2} µm)",
        o.valves,
        o.start_um[0],
        o.start_tolerance_um,
        o.target_um[0],
        o.target_tolerance_um,
        o.sigma_e_um(),
        o.estimate_sd_um,
        o.bench_sd_um
    );
    let _ = writeln!(
        s,
        "  the method's σ_e {}",
        o.estimate_sd_source.describe(o.estimate_sd_um)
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

/// The sensitivity study of `design` over the tolerances of `path` (or the shipped ones),
/// and the tolerances' label.
///
/// # Errors
/// An unreadable or invalid tolerance file, named with `--tolerances` (exit code 2); a
/// point whose model or fit failed (exit code 1).
pub fn model_sensitivity(
    design: &Design,
    path: Option<&Path>,
) -> Result<(Sensitivity, String), Failure> {
    let (set, label) = match path {
        Some(p) => (
            crate::io::tolerances::load_file(p)
                .map_err(|e| input(anyhow::anyhow!("--tolerances {}: {e}", p.display())))?,
            crate::io::file_label(p),
        ),
        None => (
            crate::analysis::explore::tolerances::ToleranceSet::default(),
            "the shipped tolerances".to_string(),
        ),
    };
    design.validate()?;
    let s = grinding_sensitivity(
        design,
        &set.tolerances(),
        &crate::analysis::Progress::default(),
    )
    .map_err(|e| super::failure::internal(anyhow::anyhow!(e)))?;
    Ok((s, label))
}

/// `asymptotic --sensitivity`: the table of the error against r and the clearance, and
/// σ_e with where it came from.
///
/// # Errors
/// As [`model_sensitivity`].
pub fn sensitivity_command(
    design: &Design,
    tolerances: Option<&Path>,
    format: ReportFormat,
) -> Result<String, Failure> {
    let (s, label) = model_sensitivity(design, tolerances)?;
    Ok(match format {
        ReportFormat::Text => sensitivity_text(&design.name, &s, &label),
        ReportFormat::Json => format!("{}\n", sensitivity_json(&design.name, &s, &label)),
    })
}

/// What the study computes, printed with it.
pub const SENSITIVITY_METHOD: &str = "error = the asymptotic estimate of each pair's apparent overlap sum − the true sum (u + 2r, E10), from the model's pressure gain; the offsets calibrated once at the design's radii and clearance; every edge at the table's r";

/// The sensitivity's JSON: the calibration, the table and σ_e with its tolerances.
#[must_use]
pub fn sensitivity_json(design: &str, s: &Sensitivity, tolerances: &str) -> serde_json::Value {
    serde_json::json!({
        "design": design,
        "method": SENSITIVITY_METHOD,
        "curve_points": CURVE_POINTS,
        "radii_um": RADII_UM,
        "clearances_um": s.clearances_um,
        "calibration_radius_um": s.calibration_radius_um,
        "calibration_clearance_um": s.calibration_clearance_um,
        "offsets_um": s.offsets_um,
        "points": s.points,
        "sigma_e_um": s.sigma_e.sigma_e_um,
        "sigma_e": s.sigma_e,
        "tolerances": tolerances,
        "sigma_e_from": format!(
            "the RMS of the error over {} Latin-hypercube draws of the radius and clearance distributions of {tolerances}",
            s.sigma_e.draws
        ),
    })
}

fn sensitivity_text(design: &str, s: &Sensitivity, tolerances: &str) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let r = s.calibration_radius_um;
    let _ = writeln!(
        out,
        "Grinding method's sensitivity (SPEC §18.1, the study's Figs 43–44): {design}, offsets calibrated at r = {}/{}/{}/{} µm, clearance {} µm (a+b {:.2} µm, c+d {:.2} µm)",
        r[0], r[1], r[2], r[3], s.calibration_clearance_um, s.offsets_um[0], s.offsets_um[1]
    );
    let _ = writeln!(out, "  {SENSITIVITY_METHOD}");
    let _ = writeln!(
        out,
        "  clearance_um  radius_um  error_ab_um  error_cd_um  quality_pct"
    );
    for p in &s.points {
        let _ = writeln!(
            out,
            "  {:>12.2}  {:>9.1}  {:>11.2}  {:>11.2}  {:>11.2}",
            p.clearance_um, p.radius_um, p.error_um[0], p.error_um[1], p.quality_pct
        );
    }
    let g = &s.sigma_e;
    let _ = writeln!(
        out,
        "  σ_e {:.2} µm from the model's sensitivity at the design's tolerances: the RMS over {} Latin-hypercube draws of the radius and clearance distributions of {tolerances} (a+b RMS {:.2}, mean {:.2} µm; c+d RMS {:.2}, mean {:.2} µm)",
        g.sigma_e_um,
        g.draws,
        g.pair_rms_um[0],
        g.pair_mean_um[0],
        g.pair_rms_um[1],
        g.pair_mean_um[1]
    );
    out
}
