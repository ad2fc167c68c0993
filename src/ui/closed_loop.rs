//! The closed-loop tool's settings (kept with the session): the Bode sweep's frequencies
//! and amplitude, the time response's input, the servo mode. The job that runs them is
//! `ui::tools::closed_loop`.

use serde::{Deserialize, Serialize};

pub use crate::io::templates::TemplateChoice;

use crate::analysis::dynamics::bode;
use crate::analysis::dynamics::modes::ServoMode;
use crate::model::closed_loop::Input;
use crate::ui::redundancy::Mode;

/// Input of the time-response view.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeInputKind {
    /// A step on the lever.
    #[default]
    Step,
    /// A sine on the lever.
    Sine,
}

/// Settings of the closed-loop tool (persisted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ClosedLoopSettings {
    /// Transferometer lever amplitude (mm).
    pub amplitude_mm: f64,
    /// Lowest frequency (Hz).
    pub freq_min_hz: f64,
    /// Highest frequency (Hz).
    pub freq_max_hz: f64,
    /// Number of log-spaced frequencies.
    pub freq_count: usize,
    /// Also run the amplitude sweep (0.1, 0.35, 1, 3 mm).
    pub amplitude_sweep: bool,
    /// Template.
    pub template: TemplateChoice,
    /// Time-response input.
    pub time_input: TimeInputKind,
    /// Time-response amplitude at the lever (mm).
    pub time_amplitude_mm: f64,
    /// Time-response sine frequency (Hz).
    pub time_freq_hz: f64,
    /// Time-response duration (s).
    pub time_duration_s: f64,
    /// The servo mode of the loop (SPEC §15): `None`, body 1 alone; else a mode of the
    /// whole servo (the Redundancy tab's modes; quasi-static, on the mode's rod speed
    /// gain).
    pub mode: Option<Mode>,
}

impl Default for ClosedLoopSettings {
    fn default() -> Self {
        Self {
            amplitude_mm: 1.0,
            freq_min_hz: 0.1,
            freq_max_hz: 10.0,
            freq_count: 21,
            amplitude_sweep: false,
            template: TemplateChoice::Shipped,
            time_input: TimeInputKind::Step,
            time_amplitude_mm: 1.0,
            time_freq_hz: 1.0,
            time_duration_s: 0.5,
            mode: None,
        }
    }
}

impl ClosedLoopSettings {
    /// The frequencies (Hz).
    #[must_use]
    pub fn freqs_hz(&self) -> Vec<f64> {
        bode::log_spaced(
            self.freq_min_hz.max(1e-3),
            self.freq_max_hz.max(self.freq_min_hz * 1.01),
            self.freq_count.clamp(2, 101),
        )
    }

    pub(crate) fn time_input(&self) -> Input {
        let amplitude_m = crate::units::mm_to_m(self.time_amplitude_mm);
        match self.time_input {
            TimeInputKind::Step => Input::Step {
                amplitude_m,
                at_s: 0.02 * self.time_duration_s,
            },
            TimeInputKind::Sine => Input::Sine {
                amplitude_m,
                freq_hz: self.time_freq_hz,
            },
        }
    }
}

/// What the job was started for: the design's revision (its edit count in the window)
/// and the tool's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct JobKey {
    /// The design's revision.
    pub design_revision: u64,
    /// The settings.
    pub settings: ClosedLoopSettings,
    /// The servo mode the settings' choice gives for this design (`None`: body 1 alone).
    pub mode: Option<ServoMode>,
}
