//! Applying the commands of menus, shortcuts and panels after the frame; the file dialogs
//! they open and what a chosen file is for; the unsaved-changes answers.

use super::{
    Backend, BenchAction, Command, Design, DesignerApp, ExploreAction, FlowTestAction, History,
    Path, Pending, Purpose, ReferenceChoice, TemplateChoice, Ui, file_stem, presets, spec_panel,
};

impl DesignerApp {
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

    pub(super) fn apply_now(&mut self, ui: &Ui, command: Command) {
        let stem = file_stem(&self.store.design.name);
        match command {
            Command::New => self.replace_design(Design::default(), None, "new design"),
            Command::OpenDialog => self.ask_file(Purpose::OpenDesign, None),
            Command::OpenPath(path) => self.open_path(&path),
            Command::LoadPreset(name) => match presets::load(&name) {
                Ok(d) => self.replace_design(d, None, &format!("preset {name}")),
                Err(e) => self.fail(e.to_string()),
            },
            Command::Save => match self.store.path.clone() {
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
            Command::Undo => self.undo(ui),
            Command::Redo => self.redo(),
            Command::SetReference(choice) => {
                if let Err(e) = self.set_reference(&choice) {
                    self.fail(e.to_string());
                }
            }
            Command::PickReferenceDesign => self.ask_file(Purpose::ReferenceDesign, None),
            Command::Compare(with) => self.start_compare(with),
            Command::PickCompareFile => self.ask_file(Purpose::CompareDesign, None),
            Command::CancelCompare => self.tools.compare.cancel("cancelled"),
            Command::PickReferenceCsv => self.ask_file(Purpose::ReferenceCsv, None),
            Command::Pin => self.pin(),
            Command::ShowPin(k, visible) => self.edit_pin(k, |p| p.visible = visible),
            Command::RenamePin(k, name) => self.edit_pin(k, |p| p.name = name),
            Command::RemovePin(k) => self.remove_pin(k),
            Command::StartSweep => self.start_sweep(),
            Command::CancelSweep => self.tools.sweep.cancel("cancelled"),
            Command::StartBoundary => self.start_boundary(),
            Command::CancelBoundary => self.tools.boundary.cancel("cancelled"),
            Command::StartStability => self.start_stability(),
            Command::CancelStability => self.tools.stability.cancel("cancelled"),
            Command::FindToPass => self.start_to_pass(),
            Command::CancelToPass => self.tools.to_pass.cancel("cancelled"),
            Command::SelectStabilityRun(k) => self.tools.stability_run = k,
            Command::ShowCorners(shown) => self.show_corners(shown),
            Command::ExportRrd => self.ask_file(Purpose::ExportRrd, Some(format!("{stem}.rrd"))),
            Command::ExportReview => {
                self.ask_file(Purpose::ExportReview, Some(format!("{stem}-review.html")));
            }
            Command::SavePlot(save) => self.ask_save_plot(*save),
            Command::ToggleRecording => self.toggle_recording(),
            Command::SaveSession => self.ask_save_session(),
            Command::Limits(a) => self.limits_action(a),
            Command::SetFileDialogs(backend) => {
                self.dialogs.backend = backend;
                self.store.settings.file_dialogs = backend;
            }
            Command::Explore(a) => self.explore_action(a),
            Command::ApplyResult(result) => self.apply_result(*result),
            Command::SetDesign(d) => {
                self.store.design = *d;
                // Computed on the next frame (the design panel's edits are applied before
                // this frame's recompute).
                ui.ctx().request_repaint();
            }
            Command::SetRedundancy(r) => {
                self.store.settings.redundancy = r;
                ui.ctx().request_repaint();
            }
            Command::SetClosedLoop(c) => {
                self.store.settings.closed_loop = *c;
                ui.ctx().request_repaint();
            }
            Command::SetSweep(s) => self.store.settings.sweep = s,
            Command::SetOverlays(o) => self.store.settings.overlays = o,
            Command::SetDesignPanel(p) => self.store.settings.panel = p,
            Command::Hover(x) => self.store.cursor_pct = x.clamp(-100.0, 100.0),
            Command::Bench(a) => self.bench_action(a),
            Command::FlowTest(FlowTestAction::Load) => self.ask_file(Purpose::FlowTestCsv, None),
            Command::ServoBench(a) => self.servo_bench(a),
            Command::StopJobs => {
                self.tools.stop_all();
                self.info("stopping every running tool: the last results stay");
            }
            Command::PickTemplate => self.ask_file(Purpose::Template, None),
            Command::ShippedTemplate => self.set_template(TemplateChoice::Shipped),
            Command::PickMeasuredBode => self.ask_file(Purpose::MeasuredBode, None),
            Command::ClearMeasuredBode => {
                self.store.measured_bode = None;
                self.store.measured_bode_path = None;
            }
            Command::TemplateLowerFromMeasured => self.template_lower_from_measured(),
            Command::Quit => self.quit(ui),
        }
    }

    /// Edit → Undo: the allocated tolerances' apply first while it is the last edit.
    fn undo(&mut self, ui: &Ui) {
        let mark = self.tolerance_apply_mark.take();
        if self.explore.tolerances_before_apply.is_some()
            && mark.as_ref() == Some(&self.store.design)
        {
            // The apply of the allocated tolerances is the last edit.
            self.apply_now(ui, Command::Explore(ExploreAction::UndoTolerances));
        } else if let Some(d) = self.store.history.undo(&self.store.design) {
            self.store.design = d;
            self.info("undo");
        }
    }

    /// Changes pin `k` (nothing when there is no such pin).
    fn edit_pin(&mut self, k: usize, edit: impl FnOnce(&mut crate::ui::plots::Pin)) {
        if let Some(p) = self.store.pins.get_mut(k) {
            edit(p);
        }
    }

    /// Removes pin `k` (nothing when there is no such pin).
    fn remove_pin(&mut self, k: usize) {
        if k < self.store.pins.len() {
            self.store.pins.remove(k);
        }
    }

    /// Edit → Redo.
    fn redo(&mut self) {
        if let Some(d) = self.store.history.redo(&self.store.design) {
            self.store.design = d;
            self.info("redo");
        }
    }

    /// Starts the reachable domain's boundary search (not on invalid values).
    fn start_boundary(&mut self) {
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before the boundary search");
        } else {
            self.tools
                .boundary
                .start_search(&self.store.design, self.wake.clone());
        }
    }

