//! `redundancy`: every curve of the Redundancy tab for one design (tandem speed gain,
//! fight force against δ, both lost circuits, the seized main spool, cases 3 and 4) —
//! goal ≤ 10 ms so that the tab stays live while dragging.

// Bench code: a failed expect is a failed bench.
#![allow(clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::redundancy::{RedundancyOptions, redundancy};
use valve_designer::design::{BackupSection, presets};

fn bench(c: &mut Criterion) {
    let mut design = presets::default_design();
    design.backup = Some(BackupSection::default());
    let options = RedundancyOptions::default();
    c.bench_function("redundancy_tab", |b| {
        b.iter(|| redundancy(&design, &options).expect("computes"));
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
