//! The degraded modes of SPEC §13 against their exact limits: one circuit lost, and the
//! seized-spool consumption against the closed formula of §10 in its own assumptions.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::redundancy::{RedundancyOptions, redundancy, seized_consumption};
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::analysis::statics::figures::{FigureOptions, figures};
use valve_designer::design::{BackupSection, presets};

/// One body lost: its seals still rub, so the reversibility loads are the single body's
/// plus the lost body's friction (friction resists being back-driven), and the speeds are
/// the single body's with that friction added — nothing else changes.
#[test]
fn one_circuit_lost_adds_only_the_lost_bodys_seal_friction() {
    for preset in ["trapezoid-a0.8", "rectangular-1.38"] {
        let mut design = presets::load(preset).unwrap();
        // Body 2 with seals of its own, so that the two lost modes differ.
        design.jack.friction_ext_n = 60.0;
        design.jack.friction_ret_n = 45.0;
        let r = redundancy(&design, &RedundancyOptions::default()).unwrap();
        let servo = design.to_servo().unwrap();
        let single_curves = static_curves(&servo, 101).unwrap();
        let single = figures(&servo, &single_curves, &FigureOptions::default()).unwrap();
        let j = servo.jack;
        for lost in &r.lost {
            let (ext, ret) = lost.reversibility_load_n;
            assert!(
                (ext - (single.reversibility_load_extension_n + j.friction_ret_n)).abs() < 1e-6,
                "{preset}: {ext} vs {} + {}",
                single.reversibility_load_extension_n,
                j.friction_ret_n
            );
            assert!(
                (ret - (single.reversibility_load_retraction_n + j.friction_ext_n)).abs() < 1e-6,
                "{preset}: {ret}"
            );
        }
        // The speeds: exactly a single body whose seals are both bodies'.
        let mut doubled = design.clone();
        doubled.jack.friction_ext_n *= 2.0;
        doubled.jack.friction_ret_n *= 2.0;
        let d = static_curves(&doubled.to_servo().unwrap(), 101).unwrap();
        for lost in &r.lost {
            for (a, b) in lost.curves.speed_m_s.iter().zip(&d.speed_m_s) {
                assert!((a - b).abs() < 1e-12, "{preset}: {a} vs {b}");
            }
            // Slower than nominal, by a little: the friction's share of the stall force.
            let (v_ext, v_ret) = lost.no_load_speed_m_s;
            let drop_ext = single.no_load_speed_extension_m_s - v_ext;
            let drop_ret = single.no_load_speed_retraction_m_s - v_ret;
            assert!(drop_ext > 0.0 && drop_ext < 5e-3, "{preset}: {drop_ext}");
            assert!(drop_ret > 0.0 && drop_ret < 5e-3, "{preset}: {drop_ret}");
        }
    }
}

/// Cases 3 and 4 with a full-open safety stage approach the closed formula of §10 as the
/// overlaps (and radii, clearances) go to zero: then the two blocked paths are exactly
/// "two full-open sections in series, twice in parallel, after the restriction".
#[test]
fn seized_cases_approach_the_closed_formula_in_its_assumptions() {
    let mut errors = Vec::new();
    for u in [40.0, 10.0, 1.0] {
        let mut design = presets::default_design();
        design.edges.overlap_um = [u; 4];
        design.edges.radius_um = [0.0; 4];
        design.edges.diametral_clearance_um = 0.0;
        design.backup = Some(BackupSection {
            overlap_um: [u; 4],
            radius_um: [0.0; 4],
            diametral_clearance_um: 0.0,
            ..BackupSection::default()
        });
        let servo = design.to_servo().unwrap();
        let x_max = servo.valve.x_max_m;
        let c = seized_consumption(&servo, x_max).unwrap();
        let rel3 = (c.case3_m3_s - c.simplified_m3_s).abs() / c.simplified_m3_s;
        let rel4 = (c.case4_m3_s - c.simplified_m3_s).abs() / c.simplified_m3_s;
        errors.push((u, rel3, rel4));
    }
    // Monotone approach (1.3 % at 40 µm), and within 0.1 % at 1 µm.
    for w in errors.windows(2) {
        assert!(w[1].1 < w[0].1, "{errors:?}");
    }
    let (_, rel3, rel4) = errors[2];
    assert!(rel3 < 1e-3 && rel4 < 1e-3, "{errors:?}");
}
