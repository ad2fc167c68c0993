//! The right-hand panel: the specification checklist with its limits editor, the
//! reference in use and the pinned designs. It reads the store and returns intents
//! (egui_demo_lib's shape); the only state it owns is the limits editor's draft.

use crate::ui::tools::Tools;
use egui::{RichText, Ui};

use crate::analysis::ReferenceKind;
use crate::io::reference::ReferenceChoice;
use crate::palette;
use crate::ui::app::{Command, Store};
use crate::ui::panels::spec::{self as spec_panel, DeclaredEditor, LimitsEditor};
use crate::ui::widgets::{ERROR, WARNING, color};

/// The panel's own state.
#[derive(Default)]
pub struct SheetPanel {
    limits_editor: LimitsEditor,
    declared_editor: DeclaredEditor,
}

impl SheetPanel {
    /// Draws the panel from `store`; what the user asked for comes back as commands.
    pub fn ui(&mut self, ui: &mut Ui, store: &Store, tools: &Tools) -> Vec<Command> {
        let mut commands = Vec::new();
        egui::ScrollArea::vertical()
            .id_salt("right")
            .show(ui, |ui| {
                ui.heading("Specification");
                if let Some(a) = spec_panel::readings_ui(ui, &store.settings.limits) {
                    commands.push(Command::Limits(a));
                }
                crate::ui::panels::to_pass::to_pass_ui(
                    ui,
                    store,
                    tools,
                    &crate::ui::panels::to_pass::to_pass_inputs(store),
                    &mut commands,
                );
                if store.results.is_some() {
                    ui.scope(|ui| {
                        if store.stale() {
                            ui.multiply_opacity(0.45);
                        }
                        spec_panel::spec_ui(ui, store.spec_view());
                    });
                } else {
                    ui.weak("no valid result yet");
                }
                crate::ui::panels::corners::corners_ui(ui, store, tools, &mut commands);
                if let Some(a) = self.limits_editor.ui(ui, &store.settings.limits) {
                    commands.push(Command::Limits(a));
                }
                if let Some(a) = self.declared_editor.ui(ui, &store.settings.limits) {
                    commands.push(Command::Limits(a));
                }
                ui.separator();
                reference_ui(ui, store, &mut commands);
                ui.separator();
                pins_ui(ui, store, &mut commands);
            });
        commands
    }
}

fn reference_ui(ui: &mut Ui, store: &Store, commands: &mut Vec<Command>) {
    ui.heading("Reference");
    let r = store.reference();
    ui.label(RichText::new(&r.name).strong());
    match r.kind {
        ReferenceKind::ModelStandIn => {
            ui.label(
                RichText::new("MODEL STAND-IN — computed, not measured")
                    .color(WARNING)
                    .strong(),
            );
        }
        ReferenceKind::Measured => {
            ui.label(RichText::new("measured curve").color(color(palette::PASS)));
        }
        ReferenceKind::Design => {
            ui.label("computed from a design by this model");
        }
    }
    if let Some(e) = &store.reference_error {
        ui.label(RichText::new(e).color(ERROR));
    }
    ui.horizontal_wrapped(|ui| {
        if ui.small_button("shipped").clicked() {
            commands.push(Command::SetReference(ReferenceChoice::Shipped));
        }
        if ui.small_button("design file…").clicked() {
            commands.push(Command::PickReferenceDesign);
        }
        if ui.small_button("measured CSV…").clicked() {
            commands.push(Command::PickReferenceCsv);
        }
    });
}

fn pins_ui(ui: &mut Ui, store: &Store, commands: &mut Vec<Command>) {
    ui.heading("Pinned designs");
    if store.pins.is_empty() {
        ui.weak("none: Pin design keeps the current curves as a ghost overlay");
    }
    for (k, pin) in store.pins.iter().enumerate() {
        ui.horizontal(|ui| {
            ui.colored_label(color(pin.color), "——");
            let mut visible = pin.visible;
            if ui
                .checkbox(&mut visible, "show")
                .on_hover_text("draw this pin on the plots")
                .changed()
            {
                commands.push(Command::ShowPin(k, visible));
            }
            let l = ui.weak("pin name");
            let mut name = pin.name.clone();
            if ui
                .add(
                    egui::TextEdit::singleline(&mut name)
                        .desired_width(130.0)
                        .hint_text("pin name"),
                )
                .labelled_by(l.id)
                .changed()
            {
                commands.push(Command::RenamePin(k, name));
            }
            if ui
                .small_button("x")
                .on_hover_text("remove this pin")
                .clicked()
            {
                commands.push(Command::RemovePin(k));
            }
        });
    }
}
