//! Bode templates (SPEC §9): lower and upper limits of gain and phase vs frequency,
//! piecewise linear in log f; the check of a Bode diagram against them. (Read from TOML
//! or CSV by `io::templates`.)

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

/// Why a set of breakpoints is not a template.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum TemplateError {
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

impl Template {
    /// The shipped provisional default of SPEC §9, for ±1 mm lever input (the table of the
    /// SPEC; `assets/templates/provisional-default.toml` holds the same, to copy from).
    #[must_use]
    pub fn provisional_default() -> Self {
        let row =
            |freq_hz, gain_lower_db, gain_upper_db, phase_lower_deg, phase_upper_deg| Limits {
                freq_hz,
                gain_lower_db,
                gain_upper_db,
                phase_lower_deg,
                phase_upper_deg,
            };
        Self {
            name: "SPEC §9 default template".into(),
            provisional: true,
            amplitude_mm: Some(1.0),
            points: vec![
                row(0.1, -1.0, 0.5, -15.0, 0.0),
                row(1.0, -1.5, 0.5, -30.0, -5.0),
                row(2.0, -3.0, 0.5, -45.0, -8.0),
                row(4.0, -6.0, 0.2, -65.0, -15.0),
                row(6.3, -9.0, -0.8, -80.0, -22.0),
                row(10.0, -14.0, -2.0, -100.0, -30.0),
            ],
        }
    }

    /// A template from its breakpoints, checked.
    ///
    /// # Errors
    /// [`TemplateError`] naming the breakpoint that is wrong.
    pub fn new(
        name: String,
        provisional: bool,
        amplitude_mm: Option<f64>,
        points: Vec<Limits>,
    ) -> Result<Self, TemplateError> {
        let t = Self {
            name,
            provisional,
            amplitude_mm,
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
