//! The command line's arguments (clap): one struct per command, the shared design and
//! reference arguments, the output formats.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::analysis;
use crate::io::design::DesignSource;
use crate::io::reference::ReferenceChoice;
use crate::ui::Tab;

pub use super::doe_args::{DoeArgs, PlanArg};

pub use super::inputs::template_choice;
pub use super::shared_args::{DesignArgs, ReferenceArgs, SpecArgs};

/// The command line.
#[derive(Parser)]
#[command(
    name = "valve-designer",
    version,
    about = "Servo valve designer: metering valve, speed gain and spec sheet of a hydro-mechanical servoactuator",
    after_help = "Without a command it opens the window (it needs a Vulkan or GL driver). No command opens the window: each prints its result (text, CSV or JSON) and exits."
)]
pub struct Cli {
    /// The command; none opens the window.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands (none: the window).
#[derive(Subcommand)]
pub enum Command {
    /// List the shipped preset designs.
    Presets,
    /// Print the static curves, one row per opening: opening_pct, opening_mm, flow_l_min,
    /// p1_bar, p2_bar, dp_bar, leakage_l_min, speed_mm_s.
    Curves(CurvesArgs),
    #[cfg(feature = "screenshot")]
    /// Render the window headless (wgpu, as the UI tests) to a PNG.
    Screenshot(ScreenshotArgs),
    /// Print every derived figure, mixability and the specification sheet.
    Report(ReportArgs),
    /// Export the design as a Rerun recording (.rrd) for a design review: parameters,
    /// every static curve, load/speed, spec sheet, design TOML (and Bode with --with-bode).
    Export(ExportArgs),
    /// One figure as SVG or PNG (SPEC §19): the same curves, axes and legend as the
    /// window's plot, `--compare-with` overlaid dashed.
    Plot(super::review::PlotArgs),
    /// The design review (SPEC §19): one self-contained HTML file with the provenance, the
    /// parameters, the slot, every curve, the sheet with its reasons, and with
    /// `--compare-with` both designs overlaid and their differences.
    Review(super::review::ReviewArgs),
    /// Model update: fit design parameters to measured test-bench curves (CSV).
    Fit(FitArgs),
    /// Asymptotic pressure-gain method (SPEC §10): asymptotes, hydraulic null, quality;
    /// offset calibration from a metrology, overlap-sum estimates and a grinding plan.
    Asymptotic(AsymptoticArgs),
    /// The servo's speed gain and mixability predicted from a valve flow-gain test alone
    /// (SPEC E16): CSV with opening_mm or opening_pct, flow_l_min, optional pc_bar, pv_bar.
    SpeedFromFlow(SpeedFromFlowArgs),
    /// Pre-design (SPEC §10): step the slot width (rectangle) or, with --a-mm, the
    /// trapezoid's full-open area, σ sized for the seized consumption, until both no-load
    /// speeds are within ±10 % of the band centre.
    Predesign(PredesignArgs),
    /// Design of experiments: plan, virtual tests, quadratic surfaces (R², ANOVA) and the
    /// desirability optimum.
    Doe(DoeArgs),
    /// Tolerance Monte Carlo: pass rate per spec item, histograms' data, failure drivers.
    Montecarlo(super::montecarlo::MontecarloArgs),
    /// Tolerance allocation (SPEC §16): the cheapest manufacturing tolerances (cost
    /// A + B/t each) whose Monte Carlo yield over every spec item reaches a target; the
    /// cost–yield curve; written as a tolerance file for `montecarlo --tolerances`.
    Allocate(super::montecarlo::AllocateArgs),
    /// Trapezoid explorer: optimise a and S_max for the smallest worst |Δv| with the
    /// no-load speeds in the band (and the Bode template with --with-bode).
    OptimizeTrapezoid(OptimizeTrapezoidArgs),
    /// Inverse slot design (SPEC §14): the best rectangle, trapezoid and m-segment profile
    /// for the reference speed gain, σ sized for the seized consumption, the no-load
    /// speeds in the band, the manufacturing limits held.
    InverseSlot(InverseSlotArgs),
    /// Closed-loop Bode diagram (transferometer) against a template: one row per
    /// frequency with freq_hz, gain_db, phase_deg, the template limits and the verdict.
    Bode(BodeArgs),
    /// The two bodies in tandem (SPEC §13): desynchronisation at the lever, force
    /// fighting (at δ and against δ over ±100 µm), tandem no-load speeds, one circuit lost.
    Tandem(TandemArgs),
    /// The main spool seized in its back-up spool (SPEC §13): seized consumption cases 3
    /// and 4, the degraded speed gain, no-load speeds, pilot force, whether a null exists.
    Degraded(DegradedArgs),
    /// The reachable amplitude–frequency domain of the rod (SPEC §15, E17): the stroke,
    /// speed and acceleration limits, the low-amplitude limit, the hydraulic natural
    /// frequency and the largest amplitude per frequency.
    Reachable(ReachableArgs),
    /// The stability matrix (SPEC §15): the dynamic model under steps, sines and moves
    /// onto the end stops, with the anchorage, mass and load of `[stability]`; each run
    /// settles or holds a limit cycle (amplitude, frequency).
    Stability(StabilityArgs),
    /// The grinding campaign (SPEC §16): valves machined with oversized overlaps, ground
    /// by the asymptotic method until every overlap is within its target; tests per valve
    /// (mean, 95th percentile), scrap, and the safety margin that minimises their cost.
    GrindingCampaign(super::campaign::GrindingCampaignArgs),
    /// The chamber areas one body needs for required forces at full pressure (SPEC §17,
    /// E19): S1, S2 and α = S1/S2.
    JackSize(super::jack::JackSizeArgs),
    /// Two designs side by side (SPEC §17), for a design review: the parameters that
    /// differ, both spec sheets with each item's change, the curves' largest
    /// differences, speeds both ways and their symmetry, the rest force at null and the
    /// zero-force opening, leakage, seized consumption, slot geometries to make.
    Compare(super::compare::CompareArgs),
    /// The base study (SPEC §18.1): the small base swept at the design's S_max and σ,
    /// each base through the workflow (worst |Δv|, speeds and slopes at 5/10/20 %,
    /// linearity, Bode margins to the templates, small amplitude, the sheet), and the
    /// pick of a rule with why: mixability (smallest |Δv|) or control (the study's).
    SweepBase(super::base_study::SweepBaseArgs),
    /// Servo-level model update (SPEC §17): seal frictions, each body's supply, lever
    /// ratio, moving mass, fitted to servo-bench speeds and a time response.
    FitServo(super::servo_fit::FitServoArgs),
}

/// Arguments of `tandem`.
#[derive(Args)]
pub struct TandemArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub body2: Body2Args,
    /// Desynchronisation at the spool δ (µm, −100…100): body 2's valve sees X + δ;
    /// default: the design's `[tandem] desync_um`.
    #[arg(long, value_name = "UM", allow_negative_numbers = true)]
    pub desync_um: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// Body 2 from another design: `--body2 FILE | --body2-preset NAME` (its edges, flow,
/// restriction and supply are used; the slot, stroke and jack stay body 1's).
#[derive(Args)]
#[group(multiple = false)]
pub struct Body2Args {
    /// Body 2's design file (TOML).
    #[arg(long = "body2", value_name = "FILE")]
    pub body2: Option<PathBuf>,
    /// Body 2's preset name.
    #[arg(long = "body2-preset", value_name = "NAME")]
    pub body2_preset: Option<String>,
}

impl Body2Args {
    /// Where body 2 comes from, if given.
    #[must_use]
    pub fn source(&self) -> Option<DesignSource> {
        match (&self.body2, &self.body2_preset) {
            (Some(path), _) => Some(DesignSource::File(path.clone())),
            (None, Some(name)) => Some(DesignSource::Preset(name.clone())),
            (None, None) => None,
        }
    }
}

/// Arguments of `degraded`.
#[derive(Args)]
pub struct DegradedArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Where the main spool is seized in its back-up spool, X_s (mm, within ±x_max);
    /// default +x_max.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub seized_mm: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// Which servo `curves` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CurvesMode {
    /// One body, nominal (the design).
    Nominal,
    /// Both bodies on the rod (E15): speed, each body's pressures and force.
    Tandem,
    /// Body 1's circuit lost: body 2 drives against both bodies' seals.
    #[value(name = "body1-lost")]
    Body1Lost,
    /// Body 2's circuit lost: body 1 drives.
    #[value(name = "body2-lost")]
    Body2Lost,
    /// The main spool seized at +x_max (or --seized-mm) in its back-up spool.
    Seized,
}

