//! *Save plot as PNG / SVG* on every plot of the window (SPEC §19): each test opens a
//! tab, clicks the plot's *Save …* button, then *Save plot as SVG…* (or PNG), answers the
//! in-window dialog, parses the SVG and checks that its series hold the plotted numbers
//! (the results' own, within 1e-9), and that a PNG is a PNG of the plot's size.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::too_many_lines)]

mod common;

use common::click;
use common::plot_files::{Saved, png_of_size, read_svg, same_points, save, series, svg_size, zip};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use valve_designer::ui::{DesignerApp, Tab};

type H = Harness<'static, DesignerApp>;

/// The window with its dialogs in a throw-away folder.
fn window(setup: impl FnOnce(&mut DesignerApp) + 'static) -> (H, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().to_path_buf();
    let h = common::harness_with(move |app| {
        app.dialogs.last_folder = Some(folder);
        setup(app);
    });
    (h, dir)
}

fn tab(h: &mut H, tab: Tab) {
    h.state_mut().store.settings.tab = tab;
    h.run();
}

#[test]
fn static_plots_save_their_curves() {
    let (mut h, _dir) = window(|_| {});
    let (analysis, design_name) = {
        let r = h.state().store.results.as_ref().unwrap();
        (r.analysis.clone(), r.design.name.clone())
    };
    let c = &analysis.curves;
    tab(&mut h, Tab::SpeedGain);
    let svg = save(&mut h, "Save speed gain…", "SVG");
    let saved = read_svg(&svg);
    let name = format!("speed gain: {design_name}");
    same_points(
        series(&saved, &name),
        &zip(&c.opening_pct, c.speed_m_s.iter().map(|v| v * 1e3)),
    );
    assert!(
        saved.iter().any(|s| s.name.starts_with("reference (")),
        "the reference is saved"
    );
    let png = save(&mut h, "Save speed gain…", "PNG");
    png_of_size(&png, svg_size(&svg));

    tab(&mut h, Tab::FlowGain);
    let saved = read_svg(&save(&mut h, "Save flow gain…", "SVG"));
    same_points(
        series(&saved, "flow gain (ports shorted)"),
        &zip(&c.opening_pct, c.load_flow_m3_s.iter().map(|q| q * 6e4)),
    );

    tab(&mut h, Tab::PressureGain);
    let saved = read_svg(&save(&mut h, "Save pressure gain…", "SVG"));
    same_points(
        series(&saved, "P1 (chamber 1)"),
        &zip(&c.opening_pct, c.p1_pa.iter().map(|p| p / 1e5)),
    );
    same_points(
        series(&saved, "P2 (chamber 2)"),
        &zip(&c.opening_pct, c.p2_pa.iter().map(|p| p / 1e5)),
    );

    tab(&mut h, Tab::Leakage);
    let saved = read_svg(&save(&mut h, "Save leakage…", "SVG"));
    same_points(
        series(&saved, "leakage (ports blocked)"),
        &zip(&c.opening_pct, c.leakage_m3_s.iter().map(|q| q * 6e4)),
    );

    tab(&mut h, Tab::LoadSpeed);
    let saved = read_svg(&save(&mut h, "Save load/speed…", "SVG"));
    let ls = &analysis.load_speed;
    let loads: Vec<f64> = ls.load_n.iter().map(|f| f / 10.0).collect();
    same_points(
        series(&saved, "extension, X = +x_max"),
        &zip(&loads, ls.speed_extension_m_s.iter().map(|v| v * 1e3)),
    );
    same_points(
        series(&saved, "retraction, X = −x_max"),
        &zip(&loads, ls.speed_retraction_m_s.iter().map(|v| v * 1e3)),
    );
}

