//! The dead stroke per side, SPEC E21 (§18): the lever travel from centre that moves no
//! load in each direction, as the source study reads its requirement (Table 2: 0.2 mm at
//! the lever, i.e. at most 0.1 mm each way; 20 µm overlaps at G = 3 give 60 µm a side).
//!
//! Extension needs an edge of each flow path open for X > 0 (b: supply → chamber 1, d:
//! chamber 2 → return, SPEC §1), so the lapped travel is the larger of their effective
//! overlaps (E4); retraction likewise with a and c. Each side is clamped at 0 (an
//! underlap leaves no lost motion), and the lever backlash `b_L` adds half its width to
//! each side (the play is centred, SPEC §15). In the tandem a body whose valve is still
//! lapped holds the rod, so each side is the largest over both bodies, body 2's laps
//! shifted by δ (its valve sees `X + δ`, SPEC §13): `u_b − δ`, `u_d − δ` extending and
//! `u_a + δ`, `u_c + δ` retracting.

use crate::model::{Edge, Servo};

/// One body's laps as its valve sees the lever: its effective overlaps and the offset of
/// its spool against body 1's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyLaps {
    /// Effective overlaps `u_a…u_d` (m, E4; negative: underlap).
    pub overlap_m: [f64; 4],
    /// The body's spool offset: its valve sees `X + desync_m` (m; 0 for body 1, δ for
    /// body 2).
    pub desync_m: f64,
}

/// The dead stroke at the lever, each side (E21).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeadStrokeSides {
    /// Extension side `d_ext` (m at the lever).
    pub extension_m: f64,
    /// Retraction side `d_ret` (m at the lever).
    pub retraction_m: f64,
    /// The lever backlash `b_L` counted in both sides (m at the lever; half each side).
    pub backlash_m: f64,
    /// Bodies counted (1, or 2 for the tandem).
    pub bodies: usize,
    /// The lever ratio `G` the sides were taken at.
    pub lever_ratio: f64,
    /// Body 2's spool offset δ in the tandem (m at the spool; 0 for one body): with equal
    /// overlaps it adds `G·|δ|` to the total.
    pub desync_m: f64,
}

impl DeadStrokeSides {
    /// The larger side (m): the item's value against half the limit.
    #[must_use]
    pub fn larger_m(&self) -> f64 {
        self.extension_m.max(self.retraction_m)
    }

    /// Both sides together (m): the total lost motion `L = d_ext + d_ret` at the lever.
    #[must_use]
    pub fn total_m(&self) -> f64 {
        self.extension_m + self.retraction_m
    }

    /// `[extension, retraction]` (m).
    #[must_use]
    pub fn sides_m(&self) -> [f64; 2] {
        [self.extension_m, self.retraction_m]
    }
}

/// Dead stroke per side at the lever, SPEC E21: `d_ext = G·max(0, max_k max(u_b,k − δ_k,
/// u_d,k − δ_k)) + b_L/2`, `d_ret = G·max(0, max_k max(u_a,k + δ_k, u_c,k + δ_k)) + b_L/2`
/// over the bodies `k` (δ_1 = 0).
#[must_use]
pub fn dead_stroke_sides(
    bodies: &[BodyLaps],
    lever_ratio: f64,
    backlash_m: f64,
) -> DeadStrokeSides {
    let lap = |edges: [Edge; 2], towards_extension: bool| {
        bodies
            .iter()
            .flat_map(|b| {
                let shift = if towards_extension {
                    -b.desync_m
                } else {
                    b.desync_m
                };
                edges.map(|e| b.overlap_m[e as usize] + shift)
            })
            .fold(0.0f64, f64::max)
    };
    DeadStrokeSides {
        extension_m: lever_ratio * lap([Edge::B, Edge::D], true) + 0.5 * backlash_m,
        retraction_m: lever_ratio * lap([Edge::A, Edge::C], false) + 0.5 * backlash_m,
        backlash_m,
        bodies: bodies.len(),
        lever_ratio,
        desync_m: bodies
            .iter()
            .map(|b| b.desync_m)
            .fold(0.0, |m: f64, d| if d.abs() > m.abs() { d } else { m }),
    }
}

/// E21 of one body alone, without lever backlash (what the servo's model knows).
#[must_use]
pub fn of_servo(servo: &Servo) -> DeadStrokeSides {
    dead_stroke_sides(
        &[BodyLaps {
            overlap_m: servo.valve.overlap_m,
            desync_m: 0.0,
        }],
        servo.lever_ratio,
        0.0,
    )
}

/// E21 of a design: its lever backlash (`[dynamics] lever_backlash_um`) and, with a
/// `[tandem]` table, both bodies (body 2's own overlaps when it has them, shifted by δ).
#[must_use]
pub fn of_design(design: &crate::design::Design) -> DeadStrokeSides {
    let laps = |d: &crate::design::Design, desync_m: f64| BodyLaps {
        overlap_m: d.edges.overlap_um.map(crate::units::um_to_m),
        desync_m,
    };
    let mut bodies = vec![laps(design, 0.0)];
    if design.tandem.is_some() {
        bodies.push(laps(
            &design.body2(),
            crate::units::um_to_m(design.desync_um()),
        ));
    }
    let backlash_m = design
        .dynamics
        .as_ref()
        .map_or(0.0, |d| crate::units::um_to_m(d.lever_backlash_um));
    dead_stroke_sides(&bodies, design.stroke.lever_ratio, backlash_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(u_um: [f64; 4], desync_um: f64) -> BodyLaps {
        BodyLaps {
            overlap_m: u_um.map(|u| u * 1e-6),
            desync_m: desync_um * 1e-6,
        }
    }

    #[test]
    fn the_study_design_gives_sixty_micrometres_a_side() {
        let s = dead_stroke_sides(&[body([20.0; 4], 0.0)], 3.0, 0.0);
        assert!((s.extension_m - 60e-6).abs() < 1e-15);
        assert!((s.retraction_m - 60e-6).abs() < 1e-15);
        assert!((s.total_m() - 120e-6).abs() < 1e-15);
    }

    #[test]
    fn each_side_takes_its_own_edges_and_clamps_an_underlap() {
        // a, b, c, d = 10, 25, −5, 22 µm: extension max(b, d) = 25, retraction max(a, c)
        // = 10; all lapped edges under → 0.
        let s = dead_stroke_sides(&[body([10.0, 25.0, -5.0, 22.0], 0.0)], 2.0, 0.0);
        assert!((s.extension_m - 50e-6).abs() < 1e-15);
        assert!((s.retraction_m - 20e-6).abs() < 1e-15);
        let under = dead_stroke_sides(&[body([-3.0, -1.0, -4.0, -2.0], 0.0)], 3.0, 0.0);
        assert_eq!(under.sides_m(), [0.0, 0.0]);
    }

    #[test]
    fn backlash_adds_half_to_each_side_and_the_tandem_shifts_body_two() {
        let s = dead_stroke_sides(&[body([20.0; 4], 0.0), body([20.0; 4], 15.0)], 3.0, 40e-6);
        // Body 2 at X + δ: its extension laps 20 − 15 = 5 µm (body 1's 20 dominate),
        // retraction 20 + 15 = 35 µm.
        assert!((s.extension_m - (60e-6 + 20e-6)).abs() < 1e-15);
        assert!((s.retraction_m - (105e-6 + 20e-6)).abs() < 1e-15);
        assert_eq!(s.bodies, 2);
    }
}
