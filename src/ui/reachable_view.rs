//! The reachable domain's view (SPEC §15, E17): the asymptotes and their lines (the
//! figure builder's, `export::figure::curves::reachable_lines`), built once on the
//! recompute worker with the redundancy stage and kept in the store's results.

use crate::analysis::dynamics::reachable::Reachable;
use crate::export::figure::curves::reachable_lines;

/// The domain's lines, built once when the asymptotes arrive (`(Hz, mm)`).
#[derive(Clone, Debug, PartialEq)]
pub struct ReachableView {
    /// The asymptotes.
    pub reachable: Reachable,
    /// `A ≤ L`.
    pub stroke: Vec<[f64; 2]>,
    /// `A ≤ v_lim/(2πf)`.
    pub speed: Vec<[f64; 2]>,
    /// `A ≤ a_lim/(2πf)²`.
    pub acceleration: Vec<[f64; 2]>,
    /// `A ≥ A_min`.
    pub low: Vec<[f64; 2]>,
    /// The least of the upper asymptotes.
    pub max: Vec<[f64; 2]>,
}

impl ReachableView {
    /// The lines of `reachable` over 0.1…100 Hz, each where it can bound the domain.
    #[must_use]
    pub fn new(reachable: Reachable) -> Self {
        let [stroke, speed, acceleration, low, max] = reachable_lines(&reachable);
        Self {
            reachable,
            stroke,
            speed,
            acceleration,
            low,
            max,
        }
    }
}
