//! `plot` and `review` (SPEC §19): one figure as SVG or PNG, and the design review as
//! one self-contained HTML file. Both evaluate the design (and the compared one) through
//! the one workflow with the options of `report`, plus the review's figure data.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, ValueEnum};

use super::failure::{Failure, input, internal};
use super::inputs::load_template;
use super::shared_args::{DesignArgs, ReferenceArgs, SpecArgs, load_design, load_reference};
use super::workflow::evaluate;
use crate::analysis::explore::allocate::AllocateOptions;
use crate::analysis::{self, Evaluation, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::export::figure::model::Figure;
use crate::export::figure::svg::{Size, stacked_svg};
use crate::export::report::{Report, SpecRow};
use crate::export::review::{
    ReviewInputs, ReviewOverlays, ReviewSide, now_utc_rfc3339, review_figures, review_html,
};

/// Which figure `plot` draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlotWhat {
    /// Speed gain against the reference and its mixability band.
    SpeedGain,
    /// Flow gain (ports shorted).
    Flow,
    /// Pressure gain (ports blocked).
    Pressure,
    /// Internal leakage.
    Leakage,
    /// Load/speed at full opening.
    LoadSpeed,
    /// Closed-loop Bode gain and phase against the template (two panes, stacked).
    Bode,
    /// The small-amplitude test's time response.
    SmallAmplitude,
    /// The reachable domain (E17).
    Reachable,
}

impl PlotWhat {
    /// The review's figure ids it draws.
    fn ids(self) -> &'static [&'static str] {
        match self {
            Self::SpeedGain => &["speed-gain"],
            Self::Flow => &["flow"],
            Self::Pressure => &["pressure"],
            Self::Leakage => &["leakage"],
            Self::LoadSpeed => &["load-speed"],
            Self::Bode => &["bode-gain", "bode-phase"],
            Self::SmallAmplitude => &["small-amplitude"],
            Self::Reachable => &["reachable"],
        }
    }

    fn needs_closed_loop(self) -> bool {
        matches!(self, Self::Bode | Self::SmallAmplitude | Self::Reachable)
    }
}

/// What `plot` and `review` evaluate: the design, the reference, the template, the
/// limits and the design compared with.
#[derive(Args)]
pub struct SidesArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Bode template (TOML or CSV); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Compare with this design (A, dashed in the figures; the reviewed one is B): a
    /// file, or `preset:NAME`.
    #[arg(long, value_name = "FILE")]
    pub compare_with: Option<String>,
}

/// Arguments of `plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// The figure.
    #[arg(long, value_enum)]
    pub what: PlotWhat,
    /// See the flattened arguments.
    #[command(flatten)]
    pub sides: SidesArgs,
    /// Output: `.svg` (vectors) or `.png` (the same SVG rasterised).
    #[arg(long, value_name = "FIG.svg|FIG.png")]
    pub out: PathBuf,
    /// Figure width (CSS px; the PNG's at scale 1).
    #[arg(long, value_name = "PX", default_value_t = 900.0)]
    pub width: f64,
    /// Figure height (CSS px) of one pane.
    #[arg(long, value_name = "PX", default_value_t = 520.0)]
    pub height: f64,
    /// PNG pixels per CSS px (2 for print).
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub scale: f64,
}

/// Arguments of `review`.
#[derive(Args)]
pub struct ReviewArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub sides: SidesArgs,
    /// Also run the tolerance Monte Carlo with N samples (the shipped tolerances, seed 1).
    #[arg(long, value_name = "N")]
    pub montecarlo_samples: Option<usize>,
    /// Also allocate the tolerances for this yield (%), as `allocate` with its defaults.
    #[arg(long, value_name = "PCT")]
    pub allocate_target: Option<f64>,
    /// The Rerun recording that goes with the review (its file name is shown).
    #[arg(long, value_name = "FILE.rrd")]
    pub recording: Option<PathBuf>,
    /// Output HTML file.
    #[arg(long, value_name = "FILE.html")]
    pub out: PathBuf,
}

