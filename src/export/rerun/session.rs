//! The session recording: every design change as one step of the `edit` timeline, kept
//! in memory, saved on demand, and streamed live to a viewer when one listens.

use std::path::Path;
use std::time::SystemTime;

use rerun::RecordingStream;
use rerun::blueprint::Blueprint;

use rerun::blueprint::{
    Horizontal, Tabs, TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use super::design_export::log_curves;
use super::paths::parameter_path;
use super::recording::{APP_ID, RecordingError, write_memory};
use crate::analysis::Analysis;
use crate::analysis::dynamics::closed_loop::ClosedLoopResult;
use crate::design::Design;
use crate::units::{m_s_to_mm_s, m3_s_to_l_min};

/// True when something accepts TCP connections at the viewer address (100 ms probe).
///
/// # Errors
/// [`RecordingError::Address`] when `url` is not a proxy address.
pub fn viewer_listens(url: &str) -> Result<bool, RecordingError> {
    use rerun::external::re_uri::RedapUri;
    use std::net::ToSocketAddrs as _;
    let bad = |reason: String| RecordingError::Address {
        url: url.to_string(),
        reason,
    };
    let uri: RedapUri = url.parse().map_err(|e| bad(format!("{e}")))?;
    let RedapUri::Proxy(proxy) = uri else {
        return Err(bad("not a proxy address".into()));
    };
    let host = proxy.origin.format_host();
    let addrs = (host.as_str(), proxy.origin.port)
        .to_socket_addrs()
        .map_err(|e| bad(e.to_string()))?;
    Ok(addrs.into_iter().any(|a| {
        std::net::TcpStream::connect_timeout(&a, std::time::Duration::from_millis(100)).is_ok()
    }))
}

/// Key figures of one edit, as scalars on the `edit` timeline.
fn figures(
    analysis: &Analysis,
    closed_loop: Option<&ClosedLoopResult>,
) -> Vec<(&'static str, String, f64)> {
    let f = &analysis.figures;
    let mut v = vec![
        (
            "no_load_speed_extension_mm_s",
            "no-load speed, extension [mm/s]".to_string(),
            m_s_to_mm_s(f.no_load_speed_extension_m_s),
        ),
        (
            "no_load_speed_retraction_mm_s",
            "no-load speed, retraction [mm/s]".to_string(),
            m_s_to_mm_s(f.no_load_speed_retraction_m_s),
        ),
        (
            "max_leakage_l_min",
            "max internal leakage [L/min]".to_string(),
            m3_s_to_l_min(f.max_leakage_m3_s),
        ),
    ];
    // The dead stroke as the sheet reads it (SPEC §18: the larger side by default),
    // named with its reading.
    if let Some((value, reading)) = analysis
        .spec
        .iter()
        .find(|i| i.id == "dead_stroke")
        .and_then(|i| i.value.map(|v| (v, i.reading.clone())))
    {
        v.push((
            "dead_stroke_mm",
            format!("dead stroke at the lever, {reading} [mm]"),
            value,
        ));
    }
    if let Some(m) = &analysis.mixability {
        v.push((
            "worst_dv_mm_s",
            "mixability worst |Δv| [mm/s]".to_string(),
            m_s_to_mm_s(m.max_abs_dv_m_s),
        ));
    }
    if let Some(cl) = closed_loop {
        if let Some((g, _)) = cl.check.worst_gain_margin {
            v.push((
                "bode_worst_gain_margin_db",
                "Bode worst gain margin [dB]".to_string(),
                g,
            ));
        }
        if let Some((p, _)) = cl.check.worst_phase_margin {
            v.push((
                "bode_worst_phase_margin_deg",
                "Bode worst phase margin [deg]".to_string(),
                p,
            ));
        }
        // Both readings of the small-amplitude response (SPEC §18), each named.
        v.push((
            "small_amplitude_pct",
            "small-amplitude response, rod p-p / lever p-p [%]".to_string(),
            cl.small_amplitude_pct,
        ));
        v.push((
            "small_amplitude_fundamental_pct",
            "small-amplitude response, ratio of the fundamentals [%]".to_string(),
            cl.small_amplitude_fundamental_pct,
        ));
    }
    v
}

/// The session recording: every design change as one step on the `edit` timeline (plus
/// wall-clock time), with the changed parameter, all parameters, the key figures, the
/// curves of that step and the design TOML. Kept in memory (saved on demand and on exit)
/// and streamed to a viewer when one listens on this machine.
pub struct SessionRecorder {
    streams: Vec<RecordingStream>,
    storage: rerun::sink::MemorySinkStorage,
    edits: i64,
    last: Option<Design>,
    /// The viewer address streamed to, when one was reachable at the start.
    pub streaming: Option<String>,
}

/// The gRPC address of a Rerun viewer running on this machine (its default port).
pub const DEFAULT_VIEWER_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

impl SessionRecorder {
    /// Starts a session; with `viewer_url` (a `rerun+http://HOST:PORT/proxy` address) it
    /// also streams to the viewer listening there. A 100 ms probe decides, so the window
    /// never waits on an absent viewer; recording goes on in memory either way.
    ///
    /// # Errors
    /// [`RecordingError::Rerun`]; [`RecordingError::Address`] for an address that is not
    /// a viewer's proxy address.
    pub fn start(viewer_url: Option<&str>) -> Result<Self, RecordingError> {
        let blueprint = || session_blueprint();
        let (rec, storage) = rerun::RecordingStreamBuilder::new(APP_ID)
            .recording_name("design session")
            .with_blueprint(blueprint())
            .memory()?;
        let mut streams = vec![rec];
        let mut streaming = None;
        if let Some(url) = viewer_url
            && viewer_listens(url)?
        {
            let live = rerun::RecordingStreamBuilder::new(APP_ID)
                .recording_name("design session (live)")
                .with_blueprint(blueprint())
                .connect_grpc_opts(url)?;
            streams.push(live);
            streaming = Some(url.to_string());
        }
        Ok(Self {
            streams,
            storage,
            edits: 0,
            last: None,
            streaming,
        })
    }

    /// Steps recorded so far.
    #[must_use]
    pub fn edits(&self) -> i64 {
        self.edits
    }

    /// Records one step if `design` differs from the last recorded one.
    ///
    /// # Errors
    /// [`RecordingError::Rerun`].
    pub fn record(
        &mut self,
        design: &Design,
        analysis: &Analysis,
        closed_loop: Option<&ClosedLoopResult>,
    ) -> Result<bool, RecordingError> {
        if self.last.as_ref() == Some(design) {
            return Ok(false);
        }
        let changes = self
            .last
            .as_ref()
            .map(|b| design.changes_from(b))
            .unwrap_or_default();
        let message = if self.last.is_none() {
            format!("start: {}", design.name)
        } else if changes.is_empty() {
            "edit".to_string()
        } else {
            changes
                .iter()
                .map(|(k, o, n)| {
                    if k == "name" {
                        format!("name → {}", design.name)
                    } else {
                        format!("{k}: {o} → {n}")
                    }
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        let step = self.edits;
        for rec in &self.streams {
            rec.set_time_sequence("edit", step);
            rec.set_time("wall_time", SystemTime::now());
            rec.log(
                "session/edits",
                &rerun::TextLog::new(message.clone()).with_level(rerun::TextLogLevel::INFO),
            )?;
            for (k, o, n) in &changes {
                if k != "name" {
                    let _ = o;
                    rec.log(
                        format!("session/changed/{}", parameter_path(k)).as_str(),
                        &rerun::Scalars::single(*n),
                    )?;
                }
            }
            for (k, v) in design.numeric_parameters() {
                rec.log(
                    format!("session/parameters/{}", parameter_path(&k)).as_str(),
                    &rerun::Scalars::single(v),
                )?;
            }
            for (key, label, v) in figures(analysis, closed_loop) {
                let path = format!("session/figures/{key}");
                if step == 0 {
                    rec.log_static(
                        path.as_str(),
                        &rerun::SeriesLines::new().with_names([label]),
                    )?;
                }
                rec.log(path.as_str(), &rerun::Scalars::single(v))?;
            }
            rec.log(
                "session/design_toml",
                &rerun::TextDocument::new(design.to_toml_string()),
            )?;
            rec.reset_time();
            rec.set_time_sequence("edit", step);
            log_curves(
                rec,
                &format!("session/steps/{step:04}"),
                &analysis.curves,
                false,
            )?;
            rec.reset_time();
        }
        self.edits += 1;
        self.last = Some(design.clone());
        Ok(true)
    }

    /// Logs a tool's result (pre-design, DOE, Monte Carlo…) as a markdown document under
    /// `session/tools/<tool>` at the current edit, with a text-log line.
    ///
    /// # Errors
    /// [`RecordingError::Rerun`].
    pub fn record_tool(&self, tool: &str, markdown: &str) -> Result<(), RecordingError> {
        for rec in &self.streams {
            rec.set_time_sequence("edit", (self.edits - 1).max(0));
            rec.set_time("wall_time", SystemTime::now());
            rec.log(
                format!("session/tools/{tool}").as_str(),
                &rerun::TextDocument::from_markdown(markdown),
            )?;
            rec.log(
                "session/edits",
                &rerun::TextLog::new(format!("{tool} finished"))
                    .with_level(rerun::TextLogLevel::INFO),
            )?;
            rec.reset_time();
        }
        Ok(())
    }

    /// Writes everything recorded so far to `path` (atomically); recording goes on.
    ///
    /// # Errors
    /// [`RecordingError`]; on a write error no file is left behind.
    pub fn save(&self, path: &Path) -> Result<(), RecordingError> {
        // The memory stream is first; a live viewer gets a short flush so that a vanished
        // viewer cannot stall the window.
        for (k, rec) in self.streams.iter().enumerate() {
            if k == 0 {
                rec.flush_blocking()
                    .map_err(|e| RecordingError::Flush(e.to_string()))?;
            } else {
                let _ = rec.flush_with_timeout(std::time::Duration::from_millis(100));
            }
        }
        write_memory(&self.storage, path)
    }

    /// The in-memory recording (tests read it back).
    #[must_use]
    pub fn storage(&self) -> &rerun::sink::MemorySinkStorage {
        &self.storage
    }
}

fn session_blueprint() -> Blueprint {
    Blueprint::new(Tabs::new([
        Horizontal::new([
            TimeSeriesView::new("Key figures per edit (timeline edit)")
                .with_origin("session/figures")
                .into(),
            Vertical::new([
                TextLogView::new("Edits")
                    .with_origin("session/edits")
                    .into(),
                TextDocumentView::new("Design TOML at the selected edit")
                    .with_origin("session/design_toml")
                    .into(),
            ])
            .into(),
        ])
        .with_name("Session (timeline edit)")
        .into(),
        TimeSeriesView::new("Parameters per edit (timeline edit)")
            .with_origin("session/parameters")
            .into(),
        TimeSeriesView::new("Curves of every step (timeline opening_um)")
            .with_origin("session/steps")
            .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline("edit"))
    .with_auto_views(false)
}
