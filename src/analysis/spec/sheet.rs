//! The specification sheet (SPEC §11) itself: every item of the figures judged against
//! the limits, with the inputs beyond the static figures ([`SheetInputs`]).

use super::item::{SpecItem, Verdict, bound_reason, failed, item, pending};
use super::limits::SpecLimits;
use super::readings;
use crate::analysis::statics::figures::Figures;
use crate::analysis::statics::mixability::Mixability;
use crate::units::{format_sig, m_s_to_mm_s, m3_s_to_l_min};

/// Inputs of the sheet beyond the static figures.
#[derive(Clone, Copy, Debug, Default)]
pub struct SheetInputs<'a> {
    /// Mixability against the reference, if one was given.
    pub mixability: Option<&'a Mixability>,
    /// Oil temperature of the design (°C): given, or the MIL-H-83282 temperature of its
    /// viscosity; `None` when not known.
    pub oil_temperature_c: Option<f64>,
    /// The closed-loop result, once computed.
    pub closed_loop: Option<&'a crate::analysis::dynamics::closed_loop::ClosedLoopResult>,
    /// The redundancy figures (SPEC §13), once computed.
    pub redundancy: Option<&'a crate::analysis::redundancy::RedundancyFigures>,
}

/// The Bode item: value = the worst gain margin (dB), with the phase margin in the text.
fn bode_item(cl: &crate::analysis::dynamics::closed_loop::ClosedLoopResult) -> SpecItem {
    let c = &cl.check;
    let requirement = format!(
        "inside the template{}",
        if cl.template_provisional {
            " (provisional)"
        } else {
            ""
        }
    );
    let (gm, gf) = c.worst_gain_margin.unwrap_or((f64::NAN, f64::NAN));
    let (pm, pf) = c.worst_phase_margin.unwrap_or((f64::NAN, f64::NAN));
    let mut it = item(
        "bode",
        "Bode response (worst margin)",
        gm,
        "dB",
        requirement,
        c.pass,
    );
    it.value_text = if c.checked == 0 {
        "no point inside the template's range".to_string()
    } else {
        format!(
            "{} dB at {} Hz, {}° at {} Hz",
            format_sig(gm, 3),
            format_sig(gf, 3),
            format_sig(pm, 3),
            format_sig(pf, 3)
        )
    };
    if !gm.is_finite() {
        it.value = None;
    }
    it
}

impl SpecLimits {
    /// The seized-spool consumption: with a back-up stage the mean of cases 3 and 4 as the
    /// source study measured it (SPEC §13), the closed formula of §10 beside it; without
    /// one the closed formula `closed_l_min`.
    fn seized_item(
        &self,
        closed_l_min: f64,
        redundancy: Option<&crate::analysis::redundancy::RedundancyFigures>,
    ) -> SpecItem {
        let requirement = format!("≤ {} L/min", self.seized_consumption_max_l_min);
        match redundancy.filter(|r| !r.backup_assumed) {
            Some(r) => {
                let c = &r.seized_consumption;
                let mean = m3_s_to_l_min(c.mean_m3_s);
                let mut it = item(
                    "seized_consumption",
                    "max consumption (seized spool, cases 3/4 mean)",
                    mean,
                    "L/min",
                    requirement,
                    mean <= self.seized_consumption_max_l_min,
                );
                it.value_text = format!(
                    "{} L/min (case 3 {}, case 4 {}; closed formula {})",
                    format_sig(mean, 4),
                    format_sig(m3_s_to_l_min(c.case3_m3_s), 3),
                    format_sig(m3_s_to_l_min(c.case4_m3_s), 3),
                    format_sig(m3_s_to_l_min(c.simplified_m3_s), 3)
                );
                it
            }
            None => item(
                "seized_consumption",
                "max consumption (seized spool)",
                closed_l_min,
                "L/min",
                requirement,
                closed_l_min <= self.seized_consumption_max_l_min,
            ),
        }
    }

