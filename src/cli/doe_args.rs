//! The arguments of `doe` (its own file: the DOE has the most flags).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::formats::ReportFormat;
use super::shared_args::{DesignArgs, SpecArgs};

/// Arguments of `doe`.
#[derive(Args)]
pub struct DoeArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// A factor and its levels, e.g. slot.small_base_mm=0.6,0.8,1.0 (repeat for more).
    #[arg(long = "factor", value_name = "KEY=L1,L2,…")]
    pub factors: Vec<String>,
    /// Plan.
    #[arg(long, value_enum, default_value_t = PlanArg::Full)]
    pub plan: PlanArg,
    /// Responses (speed_ext_mm_s, speed_ret_mm_s, dead_stroke_mm, worst_dv_mm_s,
    /// max_leakage_l_min, seized_l_min, pct_pilot, pressure_gain_pct_per_pct).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "speed_ext_mm_s,speed_ret_mm_s,worst_dv_mm_s,dead_stroke_mm"
    )]
    /// See the flattened arguments.
    pub responses: Vec<String>,
    /// A desirability goal per response: KEY=min:T,U | max:L,T | target:L,T,U |
    /// range:L,U, optionally @IMPORTANCE (repeat). Without goals: each response's default
    /// goal from the spec limits (the no-load speeds on target in the band, |Δv|, dead
    /// stroke, leakage and seized consumption minimised under their limits, %pilot and
    /// the pressure-gain slope maximised), as the window starts.
    #[arg(long = "goal", value_name = "KEY=KIND:…")]
    pub goals: Vec<String>,
    /// Results of real tests instead of virtual ones: a CSV whose design-key columns are
    /// the factors and whose other columns are the responses (typed or exported).
    #[arg(long, value_name = "FILE.csv")]
    pub results_csv: Option<PathBuf>,
    /// Write the runs and responses as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// See the flattened arguments: the limits of the virtual tests' sheet, whose
    /// dead-stroke reading `dead_stroke_mm` follows (SPEC §18).
    #[command(flatten)]
    pub spec: SpecArgs,
    /// A factor whose levels are the only candidates of the optimum (σ, the slot count),
    /// by its key (repeat for more).
    #[arg(long = "discrete", value_name = "KEY")]
    pub discrete: Vec<String>,
    /// The flat interval: for each continuous factor, the others at the optimum, where
    /// D ≥ (1 − share)·D* (%).
    #[arg(long, value_name = "PCT", default_value_t = 1.5)]
    pub flat_share_pct: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// The DOE plan.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum PlanArg {
    Full,
    Half,
    Ccd,
}
