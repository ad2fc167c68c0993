//! The window's one store: the design and its history, the settings, the reference and
//! the template in force, and the results — every analysis result tagged with the
//! [`Revision`] of the inputs it was computed for, and the views built from them (the
//! spec sheet's rows, the slider marks). Panels read it; the app changes it by commands
//! and by the results that arrive. "Is this result current?" is [`Store::is_current`].

use std::path::PathBuf;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::analysis::base_study::BaseStudyOptions;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{Analysis, SpeedReference};
use crate::design::{Design, ValidationErrors};
use crate::export::rerun::DEFAULT_VIEWER_URL;
use crate::io::reference::ReferenceChoice;
use crate::ui::closed_loop::ClosedLoopSettings;
use crate::ui::dialogs::Backend;
use crate::ui::history::History;
use crate::ui::plots::{self, Pin};
use crate::ui::recompute::Revision;

/// Session-recording settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RecordingSettings {
    /// Stream the session live to a Rerun viewer when one listens.
    pub stream: bool,
    /// The viewer's gRPC address.
    pub viewer_url: String,
}

impl Default for RecordingSettings {
    fn default() -> Self {
        Self {
            stream: true,
            viewer_url: DEFAULT_VIEWER_URL.to_string(),
        }
    }
}

/// Settings kept between sessions (eframe persistence).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The design open at exit, as TOML.
    pub design_toml: Option<String>,
    /// Its file, if saved.
    pub path: Option<PathBuf>,
    /// Whether it had unsaved edits.
    pub unsaved: bool,
    /// The last saved (or loaded) state of the design, as TOML: what Discard goes back
    /// to when the design has no file (or its file cannot be read any more).
    pub saved_toml: Option<String>,
    /// The folder of the last file chosen in a dialog.
    pub last_folder: Option<PathBuf>,
    /// Which file dialog to use.
    pub file_dialogs: Backend,
    /// Session recording.
    pub recording: RecordingSettings,
    /// The specification sheet's limits (the user's; SPEC §11 by default).
    pub limits: crate::analysis::SpecLimits,
    /// Recently opened or saved design files, newest first.
    pub recent: Vec<PathBuf>,
    /// The mixability reference.
    pub reference: ReferenceChoice,
    /// The base study's range, rule, margin and Bode model.
    pub sweep: BaseStudyOptions,
    /// Design panel options.
    pub panel: DesignPanel,
    /// Closed-loop tool settings.
    pub closed_loop: ClosedLoopSettings,
    /// The Redundancy tab's mode and seized position.
    pub redundancy: crate::ui::redundancy::RedundancySettings,
    /// The central view.
    pub tab: Tab,
    /// What the curve tabs overlay (the Overlays list).
    pub overlays: crate::ui::overlays::OverlaySettings,
}

/// Results of the last valid design, stage by stage.
pub struct Results {
    /// The inputs' revision they were computed for.
    pub revision: Revision,
    /// The design they belong to.
    pub design: Design,
    /// Its model (for the drawings).
    pub servo: crate::model::Servo,
    /// Its static analysis (curves, load/speed, figures, mixability).
    pub analysis: Analysis,
    /// The reference ± the mixability band at its openings.
    pub band: plots::ReferenceBand,
    /// The last redundancy analysis (SPEC §13) and the revision it was computed for: of
    /// this result once it arrived, of an earlier one (shown greyed) until then.
    pub redundancy: Option<(Revision, crate::analysis::redundancy::Redundancy)>,
    /// The reachable domain's view (SPEC §15, E17), with the redundancy and like it.
    pub reachable: Option<(Revision, crate::ui::reachable_view::ReachableView)>,
}

impl Results {
    /// The reachable domain of these results, once it arrived.
    #[must_use]
    pub fn current_reachable(&self) -> Option<&crate::ui::reachable_view::ReachableView> {
        self.reachable
            .as_ref()
            .filter(|(r, _)| *r == self.revision)
            .map(|(_, r)| r)
    }

    /// The redundancy analysis of these results, once it arrived.
    #[must_use]
    pub fn current_redundancy(&self) -> Option<&crate::analysis::redundancy::Redundancy> {
        self.redundancy
            .as_ref()
            .filter(|(r, _)| *r == self.revision)
            .map(|(_, r)| r)
    }
}

/// Timings shown in the status bar, one per stage.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// The last statics stage: curves, load/speed, figures, mixability (ms).
    pub statics_ms: f64,
    /// The last redundancy stage (ms).
    pub redundancy_ms: f64,
    /// The last slider-marks stage (ms).
    pub marks_ms: f64,
    /// CPU time of the previous frame, layout + tessellation (ms), from eframe.
    pub frame_ms: Option<f64>,
}

