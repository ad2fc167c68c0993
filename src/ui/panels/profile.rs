//! The profile slot's editor (SPEC §14): the slot drawn to scale with a handle on every
//! vertex — drag it to change its width and, for inner vertices, its position — a
//! numeric vertex table beside it, and add / remove vertex buttons. Each edit changes
//! the design in place, so the curves follow live and undo covers vertex edits (a drag
//! is one step).

use egui::{Align2, FontId, Grid, Id, Painter, Pos2, Sense, Shape, Stroke, Ui, pos2, vec2};

use crate::design::{Design, DesignKey, SlotField, SlotTable, ranges};
use crate::model::Edge;
use crate::model::slot::MAX_PROFILE_VERTICES;
use crate::palette;
use crate::ui::widgets::{ERROR, Fields, color, error_line};

/// Smallest gap kept between two vertices' `s` while dragging or typing (mm).
const MIN_GAP_MM: f64 = 0.005;

/// The editor; edits `design.slot.profile_mm` (which must be `Some`).
pub fn profile_ui(
    ui: &mut Ui,
    design: &mut Design,
    fields: &Fields<'_>,
    cursor: crate::ui::drawings::Cursor<'_>,
) {
    let Some(mut vertices) = design.slot.profile_mm.clone() else {
        return;
    };
    let mut changed = drawing_ui(ui, &mut vertices, cursor);
    error_line(ui, "slot.profile_mm", fields);
    changed |= table_ui(ui, &mut vertices, fields);
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                vertices.len() < MAX_PROFILE_VERTICES,
                egui::Button::new("Add vertex"),
            )
            .on_hover_text("Splits the longest segment at its middle")
            .clicked()
        {
            add_vertex(&mut vertices);
            changed = true;
        }
        ui.weak(format!(
            "{} vertices (2…{MAX_PROFILE_VERTICES}); drag a handle: width, and s for inner ones",
            vertices.len()
        ));
    });
    if changed {
        design.slot.set_profile(vertices);
    }
}

/// Splits the longest segment at its middle (linear there: the slot is unchanged).
fn add_vertex(vertices: &mut Vec<[f64; 2]>) {
    let Some(k) = (0..vertices.len().saturating_sub(1)).max_by(|&i, &j| {
        let l = |k: usize| vertices[k + 1][0] - vertices[k][0];
        l(i).total_cmp(&l(j))
    }) else {
        return;
    };
    let (a, b) = (vertices[k], vertices[k + 1]);
    vertices.insert(k + 1, [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]);
}

/// The numeric table: s and w of every vertex (mm), remove buttons for inner ones.
fn table_ui(ui: &mut Ui, vertices: &mut Vec<[f64; 2]>, fields: &Fields<'_>) -> bool {
    let mut changed = false;
    let mut remove = None;
    let n = vertices.len();
    Grid::new("profile-vertices")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            ui.strong("vertex");
            ui.strong("s [mm]");
            ui.strong("w [mm]");
            ui.strong("");
            ui.end_row();
            for k in 0..n {
                ui.label(format!("{k}"));
                let (lo, hi) = s_bounds(vertices, k);
                let mut s = vertices[k][0];
                let inner = k > 0;
                let r = ui.add_enabled(
                    inner,
                    egui::DragValue::new(&mut s)
                        .range(lo..=hi)
                        .speed(0.001)
                        .max_decimals(4)
                        .suffix(" mm"),
                );
                let r = r.on_hover_text(if inner {
                    "Position along the stroke (the last one is the slot length h)"
                } else {
                    "The first vertex is at the metering edge, s = 0"
                });
                if r.changed() {
                    vertices[k][0] = s;
                    changed = true;
                }
                let mut w = vertices[k][1];
                if ui
                    .add(
                        egui::DragValue::new(&mut w)
                            .range(0.0..=ranges::LARGE_BASE_MM.max)
                            .speed(0.005)
                            .max_decimals(4)
                            .suffix(" mm"),
                    )
                    .on_hover_text("Slot width at this vertex")
                    .changed()
                {
                    vertices[k][1] = w;
                    changed = true;
                }
                if k > 0 && k + 1 < n && n > 2 {
                    if ui
                        .small_button(format!("remove {k}"))
                        .on_hover_text("Remove this vertex")
                        .clicked()
                    {
                        remove = Some(k);
                    }
                } else {
                    ui.label("");
                }
                ui.end_row();
                if let Some(e) = fields.errors.and_then(|e| {
                    e.for_key(DesignKey::slot(SlotTable::Slot, SlotField::ProfileMm).at(k))
                }) {
                    ui.label("");
                    ui.colored_label(ERROR, format!("invalid: {e}"));
                    ui.end_row();
                }
            }
        });
    if let Some(k) = remove {
        vertices.remove(k);
        changed = true;
    }
    changed
}