#[test]
fn closed_loop_plots_save_their_curves() {
    let (mut h, _dir) = window(|_| {});
    let name = h.state().store.design.name.clone();
    let out = h.state().tools.closed_loop.current().unwrap().clone();
    tab(&mut h, Tab::Bode);
    let gain: Vec<[f64; 2]> = out
        .main
        .points
        .iter()
        .map(|p| [p.freq_hz, p.gain_db])
        .collect();
    let phase: Vec<[f64; 2]> = out
        .main
        .points
        .iter()
        .map(|p| [p.freq_hz, p.phase_deg])
        .collect();
    let svg = save(&mut h, "Save Bode gain…", "SVG");
    same_points(series(&read_svg(&svg), &format!("design: {name}")), &gain);
    let png = save(&mut h, "Save Bode gain…", "PNG");
    png_of_size(&png, svg_size(&svg));
    let saved = read_svg(&save(&mut h, "Save Bode phase…", "SVG"));
    same_points(series(&saved, &format!("design: {name}")), &phase);
    assert!(
        saved.iter().any(|s| s.name.starts_with("template: ")),
        "the template is saved"
    );

    tab(&mut h, Tab::TimeResponse);
    let tr = out.time.as_ref().unwrap();
    let body: Vec<[f64; 2]> = tr.samples.iter().map(|s| [s.t_s, s.body_m * 1e3]).collect();
    let opening: Vec<[f64; 2]> = tr
        .samples
        .iter()
        .map(|s| [s.t_s, s.opening_m * 1e3])
        .collect();
    let saved = read_svg(&save(&mut h, "Save position…", "SVG"));
    same_points(series(&saved, "body position y"), &body);
    let saved = read_svg(&save(&mut h, "Save spool opening…", "SVG"));
    same_points(series(&saved, "spool opening X"), &opening);

    tab(&mut h, Tab::Reachable);
    let max = h
        .state()
        .store
        .results
        .as_ref()
        .unwrap()
        .current_reachable()
        .unwrap()
        .max
        .clone();
    let svg = save(&mut h, "Save reachable domain…", "SVG");
    same_points(
        series(&read_svg(&svg), "reachable (least upper limit)"),
        &max,
    );
    let png = save(&mut h, "Save reachable domain…", "PNG");
    png_of_size(&png, svg_size(&svg));
}

#[test]
fn redundancy_and_sweep_plots_save_their_curves() {
    let (mut h, _dir) = window(|app| {
        app.store.settings.sweep.sweep.steps = 5;
    });
    tab(&mut h, Tab::Redundancy);
    common::run_until(&mut h, 60, |app| {
        app.store
            .results
            .as_ref()
            .is_some_and(|r| r.current_redundancy().is_some())
    });
    let r = h
        .state()
        .store
        .results
        .as_ref()
        .unwrap()
        .current_redundancy()
        .unwrap()
        .clone();
    let mm_s = |x: &[f64], v: &[f64]| -> Vec<[f64; 2]> {
        x.iter().zip(v).map(|(a, s)| [*a, s * 1e3]).collect()
    };
    let svg = save(&mut h, "Save tandem speed…", "SVG");
    let saved = read_svg(&svg);
    same_points(
        series(&saved, "one body alone"),
        &mm_s(&r.opening_pct, &r.single_speed_m_s),
    );
    let png = save(&mut h, "Save tandem speed…", "PNG");
    png_of_size(&png, svg_size(&svg));
    let saved = read_svg(&save(&mut h, "Save fight force…", "SVG"));
    let fight: Vec<[f64; 2]> = r.fight_curve.iter().map(|(d, f)| [d * 1e6, *f]).collect();
    same_points(series(&saved, "fight force, rod at rest"), &fight);
    click(&mut h, "body 1 lost");
    let saved = read_svg(&save(&mut h, "Save lost-circuit speed…", "SVG"));
    same_points(
        series(&saved, "body 1 lost: body 2 drives"),
        &mm_s(&r.lost[0].curves.opening_pct, &r.lost[0].curves.speed_m_s),
    );
    let saved = read_svg(&save(&mut h, "Save lost-circuit load/speed…", "SVG"));
    let ls = &r.lost[0].load_speed;
    let loads: Vec<f64> = ls.load_n.iter().map(|f| f / 10.0).collect();
    same_points(
        series(&saved, "extension, X = +x_max"),
        &mm_s(&loads, &ls.speed_extension_m_s),
    );
    click(&mut h, "main spool seized");
    common::run_until(&mut h, 60, |app| {
        app.store
            .results
            .as_ref()
            .is_some_and(|r| r.current_redundancy().is_some())
    });
    let saved = read_svg(&save(&mut h, "Save seized speed…", "SVG"));
    assert!(
        saved
            .iter()
            .any(|s| s.name.starts_with("degraded, seized at")),
        "the degraded speed gain is saved"
    );

    tab(&mut h, Tab::Sweep);
    click(&mut h, "Run sweep");
    common::run_until(&mut h, 120, |app| app.tools.sweep.running.is_none());
    let study = h.state().tools.sweep.last.as_ref().unwrap().1.clone();
    let saved = read_svg(&save(&mut h, "Save speed gains…", "SVG"));
    let k = study.rows.len() / 2;
    let row = &study.rows[k];
    let drawn: Vec<&Saved> = saved
        .iter()
        .filter(|s| s.points.first().map(|p| p[0]) == row.opening_pct.first().copied())
        .collect();
    assert!(
        drawn.iter().any(|s| {
            s.points.len() == row.speed_mm_s.len()
                && s.points
                    .iter()
                    .zip(&row.speed_mm_s)
                    .all(|(p, v)| (p[1] - v).abs() <= 1e-9)
        }),
        "the middle base's speed gain is saved"
    );
    let saved = read_svg(&save(&mut h, "Save criterion…", "SVG"));
    let worst: Vec<[f64; 2]> = study
        .rows
        .iter()
        .map(|r| [r.small_base_mm, r.worst_dv_mm_s])
        .collect();
    same_points(&saved[0], &worst);
}

