//! Every writer: CSV tables, the engineering-unit report (text and JSON), Rerun
//! recordings, the spec limits as TOML; all files are written atomically.

pub mod allocation;
pub mod base_study;
pub mod bode;
pub mod compare;
pub mod csv;
pub mod doe;
pub mod flow_test;
pub mod inverse;
pub mod markdown;
pub mod reachable;
pub mod redundancy;
pub mod report;
mod report_text;
pub mod rerun;
pub mod stability;
pub mod tolerances;

/// A pair of values for the two directions of motion (the report and the redundancy
/// summary both write them).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Directions {
    /// Extension (X > 0).
    pub extension: f64,
    /// Retraction (X < 0), as a positive magnitude.
    pub retraction: f64,
}

use std::io::Write;
use std::path::Path;

/// The spec limits as a TOML file (every key, with the SPEC's meaning in a header).
///
/// # Errors
/// Never for finite limits; the serializer's error otherwise.
pub fn limits_toml(limits: &crate::analysis::SpecLimits) -> Result<String, toml::ser::Error> {
    let body = toml::to_string(limits)?;
    Ok(format!(
        "# Specification sheet limits (docs/model.md §11), engineering units as on the sheet.\n\
         # Every key is optional: a missing one keeps the SPEC's default.\n{body}"
    ))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed and
/// renamed over the target. On any error the target is untouched and no temporary file
/// stays behind.
///
/// # Errors
/// The I/O error, with the path in its message.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    persist(temp_beside(path, bytes)?, path)
}

/// A temporary file in `path`'s folder holding `bytes`, to be renamed over `path`.
fn temp_beside(path: &Path, bytes: &[u8]) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| with_path(path, &e))?;
    tmp.write_all(bytes).map_err(|e| with_path(path, &e))?;
    Ok(tmp)
}

/// The I/O error with the path it was about.
fn with_path(path: &Path, e: &std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display()))
}

/// Where [`write_keeping_backup`] keeps the previous file: `<path>.bak`.
#[must_use]
pub fn backup_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".bak");
    path.with_file_name(name)
}

/// Writes `bytes` to `path` atomically as [`write_atomic`] does, keeping the file it
/// replaces as `<path>.bak` (itself written atomically): a save that goes wrong leaves the
/// old file as it was, and a save that went right can still be undone by hand.
///
/// # Errors
/// The I/O error, with the path in its message; the target is then untouched.
pub fn write_keeping_backup(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_keeping_backup_with(path, bytes, || Ok(()))
}

/// [`write_keeping_backup`] with a step run just before the rename (the tests make it
/// fail, as a crash or a full disk would at that point).
fn write_keeping_backup_with(
    path: &Path,
    bytes: &[u8],
    before_rename: impl FnOnce() -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = temp_beside(path, bytes)?;
    match std::fs::read(path) {
        Ok(old) => write_atomic(&backup_path(path), &old)?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(with_path(path, &e)),
    }
    before_rename().map_err(|e| with_path(path, &e))?;
    persist(tmp, path)
}

/// Renames a finished temporary file over `path`: flushed to disk first, with the
/// target's permissions (or the usual rw-r--r-- for a new file) instead of the temporary
/// file's private ones.
///
/// # Errors
/// The I/O error, with the path in its message.
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> std::io::Result<()> {
    let with_path = |e: std::io::Error| with_path(path, &e);
    let permissions = match std::fs::metadata(path) {
        Ok(m) => m.permissions(),
        Err(_) => default_permissions(tmp.as_file()).map_err(with_path)?,
    };
    tmp.as_file()
        .set_permissions(permissions)
        .map_err(with_path)?;
    tmp.as_file().sync_all().map_err(with_path)?;
    tmp.persist(path).map_err(|e| with_path(e.error))?;
    Ok(())
}

#[cfg(unix)]
#[allow(clippy::unnecessary_wraps)] // same signature as the non-unix variant
fn default_permissions(_file: &std::fs::File) -> std::io::Result<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt as _;
    Ok(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn default_permissions(file: &std::fs::File) -> std::io::Result<std::fs::Permissions> {
    Ok(file.metadata()?.permissions())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_files_and_leaves_nothing_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.toml");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o644);
        }
        let e = write_atomic(&dir.path().join("missing/b.toml"), b"x").unwrap_err();
        assert!(e.to_string().contains("cannot write"), "{e}");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    }
}

#[cfg(test)]
mod backup_tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn a_save_keeps_the_previous_file_as_bak() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("design.toml");
        write_keeping_backup(&path, b"first").unwrap();
        assert!(
            !backup_path(&path).exists(),
            "nothing to keep the first time"
        );
        write_keeping_backup(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(std::fs::read(backup_path(&path)).unwrap(), b"first");
    }

    #[test]
    fn a_save_killed_before_the_rename_leaves_the_old_file_intact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("design.toml");
        std::fs::write(&path, b"the good design").unwrap();
        let e = write_keeping_backup_with(&path, b"half a new design", || {
            Err(std::io::Error::other("killed"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("killed"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"the good design");
        // No temporary file stays behind: only the file and its backup.
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["design.toml", "design.toml.bak"]);
    }
}
