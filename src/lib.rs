//! Servo valve designer: the metering valve of a hydro-mechanical flight-control
//! servoactuator, from slot geometry to speed gain, mixability and the specification
//! sheet. Data flows one way: (io | design) → model → analysis results → (ui | export |
//! cli); imports point down that line only. The readers in `io/` stand beside `design/`
//! at the top of the line and may build analysis types (a measured curve, a reference, a
//! template, spec limits: the values the analyses take), never the other way round.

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
