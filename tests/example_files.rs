//! Every model-made file of `examples/` is what its generator writes, byte for byte
//! (issue 36): `examples/make_examples.rs` (`cargo run --release --example
//! make_examples`) run into a temporary folder, each file compared with the shipped one,
//! so a sample input can neither be edited by hand nor go stale against the model
//! unnoticed. The hand-written files (`bench_tests.csv`, the TOML files) are not made.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../examples/make_examples.rs"]
#[allow(dead_code)]
mod make_examples;

#[test]
fn every_generated_example_is_what_the_generator_writes_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let written = make_examples::write_all(dir.path()).unwrap();
    assert_eq!(written.len(), make_examples::MADE.len());
    let mut stale = Vec::new();
    for name in make_examples::MADE {
        let made = std::fs::read(dir.path().join(name)).unwrap();
        let shipped = std::fs::read(format!("examples/{name}")).unwrap();
        if made != shipped {
            let made = String::from_utf8_lossy(&made);
            let shipped = String::from_utf8_lossy(&shipped);
            let line = made
                .lines()
                .zip(shipped.lines())
                .position(|(a, b)| a != b)
                .map_or_else(
                    || "the line counts differ".to_string(),
                    |k| {
                        format!(
                            "line {}: made {:?}, shipped {:?}",
                            k + 1,
                            made.lines().nth(k).unwrap_or(""),
                            shipped.lines().nth(k).unwrap_or("")
                        )
                    },
                );
            stale.push(format!("examples/{name}: {line}"));
        }
    }
    assert!(
        stale.is_empty(),
        "regenerate with `cargo run --release --example make_examples`:\n{}",
        stale.join("\n")
    );
}

#[test]
fn the_readme_of_examples_names_every_generated_file_as_made_by_the_generator() {
    let readme = std::fs::read_to_string("examples/README.md").unwrap();
    assert!(readme.contains("make_examples"), "examples/README.md");
    for name in make_examples::MADE {
        assert!(
            readme.contains(&format!("`{name}`")),
            "{name} in examples/README.md"
        );
    }
    // Every CSV of examples/ is either made or named hand-written.
    for entry in std::fs::read_dir("examples").unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let csv = std::path::Path::new(&name)
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        if csv && !make_examples::MADE.contains(&name.as_str()) {
            assert_eq!(name, "bench_tests.csv", "{name}: made by whom?");
        }
    }
}