#[test]
fn exploration_compare_and_stability_plots_save_their_curves() {
    let (mut h, _dir) = window(|_| {});
    // The design of experiments (its default 9 runs): the desirability curve and map.
    tab(&mut h, Tab::Exploration);
    click(&mut h, "Design of experiments");
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    let d = h.state().tools.explore.doe.clone().unwrap();
    let saved = read_svg(&save(&mut h, "Save desirability curve…", "SVG"));
    same_points(series(&saved, "D"), &d.level_curves[0][0].points);
    let svg = save(&mut h, "Save desirability map…", "SVG");
    let saved = read_svg(&svg);
    let o = d.optimum.clone().unwrap();
    same_points(series(&saved, "optimum"), &[[o.values[0], o.values[1]]]);
    let cells: usize = saved
        .iter()
        .filter(|s| s.name.starts_with("D "))
        .map(|s| s.points.len())
        .sum();
    assert_eq!(
        cells,
        d.contour.as_ref().unwrap().len(),
        "every cell of the map"
    );
    let png = save(&mut h, "Save desirability map…", "PNG");
    png_of_size(&png, svg_size(&svg));

    // Compare with a pin of the design after an edit.
    click(&mut h, "Pin design");
    let mut edited = h.state().store.design.clone();
    edited.edges.overlap_um[0] = 25.0;
    h.state_mut().load_design(edited, "edited");
    h.run();
    tab(&mut h, Tab::Compare);
    let pin = format!("pin: {}", h.state().store.pins[0].name);
    click(&mut h, &pin);
    common::run_until(&mut h, 60, |app| app.tools.compare.running.is_none());
    let view = h.state().tools.compare.last.as_ref().unwrap().1.clone();
    let saved = read_svg(&save(&mut h, "Save A and B…", "SVG"));
    same_points(
        series(&saved, &format!("A: {}", view.report.a.design)),
        &view.speeds[0],
    );
    same_points(
        series(&saved, &format!("B: {}", view.report.b.design)),
        &view.speeds[1],
    );
    let saved = read_svg(&save(&mut h, "Save B − A…", "SVG"));
    same_points(series(&saved, "speed gain B − A"), &view.speed_difference);

    // One stability run.
    let mut one = h.state().store.design.clone();
    one.stability = Some(valve_designer::design::StabilitySection {
        anchorage_factors: vec![1.0],
        mass_factors: vec![1.0],
        load_fractions: vec![0.0],
        hold_s: 0.5,
        cases: vec![valve_designer::design::CaseSection {
            name: "probe step".into(),
            input: valve_designer::design::CaseInput::Step {
                amplitude_mm: 1.0,
                rise_s: 1e-3,
            },
        }],
    });
    h.state_mut().load_design(one, "one run");
    h.run();
    tab(&mut h, Tab::Stability);
    click(&mut h, "Run the stability matrix");
    common::run_until(&mut h, 60, |app| app.tools.stability.running.is_none());
    click(&mut h, "probe step");
    let view = h.state().tools.stability.last.as_ref().unwrap().1.clone();
    let saved = read_svg(&save(&mut h, "Save stability trace…", "SVG"));
    same_points(series(&saved, "rod position y"), &view.traces[0].0[1]);
}

