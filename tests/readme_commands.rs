//! The README is true for a newcomer: every command line of its "Command line" block runs
//! as written (from the repository's root, on the sample inputs in `examples/`) and
//! succeeds, writing the files it names; the `report` lines it shows are what `report`
//! prints; the screenshot commands write their PNGs.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

/// The README.
fn readme() -> String {
    std::fs::read_to_string("README.md").unwrap()
}

/// The fenced block of kind `lang` that follows `heading` (its lines).
fn block_after(text: &str, heading: &str, lang: &str) -> Vec<String> {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("README: no {heading}"));
    let fence = format!("```{lang}\n");
    let open = start
        + text[start..]
            .find(&fence)
            .unwrap_or_else(|| panic!("README: no ```{lang} after {heading}"))
        + fence.len();
    let close = open + text[open..].find("```").unwrap();
    text[open..close].lines().map(str::to_string).collect()
}

/// The commands of a shell block: continuation lines joined, comments dropped, split into
/// words (the README's commands have no quotes).
fn commands(lines: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in lines {
        let line = line.trim_end();
        if let Some(head) = line.strip_suffix('\\') {
            current.push_str(head);
            current.push(' ');
            continue;
        }
        current.push_str(line);
        let words: Vec<String> = current
            .split_whitespace()
            .take_while(|w| !w.starts_with('#'))
            .map(str::to_string)
            .collect();
        if !words.is_empty() {
            out.push(words);
        }
        current.clear();
    }
    out
}

/// A copy of `examples/` in a fresh folder, the folder the commands run in.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("examples")).unwrap();
    for entry in std::fs::read_dir("examples").unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(
            &path,
            dir.path().join("examples").join(path.file_name().unwrap()),
        )
        .unwrap();
    }
    dir
}

/// Runs README command `words` (its first word the binary) in `dir`.
fn run(words: &[String], dir: &Path) -> std::process::Output {
    assert_eq!(words[0], "valve-designer", "a README command: {words:?}");
    Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(&words[1..])
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The files a command says it writes.
fn written(words: &[String]) -> Vec<String> {
    words
        .windows(2)
        .filter(|w| matches!(w[0].as_str(), "--out" | "--rrd" | "--csv"))
        .map(|w| w[1].clone())
        .collect()
}

#[test]
fn every_command_line_of_the_readme_runs_as_written() {
    let lines = block_after(&readme(), "## Command line", "sh");
    let commands = commands(&lines);
    assert!(commands.len() >= 20, "{} commands", commands.len());
    let dir = workdir();
    let mut failed = Vec::new();
    for words in &commands {
        let started = std::time::Instant::now();
        let o = run(words, dir.path());
        eprintln!(
            "{:>7.2} s  {}",
            started.elapsed().as_secs_f64(),
            words.join(" ")
        );
        if !o.status.success() || o.stdout.is_empty() {
            failed.push(format!(
                "{}: {}{}",
                words.join(" "),
                o.status,
                String::from_utf8_lossy(&o.stderr)
            ));
            continue;
        }
        for file in written(words) {
            let len = std::fs::metadata(dir.path().join(&file)).map_or(0, |m| m.len());
            if len == 0 {
                failed.push(format!("{}: wrote no {file}", words.join(" ")));
            }
        }
    }
    assert!(
        failed.is_empty(),
        "README commands that fail:\n{}",
        failed.join("\n")
    );
}

#[test]
fn the_report_lines_the_readme_shows_are_what_report_prints() {
    let shown = block_after(&readme(), "`report` prints the derived figures", "text");
    let o = run(
        &["valve-designer".to_string(), "report".to_string()],
        Path::new("."),
    );
    assert!(o.status.success());
    let printed = String::from_utf8(o.stdout).unwrap();
    let printed: Vec<&str> = printed.lines().map(str::trim_end).collect();
    let mut at = 0;
    for line in shown.iter().map(|l| l.trim_end()) {
        if line.is_empty() || line.trim() == "…" {
            continue;
        }
        // In the order shown, each a whole line of the output.
        match printed[at..].iter().position(|p| *p == line) {
            Some(k) => at += k + 1,
            None => panic!("README shows a line report does not print (in this order):\n{line}"),
        }
    }
}

#[test]
fn the_readme_screenshot_commands_write_their_pictures() {
    let text = readme();
    let i = text.find("valve-designer screenshot --out").unwrap();
    let start = text[..i].rfind("```sh\n").unwrap() + "```sh\n".len();
    let end = start + text[start..].find("```").unwrap();
    let lines: Vec<String> = text[start..end].lines().map(str::to_string).collect();
    let commands = commands(&lines);
    assert_eq!(commands.len(), 4, "{commands:?}");
    let dir = workdir();
    for words in commands {
        let o = run(&words, dir.path());
        assert!(
            o.status.success(),
            "{}: {}",
            words.join(" "),
            String::from_utf8_lossy(&o.stderr)
        );
        for file in written(&words) {
            let png = std::fs::read(dir.path().join(&file)).unwrap();
            assert!(png.starts_with(b"\x89PNG"), "{file} is a PNG");
        }
    }
}
