//! The export of one design for a design review: parameters, every static curve,
//! load/speed, Bode against the template, the spec sheet, the pins, the redundancy modes,
//! the slot, the comparison and the design TOML, with the layout of the window.

use std::fmt::Write as _;
use std::path::Path;

use rerun::blueprint::{
    Blueprint, Horizontal, Tabs, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamResult};

use super::modes::{self, log_modes};
use super::paths::{design_root, parameter_path, slug};
use super::recording::{APP_ID, RecordingError, write_memory};
use super::review;
use super::series::{freq_mhz, opening_um, round_i64, series, style};
use super::slot;
use crate::analysis::dynamics::bode::BodePoint;
use crate::analysis::dynamics::closed_loop::ClosedLoopResult;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::redundancy::Redundancy;
use crate::analysis::{Analysis, CurveSet, LoadSpeed, SpecItem, SpeedReference};
use crate::design::Design;
use crate::palette::{self, Rgb};
use crate::units::{m_s_to_mm_s, m3_s_to_l_min, n_to_dan, pa_to_bar};

/// A pinned design as exported.
pub struct PinExport<'a> {
    /// Pin name.
    pub name: &'a str,
    /// Its design.
    pub design: &'a Design,
    /// Its curves.
    pub curves: &'a CurveSet,
    /// Its Bode points, if any.
    pub bode: Option<&'a [BodePoint]>,
}

/// Everything the export of one design reads.
pub struct DesignExport<'a> {
    /// The design.
    pub design: &'a Design,
    /// Its static analysis.
    pub analysis: &'a Analysis,
    /// The spec items to show (static, plus closed loop when computed).
    pub spec: &'a [SpecItem],
    /// The mixability reference.
    pub reference: &'a SpeedReference,
    /// Bode result and its template, when computed.
    pub closed_loop: Option<(&'a ClosedLoopResult, &'a Template)>,
    /// Pinned designs.
    pub pins: &'a [PinExport<'a>],
    /// The tandem and its degraded modes (SPEC §13), when computed: the `modes` part.
    pub redundancy: Option<&'a Redundancy>,
    /// The last tolerance allocation (SPEC §16), when one was made: a document.
    pub allocation: Option<&'a crate::analysis::explore::allocate::Allocation>,
    /// The last comparison of two designs (SPEC §17), when one was made: the Review tab.
    pub comparison: Option<&'a crate::analysis::compare::Comparison>,
}

/// The static curves of a design under `root/curves/…` on `opening_um`.
///
/// # Errors
/// Rerun errors.
pub fn log_curves(
    rec: &RecordingStream,
    root: &str,
    curves: &CurveSet,
    ghost: bool,
) -> RecordingStreamResult<()> {
    let x = opening_um(curves);
    let width = if ghost { 1.0 } else { 2.0 };
    let c = |rgb: Rgb| if ghost { palette::PINS[0] } else { rgb };
    let flow: Vec<f64> = curves
        .load_flow_m3_s
        .iter()
        .map(|v| m3_s_to_l_min(*v))
        .collect();
    let p1: Vec<f64> = curves.p1_pa.iter().map(|v| pa_to_bar(*v)).collect();
    let p2: Vec<f64> = curves.p2_pa.iter().map(|v| pa_to_bar(*v)).collect();
    let dp: Vec<f64> = p1.iter().zip(&p2).map(|(a, b)| a - b).collect();
    let leak: Vec<f64> = curves
        .leakage_m3_s
        .iter()
        .map(|v| m3_s_to_l_min(*v))
        .collect();
    let speed: Vec<f64> = curves.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)).collect();
    for (name, label, rgb, ys) in [
        ("flow_gain", "flow gain Q_L [L/min]", palette::FLOW, &flow),
        ("pressure_gain/p1", "P1 [bar]", palette::P1, &p1),
        ("pressure_gain/p2", "P2 [bar]", palette::P2, &p2),
        ("pressure_gain/dp", "ΔP = P1 − P2 [bar]", palette::DP, &dp),
        (
            "leakage",
            "internal leakage [L/min]",
            palette::LEAKAGE,
            &leak,
        ),
        (
            "speed_gain/design",
            "speed gain [mm/s]",
            palette::SPEED,
            &speed,
        ),
    ] {
        let path = format!("{root}/curves/{name}");
        style(rec, &path, label, c(rgb), width)?;
        series(rec, &path, "opening_um", &x, ys)?;
    }
    Ok(())
}

