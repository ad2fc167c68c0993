//! The closed loop: the transferometer (Bode sweep, small-amplitude test, time response),
//! its run against a template, the templates themselves, and the reachable domain.

pub mod bode;
pub mod closed_loop;
pub mod measured;
pub mod modes;
pub mod reachable;
pub mod stability;
pub mod templates;
