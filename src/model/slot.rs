//! Metering slot geometry (SPEC §3): a trapezoid along the stroke, `n` identical slots,
//! or a general piecewise-linear profile (SPEC §14).

/// Most vertices of a profile slot (SPEC §14: 2…9).
pub const MAX_PROFILE_VERTICES: usize = 9;

/// A piecewise-linear slot profile, SPEC §14: the width `w_j` at `s_j` along the stroke,
/// `0 = s_0 < … < s_m = h`, linear between. SI units; fixed capacity so that a slot stays
/// `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    len: usize,
    s_m: [f64; MAX_PROFILE_VERTICES],
    w_m: [f64; MAX_PROFILE_VERTICES],
}

impl Profile {
    /// The profile through `vertices` `(s, w)` (m), which the caller validated (2…9
    /// vertices, `s` strictly increasing from 0, `w ≥ 0`). Extra vertices are dropped.
    #[must_use]
    pub fn new(vertices: &[(f64, f64)]) -> Self {
        let len = vertices.len().min(MAX_PROFILE_VERTICES);
        let mut s_m = [0.0; MAX_PROFILE_VERTICES];
        let mut w_m = [0.0; MAX_PROFILE_VERTICES];
        for (k, (s, w)) in vertices.iter().take(len).enumerate() {
            s_m[k] = *s;
            w_m[k] = *w;
        }
        Self { len, s_m, w_m }
    }

    /// The vertices `(s, w)` (m).
    pub fn vertices(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        (0..self.len).map(|k| (self.s_m[k], self.w_m[k]))
    }

    /// Slot length `h = s_m` (m).
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.s_m[self.len.max(1) - 1]
    }

    /// Width at `s` (m), linear between the vertices, the last width beyond `h`.
    #[must_use]
    pub fn width_m(&self, s: f64) -> f64 {
        let n = self.len;
        if n == 0 {
            return 0.0;
        }
        if s <= self.s_m[0] {
            return self.w_m[0];
        }
        for j in 0..n - 1 {
            if s <= self.s_m[j + 1] {
                let t = (s - self.s_m[j]) / (self.s_m[j + 1] - self.s_m[j]);
                return self.w_m[j] + t * (self.w_m[j + 1] - self.w_m[j]);
            }
        }
        self.w_m[n - 1]
    }

    /// Open area `A1(s) = ∫_0^min(s,h) w` (m²), SPEC §14: closed form per segment, the
    /// same expression as E1 on each (so a two-vertex profile is E1 exactly).
    #[must_use]
    pub fn area_m2(&self, s: f64) -> f64 {
        let s = s.max(0.0);
        let mut area = 0.0;
        for j in 0..self.len.saturating_sub(1) {
            let (s0, s1) = (self.s_m[j], self.s_m[j + 1]);
            let (w0, w1) = (self.w_m[j], self.w_m[j + 1]);
            let l = s1 - s0;
            let t = (s - s0).min(l);
            if t <= 0.0 {
                break;
            }
            area += w0 * t + (w1 - w0) * t * t / (2.0 * l);
        }
        area
    }
}

/// The area of a trapezoid of parallel sides `a`, `b` and height `h`: SPEC E1 at full
/// opening `(a + b)·h/2`, one slot (or one segment of a profile, §14), in any one length
/// unit. The model's areas and the design file's `S_max` both use it.
#[must_use]
pub fn trapezoid_area(a: f64, b: f64, h: f64) -> f64 {
    (a + b) * h / 2.0
}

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
    /// A general profile (SPEC §14); `None`: the trapezoid `a`, `b`, `h`. With a profile,
    /// `a`, `b` and `h` are its first width, last width and length.
    pub profile: Option<Profile>,
}

impl Slot {
    /// Large base from the total full-open area of all slots, SPEC E2:
    /// `b = 2·S_max/(n·h) − a`, in any one length unit (m and m² in the model, mm and mm²
    /// in the design file: E2 is homogeneous). The caller validates `b ≥ 0`.
    #[must_use]
    pub fn large_base_from_area(
        full_open_area: f64,
        count: u32,
        length: f64,
        small_base: f64,
    ) -> f64 {
        2.0 * full_open_area / (f64::from(count) * length) - small_base
    }

