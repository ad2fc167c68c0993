//! The static characteristics: curve sets on the opening grid (flow gain, pressure gain,
//! leakage, speed gain, load/speed), the derived figures, mixability against the
//! reference and the small-base sweep.

pub mod curves;
pub mod dead_stroke;
pub mod figures;
pub mod input_load;
pub mod jack_sizing;
pub mod mixability;
pub mod sweep;
