//! The design panel (left): every design parameter, grouped and collapsible, with units,
//! typed values, error lines, the live slot drawing and the spool/sleeve schematic.

pub use crate::ui::store::DesignPanel;
use egui::{CollapsingHeader, RichText, Ui};

use crate::analysis::Figures;
use crate::analysis::statics::jack_sizing::JackCheck;
use crate::design::{Design, EdgeIndex, Field, Param, ValidationErrors, ranges};
use crate::model::closed_loop::ModelKind;
use crate::model::fluid::{density_at, temperature_for_viscosity_c, walther_viscosity_cst};
use crate::model::jack::JackSizingError;
use crate::ui::drawings;

use crate::ui::widgets::{ERROR, Fields, key_error_line, param, param_as, param_u32, slider};

/// What the panel shows besides the design.
pub struct PanelInputs<'a> {
    /// Validation errors of the design, if any.
    pub errors: Option<&'a ValidationErrors>,
    /// Figures of the last valid result (for %pilot and friends).
    pub figures: Option<&'a Figures>,
    /// The design of that result (a button that applies a figure needs it current).
    pub figures_design: Option<&'a Design>,
    /// Cursor opening (% of x_max) for the schematic.
    pub cursor_pct: f64,
    /// The invalid parts of the sliders' ranges (of this design or, while the worker
    /// computes them, of the previous one).
    pub marks: Option<&'a crate::ui::recompute::Marks>,
    /// The model of the last valid design, for the drawings' open part.
    pub servo: Option<&'a crate::model::Servo>,
    /// The manufacturing rules that design breaks (SPEC §16).
    pub warnings: &'a [crate::analysis::spec::manufacturing::RuleWarning],
    /// That design's jack against the spec (SPEC §17, E19).
    pub jack: Option<
        &'a Result<
            crate::analysis::statics::jack_sizing::JackCheck,
            crate::model::jack::JackSizingError,
        >,
    >,
}

/// The design panel of the store's design: the edits as intents (a new design, the
/// panel's options), the errors, marks and figures of the store's results.
#[must_use]
pub fn design_panel(ui: &mut Ui, store: &crate::ui::app::Store) -> Vec<crate::ui::app::Command> {
    use crate::ui::app::Command;
    let inputs = PanelInputs {
        errors: store.errors.as_ref(),
        figures: store.results.as_ref().map(|r| &r.analysis.figures),
        figures_design: store.results.as_ref().map(|r| &r.design),
        cursor_pct: store.cursor_pct,
        marks: store.marks.as_deref(),
        servo: store.results.as_ref().map(|r| &r.servo),
        warnings: &store.manufacturing_warnings,
        jack: store.jack_check.as_ref(),
    };
    let (panel, (design, ())) = super::edited(&store.settings.panel, |panel| {
        super::edited(&store.design, |design| panel.ui(ui, design, &inputs))
    });
    let mut out = Vec::new();
    out.extend(panel.map(Command::SetDesignPanel));
    out.extend(design.map(|d| Command::SetDesign(Box::new(d))));
    out
}

