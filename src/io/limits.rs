//! The specification sheet's limits from a TOML file (the keys of [`SpecLimits`], each
//! optional: a missing key keeps the SPEC's default).

use std::path::Path;

use crate::analysis::SpecLimits;
use crate::analysis::spec::limits::SpecLimitsError;

/// A limits file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum LimitsError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] super::ReadError),
    /// TOML syntax, an unknown key, or a limit that makes no sense.
    #[error("invalid spec limits {path}: {error}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        error: LimitsTextError,
    },
}

/// Limits text that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum LimitsTextError {
    /// TOML syntax, an unknown key or a wrong type (with its line).
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// A limit that makes no sense.
    #[error(transparent)]
    Invalid(#[from] SpecLimitsError),
}

/// Reads limits from TOML text.
///
/// # Errors
/// The TOML error (line, key) or the limit that makes no sense.
pub fn from_toml(text: &str) -> Result<SpecLimits, LimitsTextError> {
    let limits: SpecLimits = toml::from_str(text)?;
    limits.validate()?;
    Ok(limits)
}

/// Reads a limits file.
///
/// # Errors
/// [`LimitsError`] naming the file and what is wrong.
pub fn load_file(path: &Path) -> Result<SpecLimits, LimitsError> {
    let text = super::read_text(path)?;
    from_toml(&text).map_err(|error| LimitsError::Invalid {
        path: path.display().to_string(),
        error,
    })
}