    /// The items of SPEC §13: desynchronisation at the lever and the reversibility loads
    /// with one circuit lost (the worse of the two bodies driving alone).
    fn redundancy_items(
        &self,
        redundancy: Option<&crate::analysis::redundancy::RedundancyFigures>,
    ) -> Vec<SpecItem> {
        let desync_req = format!("≤ {} µm", self.desync_lever_max_um);
        let desync_text = "desynchronisation at the lever";
        let ext_req = format!("≥ {} daN", self.one_body_reversibility_extension_min_dan);
        let ret_req = format!("≥ {} daN", self.one_body_reversibility_retraction_min_dan);
        let ext_text = "reversibility, extension (one circuit lost)";
        let ret_text = "reversibility, retraction (one circuit lost)";
        let Some(r) = redundancy else {
            return vec![
                pending("desync_lever", desync_text, "µm", desync_req),
                pending("one_body_reversibility_extension", ext_text, "daN", ext_req),
                pending(
                    "one_body_reversibility_retraction",
                    ret_text,
                    "daN",
                    ret_req,
                ),
            ];
        };
        let desync = match r.desync_lever_m {
            Some(d) => {
                let um = d * 1e6;
                item(
                    "desync_lever",
                    desync_text,
                    um,
                    "µm",
                    desync_req,
                    um <= self.desync_lever_max_um,
                )
            }
            None => failed(
                "desync_lever",
                desync_text,
                "µm",
                desync_req,
                "a body has no zero-force opening within ±x_max".to_string(),
            ),
        };
        // The worse of the two bodies driving alone, in the reading in force (its loads
        // give the other readings too).
        let [a, b] = r.lost_reversibility;
        let pick = |k: usize| {
            let (ae, ar) = a.read(self.reversibility_reading);
            let (be, br) = b.read(self.reversibility_reading);
            let a_worse = if k == 0 { ae <= be } else { ar <= br };
            if a_worse { a } else { b }
        };
        let [ext, _] = self.reversibility_items(&pick(0), true);
        let [_, ret] = self.reversibility_items(&pick(1), true);
        vec![desync, ext, ret]
    }

    /// Checks every item of SPEC §11.
    #[must_use]
    pub fn check(&self, f: &Figures, inputs: &SheetInputs<'_>) -> Vec<SpecItem> {
        let bodies = f64::from(self.bodies);
        let seized = m3_s_to_l_min(f.seized_consumption_m3_s);
        let [ext, ret] = self.no_load_speed_items(f);
        let mut items = vec![ext, ret, self.dead_stroke_item(f)];
        items.push(self.mixability_item(inputs.mixability));
        // Both bodies' own forces and seals when body 2 has values of its own (the
        // study's Table 3 areas); otherwise `bodies` times body 1's.
        let all_bodies = match f.body2_reversibility {
            Some(b2) if self.bodies == 2 => f.reversibility.plus(&b2),
            _ => f.reversibility.times(bodies),
        };
        items.extend(self.reversibility_items(&all_bodies, false));
        items.push(self.small_amplitude_item(
            &f.dead_stroke_sides,
            f.dead_stroke_sides.lever_ratio,
            inputs.closed_loop,
        ));
        items.push(self.internal_leakage_item(f));
        let redundancy = inputs.redundancy;
        items.push(self.seized_item(seized, redundancy));
        items.extend(self.pilot_item(f));
        items.extend(self.redundancy_items(redundancy));
        items.extend(self.servo_items(f, redundancy));
        items.push(match inputs.closed_loop {
            Some(cl) => bode_item(cl),
            None => pending(
                "bode",
                "Bode response",
                "dB",
                "inside the templates".to_string(),
            ),
        });
        items.push(self.oil_temperature_item(inputs.oil_temperature_c));
        items.push(self.input_load_item(f, false));
        items.push(self.input_load_item(f, true));
        items.push(self.rated_flow_item(f));
        items.extend(self.declared_items());
        for it in &mut items {
            self.explain(it);
        }
        items
    }

