//! The imported measurements drawn over the curve figures (SPEC §19, overlays): the test
//! bench's curves (E15), the valve's flowmeter test and the speeds it predicts (E16),
//! and the servo bench's rod speeds (SPEC §17). Each is drawn as open markers in its
//! own colour with its own legend entry, on the figures where its quantity is plotted.

use super::model::{Figure, Series};
use crate::analysis::bench::flow_test::{FlowTest, SpeedFromFlow};
use crate::analysis::bench::measured::{MeasuredData, Quantity};
use crate::analysis::bench::servo_data::{Bodies, ServoSpeeds};
use crate::palette::{self, Rgb};
use crate::units::{M3_S_PER_L_MIN, PA_PER_BAR, m_s_to_mm_s};

/// The imported measurements to overlay (each `None` when not loaded or not shown).
#[derive(Clone, Copy, Debug, Default)]
pub struct Measurements<'a> {
    /// The test bench's measured curves (flow, P1, P2, leakage, speed).
    pub bench: Option<&'a MeasuredData>,
    /// The valve's flowmeter test: its flow on the flow-gain figure.
    pub flow_test: Option<&'a FlowTest>,
    /// The speed gain the flowmeter test predicts, on the speed-gain figure.
    pub flow_test_speed: Option<&'a SpeedFromFlow>,
    /// The servo bench's rod speeds: the no-load rows with both bodies driving, on the
    /// speed-gain figure.
    pub servo_bench: Option<&'a ServoSpeeds>,
}

/// Where a measurement is drawn against the design's geometry.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// The stroke x_max (m): openings in mm become % of it.
    pub x_max_m: f64,
    /// The lever ratio G: a servo bench's lever input (mm) is an opening of lever / G.
    pub lever_ratio: f64,
}

/// Measured points of `q` in display units against the opening in % of `x_max_m`.
#[must_use]
pub fn measured_points(m: &MeasuredData, q: Quantity, x_max_m: f64) -> Option<Vec<[f64; 2]>> {
    let v = m.values(q)?;
    let x = m.opening_m(x_max_m);
    let scale = match q {
        Quantity::Flow | Quantity::Leakage => 1.0 / M3_S_PER_L_MIN,
        Quantity::P1 | Quantity::P2 => 1.0 / PA_PER_BAR,
        Quantity::Speed => m_s_to_mm_s(1.0),
    };
    Some(
        x.iter()
            .zip(v)
            .map(|(x, v)| [100.0 * *x / x_max_m, v * scale])
            .collect(),
    )
}

/// The flowmeter test's flow `Q_c` (L/min) against the opening (% of `x_max_m`).
#[must_use]
pub fn flow_test_points(t: &FlowTest, x_max_m: f64) -> Vec<[f64; 2]> {
    t.opening_m(x_max_m)
        .iter()
        .zip(&t.flow_m3_s)
        .map(|(x, q)| [100.0 * x / x_max_m, q / M3_S_PER_L_MIN])
        .collect()
}

/// The speed gain predicted from the flowmeter test (mm/s) against the opening (%).
#[must_use]
pub fn flow_test_speed_points(s: &SpeedFromFlow) -> Vec<[f64; 2]> {
    s.opening_pct
        .iter()
        .zip(&s.speed_m_s)
        .map(|(x, v)| [*x, m_s_to_mm_s(*v)])
        .collect()
}

/// The servo bench's rows measured as the speed gain is computed — no load, both bodies
/// driving — as rod speed (mm/s) against the spool opening (% of x_max; a lever input
/// is `lever / G`, stopped at ±x_max).
#[must_use]
pub fn servo_bench_points(s: &ServoSpeeds, g: Geometry) -> Vec<[f64; 2]> {
    (0..s.len())
        .filter(|&k| s.load_at(k) == 0.0 && s.bodies_at(k) == Bodies::Both)
        .map(|k| {
            [
                100.0 * s.opening_m(k, g.x_max_m, g.lever_ratio) / g.x_max_m,
                m_s_to_mm_s(s.speed_m_s[k]),
            ]
        })
        .collect()
}

/// The legend entry of the bench's measured `q`.
#[must_use]
pub fn bench_name(m: &MeasuredData, q: Quantity) -> String {
    format!("measured {} ({})", q.label(), m.name)
}

