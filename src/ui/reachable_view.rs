//! The reachable domain's view (SPEC §15, E17): the asymptotes' lines, built once on the
//! recompute worker with the redundancy stage and kept in the store's results.

use crate::analysis::dynamics::bode::log_spaced;
use crate::analysis::dynamics::reachable::Reachable;

/// The domain's lines, built once when the asymptotes arrive (log10 of Hz and of mm).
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
    /// The lines of `reachable` over 0.1…100 Hz.
    #[must_use]
    pub fn new(reachable: Reachable) -> Self {
        let freqs = log_spaced(0.1, 100.0, 61);
        // Each line where it can bound the domain: up to 4 × the stroke (the speed and
        // acceleration asymptotes run off to 10⁶ mm at 0.1 Hz), and above 0 (a load
        // beyond the drive force leaves no acceleration: no line, not a log of it).
        let top = 4.0 * reachable.position_limit_m;
        let line = |a: &dyn Fn(f64) -> f64| -> Vec<[f64; 2]> {
            freqs
                .iter()
                .filter(|&&f| a(f) > 0.0 && a(f) <= top)
                .map(|&f| [f.log10(), (1e3 * a(f)).log10()])
                .collect()
        };
        let w = |f: f64| 2.0 * std::f64::consts::PI * f;
        let r = &reachable;
        Self {
            stroke: line(&|_| r.position_limit_m),
            speed: line(&|f| r.speed_limit_m_s / w(f)),
            acceleration: line(&|f| r.acceleration_limit_m_s2 / (w(f) * w(f))),
            low: line(&|_| r.low_amplitude_limit_m),
            max: line(&|f| r.max_amplitude_m(f)),
            reachable,
        }
    }
}
