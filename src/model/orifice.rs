//! Orifice model of the metering edges (SPEC §4, Attar–Maré with rounded edge and radial
//! clearance) and the flow law shared with the restriction (SPEC E7–E9).

use super::fluid::Fluid;
use super::slot::Slot;

/// The four metering edges of the 4-way bridge, in file order a, b, c, d (SPEC §1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// Chamber 1 → return, opens for X < 0.
    A = 0,
    /// Supply → chamber 1, opens for X > 0.
    B = 1,
    /// Supply → chamber 2, opens for X < 0.
    C = 2,
    /// Chamber 2 → return, opens for X > 0.
    D = 3,
}

impl Edge {
    /// All edges in file order.
    pub const ALL: [Self; 4] = [Self::A, Self::B, Self::C, Self::D];

    /// Sign factor ε (SPEC §1): +1 for b and d, −1 for a and c.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Self::B | Self::D => 1.0,
            Self::A | Self::C => -1.0,
        }
    }

    /// Lower-case letter used in files and the UI.
    #[must_use]
    pub fn letter(self) -> char {
        ['a', 'b', 'c', 'd'][self as usize]
    }
}

/// Pressure-independent coefficients of one orifice at one geometry. With them the flow
/// law E7–E9 needs only the pressure drop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OrificeCoeffs {
    /// `C_q·A/(1 + K_g·L)` (m²): the fully turbulent effective area, SPEC E8–E9.
    pub effective_area_m2: f64,
    /// `2·D_h/(ν·λ_t)` (s/m): so that `2λ/λ_t = transition_s_m·sqrt(2|Δp|/ρ)`, SPEC E7–E8.
    pub transition_s_m: f64,
}

/// One arm of the bridge, SPEC E14: the primary stage's orifice and, with a back-up
/// (safety) stage, its orifice in parallel at the same pressure drop. Both flows are
/// continuous and monotone in Δp, so their sum is too and the bridge solvers hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmCoeffs {
    /// The main spool's edge in the back-up spool (primary stage, SPEC §4).
    pub primary: OrificeCoeffs,
    /// The back-up spool's edge in the sleeve (safety stage), when there is one.
    pub safety: Option<OrificeCoeffs>,
}

impl ArmCoeffs {
    /// An arm with no safety stage.
    #[must_use]
    pub fn single(primary: OrificeCoeffs) -> Self {
        Self {
            primary,
            safety: None,
        }
    }

    /// Flow of the arm, SPEC E14: `Q_i = Q_i,primary + Q_i,safety` at the same Δp.
    #[must_use]
    pub fn flow(&self, pressure_drop_pa: f64, density_kg_m3: f64) -> OrificeFlow {
        let p = self.primary.flow(pressure_drop_pa, density_kg_m3);
        match self.safety {
            Some(s) => {
                let q = s.flow(pressure_drop_pa, density_kg_m3);
                OrificeFlow {
                    flow_m3_s: p.flow_m3_s + q.flow_m3_s,
                    conductance_m3_s_pa: p.conductance_m3_s_pa + q.conductance_m3_s_pa,
                }
            }
            None => p,
        }
    }

    /// The arm's fully turbulent effective area (m²): both stages'.
    #[must_use]
    pub fn effective_area_m2(&self) -> f64 {
        self.primary.effective_area_m2 + self.safety.map_or(0.0, |s| s.effective_area_m2)
    }
}

/// Flow through an orifice and its derivative with respect to the pressure drop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OrificeFlow {
    /// Volume flow in the direction of the pressure drop (m³/s).
    pub flow_m3_s: f64,
    /// `dQ/dΔp` (m³/s/Pa), finite and ≥ 0 everywhere, including Δp = 0.
    pub conductance_m3_s_pa: f64,
}

/// Argument of tanh beyond which tanh(x) == 1 in f64.
const TANH_SATURATION: f64 = 19.5;

