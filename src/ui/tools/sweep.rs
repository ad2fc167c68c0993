//! The base-study tool (SPEC §18.1, the Sweep tab): its job and last result.

use crate::analysis::base_study::{BaseStudy, BaseStudyOptions, base_study};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{EvaluateError, EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::ui::worker::{DesignTool, Wake};
use std::sync::Arc;

/// State of the base-study tool.
pub type SweepState = DesignTool<BaseStudy, EvaluateError>;

impl Default for SweepState {
    fn default() -> Self {
        Self::new("base study")
    }
}

/// What the base study reads besides the design.
pub struct SweepInputs {
    /// The mixability reference in use.
    pub reference: Arc<SpeedReference>,
    /// The Bode template in force.
    pub template: Template,
    /// The spec limits in force.
    pub limits: SpecLimits,
}

impl SweepState {
    /// Starts the base study of `design` (cancelling one that runs): each base through
    /// the workflow's stages 1 and 2, as `sweep-base` runs it; `wake` repaints the window
    /// on progress.
    pub fn start_sweep(
        &mut self,
        design: &Design,
        inputs: SweepInputs,
        study: BaseStudyOptions,
        wake: Wake,
    ) {
        let base = design.clone();
        let total = study.sweep.values_mm().len();
        self.start(design, total, wake, move |p| {
            base_study(
                &base,
                &inputs.reference,
                &inputs.template,
                &EvaluateOptions::statics(&inputs.limits),
                &study,
                p,
            )
        });
    }

    /// Says how many bases of the study that has just arrived made no valid geometry.
    fn note_skipped(&mut self) {
        if let Some((_, r)) = &self.last
            && !r.skipped.is_empty()
        {
            self.message = Some(format!(
                "{} base(s) skipped: no valid geometry (first: a = {:.3} mm, {})",
                r.skipped.len(),
                r.skipped[0].0,
                r.skipped[0].1
            ));
        }
    }
}

super::design_tool!(
    SweepState,
    on_arrival = |tool| {
        tool.note_skipped();
        Vec::new()
    }
);
