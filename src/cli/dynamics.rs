//! The closed-loop commands: bode, reachable.

use std::sync::atomic::AtomicBool;

use anyhow::{Context as _, anyhow};

use super::args::{
    BodeArgs, CurvesFormat, ModelArg, ReachableArgs, ReportFormat, ServoModeArg, StabilityArgs,
};
use super::failure::{Failure, input, internal};
use super::shared_args::load_design;
use crate::analysis::dynamics::bode;
use crate::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_analysis};
use crate::analysis::dynamics::modes;
use crate::analysis::redundancy::RedundancyError;
use crate::export::report::BodeTable;

/// `valve-designer bode`.
pub fn bode(args: BodeArgs) -> Result<String, Failure> {
    let BodeArgs {
        design,
        model,
        amplitude_mm,
        freqs_hz,
        template,
        mode,
        desync_um,
        seized_mm,
        measured_bode,
        template_lower_from,
        format,
        comments,
    } = args;
    let design = load_design(&design)?;
    let servo = design.to_servo()?;
    if !(amplitude_mm.is_finite() && amplitude_mm > 0.0 && amplitude_mm <= 50.0) {
        return Err(input(anyhow!(
            "--amplitude-mm = {amplitude_mm}: must be in (0, 50] mm"
        )));
    }
    let freqs = freqs_hz.unwrap_or_else(bode::default_freqs_hz);
    check_freqs(&freqs).map_err(input)?;
    // The template in force, with its lower limit from a measurement: the window's
    // TemplateChoice::LowerFromMeasured, one composition for both.
    let base = super::inputs::template_choice(template.as_deref());
    let choice = match &template_lower_from {
        Some(path) => crate::io::templates::TemplateChoice::LowerFromMeasured {
            base: Box::new(base),
            measured: path.clone(),
        },
        None => base,
    };
    let template = crate::io::templates::load(&choice)?;
    let measured = match &measured_bode {
        Some(path) => Some(read_measured(path, "--measured-bode")?),
        None => None,
    };
    let dynamics = design.dynamics_or_default();
    let options = ClosedLoopOptions {
        model: model.map_or(dynamics.model, ModelArg::kind),
        dynamics: dynamics.to_model(),
        freqs_hz: freqs,
        amplitude_m: crate::units::mm_to_m(amplitude_mm),
        ..ClosedLoopOptions::default()
    };
    let mode = servo_mode(mode, desync_um, seized_mm, &design).map_err(input)?;
    let result = closed_loop_result(&design, &servo, mode, &options, &template)?;
    let mut table = BodeTable::new(&design.name, &result);
    table.summary.mode = mode.map(|m| m.key().to_string());
    table.summary.mode_description = mode.map(modes::ServoMode::describe);
    if let Some(m) = &measured {
        table.set_measured(m);
    }
    if let Some(key) = table.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    Ok(match format {
        CurvesFormat::Csv => table.to_csv(comments),
        CurvesFormat::Json => format!("{}\n", table.to_json()),
    })
}

/// A measured frequency response read from `path`, `flag` naming it in errors.
fn read_measured(
    path: &std::path::Path,
    flag: &str,
) -> Result<crate::analysis::dynamics::measured::MeasuredBode, Failure> {
    let text = super::inputs::read_file(path)?;
    crate::io::measured_bode::read_measured_bode(&text, &crate::io::file_label(path))
        .with_context(|| {
            format!(
                "{flag} {}: not a measured frequency response",
                path.display()
            )
        })
        .map_err(input)
}

