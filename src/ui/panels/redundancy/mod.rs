//! The Redundancy tab (SPEC §13): the tandem of two bodies on one rod and its degraded
//! modes. A mode selector (nominal tandem · body 1 lost · body 2 lost · main spool
//! seized at X_s), the desynchronisation slider (body 2's offset δ) and body 2's own
//! values; the plots and figures of the mode; the two-stage schematic at the cursor.
//! Everything shown comes from the recompute worker (stage 1 of the workflow); this
//! panel only edits the design and its own settings.

pub mod plots;

use egui::{CollapsingHeader, Layout, RichText, Ui, vec2};

use crate::analysis::SpecLimits;
use crate::analysis::redundancy::Redundancy;
use crate::design::{
    BackupSection, Body2Section, Design, EdgesOverride, FlowOverride, RestrictionOverride,
    SupplyOverride, TandemSection, ValidationErrors, ranges,
};
use crate::ui::drawings;
use crate::ui::widgets::{ERROR, Fields, WARNING, slider};
use crate::units::{m_s_to_mm_s, m3_s_to_l_min, mm_to_m, n_to_dan};

pub use crate::ui::redundancy::{Mode, RedundancySettings};

/// What the tab reads besides the design.
pub struct RedundancyInputs<'a> {
    /// The last redundancy result (of the last valid design, or of an earlier one while
    /// the redundancy stage computes).
    pub redundancy: Option<&'a Redundancy>,
    /// `redundancy` is of the shown design (else it is drawn greyed).
    pub current: bool,
    /// Why the last redundancy analysis failed.
    pub message: Option<&'a str>,
    /// The spec limits in force.
    pub limits: &'a SpecLimits,
    /// Validation errors of the design.
    pub errors: Option<&'a ValidationErrors>,
    /// Cursor opening (% of x_max).
    pub cursor_pct: f64,
}

/// The tab: its mode, δ and body 2's values as intents (a new design, new settings), the
/// hovered opening.
#[must_use]
pub fn panel(
    ui: &mut Ui,
    store: &crate::ui::app::Store,
    height: f32,
) -> Vec<crate::ui::app::Command> {
    use crate::ui::app::Command;
    let results = store.results.as_ref();
    let inputs = RedundancyInputs {
        redundancy: results.and_then(|r| r.redundancy.as_ref()).map(|(_, r)| r),
        current: results
            .and_then(crate::ui::app::Results::current_redundancy)
            .is_some(),
        message: store.redundancy_message.as_deref(),
        limits: &store.settings.limits,
        errors: store.errors.as_ref(),
        cursor_pct: store.cursor_pct,
    };
    let (settings, (design, hovered)) = super::edited(&store.settings.redundancy, |settings| {
        super::edited(&store.design, |design| {
            ui_edit(ui, settings, design, &inputs, height)
        })
    });
    let mut out = Vec::new();
    out.extend(settings.map(Command::SetRedundancy));
    out.extend(design.map(|d| Command::SetDesign(Box::new(d))));
    out.extend(hovered.map(Command::Hover));
    out
}

