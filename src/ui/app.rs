//! The designer's window: owns the design, its history and a cache of results; panels
//! edit the design or return commands, the app applies them after the frame. The window
//! computes nothing itself: analyses come from the recompute worker.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use egui::{Key, KeyboardShortcut, Modifiers, RichText, Ui};
use serde::{Deserialize, Serialize};

use super::bode_view;
use super::closed_loop::{
    ClosedLoopOutput, ClosedLoopSettings, ClosedLoopState, JobKey, TemplateChoice,
};
use super::compute::{Job, Recompute};
use super::design_panel::{DesignPanel, PanelInputs};
use super::dialogs::{Backend, FileDialogs, Purpose};
use super::explore::{ExploreAction, ExploreState};
use super::history::History;
use super::plots::{self, Pin, PlotInputs, ZoomRequest};
use super::spec_panel;
use super::sweep::SweepState;
use super::test_bench::{BenchAction, BenchState};
use super::widgets::{ERROR, WARNING, color, number};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::statics::sweep::SweepSpec;
use crate::analysis::{Analysis, AnalysisOptions, ReferenceKind, SpeedReference};
use crate::design::{Design, ValidationErrors, presets};
use crate::export::rerun::{
    self as rerun_export, DEFAULT_VIEWER_URL, DesignExport, PinExport, SessionRecorder,
};
use crate::export::{csv, write_atomic};
use crate::palette;

const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const SAVE_AS: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::S);
const RECORD: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::R);
const EXPORT_RRD: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::E);
const MAX_RECENT: usize = 8;

pub use crate::io::reference::ReferenceChoice;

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
    /// The small-base sweep's range.
    pub sweep: SweepSpec,
    /// Design panel options.
    pub panel: DesignPanel,
    /// Closed-loop tool settings.
    pub closed_loop: ClosedLoopSettings,
    /// The central view.
    pub tab: Tab,
}

/// Central views.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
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
    /// Small-base sweep.
    Sweep,
    /// Closed-loop Bode diagram.
    Bode,
    /// Closed-loop time response.
    TimeResponse,
    /// Measured curves, model update, asymptotic method.
    TestBench,
    /// Pre-design, DOE, Monte Carlo, trapezoid optimiser.
    Exploration,
}

impl Tab {
    const ALL: [(Self, &'static str); 11] = [
        (Self::Overview, "Overview"),
        (Self::SpeedGain, "Speed gain"),
        (Self::FlowGain, "Flow gain"),
        (Self::PressureGain, "Pressure gain"),
        (Self::Leakage, "Leakage"),
        (Self::LoadSpeed, "Load/speed"),
        (Self::Sweep, "Trapezoid sweep"),
        (Self::Bode, "Bode"),
        (Self::TimeResponse, "Time response"),
        (Self::TestBench, "Test bench"),
        (Self::Exploration, "Exploration"),
    ];
}

/// Intents from menus, shortcuts and panels, applied after the frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Start from the default design.
    New,
    /// Open a design through a dialog.
    OpenDialog,
    /// Open this design file.
    OpenPath(PathBuf),
    /// Load a preset.
    LoadPreset(String),
    /// Save to the current file (or ask for one).
    Save,
    /// Save under a new name.
    SaveAs,
    /// Export the current curves as CSV through a dialog.
    ExportCsv,
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
    /// Use this reference.
    SetReference(ReferenceChoice),
    /// Pick a reference design file through a dialog.
    PickReferenceDesign,
    /// Pick a measured reference CSV through a dialog.
    PickReferenceCsv,
    /// Pin the current design.
    Pin,
    /// Start the small-base sweep.
    StartSweep,
    /// Cancel the sweep.
    CancelSweep,
    /// Pick a Bode template file through a dialog.
    PickTemplate,
    /// Use the shipped provisional template.
    ShippedTemplate,
    /// Export the current design as a Rerun recording through a dialog.
    ExportRrd,
    /// Start or stop recording the session.
    ToggleRecording,
    /// Save the session recording through a dialog.
    SaveSession,
    /// Use this kind of file dialog.
    SetFileDialogs(Backend),
    /// A test-bench tab action.
    Bench(BenchAction),
    /// An exploration tab action.
    Explore(ExploreAction),
    /// Close the window (asking about unsaved edits).
    Quit,
}

/// What waits for the user's answer about unsaved edits.
#[derive(Clone, Debug, PartialEq)]
enum Pending {
    Command(Command),
    Close,
}

/// A message in the status bar.
#[derive(Clone, Debug)]
pub struct Status {
    /// Text.
    pub text: String,
    /// An error (red) or information.
    pub error: bool,
}

/// Results of the last valid design.
pub struct Results {
    /// The design they belong to.
    pub design: Design,
    /// Its analysis.
    pub analysis: Analysis,
}

/// Timings shown in the status bar.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Last recompute (ms).
    pub recompute_ms: f64,
    /// CPU time of the previous frame, layout + tessellation (ms), from eframe.
    pub frame_ms: Option<f64>,
}

/// The application.
pub struct DesignerApp {
    /// The design being edited.
    pub design: Design,
    history: History,
    saved: Option<Design>,
    /// Its file.
    pub path: Option<PathBuf>,
    /// Persisted settings.
    pub settings: Settings,
    reference: Arc<SpeedReference>,
    /// The reference could not be loaded (the previous one stays).
    pub reference_error: Option<String>,
    /// Last valid results.
    pub results: Option<Results>,
    /// Validation errors of the current design.
    pub errors: Option<ValidationErrors>,
    compute: Recompute,
    requested: Option<Design>,
    /// Pinned designs.
    pub pins: Vec<Pin>,
    /// The small-base sweep.
    pub sweep: SweepState,
    /// The closed-loop job.
    pub closed_loop: ClosedLoopState,
    /// The spec checklist shown (static items, plus the closed-loop ones when current).
    pub spec_items: Vec<crate::analysis::SpecItem>,
    /// The session recording, while on.
    pub recorder: Option<SessionRecorder>,
    /// Where a session recording is saved on exit (None: eframe's storage folder,
    /// `sessions/`).
    pub session_dir: Option<PathBuf>,
    /// The test-bench tab.
    pub bench: BenchState,
    /// The exploration tab.
    pub explore: ExploreState,
    cursor_pct: f64,
    zoom: Option<ZoomRequest>,
    zoomed: bool,
    /// Status bar message.
    pub status: Option<Status>,
    /// The file dialogs (system picker or in-window).
    pub dialogs: FileDialogs,
    /// The Bode template in force (loaded when chosen, not per frame).
    template: Template,
    /// What waits for a save through the dialog (the answer "Save" to the unsaved-changes
    /// question): it runs once the design is saved, and is dropped if the dialog is
    /// cancelled.
    after_save: Option<Pending>,
    /// Commands for the next frame.
    queued: Vec<Command>,
    /// An error to show until dismissed (e.g. a file that failed to open).
    pub error_banner: Option<String>,
    pending: Option<Pending>,
    allow_close: bool,
    last_title: String,
    /// Timings.
    pub timings: Timings,
    /// How long a frame waits for a recompute before showing the old result greyed.
    pub compute_budget: Duration,
    /// Show timings in the status bar (off for reproducible snapshots).
    pub show_timings: bool,
    wake: Arc<dyn Fn() + Send + Sync>,
}

