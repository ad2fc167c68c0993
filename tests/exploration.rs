//! Design exploration: pre-design, design of experiments, tolerance Monte Carlo.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use valve_designer::analysis::Progress;
use valve_designer::analysis::explore::predesign::{self, Targets};
use valve_designer::design::presets;
use valve_designer::model::restriction::seized_consumption_m3_s;

/// The seized-spool consumption of `d` by the closed formula (SPEC §10.1), m³/s.
fn seized_m3_s(d: &valve_designer::design::Design) -> f64 {
    let servo = d.to_servo().unwrap();
    seized_consumption_m3_s(
        servo.valve.cq,
        servo.valve.full_open_areas_m2(),
        servo.restriction.map(|r| r.area_m2()),
        servo.supply_pa - servo.return_pa,
        servo.fluid.density_kg_m3,
    )
}

#[test]
fn predesign_of_the_rectangular_slot_meets_the_band_and_the_consumption() {
    let design = presets::load("rectangular-1.38").unwrap();
    let targets = Targets::default();
    let r = predesign::rectangular(
        &design,
        &targets,
        design.slot.small_base_mm,
        300,
        &Progress::default(),
    )
    .unwrap();
    for row in &r.rows {
        eprintln!(
            "{:.2} mm σ {:?} → {:.1} / {:.1} mm/s {}",
            row.width_mm,
            row.sigma_mm,
            row.speed_extension_m_s * 1e3,
            row.speed_retraction_m_s * 1e3,
            row.in_band
        );
    }
    let d = r.design.expect("the pre-design converges");
    let (lo, hi) = targets.band_m_s();
    let last = r.rows.last().unwrap();
    assert!(
        (lo..=hi).contains(&last.speed_extension_m_s)
            && (lo..=hi).contains(&last.speed_retraction_m_s)
    );
    let q = seized_m3_s(&d);
    assert!(
        (q * 6e4 - 4.0).abs() < 0.05,
        "seized consumption {} L/min",
        q * 6e4
    );
    // Widths step by 0.01 mm.
    for w in r.rows.windows(2) {
        assert!(((w[1].width_mm - w[0].width_mm).abs() - 0.01).abs() < 1e-9);
    }
}

#[test]
fn predesign_of_a_trapezoid_finds_s_max_and_sigma() {
    let design = presets::load("trapezoid-a0.8").unwrap();
    let r =
        predesign::trapezoid(&design, &Targets::default(), 0.8, 500, &Progress::default()).unwrap();
    let d = r.design.expect("converges");
    // What pre-design is (SPEC §10.3), checked on the model rather than on the numbers it
    // printed: S_max stepped by 0.01 mm² from the first step above n·a·h = 0.744 mm², the
    // answer the first step whose no-load speeds (solved again here) are both within
    // ±10 % of the band centre, σ sized by the closed formula for 4 L/min seized.
    assert!(
        (r.rows[0].full_open_area_mm2 - 0.75).abs() < 1e-9,
        "{:?}",
        r.rows[0]
    );
    for w in r.rows.windows(2) {
        assert!(((w[1].full_open_area_mm2 - w[0].full_open_area_mm2) - 0.01).abs() < 1e-9);
    }
    let last = r.rows.last().unwrap();
    assert!((d.full_open_area_mm2() - last.full_open_area_mm2).abs() < 1e-9);
    assert!(last.in_band && r.rows[..r.rows.len() - 1].iter().all(|row| !row.in_band));
    let centre = 0.5 * (0.090 + 0.130);
    let in_band = |v: f64| (v - centre).abs() <= 0.10 * centre + 1e-12;
    let speeds = |d: &valve_designer::design::Design| {
        let c =
            valve_designer::analysis::statics::curves::static_curves(&d.to_servo().unwrap(), 201)
                .unwrap();
        (c.speed_m_s[200], -c.speed_m_s[0])
    };
    let (ext, ret) = speeds(&d);
    assert!(in_band(ext) && in_band(ret), "{ext} / {ret} m/s");
    let previous = r.rows[r.rows.len() - 2];
    assert!(
        !(in_band(previous.speed_extension_m_s) && in_band(previous.speed_retraction_m_s)),
        "{previous:?}"
    );
    let q = seized_m3_s(&d);
    assert!((q * 6e4 - 4.0).abs() < 1e-3, "seized {} L/min", q * 6e4);
    assert!(d.restriction.enabled);
    eprintln!(
        "trapezoid a = 0.8: S_max {:.2} mm², σ {:.3} mm in {} steps",
        d.full_open_area_mm2(),
        d.restriction.diameter_mm,
        r.rows.len()
    );
}

