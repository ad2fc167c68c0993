//! Rerun recordings for design reviews: the export of one design (parameters, every
//! static curve, load/speed, Bode against the template, spec sheet, pins, the design TOML)
//! and the session recording of an exploration (one step per edit on the `edit`
//! timeline). Takes plain analysis results; the model and analysis never import rerun.
//!
//! Curves are scalars on sequence timelines so that the viewer's time-series views give
//! axes with values and hover readouts: `opening_um` (spool opening in µm) for the static
//! curves, `load_dan` for the load/speed diagram, `freq_mhz` (millihertz) for Bode, `edit`
//! (and wall-clock `wall_time`) for the session. A time-series view plots against the
//! selected timeline, so the blueprint puts each family in its own tab and opens on
//! `opening_um`.

mod design_export;
mod modes;
mod paths;
mod recording;
mod review;
mod series;
mod session;
mod slot;

pub use design_export::{
    DesignExport, PinExport, design_blueprint, export_design, export_to_memory, log_curves,
    log_design, parameters_markdown,
};
pub use modes::log_modes;
pub use paths::{design_root, parameter_path, slug};
pub use recording::{APP_ID, RecordingError};
pub use series::{freq_mhz, opening_um};
pub use session::{DEFAULT_VIEWER_URL, SessionRecorder, viewer_listens};
