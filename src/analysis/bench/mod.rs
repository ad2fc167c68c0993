//! The test bench: measured curves and the model error, the model update (fit), the
//! asymptotic pressure-gain method and its grinding assistant.

pub mod accuracy;
pub mod asymptotic;
pub mod campaign;
pub mod fit;
pub mod flow_test;
pub mod measured;