impl DesignerApp {
    /// The app as eframe starts it: the last session if one was saved, else the default.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let settings: Settings = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        Self::with_settings(&cc.egui_ctx, settings)
    }

    /// The app on the default design with default settings (tests, screenshots).
    #[must_use]
    pub fn fresh(ctx: &egui::Context) -> Self {
        Self::with_settings(ctx, Settings::default())
    }

    /// The app restored from `settings`.
    #[must_use]
    pub fn with_settings(ctx: &egui::Context, settings: Settings) -> Self {
        let ctx = ctx.clone();
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(move || ctx.request_repaint());
        let w = wake.clone();
        let restored = settings
            .design_toml
            .as_deref()
            .and_then(|t| Design::from_toml_str(t).ok());
        let design = restored.clone().unwrap_or_default();
        let saved = if settings.unsaved {
            settings
                .saved_toml
                .as_deref()
                .and_then(|t| Design::from_toml_str(t).ok())
        } else {
            Some(design.clone())
        };
        let mut dialogs = FileDialogs::default();
        if Backend::from_env().is_none() {
            dialogs.backend = settings.file_dialogs;
        }
        dialogs.last_folder.clone_from(&settings.last_folder);
        let mut app = Self {
            history: History::new(design.clone()),
            design,
            saved,
            path: if restored.is_some() {
                settings.path.clone()
            } else {
                None
            },
            reference: Arc::new(crate::io::reference::default_reference()),
            reference_error: None,
            results: None,
            errors: None,
            compute: Recompute::new(move || w()),
            requested: None,
            pins: Vec::new(),
            sweep: SweepState::default(),
            closed_loop: ClosedLoopState::default(),
            spec_items: Vec::new(),
            recorder: None,
            session_dir: None,
            bench: BenchState::default(),
            explore: ExploreState::default(),
            cursor_pct: 20.0,
            zoom: None,
            zoomed: false,
            status: None,
            dialogs,
            template: Template::provisional_default(),
            after_save: None,
            queued: Vec::new(),
            error_banner: None,
            pending: None,
            allow_close: false,
            last_title: String::new(),
            timings: Timings::default(),
            compute_budget: Duration::from_millis(6),
            show_timings: true,
            wake,
            settings,
        };
        let choice = app.settings.reference.clone();
        if let Err(e) = app.set_reference(&choice) {
            app.reference_error = Some(e);
            app.settings.reference = ReferenceChoice::Shipped;
        }
        match crate::io::templates::load(&app.settings.closed_loop.template) {
            Ok(t) => app.template = t,
            Err(e) => {
                app.settings.closed_loop.template = TemplateChoice::Shipped;
                app.fail(format!("{e}; using the shipped provisional template"));
            }
        }
        app
    }

    /// The Bode template in force.
    #[must_use]
    pub fn template(&self) -> &Template {
        &self.template
    }

    /// The mixability reference in use.
    #[must_use]
    pub fn reference(&self) -> &SpeedReference {
        &self.reference
    }

    /// True once the window was asked to close and nothing holds it (no unsaved edits, or
    /// the user answered the question).
    #[must_use]
    pub fn closing(&self) -> bool {
        self.allow_close
    }

    /// True when the design differs from the file (or was never saved).
    #[must_use]
    pub fn unsaved(&self) -> bool {
        self.saved.as_ref() != Some(&self.design)
    }

    /// True when the shown results are not those of the current design.
    #[must_use]
    pub fn stale(&self) -> bool {
        self.results
            .as_ref()
            .is_none_or(|r| r.design != self.design)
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

    // ----- commands -------------------------------------------------------------------

    /// Applies a command (asking first when it would discard unsaved edits).
    pub fn apply(&mut self, ui: &Ui, command: Command) {
        let discards = matches!(
            command,
            Command::New | Command::OpenDialog | Command::OpenPath(_) | Command::LoadPreset(_)
        );
        if discards && self.unsaved() {
            self.pending = Some(Pending::Command(command));
            return;
        }
        self.apply_now(ui, command);
    }

    fn apply_now(&mut self, ui: &Ui, command: Command) {
        let stem = file_stem(&self.design.name);
        match command {
            Command::New => self.replace_design(Design::default(), None, "new design"),
            Command::OpenDialog => self.ask_file(Purpose::OpenDesign, None),
            Command::OpenPath(path) => self.open_path(&path),
            Command::LoadPreset(name) => match presets::load(&name) {
                Ok(d) => self.replace_design(d, None, &format!("preset {name}")),
                Err(e) => self.fail(e.to_string()),
            },
            Command::Save => match self.path.clone() {
                Some(path) => {
                    self.save_to(&path);
                    self.after_saved();
                }
                None => self.apply_now(ui, Command::SaveAs),
            },
            Command::SaveAs => self.ask_file(Purpose::SaveDesign, Some(format!("{stem}.toml"))),
            Command::ExportCsv => {
                self.ask_file(Purpose::ExportCurves, Some(format!("{stem}-curves.csv")));
            }
            Command::Undo => {
                if let Some(d) = self.history.undo(&self.design) {
                    self.design = d;
                    self.info("undo");
                }
            }
            Command::Redo => {
                if let Some(d) = self.history.redo(&self.design) {
                    self.design = d;
                    self.info("redo");
                }
            }
            Command::SetReference(choice) => {
                if let Err(e) = self.set_reference(&choice) {
                    self.fail(e);
                }
            }
            Command::PickReferenceDesign => self.ask_file(Purpose::ReferenceDesign, None),
            Command::PickReferenceCsv => self.ask_file(Purpose::ReferenceCsv, None),
            Command::Pin => self.pin(),
            Command::StartSweep => self.start_sweep(),
            Command::CancelSweep => self.sweep.cancel("cancelled"),
            Command::ExportRrd => self.ask_file(Purpose::ExportRrd, Some(format!("{stem}.rrd"))),
            Command::ToggleRecording => {
                if self.recorder.is_some() {
                    self.stop_recording();
                } else {
                    let url = self.settings.recording.viewer_url.clone();
                    let stream = self.settings.recording.stream.then_some(url.as_str());
                    self.start_recording(stream);
                }
            }
            Command::SaveSession => {
                if self.recorder.is_some() {
                    self.ask_file(Purpose::SaveSession, Some("session.rrd".into()));
                } else {
                    self.fail(
                        "no session is being recorded: Recording → Record session starts one",
                    );
                }
            }
            Command::SetFileDialogs(backend) => {
                self.dialogs.backend = backend;
                self.settings.file_dialogs = backend;
            }
            Command::Explore(ExploreAction::Run) => {
                if self.errors.is_some() {
                    self.fail("fix the invalid values before running a tool");
                } else {
                    let wake = self.wake.clone();
                    self.explore
                        .start(&self.design, &self.reference, &self.template, wake);
                }
            }
            Command::Explore(ExploreAction::Cancel) => self.explore.cancel(),
            Command::Explore(ExploreAction::Apply(d)) => {
                self.apply_design(*d, "applied the exploration result (Ctrl+Z undoes)");
            }
            Command::Explore(ExploreAction::ExportCsv) => {
                self.ask_file(Purpose::ExploreCsv, Some("results.csv".into()));
            }
            Command::Explore(ExploreAction::ImportDoeResults) => {
                self.ask_file(Purpose::DoeResults, None);
            }
            Command::Bench(BenchAction::Load) => self.ask_file(Purpose::MeasuredCsv, None),
            Command::Bench(BenchAction::RunFit) => {
                let wake = self.wake.clone();
                self.bench.start_fit(&self.design, wake);
            }
            Command::Bench(BenchAction::CancelFit) => self.bench.cancel_fit(),
            Command::Bench(BenchAction::ApplyFit) => self.apply_fit(),
            Command::Bench(BenchAction::Calibrate) => self.bench.calibrate(),
            Command::Bench(BenchAction::AddStep) => self.bench.add_step(),
            Command::PickTemplate => self.ask_file(Purpose::Template, None),
            Command::ShippedTemplate => self.set_template(TemplateChoice::Shipped),
            Command::Quit => {
                if self.unsaved() && !self.allow_close {
                    self.pending = Some(Pending::Close);
                } else {
                    self.allow_close = true;
                    ui.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }

    /// Opens a file dialog; the system picker answers at once, the in-window dialog on a
    /// later frame (through [`Self::file_chosen`] either way).
    fn ask_file(&mut self, purpose: Purpose, file_name: Option<String>) {
        if !self.dialogs.uses_system() && self.dialogs.backend == Backend::Automatic {
            self.info(
                "no system file picker here (it needs an xdg desktop portal or zenity): \
                 using the in-window dialog",
            );
        }
        if let Some((purpose, path)) = self.dialogs.request(purpose, file_name) {
            self.file_chosen(purpose, &path);
        }
        if !self.dialogs.is_open() {
            // The system picker has answered: whatever waited for a save and was not
            // run by it is dropped.
            self.after_save = None;
        }
    }

    /// Does what the chosen file was asked for.
    pub fn file_chosen(&mut self, purpose: Purpose, path: &Path) {
        self.settings
            .last_folder
            .clone_from(&self.dialogs.last_folder);
        match purpose {
            Purpose::OpenDesign => self.open_path(path),
            Purpose::SaveDesign => {
                self.save_to(path);
                self.after_saved();
            }
            Purpose::ExportCurves => self.export_csv(path),
            Purpose::ReferenceDesign => {
                if let Err(e) = self.set_reference(&ReferenceChoice::DesignFile(path.into())) {
                    self.fail(e);
                }
            }
            Purpose::ReferenceCsv => {
                if let Err(e) = self.set_reference(&ReferenceChoice::MeasuredCsv(path.into())) {
                    self.fail(e);
                }
            }
            Purpose::Template => self.set_template(TemplateChoice::File(path.into())),
            Purpose::ExportRrd => self.export_rrd(path),
            Purpose::SaveSession => self.save_session(path),
            Purpose::MeasuredCsv => self.load_measured_path(path),
            Purpose::ExploreCsv => self.export_explore_csv(path),
            Purpose::DoeResults => self.import_doe_results(path),
        }
    }

    /// After a save asked for by the unsaved-changes question: queues what waited for
    /// it, if the design is now saved (a failed save keeps it unsaved and drops it).
    fn after_saved(&mut self) {
        let Some(pending) = self.after_save.take() else {
            return;
        };
        if self.unsaved() {
            return;
        }
        match pending {
            Pending::Command(c) => self.queued.push(c),
            Pending::Close => {
                self.allow_close = true;
                self.queued.push(Command::Quit);
            }
        }
    }

    /// Reads real test results (CSV) into the DOE; on failure says why (with the line)
    /// and keeps the previous result.
    pub fn import_doe_results(&mut self, path: &Path) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let known: Vec<String> = self
            .design
            .numeric_parameters()
            .into_iter()
            .map(|(k, _)| k)
            .collect();
        let loaded = crate::io::read_text(path)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::io::doe_results::read_doe_results(&t, |c| {
                    known.iter().any(|k| k == c) || c == "fluid.temperature_c"
                })
                .map_err(|e| format!("invalid test results {}: {e}", path.display()))
            });
        match loaded {
            Ok(r) => {
                self.explore.import_doe_results(r, &name);
                self.info(format!("imported test results {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    fn info(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: false,
        });
    }

    fn fail(&mut self, text: impl Into<String>) {
        let text = text.into();
        self.status = Some(Status {
            text: text.clone(),
            error: true,
        });
        self.error_banner = Some(text);
    }

    fn replace_design(&mut self, design: Design, path: Option<PathBuf>, what: &str) {
        self.history = History::new(design.clone());
        self.saved = Some(design.clone());
        self.design = design;
        self.path = path;
        self.error_banner = None;
        self.info(format!("loaded {what}"));
    }

    /// Replaces the design (no unsaved-changes question: the caller decides), e.g. for
    /// screenshots and tests.
    pub fn load_design(&mut self, design: Design, what: &str) {
        self.replace_design(design, None, what);
    }

    /// Switches the central view.
    pub fn set_tab(&mut self, tab: Tab) {
        self.settings.tab = tab;
    }

    /// Starts the small-base sweep (as the Run sweep button does).
    pub fn run_sweep(&mut self) {
        self.start_sweep();
    }

    /// Opens a design file; on failure says why and leaves the open design untouched.
    pub fn open_path(&mut self, path: &Path) {
        let loaded = crate::io::design::load_file(path).map_err(|e| format!("cannot open: {e}"));
        match loaded {
            Ok(d) => {
                self.remember(path);
                self.replace_design(d, Some(path.to_path_buf()), &path.display().to_string());
            }
            Err(e) => self.fail(e),
        }
    }

    /// Saves the design atomically to `path`.
    pub fn save_to(&mut self, path: &Path) {
        match write_atomic(path, self.design.to_toml_string().as_bytes()) {
            Ok(()) => {
                self.saved = Some(self.design.clone());
                self.path = Some(path.to_path_buf());
                self.remember(path);
                self.info(format!("saved {}", path.display()));
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Writes the current curves as CSV (the `curves` command's columns).
    pub fn export_csv(&mut self, path: &Path) {
        let Some(results) = &self.results else {
            self.fail("no valid result to export");
            return;
        };
        let written = csv::curves_to_csv(&results.analysis.curves)
            .map_err(|e| e.to_string())
            .and_then(|text| write_atomic(path, text.as_bytes()).map_err(|e| e.to_string()));
        match written {
            Ok(()) => self.info(format!("exported {}", path.display())),
            Err(e) => self.fail(e),
        }
    }

    fn remember(&mut self, path: &Path) {
        let recent = &mut self.settings.recent;
        recent.retain(|p| p != path);
        recent.insert(0, path.to_path_buf());
        recent.truncate(MAX_RECENT);
    }

    /// Switches the reference; on failure the previous one stays.
    ///
    /// # Errors
    /// Why the reference could not be loaded.
    pub fn set_reference(&mut self, choice: &ReferenceChoice) -> Result<(), String> {
        let reference = crate::io::reference::load(choice, AnalysisOptions::default().points)
            .map_err(|e| e.to_string())?;
        self.reference = Arc::new(reference);
        self.settings.reference = choice.clone();
        self.reference_error = None;
        // The mixability changes: recompute.
        self.requested = None;
        Ok(())
    }

    /// Exports the current design (last valid results, Bode when computed, pins) as an
    /// .rrd file, written atomically.
    pub fn export_rrd(&mut self, path: &Path) {
        let Some(r) = &self.results else {
            self.fail("no valid result to export");
            return;
        };
        let template = &self.template;
        let cl = self
            .closed_loop
            .last
            .as_ref()
            .filter(|(k, _)| k.design == r.design)
            .map(|(_, o)| &o.main);
        let pins: Vec<PinExport<'_>> = self
            .pins
            .iter()
            .map(|p| PinExport {
                name: &p.name,
                design: &p.design,
                curves: &p.curves,
                bode: p.bode.as_deref(),
            })
            .collect();
        let export = DesignExport {
            design: &r.design,
            analysis: &r.analysis,
            spec: &self.spec_items,
            reference: &self.reference,
            closed_loop: cl.map(|c| (c, template)),
            pins: &pins,
        };
        match rerun_export::export_design(&export, path) {
            Ok(()) => self.info(format!("exported {}", path.display())),
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Starts recording the session (`viewer_url`: also streamed live to the Rerun viewer
    /// listening there, when one is).
    pub fn start_recording(&mut self, viewer_url: Option<&str>) {
        match SessionRecorder::start(viewer_url) {
            Ok(rec) => {
                let live = match (&rec.streaming, viewer_url) {
                    (Some(url), _) => format!(", streaming live to the Rerun viewer at {url}"),
                    (None, Some(url)) => format!(" (no Rerun viewer at {url}: in memory only)"),
                    (None, None) => String::new(),
                };
                self.info(format!("recording the session{live}"));
                self.recorder = Some(rec);
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Stops recording (what was recorded is saved to the session folder).
    pub fn stop_recording(&mut self) {
        if let Some(path) = self.autosave_session() {
            self.info(format!("session saved to {}", path.display()));
        }
        self.recorder = None;
    }

    /// Saves the session recording to `path` (recording goes on).
    pub fn save_session(&mut self, path: &Path) {
        let Some(rec) = &self.recorder else {
            self.fail("no session is being recorded");
            return;
        };
        match rec.save(path) {
            Ok(()) => self.info(format!(
                "saved the session ({} edits) to {}",
                rec.edits(),
                path.display()
            )),
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Saves the session into the session folder (`session-<unix time>.rrd`).
    fn autosave_session(&mut self) -> Option<PathBuf> {
        let rec = self.recorder.as_ref()?;
        if rec.edits() == 0 {
            return None;
        }
        let dir = self.session_dir.clone().unwrap_or_else(|| {
            eframe::storage_dir("valve-designer")
                .unwrap_or_else(std::env::temp_dir)
                .join("sessions")
        });
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let path = dir.join(format!("session-{secs}.rrd"));
        let saved = std::fs::create_dir_all(&dir)
            .map_err(|e| e.to_string())
            .and_then(|()| rec.save(&path).map_err(|e| e.to_string()));
        match saved {
            Ok(()) => Some(path),
            Err(e) => {
                self.fail(format!("cannot save the session recording: {e}"));
                None
            }
        }
    }

    /// Records the current design as a session step once its results (and the
    /// closed-loop job) are in and no slider is held.
    fn record_session(&mut self, pointer_down: bool) {
        if pointer_down || self.stale() || self.closed_loop.is_running() {
            return;
        }
        let (Some(rec), Some(r)) = (self.recorder.as_mut(), self.results.as_ref()) else {
            return;
        };
        let cl = self
            .closed_loop
            .last
            .as_ref()
            .filter(|(k, _)| k.design == r.design)
            .map(|(_, o)| &o.main);
        if let Err(e) = rec.record(&r.design, &r.analysis, cl) {
            self.recorder = None;
            self.fail(format!("session recording stopped: {e}"));
        }
    }

    /// Loads measured test-bench curves; on failure says why (with the line) and keeps
    /// the previous ones.
    pub fn load_measured_path(&mut self, path: &Path) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let loaded = crate::io::read_text(path)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::io::measured::read_measured(&t, &name)
                    .map_err(|e| format!("invalid measured CSV {}: {e}", path.display()))
            });
        match loaded {
            Ok(m) => {
                self.bench.set_measured(m);
                self.info(format!("loaded measured curves {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Puts the fitted values in the design: one undoable edit.
    pub fn apply_fit(&mut self) {
        if let Some((_, r)) = &self.bench.fit {
            let d = r.design.clone();
            self.apply_design(d, "applied the fitted values (Ctrl+Z undoes)");
        }
    }

    /// Replaces the design by a tool's result, keeping its name: one undoable edit.
    pub fn apply_design(&mut self, mut d: Design, message: &str) {
        d.name.clone_from(&self.design.name);
        self.history.commit(&self.design);
        self.design = d;
        self.history.commit(&self.design);
        self.info(message);
    }

    /// Writes the selected exploration tool's last result as CSV (atomically).
    pub fn export_explore_csv(&mut self, path: &Path) {
        match self.explore.csv() {
            Some(text) => match write_atomic(path, text.as_bytes()) {
                Ok(()) => self.info(format!("exported {}", path.display())),
                Err(e) => self.fail(e.to_string()),
            },
            None => self.fail("no result to export"),
        }
    }

    /// Uses a template for the Bode check; on failure the previous one stays.
    pub fn set_template(&mut self, choice: TemplateChoice) {
        match crate::io::templates::load(&choice).map_err(|e| e.to_string()) {
            Ok(t) => {
                self.info(format!("Bode template: {}", t.name));
                self.template = t;
                self.settings.closed_loop.template = choice;
            }
            Err(e) => self.fail(e),
        }
    }

    /// The closed-loop job key of the current design, if it is valid.
    #[must_use]
    pub fn closed_loop_key(&self) -> Option<JobKey> {
        self.errors.is_none().then(|| JobKey {
            design: self.design.clone(),
            settings: self.settings.closed_loop.clone(),
        })
    }

    /// The closed-loop result of the current design and settings, once finished.
    #[must_use]
    pub fn closed_loop_result(&self) -> Option<&ClosedLoopOutput> {
        self.closed_loop_key()
            .and_then(|k| self.closed_loop.current(&k))
    }

    fn update_spec(&mut self) {
        let Some(r) = &self.results else {
            self.spec_items.clear();
            return;
        };
        let cl = self
            .closed_loop
            .last
            .as_ref()
            .filter(|(k, _)| k.design == r.design)
            .map(|(_, o)| &o.main);
        self.spec_items = match cl {
            Some(cl) => self.settings.limits.check(
                &r.analysis.figures,
                &crate::analysis::spec::SheetInputs {
                    mixability: r.analysis.mixability.as_ref(),
                    oil_temperature_c: r.design.oil_temperature_c(),
                    closed_loop: Some(cl),
                },
            ),
            None => r.analysis.spec.clone(),
        };
    }

    fn pin(&mut self) {
        let bode = self.closed_loop_result().map(|o| o.main.points.clone());
        let Some(results) = &self.results else { return };
        let k = self.pins.len();
        self.pins.push(Pin {
            name: format!("{} #{}", results.design.name, k + 1),
            visible: true,
            color: palette::PINS[k % palette::PINS.len()],
            design: results.design.clone(),
            curves: results.analysis.curves.clone(),
            load_speed: results.analysis.load_speed.clone(),
            bode,
        });
        self.info("pinned the current design");
    }

    fn start_sweep(&mut self) {
        if self.errors.is_some() {
            self.fail("fix the invalid values before sweeping");
            return;
        }
        let wake = self.wake.clone();
        let tolerance = crate::units::mm_s_to_m_s(self.settings.limits.mixability_max_mm_s);
        self.sweep.start(
            &self.design,
            self.reference.clone(),
            self.settings.sweep,
            tolerance,
            move || wake(),
        );
    }

    // ----- recompute ------------------------------------------------------------------

    /// Validates the design and, when it changed, asks the worker for new results and
    /// waits for them up to the frame budget.
    pub fn refresh(&mut self) {
        if let Some(done) = self.compute.poll(Duration::ZERO) {
            self.accept(done);
        }
        if self.requested.as_ref() == Some(&self.design) {
            return;
        }
        self.requested = Some(self.design.clone());
        match self.design.to_servo() {
            Ok(servo) => {
                self.errors = None;
                let oil = self.design.oil_temperature_c();
                self.compute.submit(Job {
                    id: 0,
                    servo,
                    oil_temperature_c: oil,
                    reference: self.reference.clone(),
                    options: AnalysisOptions::default(),
                });
                if let Some(done) = self.compute.poll(self.compute_budget) {
                    self.accept(done);
                }
            }
            Err(e) => self.errors = Some(e),
        }
    }

    fn accept(&mut self, done: super::compute::Done) {
        self.timings.recompute_ms = done.elapsed.as_secs_f64() * 1e3;
        match done.result {
            Ok(analysis) => {
                if let Some(design) = self
                    .requested
                    .clone()
                    .filter(|_| self.compute.pending.is_none())
                {
                    self.results = Some(Results { design, analysis });
                } else if let Some(r) = &mut self.results {
                    // An older request: keep it only as "last valid" of some design.
                    r.analysis = analysis;
                }
            }
            Err(e) => self.fail(format!("analysis failed: {e}")),
        }
    }

    // ----- frame ----------------------------------------------------------------------

    fn shortcuts(ui: &Ui, commands: &mut Vec<Command>) {
        ui.input_mut(|i| {
            // Redo first: Ctrl+Shift+Z also matches Ctrl+Z when shift is ignored.
            if i.consume_shortcut(&REDO) {
                commands.push(Command::Redo);
            }
            if i.consume_shortcut(&UNDO) {
                commands.push(Command::Undo);
            }
            // Save as first: Ctrl+Shift+S also matches Ctrl+S when shift is ignored.
            if i.consume_shortcut(&SAVE_AS) {
                commands.push(Command::SaveAs);
            }
            if i.consume_shortcut(&SAVE) {
                commands.push(Command::Save);
            }
            if i.consume_shortcut(&RECORD) {
                commands.push(Command::ToggleRecording);
            }
            if i.consume_shortcut(&EXPORT_RRD) {
                commands.push(Command::ExportRrd);
            }
            if i.consume_shortcut(&OPEN) {
                commands.push(Command::OpenDialog);
            }
        });
    }

    fn menu_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New (default design)").clicked() {
                    commands.push(Command::New);
                }
                if ui
                    .add(egui::Button::new("Open…").shortcut_text(ui.ctx().format_shortcut(&OPEN)))
                    .clicked()
                {
                    commands.push(Command::OpenDialog);
                }
                ui.menu_button("Open recent", |ui| {
                    if self.settings.recent.is_empty() {
                        ui.weak("no recent files");
                    }
                    for path in &self.settings.recent {
                        if ui.button(path.display().to_string()).clicked() {
                            commands.push(Command::OpenPath(path.clone()));
                        }
                    }
                });
                ui.menu_button("Presets", |ui| {
                    for p in presets::PRESETS {
                        if ui.button(p.name).clicked() {
                            commands.push(Command::LoadPreset(p.name.to_string()));
                        }
                    }
                });
                ui.separator();
                if ui
                    .add(egui::Button::new("Save").shortcut_text(ui.ctx().format_shortcut(&SAVE)))
                    .clicked()
                {
                    commands.push(Command::Save);
                }
                if ui
                    .add(
                        egui::Button::new("Save as…")
                            .shortcut_text(ui.ctx().format_shortcut(&SAVE_AS)),
                    )
                    .clicked()
                {
                    commands.push(Command::SaveAs);
                }
                if ui.button("Export curves as CSV…").clicked() {
                    commands.push(Command::ExportCsv);
                }
                ui.separator();
                ui.menu_button("File dialogs", |ui| {
                    for (backend, label) in Backend::ALL {
                        if ui.radio(self.dialogs.backend == backend, label).clicked() {
                            commands.push(Command::SetFileDialogs(backend));
                        }
                    }
                    ui.weak("the system picker needs an xdg desktop portal or zenity");
                });
                ui.separator();
                if ui.button("Quit").clicked() {
                    commands.push(Command::Quit);
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        self.history.can_undo(&self.design),
                        egui::Button::new("Undo").shortcut_text(ui.ctx().format_shortcut(&UNDO)),
                    )
                    .clicked()
                {
                    commands.push(Command::Undo);
                }
                if ui
                    .add_enabled(
                        self.history.can_redo(),
                        egui::Button::new("Redo").shortcut_text(ui.ctx().format_shortcut(&REDO)),
                    )
                    .clicked()
                {
                    commands.push(Command::Redo);
                }
            });
            self.recording_menu_ui(ui, commands);
            ui.menu_button("Reference", |ui| {
                if ui
                    .button("Existing servo (shipped, model stand-in)")
                    .clicked()
                {
                    commands.push(Command::SetReference(ReferenceChoice::Shipped));
                }
                ui.menu_button("Preset", |ui| {
                    for p in presets::PRESETS {
                        if ui.button(p.name).clicked() {
                            commands.push(Command::SetReference(ReferenceChoice::Preset(
                                p.name.to_string(),
                            )));
                        }
                    }
                });
                if ui.button("Design file…").clicked() {
                    commands.push(Command::PickReferenceDesign);
                }
                if ui
                    .button("Measured CSV (opening_pct, speed_mm_s)…")
                    .clicked()
                {
                    commands.push(Command::PickReferenceCsv);
                }
            });
            ui.separator();
            if ui
                .button("Pin design")
                .on_hover_text("Keep the current curves as a ghost overlay")
                .clicked()
            {
                commands.push(Command::Pin);
            }
            let zoom_text = if self.zoomed {
                "Full stroke"
            } else {
                "Zoom ±5 % around null"
            };
            if ui.button(zoom_text).clicked() {
                self.zoomed = !self.zoomed;
                self.zoom = Some(if self.zoomed {
                    ZoomRequest::Null
                } else {
                    ZoomRequest::Full
                });
            }
        });
    }

    fn recording_menu_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        ui.menu_button("Recording", |ui| {
            if ui
                .add(
                    egui::Button::new("Export design to Rerun (.rrd)…")
                        .shortcut_text(ui.ctx().format_shortcut(&EXPORT_RRD)),
                )
                .on_hover_text("parameters, curves, reference band, Bode vs template, spec sheet, pins and the design TOML")
                .clicked()
            {
                commands.push(Command::ExportRrd);
            }
            ui.separator();
            let record = if self.recorder.is_some() {
                "Stop recording"
            } else {
                "Record session"
            };
            if ui
                .add(egui::Button::new(record).shortcut_text(ui.ctx().format_shortcut(&RECORD)))
                .on_hover_text("every design change as one step of the edit timeline; saved on exit")
                .clicked()
            {
                commands.push(Command::ToggleRecording);
            }
            if ui
                .add_enabled(
                    self.recorder.is_some(),
                    egui::Button::new("Save session recording…"),
                )
                .clicked()
            {
                commands.push(Command::SaveSession);
            }
            ui.separator();
            let rec = &mut self.settings.recording;
            ui.add_enabled_ui(self.recorder.is_none(), |ui| {
                ui.checkbox(&mut rec.stream, "Stream live to a running Rerun viewer");
                ui.horizontal(|ui| {
                    let l = ui.label("viewer address");
                    ui.add(egui::TextEdit::singleline(&mut rec.viewer_url).desired_width(260.0))
                        .labelled_by(l.id);
                });
            });
        });
    }

    fn status_ui(&self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let file = self.path.as_ref().map_or_else(
                || "not saved to a file".to_string(),
                |p| p.display().to_string(),
            );
            ui.label(format!(
                "{file}{}",
                if self.unsaved() {
                    " · unsaved changes"
                } else {
                    ""
                }
            ));
            if let Some(rec) = &self.recorder {
                ui.separator();
                ui.label(
                    RichText::new(format!(
                        "REC {} edits{}",
                        rec.edits(),
                        if rec.streaming.is_some() {
                            " · live"
                        } else {
                            ""
                        }
                    ))
                    .color(ERROR),
                );
            }
            if let Some(s) = &self.status {
                ui.separator();
                ui.label(RichText::new(&s.text).color(if s.error {
                    ERROR
                } else {
                    ui.visuals().text_color()
                }));
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if !self.show_timings {
                    return;
                }
                if let Some(ms) = self.timings.frame_ms {
                    ui.weak(format!("frame {ms:.1} ms"));
                }
                ui.weak(format!("recompute {:.2} ms", self.timings.recompute_ms));
                if let Some(r) = &self.results {
                    let s = r.analysis.curves.stats;
                    ui.weak(format!("{} solves, {} bracketed", s.solves, s.bracketed));
                }
            });
        });
    }

    fn right_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        egui::ScrollArea::vertical()
            .id_salt("right")
            .show(ui, |ui| {
                ui.heading("Specification");
                match &self.results {
                    Some(_) => {
                        ui.scope(|ui| {
                            if self.stale() {
                                ui.multiply_opacity(0.45);
                            }
                            spec_panel::spec_ui(ui, &self.spec_items);
                        });
                    }
                    None => {
                        ui.weak("no valid result yet");
                    }
                }
                ui.separator();
                ui.heading("Reference");
                let r = &self.reference;
                ui.label(RichText::new(&r.name).strong());
                match r.kind {
                    ReferenceKind::ModelStandIn => {
                        ui.label(
                            RichText::new("MODEL STAND-IN — computed, not measured")
                                .color(WARNING)
                                .strong(),
                        );
                    }
                    ReferenceKind::Measured => {
                        ui.label(RichText::new("measured curve").color(color(palette::PASS)));
                    }
                    ReferenceKind::Design => {
                        ui.label("computed from a design by this model");
                    }
                }
                if let Some(e) = &self.reference_error {
                    ui.label(RichText::new(e).color(ERROR));
                }
                ui.horizontal_wrapped(|ui| {
                    if ui.small_button("shipped").clicked() {
                        commands.push(Command::SetReference(ReferenceChoice::Shipped));
                    }
                    if ui.small_button("design file…").clicked() {
                        commands.push(Command::PickReferenceDesign);
                    }
                    if ui.small_button("measured CSV…").clicked() {
                        commands.push(Command::PickReferenceCsv);
                    }
                });
                ui.separator();
                ui.heading("Pinned designs");
                if self.pins.is_empty() {
                    ui.weak("none: Pin design keeps the current curves as a ghost overlay");
                }
                let mut remove = None;
                for (k, pin) in self.pins.iter_mut().enumerate() {
                    ui.horizontal(|ui| {
                        ui.colored_label(color(pin.color), "——");
                        ui.checkbox(&mut pin.visible, "show")
                            .on_hover_text("draw this pin on the plots");
                        let l = ui.weak("pin name");
                        ui.add(
                            egui::TextEdit::singleline(&mut pin.name)
                                .desired_width(130.0)
                                .hint_text("pin name"),
                        )
                        .labelled_by(l.id);
                        if ui
                            .small_button("x")
                            .on_hover_text("remove this pin")
                            .clicked()
                        {
                            remove = Some(k);
                        }
                    });
                }
                if let Some(k) = remove {
                    self.pins.remove(k);
                }
            });
    }

    fn central_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        if let Some(e) = self.error_banner.clone() {
            egui::Frame::new()
                .fill(ERROR.gamma_multiply(0.25))
                .inner_margin(6.0)
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        ui.label(RichText::new(format!("Error: {e}")).color(ERROR));
                        if ui.small_button("dismiss").clicked() {
                            self.error_banner = None;
                        }
                    });
                });
        }
        ui.horizontal_wrapped(|ui| {
            for (tab, name) in Tab::ALL {
                ui.selectable_value(&mut self.settings.tab, tab, name);
            }
        });
        ui.separator();
        let Some(results) = &self.results else {
            ui.weak("no valid result yet");
            return;
        };
        let stale = self.stale();
        let spec = self.settings.limits.clone();
        let visible_pins: Vec<Pin> = self.pins.clone();
        let measured = self.bench.measured.clone();
        let inputs = PlotInputs {
            analysis: &results.analysis,
            x_max_mm: results.design.stroke.x_max_mm,
            reference: &self.reference,
            design_name: &results.design.name,
            pins: &visible_pins,
            spec: &spec,
            bodies: spec.bodies,
            cursor_pct: self.cursor_pct,
            zoom: self.zoom.take(),
            measured: measured.as_ref(),
        };
        if stale {
            ui.label(RichText::new("showing the last valid result (greyed): the current design is invalid or still computing").color(WARNING));
        }
        let mut hovered = None;
        let tab = self.settings.tab;
        let mut sweep_commands = Vec::new();
        ui.scope(|ui| {
            if stale {
                ui.multiply_opacity(0.45);
            }
            let h = ui.available_height();
            let full = (h - 10.0).max(200.0);
            match tab {
                Tab::Overview => {
                    let row = ((h - 24.0) / 2.0).max(160.0);
                    ui.columns(2, |cols| {
                        hovered = hovered.or(plots::speed_gain_ui(&mut cols[0], &inputs, row));
                        plots::load_speed_ui(&mut cols[1], &inputs, row);
                    });
                    ui.columns(3, |cols| {
                        hovered = hovered.or(plots::flow_gain_ui(&mut cols[0], &inputs, row));
                        hovered = hovered.or(plots::pressure_gain_ui(&mut cols[1], &inputs, row));
                        hovered = hovered.or(plots::leakage_ui(&mut cols[2], &inputs, row));
                    });
                }
                Tab::SpeedGain => hovered = plots::speed_gain_ui(ui, &inputs, full),
                Tab::FlowGain => hovered = plots::flow_gain_ui(ui, &inputs, full),
                Tab::PressureGain => hovered = plots::pressure_gain_ui(ui, &inputs, full),
                Tab::Leakage => hovered = plots::leakage_ui(ui, &inputs, full),
                Tab::LoadSpeed => plots::load_speed_ui(ui, &inputs, full),
                Tab::Bode => {
                    match bode_view::bode_controls_ui(ui, &mut self.settings.closed_loop) {
                        Some(bode_view::TemplateAction::Pick) => {
                            sweep_commands.push(Command::PickTemplate);
                        }
                        Some(bode_view::TemplateAction::Shipped) => {
                            sweep_commands.push(Command::ShippedTemplate);
                        }
                        None => {}
                    }
                    let output = self
                        .closed_loop
                        .last
                        .as_ref()
                        .filter(|(k, _)| {
                            k.design == self.design && k.settings == self.settings.closed_loop
                        })
                        .map(|(_, o)| o);
                    let template = Some(&self.template);
                    let partial = self.closed_loop.partial();
                    if self.closed_loop.is_running() {
                        let done = partial.iter().filter(|p| p.is_some()).count();
                        #[allow(clippy::cast_precision_loss)]
                        let fraction = done as f32 / partial.len().max(1) as f32;
                        ui.add(egui::ProgressBar::new(fraction).text(format!(
                            "transferometer {done}/{} frequencies",
                            partial.len()
                        )));
                    }
                    if let Some(m) = &self.closed_loop.message {
                        ui.label(RichText::new(m).color(ERROR));
                    }
                    bode_view::verdict_ui(ui, output, template);
                    let h = ui.available_height();
                    bode_view::bode_ui(
                        ui,
                        &bode_view::BodeInputs {
                            output,
                            partial: &partial,
                            template,
                            pins: &visible_pins,
                        },
                        h,
                    );
                }
                Tab::TimeResponse => {
                    bode_view::time_controls_ui(ui, &mut self.settings.closed_loop);
                    let output = self
                        .closed_loop
                        .last
                        .as_ref()
                        .filter(|(k, _)| {
                            k.design == self.design && k.settings == self.settings.closed_loop
                        })
                        .map(|(_, o)| o);
                    let h = ui.available_height();
                    bode_view::time_ui(ui, output, h);
                }
                Tab::Exploration => {
                    let design = self.design.clone();
                    if let Some(a) = self.explore.ui(ui, &design, &self.template.name, h) {
                        sweep_commands.push(Command::Explore(a));
                    }
                }
                Tab::TestBench => {
                    let x_max = results.design.stroke.x_max_mm;
                    if let Some(a) = self.bench.ui(ui, x_max, h) {
                        sweep_commands.push(Command::Bench(a));
                    }
                }
                Tab::Sweep => {
                    sweep_commands = sweep_view(
                        ui,
                        &mut self.settings.sweep,
                        &self.sweep,
                        &self.design,
                        &inputs,
                        h,
                    );
                }
            }
        });
        commands.extend(sweep_commands);
        if let Some(x) = hovered {
            self.cursor_pct = x.clamp(-100.0, 100.0);
        }
    }

    fn confirm_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        let Some(pending) = self.pending.clone() else {
            return;
        };
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("unsaved-changes")).show(ui.ctx(), |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "Discard the unsaved changes to “{}”?",
                self.design.name
            ));
            ui.horizontal(|ui| {
                if ui.button("Save").clicked() {
                    answer = Some("save");
                }
                if ui.button("Discard").clicked() {
                    answer = Some("discard");
                }
                if ui.button("Cancel").clicked() {
                    answer = Some("cancel");
                }
            });
        });
        if modal.should_close() && answer.is_none() {
            answer = Some("cancel");
        }
        match answer {
            Some("save") => {
                self.pending = None;
                // What waited runs once the design is saved (at once to its file, or when
                // the dialog answers); a cancelled dialog drops it.
                self.after_save = Some(pending);
                commands.push(Command::Save);
            }
            Some("discard") => {
                self.pending = None;
                self.discard_edits();
                match pending {
                    Pending::Command(c) => commands.push(c),
                    Pending::Close => {
                        self.allow_close = true;
                        ui.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                }
            }
            Some(_) => self.pending = None,
            None => {}
        }
    }

    /// Throws the unsaved edits away: the design becomes its file as it is on disk, or,
    /// without a readable file, its last saved (or loaded) state, or else the default
    /// design. This is what the next session then restores.
    pub fn discard_edits(&mut self) {
        let on_disk = self
            .path
            .as_ref()
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|t| Design::from_toml_str(&t).ok());
        let (design, path) = match (on_disk, self.saved.clone()) {
            (Some(d), _) => (d, self.path.clone()),
            (None, Some(d)) => (d, None),
            (None, None) => (Design::default(), None),
        };
        self.history = History::new(design.clone());
        self.saved = Some(design.clone());
        self.design = design;
        self.path = path;
        self.info("discarded the unsaved changes");
    }

    /// One frame of the whole window.
    pub fn frame_ui(&mut self, ui: &mut Ui, frame_cpu_s: Option<f32>) {
        self.timings.frame_ms = frame_cpu_s.map(|s| f64::from(s) * 1e3);
        let mut commands = std::mem::take(&mut self.queued);
        if !self.dialogs.is_open() {
            Self::shortcuts(ui, &mut commands);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui, &mut commands));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        let figures = self.results.as_ref().map(|r| r.analysis.figures.clone());
        let errors = self.errors.clone();
        let cursor = self.cursor_pct;
        egui::Panel::left("design")
            .resizable(true)
            .default_size(360.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("design-scroll")
                    .show(ui, |ui| {
                        ui.heading("Design");
                        let inputs = PanelInputs {
                            errors: errors.as_ref(),
                            figures: figures.as_ref(),
                            cursor_pct: cursor,
                        };
                        self.settings.panel.ui(ui, &mut self.design, &inputs);
                    });
            });
        // Edits of this frame are computed before anything reads results.
        self.refresh();
        self.sweep.update(&self.design);
        let key = self.closed_loop_key();
        self.closed_loop.update(key, &self.wake);
        self.bench.update(&self.design, self.errors.is_none());
        for (tool, summary) in self.explore.update() {
            if let Some(rec) = &self.recorder
                && let Err(e) = rec.record_tool(tool, &summary)
            {
                self.fail(format!("session recording: {e}"));
            }
        }
        self.update_spec();
        egui::Panel::right("spec")
            .resizable(true)
            .default_size(380.0)
            .max_size(460.0)
            .show(ui, |ui| self.right_ui(ui, &mut commands));
        egui::CentralPanel::default().show(ui, |ui| self.central_ui(ui, &mut commands));
        self.confirm_ui(ui, &mut commands);
        if self.dialogs.is_open() {
            if let Some((purpose, path)) = self.dialogs.show(ui.ctx()) {
                self.file_chosen(purpose, &path);
            }
            if !self.dialogs.is_open() {
                // Closed without a save: whatever waited for one is dropped.
                self.after_save = None;
            }
        }

        for c in commands {
            self.apply(ui, c);
        }
        // A slider drag is one edit: commit when no button is held.
        let pointer_down = ui.input(|i| i.pointer.any_down());
        if !pointer_down {
            self.history.commit(&self.design);
        }
        self.record_session(pointer_down);
        if self.compute.pending.is_some()
            || self.sweep.running.is_some()
            || self.closed_loop.is_running()
            || self.explore.running()
            || self.bench.fitting()
            || !self.queued.is_empty()
        {
            ui.request_repaint_after(Duration::from_millis(30));
        }
        // Title and the close guard.
        let title = self.title();
        if title != self.last_title {
            ui.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.last_title = title;
        }
        if ui.input(|i| i.viewport().close_requested()) && self.unsaved() && !self.allow_close {
            ui.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.pending = Some(Pending::Close);
        }
    }

    /// The settings to persist now.
    #[must_use]
    pub fn persisted(&self) -> Settings {
        let mut s = self.settings.clone();
        s.design_toml = Some(self.design.to_toml_string());
        s.path.clone_from(&self.path);
        s.unsaved = self.unsaved();
        s.saved_toml = self.saved.as_ref().map(Design::to_toml_string);
        s.last_folder.clone_from(&self.dialogs.last_folder);
        s
    }
}

