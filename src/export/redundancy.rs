//! The redundancy reports (SPEC §13) in engineering units: `valve-designer tandem`,
//! `valve-designer degraded`, and the summary that `report` carries. Fixed JSON keys;
//! text for people.

use std::fmt::Write as _;

use serde::Serialize;

use super::Directions;
use crate::analysis::redundancy::{LostCircuit, Redundancy, SeizedSpool};
use crate::design::Design;
use crate::units::{m_s_to_mm_s, m_to_mm, m_to_um, m3_s_to_l_min, n_to_dan};

/// One circuit lost: no-load speeds and reversibility loads of the body driving alone.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LostReport {
    /// No-load speeds at full opening (mm/s, both ≥ 0).
    pub no_load_speed_mm_s: Directions,
    /// Reversibility loads, back-driving reading: the driving body's force plus the
    /// opposite seals of both bodies (daN; the sheet's items follow
    /// `reversibility_reading`, SPEC §18).
    pub reversibility_load_dan: Directions,
}

impl LostReport {
    fn new(l: &LostCircuit) -> Self {
        Self {
            no_load_speed_mm_s: Directions {
                extension: m_s_to_mm_s(l.no_load_speed_m_s.0),
                retraction: m_s_to_mm_s(l.no_load_speed_m_s.1),
            },
            reversibility_load_dan: Directions {
                extension: n_to_dan(l.reversibility_load_n.0),
                retraction: n_to_dan(l.reversibility_load_n.1),
            },
        }
    }

    /// The worse of the two lost circuits, direction by direction.
    fn worst(a: Self, b: Self) -> Self {
        let min = |x: Directions, y: Directions| Directions {
            extension: x.extension.min(y.extension),
            retraction: x.retraction.min(y.retraction),
        };
        Self {
            no_load_speed_mm_s: min(a.no_load_speed_mm_s, b.no_load_speed_mm_s),
            reversibility_load_dan: min(a.reversibility_load_dan, b.reversibility_load_dan),
        }
    }
}

/// The output of `valve-designer tandem`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TandemReport {
    /// Design name (body 1).
    pub design: String,
    /// Body 2: "same as body 1", or what overrides it.
    pub body2: String,
    /// Desynchronisation at the spool δ (µm).
    pub desync_um: f64,
    /// Desynchronisation at the lever (µm); `null` when a body has no zero-force opening.
    pub desync_lever_um: Option<f64>,
    /// Fight force at the design's δ, rod at rest, no load (N).
    pub fight_force_n: Option<f64>,
    /// Body 1's opening at that rest point (mm).
    pub fight_opening_mm: Option<f64>,
    /// Fight force against δ over ±100 µm: `[[desync_um, force_n], …]`.
    pub fight_force_curve: Vec<[f64; 2]>,
    /// Tandem no-load speeds (mm/s, both ≥ 0).
    pub no_load_speed_mm_s: Directions,
    /// The worse of the two lost circuits.
    pub one_body_lost: LostReport,
    /// Body 1 lost, body 2 driving.
    pub body1_lost: LostReport,
    /// Body 2 lost, body 1 driving.
    pub body2_lost: LostReport,
    /// Tandem speed gain: `[[opening_mm, speed_mm_s], …]` over ±x_max.
    pub speed_gain: Vec<[f64; 2]>,
}

impl TandemReport {
    /// From the redundancy analysis of `design`; `body2` describes body 2.
    #[must_use]
    pub fn new(design: &Design, body2: &str, r: &Redundancy) -> Self {
        let body1_lost = LostReport::new(&r.lost[0]);
        let body2_lost = LostReport::new(&r.lost[1]);
        Self {
            design: design.name.clone(),
            body2: body2.to_string(),
            desync_um: design.desync_um(),
            desync_lever_um: r.desync_lever_m.map(m_to_um),
            fight_force_n: r.fight.map(|f| f.fight_n),
            fight_opening_mm: r.fight.map(|f| m_to_mm(f.opening_m)),
            fight_force_curve: r
                .fight_curve
                .iter()
                .map(|&(d, f)| [m_to_um(d), f])
                .collect(),
            no_load_speed_mm_s: Directions {
                extension: m_s_to_mm_s(r.no_load_speed_m_s.0),
                retraction: m_s_to_mm_s(r.no_load_speed_m_s.1),
            },
            one_body_lost: LostReport::worst(body1_lost, body2_lost),
            body1_lost,
            body2_lost,
            speed_gain: r
                .opening_m
                .iter()
                .zip(&r.tandem_speed_m_s)
                .map(|(&x, &v)| [m_to_mm(x), m_s_to_mm_s(v)])
                .collect(),
        }
    }

