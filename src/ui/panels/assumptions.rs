//! The design panel's assumptions of the input load (SPEC E22, §18): the study gives no
//! input-load model, so the tool's rests on two values kept in the design file and
//! labelled as assumptions; and the clearance shown both ways the study gives it.

use egui::{RichText, Ui};

use crate::design::{Design, ranges};

/// The jet angle θ and the spool friction, each a labelled drag value.
pub fn input_load_ui(ui: &mut Ui, design: &mut Design) {
    // The study gives no input-load model: the tool's rests on these two
    // assumptions, kept in the design file (SPEC §18).
    for (label, value, range, unit, hover) in [
        (
            "jet angle θ (assumed)",
            &mut design.flow.jet_angle_deg,
            ranges::JET_ANGLE_DEG,
            " °",
            "the angle of the metering edges' jets: F_i = 2·C_qi·A_i·|Δp_i|·cos θ ([flow] jet_angle_deg; 69° by default, an assumption)",
        ),
        (
            "spool friction (assumed)",
            &mut design.stroke.spool_friction_n,
            ranges::SPOOL_FRICTION_N,
            " N",
            "each main spool's friction, opposing its motion ([stroke] spool_friction_n; 1 N by default, an assumption)",
        ),
    ] {
        ui.horizontal(|ui| {
            let l = ui.label(label);
            ui.add(
                egui::DragValue::new(value)
                    .range(range.min..=range.max)
                    .speed(0.1)
                    .suffix(unit),
            )
            .labelled_by(l.id)
            .on_hover_text(hover);
        });
    }
}

/// The clearance as diametral and radial side by side: the study gives "radial clearance
/// 0…10 µm" in its model ranges and "6 µm on the spool diameter" for the design.
pub fn clearance_line(ui: &mut Ui, diametral_um: f64) {
    ui.label(
        RichText::new(format!(
            "clearance: diametral {} µm · radial {} µm",
            crate::units::format_sig(diametral_um, 3),
            crate::units::format_sig(0.5 * diametral_um, 3)
        ))
        .small()
        .weak(),
    );
}
