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

    /// Collects a finished sweep (saying how many values made no valid geometry);
    /// cancels it if `current` is not the design it started from.
    pub fn update_sweep(&mut self, current: &Design) {
        if self.update(current)
            && let Some((_, r)) = &self.last
            && !r.skipped.is_empty()
        {
            self.message = Some(format!(
                "{} value(s) skipped: no valid geometry",
                r.skipped.len()
            ));
        }
    }
}

impl super::WindowTool for SweepState {
    fn name(&self) -> &'static str {
        self.what()
    }
    fn poll(&mut self, tick: &super::Tick<'_>) -> Vec<super::ToolEvent> {
        self.update_sweep(tick.design);
        Vec::new()
    }
    fn busy(&self) -> bool {
        self.running.is_some()
    }
    fn progress(&self) -> Option<(usize, usize)> {
        DesignTool::progress(self)
    }
    fn cancel(&mut self) {
        DesignTool::cancel(self, "stopped");
    }
}
