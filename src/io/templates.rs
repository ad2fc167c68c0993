//! Bode templates from TOML (the arrays `freq_hz`, `gain_lower_db`, `gain_upper_db`,
//! `phase_lower_deg`, `phase_upper_deg`, a `name`, optionally `provisional` and
//! `amplitude_mm`) or CSV (those columns), and the template in force (shipped or a file).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::table::{CsvError, read_columns};
use crate::analysis::dynamics::templates::{Limits, Template, TemplateError};

/// Why a template file cannot be used.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum TemplateReadError {
    /// TOML syntax, missing or unknown keys.
    #[error("{0}")]
    Parse(String),
    /// CSV problems, with the line.
    #[error(transparent)]
    Csv(#[from] CsvError),
    /// Arrays of different lengths.
    #[error("{key} has {found} values, freq_hz has {expected}")]
    Length {
        /// The key.
        key: &'static str,
        /// Its length.
        found: usize,
        /// freq_hz's length.
        expected: usize,
    },
    /// Breakpoints that make no template.
    #[error(transparent)]
    Invalid(#[from] TemplateError),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TemplateFile {
    name: String,
    #[serde(default)]
    provisional: bool,
    amplitude_mm: Option<f64>,
    freq_hz: Vec<f64>,
    gain_lower_db: Vec<f64>,
    gain_upper_db: Vec<f64>,
    phase_lower_deg: Vec<f64>,
    phase_upper_deg: Vec<f64>,
}

/// CSV columns of a template.
pub const TEMPLATE_COLUMNS: [&str; 5] = [
    "freq_hz",
    "gain_lower_db",
    "gain_upper_db",
    "phase_lower_deg",
    "phase_upper_deg",
];

/// Comment line marking a CSV template as provisional.
pub const PROVISIONAL_MARKER: &str = "# template-kind: provisional";

/// The shipped provisional template file (`assets/templates/`), the same as
/// [`Template::provisional_default`] (tested).
pub const DEFAULT_TEMPLATE_TOML: &str =
    include_str!("../../assets/templates/provisional-default.toml");

/// Reads a TOML template.
///
/// # Errors
/// [`TemplateReadError`] naming what is wrong.
pub fn from_toml(text: &str) -> Result<Template, TemplateReadError> {
    let f: TemplateFile =
        toml::from_str(text).map_err(|e| TemplateReadError::Parse(e.to_string()))?;
    let n = f.freq_hz.len();
    for (key, v) in [
        ("gain_lower_db", &f.gain_lower_db),
        ("gain_upper_db", &f.gain_upper_db),
        ("phase_lower_deg", &f.phase_lower_deg),
        ("phase_upper_deg", &f.phase_upper_deg),
    ] {
        if v.len() != n {
            return Err(TemplateReadError::Length {
                key,
                found: v.len(),
                expected: n,
            });
        }
    }
    let points = (0..n)
        .map(|k| Limits {
            freq_hz: f.freq_hz[k],
            gain_lower_db: f.gain_lower_db[k],
            gain_upper_db: f.gain_upper_db[k],
            phase_lower_deg: f.phase_lower_deg[k],
            phase_upper_deg: f.phase_upper_deg[k],
        })
        .collect();
    Ok(Template::new(
        f.name,
        f.provisional,
        f.amplitude_mm,
        points,
    )?)
}

/// Reads a CSV template (columns [`TEMPLATE_COLUMNS`]); a file carrying
/// [`PROVISIONAL_MARKER`] is provisional.
///
/// # Errors
/// [`TemplateReadError`] naming the line or the value.
pub fn from_csv(text: &str, name: &str) -> Result<Template, TemplateReadError> {
    let rows = read_columns(text, &TEMPLATE_COLUMNS)?;
    let points = rows
        .iter()
        .map(|r| Limits {
            freq_hz: r[0],
            gain_lower_db: r[1],
            gain_upper_db: r[2],
            phase_lower_deg: r[3],
            phase_upper_deg: r[4],
        })
        .collect();
    let provisional = text.lines().any(|l| l.trim() == PROVISIONAL_MARKER);
    Ok(Template::new(name.to_string(), provisional, None, points)?)
}

/// The template in force.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum TemplateChoice {
    /// The shipped provisional default.
    #[default]
    Shipped,
    /// A template file (TOML, or CSV by its extension).
    File(PathBuf),
    /// `base` with its lower limits from a measured frequency response (SPEC §15: the
    /// source study's lower limit is the existing servo's response; CSV `freq_hz,
    /// gain_db, phase_deg`), as `bode --template-lower-from` builds it.
    LowerFromMeasured {
        /// The template whose upper limits are kept.
        base: Box<TemplateChoice>,
        /// The measured frequency response.
        measured: PathBuf,
    },
}

impl TemplateChoice {
    /// The template whose upper limits this one keeps: itself unless its lower limits come
    /// from a measurement.
    #[must_use]
    pub fn base(&self) -> &Self {
        match self {
            Self::LowerFromMeasured { base, .. } => base.base(),
            c => c,
        }
    }
}

/// A template file that cannot be used, with its path.
#[derive(Debug, thiserror::Error)]
pub enum TemplateLoadError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] super::ReadError),
    /// Its content is not a template.
    #[error("invalid template {path}: {error}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        error: TemplateReadError,
    },
    /// The measured response cannot give the template's lower limit.
    #[error("lower limit from {path}: {error}")]
    LowerFrom {
        /// The measured response's file.
        path: String,
        /// What is wrong: a file that is not a measured response, or a measurement the
        /// template cannot take (named with its frequency).
        error: String,
    },
}

