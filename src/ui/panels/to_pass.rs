//! *What would pass* beside the checklist (SPEC §18): on a worker, for each failing item
//! the value of each design parameter nearest the current one at which it passes, the
//! others held, and the items that value breaks ([`crate::analysis::to_pass`], the one
//! workflow with `to_pass`). The result belongs to the design and limits it was run for;
//! the checklist shows it under each item's "why" while both are current.

use egui::{RichText, Ui};

use crate::ui::app::{Command, Store};
use crate::ui::tools::Tools;
use crate::ui::widgets::run_or_cancel;

pub use crate::ui::tools::to_pass::{ToPassInputs, ToPassState, ToPassView};

/// What the window's sheet is made of besides the design: the inputs a search for what
/// would pass runs against, and is current for.
#[must_use]
pub fn to_pass_inputs(store: &Store) -> ToPassInputs {
    let c = &store.settings.closed_loop;
    ToPassInputs {
        limits: store.settings.limits.clone(),
        reference: store.reference_shared(),
        template: store.template().clone(),
        freqs_hz: c.freqs_hz(),
        amplitude_m: crate::units::mm_to_m(c.amplitude_mm),
        seized_at_m: store
            .settings
            .redundancy
            .seized_at_m(store.design.stroke.x_max_mm),
    }
}

/// The button (*Find what would pass* / *Cancel search*), its progress and its state.
pub fn to_pass_ui(
    ui: &mut Ui,
    store: &Store,
    tools: &Tools,
    inputs: &ToPassInputs,
    commands: &mut Vec<Command>,
) {
    let tool = &tools.to_pass;
    ui.horizontal_wrapped(|ui| {
        match run_or_cancel(
            ui,
            tool,
            "Find what would pass",
            "Cancel search",
            "evaluations",
        ) {
            Some(true) => commands.push(Command::FindToPass),
            Some(false) => commands.push(Command::CancelToPass),
            None => {}
        }
    });
    if tool.running.is_none() {
        let text = match tool.current(&store.design, inputs) {
            Some(v) if v.items.is_empty() => "no item fails".to_string(),
            Some(v) => format!(
                "searched: {} failing item{} (under each item's \"why\")",
                v.items.len(),
                if v.items.len() == 1 { "" } else { "s" }
            ),
            None if tool.last.is_some() => {
                "the last search was of another design, limits, reference, template or Bode or Redundancy settings: search again".to_string()
            }
            None => {
                "each failing item: the nearest value of each parameter that passes".to_string()
            }
        };
        ui.label(RichText::new(text).small().weak());
    }
    if let Some(m) = &tool.message {
        ui.label(RichText::new(m).small().color(crate::ui::widgets::WARNING));
    }
}