/// Arguments of `curves`.
#[derive(Args)]
pub struct CurvesArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Openings over ±x_max.
    #[arg(long, default_value_t = analysis::statics::curves::DEFAULT_POINTS)]
    pub points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CurvesFormat::Csv)]
    pub format: CurvesFormat,
    /// Operating mode (SPEC §13): the nominal body, the tandem, a lost circuit, or the
    /// main spool seized.
    #[arg(long, value_enum, default_value_t = CurvesMode::Nominal)]
    pub mode: CurvesMode,
    /// With `--mode seized`: where the main spool is seized, X_s (mm); default +x_max.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub seized_mm: Option<f64>,
}

/// Arguments of `screenshot`.
#[derive(Args)]
pub struct ScreenshotArgs {
    /// Output PNG file.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Window size in pixels.
    #[arg(long, value_name = "WxH", default_value = "1600x1000", value_parser = parse_size)]
    pub size: [f32; 2],
    /// Central view.
    #[arg(long, value_enum, default_value_t = Tab::Overview)]
    pub view: Tab,
    /// Run the small-base sweep first (shows the sweep view).
    #[arg(long)]
    pub sweep: bool,
}

/// Arguments of `report`.
#[derive(Args)]
pub struct ReportArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Bode template (TOML or CSV); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Also the whole sheet at the temperature corners (SPEC §15): −40 °C, the design's
    /// oil and +110 °C (MIL-H-83282), one column each (JSON: `corners`).
    #[arg(long)]
    pub corners: bool,
    /// Also allocate the tolerances (SPEC §16, as `allocate`, tens of seconds; JSON:
    /// `allocation`), with the allocation arguments below.
    #[arg(long)]
    pub allocate: bool,
    /// See the flattened arguments.
    #[command(flatten)]
    pub allocation: super::montecarlo::AllocationArgs,
    /// Skip the search for what would make each failing item pass (SPEC §18; by default
    /// each failing item has its `to_pass`: a few seconds on the quasi-static loop).
    #[arg(long)]
    pub no_to_pass: bool,
}

