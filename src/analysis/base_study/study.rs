//! The base study's computation: each base through the workflow's stages, its row, the
//! linearity figure and the two rules' picks.

use rayon::prelude::*;

use super::options::{
    BaseRule, BaseStudyOptions, CONTROL_OPENING_PCT, CONTROL_SPEED_SHARE, SLOPE_STEP_PCT,
    SMALL_OPENINGS_PCT,
};
use crate::analysis::dynamics::closed_loop::ClosedLoopResult;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::progress::Progress;
use crate::analysis::spec::Verdict;
use crate::analysis::statics::curves::CurveSet;
use crate::analysis::statics::mixability::SpeedReference;
use crate::analysis::statics::sweep::with_small_base;
use crate::analysis::workflow::{EvaluateError, EvaluateOptions, both_stages};
use crate::design::{Design, ValidationErrors};
use crate::numerics::line::{interpolate, largest_residual_from_line};
use crate::units::m_s_to_mm_s;

/// The speed gain at one small opening, each direction (magnitudes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmallOpening {
    /// Opening (% of x_max).
    pub opening_pct: f64,
    /// |v| at +opening (extension), mm/s.
    pub extension_mm_s: f64,
    /// |v| at −opening (retraction), mm/s.
    pub retraction_mm_s: f64,
    /// dv/dX at +opening, (mm/s)/%.
    pub extension_slope_mm_s_per_pct: f64,
    /// d|v|/d|X| at −opening, (mm/s)/%.
    pub retraction_slope_mm_s_per_pct: f64,
}

impl SmallOpening {
    /// The slower direction's speed (mm/s): the control rule's figure.
    #[must_use]
    pub fn slower_mm_s(&self) -> f64 {
        self.extension_mm_s.min(self.retraction_mm_s)
    }
}

/// One base of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseRow {
    /// Small base `a` (mm).
    pub small_base_mm: f64,
    /// Large base `b` that keeps S_max (mm, E2).
    pub large_base_mm: f64,
    /// Worst |Δv| against the reference (mm/s).
    pub worst_dv_mm_s: f64,
    /// Opening of the worst |Δv| (%).
    pub worst_dv_opening_pct: f64,
    /// Speed and slope at [`SMALL_OPENINGS_PCT`].
    pub small_openings: [SmallOpening; 3],
    /// Largest deviation of v(X) from its least-squares line past the speed dead band up
    /// to full opening, the worse direction, % of that direction's full speed.
    pub linearity_pct: f64,
    /// No-load speeds at full opening, extension and retraction (mm/s, magnitudes).
    pub full_speed_mm_s: [f64; 2],
    /// The closed loop (Bode, template check, small amplitude), when computed.
    pub closed_loop: Option<ClosedLoopResult>,
    /// Every item of the sheet: id and verdict.
    pub verdicts: Vec<(&'static str, Verdict)>,
    /// Opening (% of x_max) of the speed gain, for the family plot.
    pub opening_pct: Vec<f64>,
    /// Speed gain (mm/s), positive extension.
    pub speed_mm_s: Vec<f64>,
}

impl BaseRow {
    /// The speed at [`CONTROL_OPENING_PCT`], slower direction (mm/s).
    #[must_use]
    pub fn control_speed_mm_s(&self) -> f64 {
        self.small_openings[1].slower_mm_s()
    }

    /// Whether every checked Bode point is inside the templates (`None`: not computed).
    #[must_use]
    pub fn inside_templates(&self) -> Option<bool> {
        self.closed_loop.as_ref().map(|c| c.check.pass)
    }

    /// Items that pass and that fail.
    #[must_use]
    pub fn pass_fail(&self) -> (usize, usize) {
        let count = |p| {
            self.verdicts
                .iter()
                .filter(|(_, v)| v.passed() == Some(p))
                .count()
        };
        (count(true), count(false))
    }
}

/// A pick and its reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Pick {
    /// Index in [`BaseStudy::rows`], `None` when no base satisfies the rule.
    pub row: Option<usize>,
    /// One sentence with the figures.
    pub why: String,
}

