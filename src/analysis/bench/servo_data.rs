//! What a servo bench measures (SPEC §17, the study's Tables 14–15): rod speeds at held
//! openings (or lever positions), with a load or none, with both bodies of a tandem
//! driving or one alone; and a time response of the rod to a lever signal.

use super::data_check::{DataError, Table};

/// Which bodies drive on a row (the `body` column: 0 both, 1 body 1 alone, 2 body 2
/// alone). A body alone is the other's circuit off (SPEC §13): its seals still rub.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bodies {
    /// Both bodies pressurised (a tandem as it flies); a single-body servo's only case.
    Both,
    /// Body 1 alone, body 2's circuit off.
    Body1,
    /// Body 2 alone, body 1's circuit off.
    Body2,
}

impl Bodies {
    /// The `body` column's code: 0, 1 or 2.
    #[must_use]
    pub fn from_code(v: f64) -> Option<Self> {
        match v {
            0.0 => Some(Self::Both),
            1.0 => Some(Self::Body1),
            2.0 => Some(Self::Body2),
            _ => None,
        }
    }

    /// Its code in the `body` column.
    #[must_use]
    pub fn code(self) -> u8 {
        match self {
            Self::Both => 0,
            Self::Body1 => 1,
            Self::Body2 => 2,
        }
    }

    /// Short text.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Both => "both bodies",
            Self::Body1 => "body 1 alone",
            Self::Body2 => "body 2 alone",
        }
    }
}

/// The bench's input axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServoAxis {
    /// Spool opening in % of `x_max` (`opening_pct`): the lever ratio does not enter.
    OpeningPct,
    /// Lever input (`lever_mm`): the spool opening is `lever / G`, stopped at ±x_max.
    LeverMm,
}

impl ServoAxis {
    /// The CSV column.
    #[must_use]
    pub fn column(self) -> &'static str {
        match self {
            Self::OpeningPct => "opening_pct",
            Self::LeverMm => "lever_mm",
        }
    }

    /// The unit of its values.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::OpeningPct => "%",
            Self::LeverMm => "mm",
        }
    }
}

/// Rod speeds measured on a servo bench, one row per held input.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoSpeeds {
    /// Name (the file's).
    pub name: String,
    /// Each row's line in the file.
    pub line: Vec<usize>,
    /// What the input column is.
    pub axis: ServoAxis,
    /// Each row's input, in the axis' unit (% or mm).
    pub input: Vec<f64>,
    /// Each row's rod speed (m/s), positive extension.
    pub speed_m_s: Vec<f64>,
    /// Each row's load (N, positive opposes extension); `None`: no load column (0 N).
    pub load_n: Option<Vec<f64>>,
    /// Each row's driving bodies; `None`: no `body` column (both).
    pub bodies: Option<Vec<Bodies>>,
}

