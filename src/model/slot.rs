//! Metering slot geometry (SPEC §3): a trapezoid along the stroke, `n` identical slots.

/// Geometry of the metering slots shared by the four edges. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slot {
    /// Number of identical slots `n` (1…4).
    pub count: u32,
    /// Width at the metering edge, small base `a` (m).
    pub small_base_m: f64,
    /// Width at full opening, large base `b` (m). Rectangular slot: `b = a`.
    pub large_base_m: f64,
    /// Slot length along the stroke `h` (m).
    pub length_m: f64,
}

impl Slot {
    /// Large base from the total full-open area of all slots, SPEC E2:
    /// `b = 2·S_max/(n·h) − a`. The caller validates `b ≥ 0`.
    #[must_use]
    pub fn large_base_from_area_m(
        full_open_area_m2: f64,
        count: u32,
        length_m: f64,
        small_base_m: f64,
    ) -> f64 {
        2.0 * full_open_area_m2 / (f64::from(count) * length_m) - small_base_m
    }

    /// Open area of one slot for metering length `s` (m²), SPEC E1:
    /// `A1(s) = a·s + (b − a)·s²/(2h)` for `0 ≤ s ≤ h`, `(a + b)·h/2` beyond.
    #[must_use]
    pub fn single_area_m2(&self, metering_length_m: f64) -> f64 {
        let Self {
            small_base_m: a,
            large_base_m: b,
            length_m: h,
            ..
        } = *self;
        let s = metering_length_m.max(0.0);
        if s <= h {
            a * s + (b - a) * s * s / (2.0 * h)
        } else {
            (a + b) * h / 2.0
        }
    }

    /// Open area of all `n` slots (m²), SPEC E6 `A = n·A1(s)`.
    #[must_use]
    pub fn area_m2(&self, metering_length_m: f64) -> f64 {
        f64::from(self.count) * self.single_area_m2(metering_length_m)
    }

    /// Total full-open area `S_max` of all slots (m²).
    #[must_use]
    pub fn full_open_area_m2(&self) -> f64 {
        self.area_m2(self.length_m)
    }

    /// Hydraulic diameter (m) of one slot open over length `s`, SPEC E3:
    /// mean width `w̄ = A1(s)/s`, `D_h = 2·w̄·s/(w̄ + s)`. Zero when `s = 0`.
    #[must_use]
    pub fn hydraulic_diameter_m(&self, metering_length_m: f64) -> f64 {
        let s = metering_length_m.max(0.0);
        if s == 0.0 {
            return 0.0;
        }
        let mean_width = self.single_area_m2(s) / s;
        2.0 * mean_width * s / (mean_width + s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn trapezoid() -> Slot {
        Slot {
            count: 1,
            small_base_m: 0.8e-3,
            large_base_m: 2.4e-3,
            length_m: 0.93e-3,
        }
    }

    #[test]
    fn large_base_from_area_matches_preset() {
        let b = Slot::large_base_from_area_m(1.488e-6, 1, 0.93e-3, 0.8e-3);
        assert_relative_eq!(b, 2.4e-3, max_relative = 1e-12);
    }

    #[test]
    fn area_is_continuous_at_full_opening_and_saturates() {
        let slot = trapezoid();
        let h = slot.length_m;
        assert_relative_eq!(slot.single_area_m2(h), 1.488e-6, max_relative = 1e-12);
        assert_relative_eq!(
            slot.single_area_m2(h * (1.0 - 1e-12)),
            slot.single_area_m2(h * (1.0 + 1e-12)),
            max_relative = 1e-9
        );
        assert_relative_eq!(slot.single_area_m2(2.0 * h), 1.488e-6, max_relative = 1e-12);
        assert_eq!(slot.single_area_m2(-1.0), 0.0);
    }

    #[test]
    fn rectangle_hydraulic_diameter_is_the_rectangle_formula() {
        let slot = Slot {
            count: 2,
            small_base_m: 1.0e-3,
            large_base_m: 1.0e-3,
            length_m: 1e-3,
        };
        let s = 0.1e-3;
        assert_relative_eq!(
            slot.hydraulic_diameter_m(s),
            2.0 * 1.0e-3 * s / (1.0e-3 + s),
            max_relative = 1e-12
        );
        assert_relative_eq!(slot.area_m2(s), 2.0 * 1.0e-3 * s, max_relative = 1e-12);
    }
}
