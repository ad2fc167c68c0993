//! Two designs side by side (SPEC §17), what a design review does: the parameters that
//! differ, both specification sheets with the change of each item, the curves overlaid
//! with their difference, the speeds both ways and their symmetry, the rest force at null
//! and the zero-force opening, leakage, seized consumption and the slot geometries to
//! make. Both sides come from the one workflow ([`evaluate`]) with the same
//! options; this module only sets them side by side.

use super::evaluate::{Evaluation, evaluate};
use super::progress::Progress;
use super::spec::{SpecItem, Verdict};
use super::statics::figures::Figures;
use super::statics::mixability::SpeedReference;
use super::workflow::{EvaluateError, EvaluateOptions, closed_loop_options};
use crate::analysis::dynamics::templates::Template;
use crate::design::Design;

/// One side of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Side {
    /// The design.
    pub design: Design,
    /// Its evaluation (static analysis, whole sheet, closed loop and redundancy as asked).
    pub evaluation: Evaluation,
}

impl Side {
    /// Its derived figures (one body).
    #[must_use]
    pub fn figures(&self) -> &Figures {
        &self.evaluation.analysis.figures
    }

    /// Its sheet.
    #[must_use]
    pub fn sheet(&self) -> &[SpecItem] {
        &self.evaluation.analysis.spec
    }

    /// Slot geometries to make: one, or two for an adapted valve (SPEC E20; the study
    /// kept the symmetric valve for cost).
    #[must_use]
    pub fn slot_geometries(&self) -> usize {
        if self.design.slot.chamber2.is_some() {
            2
        } else {
            1
        }
    }

    /// `|v_ext| − |v_ret|` of the no-load speeds at full opening (m/s).
    #[must_use]
    pub fn speed_symmetry_m_s(&self) -> f64 {
        let f = self.figures();
        f.no_load_speed_extension_m_s - f.no_load_speed_retraction_m_s
    }

    /// Items of its sheet that pass, and the computed ones.
    #[must_use]
    pub fn passes(&self) -> (usize, usize) {
        let sheet = self.sheet();
        let computed = sheet.iter().filter(|i| i.verdict != Verdict::NotComputed);
        let total = computed.clone().count();
        (
            computed.filter(|i| i.verdict == Verdict::Pass).count(),
            total,
        )
    }
}

/// A numeric design parameter (file key, file units) that differs; `None` on the side
/// that does not give it (e.g. chamber 2's slot of a symmetric valve).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ParameterChange {
    /// Its file key.
    pub key: String,
    /// Its value in A.
    pub a: Option<f64>,
    /// Its value in B.
    pub b: Option<f64>,
}

/// One sheet item on both sides.
#[derive(Clone, Debug, PartialEq)]
pub struct ItemChange {
    /// The item's id.
    pub id: &'static str,
    /// Its text.
    pub item: String,
    /// Its unit.
    pub unit: &'static str,
    /// A's line (`None`: A's sheet has no such item).
    pub a: Option<SpecItem>,
    /// B's line.
    pub b: Option<SpecItem>,
}

impl ItemChange {
    /// `B − A` in the item's unit, when both are computed.
    #[must_use]
    pub fn change(&self) -> Option<f64> {
        Some(self.b.as_ref()?.value? - self.a.as_ref()?.value?)
    }

    /// The verdict changed (pass to fail or back; not computed counts as its own).
    #[must_use]
    pub fn verdict_changed(&self) -> bool {
        self.a.as_ref().map(|i| i.verdict) != self.b.as_ref().map(|i| i.verdict)
    }
}

/// The largest `|B − A|` of a curve over the common openings and where.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct LargestDifference {
    /// `B − A` at the opening of the largest |difference| (the curve's unit, SI).
    pub difference: f64,
    /// That opening (% of each design's own x_max).
    pub at_opening_pct: f64,
}

/// The difference `B − A` of two curves given at the same openings (% of x_max).
#[must_use]
pub fn largest_difference(opening_pct: &[f64], a: &[f64], b: &[f64]) -> LargestDifference {
    opening_pct.iter().zip(a.iter().zip(b)).fold(
        LargestDifference::default(),
        |best, (x, (a, b))| {
            if (b - a).abs() > best.difference.abs() {
                LargestDifference {
                    difference: b - a,
                    at_opening_pct: *x,
                }
            } else {
                best
            }
        },
    )
}

/// The two designs side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Design A (the reference side: the changes are B − A).
    pub a: Side,
    /// Design B.
    pub b: Side,
    /// The numeric parameters that differ, in file order (A's keys, then B's own).
    pub parameters: Vec<ParameterChange>,
    /// Every item of either sheet, in A's order, then B's own.
    pub sheet: Vec<ItemChange>,
    /// Largest speed-gain difference (m/s), at the design load.
    pub speed: LargestDifference,
    /// Largest load-flow difference, ports shorted (m³/s).
    pub flow: LargestDifference,
    /// Largest ΔP difference, ports blocked (Pa).
    pub pressure: LargestDifference,
    /// Largest leakage difference (m³/s).
    pub leakage: LargestDifference,
}

