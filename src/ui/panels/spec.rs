//! The specification checklist (SPEC §11): value, requirement and a pass/fail badge per
//! item, updated with every result.

use egui::{RichText, Ui};

use crate::analysis::{SpecItem, Verdict};
use crate::palette;
use crate::ui::widgets::color;

/// Draws the checklist; `stale` greys it while the design is invalid or computing.
pub fn spec_ui(ui: &mut Ui, items: &[SpecItem]) {
    let passed = items.iter().filter(|i| i.verdict == Verdict::Pass).count();
    let failed = items.iter().filter(|i| i.verdict == Verdict::Fail).count();
    let pending = items.len() - passed - failed;
    ui.label(format!("{passed} pass · {failed} fail · {pending} pending"));
    for item in items {
        let (text, c) = match item.verdict {
            Verdict::Pass => ("PASS", color(palette::PASS)),
            Verdict::Fail => ("FAIL", color(palette::FAIL)),
            Verdict::NotComputed => ("pending", ui.visuals().weak_text_color()),
        };
        ui.horizontal(|ui| {
            ui.add_sized(
                [58.0, 16.0],
                egui::Label::new(RichText::new(text).color(c).strong().monospace()),
            );
            ui.label(RichText::new(&item.item).strong())
                .on_hover_text(format!("{}: {}", item.id, item.requirement));
        });
        ui.horizontal(|ui| {
            ui.add_space(64.0);
            ui.vertical(|ui| {
                ui.label(RichText::new(&item.value_text).color(c));
                ui.label(
                    RichText::new(format!("required {}", item.requirement))
                        .small()
                        .weak(),
                );
            });
        });
        ui.add_space(2.0);
    }
}