    /// The first non-finite value, if any (the fight curve may hold `null`s where the
    /// bodies do not balance; those are written as such, not checked).
    #[must_use]
    pub fn non_finite_key(&self) -> Option<String> {
        let mut values = vec![
            ("desync_um".to_string(), self.desync_um),
            (
                "no_load_speed_mm_s.extension".into(),
                self.no_load_speed_mm_s.extension,
            ),
            (
                "no_load_speed_mm_s.retraction".into(),
                self.no_load_speed_mm_s.retraction,
            ),
        ];
        for (name, l) in [
            ("one_body_lost", self.one_body_lost),
            ("body1_lost", self.body1_lost),
            ("body2_lost", self.body2_lost),
        ] {
            values.push((
                format!("{name}.no_load_speed_mm_s.extension"),
                l.no_load_speed_mm_s.extension,
            ));
            values.push((
                format!("{name}.no_load_speed_mm_s.retraction"),
                l.no_load_speed_mm_s.retraction,
            ));
            values.push((
                format!("{name}.reversibility_load_dan.extension"),
                l.reversibility_load_dan.extension,
            ));
            values.push((
                format!("{name}.reversibility_load_dan.retraction"),
                l.reversibility_load_dan.retraction,
            ));
        }
        for (k, p) in self.speed_gain.iter().enumerate() {
            values.push((format!("speed_gain[{k}]"), p[0] + p[1]));
        }
        values
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| k)
    }

    /// Text for people.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "Tandem: {} (body 2: {})", self.design, self.body2);
        let _ = writeln!(s);
        let opt = |v: Option<f64>, digits: usize, unit: &str| {
            v.map_or_else(
                || "— (a body has no zero-force opening)".to_string(),
                |v| format!("{v:.digits$} {unit}"),
            )
        };
        let mut row = |label: &str, value: String| {
            let _ = writeln!(s, "  {label:<54} {value}");
        };
        row(
            "desynchronisation at the spool δ",
            format!("{:.1} µm", self.desync_um),
        );
        row(
            "desynchronisation at the lever",
            opt(self.desync_lever_um, 2, "µm"),
        );
        row(
            "fight force at δ (rod at rest, no load)",
            match (self.fight_force_n, self.fight_opening_mm) {
                (Some(f), Some(x)) => format!("{f:.1} N at X = {x:.4} mm"),
                _ => "— (the bodies do not balance within ±x_max)".to_string(),
            },
        );
        row(
            "tandem no-load speed, extension / retraction",
            format!(
                "{:.2} / {:.2} mm/s",
                self.no_load_speed_mm_s.extension, self.no_load_speed_mm_s.retraction
            ),
        );
        for (label, l) in [
            ("body 1 lost (body 2 drives)", self.body1_lost),
            ("body 2 lost (body 1 drives)", self.body2_lost),
        ] {
            row(
                &format!("{label}: no-load speed ext / ret"),
                format!(
                    "{:.2} / {:.2} mm/s",
                    l.no_load_speed_mm_s.extension, l.no_load_speed_mm_s.retraction
                ),
            );
            row(
                &format!("{label}: back-driving load ext / ret"),
                format!(
                    "{:.1} / {:.1} daN",
                    l.reversibility_load_dan.extension, l.reversibility_load_dan.retraction
                ),
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "  fight force vs δ:  δ (µm)   force (N)");
        for [d, f] in &self.fight_force_curve {
            let f = if f.is_finite() {
                format!("{f:10.2}")
            } else {
                "         —".to_string()
            };
            let _ = writeln!(s, "                   {d:7.1}  {f}");
        }
        s
    }

    /// Pretty JSON (non-finite fight forces as `null`).
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a TandemReport always serialises")
    }
}

/// Pilot force of the seized mode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PilotForce {
    /// At the spool, `preload + rate·|Y|` at full opening (N).
    pub spool: f64,
    /// At the lever, divided by the lever ratio (N).
    pub lever: f64,
}