/// Arguments of `export`.
#[derive(Args)]
pub struct ExportArgs {
    /// Output recording.
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: PathBuf,
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Also compute the Bode diagram (the design's closed-loop model) and the template.
    #[arg(long)]
    pub with_bode: bool,
    /// Bode template (TOML or CSV) for --with-bode; default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Also allocate the tolerances (SPEC §16, as `allocate`, tens of seconds): the
    /// recording's *Tolerance allocation* document, with the allocation arguments below.
    #[arg(long)]
    pub allocate: bool,
    /// See the flattened arguments.
    #[command(flatten)]
    pub allocation: super::montecarlo::AllocationArgs,
    /// Also compare with this design (A; the exported one is B), as `compare` does: the
    /// recording's *Review* tab (SPEC §17). A file, or `preset:NAME`.
    #[arg(long, value_name = "FILE")]
    pub compare_with: Option<String>,
}

/// Arguments of `fit`.
#[derive(Args)]
pub struct FitArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Measured curves (CSV: opening_mm or opening_pct, and flow_l_min, p1_bar+p2_bar,
    /// leakage_l_min, speed_mm_s).
    #[arg(long, value_name = "FILE")]
    pub measured: PathBuf,
    /// Parameters to fit: cq, lambda_t, overlap_a…d, radius_a…d, clearance.
    #[arg(long, value_name = "P1,P2,…", value_delimiter = ',', required = true)]
    pub params: Vec<String>,
    /// Write the fitted design (TOML) here.
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub accuracy: super::shared_args::BenchAccuracyArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// Arguments of `asymptotic`.
#[derive(Args)]
pub struct AsymptoticArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Measured pressure gain (CSV with opening and p1_bar, p2_bar); not needed with
    /// `--sensitivity`.
    #[arg(long, value_name = "FILE", required_unless_present = "sensitivity")]
    pub measured: Option<PathBuf>,
    /// The method's sensitivity instead (§18.1, the study's Figs 43–44): the estimate's
    /// error on each pair's overlap sum against the edge radius (0…10 µm) and the
    /// clearance, from model-made curves, the offset calibrated at the design's radius
    /// and clearance; with `--tolerances`, σ_e over their distributions.
    #[arg(long)]
    pub sensitivity: bool,
    /// With `--sensitivity`: the tolerance file whose radius and clearance distributions
    /// give σ_e (the RMS of the error over them); default: the shipped tolerances.
    #[arg(long, value_name = "FILE", requires = "sensitivity")]
    pub tolerances: Option<PathBuf>,
    /// Metrology of this valve in this state: apparent overlaps a,b,c,d (µm) → calibrates.
    #[arg(long, value_name = "A,B,C,D", value_delimiter = ',')]
    pub metrology_um: Option<Vec<f64>>,
    /// A previous calibration: offsets (a+b),(c+d) (µm) → estimates the sums; with eq 49's
    /// cross offsets (a+d),(b+c) too (4 values, as a metrology run prints them) → the
    /// opposite-chamber differences.
    #[arg(long, value_name = "AB,CD[,AD,BC]", value_delimiter = ',')]
    pub offsets_um: Option<Vec<f64>>,
    /// One edge's apparent overlap measured in this step, e.g. `b=22.5` (µm): with eq 49's
    /// four relations it gives each apparent overlap alone (SPEC §18).
    #[arg(long, value_name = "EDGE=UM")]
    pub edge_metrology_um: Option<String>,
    /// Target apparent overlaps a,b,c,d (µm) → how much to grind on each flank.
    #[arg(long, value_name = "A,B,C,D", value_delimiter = ',')]
    pub target_um: Option<Vec<f64>>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub accuracy: super::shared_args::BenchAccuracyArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// Arguments of `speed-from-flow`.
#[derive(Args)]
pub struct SpeedFromFlowArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// The valve flow-gain test (CSV: opening_mm or opening_pct, flow_l_min signed,
    /// optional pc_bar and pv_bar).
    #[arg(long, value_name = "FILE")]
    pub measured: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CurvesFormat::Csv)]
    pub format: CurvesFormat,
    /// Specification limits (TOML, the keys of docs/model.md §11) for the mixability
    /// band; default: the SPEC's.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
}

