//! Servo valve designer: the metering valve of a hydro-mechanical flight-control
//! servoactuator, from slot geometry to speed gain, mixability and the specification
//! sheet. Data flows one way: design → model → analysis → (ui | export).

pub mod analysis;
pub mod cli;
pub mod design;
pub mod export;
pub mod io;
pub mod model;
pub mod numerics;
pub mod palette;
pub mod ui;
pub mod units;
