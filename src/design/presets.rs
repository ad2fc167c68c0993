//! The presets of SPEC §12, shipped in `assets/designs/` and embedded in the binary.

use super::file::Design;

/// A named preset design file.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Name used by `--preset` and the presets menu.
    pub name: &'static str,
    /// The design file text.
    pub toml: &'static str,
}

/// Every shipped preset, the default (selected) design first.
pub const PRESETS: [Preset; 5] = [
    Preset {
        name: "trapezoid-a0.8",
        toml: include_str!("../../assets/designs/trapezoid-a0.8.toml"),
    },
    Preset {
        name: "trapezoid-a0.6",
        toml: include_str!("../../assets/designs/trapezoid-a0.6.toml"),
    },
    Preset {
        name: "rectangular-1.38",
        toml: include_str!("../../assets/designs/rectangular-1.38.toml"),
    },
    Preset {
        name: "measured-edges",
        toml: include_str!("../../assets/designs/measured-edges.toml"),
    },
    Preset {
        name: "tandem-as-built",
        toml: include_str!("../../assets/designs/tandem-as-built.toml"),
    },
];

/// Name of the default design (trapezoid a = 0.8 mm, the selected design).
pub const DEFAULT_PRESET: &str = "trapezoid-a0.8";
/// Name of the preset used as the model stand-in for the existing servo (SPEC §8).
pub const REFERENCE_STAND_IN_PRESET: &str = "trapezoid-a0.6";

/// The shipped reference speed gain of the existing servo (`assets/reference/`): until a
/// measured curve exists, computed from [`REFERENCE_STAND_IN_PRESET`] and marked in the
/// file as a model stand-in.
pub const REFERENCE_STAND_IN_CSV: &str =
    include_str!("../../assets/reference/existing-servo-model-stand-in.csv");
/// Name under which the shipped reference is shown.
pub const REFERENCE_STAND_IN_NAME: &str = "existing servo (model stand-in: trapezoid a=0.6 mm)";

/// Errors of looking up a preset.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// No preset has that name.
    #[error("unknown preset '{name}': choose one of {}", names().join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// A shipped preset does not load (a build defect; tests catch it).
    #[error("preset '{name}' is invalid: {message}")]
    Invalid {
        /// Preset name.
        name: String,
        /// Why.
        message: String,
    },
}

/// Names of all presets.
#[must_use]
pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.name).collect()
}

/// Loads a preset by name.
///
/// # Errors
/// [`PresetError::Unknown`] for an unknown name.
pub fn load(name: &str) -> Result<Design, PresetError> {
    let preset = PRESETS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| PresetError::Unknown {
            name: name.to_string(),
        })?;
    Design::from_toml_str(preset.toml).map_err(|e| PresetError::Invalid {
        name: name.to_string(),
        message: e.to_string(),
    })
}

/// The default design (trapezoid a = 0.8 mm).
///
/// # Panics
/// Never in a tested build: every preset is checked by the test suite.
#[must_use]
pub fn default_design() -> Design {
    #[allow(clippy::expect_used)]
    load(DEFAULT_PRESET).expect("the default preset loads (tested)")
}

impl Default for Design {
    /// The selected design: trapezoid a = 0.8 mm (SPEC §12).
    fn default() -> Self {
        default_design()
    }
}
