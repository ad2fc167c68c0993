//! Every command's arguments from a mutated valid set (issue 36): for each command, a
//! valid argument list whose flag values are replaced (NaN, inf, -1, 0, 1e308, empty,
//! text…), whose flags are dropped or repeated. Each run exits 0 with finite output, or
//! 2 with a message naming a flag it touched and nothing on stdout — never 1 nor a panic
//! (101). `FUZZ_CLI_CASES` (default 150) sets the cases; each command runs a share of
//! them by its cost.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod fuzz_cli_harness;

use fuzz_cli_harness::{binary, cases, fuzz_args};

const D: &str = "assets/designs/trapezoid-a0.8.toml";
const TANDEM: &str = "assets/designs/tandem-as-built.toml";

/// Runs each valid list (`divisor`: the share of the cases it runs).
fn fuzz_all(lists: &[(&[&str], u32)]) {
    for (args, divisor) in lists {
        fuzz_args(args, cases(*divisor), binary);
    }
}

#[test]
fn static_and_design_commands() {
    fuzz_all(&[
        (
            &[
                "curves", "--design", D, "--points", "11", "--format", "json", "--mode", "nominal",
            ],
            5,
        ),
        (
            &[
                "curves",
                "--preset",
                "trapezoid-a0.8",
                "--points",
                "5",
                "--mode",
                "seized",
                "--seized-mm",
                "0.5",
            ],
            5,
        ),
        (
            &[
                "tandem",
                "--design",
                TANDEM,
                "--desync-um",
                "20",
                "--format",
                "json",
            ],
            5,
        ),
        (
            &[
                "degraded",
                "--design",
                D,
                "--seized-mm",
                "0.4",
                "--format",
                "json",
            ],
            5,
        ),
        (
            &[
                "jack-size",
                "--ext-dan",
                "500",
                "--ret-dan",
                "400",
                "--supply-bar",
                "35",
                "--return-bar",
                "1",
                "--bodies",
                "2",
            ],
            3,
        ),
        (
            &[
                "reachable",
                "--design",
                D,
                "--freqs-hz",
                "0.1,1,10",
                "--format",
                "json",
            ],
            5,
        ),
        (
            &[
                "compare",
                "--design",
                D,
                "--design",
                "assets/designs/trapezoid-a0.6.toml",
                "--format",
                "json",
            ],
            5,
        ),
        (
            &[
                "speed-from-flow",
                "--design",
                D,
                "--measured",
                "examples/flow_test.csv",
                "--reference-preset",
                "trapezoid-a0.6",
            ],
            5,
        ),
    ]);
}

#[test]
fn bench_commands() {
    fuzz_all(&[
        (
            &[
                "fit",
                "--design",
                D,
                "--measured",
                "examples/bench.csv",
                "--params",
                "cq,overlap_a",
                "--pressure-accuracy-pct-fs",
                "0.3",
                "--flow-accuracy-pct-fs",
                "0.3",
                "--displacement-accuracy-um",
                "5",
                "--metrology-accuracy-um",
                "3",
            ],
            5,
        ),
        (
            &[
                "asymptotic",
                "--design",
                D,
                "--measured",
                "examples/pgain.csv",
                "--metrology-um",
                "30,31,32,33",
                "--target-um",
                "20,20,20,20",
            ],
            5,
        ),
        (
            &[
                "asymptotic",
                "--design",
                D,
                "--measured",
                "examples/pgain.csv",
                "--offsets-um",
                "10,12",
                "--edge-metrology-um",
                "b=22.5",
            ],
            5,
        ),
        (
            &[
                "fit-servo",
                "--design",
                D,
                "--measured",
                "examples/servo_bench.csv",
                "--params",
                "friction_ext,friction_ret",
                "--metrology-um",
                "40,40,40,40",
            ],
            5,
        ),
        (
            &[
                "grinding-campaign",
                "--design",
                D,
                "--valves",
                "30",
                "--margin-um",
                "5",
                "--estimate-sd-um",
                "2",
                "--start-um",
                "100",
                "--start-tol-um",
                "20",
                "--target-um",
                "20",
                "--target-tol-um",
                "5",
                "--scrap-cost-tests",
                "10",
                "--seed",
                "3",
            ],
            3,
        ),
    ]);
}