    /// The no-load speeds, extension and retraction, against their band.
    fn no_load_speed_items(&self, f: &Figures) -> [SpecItem; 2] {
        let band = format!(
            "{}…{} mm/s (target {})",
            self.no_load_speed_min_mm_s,
            self.no_load_speed_max_mm_s,
            self.no_load_speed_target_mm_s
        );
        let in_band =
            |v: f64| (self.no_load_speed_min_mm_s..=self.no_load_speed_max_mm_s).contains(&v);
        let v_ext = m_s_to_mm_s(f.no_load_speed_extension_m_s);
        let v_ret = m_s_to_mm_s(f.no_load_speed_retraction_m_s);
        [
            item(
                "no_load_speed_extension",
                "no-load speed, extension",
                v_ext,
                "mm/s",
                band.clone(),
                in_band(v_ext),
            ),
            item(
                "no_load_speed_retraction",
                "no-load speed, retraction",
                v_ret,
                "mm/s",
                band,
                in_band(v_ret),
            ),
        ]
    }

    /// Mixability: the worst speed difference against the reference, pending without it.
    fn mixability_item(&self, mixability: Option<&Mixability>) -> SpecItem {
        let mix_req = format!("|Δv| < {} mm/s at all openings", self.mixability_max_mm_s);
        match mixability {
            Some(m) => {
                let dv = m_s_to_mm_s(m.max_abs_dv_m_s);
                let mut it = item(
                    "mixability",
                    "mixability (worst |Δv|)",
                    dv,
                    "mm/s",
                    mix_req,
                    m.compared_points > 0 && dv < self.mixability_max_mm_s,
                );
                it.value_text = format!("{} mm/s at {:.1} %", format_sig(dv, 3), m.at_opening_pct);
                it
            }
            None => pending("mixability", "mixability (worst |Δv|)", "mm/s", mix_req),
        }
    }

    /// The internal leakage of all the bodies.
    fn internal_leakage_item(&self, f: &Figures) -> SpecItem {
        let leak = m3_s_to_l_min(f.max_leakage_m3_s) * f64::from(self.bodies);
        let n = self.bodies;
        item(
            "internal_leakage",
            &format!("internal leakage ({n} bodies)"),
            leak,
            "L/min",
            format!("≤ {} L/min", self.leakage_max_l_min),
            leak <= self.leakage_max_l_min,
        )
    }

    /// The design's oil temperature within the temperature range, pending without it.
    fn oil_temperature_item(&self, oil_temperature_c: Option<f64>) -> SpecItem {
        let t_req = format!("{}…{} °C", self.temperature_min_c, self.temperature_max_c);
        match oil_temperature_c {
            Some(t) => item(
                "oil_temperature",
                "oil temperature of the design",
                t,
                "°C",
                t_req,
                (self.temperature_min_c..=self.temperature_max_c).contains(&t),
            ),
            None => pending(
                "oil_temperature",
                "oil temperature of the design",
                "°C",
                t_req,
            ),
        }
    }

    /// Fills what every item says of itself (SPEC §18): its definition, its reading when
    /// it has no options, and the figure that decides it when its builder gave none.
    fn explain(&self, it: &mut SpecItem) {
        it.definition = readings::definition(it.id);
        if it.reading.is_empty() {
            it.reading = readings::fixed_reading(it.id).to_string();
        }
        if it.reason.is_empty() {
            it.reason = if it.id == "bode" {
                match it.verdict {
                    Verdict::NotComputed => "not computed yet".to_string(),
                    v => format!(
                        "{}: worst margins {}",
                        if v == Verdict::Pass {
                            "inside the template"
                        } else {
                            "outside the template"
                        },
                        it.value_text
                    ),
                }
            } else {
                bound_reason(it, self.bounds(it.id))
            };
        }
    }
}
