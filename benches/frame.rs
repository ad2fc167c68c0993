//! `frame`: egui CPU time of one window frame at 1600×1000 (layout + tessellation; no GPU
//! painting), goal ≤ 8 ms each (issue 19):
//! - `frame_idle/<tab>`: every tab, nothing changing;
//! - `frame_slider_change`: a slider change on the Overview, its curves current in that
//!   frame (the statics stage, waited for within the frame);
//! - `frame_montecarlo/<n>`: the Exploration tab showing a Monte Carlo of 10 000 and of
//!   100 000 samples (200 real samples of the default design repeated with their values
//!   and deviations spread, so that every histogram and the drivers' rank sorts have the
//!   real shape at that size);
//! - `frame_montecarlo_running_10000`: the Exploration tab while a 10 000-sample Monte
//!   Carlo runs on every core but one, drawing its result so far as it grows;
//! - `frame_bode_amplitude_sweep_3_pins`: the Bode tab with the amplitude sweep and three
//!   pins;
//! - `frame_test_bench_400_rows_fit`: the Test bench with a measured CSV of 400 rows and a
//!   fit result;
//! - `frame_redundancy/<mode>`: the Redundancy tab in each mode;
//! - `frame_doe_6x3`: the exploration tab showing a 6-factor × 3-level DOE (729 runs);
//! - `frame_base_study_17`: the Trapezoid sweep tab showing the 17-base study (the
//!   family, the criterion, the picks' Bodes and the table).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::time::Duration;
use valve_designer::analysis::explore::montecarlo::{McOptions, McResult, monte_carlo};
use valve_designer::design::{EdgeIndex, Param};
use valve_designer::ui::panels::explore::{McView, Tool};
use valve_designer::ui::panels::redundancy::Mode;
use valve_designer::ui::{DesignerApp, Tab};

type H = egui_kittest::Harness<'static, DesignerApp>;

fn harness() -> H {
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .with_pixels_per_point(1.0)
        .with_max_steps(24)
        .with_accessibility_check(false)
        .build_eframe(|cc| {
            let mut app = DesignerApp::fresh(&cc.egui_ctx);
            app.budget = valve_designer::ui::FrameBudget::every_stage(Duration::from_secs(5));
            app
        });
    h.run_steps(4);
    settle(&mut h);
    h
}

/// Steps until no worker of the window runs.
fn settle(h: &mut H) {
    for _ in 0..6000 {
        let app = h.state();
        if !(app.tools.closed_loop.is_running()
            || app.tools.explore.running()
            || app.tools.bench.fitting()
            || app.computing())
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    h.run_steps(2);
}

/// One frame: layout (the app's `ui`) and tessellation.
fn frame(h: &mut H) -> Vec<egui::epaint::ClippedPrimitive> {
    h.step();
    let shapes = h.output().shapes.clone();
    h.ctx.tessellate(shapes, 1.0)
}

fn idle(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame_idle");
    let mut h = harness();
    for (tab, _) in Tab::ALL {
        h.state_mut().set_tab(tab);
        settle(&mut h);
        group.bench_function(BenchmarkId::from_parameter(format!("{tab:?}")), |b| {
            b.iter(|| frame(&mut h));
        });
    }
    group.finish();
}

fn slider_change(c: &mut Criterion) {
    let mut h = harness();
    // The frame waits for the curves only (as a drag does), not for the later stages.
    h.state_mut().budget.every_stage = false;
    let mut k = 0u32;
    c.bench_function("frame_slider_change", |b| {
        b.iter(|| {
            k += 1;
            h.state_mut().store.design.slot.small_base_mm =
                if k.is_multiple_of(2) { 0.8 } else { 0.81 };
            let out = frame(&mut h);
            assert!(!h.state().stale(), "the curves are current in the frame");
            out
        });
    });
}

/// A Monte Carlo result of `n` samples: `base`'s samples repeated, each copy's values and
/// deviations spread by a few per cent (verdicts as computed), so that the histograms and
/// the rank sorts see `n` distinct values.
fn scaled(base: &McResult, n: usize) -> McResult {
    let mut m = base.clone();
    m.samples = (0..n)
        .map(|i| {
            let mut s = base.samples[i % base.samples.len()].clone();
            let f = 1.0 + 0.02 * ((i as f64 * 0.618_033_988_7).fract() - 0.5);
            s.values.iter_mut().for_each(|v| *v *= f);
            s.deviations.iter_mut().for_each(|v| *v *= f);
            s
        })
        .collect();
    m
}

fn montecarlo(c: &mut Criterion) {
    let mut h = harness();
    let design = h.state().store.design.clone();
    let reference = valve_designer::io::reference::default_reference();
    let options = McOptions {
        samples: 200,
        ..McOptions::default()
    };
    let cancel = std::sync::atomic::AtomicBool::new(false);
    let done = std::sync::atomic::AtomicUsize::new(0);
    #[allow(clippy::unwrap_used)]
    let base = monte_carlo(&design, &reference, &options, &cancel, &done).unwrap();
    h.state_mut().set_tab(Tab::Exploration);
    h.state_mut().explore.tool = Tool::MonteCarlo;
    let mut group = c.benchmark_group("frame_montecarlo");
    for n in [10_000, 100_000] {
        let m = scaled(&base, n);
        // As the worker does: the view is built once with the result.
        let view = McView::new(&m);
        h.state_mut().tools.explore.mc = Some(m);
        h.state_mut().tools.explore.mc_view = Some(view);
        h.run_steps(2);
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| frame(&mut h));
        });
    }
    group.finish();
}

