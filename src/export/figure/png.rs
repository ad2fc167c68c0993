//! A [`Figure`] as PNG: its SVG ([`super::svg`]) rasterised on the CPU (resvg), with the
//! window's own font (egui's Ubuntu Light, compiled in): no GPU, no system font, the same
//! picture on every machine.

use super::model::Figure;
use super::svg::{Size, to_svg};

/// Why a figure could not be rasterised.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The scale or size asks for no pixel or for too many.
    #[error("PNG size {width} × {height} px is outside 16…8192 px a side")]
    Size {
        /// Width asked (px).
        width: f64,
        /// Height asked (px).
        height: f64,
    },
    /// The SVG did not parse (a bug: the writer makes it).
    #[error("the figure's SVG does not parse: {0}")]
    Svg(String),
    /// The encoder failed.
    #[error("PNG encoding: {0}")]
    Encode(String),
}

/// The largest side of a PNG (px).
pub const MAX_SIDE_PX: f64 = 8192.0;

/// The figure of `size` (CSS px) as PNG bytes at `scale` pixels per CSS px (the window's
/// pixel density, or 2 for print).
///
/// # Errors
/// [`PngError`].
pub fn to_png(figure: &Figure, size: Size, scale: f64) -> Result<Vec<u8>, PngError> {
    svg_to_png(&to_svg(figure, size), size, scale)
}

/// An SVG of `size` (CSS px) as PNG bytes at `scale` pixels per CSS px.
///
/// # Errors
/// [`PngError`].
pub fn svg_to_png(svg: &str, size: Size, scale: f64) -> Result<Vec<u8>, PngError> {
    let (width, height) = (size.width * scale, size.height * scale);
    let side = 16.0..=MAX_SIDE_PX;
    if !(scale.is_finite() && side.contains(&width) && side.contains(&height)) {
        return Err(PngError::Size { width, height });
    }
    let options = resvg::usvg::Options {
        font_family: "Ubuntu".to_string(),
        ..resvg::usvg::Options::default()
    };
    let fonts = resvg::usvg::FontdbResolver::new(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
        db.set_sans_serif_family("Ubuntu");
        db
    });
    let resolvers = resvg::usvg::Resolvers {
        font: &fonts,
        ..resvg::usvg::Resolvers::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &options, &resolvers)
        .map_err(|e| PngError::Svg(e.to_string()))?;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width.round() as u32, height.round() as u32)
        .ok_or(PngError::Size { width, height })?;
    #[allow(clippy::cast_possible_truncation)]
    let s = scale as f32;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(s, s),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PngError::Encode(e.to_string()))
}
