//! `valve-designer inverse-slot` (SPEC §14): the best rectangle, trapezoid and m-segment
//! profile side by side, in text or JSON with fixed keys.

use std::fmt::Write as _;

use serde::Serialize;

use crate::analysis::explore::inverse::{Candidate, InverseResult};

/// The three candidates as CSV: `slot, worst_dv_mm_s, at_opening_pct, full_open_area_mm2,
/// restriction_diameter_mm, speed_ext_mm_s, speed_ret_mm_s, vertices_mm` (the vertices as
/// `s:w` pairs separated by spaces).
#[must_use]
pub fn to_csv(r: &InverseResult) -> String {
    let mut s = String::from(
        "slot,worst_dv_mm_s,at_opening_pct,full_open_area_mm2,restriction_diameter_mm,speed_ext_mm_s,speed_ret_mm_s,vertices_mm\n",
    );
    for (name, c) in [
        ("rectangle", &r.rectangle),
        ("trapezoid", &r.trapezoid),
        ("profile", &r.profile),
    ] {
        let vertices: Vec<String> = c
            .profile_mm
            .iter()
            .map(|v| format!("{}:{}", v[0], v[1]))
            .collect();
        let _ = writeln!(
            s,
            "{name},{},{},{},{},{},{},{}",
            c.worst_dv_mm_s,
            c.at_opening_pct,
            c.design.full_open_area_mm2(),
            c.sigma_mm.unwrap_or(0.0),
            c.speeds_mm_s.0,
            c.speeds_mm_s.1,
            vertices.join(" ")
        );
    }
    s
}

/// A slot with σ rounded to the buildable step (SPEC §16), and its figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BuildableSlot {
    /// σ on the step (mm).
    pub restriction_diameter_mm: f64,
    /// Worst |v − v_ref| (mm/s).
    pub worst_dv_mm_s: f64,
    /// Where (% of x_max).
    pub at_opening_pct: f64,
    /// No-load speeds (mm/s): extension, retraction.
    pub no_load_speed_mm_s: [f64; 2],
    /// Seized consumption by the closed formula (L/min).
    pub seized_l_min: f64,
    /// Both speeds in the band.
    pub in_band: bool,
}

impl BuildableSlot {
    fn of(c: &Candidate) -> Option<Self> {
        c.buildable.as_ref().map(|b| Self {
            restriction_diameter_mm: b.design.restriction.diameter_mm,
            worst_dv_mm_s: b.worst_dv_mm_s,
            at_opening_pct: b.at_opening_pct,
            no_load_speed_mm_s: [b.speeds_mm_s.0, b.speeds_mm_s.1],
            seized_l_min: b.seized_l_min,
            in_band: b.in_band,
        })
    }
}

/// One simplified slot of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimpleSlot {
    /// Worst |v − v_ref| (mm/s).
    pub worst_dv_mm_s: f64,
    /// Where (% of x_max).
    pub at_opening_pct: f64,
    /// Small base (mm) (the rectangle's width).
    pub small_base_mm: f64,
    /// Full-open area of all slots (mm²).
    pub full_open_area_mm2: f64,
    /// σ (mm), 0 when none is needed.
    pub restriction_diameter_mm: f64,
    /// The same slot with σ buildable.
    pub buildable: Option<BuildableSlot>,
}

impl SimpleSlot {
    fn new(c: &Candidate) -> Self {
        Self {
            worst_dv_mm_s: c.worst_dv_mm_s,
            at_opening_pct: c.at_opening_pct,
            small_base_mm: c.profile_mm[0][1],
            full_open_area_mm2: c.design.full_open_area_mm2(),
            restriction_diameter_mm: c.sigma_mm.unwrap_or(0.0),
            buildable: BuildableSlot::of(c),
        }
    }
}

/// The JSON report: the m-segment profile at the top level, the simplifications beside.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InverseReport {
    /// The design whose slot was designed.
    pub design: String,
    /// The reference followed.
    pub reference: String,
    /// Segments of the profile.
    pub segments: usize,
    /// Worst |v − v_ref| of the profile (mm/s).
    pub worst_dv_mm_s: f64,
    /// Where (% of x_max).
    pub at_opening_pct: f64,
    /// The profile's vertices `[s, w]` (mm): chamber 1's slot (every edge's unless
    /// `chamber2_profile_mm` is given).
    pub profile_mm: Vec<[f64; 2]>,
    /// Chamber 2's slot `[s, w]` (mm) when it has its own (the adapted pair, SPEC E20).
    pub chamber2_profile_mm: Option<Vec<[f64; 2]>>,
    /// Its full-open area, all slots (mm²).
    pub full_open_area_mm2: f64,
    /// Its σ (mm), 0 when none is needed.
    pub restriction_diameter_mm: f64,
    /// Its no-load speeds (mm/s): extension, retraction.
    pub no_load_speed_mm_s: [f64; 2],
    /// Its seized consumption by the closed formula (L/min).
    pub seized_l_min: f64,
    /// The profile with σ rounded to the manufacturing rules' step, and its figures.
    pub buildable: Option<BuildableSlot>,
    /// The best rectangle.
    pub rectangle: SimpleSlot,
    /// The best trapezoid.
    pub trapezoid: SimpleSlot,
    /// Model evaluations.
    pub evaluations: usize,
    /// Candidates the model's solve failed on (rejected; 0 in a well-posed search).
    pub solve_failures: usize,
}