/// `tanh(x)` for `x ≥ 0` (E8's `tanh(2λ/λ_t)`), within 3 ulp of libm's `tanh` (tested)
/// at a fraction of its cost: the Monte Carlo's bridge solves call it most.
/// - Past ½: `(1 − e)/(1 + e)`, `e = exp(−2x)`, one `exp`.
/// - Up to ½, where that form loses digits: the \[9/8\] Padé approximant of Lambert's
///   continued fraction, `x·P(x²)/Q(x²)`, whose truncation error is below 2e-22 relative
///   there (what remains is the rounding of two short Horner chains and a division).
fn tanh_of_nonnegative(x: f64) -> f64 {
    if x > 0.5 {
        let e = (-2.0 * x).exp();
        (1.0 - e) / (1.0 + e)
    } else {
        let x2 = x * x;
        let p = (((x2 + 990.0) * x2 + 135_135.0) * x2 + 4_729_725.0) * x2 + 34_459_425.0;
        let q = (((45.0 * x2 + 13_860.0) * x2 + 945_945.0) * x2 + 16_216_200.0) * x2 + 34_459_425.0;
        x * p / q
    }
}

impl OrificeCoeffs {
    /// Flow law, SPEC E7–E9: `Q = C_qi·A·u·sign(Δp)` with `u = sqrt(2|Δp|/ρ)` and
    /// `C_qi = C_q·tanh(2λ/λ_t)/(1 + K_g·L)`, `λ = D_h·u/ν`. Laminar (linear in Δp) for small
    /// flow numbers, turbulent (∝ sqrt Δp) for large ones; continuous and monotone in Δp.
    #[must_use]
    pub fn flow(&self, pressure_drop_pa: f64, density_kg_m3: f64) -> OrificeFlow {
        let Self {
            effective_area_m2: c0,
            transition_s_m: k,
        } = *self;
        if c0 <= 0.0 {
            return OrificeFlow::default();
        }
        let velocity = (2.0 * pressure_drop_pa.abs() / density_kg_m3).sqrt();
        let arg = k * velocity;
        let (t, sech2) = if arg > TANH_SATURATION {
            (1.0, 0.0)
        } else {
            let t = tanh_of_nonnegative(arg);
            (t, 1.0 - t * t)
        };
        // dQ/d|Δp| = c0·(k·sech² + tanh/u)/ρ; tanh(k·u)/u → k as u → 0.
        let tanh_over_u = if velocity > 0.0 { t / velocity } else { k };
        OrificeFlow {
            flow_m3_s: (c0 * t * velocity).copysign(pressure_drop_pa),
            conductance_m3_s_pa: c0 * (k * sech2 + tanh_over_u) / density_kg_m3,
        }
    }
}

/// Metering-edge geometry and flow constants: the valve part of the model. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Valve {
    /// Slot geometry of chamber 1's edges a and b, and of all four edges when
    /// `chamber2_slot` is `None`.
    pub slot: Slot,
    /// Chamber 2's own slot, metering edges c and d: the adapted valve, SPEC E20.
    pub chamber2_slot: Option<Slot>,
    /// Effective overlap `u_i` per edge a, b, c, d (m); positive overlap, negative underlap.
    pub overlap_m: [f64; 4],
    /// Rounded-edge radius `r_i` per edge a, b, c, d (m).
    pub radius_m: [f64; 4],
    /// Diametral spool/sleeve clearance `c_d` (m); the radial clearance is `c_d/2`.
    pub diametral_clearance_m: f64,
    /// Limit flow coefficient `C_q`.
    pub cq: f64,
    /// Transition flow number `λ_t`.
    pub lambda_t: f64,
    /// Maximum spool opening `x_max` (m).
    pub x_max_m: f64,
}

/// Geometry of one edge at one spool opening (SPEC E4–E6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeGeometry {
    /// Metering opening `x_i = ε_i·X − u_i` (m), SPEC E4.
    pub opening_m: f64,
    /// Metering length `s_i` (m), SPEC E5.
    pub metering_length_m: f64,
    /// Open area `A_i = n·A1(s_i)` (m²), SPEC E6.
    pub area_m2: f64,
    /// Hydraulic diameter `D_hi` (m), SPEC E6 with E3.
    pub hydraulic_diameter_m: f64,
    /// Covered length `L_i = max(−x_i, 0)` (m).
    pub covered_length_m: f64,
}

impl Valve {
    /// Radial clearance `c = c_d/2` (m).
    #[must_use]
    pub fn radial_clearance_m(&self) -> f64 {
        self.diametral_clearance_m / 2.0
    }

