//! The tolerance commands (SPEC §16): `montecarlo` (with a tolerance file, shards and
//! their merge) and `allocate`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use anyhow::anyhow;
use clap::Args;

use super::failure::{Failure, input, internal};
use super::formats::ReportFormat;
use super::inputs::load_template;
use super::shared_args::{DesignArgs, ReferenceArgs};
use super::shared_args::{load_design, load_reference};
use crate::analysis::explore::allocate::{self, AllocateOptions};
use crate::analysis::explore::montecarlo::{self, McResult, McSummary, Tolerance};
use crate::analysis::explore::tolerances::ToleranceSet;
use crate::design::{Design, Param};
use crate::export::csv;

/// The most samples of one run.
pub(super) const MAX_SAMPLES: usize = 1_000_000;

/// Arguments of `montecarlo`.
#[derive(Args)]
pub struct MontecarloArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Samples.
    #[arg(long, default_value_t = 1000, conflicts_with = "sample_range")]
    pub samples: usize,
    /// Seed (results are identical for the same seed on any number of threads).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The tolerance file (TOML: `[tolerances]` KEY = "DIST:…", `[cost.KEY]`); default:
    /// the shipped tolerances.
    #[arg(long = "tolerances", value_name = "FILE")]
    pub tolerance_file: Option<PathBuf>,
    /// Override or add a tolerance: KEY=uniform:LO,HI | normal:SD | tnormal:SD,LIMIT
    /// (deviation from nominal, file units; repeat).
    #[arg(long = "tolerance", value_name = "KEY=DIST:…")]
    pub tolerances: Vec<String>,
    /// Compute only samples A..B (A included, B not) of the run with this seed: the same
    /// draws and rows as the whole run, for a shard on a batch engine.
    #[arg(long, value_name = "A..B", value_parser = parse_range)]
    pub sample_range: Option<(usize, usize)>,
    /// Merge shard tables (`--csv` of `--sample-range` runs with the same design, seed,
    /// tolerances and spec): the same summary, pass rates and drivers as the whole run;
    /// nothing is recomputed but the nominal's sheet.
    #[arg(long, value_name = "SHARD.csv", num_args = 1.., conflicts_with_all = ["sample_range", "samples"])]
    pub merge: Vec<PathBuf>,
    /// Write every sample (deviations, the value and verdict of every spec item, pass) as
    /// CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Bode template (TOML or CSV) of the closed-loop items; default: the shipped
    /// provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: super::shared_args::SpecArgs,
    /// The static items only (faster): the closed-loop and redundancy items stay "not
    /// computed" and the seized consumption is the closed formula.
    #[arg(long)]
    pub statics_only: bool,
}

/// The allocation's own arguments, shared by `allocate` and `report`/`export --allocate`.
#[derive(Args)]
pub struct AllocationArgs {
    /// The yield to reach (%): the share of valves passing every item of the sheet.
    #[arg(long, value_name = "PCT", default_value_t = 99.0)]
    pub target_yield_pct: f64,
    /// Samples per yield estimate (the common random numbers, and the re-check).
    #[arg(long, default_value_t = 2000)]
    pub samples: usize,
    /// Seed of the common random numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Seed of the independent re-check; default: seed + 1.
    #[arg(long)]
    pub check_seed: Option<u64>,
    /// The tolerances it starts from (TOML); default: the shipped ones.
    #[arg(long = "tolerances", value_name = "FILE")]
    pub tolerance_file: Option<PathBuf>,
    /// Importance sampling near the failure boundary: half the samples drawn from
    /// tolerances K times wider (1…5; normal ones, a truncated one within its limit),
    /// each weighted by its likelihood ratio; 1 is the plain Monte Carlo. The output
    /// gives the effective sample size.
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub importance_widening: f64,
}

impl Default for AllocationArgs {
    /// The flags' defaults (`allocate` with no flag): clap's own, parsed.
    fn default() -> Self {
        use clap::{Args as _, FromArgMatches as _};
        let matches = Self::augment_args(clap::Command::new("defaults"))
            .no_binary_name(true)
            .get_matches_from(std::iter::empty::<&str>());
        #[allow(clippy::expect_used)]
        Self::from_arg_matches(&matches).expect("the allocation flags all have defaults")
    }
}

impl AllocationArgs {
    /// The flags given, by name, that differ from their defaults (`report` and `export`
    /// refuse them without `--allocate`).
    #[must_use]
    pub fn given(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if self.target_yield_pct != 99.0 {
            v.push("--target-yield-pct");
        }
        if self.samples != 2000 {
            v.push("--samples");
        }
        if self.seed != 1 {
            v.push("--seed");
        }
        if self.check_seed.is_some() {
            v.push("--check-seed");
        }
        if self.tolerance_file.is_some() {
            v.push("--tolerances");
        }
        if self.importance_widening != 1.0 {
            v.push("--importance-widening");
        }
        v
    }
}