/// Where vertex `k`'s `s` may go (mm): 0 for the first, between its neighbours for an
/// inner one, beyond the previous one (within the slot-length range) for the last.
fn s_bounds(vertices: &[[f64; 2]], k: usize) -> (f64, f64) {
    let n = vertices.len();
    if k == 0 {
        return (0.0, 0.0);
    }
    let lo = vertices[k - 1][0] + MIN_GAP_MM;
    let hi = if k + 1 < n {
        vertices[k + 1][0] - MIN_GAP_MM
    } else {
        ranges::LENGTH_MM.max
    };
    (lo, hi.max(lo))
}

/// The slot to scale with a draggable handle per vertex and the part open through edge b
/// at the cursor filled. Returns true when a handle moved.
fn drawing_ui(
    ui: &mut Ui,
    vertices: &mut [[f64; 2]],
    cursor: crate::ui::drawings::Cursor<'_>,
) -> bool {
    let width = ui.available_width().min(320.0);
    let (response, painter) = ui.allocate_painter(vec2(width, 170.0), Sense::hover());
    let rect = response.rect.shrink2(vec2(30.0, 20.0));
    let h = vertices.last().map_or(1.0, |v| v[0]).max(1e-6);
    let widest = vertices.iter().map(|v| v[1]).fold(0.1, f64::max);
    // Stretched along s to the panel's width, so that the inner vertices can be dragged.
    #[allow(clippy::cast_possible_truncation)]
    let (sx, sy) = (
        (f64::from(rect.width()) / h) as f32,
        (f64::from(rect.height()) / widest) as f32,
    );
    let scale = SlotScale {
        x0: rect.left(),
        cy: rect.center().y,
        sx,
        sy,
    };
    let to = |s_mm: f64, w_mm: f64| scale.point(s_mm, w_mm);
    let top: Vec<_> = vertices.iter().map(|v| to(v[0], v[1])).collect();
    let bottom: Vec<_> = vertices.iter().rev().map(|v| to(v[0], -v[1])).collect();
    if let Some(servo) = cursor.servo {
        open_part(&painter, vertices, (servo, cursor.pct), scale, h);
    }
    let outline: Vec<_> = top.iter().chain(bottom.iter()).copied().collect();
    painter.add(Shape::closed_line(
        outline,
        Stroke::new(1.5, ui.visuals().text_color()),
    ));
    // Handles.
    let mut changed = false;
    let n = vertices.len();
    let font = FontId::proportional(11.0);
    for k in 0..n {
        changed |= handle_ui(ui, &painter, vertices, k, scale, &font);
    }
    painter.text(
        pos2(rect.center().x, rect.bottom() + 12.0),
        Align2::CENTER_CENTER,
        format!("h = {h:.3} mm (stroke to the right); s stretched, not to scale"),
        font,
        ui.visuals().weak_text_color(),
    );
    changed
}

/// The profile drawing's scale: the slot's start `x0` and axis `cy` (px), and px per mm
/// along s (`sx`) and across (`sy`).
#[derive(Clone, Copy)]
struct SlotScale {
    x0: f32,
    cy: f32,
    sx: f32,
    sy: f32,
}

impl SlotScale {
    /// Where the slot's side is at `s_mm` for a width `w_mm` (a negative width: the
    /// other side).
    #[allow(clippy::cast_possible_truncation)]
    fn point(self, s_mm: f64, w_mm: f64) -> Pos2 {
        pos2(
            self.x0 + (s_mm as f32) * self.sx,
            self.cy - (w_mm as f32) * self.sy / 2.0,
        )
    }
}

