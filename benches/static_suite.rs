//! `static_suite`: flow gain + pressure gain + leakage + speed gain (both directions) at
//! 401 openings for the trapezoid preset, one thread (issue goal ≤ 1 ms median).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::presets;

fn static_suite(c: &mut Criterion) {
    #[allow(clippy::unwrap_used)]
    let servo = presets::load("trapezoid-a0.8").unwrap().to_servo().unwrap();
    c.bench_function("static_suite", |b| {
        b.iter(|| static_curves(black_box(&servo), 401));
    });
}

criterion_group!(benches, static_suite);
criterion_main!(benches);
