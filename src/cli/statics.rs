//! The static commands: presets, curves, report, export (Rerun), screenshot.

use std::fmt::Write as _;

use anyhow::anyhow;

#[cfg(feature = "screenshot")]
use super::args::ScreenshotArgs;
use super::args::{CurvesArgs, CurvesFormat, CurvesMode, ExportArgs, ReportArgs, ReportFormat};
use super::failure::{Failure, input, internal};
use super::inputs::load_template;
use super::shared_args::{load_design, load_reference};
use super::workflow::evaluate;
use crate::analysis::{self};
use crate::design::presets;
use crate::export::report::{BodeSummary, Report};
use crate::export::{csv, rerun as rerun_export};
#[cfg(feature = "screenshot")]
use crate::ui::{Tab, screenshot};

/// `valve-designer export`.
pub fn export(args: ExportArgs) -> Result<String, Failure> {
    let ExportArgs {
        rrd,
        design,
        reference,
        with_bode,
        template: template_file,
        spec,
        allocate,
        allocation: allocation_args,
        compare_with,
    } = args;
    let design = load_design(&design)?;
    let reference = load_reference(&reference)?;
    let template = load_template(template_file.as_deref())?;
    let limits = spec.limits()?;
    let comparison = match &compare_with {
        Some(other) => Some(super::compare::compare_designs(
            &crate::io::design::load(&super::compare::source(other))?,
            &design,
            &reference,
            &template,
            &limits,
        )?),
        None => None,
    };
    let allocation = allocation_request(
        allocate,
        &design,
        &allocation_args,
        &spec,
        template_file.as_deref(),
    )?;
    let analysis::Evaluation {
        analysis,
        closed_loop,
        redundancy,
        allocation,
        ..
    } = evaluate(
        &design,
        &reference,
        &template,
        &analysis::EvaluateOptions {
            allocation,
            to_pass: true,
            ..super::workflow::workflow_options(&design, &limits, with_bode)
        },
    )?;
    let export = rerun_export::DesignExport {
        design: &design,
        analysis: &analysis,
        spec: &analysis.spec,
        reference: &reference,
        closed_loop: closed_loop.as_ref().map(|c| (c, &template)),
        pins: &[],
        redundancy: redundancy.as_ref(),
        allocation: allocation.as_ref(),
        comparison: comparison.as_ref(),
    };
    rerun_export::export_design(&export, &rrd).map_err(internal)?;
    Ok(format!("wrote {}\n", rrd.display()))
}

/// `valve-designer screenshot`.
#[cfg(feature = "screenshot")]
pub fn screenshot(args: ScreenshotArgs) -> Result<String, Failure> {
    let ScreenshotArgs {
        out,
        design,
        size,
        view,
        sweep,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let spec = screenshot::ScreenshotSpec {
        design,
        size,
        tab: if sweep { Tab::Sweep } else { view },
        sweep,
    };
    // `--out screenshots/main.png` in a fresh folder: the folder is made, as a user expects.
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| input(anyhow!("cannot create {}: {e}", dir.display())))?;
    }
    screenshot::screenshot(&spec, &out).map_err(internal)?;
    Ok(format!("wrote {}\n", out.display()))
}

/// `valve-designer presets`.
pub fn presets() -> Result<String, Failure> {
    let mut out = String::new();
    for p in presets::PRESETS {
        let design = presets::load(p.name).map_err(internal)?;
        let _ = writeln!(out, "{:<18} {}", p.name, design.name);
    }
    Ok(out)
}

