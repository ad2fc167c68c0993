//! A measured frequency response (SPEC §15): the existing servo's or a prototype's Bode
//! points, drawn beside the model's, and the template's lower limit built from it (the
//! source study builds its lower limit from the existing servo's response).

use super::templates::{Limits, Template, TemplateError};

/// Measured Bode points, increasing frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredBode {
    /// Where it came from (the file name).
    pub name: String,
    /// Frequencies (Hz), strictly increasing.
    pub freq_hz: Vec<f64>,
    /// Gains (dB).
    pub gain_db: Vec<f64>,
    /// Phases (deg).
    pub phase_deg: Vec<f64>,
    /// The lever amplitude of each point (mm), when measured.
    pub amplitude_mm: Option<Vec<f64>>,
}

impl MeasuredBode {
    /// `(gain_db, phase_deg)` at `freq_hz`, linear in log10 f between the measured
    /// points; `None` outside them.
    #[must_use]
    pub fn at(&self, freq_hz: f64) -> Option<(f64, f64)> {
        let f = &self.freq_hz;
        let (first, last) = (*f.first()?, *f.last()?);
        if !(first..=last).contains(&freq_hz) {
            return None;
        }
        if f.len() == 1 {
            // One point: `freq_hz` is it.
            return Some((*self.gain_db.first()?, *self.phase_deg.first()?));
        }
        let k = f.partition_point(|q| *q < freq_hz).clamp(1, f.len() - 1);
        let t = (freq_hz.log10() - f[k - 1].log10()) / (f[k].log10() - f[k - 1].log10());
        let lerp = |v: &[f64]| v[k - 1] + t * (v[k] - v[k - 1]);
        Some((lerp(&self.gain_db), lerp(&self.phase_deg)))
    }
}

/// `template` with its lower limits taken from `measured`: one breakpoint at each
/// measured frequency inside the template's range, the measured gain and phase as the
/// lower limits, the template's upper limits there kept.
///
/// # Errors
/// [`TemplateError`]: fewer than two measured points inside the template's range, or a
/// measured value above the template's upper limit (named with its frequency).
pub fn template_with_lower_from(
    template: &Template,
    measured: &MeasuredBode,
) -> Result<Template, TemplateError> {
    let points: Vec<Limits> = measured
        .freq_hz
        .iter()
        .zip(measured.gain_db.iter().zip(&measured.phase_deg))
        .filter_map(|(&f, (&g, &p))| {
            template.limits_at(f).map(|l| Limits {
                freq_hz: f,
                gain_lower_db: g,
                phase_lower_deg: p,
                ..l
            })
        })
        .collect();
    Template::new(
        format!(
            "{} with the lower limit from {}",
            template.name, measured.name
        ),
        template.provisional,
        template.amplitude_mm,
        points,
    )
}
