//! Design exploration: pre-design and the trapezoid optimiser, design of experiments,
//! tolerance Monte Carlo.

pub mod doe;
pub mod montecarlo;
pub mod predesign;
