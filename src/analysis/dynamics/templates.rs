//! Bode templates (SPEC §9): lower and upper limits of gain and phase vs frequency,
//! piecewise linear in log f, from TOML or CSV; the check of a Bode diagram against them.

use serde::Deserialize;

use crate::analysis::dynamics::bode::BodePoint;

/// Limits at one frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Lowest allowed gain (dB).
    pub gain_lower_db: f64,
    /// Highest allowed gain (dB).
    pub gain_upper_db: f64,
    /// Lowest allowed phase (deg).
    pub phase_lower_deg: f64,
    /// Highest allowed phase (deg).
    pub phase_upper_deg: f64,
}

/// A template.
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    /// Name shown in legends and reports.
    pub name: String,
    /// A provisional template (the SPEC's default), to be replaced by the program's own.
    pub provisional: bool,
    /// Lever amplitude the template is written for (mm), if stated.
    pub amplitude_mm: Option<f64>,
    /// Breakpoints, strictly increasing in frequency.
    pub points: Vec<Limits>,
}

/// Errors of reading a template.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum TemplateError {
    /// TOML syntax, missing or unknown keys.
    #[error("{0}")]
    Parse(String),
    /// CSV problems, with the line.
    #[error("{0}")]
    Csv(#[from] crate::export::csv::CsvError),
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
    /// Fewer than two breakpoints.
    #[error("{0} breakpoint(s): a template needs at least 2")]
    TooFew(usize),
    /// A frequency not strictly increasing or not positive.
    #[error(
        "freq_hz[{index}] = {value}: frequencies must be positive and strictly increasing (previous {previous})"
    )]
    NotIncreasing {
        /// Index.
        index: usize,
        /// Value.
        value: f64,
        /// Previous value.
        previous: f64,
    },
    /// A lower limit above its upper limit.
    #[error("at {freq_hz} Hz: {what}_lower = {lower} is above {what}_upper = {upper}")]
    LowerAboveUpper {
        /// Frequency.
        freq_hz: f64,
        /// `gain` or `phase`.
        what: &'static str,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A value that is not finite.
    #[error("{key}[{index}] is not a finite number")]
    NotFinite {
        /// Key.
        key: &'static str,
        /// Index.
        index: usize,
    },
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

/// The shipped provisional template (`assets/templates/`).
pub const DEFAULT_TEMPLATE_TOML: &str =
    include_str!("../../../assets/templates/provisional-default.toml");

impl Template {
    /// The shipped provisional default of SPEC §9.
    ///
    /// # Panics
    /// Never in a tested build: the shipped file is checked by the test suite.
    #[must_use]
    pub fn provisional_default() -> Self {
        #[allow(clippy::expect_used)]
        Self::from_toml_str(DEFAULT_TEMPLATE_TOML).expect("the shipped template reads (tested)")
    }

    /// Reads a TOML template.
    ///
    /// # Errors
    /// [`TemplateError`] naming what is wrong.
    pub fn from_toml_str(text: &str) -> Result<Self, TemplateError> {
        let f: TemplateFile =
            toml::from_str(text).map_err(|e| TemplateError::Parse(e.to_string()))?;
        let n = f.freq_hz.len();
        for (key, v) in [
            ("gain_lower_db", &f.gain_lower_db),
            ("gain_upper_db", &f.gain_upper_db),
            ("phase_lower_deg", &f.phase_lower_deg),
            ("phase_upper_deg", &f.phase_upper_deg),
        ] {
            if v.len() != n {
                return Err(TemplateError::Length {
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
        let t = Self {
            name: f.name,
            provisional: f.provisional,
            amplitude_mm: f.amplitude_mm,
            points,
        };
        t.validate()?;
        Ok(t)
    }

    /// Reads a CSV template (columns [`TEMPLATE_COLUMNS`]).
    ///
    /// # Errors
    /// [`TemplateError`] naming the line or the value.
    pub fn from_csv_str(text: &str, name: &str) -> Result<Self, TemplateError> {
        let rows = crate::export::csv::read_columns(text, &TEMPLATE_COLUMNS)?;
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
        let t = Self {
            name: name.to_string(),
            provisional: text.lines().any(|l| l.trim() == PROVISIONAL_MARKER),
            amplitude_mm: None,
            points,
        };
        t.validate()?;
        Ok(t)
    }

    fn validate(&self) -> Result<(), TemplateError> {
        if self.points.len() < 2 {
            return Err(TemplateError::TooFew(self.points.len()));
        }
        for (k, p) in self.points.iter().enumerate() {
            for (key, v) in [
                ("freq_hz", p.freq_hz),
                ("gain_lower_db", p.gain_lower_db),
                ("gain_upper_db", p.gain_upper_db),
                ("phase_lower_deg", p.phase_lower_deg),
                ("phase_upper_deg", p.phase_upper_deg),
            ] {
                if !v.is_finite() {
                    return Err(TemplateError::NotFinite { key, index: k });
                }
            }
            let previous = if k > 0 {
                self.points[k - 1].freq_hz
            } else {
                0.0
            };
            if p.freq_hz <= previous {
                return Err(TemplateError::NotIncreasing {
                    index: k,
                    value: p.freq_hz,
                    previous,
                });
            }
            if p.gain_lower_db > p.gain_upper_db {
                return Err(TemplateError::LowerAboveUpper {
                    freq_hz: p.freq_hz,
                    what: "gain",
                    lower: p.gain_lower_db,
                    upper: p.gain_upper_db,
                });
            }
            if p.phase_lower_deg > p.phase_upper_deg {
                return Err(TemplateError::LowerAboveUpper {
                    freq_hz: p.freq_hz,
                    what: "phase",
                    lower: p.phase_lower_deg,
                    upper: p.phase_upper_deg,
                });
            }
        }
        Ok(())
    }

    /// Limits at `freq_hz`, linear in log10 f between breakpoints; `None` outside.
    #[must_use]
    pub fn limits_at(&self, freq_hz: f64) -> Option<Limits> {
        let p = &self.points;
        let (first, last) = (p.first()?, p.last()?);
        if !(first.freq_hz..=last.freq_hz).contains(&freq_hz) {
            return None;
        }
        let k = p.partition_point(|q| q.freq_hz < freq_hz).max(1);
        let (a, b) = (&p[k - 1], &p[k]);
        let t = (freq_hz.log10() - a.freq_hz.log10()) / (b.freq_hz.log10() - a.freq_hz.log10());
        let lerp = |x: f64, y: f64| x + t * (y - x);
        Some(Limits {
            freq_hz,
            gain_lower_db: lerp(a.gain_lower_db, b.gain_lower_db),
            gain_upper_db: lerp(a.gain_upper_db, b.gain_upper_db),
            phase_lower_deg: lerp(a.phase_lower_deg, b.phase_lower_deg),
            phase_upper_deg: lerp(a.phase_upper_deg, b.phase_upper_deg),
        })
    }

    /// Checks a Bode diagram point by point.
    #[must_use]
    pub fn check(&self, points: &[BodePoint]) -> TemplateCheck {
        let mut rows = Vec::with_capacity(points.len());
        let mut worst_gain: Option<(f64, f64)> = None;
        let mut worst_phase: Option<(f64, f64)> = None;
        for p in points {
            let Some(l) = self.limits_at(p.freq_hz) else {
                rows.push(PointCheck {
                    freq_hz: p.freq_hz,
                    limits: None,
                    gain_margin_db: None,
                    phase_margin_deg: None,
                    pass: None,
                });
                continue;
            };
            let gm = (p.gain_db - l.gain_lower_db).min(l.gain_upper_db - p.gain_db);
            let pm = (p.phase_deg - l.phase_lower_deg).min(l.phase_upper_deg - p.phase_deg);
            if worst_gain.is_none_or(|(m, _)| gm < m) {
                worst_gain = Some((gm, p.freq_hz));
            }
            if worst_phase.is_none_or(|(m, _)| pm < m) {
                worst_phase = Some((pm, p.freq_hz));
            }
            rows.push(PointCheck {
                freq_hz: p.freq_hz,
                limits: Some(l),
                gain_margin_db: Some(gm),
                phase_margin_deg: Some(pm),
                pass: Some(gm >= 0.0 && pm >= 0.0),
            });
        }
        let checked = rows.iter().filter(|r| r.pass.is_some()).count();
        TemplateCheck {
            pass: checked > 0 && rows.iter().all(|r| r.pass != Some(false)),
            checked,
            worst_gain_margin: worst_gain,
            worst_phase_margin: worst_phase,
            rows,
        }
    }
}

/// The check of one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointCheck {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Template limits there; `None` outside the template's range (not checked).
    pub limits: Option<Limits>,
    /// Distance to the nearer gain limit, positive inside (dB).
    pub gain_margin_db: Option<f64>,
    /// Distance to the nearer phase limit, positive inside (deg).
    pub phase_margin_deg: Option<f64>,
    /// Inside both bands.
    pub pass: Option<bool>,
}

/// The check of a whole diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct TemplateCheck {
    /// Per point.
    pub rows: Vec<PointCheck>,
    /// Points inside the template's frequency range.
    pub checked: usize,
    /// Every checked point inside both bands.
    pub pass: bool,
    /// Smallest gain margin (dB) and its frequency (Hz).
    pub worst_gain_margin: Option<(f64, f64)>,
    /// Smallest phase margin (deg) and its frequency (Hz).
    pub worst_phase_margin: Option<(f64, f64)>,
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let e = Template::from_toml_str(&toml_with("[0.1, 1.0, 0.5]", "[-1.0, -1.0, -1.0]"))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "freq_hz[2] = 0.5: frequencies must be positive and strictly increasing (previous 1)"
        );
        let e = Template::from_toml_str(&toml_with("[0.1, 1.0, 2.0]", "[-1.0, 1.0, -1.0]"))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "at 1 Hz: gain_lower = 1 is above gain_upper = 0"
        );
        let e = Template::from_toml_str(&toml_with("[0.1, 1.0, 2.0]", "[-1.0, -1.0]")).unwrap_err();
        assert_eq!(e.to_string(), "gain_lower_db has 2 values, freq_hz has 3");
        let e = Template::from_toml_str("name = \"t\"\nfreq_hz = [1.0, 2.0]\n").unwrap_err();
        assert!(
            e.to_string().contains("missing field `gain_lower_db`"),
            "{e}"
        );
        let e = Template::from_csv_str(
            "freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg\n1,0,0,0\n",
            "c",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("missing column 'phase_upper_deg'"),
            "{e}"
        );
        let e = Template::from_csv_str("freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg,phase_upper_deg\n1,0,1,-5,0\n1,0,1,-5,0\n", "c").unwrap_err();
        assert!(e.to_string().contains("freq_hz[1] = 1"), "{e}");
    }

    #[test]
    fn csv_template_reads_and_checks() {
        let text = format!(
            "{PROVISIONAL_MARKER}\nfreq_hz;gain_lower_db;gain_upper_db;phase_lower_deg;phase_upper_deg\n0,1;-1;0,5;-15;0\n10;-14;-2;-100;-30\n"
        );
        let t = Template::from_csv_str(&text, "c").unwrap();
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