/// Arguments of `inverse-slot`.
#[derive(Args)]
pub struct InverseSlotArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Segments m of the profile (1…8).
    #[arg(long, value_name = "M", default_value_t = 3)]
    pub segments: usize,
    /// Let the inner vertices move along s (else equally spaced).
    #[arg(long)]
    pub free_vertices: bool,
    /// Smallest width anywhere (mm).
    #[arg(long, value_name = "W", default_value_t = 0.1)]
    pub min_width_mm: f64,
    /// Largest |dw/ds| of a segment.
    #[arg(long, value_name = "S", default_value_t = 5.0)]
    pub max_slope: f64,
    /// Shortest segment (mm).
    #[arg(long, value_name = "L", default_value_t = 0.05)]
    pub min_segment_mm: f64,
    /// Write the m-segment design (TOML) here.
    #[arg(long, value_name = "F.toml")]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// Specification limits (TOML): the consumption target and the speed band; default:
    /// the SPEC's.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Design the adapted pair (SPEC §17, E20): chamber 2's slot is each candidate's with
    /// every width / α = S1/S2; the smallest width holds for chamber 2's.
    #[arg(long)]
    pub adapted: bool,
}

/// Arguments of `predesign`.
#[derive(Args)]
pub struct PredesignArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Trapezoid with this small base (mm); default: a rectangular slot.
    #[arg(long, value_name = "A")]
    pub a_mm: Option<f64>,
    /// Starting slot width of the rectangle (mm); default: the design's.
    #[arg(long, value_name = "W")]
    pub start_mm: Option<f64>,
    /// Seized-spool consumption target (L/min).
    #[arg(long, default_value_t = 4.0)]
    pub q_max_l_min: f64,
    /// Write the pre-designed design here.
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Write the buildable design instead (σ rounded to the manufacturing rules' step).
    #[arg(long, requires = "out")]
    pub buildable: bool,
    /// Specification limits (TOML): the manufacturing rules' restriction step.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
}

/// Arguments of `optimize-trapezoid`.
#[derive(Args)]
pub struct OptimizeTrapezoidArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Also keep the Bode diagram inside the template.
    #[arg(long)]
    pub with_bode: bool,
    /// Bode template (TOML or CSV) for --with-bode; default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// Write the optimised design here.
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Specification limits (TOML): the no-load speed band; default: the SPEC's.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
}

