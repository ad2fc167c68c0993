//! `frame`: egui CPU time of one window frame at 1600×1000 (layout + tessellation; no GPU
//! painting), idle and with a slider change (which includes the recompute). Goal ≤ 8 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;
use valve_designer::ui::DesignerApp;

fn harness() -> egui_kittest::Harness<'static, DesignerApp> {
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .with_pixels_per_point(1.0)
        .with_max_steps(24)
        .with_accessibility_check(false)
        .build_eframe(|cc| {
            let mut app = DesignerApp::fresh(&cc.egui_ctx);
            app.compute_budget = Duration::from_secs(5);
            app
        });
    h.run_steps(4);
    h
}

fn frame(c: &mut Criterion) {
    let mut h = harness();
    c.bench_function("frame_idle", |b| {
        b.iter(|| {
            h.step();
            let shapes = h.output().shapes.clone();
            h.ctx.tessellate(shapes, 1.0)
        });
    });
    let mut h = harness();
    let mut k = 0u32;
    c.bench_function("frame_slider_change", |b| {
        b.iter(|| {
            k += 1;
            h.state_mut().design.slot.small_base_mm = if k.is_multiple_of(2) { 0.8 } else { 0.81 };
            h.step();
            let shapes = h.output().shapes.clone();
            h.ctx.tessellate(shapes, 1.0)
        });
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
