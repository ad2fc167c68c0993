//! The force at the input lever against opening (SPEC E22), nominal and with one
//! circuit lost. The study gives no model; the tool's rests on two assumptions that the
//! design file holds and every output labels as such: the jet angle θ
//! (`[flow] jet_angle_deg`) and each main spool's friction (`[stroke] spool_friction_n`).

use crate::analysis::AnalysisError;
use crate::analysis::statics::curves::opening_grid;
use crate::design::Design;
use crate::model::Servo;
use crate::model::flow_force::FlowForceWarm;

/// Openings of the lever-force curve over ±x_max (every 10 % of the stroke: the
/// workflow, the Monte Carlo and the DOE compute it for every design).
pub const POINTS: usize = 21;

/// The lever force against opening, SPEC E22.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InputLoad {
    /// Body 1's spool openings (m), ±x_max.
    pub opening_m: Vec<f64>,
    /// The force to move the lever further open, both bodies working (N, ≥ 0): both
    /// main spools' flow forces and frictions over `G`.
    pub nominal_n: Vec<f64>,
    /// The same with body 1's, then body 2's circuit lost (N): the lost body's spool
    /// sees no pressure (its friction only), the other drives the rod alone.
    pub lost_n: [Vec<f64>; 2],
    /// The assumed jet angle θ (°).
    pub jet_angle_deg: f64,
    /// The assumed friction of each main spool (N).
    pub spool_friction_n: f64,
}

/// The largest value of a curve and its opening.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Worst {
    /// Force (N).
    pub force_n: f64,
    /// Where (m of body 1's spool).
    pub opening_m: f64,
}

fn worst(opening_m: &[f64], force_n: &[f64]) -> Worst {
    opening_m
        .iter()
        .zip(force_n)
        .fold(Worst::default(), |w, (&x, &f)| {
            if f > w.force_n {
                Worst {
                    force_n: f,
                    opening_m: x,
                }
            } else {
                w
            }
        })
}

impl InputLoad {
    /// The nominal curve's largest force.
    #[must_use]
    pub fn worst_nominal(&self) -> Worst {
        worst(&self.opening_m, &self.nominal_n)
    }

    /// The largest force with one circuit lost, and which body is lost (0 or 1).
    #[must_use]
    pub fn worst_lost(&self) -> (Worst, usize) {
        let w = [0, 1].map(|k| worst(&self.opening_m, &self.lost_n[k]));
        if w[1].force_n > w[0].force_n {
            (w[1], 1)
        } else {
            (w[0], 0)
        }
    }
}

/// The lever force of `design` (its tandem: body 2 at `clamp(X + δ, ±x_max)`), SPEC E22.
/// Each body's flow force is taken from its own no-load steady motion (E12–E13) at its
/// opening — exact for two like bodies with δ = 0 (E15 then gives each body the
/// single-body motion), an approximation of E15 otherwise. The spring-box preload counts
/// only when the safety stage moves, never in these modes.
///
/// # Errors
/// [`AnalysisError::Solve`] if a steady-motion solve fails.
pub fn input_load(design: &Design, points: usize) -> Result<InputLoad, AnalysisError> {
    let body1 = design.to_servo_unchecked();
    let body2 = design.body2().to_servo_unchecked();
    let desync_m = crate::units::um_to_m(design.desync_um());
    let theta = design.flow.jet_angle_deg;
    let friction = design.stroke.spool_friction_n;
    let g = design.stroke.lever_ratio;
    let opening_m = opening_grid(body1.valve.x_max_m, points);
    // One warm start per walk: body 1, body 2, each driving alone.
    let mut warm = [FlowForceWarm::default(); 4];
    let mut force = |k: usize, servo: &Servo, x: f64| {
        servo
            .spool_flow_force_warm_n(x, theta, &mut warm[k])
            .map_err(|cause| AnalysisError::Solve {
                opening_m: x,
                cause,
            })
    };
    let alone = [
        Servo::driving_alone(&body2, &body1),
        Servo::driving_alone(&body1, &body2),
    ];
    let mut nominal_n = Vec::with_capacity(opening_m.len());
    let mut lost_n = [
        Vec::with_capacity(opening_m.len()),
        Vec::with_capacity(opening_m.len()),
    ];
    // Two like bodies without desynchronisation: body 2 is body 1 (half the solves).
    let alike = body1 == body2 && desync_m == 0.0;
    for &x in &opening_m {
        let x2 = (x + desync_m).clamp(-body2.valve.x_max_m, body2.valve.x_max_m);
        // The flow forces resist opening (they tend to close the open edges); the
        // spools' friction resists any motion: to open further both add.
        let lever = |flow_n: f64| (flow_n.abs() + 2.0 * friction) / g;
        let f1 = force(0, &body1, x)?;
        let f2 = if alike { f1 } else { force(1, &body2, x2)? };
        nominal_n.push(lever(f1 + f2));
        // Body 1 lost: body 2 drives alone at its opening; and the other way round.
        let lost1 = lever(force(2, &alone[0], x2)?);
        let lost2 = if alike {
            lost1
        } else {
            lever(force(3, &alone[1], x)?)
        };
        lost_n[0].push(lost1);
        lost_n[1].push(lost2);
    }
    Ok(InputLoad {
        opening_m,
        nominal_n,
        lost_n,
        jet_angle_deg: theta,
        spool_friction_n: friction,
    })
}