    /// The slot given by a profile (SPEC §14), `n` of them.
    #[must_use]
    pub fn from_profile(count: u32, profile: Profile) -> Self {
        let first = profile.vertices().next().map_or(0.0, |(_, w)| w);
        let last = profile.vertices().last().map_or(0.0, |(_, w)| w);
        Self {
            count,
            small_base_m: first,
            large_base_m: last,
            length_m: profile.length_m(),
            profile: Some(profile),
        }
    }

    /// Open area of one slot for metering length `s` (m²), SPEC E1 (or §14 for a
    /// profile):
    /// `A1(s) = a·s + (b − a)·s²/(2h)` for `0 ≤ s ≤ h`, `(a + b)·h/2` beyond.
    #[must_use]
    pub fn single_area_m2(&self, metering_length_m: f64) -> f64 {
        if let Some(p) = &self.profile {
            return p.area_m2(metering_length_m);
        }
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
            trapezoid_area(a, b, h)
        }
    }

    /// Width of one slot at metering length `s` (m), the integrand of SPEC E1 (or the
    /// profile's, §14): `w(s) = a + (b − a)·s/h` for `0 ≤ s ≤ h`, `b` beyond.
    #[must_use]
    pub fn width_m(&self, metering_length_m: f64) -> f64 {
        if let Some(p) = &self.profile {
            return p.width_m(metering_length_m);
        }
        let s = metering_length_m.clamp(0.0, self.length_m);
        self.small_base_m + (self.large_base_m - self.small_base_m) * s / self.length_m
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
            profile: None,
        }
    }

    #[test]
    fn large_base_from_area_matches_preset() {
        let b = Slot::large_base_from_area(1.488e-6, 1, 0.93e-3, 0.8e-3);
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
            profile: None,
        };
        let s = 0.1e-3;
        assert_relative_eq!(
            slot.hydraulic_diameter_m(s),
            2.0 * 1.0e-3 * s / (1.0e-3 + s),
            max_relative = 1e-12
        );
        assert_relative_eq!(slot.area_m2(s), 2.0 * 1.0e-3 * s, max_relative = 1e-12);
    }

    #[test]
    fn a_two_vertex_profile_is_the_trapezoid_exactly() {
        let t = trapezoid();
        let p = Slot::from_profile(1, Profile::new(&[(0.0, 0.8e-3), (0.93e-3, 2.4e-3)]));
        for k in 0..=200 {
            let s = 1.2e-3 * f64::from(k) / 200.0;
            assert_eq!(p.single_area_m2(s), t.single_area_m2(s), "at {s}");
            assert_eq!(
                p.hydraulic_diameter_m(s),
                t.hydraulic_diameter_m(s),
                "at {s}"
            );
        }
        assert_eq!(p.full_open_area_m2(), t.full_open_area_m2());
    }

    #[test]
    fn profile_area_is_the_integral_of_the_width() {
        let p = Profile::new(&[
            (0.0, 0.8e-3),
            (0.4e-3, 1.5e-3),
            (0.6e-3, 0.2e-3),
            (0.93e-3, 2.4e-3),
        ]);
        // Trapezoid rule on a fine grid of the (piecewise-linear) width is exact per segment.
        let n = 9300;
        let h = 0.93e-3;
        let mut area = 0.0;
        for k in 0..n {
            let (s0, s1) = (
                h * f64::from(k) / f64::from(n),
                h * f64::from(k + 1) / f64::from(n),
            );
            area += 0.5 * (p.width_m(s0) + p.width_m(s1)) * (s1 - s0);
            if k % 930 == 929 {
                assert_relative_eq!(p.area_m2(s1), area, max_relative = 1e-9);
            }
        }
        // Increasing in s (widths ≥ 0), continuous and saturating at h.
        let mut previous = 0.0;
        for k in 0..=200 {
            let a = p.area_m2(h * f64::from(k) / 200.0);
            assert!(a >= previous, "at {k}");
            previous = a;
        }
        assert_relative_eq!(p.area_m2(h), p.area_m2(2.0 * h), max_relative = 1e-15);
        assert_relative_eq!(
            p.area_m2(0.4e-3 - 1e-15),
            p.area_m2(0.4e-3 + 1e-15),
            max_relative = 1e-9
        );
        assert_eq!(p.area_m2(-1.0), 0.0);
    }
}