/// Arguments of `allocate`.
#[derive(Args)]
pub struct AllocateArgs {
    /// See the flattened arguments.
    #[command(flatten)]
    pub design: DesignArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub allocation: AllocationArgs,
    /// See the flattened arguments.
    #[command(flatten)]
    pub spec: super::shared_args::SpecArgs,
    /// Bode template (TOML or CSV); default: the shipped provisional one.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// See the flattened arguments.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Write the allocated tolerances here (the tolerance file, read by `montecarlo
    /// --tolerances`; written atomically).
    #[arg(long, value_name = "FILE.toml")]
    pub out: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: ReportFormat,
}

/// A `--sample-range` that does not read.
#[derive(Debug, thiserror::Error)]
#[error("--sample-range = {0}: expected A..B with 0 ≤ A < B ≤ {MAX_SAMPLES}")]
pub struct SampleRangeError(String);

fn parse_range(text: &str) -> Result<(usize, usize), SampleRangeError> {
    let err = || SampleRangeError(text.to_string());
    let (a, b) = text.split_once("..").ok_or_else(err)?;
    let a: usize = a.trim().parse().map_err(|_| err())?;
    let b: usize = b.trim().parse().map_err(|_| err())?;
    (a < b && b <= MAX_SAMPLES)
        .then_some((a, b))
        .ok_or_else(err)
}

/// The tolerance set of `--tolerances FILE` (or the shipped one) with each
/// `--tolerance` applied.
fn tolerance_set(
    file: Option<&std::path::Path>,
    overrides: &[String],
) -> Result<ToleranceSet, Failure> {
    let mut set = match file {
        Some(path) => crate::io::tolerances::load_file(path).map_err(input)?,
        None => ToleranceSet::default(),
    };
    for t in overrides {
        set.set(parse_tolerance(t).map_err(input)?);
    }
    Ok(set)
}

/// The Monte Carlo options of the sheet in force.
pub(super) fn mc_options(
    design: &Design,
    spec: &super::shared_args::SpecArgs,
    template: Option<&std::path::Path>,
    statics_only: bool,
) -> Result<montecarlo::McOptions, Failure> {
    let limits = spec.limits()?;
    let template = load_template(template)?;
    Ok(montecarlo::McOptions {
        limits,
        closed_loop: (!statics_only).then(|| montecarlo::McClosedLoop {
            options: crate::analysis::closed_loop_options(design),
            template,
        }),
        redundancy: !statics_only,
        ..montecarlo::McOptions::default()
    })
}

/// `valve-designer montecarlo`.
///
/// # Errors
/// An argument or file out of range (exit code 2), named with its value.
pub fn montecarlo(args: &MontecarloArgs) -> Result<String, Failure> {
    let design = load_design(&args.design)?;
    design.validate()?;
    let reference = load_reference(&args.reference)?;
    let set = tolerance_set(args.tolerance_file.as_deref(), &args.tolerances)?;
    let (first, samples) = match args.sample_range {
        Some((a, b)) => (a, b - a),
        None => (0, args.samples),
    };
    if args.merge.is_empty() && !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(input(anyhow!(
            "--samples = {samples}: must be in 1…{MAX_SAMPLES}"
        )));
    }
    let options = montecarlo::McOptions {
        samples,
        seed: args.seed,
        tolerances: set.tolerances(),
        first_sample: first,
        ..mc_options(
            &design,
            &args.spec,
            args.template.as_deref(),
            args.statics_only,
        )?
    };
    let (items, summary) = if args.merge.is_empty() {
        // The run's rows as they finish, in index order: each is summed into the summary
        // and written to the CSV's temporary file, then let go — the command's memory is
        // flat in the number of samples; the file takes its place at the end.
        let mut file = args
            .csv
            .as_deref()
            .map(crate::export::AtomicFile::create)
            .transpose()
            .map_err(internal)?;
        let mut write_error = None;
        let (items, summary) = montecarlo::stream(
            &design,
            &reference,
            &options,
            montecarlo::Threads::All,
            &AtomicBool::new(false),
            &AtomicUsize::new(0),
            |prepared, rows| {
                let mut summary = McSummary::new(prepared.items.len(), options.tolerances.len());
                let mut line = String::new();
                if let Some(f) = &mut file {
                    line = csv::montecarlo_header(&options.tolerances, &prepared.items);
                    line.push('\n');
                    write_error = f.write(line.as_bytes()).err();
                }
                for row in rows {
                    if write_error.is_some() {
                        break;
                    }
                    summary.push(&row.sample);
                    if let Some(f) = &mut file {
                        line.clear();
                        csv::montecarlo_row(&mut line, row.index, &row.sample);
                        write_error = f.write(line.as_bytes()).err();
                    }
                }
                (prepared.items.clone(), summary)
            },
        )
        .map_err(|e| input(anyhow!(e)))?;
        if let Some(e) = write_error {
            return Err(internal(e));
        }
        if let Some(f) = file {
            f.commit().map_err(internal)?;
        }
        (items, summary)
    } else {
        let r = merge(&design, &reference, &options, &args.merge)?;
        if let Some(path) = &args.csv {
            crate::export::write_atomic(path, csv::montecarlo_to_csv(&r).as_bytes())
                .map_err(internal)?;
        }
        (r.items.clone(), r.summary())
    };
    Ok(montecarlo_text(
        &Summed {
            items: &items,
            tolerances: &options.tolerances,
            summary: &summary,
            first_sample: first,
        },
        args.seed,
        args.sample_range.is_some(),
    ))
}

