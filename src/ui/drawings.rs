//! Live drawings next to the sliders: the slot shape to scale with its open part at the
//! cursor opening, and a spool/sleeve schematic of edges a–d.

use egui::{
    Align2, Color32, FontId, Painter, Rect, RichText, Sense, Shape, Stroke, Ui, pos2, vec2,
};

use super::widgets::{ERROR, color};
use crate::design::Design;
use crate::model::Edge;
use crate::palette;

/// Where the drawings show the valve: the cursor opening and the model of the last valid
/// design (computed by the recompute worker; a drawing never builds one).
#[derive(Clone, Copy, Debug)]
pub struct Cursor<'a> {
    /// Opening (% of x_max).
    pub pct: f64,
    /// The last valid design's model; `None` before the first result.
    pub servo: Option<&'a crate::model::Servo>,
}

/// The slot drawn to scale along the stroke (metering edge on the left), with the part
/// open through edge b at the cursor opening filled.
pub fn slot_ui(ui: &mut Ui, design: &Design, cursor: Cursor<'_>) {
    let a = design.slot.small_base_mm;
    let b = design.large_base_mm();
    let h = design.slot.length_mm;
    if !(a.is_finite() && b.is_finite() && h > 0.0 && a > 0.0 && b >= 0.0) {
        ui.colored_label(ERROR, "no slot geometry to draw");
        return;
    }
    let width = ui.available_width().min(320.0);
    let (response, painter) = ui.allocate_painter(vec2(width, 150.0), Sense::hover());
    let rect = response.rect.shrink2(vec2(40.0, 18.0));
    let widest = a.max(b);
    #[allow(clippy::cast_possible_truncation)]
    let scale = (f64::from(rect.width()) / h).min(f64::from(rect.height()) / widest) as f32;
    let x0 = rect.left();
    let cy = rect.center().y;
    let to = |s_mm: f64, w_mm: f64| {
        #[allow(clippy::cast_possible_truncation)]
        pos2(x0 + (s_mm as f32) * scale, cy - (w_mm as f32) * scale / 2.0)
    };
    let outline = vec![to(0.0, a), to(h, b), to(h, -b), to(0.0, -a)];
    // Open part through edge b at the cursor: metering length s (E4–E5), width w(s).
    if let Some(servo) = cursor.servo {
        let x = cursor.pct / 100.0 * servo.valve.x_max_m;
        let g = servo.valve.edge_geometry(Edge::B, x);
        let s_mm = crate::units::m_to_mm(g.metering_length_m).min(h);
        if g.opening_m > 0.0 && s_mm > 0.0 {
            let w_s = crate::units::m_to_mm(servo.valve.slot.width_m(g.metering_length_m));
            let open = vec![to(0.0, a), to(s_mm, w_s), to(s_mm, -w_s), to(0.0, -a)];
            painter.add(Shape::convex_polygon(
                open,
                color(palette::PASS).gamma_multiply(0.5),
                Stroke::NONE,
            ));
        }
    }
    painter.add(Shape::closed_line(
        outline,
        Stroke::new(1.5, ui.visuals().text_color()),
    ));
    let text = ui.visuals().text_color();
    let font = FontId::proportional(11.0);
    painter.text(
        to(0.0, a) + vec2(-4.0, 0.0),
        Align2::RIGHT_CENTER,
        format!("a {a:.2}"),
        font.clone(),
        text,
    );
    painter.text(
        to(h, b) + vec2(4.0, 0.0),
        Align2::LEFT_CENTER,
        format!("b {b:.2}"),
        font.clone(),
        text,
    );
    painter.text(
        pos2(rect.center().x, rect.bottom() + 10.0),
        Align2::CENTER_CENTER,
        format!("h = {h:.2} mm (stroke to the right), widths in mm, to scale"),
        font,
        ui.visuals().weak_text_color(),
    );
}