/// Arguments of `bode`.
#[derive(Args)]
pub struct BodeArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Closed-loop model; default: the design's [dynamics] model.
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Lever amplitude (mm).
    #[arg(long, value_name = "A", default_value_t = 1.0)]
    pub amplitude_mm: f64,
    /// Frequencies (Hz), increasing, comma-separated; default 21 log-spaced 0.1…10 Hz.
    #[arg(long, value_name = "F1,F2,…", value_delimiter = ',')]
    pub freqs_hz: Option<Vec<f64>>,
    /// Bode template (TOML or CSV); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// The whole servo in a mode of SPEC §13 with either model (SPEC §15): quasi-static on
    /// the mode's rod speed gain, or dynamic with both bodies' chambers on the rod;
    /// default: body 1 alone, as the valve's own loop.
    #[arg(long, value_enum)]
    pub mode: Option<ServoModeArg>,
    /// With `--mode tandem`: desynchronisation at the spool δ (µm, −100…100); default:
    /// the design's `[tandem] desync_um`.
    #[arg(
        long,
        value_name = "UM",
        allow_negative_numbers = true,
        requires = "mode"
    )]
    pub desync_um: Option<f64>,
    /// With `--mode seized`: where the main spool is seized, X_s (mm, ±x_max); default
    /// +x_max.
    #[arg(
        long,
        value_name = "MM",
        allow_negative_numbers = true,
        requires = "mode"
    )]
    pub seized_mm: Option<f64>,
    /// A measured frequency response (CSV `freq_hz, gain_db, phase_deg`, optional
    /// `amplitude_mm`), printed beside the model's: CSV columns `measured_gain_db`,
    /// `measured_phase_deg` at the model's frequencies; JSON `measured` with the model
    /// minus the measurement at each measured frequency.
    #[arg(long, value_name = "FILE.csv")]
    pub measured_bode: Option<PathBuf>,
    /// Build the template's lower limit from this measured frequency response (same CSV):
    /// its gain and phase at each of its frequencies inside the template, the template's
    /// upper limits kept (the source study's lower limit is the existing servo's response).
    #[arg(long, value_name = "FILE.csv")]
    pub template_lower_from: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CurvesFormat::Csv)]
    pub format: CurvesFormat,
    /// With `--format csv`: the verdict (design, model, template, margins) first, as `#`
    /// comment lines. Without it the CSV is plain: a header and one row per frequency.
    #[arg(long)]
    pub comments: bool,
}

/// Arguments of `reachable`.
#[derive(Args)]
pub struct ReachableArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Frequencies (Hz), increasing, comma-separated; default 31 log-spaced 0.1…100 Hz.
    #[arg(long, value_name = "F1,F2,…", value_delimiter = ',')]
    pub freqs_hz: Option<Vec<f64>>,
    /// Also find the boundary with the dynamic model at each frequency: the rod amplitude
    /// where the response falls 3 dB below its 1 mm one (both bodies on the rod; about 0.15 s per frequency on two cores).
    #[arg(long)]
    pub boundary: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// Arguments of `stability`.
#[derive(Args)]
pub struct StabilityArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Print run K's time trace (1-based, as the table numbers them) as CSV
    /// `t_s,lever_mm,rod_mm` instead of the table.
    #[arg(long, value_name = "K")]
    pub trace: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// The servo's mode in the closed loop (SPEC §15).
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum ServoModeArg {
    Tandem,
    Body1Lost,
    Body2Lost,
    Seized,
}

pub use super::shared_args::ModelArg;

/// Output format of tables.
#[derive(Clone, Copy, ValueEnum)]
#[allow(missing_docs)] // the variants are the command-line values, shown by --help
pub enum CurvesFormat {
    Csv,
    Json,
}

/// A `--size` that is not `WxH` within the range.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("--size = {text}: expected WxH with each in 320…8192, e.g. 1600x1000")]
pub struct SizeError {
    /// The text given.
    pub text: String,
}

/// `--size WxH`.
///
/// # Errors
/// [`SizeError`]: the expected form and range.
pub fn parse_size(text: &str) -> Result<[f32; 2], SizeError> {
    let err = || SizeError {
        text: text.to_string(),
    };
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

pub use super::formats::ReportFormat;

impl DesignArgs {
    /// Where the design comes from.
    #[must_use]
    pub fn source(&self) -> DesignSource {
        match (&self.design, &self.preset) {
            (Some(path), _) => DesignSource::File(path.clone()),
            (None, Some(name)) => DesignSource::Preset(name.clone()),
            (None, None) => DesignSource::Default,
        }
    }
}

impl ReferenceArgs {
    /// The chosen reference.
    #[must_use]
    pub fn choice(&self) -> ReferenceChoice {
        if let Some(path) = &self.reference {
            ReferenceChoice::DesignFile(path.clone())
        } else if let Some(name) = &self.reference_preset {
            ReferenceChoice::Preset(name.clone())
        } else if let Some(path) = &self.reference_csv {
            ReferenceChoice::MeasuredCsv(path.clone())
        } else {
            ReferenceChoice::Shipped
        }
    }
}
