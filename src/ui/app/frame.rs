//! One frame: shortcuts, menus, status bar, the side panels, the central view, the
//! unsaved-changes question.

use super::{
    Backend, Command, DesignerApp, Duration, ERROR, EXPORT_RRD, OPEN, Pending, PlotInputs, RECORD,
    REDO, ReferenceChoice, RichText, SAVE, SAVE_AS, Tab, UNDO, Ui, WARNING, ZoomRequest, bode_view,
    plots, presets, redundancy_panel,
};
use crate::ui::panels::design::design_panel;
use crate::ui::panels::flow_test::flow_test_panel;
use crate::ui::panels::sweep::sweep_panel;
use crate::ui::tools::ToolEvent;

impl DesignerApp {
    pub(super) fn shortcuts(ui: &Ui, commands: &mut Vec<Command>) {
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

    /// The File menu: new, open, recent, presets, save, export, the dialogs, quit.
    fn file_menu_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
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
            if self.store.settings.recent.is_empty() {
                ui.weak("no recent files");
            }
            for path in &self.store.settings.recent {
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
            .add(egui::Button::new("Save as…").shortcut_text(ui.ctx().format_shortcut(&SAVE_AS)))
            .clicked()
        {
            commands.push(Command::SaveAs);
        }
        if ui
            .button("Export review…")
            .on_hover_text("one HTML file for the design review: provenance, parameters, slot, every curve, the sheet with its reasons, the compared design, the Monte Carlo and the allocation when run")
            .clicked()
        {
            commands.push(Command::ExportReview);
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
    }

    pub(super) fn menu_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu_ui(ui, commands));
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        self.store.history.can_undo(&self.store.design),
                        egui::Button::new("Undo").shortcut_text(ui.ctx().format_shortcut(&UNDO)),
                    )
                    .clicked()
                {
                    commands.push(Command::Undo);
                }
                if ui
                    .add_enabled(
                        self.store.history.can_redo(),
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

    pub(super) fn recording_menu_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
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
            let rec = &mut self.store.settings.recording;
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

    pub(super) fn status_ui(&self, ui: &mut Ui, commands: &mut Vec<Command>) {
        ui.horizontal(|ui| {
            let file = self.store.path.as_ref().map_or_else(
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
            self.jobs_ui(ui, commands);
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
                if let Some(ms) = self.store.timings.frame_ms {
                    ui.weak(format!("frame {ms:.1} ms"));
                }
                let t = &self.store.timings;
                ui.weak(format!(
                    "curves {:.2} ms · marks {:.1} ms · redundancy {:.1} ms",
                    t.statics_ms, t.marks_ms, t.redundancy_ms
                ));
                if let Some(r) = &self.store.results {
                    let s = r.analysis.curves.stats;
                    ui.weak(format!("{} solves, {} bracketed", s.solves, s.bracketed));
                }
            });
        });
    }

    /// The status bar's jobs: each running tool's name and progress, and one *Stop jobs*
    /// for all of them (the closed loop, which follows the design, is listed, not stopped).
    fn jobs_ui(&self, ui: &mut Ui, commands: &mut Vec<Command>) {
        let running = self.tools.running();
        if running.is_empty() {
            return;
        }
        ui.separator();
        let text: Vec<String> = running
            .iter()
            .map(|(name, progress)| match progress {
                Some((done, total)) => format!("{name} {done}/{total}"),
                None => (*name).to_string(),
            })
            .collect();
        ui.label(format!("running: {}", text.join(" · ")));
        if self.tools.stoppable()
            && ui
                .small_button("Stop jobs")
                .on_hover_text("stop every running tool at its next step; the last results stay")
                .clicked()
        {
            commands.push(Command::StopJobs);
        }
    }
    /// The error to show until dismissed, above the central view.
    fn error_banner_ui(&mut self, ui: &mut Ui) {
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
    }

