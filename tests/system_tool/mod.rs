//! A system program a test needs (Chromium, GNU parallel): found, or — on CI (`CI` set,
//! as `.ci/run` does) a failure, elsewhere a skip said on stderr and written to the
//! skipped-checks log that `scripts/test.sh` lists after the run.

use std::path::{Path, PathBuf};

/// `path` when it is an executable file; otherwise `None` after saying that `check` is
/// skipped (`apt-get install -y {package}` brings it), or a panic when `CI` is set.
pub fn required(path: &Path, package: &str, check: &str) -> Option<PathBuf> {
    if path.is_file() {
        return Some(path.to_path_buf());
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{check}: {} is required on CI but missing (apt-get install -y {package}; \
         .ci/run and scripts/test.sh install it)",
        path.display()
    );
    let why = format!(
        "{check} (no {}: apt-get install -y {package})",
        path.display()
    );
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
