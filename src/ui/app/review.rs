//! File → Export review… (SPEC §19): the design review of what the window holds — the
//! current design's results, its closed loop and reachable domain when computed, the
//! last comparison made for it, the Monte Carlo and the allocation when run, the last
//! recording written — through the same writer as `review`.

use std::path::Path;

use super::DesignerApp;
use crate::export::report::SpecRow;
use crate::export::review::{ReviewInputs, ReviewSide, now_utc_rfc3339, review_html};

impl DesignerApp {
    /// Writes the review to `path` (atomically); the status line says what it holds.
    pub fn export_review(&mut self, path: &Path) {
        let Some(r) = &self.store.results else {
            self.fail("no valid result to review");
            return;
        };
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
        let comparison = self
            .tools
            .compare
            .last
            .as_ref()
            .filter(|(d, _)| d == &r.design)
            .map(|(_, v)| &v.comparison);
        let other_sheet: Vec<SpecRow> = comparison
            .map(|c| {
                c.a.evaluation
                    .analysis
                    .spec
                    .iter()
                    .map(SpecRow::from)
                    .collect()
            })
            .unwrap_or_default();
        let other_source = comparison
            .map(|c| c.a.design.name.clone())
            .unwrap_or_default();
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
            other: comparison.map(|c| ReviewSide {
                design: &c.a.design,
                source: &other_source,
                analysis: &c.a.evaluation.analysis,
                sheet: &other_sheet,
                closed_loop: c.a.evaluation.closed_loop.as_ref(),
                small_amplitude: c.a.evaluation.small_amplitude_trace.as_ref(),
                reachable: c.a.evaluation.reachable.as_ref(),
            }),
            reference: (
                &self.store.reference,
                self.store.settings.limits.mixability_max_mm_s,
            ),
            template: &self.store.template,
            limits: &self.store.settings.limits,
            montecarlo: self.tools.explore.mc.as_ref(),
            allocation: self.tools.explore.allocation.as_ref(),
            recording: recording.as_deref(),
            tool_version: env!("CARGO_PKG_VERSION"),
            date: &date,
        };
        let missing: Vec<&str> = [
            (
                inputs.main.closed_loop.is_none(),
                "the closed loop (Bode tab)",
            ),
            (reachable.is_none(), "the reachable domain"),
        ]
        .into_iter()
        .filter_map(|(gone, what)| gone.then_some(what))
        .collect();
        let html = review_html(&inputs);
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
}
