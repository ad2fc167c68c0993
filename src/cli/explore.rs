//! The exploration commands: predesign, doe, montecarlo, optimize-trapezoid.

use std::fmt::Write as _;
use std::sync::atomic::AtomicBool;

use anyhow::{Context as _, anyhow};

use super::args::{
    DoeArgs, InverseSlotArgs, OptimizeTrapezoidArgs, PlanArg, PredesignArgs, ReportFormat,
};
use super::failure::{Failure, input, internal};
use super::inputs::{load_template, read_file};
use super::shared_args::{load_design, load_reference};
use crate::analysis::Progress;
use crate::analysis::explore::{doe, predesign};
use crate::design::{Design, Param};
use crate::export::csv;

/// The slot's small base, given (`--a-mm`) or the start of the rectangular search
/// (`--start-mm`): within its range (a NaN would run the search on no valve).
fn small_base_flags_in_range(a_mm: Option<f64>, start_mm: Option<f64>) -> Result<(), Failure> {
    let base = crate::design::ranges::SMALL_BASE_MM;
    for (flag, value) in [("--a-mm", a_mm), ("--start-mm", start_mm)] {
        if let Some(v) = value
            && !base.contains(v)
        {
            return Err(super::failure::input(anyhow::anyhow!(
                "{flag} {v}: must be a finite number in {}…{} mm (the slot's small base)",
                base.min,
                base.max
            )));
        }
    }
    Ok(())
}

