//! The designer's window: owns the design, its history and a cache of results; panels
//! edit the design or return commands, the app applies them after the frame. The window
//! computes nothing itself: analyses come from the recompute worker.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use egui::{Key, KeyboardShortcut, Modifiers, RichText, Ui};

mod apply;
mod commands;
mod files;
mod frame;
mod jobs;
mod recording;
mod review;

pub use crate::ui::command::Command;
pub use crate::ui::store::{RecordingSettings, Results, Settings, Store, Tab, Timings};

use super::closed_loop::TemplateChoice;
use super::dialogs::{Backend, FileDialogs, Purpose};
use super::history::History;
use super::plots::{self, Pin, PlotInputs, ZoomRequest};
use super::tools::closed_loop::{ClosedLoopOutput, JobKey};
use super::widgets::{ERROR, WARNING};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{AnalysisOptions, SpeedReference};
use crate::design::{Design, presets};
use crate::export::rerun::{self as rerun_export, DesignExport, PinExport, SessionRecorder};
use crate::export::{csv, write_atomic};
use crate::palette;
use crate::ui::panels::bode as bode_view;
use crate::ui::panels::explore::{ExploreAction, ExplorePanel};
use crate::ui::panels::flow_test::FlowTestAction;
use crate::ui::panels::redundancy as redundancy_panel;
use crate::ui::panels::spec as spec_panel;
use crate::ui::panels::test_bench::BenchAction;
use crate::ui::tools::Tools;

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

/// How long a frame that asks for a new revision waits for it.
#[derive(Clone, Copy, Debug)]
pub struct FrameBudget {
    /// The longest wait (the window: 6 ms; past it the plots show the old result greyed
    /// and the new one arrives on a later frame).
    pub compute: Duration,
    /// Wait (within `compute`) for every stage of the revision, not only the curves:
    /// tests and screenshots, whose frames must show a finished recompute.
    pub every_stage: bool,
}

impl Default for FrameBudget {
    fn default() -> Self {
        Self {
            compute: Duration::from_millis(6),
            every_stage: false,
        }
    }
}

impl FrameBudget {
    /// Every stage of a revision in the frame that asked for it, waiting up to `compute`.
    #[must_use]
    pub fn every_stage(compute: Duration) -> Self {
        Self {
            compute,
            every_stage: true,
        }
    }
}

/// The application.
pub struct DesignerApp {
    /// The one store: the design, its history, the settings and every result.
    pub store: Store,
    /// Every tool: its job, its last result and the design it was computed for.
    pub tools: Tools,
    /// The recompute workers (started with the first request).
    pipeline: Option<crate::ui::recompute::Pipeline>,
    /// The last revision whose statics worker's stages were all done.
    statics_finished: Option<crate::ui::recompute::Revision>,
    /// The last revision whose redundancy analysis (or its error) arrived.
    redundancy_arrived: Option<crate::ui::recompute::Revision>,
    /// The session recording, while on.
    pub recorder: Option<SessionRecorder>,
    /// Where a session recording is saved on exit (None: eframe's storage folder,
    /// `sessions/`).
    pub session_dir: Option<PathBuf>,
    /// The exploration tab's forms (its jobs and results: `tools.explore`).
    pub explore: ExplorePanel,
    /// The test-bench tab's forms (its data: `tools.bench`).
    pub bench: crate::ui::panels::test_bench::BenchPanel,
    zoom: Option<ZoomRequest>,
    zoomed: bool,
    /// Status bar message.
    pub status: Option<Status>,
    /// The file dialogs (system picker or in-window).
    pub dialogs: FileDialogs,
    /// The right-hand panel: spec sheet, limits, reference, pins.
    sheet: crate::ui::panels::sheet::SheetPanel,
    /// What waits for a save through the dialog (the answer "Save" to the unsaved-changes
    /// question): it runs once the design is saved, and is dropped if the dialog is
    /// cancelled.
    after_save: Option<Pending>,
    /// Commands for the next frame.
    queued: Vec<Command>,
    /// The plot waiting for its file (Save plot as PNG / SVG).
    plot_to_save: Option<crate::ui::plot_save::PlotSave>,
    /// The last Rerun recording written (the design's export or the session): the
    /// review names it.
    last_recording: Option<PathBuf>,
    /// An error to show until dismissed (e.g. a file that failed to open).
    pub error_banner: Option<String>,
    /// The design when the allocated tolerances were applied: while it is still the
    /// design, Edit → Undo takes the apply back first (it is the last edit).
    tolerance_apply_mark: Option<Design>,
    pending: Option<Pending>,
    /// A stale tool result waiting for the user's answer (apply anyway or keep the edits).
    stale_apply: Option<crate::ui::apply::DesignResult>,
    allow_close: bool,
    last_title: String,
    /// How long a frame waits for a recompute before showing the old result greyed.
    pub budget: FrameBudget,
    /// Show timings in the status bar (off for reproducible snapshots).
    pub show_timings: bool,
    wake: Arc<dyn Fn() + Send + Sync>,
}