use std::sync::atomic::{AtomicBool, AtomicUsize};

use valve_designer::analysis::explore::doe::{self, Factor, Plan, Response};
use valve_designer::analysis::explore::montecarlo::{self, Dist, McOptions, Tolerance};
use valve_designer::analysis::spec::Verdict;
use valve_designer::design::Param;
use valve_designer::io::reference::default_reference;

#[test]
fn doe_virtual_tests_fit_a_surface_and_find_an_optimum() {
    let base = presets::default_design();
    let factors = vec![
        Factor {
            param: Param::SmallBaseMm,
            levels: vec![0.6, 0.8, 1.0],
            discrete: false,
        },
        Factor {
            param: Param::DiameterMm,
            levels: vec![1.1, 1.15, 1.2],
            discrete: false,
        },
    ];
    let runs = doe::runs(&factors, Plan::FullFactorial);
    let responses = [Response::NoLoadSpeedExtension, Response::WorstDv];
    let y = doe::virtual_tests(
        &base,
        &factors,
        &runs,
        &responses,
        &default_reference(),
        &valve_designer::analysis::SpecLimits::default(),
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    assert_eq!(y.len(), 9);
    let coded: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| r.iter().zip(&factors).map(|(v, f)| f.code(*v)).collect())
        .collect();
    let speed: Vec<f64> = y.iter().map(|r| r[0]).collect();
    let s = doe::fit_quadratic(&factors, &coded, &speed);
    assert!(s.r2 > 0.99, "speed surface R² {}", s.r2);
    let dv: Vec<f64> = y.iter().map(|r| r[1]).collect();
    let s2 = doe::fit_quadratic(&factors, &coded, &dv);
    let goals = [
        doe::Desirability {
            goal: doe::Goal::Target {
                lower: 90.0,
                target: 106.0,
                upper: 130.0,
            },
            shape: 1.0,
            importance: 1.0,
        },
        doe::Desirability {
            goal: doe::Goal::Minimize {
                target: 0.0,
                upper: 10.0,
            },
            shape: 1.0,
            importance: 2.0,
        },
    ];
    let surfaces = [s, s2];
    let o = doe::optimize(&factors, &surfaces, &goals);
    // The optimum is the maximum of D over the factor box: its own D is what it reports,
    // no point of a 41 × 41 grid of the box beats it, and the best grid point comes
    // within what the grid's spacing (0.05 coded) can miss of it.
    let at = |v: &[f64]| doe::desirability_at(&factors, &surfaces, &goals, v).2;
    assert!((at(&o.values) - o.overall).abs() < 1e-12, "{o:?}");
    for (v, f) in o.values.iter().zip(&factors) {
        assert!(f.code(*v).abs() <= 1.0 + 1e-12, "{o:?} outside the box");
    }
    let mut grid_best = 0.0_f64;
    for i in 0..=40 {
        for j in 0..=40 {
            let coded = [-1.0 + 0.05 * f64::from(i), -1.0 + 0.05 * f64::from(j)];
            let v = [factors[0].decode(coded[0]), factors[1].decode(coded[1])];
            let d = at(&v);
            assert!(
                d <= o.overall + 1e-9,
                "grid point {v:?}: D {d} > optimum {o:?}"
            );
            grid_best = grid_best.max(d);
        }
    }
    assert!(
        o.overall > 0.0 && grid_best > o.overall - 0.02,
        "{grid_best} vs {o:?}"
    );
    // The stand-in reference is the a = 0.6 mm trapezoid: the optimum leans that way.
    assert!(o.values[0] < 0.8, "{o:?}");
}

