//! The items whose reading is the user's (SPEC §18): the dead stroke, the reversibility
//! loads (all bodies and one circuit lost) and the small-amplitude response. Each is
//! built in the reading in force, with its other readings beside it and the figure that
//! decides it.

use super::item::{SpecItem, Verdict, as_other, item, pending, trimmed};
pub use super::limits::REVERSIBILITY_RESOLUTION_DAN;
use super::limits::SpecLimits;
use super::readings::{
    DeadStrokeReading, Reading as _, ReversibilityLoads, ReversibilityReading,
    SmallAmplitudeReading,
};
use crate::analysis::dynamics::closed_loop::{ClosedLoopResult, SMALL_AMPLITUDE_PP_M};
use crate::analysis::statics::dead_stroke::DeadStrokeSides;
use crate::analysis::statics::figures::Figures;
use crate::units::{format_sig, m_to_mm, n_to_dan};

/// The small-amplitude bound of a lost motion (SPEC §18): a slow sine of `pp_m` peak to
/// peak through a total lost motion `L` at the lever moves the rod at most `pp − L`, so
/// `100·(pp − L)/pp` % (0 when the lost motion swallows the input).
#[must_use]
pub fn lost_motion_bound_pct(total_lost_motion_m: f64, pp_m: f64) -> f64 {
    (100.0 * (pp_m - total_lost_motion_m) / pp_m).max(0.0)
}

/// The common overlap of the four edges (of both bodies) at which the lost-motion bound
/// reaches `min_pct` (µm): `L = 2·G·u + G·|δ| + b_L ≤ (1 − min/100)·pp` (E21: in the
/// tandem body 2's laps shifted by δ add `G·|δ|`), `fixed_m` being `G·|δ| + b_L`; `None`
/// when the fixed part alone is too much.
#[must_use]
pub fn overlap_for_bound_um(
    min_pct: f64,
    pp_m: f64,
    lever_ratio: f64,
    fixed_m: f64,
) -> Option<f64> {
    let lost_max_m = (1.0 - min_pct / 100.0) * pp_m;
    let overlaps_m = lost_max_m - fixed_m;
    (overlaps_m >= 0.0).then(|| 1e6 * overlaps_m / (2.0 * lever_ratio))
}

/// The load of side `k` (0 extension, 1 retraction) in `reading` (N).
fn h_or_read(loads: &ReversibilityLoads, reading: ReversibilityReading, k: usize) -> f64 {
    let (ext, ret) = loads.read(reading);
    if k == 0 { ext } else { ret }
}

impl SpecLimits {
    /// The dead stroke in `reading`.
    fn dead_stroke_as(&self, f: &Figures, reading: DeadStrokeReading) -> SpecItem {
        let sides = f.dead_stroke_sides;
        let backlash_mm = m_to_mm(sides.backlash_m);
        let limit = self.dead_stroke_limit_mm(reading);
        let text = "dead stroke at the lever";
        let with_backlash = |s: String| {
            if backlash_mm > 0.0 {
                format!("{s} + backlash {}", format_sig(backlash_mm, 3))
            } else {
                s
            }
        };
        match reading {
            DeadStrokeReading::Overlap => {
                let [ext, ret] = sides.sides_m().map(m_to_mm);
                let larger = ext.max(ret);
                let mut it = item(
                    "dead_stroke",
                    text,
                    larger,
                    "mm",
                    format!(
                        "≤ {limit} mm per side (≤ {} mm in all)",
                        self.dead_stroke_max_mm
                    ),
                    larger <= limit,
                );
                it.value_text = format!(
                    "{} mm per side (extension {}, retraction {}; total {} mm{})",
                    format_sig(larger, 3),
                    format_sig(ext, 3),
                    format_sig(ret, 3),
                    format_sig(ext + ret, 3),
                    if sides.bodies > 1 {
                        ", both bodies"
                    } else {
                        ""
                    }
                );
                it.sides = Some([ext, ret]);
                let side = if ext >= ret {
                    "extension"
                } else {
                    "retraction"
                };
                it.reason = format!(
                    "the {side} side's lapped travel {} mm {} {limit} mm per side",
                    format_sig(larger, 3),
                    if it.verdict == Verdict::Pass {
                        "≤"
                    } else {
                        ">"
                    },
                );
                it
            }
            DeadStrokeReading::FlowThreshold | DeadStrokeReading::SpeedThreshold => {
                // A band at the lever, plus the lever backlash, against the whole limit.
                let (band_m, threshold) = if reading == DeadStrokeReading::FlowThreshold {
                    (
                        f.dead_stroke_lever_m,
                        format!("band at {} % of max |Q_L|", self.dead_stroke_threshold_pct),
                    )
                } else {
                    (
                        f.speed_dead_stroke_lever_m,
                        format!(
                            "|v| < {} mm/s at the design load",
                            self.dead_stroke_speed_mm_s
                        ),
                    )
                };
                let band = m_to_mm(band_m + sides.backlash_m);
                let mut it = item(
                    "dead_stroke",
                    text,
                    band,
                    "mm",
                    format!("≤ {limit} mm ({threshold})"),
                    band <= limit,
                );
                it.value_text = if reading == DeadStrokeReading::FlowThreshold {
                    let overlap_part = m_to_mm(f.dead_stroke_overlap_lever_m);
                    format!(
                        "{} mm ({})",
                        format_sig(band, 4),
                        with_backlash(format!(
                            "overlaps {} + threshold {}",
                            format_sig(overlap_part, 3),
                            format_sig(m_to_mm(f.dead_stroke_lever_m) - overlap_part, 3)
                        ))
                    )
                } else {
                    with_backlash(format!("{} mm", format_sig(band, 4)))
                };
                it
            }
        }
    }