impl DesignerApp {
    /// The app as eframe starts it: the last session if one was saved, else the default.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let dir = recovery_dir();
        let stored = cc.storage.and_then(|s| s.get_string(eframe::APP_KEY));
        let settings: Option<Settings> = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY));
        // Stored settings that no longer read are kept aside, not silently dropped.
        let kept = match (&stored, &settings) {
            (Some(text), None) => Some(keep_aside(&dir, "settings.ron", text)),
            _ => None,
        };
        let mut app = Self::with_settings_in(&cc.egui_ctx, settings.unwrap_or_default(), &dir);
        if let Some(kept) = kept {
            app.fail(match kept {
                Ok(path) => format!(
                    "the saved session could not be read: kept as {} and started afresh",
                    path.display()
                ),
                Err(e) => format!("the saved session could not be read nor kept aside: {e}"),
            });
        }
        app
    }

    /// The app on the default design with default settings (tests, screenshots).
    #[must_use]
    pub fn fresh(ctx: &egui::Context) -> Self {
        Self::with_settings(ctx, Settings::default())
    }

    /// The app restored from `settings` (a corrupt stored design is kept aside in the
    /// app's storage folder).
    #[must_use]
    pub fn with_settings(ctx: &egui::Context, settings: Settings) -> Self {
        Self::with_settings_in(ctx, settings, &recovery_dir())
    }

    /// The app restored from `settings`; a stored design that no longer reads is written
    /// to `recovery` as `session-design.toml.corrupt` and reported.
    #[must_use]
    pub fn with_settings_in(ctx: &egui::Context, settings: Settings, recovery: &Path) -> Self {
        let ctx = ctx.clone();
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(move || ctx.request_repaint());
        let mut corrupt = None;
        let restored = settings.design_toml.as_deref().and_then(|t| {
            Design::from_toml_str(t)
                .map_err(|e| {
                    corrupt = Some((
                        e.to_string(),
                        keep_aside(recovery, "session-design.toml", t),
                    ));
                })
                .ok()
        });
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
            store: Store::new(
                design,
                saved,
                if restored.is_some() {
                    settings.path.clone()
                } else {
                    None
                },
                settings,
            ),
            tools: Tools::default(),
            pipeline: None,
            statics_finished: None,
            redundancy_arrived: None,
            recorder: None,
            session_dir: None,
            explore: ExplorePanel::default(),
            bench: crate::ui::panels::test_bench::BenchPanel::default(),
            zoom: None,
            zoomed: false,
            status: None,
            dialogs,
            sheet: crate::ui::panels::sheet::SheetPanel::default(),
            after_save: None,
            queued: Vec::new(),
            plot_to_save: None,
            last_recording: None,
            error_banner: None,
            tolerance_apply_mark: None,
            pending: None,
            stale_apply: None,
            allow_close: false,
            last_title: String::new(),
            budget: FrameBudget::default(),
            show_timings: true,
            wake,
        };
        let choice = app.store.settings.reference.clone();
        if let Err(e) = app.set_reference(&choice) {
            app.store.reference_error = Some(e.to_string());
            app.store.settings.reference = ReferenceChoice::Shipped;
        }
        let limits = app.store.settings.limits.clone();
        app.explore.limits_changed(&limits);
        if let Some((why, kept)) = corrupt {
            app.fail(match kept {
                Ok(path) => format!(
                    "the saved design could not be read ({why}): kept as {}; starting from the default design",
                    path.display()
                ),
                Err(e) => format!("the saved design could not be read ({why}) nor kept aside: {e}"),
            });
        }
        match crate::io::templates::load(&app.store.settings.closed_loop.template) {
            Ok(t) => app.store.template = t,
            Err(e) => {
                app.store.settings.closed_loop.template = TemplateChoice::Shipped;
                app.fail(format!("{e}; using the shipped provisional template"));
            }
        }
        app
    }

    /// Asks for `command` as if a widget had: it is applied in the next frame.
    pub fn queue(&mut self, command: Command) {
        self.queued.push(command);
    }

    /// The Bode template in force.
    #[must_use]
    pub fn template(&self) -> &Template {
        self.store.template()
    }

    /// The mixability reference in use.
    #[must_use]
    pub fn reference(&self) -> &SpeedReference {
        self.store.reference()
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
        self.store.unsaved()
    }

    /// True when the shown results are not those of the current design and inputs.
    #[must_use]
    pub fn stale(&self) -> bool {
        self.store.stale()
    }

    /// Window title: design name, unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        self.store.title()
    }

    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: false,
        });
    }

    /// Shows an error once: in the banner above the plots, until dismissed (the status
    /// line then holds no older message beside it).
    pub(super) fn fail(&mut self, text: impl Into<String>) {
        self.status = None;
        self.error_banner = Some(text.into());
    }

    /// The settings to persist now.
    #[must_use]
    pub fn persisted(&self) -> Settings {
        let mut s = self.store.settings.clone();
        s.design_toml = Some(self.store.design.to_toml_string());
        s.path.clone_from(&self.store.path);
        s.unsaved = self.unsaved();
        s.saved_toml = self.store.saved.as_ref().map(Design::to_toml_string);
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

/// Where unreadable stored state is kept: the app's storage folder (or the temp folder).
fn recovery_dir() -> PathBuf {
    eframe::storage_dir("valve-designer").unwrap_or_else(std::env::temp_dir)
}

/// Writes `text` to `dir/<name>.corrupt` (atomically), for the user to recover by hand.
fn keep_aside(dir: &Path, name: &str, text: &str) -> std::io::Result<PathBuf> {
    let path = dir.join(format!("{name}.corrupt"));
    std::fs::create_dir_all(dir)
        .and_then(|()| write_atomic(&path, text.as_bytes()))
        .map(|()| path)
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
