//! The comparison of two designs (SPEC §17): what B is, the view built on the worker, and the job.

use crate::analysis::compare::{CompareError, Comparison, compare};
use crate::analysis::dynamics::templates::Template;
use crate::analysis::{EvaluateOptions, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::export::compare::CompareReport;
use crate::ui::worker::{DesignTool, Wake};
use crate::units::m_s_to_mm_s;
use std::path::PathBuf;
use std::sync::Arc;

/// What the current design is compared with.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareWith {
    /// Pin `k` (A), the current design (B).
    Pin(usize),
    /// A shipped preset (A), the current design (B).
    Preset(String),
    /// A design file (A), the current design (B).
    File(PathBuf),
    /// The current design (A) and its adapted valve (B, *adapt to the jack*, SPEC E20).
    Adapted,
}

/// The comparison with what the tab draws, built on the worker once.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareView {
    /// What the current design was compared with.
    pub with: CompareWith,
    /// The comparison.
    pub comparison: Comparison,
    /// Its report (the text and the rows the tab shows).
    pub report: CompareReport,
    /// Speed gains of A and B `[opening %, mm/s]`.
    pub speeds: [Vec<[f64; 2]>; 2],
    /// `B − A` of the speed gain `[opening %, mm/s]`.
    pub speed_difference: Vec<[f64; 2]>,
}

impl CompareView {
    /// The view of `comparison`, made against `with`.
    #[must_use]
    pub fn new(comparison: Comparison, with: CompareWith) -> Self {
        let curve = |v: &[f64], x: &[f64]| -> Vec<[f64; 2]> {
            x.iter()
                .zip(v)
                .map(|(x, v)| [*x, m_s_to_mm_s(*v)])
                .collect()
        };
        let (ca, cb) = (
            &comparison.a.evaluation.analysis.curves,
            &comparison.b.evaluation.analysis.curves,
        );
        let x = &ca.opening_pct;
        let speeds = [curve(&ca.speed_m_s, x), curve(&cb.speed_m_s, x)];
        let speed_difference = speeds[0]
            .iter()
            .zip(&speeds[1])
            .map(|(a, b)| [a[0], b[1] - a[1]])
            .collect();
        Self {
            with,
            report: CompareReport::new(&comparison),
            comparison,
            speeds,
            speed_difference,
        }
    }
}

/// The comparison tool: the job and the last view.
pub type CompareState = DesignTool<CompareView, CompareError>;

impl Default for CompareState {
    fn default() -> Self {
        Self::new("comparison")
    }
}

/// What a comparison needs besides the two designs.
pub struct CompareInputs {
    /// The mixability reference in use.
    pub reference: Arc<SpeedReference>,
    /// The Bode template in force.
    pub template: Template,
    /// The spec limits in force.
    pub limits: SpecLimits,
}

impl CompareState {
    /// Compares `a` with `b` for the window's `current` design (cancelled if it changes),
    /// both with the closed loop and the redundancy analysis, as `compare` does.
    pub fn start_compare(
        &mut self,
        current: &Design,
        (a, b, with): (Design, Design, CompareWith),
        inputs: CompareInputs,
        wake: Wake,
    ) {
        self.start(current, 2, wake, move |p| {
            let options = EvaluateOptions {
                closed_loop: Some(crate::analysis::closed_loop_options(&a)),
                ..EvaluateOptions::statics(&inputs.limits)
            };
            compare(&a, &b, &inputs.reference, &inputs.template, &options, p)
                .map(|c| CompareView::new(c, with))
        });
    }
}

super::design_tool!(CompareState);
