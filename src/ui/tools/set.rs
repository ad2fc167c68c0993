//! Every tool of the window in one set, owned by the app beside the store: polled once
//! a frame, asked which are busy, stopped together.

use super::shape::{Tick, ToolEvent, WindowTool};
use super::{
    closed_loop, compare, corners, exploration, flow_test, reachable, servo_bench, stability,
    sweep, test_bench, to_pass,
};

/// Every tool of the window, owned by the app beside the store.
#[derive(Default)]
pub struct Tools {
    /// The small-base sweep.
    pub sweep: sweep::SweepState,
    /// The reachable domain's dynamic-boundary search.
    pub boundary: reachable::BoundaryState,
    /// The stability matrix.
    pub stability: stability::StabilityState,
    /// The run of the stability matrix whose trace the tab shows.
    pub stability_run: usize,
    /// The comparison of two designs (SPEC §17).
    pub compare: compare::CompareState,
    /// The sheet at the temperature corners.
    pub corners: corners::CornersState,
    /// Whether the sheet panel shows (and keeps computing) the corners.
    pub corners_shown: bool,
    /// What would make each failing item pass (SPEC §18).
    pub to_pass: to_pass::ToPassState,
    /// The closed loop (Bode, small-amplitude test, time response).
    pub closed_loop: closed_loop::ClosedLoopState,
    /// The test bench's measurement, the model at its openings, the curve fit and the
    /// grinding campaign.
    pub bench: test_bench::BenchState,
    /// The test bench's valve flow-gain test and its prediction (SPEC E16).
    pub flow_test: flow_test::FlowTestState,
    /// The servo bench's data and fit (SPEC §17).
    pub servo_bench: servo_bench::ServoBenchState,
    /// The exploration tools: pre-design, DOE, Monte Carlo, optimiser, inverse design,
    /// allocation.
    pub explore: exploration::Exploration,
}

impl Tools {
    /// Every tool, in the order the status bar lists them.
    #[must_use]
    pub fn all(&self) -> [&dyn WindowTool; 10] {
        [
            &self.closed_loop,
            &self.sweep,
            &self.boundary,
            &self.stability,
            &self.compare,
            &self.corners,
            &self.to_pass,
            &self.bench,
            &self.servo_bench,
            &self.explore,
        ]
    }

    /// Every tool, to poll or stop.
    pub fn all_mut(&mut self) -> [&mut dyn WindowTool; 10] {
        [
            &mut self.closed_loop,
            &mut self.sweep,
            &mut self.boundary,
            &mut self.stability,
            &mut self.compare,
            &mut self.corners,
            &mut self.to_pass,
            &mut self.bench,
            &mut self.servo_bench,
            &mut self.explore,
        ]
    }

    /// Polls every tool (once a frame); what they tell the shell.
    pub fn poll(&mut self, tick: &Tick<'_>) -> Vec<ToolEvent> {
        self.all_mut()
            .into_iter()
            .flat_map(|t| t.poll(tick))
            .collect()
    }

    /// True while any tool's job runs.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.all().iter().any(|t| t.busy())
    }

    /// Each running tool's name and progress (steps done, total).
    #[must_use]
    pub fn running(&self) -> Vec<(&'static str, Option<(usize, usize)>)> {
        self.all()
            .iter()
            .filter(|t| t.busy())
            .map(|t| (t.name(), t.progress()))
            .collect()
    }

    /// True while a tool that *Stop jobs* stops runs.
    #[must_use]
    pub fn stoppable(&self) -> bool {
        self.all().iter().any(|t| t.busy() && t.stoppable())
    }

    /// Stops every running job (the status bar's *Stop*); the last results stay. The
    /// closed loop, which follows the design, is not stopped: it would restart.
    pub fn stop_all(&mut self) {
        for t in self.all_mut() {
            if t.busy() && t.stoppable() {
                t.cancel();
            }
        }
    }
}
