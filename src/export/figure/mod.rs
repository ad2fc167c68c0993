//! Figures (SPEC §19): a plot as plain data ([`model`]), its builders from the results
//! ([`curves`]), the imported measurements over them ([`overlay`]), and its SVG ([`svg`]) and PNG ([`png`]) files — the window's *Save plot
//! as*, `plot` and `review` all go through here.

pub mod curves;
pub mod model;
pub mod overlay;
pub mod png;
pub mod svg;
