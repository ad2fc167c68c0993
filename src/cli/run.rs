//! The command line's entry: parse it, open the window when no command is given, or run
//! the command and print its whole output (the exit code from its [`Failure`]).

use std::process::ExitCode;

use clap::Parser as _;

use super::args::{Cli, Command};
use super::failure::Failure;
use super::{
    base_study, bench, campaign, compare, dynamics, explore, jack, montecarlo, redundancy,
    servo_fit, statics,
};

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
            use std::io::Write as _;
            // A reader that stops early (`| head`) closes the pipe: not an error of ours.
            match std::io::stdout().lock().write_all(output.as_bytes()) {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("error: cannot write the output: {e}");
                    ExitCode::from(1)
                }
                _ => ExitCode::SUCCESS,
            }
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
        Some(Command::Plot(a)) => super::review::plot(&a),
        Some(Command::Review(a)) => super::review::review(&a),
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
        Some(Command::SweepBase(a)) => base_study::sweep_base(a),
    }
}