#[test]
fn dynamic_commands() {
    fuzz_all(&[
        (
            &[
                "bode",
                "--design",
                D,
                "--freqs-hz",
                "0.1,1",
                "--amplitude-mm",
                "1",
                "--model",
                "quasi-static",
                "--format",
                "json",
            ],
            3,
        ),
        (
            &[
                "bode",
                "--design",
                TANDEM,
                "--freqs-hz",
                "0.5",
                "--mode",
                "tandem",
                "--desync-um",
                "10",
            ],
            5,
        ),
        (
            &[
                "bode",
                "--design",
                D,
                "--freqs-hz",
                "1",
                "--mode",
                "seized",
                "--seized-mm",
                "0.5",
                "--measured-bode",
                "examples/measured_bode.csv",
            ],
            5,
        ),
        (&["stability", "--design", D, "--trace", "1"], 50),
    ]);
}

#[test]
fn exploration_commands() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.toml");
    let out = out.to_str().unwrap();
    fuzz_all(&[
        (
            &[
                "doe",
                "--results-csv",
                "tests/golden/inputs/doe_results.csv",
                "--goal",
                "speed_bench_mm_s=target:110,125,140",
                "--discrete",
                "restriction.diameter_mm",
            ],
            5,
        ),
        (
            &[
                "montecarlo",
                "--design",
                D,
                "--samples",
                "8",
                "--seed",
                "2",
                "--tolerance",
                "edges.diametral_clearance_um=normal:0.5",
                "--statics-only",
            ],
            5,
        ),
        (
            &[
                "montecarlo",
                "--design",
                D,
                "--samples",
                "8",
                "--sample-range",
                "2..5",
                "--statics-only",
            ],
            5,
        ),
        (
            &[
                "allocate",
                "--design",
                D,
                "--samples",
                "10",
                "--target-yield-pct",
                "90",
                "--check-seed",
                "2",
                "--importance-widening",
                "2",
                "--out",
                out,
            ],
            30,
        ),
        (&["optimize-trapezoid", "--design", D, "--out", out], 30),
        (
            &[
                "inverse-slot",
                "--design",
                D,
                "--segments",
                "1",
                "--min-width-mm",
                "0.1",
                "--max-slope",
                "5",
                "--min-segment-mm",
                "0.05",
                "--format",
                "json",
            ],
            30,
        ),
        (
            &[
                "sweep-base",
                "--design",
                D,
                "--from",
                "0.6",
                "--to",
                "0.8",
                "--steps",
                "2",
                "--dv-margin-mm-s",
                "1",
                "--format",
                "json",
            ],
            10,
        ),
    ]);
}

/// Argument sets the mutations once broke (issue 36): `predesign --a-mm=NaN` (and
/// `--start-mm=NaN`) printed a NaN table with exit 0, now exit 2 naming the flag and the
/// small base's range; a DOE surface with no residual degree of freedom printed
/// `adjusted NaN`, now says it has none (`"adjusted_r2": null` in JSON).
#[test]
fn predesign_and_a_saturated_doe() {
    fuzz_all(&[
        (
            &[
                "predesign",
                "--design",
                D,
                "--a-mm",
                "0.8",
                "--q-max-l-min",
                "4",
            ],
            5,
        ),
        (
            &[
                "doe",
                "--design",
                D,
                "--factor",
                "slot.small_base_mm=0.6,0.8",
                "--plan",
                "full",
                "--responses",
                "speed_ext_mm_s",
            ],
            5,
        ),
    ]);
}