/// Spool/sleeve schematic: two lands over the chamber ports C1 and C2, drawn at the cursor
/// opening (overlaps and opening exaggerated alike). Edge a = left of land 1 (C1 → R),
/// b = right of land 1 (P → C1), c = left of land 2 (P → C2), d = right of land 2
/// (C2 → R); X > 0 moves the spool left. Open edges are green, covered ones red.
pub fn spool_ui(ui: &mut Ui, design: &Design, cursor_pct: f64) {
    let x_max_um = design.stroke.x_max_mm * 1000.0;
    let x_um = cursor_pct / 100.0 * x_max_um;
    stage_ui(
        ui,
        x_um,
        design.edges.overlap_um,
        design.edges.radius_um,
        &format!("cursor X = {x_um:.1} µm ({cursor_pct:.1} %); openings in µm, not to scale"),
    );
}

/// The two-stage valve (SPEC §13, E14) at main-spool position `X_main` and back-up spool
/// position `Y` (µm): the primary stage (main spool in the back-up spool, opening
/// `X_main − Y`) above the safety stage (back-up spool in the sleeve, opening `Y`).
pub fn two_stage_ui(
    ui: &mut Ui,
    primary: ([f64; 4], [f64; 4]),
    safety: ([f64; 4], [f64; 4]),
    x_main_um: f64,
    y_um: f64,
) {
    ui.label(RichText::new("primary stage: main spool in the back-up spool").small());
    stage_ui(
        ui,
        x_main_um - y_um,
        primary.0,
        primary.1,
        &format!(
            "X_main − Y = {:.1} µm (X_main {x_main_um:.1}, Y {y_um:.1})",
            x_main_um - y_um
        ),
    );
    ui.label(RichText::new("safety stage: back-up spool in the sleeve").small());
    stage_ui(
        ui,
        y_um,
        safety.0,
        safety.1,
        &format!("Y = {y_um:.1} µm; openings in µm, not to scale"),
    );
}

/// One spool in its bore at relative position `x_um` with overlaps `u` and radii `rad`
/// (µm): lands, ports, each edge's metering opening `ε_i·X − u_i` (E4).
fn stage_ui(ui: &mut Ui, x_um: f64, u: [f64; 4], rad: [f64; 4], footer: &str) {
    let width = ui.available_width().min(320.0);
    let (response, painter) = ui.allocate_painter(vec2(width, 130.0), Sense::hover());
    let r = response.rect;
    let biggest = u
        .iter()
        .map(|v| v.abs())
        .fold(x_um.abs(), f64::max)
        .max(5.0);
    // Pixels per µm: the largest of overlaps and opening spans ~40 px.
    #[allow(clippy::cast_possible_truncation)]
    let k = (40.0 / biggest) as f32;
    let frame = StageFrame {
        r,
        sleeve_top: r.top() + 34.0,
        sleeve_bottom: r.top() + 80.0,
        port_w: 50.0,
        c1: r.left() + width * 0.28,
        c2: r.left() + width * 0.72,
        text: ui.visuals().text_color(),
        weak: ui.visuals().weak_text_color(),
        font: FontId::proportional(11.0),
    };
    sleeve_shapes(&painter, &frame);
    let StageFrame {
        sleeve_top,
        sleeve_bottom,
        port_w,
        c1,
        c2,
        weak,
        ..
    } = frame;
    // Lands, shifted by −X.
    #[allow(clippy::cast_possible_truncation)]
    let shift = -(x_um as f32) * k;
    let land = |centre: f32, left_u: f64, right_u: f64| {
        #[allow(clippy::cast_possible_truncation)]
        Rect::from_min_max(
            pos2(
                centre - port_w / 2.0 - (left_u as f32) * k + shift,
                sleeve_top + 3.0,
            ),
            pos2(
                centre + port_w / 2.0 + (right_u as f32) * k + shift,
                sleeve_bottom - 3.0,
            ),
        )
    };
    let lands = [land(c1, u[0], u[1]), land(c2, u[2], u[3])];
    for l in &lands {
        painter.rect_filled(*l, 2.0, weak.gamma_multiply(0.6));
    }
    edge_markers(&painter, &frame, lands, (x_um, u, rad));
    painter.text(
        pos2(r.center().x, r.bottom() - 6.0),
        Align2::CENTER_CENTER,
        footer,
        frame.font,
        weak,
    );
}

