//! Tandem bodies and the two-stage valve (SPEC §13): the limits that must hold exactly.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::{BackupSection, presets};
use valve_designer::model::{Servo, Tandem};

fn servo(name: &str) -> Servo {
    presets::load(name).unwrap().to_servo().unwrap()
}

#[test]
fn identical_bodies_in_step_move_like_one_body_and_do_not_fight() {
    for name in ["trapezoid-a0.8", "rectangular-1.38", "measured-edges"] {
        let s = servo(name);
        let t = Tandem {
            body1: s,
            body2: s,
            desync_m: 0.0,
        };
        let single = static_curves(&s, 41).unwrap();
        for (k, &x) in single.opening_m.iter().enumerate() {
            let m = t.motion(x).unwrap();
            let v = single.speed_m_s[k];
            assert!(
                (m.speed_m_s - v).abs() <= 1e-9 + 1e-7 * v.abs(),
                "{name} at {x:e} m: tandem {} vs one body {v}",
                m.speed_m_s
            );
        }
        let fight = t.fight().unwrap().unwrap();
        assert!(fight.fight_n.abs() < 1e-6, "{name}: {fight:?}");
        assert!(t.desync_at_lever_m().unwrap().unwrap() < 1e-12);
    }
}

#[test]
fn shifting_body_2_gives_the_desynchronisation_g_delta() {
    let s = servo("trapezoid-a0.8");
    for delta_um in [-80.0, -15.0, 5.0, 40.0, 100.0] {
        let t = Tandem {
            body1: s,
            body2: s,
            desync_m: delta_um * 1e-6,
        };
        let d = t.desync_at_lever_m().unwrap().unwrap();
        let expected = s.lever_ratio * delta_um.abs() * 1e-6;
        assert!(
            (d - expected).abs() < 1e-12,
            "δ {delta_um} µm: {d} vs {expected}"
        );
    }
}

#[test]
fn the_fight_force_is_odd_in_delta_and_grows_with_it() {
    for name in ["trapezoid-a0.8", "rectangular-1.38"] {
        let s = servo(name);
        let fight = |delta_um: f64| {
            Tandem {
                body1: s,
                body2: s,
                desync_m: delta_um * 1e-6,
            }
            .fight()
            .unwrap()
            .unwrap()
            .fight_n
        };
        let mut previous = 0.0;
        for delta_um in [5.0, 10.0, 25.0, 50.0, 100.0] {
            let (plus, minus) = (fight(delta_um), fight(-delta_um));
            assert!(
                (plus + minus).abs() < 1e-6 * plus.abs().max(1.0),
                "{name}: odd, {plus} vs {minus}"
            );
            assert!(plus.abs() > previous, "{name}: grows at {delta_um} µm");
            previous = plus.abs();
        }
        // Body 2 ahead (δ > 0) pushes the rod out: body 1 pulls back against it.
        assert!(fight(50.0) < 0.0, "{name}: {}", fight(50.0));
    }
}

#[test]
fn a_closed_safety_stage_changes_nothing_and_the_default_one_adds_its_clearance_leakage() {
    let mut design = presets::default_design();
    design.backup = None;
    let single = static_curves(&design.to_servo().unwrap(), 101).unwrap();
    // A back-up stage that never opens and has no clearance: today's curves exactly.
    let mut closed = design.clone();
    closed.backup = Some(BackupSection {
        overlap_um: [1900.0; 4],
        diametral_clearance_um: 0.0,
        ..BackupSection::default()
    });
    let c = static_curves(&closed.to_servo().unwrap(), 101).unwrap();
    assert_eq!(c.load_flow_m3_s, single.load_flow_m3_s);
    assert_eq!(c.p1_pa, single.p1_pa);
    assert_eq!(c.leakage_m3_s, single.leakage_m3_s);
    assert_eq!(c.speed_m_s, single.speed_m_s);
    // The default safety stage (250 µm overlaps, 8 µm clearance) only leaks more.
    let mut with = design.clone();
    with.backup = Some(BackupSection::default());
    let servo = with.to_servo().unwrap();
    let w = static_curves(&servo, 101).unwrap();
    for k in 0..w.len() {
        assert!(w.leakage_m3_s[k] > single.leakage_m3_s[k], "at {k}");
    }
    // At null the extra leakage is the safety stage's own clearance flow: its four covered
    // edges leaking between supply, the chambers and return at the blocked pressures.
    let k0 = w.len() / 2;
    let b = servo
        .two_stage_bridge_at(0.0, 0.0)
        .solve_blocked(None)
        .unwrap();
    let safety = servo.backup.unwrap().valve.bridge_coeffs(0.0, &servo.fluid);
    let primary = servo.valve.bridge_coeffs(0.0, &servo.fluid);
    let rho = servo.fluid.density_kg_m3;
    let supply_edges = |c: &[valve_designer::model::orifice::OrificeCoeffs; 4]| {
        c[1].flow(b.ps_pa - b.p1_pa, rho).flow_m3_s + c[2].flow(b.ps_pa - b.p2_pa, rho).flow_m3_s
    };
    let through_safety = supply_edges(&safety);
    assert!(through_safety > 0.0);
    // The leakage at null is what leaves the supply node through both stages' supply
    // edges (E14: each arm the primary edge in parallel with the safety edge), at the
    // pressures the blocked solve found: exact up to the solve's residual.
    let both = supply_edges(&primary) + through_safety;
    assert!(
        (w.leakage_m3_s[k0] - both).abs() < 1e-9 * both,
        "leakage {:e} vs primary + safety {both:e}",
        w.leakage_m3_s[k0]
    );
}

#[test]
fn the_newton_rod_speed_agrees_with_the_bracketed_solve() {
    // Two different bodies (body 2 with a two-stage valve and the other restriction), out
    // of step: the seven-unknown Newton of E15 against the nested bracketed fallback.
    let s1 = servo("trapezoid-a0.8");
    let mut d2 = presets::load("rectangular-1.38").unwrap();
    d2.backup = Some(BackupSection::default());
    let s2 = d2.to_servo().unwrap();
    for delta_um in [-40.0, 0.0, 25.0] {
        let t = Tandem {
            body1: s1,
            body2: s2,
            desync_m: delta_um * 1e-6,
        };
        let x_max = s1.valve.x_max_m;
        let mut moving = 0;
        for k in 0..=20 {
            let x = x_max * (f64::from(k) / 10.0 - 1.0);
            let fast = t.motion(x).unwrap();
            let slow = t.motion_bracketed(x).unwrap();
            assert_eq!(fast.regime, slow.regime, "δ {delta_um} µm, x {x:e} m");
            let v = slow.speed_m_s;
            assert!(
                (fast.speed_m_s - v).abs() <= 1e-9 + 1e-7 * v.abs(),
                "δ {delta_um} µm, x {x:e} m: Newton {} vs bracketed {v}",
                fast.speed_m_s
            );
            for b in 0..2 {
                for c in 0..2 {
                    let (p, q) = (fast.pressures_pa[b][c], slow.pressures_pa[b][c]);
                    assert!((p - q).abs() <= 1.0 + 1e-6 * q.abs(), "{p} vs {q}");
                }
            }
            moving += usize::from(v.abs() > 1e-4);
        }
        assert!(moving >= 15, "δ {delta_um} µm: only {moving} moving points");
    }
}
