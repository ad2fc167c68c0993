//! Built on the model: the static characteristics, the closed loop, the test bench and the
//! exploration tools, by topic, and here the one workflow that the command line and the
//! window both run for a design:
//!
//! ```text
//! design ─► servo ─► analyze (curves, load/speed, figures, mixability) ┐ stage 1
//!        └► tandem ─► redundancy (tandem, fight, lost, seized; §13)   ┘ (statics)
//!                 └► closed_loop (Bode vs template, small amplitude)      stage 2
//!                    spec_sheet(limits, stage 1, stage 2?)               the checklist
//! ```
//!
//! [`evaluate`] runs both stages inline (the CLI); the window runs stage 1 ([`statics`])
//! and stage 2 on its workers and joins them with [`spec_sheet`]. A new capability adds a field to
//! [`EvaluateOptions`] and [`Evaluation`], not a second pipeline.

mod analyze;
pub mod base_study;
pub mod bench;
pub mod compare;
pub mod corners;
pub mod dynamics;
mod evaluate;
pub mod explore;
pub mod progress;
pub mod redundancy;
pub mod spec;
pub mod statics;
pub mod to_pass;
mod workflow;

pub use analyze::{Analysis, AnalysisOptions, analyze, analyze_design, spec_sheet};
pub use evaluate::{Evaluation, evaluate};
pub use progress::{Cancelled, Progress};
pub use spec::{SpecItem, SpecLimits, ToPass, Verdict};
pub use statics::curves::{AnalysisError, CurveSet, LoadSpeed, SolveStats};
pub use statics::figures::{FigureOptions, Figures};
pub use statics::mixability::{Mixability, ReferenceKind, SpeedReference};
pub use workflow::{EvaluateError, EvaluateOptions, Statics, closed_loop_options, statics};
