//! *What would pass* beside the checklist (SPEC §18): on a worker, for each failing item
//! the value of each design parameter nearest the current one at which it passes, the
//! others held, and the items that value breaks ([`crate::analysis::to_pass`], the one
//! workflow with `to_pass`). The result belongs to the design and limits it was run for;
//! the checklist shows it under each item's "why" while both are current.

use std::sync::Arc;

use egui::{RichText, Ui};

use crate::analysis::dynamics::closed_loop::ClosedLoopOptions;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::redundancy::RedundancyOptions;
use crate::analysis::spec::ToPass;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::ui::app::{Command, Store};
use crate::ui::widgets::run_or_cancel;
use crate::ui::worker::{DesignTool, Wake};

/// What a search ran against besides the design: what the window's sheet is made of.
#[derive(Clone, Debug)]
pub struct ToPassInputs {
    /// The limits in force (their readings).
    pub limits: SpecLimits,
    /// The mixability reference in force.
    pub reference: Arc<SpeedReference>,
    /// The Bode template in force.
    pub template: Template,
    /// The Bode tab's frequencies (Hz) and lever amplitude (m).
    pub freqs_hz: Vec<f64>,
    /// The Bode tab's lever amplitude (m).
    pub amplitude_m: f64,
    /// The Redundancy tab's seized position (m; `None`: +x_max).
    pub seized_at_m: Option<f64>,
}

impl PartialEq for ToPassInputs {
    /// The same inputs: equal limits, template and settings, and the same reference.
    fn eq(&self, other: &Self) -> bool {
        self.limits == other.limits
            && Arc::ptr_eq(&self.reference, &other.reference)
            && self.template == other.template
            && self.freqs_hz == other.freqs_hz
            && self.amplitude_m == other.amplitude_m
            && self.seized_at_m == other.seized_at_m
    }
}

/// What the search found: per failing item id, its changes; and what it ran against.
#[derive(Clone, Debug, PartialEq)]
pub struct ToPassView {
    /// The inputs it ran with (a change of any makes it stale).
    pub inputs: ToPassInputs,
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
    /// Searches what would make each failing item of `design` pass, against the inputs
    /// of the window's sheet: the limits, reference and template in force, the Bode tab's
    /// frequencies and amplitude with the design's own model (the quasi-static loop
    /// unless its `[dynamics]` asks for the dynamic one), the Redundancy tab's seized
    /// position.
    pub fn start_search(&mut self, design: &Design, inputs: ToPassInputs, wake: Wake) {
        let d = design.clone();
        let mut options = EvaluateOptions::statics(&inputs.limits);
        options.closed_loop = Some(ClosedLoopOptions {
            freqs_hz: inputs.freqs_hz.clone(),
            amplitude_m: inputs.amplitude_m,
            ..crate::analysis::closed_loop_options(design)
        });
        options.redundancy = Some(RedundancyOptions {
            seized_at_m: inputs.seized_at_m,
            ..RedundancyOptions::default()
        });
        options.to_pass = true;
        self.start(design, 1, wake, move |p| {
            let e =
                crate::analysis::evaluate(&d, &inputs.reference, &inputs.template, &options, p)?;
            Ok(ToPassView {
                inputs,
                items: e
                    .analysis
                    .spec
                    .into_iter()
                    .filter_map(|i| i.to_pass.map(|t| (i.id, t)))
                    .collect(),
            })
        });
    }

    /// The result for `design` and `inputs`, if the last search was theirs.
    #[must_use]
    pub fn current(&self, design: &Design, inputs: &ToPassInputs) -> Option<&ToPassView> {
        self.last
            .as_ref()
            .filter(|(d, v)| d == design && v.inputs == *inputs)
            .map(|(_, v)| v)
    }
}

/// The button (*Find what would pass* / *Cancel search*), its progress and its state.
pub fn to_pass_ui(ui: &mut Ui, store: &Store, inputs: &ToPassInputs, commands: &mut Vec<Command>) {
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
        let text = match tool.current(&store.design, inputs) {
            Some(v) if v.items.is_empty() => "no item fails".to_string(),
            Some(v) => format!(
                "searched: {} failing item{} (under each item's \"why\")",
                v.items.len(),
                if v.items.len() == 1 { "" } else { "s" }
            ),
            None if tool.last.is_some() => {
                "the last search was of another design, limits, reference, template or Bode or Redundancy settings: search again".to_string()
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
