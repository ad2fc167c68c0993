//! Colours shared by the window and the Rerun recordings, so that a curve has the same
//! colour everywhere. Plain sRGB triples; no UI crate here.

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// Flow gain curve.
pub const FLOW: Rgb = [66, 135, 245];
/// Chamber 1 pressure.
pub const P1: Rgb = [230, 85, 60];
/// Chamber 2 pressure.
pub const P2: Rgb = [60, 170, 110];
/// Pressure difference ΔP.
pub const DP: Rgb = [160, 110, 220];
/// Internal leakage.
pub const LEAKAGE: Rgb = [230, 160, 40];
/// Speed gain of the design.
pub const SPEED: Rgb = [66, 135, 245];
/// The reference (existing servo) speed gain.
pub const REFERENCE: Rgb = [200, 200, 200];
/// The ±10 mm/s mixability band around the reference.
pub const BAND: Rgb = [120, 200, 120];
/// Openings that fail a requirement.
pub const FAIL: Rgb = [235, 60, 60];
/// Requirement met.
pub const PASS: Rgb = [70, 190, 90];
/// Extension branch of the load/speed diagram.
pub const EXTENSION: Rgb = [66, 135, 245];
/// Retraction branch of the load/speed diagram.
pub const RETRACTION: Rgb = [230, 120, 60];
/// The valve's flowmeter test (E16) and the speeds it predicts, as overlays.
pub const FLOW_TEST: Rgb = [20, 170, 160];
/// The servo bench's measured rod speeds, as an overlay.
pub const SERVO_BENCH: Rgb = [200, 60, 160];
/// The compared design (A) drawn over the curves of the design under review.
pub const COMPARED: Rgb = [90, 210, 220];
/// Spec domains and limit lines.
pub const SPEC: Rgb = [150, 150, 150];
/// Pinned designs, cycled.
pub const PINS: [Rgb; 6] = [
    [240, 200, 80],
    [90, 210, 220],
    [230, 120, 200],
    [150, 220, 90],
    [250, 150, 120],
    [170, 160, 250],
];

/// A colour along a blue→red ramp for member `k` of `n` (sweep families).
#[must_use]
pub fn ramp(k: usize, n: usize) -> Rgb {
    let t = if n > 1 {
        k as f64 / (n - 1) as f64
    } else {
        0.5
    };
    let lerp = |a: f64, b: f64| {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let v = (a + (b - a) * t).round().clamp(0.0, 255.0) as u8;
        v
    };
    [lerp(60.0, 235.0), lerp(120.0, 80.0), lerp(235.0, 60.0)]
}
