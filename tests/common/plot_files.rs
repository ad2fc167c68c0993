//! Saved plots read back: *Save plot as PNG / SVG* through a plot's *Save …* button and
//! the in-window dialog, and the series of the SVG (`g.series` with `data-name`,
//! `data-x`, `data-y`) compared with the numbers they plot.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use super::{click, save_file};
use egui_kittest::Harness;
use valve_designer::ui::DesignerApp;

type H = Harness<'static, DesignerApp>;

/// Saves the plot of button `button` in `format` ("SVG" or "PNG") through its menu and
/// the in-window dialog; the file written.
pub fn save(h: &mut H, button: &str, format: &str) -> PathBuf {
    click(h, button);
    click(h, &format!("Save plot as {format}…"));
    save_file(h, &format!("Save plot as {format}"));
    let status = h.state().status.clone().expect("a status line");
    assert!(!status.error, "{}", status.text);
    let path = status
        .text
        .strip_prefix("saved plot ")
        .unwrap_or_else(|| panic!("{}", status.text));
    PathBuf::from(path)
}

/// One series of a saved SVG: its name and points.
#[derive(Debug)]
pub struct Saved {
    /// Its `data-name`.
    pub name: String,
    /// Its points.
    pub points: Vec<[f64; 2]>,
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

/// Every series of the SVG at `path`.
pub fn read_svg(path: &Path) -> Vec<Saved> {
    parse_svg(&std::fs::read_to_string(path).unwrap())
}

/// Every series (`g.series`: its `data-name`, `data-x`, `data-y`) of an SVG document.
pub fn parse_svg(text: &str) -> Vec<Saved> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("series"))
        .map(|n| {
            let x = numbers(n.attribute("data-x").unwrap());
            let y = numbers(n.attribute("data-y").unwrap());
            assert_eq!(x.len(), y.len());
            Saved {
                name: n.attribute("data-name").unwrap().to_string(),
                points: x.into_iter().zip(y).map(|(a, b)| [a, b]).collect(),
            }
        })
        .collect()
}

/// The series named `name` (the first of that name).
pub fn series<'a>(saved: &'a [Saved], name: &str) -> &'a Saved {
    saved.iter().find(|s| s.name == name).unwrap_or_else(|| {
        panic!(
            "no series {name:?} in {:?}",
            saved.iter().map(|s| &s.name).collect::<Vec<_>>()
        )
    })
}

/// The points of `s` equal `expected` (finite ones) within 1e-9.
pub fn same_points(s: &Saved, expected: &[[f64; 2]]) {
    let expected: Vec<[f64; 2]> = expected
        .iter()
        .copied()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    assert_eq!(s.points.len(), expected.len(), "{}", s.name);
    assert!(!expected.is_empty(), "{} has points", s.name);
    for (a, b) in s.points.iter().zip(&expected) {
        assert!(
            (a[0] - b[0]).abs() <= 1e-9 && (a[1] - b[1]).abs() <= 1e-9,
            "{}: {a:?} vs {b:?}",
            s.name
        );
    }
}

pub fn zip(x: &[f64], y: impl Iterator<Item = f64>) -> Vec<[f64; 2]> {
    x.iter().copied().zip(y).map(|(a, b)| [a, b]).collect()
}

/// The PNG at `path` has the signature and `width × height` pixels.
pub fn png_of_size(path: &Path, size: [u32; 2]) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!([be(16), be(20)], size, "the plot's size at 1 px per point");
}

/// The `width`/`height` of the SVG at `path` (CSS px).
pub fn svg_size(path: &Path) -> [u32; 2] {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    let px = |a: &str| -> u32 {
        let v: f64 = root
            .attribute(a)
            .unwrap()
            .trim_end_matches("px")
            .parse()
            .unwrap();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = v.round() as u32;
        n
    };
    [px("width"), px("height")]
}