/// The whole study.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseStudy {
    /// The bases in increasing `a`; those that make no geometry are in `skipped`.
    pub rows: Vec<BaseRow>,
    /// Bases that make no geometry, with why.
    pub skipped: Vec<(f64, ValidationErrors)>,
    /// The mixability limit in force (mm/s).
    pub dv_limit_mm_s: f64,
    /// The control rule's margin (mm/s).
    pub dv_margin_mm_s: f64,
    /// The rule asked for.
    pub rule: BaseRule,
    /// The mixability rule's pick.
    pub mixability: Pick,
    /// The control rule's pick.
    pub control: Pick,
}

impl BaseStudy {
    /// The pick of the rule asked for.
    #[must_use]
    pub fn picked(&self) -> &Pick {
        match self.rule {
            BaseRule::Mixability => &self.mixability,
            BaseRule::Control => &self.control,
        }
    }
}

/// The base study of `design` against `reference` and `template`: every base of
/// `study.sweep` through [`both_stages`] with `options`, on the sweep's grid and with
/// each base's closed loop (`options`' closed loop, or the design's, in
/// `study.bode_model`), in parallel; `progress` counts bases and cancels between them.
///
/// # Errors
/// [`EvaluateError::BaseStudyCancelled`] or a base's failed solve.
pub fn base_study(
    design: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    study: &BaseStudyOptions,
    progress: &Progress,
) -> Result<BaseStudy, EvaluateError> {
    let mut per_base = options.clone();
    per_base.analysis.points = study.sweep.points;
    per_base.corners = false;
    per_base.allocation = None;
    per_base.to_pass = false;
    per_base.base_study = None;
    let mut closed_loop = options
        .closed_loop
        .clone()
        .unwrap_or_else(|| crate::analysis::workflow::closed_loop_options(design));
    closed_loop.model = study.bode_model;
    per_base.closed_loop = Some(closed_loop);
    let values = study.sweep.values_mm();
    progress.set_total(values.len());
    let outcomes: Vec<Result<Result<BaseRow, ValidationErrors>, EvaluateError>> = values
        .par_iter()
        .map(|&a| {
            if progress.cancelled() {
                return Err(EvaluateError::BaseStudyCancelled);
            }
            let row = match with_small_base(design, a) {
                Ok((d, _)) => {
                    let (stage1, closed_loop) =
                        both_stages(&d, reference, template, &per_base, progress)?;
                    Ok(row_of(&d, a, &stage1.analysis, closed_loop))
                }
                Err(e) => Err(e),
            };
            progress.advance();
            Ok(row)
        })
        .collect();
    if progress.cancelled() {
        return Err(EvaluateError::BaseStudyCancelled);
    }
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for (a, outcome) in values.into_iter().zip(outcomes) {
        match outcome? {
            Ok(row) => rows.push(row),
            Err(e) => skipped.push((a, e)),
        }
    }
    let dv_limit_mm_s = options.analysis.limits.mixability_max_mm_s;
    Ok(BaseStudy {
        mixability: mixability_pick(&rows),
        control: control_pick(&rows, dv_limit_mm_s, study.dv_margin_mm_s),
        rows,
        skipped,
        dv_limit_mm_s,
        dv_margin_mm_s: study.dv_margin_mm_s,
        rule: study.rule,
    })
}

