//! The README's "Sharded Monte Carlo with GNU parallel" recipe works: its `sh` block, run
//! by bash in a fresh folder with the built binary first on `PATH` and its first line set
//! to 40 samples in 4 shards (the README's 100 000 in 10 would take minutes), writes the
//! four shards through `parallel` and merges them into exactly the unsharded run with the
//! same seed — the `--csv` table byte for byte and the summary (the block's last output)
//! line for line, as `tests/montecarlo_shards.rs` shows a merge must.
//!
//! Without GNU parallel on `PATH` the test fails on CI (`CI` set) and is skipped
//! elsewhere, saying so (`apt-get install -y parallel`; `.ci/run` and `scripts/test.sh`
//! install it).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod system_tool;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Where the recipe starts in the README.
const HEADING: &str = "**Sharded Monte Carlo with GNU parallel**";

/// The README's run, and the test's.
const README_RUN: &str = "SAMPLES=100000 SHARDS=10 SEED=1";
const TEST_RUN: &str = "SAMPLES=40 SHARDS=4 SEED=1";

/// How long the recipe may take here.
const TIMEOUT: Duration = Duration::from_mins(1);

/// The recipe's `sh` block, as the README shows it.
fn recipe() -> String {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let at = readme
        .find(HEADING)
        .unwrap_or_else(|| panic!("README: no {HEADING}"));
    let fence = "```sh\n";
    let open = at + readme[at..].find(fence).expect("a ```sh block after it") + fence.len();
    let close = open + readme[open..].find("```").unwrap();
    readme[open..close].to_string()
}

/// Runs `script` with bash in `dir`, the binary first on `PATH`; killed past [`TIMEOUT`].
fn run_recipe(script: &str, dir: &Path) -> Output {
    let bin = dir.join("bin");
    std::fs::create_dir(&bin).unwrap();
    std::os::unix::fs::symlink(
        env!("CARGO_BIN_EXE_valve-designer"),
        bin.join("valve-designer"),
    )
    .unwrap();
    let path = std::env::join_paths(
        std::iter::once(bin).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap())),
    )
    .unwrap();
    // parallel keeps its state in ~/.parallel: a fresh home, not the user's.
    let home = dir.join("home");
    std::fs::create_dir(&home).unwrap();
    let work = dir.join("run");
    std::fs::create_dir(&work).unwrap();
    let (out, err) = (dir.join("stdout"), dir.join("stderr"));
    let started = Instant::now();
    let mut child = Command::new("bash")
        .args(["-e", "-o", "pipefail", "-c", script])
        .current_dir(&work)
        .env("PATH", path)
        .env("HOME", &home)
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .unwrap();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the recipe took over {TIMEOUT:?}:\n{script}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    eprintln!("{:>6.2} s  the recipe", started.elapsed().as_secs_f64());
    Output {
        status,
        stdout: std::fs::read(&out).unwrap(),
        stderr: std::fs::read(&err).unwrap(),
    }
}

#[test]
fn the_readme_parallel_recipe_merges_into_the_unsharded_run() {
    if system_tool::required(
        "parallel",
        "parallel",
        "parallel_recipe: the README's GNU parallel recipe",
    )
    .is_none()
    {
        return;
    }
    let readme_block = recipe();
    assert!(
        readme_block.starts_with(&format!("export {README_RUN}\n")),
        "the recipe's first line sets {README_RUN}:\n{readme_block}"
    );
    let script = readme_block.replacen(README_RUN, TEST_RUN, 1);
    let dir = tempfile::tempdir().unwrap();
    let o = run_recipe(&script, dir.path());
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        o.status.success(),
        "the recipe: {}\n{script}\n{stdout}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    let work = dir.path().join("run");

    // Four shards of 10 samples, each run by parallel.
    for (k, range) in ["0..10", "10..20", "20..30", "30..40"].iter().enumerate() {
        let shard = std::fs::read_to_string(work.join(format!("shard{k}.csv"))).unwrap();
        assert_eq!(shard.lines().count(), 11, "shard{k}.csv: a header, 10 rows");
        assert!(
            stdout.contains(&format!("samples {range} of the run with seed 1")),
            "{stdout}"
        );
    }
    // The unsharded run with the same seed.
    let whole = dir.path().join("unsharded.csv");
    let started = Instant::now();
    let unsharded = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["montecarlo", "--samples", "40", "--seed", "1", "--csv"])
        .arg(&whole)
        .output()
        .unwrap();
    eprintln!(
        "{:>6.2} s  montecarlo --samples 40 --seed 1",
        started.elapsed().as_secs_f64()
    );
    assert!(unsharded.status.success());
    let summary = String::from_utf8(unsharded.stdout).unwrap();
    assert!(
        summary.starts_with("Tolerance Monte Carlo: 40 samples, seed 1"),
        "{summary}"
    );
    assert!(
        stdout.ends_with(&summary),
        "the merge's summary is not the unsharded run's:\n{stdout}\n---\n{summary}"
    );
    assert_eq!(
        std::fs::read(work.join("whole.csv")).unwrap(),
        std::fs::read(&whole).unwrap(),
        "whole.csv is not the unsharded run's table"
    );
}
