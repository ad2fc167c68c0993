//! Unit conversions between the model's SI and the engineering units of the UI, CLI and
//! files (SPEC §1). The model never calls these; the edges do, and only through here.

/// Pa per bar.
pub const PA_PER_BAR: f64 = 1e5;
/// m³/s per L/min.
pub const M3_S_PER_L_MIN: f64 = 1e-3 / 60.0;
/// N per daN.
pub const N_PER_DAN: f64 = 10.0;

/// bar → Pa.
#[must_use]
pub fn bar_to_pa(bar: f64) -> f64 {
    bar * PA_PER_BAR
}
/// Pa → bar.
#[must_use]
pub fn pa_to_bar(pa: f64) -> f64 {
    pa / PA_PER_BAR
}
/// L/min → m³/s.
#[must_use]
pub fn l_min_to_m3_s(l_min: f64) -> f64 {
    l_min * M3_S_PER_L_MIN
}
/// m³/s → L/min.
#[must_use]
pub fn m3_s_to_l_min(m3_s: f64) -> f64 {
    m3_s / M3_S_PER_L_MIN
}
/// mm → m.
#[must_use]
pub fn mm_to_m(mm: f64) -> f64 {
    mm * 1e-3
}
/// m → mm.
#[must_use]
pub fn m_to_mm(m: f64) -> f64 {
    m * 1e3
}
/// µm → m.
#[must_use]
pub fn um_to_m(um: f64) -> f64 {
    um * 1e-6
}
/// m → µm.
#[must_use]
pub fn m_to_um(m: f64) -> f64 {
    m * 1e6
}
/// mm² → m².
#[must_use]
pub fn mm2_to_m2(mm2: f64) -> f64 {
    mm2 * 1e-6
}
/// m² → mm².
#[must_use]
pub fn m2_to_mm2(m2: f64) -> f64 {
    m2 * 1e6
}
/// cSt → m²/s.
#[must_use]
pub fn cst_to_m2_s(cst: f64) -> f64 {
    cst * 1e-6
}
/// m²/s → cSt.
#[must_use]
pub fn m2_s_to_cst(m2_s: f64) -> f64 {
    m2_s * 1e6
}
/// m/s → mm/s.
#[must_use]
pub fn m_s_to_mm_s(m_s: f64) -> f64 {
    m_s * 1e3
}
/// mm/s → m/s.
#[must_use]
pub fn mm_s_to_m_s(mm_s: f64) -> f64 {
    mm_s * 1e-3
}
/// N → daN.
#[must_use]
pub fn n_to_dan(n: f64) -> f64 {
    n / N_PER_DAN
}
/// daN → N.
#[must_use]
pub fn dan_to_n(dan: f64) -> f64 {
    dan * N_PER_DAN
}

/// A number with `digits` significant digits, without exponent for everyday magnitudes
/// (display helper for reports and the window).
#[must_use]
pub fn format_sig(value: f64, digits: usize) -> String {
    if !value.is_finite() {
        return "—".to_string();
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let magnitude = value.abs().log10().floor();
    if !(-4.0..7.0).contains(&magnitude) {
        return format!("{value:.prec$e}", prec = digits.saturating_sub(1));
    }
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let decimals = (digits as f64 - 1.0 - magnitude).max(0.0) as usize;
    format!("{value:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(format_sig(0.20414, 3), "0.204");
        assert_eq!(format_sig(100.878, 4), "100.9");
        assert_eq!(format_sig(0.001_610_4, 3), "0.00161");
        assert_eq!(format_sig(-1234.6, 3), "-1235");
        assert_eq!(format_sig(0.0, 3), "0");
        assert_eq!(format_sig(f64::NAN, 3), "—");
    }
}