/// `valve-designer curves`.
pub fn curves(args: CurvesArgs) -> Result<String, Failure> {
    let CurvesArgs {
        design,
        points,
        format,
        mode,
        seized_mm,
    } = args;
    let design = load_design(&design)?;
    let servo = design.to_servo()?;
    if !(analysis::statics::curves::MIN_POINTS..=analysis::statics::curves::MAX_POINTS)
        .contains(&points)
    {
        return Err(input(anyhow!(
            "--points = {points}: must be in {}…{}",
            analysis::statics::curves::MIN_POINTS,
            analysis::statics::curves::MAX_POINTS
        )));
    }
    if seized_mm.is_some() && mode != CurvesMode::Seized {
        return Err(input(anyhow!("--seized-mm applies to --mode seized only")));
    }
    let (columns, rows): (Vec<&'static str>, Vec<Vec<f64>>) = if mode == CurvesMode::Nominal {
        let curves = analysis::statics::curves::static_curves(&servo, points).map_err(internal)?;
        let rows = csv::curve_rows(&curves)
            .iter()
            .map(|r| r.to_vec())
            .collect();
        (csv::CURVE_COLUMNS.to_vec(), rows)
    } else {
        let options = analysis::redundancy::RedundancyOptions {
            points,
            seized_at_m: seized_mm.map(crate::units::mm_to_m),
            ..analysis::redundancy::RedundancyOptions::default()
        };
        let r = super::redundancy::analyse(&design, &options)?;
        match mode {
            CurvesMode::Tandem => (
                csv::TANDEM_COLUMNS.to_vec(),
                csv::tandem_rows(&r, r.desync_m, servo.valve.x_max_m),
            ),
            CurvesMode::Body1Lost | CurvesMode::Body2Lost => {
                let lost = &r.lost[usize::from(mode == CurvesMode::Body2Lost)];
                let rows = csv::curve_rows(&lost.curves)
                    .iter()
                    .map(|r| r.to_vec())
                    .collect();
                (csv::CURVE_COLUMNS.to_vec(), rows)
            }
            CurvesMode::Seized | CurvesMode::Nominal => {
                (csv::SEIZED_COLUMNS.to_vec(), csv::seized_rows(&r.seized))
            }
        }
    };
    match format {
        CurvesFormat::Csv => csv::table_to_csv(&columns, &rows).map_err(internal),
        CurvesFormat::Json => table_json(&columns, &rows).map_err(internal),
    }
}

/// `valve-designer report`.
pub fn report(args: ReportArgs) -> Result<String, Failure> {
    let ReportArgs {
        design,
        reference,
        template,
        format,
        spec,
        corners,
        allocate,
        allocation: allocation_args,
        no_to_pass,
    } = args;
    let design = load_design(&design)?;
    let reference = load_reference(&reference)?;
    let allocation = allocation_request(
        allocate,
        &design,
        &allocation_args,
        &spec,
        template.as_deref(),
    )?;
    let template = load_template(template.as_deref())?;
    let limits = spec.limits()?;
    let analysis::Evaluation {
        analysis,
        closed_loop,
        redundancy,
        corners,
        manufacturing,
        allocation,
        ..
    } = evaluate(
        &design,
        &reference,
        &template,
        &analysis::EvaluateOptions {
            corners,
            allocation,
            to_pass: !no_to_pass,
            ..super::workflow::workflow_options(&design, &limits, true)
        },
    )?;
    let closed_loop = closed_loop.ok_or_else(|| internal(anyhow!("closed loop missing")))?;
    let mut report = Report::new(
        &design.name,
        crate::units::mm_to_m(design.stroke.x_max_mm),
        limits.bodies,
        &analysis,
        Some(&reference),
    )
    .with_slot(&design);
    report.bode = Some(BodeSummary::new(&closed_loop));
    report.redundancy = redundancy
        .as_ref()
        .map(|r| crate::export::redundancy::RedundancySummary::new(&design, r));
    if let Some(c) = &corners {
        report = report.with_corners(c);
    }
    report.manufacturing_warnings = manufacturing;
    report.allocation = allocation.map(crate::export::allocation::AllocationReport);
    if let Some(key) = report.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    Ok(match format {
        ReportFormat::Text => report.to_text(),
        ReportFormat::Json => format!("{}\n", report.to_json()),
    })
}

/// The allocation's options when `--allocate` asks for one.
fn allocation_request(
    allocate: bool,
    design: &crate::design::Design,
    args: &super::montecarlo::AllocationArgs,
    spec: &super::args::SpecArgs,
    template: Option<&std::path::Path>,
) -> Result<Option<crate::analysis::explore::allocate::AllocateOptions>, Failure> {
    if !allocate {
        let given = args.given();
        if !given.is_empty() {
            return Err(input(anyhow!(
                "{}: the allocation's arguments apply with --allocate only",
                given.join(", ")
            )));
        }
        return Ok(None);
    }
    design.validate()?;
    Ok(Some(super::montecarlo::allocation_options(
        design, args, spec, template,
    )?))
}

fn table_json(columns: &[&str], rows: &[Vec<f64>]) -> anyhow::Result<String> {
    let rows: Vec<serde_json::Map<String, serde_json::Value>> = rows
        .iter()
        .map(|row| {
            columns
                .iter()
                .zip(row)
                .map(|(k, v)| Ok(((*k).to_string(), serde_json::Value::from(finite(*v, k)?))))
                .collect::<anyhow::Result<_>>()
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(format!("{}\n", serde_json::to_string_pretty(&rows)?))
}

fn finite(v: f64, column: &str) -> anyhow::Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(anyhow!("internal error: non-finite {column}"))
    }
}
