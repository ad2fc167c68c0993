//! File dialogs: the system picker (rfd: the xdg desktop portal's FileChooser, or zenity,
//! on Linux; the native dialog elsewhere) when it is available, else a small in-window
//! dialog that starts in the last folder used, lists its folders and the files of the
//! wanted kind, and takes a typed path. Which one is used is a setting (File → File
//! dialogs); "automatic" probes the system once.
//!
//! (`egui_file` 0.29 targets egui 0.37 but draws emoji that egui 0.37's default fonts no
//! longer carry, and `egui-file-dialog` 0.15 still targets egui 0.36: hence our own.)
//!
//! A request names its purpose; the chosen path comes back with it, at once from the
//! system picker, or on a later frame from the in-window dialog.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use egui::{RichText, Ui};
use serde::{Deserialize, Serialize};

use super::widgets::{ERROR, WARNING};

/// What a chosen file is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Open a design.
    OpenDesign,
    /// Save the design.
    SaveDesign,
    /// Export the curves as CSV.
    ExportCurves,
    /// A reference design.
    ReferenceDesign,
    /// A measured reference curve.
    ReferenceCsv,
    /// A Bode template.
    Template,
    /// Export the design as a Rerun recording.
    ExportRrd,
    /// Save the session recording.
    SaveSession,
    /// Measured test-bench curves.
    MeasuredCsv,
    /// A valve flow-gain test (SPEC E16).
    FlowTestCsv,
    /// Export an exploration tool's result as CSV.
    ExploreCsv(crate::ui::tools::explore::Tool),
    /// Real test results for the DOE.
    DoeResults,
    /// Save the spec limits.
    SaveLimits,
    /// Load spec limits.
    LoadLimits,
    /// Save the Monte Carlo's tolerances.
    SaveTolerances,
    /// Open a tolerance file.
    OpenTolerances,
    /// A measured frequency response (SPEC §15).
    MeasuredBode,
    /// A design to compare the current one with (SPEC §17).
    CompareDesign,
    /// Servo-bench speeds (SPEC §17).
    ServoSpeedsCsv,
    /// A servo-bench time response (SPEC §17).
    ServoResponseCsv,
    /// Save a plot as PNG (SPEC §19).
    SavePlotPng,
    /// Save a plot as SVG (SPEC §19).
    SavePlotSvg,
    /// Export the design review (SPEC §19).
    ExportReview,
}

impl Purpose {
    /// Title, save (true) or open, filter name and extensions, default file name.
    fn spec(self) -> (&'static str, bool, &'static str, &'static [&'static str]) {
        match self {
            Self::OpenDesign => ("Open design", false, "Design (TOML)", &["toml"]),
            Self::SaveDesign => ("Save design", true, "Design (TOML)", &["toml"]),
            Self::ExportCurves => ("Export curves", true, "CSV", &["csv"]),
            Self::ReferenceDesign => ("Reference design", false, "Design (TOML)", &["toml"]),
            Self::ReferenceCsv => ("Measured reference curve", false, "CSV", &["csv"]),
            Self::Template => (
                "Bode template",
                false,
                "Template (TOML or CSV)",
                &["toml", "csv"],
            ),
            Self::ExportRrd => ("Export design recording", true, "Rerun recording", &["rrd"]),
            Self::SaveSession => ("Save session recording", true, "Rerun recording", &["rrd"]),
            Self::MeasuredCsv => ("Measured test-bench curves", false, "CSV", &["csv"]),
            Self::FlowTestCsv => ("Valve flow-gain test", false, "CSV", &["csv"]),
            Self::ExploreCsv(_) => ("Export results", true, "CSV", &["csv"]),
            Self::DoeResults => ("Real test results (DOE)", false, "CSV", &["csv"]),
            Self::SaveLimits => ("Save spec limits", true, "Spec limits (TOML)", &["toml"]),
            Self::LoadLimits => ("Load spec limits", false, "Spec limits (TOML)", &["toml"]),
            Self::SaveTolerances => ("Save tolerances", true, "Tolerances (TOML)", &["toml"]),
            Self::OpenTolerances => ("Open tolerances", false, "Tolerances (TOML)", &["toml"]),
            Self::MeasuredBode => ("Measured frequency response", false, "CSV", &["csv"]),
            Self::CompareDesign => ("Compare with design", false, "Design (TOML)", &["toml"]),
            Self::ServoSpeedsCsv => ("Servo-bench speeds", false, "CSV", &["csv"]),
            Self::ServoResponseCsv => ("Servo-bench time response", false, "CSV", &["csv"]),
            Self::SavePlotPng => ("Save plot as PNG", true, "PNG image", &["png"]),
            Self::ExportReview => ("Export design review", true, "HTML document", &["html"]),
            Self::SavePlotSvg => ("Save plot as SVG", true, "SVG image", &["svg"]),
        }
    }

    /// The dialog's title.
    #[must_use]
    pub fn title(self) -> &'static str {
        self.spec().0
    }

    /// The extension a saved file gets when the user typed none.
    #[must_use]
    pub fn extension(self) -> &'static str {
        self.spec().3[0]
    }
}