/// One design evaluated as `report` does, with the review's figure data.
struct Evaluated {
    design: Design,
    source: String,
    evaluation: Evaluation,
    sheet: Vec<SpecRow>,
}

fn source_of(args: &DesignArgs) -> String {
    match (&args.design, &args.preset) {
        (Some(f), _) => f.display().to_string(),
        (None, Some(p)) => format!("preset:{p}"),
        (None, None) => format!(
            "preset:{} (the default)",
            crate::design::presets::default_design().name
        ),
    }
}

fn evaluate_side(
    design: Design,
    source: String,
    reference: &SpeedReference,
    template: &crate::analysis::dynamics::templates::Template,
    limits: &SpecLimits,
    closed: bool,
    allocation: Option<AllocateOptions>,
) -> Result<Evaluated, Failure> {
    let evaluation = evaluate(
        &design,
        reference,
        template,
        &analysis::EvaluateOptions {
            to_pass: true,
            review_figures: true,
            allocation,
            ..super::workflow::workflow_options(&design, limits, closed)
        },
    )?;
    let sheet = Report::new(
        &design.name,
        crate::units::mm_to_m(design.stroke.x_max_mm),
        limits.bodies,
        &evaluation.analysis,
        Some(reference),
    )
    .spec;
    Ok(Evaluated {
        design,
        source,
        evaluation,
        sheet,
    })
}

fn side(e: &Evaluated) -> ReviewSide<'_> {
    ReviewSide {
        design: &e.design,
        source: &e.source,
        analysis: &e.evaluation.analysis,
        sheet: &e.sheet,
        closed_loop: e.evaluation.closed_loop.as_ref(),
        small_amplitude: e.evaluation.small_amplitude_trace.as_ref(),
        reachable: e.evaluation.reachable.as_ref(),
    }
}

/// Both designs, evaluated alike.
struct Sides {
    main: Evaluated,
    other: Option<Evaluated>,
    reference: SpeedReference,
    template: crate::analysis::dynamics::templates::Template,
    limits: SpecLimits,
}

/// Both sides through the one workflow; `allocation` gives the reviewed design's
/// allocation request, when one is asked for.
fn sides(
    args: &SidesArgs,
    closed: bool,
    allocation: impl FnOnce(&Design) -> Result<Option<AllocateOptions>, Failure>,
) -> Result<Sides, Failure> {
    let design = &args.design;
    let main_design = load_design(design)?;
    let allocation = allocation(&main_design)?;
    let reference = load_reference(&args.reference)?;
    let template = load_template(args.template.as_deref())?;
    let limits = args.spec.limits()?;
    let main = evaluate_side(
        main_design,
        source_of(design),
        &reference,
        &template,
        &limits,
        closed,
        allocation,
    )?;
    let other = match args.compare_with.as_deref() {
        Some(o) => Some(evaluate_side(
            crate::io::design::load(&super::compare::source(o))?,
            o.to_string(),
            &reference,
            &template,
            &limits,
            closed,
            None,
        )?),
        None => None,
    };
    Ok(Sides {
        main,
        other,
        reference,
        template,
        limits,
    })
}

fn inputs<'a>(s: &'a Sides, date: &'a str) -> ReviewInputs<'a> {
    ReviewInputs {
        main: side(&s.main),
        other: s.other.as_ref().map(side),
        reference: (&s.reference, s.limits.mixability_max_mm_s),
        template: &s.template,
        limits: &s.limits,
        montecarlo: None,
        allocation: s.main.evaluation.allocation.as_ref(),
        overlays: ReviewOverlays::default(),
        recording: None,
        tool_version: env!("CARGO_PKG_VERSION"),
        date,
    }
}