    /// Apparent (flank-to-flank, measured) overlap of an edge (m), SPEC E10:
    /// effective overlap + 2·r.
    #[must_use]
    pub fn apparent_overlap_m(&self, edge: Edge) -> f64 {
        self.overlap_m[edge as usize] + 2.0 * self.radius_m[edge as usize]
    }

    /// Metering length (m) of an edge with metering opening `x` (m) and radius `r` (m),
    /// SPEC E5: `sqrt(x² + (2r + c)²) − 2r` if `x > 0`, else the radial clearance `c`.
    #[must_use]
    pub fn metering_length_m(&self, opening_m: f64, radius_m: f64) -> f64 {
        let c = self.radial_clearance_m();
        if opening_m > 0.0 {
            opening_m.hypot(2.0 * radius_m + c) - 2.0 * radius_m
        } else {
            c
        }
    }

    /// The slot that meters `edge`, SPEC E20: chamber 2's own slot for c and d when the
    /// valve has one, else the shared slot.
    #[must_use]
    pub fn slot_of(&self, edge: Edge) -> &Slot {
        match (edge, &self.chamber2_slot) {
            (Edge::C | Edge::D, Some(s)) => s,
            _ => &self.slot,
        }
    }

    /// Full-open area of one edge of chamber 1 and of chamber 2, all slots (m²): equal
    /// unless the valve is adapted (SPEC E20).
    #[must_use]
    pub fn full_open_areas_m2(&self) -> [f64; 2] {
        [
            self.slot.full_open_area_m2(),
            self.slot_of(Edge::C).full_open_area_m2(),
        ]
    }

    /// Geometry of one edge at spool opening `X` (m), SPEC E4–E6, through its chamber's
    /// slot (E20).
    #[must_use]
    pub fn edge_geometry(&self, edge: Edge, spool_opening_m: f64) -> EdgeGeometry {
        let i = edge as usize;
        let opening_m = edge.sign() * spool_opening_m - self.overlap_m[i];
        let metering_length_m = self.metering_length_m(opening_m, self.radius_m[i]);
        let slot = self.slot_of(edge);
        EdgeGeometry {
            opening_m,
            metering_length_m,
            area_m2: slot.area_m2(metering_length_m),
            hydraulic_diameter_m: slot.hydraulic_diameter_m(metering_length_m),
            covered_length_m: (-opening_m).max(0.0),
        }
    }

    /// Orifice coefficients of one edge at spool opening `X` (m): SPEC E4–E8 up to the
    /// pressure drop (laminar length constant `K_g = 64·C_q/(D_h·λ_t)`).
    #[must_use]
    pub fn edge_coeffs(&self, edge: Edge, spool_opening_m: f64, fluid: &Fluid) -> OrificeCoeffs {
        let g = self.edge_geometry(edge, spool_opening_m);
        if g.area_m2 <= 0.0 || g.hydraulic_diameter_m <= 0.0 {
            return OrificeCoeffs::default();
        }
        let laminar_length_per_m = 64.0 * self.cq / (g.hydraulic_diameter_m * self.lambda_t);
        OrificeCoeffs {
            effective_area_m2: self.cq * g.area_m2
                / (1.0 + laminar_length_per_m * g.covered_length_m),
            transition_s_m: 2.0 * g.hydraulic_diameter_m / (fluid.viscosity_m2_s * self.lambda_t),
        }
    }

    /// Coefficients of the four edges a, b, c, d at spool opening `X` (m).
    #[must_use]
    pub fn bridge_coeffs(&self, spool_opening_m: f64, fluid: &Fluid) -> [OrificeCoeffs; 4] {
        Edge::ALL.map(|e| self.edge_coeffs(e, spool_opening_m, fluid))
    }
}