/// Draws the tab; edits `design` (δ, body 2) and `settings` in place. Returns the hovered
/// opening (% of x_max).
fn ui_edit(
    ui: &mut Ui,
    settings: &mut RedundancySettings,
    design: &mut Design,
    inputs: &RedundancyInputs<'_>,
    height: f32,
) -> Option<f64> {
    let fields = Fields {
        errors: inputs.errors,
        invalid: None,
    };
    let x_max_mm = design.stroke.x_max_mm;
    ui.horizontal_wrapped(|ui| {
        ui.label("mode");
        for (mode, label) in Mode::ALL {
            ui.selectable_value(&mut settings.mode, mode, label);
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().slider_width = 180.0;
        desync_ui(ui, design, &fields);
        if settings.mode == Mode::Seized {
            let mut x_s = settings.seized_mm.unwrap_or(x_max_mm);
            let r = ui
                .add(
                    egui::Slider::new(&mut x_s, -x_max_mm..=x_max_mm)
                        .text("seized at X_s")
                        .suffix(" mm")
                        .max_decimals(4),
                )
                .on_hover_text(
                    "Main-spool position at which it seized in its back-up spool (±x_max; default +x_max)",
                );
            if r.changed() {
                settings.seized_mm = Some(x_s);
            }
        }
    });
    if let Some(m) = inputs.message {
        ui.label(RichText::new(m).color(crate::ui::widgets::ERROR));
    }
    let Some(r) = inputs.redundancy else {
        ui.weak("no redundancy result yet");
        return None;
    };
    if !inputs.current {
        ui.weak(
            "computing the redundancy analysis of this design: showing the previous one, greyed",
        );
        ui.multiply_opacity(0.45);
    }
    summary_ui(ui, settings, r, inputs.limits);
    ui.separator();
    let mut hovered = None;
    let plot_w = (ui.available_width() * 0.66).max(300.0);
    let h = ui.available_height().min(height).max(320.0);
    ui.horizontal_top(|ui| {
        ui.allocate_ui_with_layout(vec2(plot_w, h), Layout::top_down(egui::Align::Min), |ui| {
            let half = ((h - 16.0) / 2.0).max(150.0);
            let cursor = inputs.cursor_pct;
            hovered = match settings.mode {
                Mode::Tandem => {
                    let hov = plots::tandem_speed_ui(ui, r, x_max_mm, cursor, half);
                    plots::fight_ui(ui, r, half);
                    hov
                }
                Mode::Body1Lost | Mode::Body2Lost => {
                    let k = usize::from(settings.mode == Mode::Body2Lost);
                    let hov = plots::lost_speed_ui(ui, r, k, x_max_mm, cursor, half);
                    plots::lost_load_speed_ui(ui, r, k, inputs.limits, half);
                    hov
                }
                Mode::Seized => plots::seized_speed_ui(ui, r, x_max_mm, cursor, h - 8.0),
            };
        });
        ui.vertical(|ui| {
            egui::ScrollArea::vertical()
                .id_salt("redundancy-side")
                .show(ui, |ui| {
                    schematic_ui(ui, settings, design, r, inputs.cursor_pct);
                    ui.separator();
                    body2_ui(ui, design, &fields);
                });
        });
    });
    hovered
}

/// The desynchronisation slider: body 2's valve sees `X + δ`.
fn desync_ui(ui: &mut Ui, design: &mut Design, fields: &Fields<'_>) {
    let mut delta = design.desync_um();
    if slider(
        ui,
        "δ body 2 offset",
        &mut delta,
        &ranges::DESYNC_UM,
        "tandem.desync_um",
        fields,
        "Desynchronisation at the spool: body 2's valve sees X + δ (SPEC §13, E15)",
    ) {
        design
            .tandem
            .get_or_insert_with(TandemSection::default)
            .desync_um = delta;
    }
}

fn summary_ui(ui: &mut Ui, settings: &RedundancySettings, r: &Redundancy, limits: &SpecLimits) {
    let (ext, ret) = r.no_load_speed_m_s;
    match settings.mode {
        Mode::Tandem => {
            let single = (
                r.single_speed_m_s.last().copied().unwrap_or(f64::NAN),
                -r.single_speed_m_s.first().copied().unwrap_or(f64::NAN),
            );
            let desync = r.desync_lever_m.map_or_else(
                || "— (a body has no zero-force opening)".to_string(),
                |d| format!("{:.1} µm", d * 1e6),
            );
            ui.label(format!(
                "desynchronisation at the lever {desync} (limit ≤ {:.0} µm) · fight force at δ = {:.1} µm: {}",
                limits.desync_lever_max_um,
                r.desync_m * 1e6,
                r.fight
                    .map_or_else(|| "—".to_string(), |f| format!("{:.1} N", f.fight_n)),
            ));
            ui.label(format!(
                "no-load speed, extension / retraction: tandem {:.2} / {:.2} mm/s · one body alone {:.2} / {:.2} mm/s",
                m_s_to_mm_s(ext),
                m_s_to_mm_s(ret),
                m_s_to_mm_s(single.0),
                m_s_to_mm_s(single.1),
            ));
        }
        Mode::Body1Lost | Mode::Body2Lost => {
            let k = usize::from(settings.mode == Mode::Body2Lost);
            let lost = &r.lost[k];
            // The sheet's reading of the reversibility load (SPEC §18).
            let (fe, fr) = lost.reversibility.read(limits.reversibility_reading);
            ui.label(format!(
                "body {} lost: body {} drives the rod against both bodies' seals",
                k + 1,
                2 - k
            ));
            ui.label(format!(
                "no-load speed, extension / retraction {:.2} / {:.2} mm/s · reversibility {:.1} / {:.1} daN, {} (limits ≥ {:.0} / {:.0} daN, the study's per-body halves)",
                m_s_to_mm_s(lost.no_load_speed_m_s.0),
                m_s_to_mm_s(lost.no_load_speed_m_s.1),
                n_to_dan(fe),
                n_to_dan(fr),
                {
                    use crate::analysis::spec::readings::Reading as _;
                    limits.reversibility_reading.label()
                },
                limits.one_body_reversibility_extension_min_dan,
                limits.one_body_reversibility_retraction_min_dan,
            ));
        }
        Mode::Seized => {
            let s = &r.seized;
            let c = &r.seized_consumption;
            ui.label(format!(
                "seized at X_s = {:.3} mm · speed at +x_max / −x_max {:.2} / {:.2} mm/s · pilot force {:.1} N at the spool, {:.1} N at the lever",
                s.seized_at_m * 1e3,
                m_s_to_mm_s(s.no_load_speed_m_s.0),
                m_s_to_mm_s(s.no_load_speed_m_s.1),
                s.pilot_force_spool_n,
                s.pilot_force_lever_n,
            ));
            ui.label(format!(
                "seized consumption: case 3 {:.3} · case 4 {:.3} · mean {:.3} L/min (limit ≤ {:.1}); closed formula (SPEC §10) {:.3} L/min",
                m3_s_to_l_min(c.case3_m3_s),
                m3_s_to_l_min(c.case4_m3_s),
                m3_s_to_l_min(c.mean_m3_s),
                limits.seized_consumption_max_l_min,
                m3_s_to_l_min(c.simplified_m3_s),
            ));
            if !s.null_exists {
                // As the `degraded` command says it: held in the stalled band, or not at all.
                let held = if s.stalled.iter().any(|&b| b) {
                    "though it can be held in the stalled band"
                } else {
                    "nor be stopped: stalled nowhere"
                };
                ui.label(
                    RichText::new(format!(
                        "finding: the degraded loop has no null — the servo can only run one way with the spool seized here, {held}"
                    ))
                    .color(ERROR),
                );
            }
        }
    }
    if r.backup_assumed && settings.mode == Mode::Seized {
        ui.label(
            RichText::new(
                "the design has no back-up stage: the SPEC §13 defaults are assumed (250 µm overlaps, 8 µm clearance, 50 N + 10 N/mm spring box)",
            )
            .color(WARNING),
        );
    }
}

/// The main spool, back-up spool and sleeve at the cursor: both stages' openings.
fn schematic_ui(
    ui: &mut Ui,
    settings: &RedundancySettings,
    design: &Design,
    r: &Redundancy,
    cursor_pct: f64,
) {
    ui.label(RichText::new("Two-stage valve at the cursor").strong());
    let x_main_m = cursor_pct / 100.0 * mm_to_m(design.stroke.x_max_mm);
    let y_m = if settings.mode == Mode::Seized {
        interpolate(&r.seized.main_spool_m, &r.seized.backup_m, x_main_m)
    } else {
        0.0
    };
    let backup = design.backup.clone().unwrap_or_default();
    drawings::two_stage_ui(
        ui,
        (design.edges.overlap_um, design.edges.radius_um),
        (backup.overlap_um, backup.radius_um),
        x_main_m * 1e6,
        y_m * 1e6,
    );
}

/// Linear interpolation of `ys(xs)` at `x` (clamped to the ends); `xs` increasing.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    let k = xs[..n].partition_point(|v| *v < x);
    if k == 0 {
        return ys[0];
    }
    if k >= n {
        return ys[n - 1];
    }
    let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    ys[k - 1] + t * (ys[k] - ys[k - 1])
}

