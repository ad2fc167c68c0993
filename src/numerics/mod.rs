//! Numerical methods shared by several tools, each independent of the physics:
//! straight lines through tables (interpolation, the least-squares line), bounded
//! Levenberg–Marquardt (model update), Nelder–Mead in a box (DOE optimum,
//! trapezoid optimiser), rank statistics and histograms (Monte Carlo). The model's own
//! root finders stay in `model::solver`: nothing else uses them.

pub mod line;
pub mod lm;
pub mod nelder_mead;
pub mod stats;

pub use nelder_mead::nelder_mead;
pub use stats::{Bins, histogram, spearman};
