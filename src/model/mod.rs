//! The physics of docs/model.md (the SPEC the doc comments cite): fluid, slot, orifice, restriction, bridge solves, jack.
//! Pure functions and plain data in SI units; never imports egui or rerun.

pub mod bridge;
pub mod calls;
pub mod closed_loop;
pub mod dynamic;
pub mod flow_force;
pub mod fluid;
pub mod input;
pub mod integrator;
pub mod jack;
pub mod loop_parameters;
pub mod orifice;
pub mod quasi_static;
pub mod restriction;
pub mod servo;
pub mod slot;
pub mod solver;
pub mod tandem;
pub mod valve_test;

pub use bridge::{BlockedPorts, Bridge, ShortedPorts, SolveMethod, SolveReport};
pub use fluid::Fluid;
pub use jack::{CAVITATION_GAUGE_PA, Jack, Motion, MotionRegime};
pub use orifice::{ArmCoeffs, Edge, EdgeGeometry, OrificeCoeffs, OrificeFlow, Valve};
pub use restriction::Restriction;
pub use servo::{BackupStage, Servo};
pub use slot::Slot;
pub use tandem::{FightPoint, Tandem, TandemMotion};