/// Which dialog to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Backend {
    /// The system picker when the probe finds one, else in-window.
    #[default]
    Automatic,
    /// Always the system picker.
    System,
    /// Always the in-window dialog.
    InWindow,
}

impl Backend {
    /// Every choice with its menu label.
    pub const ALL: [(Self, &'static str); 3] = [
        (Self::Automatic, "automatic (system picker if available)"),
        (Self::System, "system picker"),
        (Self::InWindow, "in-window dialog"),
    ];

    /// From `VALVE_DESIGNER_FILE_DIALOG` (`system`, `in-window`), if set.
    #[must_use]
    pub fn from_env() -> Option<Self> {
        match std::env::var("VALVE_DESIGNER_FILE_DIALOG").ok()?.as_str() {
            "system" => Some(Self::System),
            "in-window" | "inwindow" | "builtin" => Some(Self::InWindow),
            "automatic" | "auto" => Some(Self::Automatic),
            _ => None,
        }
    }
}

/// How the in-window dialog was answered.
#[derive(Debug, PartialEq)]
enum Answer {
    /// A file was chosen.
    Chosen(PathBuf),
    /// Cancelled (button, Escape, click outside).
    Cancelled,
}

/// The in-window dialog while it is open.
struct InWindow {
    purpose: Purpose,
    /// The folder shown.
    folder: PathBuf,
    /// The folder field as typed.
    folder_text: String,
    /// The file name field.
    name: String,
    /// Sub-folders and the files of the wanted kind, read when the folder changes.
    entries: Vec<(String, bool)>,
    /// Show every file, not only the wanted kind.
    all_files: bool,
    /// Why the last confirm or folder change did not work.
    problem: Option<String>,
}

impl InWindow {
    fn new(purpose: Purpose, folder: PathBuf, name: String) -> Self {
        let mut d = Self {
            purpose,
            folder_text: folder.display().to_string(),
            folder,
            name,
            entries: Vec::new(),
            all_files: false,
            problem: None,
        };
        d.read_folder();
        d
    }

    fn save(&self) -> bool {
        self.purpose.spec().1
    }

    /// Reads the folder's listing (once per change, never per frame).
    fn read_folder(&mut self) {
        let exts = self.purpose.spec().3;
        match std::fs::read_dir(&self.folder) {
            Ok(read) => {
                let mut entries: Vec<(String, bool)> = read
                    .filter_map(Result::ok)
                    .filter_map(|e| {
                        let name = e.file_name().to_string_lossy().into_owned();
                        let dir = e.path().is_dir();
                        let wanted = dir
                            || self.all_files
                            || Path::new(&name)
                                .extension()
                                .and_then(|x| x.to_str())
                                .is_some_and(|x| exts.iter().any(|w| w.eq_ignore_ascii_case(x)));
                        (wanted && !name.starts_with('.')).then_some((name, dir))
                    })
                    .collect();
                entries.sort_by(|a, b| {
                    b.1.cmp(&a.1)
                        .then_with(|| a.0.to_lowercase().cmp(&b.0.to_lowercase()))
                });
                self.entries = entries;
                self.problem = None;
            }
            Err(e) => {
                self.entries.clear();
                self.problem = Some(format!("cannot list {}: {e}", self.folder.display()));
            }
        }
        self.folder_text = self.folder.display().to_string();
    }

