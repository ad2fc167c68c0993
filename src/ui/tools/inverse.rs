//! The inverse slot design's job (SPEC §14): the three shapes with their curves, built on
//! the worker.

use crate::analysis::SpeedReference;
use crate::analysis::explore::inverse::{
    InverseError, InverseOptions, InverseResult, inverse_slot,
};
use crate::analysis::statics::curves::{opening_grid, static_curves};
use crate::design::Design;
use crate::ui::plots::ReferenceBand;
use crate::ui::worker::{Job, Wake};
use std::sync::Arc;

/// Openings of the result's curves.
const CURVE_POINTS: usize = 201;

/// A finished inverse design with the three candidates' speed gains (computed on the
/// worker) and the reference it followed.
pub struct InverseOutput {
    /// The result.
    pub result: InverseResult,
    /// Openings of the curves (% of x_max).
    pub opening_pct: Vec<f64>,
    /// Speed gains of the rectangle, trapezoid and profile (m/s).
    pub speeds_m_s: [Vec<f64>; 3],
    /// The reference followed.
    pub reference: Arc<SpeedReference>,
    /// The reference ± the mixability band of the run, at `opening_pct` (built on the
    /// worker).
    pub band: ReferenceBand,
}

/// Starts the design of `design`'s slot against `reference` on a worker: the result and
/// the three candidates' curves with the reference band (± `tol_mm_s`).
///
/// # Errors
/// The worker could not start.
pub fn start_inverse(
    design: &Design,
    reference: Arc<SpeedReference>,
    options: InverseOptions,
    tol_mm_s: f64,
    wake: Wake,
) -> Result<Job<InverseOutput, InverseError>, crate::ui::worker::SpawnError> {
    let d = design.clone();
    let total = 3 * options.evaluations_per_search;
    Job::spawn("inverse-slot", total, wake, move |p| {
        let result = inverse_slot(&d, &reference, &options, p)?;
        let mut speeds: [Vec<f64>; 3] = Default::default();
        for (k, c) in [&result.rectangle, &result.trapezoid, &result.profile]
            .into_iter()
            .enumerate()
        {
            let servo = c
                .design
                .to_servo()
                .map_err(|e| InverseError::Evaluation(e.to_string()))?;
            speeds[k] = static_curves(&servo, CURVE_POINTS)
                .map_err(|e| InverseError::Evaluation(e.to_string()))?
                .speed_m_s;
        }
        let opening_pct = opening_grid(100.0, CURVE_POINTS);
        Ok(InverseOutput {
            band: ReferenceBand::new(&reference, &opening_pct, tol_mm_s),
            opening_pct,
            result,
            speeds_m_s: speeds,
            reference,
        })
    })
}
