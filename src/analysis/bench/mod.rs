//! The test bench: measured curves and the model error, the model update (fit), the
//! asymptotic pressure-gain method and its grinding assistant; the servo bench's model
//! update (speeds and a time response, SPEC §17).

pub mod accuracy;
pub mod asymptotic;
pub mod campaign;
pub mod data_check;
pub mod fit;
pub mod flow_test;
pub mod measured;
pub mod sensitivity;
pub mod servo_data;
pub mod servo_fit;
pub mod servo_model;