    fn enter(&mut self, folder: PathBuf) {
        if folder.is_dir() {
            self.folder = folder;
            self.read_folder();
        } else {
            self.problem = Some(format!("{} is not a folder", folder.display()));
        }
    }

    /// The chosen path if it can be used (an existing file to open; a file name to save).
    fn confirm(&mut self) -> Option<PathBuf> {
        let name = self.name.trim();
        if name.is_empty() {
            self.problem = Some("type a file name or pick a file".into());
            return None;
        }
        let path = self.folder.join(name);
        if path.is_dir() {
            self.enter(path);
            self.name.clear();
            return None;
        }
        if !self.save() && !path.is_file() {
            self.problem = Some(format!("{} does not exist", path.display()));
            return None;
        }
        Some(path)
    }

    /// The dialog window; its answer once there is one.
    fn ui(&mut self, ctx: &egui::Context) -> Option<Answer> {
        let mut answer = None;
        let (title, save, filter_name, _) = self.purpose.spec();
        let modal = egui::Modal::new(egui::Id::unique("file-dialog")).show(ctx, |ui| {
            ui.set_width(620.0);
            ui.heading(title);
            ui.horizontal(|ui| {
                if ui
                    .button("parent folder")
                    .on_hover_text("go up one folder")
                    .clicked()
                    && let Some(parent) = self.folder.parent()
                {
                    let parent = parent.to_path_buf();
                    self.enter(parent);
                }
                let l = ui.label("folder");
                let r =
                    ui.add(egui::TextEdit::singleline(&mut self.folder_text).desired_width(440.0));
                let r = r.labelled_by(l.id);
                if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    let typed = PathBuf::from(self.folder_text.trim());
                    self.enter(typed);
                }
            });
            self.list_ui(ui, &mut answer);
            ui.horizontal(|ui| {
                let l = ui.label("file name");
                let r = ui
                    .add(egui::TextEdit::singleline(&mut self.name).desired_width(360.0))
                    .labelled_by(l.id);
                if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    answer = self.confirm().map(Answer::Chosen);
                }
                if ui
                    .checkbox(&mut self.all_files, "all files")
                    .on_hover_text(format!("not only {filter_name}"))
                    .changed()
                {
                    self.read_folder();
                }
            });
            if save {
                let target = self.folder.join(self.name.trim());
                if !self.name.trim().is_empty() && target.is_file() {
                    ui.label(
                        RichText::new(format!("{} exists and will be replaced", target.display()))
                            .color(WARNING),
                    );
                }
            }
            if let Some(p) = &self.problem {
                ui.label(RichText::new(p).color(ERROR));
            }
            ui.separator();
            ui.horizontal(|ui| {
                if ui.button(if save { "Save" } else { "Open" }).clicked() {
                    answer = self.confirm().map(Answer::Chosen);
                }
                if ui.button("Cancel").clicked() {
                    answer = Some(Answer::Cancelled);
                }
            });
        });
        if answer.is_none() && modal.should_close() {
            answer = Some(Answer::Cancelled);
        }
        answer
    }

    fn list_ui(&mut self, ui: &mut Ui, answer: &mut Option<Answer>) {
        let mut enter = None;
        let mut picked = None;
        egui::ScrollArea::vertical()
            .id_salt("file-dialog-list")
            .max_height(300.0)
            .auto_shrink([false, false])
            .show(ui, |ui| {
                if self.entries.is_empty() {
                    ui.weak("no folders or matching files here");
                }
                for (name, dir) in &self.entries {
                    let shown = if *dir {
                        format!("{name}/")
                    } else {
                        name.clone()
                    };
                    let selected = !*dir && *name == self.name;
                    let r = ui.selectable_label(selected, shown);
                    // Screen readers (and the tests) hear what the entry is.
                    let spoken = format!("{} {name}", if *dir { "folder" } else { "file" });
                    r.widget_info(|| {
                        egui::WidgetInfo::selected(
                            egui::Role::Button,
                            true,
                            selected,
                            spoken.clone(),
                        )
                    });
                    if *dir && r.clicked() {
                        enter = Some(self.folder.join(name));
                    } else if r.clicked() || r.double_clicked() {
                        picked = Some((name.clone(), r.double_clicked()));
                    }
                }
            });
        if let Some(folder) = enter {
            self.enter(folder);
        }
        if let Some((name, confirm)) = picked {
            self.name = name;
            if confirm {
                *answer = self.confirm().map(Answer::Chosen);
            }
        }
    }
}

