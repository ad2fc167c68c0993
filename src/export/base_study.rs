//! `valve-designer sweep-base` (SPEC §18.1): the base study as text, JSON with fixed keys
//! or CSV (one row per base).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use super::Directions;
use crate::analysis::SpeedReference;
use crate::analysis::base_study::{BaseRow, BaseStudy, Pick, SMALL_OPENINGS_PCT};

/// The reference the study compared against.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceReport {
    /// Its name.
    pub name: String,
    /// Where it comes from: `model_stand_in`, `design` or `measured`.
    pub kind: &'static str,
    /// Said in words ("model stand-in (not measured)" for the stand-in).
    pub label: &'static str,
}

/// The speed gain at one small opening.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SmallOpeningReport {
    /// Opening (% of x_max).
    pub opening_pct: f64,
    /// |v| each direction (mm/s).
    pub speed_mm_s: Directions,
    /// Speed-gain slope d|v|/d|X| each direction ((mm/s)/%).
    pub slope_mm_s_per_pct: Directions,
}

/// One base.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BaseReport {
    /// Small base a (mm).
    pub small_base_mm: f64,
    /// Large base b (mm), S_max kept.
    pub large_base_mm: f64,
    /// Worst |Δv| against the reference (mm/s).
    pub worst_dv_mm_s: f64,
    /// Its opening (%).
    pub worst_dv_opening_pct: f64,
    /// At 5, 10 and 20 % opening.
    pub small_openings: Vec<SmallOpeningReport>,
    /// Largest deviation of v(X) from its least-squares line, worse direction (% of full
    /// speed).
    pub linearity_pct: f64,
    /// No-load speeds at full opening (mm/s).
    pub full_speed_mm_s: Directions,
    /// Smallest gain margin to the templates (dB), `null` when not computed.
    pub gain_margin_db: Option<f64>,
    /// Its frequency (Hz).
    pub gain_margin_at_hz: Option<f64>,
    /// Smallest phase margin to the templates (deg).
    pub phase_margin_deg: Option<f64>,
    /// Its frequency (Hz).
    pub phase_margin_at_hz: Option<f64>,
    /// Every checked Bode point inside the templates.
    pub inside_templates: Option<bool>,
    /// Small-amplitude response (%), the reading in force.
    pub small_amplitude_pct: Option<f64>,
    /// Each sheet item's verdict (`PASS`, `FAIL`, `not computed`, …).
    pub verdicts: BTreeMap<&'static str, &'static str>,
    /// Items that pass.
    pub items_pass: usize,
    /// Items that fail.
    pub items_fail: usize,
}

impl BaseReport {
    fn new(r: &BaseRow, small_amplitude_fundamental: bool) -> Self {
        let check = r.closed_loop.as_ref().map(|c| &c.check);
        let gain = check.and_then(|c| c.worst_gain_margin);
        let phase = check.and_then(|c| c.worst_phase_margin);
        let (items_pass, items_fail) = r.pass_fail();
        Self {
            small_base_mm: r.small_base_mm,
            large_base_mm: r.large_base_mm,
            worst_dv_mm_s: r.worst_dv_mm_s,
            worst_dv_opening_pct: r.worst_dv_opening_pct,
            small_openings: r
                .small_openings
                .iter()
                .map(|s| SmallOpeningReport {
                    opening_pct: s.opening_pct,
                    speed_mm_s: Directions {
                        extension: s.extension_mm_s,
                        retraction: s.retraction_mm_s,
                    },
                    slope_mm_s_per_pct: Directions {
                        extension: s.extension_slope_mm_s_per_pct,
                        retraction: s.retraction_slope_mm_s_per_pct,
                    },
                })
                .collect(),
            linearity_pct: r.linearity_pct,
            full_speed_mm_s: Directions {
                extension: r.full_speed_mm_s[0],
                retraction: r.full_speed_mm_s[1],
            },
            gain_margin_db: gain.map(|g| g.0),
            gain_margin_at_hz: gain.map(|g| g.1),
            phase_margin_deg: phase.map(|p| p.0),
            phase_margin_at_hz: phase.map(|p| p.1),
            inside_templates: r.inside_templates(),
            small_amplitude_pct: r.closed_loop.as_ref().map(|c| {
                if small_amplitude_fundamental {
                    c.small_amplitude_fundamental_pct
                } else {
                    c.small_amplitude_pct
                }
            }),
            verdicts: r.verdicts.iter().map(|(id, v)| (*id, v.badge())).collect(),
            items_pass,
            items_fail,
        }
    }
}

