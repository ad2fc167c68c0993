//! A system program a test needs (Chromium, GNU parallel): found, or — on CI (`CI` set,
//! as `.ci/run` does) a failure, elsewhere a skip said on stderr and written to the
//! skipped-checks log that `scripts/test.sh` lists after the run.

use std::path::PathBuf;

/// `program` (a path, or a name looked up on `PATH`) when it is there; otherwise `None`
/// after saying that `check` is skipped (`apt-get install -y {package}` brings it), or a
/// panic when `CI` is set.
pub fn required(program: &str, package: &str, check: &str) -> Option<PathBuf> {
    let found = if program.contains('/') {
        Some(PathBuf::from(program)).filter(|p| p.is_file())
    } else {
        std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|dir| dir.join(program))
                .find(|p| p.is_file())
        })
    };
    if found.is_some() {
        return found;
    }
    let missing = if program.contains('/') {
        program.to_string()
    } else {
        format!("{program} on PATH")
    };
    assert!(
        std::env::var_os("CI").is_none(),
        "{check}: {missing} is required on CI but missing (apt-get install -y {package}; \
         .ci/run and scripts/test.sh install it)"
    );
    let why = format!("{check} (no {missing}: apt-get install -y {package})");
    eprintln!("\n*** SKIPPING {why} ***\n");
    // libtest swallows a passing test's stderr: scripts/test.sh lists what this log holds.
    if let Some(log) = std::env::var_os("VALVE_DESIGNER_SKIPPED_LOG") {
        use std::io::Write as _;
        let appended = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log)
            .and_then(|mut f| writeln!(f, "{why}"));
        assert!(
            appended.is_ok(),
            "the skipped-checks log {}: {appended:?}",
            PathBuf::from(log).display()
        );
    }
    None
}
