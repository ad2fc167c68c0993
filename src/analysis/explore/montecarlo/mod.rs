//! Tolerance Monte Carlo: manufacturing and operating tolerances as distributions around
//! the nominal design, N samples spread over the cores (rayon), the spec sheet of each
//! sample — every item, the closed-loop and redundancy ones included — pass rates,
//! histograms and which tolerance drives failures (Spearman rank correlation). Reproducible: sample k draws from its own ChaCha stream seeded by
//! (seed, k), so the result does not depend on the number of threads.
//!
//! The files: what a run is given ([`inputs`]), one sample's design and sheet
//! ([`sheet`]), the run as a stream of rows ([`run`]), what it gives ([`result`]).

pub mod inputs;
pub mod result;
pub mod run;
pub mod sheet;

pub use inputs::{Dist, McClosedLoop, McOptions, Tolerance, default_tolerances};
pub use result::{DRIVER_SAMPLES, McItem, McResult, McSummary, Sample};
pub use run::{McRow, Threads, collect, monte_carlo, stream};
pub use sheet::{
    McError, Prepared, SheetError, draw_deviations, evaluate_sample, prepare, sample_design,
    sample_sheet,
};
