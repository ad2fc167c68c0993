//! The small-base sweep tool: its job and last result.

use crate::analysis::SpeedReference;
use crate::analysis::statics::sweep::{SweepError, SweepResult, SweepSpec, small_base_sweep};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};
use std::sync::Arc;

/// State of the sweep tool.
pub type SweepState = DesignTool<SweepResult, SweepError>;

impl Default for SweepState {
    fn default() -> Self {
        Self::new("sweep")
    }
}

impl SweepState {
    /// Starts a sweep (cancelling one that runs); `wake` repaints the window on progress.
    pub fn start_sweep(
        &mut self,
        design: &Design,
        reference: Arc<SpeedReference>,
        spec: SweepSpec,
        tolerance_m_s: f64,
        wake: Wake,
    ) {
        let base = design.clone();
        let total = spec.values_mm().len();
        let w = wake.clone();
        self.start(design, total, wake, move |p| {
            small_base_sweep(
                &base,
                &reference,
                &spec,
                tolerance_m_s,
                &p.cancel,
                |k, _| {
                    p.set_done(k);
                    w();
                },
            )
        });
    }

    /// Says how many values of the sweep that has just arrived made no valid geometry.
    fn note_skipped(&mut self) {
        if let Some((_, r)) = &self.last
            && !r.skipped.is_empty()
        {
            self.message = Some(format!(
                "{} value(s) skipped: no valid geometry",
                r.skipped.len()
            ));
        }
    }
}

super::design_tool!(
    SweepState,
    on_arrival = |tool| {
        tool.note_skipped();
        Vec::new()
    }
);
