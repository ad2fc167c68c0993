//! The test-bench commands: fit (model update) and the asymptotic pressure-gain method.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context as _, anyhow};

use super::args::{AsymptoticArgs, CurvesFormat, FitArgs, ReportFormat, SpeedFromFlowArgs};
use super::failure::{Failure, input, internal};
use super::inputs::{load_limits, read_file};
use super::shared_args::{load_design, load_reference};
use crate::analysis::Progress;
use crate::analysis::bench::accuracy::BenchAccuracy;
use crate::analysis::bench::asymptotic::{
    AsymptoticFit, Calibration, CrossEstimate, fit_asymptotes, grind_plan,
};
use crate::analysis::bench::fit::{self, FitParam};
use crate::numerics::lm::{LmOptions, LmTermination};

/// `valve-designer fit`.
pub fn fit(args: FitArgs) -> Result<String, Failure> {
    let FitArgs {
        design,
        measured,
        params,
        out,
        accuracy,
        format,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let accuracy = accuracy.accuracy().map_err(input)?;
    let data = load_measured(&measured)?;
    let params: Vec<FitParam> = params
        .iter()
        .map(|p| {
            FitParam::parse(p.trim()).ok_or_else(|| {
                let all: Vec<String> = FitParam::ALL.iter().map(|p| p.key()).collect();
                anyhow!(
                    "--params: unknown parameter '{p}': choose from {}",
                    all.join(", ")
                )
            })
        })
        .collect::<anyhow::Result<_>>()
        .map_err(input)?;
    let result = fit::fit(
        &design,
        &data,
        &params,
        &LmOptions::default(),
        &accuracy,
        &Progress::default(),
    )
    .map_err(input)?;
    if let Some(path) = &out {
        crate::export::write_keeping_backup(path, result.design.to_toml_string().as_bytes())
            .map_err(internal)?;
    }
    Ok(match format {
        ReportFormat::Text => fit_text(&result, out.as_deref()),
        ReportFormat::Json => format!("{}\n", fit_json(&result)),
    })
}

/// `valve-designer asymptotic`.
pub fn asymptotic(args: AsymptoticArgs) -> Result<String, Failure> {
    let AsymptoticArgs {
        design,
        measured,
        metrology_um,
        offsets_um,
        edge_metrology_um,
        target_um,
        accuracy,
        format,
        sensitivity,
        tolerances,
    } = args;
    let design = load_design(&design)?;
    if sensitivity {
        return super::campaign::sensitivity_command(&design, tolerances.as_deref(), format);
    }
    let servo = design.to_servo()?;
    let accuracy = accuracy.accuracy().map_err(input)?;
    // clap asks for `--measured` unless `--sensitivity` is given.
    let Some(measured) = measured else {
        return Err(input(anyhow!("give --measured FILE (or --sensitivity)")));
    };
    let data = load_measured(&measured)?;
    let (Some(p1), Some(p2)) = (&data.p1_pa, &data.p2_pa) else {
        return Err(input(anyhow!(
            "{}: the asymptotic method needs p1_bar and p2_bar columns",
            measured.display()
        )));
    };
    let four = |v: &Option<Vec<f64>>, flag: &str| -> anyhow::Result<Option<[f64; 4]>> {
        v.as_ref()
            .map(|v| {
                <[f64; 4]>::try_from(v.as_slice())
                    .map_err(|_| anyhow!("{flag} needs 4 values a,b,c,d (µm), got {}", v.len()))
            })
            .transpose()
    };
    let metrology = four(&metrology_um, "--metrology-um").map_err(input)?;
    let target = four(&target_um, "--target-um").map_err(input)?;
    let um_m = crate::units::um_to_m;
    let offsets = match offsets_um.as_deref() {
        Some([ab, cd]) => Some(Calibration {
            offset_ab_m: um_m(*ab),
            offset_cd_m: um_m(*cd),
            offset_ad_m: None,
            offset_bc_m: None,
        }),
        Some([ab, cd, ad, bc]) => Some(Calibration {
            offset_ab_m: um_m(*ab),
            offset_cd_m: um_m(*cd),
            offset_ad_m: Some(um_m(*ad)),
            offset_bc_m: Some(um_m(*bc)),
        }),
        Some(v) => {
            return Err(input(anyhow!(
                "--offsets-um needs 2 values (a+b),(c+d) or 4 with eq 49's (a+d),(b+c), in µm; got {}",
                v.len()
            )));
        }
        None => None,
    };
    let known = edge_metrology_um
        .as_deref()
        .map(parse_edge_value)
        .transpose()
        .map_err(input)?;
    let fit = fit_asymptotes(
        &data.opening_m(servo.valve.x_max_m),
        p1,
        p2,
        servo.supply_pa,
        servo.return_pa,
    )
    .map_err(input)?;
    Ok(asymptotic_output(
        &fit, &accuracy, metrology, offsets, known, target, format,
    ))
}

/// `EDGE=UM` (e.g. `b=22.5`) as (edge index, m).
fn parse_edge_value(text: &str) -> anyhow::Result<(usize, f64)> {
    let bad = || {
        anyhow!(
            "--edge-metrology-um = '{text}': must be EDGE=UM with EDGE one of a, b, c, d (e.g. b=22.5)"
        )
    };
    let (edge, value) = text.split_once('=').ok_or_else(bad)?;
    let edge = edge.trim();
    let k = crate::model::Edge::ALL
        .iter()
        .position(|e| edge.len() == 1 && edge.starts_with(e.letter()))
        .ok_or_else(bad)?;
    let v: f64 = value.trim().parse().map_err(|_| bad())?;
    if !v.is_finite() {
        return Err(bad());
    }
    Ok((k, crate::units::um_to_m(v)))
}

/// `valve-designer speed-from-flow` (SPEC E16).
pub fn speed_from_flow(args: SpeedFromFlowArgs) -> Result<String, Failure> {
    use crate::export::flow_test::{SpeedFromFlowReport, to_csv};
    let SpeedFromFlowArgs {
        design,
        reference,
        measured,
        format,
        spec,
    } = args;
    let design = load_design(&design)?;
    let servo = design.to_servo()?;
    let reference = load_reference(&reference)?;
    let limits = load_limits(spec.as_deref())?;
    let text = read_file(&measured)?;
    let test = crate::io::flow_test::read_flow_test(&text, &crate::io::file_label(&measured))
        .with_context(|| format!("invalid flow-test CSV {}", measured.display()))
        .map_err(input)?;
    let r = crate::analysis::bench::flow_test::speed_from_flow(
        &servo,
        &test,
        &reference,
        crate::units::mm_s_to_m_s(limits.mixability_max_mm_s),
    )
    .map_err(|e| match e {
        crate::analysis::bench::flow_test::SpeedFromFlowError::Point { .. }
        | crate::analysis::bench::flow_test::SpeedFromFlowError::Data(_) => input(e),
        crate::analysis::bench::flow_test::SpeedFromFlowError::Curves(_) => internal(e),
    })?;
    match format {
        CurvesFormat::Csv => to_csv(&r).map_err(internal),
        CurvesFormat::Json => {
            let measured_pressures = [
                ("pc_bar", test.port_pa.is_some()),
                ("pv_bar", test.valve_supply_pa.is_some()),
            ]
            .into_iter()
            .filter_map(|(k, on)| on.then_some(k))
            .collect();
            let report = SpeedFromFlowReport::new(&design.name, &r, measured_pressures);
            let finite = report
                .speed_gain
                .iter()
                .chain(&report.model_speed_gain)
                .flatten()
                .all(|v| v.is_finite())
                && report.mixability.max_abs_dv_mm_s.is_finite();
            if !finite {
                return Err(internal(anyhow!("internal error: a speed is not finite")));
            }
            Ok(format!("{}\n", report.to_json()))
        }
    }
}

fn load_measured(path: &Path) -> Result<crate::analysis::bench::measured::MeasuredData, Failure> {
    let text = read_file(path)?;
    crate::io::measured::read_measured(&text, &crate::io::file_label(path))
        .with_context(|| format!("invalid measured CSV {}", path.display()))
        .map_err(input)
}

fn fit_text(r: &fit::FitResult, out: Option<&Path>) -> String {
    let mut s = format!("Model update: {}\n", r.verdict());
    if let Some(cq) = r.cq_moved() {
        let _ = writeln!(s, "fitted: {cq}");
    }
    s.push('\n');
    let _ = writeln!(
        s,
        "  {:<12} {:>12} {:>12} {:>12}",
        "parameter", "start", "fitted", "± 1σ"
    );
    let _ = writeln!(
        s,
        "  (± 1σ = √(fit² + bench²): the residuals' scatter and the {})",
        crate::analysis::bench::accuracy::ASSUMPTION
    );
    for v in &r.values {
        let unit = v.param.range().unit;
        let _ = writeln!(
            s,
            "  {:<12} {:>12.4} {:>12.4} {:>12.4} {unit} (fit {:.4}, bench {:.4}){}",
            v.param.key(),
            v.initial,
            v.value,
            v.std_error,
            v.std_error_fit,
            v.std_error_bench,
            if v.at_bound { "  (at a bound)" } else { "" }
        );
    }
    let _ = writeln!(
        s,
        "\n  model error, % of full scale   before (max / RMS)   after (max / RMS)"
    );
    for (b, a) in r.before.iter().zip(&r.after) {
        let _ = writeln!(
            s,
            "  {:<28} {:>8.3} / {:<8.3}   {:>8.3} / {:<8.3} worst at {:.4} mm",
            b.quantity.label(),
            b.max_pct_fs,
            b.rms_pct_fs,
            a.max_pct_fs,
            a.rms_pct_fs,
            crate::units::m_to_mm(a.worst_at_m)
        );
    }
    let _ = writeln!(
        s,
        "  all residuals RMS: {:.3} % → {:.3} % of full scale",
        r.rms_pct_fs.0, r.rms_pct_fs.1
    );
    if let Some(p) = out {
        let _ = writeln!(s, "\nfitted design written to {}", p.display());
    }
    s
}

/// A finite value, or JSON null.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn fit_json(r: &fit::FitResult) -> String {
    let values: Vec<serde_json::Value> = r
        .values
        .iter()
        .map(|v| serde_json::json!({"param": v.param.key(), "unit": v.param.range().unit, "initial": v.initial, "value": v.value, "std_error": finite(v.std_error), "std_error_fit": finite(v.std_error_fit), "std_error_bench": finite(v.std_error_bench), "at_bound": v.at_bound}))
        .collect();
    let errors = |e: &[crate::analysis::bench::measured::CurveError]| -> Vec<serde_json::Value> {
        e.iter().map(|c| serde_json::json!({"quantity": c.quantity.label(), "max_pct_fs": c.max_pct_fs, "rms_pct_fs": c.rms_pct_fs, "worst_at_mm": crate::units::m_to_mm(c.worst_at_m)})).collect()
    };
    let v = serde_json::json!({
        "verdict": r.verdict(),
        "cq_moved": r.cq_moved(),
        "converged": r.termination == LmTermination::Converged,
        "iterations": r.iterations,
        "values": values,
        "before": errors(&r.before),
        "after": errors(&r.after),
        "rms_pct_fs": {"before": r.rms_pct_fs.0, "after": r.rms_pct_fs.1},
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

fn asymptotic_output(
    f: &AsymptoticFit,
    accuracy: &BenchAccuracy,
    metrology: Option<[f64; 4]>,
    offsets: Option<Calibration>,
    known: Option<(usize, f64)>,
    target: Option<[f64; 4]>,
    format: ReportFormat,
) -> String {
    let calibration = metrology
        .map(|m| Calibration::from_metrology(f, m.map(crate::units::um_to_m)))
        .or(offsets);
    let estimate = calibration.map(|c| c.estimate(f));
    let cross = calibration.and_then(|c| c.cross_estimate(f, known));
    // The estimate's standard uncertainty per pair (SPEC §16): the bench's accuracy; an
    // estimate calibrated on this very test is its metrology.
    let sd = |w: f64| {
        if metrology.is_some() {
            accuracy.metrology_sum_sd_m()
        } else {
            accuracy.estimate_sd_m(w, f.supply_pa, f.return_pa)
        }
    };
    let estimate_sd_m = (sd(f.width_ab_m()), sd(f.width_cd_m()));
    let plan_m = estimate.zip(target).map(|(e, t)| {
        grind_plan(
            e,
            t.map(crate::units::um_to_m),
            metrology.map(|m| m.map(crate::units::um_to_m)),
        )
    });
    let out = AsymptoticOutput {
        f,
        accuracy,
        metrology,
        known,
        target,
        calibration,
        estimate_m: estimate,
        cross,
        estimate_sd_m,
        plan_m,
    };
    match format {
        ReportFormat::Json => out.json(),
        ReportFormat::Text => {
            let mut s = String::new();
            out.asymptotes_text(&mut s);
            out.estimate_text(&mut s);
            out.cross_text(&mut s);
            s
        }
    }
}

/// What `valve-designer asymptotic` reports: the fit, its calibration and what follows
/// from it.
struct AsymptoticOutput<'a> {
    f: &'a AsymptoticFit,
    accuracy: &'a BenchAccuracy,
    /// The metrology the offsets were calibrated from (µm).
    metrology: Option<[f64; 4]>,
    /// One edge measured alone: (edge 0…3, its apparent overlap in m).
    known: Option<(usize, f64)>,
    /// The target overlaps (µm).
    target: Option<[f64; 4]>,
    calibration: Option<Calibration>,
    /// The estimated sums a+b, c+d (m).
    estimate_m: Option<(f64, f64)>,
    cross: Option<CrossEstimate>,
    /// The estimated sums' standard uncertainties (m).
    estimate_sd_m: (f64, f64),
    /// What to grind off each edge (m).
    plan_m: Option<[f64; 4]>,
}

impl AsymptoticOutput<'_> {
    /// Which flank of a pair of opposite chambers to grind first (against the targets).
    fn flank(&self, pair: usize) -> Option<String> {
        let t = self
            .target
            .map_or([0.0; 4], |t| t.map(crate::units::um_to_m));
        self.cross.map(|x| x.flank_text(pair, t))
    }

    /// The JSON form.
    fn json(&self) -> String {
        let um = crate::units::m_to_um;
        let (f, calibration, cross, estimate) =
            (self.f, self.calibration, self.cross, self.estimate_m);
        let estimate_sd = self.estimate_sd_m;
        let v = serde_json::json!({
            "x11_um": um(f.x11_m), "x12_um": um(f.x12_m), "x21_um": um(f.x21_m), "x22_um": um(f.x22_m),
            "width_ab_um": um(f.width_ab_m()), "width_cd_um": um(f.width_cd_m()),
            "hydraulic_null_um": um(f.x_eq_m), "equilibrium_pressure_bar": crate::units::pa_to_bar(f.p_eq_pa),
            "quality_pct": f.quality_pct, "trusted": f.trusted(),
            "study_letters": {"a": "c", "b": "d", "c": "a", "d": "b",
                "note": "the study's x11, x12 belong to the edges it calls c and d (ours a, b)"},
            "width_ad_um": um(f.width_ad_m()), "width_bc_um": um(f.width_bc_m()),
            "offsets_um": calibration.map(|c| [um(c.offset_ab_m), um(c.offset_cd_m)]),
            "cross_offsets_um": calibration.and_then(|c| Some([um(c.offset_ad_m?), um(c.offset_bc_m?)])),
            "estimated_cross_sums_um": cross.map(|x| [um(x.sums_m[2]), um(x.sums_m[3])]),
            "b_minus_d_um": cross.map(|x| um(x.b_minus_d_m)),
            "a_minus_c_um": cross.map(|x| um(x.a_minus_c_m)),
            "grind_first_of_b_d": self.flank(0),
            "grind_first_of_a_c": self.flank(1),
            "estimated_overlaps_um": cross.and_then(|x| x.individual_m).map(|v| v.map(um)),
            "estimated_sums_um": estimate.map(|e| [um(e.0), um(e.1)]),
            "estimated_sums_sd_um": estimate.map(|_| [um(estimate_sd.0), um(estimate_sd.1)]),
            "bench_accuracy": self.accuracy,
            "grind_um": self.plan_m.map(|p| p.map(um)),
        });
        format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
    }

    /// The text's fit: the ramps, the cross widths, the null, the quality.
    fn asymptotes_text(&self, s: &mut String) {
        let um = crate::units::m_to_um;
        let f = self.f;
        let _ = writeln!(s, "Asymptotic pressure-gain fit (SPEC §10)");
        let _ = writeln!(
            s,
            "  P1 ramp x11 → x12       {:.2} → {:.2} µm (width {:.2} µm ~ X_a,app + X_b,app; the study's edges c, d)",
            um(f.x11_m),
            um(f.x12_m),
            um(f.width_ab_m())
        );
        let _ = writeln!(
            s,
            "  P2 ramp x21 → x22       {:.2} → {:.2} µm (width {:.2} µm ~ X_c,app + X_d,app; the study's edges a, b)",
            um(f.x21_m),
            um(f.x22_m),
            um(f.width_cd_m())
        );
        let _ = writeln!(
            s,
            "  cross widths (eq 49)    x22 − x11 = {:.2} µm ~ a+d, x12 − x21 = {:.2} µm ~ b+c",
            um(f.width_ad_m()),
            um(f.width_bc_m())
        );
        let _ = writeln!(s, "  hydraulic null          {:.2} µm", um(f.x_eq_m));
        let _ = writeln!(
            s,
            "  equilibrium pressure    {:.2} bar",
            crate::units::pa_to_bar(f.p_eq_pa)
        );
        let _ = writeln!(
            s,
            "  quality                 {:.1} %{}",
            f.quality_pct,
            if f.trusted() {
                ""
            } else {
                "  — fit not trusted, measure the flow gain"
            }
        );
    }

    /// The text's calibration: the offsets, the estimated sums, the cross offsets.
    fn estimate_text(&self, s: &mut String) {
        let um = crate::units::m_to_um;
        if let Some(c) = self.calibration {
            let _ = writeln!(
                s,
                "  offsets (a+b), (c+d)    {:.2}, {:.2} µm{}",
                um(c.offset_ab_m),
                um(c.offset_cd_m),
                if self.metrology.is_some() {
                    " (calibrated from this metrology: pass them with --offsets-um next time, with the cross offsets below)"
                } else {
                    ""
                }
            );
        }
        if let Some((ab, cd)) = self.estimate_m {
            let _ = writeln!(
                s,
                "  estimated sums          a+b = {:.2} ± {:.2} µm, c+d = {:.2} ± {:.2} µm (±1σ: {})",
                um(ab),
                um(self.estimate_sd_m.0),
                um(cd),
                um(self.estimate_sd_m.1),
                crate::analysis::bench::accuracy::ASSUMPTION
            );
        }
        if let Some(c) = self.calibration
            && let (Some(ad), Some(bc)) = (c.offset_ad_m, c.offset_bc_m)
        {
            let _ = writeln!(
                s,
                "  cross offsets (a+d), (b+c) {:.2}, {:.2} µm",
                um(ad),
                um(bc)
            );
        }
    }

    /// The text's eq 49: the opposite chambers, each overlap alone, the grind.
    fn cross_text(&self, s: &mut String) {
        use crate::analysis::bench::asymptotic::with_study_letter;
        let um = crate::units::m_to_um;
        if let Some(x) = self.cross {
            let _ = writeln!(
                s,
                "  opposite chambers       b − d = {:.2} µm → grind {} first; a − c = {:.2} µm → grind {} first{}",
                um(x.b_minus_d_m),
                self.flank(0).unwrap_or_default(),
                um(x.a_minus_c_m),
                self.flank(1).unwrap_or_default(),
                if self.target.is_some() {
                    " (against the targets)"
                } else {
                    ""
                }
            );
            match x.individual_m {
                Some(v) => {
                    let _ = writeln!(
                        s,
                        "  each overlap (eq 49 + {})  a {:.2}, b {:.2}, c {:.2}, d {:.2} µm",
                        self.known.map_or(String::new(), |(k, _)| format!(
                            "edge {} measured",
                            with_study_letter(k)
                        )),
                        um(v[0]),
                        um(v[1]),
                        um(v[2]),
                        um(v[3])
                    );
                }
                None => {
                    let _ = writeln!(
                        s,
                        "  each overlap            give one edge's metrology (--edge-metrology-um EDGE=UM) to have each alone"
                    );
                }
            }
        }
        if let Some(p) = self.plan_m {
            let _ = writeln!(
                s,
                "  grind                   a {:.1}, b {:.1}, c {:.1}, d {:.1} µm",
                um(p[0]),
                um(p[1]),
                um(p[2]),
                um(p[3])
            );
        }
    }
}
