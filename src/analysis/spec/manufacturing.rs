//! The shop's manufacturing rules (SPEC §16) as checks with a warning, beside the design
//! and in `report`; their limits are the user's, edited and saved with the spec limits
//! (`[manufacturing]` in the limits file).

use crate::design::{Design, EdgeIndex};

/// The limits of the manufacturing rules (SPEC §16 defaults).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ManufacturingRules {
    /// Largest edge radius of a sharp edge (µm); above it the edge is reground.
    pub sharp_edge_max_um: f64,
    /// Smallest diametral clearance the lapping gives (µm).
    pub lapping_clearance_min_um: f64,
    /// Largest diametral clearance the lapping gives (µm).
    pub lapping_clearance_max_um: f64,
    /// Most slots per edge.
    pub slot_count_max: u32,
    /// The step of buildable restriction diameters σ (mm; the drills at hand).
    pub restriction_step_mm: f64,
}

impl Default for ManufacturingRules {
    fn default() -> Self {
        Self {
            sharp_edge_max_um: 10.0,
            lapping_clearance_min_um: 4.0,
            lapping_clearance_max_um: 8.0,
            slot_count_max: 4,
            restriction_step_mm: 0.05,
        }
    }
}

/// A manufacturing limit that makes no sense (`[manufacturing]` of the limits file),
/// named with its key and value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ManufacturingLimitError {
    /// A limit that is negative or not a number.
    #[error("{key} = {value}: must be a number ≥ 0")]
    Negative {
        /// Its key, e.g. `manufacturing.sharp_edge_max_um`.
        key: &'static str,
        /// Its value.
        value: f64,
    },
    /// The lapping band upside down.
    #[error(
        "manufacturing.lapping_clearance_min_um = {min_um}: must not exceed \
         manufacturing.lapping_clearance_max_um = {max_um}"
    )]
    LappingBand {
        /// Its lower end (µm).
        min_um: f64,
        /// Its upper end (µm).
        max_um: f64,
    },
    /// No slot allowed at all.
    #[error("manufacturing.slot_count_max = 0: must be at least 1")]
    NoSlot,
}

/// A rule the design breaks.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RuleWarning {
    /// Stable identifier: `sharp_edge`, `underlap`, `lapping_clearance`, `slot_count`,
    /// `single_slot`, `restriction_step`.
    pub rule: &'static str,
    /// What is wrong and what to do, with the value and the limit.
    pub text: String,
}

/// Within a part in 10⁶ of a step: on it.
const ON_STEP: f64 = 1e-6;

/// A multiple of a step through its decimal text, so that 23 × 0.05 is 1.15.
fn on_step(v: f64) -> f64 {
    crate::units::format_sig(v, 10).parse().unwrap_or(v)
}

