//! `compare`: two designs side by side (SPEC §17), what a design review does.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::failure::{Failure, input, internal};
use super::formats::ReportFormat;
use super::inputs::load_template;
use super::shared_args::ReferenceArgs;
use super::shared_args::load_reference;
use crate::analysis::compare::compare;
use crate::export::compare::CompareReport;
use crate::io::design::DesignSource;

/// Arguments of `compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// The two designs, A then B: `--design A.toml --design B.toml`; `preset:NAME` names
    /// a shipped preset. The changes are B − A.
    #[arg(long, value_name = "FILE", required = true, num_args = 1)]
    pub design: Vec<String>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Bode template (TOML); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: super::shared_args::SpecArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// One `--design` value: a file, or `preset:NAME`.
pub(super) fn source(value: &str) -> DesignSource {
    match value.strip_prefix("preset:") {
        Some(name) => DesignSource::Preset(name.to_string()),
        None => DesignSource::File(PathBuf::from(value)),
    }
}

/// `valve-designer compare --design A --design B`: both designs through the one workflow
/// (closed loop and redundancy included, the same options), side by side.
pub fn compare_command(args: CompareArgs) -> Result<String, Failure> {
    let CompareArgs {
        design,
        reference,
        template,
        spec,
        format,
    } = args;
    let [a, b] = design.as_slice() else {
        return Err(input(anyhow!(
            "--design: give exactly two designs (A then B), {} given",
            design.len()
        )));
    };
    let a = crate::io::design::load(&source(a))?;
    let b = crate::io::design::load(&source(b))?;
    let reference = load_reference(&reference)?;
    let template = load_template(template.as_deref())?;
    let limits = spec.limits()?;
    let c = compare_designs(&a, &b, &reference, &template, &limits)?;
    let report = CompareReport::new(&c);
    if let Some(key) = report.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    Ok(match format {
        ReportFormat::Text => report.to_text(),
        ReportFormat::Json => format!("{}\n", report.to_json()),
    })
}

/// `a` and `b` side by side through the one workflow, each with its own closed loop and
/// the redundancy analysis, under `limits` (an invalid design is the user's error).
pub(super) fn compare_designs(
    a: &crate::design::Design,
    b: &crate::design::Design,
    reference: &crate::analysis::SpeedReference,
    template: &crate::analysis::dynamics::templates::Template,
    limits: &crate::analysis::SpecLimits,
) -> Result<crate::analysis::compare::Comparison, Failure> {
    let options = crate::analysis::EvaluateOptions {
        closed_loop: Some(crate::analysis::closed_loop_options(a)),
        ..crate::analysis::EvaluateOptions::statics(limits)
    };
    compare(
        a,
        b,
        reference,
        template,
        &options,
        &crate::analysis::Progress::default(),
    )
    .map_err(|e| match &e.cause {
        crate::analysis::EvaluateError::Invalid(_) => input(anyhow!("{e}")),
        _ => internal(anyhow!("{e}")),
    })
}