/// The output of `valve-designer degraded`: the main spool seized in its back-up spool.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DegradedReport {
    /// Design name.
    pub design: String,
    /// The design has no `[backup]`: the SPEC §13 defaults were used.
    pub backup_assumed: bool,
    /// Where the main spool is seized, `X_s` (mm).
    pub seized_mm: f64,
    /// Case 3: lever centred (L/min).
    pub seized_case3_l_min: f64,
    /// Case 4: lever at the opposite extreme (L/min).
    pub seized_case4_l_min: f64,
    /// Their mean, the spec item (L/min).
    pub seized_mean_l_min: f64,
    /// The closed formula of SPEC §10 (L/min).
    pub seized_simplified_l_min: f64,
    /// Degraded speed gain: `[[main_spool_mm, speed_mm_s], …]` over ±x_max.
    pub speed_gain: Vec<[f64; 2]>,
    /// Main-spool intervals where the servo is stalled: `[[from_mm, to_mm], …]`.
    pub stalled_mm: Vec<[f64; 2]>,
    /// Degraded no-load speeds at the stroke ends, in the commanded direction (mm/s):
    /// extension `v(+x_max)`, retraction `−v(−x_max)`; negative means the servo runs
    /// the wrong way there.
    pub no_load_speed_mm_s: Directions,
    /// Pilot force at full opening.
    pub pilot_force_n: PilotForce,
    /// The speed changes sign over the stroke (the loop has a null).
    pub null_exists: bool,
}

/// Contiguous runs of `flags` as `[from, to]` in `x`.
fn runs(x: &[f64], flags: &[bool]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, &f) in flags.iter().enumerate() {
        match (f, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push([x[s], x[k - 1]]);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push([x[s], x[x.len() - 1]]);
    }
    out
}

impl DegradedReport {
    /// From the seized-spool analysis.
    #[must_use]
    pub fn new(design: &str, r: &Redundancy) -> Self {
        let s: &SeizedSpool = &r.seized;
        let c = &r.seized_consumption;
        let x_mm: Vec<f64> = s.main_spool_m.iter().map(|&x| m_to_mm(x)).collect();
        Self {
            design: design.to_string(),
            backup_assumed: r.backup_assumed,
            seized_mm: m_to_mm(s.seized_at_m),
            seized_case3_l_min: m3_s_to_l_min(c.case3_m3_s),
            seized_case4_l_min: m3_s_to_l_min(c.case4_m3_s),
            seized_mean_l_min: m3_s_to_l_min(c.mean_m3_s),
            seized_simplified_l_min: m3_s_to_l_min(c.simplified_m3_s),
            speed_gain: x_mm
                .iter()
                .zip(&s.curves.speed_m_s)
                .map(|(&x, &v)| [x, m_s_to_mm_s(v)])
                .collect(),
            stalled_mm: runs(&x_mm, &s.stalled),
            no_load_speed_mm_s: Directions {
                extension: m_s_to_mm_s(s.no_load_speed_m_s.0),
                // + 0.0: a stalled end reads 0, not −0.
                retraction: -m_s_to_mm_s(s.no_load_speed_m_s.1) + 0.0,
            },
            pilot_force_n: PilotForce {
                spool: s.pilot_force_spool_n,
                lever: s.pilot_force_lever_n,
            },
            null_exists: s.null_exists,
        }
    }

