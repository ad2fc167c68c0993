//! The design panel's jack against the spec (SPEC §17, E19), as the store built it.

use egui::{RichText, Ui};

use crate::analysis::statics::jack_sizing::JackCheck;
use crate::model::jack::JackSizingError;
use crate::palette;
use crate::ui::widgets::{ERROR, color};
use crate::units::m2_to_mm2;

/// The areas the spec's reversibility loads need (E19) beside the design's, and the
/// design's margins on those items, in the sheet's reading (SPEC §18).
pub fn ui(ui: &mut Ui, j: &Result<JackCheck, JackSizingError>) {
    match j {
        Ok(j) => {
            ui.label(format!(
                "needed for the spec loads (E19; {:.0} / {:.0} daN per body at full pressure): S1 {:.1} mm², S2 {:.1} mm², α {:.3}",
                j.required_extension_dan,
                j.required_retraction_dan,
                m2_to_mm2(j.needed.s1_m2),
                m2_to_mm2(j.needed.s2_m2),
                j.needed.alpha()
            ));
            ui.label(format!(
                "this design: S1 {:.1} mm², S2 {:.1} mm², α {:.3}",
                m2_to_mm2(j.design.s1_m2),
                m2_to_mm2(j.design.s2_m2),
                j.design.alpha()
            ));
            let margin = |m: f64| {
                let text = format!("{m:+.1} daN");
                if JackCheck::meets(m) {
                    RichText::new(text).color(color(palette::PASS))
                } else {
                    RichText::new(text).color(ERROR)
                }
            };
            ui.horizontal_wrapped(|ui| {
                ui.label(format!(
                    "reversibility margins ({} bodies, {}):",
                    j.bodies, j.reading
                ));
                ui.label("extension");
                ui.label(margin(j.margin_extension_dan));
                ui.label("retraction");
                ui.label(margin(j.margin_retraction_dan));
            });
        }
        Err(e) => {
            ui.label(RichText::new(format!("jack sizing: {e}")).color(ERROR));
        }
    }
}
