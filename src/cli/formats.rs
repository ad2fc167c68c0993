//! Output formats shared by the commands' arguments.

use clap::ValueEnum;

/// Output format of reports.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum ReportFormat {
    Text,
    Json,
}