/// Body 2's own values: each table overridden or body 1's.
fn body2_ui(ui: &mut Ui, design: &mut Design, fields: &Fields<'_>) {
    let body1 = design.clone();
    let mut b2 = design
        .tandem
        .as_ref()
        .and_then(|t| t.body2.clone())
        .unwrap_or_default();
    let mut changed = false;
    CollapsingHeader::new("Body 2 (its own circuit)")
        .default_open(true)
        .show(ui, |ui| {
            ui.weak("each table not overridden is body 1's");
            changed |= override_ui(ui, "own edges", &mut b2.edges, || EdgesOverride {
                overlap_um: Some(body1.edges.overlap_um),
                radius_um: Some(body1.edges.radius_um),
                diametral_clearance_um: Some(body1.edges.diametral_clearance_um),
            });
            if let Some(e) = &mut b2.edges {
                changed |= edges_override_ui(ui, e, &body1, fields);
            }
            changed |= override_ui(ui, "own flow", &mut b2.flow, || FlowOverride {
                cq: Some(body1.flow.cq),
                lambda_t: Some(body1.flow.lambda_t),
            });
            if let Some(f) = &mut b2.flow {
                changed |= opt_param(
                    ui,
                    "body 2 C_q",
                    &mut f.cq,
                    body1.flow.cq,
                    &ranges::CQ,
                    "flow.cq",
                    fields,
                );
                changed |= opt_param(
                    ui,
                    "body 2 λ_t",
                    &mut f.lambda_t,
                    body1.flow.lambda_t,
                    &ranges::LAMBDA_T,
                    "flow.lambda_t",
                    fields,
                );
            }
            changed |= override_ui(ui, "own restriction", &mut b2.restriction, || {
                RestrictionOverride {
                    enabled: Some(body1.restriction.enabled),
                    diameter_mm: Some(body1.restriction.diameter_mm),
                }
            });
            if let Some(rs) = &mut b2.restriction {
                let mut on = rs.enabled.unwrap_or(body1.restriction.enabled);
                if ui.checkbox(&mut on, "body 2 restriction fitted").changed() {
                    rs.enabled = Some(on);
                    changed = true;
                }
                changed |= opt_param(
                    ui,
                    "body 2 diameter σ",
                    &mut rs.diameter_mm,
                    body1.restriction.diameter_mm,
                    &ranges::DIAMETER_MM,
                    "restriction.diameter_mm",
                    fields,
                );
            }
            changed |= override_ui(ui, "own supply", &mut b2.supply, || SupplyOverride {
                supply_bar: Some(body1.supply.supply_bar),
                return_bar: Some(body1.supply.return_bar),
            });
            if let Some(s) = &mut b2.supply {
                changed |= opt_param(
                    ui,
                    "body 2 supply",
                    &mut s.supply_bar,
                    body1.supply.supply_bar,
                    &ranges::SUPPLY_BAR,
                    "supply.supply_bar",
                    fields,
                );
                changed |= opt_param(
                    ui,
                    "body 2 return",
                    &mut s.return_bar,
                    body1.supply.return_bar,
                    &ranges::RETURN_BAR,
                    "supply.return_bar",
                    fields,
                );
            }
        });
    if changed {
        let t = design.tandem.get_or_insert_with(TandemSection::default);
        t.body2 = (b2 != Body2Section::default()).then_some(b2);
    }
}

