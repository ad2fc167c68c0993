//! The reachable domain (SPEC §15, E17) as text and JSON, in engineering units.

use std::fmt::Write as _;

use crate::analysis::dynamics::reachable::{BoundaryPoint, Reachable};

/// What `reachable` prints: the asymptotes at the frequencies asked and, when found, the
/// dynamic model's boundary at the same frequencies.
pub struct Domain<'a> {
    /// The design's name.
    pub design_name: &'a str,
    /// The asymptotes.
    pub reachable: &'a Reachable,
    /// The frequencies of the table (Hz).
    pub freqs_hz: &'a [f64],
    /// The dynamic model's boundary, one point per frequency.
    pub boundary: Option<&'a [BoundaryPoint]>,
}

impl Domain<'_> {
    /// The JSON: the limits, `max_amplitude_mm` as `[freq_hz, amplitude_mm]` and, when
    /// found, `boundary` (one object per frequency).
    #[must_use]
    pub fn to_json(&self) -> serde_json::Value {
        let r = self.reachable;
        let max: Vec<[f64; 2]> = self
            .freqs_hz
            .iter()
            .map(|&f| [f, 1e3 * r.max_amplitude_m(f)])
            .collect();
        let mut v = serde_json::json!({
            "design": self.design_name,
            "position_limit_mm": 1e3 * r.position_limit_m,
            "speed_limit_mm_s": 1e3 * r.speed_limit_m_s,
            "extension_speed_mm_s": 1e3 * r.speeds_m_s.0,
            "retraction_speed_mm_s": 1e3 * r.speeds_m_s.1,
            "acceleration_limit_m_s2": r.acceleration_limit_m_s2,
            "drive_force_extension_n": r.drive_forces_n.0,
            "drive_force_retraction_n": r.drive_forces_n.1,
            "mass_kg": r.mass_kg,
            "low_amplitude_limit_mm": 1e3 * r.low_amplitude_limit_m,
            "hydraulic_stiffness_n_m": r.hydraulic_stiffness_n_m,
            "natural_frequency_hz": r.natural_frequency_hz,
            "max_amplitude_mm": max,
        });
        if let Some(b) = self.boundary {
            v["boundary"] = b
                .iter()
                .map(|p| {
                    serde_json::json!({
                        "freq_hz": p.freq_hz,
                        "amplitude_mm": 1e3 * p.amplitude_m,
                        "input_amplitude_mm": 1e3 * p.input_amplitude_m,
                        "stroke_limited": p.stroke_limited,
                    })
                })
                .collect();
        }
        v
    }

    /// The text: the limits, then one row per frequency with the largest amplitude,
    /// which limit sets it and, when found, the dynamic model's boundary.
    #[must_use]
    pub fn to_text(&self) -> String {
        let r = self.reachable;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Reachable domain of {} (SPEC §15, E17)",
            self.design_name
        );
        let _ = writeln!(
            s,
            "  position limit L          {:>10.3} mm     (half stroke)",
            1e3 * r.position_limit_m
        );
        let _ = writeln!(
            s,
            "  speed limit v_lim         {:>10.2} mm/s   (extension {:.2}, retraction {:.2} mm/s at full opening)",
            1e3 * r.speed_limit_m_s,
            1e3 * r.speeds_m_s.0,
            1e3 * r.speeds_m_s.1
        );
        let _ = writeln!(
            s,
            "  acceleration limit a_lim  {:>10.2} m/s²   (drive forces {:.0} / {:.0} N on {:.2} kg)",
            r.acceleration_limit_m_s2, r.drive_forces_n.0, r.drive_forces_n.1, r.mass_kg
        );
        let _ = writeln!(
            s,
            "  low-amplitude limit A_min {:>10.4} mm     (half the dead stroke at the lever)",
            1e3 * r.low_amplitude_limit_m
        );
        let _ = writeln!(
            s,
            "  natural frequency f_h     {:>10.2} Hz     (k_h {:.3e} N/m)",
            r.natural_frequency_hz, r.hydraulic_stiffness_n_m
        );
        let header = if self.boundary.is_some() {
            "  freq_hz  max_amplitude_mm  set by        dynamic_boundary_mm"
        } else {
            "  freq_hz  max_amplitude_mm  set by"
        };
        let _ = writeln!(s, "{header}");
        for (k, &f) in self.freqs_hz.iter().enumerate() {
            let a = r.max_amplitude_m(f);
            let _ = write!(
                s,
                "  {f:>7.3}  {:>16.4}  {:<12}",
                1e3 * a,
                r.limit_at(f).label()
            );
            if let Some(p) = self.boundary.and_then(|b| b.get(k)) {
                let _ = write!(
                    s,
                    "  {:>19.4}{}",
                    1e3 * p.amplitude_m,
                    if p.stroke_limited { " (stroke)" } else { "" }
                );
            }
            let _ = writeln!(s);
        }
        s
    }
}
