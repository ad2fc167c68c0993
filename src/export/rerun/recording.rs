//! The recording itself: the application id of every recording, what writing one can
//! fail with, and writing an in-memory recording to a file.

use std::path::Path;

/// Application id of every recording.
pub const APP_ID: &str = "valve_designer";

/// Errors of writing a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The Rerun SDK refused a message.
    #[error("recording: {0}")]
    Rerun(#[from] rerun::RecordingStreamError),
    /// Encoding the recording failed.
    #[error("encoding the recording: {0}")]
    Encode(String),
    /// Flushing the recording failed.
    #[error("flushing the recording: {0}")]
    Flush(String),
    /// Writing the file failed (nothing half-written stays behind).
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A viewer address that is not `rerun+http://HOST:PORT/proxy`.
    #[error("viewer address {url}: {reason} (expected rerun+http://HOST:PORT/proxy)")]
    Address {
        /// The address given.
        url: String,
        /// What is wrong with it.
        reason: String,
    },
}

/// Encodes a memory recording and writes it atomically to `path`.
pub(super) fn write_memory(
    storage: &rerun::sink::MemorySinkStorage,
    path: &Path,
) -> Result<(), RecordingError> {
    let bytes = rerun::sink::MemorySinkStorage::concat_memory_sinks_as_bytes(&[storage])
        .map_err(|e| RecordingError::Encode(e.to_string()))?;
    crate::export::write_atomic(path, &bytes)?;
    Ok(())
}