impl InverseReport {
    /// The report of `r` for `design` against `reference`.
    #[must_use]
    pub fn new(design: &str, reference: &str, r: &InverseResult) -> Self {
        let p = &r.profile;
        Self {
            design: design.to_string(),
            reference: reference.to_string(),
            segments: r.segments,
            worst_dv_mm_s: p.worst_dv_mm_s,
            at_opening_pct: p.at_opening_pct,
            profile_mm: p.profile_mm.clone(),
            chamber2_profile_mm: p
                .design
                .slot
                .chamber2
                .as_deref()
                .map(crate::design::SlotSection::as_profile),
            full_open_area_mm2: p.design.full_open_area_mm2(),
            restriction_diameter_mm: p.sigma_mm.unwrap_or(0.0),
            no_load_speed_mm_s: [p.speeds_mm_s.0, p.speeds_mm_s.1],
            seized_l_min: p.seized_l_min,
            buildable: BuildableSlot::of(p),
            rectangle: SimpleSlot::new(&r.rectangle),
            trapezoid: SimpleSlot::new(&r.trapezoid),
            evaluations: r.evaluations,
            solve_failures: r.solve_failures,
        }
    }

    /// The first key whose value is not finite, if any (an internal error).
    #[must_use]
    pub fn non_finite_key(&self) -> Option<&'static str> {
        let checks = [
            ("worst_dv_mm_s", self.worst_dv_mm_s),
            ("restriction_diameter_mm", self.restriction_diameter_mm),
            ("rectangle.worst_dv_mm_s", self.rectangle.worst_dv_mm_s),
            ("trapezoid.worst_dv_mm_s", self.trapezoid.worst_dv_mm_s),
            (
                "trapezoid.full_open_area_mm2",
                self.trapezoid.full_open_area_mm2,
            ),
        ];
        checks
            .iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(k, _)| *k)
            .or_else(|| {
                self.profile_mm
                    .iter()
                    .flatten()
                    .any(|v| !v.is_finite())
                    .then_some("profile_mm")
            })
    }

    /// Text for people: the three slots side by side, then the profile's vertices.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "Inverse slot design: {} against {} ({} segments, {} model evaluations{})\n\n",
            self.design,
            self.reference,
            self.segments,
            self.evaluations,
            crate::analysis::explore::solve_failures_note(self.solve_failures)
        );
        let _ = writeln!(
            s,
            "  {:<22} {:>14} {:>10} {:>12} {:>10}",
            "slot", "worst |Δv|", "at", "S_max", "σ"
        );
        let row = |s: &mut String, name: &str, dv: f64, at: f64, area: f64, sigma: f64| {
            let _ = writeln!(
                s,
                "  {name:<22} {dv:>9.2} mm/s {at:>8.1} % {area:>8.3} mm² {sigma:>6.3} mm"
            );
        };
        let (r, t) = (&self.rectangle, &self.trapezoid);
        row(
            &mut s,
            "rectangle",
            r.worst_dv_mm_s,
            r.at_opening_pct,
            r.full_open_area_mm2,
            r.restriction_diameter_mm,
        );
        row(
            &mut s,
            "trapezoid",
            t.worst_dv_mm_s,
            t.at_opening_pct,
            t.full_open_area_mm2,
            t.restriction_diameter_mm,
        );
        row(
            &mut s,
            &format!("{}-segment profile", self.segments),
            self.worst_dv_mm_s,
            self.at_opening_pct,
            self.full_open_area_mm2,
            self.restriction_diameter_mm,
        );
        let _ = writeln!(
            s,
            "\n  trapezoid small base a = {:.3} mm; profile vertices [s, w] (mm):",
            t.small_base_mm
        );
        for v in &self.profile_mm {
            let _ = writeln!(s, "    [{:.4}, {:.4}]", v[0], v[1]);
        }
        if let Some(c2) = &self.chamber2_profile_mm {
            let _ = writeln!(
                s,
                "  chamber 2's slot (the adapted pair: every width / α), [s, w] (mm):"
            );
            for v in c2 {
                let _ = writeln!(s, "    [{:.4}, {:.4}]", v[0], v[1]);
            }
        }
        let _ = writeln!(
            s,
            "  profile no-load speeds {:.2} / {:.2} mm/s, seized consumption {:.3} L/min",
            self.no_load_speed_mm_s[0], self.no_load_speed_mm_s[1], self.seized_l_min
        );
        let _ = writeln!(
            s,
            "\n  buildable σ (the manufacturing rules' step), each slot's figures with it:"
        );
        for (name, b) in [
            ("rectangle", &r.buildable),
            ("trapezoid", &t.buildable),
            ("profile", &self.buildable),
        ] {
            match b {
                Some(b) => {
                    let _ = writeln!(
                        s,
                        "    {name:<10} σ = {} mm: worst |Δv| {:.2} mm/s at {:.1} %, speeds {:.2} / {:.2} mm/s{}, seized {:.3} L/min",
                        b.restriction_diameter_mm,
                        b.worst_dv_mm_s,
                        b.at_opening_pct,
                        b.no_load_speed_mm_s[0],
                        b.no_load_speed_mm_s[1],
                        if b.in_band { "" } else { " (NOT in band)" },
                        b.seized_l_min
                    );
                }
                None => {
                    let _ = writeln!(s, "    {name:<10} no restriction");
                }
            }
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
        serde_json::to_string_pretty(self).expect("an InverseReport always serialises")
    }
}