/// The file dialogs of the window.
pub struct FileDialogs {
    /// The dialog in use.
    pub backend: Backend,
    /// Result of probing the system picker (None: not probed yet; the first automatic
    /// request probes).
    pub system_available: Option<bool>,
    /// The folder of the last file chosen (the in-window dialog starts there).
    pub last_folder: Option<PathBuf>,
    open: Option<InWindow>,
}

impl Default for FileDialogs {
    fn default() -> Self {
        Self {
            backend: Backend::from_env().unwrap_or_default(),
            system_available: None,
            last_folder: None,
            open: None,
        }
    }
}

impl FileDialogs {
    /// True when the system picker will be used.
    pub fn uses_system(&mut self) -> bool {
        match self.backend {
            Backend::System => true,
            Backend::InWindow => false,
            Backend::Automatic => *self
                .system_available
                .get_or_insert_with(system_picker_available),
        }
    }

    /// True while the in-window dialog is shown.
    #[must_use]
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    /// Asks for a file. The system picker answers at once (`Some` unless cancelled); the
    /// in-window dialog opens and answers through [`Self::show`].
    pub fn request(
        &mut self,
        purpose: Purpose,
        file_name: Option<String>,
    ) -> Option<(Purpose, PathBuf)> {
        let (title, save, filter_name, extensions) = purpose.spec();
        if self.uses_system() {
            let mut d = rfd::FileDialog::new()
                .set_title(title)
                .add_filter(filter_name, extensions);
            if let Some(folder) = &self.last_folder {
                d = d.set_directory(folder);
            }
            if let Some(name) = &file_name {
                d = d.set_file_name(name);
            }
            let picked = if save { d.save_file() } else { d.pick_file() };
            return picked.map(|p| self.chosen(purpose, p));
        }
        let folder = self
            .last_folder
            .clone()
            .filter(|f| f.is_dir())
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_default();
        self.open = Some(InWindow::new(
            purpose,
            folder,
            file_name.unwrap_or_default(),
        ));
        None
    }

    /// Shows the in-window dialog, if open; returns the chosen file once confirmed.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<(Purpose, PathBuf)> {
        let dialog = self.open.as_mut()?;
        let purpose = dialog.purpose;
        match dialog.ui(ctx)? {
            Answer::Chosen(path) => {
                self.open = None;
                Some(self.chosen(purpose, path))
            }
            Answer::Cancelled => {
                self.open = None;
                None
            }
        }
    }

    fn chosen(&mut self, purpose: Purpose, path: PathBuf) -> (Purpose, PathBuf) {
        let path = if purpose.spec().1 && path.extension().is_none() {
            path.with_extension(purpose.extension())
        } else {
            path
        };
        if let Some(folder) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            self.last_folder = Some(folder.to_path_buf());
        }
        (purpose, path)
    }
}

/// Whether rfd can show a picker here. On Linux it needs an xdg desktop portal with a
/// FileChooser (e.g. `xdg-desktop-portal-gtk`) on the session bus, or `zenity` on PATH;
/// elsewhere the native dialog is always there.
#[must_use]
pub fn system_picker_available() -> bool {
    if !cfg!(target_os = "linux") {
        return true;
    }
    let path = std::env::var_os("PATH");
    let bus = std::env::var_os("DBUS_SESSION_BUS_ADDRESS");
    picker_available_with(path.as_deref(), bus.is_some())
}

