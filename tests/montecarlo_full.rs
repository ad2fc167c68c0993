//! The Monte Carlo evaluates every item of the sheet per sample with shortcuts (the
//! quasi-static loop on the static grid's speed gain instead of its own 801-point
//! tabulation, only the template's frequencies, the redundancy figures without their
//! curves). On 200 samples its verdicts equal the one workflow's full computation of
//! each sample design, and its values agree with it.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::atomic::{AtomicBool, AtomicUsize};

use valve_designer::analysis::explore::montecarlo::{self, McOptions};
use valve_designer::analysis::redundancy::RedundancyOptions;
use valve_designer::analysis::{
    AnalysisOptions, EvaluateOptions, Progress, Verdict, closed_loop_options, evaluate,
};
use valve_designer::design::presets;
use valve_designer::io::reference::default_reference;
use valve_designer::model::closed_loop::ModelKind;

#[test]
fn monte_carlo_verdicts_equal_the_full_computation_on_200_samples() {
    let design = presets::default_design();
    let reference = default_reference();
    let options = McOptions {
        samples: 200,
        seed: 7,
        ..McOptions::default()
    };
    let mc = montecarlo::monte_carlo(
        &design,
        &reference,
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    let closed = options.closed_loop.as_ref().unwrap();
    let full_options = EvaluateOptions {
        analysis: AnalysisOptions {
            points: options.points,
            load_points: 11,
            limits: options.limits.clone(),
        },
        closed_loop: Some(
            valve_designer::analysis::dynamics::closed_loop::ClosedLoopOptions {
                model: ModelKind::QuasiStatic,
                ..closed_loop_options(&design)
            },
        ),
        redundancy: Some(RedundancyOptions::default()),
        corners: false,
        allocation: None,
        to_pass: false,
        base_study: None,
        review_figures: false,
    };
    let ids: Vec<&str> = mc.items.iter().map(|i| i.id.as_str()).collect();
    for id in [
        "small_amplitude",
        "bode",
        "desync_lever",
        "seized_consumption",
    ] {
        assert!(ids.contains(&id), "{id} is an item of the Monte Carlo");
    }
    let mut compared = 0;
    let mut worst_small_pct = 0.0f64;
    let mut worst_bode_db = 0.0f64;
    for (k, sample) in mc.samples.iter().enumerate() {
        let d =
            montecarlo::sample_design(&design, &options.tolerances, &sample.deviations).unwrap();
        let Ok(full) = evaluate(
            &d,
            &reference,
            &closed.template,
            &full_options,
            &Progress::default(),
        ) else {
            assert!(
                sample.invalid.is_some(),
                "sample {k}: the workflow fails, the MC not"
            );
            continue;
        };
        assert!(sample.invalid.is_none(), "sample {k}: {:?}", sample.invalid);
        compared += 1;
        // The Monte Carlo keeps the rows the computation judges (not INFO, DECLARED).
        let sheet: Vec<_> = full
            .analysis
            .spec
            .iter()
            .filter(|i| i.verdict.is_judged())
            .collect();
        assert_eq!(sheet.len(), mc.items.len());
        for (i, item) in sheet.iter().enumerate() {
            assert_eq!(item.id, mc.items[i].id);
            assert_eq!(
                item.verdict, sample.verdicts[i],
                "sample {k}, {}: full {:?} vs MC {}",
                item.id, item.value, sample.values[i]
            );
            assert_ne!(sample.verdicts[i], Verdict::NotComputed, "{}", item.id);
            let (full_v, mc_v) = (item.value.unwrap_or(f64::NAN), sample.values[i]);
            match item.id {
                "small_amplitude" => worst_small_pct = worst_small_pct.max((full_v - mc_v).abs()),
                "bode" => worst_bode_db = worst_bode_db.max((full_v - mc_v).abs()),
                // The same computation: equal to the bit.
                _ => assert!(
                    full_v.to_bits() == mc_v.to_bits() || (full_v.is_nan() && mc_v.is_nan()),
                    "sample {k}, {}: {full_v} vs {mc_v}",
                    item.id
                ),
            }
        }
    }
    eprintln!(
        "{compared} samples compared; worst differences: small amplitude {worst_small_pct:.4} %, \
         Bode worst gain margin {worst_bode_db:.4} dB"
    );
    assert!(compared >= 190, "{compared}");
    assert!(worst_small_pct < 0.1, "{worst_small_pct}");
    assert!(worst_bode_db < 0.005, "{worst_bode_db}");
}

#[test]
fn monte_carlo_verdicts_follow_the_limits_drawn_on_the_histograms() {
    let design = presets::default_design();
    let options = McOptions {
        samples: 60,
        seed: 2,
        ..McOptions::default()
    };
    let mc = montecarlo::monte_carlo(
        &design,
        &default_reference(),
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    let mut checked = 0;
    for (i, item) in mc.items.iter().enumerate() {
        let Some((lo, hi)) = item.bounds else {
            assert_eq!(item.id, "bode", "only the template has no numeric bound");
            continue;
        };
        for s in mc.samples.iter().filter(|s| s.invalid.is_none()) {
            let v = s.values[i];
            if !v.is_finite() {
                continue;
            }
            let inside = lo.is_none_or(|b| v >= b) && hi.is_none_or(|b| v <= b);
            let on_a_limit = lo == Some(v) || hi == Some(v);
            if !on_a_limit {
                assert_eq!(
                    s.verdicts[i] == Verdict::Pass,
                    inside,
                    "{}: {v} against {lo:?}…{hi:?}",
                    item.id
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked}");
    // The histograms split each bin by the samples' own verdicts.
    for k in 0..mc.items.len() {
        let (centres, pass, fail) = mc.histogram_by_verdict(k, 30);
        assert_eq!(centres.len(), 30, "{}", mc.items[k].id);
        let (p, n) = mc.pass_count(k);
        let valid_fail = mc
            .samples
            .iter()
            .filter(|s| {
                s.invalid.is_none() && s.verdicts[k] == Verdict::Fail && s.values[k].is_finite()
            })
            .count();
        assert_eq!(pass.iter().sum::<usize>(), p, "{}", mc.items[k].id);
        assert_eq!(fail.iter().sum::<usize>(), valid_fail, "{}", mc.items[k].id);
        assert!(p <= n);
    }
}

#[test]
fn an_invalid_sample_keeps_the_items_the_run_does_not_compute() {
    // Small bases down to -1.2 mm: some samples make no valve.
    let tolerances = vec![montecarlo::Tolerance {
        param: valve_designer::design::Param::SmallBaseMm,
        dist: montecarlo::Dist::Uniform { lo: -2.0, hi: 0.0 },
    }];
    let mc = montecarlo::monte_carlo(
        &presets::default_design(),
        &default_reference(),
        &McOptions {
            samples: 40,
            tolerances,
            closed_loop: None,
            redundancy: false,
            ..McOptions::default()
        },
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    assert!(
        mc.samples.iter().any(|s| s.invalid.is_some()),
        "some samples make no valve"
    );
    for (id, rate) in mc.pass_rates() {
        // The closed loop's, and those that need the redundancy figures (§13, and the
        // servo-level items of §15).
        let closed_or_redundancy = [
            "small_amplitude",
            "bode",
            "desync_lever",
            "end_stop_load",
            "pump_flow_budget",
        ]
        .contains(&id.as_str())
            || (id.starts_with("one_body_") && id != "one_body_input_load");
        assert_eq!(rate.is_none(), closed_or_redundancy, "{id}: {rate:?}");
    }
}
