//! Property tests over the SPEC §12 slider ranges: every solve converges, nothing is NaN,
//! nothing panics, and the answers are physically ordered.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::default_trait_access)]

use proptest::prelude::*;
use valve_designer::analysis::redundancy::{RedundancyOptions, redundancy};
use valve_designer::analysis::{self, AnalysisOptions};
use valve_designer::design::{
    BackupSection, Body2Section, Design, EdgesOverride, FlowOverride, RestrictionOverride,
    SupplyOverride, TandemSection, presets, ranges,
};
use valve_designer::model::bridge::FLOW_REL_TOL;
use valve_designer::model::{Edge, MotionRegime, SolveMethod, SolveReport};

/// A solve that says it converged meets its tolerance (ratio ≤ 1); one that stopped with
/// its step at the rounding level of the unknowns may sit at the rounding floor, which
/// the tolerance includes once more (ratio ≤ 2, SolveReport's contract).
fn within_tolerance(r: &SolveReport) -> bool {
    use valve_designer::model::solver::Termination;
    match r.termination {
        Termination::Converged => r.residual_ratio <= 1.0,
        Termination::StepAtRoundoff => r.residual_ratio <= 2.0,
    }
}

/// Case count: the default, or `PROPTEST_CASES` for a longer soak.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn in_range(r: ranges::Range) -> std::ops::RangeInclusive<f64> {
    r.min..=r.max
}

