//! The closed-loop part of `report` and the table of `valve-designer bode`: in
//! engineering units, JSON with stable keys, CSV or text.

use std::fmt::Write as _;

use serde::Serialize;

use crate::analysis::dynamics::closed_loop::ClosedLoopResult;
use crate::model::closed_loop::ModelKind;
use crate::units::m_to_mm;

/// A value with its frequency, or a dash.
pub(super) fn opt_at(v: Option<f64>, at: Option<f64>, unit: &str) -> String {
    match (v, at) {
        (Some(v), Some(f)) => format!("{v:.2} {unit} at {f:.3} Hz"),
        _ => "—".to_string(),
    }
}

/// Closed-loop part of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodeSummary {
    /// `quasi_static` or `dynamic`.
    pub model: String,
    /// Lever amplitude (mm).
    pub amplitude_mm: f64,
    /// Template name.
    pub template: String,
    /// Whether the template is provisional.
    pub template_provisional: bool,
    /// Every checked point inside the template.
    pub pass: bool,
    /// Smallest gain margin (dB), positive inside.
    pub worst_gain_margin_db: Option<f64>,
    /// Its frequency (Hz).
    pub worst_gain_margin_at_hz: Option<f64>,
    /// Smallest phase margin (deg), positive inside.
    pub worst_phase_margin_deg: Option<f64>,
    /// Its frequency (Hz).
    pub worst_phase_margin_at_hz: Option<f64>,
    /// Small-amplitude response (%).
    pub small_amplitude_pct: f64,
    /// The servo mode of the loop (`bode --mode`, SPEC §15), when one was asked for:
    /// `tandem`, `body1-lost`, `body2-lost` or `seized`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<String>,
    /// The mode and its parameter in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_description: Option<String>,
}

fn model_name(kind: ModelKind) -> String {
    kind.key().to_string()
}

impl BodeSummary {
    /// From a closed-loop result.
    #[must_use]
    pub fn new(r: &ClosedLoopResult) -> Self {
        Self {
            model: model_name(r.model),
            amplitude_mm: m_to_mm(r.amplitude_m),
            template: r.template_name.clone(),
            template_provisional: r.template_provisional,
            pass: r.check.pass,
            worst_gain_margin_db: r.check.worst_gain_margin.map(|w| w.0),
            worst_gain_margin_at_hz: r.check.worst_gain_margin.map(|w| w.1),
            worst_phase_margin_deg: r.check.worst_phase_margin.map(|w| w.0),
            worst_phase_margin_at_hz: r.check.worst_phase_margin.map(|w| w.1),
            small_amplitude_pct: r.small_amplitude_pct,
            mode: None,
            mode_description: None,
        }
    }
}

/// One row of the `bode` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BodeRow {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Gain (dB).
    pub gain_db: f64,
    /// Phase (deg).
    pub phase_deg: f64,
    /// Template gain lower limit there (dB), `null` outside the template.
    pub gain_lower_db: Option<f64>,
    /// Template gain upper limit (dB).
    pub gain_upper_db: Option<f64>,
    /// Template phase lower limit (deg).
    pub phase_lower_deg: Option<f64>,
    /// Template phase upper limit (deg).
    pub phase_upper_deg: Option<f64>,
    /// Inside both bands; `null` outside the template's range.
    pub inside: Option<bool>,
    /// The run settled before the cycle limit.
    pub settled: bool,
}

/// One measured point beside the model (`bode --measured-bode`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeasuredRow {
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Measured gain (dB).
    pub gain_db: f64,
    /// Measured phase (deg).
    pub phase_deg: f64,
    /// The model's gain minus the measured one (dB), linear in log f between the model's
    /// frequencies; `null` outside them.
    pub model_minus_measured_gain_db: Option<f64>,
    /// The model's phase minus the measured one (deg).
    pub model_minus_measured_phase_deg: Option<f64>,
}

/// A measured frequency response beside the model's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeasuredTable {
    /// Its name (file).
    pub name: String,
    /// Its points.
    pub points: Vec<MeasuredRow>,
}

/// The output of `valve-designer bode`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodeTable {
    /// Design name.
    pub design: String,
    /// Summary and verdict.
    pub summary: BodeSummary,
    /// One row per frequency.
    pub points: Vec<BodeRow>,
    /// A measured frequency response beside the model's, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredTable>,
    /// The measured response at the model's frequencies (CSV columns), when given.
    #[serde(skip)]
    measured_at_model: Vec<Option<(f64, f64)>>,
}

