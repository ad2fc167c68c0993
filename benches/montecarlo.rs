//! `montecarlo`: 10 000-sample tolerance Monte Carlo of the default design on both cores:
//! the static items only (issue goal ≤ 10 s) and `montecarlo_full`, every item of the
//! sheet — the closed-loop (small amplitude, Bode template) and redundancy items too
//! (issue goal ≤ 30 s).

use std::sync::atomic::{AtomicBool, AtomicUsize};

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::explore::montecarlo::{McOptions, monte_carlo};
use valve_designer::design::presets;
use valve_designer::io::reference::default_reference;

fn run(options: &McOptions) {
    let design = presets::default_design();
    let reference = default_reference();
    #[allow(clippy::unwrap_used)]
    monte_carlo(
        &design,
        &reference,
        options,
        &AtomicBool::new(false),
        &AtomicUsize::new(0),
    )
    .unwrap();
}

fn montecarlo(c: &mut Criterion) {
    let statics = McOptions {
        samples: 10_000,
        closed_loop: None,
        redundancy: false,
        ..McOptions::default()
    };
    let mut group = c.benchmark_group("montecarlo");
    group.sample_size(10);
    group.bench_function("10k_samples_statics", |b| b.iter(|| run(&statics)));
    group.finish();

    let full = McOptions {
        samples: 10_000,
        ..McOptions::default()
    };
    let mut group = c.benchmark_group("montecarlo_full");
    group.sample_size(10);
    group.bench_function("10k_samples", |b| b.iter(|| run(&full)));
    group.finish();
}

criterion_group!(benches, montecarlo);
criterion_main!(benches);
