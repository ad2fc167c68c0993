//! What the base study sweeps and how it picks (plain data: the workflow's options carry
//! it, the window's session keeps it).

use crate::analysis::statics::sweep::SweepSpec;
use crate::model::closed_loop::ModelKind;

/// The openings (% of x_max) at which the speed and its slope are read: the small
/// openings of the study's "faster at small openings".
pub const SMALL_OPENINGS_PCT: [f64; 3] = [5.0, 10.0, 20.0];

/// The opening (%) whose speed the control rule maximises.
pub const CONTROL_OPENING_PCT: f64 = 10.0;

/// The control rule's second step: the bases within this share of the fastest speed at
/// [`CONTROL_OPENING_PCT`] are ranked by linearity.
pub const CONTROL_SPEED_SHARE: f64 = 0.01;

/// Half-width (% of opening) of the central difference of the speed-gain slope.
pub const SLOPE_STEP_PCT: f64 = 1.0;

/// Which rule picks the base.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseRule {
    /// The smallest worst |Δv| against the reference (best mixability).
    Mixability,
    /// The study's choice "from a control point of view": fastest at small openings
    /// within the mixability band less a margin and inside the templates, then the most
    /// linear.
    #[default]
    Control,
}

impl BaseRule {
    /// The rule's name as on the command line and in the JSON.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::Mixability => "mixability",
            Self::Control => "control",
        }
    }
}

/// What the base study sweeps and how it picks (a session keeps it: an older session's
/// sweep range reads as these with the default rule).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct BaseStudyOptions {
    /// The bases swept (mm) and the grid of each base's curves.
    #[serde(flatten)]
    pub sweep: SweepSpec,
    /// The rule that gives `picked`.
    pub rule: BaseRule,
    /// The control rule keeps the bases whose worst |Δv| ≤ (limit − margin), mm/s.
    pub dv_margin_mm_s: f64,
    /// The closed-loop model of each base's Bode (the design's `[dynamics]` parameters).
    pub bode_model: ModelKind,
}

impl Default for BaseStudyOptions {
    fn default() -> Self {
        Self {
            sweep: SweepSpec::default(),
            rule: BaseRule::Control,
            dv_margin_mm_s: 5.0,
            bode_model: ModelKind::QuasiStatic,
        }
    }
}