impl DesignPanel {
    /// Draws the panel; edits `design` in place.
    fn ui(&mut self, ui: &mut Ui, design: &mut Design, inputs: &PanelInputs<'_>) {
        let Self { lock_radii } = self;
        let fields = Fields {
            errors: inputs.errors,
            invalid: inputs.marks,
        };
        let errors = &fields;
        ui.spacing_mut().slider_width = 150.0;
        ui.horizontal(|ui| {
            let label = ui.label("Design name");
            ui.text_edit_singleline(&mut design.name)
                .labelled_by(label.id);
        });
        key_error_line(ui, Field::Name.into(), errors);
        // Always one line, so that nothing below moves when a value turns invalid.
        match inputs.errors {
            Some(e) => ui.label(
                RichText::new(format!(
                    "{} invalid value(s): curves show the last valid design",
                    e.0.len()
                ))
                .color(ERROR),
            ),
            None => ui.weak("all values valid · red under a slider: values that make no valve"),
        };
        manufacturing_ui(ui, inputs.warnings);

        CollapsingHeader::new("Slot")
            .default_open(true)
            .show(ui, |ui| {
                slot_ui(
                    ui,
                    design,
                    errors,
                    drawings::Cursor {
                        pct: inputs.cursor_pct,
                        servo: inputs.servo,
                    },
                );
            });
        CollapsingHeader::new("Adapted valve (chamber 2)")
            .default_open(false)
            .show(ui, |ui| {
                let current = inputs
                    .figures
                    .filter(|_| inputs.figures_design == Some(&*design));
                super::chamber2::ui(ui, design, errors, inputs.figures, current);
            });
        CollapsingHeader::new("Edges")
            .default_open(true)
            .show(ui, |ui| {
                edges_ui(ui, design, errors, lock_radii, inputs.cursor_pct);
            });
        CollapsingHeader::new("Restriction")
            .default_open(true)
            .show(ui, |ui| restriction_ui(ui, design, errors, inputs.figures));
        CollapsingHeader::new("Fluid")
            .default_open(false)
            .show(ui, |ui| fluid_ui(ui, design, errors));
        CollapsingHeader::new("Supply")
            .default_open(false)
            .show(ui, |ui| supply_ui(ui, design, errors));
        CollapsingHeader::new("Flow constants")
            .default_open(false)
            .show(ui, |ui| flow_constants_ui(ui, design, errors));
        CollapsingHeader::new("Stroke and lever")
            .default_open(false)
            .show(ui, |ui| stroke_ui(ui, design, errors));
        CollapsingHeader::new("Input load (assumptions, E22)")
            .default_open(false)
            .show(ui, |ui| super::assumptions::input_load_ui(ui, design));
        CollapsingHeader::new("Back-up stage")
            .default_open(false)
            .show(ui, |ui| {
                crate::ui::panels::redundancy::backup_ui(ui, design, errors);
            });
        CollapsingHeader::new("Closed loop")
            .default_open(false)
            .show(ui, |ui| dynamics_ui(ui, design, errors));
        CollapsingHeader::new("Jack (one body)")
            .default_open(false)
            .show(ui, |ui| jack_ui(ui, design, errors, inputs.jack));
    }
}

/// The Restriction section: fitted or not, its bore, its own C_q (else the edges'),
/// and what the last result says of it (`figures`): %pilot, its flow alone.
fn restriction_ui(
    ui: &mut Ui,
    design: &mut Design,
    errors: &Fields<'_>,
    figures: Option<&Figures>,
) {
    ui.checkbox(&mut design.restriction.enabled, "restriction fitted")
        .on_hover_text("Flow-limiting orifice upstream of the supply port (SPEC §5)");
    ui.add_enabled_ui(design.restriction.enabled, |ui| {
        param(
            ui,
            Param::DiameterMm,
            &mut design.restriction.diameter_mm,
            errors,
            "Restriction bore diameter",
        );
        let mut own = design.restriction.cq.is_some();
        if ui
            .checkbox(&mut own, "own C_q (else the edges' flow C_q)")
            .on_hover_text(
                "The restriction's limit flow coefficient from its own flow test (SPEC §5)",
            )
            .changed()
        {
            design.restriction.cq = own.then_some(design.flow.cq);
        }
        if let Some(cq) = design.restriction.cq.as_mut() {
            slider(
                ui,
                "restriction C_q",
                cq,
                &ranges::CQ,
                "restriction.cq",
                errors,
                "Limit flow coefficient of the restriction alone",
            );
        }
    });
    let pilot = figures.and_then(|f| f.pct_pilot);
    ui.label(match pilot {
        Some(p) => format!("%pilot (slot area = πσ²/4, E11): {p:.1} %"),
        None => "%pilot: no restriction".to_string(),
    });
    if let Some(q) = figures.and_then(|f| f.restriction_flow_m3_s) {
        ui.label(format!(
            "restriction alone at supply pressure: {:.3} L/min",
            crate::units::m3_s_to_l_min(q)
        ));
    }
}

/// The Supply section: the supply and return pressures.
fn supply_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    param(
        ui,
        Param::SupplyBar,
        &mut design.supply.supply_bar,
        errors,
        "Supply pressure upstream of the restriction (gauge)",
    );
    param(
        ui,
        Param::ReturnBar,
        &mut design.supply.return_bar,
        errors,
        "Return pressure (gauge)",
    );
}