impl Comparison {
    /// Sets two evaluated designs side by side. The curves are compared point by point:
    /// both evaluations must be on the same grid (the same [`EvaluateOptions`]).
    #[must_use]
    pub fn new(a: Side, b: Side) -> Self {
        let parameters = parameter_changes(&a.design, &b.design);
        let sheet = sheet_changes(a.sheet(), b.sheet());
        let (ca, cb) = (&a.evaluation.analysis.curves, &b.evaluation.analysis.curves);
        let x = &ca.opening_pct;
        let (dpa, dpb) = (ca.dp_pa(), cb.dp_pa());
        Self {
            speed: largest_difference(x, &ca.speed_m_s, &cb.speed_m_s),
            flow: largest_difference(x, &ca.load_flow_m3_s, &cb.load_flow_m3_s),
            pressure: largest_difference(x, &dpa, &dpb),
            leakage: largest_difference(x, &ca.leakage_m3_s, &cb.leakage_m3_s),
            parameters,
            sheet,
            a,
            b,
        }
    }

    /// The items whose verdict differs between the two sheets.
    pub fn verdict_changes(&self) -> impl Iterator<Item = &ItemChange> {
        self.sheet.iter().filter(|c| c.verdict_changed())
    }
}

/// The numeric parameters whose values differ (a key only one side gives included).
#[must_use]
pub fn parameter_changes(a: &Design, b: &Design) -> Vec<ParameterChange> {
    let (pa, pb) = (a.numeric_parameters(), b.numeric_parameters());
    let value = |p: &[(String, f64)], k: &str| p.iter().find(|(key, _)| key == k).map(|(_, v)| *v);
    let mut keys: Vec<&String> = pa.iter().map(|(k, _)| k).collect();
    keys.extend(
        pb.iter()
            .map(|(k, _)| k)
            .filter(|k| value(&pa, k).is_none()),
    );
    keys.into_iter()
        .filter_map(|k| {
            let (va, vb) = (value(&pa, k), value(&pb, k));
            (va != vb).then(|| ParameterChange {
                key: k.clone(),
                a: va,
                b: vb,
            })
        })
        .collect()
}

/// Every item of either sheet, paired by id.
fn sheet_changes(a: &[SpecItem], b: &[SpecItem]) -> Vec<ItemChange> {
    let mut out: Vec<ItemChange> = a
        .iter()
        .map(|i| ItemChange {
            id: i.id,
            item: i.item.clone(),
            unit: i.unit,
            a: Some(i.clone()),
            b: b.iter().find(|j| j.id == i.id).cloned(),
        })
        .collect();
    out.extend(
        b.iter()
            .filter(|j| a.iter().all(|i| i.id != j.id))
            .map(|j| ItemChange {
                id: j.id,
                item: j.item.clone(),
                unit: j.unit,
                a: None,
                b: Some(j.clone()),
            }),
    );
    out
}

/// Evaluates `a` and `b` with the same `options` through the one workflow and sets them
/// side by side; when `options` asks for the closed loop, each side's is its own
/// design's (`[dynamics]`, [`closed_loop_options`]). `progress` counts the two
/// sides and can cancel either's closed loop.
///
/// # Errors
/// The first side's [`EvaluateError`], with which side in [`CompareError`].
pub fn compare(
    a: &Design,
    b: &Design,
    reference: &SpeedReference,
    template: &Template,
    options: &EvaluateOptions,
    progress: &Progress,
) -> Result<Comparison, CompareError> {
    progress.set_total(2);
    let side = |d: &Design, which: &'static str| -> Result<Side, CompareError> {
        let own = EvaluateOptions {
            closed_loop: options.closed_loop.as_ref().map(|_| closed_loop_options(d)),
            ..options.clone()
        };
        let evaluation = evaluate(d, reference, template, &own, progress)
            .map_err(|cause| CompareError { which, cause })?;
        Ok(Side {
            design: d.clone(),
            evaluation,
        })
    };
    let a = side(a, "A")?;
    progress.set_done(1);
    let b = side(b, "B")?;
    progress.set_done(2);
    Ok(Comparison::new(a, b))
}

/// A side that could not be evaluated.
#[derive(Debug, thiserror::Error)]
#[error("design {which}: {cause}")]
pub struct CompareError {
    /// `A` or `B`.
    pub which: &'static str,
    /// Why.
    pub cause: EvaluateError,
}
