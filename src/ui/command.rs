//! The window's intents, plain data: what menus, shortcuts and panels ask the app shell
//! to do after the frame. Below the panels and the tools (docs/architecture.md).

use std::path::PathBuf;

use crate::analysis::SpecLimits;
use crate::design::Design;
use crate::io::reference::ReferenceChoice;
use crate::ui::dialogs::Backend;
use crate::ui::tools::exploration::ExploreAction;
use crate::ui::tools::flow_test::FlowTestAction;
use crate::ui::tools::test_bench::BenchAction;

/// Intents from menus, shortcuts and panels, applied after the frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Start from the default design.
    New,
    /// Put a tool's design result in the design (asked first when stale).
    ApplyResult(Box<crate::ui::apply::DesignResult>),
    /// Open a design through a dialog.
    OpenDialog,
    /// Open this design file.
    OpenPath(PathBuf),
    /// Load a preset.
    LoadPreset(String),
    /// Save to the current file (or ask for one).
    Save,
    /// Save under a new name.
    SaveAs,
    /// Export the current curves as CSV through a dialog.
    ExportCsv,
    /// Undo the last edit.
    Undo,
    /// Redo.
    Redo,
    /// Use this reference.
    SetReference(ReferenceChoice),
    /// Pick a reference design file through a dialog.
    PickReferenceDesign,
    /// Pick a measured reference CSV through a dialog.
    PickReferenceCsv,
    /// Pin the current design.
    Pin,
    /// Compare the current design with a pin, a preset, a file or its adapted valve.
    Compare(crate::ui::tools::compare::CompareWith),
    /// Pick the design file to compare with through a dialog.
    PickCompareFile,
    /// Cancel the comparison.
    CancelCompare,
    /// Show (true) or hide pin `k`.
    ShowPin(usize, bool),
    /// Rename pin `k`.
    RenamePin(usize, String),
    /// Remove pin `k`.
    RemovePin(usize),
    /// Start the base study (the small-base sweep).
    StartSweep,
    /// Cancel the base study.
    CancelSweep,
    /// Start the reachable domain's dynamic-boundary search.
    StartBoundary,
    /// Cancel it.
    CancelBoundary,
    /// Run the stability matrix.
    StartStability,
    /// Cancel the stability matrix.
    CancelStability,
    /// Show run K's time trace on the Stability tab.
    SelectStabilityRun(usize),
    /// Show (and compute) the sheet at the temperature corners, or hide it.
    ShowCorners(bool),
    /// Search what would make each failing item pass (SPEC §18), on a worker.
    FindToPass,
    /// Cancel that search.
    CancelToPass,
    /// Pick a Bode template file through a dialog.
    PickTemplate,
    /// Use the shipped provisional template.
    ShippedTemplate,
    /// Load a measured frequency response through a dialog (drawn over the Bode plots).
    PickMeasuredBode,
    /// Take the measured frequency response off the Bode plots.
    ClearMeasuredBode,
    /// Use the template in force with its lower limits from the measured response.
    TemplateLowerFromMeasured,
    /// Export the current design as a Rerun recording through a dialog.
    ExportRrd,
    /// Export the design review (one HTML file, SPEC §19) through a dialog.
    ExportReview,
    /// Save a plot as PNG or SVG through a dialog (SPEC §19).
    SavePlot(Box<crate::ui::plot_save::PlotSave>),
    /// Start or stop recording the session.
    ToggleRecording,
    /// Save the session recording through a dialog.
    SaveSession,
    /// Use this kind of file dialog.
    SetFileDialogs(Backend),
    /// A spec-limits editor action.
    Limits(LimitsAction),
    /// A test-bench tab action.
    Bench(BenchAction),
    /// The test bench's valve flow-gain section (SPEC E16).
    FlowTest(FlowTestAction),
    /// The test bench's servo-bench section (SPEC §17).
    ServoBench(crate::ui::tools::servo_bench::ServoBenchAction),
    /// Stop every running tool (the status bar's *Stop jobs*).
    StopJobs,
    /// An exploration tab action.
    Explore(ExploreAction),
    /// Close the window (asking about unsaved edits).
    Quit,
    /// A panel's edit of the design (a slider's step; a drag is committed to the history
    /// as one edit when the pointer is released).
    SetDesign(Box<Design>),
    /// The Redundancy tab's mode and seized position.
    SetRedundancy(crate::ui::redundancy::RedundancySettings),
    /// The Bode and Time response tabs' closed-loop settings.
    SetClosedLoop(Box<crate::ui::closed_loop::ClosedLoopSettings>),
    /// Use these overlays on the curve tabs.
    SetOverlays(crate::ui::overlays::OverlaySettings),
    /// The base study's range, rule, margin and Bode model.
    SetSweep(crate::analysis::base_study::BaseStudyOptions),
    /// The design panel's options.
    SetDesignPanel(crate::ui::store::DesignPanel),
    /// The opening under the pointer on a plot (% of x_max), shared by the panels.
    Hover(f64),
}

/// What the limits editor asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum LimitsAction {
    /// Use these (valid) limits.
    Apply(Box<SpecLimits>),
    /// Save the limits in force to a TOML file.
    Save,
    /// Load limits from a TOML file.
    Load,
}