fn log_reference(
    rec: &RecordingStream,
    root: &str,
    curves: &CurveSet,
    reference: &SpeedReference,
    tolerance_mm_s: f64,
) -> RecordingStreamResult<()> {
    let x = opening_um(curves);
    let r: Vec<f64> = curves
        .opening_pct
        .iter()
        .map(|pct| reference.speed_at(*pct).map_or(f64::NAN, m_s_to_mm_s))
        .collect();
    let label = format!(
        "reference: {} ({}) [mm/s]",
        reference.name,
        reference.kind.label()
    );
    for (name, text, rgb, offset) in [
        ("reference", label.as_str(), palette::REFERENCE, 0.0),
        (
            "band_upper",
            "reference + mixability tolerance [mm/s]",
            palette::BAND,
            tolerance_mm_s,
        ),
        (
            "band_lower",
            "reference − mixability tolerance [mm/s]",
            palette::BAND,
            -tolerance_mm_s,
        ),
    ] {
        let path = format!("{root}/curves/speed_gain/{name}");
        style(rec, &path, text, rgb, 1.0)?;
        let ys: Vec<f64> = r.iter().map(|v| v + offset).collect();
        series(rec, &path, "opening_um", &x, &ys)?;
    }
    Ok(())
}

fn log_failing(
    rec: &RecordingStream,
    root: &str,
    analysis: &Analysis,
) -> RecordingStreamResult<()> {
    let Some(m) = &analysis.mixability else {
        return Ok(());
    };
    let c = &analysis.curves;
    let x = opening_um(c);
    let (mut fx, mut fy) = (Vec::new(), Vec::new());
    for (k, (&xk, &v)) in x.iter().zip(&c.speed_m_s).enumerate() {
        if m.fails_at(k) {
            fx.push(xk);
            fy.push(m_s_to_mm_s(v));
        }
    }
    let path = format!("{root}/curves/speed_gain/failing");
    rec.log_static(
        path.as_str(),
        &rerun::SeriesPoints::new()
            .with_names([format!("|Δv| ≥ {} mm/s", m_s_to_mm_s(m.tolerance_m_s))])
            .with_colors([rerun::Color::from_rgb(
                palette::FAIL[0],
                palette::FAIL[1],
                palette::FAIL[2],
            )])
            .with_marker_sizes([3.0_f32]),
    )?;
    if !fx.is_empty() {
        series(rec, &path, "opening_um", &fx, &fy)?;
    }
    Ok(())
}

fn log_load_speed(rec: &RecordingStream, root: &str, ls: &LoadSpeed) -> RecordingStreamResult<()> {
    let x: Vec<i64> = ls.load_n.iter().map(|f| round_i64(n_to_dan(*f))).collect();
    for (name, label, rgb, v) in [
        (
            "extension",
            "speed at X = +x_max [mm/s]",
            palette::EXTENSION,
            &ls.speed_extension_m_s,
        ),
        (
            "retraction",
            "speed at X = −x_max [mm/s]",
            palette::RETRACTION,
            &ls.speed_retraction_m_s,
        ),
    ] {
        let path = format!("{root}/load_speed/{name}");
        style(rec, &path, label, rgb, 2.0)?;
        let ys: Vec<f64> = v.iter().map(|s| m_s_to_mm_s(*s)).collect();
        series(rec, &path, "load_dan", &x, &ys)?;
    }
    Ok(())
}

fn log_bode(
    rec: &RecordingStream,
    root: &str,
    points: &[BodePoint],
    rgb: Rgb,
    label: &str,
) -> RecordingStreamResult<()> {
    let x: Vec<i64> = points.iter().map(|p| freq_mhz(p.freq_hz)).collect();
    let gain: Vec<f64> = points.iter().map(|p| p.gain_db).collect();
    let phase: Vec<f64> = points.iter().map(|p| p.phase_deg).collect();
    style(
        rec,
        &format!("{root}/bode/gain_db"),
        &format!("{label} gain [dB]"),
        rgb,
        2.0,
    )?;
    series(rec, &format!("{root}/bode/gain_db"), "freq_mhz", &x, &gain)?;
    style(
        rec,
        &format!("{root}/bode/phase_deg"),
        &format!("{label} phase [deg]"),
        rgb,
        2.0,
    )?;
    series(
        rec,
        &format!("{root}/bode/phase_deg"),
        "freq_mhz",
        &x,
        &phase,
    )
}

