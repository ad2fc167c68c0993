//! Sweep of the trapezoid's small base `a` at fixed full-open area (the exploration of
//! the source study): speed-gain family, worst |Δv| against the reference and no-load
//! speeds vs `a`, with the best `a`. Cancellable and reporting progress, for worker threads.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::analysis::statics::curves::{AnalysisError, static_curves};
use crate::analysis::statics::mixability::{SpeedReference, mixability};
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

/// One member of the family.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Small base `a` (mm).
    pub small_base_mm: f64,
    /// Large base `b` that keeps the full-open area (mm).
    pub large_base_mm: f64,
    /// Opening (% of x_max).
    pub opening_pct: Vec<f64>,
    /// Speed gain (m/s).
    pub speed_m_s: Vec<f64>,
    /// Worst |Δv| against the reference (m/s).
    pub max_abs_dv_m_s: f64,
    /// Opening of the worst |Δv| (%).
    pub at_opening_pct: f64,
    /// No-load speed in extension at full opening (m/s).
    pub no_load_speed_extension_m_s: f64,
    /// No-load speed in retraction at full opening (m/s, magnitude).
    pub no_load_speed_retraction_m_s: f64,
}

/// The whole sweep.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SweepResult {
    /// Members in increasing `a`; values whose geometry is invalid are left out.
    pub points: Vec<SweepPoint>,
    /// Small-base values skipped because the geometry is invalid, with the reason.
    pub skipped: Vec<(f64, String)>,
    /// Index of the member with the smallest worst |Δv|.
    pub best: Option<usize>,
}

/// Why a sweep stopped without a result.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The cancel flag was raised.
    #[error("sweep cancelled")]
    Cancelled,
    /// A solve failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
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

/// Runs the sweep; `progress(done, total)` is called after each member, and the sweep
/// stops with [`SweepError::Cancelled`] as soon as `cancel` is set.
///
/// # Errors
/// [`SweepError::Cancelled`] or a solve failure.
pub fn small_base_sweep(
    design: &Design,
    reference: &SpeedReference,
    spec: &SweepSpec,
    tolerance_m_s: f64,
    cancel: &AtomicBool,
    mut progress: impl FnMut(usize, usize),
) -> Result<SweepResult, SweepError> {
    let values = spec.values_mm();
    let total = values.len();
    let mut result = SweepResult::default();
    for (k, a) in values.into_iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(SweepError::Cancelled);
        }
        match with_small_base(design, a) {
            Ok((d, servo)) => {
                let curves = static_curves(&servo, spec.points)?;
                let mix = mixability(&curves, reference, tolerance_m_s);
                let n = curves.len();
                result.points.push(SweepPoint {
                    small_base_mm: a,
                    large_base_mm: d.large_base_mm(),
                    max_abs_dv_m_s: mix.max_abs_dv_m_s,
                    at_opening_pct: mix.at_opening_pct,
                    no_load_speed_extension_m_s: curves.speed_m_s[n - 1],
                    no_load_speed_retraction_m_s: -curves.speed_m_s[0],
                    opening_pct: curves.opening_pct,
                    speed_m_s: curves.speed_m_s,
                });
            }
            Err(e) => result.skipped.push((a, e.to_string())),
        }
        progress(k + 1, total);
    }
    result.best = result
        .points
        .iter()
        .enumerate()
        .min_by(|(_, p), (_, q)| p.max_abs_dv_m_s.total_cmp(&q.max_abs_dv_m_s))
        .map(|(i, _)| i);
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::ReferenceKind;
    use crate::design::presets;

    /// The stand-in of the existing servo, computed (the shipped CSV is this curve).
    fn default_reference() -> SpeedReference {
        let d = presets::load(presets::REFERENCE_STAND_IN_PRESET).expect("preset");
        SpeedReference::from_design(&d, ReferenceKind::ModelStandIn, 401).expect("computes")
    }

    #[test]
    fn sweep_through_the_stand_in_finds_it_best() {
        let design = presets::default_design();
        let reference = default_reference();
        let spec = SweepSpec {
            from_mm: 0.4,
            to_mm: 0.8,
            steps: 5,
            points: 401,
        };
        let mut calls = Vec::new();
        let r = small_base_sweep(
            &design,
            &reference,
            &spec,
            0.01,
            &AtomicBool::new(false),
            |d, t| {
                calls.push((d, t));
            },
        )
        .unwrap();
        assert_eq!(calls.last(), Some(&(5, 5)));
        assert_eq!(r.points.len(), 5);
        // a = 0.6 mm with the same area is the stand-in itself: |Δv| = 0.
        let best = &r.points[r.best.unwrap()];
        assert!((best.small_base_mm - 0.6).abs() < 1e-12);
        assert!(best.max_abs_dv_m_s < 1e-5);
        assert!((r.points[4].large_base_mm - 2.4).abs() < 1e-9);
    }

    #[test]
    fn invalid_members_are_skipped_and_cancel_stops() {
        let mut design = presets::default_design();
        design.slot.full_open_area_mm2 = Some(1.0);
        let reference = default_reference();
        // With S_max = 1 mm², a > 2.15 mm gives b < 0: skipped with the reason.
        let spec = SweepSpec {
            from_mm: 2.0,
            to_mm: 3.0,
            steps: 3,
            points: 41,
        };
        let r = small_base_sweep(
            &design,
            &reference,
            &spec,
            0.01,
            &AtomicBool::new(false),
            |_, _| {},
        )
        .unwrap();
        assert_eq!(r.points.len(), 1);
        assert_eq!(r.skipped.len(), 2);
        assert!(
            r.skipped[0].1.contains("slot.full_open_area_mm2"),
            "{:?}",
            r.skipped
        );
        let cancelled = small_base_sweep(
            &design,
            &reference,
            &spec,
            0.01,
            &AtomicBool::new(true),
            |_, _| {},
        );
        assert!(matches!(cancelled, Err(SweepError::Cancelled)));
    }
}
