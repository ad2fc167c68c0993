//! The `modes` part of a design export (SPEC §13): the speed gain of every redundancy
//! mode, the fight force against δ, and a summary document.

use rerun::RecordingStream;
use rerun::RecordingStreamResult;
use rerun::blueprint::{Horizontal, TextDocumentView, TimeSeriesView, Vertical};

use super::series::{round_i64, series, style};
use crate::analysis::redundancy::Redundancy;
use crate::design::Design;
use crate::palette;
use crate::units::{m_s_to_mm_s, m_to_um};

/// The redundancy modes under `root/modes/…`: every mode's speed gain on `opening_um`
/// (the seized one against the main-spool position), the fight force against δ on
/// `desync_um`, and a summary document.
///
/// # Errors
/// Rerun errors.
pub fn log_modes(
    rec: &RecordingStream,
    root: &str,
    design: &Design,
    r: &Redundancy,
) -> RecordingStreamResult<()> {
    let um = |xs: &[f64]| -> Vec<i64> { xs.iter().map(|x| round_i64(m_to_um(*x))).collect() };
    let mm_s = |vs: &[f64]| -> Vec<f64> { vs.iter().map(|v| m_s_to_mm_s(*v)).collect() };
    let x = um(&r.opening_m);
    for (name, label, rgb, width, xs, ys) in [
        (
            "single_body",
            "one body (nominal) [mm/s]",
            palette::PINS[0],
            1.0,
            &x,
            mm_s(&r.single_speed_m_s),
        ),
        (
            "tandem",
            "tandem, both bodies [mm/s]",
            palette::SPEED,
            2.0,
            &x,
            mm_s(&r.tandem_speed_m_s),
        ),
        (
            "body1_lost",
            "body 1 lost [mm/s]",
            palette::P1,
            1.5,
            &um(&r.lost[0].curves.opening_m),
            mm_s(&r.lost[0].curves.speed_m_s),
        ),
        (
            "body2_lost",
            "body 2 lost [mm/s]",
            palette::P2,
            1.5,
            &um(&r.lost[1].curves.opening_m),
            mm_s(&r.lost[1].curves.speed_m_s),
        ),
        (
            "seized",
            "main spool seized [mm/s] (vs main spool)",
            palette::DP,
            1.5,
            &um(&r.seized.main_spool_m),
            mm_s(&r.seized.curves.speed_m_s),
        ),
    ] {
        let path = format!("{root}/modes/speed_gain/{name}");
        style(rec, &path, label, rgb, width)?;
        series(rec, &path, "opening_um", xs, &ys)?;
    }
    let path = format!("{root}/modes/fight_force");
    style(
        rec,
        &path,
        "fight force (F1 − F2)/2 [N]",
        palette::FLOW,
        2.0,
    )?;
    let (d, f): (Vec<i64>, Vec<f64>) = r
        .fight_curve
        .iter()
        .map(|&(d, f)| (round_i64(m_to_um(d)), f))
        .unzip();
    series(rec, &path, "desync_um", &d, &f)?;
    let t = crate::export::redundancy::TandemReport::new(design, "", r);
    let g = crate::export::redundancy::DegradedReport::new(&design.name, r);
    rec.log_static(
        format!("{root}/modes/summary").as_str(),
        &rerun::TextDocument::from_markdown(format!(
            "# Redundancy modes\n\n```text\n{}\n{}```\n",
            t.to_text(),
            g.to_text()
        )),
    )
}

/// The blueprint tab of the modes.
pub(super) fn modes_tab(root: &str) -> rerun::blueprint::ContainerLike {
    Horizontal::new([
        Vertical::new([
            TimeSeriesView::new("Speed gain by mode [mm/s] (timeline opening_um)")
                .with_origin(format!("{root}/modes/speed_gain"))
                .into(),
            TimeSeriesView::new("Fight force vs δ [N] (timeline desync_um)")
                .with_origin(format!("{root}/modes/fight_force"))
                .into(),
        ])
        .into(),
        TextDocumentView::new("Redundancy summary")
            .with_origin(format!("{root}/modes/summary"))
            .into(),
    ])
    .with_name("Modes (SPEC §13)")
    .into()
}
