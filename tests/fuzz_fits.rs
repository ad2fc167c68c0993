//! The fits from arbitrary finite inputs (issue 36): the valve fit to measured curves,
//! the speed predicted from a flow test (SPEC E16), the asymptotic pressure-gain fit and
//! the servo fit are called with data built from their public fields — lengths that do
//! not agree, values anywhere in the finite doubles, any options — and must return `Ok`
//! or an error, never panic. The case counts follow `FUZZ_CASES` (default 12 500, the
//! readers' knob): the fits cost a model solve per row, so they run a small share of it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use valve_designer::analysis::Progress;
use valve_designer::analysis::bench::accuracy::BenchAccuracy;
use valve_designer::analysis::bench::fit::{FitParam, fit};
use valve_designer::analysis::bench::flow_test::{FlowTest, speed_from_flow};
use valve_designer::analysis::bench::measured::{MeasuredData, OpeningUnit};
use valve_designer::analysis::bench::servo_data::{
    Bodies, MeasuredResponse, ServoAxis, ServoSpeeds,
};
use valve_designer::analysis::bench::servo_fit::{ServoFitOptions, ServoFitParam, fit_servo};
use valve_designer::design::{Design, presets};
use valve_designer::numerics::lm::LmOptions;

/// `FUZZ_CASES / divisor` cases, at least `min`.
fn cases(divisor: u32, min: u32) -> u32 {
    let all: u32 = std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(12_500);
    (all / divisor).max(min)
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

/// Any finite double, weighted towards the edges (0, ±tiny, ±huge) and plain values.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -10.0..10.0f64,
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
        Just(1e-300),
    ]
}

/// A vector of `finite()` values whose length is `n` (a consistent table) or anything
/// up to 7 (fields that disagree).
fn values(n: usize, scale: f64) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        3 => prop::collection::vec((-1.0..1.0f64).prop_map(move |x| x * scale), n),
        1 => prop::collection::vec(finite(), n),
        1 => prop::collection::vec(finite(), 0..7),
    ]
}

/// Strictly increasing values of length `n` from `start` with steps in `step`.
fn increasing(n: usize, start: f64, step: std::ops::Range<f64>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(step, n).prop_map(move |d| {
        d.iter()
            .scan(start, |t, dt| {
                let v = *t;
                *t += dt;
                Some(v)
            })
            .collect()
    })
}

/// `n` elements (fields that agree), or up to 7 (fields that do not).
fn agreeing<S: Strategy + Clone>(n: usize, element: S) -> impl Strategy<Value = Vec<S::Value>> {
    prop_oneof![
        3 => prop::collection::vec(element.clone(), n),
        1 => prop::collection::vec(element, 0..7),
    ]
}

fn lm_options() -> impl Strategy<Value = LmOptions> {
    (0usize..3, finite(), finite(), finite()).prop_map(|(max_iterations, c, s, fd)| LmOptions {
        max_iterations,
        cost_tolerance: c,
        step_tolerance: s,
        fd_step: fd,
    })
}

fn designs() -> impl Strategy<Value = Design> {
    prop_oneof![
        Just(presets::default_design()),
        Just(presets::load("tandem-as-built").unwrap()),
    ]
}

fn measured_data() -> impl Strategy<Value = MeasuredData> {
    (2usize..7).prop_flat_map(|n| {
        (
            prop_oneof![increasing(n, -100.0, 1.0..60.0), values(n, 100.0)],
            prop::option::of(prop_oneof![Just(OpeningUnit::Mm), Just(OpeningUnit::Pct)]),
            prop::option::of(values(n, 5e-5)),
            prop::option::of(values(n, 4e6)),
            prop::option::of(values(n, 4e6)),
            prop::option::of(values(n, 1e-6)),
            prop::option::of(values(n, 0.1)),
        )
            .prop_map(|(opening, opening_unit, flow, p1, p2, leakage, speed)| {
                MeasuredData {
                    name: "fuzz".into(),
                    opening,
                    opening_unit,
                    flow_m3_s: flow,
                    p1_pa: p1,
                    p2_pa: p2,
                    leakage_m3_s: leakage,
                    speed_m_s: speed,
                }
            })
    })
}

fn accuracy() -> impl Strategy<Value = BenchAccuracy> {
    prop_oneof![
        Just(BenchAccuracy::default()),
        (finite(), finite(), finite(), finite()).prop_map(|(p, f, d, m)| BenchAccuracy {
            pressure_pct_fs: p,
            flow_pct_fs: f,
            displacement_um: d,
            metrology_um: m,
        }),
    ]
}

/// The valve fit (`fit`, SPEC §16) from arbitrary measured data, parameters, options
/// and bench accuracy.
#[test]
fn the_valve_fit_never_panics() {
    let design = presets::default_design();
    // Every parameter, and edges past d (built from the public enum: refused, not a panic).
    let param = prop_oneof![
        prop::sample::select(FitParam::ALL.to_vec()),
        (0usize..12).prop_map(FitParam::Overlap),
        (0usize..12).prop_map(FitParam::Radius),
    ];
    let params = prop::collection::vec(param, 0..=2);
    runner(cases(100, 40))
        .run(
            &(measured_data(), params, lm_options(), accuracy()),
            |(m, params, lm, acc)| {
                let progress = Progress::default();
                if let Ok(r) = fit(&design, &m, &params, &lm, &acc, &progress) {
                    prop_assert!(r.design.validate().is_ok(), "{m:?}");
                }
                Ok(())
            },
        )
        .unwrap();
}

