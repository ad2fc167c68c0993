//! `valve-designer`: the command line. No subcommand opens the window; the commands print
//! the model's results (one file per group). Bad input exits with code 2 and a message
//! naming the field, its value and the allowed range; nothing partial is printed.

pub mod args;
pub mod base_study;
mod bench;
pub mod campaign;
mod compare;
mod doe_args;
mod dynamics;
mod explore;
mod failure;
mod formats;
mod inputs;
pub mod jack;
pub mod montecarlo;
mod redundancy;
pub mod review;
mod run;
mod servo_fit;
mod shared_args;
mod statics;
mod workflow;

pub use failure::{Failure, input, internal};
pub use run::{main, run};