/// Reads a template file: CSV by its extension, else TOML.
///
/// # Errors
/// [`TemplateLoadError`] naming the file and what is wrong.
pub fn load_file(path: &Path) -> Result<Template, TemplateLoadError> {
    let text = super::read_text(path)?;
    let csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let t = if csv {
        from_csv(&text, &super::file_label(path))
    } else {
        from_toml(&text)
    };
    t.map_err(|error| TemplateLoadError::Invalid {
        path: path.display().to_string(),
        error,
    })
}

/// The chosen template.
///
/// # Errors
/// [`TemplateLoadError`] for a file that cannot be used.
pub fn load(choice: &TemplateChoice) -> Result<Template, TemplateLoadError> {
    match choice {
        TemplateChoice::Shipped => Ok(Template::provisional_default()),
        TemplateChoice::File(path) => load_file(path),
        TemplateChoice::LowerFromMeasured { base, measured } => {
            let base = load(base)?;
            let text = super::read_text(measured)?;
            let failed = |error: String| TemplateLoadError::LowerFrom {
                path: measured.display().to_string(),
                error,
            };
            let m = super::measured_bode::read_measured_bode(&text, &super::file_label(measured))
                .map_err(|e| failed(format!("not a measured frequency response: {e}")))?;
            crate::analysis::dynamics::measured::template_with_lower_from(&base, &m)
                .map_err(|e| failed(format!("no template from it and {}: {e}", base.name)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::dynamics::bode::BodePoint;

    #[test]
    fn the_shipped_file_is_the_built_in_default() {
        assert_eq!(
            from_toml(DEFAULT_TEMPLATE_TOML).expect("reads"),
            Template::provisional_default()
        );
    }

    #[test]
    fn shipped_template_is_the_spec_table_and_provisional() {
        let t = Template::provisional_default();
        assert!(t.provisional);
        assert_eq!(t.points.len(), 6);
        assert_eq!(t.points[4].freq_hz, 6.3);
        assert_eq!(t.points[5].phase_lower_deg, -100.0);
    }

    #[test]
    fn interpolation_is_linear_in_log_frequency() {
        let t = Template::provisional_default();
        // Halfway between 0.1 and 1 Hz in log f is √0.1 ≈ 0.316 Hz.
        let l = t.limits_at(0.1f64.sqrt()).unwrap();
        assert!((l.gain_lower_db - (-1.25)).abs() < 1e-12);
        assert!((l.phase_upper_deg - (-2.5)).abs() < 1e-12);
        assert_eq!(t.limits_at(1.0).unwrap().gain_lower_db, -1.5);
        assert!(t.limits_at(0.05).is_none());
        assert!(t.limits_at(11.0).is_none());
    }

    fn toml_with(freqs: &str, gain_lo: &str) -> String {
        format!(
            "name = \"t\"\nfreq_hz = {freqs}\ngain_lower_db = {gain_lo}\ngain_upper_db = [0.0, 0.0, 0.0]\nphase_lower_deg = [-10.0, -10.0, -10.0]\nphase_upper_deg = [0.0, 0.0, 0.0]\n"
        )
    }

    #[test]
    fn bad_templates_are_refused_with_a_reason() {
        let e = from_toml(&toml_with("[0.1, 1.0, 0.5]", "[-1.0, -1.0, -1.0]")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "freq_hz[2] = 0.5: frequencies must be positive and strictly increasing (previous 1)"
        );
        let e = from_toml(&toml_with("[0.1, 1.0, 2.0]", "[-1.0, 1.0, -1.0]")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "at 1 Hz: gain_lower = 1 is above gain_upper = 0"
        );
        let e = from_toml(&toml_with("[0.1, 1.0, 2.0]", "[-1.0, -1.0]")).unwrap_err();
        assert_eq!(e.to_string(), "gain_lower_db has 2 values, freq_hz has 3");
        let e = from_toml("name = \"t\"\nfreq_hz = [1.0, 2.0]\n").unwrap_err();
        assert!(
            e.to_string().contains("missing field `gain_lower_db`"),
            "{e}"
        );
        let e = from_csv(
            "freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg\n1,0,0,0\n",
            "c",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("missing column 'phase_upper_deg'"),
            "{e}"
        );
        let e = from_csv("freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg,phase_upper_deg\n1,0,1,-5,0\n1,0,1,-5,0\n", "c").unwrap_err();
        assert!(e.to_string().contains("freq_hz[1] = 1"), "{e}");
    }

    #[test]
    fn csv_template_reads_and_checks() {
        let text = format!(
            "{PROVISIONAL_MARKER}\nfreq_hz;gain_lower_db;gain_upper_db;phase_lower_deg;phase_upper_deg\n0,1;-1;0,5;-15;0\n10;-14;-2;-100;-30\n"
        );
        let t = from_csv(&text, "c").unwrap();
        assert!(t.provisional);
        let inside = BodePoint {
            freq_hz: 1.0,
            gain_db: -2.0,
            phase_deg: -20.0,
            pp_ratio_pct: 0.0,
            cycles: 1,
            settled: true,
        };
        let outside = BodePoint {
            freq_hz: 10.0,
            gain_db: -1.0,
            phase_deg: -50.0,
            ..inside
        };
        let c = t.check(&[inside, outside]);
        assert!(!c.pass);
        assert_eq!(c.rows[0].pass, Some(true));
        assert_eq!(c.rows[1].pass, Some(false));
        let (gm, at) = c.worst_gain_margin.unwrap();
        assert!((gm - (-1.0)).abs() < 1e-12 && at == 10.0);
    }
}