/// One base's row from its analysis.
fn row_of(
    design: &Design,
    small_base_mm: f64,
    analysis: &crate::analysis::Analysis,
    closed_loop: Option<ClosedLoopResult>,
) -> BaseRow {
    let curves = &analysis.curves;
    let (worst_dv_mm_s, worst_dv_opening_pct) = analysis
        .mixability
        .as_ref()
        .map_or((f64::NAN, f64::NAN), |m| {
            (m_s_to_mm_s(m.max_abs_dv_m_s), m.at_opening_pct)
        });
    let n = curves.speed_m_s.len();
    BaseRow {
        small_base_mm,
        large_base_mm: design.large_base_mm(),
        worst_dv_mm_s,
        worst_dv_opening_pct,
        small_openings: SMALL_OPENINGS_PCT.map(|p| small_opening(curves, p)),
        linearity_pct: linearity_pct(
            &curves.opening_m,
            &curves.opening_pct,
            &curves.speed_m_s,
            (
                analysis.figures.speed_dead_band_lower_m,
                analysis.figures.speed_dead_band_upper_m,
            ),
        ),
        full_speed_mm_s: [
            m_s_to_mm_s(curves.speed_m_s[n - 1].abs()),
            m_s_to_mm_s(curves.speed_m_s[0].abs()),
        ],
        closed_loop,
        verdicts: analysis.spec.iter().map(|i| (i.id, i.verdict)).collect(),
        opening_pct: curves.opening_pct.clone(),
        speed_mm_s: curves.speed_m_s.iter().map(|&v| m_s_to_mm_s(v)).collect(),
    }
}

/// The speed and its slope at ±`opening_pct` (E1, E2 through the static curves).
fn small_opening(curves: &CurveSet, opening_pct: f64) -> SmallOpening {
    let v = |at: f64| {
        interpolate(&curves.opening_pct, &curves.speed_m_s, at).map_or(f64::NAN, m_s_to_mm_s)
    };
    let h = SLOPE_STEP_PCT;
    SmallOpening {
        opening_pct,
        extension_mm_s: v(opening_pct).abs(),
        retraction_mm_s: v(-opening_pct).abs(),
        extension_slope_mm_s_per_pct: (v(opening_pct + h) - v(opening_pct - h)) / (2.0 * h),
        retraction_slope_mm_s_per_pct: (v(-opening_pct + h) - v(-opening_pct - h)) / (2.0 * h),
    }
}

/// The linearity figure (%): per direction, the largest deviation of v(X) from its
/// least-squares line (free intercept) over the openings past the speed dead band
/// (`band_m` = (lower, upper): the band is lower ≤ X ≤ upper) up to full opening, as % of
/// that direction's full speed (its largest |v|); the worse direction. 0 for an exactly
/// linear v. `opening_m`, `opening_pct` and `speed_m_s` are the grid of the curves.
#[must_use]
pub fn linearity_pct(
    opening_m: &[f64],
    opening_pct: &[f64],
    speed_m_s: &[f64],
    band_m: (f64, f64),
) -> f64 {
    let direction = |keep: &dyn Fn(f64) -> bool| -> Option<f64> {
        let (x, v): (Vec<f64>, Vec<f64>) = opening_m
            .iter()
            .zip(opening_pct)
            .zip(speed_m_s)
            .filter(|((m, pct), _)| keep(**m) && pct.abs() <= 100.0 + 1e-9)
            .map(|((_, &pct), &v)| (pct, v))
            .unzip();
        let full = v.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
        let residual = largest_residual_from_line(&x, &v)?;
        (full > 0.0).then(|| 100.0 * residual / full)
    };
    let extension = direction(&|m| m > band_m.1);
    let retraction = direction(&|m| m < band_m.0);
    extension.into_iter().chain(retraction).fold(0.0, f64::max)
}

/// The mixability rule: the smallest worst |Δv|.
fn mixability_pick(rows: &[BaseRow]) -> Pick {
    let best = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.worst_dv_mm_s.is_finite())
        .min_by(|(_, p), (_, q)| p.worst_dv_mm_s.total_cmp(&q.worst_dv_mm_s));
    match best {
        Some((k, r)) => Pick {
            row: Some(k),
            why: format!(
                "a = {:.3} mm has the smallest worst |Δv| of the {} bases: {:.2} mm/s at {:.1} % opening",
                r.small_base_mm,
                rows.len(),
                r.worst_dv_mm_s,
                r.worst_dv_opening_pct
            ),
        },
        None => Pick {
            row: None,
            why: "no base has a mixability figure (no reference data over its openings)"
                .to_string(),
        },
    }
}