    /// Starts the stability matrix (not on invalid values).
    fn start_stability(&mut self) {
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before the stability matrix");
        } else {
            self.tools.stability_run = 0;
            self.tools
                .stability
                .start_matrix(&self.store.design, self.wake.clone());
        }
    }

    /// Starts the search for what would pass (not on invalid values).
    fn start_to_pass(&mut self) {
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before searching what would pass");
        } else {
            let inputs = crate::ui::panels::to_pass::to_pass_inputs(&self.store);
            self.tools
                .to_pass
                .start_search(&self.store.design, inputs, self.wake.clone());
        }
    }

    /// Shows (and keeps computing) the sheet at the temperature corners, or hides it.
    fn show_corners(&mut self, shown: bool) {
        self.tools.corners_shown = shown;
        if !shown {
            self.tools.corners.cancel("hidden");
            self.tools.corners.started_for = None;
        }
    }

    /// Recording → Record session / Stop recording.
    fn toggle_recording(&mut self) {
        if self.recorder.is_some() {
            self.stop_recording();
        } else {
            let url = self.store.settings.recording.viewer_url.clone();
            let stream = self.store.settings.recording.stream.then_some(url.as_str());
            self.start_recording(stream);
        }
    }

    /// Recording → Save session recording… (only while one is recorded).
    fn ask_save_session(&mut self) {
        if self.recorder.is_some() {
            self.ask_file(Purpose::SaveSession, Some("session.rrd".into()));
        } else {
            self.fail("no session is being recorded: Record session (Recording menu) starts one");
        }
    }

    /// Bode → Lower limit from measured: the template in force, its lower limit from the
    /// measured frequency response.
    fn template_lower_from_measured(&mut self) {
        match self.store.measured_bode_path.clone() {
            Some(measured) => {
                let base = self.store.settings.closed_loop.template.base().clone();
                self.set_template(TemplateChoice::LowerFromMeasured {
                    base: Box::new(base),
                    measured,
                });
            }
            None => self.fail("no measured frequency response loaded"),
        }
    }

    /// File → Quit, asking first about unsaved edits.
    fn quit(&mut self, ui: &Ui) {
        if self.unsaved() && !self.allow_close {
            self.pending = Some(Pending::Close);
        } else {
            self.allow_close = true;
            ui.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// The Exploration tab's actions.
    fn explore_action(&mut self, action: ExploreAction) {
        match action {
            ExploreAction::Run(request) => {
                self.start_explore(|explore, design, context, wake| {
                    explore.start(*request, design, context, wake);
                });
            }
            ExploreAction::Allocate(request) => {
                self.start_explore(|explore, design, context, wake| {
                    explore.start_allocation(*request, design, context, wake);
                });
            }
            ExploreAction::CancelAllocation => {
                self.tools.explore.cancel_allocation();
            }
            ExploreAction::ApplyTolerances(set) => {
                let before = std::mem::replace(&mut self.explore.tolerances, *set);
                self.explore.tolerances_before_apply = Some(before);
                self.tolerance_apply_mark = Some(self.store.design.clone());
                self.info(
                "applied the allocated tolerances (Ctrl+Z or Undo apply restores the previous ones)",
            );
            }
            ExploreAction::UndoTolerances => {
                self.tolerance_apply_mark = None;
                if let Some(before) = self.explore.tolerances_before_apply.take() {
                    self.explore.tolerances = before;
                    self.info("restored the tolerances from before the apply");
                }
            }
            ExploreAction::SaveTolerances => {
                self.ask_file(Purpose::SaveTolerances, Some("tolerances.toml".into()));
            }
            ExploreAction::OpenTolerances => {
                self.ask_file(Purpose::OpenTolerances, None);
            }
            ExploreAction::Cancel(tool) => self.tools.explore.cancel(tool),
            ExploreAction::Apply(tool, result) => {
                let computed_for = self
                    .tools
                    .explore
                    .computed_for(tool)
                    .unwrap_or(&self.store.design)
                    .clone();
                self.apply_result(crate::ui::apply::DesignResult {
                    tool: tool.noun(),
                    computed_for,
                    result: *result,
                });
            }
            ExploreAction::ExportCsv(tool) => {
                self.ask_file(Purpose::ExploreCsv(tool), Some("results.csv".into()));
            }
            ExploreAction::ImportDoeResults => {
                self.ask_file(Purpose::DoeResults, None);
            }
        }
    }

    /// The Test bench tab's actions (the curve fit, the grinding assistant, the campaign).
    fn bench_action(&mut self, action: BenchAction) {
        match action {
            BenchAction::Load => self.ask_file(Purpose::MeasuredCsv, None),
            BenchAction::RunFit(params, accuracy) => {
                let wake = self.wake.clone();
                self.tools
                    .bench
                    .start_fit(&self.store.design, params, accuracy, wake);
            }
            BenchAction::CancelFit => self.tools.bench.cancel_fit(),
            BenchAction::ApplyFit => self.apply_fit(),
            BenchAction::Calibrate(metrology) => {
                self.tools.bench.calibrate(metrology);
            }
            BenchAction::Campaign(options) => {
                let wake = self.wake.clone();
                self.tools.bench.start_campaign(*options, wake);
            }
            BenchAction::Sensitivity => {
                let wake = self.wake.clone();
                self.tools.bench.start_sensitivity(&self.store.design, wake);
            }
            BenchAction::AddStep(metrology) => {
                self.tools.bench.add_step(metrology);
            }
        }
    }

    /// The spec limits editor's actions.
    fn limits_action(&mut self, action: spec_panel::LimitsAction) {
        match action {
            spec_panel::LimitsAction::Apply(limits) => self.set_limits(*limits),
            spec_panel::LimitsAction::Save => {
                self.ask_file(Purpose::SaveLimits, Some("spec-limits.toml".into()));
            }
            spec_panel::LimitsAction::Load => {
                self.ask_file(Purpose::LoadLimits, None);
            }
        }
    }

    /// Opens a file dialog; the system picker answers at once, the in-window dialog on a
    /// later frame (through [`Self::file_chosen`] either way).
    pub(super) fn ask_file(&mut self, purpose: Purpose, file_name: Option<String>) {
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
        self.store
            .settings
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
                    self.fail(e.to_string());
                }
            }
            Purpose::ReferenceCsv => {
                if let Err(e) = self.set_reference(&ReferenceChoice::MeasuredCsv(path.into())) {
                    self.fail(e.to_string());
                }
            }
            Purpose::Template => self.set_template(TemplateChoice::File(path.into())),
            Purpose::CompareDesign => {
                self.start_compare(crate::ui::panels::compare::CompareWith::File(path.into()));
            }
            Purpose::ExportRrd => self.export_rrd(path),
            Purpose::ExportReview => self.export_review(path),
            Purpose::SavePlotPng | Purpose::SavePlotSvg => self.save_plot(path),
            Purpose::SaveSession => self.save_session(path),
            Purpose::MeasuredCsv => self.load_measured_path(path),
            Purpose::FlowTestCsv => self.load_flow_test_path(path),
            Purpose::ServoSpeedsCsv | Purpose::ServoResponseCsv => {
                self.load_servo_bench_path(purpose, path);
            }
            Purpose::MeasuredBode => self.load_measured_bode_path(path),
            Purpose::ExploreCsv(tool) => self.export_explore_csv(tool, path),
            Purpose::DoeResults => self.import_doe_results(path),
            Purpose::SaveLimits => self.save_limits(path),
            Purpose::SaveTolerances => self.save_tolerances(path),
            Purpose::OpenTolerances => match crate::io::tolerances::load_file(path) {
                Ok(set) => {
                    self.explore.tolerances = set;
                    self.explore.tolerances_before_apply = None;
                    self.info(format!("opened tolerances {}", path.display()));
                }
                Err(e) => self.fail(e.to_string()),
            },
            Purpose::LoadLimits => match crate::io::limits::load_file(path) {
                Ok(limits) => {
                    self.set_limits(limits);
                    self.info(format!("loaded spec limits {}", path.display()));
                }
                Err(e) => self.fail(e.to_string()),
            },
        }
    }

    /// After a save asked for by the unsaved-changes question: queues what waited for
    /// it, if the design is now saved (a failed save keeps it unsaved and drops it).
    pub(super) fn after_saved(&mut self) {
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

    /// Throws the unsaved edits away: the design becomes its file as it is on disk, or,
    /// without a readable file, its last saved (or loaded) state, or else the default
    /// design. This is what the next session then restores.
    pub fn discard_edits(&mut self) {
        let on_disk = self
            .store
            .path
            .as_ref()
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|t| Design::from_toml_str(&t).ok());
        let (design, path) = match (on_disk, self.store.saved.clone()) {
            (Some(d), _) => (d, self.store.path.clone()),
            (None, Some(d)) => (d, None),
            (None, None) => (Design::default(), None),
        };
        self.store.history = History::new(design.clone());
        self.store.saved = Some(design.clone());
        self.store.design = design;
        self.store.path = path;
        self.info("discarded the unsaved changes");
    }
}