#[test]
fn bench_and_exploration_tools_plots_save_their_curves() {
    let (mut h, _dir) = window(|_| {});
    // The force at the input lever, in the Flow gain tab.
    tab(&mut h, Tab::FlowGain);
    let l = {
        let r = h.state().store.results.as_ref().unwrap();
        r.analysis.figures.input_load.clone().unwrap()
    };
    let x_max = l.opening_m.last().unwrap().abs();
    let pct: Vec<f64> = l.opening_m.iter().map(|x| 100.0 * x / x_max).collect();
    let saved = read_svg(&save(&mut h, "Save input load…", "SVG"));
    same_points(
        series(&saved, "body 1 lost"),
        &zip(&pct, l.lost_n[0].iter().copied()),
    );

    // The grinding campaign.
    tab(&mut h, Tab::TestBench);
    click(&mut h, "Simulate the grinding campaign");
    common::run_until(&mut h, 30, |app| !app.tools.bench.simulating());
    let c = h
        .state()
        .tools
        .bench
        .campaign
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .clone();
    let saved = read_svg(&save(&mut h, "Save campaign…", "SVG"));
    let tests: Vec<[f64; 2]> = c
        .sweep
        .iter()
        .map(|p| [p.margin_um, p.tests_per_valve_mean])
        .collect();
    same_points(series(&saved, "tests per valve (mean)"), &tests);

    // The inverse slot design, equally spaced vertices.
    tab(&mut h, Tab::Exploration);
    click(&mut h, "Inverse slot design");
    click(&mut h, "Run");
    common::run_until(&mut h, 60, |app| !app.tools.explore.running());
    let (opening_pct, trapezoid) = {
        let o = h.state().tools.explore.inverse.as_ref().unwrap();
        (o.opening_pct.clone(), o.speeds_m_s[1].clone())
    };
    let saved = read_svg(&save(&mut h, "Save inverse design…", "SVG"));
    same_points(
        series(&saved, "trapezoid"),
        &zip(&opening_pct, trapezoid.iter().map(|v| v * 1e3)),
    );
}

/// The Monte Carlo tool opened, set to 40 samples with a Bode of 5 points (a short run).
fn small_monte_carlo(h: &mut H) {
    tab(h, Tab::Bode);
    h.get_by_label("points").set_value_accesskit(5.0);
    h.run();
    tab(h, Tab::Exploration);
    click(h, "Tolerance Monte Carlo");
    h.get_by_label("samples").set_value_accesskit(40.0);
    h.run();
}

#[test]
fn monte_carlo_histograms_save_their_bars() {
    let (mut h, _dir) = window(|_| {});
    small_monte_carlo(&mut h);
    click(&mut h, "Run");
    common::run_until(&mut h, 120, |app| !app.tools.explore.running());
    let mc = h.state().tools.explore.mc.clone().unwrap();
    // The first item's histogram, by its button.
    let label = {
        h.query_all(egui_kittest::kittest::By::new().predicate(|n| {
            n.label().is_some_and(|l| {
                l.starts_with("Save ") && l.ends_with('…') && !l.starts_with("Save tolerances")
            })
        }))
        .find_map(|n| n.accesskit_node().label())
        .expect("a histogram's Save button")
    };
    let svg = save(&mut h, &label, "SVG");
    let saved = read_svg(&svg);
    let name = label
        .strip_prefix("Save ")
        .and_then(|l| l.strip_suffix('…'))
        .unwrap();
    let k = mc.items.iter().position(|i| i.text == name).unwrap();
    let (pass, computed) = mc.pass_count(k);
    // A bar's top is its base + its count, twice (its two sides) on the way back.
    let count = |s: &str| -> f64 {
        saved
            .iter()
            .filter(|x| x.name == s)
            .map(|x| {
                let n = x.points.len() / 2;
                x.points[..n]
                    .iter()
                    .zip(x.points[n..].iter().rev())
                    .map(|(lo, hi)| hi[1] - lo[1])
                    .sum::<f64>()
                    / 2.0
            })
            .sum()
    };
    #[allow(clippy::cast_precision_loss)]
    let (pass, fail) = (pass as f64, (computed - pass) as f64);
    assert!(
        (count("pass") - pass).abs() < 1e-9,
        "{} vs {pass}",
        count("pass")
    );
    assert!(
        (count("fail") - fail).abs() < 1e-9,
        "{} vs {fail}",
        count("fail")
    );
    let png = save(&mut h, &label, "PNG");
    png_of_size(&png, svg_size(&svg));
    // An item without limits to draw has a pass/fail bar: pass from 0, fail after it.
    let k = (0..mc.items.len())
        .find(|&k| mc.items[k].bounds.is_none() && mc.pass_count(k).1 > 0)
        .expect("an item drawn as a pass/fail bar");
    let (pass, computed) = mc.pass_count(k);
    let saved = read_svg(&save(&mut h, &format!("Save {}…", mc.items[k].text), "SVG"));
    let span = |s: &Saved| {
        let xs = s.points.iter().map(|p| p[0]);
        (
            xs.clone().fold(f64::INFINITY, f64::min),
            xs.fold(0.0, f64::max),
        )
    };
    #[allow(clippy::cast_precision_loss)]
    let (pass, all) = (pass as f64, computed as f64);
    assert_eq!(span(series(&saved, &format!("pass {pass}"))), (0.0, pass));
    assert_eq!(
        span(series(&saved, &format!("fail {}", all - pass))),
        (pass, all)
    );
}

