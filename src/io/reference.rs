//! The mixability reference (SPEC §8): the shipped existing-servo curve (a model stand-in),
//! a measured curve from CSV, or another design computed by the same model.

use super::table::{CsvError, read_table};
use crate::analysis::{ReferenceKind, SpeedReference};
use crate::units::mm_s_to_m_s;

/// Columns of the curves table, in order (units in the names): what `valve-designer
/// curves` writes and what the readers of references and measured curves accept.
pub const CURVE_COLUMNS: [&str; 8] = [
    "opening_pct",
    "opening_mm",
    "flow_l_min",
    "p1_bar",
    "p2_bar",
    "dp_bar",
    "leakage_l_min",
    "speed_mm_s",
];

/// Comment line that marks a reference file as a model stand-in (SPEC §8): whatever the
/// caller asks, such a file is never labelled as measured.
pub const STAND_IN_MARKER: &str = "# reference-kind: model stand-in";

/// The shipped reference of the existing servo (a model stand-in, SPEC §8).
///
/// # Panics
/// Never in a tested build: the shipped file is checked by the test suite.
#[must_use]
pub fn default_reference() -> SpeedReference {
    #[allow(clippy::expect_used)]
    read_speed_reference(
        crate::design::presets::REFERENCE_STAND_IN_CSV,
        crate::design::presets::REFERENCE_STAND_IN_NAME,
        ReferenceKind::ModelStandIn,
    )
    .expect("the shipped reference CSV reads (tested)")
}

/// Reads a measured speed-gain curve (columns `opening_pct`, `speed_mm_s`; the other
/// columns of the tool's own curves export are accepted and ignored) as a reference.
/// Lines starting with `#` are comments; a file carrying [`STAND_IN_MARKER`] is labelled
/// [`ReferenceKind::ModelStandIn`].
///
/// # Errors
/// [`CsvError`] naming the line for a missing or unknown column, a cell that is not a
/// number, a short row, or openings that do not increase.
pub fn read_speed_reference(
    text: &str,
    name: &str,
    kind: ReferenceKind,
) -> Result<SpeedReference, CsvError> {
    let table = read_table(text, &CURVE_COLUMNS)?;
    let io = table.column("opening_pct")?;
    let iv = table.column("speed_mm_s")?;
    let mut opening_pct = Vec::with_capacity(table.rows.len());
    let mut speed_m_s = Vec::with_capacity(table.rows.len());
    for (line, values) in &table.rows {
        let x = values[io];
        if let Some(&previous) = opening_pct.last()
            && x <= previous
        {
            return Err(CsvError::NotIncreasing {
                line: *line,
                value: x,
                previous,
            });
        }
        opening_pct.push(x);
        speed_m_s.push(mm_s_to_m_s(values[iv]));
    }
    if opening_pct.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: opening_pct.len(),
        });
    }
    let stand_in = text.lines().any(|l| l.trim() == STAND_IN_MARKER);
    Ok(SpeedReference {
        name: name.to_string(),
        kind: if stand_in {
            ReferenceKind::ModelStandIn
        } else {
            kind
        },
        opening_pct,
        speed_m_s,
    })
}

/// Where the mixability reference comes from.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ReferenceChoice {
    /// The shipped existing-servo curve (a model stand-in until measured data exists).
    #[default]
    Shipped,
    /// A preset computed by the same model.
    Preset(String),
    /// A design file computed by the same model.
    DesignFile(std::path::PathBuf),
    /// A measured CSV (opening_pct, speed_mm_s).
    MeasuredCsv(std::path::PathBuf),
}

/// Why a reference cannot be used (the previous one stays).
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// The file cannot be read. (The read error is in the message, not a source, so that
    /// a chain printed with `{:#}` says the cause once.)
    #[error("cannot read reference: {0}")]
    Read(super::ReadError),
    /// The reference design is not valid.
    #[error("invalid reference design {path}: {error}")]
    Design {
        /// The file or preset.
        path: String,
        /// What is wrong.
        error: String,
    },
    /// The reference CSV is not a speed-gain curve.
    #[error("invalid reference CSV {path}: {error}")]
    Csv {
        /// The file.
        path: String,
        /// What is wrong, with the line.
        error: CsvError,
    },
}

impl From<super::ReadError> for ReferenceError {
    fn from(e: super::ReadError) -> Self {
        Self::Read(e)
    }
}

/// The chosen reference; a design (file or preset) is computed by the model on `points`
/// openings.
///
/// # Errors
/// [`ReferenceError`] naming the file and what is wrong.
pub fn load(choice: &ReferenceChoice, points: usize) -> Result<SpeedReference, ReferenceError> {
    let from_design = |d: &crate::design::Design, path: String| {
        SpeedReference::from_design(d, ReferenceKind::Design, points).map_err(|e| {
            ReferenceError::Design {
                path,
                error: e.to_string(),
            }
        })
    };
    match choice {
        ReferenceChoice::Shipped => Ok(default_reference()),
        ReferenceChoice::Preset(name) => {
            let d = crate::design::presets::load(name).map_err(|e| ReferenceError::Design {
                path: name.clone(),
                error: e.to_string(),
            })?;
            from_design(&d, name.clone())
        }
        ReferenceChoice::DesignFile(path) => {
            let text = super::read_text(path)?;
            let d = crate::design::Design::from_toml_str(&text).map_err(|e| {
                ReferenceError::Design {
                    path: path.display().to_string(),
                    error: e.to_string(),
                }
            })?;
            from_design(&d, path.display().to_string())
        }
        ReferenceChoice::MeasuredCsv(path) => {
            let text = super::read_text(path)?;
            read_speed_reference(&text, &super::file_label(path), ReferenceKind::Measured).map_err(
                |error| ReferenceError::Csv {
                    path: path.display().to_string(),
                    error,
                },
            )
        }
    }
}
