//! `montecarlo --sample-range A..B` and `--merge` (SPEC §16, past one machine): shards of
//! a run, merged, equal the whole run bit for bit — its sample table byte for byte, its
//! summary, pass rates and drivers — and a merge refuses shards that are not the run's.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn four_shards_merged_equal_the_whole_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    // A tolerance wide enough that some samples fail, so the drivers are not all zero.
    let common = [
        "--seed",
        "7",
        "--tolerance",
        "edges.overlap_um[1]=uniform:-12,12",
    ];
    let whole_csv = path("whole.csv");
    let mut whole = vec!["montecarlo", "--samples", "40", "--csv", &whole_csv];
    whole.extend(common);
    let whole_text = ok(&run(&whole));

    let ranges = ["0..9", "9..21", "21..22", "22..40"];
    let shards: Vec<String> = (0..4).map(|i| path(&format!("shard{i}.csv"))).collect();
    for (range, shard) in ranges.iter().zip(&shards) {
        let mut args = vec!["montecarlo", "--sample-range", range, "--csv", shard];
        args.extend(common);
        let text = ok(&run(&args));
        assert!(
            text.contains(&format!("samples {range} of the run with seed 7")),
            "{text}"
        );
    }
    // The shards, in any order, merged.
    let merged_csv = path("merged.csv");
    let mut merge = vec!["montecarlo", "--csv", &merged_csv, "--merge"];
    merge.extend([&shards[2], &shards[0], &shards[3], &shards[1]].map(String::as_str));
    merge.extend(common);
    let merged_text = ok(&run(&merge));
    assert_eq!(merged_text, whole_text);
    let whole_table = std::fs::read(&whole_csv).unwrap();
    assert_eq!(std::fs::read(&merged_csv).unwrap(), whole_table);
    // Each shard's rows are the whole run's rows.
    let whole_table = String::from_utf8(whole_table).unwrap();
    let mut rows: Vec<String> = Vec::new();
    for shard in &shards {
        rows.extend(
            std::fs::read_to_string(shard)
                .unwrap()
                .lines()
                .skip(1)
                .map(str::to_string),
        );
    }
    assert_eq!(rows, whole_table.lines().skip(1).collect::<Vec<_>>());
    assert!(whole_text.contains("edges.overlap_um[1]"), "{whole_text}");
    assert!(
        !whole_text.contains("overall pass rate 100.0 %"),
        "{whole_text}"
    );

    // A gap, another seed, or another tolerance set is refused, naming the shard.
    let refuse = |args: &[&str], needle: &str| {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(e.contains(needle), "{e}");
    };
    let mut gap = vec!["montecarlo", "--merge", &shards[0], &shards[2]];
    gap.extend(common);
    refuse(&gap, "starts at sample 21, expected 9");
    refuse(
        &[
            "montecarlo",
            "--seed",
            "8",
            "--tolerance",
            "edges.overlap_um[1]=uniform:-12,12",
            "--merge",
            &shards[0],
        ],
        "not the draws of seed 8",
    );
    refuse(
        &["montecarlo", "--seed", "7", "--merge", &shards[0]],
        "not the draws of seed 7 with these tolerances",
    );
    let mut more = vec![
        "montecarlo",
        "--tolerance",
        "jack.load_n=normal:1",
        "--merge",
        &shards[0],
    ];
    more.extend(common);
    refuse(&more, "the header is not this run's");
    // Other spec limits: the same draws and header, another sheet.
    let spec = path("limits.toml");
    std::fs::write(&spec, "small_amplitude_min_pct = 10.0\n").unwrap();
    let mut other = vec!["montecarlo", "--spec", &spec, "--merge", &shards[0]];
    other.extend(common);
    refuse(&other, "sample 0 computed again does not give its row");
    refuse(
        &["montecarlo", "--sample-range", "5..5"],
        "--sample-range = 5..5: expected A..B",
    );
}
