//! `[stability]`: the stability matrix's conditions and cases (SPEC §15, the source
//! study's stability tests). Absent: [`StabilitySection::default`], the SPEC's matrix.

use serde::{Deserialize, Serialize};

/// `[stability]`: every case is run under every combination of the anchorage, mass and
/// load factors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StabilitySection {
    /// Anchorage stiffness factors on the nominal `k_a` (`[dynamics]
    /// anchorage_stiffness_n_per_mm`, or 1e5 N/mm): nominal and one third.
    pub anchorage_factors: Vec<f64>,
    /// Factors on the moving mass `[dynamics] mass_kg`: ×1 and ×2.
    pub mass_factors: Vec<f64>,
    /// Loads as fractions of one body's reversibility load in extension (positive
    /// opposes extension): 0 and ½.
    pub load_fractions: Vec<f64>,
    /// How long the response is watched once the input has stopped (s).
    pub hold_s: f64,
    /// The inputs.
    pub cases: Vec<CaseSection>,
}

/// One input of the matrix, at the lever (mm); the rod follows it. In the file, one
/// table of `[[stability.cases]]`: `name`, `kind` and the kind's keys.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "CaseFile", into = "CaseFile")]
pub struct CaseSection {
    /// What the case is called in the table.
    pub name: String,
    /// The input.
    pub input: CaseInput,
}

/// The input of a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CaseInput {
    /// A step of `amplitude_mm` reached in `rise_s`.
    Step {
        /// Height at the lever (mm).
        amplitude_mm: f64,
        /// Rise time (s): 1 ms is a fast step.
        rise_s: f64,
    },
    /// `cycles` whole periods of a sine, then rest at 0.
    Sine {
        /// Amplitude at the lever (mm).
        amplitude_mm: f64,
        /// Frequency (Hz).
        freq_hz: f64,
        /// Whole periods.
        cycles: u32,
    },
    /// A fast step to `beyond_mm` past the stroke's end: the rod runs onto the stop.
    Stop {
        /// Which end.
        end: StrokeEnd,
        /// How far past the stop the lever asks (mm).
        beyond_mm: f64,
    },
}

/// A case as the file writes it (serde's flatten does not deny unknown keys).
#[derive(Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum CaseFile {
    Step {
        name: String,
        amplitude_mm: f64,
        rise_s: f64,
    },
    Sine {
        name: String,
        amplitude_mm: f64,
        freq_hz: f64,
        cycles: u32,
    },
    Stop {
        name: String,
        end: StrokeEnd,
        beyond_mm: f64,
    },
}

impl From<CaseFile> for CaseSection {
    fn from(f: CaseFile) -> Self {
        match f {
            CaseFile::Step {
                name,
                amplitude_mm,
                rise_s,
            } => Self {
                name,
                input: CaseInput::Step {
                    amplitude_mm,
                    rise_s,
                },
            },
            CaseFile::Sine {
                name,
                amplitude_mm,
                freq_hz,
                cycles,
            } => Self {
                name,
                input: CaseInput::Sine {
                    amplitude_mm,
                    freq_hz,
                    cycles,
                },
            },
            CaseFile::Stop {
                name,
                end,
                beyond_mm,
            } => Self {
                name,
                input: CaseInput::Stop { end, beyond_mm },
            },
        }
    }
}

impl From<CaseSection> for CaseFile {
    fn from(c: CaseSection) -> Self {
        let name = c.name;
        match c.input {
            CaseInput::Step {
                amplitude_mm,
                rise_s,
            } => Self::Step {
                name,
                amplitude_mm,
                rise_s,
            },
            CaseInput::Sine {
                amplitude_mm,
                freq_hz,
                cycles,
            } => Self::Sine {
                name,
                amplitude_mm,
                freq_hz,
                cycles,
            },
            CaseInput::Stop { end, beyond_mm } => Self::Stop {
                name,
                end,
                beyond_mm,
            },
        }
    }
}

/// An end of the stroke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrokeEnd {
    /// `y = +L`.
    Extension,
    /// `y = −L`.
    Retraction,
}

impl Default for StabilitySection {
    /// SPEC §15: large/small, fast/slow steps and sines, onto both stops; anchorage
    /// nominal and ⅓, mass ×1 and ×2, load 0 and ½ of the reversibility load.
    fn default() -> Self {
        let step = |name: &str, amplitude_mm: f64, rise_s: f64| CaseSection {
            name: name.to_string(),
            input: CaseInput::Step {
                amplitude_mm,
                rise_s,
            },
        };
        let sine = |name: &str, amplitude_mm: f64, freq_hz: f64, cycles: u32| CaseSection {
            name: name.to_string(),
            input: CaseInput::Sine {
                amplitude_mm,
                freq_hz,
                cycles,
            },
        };
        let stop = |name: &str, end: StrokeEnd| CaseSection {
            name: name.to_string(),
            input: CaseInput::Stop {
                end,
                beyond_mm: 5.0,
            },
        };
        Self {
            anchorage_factors: vec![1.0, 1.0 / 3.0],
            mass_factors: vec![1.0, 2.0],
            load_fractions: vec![0.0, 0.5],
            hold_s: 1.0,
            cases: vec![
                step("large fast step", 10.0, 1e-3),
                step("large slow step", 10.0, 0.5),
                step("small fast step", 0.2, 1e-3),
                step("small slow step", 0.2, 0.2),
                sine("large fast sine", 3.0, 5.0, 5),
                sine("large slow sine", 10.0, 0.5, 2),
                sine("small fast sine", 0.2, 5.0, 5),
                sine("small slow sine", 0.2, 0.5, 2),
                stop("onto the extension stop", StrokeEnd::Extension),
                stop("onto the retraction stop", StrokeEnd::Retraction),
            ],
        }
    }
}

impl CaseInput {
    /// The size of the move (mm): the step's height, the sine's amplitude, the stop's
    /// whole move for a half stroke `half_stroke_mm`.
    #[must_use]
    pub fn size_mm(&self, half_stroke_mm: f64) -> f64 {
        match *self {
            Self::Step { amplitude_mm, .. } | Self::Sine { amplitude_mm, .. } => amplitude_mm.abs(),
            Self::Stop { .. } => half_stroke_mm,
        }
    }
}
