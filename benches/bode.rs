//! `bode`: the 21-frequency transferometer sweep of the default design, quasi-static
//! (goal ≤ 30 ms) and dynamic (issue 14 goal ≤ 45 ms, ≥ 18× Hopsan's 0.83 s),
//! frequencies spread over the cores.

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use valve_designer::analysis::dynamics::bode::{RunOptions, bode_sweep, default_freqs_hz};
use valve_designer::design::presets;
use valve_designer::model::closed_loop::{ClosedLoop, Dynamics, ModelKind};

fn bode(c: &mut Criterion) {
    #[allow(clippy::unwrap_used)]
    let servo = presets::default_design().to_servo().unwrap();
    let freqs = default_freqs_hz();
    let cancel = AtomicBool::new(false);
    let mut group = c.benchmark_group("bode_sweep");
    group.sample_size(10);
    for (name, kind) in [
        ("quasi_static", ModelKind::QuasiStatic),
        ("dynamic", ModelKind::Dynamic),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                // The model is built per design: tabulating v(X) is part of the cost.
                #[allow(clippy::unwrap_used)]
                let model = ClosedLoop::new(&servo, kind, Dynamics::default()).unwrap();
                bode_sweep(
                    &model,
                    &freqs,
                    1e-3,
                    &RunOptions::default(),
                    &cancel,
                    &|_, _| {},
                )
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bode);
criterion_main!(benches);
