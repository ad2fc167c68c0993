//! The small-base sweep's range ([`SweepSpec`]) and the design at one base
//! ([`with_small_base`], E2: the full-open area kept); the base study
//! (`analysis::base_study`) takes each base through the workflow.

use crate::design::{Design, ValidationErrors};
use crate::model::Servo;

/// Range and resolution of a small-base sweep.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepSpec {
    /// First small base (mm).
    pub from_mm: f64,
    /// Last small base (mm).
    pub to_mm: f64,
    /// Number of values (≥ 2).
    pub steps: usize,
    /// Grid points of each speed-gain curve.
    pub points: usize,
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            from_mm: 0.4,
            to_mm: 1.2,
            steps: 17,
            points: 201,
        }
    }
}

impl SweepSpec {
    /// The small-base values (mm), evenly spaced.
    #[must_use]
    pub fn values_mm(&self) -> Vec<f64> {
        let n = self.steps.max(2);
        (0..n)
            .map(|k| self.from_mm + (self.to_mm - self.from_mm) * k as f64 / (n - 1) as f64)
            .collect()
    }
}

/// The design with small base `a` (mm), keeping its full-open area (SPEC E2): a
/// trapezoid, also when the design had a profile slot (the sweep varies a trapezoid).
///
/// # Errors
/// The validation errors when that `a` makes no geometry.
pub fn with_small_base(
    design: &Design,
    small_base_mm: f64,
) -> Result<(Design, Servo), ValidationErrors> {
    let mut d = design.clone();
    let area = d.full_open_area_mm2();
    d.slot.set_trapezoid_by_area(small_base_mm, area);
    let servo = d.to_servo()?;
    Ok((d, servo))
}
