//! The shell's side of the one Apply rule ([`crate::ui::apply`]): a current result is
//! applied at once (one undoable edit); a stale one waits for the user's answer in a
//! dialog that lists the design keys edited since its job started.

use egui::Ui;

use super::DesignerApp;
use crate::analysis::compare::parameter_changes;
use crate::ui::apply::{DesignResult, edits_text};

impl DesignerApp {
    /// Applies `result` when the design has not changed since its job started, or
    /// changed only by applying another result of the same run (the inverse design's
    /// rectangle, then its profile); otherwise asks first (the dialog of
    /// [`Self::stale_apply_ui`]).
    pub fn apply_result(&mut self, result: DesignResult) {
        if self.store.baseline().is_current(&result.computed_for) {
            let message = format!("applied the {} (Ctrl+Z undoes)", result.tool);
            self.apply_checked(result, &message);
        } else {
            self.stale_apply = Some(result);
        }
    }

    /// Applies `result` (one undoable edit) and remembers the run it came from.
    fn apply_checked(&mut self, result: DesignResult, message: &str) {
        self.apply_design(result.result, message);
        self.store.last_applied = Some((result.computed_for, self.store.design.clone()));
    }

    /// The dialog of a stale Apply: the keys edited since, *Apply anyway* (those edits
    /// are undone, Ctrl+Z brings them back) or *Keep my edits*.
    pub(super) fn stale_apply_ui(&mut self, ui: &mut Ui) {
        let Some(pending) = self.stale_apply.clone() else {
            return;
        };
        let edits = pending.edits_since(&self.store.design);
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("stale-apply")).show(ui.ctx(), |ui| {
            ui.heading(format!("Apply a stale {}?", pending.tool));
            ui.label(format!(
                "The {} was computed for the design as it was before these edits \
                 (then -> now); applying it may undo them (Ctrl+Z brings them back):",
                pending.tool
            ));
            for line in edits_text(&edits) {
                ui.monospace(line);
            }
            let sets = parameter_changes(&self.store.design, &pending.result);
            if !sets.is_empty() {
                ui.label("Applying sets (now -> result):");
                for line in edits_text(&sets) {
                    ui.monospace(line);
                }
            }
            ui.horizontal(|ui| {
                if ui.button("Apply anyway").clicked() {
                    answer = Some(true);
                }
                if ui.button("Keep my edits").clicked() {
                    answer = Some(false);
                }
            });
        });
        if modal.should_close() && answer.is_none() {
            answer = Some(false);
        }
        match answer {
            Some(true) => {
                self.stale_apply = None;
                let message = format!(
                    "applied the stale {} over {} edit(s) (Ctrl+Z undoes)",
                    pending.tool,
                    edits.len()
                );
                self.apply_checked(pending, &message);
            }
            Some(false) => {
                self.stale_apply = None;
                self.info(format!(
                    "kept the edits; the {} was not applied",
                    pending.tool
                ));
            }
            None => {}
        }
    }
}
