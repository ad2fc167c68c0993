//! The exploration tab's forms: what they hold (the tool shown, each tool's settings),
//! and the small field helpers its views share.

use egui::Ui;

use super::inverse_view::InversePanel;
use crate::analysis::explore::doe::{self, Desirability, Factor, Plan, Response};
use crate::analysis::explore::tolerances::ToleranceSet;
use crate::design::Param;
use crate::ui::tools::explore::Tool;

/// The exploration tab: what its forms hold (the tool shown, each tool's settings). Its
/// jobs and results are the store's ([`Exploration`]); it draws them and returns intents.
pub struct ExplorePanel {
    /// Shown tool.
    pub tool: Tool,
    /// Pre-design: trapezoid (with `a_mm`) instead of a rectangle.
    pub trapezoid: bool,
    /// Pre-design: small base of the trapezoid (mm).
    pub a_mm: f64,
    /// Pre-design: seized consumption target (L/min).
    pub q_max_l_min: f64,
    /// DOE factors.
    pub factors: Vec<Factor>,
    /// Level text being edited per factor.
    pub level_text: Vec<String>,
    /// DOE plan.
    pub plan: Plan,
    /// DOE responses with their goals (None: not used).
    pub responses: Vec<ResponseChoice>,
    /// Monte Carlo samples.
    pub samples: usize,
    /// Monte Carlo seed.
    pub seed: u64,
    /// Tolerances, with their classes and costs (SPEC §16).
    pub tolerances: ToleranceSet,
    /// The allocation's target yield (%).
    pub target_yield_pct: f64,
    /// The allocation's importance widening (1: plain sampling; SPEC §16).
    pub importance_widening: f64,
    /// The tolerances before the last *Apply allocated tolerances* (what *Undo apply*
    /// restores).
    pub tolerances_before_apply: Option<ToleranceSet>,
    /// Optimiser: keep the Bode diagram inside the template.
    pub with_bode: bool,
    /// Factor shown on the desirability curve.
    pub curve_factor: usize,
    /// Inverse slot design's settings.
    pub inverse: InversePanel,
    /// Why the last Run started nothing (a DOE without factors, a plan too large).
    pub refused: Option<String>,
}

/// A response of the DOE, whether it is used, and its desirability goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResponseChoice {
    /// The response.
    pub response: Response,
    /// Used in the DOE.
    pub used: bool,
    /// Its goal.
    pub goal: Desirability,
    /// The goal is the spec limits' default and follows them (false once edited).
    pub from_spec: bool,
}

impl Default for ExplorePanel {
    fn default() -> Self {
        let factors = vec![
            Factor {
                param: Param::SmallBaseMm,
                levels: vec![0.6, 0.8, 1.0],
                discrete: false,
            },
            Factor {
                param: Param::DiameterMm,
                levels: vec![1.1, 1.15, 1.2],
                discrete: false,
            },
        ];
        let level_text = factors.iter().map(|f| levels_text(&f.levels)).collect();
        Self {
            tool: Tool::PreDesign,
            trapezoid: false,
            a_mm: 0.8,
            q_max_l_min: 4.0,
            factors,
            level_text,
            plan: Plan::FullFactorial,
            responses: Response::ALL
                .iter()
                .map(|r| ResponseChoice {
                    response: *r,
                    used: matches!(
                        r,
                        Response::NoLoadSpeedExtension
                            | Response::NoLoadSpeedRetraction
                            | Response::WorstDv
                            | Response::DeadStroke
                    ),
                    goal: doe::default_goal(*r, &crate::analysis::SpecLimits::default()),
                    from_spec: true,
                })
                .collect(),
            samples: 1000,
            seed: 1,
            tolerances: ToleranceSet::default(),
            target_yield_pct: 99.0,
            importance_widening: 1.0,
            tolerances_before_apply: None,
            with_bode: false,
            curve_factor: 0,
            inverse: InversePanel::default(),
            refused: None,
        }
    }
}

pub(super) fn levels_text(levels: &[f64]) -> String {
    levels
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A plain labelled number (goal limits, distribution parameters).
pub(super) fn field(ui: &mut Ui, name: &str, v: &mut f64) {
    let l = ui.label(name);
    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(4))
        .labelled_by(l.id);
}
