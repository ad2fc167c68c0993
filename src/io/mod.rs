//! Every reader: CSV tables, measured curves, references, templates, DOE test results,
//! design files and presets. Readers turn text into the model's and the analysis' input
//! types and name the line, key or value that is wrong; they never write.

pub mod design;
pub mod doe_results;
pub mod flow_test;
pub mod limits;
pub mod measured;
pub mod measured_bode;
pub mod montecarlo_csv;
pub mod reference;
pub mod servo_bench;
pub mod table;
pub mod templates;
pub mod tolerances;

use std::path::Path;

/// A file's text, or an error naming the file.
///
/// # Errors
/// The operating system's reason, with the path.
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    std::fs::read_to_string(path).map_err(|reason| ReadError {
        path: path.display().to_string(),
        reason,
    })
}

/// A file that cannot be read. (The reason is in the message, not a separate source, so
/// that a chain printed with `{:#}` says it once.)
#[derive(Debug, thiserror::Error)]
#[error("cannot read {path}: {reason}")]
pub struct ReadError {
    /// The file.
    pub path: String,
    /// Why.
    pub reason: std::io::Error,
}

/// The file name of `path` for labels (the whole path when it has none).
#[must_use]
pub fn file_label(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
