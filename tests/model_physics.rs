//! Physics tests of the static model: analytic limits, the SPEC §5 restriction check,
//! symmetry, continuity at every grid point, monotonicity and the friction dead band.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::default_trait_access)]

use approx::assert_relative_eq;
use valve_designer::analysis::statics::curves::{opening_grid, static_curves};
use valve_designer::design::presets;
use valve_designer::model::{Edge, Fluid, MotionRegime, Restriction, Servo};

fn preset(name: &str) -> Servo {
    presets::load(name).unwrap().to_servo().unwrap()
}

/// Sharp edges, zero clearance, zero lap, rectangular slot, no restriction.
fn ideal_valve(viscosity_m2_s: f64) -> Servo {
    let mut s = preset("rectangular-1.38");
    s.valve.overlap_m = [0.0; 4];
    s.valve.radius_m = [0.0; 4];
    s.valve.diametral_clearance_m = 0.0;
    s.restriction = None;
    s.fluid = Fluid {
        density_kg_m3: 850.0,
        viscosity_m2_s,
    };
    s
}

#[test]
fn turbulent_flow_gain_is_the_ideal_orifice_formula() {
    let servo = ideal_valve(1e-12);
    let curves = static_curves(&servo, 401).unwrap();
    let w = servo.valve.slot.small_base_m;
    let (p, r, rho) = (servo.supply_pa, servo.return_pa, servo.fluid.density_kg_m3);
    for (k, &x) in curves.opening_m.iter().enumerate() {
        let expected = servo.valve.cq * w * x * ((p - r) / rho).sqrt();
        let q = curves.load_flow_m3_s[k];
        if x == 0.0 {
            assert_eq!(q, 0.0);
        } else {
            assert_relative_eq!(q, expected, max_relative = 1e-3);
        }
    }
}

#[test]
fn laminar_flow_gain_is_linear_in_pressure_drop() {
    let mut servo = ideal_valve(10.0);
    let base = static_curves(&servo, 41).unwrap();
    servo.supply_pa *= 2.0;
    let doubled = static_curves(&servo, 41).unwrap();
    for k in 0..base.len() {
        let (q1, q2) = (base.load_flow_m3_s[k], doubled.load_flow_m3_s[k]);
        if q1 != 0.0 {
            assert_relative_eq!(q2 / q1, 2.0, max_relative = 1e-3);
        }
    }
}

#[test]
fn restriction_alone_passes_the_spec_check_flows() {
    // SPEC §5: C_q = 0.7, 35 bar: about 4.0, 4.3, 4.7 L/min for σ = 1.15, 1.20, 1.25 mm.
    let fluid = Fluid::default();
    for (sigma_mm, expected_l_min) in [(1.15, 4.0), (1.20, 4.3), (1.25, 4.7)] {
        let r = Restriction {
            diameter_m: sigma_mm * 1e-3,
            cq: 0.7,
        };
        let q = r
            .coeffs(r.cq, 100.0, &fluid)
            .flow(35e5, fluid.density_kg_m3)
            .flow_m3_s;
        let q_l_min = q * 6e4;
        assert!(
            (q_l_min - expected_l_min).abs() <= 0.03 * expected_l_min,
            "σ = {sigma_mm} mm: {q_l_min} L/min"
        );
    }
}

#[test]
fn symmetric_valve_has_antisymmetric_flow_gain_and_mirrored_pressures() {
    let servo = preset("trapezoid-a0.8");
    let c = static_curves(&servo, 401).unwrap();
    let n = c.len();
    let scale_q = c.load_flow_m3_s.iter().fold(0.0f64, |m, q| m.max(q.abs()));
    for k in 0..n {
        let j = n - 1 - k;
        assert_relative_eq!(c.opening_m[k], -c.opening_m[j], epsilon = 1e-15);
        assert!((c.load_flow_m3_s[k] + c.load_flow_m3_s[j]).abs() <= 1e-7 * scale_q);
        assert!(
            (c.p1_pa[k] - c.p2_pa[j]).abs() <= 1e-6 * servo.supply_pa,
            "k = {k}"
        );
    }
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    assert!(f.hydraulic_null_m.unwrap().abs() < 1e-9);
    assert_relative_eq!(
        f.equilibrium_pressure_pa.unwrap(),
        servo.supply_pa / 2.0,
        max_relative = 1e-3
    );
}