/// The shards as one run: in the order of their first sample, contiguous from sample 0,
/// each row's deviations the draws of this seed and tolerances.
fn merge(
    design: &Design,
    reference: &crate::analysis::statics::mixability::SpeedReference,
    options: &montecarlo::McOptions,
    shards: &[PathBuf],
) -> Result<McResult, Failure> {
    let prepared =
        montecarlo::prepare(design, reference, options).map_err(|e| input(anyhow!(e)))?;
    let header = csv::montecarlo_header(&options.tolerances, &prepared.items);
    let mut tables = Vec::new();
    for path in shards {
        let text = crate::io::read_text(path).map_err(input)?;
        let table = crate::io::montecarlo_csv::read(
            &text,
            &header,
            options.tolerances.len(),
            prepared.items.len(),
        )
        .map_err(|e| input(anyhow!("{}: {e}", path.display())))?;
        for (k, s) in table.samples.iter().enumerate() {
            let index = table.first_sample + k;
            let drawn = montecarlo::draw_deviations(options.seed, index, &options.tolerances);
            if drawn != s.deviations {
                return Err(input(anyhow!(
                    "{}: sample {index}'s deviations are not the draws of seed {} with these \
                     tolerances (another seed or tolerance set?)",
                    path.display(),
                    options.seed
                )));
            }
        }
        // One row computed again: a shard of another design, spec limits, template or
        // transferometer draws the same deviations but does not give the same sheet.
        if let Some(row) = table.samples.first() {
            let again = montecarlo::evaluate_sample(
                design,
                reference,
                options,
                &prepared,
                &options.tolerances,
                row.deviations.clone(),
            )
            .map_err(|e| input(anyhow!(e)))?;
            let same_values = again
                .values
                .iter()
                .zip(&row.values)
                .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            if !same_values || again.verdicts != row.verdicts {
                return Err(input(anyhow!(
                    "{}: sample {} computed again does not give its row (a shard of another \
                     design, spec limits, template or transferometer?)",
                    path.display(),
                    table.first_sample
                )));
            }
        }
        tables.push((path, table));
    }
    tables.sort_by_key(|(_, t)| t.first_sample);
    let mut samples = Vec::new();
    for (path, table) in tables {
        if table.first_sample != samples.len() {
            return Err(input(anyhow!(
                "{}: starts at sample {}, expected {} (the shards must cover 0..N without \
                 gaps or overlaps)",
                path.display(),
                table.first_sample,
                samples.len()
            )));
        }
        samples.extend(table.samples);
    }
    Ok(McResult {
        items: prepared.items,
        samples,
        first_sample: 0,
        tolerances: options.tolerances.clone(),
        closed_loop: options.closed_loop.clone(),
    })
}

/// `valve-designer allocate`.
///
/// # Errors
/// An argument or file out of range (exit code 2), named with its value; the output file
/// that cannot be written.
/// The options of an allocation of `design` (the sheet of `spec` and `template`, the
/// quasi-static closed loop and the redundancy items, as the Monte Carlo).
///
/// # Errors
/// A file that cannot be read, `--samples` out of range (exit code 2).
pub fn allocation_options(
    design: &Design,
    args: &AllocationArgs,
    spec: &super::shared_args::SpecArgs,
    template: Option<&std::path::Path>,
) -> Result<AllocateOptions, Failure> {
    let set = tolerance_set(args.tolerance_file.as_deref(), &[])?;
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        return Err(input(anyhow!(
            "--samples = {}: must be in 1…{MAX_SAMPLES}",
            args.samples
        )));
    }
    Ok(AllocateOptions {
        target_yield_pct: args.target_yield_pct,
        mc: montecarlo::McOptions {
            samples: args.samples,
            seed: args.seed,
            ..mc_options(design, spec, template, false)?
        },
        check_seed: args.check_seed.unwrap_or(args.seed.wrapping_add(1)),
        set,
        curve_targets_pct: allocate::CURVE_TARGETS_PCT.to_vec(),
        importance: allocate::Importance::widened(args.importance_widening),
    })
}