/// The Flow constants section: the limit flow coefficient and the transition number.
fn flow_constants_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    param(
        ui,
        Param::Cq,
        &mut design.flow.cq,
        errors,
        "Limit flow coefficient (turbulent)",
    );
    param(
        ui,
        Param::LambdaT,
        &mut design.flow.lambda_t,
        errors,
        "Transition flow number (laminar-turbulent)",
    );
}

/// The Stroke and lever section: the maximum opening and the lever ratio.
fn stroke_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    param(
        ui,
        Param::XMaxMm,
        &mut design.stroke.x_max_mm,
        errors,
        "Maximum spool opening",
    );
    param(
        ui,
        Param::LeverRatio,
        &mut design.stroke.lever_ratio,
        errors,
        "Lever travel per spool travel",
    );
}

/// The Jack section: one body's areas, frictions and load, and the jack's check
/// against the spec (`jack`, of the last valid design).
fn jack_ui(
    ui: &mut Ui,
    design: &mut Design,
    errors: &Fields<'_>,
    jack: Option<&Result<JackCheck, JackSizingError>>,
) {
    param(
        ui,
        Param::S1Mm2,
        &mut design.jack.s1_mm2,
        errors,
        "Extension (large) chamber area",
    );
    param(
        ui,
        Param::S2Mm2,
        &mut design.jack.s2_mm2,
        errors,
        "Retraction (small) chamber area",
    );
    param(
        ui,
        Param::FrictionExtN,
        &mut design.jack.friction_ext_n,
        errors,
        "Seal friction opposing extension",
    );
    param(
        ui,
        Param::FrictionRetN,
        &mut design.jack.friction_ret_n,
        errors,
        "Seal friction opposing retraction",
    );
    param(
        ui,
        Param::LoadN,
        &mut design.jack.load_n,
        errors,
        "External load, positive opposes extension",
    );
    if let Some(j) = jack {
        super::jack_check::ui(ui, j);
    }
}

/// The Slot section: its shape (rectangular, trapezoid or profile), its count and
/// dimensions, the derived b and S_max, and the live slot drawing at `cursor`.
fn slot_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>, cursor: drawings::Cursor<'_>) {
    if design.slot.chamber2.is_some() {
        ui.weak("chamber 1's slot (edges a, b); chamber 2's is under Adapted valve");
    }
    let profile = design.slot.profile_mm.is_some();
    let rectangular = !profile && design.slot.large_base_mm == Some(design.slot.small_base_mm);
    slot_shape_ui(ui, design, rectangular, profile);
    if profile {
        param_u32(
            ui,
            Param::SlotCount,
            &mut design.slot.count,
            errors,
            "Identical slots per edge",
        );
        crate::ui::panels::profile::profile_ui(ui, design, errors, cursor);
        ui.label(format!(
            "h = {:.3} mm, S_max = {:.3} mm²",
            design.slot.length_mm,
            design.full_open_area_mm2()
        ));
        return;
    }
    param_u32(
        ui,
        Param::SlotCount,
        &mut design.slot.count,
        errors,
        "Identical slots per edge",
    );
    if rectangular {
        if param_as(
            ui,
            Param::SmallBaseMm,
            "slot width a",
            &mut design.slot.small_base_mm,
            errors,
            "Width of the rectangular slot",
        ) {
            design.slot.large_base_mm = Some(design.slot.small_base_mm);
        }
    } else {
        trapezoid_ui(ui, design, errors);
    }
    param(
        ui,
        Param::LengthMm,
        &mut design.slot.length_mm,
        errors,
        "Slot length along the stroke",
    );
    ui.label(format!(
        "b = {:.3} mm, S_max = {:.3} mm²",
        design.large_base_mm(),
        design.full_open_area_mm2()
    ));
    drawings::slot_ui(ui, design, cursor);
}