/// The part open through edge b of `servo` at the cursor (`pct`, % of x_max), filled:
/// its metering length s (E4–E5), one strip a segment of `vertices` (slot length
/// `h` mm).
fn open_part(
    painter: &Painter,
    vertices: &[[f64; 2]],
    (servo, pct): (&crate::model::Servo, f64),
    scale: SlotScale,
    h: f64,
) {
    let to = |s_mm: f64, w_mm: f64| scale.point(s_mm, w_mm);
    // Open part through edge b at the cursor: metering length s (E4–E5).
    let x = pct / 100.0 * servo.valve.x_max_m;
    let g = servo.valve.edge_geometry(Edge::B, x);
    let s_open = crate::units::m_to_mm(g.metering_length_m).min(h);
    if g.opening_m > 0.0 && s_open > 0.0 {
        let slot = &servo.valve.slot;
        let w_at = |s_mm: f64| {
            slot.profile
                .map_or(0.0, |p| crate::units::m_to_mm(p.width_m(s_mm * 1e-3)))
        };
        // One strip per segment up to the open length (each convex).
        let mut cuts: Vec<f64> = vertices
            .iter()
            .map(|v| v[0])
            .filter(|s| *s < s_open)
            .collect();
        cuts.push(s_open);
        for w in cuts.windows(2) {
            let (s0, s1) = (w[0], w[1]);
            painter.add(Shape::convex_polygon(
                vec![
                    to(s0, w_at(s0)),
                    to(s1, w_at(s1)),
                    to(s1, -w_at(s1)),
                    to(s0, -w_at(s0)),
                ],
                color(palette::PASS).gamma_multiply(0.5),
                Stroke::NONE,
            ));
        }
    }
}

/// Vertex `k`'s handle: drag it to change its width and, for an inner vertex, its
/// position (kept between its neighbours); drawn larger when hovered or dragged, with
/// its number. True when it moved.
fn handle_ui(
    ui: &mut Ui,
    painter: &Painter,
    vertices: &mut [[f64; 2]],
    k: usize,
    scale: SlotScale,
    font: &FontId,
) -> bool {
    let SlotScale { sx, sy, .. } = scale;
    let to = |s_mm: f64, w_mm: f64| scale.point(s_mm, w_mm);
    let n = vertices.len();
    let mut changed = false;
    let centre = to(vertices[k][0], vertices[k][1]);
    let handle = egui::Rect::from_center_size(centre, vec2(12.0, 12.0));
    let id = Id::unique(("profile-vertex", k));
    let r = ui.interact(handle, id, Sense::drag());
    let label = format!("profile vertex {k}");
    r.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Unknown, true, label.clone()));
    let r = r.on_hover_text(format!(
        "vertex {k}: s = {:.3} mm, w = {:.3} mm — drag to change",
        vertices[k][0], vertices[k][1]
    ));
    if r.dragged() {
        let d = r.drag_delta();
        if d != egui::Vec2::ZERO {
            let w = (vertices[k][1] - 2.0 * f64::from(d.y) / f64::from(sy))
                .clamp(0.0, ranges::LARGE_BASE_MM.max);
            vertices[k][1] = w;
            if k > 0 && k + 1 < n {
                let (lo, hi) = s_bounds(vertices, k);
                vertices[k][0] = (vertices[k][0] + f64::from(d.x) / f64::from(sx)).clamp(lo, hi);
            }
            changed = true;
        }
    }
    let active = r.hovered() || r.dragged();
    painter.circle(
        centre,
        if active { 5.5 } else { 4.0 },
        color(palette::SPEED).gamma_multiply(if active { 1.0 } else { 0.8 }),
        Stroke::new(1.0, ui.visuals().text_color()),
    );
    painter.text(
        centre + vec2(0.0, -9.0),
        Align2::CENTER_BOTTOM,
        format!("{k}"),
        font.clone(),
        ui.visuals().weak_text_color(),
    );
    changed
}

#[cfg(test)]
mod tests {
    use super::add_vertex;

    #[test]
    fn adding_a_vertex_splits_the_longest_segment_without_changing_the_slot() {
        let mut v = vec![[0.0, 0.8], [0.2, 1.0], [0.93, 2.4]];
        add_vertex(&mut v);
        assert_eq!(v.len(), 4);
        assert!((v[2][0] - 0.565).abs() < 1e-12 && (v[2][1] - 1.7).abs() < 1e-12);
    }
}
