//! Every writer: CSV tables, the engineering-unit report (text and JSON), Rerun
//! recordings, the spec limits as TOML; all files are written atomically.

pub mod allocation;
pub mod base_study;
pub mod bode;
pub mod compare;
pub mod csv;
pub mod doe;
pub mod figure;
pub mod flow_test;
pub mod inverse;
pub mod markdown;
pub mod reachable;
pub mod redundancy;
pub mod report;
mod report_text;
pub mod rerun;
pub mod review;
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
    write_atomic_with(path, bytes, &mut |_| Ok(()))
}

/// The steps of a save, in order, where [`write_atomic_with`] and
/// [`write_keeping_backup_with`] call their `step` (a test stops a save there, as a
/// crash, a kill or a full disk would).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaveStep {
    /// The temporary file beside the target exists, empty.
    Created,
    /// This many bytes are in the temporary file (after each [`SAVE_CHUNK_BYTES`]).
    Wrote(usize),
    /// The file replaced is kept as `<path>.bak` (a save keeping a backup).
    BackupKept,
    /// Everything written; the rename over the target comes next.
    BeforeRename,
}

/// The bytes of a save are written in chunks of this size, a [`SaveStep::Wrote`] after
/// each.
pub const SAVE_CHUNK_BYTES: usize = 4096;

/// [`write_atomic`] calling `step` at each [`SaveStep`]: an error from it stops the save
/// there, and the target is untouched.
///
/// # Errors
/// The I/O error (or `step`'s), with the path in its message.
pub fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    step: &mut dyn FnMut(SaveStep) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = temp_beside(path, bytes, step)?;
    step(SaveStep::BeforeRename).map_err(|e| with_path(path, &e))?;
    persist(tmp, path)
}

/// A temporary file in `path`'s folder holding `bytes`, to be renamed over `path`.
fn temp_beside(
    path: &Path,
    bytes: &[u8],
    step: &mut dyn FnMut(SaveStep) -> std::io::Result<()>,
) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| with_path(path, &e))?;
    step(SaveStep::Created).map_err(|e| with_path(path, &e))?;
    let mut written = 0;
    for chunk in bytes.chunks(SAVE_CHUNK_BYTES) {
        tmp.write_all(chunk).map_err(|e| with_path(path, &e))?;
        written += chunk.len();
        step(SaveStep::Wrote(written)).map_err(|e| with_path(path, &e))?;
    }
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
    write_keeping_backup_with(path, bytes, &mut |_| Ok(()))
}

