//! CLI exit codes under mutated input files: every command reading a file exits 0 with
//! finite output, or 2 with a message and nothing on stdout — never 1 (an internal
//! error), never a panic (101). `FUZZ_CLI_CASES` sets the mutated files per command
//! (default 150; a slow command runs a share of them); the mutations are the same on
//! every run (a fixed seed). The harness is in `tests/fuzz_cli_harness/`, tested here on
//! a fake command with a planted panic.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod fuzz_cli_harness;

use fuzz_cli_harness::{Outcome, fuzz_args, fuzz_command, fuzz_files};
use valve_designer::design::presets;

const REFERENCE: &str = "opening_pct,speed_mm_s\n-100,-104.2\n-50,-43.8\n0,0\n50,53.4\n100,100.9\n";

fn example(name: &str) -> String {
    std::fs::read_to_string(format!("examples/{name}")).unwrap()
}

#[test]
fn commands_on_mutated_design_files() {
    let seed = presets::default_design().to_toml_string();
    fuzz_command(
        "d.toml",
        &seed,
        &["curves", "--design", "{}", "--points", "11"],
        1,
    );
    let tandem = presets::load("tandem-as-built").unwrap().to_toml_string();
    fuzz_command(
        "d.toml",
        &tandem,
        &["tandem", "--design", "{}", "--format", "json"],
        1,
    );
    fuzz_command("d.toml", &seed, &["predesign", "--design", "{}"], 1);
    fuzz_command(
        "b.toml",
        &seed,
        &["tandem", "--body2", "{}", "--format", "json"],
        5,
    );
    let other = presets::load("trapezoid-a0.6").unwrap().to_toml_string();
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join("b.toml");
    std::fs::write(&b, &other).unwrap();
    let b = b.to_str().unwrap();
    fuzz_command(
        "a.toml",
        &seed,
        &["compare", "--design", "{}", "--design", b],
        5,
    );
    fuzz_command(
        "d.toml",
        &seed,
        &[
            "sweep-base",
            "--design",
            "{}",
            "--steps",
            "2",
            "--format",
            "json",
        ],
        5,
    );
    fuzz_command(
        "d.toml",
        &seed,
        &[
            "grinding-campaign",
            "--design",
            "{}",
            "--valves",
            "20",
            "--sigma-e-from-model",
        ],
        15,
    );
}

#[test]
fn commands_on_mutated_csv_and_template_files() {
    fuzz_command(
        "r.csv",
        REFERENCE,
        &[
            "curves",
            "--points",
            "11",
            "--format",
            "json",
            "--reference-csv",
            "{}",
        ],
        1,
    );
    let flow = "opening_mm,flow_l_min\n-0.93,-2.77\n-0.4,-1.1\n0,0\n0.4,1.1\n0.93,2.77\n";
    fuzz_command("f.csv", flow, &["speed-from-flow", "--measured", "{}"], 1);
    let pgain = std::fs::read_to_string("tests/golden/inputs/pgain.csv").unwrap();
    fuzz_command("p.csv", &pgain, &["asymptotic", "--measured", "{}"], 1);
    let template = valve_designer::io::templates::DEFAULT_TEMPLATE_TOML;
    fuzz_command(
        "t.toml",
        template,
        &["bode", "--freqs-hz", "0.1,1", "--template", "{}"],
        1,
    );
    fuzz_command(
        "m.csv",
        &example("bench.csv"),
        &["fit", "--measured", "{}", "--params", "cq"],
        3,
    );
    let limits = example("my_limits.toml");
    fuzz_command(
        "l.toml",
        &limits,
        &[
            "speed-from-flow",
            "--measured",
            "examples/flow_test.csv",
            "--spec",
            "{}",
        ],
        3,
    );
}

/// The readers added with the servo bench, the measured Bode and the tolerance files.
#[test]
fn commands_on_mutated_bench_bode_and_doe_files() {
    let speeds = example("servo_bench.csv");
    let fit = [
        "fit-servo",
        "--measured",
        "{}",
        "--params",
        "friction_ext,friction_ret",
    ];
    fuzz_command("s.csv", &speeds, &fit, 3);
    // A short response (the first 20 ms), the frictions fitted: each run is the
    // dynamic loop's.
    let step = example("servo_step.csv")
        .lines()
        .take(42)
        .collect::<Vec<_>>()
        .join("\n");
    fuzz_command(
        "r.csv",
        &step,
        &["fit-servo", "--response", "{}", "--params", "friction_ext"],
        30,
    );
    let bode = example("measured_bode.csv");
    let freqs = ["--freqs-hz", "0.1,1,3"];
    fuzz_command(
        "b.csv",
        &bode,
        &[&["bode", "--measured-bode", "{}"][..], &freqs].concat(),
        3,
    );
    fuzz_command(
        "b.csv",
        &bode,
        &[&["bode", "--template-lower-from", "{}"][..], &freqs].concat(),
        3,
    );
}

