//! Scalars on sequence timelines: a series' style, one series logged in one call, and
//! the timelines' integer values (`opening_um`, `freq_mhz`).

use rerun::{RecordingStream, RecordingStreamResult};

use crate::analysis::CurveSet;
use crate::palette::Rgb;
use crate::units::m_to_um;

pub(super) fn style(
    rec: &RecordingStream,
    path: &str,
    name: &str,
    rgb: Rgb,
    width: f32,
) -> RecordingStreamResult<()> {
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names([name])
            .with_colors([rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2])])
            .with_widths([width]),
    )
}

/// Logs `ys` against integer `xs` on a sequence timeline in one call; repeated x (a grid
/// finer than the timeline unit) keep their first value.
pub(super) fn series(
    rec: &RecordingStream,
    path: &str,
    timeline: &'static str,
    xs: &[i64],
    ys: &[f64],
) -> RecordingStreamResult<()> {
    let mut tx = Vec::with_capacity(xs.len());
    let mut ty = Vec::with_capacity(ys.len());
    for (&x, &y) in xs.iter().zip(ys) {
        if tx.last() != Some(&x) && y.is_finite() {
            tx.push(x);
            ty.push(y);
        }
    }
    rec.send_columns(
        path,
        [rerun::TimeColumn::new_sequence(timeline, tx)],
        rerun::Scalars::new(ty).columns_of_unit_batches()?,
    )
}

#[allow(clippy::cast_possible_truncation)]
pub(super) fn round_i64(v: f64) -> i64 {
    v.round() as i64
}

/// Opening timeline values (µm) of a curve set.
#[must_use]
pub fn opening_um(curves: &CurveSet) -> Vec<i64> {
    curves
        .opening_m
        .iter()
        .map(|x| round_i64(m_to_um(*x)))
        .collect()
}

/// Frequency timeline value (mHz).
#[must_use]
pub fn freq_mhz(freq_hz: f64) -> i64 {
    round_i64(freq_hz * 1e3)
}
