//! `frame`: egui CPU time of one window frame at 1600×1000 (layout + tessellation; no GPU
//! painting), idle and with a slider change (which includes the recompute), goal ≤ 8 ms;
//! and the exploration tab showing a 6-factor × 3-level DOE (729 runs), goal < 16 ms.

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

fn frame_doe(c: &mut Criterion) {
    use valve_designer::analysis::explore::doe::{Factor, Plan};
    use valve_designer::ui::Tab;
    use valve_designer::ui::panels::explore::Tool;
    let mut h = harness();
    let app = h.state_mut();
    app.set_tab(Tab::Exploration);
    app.explore.tool = Tool::Doe;
    app.explore.plan = Plan::FullFactorial;
    app.explore.factors = [
        ("slot.small_base_mm", [0.6, 0.8, 1.0]),
        ("restriction.diameter_mm", [1.1, 1.15, 1.2]),
        ("edges.diametral_clearance_um", [4.0, 6.0, 8.0]),
        ("flow.cq", [0.65, 0.7, 0.75]),
        ("edges.overlap_um[0]", [15.0, 20.0, 25.0]),
        ("edges.overlap_um[1]", [15.0, 20.0, 25.0]),
    ]
    .iter()
    .map(|(key, levels)| Factor {
        key: (*key).to_string(),
        levels: levels.to_vec(),
        discrete: false,
    })
    .collect();
    app.explore.level_text = vec![String::new(); 6];
    let wake: valve_designer::ui::worker::Wake = std::sync::Arc::new(|| {});
    let design = app.design.clone();
    let reference = std::sync::Arc::new(valve_designer::io::reference::default_reference());
    let template = valve_designer::analysis::dynamics::templates::Template::provisional_default();
    let closed_loop = valve_designer::analysis::closed_loop_options(&design);
    app.explore
        .start(&design, &reference, &template, &closed_loop, None, wake);
    while h.state().explore.running() {
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    assert_eq!(
        h.state().explore.doe.as_ref().map(|d| d.runs.len()),
        Some(729)
    );
    c.bench_function("frame_doe_6x3", |b| {
        b.iter(|| {
            h.step();
            let shapes = h.output().shapes.clone();
            h.ctx.tessellate(shapes, 1.0)
        });
    });
}

criterion_group!(benches, frame, frame_doe);
criterion_main!(benches);
