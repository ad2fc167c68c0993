//! The arguments several commands share (the design, the mixability reference, the spec
//! limits and their readings, the bench accuracy) and the design and reference they name.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::failure::Failure;
use super::inputs::load_limits;
use crate::analysis::{AnalysisOptions, SpeedReference};
use crate::design::Design;

/// The closed-loop model.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum ModelArg {
    QuasiStatic,
    Dynamic,
}

impl ModelArg {
    /// The model it names.
    #[must_use]
    pub fn kind(self) -> crate::model::closed_loop::ModelKind {
        match self {
            Self::QuasiStatic => crate::model::closed_loop::ModelKind::QuasiStatic,
            Self::Dynamic => crate::model::closed_loop::ModelKind::Dynamic,
        }
    }
}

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

/// The bench's accuracy (SPEC §16, the study's Table 8), carried into the ± of the fit,
/// of the asymptotic estimate and into the campaign's σ_e.
#[derive(Args, Clone, Copy)]
pub struct BenchAccuracyArgs {
    /// Pressure transducers' accuracy (% of full scale, the supply pressure).
    #[arg(long, value_name = "PCT", default_value_t = 0.3)]
    pub pressure_accuracy_pct_fs: f64,
    /// Flowmeter's accuracy (% of full scale, the largest measured value).
    #[arg(long, value_name = "PCT", default_value_t = 0.3)]
    pub flow_accuracy_pct_fs: f64,
    /// Spool displacement's accuracy (µm).
    #[arg(long, value_name = "UM", default_value_t = 5.0)]
    pub displacement_accuracy_um: f64,
    /// Overlap metrology's accuracy (µm).
    #[arg(long, value_name = "UM", default_value_t = 3.0)]
    pub metrology_accuracy_um: f64,
}

impl BenchAccuracyArgs {
    /// The accuracy, checked.
    ///
    /// # Errors
    /// A figure out of range, named with the flag, its value and the range.
    pub fn accuracy(
        &self,
    ) -> Result<
        crate::analysis::bench::accuracy::BenchAccuracy,
        crate::analysis::bench::accuracy::AccuracyError,
    > {
        let a = crate::analysis::bench::accuracy::BenchAccuracy {
            pressure_pct_fs: self.pressure_accuracy_pct_fs,
            flow_pct_fs: self.flow_accuracy_pct_fs,
            displacement_um: self.displacement_accuracy_um,
            metrology_um: self.metrology_accuracy_um,
        };
        a.validate().map(|()| a)
    }
}

/// The specification sheet's limits and readings: `--spec FILE` and the readings of
/// SPEC §18 over the file's (`--dead-stroke-reading` …), for every command that builds
/// the sheet.
#[derive(Args, Clone, Default)]
pub struct SpecArgs {
    /// Specification limits (TOML, the keys of docs/model.md §11); default: the SPEC's.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// How the dead stroke is read (SPEC §18), over the limits file's
    /// `dead_stroke_reading`: overlap (the study's, per side, E21; default) |
    /// flow-threshold | speed-threshold.
    #[arg(long, value_name = "READING")]
    pub dead_stroke_reading: Option<crate::analysis::spec::DeadStrokeReading>,
    /// How the small-amplitude response is read (SPEC §18): peak-to-peak (default) |
    /// fundamental.
    #[arg(long, value_name = "READING")]
    pub small_amplitude_reading: Option<crate::analysis::spec::SmallAmplitudeReading>,
    /// How the reversibility loads are read (SPEC §18): hydraulic (the study's,
    /// seal-free; default) | less-seals | back-driving.
    #[arg(long, value_name = "READING")]
    pub reversibility_reading: Option<crate::analysis::spec::ReversibilityReading>,
}

impl SpecArgs {
    /// The limits of `--spec FILE` (or the SPEC's) with the readings given on the
    /// command line.
    ///
    /// # Errors
    /// The limits file's error (bad input).
    pub fn limits(&self) -> Result<crate::analysis::SpecLimits, Failure> {
        let mut limits = load_limits(self.spec.as_deref())?;
        if let Some(r) = self.dead_stroke_reading {
            limits.dead_stroke_reading = r;
        }
        if let Some(r) = self.small_amplitude_reading {
            limits.small_amplitude_reading = r;
        }
        if let Some(r) = self.reversibility_reading {
            limits.reversibility_reading = r;
        }
        Ok(limits)
    }
}

/// The design of `--design FILE | --preset NAME`.
pub(super) fn load_design(args: &DesignArgs) -> Result<Design, Failure> {
    Ok(crate::io::design::load(&args.source())?)
}

/// The reference of `--reference… `, on the default grid.
pub(super) fn load_reference(args: &ReferenceArgs) -> Result<SpeedReference, Failure> {
    Ok(crate::io::reference::load(
        &args.choice(),
        AnalysisOptions::default().points,
    )?)
}
