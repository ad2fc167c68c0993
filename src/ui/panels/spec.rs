//! The specification checklist (SPEC §11): value, requirement and a pass/fail badge per
//! item, updated with every result.

pub use crate::ui::command::LimitsAction;
pub use crate::ui::sheet_view::{SpecRow, SpecView};
use egui::{RichText, Ui};

use crate::analysis::{SpecLimits, Verdict};
use crate::palette;
use crate::ui::widgets::color;

fn verdict_color(ui: &Ui, verdict: Verdict) -> egui::Color32 {
    match verdict {
        Verdict::Pass => color(palette::PASS),
        Verdict::Fail => color(palette::FAIL),
        Verdict::NotComputed | Verdict::Info | Verdict::Declared | Verdict::Stated => {
            ui.visuals().weak_text_color()
        }
    }
}

/// Draws the checklist: per item its badge, its name (hover: definition, reading, why;
/// a click opens its "why": the definition, the reading, the figure that decides it, the
/// other readings and, once searched, what would make a failing item pass), its value
/// and its requirement.
pub fn spec_ui(ui: &mut Ui, view: &SpecView) {
    use egui::collapsing_header::CollapsingState;
    ui.label(&view.counts);
    for row in &view.rows {
        let text = match row.verdict {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::NotComputed => "pending",
            v => v.badge(),
        };
        let c = verdict_color(ui, row.verdict);
        let id = ui.make_persistent_id(("spec-why", row.id));
        let mut state = CollapsingState::load_with_default_open(ui.ctx(), id, false);
        ui.horizontal(|ui| {
            ui.add_sized(
                [58.0, 16.0],
                egui::Label::new(RichText::new(text).color(c).strong().monospace()),
            );
            ui.weak(if state.is_open() { "−" } else { "+" });
            let name = ui
                .add(egui::Button::new(RichText::new(&row.item).strong()).frame(false))
                .on_hover_text(&row.hover);
            if name.clicked() {
                state.toggle(ui);
            }
        });
        ui.horizontal(|ui| {
            ui.add_space(64.0);
            ui.vertical(|ui| {
                ui.label(RichText::new(&row.value).color(c));
                ui.label(RichText::new(&row.required).small().weak());
                if state.is_open() {
                    ui.label(RichText::new(&row.definition).small());
                    ui.label(RichText::new(&row.reading).small());
                    ui.label(RichText::new(&row.reason).small());
                    for (other, verdict) in &row.others {
                        ui.label(
                            RichText::new(format!("other reading, {other}"))
                                .small()
                                .color(verdict_color(ui, *verdict)),
                        );
                    }
                    if let Some(t) = &row.to_pass {
                        ui.label(RichText::new(t).small().strong());
                    }
                }
            });
        });
        state.store(ui.ctx());
        ui.add_space(2.0);
    }
}

/// The editor of the specification limits: every limit of the sheet with its unit; a
/// change that makes no sense (a band upside down) is named and not applied.
#[derive(Default)]
pub struct LimitsEditor {
    draft: Option<SpecLimits>,
    error: Option<String>,
}

impl LimitsEditor {
    /// The editor under the checklist; `limits` are the limits in force.
    pub fn ui(&mut self, ui: &mut Ui, limits: &SpecLimits) -> Option<LimitsAction> {
        let Self { draft, error } = self;
        let mut action = None;
        egui::CollapsingHeader::new("Limits (editable)")
            .id_salt("spec-limits")
            .default_open(false)
            .show(ui, |ui| {
                let d = draft.get_or_insert_with(|| limits.clone());
                let changed = limits_grid(ui, d);
                if changed {
                    match d.validate() {
                        Ok(()) => {
                            *error = None;
                            action = Some(LimitsAction::Apply(Box::new(d.clone())));
                        }
                        Err(e) => *error = Some(e.to_string()),
                    }
                }
                if let Some(e) = error.as_ref() {
                    ui.label(
                        RichText::new(format!("not applied: {e}")).color(crate::ui::widgets::ERROR),
                    );
                }
                ui.horizontal_wrapped(|ui| {
                    if ui.button("Reset to SPEC defaults").clicked() {
                        *d = SpecLimits::default();
                        *error = None;
                        action = Some(LimitsAction::Apply(Box::default()));
                    }
                    if ui.button("Save limits…").clicked() {
                        action = Some(LimitsAction::Save);
                    }
                    if ui.button("Load limits…").clicked() {
                        action = Some(LimitsAction::Load);
                    }
                });
            });
        if draft.as_ref().is_some_and(|d| d != limits) && error.is_none() {
            // The limits changed elsewhere (loaded, restored): show them.
            *draft = Some(limits.clone());
        }
        action
    }
}

