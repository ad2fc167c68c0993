//! *What would pass* beside the checklist (SPEC §18): on a worker, for each failing item
//! the value of each design parameter nearest the current one at which it passes, the
//! others held, and the items that value breaks ([`crate::analysis::to_pass`], the one
//! workflow with `to_pass`). The result belongs to the design and limits it was run for;
//! the checklist shows it under each item's "why" while both are current.

use std::sync::Arc;

use egui::{RichText, Ui};

use crate::analysis::dynamics::templates::Template;
use crate::analysis::spec::ToPass;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::run_or_cancel;
use crate::ui::worker::{DesignTool, Wake};

/// What the search found: per failing item id, its changes; and the limits it ran with.
#[derive(Clone, Debug, PartialEq)]
pub struct ToPassView {
    /// The limits in force when it ran (a change of readings or limits makes it stale).
    pub limits: SpecLimits,
    /// Per failing item: what would make it pass.
    pub items: Vec<(&'static str, ToPass)>,
}

/// The search tool: the job and the last result.
pub type ToPassState = DesignTool<ToPassView, EvaluateError>;

impl Default for ToPassState {
    fn default() -> Self {
        Self::new("search for what would pass")
    }
}

impl ToPassState {
    /// Searches what would make each failing item of `design` pass, with the limits,
    /// reference and template in force and the design's own closed loop (the
    /// quasi-static loop unless its `[dynamics]` asks for the dynamic model).
    pub fn start_search(
        &mut self,
        design: &Design,
        limits: &SpecLimits,
        reference: Arc<SpeedReference>,
        template: Template,
        wake: Wake,
    ) {
        let d = design.clone();
        let mut options = EvaluateOptions::statics(limits);
        options.closed_loop = Some(crate::analysis::closed_loop_options(design));
        options.to_pass = true;
        let limits = limits.clone();
        self.start(design, 1, wake, move |p| {
            let e = crate::analysis::evaluate(&d, &reference, &template, &options, p)?;
            Ok(ToPassView {
                limits,
                items: e
                    .analysis
                    .spec
                    .into_iter()
                    .filter_map(|i| i.to_pass.map(|t| (i.id, t)))
                    .collect(),
            })
        });
    }

    /// The result for `design` and `limits`, if the last search was theirs.
    #[must_use]
    pub fn current(&self, design: &Design, limits: &SpecLimits) -> Option<&ToPassView> {
        self.last
            .as_ref()
            .filter(|(d, v)| d == design && v.limits == *limits)
            .map(|(_, v)| v)
    }
}

/// The button (*Find what would pass* / *Cancel search*), its progress and its state.
pub fn to_pass_ui(ui: &mut Ui, store: &Store, commands: &mut Vec<Command>) {
    let tool = &store.to_pass;
    ui.horizontal_wrapped(|ui| {
        match run_or_cancel(
            ui,
            tool,
            "Find what would pass",
            "Cancel search",
            "evaluations",
        ) {
            Some(true) => commands.push(Command::FindToPass),
            Some(false) => commands.push(Command::CancelToPass),
            None => {}
        }
    });
    if tool.running.is_none() {
        let text = match tool.current(&store.design, &store.settings.limits) {
            Some(v) if v.items.is_empty() => "no item fails".to_string(),
            Some(v) => format!(
                "searched: {} failing item{} (under each item's \"why\")",
                v.items.len(),
                if v.items.len() == 1 { "" } else { "s" }
            ),
            None if tool.last.is_some() => {
                "the last search was of another design or limits: search again".to_string()
            }
            None => {
                "each failing item: the nearest value of each parameter that passes".to_string()
            }
        };
        ui.label(RichText::new(text).small().weak());
    }
    if let Some(m) = &tool.message {
        ui.label(RichText::new(m).small().color(crate::ui::widgets::WARNING));
    }
}
