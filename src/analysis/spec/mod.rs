//! The specification sheet (SPEC §11) as pass/fail items. Requirements are editable;
//! defaults are the SPEC's. Values are shown in engineering units, as on the sheet.

pub mod declared;
mod item;
pub mod manufacturing;
pub mod reading_items;
pub mod readings;
mod servo;

pub use item::{OtherReading, PassChange, SpecItem, ToPass, Verdict, bound_reason};
use item::{as_other, failed, item, pending, trimmed};
pub use readings::{DeadStrokeReading, ReversibilityReading, SmallAmplitudeReading};

use crate::analysis::statics::figures::Figures;
use crate::analysis::statics::mixability::Mixability;
use crate::units::{format_sig, m_s_to_mm_s, m3_s_to_l_min};

/// The limits of the specification sheet, SPEC §11 (engineering units, as written on
/// the sheet). They belong to the user: edited in the window, kept with the session,
/// saved to and read from a TOML file (`report --spec FILE`); the defaults are the SPEC's.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpecLimits {
    /// Bodies of the tandem jack that the 2-body items add up.
    pub bodies: u32,
    /// No-load speed band, both directions (mm/s).
    pub no_load_speed_min_mm_s: f64,
    /// Upper end of the no-load speed band (mm/s).
    pub no_load_speed_max_mm_s: f64,
    /// Target no-load speed (mm/s).
    pub no_load_speed_target_mm_s: f64,
    /// Largest dead stroke at the lever, both ways together (mm; study Table 2: 0.2 mm,
    /// i.e. 0.1 mm per side in the study's reading).
    pub dead_stroke_max_mm: f64,
    /// How the dead stroke is read (SPEC §18): the study's overlap per side (E21, against
    /// half the limit) by default, or a flow- or speed-threshold band.
    pub dead_stroke_reading: DeadStrokeReading,
    /// How the small-amplitude response is read (SPEC §18): peak to peak by default, or
    /// the fundamentals' ratio.
    pub small_amplitude_reading: SmallAmplitudeReading,
    /// How the reversibility loads are read (SPEC §18): the study's seal-free hydraulic
    /// force by default, less the seals, or plus the opposite seal (back-driving).
    pub reversibility_reading: ReversibilityReading,
    /// Flow threshold that defines the dead band: |Q_L| below this % of its largest value
    /// (SPEC §6: 1 %).
    pub dead_stroke_threshold_pct: f64,
    /// Speed threshold of the speed-based dead-stroke reading shown beside the item: the
    /// lever band where the body moves slower than this at the design load (mm/s).
    pub dead_stroke_speed_mm_s: f64,
    /// Mixability bound on |Δv| (mm/s, strict).
    pub mixability_max_mm_s: f64,
    /// Smallest reversibility load in extension, all bodies (daN).
    pub reversibility_extension_min_dan: f64,
    /// Smallest reversibility load in retraction, all bodies (daN).
    pub reversibility_retraction_min_dan: f64,
    /// Small-amplitude response band (% of input).
    pub small_amplitude_min_pct: f64,
    /// Upper end of the small-amplitude band (%).
    pub small_amplitude_max_pct: f64,
    /// Largest internal leakage, all bodies (L/min).
    pub leakage_max_l_min: f64,
    /// Largest seized-spool consumption (L/min).
    pub seized_consumption_max_l_min: f64,
    /// Largest desynchronisation of the two bodies at the lever (µm, SPEC §13).
    pub desync_lever_max_um: f64,
    /// Smallest reversibility load in extension with one circuit lost, the other body
    /// driving alone (daN): the per-body requirement of SPEC §7.
    pub one_body_reversibility_extension_min_dan: f64,
    /// The same in retraction (daN), SPEC §7 per body.
    pub one_body_reversibility_retraction_min_dan: f64,
    /// Qualified oil temperature range (°C).
    pub temperature_min_c: f64,
    /// Upper end of the oil temperature range (°C).
    pub temperature_max_c: f64,
    /// The largest rod load in extension with one body failed (daN, SPEC §15). An
    /// assumption: the study gives the ratio (3…4), not the load. 155 daN is where a body
    /// like the study's, driving alone against both bodies' Table 4 seals (2 × 3 daN:
    /// stall ≈ 169 daN), gives the middle of that band (≈ 3.5); at the earlier 150 daN
    /// (tuned for 60/120 N seals) the selected design read 2.98, just outside it.
    pub one_body_max_load_dan: f64,
    /// Ratio of the no-load speed to the speed at that load, one body failed (study 3…4).
    pub one_body_speed_ratio_min: f64,
    /// Upper end of the ratio.
    pub one_body_speed_ratio_max: f64,
    /// The end stops' rated load (daN; an assumption): the end-stop design load
    /// `1.2 × (servo force + pilot load)` must not exceed it (SPEC §15).
    pub end_stop_rating_dan: f64,
    /// Pump flow (L/min, SPEC §15: 6 L/min).
    pub pump_flow_l_min: f64,
    /// Servos on the pump, the seized one included (one circuit of each): the study's
    /// §4.5.2 counts 4, the three main servos and the tail servo.
    pub servos_per_pump: u32,
    /// The seized consumption measured on the bench (L/min), used by the pump budget in
    /// place of the computed one when given (the study's §4.5.2: 4.7 L/min at σ 1.25 mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seized_consumption_measured_l_min: Option<f64>,
    /// The speed the pump must leave each other servo when one is seized (mm/s; 0: the
    /// pump is not exhausted).
    pub pump_speed_min_mm_s: f64,
    /// Smallest %pilot (SPEC E11; the study's limit, its eq. 55).
    pub pilot_min_pct: f64,
    /// Smallest rated flow `Q_N` at 70 bar (L/min, SPEC §18); `None`: no limit, the row
    /// is INFO (the catalogue figure).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rated_flow_min_l_min: Option<f64>,
    /// Largest force at the input lever (N, SPEC E22: the study's 3 N; problems above
    /// 5 N), nominal and with one circuit lost.
    pub input_load_max_n: f64,
    /// The designer's statements of the declared items (`[declared.<id>]`: filter,
    /// external_leakage, lever_loads; SPEC §18). An item without one stays DECLARED.
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub declared: declared::Statements,
    /// The manufacturing rules' limits (SPEC §16; warnings, not sheet items).
    pub manufacturing: manufacturing::ManufacturingRules,
}

