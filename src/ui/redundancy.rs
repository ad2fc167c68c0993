//! The Redundancy tab's settings (SPEC §13): the servo mode shown and where the main
//! spool is seized; the closed loop runs in the same mode.

use serde::{Deserialize, Serialize};

use crate::units::mm_to_m;

/// What the tab shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Both bodies drive the rod (E15).
    #[default]
    Tandem,
    /// Body 1's circuit lost: body 2 drives against both bodies' seals.
    Body1Lost,
    /// Body 2's circuit lost: body 1 drives.
    Body2Lost,
    /// The main spool seized in its back-up spool at `X_s`.
    Seized,
}

impl Mode {
    /// Every mode with its selector label.
    pub const ALL: [(Self, &'static str); 4] = [
        (Self::Tandem, "nominal tandem"),
        (Self::Body1Lost, "body 1 lost"),
        (Self::Body2Lost, "body 2 lost"),
        (Self::Seized, "main spool seized"),
    ];

    /// Its label.
    #[must_use]
    pub fn label(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(m, _)| *m == self)
            .map_or("", |(_, l)| *l)
    }

    /// The analysis' servo mode of `design` in this mode (δ from the design, `seized_at_m`
    /// as the tab sets it), for the closed loop (SPEC §15).
    #[must_use]
    pub fn servo_mode(
        self,
        design: &crate::design::Design,
        seized_at_m: Option<f64>,
    ) -> crate::analysis::dynamics::modes::ServoMode {
        use crate::analysis::dynamics::modes::ServoMode;
        match self {
            Self::Tandem => ServoMode::Tandem {
                desync_m: crate::units::um_to_m(design.desync_um()),
            },
            Self::Body1Lost => ServoMode::Body1Lost,
            Self::Body2Lost => ServoMode::Body2Lost,
            Self::Seized => ServoMode::Seized { at_m: seized_at_m },
        }
    }
}

/// The tab's settings (kept with the session).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RedundancySettings {
    /// The mode shown.
    pub mode: Mode,
    /// Where the main spool is seized, `X_s` (mm); `None`: `+x_max` (the worst case).
    pub seized_mm: Option<f64>,
}

impl RedundancySettings {
    /// The seized position for the analysis (m), kept inside `±x_max` when the stroke
    /// changed under it.
    #[must_use]
    pub fn seized_at_m(&self, x_max_mm: f64) -> Option<f64> {
        self.seized_mm
            .map(|s| mm_to_m(s.clamp(-x_max_mm.abs(), x_max_mm.abs())))
    }
}