    /// The first non-finite value, if any.
    #[must_use]
    pub fn non_finite_key(&self) -> Option<String> {
        let mut values = vec![
            ("seized_case3_l_min".to_string(), self.seized_case3_l_min),
            ("seized_case4_l_min".into(), self.seized_case4_l_min),
            ("seized_mean_l_min".into(), self.seized_mean_l_min),
            (
                "seized_simplified_l_min".into(),
                self.seized_simplified_l_min,
            ),
            (
                "no_load_speed_mm_s.extension".into(),
                self.no_load_speed_mm_s.extension,
            ),
            (
                "no_load_speed_mm_s.retraction".into(),
                self.no_load_speed_mm_s.retraction,
            ),
            ("pilot_force_n.spool".into(), self.pilot_force_n.spool),
            ("pilot_force_n.lever".into(), self.pilot_force_n.lever),
        ];
        for (k, p) in self.speed_gain.iter().enumerate() {
            values.push((format!("speed_gain[{k}]"), p[0] + p[1]));
        }
        values
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| k)
    }

    /// Text for people.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Main spool seized at X_s = {:.3} mm: {}",
            self.seized_mm, self.design
        );
        if self.backup_assumed {
            let _ = writeln!(
                s,
                "  (the design has no [backup]: SPEC §13 defaults assumed — safety overlaps \
                 250 µm, clearance 8 µm, stroke 2·x_max, spring box 50 N + 10 N/mm)"
            );
        }
        let _ = writeln!(s);
        let mut row = |label: &str, value: String| {
            let _ = writeln!(s, "  {label:<48} {value}");
        };
        row(
            "seized consumption, case 3 (lever centred)",
            format!("{:.3} L/min", self.seized_case3_l_min),
        );
        row(
            "seized consumption, case 4 (lever opposite)",
            format!("{:.3} L/min", self.seized_case4_l_min),
        );
        row(
            "seized consumption, mean (the spec item)",
            format!("{:.3} L/min", self.seized_mean_l_min),
        );
        row(
            "closed formula (SPEC §10, simplified)",
            format!("{:.3} L/min", self.seized_simplified_l_min),
        );
        row(
            "degraded no-load speed, extension / retraction",
            format!(
                "{:.2} / {:.2} mm/s",
                self.no_load_speed_mm_s.extension, self.no_load_speed_mm_s.retraction
            ),
        );
        row(
            "pilot force at full opening, spool / lever",
            format!(
                "{:.1} / {:.1} N",
                self.pilot_force_n.spool, self.pilot_force_n.lever
            ),
        );
        row(
            "stalled over (main spool)",
            if self.stalled_mm.is_empty() {
                "nowhere".to_string()
            } else {
                self.stalled_mm
                    .iter()
                    .map(|[a, b]| format!("{a:.3}…{b:.3} mm"))
                    .collect::<Vec<_>>()
                    .join(", ")
            },
        );
        let _ = writeln!(s);
        if self.null_exists {
            let _ = writeln!(
                s,
                "  The degraded loop has a null: the speed changes sign over the stroke, the \
                 pilot keeps control in both directions."
            );
        } else {
            let stop = if self.stalled_mm.is_empty() {
                "nor be stopped"
            } else {
                "though it can be held in the stalled band"
            };
            let _ = writeln!(
                s,
                "  FINDING: the degraded loop has no null — the speed never changes sign over \
                 the stroke, so with this back-up stage the servo can only run one way, {stop}."
            );
        }
        s
    }

    /// Pretty JSON.
    ///
    /// # Panics
    /// Never: plain data.
    #[must_use]
    pub fn to_json(&self) -> String {
        #[allow(clippy::expect_used)]
        serde_json::to_string_pretty(self).expect("a DegradedReport always serialises")
    }
}

/// The redundancy part of `valve-designer report`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RedundancySummary {
    /// Desynchronisation at the spool δ (µm).
    pub desync_um: f64,
    /// Desynchronisation at the lever (µm).
    pub desync_lever_um: Option<f64>,
    /// Fight force at δ (N).
    pub fight_force_n: Option<f64>,
    /// Tandem no-load speeds (mm/s).
    pub tandem_no_load_speed_mm_s: Directions,
    /// The worse of the two lost circuits.
    pub one_body_lost: LostReport,
    /// Seized consumption, cases 3 and 4 and their mean (L/min).
    pub seized_case3_l_min: f64,
    /// Case 4 (L/min).
    pub seized_case4_l_min: f64,
    /// Mean (L/min).
    pub seized_mean_l_min: f64,
    /// The design has no `[backup]`: the seized modes use the SPEC defaults.
    pub backup_assumed: bool,
    /// The degraded loop has a null.
    pub degraded_null_exists: bool,
}

impl RedundancySummary {
    /// From the redundancy analysis of `design`.
    #[must_use]
    pub fn new(design: &Design, r: &Redundancy) -> Self {
        let t = TandemReport::new(design, "", r);
        let d = DegradedReport::new("", r);
        Self {
            desync_um: t.desync_um,
            desync_lever_um: t.desync_lever_um,
            fight_force_n: t.fight_force_n,
            tandem_no_load_speed_mm_s: t.no_load_speed_mm_s,
            one_body_lost: t.one_body_lost,
            seized_case3_l_min: d.seized_case3_l_min,
            seized_case4_l_min: d.seized_case4_l_min,
            seized_mean_l_min: d.seized_mean_l_min,
            backup_assumed: d.backup_assumed,
            degraded_null_exists: d.null_exists,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::runs;

    #[test]
    fn stalled_runs_are_the_contiguous_intervals() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(
            runs(&x, &[true, true, false, false, true, true]),
            vec![[0.0, 1.0], [4.0, 5.0]]
        );
        assert_eq!(runs(&x, &[false; 6]), Vec::<[f64; 2]>::new());
        assert_eq!(
            runs(&x, &[false, false, true, false, false, false]),
            vec![[2.0, 2.0]]
        );
    }
}
