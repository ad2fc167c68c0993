//! The tools' own rooms, below the store and the panels (docs/architecture.md): each
//! tool's settings, job and result, importing neither the app shell, the store nor a
//! panel. Issue 34 moves every tool here; these are the first.

pub mod compare;
pub mod corners;
pub mod exploration;
pub mod explore;
pub mod flow_test;
pub mod inverse;
pub mod montecarlo;
pub mod reachable;
pub mod redundancy;
pub mod servo_bench;
pub mod stability;
pub mod sweep;
pub mod test_bench;
pub mod to_pass;