    /// The dead stroke item in the reading in force, the others beside it.
    pub(super) fn dead_stroke_item(&self, f: &Figures) -> SpecItem {
        let mut it = self.dead_stroke_as(f, self.dead_stroke_reading);
        it.reading = self.dead_stroke_reading.label().to_string();
        it.reading_key = self.dead_stroke_reading.key();
        it.other_readings = DeadStrokeReading::ALL
            .iter()
            .filter(|r| **r != self.dead_stroke_reading)
            .map(|r| as_other(r.key(), r.label(), &self.dead_stroke_as(f, *r)))
            .collect();
        it
    }

    /// The two reversibility items of `loads` (N) in the reading in force, each with the
    /// other readings: the sheet's (`one_body` false, all bodies) or one circuit lost.
    pub(super) fn reversibility_items(
        &self,
        loads: &ReversibilityLoads,
        one_body: bool,
    ) -> [SpecItem; 2] {
        let n = self.bodies;
        let (ids, texts, mins) = if one_body {
            (
                [
                    "one_body_reversibility_extension",
                    "one_body_reversibility_retraction",
                ],
                [
                    "reversibility, extension (one circuit lost)".to_string(),
                    "reversibility, retraction (one circuit lost)".to_string(),
                ],
                [
                    self.one_body_reversibility_extension_min_dan,
                    self.one_body_reversibility_retraction_min_dan,
                ],
            )
        } else {
            (
                ["reversibility_extension", "reversibility_retraction"],
                [
                    format!("reversibility load, extension ({n} bodies)"),
                    format!("reversibility load, retraction ({n} bodies)"),
                ],
                [
                    self.reversibility_extension_min_dan,
                    self.reversibility_retraction_min_dan,
                ],
            )
        };
        let build = |k: usize, reading: ReversibilityReading| {
            let dan = n_to_dan(h_or_read(loads, reading, k));
            let requirement = if one_body {
                format!(
                    "≥ {} daN (the study's per-body half, not a requirement of its own)",
                    mins[k]
                )
            } else {
                format!("≥ {} daN", mins[k])
            };
            let mut it = item(
                ids[k],
                &texts[k],
                dan,
                "daN",
                requirement,
                dan + REVERSIBILITY_RESOLUTION_DAN >= mins[k],
            );
            it.value_text = format!("{} daN", format_sig(dan, 4));
            it
        };
        [0, 1].map(|k| {
            let reading = self.reversibility_reading;
            let mut it = build(k, reading);
            let dan = n_to_dan(h_or_read(loads, reading, k));
            let (h, seal) = if k == 0 {
                (loads.hydraulic_n.0, loads.seals_n)
            } else {
                (loads.hydraulic_n.1, (loads.seals_n.1, loads.seals_n.0))
            };
            let figure = match reading {
                ReversibilityReading::Hydraulic => format!(
                    "the blocked hydraulic force at full opening, {} daN",
                    format_sig(n_to_dan(h), 4)
                ),
                ReversibilityReading::LessSeals => format!(
                    "{} daN hydraulic − {} daN seal",
                    format_sig(n_to_dan(h), 4),
                    format_sig(n_to_dan(seal.0), 3)
                ),
                ReversibilityReading::BackDriving => format!(
                    "{} daN hydraulic + {} daN opposite seal",
                    format_sig(n_to_dan(h), 4),
                    format_sig(n_to_dan(seal.1), 3)
                ),
            };
            let min = mins[k];
            it.reason = if it.verdict != Verdict::Pass {
                format!("{figure} < {min} daN")
            } else if dan >= min {
                format!("{figure} ≥ {min} daN")
            } else {
                format!("{figure} meets {min} daN at the sheet's 0.1 daN resolution")
            };
            it.reading = reading.label().to_string();
            it.reading_key = reading.key();
            it.other_readings = ReversibilityReading::ALL
                .iter()
                .filter(|r| **r != reading)
                .map(|r| as_other(r.key(), r.label(), &build(k, *r)))
                .collect();
            it
        })
    }