/// Frames while a 10 000-sample Monte Carlo runs (on every core but one), the Exploration
/// tab drawing its growing result: the partial views arrive from the worker every 0.2 s.
fn montecarlo_running(c: &mut Criterion) {
    use valve_designer::ui::panels::explore::{ExploreAction, ExploreRequest};
    let mut h = harness();
    h.state_mut().set_tab(Tab::Exploration);
    h.state_mut().explore.tool = Tool::MonteCarlo;
    h.state_mut()
        .queue(valve_designer::ui::Command::Explore(ExploreAction::Run(
            Box::new(ExploreRequest::MonteCarlo {
                samples: 10_000,
                seed: 1,
                tolerances: valve_designer::analysis::explore::montecarlo::default_tolerances(),
            }),
        )));
    for _ in 0..500 {
        h.step();
        if h.state().tools.explore.mc_growing.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(
        h.state().tools.explore.mc_growing.is_some(),
        "a partial view came"
    );
    c.bench_function("frame_montecarlo_running_10000", |b| {
        b.iter(|| frame(&mut h));
    });
    let shown = h
        .state()
        .tools
        .explore
        .mc_growing
        .as_ref()
        .map(|v| v.samples);
    assert!(
        h.state().tools.explore.running(),
        "the run was still going at the end of the measurement ({shown:?} samples shown)"
    );
}

fn bode(c: &mut Criterion) {
    let mut h = harness();
    h.state_mut().set_tab(Tab::Bode);
    h.state_mut().store.settings.closed_loop.amplitude_sweep = true;
    for small_base_mm in [0.7, 0.9, 0.8] {
        h.state_mut().store.design.slot.small_base_mm = small_base_mm;
        h.step();
        settle(&mut h);
        if small_base_mm != 0.8 {
            h.state_mut().queue(valve_designer::ui::Command::Pin);
        }
    }
    h.state_mut().queue(valve_designer::ui::Command::Pin);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().store.pins.len(), 3);
    assert!(h.state().closed_loop_result().is_some());
    c.bench_function("frame_bode_amplitude_sweep_3_pins", |b| {
        b.iter(|| frame(&mut h));
    });
}

