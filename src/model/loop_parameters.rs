//! The closed loop's parameters (SPEC §9 and §15) and the lever's feedback equation,
//! shared by both closed-loop models.

/// Spool opening from the lever input and the body position, SPEC §9:
/// `X = clamp((x_e − y)/G, ±x_max)`.
#[must_use]
pub fn spool_opening_m(lever_m: f64, body_m: f64, lever_ratio: f64, x_max_m: f64) -> f64 {
    ((lever_m - body_m) / lever_ratio).clamp(-x_max_m, x_max_m)
}

/// Parameters of the dynamic model, SI (defaults of SPEC §9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Effective bulk modulus β (Pa).
    pub bulk_modulus_pa: f64,
    /// Dead volume per chamber (m³).
    pub dead_volume_m3: f64,
    /// Half stroke of the jack (m): y ∈ [−L, L], chambers equal at y = 0.
    pub stroke_half_m: f64,
    /// Moving mass (kg).
    pub mass_kg: f64,
    /// Speed over which the seal friction is smoothed (m/s).
    pub friction_smoothing_m_s: f64,
    /// Spring stiffness on the body (N/m).
    pub spring_n_m: f64,
    /// Volume of the valve supply node behind the restriction (m³).
    pub supply_volume_m3: f64,
    /// Lever backlash `b_L` at the lever (m, SPEC §15): a centred play in the input
    /// linkage, in both models.
    pub lever_backlash_m: f64,
    /// Anchorage stiffness `k_a` (N/m, SPEC §15): a spring between the jack's rod and the
    /// structure; `f64::INFINITY` is a rigid anchorage (the model of SPEC §9).
    pub anchorage_stiffness_n_m: f64,
    /// Stiffness of the end stops at `|y| = L` (N/m, SPEC §15: the stroke ends as stiff
    /// stops, between the moving mass and the structure), damped at
    /// [`END_STOP_DAMPING_RATIO`] on the moving mass.
    pub end_stop_stiffness_n_m: f64,
}

impl Dynamics {
    /// The end stops' damper (N·s/m): [`END_STOP_DAMPING_RATIO`] of the critical damping
    /// of the moving mass on the stop, `2·ζ·√(k_stop·M)`.
    #[must_use]
    pub fn end_stop_damping_n_s_m(&self) -> f64 {
        2.0 * END_STOP_DAMPING_RATIO * (self.end_stop_stiffness_n_m * self.mass_kg).sqrt()
    }
}

/// Damping ratio of the end stops on the moving mass (an assumption: a stop that does
/// not bounce back more than a few per cent of the impact speed).
pub const END_STOP_DAMPING_RATIO: f64 = 0.7;
/// Default end-stop stiffness (N/m): steel on steel over a few mm² of contact.
pub const DEFAULT_END_STOP_STIFFNESS_N_M: f64 = 1e9;
/// The anchorage stiffness of the stability matrix when the design gives none (N/m,
/// SPEC §15).
pub const DEFAULT_ANCHORAGE_STIFFNESS_N_M: f64 = 1e8;

impl Default for Dynamics {
    fn default() -> Self {
        Self {
            bulk_modulus_pa: 1.0e9,
            dead_volume_m3: 3.0e-6,
            stroke_half_m: 50e-3,
            mass_kg: 5.0,
            friction_smoothing_m_s: 1e-3,
            spring_n_m: 0.0,
            supply_volume_m3: 0.5e-6,
            lever_backlash_m: 0.0,
            anchorage_stiffness_n_m: f64::INFINITY,
            end_stop_stiffness_n_m: DEFAULT_END_STOP_STIFFNESS_N_M,
        }
    }
}
