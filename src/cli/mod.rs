//! `valve-designer`: the command line. No subcommand opens the window; the commands print
//! the model's results (one file per group). Bad input exits with code 2 and a message
//! naming the field, its value and the allowed range; nothing partial is printed.

pub mod args;
mod bench;
pub mod campaign;
mod compare;
mod dynamics;
mod explore;
mod formats;
pub mod jack;
pub mod montecarlo;
mod redundancy;
mod servo_fit;
mod shared_args;
mod statics;

use std::path::Path;
use std::process::ExitCode;

use clap::Parser as _;

use crate::analysis::dynamics::templates::Template;
use crate::analysis::{self, AnalysisOptions, SpeedReference};
use crate::design::Design;
use args::{Cli, Command, DesignArgs, ReferenceArgs};

/// An error with the exit code it maps to: 2 for bad input, 1 for anything else. The
/// readers' and the validation's errors convert to code 2 with `?`; what else is bad
/// input is said with [`input`], everything else with [`internal`].
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// What went wrong.
    pub error: anyhow::Error,
}

/// Bad input: exit code 2.
pub fn input(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: 2,
        error: error.into(),
    }
}

/// Anything else: exit code 1.
pub fn internal(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: 1,
        error: error.into(),
    }
}

macro_rules! bad_input {
    ($($t:ty),* $(,)?) => {
        $(impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                input(e)
            }
        })*
    };
}

bad_input!(
    crate::io::ReadError,
    crate::io::design::DesignLoadError,
    crate::io::reference::ReferenceError,
    crate::io::templates::TemplateLoadError,
    crate::io::table::CsvError,
    crate::io::limits::LimitsError,
    crate::design::ValidationErrors,
    crate::design::DesignError,
);

impl From<analysis::EvaluateError> for Failure {
    fn from(e: analysis::EvaluateError) -> Self {
        match e {
            analysis::EvaluateError::Invalid(v) => input(v),
            other => internal(other),
        }
    }
}

/// Parses the command line and runs it: no command opens the window.
#[must_use]
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if cli.command.is_none() {
        return match crate::ui::run_native() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot open the window: {e:#}");
                ExitCode::from(1)
            }
        };
    }
    match run(cli) {
        Ok(output) => {
            print!("{output}");
            ExitCode::SUCCESS
        }
        Err(Failure { code, error }) => {
            eprintln!("error: {error:#}");
            ExitCode::from(code)
        }
    }
}

/// Runs a command and returns its whole output, so that nothing partial is printed.
///
/// # Errors
/// [`Failure`] with its exit code.
pub fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        None => Ok(String::new()),
        Some(Command::Presets) => statics::presets(),
        Some(Command::Curves(a)) => statics::curves(a),
        #[cfg(feature = "screenshot")]
        Some(Command::Screenshot(a)) => statics::screenshot(a),
        Some(Command::Report(a)) => statics::report(a),
        Some(Command::Export(a)) => statics::export(a),
        Some(Command::Fit(a)) => bench::fit(a),
        Some(Command::Asymptotic(a)) => bench::asymptotic(a),
        Some(Command::SpeedFromFlow(a)) => bench::speed_from_flow(a),
        Some(Command::Predesign(a)) => explore::predesign(a),
        Some(Command::Doe(a)) => explore::doe(a),
        Some(Command::Montecarlo(a)) => montecarlo::montecarlo(&a),
        Some(Command::Allocate(a)) => montecarlo::allocate_command(&a),
        Some(Command::OptimizeTrapezoid(a)) => explore::optimize_trapezoid(a),
        Some(Command::InverseSlot(a)) => explore::inverse_slot(a),
        Some(Command::Bode(a)) => dynamics::bode(a),
        Some(Command::Tandem(a)) => redundancy::tandem(a),
        Some(Command::Degraded(a)) => redundancy::degraded(a),
        Some(Command::Reachable(a)) => dynamics::reachable(a),
        Some(Command::Stability(a)) => dynamics::stability(a),
        Some(Command::GrindingCampaign(a)) => campaign::grinding_campaign_command(a),
        Some(Command::JackSize(a)) => jack::jack_size_command(a),
        Some(Command::Compare(a)) => compare::compare_command(a),
        Some(Command::FitServo(a)) => servo_fit::fit_servo_command(a),
    }
}

/// A file's text.
fn read_file(path: &Path) -> Result<String, Failure> {
    Ok(crate::io::read_text(path)?)
}

/// The design of `--design FILE | --preset NAME`.
fn load_design(args: &DesignArgs) -> Result<Design, Failure> {
    Ok(crate::io::design::load(&args.source())?)
}

/// The reference of `--reference… `, on the default grid.
fn load_reference(args: &ReferenceArgs) -> Result<SpeedReference, Failure> {
    Ok(crate::io::reference::load(
        &args.choice(),
        AnalysisOptions::default().points,
    )?)
}

/// The template of `--template FILE`, or the shipped one.
fn load_template(path: Option<&Path>) -> Result<Template, Failure> {
    Ok(crate::io::templates::load(&args::template_choice(path))?)
}

/// The limits of `--spec FILE`, or the SPEC's.
fn load_limits(path: Option<&Path>) -> Result<crate::analysis::SpecLimits, Failure> {
    Ok(match path {
        Some(p) => crate::io::limits::load_file(p)?,
        None => crate::analysis::SpecLimits::default(),
    })
}

/// The one workflow's options ([`analysis::EvaluateOptions`]) of the commands: the
/// default grid, the user's spec limits, the redundancy analysis and, when `closed`,
/// the design's closed loop; no corners, allocation or search for what would pass.
fn workflow_options(
    design: &Design,
    limits: &crate::analysis::SpecLimits,
    closed: bool,
) -> analysis::EvaluateOptions {
    analysis::EvaluateOptions {
        analysis: AnalysisOptions {
            limits: limits.clone(),
            ..AnalysisOptions::default()
        },
        closed_loop: closed.then(|| analysis::closed_loop_options(design)),
        redundancy: Some(analysis::redundancy::RedundancyOptions::default()),
        corners: false,
        allocation: None,
        to_pass: false,
    }
}

/// The one workflow ([`analysis::evaluate`]) with `options`.
fn evaluate(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &analysis::EvaluateOptions,
) -> Result<analysis::Evaluation, Failure> {
    Ok(analysis::evaluate(
        design,
        reference,
        template,
        options,
        &analysis::Progress::default(),
    )?)
}