impl BodeTable {
    /// From a closed-loop result.
    #[must_use]
    pub fn new(design: &str, r: &ClosedLoopResult) -> Self {
        let points = r
            .points
            .iter()
            .zip(&r.check.rows)
            .map(|(p, c)| BodeRow {
                freq_hz: p.freq_hz,
                gain_db: p.gain_db,
                phase_deg: p.phase_deg,
                gain_lower_db: c.limits.map(|l| l.gain_lower_db),
                gain_upper_db: c.limits.map(|l| l.gain_upper_db),
                phase_lower_deg: c.limits.map(|l| l.phase_lower_deg),
                phase_upper_deg: c.limits.map(|l| l.phase_upper_deg),
                inside: c.pass,
                settled: p.settled,
            })
            .collect();
        Self {
            design: design.to_string(),
            summary: BodeSummary::new(r),
            points,
            measured: None,
            measured_at_model: Vec::new(),
        }
    }

    /// Sets the measured response beside the model's.
    pub fn set_measured(&mut self, m: &crate::analysis::dynamics::measured::MeasuredBode) {
        let model = crate::analysis::dynamics::measured::MeasuredBode {
            name: String::new(),
            freq_hz: self.points.iter().map(|p| p.freq_hz).collect(),
            gain_db: self.points.iter().map(|p| p.gain_db).collect(),
            phase_deg: self.points.iter().map(|p| p.phase_deg).collect(),
            amplitude_mm: None,
        };
        let points = (0..m.freq_hz.len())
            .map(|k| {
                let at = model.at(m.freq_hz[k]);
                MeasuredRow {
                    freq_hz: m.freq_hz[k],
                    gain_db: m.gain_db[k],
                    phase_deg: m.phase_deg[k],
                    model_minus_measured_gain_db: at.map(|(g, _)| g - m.gain_db[k]),
                    model_minus_measured_phase_deg: at.map(|(_, p)| p - m.phase_deg[k]),
                }
            })
            .collect();
        self.measured = Some(MeasuredTable {
            name: m.name.clone(),
            points,
        });
        self.measured_at_model = self.points.iter().map(|p| m.at(p.freq_hz)).collect();
    }

    /// The first non-finite value, if any.
    #[must_use]
    pub fn non_finite_key(&self) -> Option<String> {
        self.points.iter().enumerate().find_map(|(k, p)| {
            [
                ("gain_db", p.gain_db),
                ("phase_deg", p.phase_deg),
                ("freq_hz", p.freq_hz),
            ]
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(key, _)| format!("points[{k}].{key}"))
        })
    }

    /// CSV: a header and one row per frequency (plain RFC 4180); with `comments`, the
    /// verdict first as `#` lines.
    #[must_use]
    pub fn to_csv(&self, comments: bool) -> String {
        let mut out = String::new();
        if comments {
            self.comments(&mut out);
        }
        out.push_str("freq_hz,gain_db,phase_deg,gain_lower_db,gain_upper_db,phase_lower_deg,phase_upper_deg,inside");
        if self.measured.is_some() {
            out.push_str(",measured_gain_db,measured_phase_deg");
        }
        out.push('\n');
        self.rows(&mut out);
        out
    }

    fn comments(&self, out: &mut String) {
        let s = &self.summary;
        let _ = writeln!(out, "# design: {}", self.design);
        let _ = writeln!(
            out,
            "# model: {}, lever amplitude {} mm",
            s.model, s.amplitude_mm
        );
        if let Some(m) = &s.mode_description {
            let _ = writeln!(out, "# mode: {m} (the whole servo, SPEC §15)");
        }
        let _ = writeln!(
            out,
            "# template: {}{}: {}; worst gain margin {}; worst phase margin {}; small-amplitude response {:.1} %",
            s.template,
            if s.template_provisional {
                " (provisional)"
            } else {
                ""
            },
            if s.pass { "PASS" } else { "FAIL" },
            opt_at(s.worst_gain_margin_db, s.worst_gain_margin_at_hz, "dB"),
            opt_at(s.worst_phase_margin_deg, s.worst_phase_margin_at_hz, "deg"),
            s.small_amplitude_pct
        );
    }

    fn rows(&self, out: &mut String) {
        let cell = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.6}"));
        for (k, p) in self.points.iter().enumerate() {
            let _ = write!(
                out,
                "{:.6},{:.6},{:.6},{},{},{},{},{}",
                p.freq_hz,
                p.gain_db,
                p.phase_deg,
                cell(p.gain_lower_db),
                cell(p.gain_upper_db),
                cell(p.phase_lower_deg),
                cell(p.phase_upper_deg),
                p.inside.map_or("", |i| if i { "true" } else { "false" })
            );
            if self.measured.is_some() {
                let m = self.measured_at_model.get(k).copied().flatten();
                let _ = write!(out, ",{},{}", cell(m.map(|v| v.0)), cell(m.map(|v| v.1)));
            }
            out.push('\n');
        }
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a BodeTable always serialises")
    }
}