/// The store.
pub struct Store {
    /// The design being edited.
    pub design: Design,
    pub(crate) history: History,
    pub(crate) saved: Option<Design>,
    /// Its file.
    pub path: Option<PathBuf>,
    /// Persisted settings.
    pub settings: Settings,
    pub(crate) reference: Arc<SpeedReference>,
    /// The reference could not be loaded (the previous one stays).
    pub reference_error: Option<String>,
    /// Last valid results.
    pub results: Option<Results>,
    /// Validation errors of the current design.
    pub errors: Option<ValidationErrors>,
    /// The inputs' revision (design edits, other inputs' changes).
    pub(crate) revision: Revision,
    /// The design the revision was last bumped for.
    pub(crate) requested_design: Option<Design>,
    /// The other inputs the revision was last bumped for.
    pub(crate) requested_inputs: Option<Inputs>,
    /// The revision last asked of the pipeline.
    pub(crate) requested: Option<Revision>,
    /// The slider marks of invalid ranges (of the current design, or the previous one
    /// while they are computed).
    pub marks: Option<Arc<crate::ui::recompute::Marks>>,
    /// Why the last redundancy analysis failed.
    pub redundancy_message: Option<String>,
    /// Why the last reachable domain (computed with the redundancy stage) failed.
    pub reachable_message: Option<String>,
    /// The spec sheet's rows as drawn.
    pub(crate) spec_view: crate::ui::sheet_view::SpecView,
    /// What the spec sheet was last built from.
    pub(crate) spec_key: Option<SpecKey>,
    /// Pinned designs.
    pub pins: Vec<Pin>,
    /// The spec checklist shown (static items, plus the closed-loop ones when current).
    pub spec_items: Vec<crate::analysis::SpecItem>,
    /// The manufacturing rules the shown results' design breaks (SPEC §16), with the
    /// limits in force: rebuilt with the spec sheet, never in a frame.
    pub manufacturing_warnings: Vec<crate::analysis::spec::manufacturing::RuleWarning>,
    /// The jack against the spec's reversibility loads (SPEC §17, E19) of the shown
    /// results' design: rebuilt with the spec sheet.
    pub jack_check: Option<
        Result<
            crate::analysis::statics::jack_sizing::JackCheck,
            crate::model::jack::JackSizingError,
        >,
    >,
    /// The Bode template in force (loaded when chosen, not per frame).
    pub(crate) template: Template,
    /// Timings.
    pub timings: Timings,
    /// The opening under the pointer on the plots (% of x_max): the drawings' cursor.
    pub cursor_pct: f64,
    /// A measured frequency response drawn over the Bode plots (SPEC §15).
    pub measured_bode: Option<crate::analysis::dynamics::measured::MeasuredBode>,
    /// Its file (what *Lower limit from measured* builds the template from).
    pub measured_bode_path: Option<PathBuf>,
    /// The last applied tool result's start design and the design it made (the one
    /// Apply rule, [`crate::ui::apply::Baseline`]).
    pub last_applied: Option<(Design, Design)>,
}

impl Store {
    /// A store on `design` (its file `path`, its last saved state `saved`) with
    /// `settings`, nothing computed yet.
    pub(crate) fn new(
        design: Design,
        saved: Option<Design>,
        path: Option<PathBuf>,
        settings: Settings,
    ) -> Self {
        Self {
            history: History::new(design.clone()),
            design,
            saved,
            path,
            reference: Arc::new(crate::io::reference::default_reference()),
            reference_error: None,
            results: None,
            errors: None,
            revision: crate::ui::recompute::Revision::default(),
            requested_design: None,
            requested_inputs: None,
            requested: None,
            marks: None,
            redundancy_message: None,
            reachable_message: None,
            spec_view: crate::ui::sheet_view::SpecView::default(),
            spec_key: None,
            pins: Vec::new(),
            spec_items: Vec::new(),
            manufacturing_warnings: Vec::new(),
            jack_check: None,
            template: Template::provisional_default(),
            timings: Timings::default(),
            cursor_pct: 20.0,
            measured_bode: None,
            measured_bode_path: None,
            last_applied: None,
            settings,
        }
    }