/// `valve-designer predesign`.
pub fn predesign(args: PredesignArgs) -> Result<String, Failure> {
    let PredesignArgs {
        design,
        a_mm,
        start_mm,
        q_max_l_min,
        out,
        buildable,
        spec,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    small_base_flags_in_range(a_mm, start_mm)?;
    let limits = super::inputs::load_limits(spec.as_deref())?;
    let targets = predesign::Targets {
        q_max_m3_s: crate::units::l_min_to_m3_s(q_max_l_min),
        restriction_step_mm: limits.manufacturing.restriction_step_mm,
        ..predesign::Targets::default()
    };
    let progress = Progress::default();
    let result = match a_mm {
        Some(a) => predesign::trapezoid(&design, &targets, a, 2000, &progress),
        None => predesign::rectangular(
            &design,
            &targets,
            start_mm.unwrap_or(design.slot.small_base_mm),
            300,
            &progress,
        ),
    }
    .map_err(internal)?;
    let mut s = String::from(
        "Pre-design iterations\n  width a [mm]  S_max [mm²]  σ [mm]  seized [L/min]  v_ext / v_ret [mm/s]\n",
    );
    for r in &result.rows {
        let _ = writeln!(
            s,
            "  {:>11.2}  {:>11.3}  {:>6}  {:>14.3}  {:>7.1} / {:<7.1} {}",
            r.width_mm,
            r.full_open_area_mm2,
            r.sigma_mm.map_or("none".to_string(), |v| format!("{v:.3}")),
            crate::units::m3_s_to_l_min(r.seized_m3_s),
            crate::units::m_s_to_mm_s(r.speed_extension_m_s),
            crate::units::m_s_to_mm_s(r.speed_retraction_m_s),
            if r.in_band { "in band" } else { "" }
        );
    }
    match &result.design {
        Some(d) => {
            let _ = writeln!(
                s,
                "\nresult: slot a = {:.2} mm, S_max = {:.3} mm², σ = {:.3} mm",
                d.slot.small_base_mm,
                d.full_open_area_mm2(),
                d.restriction.diameter_mm
            );
            if let Some((b, row)) = &result.buildable {
                let _ = writeln!(
                    s,
                    "buildable (σ in steps of {} mm): σ = {} mm, seized {:.3} L/min, v_ext / v_ret {:.1} / {:.1} mm/s, {}",
                    targets.restriction_step_mm,
                    b.restriction.diameter_mm,
                    crate::units::m3_s_to_l_min(row.seized_m3_s),
                    crate::units::m_s_to_mm_s(row.speed_extension_m_s),
                    crate::units::m_s_to_mm_s(row.speed_retraction_m_s),
                    if row.in_band {
                        "in band"
                    } else {
                        "NOT in band"
                    }
                );
            }
            if let Some(path) = &out {
                let written = match (&result.buildable, buildable) {
                    (Some((b, _)), true) => b,
                    _ => d,
                };
                crate::export::write_keeping_backup(path, written.to_toml_string().as_bytes())
                    .map_err(internal)?;
                let _ = writeln!(s, "written to {}", path.display());
            }
        }
        None => {
            let why = result
                .stop
                .as_ref()
                .map_or_else(String::new, |w| format!(": {w}"));
            let _ = writeln!(s, "\nno step put both speeds in the band{why}");
        }
    }
    Ok(s)
}

/// `valve-designer doe`.
pub fn doe(args: DoeArgs) -> Result<String, Failure> {
    let DoeArgs {
        design,
        factors,
        plan,
        responses,
        goals,
        results_csv,
        csv: csv_path,
        spec,
        discrete,
        flat_share_pct,
        format,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let limits = spec.limits()?;
    if !flat_share_pct.is_finite()
        || !(0.0..100.0).contains(&flat_share_pct)
        || flat_share_pct == 0.0
    {
        return Err(input(anyhow!(
            "--flat-share-pct = {flat_share_pct}: give a share of D* within 0…100 % (exclusive)"
        )));
    }
    let plan = match plan {
        PlanArg::Full => doe::Plan::FullFactorial,
        PlanArg::Half => doe::Plan::HalfFraction,
        PlanArg::Ccd => doe::Plan::CentralComposite,
    };
    // Imported test results, or a plan and virtual tests: one study either way; the
    // optimum confirmed by a model run either way.
    let (study, source) = if let Some(path) = &results_csv {
        let (mut study, source) = imported_study(path, &design, (&goals, &discrete), &limits)?;
        study.confirm(&design, &crate::io::reference::default_reference(), &limits);
        (study, source)
    } else {
        planned_study(
            &design,
            (&factors, &discrete),
            plan,
            &responses,
            &goals,
            &limits,
        )?
    };
    let study = study.with_flat_share(flat_share_pct / 100.0);
    let table = csv::doe_to_csv(&study.factors, &study.response_keys, &study.runs, &study.y);
    if let Some(path) = &csv_path {
        crate::export::write_atomic(path, table.as_bytes()).map_err(internal)?;
    }
    Ok(match format {
        ReportFormat::Json => format!("{}\n", crate::export::doe::DoeReport::new(&study).to_json()),
        ReportFormat::Text => doe_text(&study, &source, &table),
    })
}

/// Marks the factors named by `--discrete` (each must be a factor of the study).
fn mark_discrete(factors: &mut [doe::Factor], discrete: &[String]) -> anyhow::Result<()> {
    for key in discrete {
        let key = key.trim();
        let Some(f) = factors.iter_mut().find(|f| f.param.key() == key) else {
            let known: Vec<&str> = factors.iter().map(|f| f.param.key()).collect();
            return Err(anyhow!(
                "--discrete {key}: not a factor of this study (factors: {})",
                known.join(", ")
            ));
        };
        f.discrete = true;
    }
    Ok(())
}

/// The study as text: the runs, each surface with its ANOVA and the terms it left out,
/// the optimum, its confirmation and the flat intervals.
fn doe_text(study: &doe::DoeStudy, source: &str, table: &str) -> String {
    let labels = &study.response_labels;
    let mut s = format!("{} runs ({source})\n\n{table}\n", study.runs.len());
    for (label, surf) in labels.iter().zip(&study.surfaces) {
        // No residual degree of freedom (as many terms as runs): no adjusted R².
        let adjusted = if surf.adjusted_r2.is_finite() {
            format!("{:.5}", surf.adjusted_r2)
        } else {
            "— (no residual degree of freedom)".to_string()
        };
        let _ = writeln!(s, "{label}: R² = {:.5}, adjusted {adjusted}", surf.r2);
        for row in &surf.anova {
            let _ = writeln!(
                s,
                "  {:<11} df {:>3}  SS {:>12.5e}  MS {:>12}  F {:>10}  p {}",
                row.source,
                row.df,
                row.ss,
                row.ms.map_or("—".into(), |v| format!("{v:.5e}")),
                row.f.map_or("—".into(), |v| format!("{v:.3}")),
                row.p.map_or("—".into(), |v| format!("{v:.3e}"))
            );
        }
        for (t, why) in &surf.dropped {
            let _ = writeln!(
                s,
                "  term {} left out: {}",
                t.name(&study.factors),
                why.text()
            );
        }
    }
    if let Some(o) = &study.optimum {
        let _ = writeln!(s, "\noptimum (overall desirability {:.4}):", o.overall);
        for (f, v) in study.factors.iter().zip(&o.values) {
            let kind = if f.discrete {
                " (discrete: its levels only)"
            } else {
                ""
            };
            let _ = writeln!(s, "  {} = {v:.4}{kind}", f.param);
        }
        for ((label, p), d) in labels.iter().zip(&o.predicted).zip(&o.desirability) {
            let _ = writeln!(s, "  {label}: predicted {p:.4}, desirability {d:.3}");
        }
    }
    if let Some(c) = &study.confirmation {
        let _ = writeln!(s, "\nconfirmation: a run of the model at the optimum");
        for ((label, p), o) in labels.iter().zip(&c.predicted).zip(&c.obtained) {
            if o.is_finite() {
                let _ = writeln!(s, "  {label}: predicted {p:.4}, obtained {o:.4}");
            } else {
                let _ = writeln!(s, "  {label}: predicted {p:.4}, not computed by the model");
            }
        }
        let _ = writeln!(
            s,
            "  overall desirability: predicted {:.4}, obtained {:.4}",
            c.predicted_overall, c.obtained_overall
        );
    }
    if study.optimum.is_some() {
        let _ = writeln!(
            s,
            "\nflatness: where D ≥ (1 − {:.1} %)·D*, the others at the optimum",
            100.0 * study.flat_share
        );
        for (f, i) in study.factors.iter().zip(&study.flat) {
            match i {
                Some([lo, hi]) => {
                    let (c, h) = f.coding();
                    let edge = |v: f64, e: f64| {
                        if (v - e).abs() <= 1e-9 * h {
                            " (the range's end)"
                        } else {
                            ""
                        }
                    };
                    let _ = writeln!(
                        s,
                        "  {}: {lo:.4}{} … {hi:.4}{}",
                        f.param,
                        edge(*lo, c - h),
                        edge(*hi, c + h)
                    );
                }
                None => {
                    let _ = writeln!(s, "  {}: discrete (its levels only)", f.param);
                }
            }
        }
    }
    s
}

/// The study of imported test results, with where they come from.
fn imported_study(
    path: &std::path::Path,
    design: &Design,
    (goals, discrete): (&[String], &[String]),
    limits: &crate::analysis::SpecLimits,
) -> Result<(doe::DoeStudy, String), Failure> {
    let text = read_file(path)?;
    let r = crate::io::doe_results::read_doe_results(&text, |p| design.gives(p))
        .with_context(|| format!("invalid test results {}", path.display()))
        .map_err(input)?;
    let goals = parse_goals(goals, &r.response_keys, limits).map_err(input)?;
    let mut factors = doe::factors_from_runs(&r.factor_keys, &r.runs);
    mark_discrete(&mut factors, discrete).map_err(input)?;
    let labels = r.response_keys.clone();
    let source = format!("tests from {}", path.display());
    let study = doe::DoeStudy::new(
        factors,
        (r.response_keys, labels),
        source.clone(),
        r.runs,
        r.y,
        goals,
    );
    Ok((study, source))
}

/// The study of a plan and its virtual tests, with what they are.
fn planned_study(
    design: &Design,
    (factors, discrete): (&[String], &[String]),
    plan: doe::Plan,
    responses: &[String],
    goals: &[String],
    limits: &crate::analysis::SpecLimits,
) -> Result<(doe::DoeStudy, String), Failure> {
    if factors.is_empty() {
        return Err(input(anyhow!(
            "give --factor KEY=L1,L2,… (or --results-csv FILE)"
        )));
    }
    let mut factors = parse_factors(factors, design).map_err(input)?;
    mark_discrete(&mut factors, discrete).map_err(input)?;
    let responses: Vec<doe::Response> = responses
        .iter()
        .map(|r| {
            doe::Response::parse(r.trim())
                .ok_or_else(|| anyhow!("--responses: unknown response '{r}'"))
        })
        .collect::<anyhow::Result<_>>()
        .map_err(input)?;
    let keys: Vec<String> = responses.iter().map(|r| r.key().to_string()).collect();
    let goals = parse_goals(goals, &keys, limits).map_err(input)?;
    let study = doe::virtual_study(
        design,
        factors,
        plan,
        &responses,
        goals,
        &crate::io::reference::default_reference(),
        limits,
        &AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
    )
    .map_err(input)?;
    Ok((study, format!("virtual tests, {plan:?}")))
}

/// `valve-designer inverse-slot` (SPEC §14).
pub fn inverse_slot(args: InverseSlotArgs) -> Result<String, Failure> {
    use crate::analysis::explore::inverse::{InverseError, InverseOptions, Manufacturing};
    use crate::export::inverse::InverseReport;
    let InverseSlotArgs {
        design,
        reference,
        segments,
        free_vertices,
        min_width_mm,
        max_slope,
        min_segment_mm,
        out,
        format,
        spec,
        adapted,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let reference = load_reference(&reference)?;
    let limits = super::inputs::load_limits(spec.as_deref())?;
    let options = InverseOptions {
        segments,
        free_vertices,
        adapted,
        limits: Manufacturing {
            min_width_mm,
            max_slope,
            min_segment_mm,
        },
        ..InverseOptions::from_limits(&limits, segments)
    };
    let r = crate::analysis::explore::inverse::inverse_slot(
        &design,
        &reference,
        &options,
        &Progress::default(),
    )
    .map_err(|e| match e {
        InverseError::Options(_) => input(anyhow!("{e}")),
        other => internal(other),
    })?;
    let report = InverseReport::new(&design.name, &reference.name, &r);
    if let Some(key) = report.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    let written = match &out {
        Some(path) => {
            let mut d = r.profile.design.clone();
            d.name = format!(
                "{} ({}-segment inverse design{})",
                design.name,
                r.segments,
                if adapted { ", adapted pair" } else { "" }
            );
            // Written as evaluated (full precision): the written design re-evaluates to
            // the figures reported (a rounded profile moved the worst |Δv| by 3e-3 mm/s).
            crate::export::write_keeping_backup(path, d.to_toml_string().as_bytes())
                .map_err(internal)?;
            Some(format!(
                "written to {}: the {}-segment profile design",
                path.display(),
                r.segments
            ))
        }
        None => None,
    };
    Ok(match format {
        ReportFormat::Text => {
            let mut s = report.to_text();
            if let Some(w) = written {
                s.push_str(&w);
                s.push('\n');
            }
            s
        }
        ReportFormat::Json => match &out {
            None => format!("{}\n", report.to_json()),
            Some(path) => {
                let mut v = serde_json::to_value(&report).map_err(internal)?;
                v["written_to"] = serde_json::json!(path.display().to_string());
                format!("{}\n", serde_json::to_string_pretty(&v).map_err(internal)?)
            }
        },
    })
}

/// `valve-designer optimize-trapezoid`.
pub fn optimize_trapezoid(args: OptimizeTrapezoidArgs) -> Result<String, Failure> {
    let OptimizeTrapezoidArgs {
        design,
        reference,
        with_bode,
        template,
        out,
        spec,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let reference = load_reference(&reference)?;
    let limits = super::inputs::load_limits(spec.as_deref())?;
    let band = (
        crate::units::mm_s_to_m_s(limits.no_load_speed_min_mm_s),
        crate::units::mm_s_to_m_s(limits.no_load_speed_max_mm_s),
    );
    let template = if with_bode {
        Some(load_template(template.as_deref())?)
    } else {
        None
    };
    let o = predesign::optimize_trapezoid(
        &design,
        &reference,
        band,
        template.as_ref(),
        300,
        &Progress::default(),
    )
    .map_err(internal)?;
    let mut s = format!(
        "trapezoid optimum: a = {:.4} mm, S_max = {:.4} mm² (b = {:.4} mm)\n  worst |Δv| {:.2} mm/s, no-load speeds {:.1} / {:.1} mm/s{}\n  constraints {} ({} evaluations{})\n",
        o.a_mm,
        o.s_max_mm2,
        o.design.large_base_mm(),
        o.worst_dv_mm_s,
        o.speeds_mm_s.0,
        o.speeds_mm_s.1,
        o.bode_margins.map_or(String::new(), |(g, p)| format!(
            ", Bode margins {g:.2} dB / {p:.1}°"
        )),
        if o.feasible { "met" } else { "NOT met" },
        o.evaluations,
        crate::analysis::explore::solve_failures_note(o.solve_failures)
    );
    if let Some(name) = &o.template {
        let _ = writeln!(s, "  Bode template: {name}");
    }
    if let Some(path) = &out {
        crate::export::write_atomic(path, o.design.to_toml_string().as_bytes())
            .map_err(internal)?;
        let _ = writeln!(s, "written to {}", path.display());
    }
    Ok(s)
}

fn parse_factors(specs: &[String], design: &Design) -> anyhow::Result<Vec<doe::Factor>> {
    let known: Vec<&str> = Param::ALL
        .into_iter()
        .filter(|&p| design.gives(p))
        .map(Param::key)
        .collect();
    specs
        .iter()
        .map(|spec| {
            let (key, levels) = spec
                .split_once('=')
                .ok_or_else(|| anyhow!("--factor {spec}: expected KEY=L1,L2,…"))?;
            let key = key.trim();
            let Some(param) = Param::from_key(key).filter(|&p| design.gives(p)) else {
                return Err(anyhow!(
                    "--factor {key}: not a numeric design parameter (known: {})",
                    known.join(", ")
                ));
            };
            let levels: Vec<f64> = levels
                .split(',')
                .map(|l| {
                    l.trim()
                        .parse::<f64>()
                        .map_err(|_| anyhow!("--factor {key}: level '{l}' is not a number"))
                })
                .collect::<anyhow::Result<_>>()?;
            if levels.len() < 2 || levels.windows(2).any(|w| w[1] <= w[0]) {
                return Err(anyhow!("--factor {key}: give at least 2 increasing levels"));
            }
            Ok(doe::Factor {
                param,
                levels,
                discrete: matches!(param, Param::SlotCount | Param::Chamber2SlotCount),
            })
        })
        .collect()
}

/// The goals of `--goal`; without any, each model response's default goal from the
/// limits (as the window starts), a response the model does not know none.
fn parse_goals(
    specs: &[String],
    responses: &[String],
    limits: &crate::analysis::SpecLimits,
) -> anyhow::Result<Vec<doe::Desirability>> {
    let mut goals = vec![None; responses.len()];
    for spec in specs {
        let (key, rest) = spec
            .split_once('=')
            .ok_or_else(|| anyhow!("--goal {spec}: expected KEY=KIND:…"))?;
        let k = responses
            .iter()
            .position(|r| r == key.trim())
            .ok_or_else(|| anyhow!("--goal {key}: not one of the chosen responses"))?;
        let (body, importance) = match rest.split_once('@') {
            Some((b, w)) => (
                b,
                w.trim()
                    .parse::<f64>()
                    .map_err(|_| anyhow!("--goal {key}: importance '{w}' is not a number"))?,
            ),
            None => (rest, 1.0),
        };
        let (kind, values) = body
            .split_once(':')
            .ok_or_else(|| anyhow!("--goal {key}: expected KIND:values"))?;
        let v: Vec<f64> = values
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| anyhow!("--goal {key}: values must be numbers"))?;
        let goal = match (kind.trim(), v.as_slice()) {
            ("min", [t, u]) => doe::Goal::Minimize {
                target: *t,
                upper: *u,
            },
            ("max", [l, t]) => doe::Goal::Maximize {
                lower: *l,
                target: *t,
            },
            ("target", [l, t, u]) => doe::Goal::Target {
                lower: *l,
                target: *t,
                upper: *u,
            },
            ("range", [l, u]) => doe::Goal::Range {
                lower: *l,
                upper: *u,
            },
            _ => {
                return Err(anyhow!(
                    "--goal {key}: expected min:T,U | max:L,T | target:L,T,U | range:L,U"
                ));
            }
        };
        goals[k] = Some(doe::Desirability {
            goal,
            shape: 1.0,
            importance,
        });
    }
    if goals.iter().all(Option::is_none) {
        goals = responses
            .iter()
            .map(|r| doe::Response::parse(r).map(|r| doe::default_goal(r, limits)))
            .collect();
    }
    Ok(if goals.iter().all(Option::is_none) {
        Vec::new()
    } else {
        goals
            .into_iter()
            .map(|g| {
                g.unwrap_or(doe::Desirability {
                    goal: doe::Goal::Range {
                        lower: f64::NEG_INFINITY,
                        upper: f64::INFINITY,
                    },
                    shape: 1.0,
                    importance: 0.0,
                })
            })
            .collect()
    })
}