/// `valve-designer plot`.
///
/// # Errors
/// A bad argument or file (exit 2), a failed evaluation or write (exit 1).
pub fn plot(args: &PlotArgs) -> Result<String, Failure> {
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let png = match ext.as_deref() {
        Some("svg") => false,
        Some("png") => true,
        _ => {
            return Err(input(anyhow!(
                "--out {}: the file must end in .svg or .png",
                args.out.display()
            )));
        }
    };
    for (flag, v, range) in [
        ("--width", args.width, 100.0..=4000.0),
        ("--height", args.height, 100.0..=4000.0),
        ("--scale", args.scale, 0.25..=8.0),
    ] {
        if !range.contains(&v) {
            return Err(input(anyhow!(
                "{flag} {v}: outside {}…{}",
                range.start(),
                range.end()
            )));
        }
    }
    let s = sides(&args.sides, args.what.needs_closed_loop(), |_| Ok(None))?;
    let date = now_utc_rfc3339();
    let all = review_figures(&inputs(&s, &date));
    let figures: Vec<Figure> = args
        .what
        .ids()
        .iter()
        .filter_map(|id| {
            all.iter()
                .find(|(i, _, _)| i == id)
                .map(|(_, f, _)| f.clone())
        })
        .collect();
    if figures.len() != args.what.ids().len() {
        return Err(internal(anyhow!(
            "the figure {:?} was not computed for this design",
            args.what
        )));
    }
    let pane = Size {
        width: args.width,
        height: args.height,
    };
    let svg = stacked_svg(&figures, pane);
    let bytes = if png {
        let size = Size {
            width: pane.width,
            height: pane.height * figures.len() as f64,
        };
        crate::export::figure::png::svg_to_png(&svg, size, args.scale).map_err(input)?
    } else {
        svg.into_bytes()
    };
    crate::export::write_atomic(&args.out, &bytes).map_err(internal)?;
    Ok(format!("wrote {}\n", args.out.display()))
}

/// `valve-designer review`.
///
/// # Errors
/// A bad argument or file (exit 2), a failed evaluation or write (exit 1).
pub fn review(args: &ReviewArgs) -> Result<String, Failure> {
    if let Some(n) = args.montecarlo_samples
        && !(10..=super::montecarlo::MAX_SAMPLES).contains(&n)
    {
        return Err(input(anyhow!(
            "--montecarlo-samples {n}: outside 10…{}",
            super::montecarlo::MAX_SAMPLES
        )));
    }
    if let Some(t) = args.allocate_target
        && !(t > 0.0 && t < 100.0)
    {
        return Err(input(anyhow!(
            "--allocate-target {t}: outside 0…100 % (exclusive)"
        )));
    }
    // The allocation is the workflow's own stage (EvaluateOptions::allocation), with
    // `allocate`'s defaults but the target.
    let s = sides(&args.sides, true, |design| {
        args.allocate_target
            .map(|target_yield_pct| {
                let a = super::montecarlo::AllocationArgs {
                    target_yield_pct,
                    ..super::montecarlo::AllocationArgs::default()
                };
                design.validate()?;
                super::montecarlo::allocation_options(
                    design,
                    &a,
                    &args.sides.spec,
                    args.sides.template.as_deref(),
                )
            })
            .transpose()
    })?;
    let design = &s.main.design;
    let montecarlo = match args.montecarlo_samples {
        Some(samples) => {
            let options = analysis::explore::montecarlo::McOptions {
                samples,
                ..super::montecarlo::mc_options(
                    design,
                    &args.sides.spec,
                    args.sides.template.as_deref(),
                    false,
                )?
            };
            Some(
                analysis::explore::montecarlo::monte_carlo(
                    design,
                    &s.reference,
                    &options,
                    &std::sync::atomic::AtomicBool::new(false),
                    &std::sync::atomic::AtomicUsize::new(0),
                )
                .map_err(internal)?,
            )
        }
        None => None,
    };
    let date = now_utc_rfc3339();
    let recording = args.recording.as_ref().map(|p| p.display().to_string());
    let html = review_html(&ReviewInputs {
        montecarlo: montecarlo.as_ref(),
        recording: recording.as_deref(),
        ..inputs(&s, &date)
    });
    crate::export::write_atomic(&args.out, html.as_bytes()).map_err(internal)?;
    Ok(format!("wrote {}\n", args.out.display()))
}
