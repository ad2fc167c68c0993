//! The design panel's adapted valve (SPEC §17, E20): chamber 2's own slot, *adapt to the
//! jack*, and the valve's rest force at null with *null the rest force*. The figures are
//! the last valid result's; every button is one design edit (one undo step).

use egui::{RichText, Ui};

use crate::analysis::Figures;
use crate::design::{Design, Param, SlotSection, slot_full_open_area_mm2, slot_large_base_mm};
use crate::ui::widgets::{Fields, param, param_u32};
use crate::units::{m_s_to_mm_s, m_to_um};

/// The section's body: the checkbox, chamber 2's slot editor, *adapt to the jack*, and
/// the rest force with *null the rest force*. `figures` are the last valid result's,
/// `current` the same when they are this design's (the only ones a button may apply).
pub fn ui(
    ui: &mut Ui,
    design: &mut Design,
    errors: &Fields<'_>,
    figures: Option<&Figures>,
    current: Option<&Figures>,
) {
    let mut own = design.slot.chamber2.is_some();
    if ui
        .checkbox(&mut own, "chamber 2 has its own slot")
        .on_hover_text(
            "E20: edges c and d meter through their own slot ([slot.chamber2]); the Slot \
             section above is then chamber 1's (edges a and b). Off: one slot for all four.",
        )
        .changed()
    {
        design.slot.chamber2 = own.then(|| Box::new(design.slot.with_widths_scaled(1.0)));
    }
    let alpha = design.jack.s1_mm2 / design.jack.s2_mm2;
    if ui
        .button("adapt to the jack")
        .on_hover_text(format!(
            "Chamber 2's slot = chamber 1's with every width divided by α = S1/S2 = {alpha:.3} \
             (same count and length): its area is chamber 1's / α at every opening, so the \
             supply drop splits alike over the inlet and outlet edges both ways (E20). How \
             much closer the speeds come depends on the restriction: see Compare."
        ))
        .clicked()
    {
        design.adapt_chamber2_to_jack();
    }
    let a1 = slot_full_open_area_mm2(&design.slot);
    if let Some(c2) = design.slot.chamber2.as_deref_mut() {
        chamber2_slot_ui(ui, c2, errors);
        let a2 = slot_full_open_area_mm2(c2);
        ui.label(format!(
            "S_max chamber 1 {a1:.3} mm², chamber 2 {a2:.3} mm²: ratio {:.3} (α = S1/S2 = {alpha:.3})",
            a1 / a2
        ));
        ui.weak("two slot geometries to make instead of one");
    }
    rest_force_ui(ui, design, figures, current);
}

/// Chamber 2's slot: its count, and its trapezoid's bases (or area) and length, or its
/// profile's vertices.
fn chamber2_slot_ui(ui: &mut Ui, c2: &mut SlotSection, errors: &Fields<'_>) {
    param_u32(
        ui,
        Param::Chamber2SlotCount,
        &mut c2.count,
        errors,
        "Identical slots per edge c, d",
    );
    if let Some(vertices) = c2.profile_mm.as_mut() {
        ui.label("chamber 2 profile [s, w] (mm)");
        for (j, v) in vertices.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                ui.label(format!("v{j}"));
                if j > 0 {
                    ui.add(egui::DragValue::new(&mut v[0]).speed(0.005).suffix(" mm"));
                } else {
                    ui.label("0 mm");
                }
                ui.add(
                    egui::DragValue::new(&mut v[1])
                        .speed(0.005)
                        .range(0.0..=6.0)
                        .suffix(" mm"),
                );
            });
        }
        crate::ui::widgets::error_line(ui, "slot.chamber2.profile_mm", errors);
        let vertices = vertices.clone();
        c2.set_profile(vertices);
        return;
    }
    param(
        ui,
        Param::Chamber2SmallBaseMm,
        &mut c2.small_base_mm,
        errors,
        "Chamber 2's slot width at the metering edge",
    );
    if let Some(b) = c2.large_base_mm.as_mut() {
        param(
            ui,
            Param::Chamber2LargeBaseMm,
            b,
            errors,
            "Chamber 2's slot width at full opening",
        );
    }
    if let Some(area) = c2.full_open_area_mm2.as_mut() {
        param(
            ui,
            Param::Chamber2FullOpenAreaMm2,
            area,
            errors,
            "Chamber 2's full-open area of all slots; b = 2·S_max/(n·h) − a (E2)",
        );
    }
    param(
        ui,
        Param::Chamber2LengthMm,
        &mut c2.length_mm,
        errors,
        "Chamber 2's slot length along the stroke",
    );
    ui.label(format!("chamber 2: b = {:.3} mm", slot_large_base_mm(c2)));
}

/// The rest force at null, the zero-force opening and the speeds both ways, with *null
/// the rest force* (the valve centred on its zero-force opening).
fn rest_force_ui(
    ui: &mut Ui,
    design: &mut Design,
    figures: Option<&Figures>,
    current: Option<&Figures>,
) {
    let Some(f) = figures else {
        ui.weak("rest force: no valid result yet");
        return;
    };
    let (v_ext, v_ret) = (
        m_s_to_mm_s(f.no_load_speed_extension_m_s),
        m_s_to_mm_s(f.no_load_speed_retraction_m_s),
    );
    ui.label(format!(
        "no-load speeds {v_ext:.2} / {v_ret:.2} mm/s: |v_ext| − |v_ret| = {:+.2} mm/s",
        v_ext - v_ret
    ));
    let zero = f.zero_force_opening_m.map(m_to_um);
    ui.label(format!(
        "rest force at null (X = 0, ports blocked): {:.1} N · zero-force opening: {}",
        f.rest_force_n,
        zero.map_or_else(
            || "none over the stroke".to_string(),
            |x| format!("{x:+.3} µm")
        )
    ))
    .on_hover_text(
        "P1·S1 − P2·S2 with the ports blocked (SPEC §17). Each chamber's null pressure is \
         set by its own pair of edges, so a slot alone does not move it: the lap asymmetry \
         does.",
    );
    // Only this design's own figures: a shift computed for an earlier design (or applied
    // once already, its result not back yet) would move the laps by the wrong amount.
    let can = current.is_some() && zero.is_some_and(|x| x != 0.0);
    if current.is_none() {
        ui.weak("null the rest force waits for this design's result");
    }
    if ui
        .add_enabled(can, egui::Button::new("null the rest force"))
        .on_hover_text(RichText::new(format!(
            "Shifts the four overlaps by the zero-force opening (u_i − ε_i·X0: a and c {}, b and \
             d {}), so that the valve behaves at X = 0 as it did at X0 and the jack pushes \
             nothing at rest; the flow gain moves by X0 too.",
            zero.map_or_else(String::new, |x| format!("{x:+.3} µm")),
            zero.map_or_else(String::new, |x| format!("{:+.3} µm", -x)),
        )))
        .clicked()
        && let Some(x) = f.zero_force_opening_m
    {
        design.centre_on_opening(crate::units::m_to_mm(x));
    }
}