/// The readings of SPEC §18 as combo boxes ("dead stroke reading", …): the study's by
/// default; a change is applied as new limits.
pub fn readings_ui(ui: &mut Ui, limits: &SpecLimits) -> Option<LimitsAction> {
    use crate::analysis::spec::readings::Reading;
    fn combo<R: Reading>(ui: &mut Ui, label: &str, value: &mut R) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            let l = ui.label(label);
            egui::ComboBox::from_id_salt(R::OPTION)
                .selected_text(value.key())
                .width(130.0)
                .show_ui(ui, |ui| {
                    for r in R::ALL {
                        changed |= ui
                            .selectable_value(value, *r, r.key())
                            .on_hover_text(r.label())
                            .changed();
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text(value.label());
        });
        changed
    }
    let mut d = limits.clone();
    let mut changed = false;
    egui::CollapsingHeader::new("Readings (SPEC §18)")
        .id_salt("spec-readings")
        .default_open(true)
        .show(ui, |ui| {
            changed |= combo(ui, "dead stroke reading", &mut d.dead_stroke_reading);
            changed |= combo(
                ui,
                "small amplitude reading",
                &mut d.small_amplitude_reading,
            );
            changed |= combo(ui, "reversibility reading", &mut d.reversibility_reading);
            ui.label(
                RichText::new("the source study's reading is the default; the others are shown under each item's \"why\"")
                    .small()
                    .weak(),
            );
        });
    changed.then(|| LimitsAction::Apply(Box::new(d)))
}

/// The declared items' editor (SPEC §18): per item its statement being typed; *State …*
/// applies it as new limits (`[declared.<id>]`), *Clear …* takes it back.
#[derive(Default)]
pub struct DeclaredEditor {
    drafts: std::collections::BTreeMap<&'static str, String>,
}

impl DeclaredEditor {
    /// Draws the editor; a statement made or cleared comes back as new limits.
    pub fn ui(&mut self, ui: &mut Ui, limits: &SpecLimits) -> Option<LimitsAction> {
        use crate::analysis::spec::declared::{DECLARED, Statement};
        let mut next = None;
        egui::CollapsingHeader::new("Declared items (SPEC §18)")
            .id_salt("spec-declared")
            .default_open(false)
            .show(ui, |ui| {
                ui.label(
                    RichText::new(
                        "not computable: each stays DECLARED until you state it, then STATED; \
                         never pass or fail, never counted by the Monte Carlo",
                    )
                    .small()
                    .weak(),
                );
                for (id, text, requirement) in DECLARED {
                    let heading =
                        ui.label(RichText::new(format!("{text} — {requirement}")).strong());
                    let stated = limits.declared.get(id);
                    let draft = self
                        .drafts
                        .entry(id)
                        .or_insert_with(|| stated.map(|s| s.text.clone()).unwrap_or_default());
                    ui.horizontal_wrapped(|ui| {
                        ui.add(
                            egui::TextEdit::singleline(draft)
                                .hint_text("the part, the test or the reference")
                                .desired_width(160.0),
                        )
                        .labelled_by(heading.id);
                        let text = draft.trim().to_string();
                        let state = ui.add_enabled(
                            !text.is_empty() && stated.is_none_or(|s| s.text != text),
                            egui::Button::new(format!("State {}", text_of(id))),
                        );
                        if state.clicked() {
                            let mut d = limits.clone();
                            let value = stated.and_then(|s| s.value);
                            let unit = stated.and_then(|s| s.unit.clone());
                            d.declared
                                .insert(id.to_string(), Statement { text, value, unit });
                            next = Some(LimitsAction::Apply(Box::new(d)));
                        }
                        if stated.is_some() && ui.button(format!("Clear {}", text_of(id))).clicked()
                        {
                            let mut d = limits.clone();
                            d.declared.remove(id);
                            draft.clear();
                            next = Some(LimitsAction::Apply(Box::new(d)));
                        }
                    });
                }
            });
        next
    }
}