/// The slot's three shapes as a choice; a change keeps what it can of the old shape.
/// `rectangular` and `profile` tell the current shape (neither: a trapezoid).
fn slot_shape_ui(ui: &mut Ui, design: &mut Design, rectangular: bool, profile: bool) {
    ui.horizontal(|ui| {
        if ui.selectable_label(rectangular, "rectangular").clicked() && !rectangular {
            // From a profile: its first width (and its length).
            design.slot.profile_mm = None;
            design.slot.large_base_mm = Some(design.slot.small_base_mm);
            design.slot.full_open_area_mm2 = None;
        }
        if ui
            .selectable_label(!rectangular && !profile, "trapezoid")
            .clicked()
            && (rectangular || profile)
        {
            if profile {
                // The profile's first and last widths as the bases.
                design.slot.profile_mm = None;
            } else {
                let area = design.full_open_area_mm2();
                design.slot.large_base_mm = None;
                design.slot.full_open_area_mm2 = Some(area);
            }
        }
        if ui
            .selectable_label(profile, "profile")
            .on_hover_text("Any piecewise-linear slot: 2…9 vertices (SPEC §14)")
            .clicked()
            && !profile
        {
            let vertices = design.slot.as_profile();
            design.slot.set_profile(vertices);
        }
    });
}

/// A trapezoidal slot's bases: the width at the metering edge, and either the large
/// base b or the full-open area S_max, as chosen.
fn trapezoid_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    param(
        ui,
        Param::SmallBaseMm,
        &mut design.slot.small_base_mm,
        errors,
        "Slot width at the metering edge",
    );
    let by_area = design.slot.full_open_area_mm2.is_some();
    ui.horizontal(|ui| {
        ui.label("give");
        if ui.radio(!by_area, "large base b").clicked() && by_area {
            design.slot.large_base_mm = Some(design.large_base_mm());
            design.slot.full_open_area_mm2 = None;
        }
        if ui.radio(by_area, "full-open area S_max").clicked() && !by_area {
            design.slot.full_open_area_mm2 = Some(design.full_open_area_mm2());
            design.slot.large_base_mm = None;
        }
    });
    if let Some(b) = design.slot.large_base_mm.as_mut() {
        param(
            ui,
            Param::LargeBaseMm,
            b,
            errors,
            "Slot width at full opening",
        );
    }
    if let Some(area) = design.slot.full_open_area_mm2.as_mut() {
        param(
            ui,
            Param::FullOpenAreaMm2,
            area,
            errors,
            "Total full-open area of all slots; b = 2·S_max/(n·h) − a (E2)",
        );
    }
}

fn edges_ui(
    ui: &mut Ui,
    design: &mut Design,
    errors: &Fields<'_>,
    lock_radii: &mut bool,
    cursor_pct: f64,
) {
    let letters = ['a', 'b', 'c', 'd'];
    let paths = [
        "chamber 1 to return",
        "supply to chamber 1",
        "supply to chamber 2",
        "chamber 2 to return",
    ];
    for (i, (letter, path)) in letters.iter().zip(paths).enumerate() {
        let edge = EdgeIndex::ALL[i];
        param(
            ui,
            Param::Overlap(edge),
            &mut design.edges.overlap_um[i],
            errors,
            &format!("Effective overlap of edge {letter} ({path}); negative = underlap"),
        );
        let u = design.edges.overlap_um[i];
        let r = design.edges.radius_um[i];
        ui.label(
            RichText::new(format!(
                "   effective {u:.1} µm · apparent {:.1} µm (u + 2r, E10)",
                u + 2.0 * r
            ))
            .small()
            .weak(),
        );
    }
    ui.checkbox(lock_radii, "lock the four radii");
    if *lock_radii {
        let mut r = design.edges.radius_um[0];
        if slider(
            ui,
            "edge radius (all)",
            &mut r,
            &ranges::RADIUS_UM,
            "edges.radius_um",
            errors,
            "Rounded-edge radius of all four edges",
        ) {
            design.edges.radius_um = [r; 4];
        }
    } else {
        for (i, letter) in letters.iter().enumerate() {
            let edge = EdgeIndex::ALL[i];
            param(
                ui,
                Param::Radius(edge),
                &mut design.edges.radius_um[i],
                errors,
                &format!("Rounded-edge radius of edge {letter}"),
            );
        }
    }
    param(
        ui,
        Param::ClearanceUm,
        &mut design.edges.diametral_clearance_um,
        errors,
        "Spool/sleeve diametral clearance (radial = half)",
    );
    super::assumptions::clearance_line(ui, design.edges.diametral_clearance_um);
    drawings::spool_ui(ui, design, cursor_pct);
}