#[test]
fn monte_carlo_with_zero_tolerances_is_the_nominal_design() {
    let base = presets::default_design();
    let zero: Vec<Tolerance> = montecarlo::default_tolerances()
        .into_iter()
        .map(|t| Tolerance {
            dist: Dist::Uniform { lo: 0.0, hi: 0.0 },
            ..t
        })
        .collect();
    let options = McOptions {
        samples: 20,
        seed: 3,
        tolerances: zero,
        ..McOptions::default()
    };
    let r = montecarlo::monte_carlo(
        &base,
        &default_reference(),
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    let first = &r.samples[0];
    assert!(
        r.samples.iter().all(|s| s
            .values
            .iter()
            .zip(&first.values)
            .all(|(a, b)| a.to_bits() == b.to_bits())),
        "one point"
    );
    for ((id, rate), v) in r.pass_rates().iter().zip(&first.verdicts) {
        match v {
            Verdict::Pass => assert_eq!(*rate, Some(100.0), "{id}"),
            Verdict::Fail => assert_eq!(*rate, Some(0.0), "{id}"),
            Verdict::NotComputed => assert_eq!(*rate, None, "{id}"),
            // The Monte Carlo never keeps the rows no computation judges.
            Verdict::Info | Verdict::Declared | Verdict::Stated => {
                panic!("{id}: an unjudged row in the Monte Carlo")
            }
        }
    }
    // The nominal design fails the dead stroke (0.204 mm): 0 % overall.
    assert_eq!(r.overall_pass_rate(), 0.0);
}

#[test]
fn monte_carlo_is_reproducible_whatever_the_threads() {
    let base = presets::default_design();
    let options = McOptions {
        samples: 40,
        seed: 11,
        ..McOptions::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                montecarlo::monte_carlo(
                    &base,
                    &default_reference(),
                    &options,
                    &AtomicBool::new(false),
                    &AtomicUsize::new(0),
                )
                .unwrap()
            })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
    assert_ne!(
        one.samples[0].values[0], one.samples[1].values[0],
        "the tolerances do move the design"
    );
    let again = montecarlo::monte_carlo(
        &base,
        &default_reference(),
        &McOptions {
            seed: 12,
            ..options.clone()
        },
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    assert_ne!(
        one.samples[0].values[0], again.samples[0].values[0],
        "another seed, other samples"
    );
    let drivers = one.failure_drivers();
    assert!(!drivers.is_empty());
}

#[test]
fn trapezoid_optimizer_meets_the_band_and_beats_the_start() {
    let start = presets::default_design();
    let reference = default_reference();
    let band = (0.090, 0.130);
    let o =
        predesign::optimize_trapezoid(&start, &reference, band, None, 150, &Progress::default())
            .unwrap();
    assert!(o.feasible, "{o:?}");
    // The reference is the stand-in computed from the trapezoid a = 0.6 mm, S_max = 1.488 mm²:
    // from the a = 0.8 mm start (worst |Δv| 4.23 mm/s) the optimiser must find that trapezoid.
    assert!(o.worst_dv_mm_s < 0.01, "{o:?}");
    assert!((o.a_mm - 0.6).abs() < 0.005, "a = {}", o.a_mm);
    assert!(
        (o.s_max_mm2 - 1.488).abs() < 0.005,
        "S_max = {}",
        o.s_max_mm2
    );
    assert!((90.0..=130.0).contains(&o.speeds_mm_s.0) && (90.0..=130.0).contains(&o.speeds_mm_s.1));
}

#[test]
fn the_slot_tools_on_a_profile_design_work_on_a_trapezoid_of_its_area() {
    use valve_designer::analysis::statics::sweep::with_small_base;
    // Before, the tools set the bases and the model kept metering the profile: nothing
    // changed, silently.
    let mut d = presets::default_design();
    d.slot
        .set_profile(vec![[0.0, 0.7], [0.5, 1.3], [0.93, 2.4]]);
    let area = d.full_open_area_mm2();
    let (t, _) = with_small_base(&d, 0.6).unwrap();
    assert_eq!(t.slot.profile_mm, None);
    assert!((t.full_open_area_mm2() - area).abs() < 1e-12);
    assert_eq!(t.slot.small_base_mm, 0.6);
    let speed = |d: &valve_designer::design::Design| {
        valve_designer::analysis::statics::curves::static_curves(&d.to_servo().unwrap(), 41)
            .unwrap()
            .speed_m_s
    };
    assert_ne!(speed(&t), speed(&d), "the sweep's design is another slot");
}

#[test]
fn a_tolerance_on_a_base_of_a_profile_slot_is_refused_by_name() {
    let mut d = presets::default_design();
    d.slot
        .set_profile(vec![[0.0, 0.8], [0.5, 1.4], [0.93, 2.4]]);
    let e = montecarlo::sample_design(
        &d,
        &[Tolerance {
            param: Param::SmallBaseMm,
            dist: Dist::Normal { sd: 0.01 },
        }],
        &[0.01],
    )
    .expect_err("no base to move");
    assert!(
        matches!(e, montecarlo::McError::NotInDesign(Param::SmallBaseMm)),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(
        e.contains("slot.small_base_mm") && e.contains("does not give"),
        "{e}"
    );
}

#[test]
fn the_monte_carlo_streams_its_rows_in_index_order_on_any_pool() {
    use valve_designer::analysis::explore::montecarlo::{McError, McRow, Threads};
    let design = presets::default_design();
    let reference = default_reference();
    // A shard (its first sample 100), statics and redundancy only: quick.
    let options = montecarlo::McOptions {
        samples: 24,
        seed: 3,
        first_sample: 100,
        closed_loop: None,
        ..montecarlo::McOptions::default()
    };
    let run = |threads, cancel: bool| {
        montecarlo::stream(
            &design,
            &reference,
            &options,
            threads,
            &std::sync::atomic::AtomicBool::new(cancel),
            &std::sync::atomic::AtomicUsize::new(0),
            |_, rows| rows.collect::<Vec<McRow>>(),
        )
    };
    let whole = montecarlo::monte_carlo(
        &design,
        &reference,
        &options,
        &std::sync::atomic::AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
    )
    .unwrap();
    assert_eq!(whole.samples.len(), 24);
    for threads in [Threads::Own(1), Threads::Own(3), Threads::All] {
        let rows = run(threads, false).unwrap();
        let index: Vec<usize> = rows.iter().map(|r| r.index).collect();
        assert_eq!(index, (100..124).collect::<Vec<_>>(), "{threads:?}");
        let samples: Vec<_> = rows.into_iter().map(|r| r.sample).collect();
        assert!(
            same(&samples, &whole.samples),
            "the same draws on {threads:?}"
        );
    }
    // A reader may stop early: what it read is the answer.
    let first = montecarlo::stream(
        &design,
        &reference,
        &options,
        Threads::Own(1),
        &std::sync::atomic::AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
        |_, rows| rows.take(5).map(|r| r.index).collect::<Vec<_>>(),
    )
    .unwrap();
    assert_eq!(first, [100, 101, 102, 103, 104]);
    // Cancelled: an error, not a short result.
    assert!(matches!(
        run(Threads::Own(1), true),
        Err(McError::Cancelled)
    ));
    // Collected with a partial at every row: each is a prefix of the whole run.
    let mut sizes = Vec::new();
    let collected = montecarlo::stream(
        &design,
        &reference,
        &options,
        Threads::Own(2),
        &std::sync::atomic::AtomicBool::new(false),
        &std::sync::atomic::AtomicUsize::new(0),
        |prepared, rows| {
            montecarlo::collect(
                prepared,
                &options,
                rows,
                Some(std::time::Duration::ZERO),
                &mut |so_far| {
                    let n = so_far.samples.len();
                    assert!(same(&so_far.samples, &whole.samples[..n]), "a prefix");
                    assert_eq!(so_far.first_sample, 100);
                    sizes.push(n);
                },
            )
        },
    )
    .unwrap();
    assert!(same(&collected.samples, &whole.samples));
    assert_eq!(collected.items, whole.items);
    assert_eq!(sizes, (1..=24).collect::<Vec<_>>());
}

/// The same samples, bit for bit (a value not computed is NaN, which `==` never equals).
fn same(a: &[montecarlo::Sample], b: &[montecarlo::Sample]) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            bits(&x.deviations) == bits(&y.deviations)
                && bits(&x.values) == bits(&y.values)
                && x.verdicts == y.verdicts
                && x.invalid == y.invalid
        })
}