    /// What a tool's result is current against (the one Apply rule).
    #[must_use]
    pub fn baseline(&self) -> crate::ui::apply::Baseline<'_> {
        crate::ui::apply::Baseline {
            current: &self.design,
            last_applied: self.last_applied.as_ref(),
        }
    }

    /// The inputs' revision now.
    #[must_use]
    pub fn revision(&self) -> Revision {
        self.revision
    }

    /// True when a result tagged `revision` is of the current design and inputs: the one
    /// test of every tab.
    #[must_use]
    pub fn is_current(&self, revision: Revision) -> bool {
        revision == self.revision
    }

    /// The Bode template in force.
    #[must_use]
    pub fn template(&self) -> &Template {
        &self.template
    }

    /// The mixability reference in use, shared (a job's input, compared by pointer).
    #[must_use]
    pub fn reference_shared(&self) -> Arc<SpeedReference> {
        self.reference.clone()
    }

    /// The mixability reference in use.
    #[must_use]
    pub fn reference(&self) -> &SpeedReference {
        &self.reference
    }

    /// True when the design differs from the file (or was never saved).
    #[must_use]
    pub fn unsaved(&self) -> bool {
        self.saved.as_ref() != Some(&self.design)
    }

    /// True when the shown results are not those of the current design and inputs.
    #[must_use]
    pub fn stale(&self) -> bool {
        self.results.as_ref().is_none_or(|r| {
            !self.is_current(r.revision) || self.requested_design.as_ref() != Some(&self.design)
        })
    }

    /// The static analysis of the shown results (the last valid design's).
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis> {
        self.results.as_ref().map(|r| &r.analysis)
    }

    /// The spec sheet's rows as drawn.
    #[must_use]
    pub fn spec_view(&self) -> &crate::ui::sheet_view::SpecView {
        &self.spec_view
    }

    /// Window title: design name, unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        format!(
            "{}{} — Servo valve designer",
            self.design.name,
            if self.unsaved() { " *" } else { "" }
        )
    }
}

/// Central views (also the command line's `screenshot --view`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
pub enum Tab {
    /// All plots.
    #[default]
    Overview,
    /// Speed gain and mixability.
    SpeedGain,
    /// Flow gain.
    FlowGain,
    /// Pressure gain.
    PressureGain,
    /// Internal leakage.
    Leakage,
    /// Load/speed diagram.
    LoadSpeed,
    /// Tandem bodies and degraded modes (SPEC §13).
    Redundancy,
    /// Small-base sweep.
    Sweep,
    /// Closed-loop Bode diagram.
    Bode,
    /// Closed-loop time response.
    TimeResponse,
    /// The reachable amplitude–frequency domain (SPEC §15, E17).
    Reachable,
    /// The stability matrix (SPEC §15).
    Stability,
    /// Measured curves, model update, asymptotic method.
    TestBench,
    /// Pre-design, DOE, Monte Carlo, trapezoid optimiser.
    Exploration,
    /// Two designs side by side (SPEC §17).
    Compare,
}

impl Tab {
    /// Every tab with its label, in the order of the tab bar.
    pub const ALL: [(Self, &'static str); 15] = [
        (Self::Overview, "Overview"),
        (Self::SpeedGain, "Speed gain"),
        (Self::FlowGain, "Flow gain"),
        (Self::PressureGain, "Pressure gain"),
        (Self::Leakage, "Leakage"),
        (Self::LoadSpeed, "Load/speed"),
        (Self::Redundancy, "Redundancy"),
        (Self::Sweep, "Trapezoid sweep"),
        (Self::Bode, "Bode"),
        (Self::TimeResponse, "Time response"),
        (Self::Reachable, "Reachable domain"),
        (Self::Stability, "Stability"),
        (Self::TestBench, "Test bench"),
        (Self::Exploration, "Exploration"),
        (Self::Compare, "Compare"),
    ];
}

impl Tab {
    /// The curve tabs: they draw the overlays and show the Overlays list.
    #[must_use]
    pub fn draws_overlays(self) -> bool {
        matches!(
            self,
            Self::Overview
                | Self::SpeedGain
                | Self::FlowGain
                | Self::PressureGain
                | Self::Leakage
                | Self::LoadSpeed
                | Self::Bode
        )
    }
}

/// The inputs besides the design that stage 1 reads.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Inputs {
    pub(crate) limits: crate::analysis::SpecLimits,
    pub(crate) reference: usize,
    pub(crate) seized_at_m: Option<f64>,
    pub(crate) measured: u64,
    pub(crate) flow_test: u64,
}

/// What the spec sheet joins: it is rebuilt when this changes.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SpecKey {
    pub(crate) results: Option<(Revision, Option<Revision>)>,
    pub(crate) closed_loop: u64,
    pub(crate) limits: crate::analysis::SpecLimits,
}

/// The design panel's own settings (not part of the design), kept with the session.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct DesignPanel {
    /// The four radii move together.
    pub lock_radii: bool,
}
