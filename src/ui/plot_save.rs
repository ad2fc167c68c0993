//! *Save plot as PNG / SVG* (SPEC §19) on every plot of the window: the plot's context
//! menu and a small menu button (*Save…*, named *Save {plot}…*) in its top-right corner. A choice is a [`PlotSave`]: the
//! plot's figure, its size on screen and the window's pixel density. Plots are drawn deep
//! inside the panels, so the request is left in the frame's memory ([`request`]) and the
//! shell takes it after the frame ([`take`]) and runs it as its `Command::SavePlot`,
//! through the file dialog like the other saves.

use egui::{Align, Id, Layout, Rect, Response, RichText, Ui, UiBuilder, vec2};

use crate::export::figure::model::Figure;
use crate::export::figure::svg::Size;

/// The file a plot is saved to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotFormat {
    /// A raster image at the window's pixel density.
    Png,
    /// Vectors from the plot's data.
    Svg,
}

impl PlotFormat {
    /// The file extension.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

/// A plot to save: what it shows, how big and in which format.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSave {
    /// The plot's figure (its series as drawn).
    pub figure: Figure,
    /// The plot's size on screen (points: the SVG's CSS px).
    pub size: Size,
    /// The format asked for.
    pub format: PlotFormat,
    /// The window's pixels per point (the PNG's scale).
    pub pixels_per_point: f32,
}

impl PlotSave {
    /// A file name from the figure's title: `speed-gain-trapezoid-a-0-8-mm.svg`.
    #[must_use]
    pub fn file_name(&self) -> String {
        let mut slug = String::new();
        for c in self.figure.title.chars() {
            if c.is_ascii_alphanumeric() {
                slug.push(c.to_ascii_lowercase());
            } else if !slug.ends_with('-') && !slug.is_empty() {
                slug.push('-');
            }
        }
        let slug = slug.trim_end_matches('-');
        let slug = if slug.is_empty() { "plot" } else { slug };
        format!("{slug}.{}", self.format.extension())
    }
}

/// The label of the menu items.
pub const SAVE_PNG: &str = "Save plot as PNG…";
/// The label of the menu items.
pub const SAVE_SVG: &str = "Save plot as SVG…";

fn slot() -> Id {
    Id::unique("valve-designer/plot-save")
}

/// Leaves a save of `figure` for the shell to run after the frame.
pub fn request(ui: &Ui, figure: &Figure, size: Size, format: PlotFormat) {
    let save = PlotSave {
        figure: figure.clone(),
        size,
        format,
        pixels_per_point: ui.ctx().pixels_per_point(),
    };
    ui.ctx().data_mut(|d| d.insert_temp(slot(), save));
}

/// The save asked for in this frame, if any (taken: asked once).
#[must_use]
pub fn take(ctx: &egui::Context) -> Option<PlotSave> {
    ctx.data_mut(|d| {
        let save = d.get_temp::<PlotSave>(slot());
        d.remove::<PlotSave>(slot());
        save
    })
}

fn items_ui(ui: &mut Ui, figure: &Figure, size: Size) {
    for (label, format) in [(SAVE_PNG, PlotFormat::Png), (SAVE_SVG, PlotFormat::Svg)] {
        if ui.button(label).clicked() {
            request(ui, figure, size, format);
            ui.close();
        }
    }
}

/// Offers *Save plot as PNG / SVG* for the plot of `response` showing `figure`: in its
/// context menu and as a small menu button `Save {name}…` in its top-right corner.
pub fn offer(ui: &mut Ui, response: &Response, name: &str, figure: &Figure) {
    let rect = response.rect;
    let size = Size {
        width: f64::from(rect.width().max(1.0)),
        height: f64::from(rect.height().max(1.0)),
    };
    response.context_menu(|ui| items_ui(ui, figure, size));
    let corner = Rect::from_min_max(
        rect.right_top() + vec2(-rect.width().min(60.0), 2.0),
        rect.right_top() + vec2(-4.0, 22.0),
    );
    let mut child = ui.new_child(
        UiBuilder::new()
            .max_rect(corner)
            .layout(Layout::right_to_left(Align::Min)),
    );
    // Short, so that the button does not cover the legend of a narrow plot; its name
    // (what a screen reader and the tests read) is "Save {name}…".
    let label = format!("Save {name}…");
    let response = child
        .menu_button(RichText::new(SAVE_BUTTON).small(), |ui| {
            items_ui(ui, figure, size);
        })
        .response;
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, &label));
    response.on_hover_text(format!(
        "{label}: this plot as PNG or SVG (same curves, axes, legend and title)"
    ));
}

/// The text of the plots' save button (its name is *Save {plot}…*).
pub const SAVE_BUTTON: &str = "Save…";