/// The stream's memory is flat in the run's size: the workers take the samples in index
/// order, so the rows finished but not yet read stay a few. (A range split in halves —
/// the first try — had the second worker finish half the run ahead of the reader.)
#[test]
fn the_monte_carlo_streams_with_a_bounded_backlog() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use valve_designer::analysis::explore::montecarlo::Threads;
    let design = presets::default_design();
    let options = montecarlo::McOptions {
        samples: 400,
        points: 21,
        closed_loop: None,
        redundancy: false,
        ..montecarlo::McOptions::default()
    };
    let progress = AtomicUsize::new(0);
    let worst = montecarlo::stream(
        &design,
        &default_reference(),
        &options,
        Threads::Own(2),
        &AtomicBool::new(false),
        &progress,
        |_, rows| {
            rows.map(|row| progress.load(Ordering::Relaxed) - (row.index + 1))
                .max()
                .unwrap_or(0)
        },
    )
    .unwrap();
    // A few rows per worker, and some slack for a reader the machine's other work keeps
    // waiting (13 seen under the whole suite); a split range reaches about 200 here.
    assert!(worst <= 40, "{worst} rows finished ahead of the reader");
}

/// The summary the command line streams a run through reads as the collected run does:
/// the pass counts, the values' mean and range, the overall rate and the drivers.
#[test]
fn the_streamed_summary_is_the_collected_runs() {
    let design = presets::default_design();
    let options = montecarlo::McOptions {
        samples: 60,
        seed: 5,
        closed_loop: None,
        ..montecarlo::McOptions::default()
    };
    let r = montecarlo::monte_carlo(
        &design,
        &default_reference(),
        &options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
    let mut summary = montecarlo::McSummary::new(r.items.len(), r.tolerances.len());
    for s in &r.samples {
        summary.push(s);
    }
    assert_eq!(summary.samples(), 60);
    let passing = r.samples.iter().filter(|s| s.passes()).count();
    assert_eq!(summary.overall_pass_rate(), 100.0 * passing as f64 / 60.0);
    for k in 0..r.items.len() {
        let counted = r
            .samples
            .iter()
            .fold((0, 0), |(p, n), s| match s.verdicts[k] {
                Verdict::Pass => (p + 1, n + 1),
                Verdict::Fail => (p, n + 1),
                _ => (p, n),
            });
        assert_eq!(summary.pass_count(k), counted, "{}", r.items[k].id);
        let v = r.values(k);
        match summary.value_stats(k) {
            None => assert!(v.is_empty()),
            Some((mean, lo, hi)) => {
                assert_eq!(mean, v.iter().sum::<f64>() / v.len() as f64);
                assert_eq!(lo, v.iter().copied().fold(f64::INFINITY, f64::min));
                assert_eq!(hi, v.iter().copied().fold(f64::NEG_INFINITY, f64::max));
            }
        }
    }
    // The drivers from the ranks of every sample (fewer than DRIVER_SAMPLES here).
    let fail: Vec<f64> = r
        .samples
        .iter()
        .map(|s| f64::from(u8::from(!s.passes())))
        .collect();
    for (param, rho) in summary.failure_drivers(&r.tolerances) {
        let i = r.tolerances.iter().position(|t| t.param == param).unwrap();
        let x: Vec<f64> = r.samples.iter().map(|s| s.deviations[i]).collect();
        assert_eq!(
            rho,
            valve_designer::numerics::spearman(&x, &fail),
            "{param}"
        );
    }
    assert_eq!(summary.driver_samples(), 60);
}

/// Past DRIVER_SAMPLES the summary keeps no more deviations: the drivers are those of
/// the first DRIVER_SAMPLES samples, and the counts go on.
#[test]
fn the_summary_keeps_the_first_driver_samples_only() {
    use valve_designer::analysis::explore::montecarlo::{DRIVER_SAMPLES, Sample};
    let tolerances = montecarlo::default_tolerances();
    let n = DRIVER_SAMPLES + 500;
    // Sample k fails when its first deviation is positive, and only after the cap the
    // other way round: the drivers must not see those.
    let sample = |k: usize| {
        let deviations = montecarlo::draw_deviations(9, k, &tolerances);
        let fails = (deviations[0] > 0.0) != (k >= DRIVER_SAMPLES);
        Sample {
            deviations,
            values: vec![1.0],
            verdicts: vec![if fails { Verdict::Fail } else { Verdict::Pass }],
            invalid: None,
        }
    };
    let mut summary = montecarlo::McSummary::new(1, tolerances.len());
    for k in 0..n {
        summary.push(&sample(k));
    }
    assert_eq!(summary.samples(), n);
    assert_eq!(summary.driver_samples(), DRIVER_SAMPLES);
    let (pass, computed) = summary.pass_count(0);
    assert_eq!(computed, n);
    let first = summary.failure_drivers(&tolerances);
    assert_eq!(first[0].0, tolerances[0].param);
    assert!(first[0].1 > 0.8, "{first:?}");
    assert!(pass > 0 && pass < n);
}
