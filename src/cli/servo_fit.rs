//! `fit-servo`: the servo-level model update (SPEC §17) from servo-bench speeds and a time
//! response.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, anyhow};
use clap::Args;

use super::failure::{Failure, input, internal};
use super::formats::ReportFormat;
use super::inputs::read_file;
use super::shared_args::DesignArgs;
use super::shared_args::load_design;
use crate::analysis::Progress;
use crate::analysis::bench::servo_fit::{
    ServoFitOptions, ServoFitParam, ServoFitResult, fit_servo,
};
use crate::numerics::lm::{LmOptions, LmTermination};

/// Arguments of `fit-servo`.
#[derive(Args)]
pub struct FitServoArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Servo-bench speeds (CSV: opening_pct or lever_mm, speed_mm_s, optional load_n and
    /// body: 0 both bodies, 1 body 1 alone, 2 body 2 alone).
    #[arg(long, value_name = "FILE")]
    pub measured: Option<PathBuf>,
    /// A time response (CSV: t_s, lever_mm, rod_mm), for the moving mass.
    #[arg(long, value_name = "FILE")]
    pub response: Option<PathBuf>,
    /// Parameters to fit: friction_ext, friction_ret, supply, supply_body2, lever_ratio,
    /// mass.
    #[arg(long, value_name = "P1,P2,…", value_delimiter = ',', required = true)]
    pub params: Vec<String>,
    /// Apparent overlaps a,b,c,d measured on the valve (µm; 8 values for a tandem whose
    /// body 2 has its own valve): the overlaps are held to u = m − 2r.
    #[arg(long, value_name = "A,B,C,D", value_delimiter = ',')]
    pub metrology_um: Option<Vec<f64>>,
    /// Write the fitted design (TOML) here.
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// `valve-designer fit-servo`.
pub fn fit_servo_command(args: FitServoArgs) -> Result<String, Failure> {
    let design = load_design(&args.design)?;
    let params = args
        .params
        .iter()
        .map(|p| {
            ServoFitParam::parse(p.trim()).ok_or_else(|| {
                let all: Vec<&str> = ServoFitParam::ALL.iter().map(|p| p.key()).collect();
                anyhow!(
                    "--params: unknown parameter '{p}': choose from {}",
                    all.join(", ")
                )
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()
        .map_err(input)?;
    let speeds = args
        .measured
        .as_deref()
        .map(|path| {
            crate::io::servo_bench::read_servo_speeds(
                &read_file(path)?,
                &crate::io::file_label(path),
            )
            .with_context(|| format!("invalid servo-bench CSV {}", path.display()))
            .map_err(input)
        })
        .transpose()?;
    let response = args
        .response
        .as_deref()
        .map(|path| {
            crate::io::servo_bench::read_response(&read_file(path)?, &crate::io::file_label(path))
                .with_context(|| format!("invalid time-response CSV {}", path.display()))
                .map_err(input)
        })
        .transpose()?;
    let options = ServoFitOptions {
        params,
        metrology_um: args.metrology_um,
        lm: LmOptions::default(),
    };
    let result = fit_servo(
        &design,
        speeds.as_ref(),
        response.as_ref(),
        &options,
        &Progress::default(),
    )
    .map_err(input)?;
    if let Some(path) = &args.out {
        crate::export::write_keeping_backup(path, result.design.to_toml_string().as_bytes())
            .map_err(internal)?;
    }
    Ok(match args.format {
        ReportFormat::Text => text(&result, args.out.as_deref()),
        ReportFormat::Json => format!("{}\n", json(&result)),
    })
}

fn text(r: &ServoFitResult, out: Option<&Path>) -> String {
    let mut s = format!("Servo model update: {}\n\n", r.verdict());
    if let Some(u) = &r.overlaps_um {
        let list: Vec<String> = u.iter().map(|v| format!("{v:.2}")).collect();
        let _ = writeln!(
            s,
            "overlaps held to the metrology (u = m − 2r, µm): {}\n",
            list.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "  {:<44} {:>12} {:>12} {:>12}",
        "parameter", "start", "fitted", "± 1σ"
    );
    for v in &r.values {
        let _ = writeln!(
            s,
            "  {:<44} {:>12.4} {:>12.4} {:>12.4} {}{}",
            format!("{} ({})", v.param.label(), v.param.key()),
            v.initial,
            v.value,
            v.std_error,
            v.param.range().unit,
            if v.at_bound { "  (at a bound)" } else { "" }
        );
    }
    if let Some((b, a)) = r.rms_speed_mm_s {
        let _ = writeln!(
            s,
            "\n  speed residuals RMS: {b:.3} → {a:.3} mm/s over {} rows",
            r.speeds.len()
        );
        let worst = r.speeds.iter().max_by(|x, y| {
            (x.after_mm_s - x.measured_mm_s)
                .abs()
                .total_cmp(&(y.after_mm_s - y.measured_mm_s).abs())
        });
        if let Some(w) = worst {
            let _ = writeln!(
                s,
                "  worst row: input {} ({}, load {} N): measured {:.3}, model {:.3} mm/s",
                w.input,
                w.bodies.label(),
                w.load_n,
                w.measured_mm_s,
                w.after_mm_s
            );
        }
        let axis = r.input_axis.map_or("input", |a| a.column());
        let _ = writeln!(
            s,
            "\n  {:>11} {:>9} {:<14} {:>12} {:>12} {:>12}",
            axis, "load [N]", "bodies", "measured", "model", "residual"
        );
        for p in &r.speeds {
            let _ = writeln!(
                s,
                "  {:>11} {:>9} {:<14} {:>12.3} {:>12.3} {:>12.3}",
                p.input,
                p.load_n,
                p.bodies.label(),
                p.measured_mm_s,
                p.after_mm_s,
                p.after_mm_s - p.measured_mm_s
            );
        }
        let _ = writeln!(
            s,
            "  (speeds in mm/s; residual = model − measured after the fit)"
        );
    }
    if let Some((b, a)) = r.rms_rod_mm {
        let _ = writeln!(
            s,
            "  rod position residuals RMS: {:.2} → {:.2} µm over {} samples",
            b * 1e3,
            a * 1e3,
            r.response.len()
        );
        let _ = writeln!(s, "  (each sample in the JSON output: --format json)");
    }
    if let Some(p) = out {
        let _ = writeln!(s, "\nfitted design written to {}", p.display());
    }
    s
}

fn json(r: &ServoFitResult) -> String {
    let finite = |v: f64| v.is_finite().then_some(v);
    let values: Vec<serde_json::Value> = r
        .values
        .iter()
        .map(|v| serde_json::json!({"param": v.param.key(), "unit": v.param.range().unit, "initial": v.initial, "value": v.value, "std_error": finite(v.std_error), "at_bound": v.at_bound}))
        .collect();
    let trade_offs: Vec<serde_json::Value> = r
        .trade_offs
        .iter()
        .map(|t| serde_json::json!({"params": [t.params.0.key(), t.params.1.key()], "correlation": finite(t.correlation)}))
        .collect();
    let speeds: Vec<serde_json::Value> = r
        .speeds
        .iter()
        .map(|p| serde_json::json!({"input": p.input, "load_n": p.load_n, "body": p.bodies.code(), "measured_mm_s": p.measured_mm_s, "before_mm_s": p.before_mm_s, "after_mm_s": p.after_mm_s}))
        .collect();
    let response: Vec<serde_json::Value> = r
        .response
        .iter()
        .map(|p| serde_json::json!({"t_s": p.t_s, "measured_mm": p.measured_mm, "before_mm": p.before_mm, "after_mm": p.after_mm}))
        .collect();
    let v = serde_json::json!({
        "verdict": r.verdict(),
        "converged": r.termination == LmTermination::Converged,
        "iterations": r.iterations,
        "values": values,
        "trade_offs": trade_offs,
        "overlaps_um": r.overlaps_um,
        "rms_speed_mm_s": r.rms_speed_mm_s.map(|(b, a)| serde_json::json!({"before": b, "after": a})),
        "rms_rod_mm": r.rms_rod_mm.map(|(b, a)| serde_json::json!({"before": b, "after": a})),
        "speeds": speeds,
        "response": response,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}