/// The window with the shipped examples copied into its dialogs' folder.
fn window_with_examples(names: &[&str]) -> (H, tempfile::TempDir) {
    let (h, dir) = window(|_| {});
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in names {
        std::fs::copy(examples.join(name), dir.path().join(name)).unwrap();
    }
    (h, dir)
}

#[test]
fn test_bench_plots_save_their_curves() {
    let (mut h, _dir) = window_with_examples(&[
        "bench.csv",
        "flow_test.csv",
        "servo_bench.csv",
        "servo_step.csv",
    ]);
    tab(&mut h, Tab::TestBench);
    let x_max_mm = h.state().store.design.stroke.x_max_mm;
    let pct = |x_m: f64| 100.0 * x_m / (x_max_mm * 1e-3);

    // The grinding method's sensitivity (its spinner repaints while it runs).
    common::find(&h, "Grinding sensitivity").scroll_to_me();
    h.run();
    common::find(&h, "Grinding sensitivity").click();
    h.step();
    common::run_until(&mut h, 60, |app| !app.tools.bench.studying_sensitivity());
    let s = h
        .state()
        .tools
        .bench
        .sensitivity
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .1
        .clone();
    let c = s.calibration_clearance_um;
    let saved = read_svg(&save(&mut h, "Save sensitivity…", "SVG"));
    let ab: Vec<[f64; 2]> = s
        .at_clearance(c)
        .iter()
        .map(|q| [q.radius_um, q.error_um[0]])
        .collect();
    same_points(
        series(&saved, &format!("a+b, clearance {c:.1} µm (the design's)")),
        &ab,
    );

    // The measured curves: the asymptotic method's measured pressures, the fit's residuals.
    click(&mut h, "Load measured CSV…");
    common::pick_file(&mut h, "Measured test-bench curves", "bench.csv");
    let m = h.state().tools.bench.measured.clone().unwrap();
    let x = m.opening_m(x_max_mm * 1e-3);
    let saved = read_svg(&save(&mut h, "Save asymptotes…", "SVG"));
    let p1: Vec<[f64; 2]> = x
        .iter()
        .zip(m.p1_pa.as_ref().unwrap())
        .map(|(x, p)| [pct(*x), p / 1e5])
        .collect();
    same_points(series(&saved, "P1 measured"), &p1);
    click(&mut h, "Run fit");
    common::run_until(&mut h, 60, |app| !app.tools.bench.fitting());
    let r = h.state().tools.bench.fit.clone().unwrap().1;
    let saved = read_svg(&save(&mut h, "Save residuals…", "SVG"));
    for (q, pts) in &r.residuals {
        let expected: Vec<[f64; 2]> = pts.iter().map(|(x, v)| [pct(*x), *v]).collect();
        same_points(
            series(&saved, &format!("{} after the fit", q.label())),
            &expected,
        );
    }

    // The speed gain predicted from a valve flow test (E16).
    click(&mut h, "Speed gain from flow test…");
    common::pick_file(&mut h, "Valve flow-gain test", "flow_test.csv");
    let p = h
        .state()
        .tools
        .flow_test
        .result
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .clone();
    let saved = read_svg(&save(&mut h, "Save speed from flow…", "SVG"));
    same_points(
        series(&saved, "predicted from the flow test (E16)"),
        &zip(&p.opening_pct, p.speed_m_s.iter().map(|v| v * 1e3)),
    );

    // The servo bench: speeds and the time response, measured and fitted.
    click(&mut h, "Servo bench (servo-level model update)");
    click(&mut h, "Load servo speeds CSV…");
    common::pick_file(&mut h, "Servo-bench speeds", "servo_bench.csv");
    click(&mut h, "Load time response CSV…");
    common::pick_file(&mut h, "Servo-bench time response", "servo_step.csv");
    click(&mut h, "Fit servo");
    common::run_until(&mut h, 120, |app| {
        app.tools.servo_bench.tool.running.is_none()
    });
    let view = h.state().tools.servo_bench.tool.last.clone().unwrap().1;
    let saved = read_svg(&save(&mut h, "Save servo speeds…", "SVG"));
    assert!(view.speeds.len() > 1, "one series per load");
    for s in &view.speeds {
        same_points(
            series(&saved, &format!("{} measured", s.label)),
            &s.measured,
        );
        same_points(series(&saved, &format!("{} model", s.label)), &s.model);
    }
    let response = view.response.unwrap();
    let saved = read_svg(&save(&mut h, "Save servo response…", "SVG"));
    same_points(series(&saved, "rod measured"), &response.measured);
    same_points(series(&saved, "rod model"), &response.model);
}

