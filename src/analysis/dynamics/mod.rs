//! The closed loop: the transferometer (Bode sweep, small-amplitude test, time response),
//! its run against a template, and the templates themselves.

pub mod bode;
pub mod closed_loop;
pub mod templates;
