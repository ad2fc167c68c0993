//! The harness of the CLI fuzz tests (`tests/fuzz_cli*.rs`): a command is run on mutated
//! files or mutated arguments, and each outcome judged — exit 0 with finite output, or
//! exit 2 with a message (naming the flag, for a mutated argument) and nothing on
//! stdout; never 1 (an internal error) nor a panic (101). The command is a closure, so
//! that the harness itself can be tested on a fake one. `FUZZ_CLI_CASES` sets the cases
//! per command (default 150); the mutations are the same on every run (a fixed seed).

// Each test file uses its own part of the harness.
#![allow(dead_code)]

use std::process::Command;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// The cases per command: `FUZZ_CLI_CASES` (default 150) divided by `divisor` (a slow
/// command runs a share), at least 4.
pub fn cases(divisor: u32) -> u32 {
    let all: u32 = std::env::var("FUZZ_CLI_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(150);
    (all / divisor).max(4)
}

/// What one run of a command gave.
pub struct Outcome {
    /// Exit code (`None`: killed by a signal).
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs the tool's binary with `argv`.
pub fn binary(argv: &[String]) -> Outcome {
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(argv)
        .output()
        .unwrap();
    Outcome {
        code: o.status.code(),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// Judges one outcome: `Err` says what is wrong. With `flags`, an exit 2 must name one
/// of them (the flags whose values were mutated, dropped or repeated).
pub fn judge(argv: &[String], o: &Outcome, flags: &[String]) -> Result<(), String> {
    match o.code {
        Some(0) => {
            if o.stdout.is_empty() {
                return Err(format!("{argv:?}: exit 0 with empty output"));
            }
            let non_finite = o
                .stdout
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
                .any(|t| matches!(t.to_lowercase().as_str(), "nan" | "inf" | "infinity"));
            // JSON writes a non-finite number as null (text says "hydraulic null"); an
            // optional result that is absent is null too.
            let json_null = o.stdout.starts_with('{')
                && o.stdout.lines().any(|l| {
                    l.trim_end_matches(',').ends_with(": null")
                        && !OPTIONAL_KEYS
                            .iter()
                            .any(|k| l.contains(&format!("\"{k}\": null")))
                });
            if non_finite || json_null {
                return Err(format!("{argv:?}: non-finite output\n{}", o.stdout));
            }
        }
        Some(2) => {
            if !o.stdout.is_empty() {
                return Err(format!("{argv:?}: output on exit 2\n{}", o.stdout));
            }
            if !o.stderr.contains("error") {
                return Err(format!("{argv:?}: exit 2 without a message"));
            }
            let named = |f: &String| names(&o.stderr, f);
            if !flags.is_empty() && !flags.iter().any(named) {
                return Err(format!(
                    "{argv:?}: the message names none of {flags:?}\n{}",
                    o.stderr
                ));
            }
        }
        code => return Err(format!("{argv:?}: exit {code:?}\n{}", o.stderr)),
    }
    Ok(())
}

/// JSON keys whose value may be null: a result that is absent (an item not computed, no
/// optimum, an adjusted R² with no residual degree of freedom), not a number.
const OPTIONAL_KEYS: [&str; 7] = [
    "adjusted_r2",
    "optimum",
    "confirmation",
    "confirmation_overall",
    "a_value",
    "b_value",
    "change",
];

/// Whether `message` names `flag`: `--points`, or its words as a message says them
/// (`metrology accuracy` for `--metrology-accuracy-um`, `small_base_mm`), the unit
/// words left out.
fn names(message: &str, flag: &str) -> bool {
    let key = flag.trim_start_matches('-');
    let words: Vec<&str> = key.split('-').collect();
    let units = [
        "um", "mm", "pct", "fs", "bar", "dan", "hz", "n", "s", "min", "l", "kg",
    ];
    let n = words.len() - words.iter().rev().take_while(|w| units.contains(w)).count();
    // Each word of the flag (`invalid reference design NaN: unknown preset` names
    // `--reference-preset`).
    let every_word = words[..n.max(1)].iter().all(|w| message.contains(w));
    message.contains(key) || message.contains(&key.replace('-', "_")) || every_word
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

/// A few byte-level edits of `seed`: a byte replaced, or the text cut.
pub fn mutate(seed: &str, edits: &[(f64, u8, bool)]) -> String {
    let mut b = seed.as_bytes().to_vec();
    for (f, byte, cut) in edits {
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let k = ((f * b.len() as f64) as usize).min(b.len().saturating_sub(1));
        if b.is_empty() {
            break;
        }
        if *cut {
            b.truncate(k);
        } else {
            b[k] = *byte;
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Runs `args` through `run`, `{}` replaced by a file holding each mutated `seed`, on
/// `cases` mutations; panics naming the first bad outcome (shrunk).
pub fn fuzz_files(
    name: &str,
    seed: &str,
    args: &[&str],
    cases: u32,
    run: impl Fn(&[String]) -> Outcome,
) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let edit = (
        0.0..1.0f64,
        prop_oneof![any::<u8>(), Just(b'x'), Just(b'-'), Just(b'9'), Just(b',')],
        prop::bool::weighted(0.2),
    );
    runner(cases)
        .run(&prop::collection::vec(edit, 1..4), |edits| {
            let text = mutate(seed, &edits);
            std::fs::write(&path, &text).unwrap();
            let p = path.to_str().unwrap();
            let argv: Vec<String> = args
                .iter()
                .map(|a| if *a == "{}" { p } else { a }.to_string())
                .collect();
            let o = run(&argv);
            judge(&argv, &o, &[]).map_err(|e| TestCaseError::fail(format!("{e}\ninput:\n{text}")))
        })
        .unwrap_or_else(|e| panic!("{name}: {e}"));
}

/// Runs [`fuzz_files`] on the binary with [`cases`]`(divisor)` cases.
pub fn fuzz_command(name: &str, seed: &str, args: &[&str], divisor: u32) {
    fuzz_files(name, seed, args, cases(divisor), binary);
}

/// One edit of a valid argument list.
#[derive(Clone, Debug)]
pub enum ArgEdit {
    /// The value of the flag at this fraction of the flags replaced by a token.
    Value(f64, &'static str),
    /// The flag (and its value) dropped.
    Drop(f64),
    /// The flag (and its value) given twice.
    Repeat(f64),
}

/// The values a mutated argument takes.
pub const TOKENS: [&str; 14] = [
    "NaN",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "",
    "x",
    "1,",
    ",",
    "0.5",
    "1e-320",
    "999999999999",
];

/// The flags of `args` (a valid list, each flag followed by its value unless the next
/// argument is a flag too): (position, has a value).
fn flags_of(args: &[&str]) -> Vec<(usize, bool)> {
    (0..args.len())
        .filter(|&k| args[k].starts_with("--"))
        .map(|k| (k, args.get(k + 1).is_some_and(|a| !a.starts_with("--"))))
        .collect()
}

fn is_path(value: &str) -> bool {
    let ext = std::path::Path::new(value).extension();
    value.contains('/')
        || ext.is_some_and(|e| e.eq_ignore_ascii_case("toml") || e.eq_ignore_ascii_case("csv"))
}

/// `args` with `edits`, and the flags they touched.
pub fn edit_args(args: &[&str], edits: &[ArgEdit]) -> (Vec<String>, Vec<String>) {
    let flags = flags_of(args);
    let mut argv: Vec<Option<String>> = args.iter().map(|a| Some((*a).to_string())).collect();
    let mut extra = Vec::new();
    let mut touched = Vec::new();
    for e in edits {
        let (Edit::Value(f, _) | Edit::Drop(f) | Edit::Repeat(f)) = e;
        if flags.is_empty() {
            break;
        }
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let (k, valued) = flags[((f * flags.len() as f64) as usize).min(flags.len() - 1)];
        touched.push(args[k].to_string());
        match e {
            // `--flag=value`, as a value starting with '-' must be given; a file's path
            // is left alone (the files are fuzzed by `fuzz_files`).
            Edit::Value(_, token) if valued && !is_path(args[k + 1]) => {
                argv[k] = Some(format!("{}={token}", args[k]));
                argv[k + 1] = None;
            }
            Edit::Value(..) => {}
            Edit::Drop(_) => {
                argv[k] = None;
                if valued {
                    argv[k + 1] = None;
                }
            }
            Edit::Repeat(_) => {
                extra.push(args[k].to_string());
                if valued {
                    extra.push(args[k + 1].to_string());
                }
            }
        }
    }
    let mut out: Vec<String> = argv.into_iter().flatten().collect();
    out.extend(extra);
    (out, touched)
}

use ArgEdit as Edit;

/// Runs `args` (a valid list: `args[0]` the command) through `run` with 1–3 edits of
/// its flags, on `cases` edits; panics naming the first bad outcome (shrunk).
pub fn fuzz_args(args: &[&str], cases: u32, run: impl Fn(&[String]) -> Outcome) {
    let edit = prop_oneof![
        4 => (0.0..1.0f64, prop::sample::select(TOKENS.to_vec())).prop_map(|(f, t)| Edit::Value(f, t)),
        1 => (0.0..1.0f64).prop_map(Edit::Drop),
        1 => (0.0..1.0f64).prop_map(Edit::Repeat),
    ];
    runner(cases)
        .run(&prop::collection::vec(edit, 1..=3), |edits| {
            let (argv, touched) = edit_args(args, &edits);
            let o = run(&argv);
            judge(&argv, &o, &touched).map_err(TestCaseError::fail)
        })
        .unwrap_or_else(|e| panic!("{}: {e}", args[0]));
}