#[test]
fn commands_on_mutated_tolerance_and_sample_files() {
    use valve_designer::analysis::explore::tolerances::ToleranceSet;
    let set = valve_designer::export::tolerances::to_toml(&ToleranceSet::default(), "shipped");
    let mc = [
        "montecarlo",
        "--tolerances",
        "{}",
        "--samples",
        "4",
        "--statics-only",
    ];
    fuzz_command("t.toml", &set, &mc, 3);
    let sensitivity = ["asymptotic", "--sensitivity", "--tolerances", "{}"];
    fuzz_command("t.toml", &set, &sensitivity, 15);
    let grinding = [
        "grinding-campaign",
        "--sigma-e-from-model",
        "--tolerances",
        "{}",
        "--valves",
        "20",
    ];
    fuzz_command("t.toml", &set, &grinding, 15);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.toml");
    let allocate = [
        "allocate",
        "--tolerances",
        "{}",
        "--samples",
        "10",
        "--out",
        out.to_str().unwrap(),
    ];
    fuzz_command("t.toml", &set, &allocate, 30);
    let shard = dir.path().join("s.csv");
    let o = fuzz_cli_harness::binary(&[
        "montecarlo".into(),
        "--samples".into(),
        "6".into(),
        "--statics-only".into(),
        "--csv".into(),
        shard.to_str().unwrap().into(),
    ]);
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let shard = std::fs::read_to_string(&shard).unwrap();
    fuzz_command(
        "s.csv",
        &shard,
        &["montecarlo", "--merge", "{}", "--statics-only"],
        1,
    );
}

/// A test of the harness: a fake command that panics (exit 101) when its file was cut
/// right after a digit, or prints NaN, must make the harness fail, naming the case; a
/// fake that exits 2 naming the flag must not.
#[test]
fn the_harness_catches_a_planted_panicking_command() {
    let seed = "opening_pct,speed_mm_s\n-100,-104.2\n0,0\n100,100.9\n";
    let file = |argv: &[String]| std::fs::read_to_string(&argv[2]).unwrap();
    let outcome = |code, stdout: &str, stderr: &str| Outcome {
        code: Some(code),
        stdout: stdout.into(),
        stderr: stderr.into(),
    };
    let panicking = |argv: &[String]| {
        let text = file(argv);
        if text.len() < seed.len() && text.ends_with(|c: char| c.is_ascii_digit()) {
            outcome(101, "", "thread 'main' panicked: planted")
        } else {
            outcome(0, "ok\n", "")
        }
    };
    let nan = |_: &[String]| outcome(0, "speed_mm_s\nNaN\n", "");
    for (name, fake) in [
        ("panicking", &panicking as &dyn Fn(&[String]) -> Outcome),
        ("nan", &nan),
    ] {
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            fuzz_files("r.csv", seed, &["fake", "--reference-csv", "{}"], 200, fake);
        }));
        assert!(caught.is_err(), "the harness let the {name} command pass");
    }
    let sound = |_: &[String]| outcome(2, "", "error: --points: must be ≥ 2");
    fuzz_args(&["fake", "--points", "11"], 50, sound);
    let vague = |_: &[String]| outcome(2, "", "error: something is wrong");
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        fuzz_args(&["fake", "--points", "11"], 50, vague);
    }));
    assert!(
        caught.is_err(),
        "the harness let a message naming no flag pass"
    );
}

/// Mutated DOE results: a table cut to as few runs as the surface's terms has no residual
/// degree of freedom; its adjusted R² is `null` in JSON and said to be absent in text.
#[test]
fn mutated_doe_results() {
    let doe = std::fs::read_to_string("tests/golden/inputs/doe_results.csv").unwrap();
    fuzz_command(
        "d.csv",
        &doe,
        &["doe", "--results-csv", "{}", "--format", "json"],
        3,
    );
    fuzz_command(
        "d.csv",
        &doe,
        &[
            "doe",
            "--results-csv",
            "{}",
            "--discrete",
            "restriction.diameter_mm",
        ],
        3,
    );
}