/// The declared item's sheet text, for its buttons' labels.
fn text_of(id: &str) -> &'static str {
    crate::analysis::spec::declared::DECLARED
        .iter()
        .find(|d| d.0 == id)
        .map_or("", |d| d.1)
}

/// A limit that may be absent (L/min): a tick box, and its value while ticked, starting at
/// `start` in 0…`max`. True when it changed.
fn optional_limit(
    ui: &mut Ui,
    label: &str,
    hover: &str,
    value: &mut Option<f64>,
    (start, max): (f64, f64),
) -> bool {
    let mut on = value.is_some();
    let mut changed = ui.checkbox(&mut on, label).on_hover_text(hover).changed();
    if on {
        let q = value.get_or_insert(start);
        changed |= ui
            .add(egui::DragValue::new(q).range(0.0..=max).suffix(" L/min"))
            .changed();
    } else {
        *value = None;
    }
    ui.end_row();
    changed
}

/// A limit edited as a plain number: its label, its field, its unit.
type LimitRow = (&'static str, fn(&mut SpecLimits) -> &mut f64, &'static str);

/// The limits of the sheet's items, in the editor's order.
const LIMIT_ROWS: [LimitRow; 26] = [
    (
        "no-load speed min",
        |d| &mut d.no_load_speed_min_mm_s,
        " mm/s",
    ),
    (
        "no-load speed max",
        |d| &mut d.no_load_speed_max_mm_s,
        " mm/s",
    ),
    (
        "no-load speed target",
        |d| &mut d.no_load_speed_target_mm_s,
        " mm/s",
    ),
    ("dead stroke max", |d| &mut d.dead_stroke_max_mm, " mm"),
    (
        "dead band flow threshold",
        |d| &mut d.dead_stroke_threshold_pct,
        " % of max |Q_L|",
    ),
    (
        "dead band speed threshold",
        |d| &mut d.dead_stroke_speed_mm_s,
        " mm/s",
    ),
    (
        "mixability |Δv| max",
        |d| &mut d.mixability_max_mm_s,
        " mm/s",
    ),
    (
        "reversibility ext min",
        |d| &mut d.reversibility_extension_min_dan,
        " daN",
    ),
    (
        "reversibility ret min",
        |d| &mut d.reversibility_retraction_min_dan,
        " daN",
    ),
    (
        "small amplitude min",
        |d| &mut d.small_amplitude_min_pct,
        " %",
    ),
    (
        "small amplitude max",
        |d| &mut d.small_amplitude_max_pct,
        " %",
    ),
    (
        "internal leakage max",
        |d| &mut d.leakage_max_l_min,
        " L/min",
    ),
    (
        "seized consumption max",
        |d| &mut d.seized_consumption_max_l_min,
        " L/min",
    ),
    (
        "desync at the lever max",
        |d| &mut d.desync_lever_max_um,
        " µm",
    ),
    (
        "one-body reversibility ext min",
        |d| &mut d.one_body_reversibility_extension_min_dan,
        " daN",
    ),
    (
        "one-body reversibility ret min",
        |d| &mut d.one_body_reversibility_retraction_min_dan,
        " daN",
    ),
    ("oil temperature min", |d| &mut d.temperature_min_c, " °C"),
    ("oil temperature max", |d| &mut d.temperature_max_c, " °C"),
    (
        "one body failed: maximum load",
        |d| &mut d.one_body_max_load_dan,
        " daN",
    ),
    (
        "one body failed: speed ratio min",
        |d| &mut d.one_body_speed_ratio_min,
        "",
    ),
    (
        "one body failed: speed ratio max",
        |d| &mut d.one_body_speed_ratio_max,
        "",
    ),
    ("end stops' rating", |d| &mut d.end_stop_rating_dan, " daN"),
    ("pump flow", |d| &mut d.pump_flow_l_min, " L/min"),
    (
        "speed left each other servo min",
        |d| &mut d.pump_speed_min_mm_s,
        " mm/s",
    ),
    ("input load max", |d| &mut d.input_load_max_n, " N"),
    ("%pilot min", |d| &mut d.pilot_min_pct, " %"),
];