#[test]
fn asymmetric_overlaps_move_the_hydraulic_null() {
    // More overlap on b (supply → chamber 1) delays P1's rise: the null moves to X > 0.
    let mut servo = preset("trapezoid-a0.8");
    servo.valve.overlap_m[Edge::B as usize] = 40e-6;
    let c = static_curves(&servo, 401).unwrap();
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    assert!(
        f.hydraulic_null_m.unwrap() > 1e-6,
        "{:?}",
        f.hydraulic_null_m
    );
}

/// One orifice of a node row: its flow, conductance and the two pressures at its ends.
struct Term {
    flow: f64,
    conductance: f64,
    ends: (f64, f64),
}

/// Checks `Σ sign·flow + extra = 0` for a node: within 1e-9 of the largest orifice flow
/// at the operating point (`q_max`), plus the
/// error that f64 rounding of each orifice's end pressures and flow law makes
/// (64 ε·(g·(|p_hi|+|p_lo|) + |Q|)).
fn check_row(what: &str, at_pct: f64, terms: &[(f64, &Term)], extra: f64, q_max: f64) {
    let residual: f64 = terms.iter().map(|(s, t)| s * t.flow).sum::<f64>() + extra;
    let floor: f64 = terms
        .iter()
        .map(|(_, t)| {
            64.0 * f64::EPSILON * (t.conductance * (t.ends.0.abs() + t.ends.1.abs()) + t.flow.abs())
        })
        .sum::<f64>()
        + 4.0 * f64::EPSILON * extra.abs();
    assert!(
        residual.abs() <= 1e-9 * q_max + floor + 1e-300,
        "{what} at {at_pct:.3} %: residual {residual:e}, largest flow {q_max:e}, floor {floor:e}"
    );
}

fn largest(edges: &[&Term], restriction: Option<&Term>) -> f64 {
    edges
        .iter()
        .chain(restriction.iter())
        .fold(0.0, |m, t| m.max(t.flow.abs()))
}