/// The legend entry of the flowmeter test's flow.
#[must_use]
pub fn flow_test_name(t: &FlowTest) -> String {
    format!("flow test: measured Q_c ({})", t.name)
}

/// The legend entry of the speed gain predicted from the flowmeter test.
#[must_use]
pub fn flow_test_speed_name(s: &SpeedFromFlow) -> String {
    format!("flow test: predicted speed ({})", s.name)
}

/// The legend entry of the servo bench's speeds.
#[must_use]
pub fn servo_bench_name(s: &ServoSpeeds) -> String {
    format!("servo bench: rod speed, no load ({})", s.name)
}

/// Adds the bench's measured `q` to `fig`, in `rgb`.
pub(super) fn bench(fig: &mut Figure, m: &Measurements<'_>, q: Quantity, rgb: Rgb, x_max_m: f64) {
    if let Some(m) = m.bench
        && let Some(pts) = measured_points(m, q, x_max_m)
    {
        fig.series
            .push(Series::measured(bench_name(m, q), rgb, pts));
    }
}

/// Adds the flowmeter test's flow to the flow-gain figure.
pub(super) fn flow_test(fig: &mut Figure, m: &Measurements<'_>, x_max_m: f64) {
    if let Some(t) = m.flow_test {
        fig.series.push(Series::measured(
            flow_test_name(t),
            palette::FLOW_TEST,
            flow_test_points(t, x_max_m),
        ));
    }
}

/// Adds the flowmeter test's predicted speeds and the servo bench's speeds to the
/// speed-gain figure.
pub(super) fn speeds(fig: &mut Figure, m: &Measurements<'_>, g: Geometry) {
    if let Some(s) = m.flow_test_speed {
        fig.series.push(Series::measured(
            flow_test_speed_name(s),
            palette::FLOW_TEST,
            flow_test_speed_points(s),
        ));
    }
    if let Some(s) = m.servo_bench {
        let pts = servo_bench_points(s, g);
        if !pts.is_empty() {
            fig.series.push(Series::measured(
                servo_bench_name(s),
                palette::SERVO_BENCH,
                pts,
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::bench::servo_data::ServoAxis;

    #[test]
    fn servo_bench_rows_at_no_load_with_both_bodies_at_lever_over_g() {
        // G = 2, x_max = 1 mm: a lever input of 0.5 mm is an opening of 0.25 mm = 25 %,
        // −3 mm is stopped at −x_max; loaded and one-body rows are not the speed gain.
        let s = ServoSpeeds {
            name: "bench".into(),
            line: vec![2, 3, 4, 5],
            axis: ServoAxis::LeverMm,
            input: vec![-3.0, 0.5, 1.0, 1.0],
            speed_m_s: vec![-0.1, 0.02, 0.03, 0.04],
            load_n: Some(vec![0.0, 0.0, 600.0, 0.0]),
            bodies: Some(vec![
                Bodies::Both,
                Bodies::Both,
                Bodies::Both,
                Bodies::Body1,
            ]),
        };
        let g = Geometry {
            x_max_m: 1e-3,
            lever_ratio: 2.0,
        };
        let pts = servo_bench_points(&s, g);
        assert_eq!(pts.len(), 2);
        for (p, e) in pts.iter().zip([[-100.0, -100.0], [25.0, 20.0]]) {
            assert!(
                (p[0] - e[0]).abs() < 1e-12 && (p[1] - e[1]).abs() < 1e-12,
                "{p:?}"
            );
        }
    }

    #[test]
    fn a_flow_test_in_mm_is_drawn_in_percent_of_the_stroke_and_l_min() {
        use crate::analysis::bench::measured::OpeningUnit;
        let t = FlowTest {
            name: "flow".into(),
            line: vec![2, 3],
            opening: vec![-0.465, 0.93],
            opening_unit: OpeningUnit::Mm,
            flow_m3_s: vec![-1.0 / 60_000.0, 2.5 / 60_000.0],
            port_pa: None,
            valve_supply_pa: None,
        };
        let pts = flow_test_points(&t, 0.93e-3);
        for (p, e) in pts.iter().zip([[-50.0, -1.0], [100.0, 2.5]]) {
            assert!(
                (p[0] - e[0]).abs() < 1e-9 && (p[1] - e[1]).abs() < 1e-12,
                "{p:?}"
            );
        }
    }
}