/// Where one stage is drawn (px): its frame `r`, the sleeve's top and bottom, the two
/// ports' centres `c1`, `c2` and width, and the colours and font of its text.
struct StageFrame {
    r: Rect,
    sleeve_top: f32,
    sleeve_bottom: f32,
    port_w: f32,
    c1: f32,
    c2: f32,
    text: Color32,
    weak: Color32,
    font: FontId,
}

/// The sleeve bore, its ports C1 and C2, and the port names R, P, R above it.
fn sleeve_shapes(painter: &Painter, frame: &StageFrame) {
    let &StageFrame {
        r,
        sleeve_top,
        sleeve_bottom,
        port_w,
        c1,
        c2,
        text,
        weak,
        ref font,
    } = frame;
    // Sleeve bore and ports.
    let bore = Rect::from_min_max(
        pos2(r.left() + 4.0, sleeve_top),
        pos2(r.right() - 4.0, sleeve_bottom),
    );
    painter.rect_stroke(bore, 2.0, Stroke::new(1.0, weak), egui::StrokeKind::Inside);
    for (x, name) in [(c1, "C1"), (c2, "C2")] {
        painter.rect_filled(
            Rect::from_min_max(
                pos2(x - port_w / 2.0, r.top() + 14.0),
                pos2(x + port_w / 2.0, sleeve_top),
            ),
            0.0,
            weak.gamma_multiply(0.3),
        );
        painter.text(
            pos2(x, r.top() + 6.0),
            Align2::CENTER_CENTER,
            name,
            font.clone(),
            text,
        );
    }
    painter.text(
        pos2(r.left() + 14.0, r.top() + 6.0),
        Align2::LEFT_CENTER,
        "R",
        font.clone(),
        text,
    );
    painter.text(
        pos2(f32::midpoint(c1, c2), r.top() + 6.0),
        Align2::CENTER_CENTER,
        "P",
        font.clone(),
        text,
    );
    painter.text(
        pos2(r.right() - 14.0, r.top() + 6.0),
        Align2::RIGHT_CENTER,
        "R",
        font.clone(),
        text,
    );
}

/// Each edge's marker on the `lands` (px): green open, red covered, with its metering
/// opening `x_i = ε_i·X − u_i` (E4) of the spool at `x_um` with overlaps `u`, and a
/// ring where the edge has a radius (`rad`, µm).
fn edge_markers(
    painter: &Painter,
    frame: &StageFrame,
    lands: [Rect; 2],
    (x_um, u, rad): (f64, [f64; 4], [f64; 4]),
) {
    let &StageFrame {
        sleeve_top,
        sleeve_bottom,
        port_w,
        c1,
        c2,
        weak,
        ref font,
        ..
    } = frame;
    // Edge markers with their metering opening x_i = ε_i·X − u_i (E4).
    let edges = [
        (Edge::A, lands[0].left(), c1 - port_w / 2.0),
        (Edge::B, lands[0].right(), c1 + port_w / 2.0),
        (Edge::C, lands[1].left(), c2 - port_w / 2.0),
        (Edge::D, lands[1].right(), c2 + port_w / 2.0),
    ];
    for (edge, land_x, port_x) in edges {
        let i = edge as usize;
        let opening = edge.sign() * x_um - u[i];
        let open = opening > 0.0;
        let c = if open {
            color(palette::PASS)
        } else {
            color(palette::FAIL)
        };
        let y = sleeve_top + 1.5;
        painter.line_segment([pos2(land_x, y), pos2(port_x, y)], Stroke::new(4.0, c));
        painter.line_segment(
            [pos2(land_x, sleeve_top), pos2(land_x, sleeve_bottom)],
            Stroke::new(1.5, c),
        );
        let label_x = f32::midpoint(land_x, port_x);
        let row = if matches!(edge, Edge::A | Edge::C) {
            0.0
        } else {
            12.0
        };
        painter.text(
            pos2(label_x, sleeve_bottom + 10.0 + row),
            Align2::CENTER_CENTER,
            format!(
                "{} {}{:.0}",
                edge.letter(),
                if open { "open " } else { "cov. " },
                opening.abs()
            ),
            font.clone(),
            c,
        );
        if rad[i] > 0.0 {
            painter.circle_stroke(pos2(land_x, sleeve_top + 6.0), 3.0, Stroke::new(1.0, weak));
        }
    }
}