impl eframe::App for DesignerApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let cpu = frame.info().cpu_usage;
        self.frame_ui(ui, cpu);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted());
    }

    fn on_exit(&mut self) {
        // The session recording is saved on exit.
        self.stop_recording();
    }
}

/// The sweep view: range, run/cancel, progress, the family and the summary plots.
fn sweep_view(
    ui: &mut Ui,
    spec: &mut SweepSpec,
    sweep: &SweepState,
    design: &Design,
    inputs: &PlotInputs<'_>,
    height: f32,
) -> Vec<Command> {
    let mut commands = Vec::new();
    let idle = sweep.running.is_none();
    ui.horizontal(|ui| {
        ui.add_enabled_ui(idle, |ui| {
            number(
                ui,
                "small base a from",
                &mut spec.from_mm,
                0.1..=3.0,
                0.01,
                " mm",
                3,
            );
            number(ui, "to", &mut spec.to_mm, 0.1..=3.0, 0.01, " mm", 3);
            let l = ui.label("steps");
            ui.add(egui::DragValue::new(&mut spec.steps).range(2..=101))
                .labelled_by(l.id);
        });
        ui.label(format!(
            "S_max kept at {:.3} mm²",
            design.full_open_area_mm2()
        ));
        if idle {
            if ui.button("Run sweep").clicked() {
                commands.push(Command::StartSweep);
            }
        } else if ui.button("Cancel sweep").clicked() {
            commands.push(Command::CancelSweep);
        }
    });
    if let Some((done, total)) = sweep.progress() {
        #[allow(clippy::cast_possible_truncation)]
        let fraction = (done as f64 / total.max(1) as f64) as f32;
        ui.add(egui::ProgressBar::new(fraction).text(format!("sweep {done}/{total}")));
    }
    if let Some(m) = &sweep.message {
        ui.label(RichText::new(m).color(WARNING));
    }
    match &sweep.last {
        Some((swept, result)) => {
            if swept != design {
                ui.label(
                    RichText::new("sweep of an earlier design — run again for the current one")
                        .color(WARNING),
                );
            }
            if let Some(best) = result.best.map(|k| &result.points[k]) {
                ui.label(RichText::new(format!(
                    "best a = {:.3} mm (b = {:.3} mm): worst |Δv| = {:.2} mm/s at {:.1} %, no-load speeds {:.1} / {:.1} mm/s",
                    best.small_base_mm,
                    best.large_base_mm,
                    crate::units::m_s_to_mm_s(best.max_abs_dv_m_s),
                    best.at_opening_pct,
                    crate::units::m_s_to_mm_s(best.no_load_speed_extension_m_s),
                    crate::units::m_s_to_mm_s(best.no_load_speed_retraction_m_s),
                )).strong());
            }
            let h = ((height - 80.0) * 0.6).max(160.0);
            plots::sweep_family_ui(ui, result, inputs.reference, inputs.x_max_mm, h);
            plots::sweep_summary_ui(
                ui,
                result,
                inputs.spec,
                ((height - 80.0) * 0.4 - 10.0).max(120.0),
            );
        }
        None => {
            ui.weak("no sweep yet: Run sweep computes the speed-gain family on a worker thread");
        }
    }
    commands
}

fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "design".to_string()
    } else {
        s
    }
}