/// The closed loop of the servo, or of its degraded `mode`'s model, against `template`.
fn closed_loop_result(
    design: &crate::design::Design,
    servo: &crate::model::Servo,
    mode: Option<modes::ServoMode>,
    options: &ClosedLoopOptions,
    template: &crate::analysis::dynamics::templates::Template,
) -> Result<crate::analysis::dynamics::closed_loop::ClosedLoopResult, Failure> {
    Ok(match mode {
        None => closed_loop_analysis(
            servo,
            options,
            template,
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .map_err(internal)?,
        Some(mode) => {
            let model = modes::mode_model(design, mode, options.model).map_err(|e| match e {
                RedundancyError::Invalid(v) => input(v),
                e @ RedundancyError::SeizedOutOfRange { .. } => input(e),
                e => internal(e),
            })?;
            crate::analysis::dynamics::closed_loop::closed_loop_with_model(
                &model,
                options.model,
                options,
                template,
                &AtomicBool::new(false),
                &|_, _| {},
            )
            .map_err(internal)?
        }
    })
}

/// The `--mode` of `bode`, with its parameter checked (named with its value and range).
fn servo_mode(
    mode: Option<ServoModeArg>,
    desync_um: Option<f64>,
    seized_mm: Option<f64>,
    design: &crate::design::Design,
) -> anyhow::Result<Option<modes::ServoMode>> {
    let Some(mode) = mode else { return Ok(None) };
    if desync_um.is_some() && !matches!(mode, ServoModeArg::Tandem) {
        return Err(anyhow!("--desync-um goes with --mode tandem"));
    }
    if seized_mm.is_some() && !matches!(mode, ServoModeArg::Seized) {
        return Err(anyhow!("--seized-mm goes with --mode seized"));
    }
    Ok(Some(match mode {
        ServoModeArg::Tandem => {
            let d = desync_um.unwrap_or_else(|| design.desync_um());
            if !(d.is_finite() && d.abs() <= 100.0) {
                return Err(anyhow!("--desync-um = {d}: must be in −100…100 µm"));
            }
            modes::ServoMode::Tandem {
                desync_m: crate::units::um_to_m(d),
            }
        }
        ServoModeArg::Body1Lost => modes::ServoMode::Body1Lost,
        ServoModeArg::Body2Lost => modes::ServoMode::Body2Lost,
        ServoModeArg::Seized => modes::ServoMode::Seized {
            at_m: seized_mm.map(crate::units::mm_to_m),
        },
    }))
}

fn check_freqs(freqs: &[f64]) -> anyhow::Result<()> {
    if freqs.is_empty() || freqs.len() > 200 {
        return Err(anyhow!("--freqs-hz has {} values: give 1…200", freqs.len()));
    }
    for (k, &f) in freqs.iter().enumerate() {
        if !(f.is_finite() && (0.001..=1000.0).contains(&f)) {
            return Err(anyhow!("--freqs-hz[{k}] = {f}: must be in 0.001…1000 Hz"));
        }
        if k > 0 && f <= freqs[k - 1] {
            return Err(anyhow!(
                "--freqs-hz[{k}] = {f}: frequencies must increase (previous {})",
                freqs[k - 1]
            ));
        }
    }
    Ok(())
}

/// `valve-designer reachable`.
///
/// # Errors
/// A design that is not valid, a frequency out of range, or a failed solve.
pub fn reachable(args: ReachableArgs) -> Result<String, Failure> {
    let ReachableArgs {
        design,
        freqs_hz,
        boundary,
        format,
    } = args;
    let design = load_design(&design)?;
    let freqs = freqs_hz.unwrap_or_else(|| bode::log_spaced(0.1, 100.0, 31));
    check_freqs(&freqs).map_err(input)?;
    let r = crate::analysis::dynamics::reachable::reachable(&design).map_err(|e| match e {
        RedundancyError::Invalid(v) => input(v),
        e => internal(e),
    })?;
    let boundary = if boundary {
        Some(
            crate::analysis::dynamics::reachable::dynamic_boundary(
                &design,
                &freqs,
                &AtomicBool::new(false),
                &std::sync::atomic::AtomicUsize::new(0),
            )
            .map_err(internal)?,
        )
    } else {
        None
    };
    let view = crate::export::reachable::Domain {
        design_name: &design.name,
        reachable: &r,
        freqs_hz: &freqs,
        boundary: boundary.as_deref(),
    };
    Ok(match format {
        ReportFormat::Text => view.to_text(),
        ReportFormat::Json => {
            format!(
                "{}\n",
                serde_json::to_string_pretty(&view.to_json()).map_err(internal)?
            )
        }
    })
}

/// `valve-designer stability`.
///
/// # Errors
/// A design that is not valid (its `[stability]` section included), a run number out of
/// range, or a failed run.
pub fn stability(args: StabilityArgs) -> Result<String, Failure> {
    use crate::analysis::dynamics::stability::{StabilityError, stability_matrix};
    let StabilityArgs {
        design,
        trace,
        format,
    } = args;
    let design = load_design(&design)?;
    let progress = crate::analysis::Progress::new(0);
    let matrix = stability_matrix(&design, &progress).map_err(|e| match e {
        StabilityError::Invalid(v) => input(v),
        e => internal(e),
    })?;
    let view = crate::export::stability::Matrix {
        design_name: &design.name,
        matrix: &matrix,
    };
    if let Some(k) = trace {
        return view.trace_csv(k).ok_or_else(|| {
            input(anyhow::anyhow!(
                "--trace = {k}: must be a run number in 1…{}",
                matrix.runs.len()
            ))
        });
    }
    Ok(match format {
        ReportFormat::Text => view.to_text(),
        ReportFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&view.to_json()).map_err(internal)?
        ),
    })
}
