//! The slot in a design review: its outline to scale as line strips (s along the stroke
//! on x, ±w/2 across on y, in mm) with a point per vertex, and its vertices as a table —
//! a trapezoid as its two vertices, a profile slot (SPEC §14) as all of them.

use std::fmt::Write as _;

use rerun::blueprint::{Horizontal, Spatial2DView, TextDocumentView};
use rerun::{RecordingStream, RecordingStreamResult};

use crate::design::Design;
use crate::palette;

/// Logs `{root}/slot/outline`, `{root}/slot/vertices` and `{root}/slot/table`; with a
/// slot of chamber 2's own (the adapted valve, SPEC E20) also
/// `{root}/slot/chamber2/outline` and `…/vertices`, drawn in the retraction colour, and
/// its vertices in the table.
///
/// # Errors
/// Rerun errors.
pub(super) fn log_slot(
    rec: &RecordingStream,
    root: &str,
    design: &Design,
) -> RecordingStreamResult<()> {
    let chamber2 = design.slot.chamber2.as_deref();
    let mut table = format!("# Slot of {}\n\n", design.name);
    let mut slots = vec![("slot", "", &design.slot, palette::SPEED)];
    if let Some(c2) = chamber2 {
        slots[0].1 = "chamber 1 (edges a, b): ";
        slots.push((
            "slot/chamber2",
            "chamber 2 (edges c, d): ",
            c2,
            palette::RETRACTION,
        ));
    }
    for (path, title, slot, [r, g, b]) in slots {
        let p = slot.as_profile();
        #[allow(clippy::cast_possible_truncation)]
        let at = |s: f64, w: f64| [s as f32, (w / 2.0) as f32];
        let top: Vec<[f32; 2]> = p.iter().map(|v| at(v[0], v[1])).collect();
        let mut outline = top.clone();
        outline.extend(p.iter().rev().map(|v| at(v[0], -v[1])));
        outline.push(top[0]);
        rec.log_static(
            format!("{root}/{path}/outline").as_str(),
            &rerun::LineStrips2D::new([outline])
                .with_colors([rerun::Color::from_rgb(r, g, b)])
                .with_labels([format!("{title}slot, {} vertices [mm]", p.len())]),
        )?;
        rec.log_static(
            format!("{root}/{path}/vertices").as_str(),
            &rerun::Points2D::new(top)
                .with_radii([0.01])
                .with_labels((0..p.len()).map(|k| format!("{k}"))),
        )?;
        let _ = write!(
            table,
            "{title}{} slot(s), {}; full-open area {:.4} mm² (all slots)\n\n| vertex | s [mm] | w [mm] |\n|---|---|---|\n",
            slot.count,
            if slot.profile_mm.is_some() {
                "profile (SPEC §14)"
            } else {
                "trapezoid (SPEC §3)"
            },
            crate::design::slot_full_open_area_mm2(slot)
        );
        for (k, v) in p.iter().enumerate() {
            let _ = writeln!(table, "| {k} | {:.4} | {:.4} |", v[0], v[1]);
        }
        table.push('\n');
    }
    rec.log_static(
        format!("{root}/slot/table").as_str(),
        &rerun::TextDocument::from_markdown(table),
    )
}

/// The slot tab of the blueprint: the drawing beside its vertex table.
pub(super) fn slot_tab(root: &str) -> rerun::blueprint::ContainerLike {
    Horizontal::new([
        Spatial2DView::new("Slot to scale [mm] (s along the stroke, w across)")
            .with_origin(format!("{root}/slot"))
            .with_contents([
                format!("+ {root}/slot/outline"),
                format!("+ {root}/slot/vertices"),
                format!("+ {root}/slot/chamber2/**"),
            ])
            .into(),
        TextDocumentView::new("Slot vertices")
            .with_origin(format!("{root}/slot/table"))
            .into(),
    ])
    .with_name("Slot")
    .into()
}