/// A rule's pick.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PickReport {
    /// The small base picked (mm), `null` when none satisfies the rule.
    pub small_base_mm: Option<f64>,
    /// Why, with the figures.
    pub why: String,
}

/// The whole study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BaseStudyReport {
    /// The design swept.
    pub design: String,
    /// Its full-open area, kept by every base (mm²).
    pub full_open_area_mm2: f64,
    /// The reference of the mixability figures.
    pub reference: ReferenceReport,
    /// The closed-loop model of the Bode columns.
    pub bode_model: &'static str,
    /// The rule asked for: `mixability` or `control`.
    pub rule: &'static str,
    /// The mixability limit in force (mm/s).
    pub dv_limit_mm_s: f64,
    /// The control rule's margin (mm/s).
    pub margin_mm_s: f64,
    /// The rule's pick (mm), `null` when none.
    pub picked: Option<f64>,
    /// Why, one sentence with the figures.
    pub why: String,
    /// Both rules' picks.
    pub picks: BTreeMap<&'static str, PickReport>,
    /// Every base, increasing a.
    pub bases: Vec<BaseReport>,
    /// Bases that make no geometry: a and why.
    pub skipped: Vec<(f64, String)>,
}

/// What the report needs beside the study.
pub struct BaseStudyContext<'a> {
    /// The design swept.
    pub design: &'a crate::design::Design,
    /// The reference.
    pub reference: &'a SpeedReference,
    /// The closed-loop model's key (`quasi_static`, `dynamic`).
    pub bode_model: &'static str,
    /// Whether the small amplitude is read as the ratio of the fundamentals.
    pub small_amplitude_fundamental: bool,
}

impl BaseStudyReport {
    /// The report of `study`.
    #[must_use]
    pub fn new(study: &BaseStudy, cx: &BaseStudyContext<'_>) -> Self {
        let pick = |p: &Pick| PickReport {
            small_base_mm: p.row.map(|k| study.rows[k].small_base_mm),
            why: p.why.clone(),
        };
        let picked = pick(study.picked());
        Self {
            design: cx.design.name.clone(),
            full_open_area_mm2: cx.design.full_open_area_mm2(),
            reference: ReferenceReport {
                name: cx.reference.name.clone(),
                kind: cx.reference.kind.key(),
                label: cx.reference.kind.label(),
            },
            bode_model: cx.bode_model,
            rule: study.rule.key(),
            dv_limit_mm_s: study.dv_limit_mm_s,
            margin_mm_s: study.dv_margin_mm_s,
            picked: picked.small_base_mm,
            why: picked.why,
            picks: BTreeMap::from([
                ("mixability", pick(&study.mixability)),
                ("control", pick(&study.control)),
            ]),
            bases: study
                .rows
                .iter()
                .map(|r| BaseReport::new(r, cx.small_amplitude_fundamental))
                .collect(),
            skipped: study
                .skipped
                .iter()
                .map(|(a, e)| (*a, e.to_string()))
                .collect(),
        }
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a BaseStudyReport always serialises")
    }

