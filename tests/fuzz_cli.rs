//! CLI exit codes under mutated inputs: every command reading a file exits 0 with finite
//! output, or 2 with a message and nothing on stdout — never 1 (an internal error), never
//! a panic (101). `FUZZ_CLI_CASES` sets the mutated files per command (default 150); the
//! mutations are the same on every run (a fixed seed).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use valve_designer::design::presets;

fn cases() -> u32 {
    std::env::var("FUZZ_CLI_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(150)
}

/// A few byte-level and line-level edits of `seed`.
fn mutate(seed: &str, edits: &[(f64, u8, bool)]) -> String {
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

/// Runs `args` with `{}` replaced by a file holding each mutated `seed`.
fn fuzz_command(name: &str, seed: &str, args: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: cases(),
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let edit = (
        0.0..1.0f64,
        prop_oneof![any::<u8>(), Just(b'x'), Just(b'-'), Just(b'9'), Just(b',')],
        prop::bool::weighted(0.2),
    );
    runner
        .run(&prop::collection::vec(edit, 1..4), |edits| {
            let text = mutate(seed, &edits);
            std::fs::write(&path, &text).unwrap();
            let p = path.to_str().unwrap();
            let argv: Vec<&str> = args
                .iter()
                .map(|a| if *a == "{}" { p } else { a })
                .collect();
            let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
                .args(&argv)
                .output()
                .unwrap();
            let out = String::from_utf8_lossy(&o.stdout);
            let err = String::from_utf8_lossy(&o.stderr);
            match o.status.code() {
                Some(0) => {
                    prop_assert!(!out.is_empty(), "{argv:?}: empty output");
                    let non_finite = out
                        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
                        .any(|t| matches!(t.to_lowercase().as_str(), "nan" | "inf" | "infinity"));
                    // JSON writes a non-finite number as null (text says "hydraulic null").
                    let json_null = out.starts_with('{') && out.contains(": null");
                    prop_assert!(
                        !non_finite && !json_null,
                        "{argv:?}: non-finite output\n{out}\ninput:\n{text}"
                    );
                }
                Some(2) => {
                    prop_assert!(out.is_empty(), "{argv:?}: partial output on exit 2\n{out}");
                    prop_assert!(err.contains("error"), "{argv:?}: no message");
                }
                code => prop_assert!(false, "{argv:?}: exit {code:?}\n{err}\ninput:\n{text}"),
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}: {e}"));
}

#[test]
fn commands_on_mutated_design_files() {
    let seed = presets::default_design().to_toml_string();
    fuzz_command(
        "d.toml",
        &seed,
        &["curves", "--design", "{}", "--points", "11"],
    );
    fuzz_command(
        "d.toml",
        &seed,
        &["tandem", "--design", "{}", "--format", "json"],
    );
    fuzz_command("d.toml", &seed, &["predesign", "--design", "{}"]);
}

#[test]
fn commands_on_mutated_csv_and_template_files() {
    let reference = "opening_pct,speed_mm_s\n-100,-104.2\n-50,-43.8\n0,0\n50,53.4\n100,100.9\n";
    fuzz_command(
        "r.csv",
        reference,
        &[
            "curves",
            "--points",
            "11",
            "--format",
            "json",
            "--reference-csv",
            "{}",
        ],
    );
    let flow = "opening_mm,flow_l_min\n-0.93,-2.77\n-0.4,-1.1\n0,0\n0.4,1.1\n0.93,2.77\n";
    fuzz_command("f.csv", flow, &["speed-from-flow", "--measured", "{}"]);
    let pgain = std::fs::read_to_string("tests/golden/inputs/pgain.csv").unwrap();
    fuzz_command("p.csv", &pgain, &["asymptotic", "--measured", "{}"]);
    let template = valve_designer::io::templates::DEFAULT_TEMPLATE_TOML;
    fuzz_command(
        "t.toml",
        template,
        &["bode", "--freqs-hz", "0.1,1", "--template", "{}"],
    );
}