/// SPEC E16 (`speed_from_flow`) from an arbitrary flow test and tolerance.
#[test]
fn the_speed_from_a_flow_test_never_panics() {
    let servo = presets::default_design().to_servo().unwrap();
    let reference = valve_designer::io::reference::default_reference();
    let test = (2usize..7).prop_flat_map(|n| {
        (
            agreeing(n, any::<usize>()),
            prop_oneof![increasing(n, -0.9, 0.05..0.5), values(n, 1.0)],
            prop_oneof![Just(OpeningUnit::Mm), Just(OpeningUnit::Pct)],
            values(n, 5e-5),
            prop::option::of(values(n, 4e6)),
            prop::option::of(values(n, 4e6)),
        )
            .prop_map(|(line, opening, opening_unit, flow, pc, pv)| FlowTest {
                name: "fuzz".into(),
                line,
                opening,
                opening_unit,
                flow_m3_s: flow,
                port_pa: pc,
                valve_supply_pa: pv,
            })
    });
    runner(cases(50, 60))
        .run(&(test, finite()), |(t, tol)| {
            let _ = speed_from_flow(&servo, &t, &reference, tol);
            Ok(())
        })
        .unwrap();
}

/// The asymptotes (SPEC §10) from arbitrary openings and pressures.
#[test]
fn the_asymptotic_fit_never_panics() {
    let curve = (0usize..12).prop_flat_map(|n| {
        (
            prop_oneof![increasing(n, -1e-3, 1e-5..3e-4), values(n, 1e-3)],
            values(n, 4e6),
            values(n, 4e6),
            prop_oneof![Just((35e5, 0.0)), (finite(), finite())],
        )
    });
    runner(cases(25, 100))
        .run(&curve, |(x, p1, p2, (ps, pr))| {
            let _ =
                valve_designer::analysis::bench::asymptotic::fit_asymptotes(&x, &p1, &p2, ps, pr);
            Ok(())
        })
        .unwrap();
}

fn bodies() -> impl Strategy<Value = Bodies> + Clone {
    prop_oneof![Just(Bodies::Both), Just(Bodies::Body1), Just(Bodies::Body2)]
}

fn servo_speeds() -> impl Strategy<Value = ServoSpeeds> {
    (2usize..6).prop_flat_map(|n| {
        (
            agreeing(n, 1usize..100),
            prop_oneof![Just(ServoAxis::OpeningPct), Just(ServoAxis::LeverMm)],
            values(n, 100.0),
            values(n, 0.1),
            prop::option::of(values(n, 2000.0)),
            prop::option::of(agreeing(n, bodies())),
        )
            .prop_map(|(line, axis, input, speed, load, bodies)| ServoSpeeds {
                name: "fuzz".into(),
                line,
                axis,
                input,
                speed_m_s: speed,
                load_n: load,
                bodies,
            })
    })
}

/// A short response (a few ms, so that each model run is cheap), or arbitrary times.
fn responses() -> impl Strategy<Value = MeasuredResponse> {
    (0usize..6).prop_flat_map(|n| {
        (
            agreeing(n, 1usize..100),
            prop_oneof![3 => increasing(n, 0.0, 2e-4..2e-3), 1 => values(n, 1.0)],
            values(n, 2e-3),
            values(n, 2e-3),
        )
            .prop_map(|(line, t_s, lever_m, rod_m)| MeasuredResponse {
                name: "fuzz".into(),
                line,
                t_s,
                lever_m,
                rod_m,
            })
    })
}

fn servo_options(with_mass: bool) -> impl Strategy<Value = ServoFitOptions> {
    let all: Vec<ServoFitParam> = ServoFitParam::ALL
        .into_iter()
        .filter(|p| with_mass || *p != ServoFitParam::Mass)
        .collect();
    (
        prop::sample::subsequence(all, 0..=2),
        prop::option::of(prop_oneof![
            prop::collection::vec(0.0..60.0f64, 4),
            prop::collection::vec(finite(), 0..9),
        ]),
        lm_options(),
    )
        .prop_map(|(params, metrology_um, lm)| ServoFitOptions {
            params,
            metrology_um,
            lm,
        })
}

/// The servo fit (SPEC §17) from arbitrary speeds: the rows' fields need not agree.
#[test]
fn the_servo_fit_on_speeds_never_panics() {
    runner(cases(100, 40))
        .run(
            &(designs(), servo_speeds(), servo_options(false)),
            |(d, s, o)| {
                let _ = fit_servo(&d, Some(&s), None, &o, &Progress::default());
                Ok(())
            },
        )
        .unwrap();
}

/// The servo fit from an arbitrary time response (with speeds or without); each case
/// runs the dynamic loop, so there are few.
#[test]
fn the_servo_fit_on_a_time_response_never_panics() {
    runner(cases(500, 16))
        .run(
            &(
                prop::option::of(servo_speeds()),
                responses(),
                servo_options(true),
            ),
            |(s, r, o)| {
                let d = presets::default_design();
                let _ = fit_servo(&d, s.as_ref(), Some(&r), &o, &Progress::default());
                Ok(())
            },
        )
        .unwrap();
}
