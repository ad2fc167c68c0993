//! The *Overlays* list above the curve tabs (SPEC §19): one checkbox per overlay — the
//! reference, the compared design, the bench curves, the flowmeter test, the servo
//! bench, the measured Bode, each pin — with its colour; hover names the legend entries
//! it adds, or how to load what is missing. It also says what is shown this frame
//! ([`shown`]) from the store, the tools and the settings.

use egui::{RichText, Ui};

use crate::export::figure::overlay::{self, Measurements};
use crate::palette::{self, Rgb};
use crate::ui::app::{Command, Store};
use crate::ui::overlays::{Compared, Shown};
use crate::ui::tools::Tools;
use crate::ui::tools::compare::CompareWith;
use crate::ui::widgets::color;

/// The side of the last comparison that is not the shown design, when that comparison
/// was made for it: A, or B when B is the shown design's adapted valve.
#[must_use]
pub fn compared<'a>(store: &'a Store, tools: &'a Tools) -> Option<Compared<'a>> {
    let results = store.results.as_ref()?;
    let (design, view) = tools.compare.last.as_ref()?;
    if design != &results.design {
        return None;
    }
    let (label, side) = if view.with == CompareWith::Adapted {
        ("adapted", &view.comparison.b)
    } else {
        ("A", &view.comparison.a)
    };
    Some(Compared {
        name: format!("{label}: {}", side.design.name),
        analysis: &side.evaluation.analysis,
        bode: side
            .evaluation
            .closed_loop
            .as_ref()
            .map(|c| c.points.as_slice()),
    })
}

/// The overlays shown under `store.settings.overlays`.
#[must_use]
pub fn shown<'a>(store: &'a Store, tools: &'a Tools) -> Shown<'a> {
    let on = store.settings.overlays;
    let flow_test_speed = tools
        .flow_test
        .result
        .as_ref()
        .and_then(|r| r.as_ref().ok());
    Shown {
        reference: on.reference,
        compared: compared(store, tools).filter(|_| on.compared),
        measured: Measurements {
            bench: tools.bench.measured.as_deref().filter(|_| on.bench),
            flow_test: tools.flow_test.test.as_deref().filter(|_| on.flow_test),
            flow_test_speed: flow_test_speed.filter(|_| on.flow_test),
            servo_bench: tools
                .servo_bench
                .speeds
                .as_deref()
                .filter(|_| on.servo_bench),
        },
        measured_bode: store.measured_bode.as_ref().filter(|_| on.measured_bode),
    }
}

/// One entry of the list.
struct Entry {
    /// The checkbox's label.
    label: String,
    /// Its colour.
    color: Rgb,
    /// The legend entries it adds and where (hover), or how to get it.
    hover: String,
    /// Loaded (otherwise the box is disabled).
    available: bool,
}

fn entry(label: &str, color: Rgb, available: Option<String>, missing: &str) -> Entry {
    Entry {
        label: label.to_string(),
        color,
        available: available.is_some(),
        hover: available.unwrap_or_else(|| missing.to_string()),
    }
}

/// The list's entries other than the pins, in the order of `OverlaySettings`' fields.
fn entries(store: &Store, tools: &Tools) -> [Entry; 6] {
    let tol = store.settings.limits.mixability_max_mm_s;
    let reference = format!(
        "reference ({}) and its ±{tol} mm/s band, on the speed gain",
        store.reference.kind.label()
    );
    let compared = compared(store, tools).map(|c| {
        format!(
            "{}, dashed on every curve tab and on the Bode tab when its closed loop was run",
            c.name
        )
    });
    let bench = tools.bench.measured.as_deref().map(|m| {
        let q: Vec<String> = m
            .quantities()
            .into_iter()
            .map(|q| overlay::bench_name(m, q))
            .collect();
        format!("{}, on the tabs of their quantities", q.join("; "))
    });
    let flow_test = tools.flow_test.test.as_deref().map(|t| {
        let speed = tools
            .flow_test
            .result
            .as_ref()
            .and_then(|r| r.as_ref().ok());
        format!(
            "{} on the flow gain{}",
            overlay::flow_test_name(t),
            speed.map_or(String::new(), |s| format!(
                "; {} on the speed gain",
                overlay::flow_test_speed_name(s)
            ))
        )
    });
    let servo = tools
        .servo_bench
        .speeds
        .as_deref()
        .map(|s| format!("{} on the speed gain", overlay::servo_bench_name(s)));
    let bode = store
        .measured_bode
        .as_ref()
        .map(|m| format!("measured: {} on the Bode tab", m.name));
    [
        entry("reference", palette::BAND, Some(reference), ""),
        entry(
            "compared design",
            palette::COMPARED,
            compared,
            "compare this design in the Compare tab",
        ),
        entry(
            "bench curves",
            palette::FLOW,
            bench,
            "load measured curves in the Test bench tab",
        ),
        entry(
            "flow test",
            palette::FLOW_TEST,
            flow_test,
            "load a flowmeter test in the Test bench tab",
        ),
        entry(
            "servo bench",
            palette::SERVO_BENCH,
            servo,
            "load servo-bench speeds in the Test bench tab",
        ),
        entry(
            "measured Bode",
            palette::RETRACTION,
            bode,
            "load a measured Bode in the Bode tab",
        ),
    ]
}

fn swatch(ui: &mut Ui, rgb: Rgb) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color(rgb));
}

/// The list: one checkbox per overlay with its colour; hover tells the legend entries
/// it adds, or how to load what is missing. Returns the toggles as commands.
#[must_use]
pub fn overlays_ui(ui: &mut Ui, store: &Store, tools: &Tools) -> Vec<Command> {
    let mut out = Vec::new();
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("Overlays:").strong()).on_hover_text(
            "what the curve tabs draw over the design; saved plots and the review draw the same",
        );
        let mut on = store.settings.overlays;
        let flags: [&mut bool; 6] = [
            &mut on.reference,
            &mut on.compared,
            &mut on.bench,
            &mut on.flow_test,
            &mut on.servo_bench,
            &mut on.measured_bode,
        ];
        for (e, flag) in entries(store, tools).into_iter().zip(flags) {
            swatch(ui, e.color);
            ui.add_enabled_ui(e.available, |ui| {
                ui.checkbox(flag, e.label.as_str())
                    .on_hover_text(&e.hover)
                    .on_disabled_hover_text(&e.hover);
            });
        }
        if on != store.settings.overlays {
            out.push(Command::SetOverlays(on));
        }
        for (k, pin) in store.pins.iter().enumerate() {
            swatch(ui, pin.color);
            let mut visible = pin.visible;
            if ui
                .checkbox(&mut visible, format!("pin {}", pin.name))
                .on_hover_text(format!(
                    "pin: {}, dashed on the opening plots, load/speed and Bode",
                    pin.name
                ))
                .changed()
            {
                out.push(Command::ShowPin(k, visible));
            }
        }
    });
    out
}