    /// The small-amplitude response in the reading in force, the other beside it, and
    /// the lost-motion bound of §18 as the figure that decides it.
    pub(super) fn small_amplitude_item(
        &self,
        sides: &DeadStrokeSides,
        lever_ratio: f64,
        closed_loop: Option<&ClosedLoopResult>,
    ) -> SpecItem {
        let requirement = format!(
            "{}…{} %",
            self.small_amplitude_min_pct, self.small_amplitude_max_pct
        );
        let text = "small-amplitude response (0.35 mm p-p)";
        let band = self.small_amplitude_min_pct..=self.small_amplitude_max_pct;
        let pp_m = closed_loop.map_or(SMALL_AMPLITUDE_PP_M, |c| c.small_amplitude_pp_m);
        let build = |reading: SmallAmplitudeReading| match closed_loop {
            Some(cl) => {
                let pct = match reading {
                    SmallAmplitudeReading::PeakToPeak => cl.small_amplitude_pct,
                    SmallAmplitudeReading::Fundamental => cl.small_amplitude_fundamental_pct,
                };
                item(
                    "small_amplitude",
                    text,
                    pct,
                    "%",
                    requirement.clone(),
                    band.contains(&pct),
                )
            }
            None => pending("small_amplitude", text, "%", requirement.clone()),
        };
        let reading = self.small_amplitude_reading;
        let mut it = build(reading);
        it.reading = reading.label().to_string();
        it.reading_key = reading.key();
        it.other_readings = SmallAmplitudeReading::ALL
            .iter()
            .filter(|r| **r != reading)
            .map(|r| as_other(r.key(), r.label(), &build(*r)))
            .collect();
        let lost_mm = m_to_mm(sides.total_m());
        let bound = lost_motion_bound_pct(sides.total_m(), pp_m);
        let needed = overlap_for_bound_um(
            self.small_amplitude_min_pct,
            pp_m,
            lever_ratio,
            sides.backlash_m + lever_ratio * sides.desync_m.abs(),
        );
        let need_text = match needed {
            Some(u) => format!(
                "{} % needs L ≤ {} mm (overlaps ≤ {} µm at G = {})",
                self.small_amplitude_min_pct,
                trimmed((1.0 - self.small_amplitude_min_pct / 100.0) * m_to_mm(pp_m)),
                format_sig(u, 3),
                trimmed(lever_ratio)
            ),
            None => format!(
                "{} % is out of reach: the lever backlash and the bodies' desynchronisation alone exceed the lost motion it allows",
                self.small_amplitude_min_pct
            ),
        };
        // The bound is a valve sealed while lapped; the clearance's leakage can move the
        // rod inside the laps when the sine is slow enough (docs/model.md §18.2).
        let cause = match it.value {
            Some(v) if v > bound => {
                "the response exceeds it: the clearance's leakage moves the rod inside the laps; "
            }
            Some(v) if v < self.small_amplitude_min_pct && bound < self.small_amplitude_min_pct => {
                "the item fails by geometry, not by dynamics; "
            }
            None if bound < self.small_amplitude_min_pct => "the bound is under the band; ",
            _ => "",
        };
        it.reason = format!(
            "lost-motion bound (pp − L)/pp = {} % with L = {} mm (E21, both sides; a valve sealed while lapped): {cause}{need_text}",
            format_sig(bound, 3),
            format_sig(lost_mm, 3),
        );
        it
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_selected_design_is_bounded_at_sixty_five_point_seven_percent() {
        let b = lost_motion_bound_pct(0.12e-3, 0.35e-3);
        assert!((b - 65.714_285_714).abs() < 1e-6, "{b}");
        let u = overlap_for_bound_um(80.0, 0.35e-3, 3.0, 0.0).unwrap();
        assert!((u - 70.0 / 6.0).abs() < 1e-9, "{u}");
        assert!(overlap_for_bound_um(80.0, 0.35e-3, 3.0, 0.08e-3).is_none());
        assert_eq!(lost_motion_bound_pct(0.5e-3, 0.35e-3), 0.0);
    }

    #[test]
    fn the_overlap_for_the_bound_takes_the_tandems_delta_and_the_backlash() {
        use crate::analysis::statics::dead_stroke::{BodyLaps, dead_stroke_sides};
        // δ = 5 µm, backlash 10 µm, G = 3: the overlap quoted, given to both bodies,
        // makes E21's total exactly the 0.07 mm that 80 % allows.
        let (g, delta, backlash) = (3.0, 5e-6, 10e-6);
        let u = overlap_for_bound_um(80.0, 0.35e-3, g, backlash + g * delta).unwrap() * 1e-6;
        let sides = dead_stroke_sides(
            &[
                BodyLaps {
                    overlap_m: [u; 4],
                    desync_m: 0.0,
                },
                BodyLaps {
                    overlap_m: [u; 4],
                    desync_m: delta,
                },
            ],
            g,
            backlash,
        );
        assert!((sides.total_m() - 0.07e-3).abs() < 1e-15, "{sides:?}");
        assert!((sides.desync_m - delta).abs() < 1e-18);
    }
}
