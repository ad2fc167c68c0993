//! The servo-level items of the sheet (SPEC §15): the speed ratio with one body failed,
//! the end-stop design load, the pump's flow budget when one servo seizes, and %pilot.

use super::item::{SpecItem, failed, item, pending};
use super::limits::SpecLimits;
use crate::analysis::redundancy::RedundancyFigures;
use crate::analysis::statics::figures::Figures;
use crate::units::{format_sig, m_s_to_mm_s, m3_s_to_l_min, n_to_dan};

impl SpecLimits {
    /// %pilot ≥ the study's limit (SPEC E11): the share of the stroke where the slot's
    /// area reaches the restriction's; no item without a restriction.
    pub(super) fn pilot_item(&self, f: &Figures) -> Option<SpecItem> {
        let pct = f.pct_pilot?;
        Some(item(
            "pct_pilot",
            "%pilot (slot area = restriction area)",
            pct,
            "%",
            format!("≥ {} % of the stroke", self.pilot_min_pct),
            pct >= self.pilot_min_pct,
        ))
    }

    /// The servo-level items of SPEC §15 that need the redundancy figures.
    pub(super) fn servo_items(&self, f: &Figures, r: Option<&RedundancyFigures>) -> Vec<SpecItem> {
        let ratio_text = "speed ratio, no load / maximum load (one body failed)";
        let ratio_req = format!(
            "{}…{} at {} daN",
            self.one_body_speed_ratio_min,
            self.one_body_speed_ratio_max,
            self.one_body_max_load_dan
        );
        let stop_text = "end-stop design load";
        let stop_req = format!(
            "1.2 × (servo force + pilot load) ≤ {} daN (stops' rating)",
            self.end_stop_rating_dan
        );
        let n = self.servos_per_pump;
        let pump_text = "pump flow budget (one servo seized)";
        let pump_req = format!(
            "> {} mm/s for each of the other {} servos ({} L/min for {n}, the seized one included)",
            self.pump_speed_min_mm_s,
            n - 1,
            self.pump_flow_l_min
        );
        let Some(r) = r else {
            return vec![
                pending("one_body_speed_ratio", ratio_text, "", ratio_req),
                pending("end_stop_load", stop_text, "daN", stop_req),
                pending("pump_flow_budget", pump_text, "mm/s", pump_req),
            ];
        };
        vec![
            self.ratio_item(r, ratio_text, ratio_req),
            self.end_stop_item(f, r, stop_text, stop_req),
            self.pump_item(f, r, pump_text, pump_req),
        ]
    }

    /// No-load speed over the speed at [`SpecLimits::one_body_max_load_dan`] in
    /// extension, each body driving alone against both seals (computed with the
    /// redundancy figures, on their worker); the larger ratio is the item's value, both
    /// must lie in the band.
    fn ratio_item(&self, r: &RedundancyFigures, text: &str, requirement: String) -> SpecItem {
        let id = "one_body_speed_ratio";
        let load_n = crate::units::dan_to_n(self.one_body_max_load_dan);
        if r.lost_loaded.iter().any(|l| l.load_n != load_n) {
            // The redundancy figures of another maximum load: recomputing.
            return pending(id, text, "", requirement);
        }
        if let Some(k) = r.lost_loaded.iter().position(|l| l.loaded_m_s <= 0.0) {
            return failed(
                id,
                text,
                "",
                requirement,
                format!(
                    "body {} lost: the rod stalls at {} daN",
                    k + 1,
                    self.one_body_max_load_dan
                ),
            );
        }
        let [a, b] = r.lost_loaded;
        let ratios = [a.no_load_m_s / a.loaded_m_s, b.no_load_m_s / b.loaded_m_s];
        let worst = ratios[0].max(ratios[1]);
        let band = self.one_body_speed_ratio_min..=self.one_body_speed_ratio_max;
        let mut it = item(
            id,
            text,
            worst,
            "",
            requirement,
            ratios.iter().all(|q| band.contains(q)),
        );
        it.value_text = format!(
            "{} (body 1 lost {}: {} to {} mm/s; body 2 lost {}: {} to {} mm/s)",
            format_sig(worst, 3),
            format_sig(ratios[0], 3),
            format_sig(m_s_to_mm_s(a.no_load_m_s), 4),
            format_sig(m_s_to_mm_s(a.loaded_m_s), 3),
            format_sig(ratios[1], 3),
            format_sig(m_s_to_mm_s(b.no_load_m_s), 4),
            format_sig(m_s_to_mm_s(b.loaded_m_s), 3)
        );
        it
    }

    /// `1.2 × (servo force + pilot load)`: the bodies' stall force at full opening, the
    /// larger direction, and the spring box's force at full back-up stroke.
    fn end_stop_item(
        &self,
        f: &Figures,
        r: &RedundancyFigures,
        text: &str,
        requirement: String,
    ) -> SpecItem {
        let bodies = f64::from(self.bodies);
        let force_n = bodies
            * f.stall_force_extension_n
                .abs()
                .max(f.stall_force_retraction_n.abs());
        let load_dan = n_to_dan(1.2 * (force_n + r.pilot_force_spool_n));
        let mut it = item(
            "end_stop_load",
            text,
            load_dan,
            "daN",
            requirement,
            load_dan <= self.end_stop_rating_dan,
        );
        it.value_text = format!(
            "{} daN (1.2 × ({} servo + {} pilot) daN)",
            format_sig(load_dan, 4),
            format_sig(n_to_dan(force_n), 4),
            format_sig(n_to_dan(r.pilot_force_spool_n), 3)
        );
        it
    }

    /// The pump's flow left for each other servo when one is seized at the seized
    /// consumption, and the extension speed it gives (`Q/S1`, at most the no-load
    /// speed).
    fn pump_item(
        &self,
        f: &Figures,
        r: &RedundancyFigures,
        text: &str,
        requirement: String,
    ) -> SpecItem {
        // The measured seized consumption when the sheet has one (the study's way,
        // §4.5.2); otherwise the sheet's own item: the mean of cases 3 and 4 with a
        // back-up stage, the closed formula without.
        let (seized_l_min, seized_source) = match self.seized_consumption_measured_l_min {
            Some(q) => (q, "measured"),
            None if r.backup_assumed => (m3_s_to_l_min(f.seized_consumption_m3_s), "seized"),
            None => (m3_s_to_l_min(r.seized_consumption.mean_m3_s), "seized"),
        };
        let others = f64::from(self.servos_per_pump - 1);
        let each_l_min = ((self.pump_flow_l_min - seized_l_min) / others).max(0.0);
        let s1_m2 = r.s1_m2;
        let speed_mm_s = m_s_to_mm_s(
            (crate::units::l_min_to_m3_s(each_l_min) / s1_m2).min(f.no_load_speed_extension_m_s),
        );
        let mut it = item(
            "pump_flow_budget",
            text,
            speed_mm_s,
            "mm/s",
            requirement,
            speed_mm_s > self.pump_speed_min_mm_s,
        );
        it.value_text = format!(
            "{} mm/s each ({} L/min left, {} L/min each of the other {}: {} − {} {seized_source})",
            format_sig(speed_mm_s, 3),
            format_sig((self.pump_flow_l_min - seized_l_min).max(0.0), 3),
            format_sig(each_l_min, 3),
            self.servos_per_pump - 1,
            format_sig(self.pump_flow_l_min, 3),
            format_sig(seized_l_min, 3)
        );
        it
    }
}
