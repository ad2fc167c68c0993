//! The arguments several commands share: the design and the mixability reference.

use std::path::PathBuf;

use clap::Args;

/// `--design FILE | --preset NAME`.
#[derive(Args)]
pub struct DesignArgs {
    /// Design file (TOML).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    pub design: Option<PathBuf>,
    /// Preset name (see `valve-designer presets`); default: the selected design.
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
}

/// The mixability reference: `--reference FILE | --reference-preset NAME | --reference-csv FILE`.
#[derive(Args)]
#[group(multiple = false)]
pub struct ReferenceArgs {
    /// Reference design file (TOML), computed by the same model.
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Reference preset name.
    #[arg(long, value_name = "NAME")]
    pub reference_preset: Option<String>,
    /// Measured reference speed gain (CSV with columns opening_pct, speed_mm_s).
    #[arg(long, value_name = "FILE")]
    pub reference_csv: Option<PathBuf>,
}