impl Default for SpecLimits {
    fn default() -> Self {
        Self {
            bodies: 2,
            no_load_speed_min_mm_s: 90.0,
            no_load_speed_max_mm_s: 130.0,
            no_load_speed_target_mm_s: 106.0,
            dead_stroke_max_mm: 0.2,
            dead_stroke_reading: DeadStrokeReading::default(),
            small_amplitude_reading: SmallAmplitudeReading::default(),
            reversibility_reading: ReversibilityReading::default(),
            dead_stroke_threshold_pct: 1.0,
            dead_stroke_speed_mm_s: 1.0,
            mixability_max_mm_s: 10.0,
            reversibility_extension_min_dan: 350.0,
            reversibility_retraction_min_dan: 220.0,
            small_amplitude_min_pct: 80.0,
            small_amplitude_max_pct: 100.0,
            leakage_max_l_min: 0.4,
            seized_consumption_max_l_min: 4.0,
            desync_lever_max_um: 100.0,
            one_body_reversibility_extension_min_dan: 175.0,
            one_body_reversibility_retraction_min_dan: 110.0,
            temperature_min_c: -40.0,
            temperature_max_c: 110.0,
            one_body_max_load_dan: 155.0,
            one_body_speed_ratio_min: 3.0,
            one_body_speed_ratio_max: 4.0,
            end_stop_rating_dan: 1000.0,
            pump_flow_l_min: 6.0,
            servos_per_pump: 4,
            seized_consumption_measured_l_min: None,
            pump_speed_min_mm_s: 0.0,
            pilot_min_pct: 70.0,
            rated_flow_min_l_min: None,
            input_load_max_n: 3.0,
            declared: declared::Statements::new(),
            manufacturing: manufacturing::ManufacturingRules::default(),
        }
    }
}

