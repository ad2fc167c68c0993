//! The design review in a recording (SPEC §17): the comparison's text as a document and
//! the speed gains of both designs with their difference, on the `opening_permille`
//! timeline (‰ of each design's own x_max, so that two strokes overlay).

use rerun::blueprint::{Horizontal, TextDocumentView, TimeSeriesView};
use rerun::{RecordingStream, RecordingStreamResult};

use super::series::{series, style};
use crate::analysis::compare::Comparison;
use crate::export::compare::CompareReport;
use crate::palette;
use crate::units::m_s_to_mm_s;

/// Logs `{root}/review/document` and `{root}/review/speed/{a,b,difference}`.
///
/// # Errors
/// Rerun errors.
pub(super) fn log_review(
    rec: &RecordingStream,
    root: &str,
    c: &Comparison,
) -> RecordingStreamResult<()> {
    let report = CompareReport::new(c);
    rec.log_static(
        format!("{root}/review/document").as_str(),
        &rerun::TextDocument::from_markdown(format!(
            "# Design review: A = {}, B = {}\n\n```\n{}```\n",
            report.a.design,
            report.b.design,
            report.to_text()
        )),
    )?;
    let (ca, cb) = (
        &c.a.evaluation.analysis.curves,
        &c.b.evaluation.analysis.curves,
    );
    #[allow(clippy::cast_possible_truncation)]
    let x: Vec<i64> = ca
        .opening_pct
        .iter()
        .map(|p| (p * 10.0).round() as i64)
        .collect();
    let mm_s = |v: &[f64]| v.iter().map(|s| m_s_to_mm_s(*s)).collect::<Vec<f64>>();
    let (va, vb) = (mm_s(&ca.speed_m_s), mm_s(&cb.speed_m_s));
    let difference: Vec<f64> = va.iter().zip(&vb).map(|(a, b)| b - a).collect();
    for (name, label, rgb, ys) in [
        (
            "a",
            format!("A: {} [mm/s]", report.a.design),
            palette::REFERENCE,
            &va,
        ),
        (
            "b",
            format!("B: {} [mm/s]", report.b.design),
            palette::SPEED,
            &vb,
        ),
        (
            "difference",
            "B − A [mm/s]".to_string(),
            palette::DP,
            &difference,
        ),
    ] {
        let path = format!("{root}/review/speed/{name}");
        style(rec, &path, &label, rgb, 2.0)?;
        series(rec, &path, "opening_permille", &x, ys)?;
    }
    Ok(())
}

/// The review tab of the blueprint: the speed gains beside the comparison's text.
pub(super) fn review_tab(root: &str) -> rerun::blueprint::ContainerLike {
    Horizontal::new([
        TimeSeriesView::new(
            "Speed gain of A and B and B − A [mm/s] (timeline opening_permille, ‰ of x_max)",
        )
        .with_origin(format!("{root}/review/speed"))
        .into(),
        TextDocumentView::new("Design review (B − A)")
            .with_origin(format!("{root}/review/document"))
            .into(),
    ])
    .with_name("Review")
    .into()
}