fn fluid_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    let by_temperature = design.fluid.temperature_c.is_some();
    ui.horizontal(|ui| {
        if ui
            .radio(by_temperature, "temperature (MIL-H-83282)")
            .clicked()
            && !by_temperature
        {
            let t = design
                .fluid
                .viscosity_cst
                .and_then(temperature_for_viscosity_c)
                .unwrap_or(25.0)
                .clamp(ranges::TEMPERATURE_C.min, ranges::TEMPERATURE_C.max);
            design.fluid.temperature_c = Some(t);
            design.fluid.density_kg_m3 = None;
            design.fluid.viscosity_cst = None;
        }
        if ui.radio(!by_temperature, "density + viscosity").clicked() && by_temperature {
            let t = design.fluid.temperature_c.unwrap_or(25.0);
            design.fluid.density_kg_m3 = Some(density_at(t));
            design.fluid.viscosity_cst = Some(walther_viscosity_cst(t));
            design.fluid.temperature_c = None;
        }
    });
    if let Some(t) = design.fluid.temperature_c.as_mut() {
        param(
            ui,
            Param::TemperatureC,
            t,
            errors,
            "Walther viscosity and linear density (SPEC §2)",
        );
        let t = *t;
        ui.label(format!(
            "ρ = {:.1} kg/m³, ν = {:.2} cSt",
            density_at(t),
            walther_viscosity_cst(t)
        ));
    }
    if let Some(rho) = design.fluid.density_kg_m3.as_mut() {
        param(ui, Param::DensityKgM3, rho, errors, "Fluid density");
    }
    if let Some(nu) = design.fluid.viscosity_cst.as_mut() {
        param(ui, Param::ViscosityCst, nu, errors, "Kinematic viscosity");
    }
    key_error_line(ui, Field::Fluid.into(), errors);
}

fn dynamics_ui(ui: &mut Ui, design: &mut Design, errors: &Fields<'_>) {
    let mut d = design.dynamics_or_default();
    let before = d.clone();
    ui.horizontal(|ui| {
        ui.label("model");
        ui.radio_value(
            &mut d.model,
            ModelKind::QuasiStatic,
            "quasi-static (dy/dt = v(X))",
        );
        ui.radio_value(&mut d.model, ModelKind::Dynamic, "dynamic");
    });
    ui.add_enabled_ui(d.model == ModelKind::Dynamic, |ui| {
        param(
            ui,
            Param::BulkModulusBar,
            &mut d.bulk_modulus_bar,
            errors,
            "Effective bulk modulus of the oil in the chambers",
        );
        param(
            ui,
            Param::DeadVolumeCm3,
            &mut d.dead_volume_cm3,
            errors,
            "Chamber volume at the end of stroke",
        );
        param(
            ui,
            Param::StrokeHalfMm,
            &mut d.stroke_half_mm,
            errors,
            "Jack stroke is ± this; chambers equal at mid-stroke",
        );
        param(
            ui,
            Param::MassKg,
            &mut d.mass_kg,
            errors,
            "Mass of the moving body and what it carries",
        );
        param(
            ui,
            Param::FrictionSmoothingMmS,
            &mut d.friction_smoothing_mm_s,
            errors,
            "Seal friction is F·tanh(v / this)",
        );
        param(
            ui,
            Param::SpringNPerMm,
            &mut d.spring_n_per_mm,
            errors,
            "Spring on the body (load)",
        );
        param(
            ui,
            Param::SupplyVolumeCm3,
            &mut d.supply_volume_cm3,
            errors,
            "Volume between the restriction and the valve",
        );
    });
    if d != before || design.dynamics.is_some() {
        design.dynamics = Some(d);
    }
}

/// The manufacturing rules' line (SPEC §16): one collapsed line, its warnings inside.
fn manufacturing_ui(ui: &mut Ui, warnings: &[crate::analysis::spec::manufacturing::RuleWarning]) {
    if warnings.is_empty() {
        ui.weak("manufacturing rules: all met (limits with the spec limits)");
        return;
    }
    CollapsingHeader::new(
        RichText::new(format!(
            "manufacturing rules: {} warning(s)",
            warnings.len()
        ))
        .color(crate::ui::widgets::WARNING),
    )
    .id_salt("manufacturing-rules")
    .default_open(false)
    .show(ui, |ui| {
        for w in warnings {
            ui.label(RichText::new(&w.text).color(crate::ui::widgets::WARNING));
        }
        ui.weak(
            "the limits are edited with the spec limits (Specification panel, Limits (editable))",
        );
    });
}