/// `valve-designer allocate`.
///
/// # Errors
/// An argument or file out of range, a target that is not a yield (exit code 2).
pub fn allocate_command(args: &AllocateArgs) -> Result<String, Failure> {
    let design = load_design(&args.design)?;
    design.validate()?;
    let reference = load_reference(&args.reference)?;
    let options = allocation_options(
        &design,
        &args.allocation,
        &args.spec,
        args.template.as_deref(),
    )?;
    let a = allocate::allocate(
        &design,
        &reference,
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .map_err(input)?;
    let comment = format!(
        "Tolerances allocated by `valve-designer allocate` for a {} % yield: {}.\n\
         Yield {:.2} % (95 % lower bound {:.2} %) re-checked on seed {}, {} samples; cost \
         {:.2} (the starting tolerances: {:.2}).",
        a.target_yield_pct,
        if a.feasible {
            crate::export::allocation::verdict_text(&a)
        } else {
            "NOT MET, NOT FEASIBLE: these are the tightest tolerances (the best yield reachable)"
        },
        a.yield_pct,
        a.yield_lower_pct,
        a.check_seed,
        a.recheck_samples,
        a.cost,
        a.baseline_cost
    );
    crate::export::write_atomic(
        &args.out,
        crate::export::tolerances::to_toml(&a.set, &comment).as_bytes(),
    )
    .map_err(internal)?;
    Ok(match args.format {
        ReportFormat::Json => format!("{:#}\n", crate::export::allocation::to_json(&a)),
        ReportFormat::Text => crate::export::allocation::to_text(&a),
    })
}

fn parse_tolerance(spec: &str) -> anyhow::Result<Tolerance> {
    let (key, rest) = spec
        .split_once('=')
        .ok_or_else(|| anyhow!("--tolerance {spec}: expected KEY=DIST:…"))?;
    let key = key.trim();
    let param = Param::from_key(key).ok_or_else(|| {
        anyhow!(
            "--tolerance {key}: not a numeric design parameter (known: {})",
            Param::ALL.map(Param::key).join(", ")
        )
    })?;
    let dist =
        rest.trim()
            .parse()
            .map_err(|e: crate::analysis::explore::tolerances::DistError| {
                anyhow!("--tolerance {key}: {e}")
            })?;
    Ok(Tolerance { param, dist })
}

/// What the summary of a run reads: its items and tolerances, and what was summed.
struct Summed<'a> {
    items: &'a [montecarlo::McItem],
    tolerances: &'a [Tolerance],
    summary: &'a McSummary,
    first_sample: usize,
}

fn montecarlo_text(r: &Summed<'_>, seed: u64, shard: bool) -> String {
    let n = r.summary.samples();
    let mut s = if shard {
        format!(
            "Tolerance Monte Carlo: samples {}..{} of the run with seed {seed} (a shard); \
             pass rate {:.1} %\n",
            r.first_sample,
            r.first_sample + n,
            r.summary.overall_pass_rate()
        )
    } else {
        format!(
            "Tolerance Monte Carlo: {n} samples, seed {seed}; overall pass rate {:.1} %\n",
            r.summary.overall_pass_rate()
        )
    };
    s.push_str(
        "(every item of the sheet; the closed-loop items with the quasi-static model, its \
         Bode cycles measured at 100 steps, within 0.0024 dB of the sheet's 200, each made \
         periodic by a Newton step on the cycle map)\n\n",
    );
    let _ = writeln!(
        s,
        "  {:<56} {:>12} {:>10} {:>10} {:>10}  unit",
        "item", "pass", "mean", "min", "max"
    );
    for (k, item) in r.items.iter().enumerate() {
        let rate = r
            .summary
            .pass_rate(k)
            .map_or("not computed".to_string(), |v| format!("{v:.1} %"));
        let Some((mean, lo, hi)) = r.summary.value_stats(k) else {
            let _ = writeln!(s, "  {:<56} {rate:>12}", item.text);
            continue;
        };
        let _ = writeln!(
            s,
            "  {:<56} {rate:>12} {mean:>10.4} {lo:>10.4} {hi:>10.4}  {}",
            item.text, item.unit
        );
    }
    let over = if r.summary.driver_samples() < n {
        format!(", over the first {} samples", r.summary.driver_samples())
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "\n  what drives failures (Spearman rank correlation with failing{over})"
    );
    for (key, rho) in r.summary.failure_drivers(r.tolerances) {
        let _ = writeln!(s, "  {key:<32} {rho:>+7.3}");
    }
    s
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_allocation_defaults_are_the_flags_defaults() {
        let a = super::AllocationArgs::default();
        assert!(a.given().is_empty(), "{:?}", a.given());
        assert_eq!((a.target_yield_pct, a.samples, a.seed), (99.0, 2000, 1));
    }
}