/// Flow residuals recomputed from the returned pressures with the public orifice law.
fn check_continuity(servo: &Servo) {
    let c = static_curves(servo, 401).unwrap();
    let rho = servo.fluid.density_kg_m3;
    let (p, r) = (servo.supply_pa, servo.return_pa);
    let jack = servo.jack;
    for k in 0..c.len() {
        let pct = c.opening_pct[k];
        let bridge = servo.bridge_at(c.opening_m[k]);
        let term = |e: Edge, hi: f64, lo: f64| {
            let f = bridge.edges[e as usize].flow(hi - lo, rho);
            Term {
                flow: f.flow_m3_s,
                conductance: f.conductance_m3_s_pa,
                ends: (hi, lo),
            }
        };
        let sigma = |ps: f64| {
            bridge.restriction.map(|s| {
                let f = s.flow(p - ps, rho);
                Term {
                    flow: f.flow_m3_s,
                    conductance: f.conductance_m3_s_pa,
                    ends: (p, ps),
                }
            })
        };
        let all_sealed = bridge.edges.iter().all(|e| e.effective_area_m2() == 0.0);
        // Ports blocked.
        let (ps, p1, p2) = (c.blocked_ps_pa[k], c.p1_pa[k], c.p2_pa[k]);
        let (a, b, cc, d) = (
            term(Edge::A, p1, r),
            term(Edge::B, ps, p1),
            term(Edge::C, ps, p2),
            term(Edge::D, p2, r),
        );
        let q_max = largest(&[&a, &b, &cc, &d], sigma(ps).as_ref());
        if !all_sealed {
            check_row(
                "blocked chamber 1",
                pct,
                &[(1.0, &b), (-1.0, &a)],
                0.0,
                q_max,
            );
            check_row(
                "blocked chamber 2",
                pct,
                &[(1.0, &cc), (-1.0, &d)],
                0.0,
                q_max,
            );
            if let Some(s) = sigma(ps) {
                check_row(
                    "blocked supply",
                    pct,
                    &[(1.0, &s), (-1.0, &b), (-1.0, &cc)],
                    0.0,
                    q_max,
                );
            }
        }
        // Ports shorted.
        let (ps, pm) = (c.shorted_ps_pa[k], c.shorted_pm_pa[k]);
        let (a, b, cc, d) = (
            term(Edge::A, pm, r),
            term(Edge::B, ps, pm),
            term(Edge::C, ps, pm),
            term(Edge::D, pm, r),
        );
        let q_max = largest(&[&a, &b, &cc, &d], sigma(ps).as_ref());
        check_row(
            "shorted port",
            pct,
            &[(1.0, &b), (1.0, &cc), (-1.0, &a), (-1.0, &d)],
            0.0,
            q_max,
        );
        if let Some(s) = sigma(ps) {
            check_row(
                "shorted supply",
                pct,
                &[(1.0, &s), (-1.0, &b), (-1.0, &cc)],
                0.0,
                q_max,
            );
        }
        assert_relative_eq!(
            c.load_flow_m3_s[k],
            b.flow - a.flow,
            max_relative = 1e-12,
            epsilon = 1e-30
        );
        // Steady motion, E12 (and E13 for a moving jack).
        let [ps, p1, p2] = c.motion_pressures_pa[k];
        let v = c.speed_m_s[k];
        if v != 0.0 {
            let (a, b, cc, d) = (
                term(Edge::A, p1, r),
                term(Edge::B, ps, p1),
                term(Edge::C, ps, p2),
                term(Edge::D, p2, r),
            );
            let q_max = largest(&[&a, &b, &cc, &d], sigma(ps).as_ref());
            check_row(
                "motion chamber 1",
                pct,
                &[(1.0, &b), (-1.0, &a)],
                -v * jack.s1_m2,
                q_max,
            );
            check_row(
                "motion chamber 2",
                pct,
                &[(1.0, &cc), (-1.0, &d)],
                v * jack.s2_m2,
                q_max,
            );
            if let Some(s) = sigma(ps) {
                check_row(
                    "motion supply",
                    pct,
                    &[(1.0, &s), (-1.0, &b), (-1.0, &cc)],
                    0.0,
                    q_max,
                );
            }
            let force = jack.net_force_n(p1, p2, jack.load_n);
            let target = if v > 0.0 {
                jack.friction_ext_n
            } else {
                -jack.friction_ret_n
            };
            assert!(
                (force - target).abs() <= 1e-6 * (p.abs() * jack.s1_m2),
                "E13 at {k}: {force} vs {target}"
            );
        }
    }
    assert!(c.stats.worst_residual_ratio <= 2.0, "{:?}", c.stats);
}

#[test]
fn continuity_holds_at_every_grid_point_of_every_preset() {
    for name in presets::names() {
        check_continuity(&preset(name));
    }
}

#[test]
fn continuity_holds_without_restriction_and_with_underlap() {
    let mut servo = preset("trapezoid-a0.8");
    servo.restriction = None;
    servo.valve.overlap_m = [-20e-6, -10e-6, -30e-6, -5e-6];
    servo.valve.radius_m = [10e-6, 0.0, 3e-6, 50e-6];
    check_continuity(&servo);
}

#[test]
fn flow_gain_and_p1_are_monotone_in_opening() {
    for name in presets::names() {
        let c = static_curves(&preset(name), 401).unwrap();
        for k in 1..c.len() {
            assert!(
                c.load_flow_m3_s[k] >= c.load_flow_m3_s[k - 1] - 1e-15,
                "{name} flow at {k}"
            );
            assert!(c.p1_pa[k] >= c.p1_pa[k - 1] - 1e-6, "{name} P1 at {k}");
            assert!(c.p2_pa[k] <= c.p2_pa[k - 1] + 1e-6, "{name} P2 at {k}");
        }
    }
}