fn test_bench(c: &mut Criterion) {
    let mut h = harness();
    let dir = std::env::temp_dir().join(format!("valve-frame-bench-{}", std::process::id()));
    #[allow(clippy::unwrap_used)]
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bench-400.csv");
    let servo = {
        #[allow(clippy::unwrap_used)]
        valve_designer::design::presets::load("measured-edges")
            .unwrap()
            .to_servo()
            .unwrap()
    };
    #[allow(clippy::unwrap_used)]
    let curves = valve_designer::analysis::statics::curves::static_curves(&servo, 400).unwrap();
    #[allow(clippy::unwrap_used)]
    std::fs::write(
        &path,
        valve_designer::export::csv::curves_to_csv(&curves).unwrap(),
    )
    .unwrap();
    h.state_mut().set_tab(Tab::TestBench);
    h.state_mut().load_measured_path(&path);
    h.run_steps(2);
    // The fit of the parameters ticked by default, as Run fit asks for it.
    let params = h
        .state()
        .bench
        .selected
        .iter()
        .filter(|(_, on)| *on)
        .map(|(p, _)| *p)
        .collect();
    h.state_mut().queue(valve_designer::ui::Command::Bench(
        valve_designer::ui::panels::test_bench::BenchAction::RunFit(
            params,
            valve_designer::analysis::bench::accuracy::BenchAccuracy::default(),
        ),
    ));
    h.step();
    settle(&mut h);
    assert!(h.state().tools.bench.fit.is_some(), "a fit result is shown");
    assert_eq!(
        h.state()
            .tools
            .bench
            .measured
            .as_ref()
            .map(|m| m.opening.len()),
        Some(400)
    );
    c.bench_function("frame_test_bench_400_rows_fit", |b| {
        b.iter(|| frame(&mut h));
    });
    let _ = std::fs::remove_dir_all(&dir);
}

fn redundancy(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame_redundancy");
    let mut h = harness();
    h.state_mut().set_tab(Tab::Redundancy);
    for (mode, _) in Mode::ALL {
        h.state_mut().store.settings.redundancy.mode = mode;
        h.step();
        settle(&mut h);
        group.bench_function(BenchmarkId::from_parameter(format!("{mode:?}")), |b| {
            b.iter(|| frame(&mut h));
        });
    }
    group.finish();
}

fn frame_doe(c: &mut Criterion) {
    use valve_designer::analysis::explore::doe::{Factor, Plan};
    let mut h = harness();
    let app = h.state_mut();
    app.set_tab(Tab::Exploration);
    app.explore.tool = Tool::Doe;
    app.explore.plan = Plan::FullFactorial;
    app.explore.factors = [
        (Param::SmallBaseMm, [0.6, 0.8, 1.0]),
        (Param::DiameterMm, [1.1, 1.15, 1.2]),
        (Param::ClearanceUm, [4.0, 6.0, 8.0]),
        (Param::Cq, [0.65, 0.7, 0.75]),
        (Param::Overlap(EdgeIndex::A), [15.0, 20.0, 25.0]),
        (Param::Overlap(EdgeIndex::B), [15.0, 20.0, 25.0]),
    ]
    .iter()
    .map(|(param, levels)| Factor {
        param: *param,
        levels: levels.to_vec(),
        discrete: false,
    })
    .collect();
    app.explore.level_text = vec![String::new(); 6];
    // What Run asks for with these forms.
    #[allow(clippy::unwrap_used)]
    let request = app.explore.request(&app.store.settings.limits).unwrap();
    app.queue(valve_designer::ui::Command::Explore(
        valve_designer::ui::panels::explore::ExploreAction::Run(Box::new(request)),
    ));
    h.step();
    settle(&mut h);
    assert_eq!(
        h.state().tools.explore.doe.as_ref().map(|d| d.runs.len()),
        Some(729)
    );
    c.bench_function("frame_doe_6x3", |b| {
        b.iter(|| frame(&mut h));
    });
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

fn frame_base_study(c: &mut Criterion) {
    let mut h = harness();
    h.state_mut().set_tab(Tab::Sweep);
    h.state_mut().run_sweep();
    for _ in 0..6000 {
        if h.state().tools.sweep.running.is_none() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    assert_eq!(
        h.state()
            .tools
            .sweep
            .last
            .as_ref()
            .map(|(_, s)| s.rows.len()),
        Some(17)
    );
    settle(&mut h);
    c.bench_function("frame_base_study_17", |b| b.iter(|| frame(&mut h)));
}

criterion_group! {
    name = benches;
    config = config();
    targets = idle, slider_change, montecarlo, montecarlo_running, bode, test_bench, redundancy, frame_doe, frame_base_study
}
criterion_main!(benches);
