//! Design files, references, templates, measured data and tool results: loading and
//! saving, each failure said once in the status bar and the banner.

use super::{
    AnalysisOptions, Arc, Design, DesignerApp, History, MAX_RECENT, Path, PathBuf, ReferenceChoice,
    Tab, TemplateChoice, csv, write_atomic,
};

impl DesignerApp {
    /// Reads real test results (CSV) into the DOE; on failure says why (with the line)
    /// and keeps the previous result.
    pub fn import_doe_results(&mut self, path: &Path) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let design = &self.store.design;
        let loaded = crate::io::read_text(path)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::io::doe_results::read_doe_results(&t, |p| design.gives(p))
                    .map_err(|e| format!("invalid test results {}: {e}", path.display()))
            });
        match loaded {
            Ok(r) => {
                let factors =
                    crate::analysis::explore::doe::factors_from_runs(&r.factor_keys, &r.runs);
                let goals = self.explore.imported_goals(&r);
                self.explore.imported(&factors);
                let source = format!("real tests from {name} ({} runs)", r.runs.len());
                let labels = r.response_keys.clone();
                let study = crate::ui::panels::explore::DoeOutput::new(
                    factors,
                    (r.response_keys, labels),
                    source,
                    r.runs,
                    r.y,
                    goals,
                );
                self.tools.explore.set_doe(study, &self.store.design);
                self.info(format!("imported test results {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    pub(super) fn replace_design(&mut self, design: Design, path: Option<PathBuf>, what: &str) {
        self.store.history = History::new(design.clone());
        self.store.saved = Some(design.clone());
        self.store.design = design;
        self.store.path = path;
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
        self.store.settings.tab = tab;
    }

    /// Starts the base study (as the Run base study button does).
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
        match crate::export::write_keeping_backup(
            path,
            self.store.design.to_toml_string().as_bytes(),
        ) {
            Ok(()) => {
                self.store.saved = Some(self.store.design.clone());
                self.store.path = Some(path.to_path_buf());
                self.remember(path);
                self.info(format!("saved {}", path.display()));
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Writes the current curves as CSV (the `curves` command's columns).
    pub fn export_csv(&mut self, path: &Path) {
        let Some(results) = &self.store.results else {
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

    /// Asks where to save a plot (SPEC §19); the plot waits for the answer.
    pub(super) fn ask_save_plot(&mut self, save: crate::ui::plot_save::PlotSave) {
        use crate::ui::dialogs::Purpose;
        use crate::ui::plot_save::PlotFormat;
        let purpose = match save.format {
            PlotFormat::Png => Purpose::SavePlotPng,
            PlotFormat::Svg => Purpose::SavePlotSvg,
        };
        let name = save.file_name();
        self.plot_to_save = Some(save);
        self.ask_file(purpose, Some(name));
    }

    /// Writes the plot waiting for its file: SVG at its size on screen, PNG at the
    /// window's pixel density; atomically.
    pub fn save_plot(&mut self, path: &Path) {
        use crate::export::figure::{png, svg};
        use crate::ui::plot_save::PlotFormat;
        let Some(save) = self.plot_to_save.take() else {
            self.fail("no plot to save");
            return;
        };
        let bytes = match save.format {
            PlotFormat::Svg => Ok(svg::to_svg(&save.figure, save.size).into_bytes()),
            PlotFormat::Png => {
                png::to_png(&save.figure, save.size, f64::from(save.pixels_per_point))
                    .map_err(|e| e.to_string())
            }
        };
        match bytes.and_then(|b| write_atomic(path, &b).map_err(|e| e.to_string())) {
            Ok(()) => self.info(format!("saved plot {}", path.display())),
            Err(e) => self.fail(format!("could not save the plot {}: {e}", path.display())),
        }
    }

    pub(super) fn remember(&mut self, path: &Path) {
        let recent = &mut self.store.settings.recent;
        recent.retain(|p| p != path);
        recent.insert(0, path.to_path_buf());
        recent.truncate(MAX_RECENT);
    }

    /// Switches the reference; on failure the previous one stays.
    ///
    /// # Errors
    /// Why the reference could not be loaded.
    pub fn set_reference(
        &mut self,
        choice: &ReferenceChoice,
    ) -> Result<(), crate::io::reference::ReferenceError> {
        let reference = crate::io::reference::load(choice, AnalysisOptions::default().points)?;
        self.store.reference = Arc::new(reference);
        self.store.settings.reference = choice.clone();
        self.store.reference_error = None;
        // The mixability changes: recompute.
        self.store.requested = None;
        Ok(())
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
                self.tools.bench.set_measured(m);
                // A new test is a new grinding step: its metrology is not measured yet.
                self.bench.metrology_measured = false;
                self.info(format!("loaded measured curves {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Loads a valve flow-gain test for the speed-gain prediction (SPEC E16); a broken
    /// file is named with its line and the previous test stays.
    pub fn load_flow_test_path(&mut self, path: &Path) {
        let name = crate::io::file_label(path);
        let loaded = crate::io::read_text(path)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::io::flow_test::read_flow_test(&t, &name)
                    .map_err(|e| format!("invalid flow-test CSV {}: {e}", path.display()))
            });
        match loaded {
            Ok(t) => {
                self.tools.flow_test.set_test(t);
                self.info(format!("loaded flow-gain test {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Loads a measured frequency response (CSV) to draw over the Bode plots; a bad file
    /// is named with its line and the previous one stays.
    pub fn load_measured_bode_path(&mut self, path: &Path) {
        let name = crate::io::file_label(path);
        let loaded = crate::io::read_text(path)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::io::measured_bode::read_measured_bode(&t, &name).map_err(|e| {
                    format!(
                        "invalid measured frequency response {}: {e}",
                        path.display()
                    )
                })
            });
        match loaded {
            Ok(m) => {
                self.store.measured_bode = Some(m);
                self.store.measured_bode_path = Some(path.to_path_buf());
                self.info(format!("loaded measured frequency response {name}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Puts the fitted values in the design: one undoable edit (asked first when the
    /// design changed since the fit started).
    pub fn apply_fit(&mut self) {
        if let Some((computed_for, r)) = &self.tools.bench.fit {
            let result = crate::ui::apply::DesignResult::new("curve fit", computed_for, &r.design);
            self.apply_result(result);
        }
    }

    /// Replaces the design by a tool's result, keeping its name: one undoable edit.
    pub fn apply_design(&mut self, mut d: Design, message: &str) {
        d.name.clone_from(&self.store.design.name);
        self.store.history.commit(&self.store.design);
        self.store.design = d;
        self.store.history.commit(&self.store.design);
        self.info(message);
    }

    /// Writes the selected exploration tool's last result as CSV (atomically).
    pub fn export_explore_csv(&mut self, tool: crate::ui::panels::explore::Tool, path: &Path) {
        match self.tools.explore.csv(tool) {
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
                self.store.template = t;
                self.store.settings.closed_loop.template = choice;
            }
            Err(e) => self.fail(e),
        }
    }

    /// Uses these limits for the spec sheet (and the mixability band): the results are
    /// recomputed, the DOE goals that follow the spec follow them.
    pub fn set_limits(&mut self, limits: crate::analysis::SpecLimits) {
        self.explore.limits_changed(&limits);
        self.store.settings.limits = limits;
        self.store.requested = None;
        // The corners follow the limits in force.
        self.tools.corners.started_for = None;
    }

    /// Writes the limits in force as TOML (atomically).
    pub fn save_limits(&mut self, path: &Path) {
        let written = crate::export::limits_toml(&self.store.settings.limits)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                crate::export::write_keeping_backup(path, t.as_bytes()).map_err(|e| e.to_string())
            });
        match written {
            Ok(()) => self.info(format!("saved spec limits {}", path.display())),
            Err(e) => self.fail(e),
        }
    }

    /// Writes the Monte Carlo's tolerances as a tolerance file (atomically, the previous
    /// file kept as a backup).
    pub fn save_tolerances(&mut self, path: &Path) {
        let text = crate::export::tolerances::to_toml(
            &self.explore.tolerances,
            &format!(
                "Tolerances of {} (servo valve designer)",
                self.store.design.name
            ),
        );
        match crate::export::write_keeping_backup(path, text.as_bytes()) {
            Ok(()) => self.info(format!("saved tolerances {}", path.display())),
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Starts an exploration job with the sheet as the window shows it (the Bode tab's
    /// transferometer, the Redundancy tab's seized X_s, the reference, template and
    /// limits in force); refused while the design has invalid values.
    pub(super) fn start_explore(
        &mut self,
        start: impl FnOnce(
            &mut crate::ui::panels::explore::Exploration,
            &Design,
            &crate::ui::panels::explore::RunContext<'_>,
            crate::ui::worker::Wake,
        ),
    ) {
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before running a tool");
            return;
        }
        let wake = self.wake.clone();
        let (closed_loop, seized) = self.run_settings();
        let store = &self.store;
        let context = crate::ui::panels::explore::RunContext {
            reference: &store.reference,
            template: &store.template,
            closed_loop: &closed_loop,
            seized_at_m: seized,
            limits: &store.settings.limits,
        };
        start(&mut self.tools.explore, &store.design, &context, wake);
    }

    /// The Bode tab's transferometer and the Redundancy tab's seized position: what the
    /// Monte Carlo and the allocation check the sheet with, as the window shows it.
    fn run_settings(
        &self,
    ) -> (
        crate::analysis::dynamics::closed_loop::ClosedLoopOptions,
        Option<f64>,
    ) {
        let cl = &self.store.settings.closed_loop;
        let closed_loop = crate::analysis::dynamics::closed_loop::ClosedLoopOptions {
            freqs_hz: cl.freqs_hz(),
            amplitude_m: crate::units::mm_to_m(cl.amplitude_mm),
            ..crate::analysis::closed_loop_options(&self.store.design)
        };
        let seized = self
            .store
            .settings
            .redundancy
            .seized_at_m(self.store.design.stroke.x_max_mm);
        (closed_loop, seized)
    }
}

impl DesignerApp {
    /// The test bench's servo-bench section (SPEC §17): its files, its fit, *Apply*.
    pub(super) fn servo_bench(&mut self, action: crate::ui::panels::servo_bench::ServoBenchAction) {
        use crate::ui::dialogs::Purpose;
        use crate::ui::panels::servo_bench::ServoBenchAction;
        match action {
            ServoBenchAction::LoadSpeeds => self.ask_file(Purpose::ServoSpeedsCsv, None),
            ServoBenchAction::LoadResponse => self.ask_file(Purpose::ServoResponseCsv, None),
            ServoBenchAction::Fit(options) => {
                let wake = self.wake.clone();
                self.tools
                    .servo_bench
                    .start(&self.store.design, options, wake);
            }
            ServoBenchAction::Cancel => self.tools.servo_bench.tool.cancel("cancelled"),
            ServoBenchAction::Apply => {
                if let Some((computed_for, fit)) = &self.tools.servo_bench.tool.last {
                    let result = crate::ui::apply::DesignResult::new(
                        "servo fit",
                        computed_for,
                        &fit.result.design,
                    );
                    self.apply_result(result);
                }
            }
        }
    }

    /// Loads servo-bench speeds or a time response; a broken file is named with its line
    /// and the previous one stays.
    pub(super) fn load_servo_bench_path(
        &mut self,
        purpose: crate::ui::dialogs::Purpose,
        path: &Path,
    ) {
        use crate::io::servo_bench::{read_response, read_servo_speeds};
        let name = crate::io::file_label(path);
        let text = match crate::io::read_text(path) {
            Ok(t) => t,
            Err(e) => return self.fail(e.to_string()),
        };
        let state = &mut self.tools.servo_bench;
        let loaded = if purpose == crate::ui::dialogs::Purpose::ServoResponseCsv {
            read_response(&text, &name).map(|r| state.response = Some(Arc::new(r)))
        } else {
            read_servo_speeds(&text, &name).map(|s| state.speeds = Some(Arc::new(s)))
        };
        match loaded {
            Ok(()) => {
                // A fit of the data it replaces no longer applies.
                state.tool.cancel("cancelled: new data loaded");
                state.tool.last = None;
                self.info(format!("loaded servo-bench data {name}"));
            }
            Err(e) => self.fail(format!("invalid servo-bench CSV {}: {e}", path.display())),
        }
    }
}
