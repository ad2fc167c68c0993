//! Unit tests of the pre-design and the trapezoid optimiser.
use super::*;

/// The shipped reference's stand-in: the trapezoid a = 0.6 mm computed by the model.
fn stand_in_reference() -> crate::analysis::SpeedReference {
    let stand_in = crate::design::presets::load("trapezoid-a0.6").expect("preset");
    crate::analysis::SpeedReference::from_design(
        &stand_in,
        crate::analysis::ReferenceKind::ModelStandIn,
        201,
    )
    .expect("computes")
}

#[test]
fn a_cancel_asked_before_the_start_stops_every_search_at_once() {
    let d = crate::design::presets::default_design();
    let targets = Targets::default();
    let p = Progress::new(0);
    p.request_cancel();
    assert!(matches!(
        rectangular(&d, &targets, 0.5, 300, &p),
        Err(PreDesignError::Cancelled)
    ));
    assert!(matches!(
        trapezoid(&d, &targets, 0.8, 2000, &p),
        Err(PreDesignError::Cancelled)
    ));
    let reference = stand_in_reference();
    let r = optimize_trapezoid(&d, &reference, (0.09, 0.13), None, 300, &p);
    assert_eq!(r.err(), Some(OptimizeError::Cancelled));
    assert_eq!(p.get().0, 0, "no model evaluation after the cancel");
}

#[test]
fn predesign_progress_ends_at_its_total_and_estimates_ahead() {
    let d = crate::design::presets::load("rectangular-1.38").expect("preset");
    let p = Progress::new(0);
    let r = rectangular(&d, &Targets::default(), 1.0, 300, &p).expect("not cancelled");
    let (done, total) = p.get();
    assert_eq!(done, r.rows.len());
    assert_eq!(total, done, "finished: the bar is full");
    assert!(
        r.rows.len() > 3,
        "started far from the band: {} rows",
        r.rows.len()
    );
}

#[test]
fn a_point_that_makes_no_valve_is_invalid_not_a_failed_solve() {
    let reference = stand_in_reference();
    let cancel = std::sync::atomic::AtomicBool::new(false);
    let mut d = crate::design::presets::default_design();
    // A small base wider than the large base: no trapezoid (b < 0).
    d.slot.small_base_mm = 2.9;
    d.slot.large_base_mm = None;
    d.slot.full_open_area_mm2 = Some(0.1);
    let e = evaluate_trapezoid(&d, &reference, (0.09, 0.13), None, &cancel);
    assert!(matches!(e, Err(Rejected::Invalid(_))), "{:?}", e.err());
    let ok = evaluate_trapezoid(
        &crate::design::presets::default_design(),
        &reference,
        (0.09, 0.13),
        None,
        &cancel,
    );
    assert!(ok.is_ok());
    // The optimiser starting there says which it was, and counts no failed solve.
    let r = optimize_trapezoid(
        &crate::design::presets::default_design(),
        &reference,
        (0.09, 0.13),
        None,
        60,
        &Progress::new(0),
    )
    .expect("optimises");
    assert_eq!(r.solve_failures, 0);
    assert_eq!(
        OptimizeError::Best(Rejected::Solve("no convergence".into())).to_string(),
        "the optimiser's best point has no score: the model's solve failed: no convergence"
    );
}

#[test]
fn steps_left_extrapolates_the_trend() {
    // 80 → 85 mm/s, 5 mm/s per step, band from 99 mm/s: 14/5 → three more steps.
    assert_eq!(steps_left(0.085, Some(0.080), (0.099, 0.121), 1.0, 0.01), 3);
    // Proportional guess: 0.5 mm gives 50 mm/s, 0.01 mm → 1 mm/s; 49 steps to 99.
    assert_eq!(steps_left(0.050, None, (0.099, 0.121), 0.5, 0.01), 49);
    assert_eq!(steps_left(0.100, None, (0.099, 0.121), 0.5, 0.01), 0);
}
