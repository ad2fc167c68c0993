//! Design files and presets: what the command line's `--design FILE | --preset NAME` and
//! the window's Open… load.

use std::path::{Path, PathBuf};

use crate::design::{Design, presets};

/// Where a design comes from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum DesignSource {
    /// The selected design (the default preset).
    #[default]
    Default,
    /// A shipped preset by name.
    Preset(String),
    /// A design file (TOML).
    File(PathBuf),
}

/// A design that cannot be loaded.
#[derive(Debug, thiserror::Error)]
pub enum DesignLoadError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] super::ReadError),
    /// The file is not a valid design (the key, value and allowed range are named).
    #[error("invalid design file {path}: {error}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        error: crate::design::DesignError,
    },
    /// No preset of that name.
    #[error(transparent)]
    Preset(#[from] presets::PresetError),
}

/// Reads a design file.
///
/// # Errors
/// [`DesignLoadError`] naming the file, the line or the key.
pub fn load_file(path: &Path) -> Result<Design, DesignLoadError> {
    let text = super::read_text(path)?;
    Design::from_toml_str(&text).map_err(|error| DesignLoadError::Invalid {
        path: path.display().to_string(),
        error,
    })
}

/// The design from `source`.
///
/// # Errors
/// [`DesignLoadError`].
pub fn load(source: &DesignSource) -> Result<Design, DesignLoadError> {
    match source {
        DesignSource::Default => Ok(presets::default_design()),
        DesignSource::Preset(name) => Ok(presets::load(name)?),
        DesignSource::File(path) => load_file(path),
    }
}