impl ManufacturingRules {
    /// Checks the limits: finite, positive, the lapping band in order.
    ///
    /// # Errors
    /// The first limit that is wrong, named with its key and value.
    pub fn validate(&self) -> Result<(), ManufacturingLimitError> {
        for (key, value) in [
            ("manufacturing.sharp_edge_max_um", self.sharp_edge_max_um),
            (
                "manufacturing.lapping_clearance_min_um",
                self.lapping_clearance_min_um,
            ),
            (
                "manufacturing.lapping_clearance_max_um",
                self.lapping_clearance_max_um,
            ),
            (
                "manufacturing.restriction_step_mm",
                self.restriction_step_mm,
            ),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ManufacturingLimitError::Negative { key, value });
            }
        }
        if self.lapping_clearance_min_um > self.lapping_clearance_max_um {
            return Err(ManufacturingLimitError::LappingBand {
                min_um: self.lapping_clearance_min_um,
                max_um: self.lapping_clearance_max_um,
            });
        }
        if self.slot_count_max == 0 {
            return Err(ManufacturingLimitError::NoSlot);
        }
        Ok(())
    }

    /// The buildable restriction diameters either side of `diameter_mm` (mm): the
    /// multiples of the step below and above (both the diameter itself when it is on a
    /// step, or when the step is 0; the one below is at least one step).
    #[must_use]
    pub fn buildable_diameters_mm(&self, diameter_mm: f64) -> (f64, f64) {
        let step = self.restriction_step_mm;
        if step <= 0.0 {
            return (diameter_mm, diameter_mm);
        }
        let q = diameter_mm / step;
        if (q - q.round()).abs() <= ON_STEP * q.abs().max(1.0) {
            let r = on_step(q.round().max(1.0) * step);
            return (r, r);
        }
        (
            on_step(q.floor().max(1.0) * step),
            on_step(q.ceil().max(1.0) * step),
        )
    }

    /// The buildable diameter for a σ sized for the seized consumption: the step below,
    /// so that the consumption it was sized for is not exceeded (mm).
    #[must_use]
    pub fn buildable_diameter_mm(&self, diameter_mm: f64) -> f64 {
        self.buildable_diameters_mm(diameter_mm).0
    }

    /// The rules `design` breaks, in the order: edges (sharp, no underlap), clearance,
    /// slot count, restriction.
    #[must_use]
    pub fn check(&self, design: &Design) -> Vec<RuleWarning> {
        let mut w = Vec::new();
        let edge = |e: EdgeIndex| ["a", "b", "c", "d"][e.index()];
        for e in EdgeIndex::ALL {
            let r = design.edges.radius_um[e.index()];
            if r > self.sharp_edge_max_um {
                w.push(RuleWarning {
                    rule: "sharp_edge",
                    text: format!(
                        "edge {}: radius {r} µm is not a sharp edge (≤ {} µm): regrind it",
                        edge(e),
                        self.sharp_edge_max_um
                    ),
                });
            }
        }
        for e in EdgeIndex::ALL {
            let u = design.edges.overlap_um[e.index()];
            if u < 0.0 {
                w.push(RuleWarning {
                    rule: "underlap",
                    text: format!(
                        "edge {}: overlap {u} µm is an underlap: the shop makes overlaps ≥ 0",
                        edge(e)
                    ),
                });
            }
        }
        let c = design.edges.diametral_clearance_um;
        if c < self.lapping_clearance_min_um || c > self.lapping_clearance_max_um {
            w.push(RuleWarning {
                rule: "lapping_clearance",
                text: format!(
                    "diametral clearance {c} µm is outside the lapping capability {}…{} µm",
                    self.lapping_clearance_min_um, self.lapping_clearance_max_um
                ),
            });
        }
        // Each chamber's slots (an adapted valve's chamber 2 has its own, SPEC E20).
        let chambers = [
            ("", Some(&design.slot)),
            ("chamber 2: ", design.slot.chamber2.as_deref()),
        ];
        for (which, slot) in chambers {
            let Some(n) = slot.map(|s| s.count) else {
                continue;
            };
            if n > self.slot_count_max {
                w.push(RuleWarning {
                    rule: "slot_count",
                    text: format!(
                        "{which}{n} slots per edge: more than the {} the shop cuts",
                        self.slot_count_max
                    ),
                });
            } else if n == 1 {
                w.push(RuleWarning {
                    rule: "single_slot",
                    text: format!(
                        "{which}1 slot per edge: the flow force is not balanced around the \
                         spool (radial imbalance, sticking)"
                    ),
                });
            }
        }
        if design.restriction.enabled && self.restriction_step_mm > 0.0 {
            let d = design.restriction.diameter_mm;
            let (below, above) = self.buildable_diameters_mm(d);
            if below != above {
                w.push(RuleWarning {
                    rule: "restriction_step",
                    text: format!(
                        "restriction diameter σ = {d} mm is not a buildable size (steps of \
                         {} mm): the sizes either side are {below} and {above} mm",
                        self.restriction_step_mm
                    ),
                });
            }
        }
        w
    }
}
