//! The curve tabs' overlays (SPEC §19): which are switched on ([`OverlaySettings`], kept
//! with the session) and what is shown this frame ([`Shown`]: the reference, the compared
//! design, the imported measurements) — what the plots, *Save plot as* and *Export
//! review…* draw. The list that switches them is `panels::overlays`.

use serde::{Deserialize, Serialize};

use crate::analysis::Analysis;
use crate::analysis::dynamics::bode::BodePoint;
use crate::analysis::dynamics::measured::MeasuredBode;
use crate::export::figure::curves::Ghost;
use crate::export::figure::overlay::Measurements;
use crate::palette;

/// Which overlays the curve tabs draw, kept with the session. Each pin has its own
/// `visible` besides (`Command::ShowPin`).
// One switch per entry of the list, each independent of the others: a bool each.
#[allow(clippy::struct_excessive_bools)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct OverlaySettings {
    /// The mixability reference and its ± tolerance band on the speed gain.
    pub reference: bool,
    /// The design of the last comparison (Compare tab), dashed on every curve tab.
    pub compared: bool,
    /// The test bench's measured curves (flow, P1, P2, leakage, speed).
    pub bench: bool,
    /// The valve's flowmeter test: its flow and the speed gain it predicts.
    pub flow_test: bool,
    /// The servo bench's no-load rod speeds on the speed gain.
    pub servo_bench: bool,
    /// The measured frequency response on the Bode tab.
    pub measured_bode: bool,
}

impl Default for OverlaySettings {
    fn default() -> Self {
        Self {
            reference: true,
            compared: true,
            bench: true,
            flow_test: true,
            servo_bench: true,
            measured_bode: true,
        }
    }
}

/// The compared design as the curve tabs draw it.
#[derive(Clone, Debug)]
pub struct Compared<'a> {
    /// Its legend entry (`A: …`, or `adapted: …` for the adapted valve).
    pub name: String,
    /// Its static analysis.
    pub analysis: &'a Analysis,
    /// Its Bode points, when its closed loop was computed.
    pub bode: Option<&'a [BodePoint]>,
}

impl<'a> Compared<'a> {
    /// As a figure ghost.
    #[must_use]
    pub fn ghost(&'a self) -> Ghost<'a> {
        Ghost {
            name: &self.name,
            color: palette::COMPARED,
            curves: &self.analysis.curves,
            load_speed: &self.analysis.load_speed,
            bode: self.bode,
        }
    }
}

/// What the curve tabs overlay this frame: what is loaded and switched on.
#[derive(Clone, Debug, Default)]
pub struct Shown<'a> {
    /// Draw the reference and its band.
    pub reference: bool,
    /// The compared design.
    pub compared: Option<Compared<'a>>,
    /// The imported curves.
    pub measured: Measurements<'a>,
    /// The measured frequency response.
    pub measured_bode: Option<&'a MeasuredBode>,
}