#[test]
fn chamber_pressures_and_the_picks_bode_save_their_curves() {
    // The dynamic model's chamber pressures in the Time response tab.
    let (mut h, _dir) = window(|_| {});
    for section in ["Slot", "Edges", "Restriction", "Closed loop"] {
        click(&mut h, section);
    }
    click(&mut h, "dynamic");
    common::settle(&mut h);
    tab(&mut h, Tab::TimeResponse);
    let tr = h
        .state()
        .tools
        .closed_loop
        .current()
        .unwrap()
        .time
        .clone()
        .unwrap();
    assert!(tr.samples[0].has_pressures, "the dynamic model");
    let saved = read_svg(&save(&mut h, "Save chamber pressures…", "SVG"));
    let p1: Vec<[f64; 2]> = tr.samples.iter().map(|s| [s.t_s, s.p1_pa / 1e5]).collect();
    same_points(series(&saved, "P1 (chamber 1)"), &p1);

    // The base study's picks, their Bode gain and phase.
    let (mut h, _dir) = window(|app| {
        app.store.settings.sweep.sweep.steps = 5;
    });
    tab(&mut h, Tab::Sweep);
    click(&mut h, "Run sweep");
    common::run_until(&mut h, 120, |app| app.tools.sweep.running.is_none());
    let study = h.state().tools.sweep.last.as_ref().unwrap().1.clone();
    let row = &study.rows[study.control.row.expect("a control pick")];
    let points = &row.closed_loop.as_ref().unwrap().points;
    let name = format!("control pick: a = {:.3} mm", row.small_base_mm);
    let saved = read_svg(&save(&mut h, "Save picks' gain…", "SVG"));
    let gain: Vec<[f64; 2]> = points.iter().map(|p| [p.freq_hz, p.gain_db]).collect();
    same_points(series(&saved, &name), &gain);
    let saved = read_svg(&save(&mut h, "Save picks' phase…", "SVG"));
    let phase: Vec<[f64; 2]> = points.iter().map(|p| [p.freq_hz, p.phase_deg]).collect();
    same_points(series(&saved, &name), &phase);
}

#[test]
fn the_allocations_cost_yield_curve_saves_its_points() {
    // A design that passes the sheet (the shipped 6 µm overlaps): its targets are reachable.
    let (mut h, _dir) = window(|_| {});
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/overlaps_6um.toml");
    let d = valve_designer::design::Design::from_toml_str(&std::fs::read_to_string(path).unwrap())
        .unwrap();
    h.state_mut().load_design(d, "overlaps_6um.toml");
    h.run();
    common::settle(&mut h);
    small_monte_carlo(&mut h);
    common::find(&h, "Allocate tolerances").scroll_to_me();
    h.run();
    common::find(&h, "Allocate tolerances").click();
    h.step();
    common::run_until(&mut h, 600, |app| !app.tools.explore.running());
    let a = h.state().tools.explore.allocation.clone().unwrap();
    let saved = read_svg(&save(&mut h, "Save cost–yield…", "SVG"));
    let feasible: Vec<[f64; 2]> = a
        .curve
        .iter()
        .filter(|p| p.feasible)
        .map(|p| [p.target_yield_pct, p.cost])
        .collect();
    assert!(!feasible.is_empty(), "{:?}", a.curve);
    same_points(series(&saved, "cost–yield curve"), &feasible);
}
