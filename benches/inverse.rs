//! `inverse_slot_m3`: the inverse slot design (SPEC §14) with m = 3 equally spaced
//! segments on the default design against the shipped reference — goal ≤ 5 s on this
//! machine. The number of model evaluations is printed once.

// Bench code: a failed expect is a failed bench.
#![allow(clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::explore::inverse::{InverseOptions, inverse_slot};
use valve_designer::analysis::{Progress, SpecLimits};
use valve_designer::design::presets;

fn bench(c: &mut Criterion) {
    let design = presets::default_design();
    let reference = valve_designer::io::reference::default_reference();
    let options = InverseOptions::from_limits(&SpecLimits::default(), 3);
    let r = inverse_slot(&design, &reference, &options, &Progress::default()).expect("designs");
    println!(
        "inverse_slot_m3: {} model evaluations, worst |Δv| {:.2} mm/s (rectangle {:.2}, trapezoid {:.2})",
        r.evaluations,
        r.profile.worst_dv_mm_s,
        r.rectangle.worst_dv_mm_s,
        r.trapezoid.worst_dv_mm_s
    );
    let mut group = c.benchmark_group("inverse");
    group.sample_size(10);
    group.bench_function("inverse_slot_m3", |b| {
        b.iter(|| {
            inverse_slot(&design, &reference, &options, &Progress::default()).expect("designs")
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
