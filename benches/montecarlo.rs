//! `montecarlo`: 10 000-sample tolerance Monte Carlo of the static suite and spec sheet
//! of the default design, both cores (issue goal ≤ 10 s).

use std::sync::atomic::{AtomicBool, AtomicUsize};

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::explore::montecarlo::{McOptions, monte_carlo};
use valve_designer::design::presets;
use valve_designer::io::reference::default_reference;

fn montecarlo(c: &mut Criterion) {
    let design = presets::default_design();
    let reference = default_reference();
    let options = McOptions {
        samples: 10_000,
        ..McOptions::default()
    };
    let mut group = c.benchmark_group("montecarlo");
    group.sample_size(10);
    group.bench_function("10k_samples", |b| {
        b.iter(|| {
            monte_carlo(
                &design,
                &reference,
                &options,
                &AtomicBool::new(false),
                &AtomicUsize::new(0),
            )
        });
    });
    group.finish();
}

criterion_group!(benches, montecarlo);
criterion_main!(benches);
