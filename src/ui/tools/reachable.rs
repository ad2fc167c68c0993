//! The reachable domain's tool (SPEC §15, E17): the dynamic-boundary search with its job
//! and last result (the asymptotes' view is the pipeline's: `ui::reachable_view`).

use crate::analysis::dynamics::bode::log_spaced;
use crate::analysis::dynamics::reachable::{BoundaryError, BoundaryPoint, dynamic_boundary};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};

/// The frequencies of the domain's plot and of the boundary search (Hz): 0.1…100 Hz,
/// ten of them, the benchmark.
#[must_use]
pub fn boundary_freqs_hz() -> Vec<f64> {
    log_spaced(0.1, 100.0, 10)
}

/// The boundary tool: the job and the last result.
pub type BoundaryState = DesignTool<Vec<BoundaryPoint>, BoundaryError>;

impl Default for BoundaryState {
    fn default() -> Self {
        Self::new("boundary search")
    }
}

impl BoundaryState {
    /// Starts the search on `design` (cancelling one that runs).
    pub fn start_search(&mut self, design: &Design, wake: Wake) {
        let d = design.clone();
        let freqs = boundary_freqs_hz();
        let w = wake.clone();
        self.start(design, freqs.len(), wake, move |p| {
            let r = dynamic_boundary(&d, &freqs, &p.cancel, &p.done);
            w();
            r
        });
    }
}

super::design_tool!(BoundaryState);
