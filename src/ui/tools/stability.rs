//! The stability matrix tool (SPEC §15): its view, built on the worker, and its job.

use crate::analysis::dynamics::stability::{
    StabilityError, StabilityMatrix, run_count, stability_matrix,
};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};

/// The matrix with what the tab draws, built on the worker once.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityView {
    /// The runs.
    pub matrix: StabilityMatrix,
    /// Each run's lever and rod traces `[t s, mm]`.
    pub traces: Vec<([Vec<[f64; 2]>; 2], f64)>,
}

impl StabilityView {
    /// The view of `matrix`.
    #[must_use]
    pub fn new(matrix: StabilityMatrix) -> Self {
        let traces = matrix
            .runs
            .iter()
            .map(|r| {
                let lever = r
                    .trace
                    .iter()
                    .map(|p| [p[0], crate::units::m_to_mm(p[1])])
                    .collect();
                let rod = r
                    .trace
                    .iter()
                    .map(|p| [p[0], crate::units::m_to_mm(p[2])])
                    .collect();
                ([lever, rod], r.input_end_s)
            })
            .collect();
        Self { matrix, traces }
    }
}

/// The stability tool: the job and the last matrix.
pub type StabilityState = DesignTool<StabilityView, StabilityError>;

impl Default for StabilityState {
    fn default() -> Self {
        Self::new("stability matrix")
    }
}

impl StabilityState {
    /// Runs the matrix of `design` (cancelling one that runs).
    pub fn start_matrix(&mut self, design: &Design, wake: Wake) {
        let d = design.clone();
        let total = run_count(&design.stability_or_default());
        self.start(design, total, wake, move |p| {
            stability_matrix(&d, p).map(StabilityView::new)
        });
    }
}

super::design_tool!(StabilityState);