/// The shop's manufacturing rules (SPEC §16), edited with the limits.
const MANUFACTURING_ROWS: [LimitRow; 4] = [
    (
        "sharp edge: radius max",
        |d| &mut d.manufacturing.sharp_edge_max_um,
        " µm",
    ),
    (
        "lapping clearance min",
        |d| &mut d.manufacturing.lapping_clearance_min_um,
        " µm",
    ),
    (
        "lapping clearance max",
        |d| &mut d.manufacturing.lapping_clearance_max_um,
        " µm",
    ),
    (
        "restriction diameter step",
        |d| &mut d.manufacturing.restriction_step_mm,
        " mm",
    ),
];

/// One number row of the grid, labelled for the accessibility tree; true when changed.
fn number_row(ui: &mut Ui, label: &str, v: &mut f64, unit: &str) -> bool {
    let l = ui.label(label);
    let changed = ui
        .add(
            egui::DragValue::new(v)
                .speed(0.1)
                .suffix(unit)
                .max_decimals(3),
        )
        .labelled_by(l.id)
        .changed();
    ui.end_row();
    changed
}

/// The editable limits' grid, one row per limit with its unit; true when one changed.
fn limits_grid(ui: &mut Ui, d: &mut SpecLimits) -> bool {
    let mut changed = false;
    egui::Grid::new("limits-grid")
        .num_columns(2)
        .show(ui, |ui| {
            for (label, field, unit) in LIMIT_ROWS {
                changed |= number_row(ui, label, field(d), unit);
            }
            ui.strong("manufacturing rules (warnings)");
            ui.end_row();
            for (label, field, unit) in MANUFACTURING_ROWS {
                changed |= number_row(ui, label, field(d), unit);
            }
            let l = ui.label("servos per pump");
            changed |= ui
                .add(egui::DragValue::new(&mut d.servos_per_pump).range(2..=20))
                .labelled_by(l.id)
                .changed();
            ui.end_row();
            let l = ui.label("slots per edge max");
            changed |= ui
                .add(egui::DragValue::new(&mut d.manufacturing.slot_count_max).range(1..=16))
                .labelled_by(l.id)
                .changed();
            ui.end_row();
            let l = ui.label("bodies");
            changed |= ui
                .add(egui::DragValue::new(&mut d.bodies).range(1..=4))
                .labelled_by(l.id)
                .on_hover_text("bodies of the tandem jack the 2-body items add up")
                .changed();
            ui.end_row();
            changed |= optional_limit(
                ui,
                "seized consumption measured",
                "the pump budget takes the bench's figure in place of the computed \
                 seized consumption (the study's §4.5.2: 4.7 L/min at σ 1.25 mm)",
                &mut d.seized_consumption_measured_l_min,
                (4.7, 20.0),
            );
            changed |= optional_limit(
                ui,
                "rated flow min",
                "a limit on Q_N at 70 bar; without one the row is INFO (the catalogue \
                 figure)",
                &mut d.rated_flow_min_l_min,
                (5.0, 100.0),
            );
        });
    changed
}
