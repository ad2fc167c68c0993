//! Design exploration: pre-design and the trapezoid optimiser, inverse slot design,
//! design of experiments, tolerance Monte Carlo.

pub mod doe;
pub mod inverse;
pub mod montecarlo;
pub mod predesign;
