//! `cancel`: how long a running worker computation takes to stop after Cancel (issue goal:
//! within 100 ms) — the trapezoid optimiser with its Bode constraint, the model fit with
//! every parameter, and the Monte Carlo. Each iteration starts the computation on a thread,
//! lets it run 30 ms, asks for the cancel and times only the wait for the thread to end.

// Bench code: a failed expect is a failed bench.
#![allow(clippy::expect_used)]

use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::Progress;
use valve_designer::analysis::bench::fit::{FitParam, fit};
use valve_designer::analysis::bench::measured::{MeasuredData, OpeningUnit};
use valve_designer::analysis::dynamics::templates::Template;
use valve_designer::analysis::explore::montecarlo::{McOptions, monte_carlo};
use valve_designer::analysis::explore::predesign::optimize_trapezoid;
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::presets;
use valve_designer::io::reference::default_reference;
use valve_designer::numerics::lm::LmOptions;

/// Time from the cancel request to the end of `work`, which runs on its own thread.
fn latency(work: impl FnOnce(&Progress) + Send + 'static) -> Duration {
    let progress = Arc::new(Progress::default());
    let p = progress.clone();
    let handle = thread::spawn(move || work(&p));
    thread::sleep(Duration::from_millis(30));
    let start = Instant::now();
    progress.request_cancel();
    handle.join().expect("the computation ends");
    start.elapsed()
}

fn measured() -> MeasuredData {
    let truth = presets::load("measured-edges").expect("preset");
    let c = static_curves(&truth.to_servo().expect("valid"), 401).expect("curves");
    MeasuredData {
        name: "bench".into(),
        opening: c.opening_pct.clone(),
        opening_unit: Some(OpeningUnit::Pct),
        flow_m3_s: Some(c.load_flow_m3_s.clone()),
        p1_pa: Some(c.p1_pa.clone()),
        p2_pa: Some(c.p2_pa.clone()),
        leakage_m3_s: Some(c.leakage_m3_s.clone()),
        speed_m_s: None,
    }
}

/// Criterion's custom timing: the sum of `iters` cancel latencies of `work`.
fn sum_of(iters: u64, work: impl Fn() -> Box<dyn FnOnce(&Progress) + Send + 'static>) -> Duration {
    (0..iters).map(|_| latency(work())).sum()
}

fn cancel(c: &mut Criterion) {
    let mut group = c.benchmark_group("cancel");
    group.sample_size(10);
    group.bench_function("optimiser_with_bode", |b| {
        b.iter_custom(|iters| {
            sum_of(iters, || {
                Box::new(|p| {
                    let d = presets::default_design();
                    let r = default_reference();
                    let t = Template::provisional_default();
                    let _ = optimize_trapezoid(&d, &r, (0.09, 0.13), Some(&t), 300, p);
                })
            })
        });
    });
    let m = measured();
    group.bench_function("fit_every_parameter", |b| {
        b.iter_custom(|iters| {
            sum_of(iters, || {
                let m = m.clone();
                Box::new(move |p| {
                    let d = presets::default_design();
                    let _ = fit(
                        &d,
                        &m,
                        &FitParam::ALL,
                        &LmOptions::default(),
                        &valve_designer::analysis::bench::accuracy::BenchAccuracy::default(),
                        p,
                    );
                })
            })
        });
    });
    group.bench_function("montecarlo_100k", |b| {
        b.iter_custom(|iters| {
            sum_of(iters, || {
                Box::new(|p| {
                    let d = presets::default_design();
                    let r = default_reference();
                    let o = McOptions {
                        samples: 100_000,
                        ..McOptions::default()
                    };
                    let _ = monte_carlo(&d, &r, &o, &p.cancel, &p.done);
                })
            })
        });
    });
    group.finish();
}

criterion_group!(benches, cancel);
criterion_main!(benches);
