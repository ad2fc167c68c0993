//! `recompute`: everything the window recomputes after one slider change — static suite,
//! load/speed diagram, derived figures, mixability and spec sheet (issue goal ≤ 2 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use valve_designer::analysis::{AnalysisOptions, analyze};
use valve_designer::design::presets;
use valve_designer::io::reference::default_reference;

fn recompute(c: &mut Criterion) {
    #[allow(clippy::unwrap_used)]
    let servo = presets::default_design().to_servo().unwrap();
    let reference = default_reference();
    let options = AnalysisOptions::default();
    c.bench_function("recompute", |b| {
        b.iter(|| analyze(black_box(&servo), Some(25.0), Some(&reference), &options));
    });
}

criterion_group!(benches, recompute);
criterion_main!(benches);