/// The control rule: among the bases with worst |Δv| ≤ limit − margin and inside the
/// templates, the fastest at 10 % opening; then the most linear within 1 % of that speed.
fn control_pick(rows: &[BaseRow], limit_mm_s: f64, margin_mm_s: f64) -> Pick {
    let band = limit_mm_s - margin_mm_s;
    let candidates: Vec<usize> = (0..rows.len())
        .filter(|&k| rows[k].worst_dv_mm_s <= band && rows[k].inside_templates() == Some(true))
        .collect();
    let Some(fastest) = candidates
        .iter()
        .map(|&k| rows[k].control_speed_mm_s())
        .max_by(f64::total_cmp)
    else {
        let computed = rows.iter().any(|r| r.closed_loop.is_some());
        return Pick {
            row: None,
            why: if computed {
                format!(
                    "no base has worst |Δv| ≤ {band:.2} mm/s ({limit_mm_s:.1} − {margin_mm_s:.1} margin) and its Bode inside the templates"
                )
            } else {
                "the control rule needs the closed loop (Bode against the templates), not computed"
                    .to_string()
            },
        };
    };
    let near: Vec<usize> = candidates
        .iter()
        .copied()
        .filter(|&k| rows[k].control_speed_mm_s() >= (1.0 - CONTROL_SPEED_SHARE) * fastest)
        .collect();
    let k = near
        .iter()
        .copied()
        .min_by(|&p, &q| rows[p].linearity_pct.total_cmp(&rows[q].linearity_pct))
        .unwrap_or(candidates[0]);
    let r = &rows[k];
    Pick {
        row: Some(k),
        why: format!(
            "a = {:.3} mm: of the {} bases with worst |Δv| ≤ {band:.2} mm/s ({limit_mm_s:.1} − {margin_mm_s:.1} margin) and the Bode inside the templates, the fastest at {CONTROL_OPENING_PCT:.0} % opening ({:.2} mm/s, slower direction; {} within {:.0} % of it), linearity {:.2} % of full speed, worst |Δv| {:.2} mm/s",
            r.small_base_mm,
            candidates.len(),
            r.control_speed_mm_s(),
            near.len(),
            100.0 * CONTROL_SPEED_SHARE,
            r.linearity_pct,
            r.worst_dv_mm_s
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of ±100 % in steps of 25 %, x_max = 1 mm, and the speed `v(pct)` on it.
    fn grid(v: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let pct: Vec<f64> = (-4..=4).map(|k| 25.0 * f64::from(k)).collect();
        let m = pct.iter().map(|p| p * 1e-5).collect();
        let speed = pct.iter().map(|&p| v(p)).collect();
        (m, pct, speed)
    }

    #[test]
    fn an_exactly_linear_speed_gain_has_zero_linearity() {
        let (m, pct, v) = grid(|p| 1e-3 * p);
        let band = (-1e-6, 1e-6);
        assert!(linearity_pct(&m, &pct, &v, band) < 1e-12);
        // A dead band and a different slope each way change nothing: a line is a line.
        let (m, pct, v) = grid(|p| if p > 0.0 { 2e-3 * p - 0.01 } else { 1e-3 * p });
        assert!(linearity_pct(&m, &pct, &v, band) < 1e-12);
    }

    #[test]
    fn a_quadratic_speed_gain_has_the_hand_computed_linearity() {
        // Past the band, t = 0.25, 0.5, 0.75, 1 with v = t²·V: the least-squares line is
        // 1.25 t − 0.3125, the residuals ±0.0625: 6.25 % of the full speed V.
        let (m, pct, v) = grid(|p| 0.1 * (p / 100.0) * (p / 100.0).abs());
        let l = linearity_pct(&m, &pct, &v, (-1e-6, 1e-6));
        assert!((l - 6.25).abs() < 1e-12, "{l}");
        // Quadratic one way only: the worse direction is the figure.
        let (m, pct, v) = grid(|p| {
            if p > 0.0 {
                0.1 * (p / 100.0).powi(2)
            } else {
                1e-3 * p
            }
        });
        let l = linearity_pct(&m, &pct, &v, (-1e-6, 1e-6));
        assert!((l - 6.25).abs() < 1e-12, "{l}");
    }
}
