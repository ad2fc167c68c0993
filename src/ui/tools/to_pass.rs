//! What would make each failing item pass (SPEC §18): the inputs the search runs against, its view and its job.

use crate::analysis::dynamics::closed_loop::ClosedLoopOptions;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::redundancy::RedundancyOptions;
use crate::analysis::spec::ToPass;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};
use std::sync::Arc;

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

// The search's result is joined by the sheet's rows: rebuilt when it arrives.
super::design_tool!(
    ToPassState,
    on_arrival = |_tool| vec![super::ToolEvent::SheetChanged]
);
