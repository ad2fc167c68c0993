//! Numerical methods shared by several tools, each independent of the physics:
//! bounded Levenberg–Marquardt (model update), Nelder–Mead in a box (DOE optimum,
//! trapezoid optimiser), rank statistics and histograms (Monte Carlo). The model's own
//! root finders stay in `model::solver`: nothing else uses them.

pub mod lm;
pub mod nelder_mead;
pub mod stats;

pub use nelder_mead::nelder_mead;
pub use stats::{Bins, histogram, spearman};