/// A checkbox that creates (from body 1's values) or drops one override table.
fn override_ui<T>(
    ui: &mut Ui,
    label: &str,
    table: &mut Option<T>,
    start: impl FnOnce() -> T,
) -> bool {
    let mut on = table.is_some();
    if ui
        .checkbox(&mut on, label)
        .on_hover_text("body 2 gets its own values of this table (starting from body 1's)")
        .changed()
    {
        *table = on.then(start);
        return true;
    }
    false
}

/// A body-2 slider of an optional key (absent: body 1's value).
fn opt_param(
    ui: &mut Ui,
    label: &str,
    value: &mut Option<f64>,
    body1: f64,
    range: &ranges::Range,
    key: &str,
    fields: &Fields<'_>,
) -> bool {
    let mut v = value.unwrap_or(body1);
    let changed = slider(
        ui,
        label,
        &mut v,
        range,
        &format!("tandem.body2.{key}"),
        fields,
        &format!("Body 2's {key} (body 1: {body1})"),
    );
    if changed {
        *value = Some(v);
    }
    changed
}

fn edges_override_ui(
    ui: &mut Ui,
    e: &mut EdgesOverride,
    body1: &Design,
    fields: &Fields<'_>,
) -> bool {
    let mut changed = false;
    let mut u = e.overlap_um.unwrap_or(body1.edges.overlap_um);
    let mut rad = e.radius_um.unwrap_or(body1.edges.radius_um);
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        changed |= slider(
            ui,
            &format!("body 2 overlap {letter}"),
            &mut u[i],
            &ranges::OVERLAP_UM,
            &format!("tandem.body2.edges.overlap_um[{i}]"),
            fields,
            &format!("Body 2's effective overlap of edge {letter}"),
        );
    }
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        changed |= slider(
            ui,
            &format!("body 2 radius {letter}"),
            &mut rad[i],
            &ranges::RADIUS_UM,
            &format!("tandem.body2.edges.radius_um[{i}]"),
            fields,
            &format!("Body 2's rounded-edge radius of edge {letter}"),
        );
    }
    if changed {
        e.overlap_um = Some(u);
        e.radius_um = Some(rad);
    }
    changed |= opt_param(
        ui,
        "body 2 clearance",
        &mut e.diametral_clearance_um,
        body1.edges.diametral_clearance_um,
        &ranges::CLEARANCE_UM,
        "edges.diametral_clearance_um",
        fields,
    );
    changed
}

