//! The lever input of the closed loop (SPEC §9): a sine of the transferometer or a step;
//! and the state of the loop as observed, common to both closed-loop models.

/// The ramp of a step input (s): 1 ms.
const STEP_RAMP_S: f64 = 1e-3;

/// The lever input `x_e(t)` (m).
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// `A·sin(2πft)`.
    Sine {
        /// Amplitude A (m).
        amplitude_m: f64,
        /// Frequency f (Hz).
        freq_hz: f64,
    },
    /// A step of height `amplitude_m` at `at_s`, smoothed over 1 ms (a real lever).
    Step {
        /// Height (m).
        amplitude_m: f64,
        /// Time of the step (s).
        at_s: f64,
    },
    /// A ramp from 0 to `amplitude_m` from `at_s` over `rise_s`, then held (a slow step
    /// of the stability matrix, SPEC §15).
    Ramp {
        /// Height (m).
        amplitude_m: f64,
        /// Start (s).
        at_s: f64,
        /// Rise time (s), > 0.
        rise_s: f64,
    },
    /// `A·sin(2πft)` for `cycles` whole periods from t = 0, then 0 (a sine of the
    /// stability matrix, SPEC §15: the response is judged once the input has stopped).
    Burst {
        /// Amplitude A (m).
        amplitude_m: f64,
        /// Frequency f (Hz).
        freq_hz: f64,
        /// Whole periods.
        cycles: u32,
    },
    /// A measured lever signal (a servo bench's time response, SPEC §17): `(t_s, x_e_m)`
    /// samples, times strictly increasing, linear between them and held beyond the ends.
    Samples(std::sync::Arc<[(f64, f64)]>),
}

/// `(value, rate)` of the piecewise-linear signal `samples` at `t`, held beyond its ends.
fn sampled(samples: &[(f64, f64)], t: f64) -> (f64, f64) {
    let (Some(&(t0, x0)), Some(&(t1, x1))) = (samples.first(), samples.last()) else {
        return (0.0, 0.0);
    };
    if t <= t0 {
        return (x0, 0.0);
    }
    if t >= t1 {
        return (x1, 0.0);
    }
    let k = samples
        .partition_point(|&(ts, _)| ts <= t)
        .clamp(1, samples.len() - 1);
    let ((ta, xa), (tb, xb)) = (samples[k - 1], samples[k]);
    let rate = (xb - xa) / (tb - ta);
    (xa + rate * (t - ta), rate)
}

/// `(value, rate)` of a ramp of `height` from `at_s` over `rise_s`.
fn ramp(height: f64, at_s: f64, rise_s: f64, t: f64) -> (f64, f64) {
    let u = (t - at_s) / rise_s;
    let rate = if (0.0..1.0).contains(&u) {
        height / rise_s
    } else {
        0.0
    };
    (height * u.clamp(0.0, 1.0), rate)
}

impl Input {
    /// `x_e(t)` (m).
    #[must_use]
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Self::Sine {
                amplitude_m,
                freq_hz,
            } => amplitude_m * (2.0 * std::f64::consts::PI * freq_hz * t).sin(),
            Self::Step { amplitude_m, at_s } => {
                amplitude_m * ((t - at_s) / STEP_RAMP_S).clamp(0.0, 1.0)
            }
            Self::Ramp {
                amplitude_m,
                at_s,
                rise_s,
            } => ramp(amplitude_m, at_s, rise_s, t).0,
            Self::Burst { .. } | Self::Samples(_) => self.value_and_rate(t).0,
        }
    }

    /// When the input stops changing (s): the end of the step's ramp, or of the burst.
    #[must_use]
    pub fn end_s(&self) -> f64 {
        match *self {
            Self::Sine { .. } => f64::INFINITY,
            Self::Step { at_s, .. } => at_s + STEP_RAMP_S,
            Self::Ramp { at_s, rise_s, .. } => at_s + rise_s,
            Self::Burst {
                freq_hz, cycles, ..
            } => f64::from(cycles) / freq_hz,
            Self::Samples(ref s) => s.last().map_or(0.0, |&(t, _)| t),
        }
    }

    /// `(x_e(t), ẋ_e(t))` (m, m/s); the step's rate is its ramp's slope inside the ramp.
    #[must_use]
    pub fn value_and_rate(&self, t: f64) -> (f64, f64) {
        match *self {
            Self::Sine {
                amplitude_m,
                freq_hz,
            } => {
                let w = 2.0 * std::f64::consts::PI * freq_hz;
                let (s, c) = (w * t).sin_cos();
                (amplitude_m * s, amplitude_m * w * c)
            }
            Self::Step { amplitude_m, at_s } => {
                let u = (t - at_s) / STEP_RAMP_S;
                let rate = if (0.0..1.0).contains(&u) {
                    amplitude_m / STEP_RAMP_S
                } else {
                    0.0
                };
                (self.value(t), rate)
            }
            Self::Ramp {
                amplitude_m,
                at_s,
                rise_s,
            } => ramp(amplitude_m, at_s, rise_s, t),
            Self::Burst {
                amplitude_m,
                freq_hz,
                cycles,
            } => {
                if t < 0.0 || t >= f64::from(cycles) / freq_hz {
                    return (0.0, 0.0);
                }
                let w = 2.0 * std::f64::consts::PI * freq_hz;
                let (s, c) = (w * t).sin_cos();
                (amplitude_m * s, amplitude_m * w * c)
            }
            Self::Samples(ref s) => sampled(s, t),
        }
    }
}