#[cfg(test)]
mod tests {
    /// The fast tanh against libm's over 0…19.5 (and densely over the Padé's 0…½, with
    /// its tiny arguments): within 3 ulp (relative 7e-16).
    #[test]
    fn fast_tanh_matches_libm() {
        let mut worst: f64 = 0.0;
        let tiny = (0..=400).map(|k| 1e-300 * 10f64.powf(f64::from(k) * 0.75));
        let dense = (0..=500_000).map(|k| f64::from(k) * 1e-6);
        let wide = (0..=195_000).map(|k| f64::from(k) * 1e-4);
        for x in tiny.filter(|&x| x < 0.5).chain(dense).chain(wide) {
            let (fast, libm) = (super::tanh_of_nonnegative(x), x.tanh());
            if libm > 0.0 {
                worst = worst.max(((fast - libm) / libm).abs());
            } else {
                assert_eq!(fast, 0.0);
            }
        }
        assert!(worst <= 3.0 * f64::EPSILON, "{worst:e}");
    }

    use super::*;
    use approx::assert_relative_eq;

    fn valve() -> Valve {
        Valve {
            slot: Slot {
                count: 1,
                small_base_m: 1.38e-3,
                large_base_m: 1.38e-3,
                length_m: 0.93e-3,
                profile: None,
            },
            chamber2_slot: None,
            overlap_m: [20e-6; 4],
            radius_m: [0.0; 4],
            diametral_clearance_m: 6e-6,
            cq: 0.7,
            lambda_t: 100.0,
            x_max_m: 0.93e-3,
        }
    }

    #[test]
    fn metering_length_is_continuous_at_the_edge() {
        let mut v = valve();
        v.radius_m = [5e-6; 4];
        let c = v.radial_clearance_m();
        assert_relative_eq!(v.metering_length_m(1e-15, 5e-6), c, max_relative = 1e-6);
        assert_eq!(v.metering_length_m(-1e-6, 5e-6), c);
        // Sharp edge, no clearance: the metering length is the opening.
        v.diametral_clearance_m = 0.0;
        assert_relative_eq!(v.metering_length_m(3e-5, 0.0), 3e-5, max_relative = 1e-12);
    }

    #[test]
    fn flow_is_laminar_at_small_drop_and_turbulent_at_large() {
        let coeffs = OrificeCoeffs {
            effective_area_m2: 1e-6,
            transition_s_m: 1.0,
        };
        let rho = 850.0;
        // Turbulent: doubling Δp multiplies Q by sqrt 2.
        let q1 = coeffs.flow(1e6, rho).flow_m3_s;
        let q2 = coeffs.flow(2e6, rho).flow_m3_s;
        assert_relative_eq!(q2 / q1, 2f64.sqrt(), max_relative = 1e-9);
        // Laminar: linear.
        let q1 = coeffs.flow(1e-6, rho).flow_m3_s;
        let q2 = coeffs.flow(2e-6, rho).flow_m3_s;
        assert_relative_eq!(q2 / q1, 2.0, max_relative = 1e-6);
        // Odd in Δp.
        assert_eq!(
            coeffs.flow(-3e5, rho).flow_m3_s,
            -coeffs.flow(3e5, rho).flow_m3_s
        );
    }

    #[test]
    fn conductance_matches_finite_difference() {
        let coeffs = OrificeCoeffs {
            effective_area_m2: 2e-7,
            transition_s_m: 0.05,
        };
        for dp in [0.0f64, 1.0, 1e3, 1e5, 3e6, -2e4] {
            let h = 1e-3 * (1.0 + dp.abs() * 1e-4);
            let fd = (coeffs.flow(dp + h, 850.0).flow_m3_s - coeffs.flow(dp - h, 850.0).flow_m3_s)
                / (2.0 * h);
            let g = coeffs.flow(dp, 850.0).conductance_m3_s_pa;
            assert_relative_eq!(g, fd, max_relative = 1e-4);
        }
    }

    #[test]
    fn apparent_overlap_adds_two_radii() {
        let mut v = valve();
        v.radius_m = [1e-6, 2e-6, 3e-6, 4e-6];
        assert_relative_eq!(v.apparent_overlap_m(Edge::C), 26e-6, max_relative = 1e-12);
    }

    #[test]
    fn covered_edge_leaks_less_when_more_covered() {
        let v = valve();
        let f = Fluid::default();
        let q = |x| v.edge_coeffs(Edge::B, x, &f).flow(17.5e5, 850.0).flow_m3_s;
        assert!(q(0.0) < q(10e-6));
        assert!(q(-50e-6) < q(0.0));
        assert!(q(-50e-6) > 0.0);
    }
}
