//! `valve-designer`: the command line. No subcommand opens the window; `presets`,
//! `curves` and `report` print the model's results; `screenshot` renders the window
//! headless. Bad input exits with code 2 and a
//! message naming the field, its value and the allowed range; nothing partial is printed.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, anyhow};
use clap::{Args, Parser, Subcommand, ValueEnum};

use std::sync::atomic::AtomicBool;
use valve_designer::analysis::{self, AnalysisOptions, Progress, SpeedReference};
use valve_designer::design::{Design, presets};
use valve_designer::io::design::DesignSource;
use valve_designer::io::reference::ReferenceChoice;
use valve_designer::io::templates::TemplateChoice;

use valve_designer::analysis::bench::asymptotic::{
    AsymptoticFit, Calibration, fit_asymptotes, grind_plan,
};
use valve_designer::analysis::bench::fit::{self, FitParam};
use valve_designer::analysis::dynamics::bode;
use valve_designer::analysis::dynamics::closed_loop::{ClosedLoopOptions, closed_loop_analysis};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::explore::{doe, montecarlo, predesign};
use valve_designer::analysis::spec::SheetInputs;
use valve_designer::export::report::{BodeSummary, BodeTable};
use valve_designer::export::rerun as rerun_export;
use valve_designer::export::{csv, report::Report};
use valve_designer::model::closed_loop::ModelKind;
use valve_designer::numerics::lm::{LmOptions, LmTermination};
use valve_designer::ui::{Tab, screenshot};

