//! Rerun recordings from the window: the design export and the session recording
//! (recorded step by step, saved on demand, on stop and on exit, streamed live).

use super::{DesignExport, DesignerApp, Path, PathBuf, PinExport, SessionRecorder, rerun_export};

impl DesignerApp {
    /// Exports the current design (last valid results, Bode when computed, pins) as an
    /// .rrd file, written atomically.
    pub fn export_rrd(&mut self, path: &Path) {
        let Some(r) = &self.store.results else {
            self.fail("no valid result to export");
            return;
        };
        let template = &self.store.template;
        let cl = self.closed_loop_of_results().map(|o| &o.main);
        let pins: Vec<PinExport<'_>> = self
            .store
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
            spec: &self.store.spec_items,
            reference: &self.store.reference,
            closed_loop: cl.map(|c| (c, template)),
            pins: &pins,
            redundancy: r.current_redundancy(),
            allocation: self.tools.explore.allocation.as_ref(),
            // The last comparison made for this design: the Review tab.
            comparison: self
                .tools
                .compare
                .last
                .as_ref()
                .filter(|(d, _)| d == &r.design)
                .map(|(_, v)| &v.comparison),
        };
        match rerun_export::export_design(&export, path) {
            Ok(()) => {
                self.last_recording = Some(path.to_path_buf());
                self.info(format!("exported {}", path.display()));
            }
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
            Ok(()) => {
                let edits = rec.edits();
                self.last_recording = Some(path.to_path_buf());
                self.info(format!(
                    "saved the session ({edits} edits) to {}",
                    path.display()
                ));
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// Saves the session into the session folder (`session-<unix time>.rrd`).
    pub(super) fn autosave_session(&mut self) -> Option<PathBuf> {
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
    pub(super) fn record_session(&mut self, pointer_down: bool) {
        if pointer_down || self.stale() || self.tools.closed_loop.is_running() {
            return;
        }
        let (Some(rec), Some(r)) = (self.recorder.as_mut(), self.store.results.as_ref()) else {
            return;
        };
        let cl = self
            .tools
            .closed_loop
            .result_for(r.revision.design, None)
            .map(|o| &o.main);
        if let Err(e) = rec.record(&r.design, &r.analysis, cl) {
            self.recorder = None;
            self.fail(format!("session recording stopped: {e}"));
        }
    }
}