#[test]
fn speed_is_zero_in_the_friction_dead_band_and_signed_outside() {
    let mut servo = preset("trapezoid-a0.8");
    // Large friction widens the dead band so that it covers several grid points.
    servo.jack.friction_ext_n = 600.0;
    servo.jack.friction_ret_n = 400.0;
    let c = static_curves(&servo, 401).unwrap();
    let jack = servo.jack;
    let mut stalled = 0;
    for k in 0..c.len() {
        let stall_force = jack.net_force_n(c.p1_pa[k], c.p2_pa[k], jack.load_n);
        let v = c.speed_m_s[k];
        if stall_force > jack.friction_ext_n {
            assert!(v > 0.0, "k = {k}: stall force {stall_force} N but v = {v}");
            assert_eq!(c.regime[k], MotionRegime::Extending);
        } else if stall_force < -jack.friction_ret_n {
            assert!(v < 0.0, "k = {k}: stall force {stall_force} N but v = {v}");
        } else {
            assert_eq!(v, 0.0, "k = {k}: inside the dead band");
            assert_eq!(c.regime[k], MotionRegime::Stalled);
            stalled += 1;
        }
    }
    assert!(stalled >= 3, "dead band covers {stalled} points");
    assert!(c.speed_m_s[c.len() - 1] > 0.0 && c.speed_m_s[0] < 0.0);
}

#[test]
fn newton_agrees_with_the_bracketed_fallback() {
    let servo = preset("measured-edges");
    for &x in &opening_grid(servo.valve.x_max_m, 37) {
        let bridge = servo.bridge_at(x);
        let a = bridge.solve_blocked(None).unwrap();
        let b = bridge.solve_blocked_bracketed().unwrap();
        assert!(
            (a.p1_pa - b.p1_pa).abs() < 1e-3,
            "P1 at {x}: {} vs {}",
            a.p1_pa,
            b.p1_pa
        );
        assert!((a.p2_pa - b.p2_pa).abs() < 1e-3);
        let s = bridge.solve_shorted(None).unwrap();
        let t = bridge.solve_shorted_bracketed().unwrap();
        assert_relative_eq!(
            s.load_flow_m3_s(),
            t.load_flow_m3_s(),
            max_relative = 1e-6,
            epsilon = 1e-14
        );
        let m = bridge.solve_motion(&servo.jack, 0.0, &a, None).unwrap();
        let n = bridge.solve_motion_bracketed(&servo.jack, 0.0, &a).unwrap();
        assert_relative_eq!(
            m.speed_m_s,
            n.speed_m_s,
            max_relative = 1e-6,
            epsilon = 1e-12
        );
    }
}

#[test]
fn reversibility_loads_meet_the_spec_for_the_selected_design() {
    let servo = preset("trapezoid-a0.8");
    let c = static_curves(&servo, 101).unwrap();
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    // Back-driving needs the full stall force plus the opposing seal friction.
    let ideal_ext = servo.supply_pa * servo.jack.s1_m2;
    assert_relative_eq!(
        f.reversibility_load_extension_n,
        ideal_ext + servo.jack.friction_ret_n,
        max_relative = 1e-3
    );
    let ideal_ret = servo.supply_pa * servo.jack.s2_m2;
    assert_relative_eq!(
        f.reversibility_load_retraction_n,
        ideal_ret + servo.jack.friction_ext_n,
        max_relative = 1e-3
    );
}

#[test]
fn load_speed_diagram_crosses_zero_at_the_stall_and_reversal_loads() {
    let servo = preset("trapezoid-a0.8");
    let ls = valve_designer::analysis::statics::curves::load_speed(&servo, 161).unwrap();
    let c = static_curves(&servo, 101).unwrap();
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    for (k, &load) in ls.load_n.iter().enumerate() {
        let v = ls.speed_extension_m_s[k];
        if load < f.stall_load_extension_n - 1.0 {
            assert!(v > 0.0);
        } else if load > f.reversibility_load_extension_n + 1.0 {
            assert!(v < 0.0, "load {load} N back-drives");
        } else if load > f.stall_load_extension_n + 1.0
            && load < f.reversibility_load_extension_n - 1.0
        {
            assert_eq!(v, 0.0);
        }
        let v = ls.speed_retraction_m_s[k];
        if load > -f.stall_load_retraction_n + 1.0 {
            assert!(v < 0.0);
        } else if load < -f.reversibility_load_retraction_n - 1.0 {
            assert!(v > 0.0);
        }
    }
    // Speed falls as the opposing load grows.
    for k in 1..ls.load_n.len() {
        assert!(ls.speed_extension_m_s[k] <= ls.speed_extension_m_s[k - 1] + 1e-12);
    }
}

