//! `sweep-base`: the base study of SPEC §18.1 (the study's choice of the small base), the
//! one workflow with its base study asked for.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, ValueEnum};

use super::failure::{Failure, input, internal};
use super::inputs::load_template;
use super::shared_args::{
    DesignArgs, ModelArg, ReferenceArgs, SpecArgs, load_design, load_reference,
};
use crate::analysis::base_study::{BaseRule, BaseStudyOptions};
use crate::analysis::spec::SmallAmplitudeReading;
use crate::analysis::statics::sweep::SweepSpec;
use crate::export::base_study::{BaseStudyContext, BaseStudyReport};

/// The rule that picks the base.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum RuleArg {
    Mixability,
    Control,
}

/// Output format of `sweep-base`.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum BaseFormat {
    Text,
    Json,
    Csv,
}

/// Arguments of `sweep-base`.
#[derive(Args)]
pub struct SweepBaseArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// First small base a (mm).
    #[arg(long, value_name = "MM", allow_negative_numbers = true, default_value_t = SweepSpec::default().from_mm)]
    pub from: f64,
    /// Last small base a (mm).
    #[arg(long, value_name = "MM", allow_negative_numbers = true, default_value_t = SweepSpec::default().to_mm)]
    pub to: f64,
    /// Number of bases (2…101).
    #[arg(long, value_name = "N", default_value_t = SweepSpec::default().steps)]
    pub steps: usize,
    /// The rule of `picked`: mixability (smallest worst |Δv|) or control (fastest at 10 %
    /// opening within the band less the margin and the templates, then most linear).
    #[arg(long, value_enum, default_value_t = RuleArg::Control)]
    pub rule: RuleArg,
    /// The control rule's margin under the mixability limit (mm/s, 0…limit).
    #[arg(long, value_name = "MM_S", allow_negative_numbers = true, default_value_t = BaseStudyOptions::default().dv_margin_mm_s)]
    pub dv_margin_mm_s: f64,
    /// The closed-loop model of the Bode columns.
    #[arg(long, value_enum, default_value_t = ModelArg::QuasiStatic)]
    pub bode_model: ModelArg,
    /// Bode template (TOML or CSV); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BaseFormat::Text)]
    pub format: BaseFormat,
}

/// The sweep of `--from --to --steps`, checked.
fn sweep_spec(args: &SweepBaseArgs) -> Result<SweepSpec, Failure> {
    let range = 0.05..=5.0;
    for (flag, v) in [("--from", args.from), ("--to", args.to)] {
        if !v.is_finite() || !range.contains(&v) {
            return Err(input(anyhow!(
                "{flag} = {v} mm: the small base must be within 0.05…5 mm"
            )));
        }
    }
    if args.to <= args.from {
        return Err(input(anyhow!(
            "--to = {} mm must be larger than --from = {} mm",
            args.to,
            args.from
        )));
    }
    if !(2..=101).contains(&args.steps) {
        return Err(input(anyhow!("--steps = {}: give 2…101 bases", args.steps)));
    }
    Ok(SweepSpec {
        from_mm: args.from,
        to_mm: args.to,
        steps: args.steps,
        ..SweepSpec::default()
    })
}

/// `valve-designer sweep-base`: every base through the one workflow's stages, the rule's
/// pick and why.
///
/// # Errors
/// A flag out of range or an unreadable input (exit code 2), a failed solve (1).
#[allow(clippy::needless_pass_by_value)] // the commands take their arguments by value
pub fn sweep_base(args: SweepBaseArgs) -> Result<String, Failure> {
    let sweep = sweep_spec(&args)?;
    let design = load_design(&args.design)?;
    let reference = load_reference(&args.reference)?;
    let template = load_template(args.template.as_deref())?;
    let limits = args.spec.limits()?;
    let limit = limits.mixability_max_mm_s;
    if !args.dv_margin_mm_s.is_finite() || !(0.0..=limit).contains(&args.dv_margin_mm_s) {
        return Err(input(anyhow!(
            "--dv-margin-mm-s = {}: the margin must be within 0…{limit} mm/s (the mixability limit)",
            args.dv_margin_mm_s
        )));
    }
    let bode_model = args.bode_model.kind();
    // The base study computes each base's closed loop; the design's own is not needed.
    let mut options = super::workflow::workflow_options(&design, &limits, false);
    options.base_study = Some(BaseStudyOptions {
        sweep,
        rule: match args.rule {
            RuleArg::Mixability => BaseRule::Mixability,
            RuleArg::Control => BaseRule::Control,
        },
        dv_margin_mm_s: args.dv_margin_mm_s,
        bode_model,
    });
    let evaluation = super::workflow::evaluate(&design, &reference, &template, &options)?;
    let study = evaluation
        .base_study
        .ok_or_else(|| internal(anyhow!("internal error: the base study was not computed")))?;
    let report = BaseStudyReport::new(
        &study,
        &BaseStudyContext {
            design: &design,
            reference: &reference,
            bode_model: bode_model.key(),
            small_amplitude_fundamental: limits.small_amplitude_reading
                == SmallAmplitudeReading::Fundamental,
        },
    );
    match args.format {
        BaseFormat::Text => Ok(report.to_text()),
        BaseFormat::Json => Ok(format!("{}\n", report.to_json())),
        BaseFormat::Csv => report.to_csv().map_err(|e| internal(anyhow!("{e}"))),
    }
}