/// The design panel's back-up stage section (SPEC §13, E14): the safety stage of the
/// two-stage valve and its spring box.
pub fn backup_ui(ui: &mut Ui, design: &mut Design, fields: &Fields<'_>) {
    let mut on = design.backup.is_some();
    if ui
        .checkbox(&mut on, "two-stage valve (back-up stage)")
        .on_hover_text(
            "The main spool runs in a back-up spool that can move in the sleeve against a spring box, so that a seized main spool leaves the pilot in control (SPEC §13)",
        )
        .changed()
    {
        design.backup = on.then(BackupSection::default);
    }
    let x_max_mm = design.stroke.x_max_mm;
    let Some(b) = &mut design.backup else {
        ui.weak("single-stage valve: the seized modes assume the SPEC §13 defaults");
        return;
    };
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        slider(
            ui,
            &format!("safety overlap {letter}"),
            &mut b.overlap_um[i],
            &ranges::BACKUP_OVERLAP_UM,
            &format!("backup.overlap_um[{i}]"),
            fields,
            &format!(
                "Safety-stage overlap of edge {letter} (back-up spool in the sleeve); at least the primary overlap"
            ),
        );
    }
    let mut r = b.radius_um[0];
    if slider(
        ui,
        "safety radius (all)",
        &mut r,
        &ranges::RADIUS_UM,
        "backup.radius_um[0]",
        fields,
        "Rounded-edge radius of the four safety-stage edges",
    ) {
        b.radius_um = [r; 4];
    }
    slider(
        ui,
        "safety clearance",
        &mut b.diametral_clearance_um,
        &ranges::CLEARANCE_UM,
        "backup.diametral_clearance_um",
        fields,
        "Back-up spool / sleeve diametral clearance: its leakage adds to the nominal leakage",
    );
    let mut own_stroke = b.stroke_mm.is_some();
    if ui
        .checkbox(&mut own_stroke, "own back-up stroke (else 2·x_max)")
        .changed()
    {
        b.stroke_mm = own_stroke.then_some(2.0 * x_max_mm);
    }
    if let Some(y) = &mut b.stroke_mm {
        slider(
            ui,
            "back-up stroke Y_max",
            y,
            &ranges::BACKUP_STROKE_MM,
            "backup.stroke_mm",
            fields,
            "Stroke of the back-up spool in the sleeve",
        );
    }
    slider(
        ui,
        "spring preload (assumption)",
        &mut b.spring_preload_n,
        &ranges::SPRING_PRELOAD_N,
        "backup.spring_preload_n",
        fields,
        "Spring box preload: an assumption unless measured",
    );
    slider(
        ui,
        "spring rate (assumption)",
        &mut b.spring_rate_n_per_mm,
        &ranges::SPRING_RATE_N_PER_MM,
        "backup.spring_rate_n_per_mm",
        fields,
        "Spring box rate: an assumption unless measured",
    );
}

#[cfg(test)]
mod tests {
    use super::interpolate;

    #[test]
    fn interpolation_clamps_and_is_linear() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 10.0, 30.0];
        assert!((interpolate(&xs, &ys, 2.0) - 20.0).abs() < 1e-12);
        assert!((interpolate(&xs, &ys, -1.0)).abs() < 1e-12);
        assert!((interpolate(&xs, &ys, 9.0) - 30.0).abs() < 1e-12);
    }
}