#[test]
fn seized_consumption_and_pct_pilot_of_the_selected_design() {
    let servo = preset("trapezoid-a0.8");
    let c = static_curves(&servo, 101).unwrap();
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    // Restriction 1.15 mm in series with √2·S_max (two paths of two 1.488 mm² sections).
    let s_sigma = std::f64::consts::PI * 1.15e-3f64.powi(2) / 4.0;
    let s_valve = 2f64.sqrt() * 1.488e-6;
    let s_eq = 1.0 / (1.0 / s_sigma.powi(2) + 1.0 / s_valve.powi(2)).sqrt();
    let q = 0.7 * s_eq * (2.0 * 35e5 / 850.0f64).sqrt();
    assert_relative_eq!(f.seized_consumption_m3_s, q, max_relative = 1e-9);
    // %pilot: edge b's area n·A1(X − u) (sharp edge, c = 3 µm) equals πσ²/4 near 80 %.
    let pilot = f.pct_pilot.unwrap();
    let x = pilot / 100.0 * servo.valve.x_max_m;
    let area = servo.valve.edge_geometry(Edge::B, x).area_m2;
    assert_relative_eq!(area, s_sigma, max_relative = 1e-9);
    assert!((75.0..85.0).contains(&pilot), "{pilot}");
}

#[test]
fn dead_stroke_is_dead_band_times_lever_ratio_and_grows_with_overlap() {
    let mut servo = preset("trapezoid-a0.8");
    let c = static_curves(&servo, 401).unwrap();
    let f = valve_designer::analysis::statics::figures::figures(&servo, &c, &Default::default())
        .unwrap();
    assert_relative_eq!(
        f.dead_stroke_lever_m,
        f.flow_dead_band_m * 3.0,
        max_relative = 1e-12
    );
    // The band is wider than the two overlaps it must cross.
    assert!(f.flow_dead_band_m > 40e-6);
    servo.valve.overlap_m = [40e-6; 4];
    let c2 = static_curves(&servo, 401).unwrap();
    let f2 = valve_designer::analysis::statics::figures::figures(&servo, &c2, &Default::default())
        .unwrap();
    assert_relative_eq!(
        f2.flow_dead_band_m - f.flow_dead_band_m,
        40e-6,
        max_relative = 0.05
    );
}

/// Designs on which earlier versions of the solver stopped short of tolerance (found by
/// the property tests): no restriction (Ps must equal P exactly) with an underlapped
/// edge, and a near-zero clearance whose leak flows are 1e-22 m³/s.
#[test]
fn regressions_found_by_the_property_tests() {
    // (temperature °C, overlaps µm, radii µm, clearance µm, C_q, λ_t, width mm, opening)
    type Case = (f64, [f64; 4], [f64; 4], f64, f64, f64, f64, f64);
    let cases: [Case; 2] = [
        (
            90.2,
            [0.0, -8.0, 31.96, 0.0],
            [0.0; 4],
            4.2,
            0.967,
            44.1,
            2.55,
            0.618,
        ),
        (
            -38.2,
            [0.0, 0.0, 90.0, 0.0],
            [0.0, 0.0, 92.3, 0.0],
            0.00176,
            0.5,
            447.0,
            0.1,
            -0.2217,
        ),
    ];
    for (t, overlap, radius, clearance, cq, lambda_t, width, opening) in cases {
        let mut d = presets::default_design();
        d.fluid = valve_designer::design::FluidSection {
            temperature_c: Some(t),
            ..Default::default()
        };
        d.slot.small_base_mm = width;
        d.slot.full_open_area_mm2 = None;
        d.slot.large_base_mm = Some(width);
        d.edges.overlap_um = overlap;
        d.edges.radius_um = radius;
        d.edges.diametral_clearance_um = clearance;
        d.flow.cq = cq;
        d.flow.lambda_t = lambda_t;
        d.restriction.enabled = false;
        let servo = d.to_servo().unwrap();
        let bridge = servo.bridge_at(opening * servo.valve.x_max_m);
        let newton = bridge.solve_blocked(None).unwrap();
        let bracketed = bridge.solve_blocked_bracketed().unwrap();
        assert_eq!(newton.ps_pa, servo.supply_pa);
        assert!(newton.report.residual_ratio <= 1.0, "{:?}", newton.report);
        assert!(
            bracketed.report.residual_ratio <= 1.0,
            "{:?}",
            bracketed.report
        );
    }
}