    pub(super) fn central_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        self.error_banner_ui(ui);
        ui.horizontal_wrapped(|ui| {
            for (tab, name) in Tab::ALL {
                ui.selectable_value(&mut self.store.settings.tab, tab, name);
            }
        });
        ui.separator();
        let Some(results) = &self.store.results else {
            ui.weak("no valid result yet");
            return;
        };
        let stale = self.stale();
        let store = &self.store;
        let tools = &self.tools;
        let spec = &store.settings.limits;
        let shown = crate::ui::panels::overlays::shown(store, tools);
        let inputs = PlotInputs {
            analysis: &results.analysis,
            x_max_mm: results.design.stroke.x_max_mm,
            reference: &store.reference,
            design_name: &results.design.name,
            pins: &store.pins,
            spec,
            bodies: spec.bodies,
            cursor_pct: store.cursor_pct,
            zoom: self.zoom.take(),
            lever_ratio: results.design.stroke.lever_ratio,
            overlays: &shown,
            band: &results.band,
        };
        if stale {
            ui.label(RichText::new("showing the last valid result (greyed): the current design is invalid or still computing").color(WARNING));
        }
        let mut hovered = None;
        let tab = store.settings.tab;
        if tab.draws_overlays() {
            commands.extend(crate::ui::panels::overlays::overlays_ui(ui, store, tools));
        }
        let (explore, bench) = (&mut self.explore, &mut self.bench);
        ui.scope(|ui| {
            if stale {
                ui.multiply_opacity(0.45);
            }
            let h = ui.available_height();
            let full = (h - 10.0).max(200.0);
            match tab {
                Tab::Overview => hovered = overview_ui(ui, &inputs, h),
                Tab::SpeedGain => hovered = plots::speed_gain_ui(ui, &inputs, full),
                Tab::FlowGain => {
                    // The valve tab: the flow gain and the force at the input lever (E22).
                    hovered = plots::flow_gain_ui(ui, &inputs, 0.6 * full - 6.0);
                    hovered = hovered.or(crate::ui::input_load_plot::input_load_ui(
                        ui,
                        &inputs,
                        0.4 * full - 6.0,
                    ));
                }
                Tab::PressureGain => hovered = plots::pressure_gain_ui(ui, &inputs, full),
                Tab::Leakage => hovered = plots::leakage_ui(ui, &inputs, full),
                Tab::LoadSpeed => plots::load_speed_ui(ui, &inputs, full),
                Tab::Redundancy => commands.extend(redundancy_panel::panel(ui, store, h)),
                Tab::Bode => commands.extend(bode_view::bode_panel(ui, store, tools)),
                Tab::TimeResponse => commands.extend(bode_view::time_panel(ui, store, tools)),
                Tab::Reachable => {
                    commands.extend(crate::ui::panels::reachable::reachable_panel(
                        ui, store, tools, h,
                    ));
                }
                Tab::Stability => {
                    commands.extend(crate::ui::panels::stability::stability_panel(
                        ui, store, tools, h,
                    ));
                }
                Tab::Compare => {
                    commands.extend(crate::ui::panels::compare::compare_panel(
                        ui, store, tools, h,
                    ));
                }
                Tab::Exploration => commands.extend(explore.ui(ui, store, tools, h)),
                Tab::TestBench => {
                    let plot_h = (h * 0.3).max(180.0);
                    commands.extend(
                        bench
                            .servo
                            .ui(ui, &tools.servo_bench, store.baseline(), h)
                            .map(Command::ServoBench),
                    );
                    commands.extend(flow_test_panel(ui, store, tools, plot_h));
                    ui.separator();
                    let h = ui.available_height();
                    commands.extend(bench.ui(ui, store, tools, h));
                }
                Tab::Sweep => commands.extend(sweep_panel(ui, store, tools, &inputs, h)),
            }
        });
        commands.extend(hovered.map(Command::Hover));
    }

    pub(super) fn confirm_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        let Some(pending) = self.pending.clone() else {
            return;
        };
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("unsaved-changes")).show(ui.ctx(), |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "Discard the unsaved changes to “{}”?",
                self.store.design.name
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

    /// One frame of the whole window.
    pub fn frame_ui(&mut self, ui: &mut Ui, frame_cpu_s: Option<f32>) {
        self.store.timings.frame_ms = frame_cpu_s.map(|s| f64::from(s) * 1e3);
        let mut commands = std::mem::take(&mut self.queued);
        if !self.dialogs.is_open() {
            Self::shortcuts(ui, &mut commands);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui, &mut commands));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui, &mut commands));
        let mut edits = Vec::new();
        egui::Panel::left("design")
            .resizable(true)
            .default_size(360.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("design-scroll")
                    .show(ui, |ui| {
                        ui.heading("Design");
                        edits = design_panel(ui, &self.store);
                    });
            });
        // The design panel's edits of this frame are computed before anything reads
        // results.
        for c in edits {
            self.apply(ui, c);
        }
        self.refresh();
        let tick = crate::ui::tools::Tick {
            design: &self.store.design,
            template: &self.store.template,
            closed_loop: self.closed_loop_key(),
            quiet: self.quiet(matches!(
                self.store.settings.tab,
                Tab::Bode | Tab::TimeResponse
            )),
            wake: &self.wake,
        };
        for event in self.tools.poll(&tick) {
            match event {
                // The search for what would pass arrived: the checklist's rows carry it.
                ToolEvent::SheetChanged => self.store.spec_key = None,
                ToolEvent::Record { tool, summary } => {
                    if let Some(rec) = &self.recorder
                        && let Err(e) = rec.record_tool(tool, &summary)
                    {
                        self.fail(format!("session recording: {e}"));
                    }
                }
            }
        }
        self.refresh_spec();
        egui::Panel::right("spec")
            .resizable(true)
            .default_size(380.0)
            .max_size(460.0)
            .show(ui, |ui| {
                commands.extend(self.sheet.ui(ui, &self.store, &self.tools));
            });
        egui::CentralPanel::default().show(ui, |ui| self.central_ui(ui, &mut commands));
        // A plot's Save plot as… (asked from within its panel, SPEC §19).
        commands
            .extend(crate::ui::plot_save::take(ui.ctx()).map(|s| Command::SavePlot(Box::new(s))));
        self.confirm_ui(ui, &mut commands);
        self.stale_apply_ui(ui);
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
            self.store.history.commit(&self.store.design);
            self.follow_corners();
        }
        self.record_session(pointer_down);
        if self.computing() || self.tools.busy() || !self.queued.is_empty() {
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
}

/// The Overview tab: the speed gain and the load/speed diagram above, the flow gain, the
/// pressure gain and the leakage below; the opening under the pointer, if any.
fn overview_ui(ui: &mut Ui, inputs: &PlotInputs<'_>, h: f32) -> Option<f64> {
    let mut hovered = None;
    let row = ((h - 24.0) / 2.0).max(160.0);
    ui.columns(2, |cols| {
        hovered = hovered.or(plots::speed_gain_ui(&mut cols[0], inputs, row));
        plots::load_speed_ui(&mut cols[1], inputs, row);
    });
    ui.columns(3, |cols| {
        hovered = hovered.or(plots::flow_gain_ui(&mut cols[0], inputs, row));
        hovered = hovered.or(plots::pressure_gain_ui(&mut cols[1], inputs, row));
        hovered = hovered.or(plots::leakage_ui(&mut cols[2], inputs, row));
    });
    hovered
}