fn log_template(rec: &RecordingStream, template: &Template) -> RecordingStreamResult<()> {
    let (f0, f1) = (
        template.points[0].freq_hz,
        template.points[template.points.len() - 1].freq_hz,
    );
    let n = 200;
    let freqs: Vec<f64> = (0..n)
        .map(|k| f0 * (f1 / f0).powf(f64::from(k) / f64::from(n - 1)))
        .collect();
    let x: Vec<i64> = freqs.iter().map(|f| freq_mhz(*f)).collect();
    let limits: Vec<_> = freqs
        .iter()
        .filter_map(|f| template.limits_at(*f))
        .collect();
    let tag = if template.provisional {
        " (provisional)"
    } else {
        ""
    };
    for (name, label, value) in [
        (
            "gain_lower_db",
            "gain lower [dB]",
            (|l: &crate::analysis::dynamics::templates::Limits| l.gain_lower_db) as fn(&_) -> f64,
        ),
        ("gain_upper_db", "gain upper [dB]", |l| l.gain_upper_db),
        ("phase_lower_deg", "phase lower [deg]", |l| {
            l.phase_lower_deg
        }),
        ("phase_upper_deg", "phase upper [deg]", |l| {
            l.phase_upper_deg
        }),
    ] {
        let path = format!("template/{name}");
        style(
            rec,
            &path,
            &format!("template {}{tag}: {label}", template.name),
            palette::BAND,
            1.0,
        )?;
        let ys: Vec<f64> = limits.iter().map(value).collect();
        series(rec, &path, "freq_mhz", &x, &ys)?;
    }
    Ok(())
}

/// Markdown table of the design parameters.
#[must_use]
pub fn parameters_markdown(design: &Design) -> String {
    let mut s = format!("# {}\n\n| parameter | value |\n|---|---|\n", design.name);
    for (k, v) in design.numeric_parameters() {
        let _ = writeln!(s, "| `{k}` | {v} |");
    }
    s
}

/// Logs one design's export into `rec` (static curves, figures, spec, TOML, Bode, pins).
///
/// # Errors
/// Rerun errors.
pub fn log_design(rec: &RecordingStream, e: &DesignExport<'_>) -> RecordingStreamResult<()> {
    let root = design_root(e.design);
    rec.log_static(
        format!("{root}/parameters").as_str(),
        &rerun::TextDocument::from_markdown(parameters_markdown(e.design)),
    )?;
    rec.log_static(
        format!("{root}/design_toml").as_str(),
        &rerun::TextDocument::new(e.design.to_toml_string()),
    )?;
    rec.log_static(
        format!("{root}/spec").as_str(),
        &rerun::TextDocument::from_markdown(crate::export::markdown::spec_markdown(
            &e.design.name,
            e.spec,
        )),
    )?;
    if let Some(a) = e.allocation {
        rec.log_static(
            format!("{root}/allocation").as_str(),
            &rerun::TextDocument::from_markdown(crate::export::markdown::allocation_markdown(a)),
        )?;
    }
    rec.set_time_sequence("edit", 0);
    for (k, v) in e.design.numeric_parameters() {
        rec.log(
            format!("{root}/parameters/{}", parameter_path(&k)).as_str(),
            &rerun::Scalars::single(v),
        )?;
    }
    rec.reset_time();
    slot::log_slot(rec, &root, e.design)?;
    if let Some(c) = e.comparison {
        review::log_review(rec, &root, c)?;
    }
    log_curves(rec, &root, &e.analysis.curves, false)?;
    let tolerance = e
        .analysis
        .mixability
        .as_ref()
        .map_or(10.0, |m| m_s_to_mm_s(m.tolerance_m_s));
    log_reference(rec, &root, &e.analysis.curves, e.reference, tolerance)?;
    log_failing(rec, &root, e.analysis)?;
    log_load_speed(rec, &root, &e.analysis.load_speed)?;
    if let Some((cl, template)) = e.closed_loop {
        log_bode(rec, &root, &cl.points, palette::SPEED, "design")?;
        log_template(rec, template)?;
    }
    if let Some(r) = e.redundancy {
        log_modes(rec, &root, e.design, r)?;
    }
    for (k, pin) in e.pins.iter().enumerate() {
        let proot = format!("pins/{}", slug(pin.name));
        let rgb = palette::PINS[k % palette::PINS.len()];
        log_curves(rec, &proot, pin.curves, true)?;
        let speed: Vec<f64> = pin
            .curves
            .speed_m_s
            .iter()
            .map(|v| m_s_to_mm_s(*v))
            .collect();
        style(
            rec,
            &format!("{proot}/curves/speed_gain/design"),
            &format!("pin {}: speed gain [mm/s]", pin.name),
            rgb,
            1.0,
        )?;
        series(
            rec,
            &format!("{proot}/curves/speed_gain/design"),
            "opening_um",
            &opening_um(pin.curves),
            &speed,
        )?;
        if let Some(b) = pin.bode {
            log_bode(rec, &proot, b, rgb, &format!("pin {}", pin.name))?;
        }
        rec.log_static(
            format!("{proot}/design_toml").as_str(),
            &rerun::TextDocument::new(pin.design.to_toml_string()),
        )?;
    }
    Ok(())
}

