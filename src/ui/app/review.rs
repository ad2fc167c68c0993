//! File → Export review… (SPEC §19): the design review of what the window holds — the
//! current design's results, its closed loop and reachable domain when computed, the
//! last comparison made for it, the Monte Carlo and the allocation when run, the last
//! recording written — through the same writer as `review`.

use std::path::Path;

use super::DesignerApp;
use crate::analysis::compare::Side;
use crate::export::report::SpecRow;
use crate::export::review::{
    ReviewInputs, ReviewOverlays, ReviewSide, now_utc_rfc3339, review_html,
};
use crate::ui::tools::compare::CompareWith;

impl DesignerApp {
    /// Writes the review to `path` (atomically); the status line says what it holds.
    pub fn export_review(&mut self, path: &Path) {
        let Some((html, missing)) = self.review_document() else {
            self.fail("no valid result to review");
            return;
        };
        match crate::export::write_atomic(path, html.as_bytes()) {
            Ok(()) if missing.is_empty() => {
                self.info(format!("wrote the review {}", path.display()));
            }
            Ok(()) => self.info(format!(
                "wrote the review {} (without {}: not computed yet)",
                path.display(),
                missing.join(", ")
            )),
            Err(e) => self.fail(format!("cannot write {}: {e}", path.display())),
        }
    }

    /// The last comparison's other side when it was made for `design`: A, or B when B
    /// is this design's adapted valve.
    fn compared_side(&self, design: &crate::design::Design) -> Option<&Side> {
        let (d, v) = self.tools.compare.last.as_ref()?;
        (d == design).then_some(match v.with {
            CompareWith::Adapted => &v.comparison.b,
            _ => &v.comparison.a,
        })
    }

    /// The review's HTML of what the window holds, and what it lacks (not computed yet);
    /// `None` without a valid result.
    fn review_document(&self) -> Option<(String, Vec<&'static str>)> {
        let r = self.store.results.as_ref()?;
        let closed = self.closed_loop_of_results();
        let reachable = r
            .current_reachable()
            .or_else(|| r.reachable.as_ref().map(|(_, v)| v))
            .map(|v| &v.reachable);
        let sheet: Vec<SpecRow> = self.store.spec_items.iter().map(SpecRow::from).collect();
        let source = self.store.path.as_ref().map_or_else(
            || "the window's design (not saved to a file)".to_string(),
            |p| p.display().to_string(),
        );
        let other = self.compared_side(&r.design);
        let other_sheet: Vec<SpecRow> = other
            .map(|c| {
                c.evaluation
                    .analysis
                    .spec
                    .iter()
                    .map(SpecRow::from)
                    .collect()
            })
            .unwrap_or_default();
        let other_source = other.map(|c| c.design.name.clone()).unwrap_or_default();
        // What the curve tabs show over the design besides the compared design.
        let shown = crate::ui::panels::overlays::shown(&self.store, &self.tools);
        let recording = self
            .last_recording
            .as_ref()
            .map(|p| p.display().to_string());
        let date = now_utc_rfc3339();
        let inputs = ReviewInputs {
            main: ReviewSide {
                design: &r.design,
                source: &source,
                analysis: &r.analysis,
                sheet: &sheet,
                closed_loop: closed.map(|c| &c.main),
                small_amplitude: closed.and_then(|c| c.small_amplitude.as_ref()),
                reachable,
            },
            other: other.map(|c| ReviewSide {
                design: &c.design,
                source: &other_source,
                analysis: &c.evaluation.analysis,
                sheet: &other_sheet,
                closed_loop: c.evaluation.closed_loop.as_ref(),
                small_amplitude: c.evaluation.small_amplitude_trace.as_ref(),
                reachable: c.evaluation.reachable.as_ref(),
            }),
            reference: (
                &self.store.reference,
                self.store.settings.limits.mixability_max_mm_s,
            ),
            template: &self.store.template,
            limits: &self.store.settings.limits,
            montecarlo: self.tools.explore.mc.as_ref(),
            allocation: self.tools.explore.allocation.as_ref(),
            overlays: ReviewOverlays {
                measured: shown.measured,
                measured_bode: shown.measured_bode,
                ..ReviewOverlays::default()
            },
            recording: recording.as_deref(),
            tool_version: env!("CARGO_PKG_VERSION"),
            date: &date,
        };
        let missing: Vec<&'static str> = [
            (
                inputs.main.closed_loop.is_none(),
                "the closed loop (Bode tab)",
            ),
            (reachable.is_none(), "the reachable domain"),
        ]
        .into_iter()
        .filter_map(|(gone, what)| gone.then_some(what))
        .collect();
        // The visible pins too, as the curve tabs draw them.
        let html = crate::ui::plots::with_ghosts(&self.store.pins, None, |pins| {
            review_html(&ReviewInputs {
                overlays: ReviewOverlays {
                    ghosts: pins,
                    ..inputs.overlays
                },
                ..inputs
            })
        });
        Some((html, missing))
    }
}