/// [`write_keeping_backup`] calling `step` at each [`SaveStep`] (the backup's own write
/// is one step, [`SaveStep::BackupKept`] after it): an error from it stops the save
/// there, and the target is untouched.
///
/// # Errors
/// The I/O error (or `step`'s), with the path in its message.
pub fn write_keeping_backup_with(
    path: &Path,
    bytes: &[u8],
    step: &mut dyn FnMut(SaveStep) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = temp_beside(path, bytes, step)?;
    match std::fs::read(path) {
        Ok(old) => {
            write_atomic(&backup_path(path), &old)?;
            step(SaveStep::BackupKept).map_err(|e| with_path(path, &e))?;
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(with_path(path, &e)),
    }
    step(SaveStep::BeforeRename).map_err(|e| with_path(path, &e))?;
    persist(tmp, path)
}

/// A file written as it is made and put in place atomically at the end: the bytes go to a
/// temporary file beside `path` (buffered), and [`AtomicFile::commit`] renames it over
/// the target as [`write_atomic`] does. Dropped without a commit — an error, a cancel —
/// the temporary file goes and the target is untouched. What a long stream of rows (the
/// Monte Carlo's table) is written through, without holding it in memory.
pub struct AtomicFile {
    path: std::path::PathBuf,
    file: std::io::BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// The temporary file beside `path`, empty.
    ///
    /// # Errors
    /// The I/O error, with the path in its message.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let tmp = temp_beside(path, &[], &mut |_| Ok(()))?;
        Ok(Self {
            path: path.to_path_buf(),
            file: std::io::BufWriter::new(tmp),
        })
    }

    /// Appends `bytes`.
    ///
    /// # Errors
    /// The I/O error (a full disk), with the path in its message.
    pub fn write(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.file
            .write_all(bytes)
            .map_err(|e| with_path(&self.path, &e))
    }

    /// Flushes and renames the file over its target.
    ///
    /// # Errors
    /// The I/O error, with the path in its message; the target is then untouched.
    pub fn commit(self) -> std::io::Result<()> {
        let path = self.path;
        let tmp = self
            .file
            .into_inner()
            .map_err(|e| with_path(&path, e.error()))?;
        persist(tmp, &path)
    }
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
    fn an_atomic_file_appears_whole_at_its_commit_and_not_at_all_when_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        std::fs::write(&path, "old\n").unwrap();
        let mut f = AtomicFile::create(&path).unwrap();
        for k in 0..10_000 {
            f.write(format!("{k}\n").as_bytes()).unwrap();
        }
        // Until the commit the target is the old file.
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old\n");
        f.commit().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 10_000);
        assert_eq!(text.lines().last(), Some("9999"));
        let mut g = AtomicFile::create(&path).unwrap();
        g.write(b"half").unwrap();
        drop(g);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
    }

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
        let e = write_keeping_backup_with(&path, b"half a new design", &mut |s| {
            if s == SaveStep::BeforeRename {
                Err(std::io::Error::other("killed"))
            } else {
                Ok(())
            }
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

#[cfg(test)]
mod interrupted_saves {
    //! A save stopped at every one of its steps, and a disk that fills mid-file: the
    //! target holds the old bytes or the new ones, whole, and no temporary file stays.
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// The old file (two chunks and a bit) and the new one (three and a bit), different
    /// at every byte.
    fn contents() -> (Vec<u8>, Vec<u8>) {
        let old: Vec<u8> = (0..2 * SAVE_CHUNK_BYTES + 100)
            .map(|k| b"abcdefghijklm"[k % 13])
            .collect();
        let new: Vec<u8> = (0..3 * SAVE_CHUNK_BYTES + 7)
            .map(|k| b"ABCDEFGHIJK"[k % 11])
            .collect();
        (old, new)
    }

    type Save =
        fn(&Path, &[u8], &mut dyn FnMut(SaveStep) -> std::io::Result<()>) -> std::io::Result<()>;

    /// Every step a whole save of `new` over `old` goes through.
    fn steps_of(save: Save, new: &[u8]) -> Vec<SaveStep> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("design.toml");
        std::fs::write(&path, b"old").unwrap();
        let mut steps = Vec::new();
        save(&path, new, &mut |s| {
            steps.push(s);
            Ok(())
        })
        .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), new);
        steps
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn stopped_at_every_step(save: Save, with_backup: bool) {
        let (old, new) = contents();
        let steps = steps_of(save, &new);
        let mut expected = vec![SaveStep::Created];
        expected.extend((1..=4).map(|k| SaveStep::Wrote((k * SAVE_CHUNK_BYTES).min(new.len()))));
        if with_backup {
            expected.push(SaveStep::BackupKept);
        }
        expected.push(SaveStep::BeforeRename);
        assert_eq!(steps, expected);
        for (i, at) in steps.iter().enumerate() {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("design.toml");
            std::fs::write(&path, &old).unwrap();
            let mut seen = 0;
            let e = save(&path, &new, &mut |s| {
                seen += 1;
                if seen == i + 1 {
                    Err(std::io::Error::other(format!("stopped at {s:?}")))
                } else {
                    Ok(())
                }
            })
            .unwrap_err();
            assert!(e.to_string().contains(&format!("stopped at {at:?}")), "{e}");
            assert!(e.to_string().contains("design.toml"), "{e}");
            assert_eq!(
                std::fs::read(&path).unwrap(),
                old,
                "stopped at {at:?}: the old file, whole"
            );
            let left = names(dir.path());
            let backup_made =
                with_backup && matches!(at, SaveStep::BackupKept | SaveStep::BeforeRename);
            if backup_made {
                assert_eq!(left, ["design.toml", "design.toml.bak"], "{at:?}");
                assert_eq!(std::fs::read(backup_path(&path)).unwrap(), old);
            } else {
                assert_eq!(left, ["design.toml"], "{at:?}: no temporary file stays");
            }
        }
    }

    #[test]
    fn an_atomic_save_stopped_at_any_step_leaves_the_old_file_whole() {
        stopped_at_every_step(write_atomic_with, false);
    }

    #[test]
    fn a_save_with_backup_stopped_at_any_step_leaves_the_old_file_whole() {
        stopped_at_every_step(write_keeping_backup_with, true);
    }

    /// A full disk: the writer fails after the first chunk with "no storage space". The
    /// error says so, with the path; the old file stays whole.
    #[test]
    fn a_disk_that_fills_mid_file_says_so_and_keeps_the_old_file() {
        let (old, new) = contents();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("design.toml");
        std::fs::write(&path, &old).unwrap();
        let e = write_keeping_backup_with(&path, &new, &mut |s| match s {
            SaveStep::Wrote(n) if n >= SAVE_CHUNK_BYTES => {
                Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
            }
            _ => Ok(()),
        })
        .unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::StorageFull);
        let text = e.to_string();
        assert!(
            text.contains("cannot write") && text.contains("design.toml"),
            "{text}"
        );
        assert!(text.contains("no storage space"), "{text}");
        assert_eq!(std::fs::read(&path).unwrap(), old);
        assert_eq!(names(dir.path()), ["design.toml"]);
    }
}
