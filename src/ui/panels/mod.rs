//! The window's panels, one file each, each a struct owning its state with a
//! `fn ui(&mut self, ui)` (as in egui_demo_lib) that reads results and returns intents.

pub mod bode;
pub mod design;
pub mod explore;
pub mod flow_test;
pub mod profile;
pub mod redundancy;
pub mod sheet;
pub mod spec;
pub mod sweep;
pub mod test_bench;