#[derive(Parser)]
#[command(
    name = "valve-designer",
    version,
    about = "Servo valve designer: metering valve, speed gain and spec sheet of a hydro-mechanical servoactuator"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// List the shipped preset designs.
    Presets,
    /// Print the static curves, one row per opening: opening_pct, opening_mm, flow_l_min,
    /// p1_bar, p2_bar, dp_bar, leakage_l_min, speed_mm_s.
    Curves {
        #[command(flatten)]
        design: DesignArgs,
        /// Openings over ±x_max.
        #[arg(long, default_value_t = analysis::statics::curves::DEFAULT_POINTS)]
        points: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = CurvesFormat::Csv)]
        format: CurvesFormat,
    },
    /// Render the window headless (wgpu, as the UI tests) to a PNG.
    Screenshot {
        /// Output PNG file.
        #[arg(long, value_name = "FILE.png")]
        out: PathBuf,
        #[command(flatten)]
        design: DesignArgs,
        /// Window size in pixels.
        #[arg(long, value_name = "WxH", default_value = "1600x1000", value_parser = parse_size)]
        size: [f32; 2],
        /// Central view.
        #[arg(long, value_enum, default_value_t = ViewArg::Overview)]
        view: ViewArg,
        /// Run the small-base sweep first (shows the sweep view).
        #[arg(long)]
        sweep: bool,
    },
    /// Print every derived figure, mixability and the specification sheet.
    Report {
        #[command(flatten)]
        design: DesignArgs,
        #[command(flatten)]
        reference: ReferenceArgs,
        /// Bode template (TOML or CSV); default: the shipped provisional one.
        #[arg(long, value_name = "FILE")]
        template: Option<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
        format: ReportFormat,
    },
    /// Export the design as a Rerun recording (.rrd) for a design review: parameters,
    /// every static curve, load/speed, spec sheet, design TOML (and Bode with --with-bode).
    Export {
        /// Output recording.
        #[arg(long, value_name = "FILE.rrd")]
        rrd: PathBuf,
        #[command(flatten)]
        design: DesignArgs,
        #[command(flatten)]
        reference: ReferenceArgs,
        /// Also compute the Bode diagram (the design's closed-loop model) and the template.
        #[arg(long)]
        with_bode: bool,
        /// Bode template (TOML or CSV) for --with-bode; default: the shipped provisional one.
        #[arg(long, value_name = "FILE")]
        template: Option<PathBuf>,
    },
    /// Model update: fit design parameters to measured test-bench curves (CSV).
    Fit {
        #[command(flatten)]
        design: DesignArgs,
        /// Measured curves (CSV: opening_mm or opening_pct, and flow_l_min, p1_bar+p2_bar,
        /// leakage_l_min, speed_mm_s).
        #[arg(long, value_name = "FILE")]
        measured: PathBuf,
        /// Parameters to fit: cq, lambda_t, overlap_a…d, radius_a…d, clearance.
        #[arg(long, value_name = "P1,P2,…", value_delimiter = ',', required = true)]
        params: Vec<String>,
        /// Write the fitted design (TOML) here.
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
        format: ReportFormat,
    },
    /// Asymptotic pressure-gain method (SPEC §10): asymptotes, hydraulic null, quality;
    /// offset calibration from a metrology, overlap-sum estimates and a grinding plan.
    Asymptotic {
        #[command(flatten)]
        design: DesignArgs,
        /// Measured pressure gain (CSV with opening and p1_bar, p2_bar).
        #[arg(long, value_name = "FILE")]
        measured: PathBuf,
        /// Metrology of this valve in this state: apparent overlaps a,b,c,d (µm) → calibrates.
        #[arg(long, value_name = "A,B,C,D", value_delimiter = ',')]
        metrology_um: Option<Vec<f64>>,
        /// A previous calibration: offsets (a+b),(c+d) (µm) → estimates the sums.
        #[arg(long, value_name = "AB,CD", value_delimiter = ',')]
        offsets_um: Option<Vec<f64>>,
        /// Target apparent overlaps a,b,c,d (µm) → how much to grind on each flank.
        #[arg(long, value_name = "A,B,C,D", value_delimiter = ',')]
        target_um: Option<Vec<f64>>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
        format: ReportFormat,
    },
    /// Pre-design (SPEC §10): step the slot width (rectangle) or, with --a-mm, the
    /// trapezoid's full-open area, σ sized for the seized consumption, until both no-load
    /// speeds are within ±10 % of the band centre.
    Predesign {
        #[command(flatten)]
        design: DesignArgs,
        /// Trapezoid with this small base (mm); default: a rectangular slot.
        #[arg(long, value_name = "A")]
        a_mm: Option<f64>,
        /// Starting slot width of the rectangle (mm); default: the design's.
        #[arg(long, value_name = "W")]
        start_mm: Option<f64>,
        /// Seized-spool consumption target (L/min).
        #[arg(long, default_value_t = 4.0)]
        q_max_l_min: f64,
        /// Write the pre-designed design here.
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
    },
    /// Design of experiments: plan, virtual tests, quadratic surfaces (R², ANOVA) and the
    /// desirability optimum.
    Doe {
        #[command(flatten)]
        design: DesignArgs,
        /// A factor and its levels, e.g. slot.small_base_mm=0.6,0.8,1.0 (repeat for more).
        #[arg(long = "factor", value_name = "KEY=L1,L2,…")]
        factors: Vec<String>,
        /// Plan.
        #[arg(long, value_enum, default_value_t = PlanArg::Full)]
        plan: PlanArg,
        /// Responses (speed_ext_mm_s, speed_ret_mm_s, dead_stroke_mm, worst_dv_mm_s,
        /// max_leakage_l_min, seized_l_min, pct_pilot).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "speed_ext_mm_s,speed_ret_mm_s,worst_dv_mm_s,dead_stroke_mm"
        )]
        responses: Vec<String>,
        /// A desirability goal per response: KEY=min:T,U | max:L,T | target:L,T,U |
        /// range:L,U, optionally @IMPORTANCE (repeat). Without goals: no optimum.
        #[arg(long = "goal", value_name = "KEY=KIND:…")]
        goals: Vec<String>,
        /// Results of real tests instead of virtual ones: a CSV whose design-key columns are
        /// the factors and whose other columns are the responses (typed or exported).
        #[arg(long, value_name = "FILE.csv")]
        results_csv: Option<PathBuf>,
        /// Write the runs and responses as CSV.
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<PathBuf>,
    },
    /// Tolerance Monte Carlo: pass rate per spec item, histograms' data, failure drivers.
    Montecarlo {
        #[command(flatten)]
        design: DesignArgs,
        /// Samples.
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        /// Seed (results are identical for the same seed on any number of threads).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Override or add a tolerance: KEY=uniform:LO,HI | normal:SD | tnormal:SD,LIMIT
        /// (deviation from nominal, file units; repeat).
        #[arg(long = "tolerance", value_name = "KEY=DIST:…")]
        tolerances: Vec<String>,
        /// Write every sample (deviations, outputs, pass) as CSV.
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<PathBuf>,
    },
    /// Trapezoid explorer: optimise a and S_max for the smallest worst |Δv| with the
    /// no-load speeds in the band (and the Bode template with --with-bode).
    OptimizeTrapezoid {
        #[command(flatten)]
        design: DesignArgs,
        #[command(flatten)]
        reference: ReferenceArgs,
        /// Also keep the Bode diagram inside the template.
        #[arg(long)]
        with_bode: bool,
        /// Bode template (TOML or CSV) for --with-bode; default: the shipped provisional one.
        #[arg(long, value_name = "FILE")]
        template: Option<PathBuf>,
        /// Write the optimised design here.
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
    },
    /// Closed-loop Bode diagram (transferometer) against a template: one row per
    /// frequency with freq_hz, gain_db, phase_deg, the template limits and the verdict.
    Bode {
        #[command(flatten)]
        design: DesignArgs,
        /// Closed-loop model; default: the design's [dynamics] model.
        #[arg(long, value_enum)]
        model: Option<ModelArg>,
        /// Lever amplitude (mm).
        #[arg(long, value_name = "A", default_value_t = 1.0)]
        amplitude_mm: f64,
        /// Frequencies (Hz), increasing, comma-separated; default 21 log-spaced 0.1…10 Hz.
        #[arg(long, value_name = "F1,F2,…", value_delimiter = ',')]
        freqs_hz: Option<Vec<f64>>,
        /// Bode template (TOML or CSV); default: the shipped provisional one.
        #[arg(long, value_name = "FILE")]
        template: Option<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = CurvesFormat::Csv)]
        format: CurvesFormat,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum PlanArg {
    Full,
    Half,
    Ccd,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModelArg {
    QuasiStatic,
    Dynamic,
}

#[derive(Args)]
struct DesignArgs {
    /// Design file (TOML).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    design: Option<PathBuf>,
    /// Preset name (see `valve-designer presets`); default: the selected design.
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
}

#[derive(Args)]
#[group(multiple = false)]
struct ReferenceArgs {
    /// Reference design file (TOML), computed by the same model.
    #[arg(long, value_name = "FILE")]
    reference: Option<PathBuf>,
    /// Reference preset name.
    #[arg(long, value_name = "NAME")]
    reference_preset: Option<String>,
    /// Measured reference speed gain (CSV with columns opening_pct, speed_mm_s).
    #[arg(long, value_name = "FILE")]
    reference_csv: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum CurvesFormat {
    Csv,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum ViewArg {
    Overview,
    SpeedGain,
    FlowGain,
    PressureGain,
    Leakage,
    LoadSpeed,
    Sweep,
    Bode,
    TimeResponse,
    TestBench,
    Exploration,
}

impl From<ViewArg> for Tab {
    fn from(v: ViewArg) -> Self {
        match v {
            ViewArg::Overview => Self::Overview,
            ViewArg::SpeedGain => Self::SpeedGain,
            ViewArg::FlowGain => Self::FlowGain,
            ViewArg::PressureGain => Self::PressureGain,
            ViewArg::Leakage => Self::Leakage,
            ViewArg::LoadSpeed => Self::LoadSpeed,
            ViewArg::Sweep => Self::Sweep,
            ViewArg::Bode => Self::Bode,
            ViewArg::TimeResponse => Self::TimeResponse,
            ViewArg::TestBench => Self::TestBench,
            ViewArg::Exploration => Self::Exploration,
        }
    }
}

fn parse_size(text: &str) -> Result<[f32; 2], String> {
    let err = || format!("--size = {text}: expected WxH with each in 320…8192, e.g. 1600x1000");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(err)?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (320..=8192).contains(v))
    };
    match (parse(w), parse(h)) {
        #[allow(clippy::cast_precision_loss)]
        (Some(w), Some(h)) => Ok([w as f32, h as f32]),
        _ => Err(err()),
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum ReportFormat {
    Text,
    Json,
}

/// An error with the exit code it maps to: 2 for bad input, 1 for anything else.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

fn input(error: anyhow::Error) -> Failure {
    Failure { code: 2, error }
}

fn internal(error: anyhow::Error) -> Failure {
    Failure { code: 1, error }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if cli.command.is_none() {
        return match valve_designer::ui::run_native() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot open the window: {e:#}");
                ExitCode::from(1)
            }
        };
    }
    match run(cli) {
        Ok(output) => {
            print!("{output}");
            ExitCode::SUCCESS
        }
        Err(Failure { code, error }) => {
            eprintln!("error: {error:#}");
            ExitCode::from(code)
        }
    }
}

/// Runs a command and returns its whole output, so that nothing partial is printed.
fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        None => Ok(String::new()),
        Some(Command::Predesign {
            design,
            a_mm,
            start_mm,
            q_max_l_min,
            out,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            let targets = predesign::Targets {
                q_max_m3_s: q_max_l_min / 60_000.0,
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
            .map_err(|e| internal(e.into()))?;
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
                    r.seized_m3_s * 6e4,
                    r.speed_extension_m_s * 1e3,
                    r.speed_retraction_m_s * 1e3,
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
                    if let Some(path) = &out {
                        valve_designer::export::write_atomic(path, d.to_toml_string().as_bytes())
                            .map_err(|e| internal(e.into()))?;
                        let _ = writeln!(s, "written to {}", path.display());
                    }
                }
                None => s.push_str("\nno step put both speeds in the band\n"),
            }
            Ok(s)
        }
        Some(Command::Doe {
            design,
            factors,
            plan,
            responses,
            goals,
            results_csv,
            csv: csv_path,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            let plan = match plan {
                PlanArg::Full => doe::Plan::FullFactorial,
                PlanArg::Half => doe::Plan::HalfFraction,
                PlanArg::Ccd => doe::Plan::CentralComposite,
            };
            // Factors, runs and responses: imported test results, or a plan and virtual tests.
            let (factors, keys, labels, runs, y, source) = if let Some(path) = &results_csv {
                let text = read_file(path).map_err(input)?;
                let known: Vec<String> = design
                    .numeric_parameters()
                    .into_iter()
                    .map(|(k, _)| k)
                    .collect();
                let r = valve_designer::io::doe_results::read_doe_results(&text, |c| {
                    known.iter().any(|k| k == c) || c == "fluid.temperature_c"
                })
                .with_context(|| format!("invalid test results {}", path.display()))
                .map_err(input)?;
                let factors = doe::factors_from_runs(&r.factor_keys, &r.runs);
                let labels = r.response_keys.clone();
                (
                    factors,
                    r.response_keys,
                    labels,
                    r.runs,
                    r.y,
                    format!("tests from {}", path.display()),
                )
            } else {
                if factors.is_empty() {
                    return Err(input(anyhow!(
                        "give --factor KEY=L1,L2,… (or --results-csv FILE)"
                    )));
                }
                let factors = parse_factors(&factors, &design).map_err(input)?;
                let responses: Vec<doe::Response> = responses
                    .iter()
                    .map(|r| {
                        doe::Response::parse(r.trim())
                            .ok_or_else(|| anyhow!("--responses: unknown response '{r}'"))
                    })
                    .collect::<anyhow::Result<_>>()
                    .map_err(input)?;
                let runs = doe::runs(&factors, plan);
                let y = doe::virtual_tests(
                    &design,
                    &factors,
                    &runs,
                    &responses,
                    &valve_designer::io::reference::default_reference(),
                    &AtomicBool::new(false),
                    &std::sync::atomic::AtomicUsize::new(0),
                )
                .map_err(|e| input(e.into()))?;
                let keys = responses.iter().map(|r| r.key().to_string()).collect();
                let labels = responses.iter().map(|r| r.label().to_string()).collect();
                (
                    factors,
                    keys,
                    labels,
                    runs,
                    y,
                    format!("virtual tests, {plan:?}"),
                )
            };
            let goals = parse_goals(&goals, &keys).map_err(input)?;
            let table = csv::doe_to_csv(&factors, &keys, &runs, &y);
            if let Some(path) = &csv_path {
                valve_designer::export::write_atomic(path, table.as_bytes())
                    .map_err(|e| internal(e.into()))?;
            }
            let surfaces = doe::fit_all(&factors, &runs, &y);
            let mut s = format!("{} runs ({source})\n\n{table}\n", runs.len());
            for (label, surf) in labels.iter().zip(&surfaces) {
                let _ = writeln!(
                    s,
                    "{label}: R² = {:.5}, adjusted {:.5}",
                    surf.r2, surf.adjusted_r2
                );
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
            }
            if !goals.is_empty() {
                let o = doe::optimize(&factors, &surfaces, &goals);
                let _ = writeln!(s, "\noptimum (overall desirability {:.4}):", o.overall);
                for (f, v) in factors.iter().zip(&o.values) {
                    let _ = writeln!(s, "  {} = {v:.4}", f.key);
                }
                for ((label, p), d) in labels.iter().zip(&o.predicted).zip(&o.desirability) {
                    let _ = writeln!(s, "  {label}: predicted {p:.4}, desirability {d:.3}");
                }
            }
            Ok(s)
        }
        Some(Command::Montecarlo {
            design,
            samples,
            seed,
            tolerances,
            csv: csv_path,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            if !(1..=1_000_000).contains(&samples) {
                return Err(input(anyhow!(
                    "--samples = {samples}: must be in 1…1000000"
                )));
            }
            let mut tol = montecarlo::default_tolerances();
            for t in &tolerances {
                let parsed = parse_tolerance(t).map_err(input)?;
                match tol.iter_mut().find(|x| x.key == parsed.key) {
                    Some(x) => *x = parsed,
                    None => tol.push(parsed),
                }
            }
            let options = montecarlo::McOptions {
                samples,
                seed,
                tolerances: tol,
                ..montecarlo::McOptions::default()
            };
            let r = montecarlo::monte_carlo(
                &design,
                &valve_designer::io::reference::default_reference(),
                &options,
                &AtomicBool::new(false),
                &std::sync::atomic::AtomicUsize::new(0),
            )
            .map_err(|e| input(anyhow!(e)))?;
            if let Some(path) = &csv_path {
                valve_designer::export::write_atomic(path, csv::montecarlo_to_csv(&r).as_bytes())
                    .map_err(|e| internal(e.into()))?;
            }
            Ok(montecarlo_text(&r, seed))
        }
        Some(Command::OptimizeTrapezoid {
            design,
            reference,
            with_bode,
            template,
            out,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            let reference =
                load_reference(&reference, &AnalysisOptions::default()).map_err(input)?;
            let template = if with_bode {
                Some(load_template(template.as_deref()).map_err(input)?)
            } else {
                None
            };
            let o = predesign::optimize_trapezoid(
                &design,
                &reference,
                (0.090, 0.130),
                template.as_ref(),
                300,
                &Progress::default(),
            )
            .map_err(|e| internal(e.into()))?;
            let mut s = format!(
                "trapezoid optimum: a = {:.4} mm, S_max = {:.4} mm² (b = {:.4} mm)\n  worst |Δv| {:.2} mm/s, no-load speeds {:.1} / {:.1} mm/s{}\n  constraints {} ({} evaluations)\n",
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
                o.evaluations
            );
            if let Some(name) = &o.template {
                let _ = writeln!(s, "  Bode template: {name}");
            }
            if let Some(path) = &out {
                valve_designer::export::write_atomic(path, o.design.to_toml_string().as_bytes())
                    .map_err(|e| internal(e.into()))?;
                let _ = writeln!(s, "written to {}", path.display());
            }
            Ok(s)
        }
        Some(Command::Fit {
            design,
            measured,
            params,
            out,
            format,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            let data = load_measured(&measured).map_err(input)?;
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
                &Progress::default(),
            )
            .map_err(|e| input(e.into()))?;
            if let Some(path) = &out {
                valve_designer::export::write_atomic(
                    path,
                    result.design.to_toml_string().as_bytes(),
                )
                .map_err(|e| internal(e.into()))?;
            }
            Ok(match format {
                ReportFormat::Text => fit_text(&result, out.as_deref()),
                ReportFormat::Json => format!("{}\n", fit_json(&result)),
            })
        }
        Some(Command::Asymptotic {
            design,
            measured,
            metrology_um,
            offsets_um,
            target_um,
            format,
        }) => {
            let design = load_design(&design).map_err(input)?;
            let servo = design.to_servo().map_err(|e| input(e.into()))?;
            let data = load_measured(&measured).map_err(input)?;
            let (Some(p1), Some(p2)) = (&data.p1_pa, &data.p2_pa) else {
                return Err(input(anyhow!(
                    "{}: the asymptotic method needs p1_bar and p2_bar columns",
                    measured.display()
                )));
            };
            let four = |v: &Option<Vec<f64>>, flag: &str| -> anyhow::Result<Option<[f64; 4]>> {
                v.as_ref()
                    .map(|v| {
                        <[f64; 4]>::try_from(v.as_slice()).map_err(|_| {
                            anyhow!("{flag} needs 4 values a,b,c,d (µm), got {}", v.len())
                        })
                    })
                    .transpose()
            };
            let metrology = four(&metrology_um, "--metrology-um").map_err(input)?;
            let target = four(&target_um, "--target-um").map_err(input)?;
            let offsets = match &offsets_um {
                Some(v) if v.len() == 2 => Some((v[0], v[1])),
                Some(v) => {
                    return Err(input(anyhow!(
                        "--offsets-um needs 2 values (a+b),(c+d) in µm, got {}",
                        v.len()
                    )));
                }
                None => None,
            };
            let fit = fit_asymptotes(
                &data.opening_m(servo.valve.x_max_m),
                p1,
                p2,
                servo.supply_pa,
                servo.return_pa,
            )
            .map_err(|e| input(e.into()))?;
            Ok(asymptotic_output(&fit, metrology, offsets, target, format))
        }
        Some(Command::Export {
            rrd,
            design,
            reference,
            with_bode,
            template,
        }) => {
            let design = load_design(&design).map_err(input)?;
            let servo = design.to_servo().map_err(|e| input(e.into()))?;
            let options = AnalysisOptions::default();
            let reference = load_reference(&reference, &options).map_err(input)?;
            let template = load_template(template.as_deref()).map_err(input)?;
            let (analysis, closed_loop) =
                analyze_with_closed_loop(&design, &servo, &reference, &template, with_bode)?;
            let export = rerun_export::DesignExport {
                design: &design,
                analysis: &analysis,
                spec: &analysis.spec,
                reference: &reference,
                closed_loop: closed_loop.as_ref().map(|c| (c, &template)),
                pins: &[],
            };
            rerun_export::export_design(&export, &rrd).map_err(|e| internal(e.into()))?;
            Ok(format!("wrote {}\n", rrd.display()))
        }
        Some(Command::Bode {
            design,
            model,
            amplitude_mm,
            freqs_hz,
            template,
            format,
        }) => {
            let design = load_design(&design).map_err(input)?;
            let servo = design.to_servo().map_err(|e| input(e.into()))?;
            if !(amplitude_mm.is_finite() && amplitude_mm > 0.0 && amplitude_mm <= 50.0) {
                return Err(input(anyhow!(
                    "--amplitude-mm = {amplitude_mm}: must be in (0, 50] mm"
                )));
            }
            let freqs = freqs_hz.unwrap_or_else(bode::default_freqs_hz);
            check_freqs(&freqs).map_err(input)?;
            let template = load_template(template.as_deref()).map_err(input)?;
            let dynamics = design.dynamics_or_default();
            let options = ClosedLoopOptions {
                model: match model {
                    Some(ModelArg::QuasiStatic) => ModelKind::QuasiStatic,
                    Some(ModelArg::Dynamic) => ModelKind::Dynamic,
                    None => dynamics.model,
                },
                dynamics: dynamics.to_model(),
                freqs_hz: freqs,
                amplitude_m: amplitude_mm * 1e-3,
                ..ClosedLoopOptions::default()
            };
            let result = closed_loop_analysis(
                &servo,
                &options,
                &template,
                &AtomicBool::new(false),
                &|_, _| {},
            )
            .map_err(|e| internal(e.into()))?;
            let table = BodeTable::new(&design.name, &result);
            if let Some(key) = table.non_finite_key() {
                return Err(internal(anyhow!("internal error: {key} is not finite")));
            }
            Ok(match format {
                CurvesFormat::Csv => table.to_csv(),
                CurvesFormat::Json => format!("{}\n", table.to_json()),
            })
        }
        Some(Command::Screenshot {
            out,
            design,
            size,
            view,
            sweep,
        }) => {
            let design = load_design(&design).map_err(input)?;
            design.validate().map_err(|e| input(e.into()))?;
            let spec = screenshot::ScreenshotSpec {
                design,
                size,
                tab: if sweep { Tab::Sweep } else { view.into() },
                sweep,
            };
            screenshot::screenshot(&spec, &out).map_err(internal)?;
            Ok(format!("wrote {}\n", out.display()))
        }
        Some(Command::Presets) => {
            let mut out = String::new();
            for p in presets::PRESETS {
                let design = presets::load(p.name).map_err(|e| internal(e.into()))?;
                let _ = writeln!(out, "{:<18} {}", p.name, design.name);
            }
            Ok(out)
        }
        Some(Command::Curves {
            design,
            points,
            format,
        }) => {
            let design = load_design(&design).map_err(input)?;
            let servo = design.to_servo().map_err(|e| input(e.into()))?;
            if !(analysis::statics::curves::MIN_POINTS..=analysis::statics::curves::MAX_POINTS)
                .contains(&points)
            {
                return Err(input(anyhow!(
                    "--points = {points}: must be in {}…{}",
                    analysis::statics::curves::MIN_POINTS,
                    analysis::statics::curves::MAX_POINTS
                )));
            }
            let curves = analysis::statics::curves::static_curves(&servo, points)
                .map_err(|e| internal(e.into()))?;
            match format {
                CurvesFormat::Csv => csv::curves_to_csv(&curves).map_err(|e| internal(e.into())),
                CurvesFormat::Json => curves_json(&curves).map_err(internal),
            }
        }
        Some(Command::Report {
            design,
            reference,
            template,
            format,
        }) => {
            let design = load_design(&design).map_err(input)?;
            let servo = design.to_servo().map_err(|e| input(e.into()))?;
            let options = AnalysisOptions::default();
            let reference = load_reference(&reference, &options).map_err(input)?;
            let template = load_template(template.as_deref()).map_err(input)?;
            let (analysis, closed_loop) =
                analyze_with_closed_loop(&design, &servo, &reference, &template, true)?;
            let closed_loop =
                closed_loop.ok_or_else(|| internal(anyhow!("closed loop missing")))?;
            let mut report = Report::new(
                &design.name,
                servo.valve.x_max_m,
                options.spec.bodies,
                &analysis,
                Some(&reference),
            );
            report.bode = Some(BodeSummary::new(&closed_loop));
            if let Some(key) = report.non_finite_key() {
                return Err(internal(anyhow!("internal error: {key} is not finite")));
            }
            Ok(match format {
                ReportFormat::Text => report.to_text(),
                ReportFormat::Json => format!("{}\n", report.to_json()),
            })
        }
    }
}

fn read_file(path: &Path) -> anyhow::Result<String> {
    Ok(valve_designer::io::read_text(path)?)
}

fn load_design(args: &DesignArgs) -> anyhow::Result<Design> {
    let source = match (&args.design, &args.preset) {
        (Some(path), _) => DesignSource::File(path.clone()),
        (None, Some(name)) => DesignSource::Preset(name.clone()),
        (None, None) => DesignSource::Default,
    };
    Ok(valve_designer::io::design::load(&source)?)
}

fn load_reference(
    args: &ReferenceArgs,
    options: &AnalysisOptions,
) -> anyhow::Result<SpeedReference> {
    let choice = if let Some(path) = &args.reference {
        ReferenceChoice::DesignFile(path.clone())
    } else if let Some(name) = &args.reference_preset {
        ReferenceChoice::Preset(name.clone())
    } else if let Some(path) = &args.reference_csv {
        ReferenceChoice::MeasuredCsv(path.clone())
    } else {
        ReferenceChoice::Shipped
    };
    Ok(valve_designer::io::reference::load(
        &choice,
        options.points,
    )?)
}

/// The static analysis and, when asked, the closed loop (the design's model, the
/// template's check) with the spec sheet including the closed-loop items.
fn analyze_with_closed_loop(
    design: &Design,
    servo: &valve_designer::model::Servo,
    reference: &SpeedReference,
    template: &Template,
    closed: bool,
) -> Result<
    (
        analysis::Analysis,
        Option<valve_designer::analysis::dynamics::closed_loop::ClosedLoopResult>,
    ),
    Failure,
> {
    let options = AnalysisOptions::default();
    let mut analysis =
        analysis::analyze(servo, design.oil_temperature_c(), Some(reference), &options)
            .map_err(|e| internal(e.into()))?;
    let closed_loop = if closed {
        let dynamics = design.dynamics_or_default();
        let cl_options = ClosedLoopOptions {
            model: dynamics.model,
            dynamics: dynamics.to_model(),
            ..ClosedLoopOptions::default()
        };
        Some(
            closed_loop_analysis(
                servo,
                &cl_options,
                template,
                &AtomicBool::new(false),
                &|_, _| {},
            )
            .map_err(|e| internal(e.into()))?,
        )
    } else {
        None
    };
    analysis.spec = options.spec.check(
        &analysis.figures,
        &SheetInputs {
            mixability: analysis.mixability.as_ref(),
            oil_temperature_c: design.oil_temperature_c(),
            closed_loop: closed_loop.as_ref(),
        },
    );
    Ok((analysis, closed_loop))
}

fn load_measured(
    path: &Path,
) -> anyhow::Result<valve_designer::analysis::bench::measured::MeasuredData> {
    let text = read_file(path)?;
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    valve_designer::io::measured::read_measured(&text, &name)
        .with_context(|| format!("invalid measured CSV {}", path.display()))
}

fn fit_text(r: &fit::FitResult, out: Option<&Path>) -> String {
    let mut s = format!("Model update: {}\n\n", r.verdict());
    let _ = writeln!(
        s,
        "  {:<12} {:>12} {:>12} {:>12}",
        "parameter", "start", "fitted", "± 1σ"
    );
    for v in &r.values {
        let unit = v.param.range().unit;
        let _ = writeln!(
            s,
            "  {:<12} {:>12.4} {:>12.4} {:>12.4} {unit}{}",
            v.param.key(),
            v.initial,
            v.value,
            v.std_error,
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
            a.worst_at_m * 1e3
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

fn fit_json(r: &fit::FitResult) -> String {
    let values: Vec<serde_json::Value> = r
        .values
        .iter()
        .map(|v| serde_json::json!({"param": v.param.key(), "unit": v.param.range().unit, "initial": v.initial, "value": v.value, "std_error": if v.std_error.is_finite() { Some(v.std_error) } else { None }, "at_bound": v.at_bound}))
        .collect();
    let errors =
        |e: &[valve_designer::analysis::bench::measured::CurveError]| -> Vec<serde_json::Value> {
            e.iter().map(|c| serde_json::json!({"quantity": c.quantity.label(), "max_pct_fs": c.max_pct_fs, "rms_pct_fs": c.rms_pct_fs, "worst_at_mm": c.worst_at_m * 1e3})).collect()
        };
    let v = serde_json::json!({
        "verdict": r.verdict(),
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
    metrology: Option<[f64; 4]>,
    offsets: Option<(f64, f64)>,
    target: Option<[f64; 4]>,
    format: ReportFormat,
) -> String {
    let um = |m: f64| m * 1e6;
    let calibration = metrology
        .map(|m| Calibration::from_metrology(f, m.map(|v| v * 1e-6)))
        .or_else(|| {
            offsets.map(|(ab, cd)| Calibration {
                offset_ab_m: ab * 1e-6,
                offset_cd_m: cd * 1e-6,
            })
        });
    let estimate = calibration.map(|c| c.estimate(f));
    let plan = estimate.zip(target).map(|(e, t)| {
        grind_plan(
            e,
            t.map(|v| v * 1e-6),
            metrology.map(|m| m.map(|v| v * 1e-6)),
        )
    });
    match format {
        ReportFormat::Json => {
            let v = serde_json::json!({
                "x11_um": um(f.x11_m), "x12_um": um(f.x12_m), "x21_um": um(f.x21_m), "x22_um": um(f.x22_m),
                "width_ab_um": um(f.width_ab_m()), "width_cd_um": um(f.width_cd_m()),
                "hydraulic_null_um": um(f.x_eq_m), "equilibrium_pressure_bar": f.p_eq_pa / 1e5,
                "quality_pct": f.quality_pct, "trusted": f.trusted(),
                "offsets_um": calibration.map(|c| [um(c.offset_ab_m), um(c.offset_cd_m)]),
                "estimated_sums_um": estimate.map(|e| [um(e.0), um(e.1)]),
                "grind_um": plan.map(|p| p.map(um)),
            });
            format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
        }
        ReportFormat::Text => {
            let mut s = String::new();
            let _ = writeln!(s, "Asymptotic pressure-gain fit (SPEC §10)");
            let _ = writeln!(
                s,
                "  P1 ramp x11 → x12       {:.2} → {:.2} µm (width {:.2} µm ~ X_a,app + X_b,app)",
                um(f.x11_m),
                um(f.x12_m),
                um(f.width_ab_m())
            );
            let _ = writeln!(
                s,
                "  P2 ramp x21 → x22       {:.2} → {:.2} µm (width {:.2} µm ~ X_c,app + X_d,app)",
                um(f.x21_m),
                um(f.x22_m),
                um(f.width_cd_m())
            );
            let _ = writeln!(s, "  hydraulic null          {:.2} µm", um(f.x_eq_m));
            let _ = writeln!(s, "  equilibrium pressure    {:.2} bar", f.p_eq_pa / 1e5);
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
            if let Some(c) = calibration {
                let _ = writeln!(
                    s,
                    "  offsets (a+b), (c+d)    {:.2}, {:.2} µm{}",
                    um(c.offset_ab_m),
                    um(c.offset_cd_m),
                    if metrology.is_some() {
                        " (calibrated from this metrology: pass them with --offsets-um next time)"
                    } else {
                        ""
                    }
                );
            }
            if let Some((ab, cd)) = estimate {
                let _ = writeln!(
                    s,
                    "  estimated sums          a+b = {:.2} µm, c+d = {:.2} µm",
                    um(ab),
                    um(cd)
                );
            }
            if let Some(p) = plan {
                let _ = writeln!(
                    s,
                    "  grind                   a {:.1}, b {:.1}, c {:.1}, d {:.1} µm",
                    um(p[0]),
                    um(p[1]),
                    um(p[2]),
                    um(p[3])
                );
            }
            s
        }
    }
}

fn parse_factors(specs: &[String], design: &Design) -> anyhow::Result<Vec<doe::Factor>> {
    let known: Vec<String> = design
        .numeric_parameters()
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    specs
        .iter()
        .map(|spec| {
            let (key, levels) = spec
                .split_once('=')
                .ok_or_else(|| anyhow!("--factor {spec}: expected KEY=L1,L2,…"))?;
            let key = key.trim();
            if !known.iter().any(|k| k == key) && key != "fluid.temperature_c" {
                return Err(anyhow!(
                    "--factor {key}: not a numeric design parameter (known: {})",
                    known.join(", ")
                ));
            }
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
                key: key.to_string(),
                levels,
                discrete: key == "slot.count",
            })
        })
        .collect()
}

fn parse_goals(specs: &[String], responses: &[String]) -> anyhow::Result<Vec<doe::Desirability>> {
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

fn parse_tolerance(spec: &str) -> anyhow::Result<montecarlo::Tolerance> {
    let (key, rest) = spec
        .split_once('=')
        .ok_or_else(|| anyhow!("--tolerance {spec}: expected KEY=DIST:…"))?;
    let (kind, values) = rest
        .split_once(':')
        .ok_or_else(|| anyhow!("--tolerance {key}: expected DIST:values"))?;
    let v: Vec<f64> = values
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow!("--tolerance {key}: values must be numbers"))?;
    let dist = match (kind.trim(), v.as_slice()) {
        ("uniform", [lo, hi]) if lo <= hi => montecarlo::Dist::Uniform { lo: *lo, hi: *hi },
        ("normal", [sd]) if *sd >= 0.0 => montecarlo::Dist::Normal { sd: *sd },
        ("tnormal", [sd, limit]) if *sd >= 0.0 && *limit >= 0.0 => {
            montecarlo::Dist::TruncatedNormal {
                sd: *sd,
                limit: *limit,
            }
        }
        _ => {
            return Err(anyhow!(
                "--tolerance {key}: expected uniform:LO,HI (LO ≤ HI) | normal:SD | tnormal:SD,LIMIT"
            ));
        }
    };
    Ok(montecarlo::Tolerance {
        key: key.trim().to_string(),
        dist,
    })
}

fn montecarlo_text(r: &montecarlo::McResult, seed: u64) -> String {
    let mut s = format!(
        "Tolerance Monte Carlo: {} samples, seed {seed}; overall pass rate {:.1} %\n\n",
        r.samples.len(),
        r.overall_pass_rate()
    );
    for ((id, rate), (_, text)) in r.pass_rates().iter().zip(&r.items) {
        let _ = writeln!(
            s,
            "  {:<46} {}",
            text,
            rate.map_or("not computed".to_string(), |v| format!("{v:.1} % pass"))
        );
        let _ = id;
    }
    let _ = writeln!(
        s,
        "\n  output                       mean        min         max"
    );
    for (k, name) in montecarlo::OUTPUTS.iter().enumerate() {
        let v = r.output(k);
        if v.is_empty() {
            continue;
        }
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let _ = writeln!(s, "  {name:<26} {mean:>10.4} {lo:>10.4} {hi:>10.4}");
    }
    let _ = writeln!(
        s,
        "\n  what drives failures (Spearman rank correlation with failing)"
    );
    for (key, rho) in r.failure_drivers() {
        let _ = writeln!(s, "  {key:<32} {rho:>+7.3}");
    }
    s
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

fn load_template(path: Option<&Path>) -> anyhow::Result<Template> {
    let choice = path.map_or(TemplateChoice::Shipped, |p| {
        TemplateChoice::File(p.to_path_buf())
    });
    Ok(valve_designer::io::templates::load(&choice)?)
}

fn curves_json(curves: &analysis::CurveSet) -> anyhow::Result<String> {
    let rows: Vec<serde_json::Map<String, serde_json::Value>> = csv::curve_rows(curves)
        .iter()
        .map(|row| {
            csv::CURVE_COLUMNS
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