/// The layout of a design export, like the window: static curves, load/speed, Bode,
/// the redundancy modes and the documents in tabs (each part when `e` has it).
#[must_use]
pub fn design_blueprint(e: &DesignExport<'_>) -> Blueprint {
    let with_bode = e.closed_loop.is_some();
    let with_pins = !e.pins.is_empty();
    let with_modes = e.redundancy.is_some();
    let with_allocation = e.allocation.is_some();
    let root = design_root(e.design);
    let pins = |path: &str| {
        if with_pins {
            vec![format!("+ pins/*/curves/{path}")]
        } else {
            Vec::new()
        }
    };
    let view = |title: &str, path: &str| {
        let mut contents = vec![
            format!("+ {root}/curves/{path}/**"),
            format!("+ {root}/curves/{path}"),
        ];
        contents.extend(pins(path));
        TimeSeriesView::new(title)
            .with_origin("/")
            .with_contents(contents)
    };
    let curves = Vertical::new([
        view(
            "Speed gain vs opening [mm/s] (timeline opening_um)",
            "speed_gain",
        )
        .into(),
        Horizontal::new([
            view("Flow gain [L/min]", "flow_gain").into(),
            view("Pressure gain P1, P2, ΔP [bar]", "pressure_gain").into(),
            view("Internal leakage [L/min]", "leakage").into(),
        ])
        .into(),
    ])
    .with_name("Static curves (timeline opening_um)")
    .with_row_shares([3.0, 2.0]);
    let mut tabs: Vec<rerun::blueprint::ContainerLike> = vec![
        curves.into(),
        TimeSeriesView::new("Load/speed at full opening [mm/s] (timeline load_dan)")
            .with_origin(format!("{root}/load_speed"))
            .into(),
    ];
    if with_bode {
        tabs.push(
            Vertical::new([
                TimeSeriesView::new("Bode gain [dB] (timeline freq_mhz)")
                    .with_origin("/")
                    .with_contents([
                        format!("+ {root}/bode/gain_db"),
                        "+ template/gain_*".to_string(),
                        "+ pins/*/bode/gain_db".to_string(),
                    ])
                    .into(),
                TimeSeriesView::new("Bode phase [deg] (timeline freq_mhz)")
                    .with_origin("/")
                    .with_contents([
                        format!("+ {root}/bode/phase_deg"),
                        "+ template/phase_*".to_string(),
                        "+ pins/*/bode/phase_deg".to_string(),
                    ])
                    .into(),
            ])
            .with_name("Bode (timeline freq_mhz)")
            .into(),
        );
    }
    if with_modes {
        tabs.push(modes::modes_tab(&root));
    }
    tabs.push(slot::slot_tab(&root));
    let mut documents: Vec<rerun::blueprint::ContainerLike> = vec![
        TextDocumentView::new("Specification sheet")
            .with_origin(format!("{root}/spec"))
            .into(),
        TextDocumentView::new("Parameters")
            .with_origin(format!("{root}/parameters"))
            .into(),
        TextDocumentView::new("Design TOML")
            .with_origin(format!("{root}/design_toml"))
            .into(),
    ];
    if with_allocation {
        documents.push(
            TextDocumentView::new("Tolerance allocation")
                .with_origin(format!("{root}/allocation"))
                .into(),
        );
    }
    tabs.push(Horizontal::new(documents).with_name("Documents").into());
    if e.comparison.is_some() {
        tabs.push(review::review_tab(&root));
    }
    Blueprint::new(Tabs::new(tabs))
        .with_time_panel(TimePanel::new().with_timeline("opening_um"))
        .with_auto_views(false)
}

/// Exports one design to an .rrd file, written atomically.
///
/// # Errors
/// [`RecordingError`]; on a write error no file is left behind.
pub fn export_design(e: &DesignExport<'_>, path: &Path) -> Result<(), RecordingError> {
    let storage = export_to_memory(e)?;
    write_memory(&storage, path)
}

/// Exports one design into an in-memory recording (tests read it back).
///
/// # Errors
/// [`RecordingError::Rerun`].
pub fn export_to_memory(
    e: &DesignExport<'_>,
) -> Result<rerun::sink::MemorySinkStorage, RecordingError> {
    let (rec, storage) = rerun::RecordingStreamBuilder::new(APP_ID)
        .recording_name(format!("design review: {}", e.design.name))
        .with_blueprint(design_blueprint(e))
        .memory()?;
    log_design(&rec, e)?;
    rec.flush_blocking()
        .map_err(|e| RecordingError::Flush(e.to_string()))?;
    Ok(storage)
}