/// The Linux probe for a given PATH and session bus.
#[must_use]
pub fn picker_available_with(path: Option<&std::ffi::OsStr>, session_bus: bool) -> bool {
    on_path(path, "zenity") || (session_bus && portal_file_chooser(path))
}

fn on_path(path: Option<&std::ffi::OsStr>, program: &str) -> bool {
    path.is_some_and(|paths| std::env::split_paths(paths).any(|dir| dir.join(program).is_file()))
}

/// Asks the session bus for the portal's FileChooser version (with whichever of
/// `busctl`, `gdbus`, `dbus-send` is installed; at most 2 s).
fn portal_file_chooser(path: Option<&std::ffi::OsStr>) -> bool {
    let probes: [(&str, &[&str]); 3] = [
        (
            "busctl",
            &[
                "--user",
                "get-property",
                "org.freedesktop.portal.Desktop",
                "/org/freedesktop/portal/desktop",
                "org.freedesktop.portal.FileChooser",
                "version",
            ],
        ),
        (
            "gdbus",
            &[
                "call",
                "--session",
                "--dest",
                "org.freedesktop.portal.Desktop",
                "--object-path",
                "/org/freedesktop/portal/desktop",
                "--method",
                "org.freedesktop.DBus.Properties.Get",
                "org.freedesktop.portal.FileChooser",
                "version",
            ],
        ),
        (
            "dbus-send",
            &[
                "--session",
                "--print-reply",
                "--dest=org.freedesktop.portal.Desktop",
                "/org/freedesktop/portal/desktop",
                "org.freedesktop.DBus.Properties.Get",
                "string:org.freedesktop.portal.FileChooser",
                "string:version",
            ],
        ),
    ];
    for (program, args) in probes {
        if on_path(path, program) {
            return succeeds_within(program, args, Duration::from_secs(2));
        }
    }
    // A bus but no tool to ask it: let rfd try.
    true
}

fn succeeds_within(program: &str, args: &[&str], limit: Duration) -> bool {
    let Ok(mut child) = Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
    else {
        return false;
    };
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return status.success(),
            Ok(None) if start.elapsed() < limit => std::thread::sleep(Duration::from_millis(10)),
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                return false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probe_finds_zenity_on_the_path_and_nothing_without_it() {
        let dir = tempfile::tempdir().expect("temp dir");
        let empty = dir.path().join("empty");
        std::fs::create_dir(&empty).expect("dir");
        assert!(!picker_available_with(Some(empty.as_os_str()), false));
        assert!(!picker_available_with(None, false));
        let with = dir.path().join("with");
        std::fs::create_dir(&with).expect("dir");
        std::fs::write(with.join("zenity"), "#!/bin/sh\n").expect("file");
        assert!(picker_available_with(Some(with.as_os_str()), false));
    }

    #[test]
    fn the_in_window_dialog_lists_folders_first_then_the_wanted_files() {
        let dir = tempfile::tempdir().expect("temp dir");
        for f in ["b.toml", "A.toml", "notes.txt", ".hidden.toml"] {
            std::fs::write(dir.path().join(f), "").expect("file");
        }
        std::fs::create_dir(dir.path().join("sub")).expect("dir");
        let mut d = InWindow::new(Purpose::OpenDesign, dir.path().into(), String::new());
        let names: Vec<&str> = d.entries.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["sub", "A.toml", "b.toml"]);
        d.all_files = true;
        d.read_folder();
        assert_eq!(d.entries.len(), 4, "{:?}", d.entries);
        // Opening needs an existing file; saving takes a new name.
        d.name = "missing.toml".into();
        assert_eq!(d.confirm(), None);
        assert!(
            d.problem
                .as_deref()
                .is_some_and(|p| p.contains("does not exist"))
        );
        let mut s = InWindow::new(Purpose::SaveDesign, dir.path().into(), "new".into());
        assert_eq!(s.confirm(), Some(dir.path().join("new")));
        // A folder name enters the folder.
        s.name = "sub".into();
        assert_eq!(s.confirm(), None);
        assert_eq!(s.folder, dir.path().join("sub"));
    }
}
