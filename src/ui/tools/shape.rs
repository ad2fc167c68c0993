//! The one shape of every tool the shell drives ([`WindowTool`]): what a tool is polled
//! with once a frame ([`Tick`]) and what a poll tells the shell ([`ToolEvent`]).

use std::time::Duration;

use crate::analysis::dynamics::templates::Template;
use crate::design::Design;
use crate::ui::worker::Wake;

/// What a tool is polled with once a frame: the window's inputs now.
pub struct Tick<'a> {
    /// The design in the window (a job started for another one is cancelled).
    pub design: &'a Design,
    /// The Bode template in force.
    pub template: &'a Template,
    /// What the closed loop should compute now (`None`: nothing, e.g. an invalid design).
    pub closed_loop: Option<crate::ui::closed_loop::JobKey>,
    /// How long the inputs must stay unchanged before a costly job starts computing.
    pub quiet: Duration,
    /// Repaints the window from a worker.
    pub wake: &'a Wake,
}

/// What a poll tells the shell.
#[derive(Clone, Debug, PartialEq)]
pub enum ToolEvent {
    /// A result arrived that the specification sheet joins: rebuild it.
    SheetChanged,
    /// A result arrived that the session recording logs: the tool and a one-line summary.
    Record {
        /// The tool's name in the recording.
        tool: &'static str,
        /// What it found.
        summary: String,
    },
}

/// The one shape of every tool the shell drives.
pub trait WindowTool {
    /// The tool's name, as its messages and the status bar say it ("stability matrix").
    fn name(&self) -> &'static str;
    /// Collects what its worker finished (cancelling a job whose design changed) and
    /// starts what the inputs now ask for, for a tool that follows them.
    fn poll(&mut self, tick: &Tick<'_>) -> Vec<ToolEvent>;
    /// True while a job of the tool runs.
    fn busy(&self) -> bool;
    /// Steps done of the (estimated) total of the running job.
    fn progress(&self) -> Option<(usize, usize)>;
    /// Stops the running job at its next step; the last result stays.
    fn cancel(&mut self);
    /// False for a tool that follows the window's inputs (the closed loop): *Stop jobs*
    /// leaves it, since it would start again on the next frame.
    fn stoppable(&self) -> bool {
        true
    }
}

/// The [`WindowTool`] of a [`crate::ui::worker::DesignTool`]: a poll collects a finished
/// job and cancels one whose design changed (`design_tool!(Ty)`), then, given
/// `on_arrival = |tool| events`, says what a result that has just arrived tells the shell.
macro_rules! design_tool {
    ($ty:ty) => {
        $crate::ui::tools::design_tool!($ty, on_arrival = |_tool| Vec::new());
    };
    ($ty:ty, on_arrival = |$tool:ident| $events:expr) => {
        impl $crate::ui::tools::WindowTool for $ty {
            fn name(&self) -> &'static str {
                self.what()
            }
            fn poll(
                &mut self,
                tick: &$crate::ui::tools::Tick<'_>,
            ) -> Vec<$crate::ui::tools::ToolEvent> {
                if self.update(tick.design) {
                    let $tool = &mut *self;
                    $events
                } else {
                    Vec::new()
                }
            }
            fn busy(&self) -> bool {
                self.running.is_some()
            }
            fn progress(&self) -> Option<(usize, usize)> {
                $crate::ui::worker::DesignTool::progress(self)
            }
            fn cancel(&mut self) {
                $crate::ui::worker::DesignTool::cancel(self, "stopped");
            }
        }
    };
}
pub(crate) use design_tool;