prop_compose! {
    /// A design with every slider of SPEC §12 drawn from its range; the slot is either a
    /// rectangle or a trapezoid of positive large base.
    fn design()(
        temperature in in_range(ranges::TEMPERATURE_C),
        count in 1u32..=4,
        small_base in in_range(ranges::SMALL_BASE_MM),
        widening in 0.0..3.0f64,
        rectangular in any::<bool>(),
        overlap in prop::array::uniform4(in_range(ranges::OVERLAP_UM)),
        radius in prop::array::uniform4(in_range(ranges::RADIUS_UM)),
        clearance in in_range(ranges::CLEARANCE_UM),
        cq in in_range(ranges::CQ),
        lambda_t in in_range(ranges::LAMBDA_T),
        restriction in any::<bool>(),
        diameter in in_range(ranges::DIAMETER_MM),
        friction in (0.0..500.0f64, 0.0..500.0f64),
        load in -1500.0..1500.0f64,
        backup in prop::option::of((
            prop::array::uniform4(0.0..400.0f64),
            in_range(ranges::RADIUS_UM),
            in_range(ranges::CLEARANCE_UM),
            prop::option::of(in_range(ranges::BACKUP_STROKE_MM)),
            in_range(ranges::SPRING_PRELOAD_N),
            in_range(ranges::SPRING_RATE_N_PER_MM),
        )),
        profile in prop::option::of((
            in_range(ranges::LENGTH_MM),
            0.1..3.0f64,
            prop::collection::vec((0.05..1.0f64, 0.0..3.0f64), 1..=8),
        )),
        tandem in prop::option::of((
            in_range(ranges::DESYNC_UM),
            prop::option::of(prop::array::uniform4(in_range(ranges::OVERLAP_UM))),
            prop::option::of(in_range(ranges::CQ)),
            prop::option::of(in_range(ranges::DIAMETER_MM)),
            prop::option::of(25.0..40.0f64),
        )),
    ) -> Design {
        let mut d = presets::default_design();
        d.fluid = valve_designer::design::FluidSection { temperature_c: Some(temperature), ..Default::default() };
        d.slot.count = count;
        d.slot.small_base_mm = small_base;
        d.slot.full_open_area_mm2 = None;
        d.slot.large_base_mm = Some(if rectangular { small_base } else { (small_base + widening).min(ranges::LARGE_BASE_MM.max) });
        // Or a profile slot (SPEC §14): 2…9 vertices, widths ≥ 0, s increasing to h.
        if let Some((h, w0, rest)) = profile {
            let total: f64 = rest.iter().map(|(ds, _)| ds).sum();
            let mut s = 0.0;
            let mut vertices = vec![[0.0, w0]];
            for (ds, w) in &rest {
                s += ds / total * h;
                vertices.push([s, *w]);
            }
            vertices.last_mut().unwrap()[0] = h;
            d.slot.set_profile(vertices);
        }
        d.edges.overlap_um = overlap;
        d.edges.radius_um = radius;
        d.edges.diametral_clearance_um = clearance;
        d.flow.cq = cq;
        d.flow.lambda_t = lambda_t;
        d.restriction.enabled = restriction;
        d.restriction.diameter_mm = diameter;
        d.jack.friction_ext_n = friction.0;
        d.jack.friction_ret_n = friction.1;
        d.jack.load_n = load;
        // A safety stage whose overlaps are at least the primary's (SPEC §13).
        d.backup = backup.map(|(extra, r, clearance, stroke, preload, rate)| BackupSection {
            overlap_um: std::array::from_fn(|i| {
                let body2 = tandem.as_ref().and_then(|t| t.1).map_or(overlap[i], |u| u[i]);
                (overlap[i].max(body2).max(0.0) + extra[i]).min(ranges::BACKUP_OVERLAP_UM.max)
            }),
            radius_um: [r; 4],
            diametral_clearance_um: clearance,
            slot: None,
            stroke_mm: stroke,
            spring_preload_n: preload,
            spring_rate_n_per_mm: rate,
        });
        d.tandem = tandem.map(|(desync, u2, cq2, sigma2, supply2)| {
            let body2 = Body2Section {
                edges: u2.map(|u| EdgesOverride { overlap_um: Some(u), ..Default::default() }),
                flow: cq2.map(|c| FlowOverride { cq: Some(c), ..Default::default() }),
                restriction: sigma2.map(|s| RestrictionOverride { diameter_mm: Some(s), ..Default::default() }),
                supply: supply2.map(|p| SupplyOverride { supply_bar: Some(p), ..Default::default() }),
                jack: None,
            };
            TandemSection { desync_um: desync, body2: (body2 != Body2Section::default()).then_some(body2) }
        });
        d
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(10_000), failure_persistence: None, ..ProptestConfig::default() })]

    /// Every operating-point solve converges at any opening and load of a valid design,
    /// with finite, ordered pressures.
    #[test]
    fn every_operating_point_converges(d in design(), opening in -1.0..=1.0f64, load_scale in -1.2..1.2f64, backup_pos in -1.0..=1.0f64) {
        prop_assert!(d.validate().is_ok(), "{:?}", d.validate());
        let servo = d.to_servo().unwrap();
        if let Some(b) = servo.backup {
            // The back-up spool anywhere in its stroke (a seized main spool, E14).
            let x = opening * servo.valve.x_max_m;
            let two = servo.two_stage_bridge_at(x, backup_pos * b.stroke_m());
            let blocked = two.solve_blocked(None).unwrap();
            prop_assert!(within_tolerance(&blocked.report), "{:?}", blocked.report);
            prop_assert!(blocked.leakage_m3_s().is_finite() && blocked.leakage_m3_s() >= 0.0);
            let shorted = two.solve_shorted(None).unwrap();
            prop_assert!(within_tolerance(&shorted.report) && shorted.load_flow_m3_s().is_finite());
            let m = two.solve_motion(&servo.jack, 0.0, &blocked, None).unwrap();
            prop_assert!(m.speed_m_s.is_finite() && within_tolerance(&m.report), "{:?}", m.report);
        }
        let x = opening * servo.valve.x_max_m;
        let bridge = servo.bridge_at(x);
        let (p, r) = (servo.supply_pa, servo.return_pa);
        let blocked = bridge.solve_blocked(None).unwrap();
        prop_assert!(within_tolerance(&blocked.report), "{:?}", blocked.report);
        for v in [blocked.ps_pa, blocked.p1_pa, blocked.p2_pa] {
            prop_assert!(v.is_finite() && v >= r - 1e-6 && v <= p + 1e-6, "pressure {v}");
        }
        prop_assert!(blocked.leakage_m3_s().is_finite() && blocked.leakage_m3_s() >= 0.0);
        let shorted = bridge.solve_shorted(None).unwrap();
        prop_assert!(within_tolerance(&shorted.report), "{:?}", shorted.report);
        prop_assert!(shorted.load_flow_m3_s().is_finite());
        // The flow gain is monotone in X (SPEC §4: flow monotone in X) for a slot that does
        // not narrow, while no edge meters past the slot's end: where a profile's width
        // falls, or beyond the slot's end, E3's mean width A1(s)/s falls, lowering D_h and so
        // the flow number while the area barely grows (a property of E3, not of the solver).
        // An underlapped edge (u < 0) meters x − u + c, so it passes the end of a slot as
        // long as the stroke before the spool does (found by CI: u_b = −27.6 µm, L = x_max).
        let x_further = x + 1e-3 * servo.valve.x_max_m;
        let within_slot = [x, x_further].iter().all(|&at| {
            Edge::ALL.iter().all(|&e| {
                servo.valve.edge_geometry(e, at).metering_length_m <= servo.valve.slot.length_m
            })
        });
        let widening = within_slot
            && d.slot.profile_mm.as_ref().is_none_or(|p| p.windows(2).all(|w| w[1][1] >= w[0][1]));
        let further = servo.bridge_at(x_further).solve_shorted(None).unwrap();
        // Within the solves' own accuracy: Q_L = Q_b − Q_a is a difference of edge flows,
        // each solved to FLOW_REL_TOL of the largest (twice that at the rounding floor,
        // SolveReport's contract) — near a balance of underlapped edges Q_L is ~0 and only
        // that absolute accuracy holds (found by a soak: Q_L ~ 1e-14 m³/s).
        let largest = shorted.edge_flows_m3_s.iter().chain(&further.edge_flows_m3_s).fold(0.0f64, |m, q| m.max(q.abs()));
        let accuracy = 2.0 * 2.0 * FLOW_REL_TOL * largest + 1e-18;
        prop_assert!(!widening || further.load_flow_m3_s() >= shorted.load_flow_m3_s() - accuracy,
            "{} then {} (accuracy {accuracy})", shorted.load_flow_m3_s(), further.load_flow_m3_s());
        let load = load_scale * p * servo.jack.s1_m2;
        let m = bridge.solve_motion(&servo.jack, load, &blocked, None).unwrap();
        prop_assert!(m.speed_m_s.is_finite() && m.p1_pa.is_finite() && m.p2_pa.is_finite());
        prop_assert!(within_tolerance(&m.report), "{:?}", m.report);
        match m.regime {
            MotionRegime::Extending => prop_assert!(m.speed_m_s >= 0.0),
            MotionRegime::Retracting => prop_assert!(m.speed_m_s <= 0.0),
            MotionRegime::Stalled | MotionRegime::Locked => prop_assert_eq!(m.speed_m_s, 0.0),
        }
        if m.report.method == SolveMethod::Newton && m.speed_m_s != 0.0 {
            // The bracketed fallback finds the same speed.
            let n = bridge.solve_motion_bracketed(&servo.jack, load, &blocked).unwrap();
            // Relative 1e-6, but not below 1 nm/s: the solves stop at a flow residual of
            // 1e-9 of the largest orifice flow, which near a stall (speeds of tens of nm/s,
            // found by a soak of 3 million cases) leaves ~1e-12 m/s of freedom in the speed.
            let tol = 1e-6 * m.speed_m_s.abs().max(1e-3);
            prop_assert!((m.speed_m_s - n.speed_m_s).abs() <= tol, "{} vs {}", m.speed_m_s, n.speed_m_s);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), failure_persistence: None, ..ProptestConfig::default() })]

    /// The whole static analysis of a random valid design is finite everywhere.
    #[test]
    fn whole_analysis_is_finite(d in design()) {
        let servo = d.to_servo().unwrap();
        let options = AnalysisOptions { points: 61, load_points: 11, ..AnalysisOptions::default() };
        let a = analysis::analyze(&servo, d.fluid.temperature_c, None, &options).unwrap();
        let c = &a.curves;
        for series in [&c.load_flow_m3_s, &c.p1_pa, &c.p2_pa, &c.leakage_m3_s, &c.speed_m_s] {
            prop_assert!(series.iter().all(|v| v.is_finite()));
        }
        prop_assert!(c.stats.worst_residual_ratio <= 2.0, "{:?}", c.stats);
        let f = &a.figures;
        for v in [f.no_load_speed_extension_m_s, f.no_load_speed_retraction_m_s, f.max_leakage_m3_s,
                  f.flow_dead_band_m, f.dead_stroke_lever_m, f.seized_consumption_m3_s,
                  f.reversibility_load_extension_n, f.reversibility_load_retraction_n] {
            prop_assert!(v.is_finite(), "{f:?}");
        }
        prop_assert!(a.spec.iter().all(|s| s.value.is_none_or(f64::is_finite)));
        // The redundancy analysis (tandem, lost circuits, seized spool) of the same design.
        let options = RedundancyOptions { points: 21, desync_points: 5, load_points: 7, ..RedundancyOptions::default() };
        let r = redundancy(&d, &options).unwrap();
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        prop_assert!(finite(&r.tandem_speed_m_s) && finite(&r.single_speed_m_s));
        prop_assert!(finite(&r.seized.curves.speed_m_s) && finite(&r.seized.curves.leakage_m3_s));
        for l in &r.lost {
            prop_assert!(finite(&l.curves.speed_m_s));
            prop_assert!(l.reversibility_load_n.0.is_finite() && l.reversibility_load_n.1.is_finite());
        }
        let c = r.seized_consumption;
        prop_assert!(c.case3_m3_s >= 0.0 && c.case4_m3_s >= 0.0 && c.mean_m3_s.is_finite());
        prop_assert!(r.desync_lever_m.is_none_or(f64::is_finite));
        prop_assert!(r.fight.is_none_or(|f| f.fight_n.is_finite()));
        // The fight curve is NaN only where a body has no zero-force opening.
        prop_assert!(r.fight_curve.iter().all(|(d, _)| d.is_finite()));
    }
}