    /// A table for a terminal, with both picks and their reasons.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "Base study of {} at S_max = {:.3} mm² against {} — {}; Bode: {}\n\n",
            self.design,
            self.full_open_area_mm2,
            self.reference.name,
            self.reference.label,
            self.bode_model
        );
        let _ = writeln!(
            s,
            "  {:>7} {:>7} {:>9} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6}",
            "a mm",
            "b mm",
            "|Δv|mm/s",
            "at %",
            "v5 mm/s",
            "v10mm/s",
            "v20mm/s",
            "lin %",
            "GM dB",
            "PM deg",
            "small %",
            "tmpl",
            "pass"
        );
        for b in &self.bases {
            let v = |k: usize| {
                let o = &b.small_openings[k];
                o.speed_mm_s.extension.min(o.speed_mm_s.retraction)
            };
            let opt = |x: Option<f64>| x.map_or("—".to_string(), |x| format!("{x:.2}"));
            let _ = writeln!(
                s,
                "  {:>7.3} {:>7.3} {:>9.2} {:>7.1} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8} {:>8} {:>8} {:>6} {:>6}",
                b.small_base_mm,
                b.large_base_mm,
                b.worst_dv_mm_s,
                b.worst_dv_opening_pct,
                v(0),
                v(1),
                v(2),
                b.linearity_pct,
                opt(b.gain_margin_db),
                opt(b.phase_margin_deg),
                opt(b.small_amplitude_pct),
                match b.inside_templates {
                    Some(true) => "in",
                    Some(false) => "OUT",
                    None => "—",
                },
                format!("{}/{}", b.items_pass, b.items_pass + b.items_fail),
            );
        }
        for (a, why) in &self.skipped {
            let _ = writeln!(s, "  a = {a:.3} mm skipped: {why}");
        }
        let _ = writeln!(
            s,
            "\n  speeds v5/v10/v20: the slower direction at {SMALL_OPENINGS_PCT:?} % opening"
        );
        for (rule, p) in &self.picks {
            let mark = if *rule == self.rule { "→" } else { " " };
            let _ = writeln!(s, "{mark} {rule} rule: {}", p.why);
        }
        s
    }

    /// One CSV row per base, every column.
    ///
    /// # Errors
    /// The CSV writer's error (never for an in-memory buffer).
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec![
            "small_base_mm".to_string(),
            "large_base_mm".into(),
            "worst_dv_mm_s".into(),
            "worst_dv_opening_pct".into(),
        ];
        for p in SMALL_OPENINGS_PCT {
            for c in [
                "speed_ext_mm_s",
                "speed_ret_mm_s",
                "slope_ext_mm_s_per_pct",
                "slope_ret_mm_s_per_pct",
            ] {
                header.push(format!("{c}_at_{p:.0}pct"));
            }
        }
        header.extend(
            [
                "linearity_pct",
                "full_speed_ext_mm_s",
                "full_speed_ret_mm_s",
                "gain_margin_db",
                "gain_margin_at_hz",
                "phase_margin_deg",
                "phase_margin_at_hz",
                "inside_templates",
                "small_amplitude_pct",
                "items_pass",
                "items_fail",
                "picked_by",
            ]
            .map(String::from),
        );
        w.write_record(&header)?;
        let opt = |x: Option<f64>| x.map_or(String::new(), |x| x.to_string());
        for b in &self.bases {
            let picked_by: Vec<&str> = self
                .picks
                .iter()
                .filter(|(_, p)| p.small_base_mm == Some(b.small_base_mm))
                .map(|(rule, _)| *rule)
                .collect();
            let mut row = vec![
                b.small_base_mm.to_string(),
                b.large_base_mm.to_string(),
                b.worst_dv_mm_s.to_string(),
                b.worst_dv_opening_pct.to_string(),
            ];
            for o in &b.small_openings {
                row.extend([
                    o.speed_mm_s.extension.to_string(),
                    o.speed_mm_s.retraction.to_string(),
                    o.slope_mm_s_per_pct.extension.to_string(),
                    o.slope_mm_s_per_pct.retraction.to_string(),
                ]);
            }
            row.extend([
                b.linearity_pct.to_string(),
                b.full_speed_mm_s.extension.to_string(),
                b.full_speed_mm_s.retraction.to_string(),
                opt(b.gain_margin_db),
                opt(b.gain_margin_at_hz),
                opt(b.phase_margin_deg),
                opt(b.phase_margin_at_hz),
                b.inside_templates.map_or(String::new(), |v| v.to_string()),
                opt(b.small_amplitude_pct),
                b.items_pass.to_string(),
                b.items_fail.to_string(),
                picked_by.join("+"),
            ]);
            w.write_record(&row)?;
        }
        let bytes = w.into_inner().map_err(csv::IntoInnerError::into_error)?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }
}