impl SpecLimits {
    /// Checks that every band has its lower end below its upper end and that every limit
    /// is a finite number.
    ///
    /// # Errors
    /// The first limit that is wrong, named with its value.
    pub fn validate(&self) -> Result<(), String> {
        let values = [
            ("no_load_speed_min_mm_s", self.no_load_speed_min_mm_s),
            ("no_load_speed_max_mm_s", self.no_load_speed_max_mm_s),
            ("no_load_speed_target_mm_s", self.no_load_speed_target_mm_s),
            ("dead_stroke_max_mm", self.dead_stroke_max_mm),
            ("dead_stroke_threshold_pct", self.dead_stroke_threshold_pct),
            ("dead_stroke_speed_mm_s", self.dead_stroke_speed_mm_s),
            ("mixability_max_mm_s", self.mixability_max_mm_s),
            (
                "reversibility_extension_min_dan",
                self.reversibility_extension_min_dan,
            ),
            (
                "reversibility_retraction_min_dan",
                self.reversibility_retraction_min_dan,
            ),
            ("small_amplitude_min_pct", self.small_amplitude_min_pct),
            ("small_amplitude_max_pct", self.small_amplitude_max_pct),
            ("leakage_max_l_min", self.leakage_max_l_min),
            (
                "seized_consumption_max_l_min",
                self.seized_consumption_max_l_min,
            ),
            ("desync_lever_max_um", self.desync_lever_max_um),
            (
                "one_body_reversibility_extension_min_dan",
                self.one_body_reversibility_extension_min_dan,
            ),
            (
                "one_body_reversibility_retraction_min_dan",
                self.one_body_reversibility_retraction_min_dan,
            ),
            ("temperature_min_c", self.temperature_min_c),
            ("temperature_max_c", self.temperature_max_c),
            ("one_body_max_load_dan", self.one_body_max_load_dan),
            ("one_body_speed_ratio_min", self.one_body_speed_ratio_min),
            ("one_body_speed_ratio_max", self.one_body_speed_ratio_max),
            ("end_stop_rating_dan", self.end_stop_rating_dan),
            ("pump_flow_l_min", self.pump_flow_l_min),
            ("pump_speed_min_mm_s", self.pump_speed_min_mm_s),
            ("pilot_min_pct", self.pilot_min_pct),
            ("input_load_max_n", self.input_load_max_n),
        ];
        for (key, v) in values {
            if !v.is_finite() {
                return Err(format!("{key} = {v}: must be a finite number"));
            }
        }
        self.manufacturing.validate()?;
        declared::validate(&self.declared)?;
        if let Some(q) = self.rated_flow_min_l_min
            && !(q.is_finite() && q >= 0.0)
        {
            return Err(format!(
                "rated_flow_min_l_min = {q}: must be a finite flow ≥ 0 L/min"
            ));
        }
        if let Some(q) = self.seized_consumption_measured_l_min
            && !(q.is_finite() && q >= 0.0)
        {
            return Err(format!(
                "seized_consumption_measured_l_min = {q}: must be a finite flow ≥ 0 L/min"
            ));
        }
        if !(1..=4).contains(&self.bodies) {
            return Err(format!("bodies = {}: must be in 1…4", self.bodies));
        }
        if !(2..=20).contains(&self.servos_per_pump) {
            return Err(format!(
                "servos_per_pump = {}: must be in 2…20",
                self.servos_per_pump
            ));
        }
        for (lo_key, lo, hi_key, hi) in [
            (
                "no_load_speed_min_mm_s",
                self.no_load_speed_min_mm_s,
                "no_load_speed_max_mm_s",
                self.no_load_speed_max_mm_s,
            ),
            (
                "small_amplitude_min_pct",
                self.small_amplitude_min_pct,
                "small_amplitude_max_pct",
                self.small_amplitude_max_pct,
            ),
            (
                "temperature_min_c",
                self.temperature_min_c,
                "temperature_max_c",
                self.temperature_max_c,
            ),
            (
                "one_body_speed_ratio_min",
                self.one_body_speed_ratio_min,
                "one_body_speed_ratio_max",
                self.one_body_speed_ratio_max,
            ),
        ] {
            if lo > hi {
                return Err(format!("{lo_key} = {lo}: must not exceed {hi_key} = {hi}"));
            }
        }
        if !(self.dead_stroke_threshold_pct > 0.0 && self.dead_stroke_threshold_pct < 100.0) {
            return Err(format!(
                "dead_stroke_threshold_pct = {}: must be in (0, 100) % of the largest |Q_L|",
                self.dead_stroke_threshold_pct
            ));
        }
        for (key, v) in [
            ("dead_stroke_max_mm", self.dead_stroke_max_mm),
            ("dead_stroke_speed_mm_s", self.dead_stroke_speed_mm_s),
            ("mixability_max_mm_s", self.mixability_max_mm_s),
            ("leakage_max_l_min", self.leakage_max_l_min),
            (
                "seized_consumption_max_l_min",
                self.seized_consumption_max_l_min,
            ),
            ("desync_lever_max_um", self.desync_lever_max_um),
            ("one_body_max_load_dan", self.one_body_max_load_dan),
            ("end_stop_rating_dan", self.end_stop_rating_dan),
            ("pump_flow_l_min", self.pump_flow_l_min),
            ("input_load_max_n", self.input_load_max_n),
        ] {
            if v <= 0.0 {
                return Err(format!("{key} = {v}: must be > 0"));
            }
        }
        Ok(())
    }
}