/// A common view of the state of either model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopState {
    /// Time (s).
    pub t_s: f64,
    /// Lever input x_e (m).
    pub lever_m: f64,
    /// Body position y (m).
    pub body_m: f64,
    /// Body speed (m/s).
    pub speed_m_s: f64,
    /// Spool opening X (m).
    pub opening_m: f64,
    /// Chamber 1 pressure (Pa); the quasi-static model gives none (NaN is never used:
    /// see [`LoopState::has_pressures`]).
    pub p1_pa: f64,
    /// Chamber 2 pressure (Pa).
    pub p2_pa: f64,
    /// Whether p1/p2 are meaningful (dynamic model).
    pub has_pressures: bool,
}

/// The lever backlash `b_L` (SPEC §15): a play of width `b_L` centred in the input
/// linkage, with its memory (the lever input the spool saw last). The spool follows
/// `x_e` only once the play is taken up; the feedback from the body is not through it.
/// The memory moves only at accepted integration steps ([`LeverPlay::accept`]).
#[derive(Debug)]
pub(super) struct LeverPlay {
    backlash_m: f64,
    played: std::cell::Cell<f64>,
}

impl LeverPlay {
    /// A play of width `backlash_m` (m, ≥ 0) whose spool side is at `played_m`.
    pub(super) fn new(backlash_m: f64, played_m: f64) -> Self {
        Self {
            backlash_m,
            played: std::cell::Cell::new(played_m),
        }
    }

    /// The lever input the spool sees for the lever at `x_e` (m), and whether the play is
    /// taken up (the spool then follows the lever): without backlash, `x_e` itself.
    pub(super) fn transmitted(&self, x_e: f64) -> (f64, bool) {
        let b = self.backlash_m;
        if b == 0.0 {
            return (x_e, true);
        }
        let p = self.played.get();
        let (lo, hi) = (x_e - 0.5 * b, x_e + 0.5 * b);
        if p < lo {
            (lo, true)
        } else if p > hi {
            (hi, true)
        } else {
            (p, false)
        }
    }

    /// Keeps the memory at an accepted step where the lever is at `x_e`.
    pub(super) fn accept(&self, x_e: f64) {
        if self.backlash_m > 0.0 {
            self.played.set(self.transmitted(x_e).0);
        }
    }

    /// The memory: the lever input the spool saw last (m).
    pub(super) fn played(&self) -> f64 {
        self.played.get()
    }
}

#[cfg(test)]
mod tests {
    use super::Input;

    #[test]
    fn samples_are_linear_between_points_and_held_beyond() {
        let input = Input::Samples(vec![(0.0, 0.0), (1.0, 2.0), (3.0, 2.0)].into());
        assert_eq!(input.value_and_rate(-1.0), (0.0, 0.0));
        let (x, rate) = input.value_and_rate(0.25);
        assert!((x - 0.5).abs() < 1e-15 && (rate - 2.0).abs() < 1e-15);
        assert_eq!(input.value_and_rate(2.0), (2.0, 0.0));
        assert_eq!(input.value(5.0), 2.0);
        assert_eq!(input.end_s(), 3.0);
    }
}