impl ServoSpeeds {
    /// Rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.speed_m_s.len()
    }

    /// No rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.speed_m_s.is_empty()
    }

    /// Row `k`'s load (N).
    #[must_use]
    pub fn load_at(&self, k: usize) -> f64 {
        self.load_n.as_ref().map_or(0.0, |l| l[k])
    }

    /// Row `k`'s driving bodies.
    #[must_use]
    pub fn bodies_at(&self, k: usize) -> Bodies {
        self.bodies.as_ref().map_or(Bodies::Both, |b| b[k])
    }

    /// Row `k`'s spool opening (m) for a stroke `x_max_m` and a lever ratio `G`.
    #[must_use]
    pub fn opening_m(&self, k: usize, x_max_m: f64, lever_ratio: f64) -> f64 {
        match self.axis {
            ServoAxis::OpeningPct => self.input[k] / 100.0 * x_max_m,
            ServoAxis::LeverMm => (self.input[k] * 1e-3 / lever_ratio).clamp(-x_max_m, x_max_m),
        }
    }

    /// Checks the fields built in code (the reader's checks): at least 2 rows, one
    /// value of each field per row, finite values, `opening_pct` within ±100 %.
    ///
    /// # Errors
    /// [`DataError`] naming the field, the row's value and what is allowed.
    pub fn validate(&self) -> Result<(), DataError> {
        let data = format!("servo speeds '{}'", self.name);
        let t = Table {
            data: &data,
            rows_field: "speed_m_s",
            rows: self.speed_m_s.len(),
        };
        t.at_least(2)?;
        t.finite("speed_m_s", &self.speed_m_s)?;
        t.one_per_row("line", self.line.len())?;
        t.finite("input", &self.input)?;
        if let Some(load) = &self.load_n {
            t.finite("load_n", load)?;
        }
        if let Some(bodies) = &self.bodies {
            t.one_per_row("bodies", bodies.len())?;
        }
        if self.axis == ServoAxis::OpeningPct {
            t.within("input", &self.input, (-100.0, 100.0), "% (opening_pct)")?;
        }
        Ok(())
    }

    /// The configurations the rows hold, in first-seen order.
    #[must_use]
    pub fn configurations(&self) -> Vec<Bodies> {
        let mut seen = Vec::new();
        for k in 0..self.len() {
            let b = self.bodies_at(k);
            if !seen.contains(&b) {
                seen.push(b);
            }
        }
        seen
    }
}

/// A time response measured on the servo bench: the lever signal and the rod's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredResponse {
    /// Name (the file's).
    pub name: String,
    /// Each row's line in the file.
    pub line: Vec<usize>,
    /// Times (s), strictly increasing.
    pub t_s: Vec<f64>,
    /// Lever input (m).
    pub lever_m: Vec<f64>,
    /// Rod (body) position (m).
    pub rod_m: Vec<f64>,
}

/// The shortest step between a time response's samples (s): 1 µs, a 1 MHz sampling.
pub const MIN_SAMPLE_STEP_S: f64 = 1e-6;

/// The longest time response (s) from its first sample to its last.
pub const MAX_RESPONSE_S: f64 = 100.0;

impl MeasuredResponse {
    /// Checks the fields built in code: at least 2 samples, one value of each field per
    /// time, finite values, times increasing by at least [`MIN_SAMPLE_STEP_S`] over at
    /// most [`MAX_RESPONSE_S`].
    ///
    /// # Errors
    /// [`DataError`] naming the field, the sample's value and what is allowed.
    pub fn validate(&self) -> Result<(), DataError> {
        let data = format!("time response '{}'", self.name);
        let t = Table {
            data: &data,
            rows_field: "t_s",
            rows: self.t_s.len(),
        };
        t.at_least(2)?;
        t.one_per_row("line", self.line.len())?;
        t.increasing("t_s", &self.t_s, MIN_SAMPLE_STEP_S, "s")?;
        let t0 = self.t_s[0];
        t.within(
            "t_s",
            &self.t_s,
            (t0, t0 + MAX_RESPONSE_S),
            "s (the first sample's time + 100 s at most)",
        )?;
        t.finite("lever_m", &self.lever_m)?;
        t.finite("rod_m", &self.rod_m)
    }

    /// Where the lever and the rod rest before the lever moves (m): their means over the
    /// samples until the lever first leaves its first value by more than 1 % of its
    /// range (the first sample alone when it moves at once).
    #[must_use]
    pub fn rest(&self) -> (f64, f64) {
        let (lo, hi) = self
            .lever_m
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let Some(&first) = self.lever_m.first() else {
            return (0.0, self.rod_m.first().copied().unwrap_or(0.0));
        };
        let n = self
            .lever_m
            .iter()
            .position(|x| (x - first).abs() > 0.01 * (hi - lo))
            .unwrap_or(self.lever_m.len())
            .max(1);
        // Each mean over its own samples when the fields disagree (see `validate`).
        let mean = |v: &[f64]| {
            let v = &v[..n.min(v.len())];
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        (mean(&self.lever_m), mean(&self.rod_m))
    }
}
