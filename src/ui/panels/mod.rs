//! The window's panels, one file each, in egui_demo_lib's shape: a panel owns only its
//! widget state, reads the store and returns intents,
//! `fn ui(&mut self, ui, &Store) -> Vec<Command>` (a panel without widget state is a
//! function of the same shape); the app applies the intents.

mod assumptions;
mod asymptotic;
pub mod bench_accuracy;
pub mod bode;
pub mod campaign;
pub mod chamber2;
pub mod compare;
pub mod corners;
pub mod design;
pub mod explore;
pub mod flow_test;
pub mod jack_check;
pub mod overlays;
pub mod profile;
pub mod reachable;
pub mod redundancy;
pub mod servo_bench;
pub mod sheet;
pub mod spec;
pub mod stability;
pub mod sweep;
pub mod sweep_plots;
pub mod test_bench;
pub mod to_pass;

/// Runs `edit` on a copy of `current`: the copy when the edit changed it (what a panel
/// returns as an intent), and what `edit` returned.
pub fn edited<T: Clone + PartialEq, R>(
    current: &T,
    edit: impl FnOnce(&mut T) -> R,
) -> (Option<T>, R) {
    let mut copy = current.clone();
    let r = edit(&mut copy);
    ((copy != *current).then_some(copy), r)
}