impl SpecLimits {
    /// The bounds of item `id` in its sheet unit, (lowest allowed, highest allowed), to
    /// draw on its histogram; `None` for an item without a numeric bound (the Bode
    /// template) or an unknown id.
    #[must_use]
    pub fn bounds(&self, id: &str) -> Option<(Option<f64>, Option<f64>)> {
        let r = reading_items::REVERSIBILITY_RESOLUTION_DAN;
        Some(match id {
            "no_load_speed_extension" | "no_load_speed_retraction" => (
                Some(self.no_load_speed_min_mm_s),
                Some(self.no_load_speed_max_mm_s),
            ),
            "dead_stroke" => (
                None,
                Some(self.dead_stroke_limit_mm(self.dead_stroke_reading)),
            ),
            "mixability" => (None, Some(self.mixability_max_mm_s)),
            // Held at the sheet's resolution (reading_items::REVERSIBILITY_RESOLUTION_DAN).
            "reversibility_extension" => (Some(self.reversibility_extension_min_dan - r), None),
            "reversibility_retraction" => (Some(self.reversibility_retraction_min_dan - r), None),
            "small_amplitude" => (
                Some(self.small_amplitude_min_pct),
                Some(self.small_amplitude_max_pct),
            ),
            "internal_leakage" => (None, Some(self.leakage_max_l_min)),
            "seized_consumption" => (None, Some(self.seized_consumption_max_l_min)),
            "desync_lever" => (None, Some(self.desync_lever_max_um)),
            "one_body_reversibility_extension" => (
                Some(self.one_body_reversibility_extension_min_dan - r),
                None,
            ),
            "one_body_reversibility_retraction" => (
                Some(self.one_body_reversibility_retraction_min_dan - r),
                None,
            ),
            "oil_temperature" => (Some(self.temperature_min_c), Some(self.temperature_max_c)),
            "one_body_speed_ratio" => (
                Some(self.one_body_speed_ratio_min),
                Some(self.one_body_speed_ratio_max),
            ),
            "end_stop_load" => (None, Some(self.end_stop_rating_dan)),
            "pump_flow_budget" => (Some(self.pump_speed_min_mm_s), None),
            "pct_pilot" => (Some(self.pilot_min_pct), None),
            "rated_flow_70bar" => (self.rated_flow_min_l_min?.into(), None),
            "input_load" | "one_body_input_load" => (None, Some(self.input_load_max_n)),
            _ => return None,
        })
    }
}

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
        let leak = m3_s_to_l_min(f.max_leakage_m3_s) * bodies;
        let seized = m3_s_to_l_min(f.seized_consumption_m3_s);
        let n = self.bodies;
        let mut items = vec![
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
            self.dead_stroke_item(f),
        ];
        let mix_req = format!("|Δv| < {} mm/s at all openings", self.mixability_max_mm_s);
        items.push(match inputs.mixability {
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
        });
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
        items.push(item(
            "internal_leakage",
            &format!("internal leakage ({n} bodies)"),
            leak,
            "L/min",
            format!("≤ {} L/min", self.leakage_max_l_min),
            leak <= self.leakage_max_l_min,
        ));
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
        let t_req = format!("{}…{} °C", self.temperature_min_c, self.temperature_max_c);
        items.push(match inputs.oil_temperature_c {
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
        });
        items.push(self.input_load_item(f, false));
        items.push(self.input_load_item(f, true));
        items.push(self.rated_flow_item(f));
        items.extend(self.declared_items());
        for it in &mut items {
            self.explain(it);
        }
        items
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
