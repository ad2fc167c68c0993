//! The tools' own rooms, below the store and the panels (docs/architecture.md): each
//! tool's job, its last result and the design it was computed for, importing neither the
//! app shell, the store nor a panel. The app owns them all in one [`Tools`] and drives
//! them through one shape, [`WindowTool`]: once a frame it polls each, asks which are
//! busy (to repaint) and shows each running one's progress in the status bar, with one
//! *Stop* for all. A tool is started by its own command (its request is its own data);
//! its panel draws it from `&Tools`.

pub mod closed_loop;
pub mod compare;
pub mod corners;
pub mod exploration;
pub mod explore;
pub mod flow_test;
pub mod inverse;
pub mod montecarlo;
pub mod reachable;
pub mod servo_bench;
pub mod stability;
pub mod sweep;
pub mod test_bench;
pub mod to_pass;

mod set;
mod shape;

pub use set::Tools;
pub(crate) use shape::design_tool;
pub use shape::{Tick, ToolEvent, WindowTool};
