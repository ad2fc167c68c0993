//! Every reader under fuzzing: random bytes, truncations and mutated valid files go into
//! the design TOML, measured CSV, reference CSV, template TOML and CSV, flow-test CSV,
//! DOE results, spec limits and the saved session. Each must return an error or a valid
//! value — never panic, never a value with a NaN in it. The case counts (≥ 100 000 per
//! reader in all, in release) are set by `FUZZ_CASES` (default 12 500 per strategy, eight
//! strategies per reader).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use valve_designer::analysis::ReferenceKind;
use valve_designer::design::{Design, presets};

/// Cases per strategy.
fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(12_500)
}

/// One mutation of a text.
#[derive(Clone, Debug)]
enum Mutation {
    /// Cut at a fraction of the length.
    Truncate(f64),
    /// Replace the byte at a fraction of the length.
    Flip(f64, u8),
    /// Insert text at a fraction of the length.
    Insert(f64, String),
    /// Remove a span.
    Delete(f64, f64),
    /// Repeat a line.
    DuplicateLine(f64),
    /// Swap two lines.
    SwapLines(f64, f64),
    /// Replace a number with another token.
    Number(f64, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let token = prop_oneof![
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-1e308".to_string()),
        Just("1e400".to_string()),
        Just(String::new()),
        Just("\"x\"".to_string()),
        Just("[".to_string()),
        Just(",,".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("999999".to_string()),
        "[ -~]{0,8}",
    ];
    prop_oneof![
        (0.0..1.0f64).prop_map(Mutation::Truncate),
        (0.0..1.0f64, any::<u8>()).prop_map(|(at, b)| Mutation::Flip(at, b)),
        (0.0..1.0f64, "[ -~\n\u{e9}\u{b5}]{0,12}").prop_map(|(at, s)| Mutation::Insert(at, s)),
        (0.0..1.0f64, 0.0..0.2f64).prop_map(|(at, n)| Mutation::Delete(at, n)),
        (0.0..1.0f64).prop_map(Mutation::DuplicateLine),
        (0.0..1.0f64, 0.0..1.0f64).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (0.0..1.0f64, token).prop_map(|(at, t)| Mutation::Number(at, t)),
    ]
}

fn at(len: usize, f: f64) -> usize {
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )]
    let k = (f * len as f64) as usize;
    k.min(len)
}

/// Applies mutations to the bytes of `text` (the result read as lossy UTF-8, as a file
/// read with a wrong encoding would be refused by `read_to_string`; the readers take text).
fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let n = bytes.len();
        match m {
            Mutation::Truncate(f) => bytes.truncate(at(n, *f)),
            Mutation::Flip(f, b) => {
                if n > 0 {
                    let k = at(n - 1, *f);
                    bytes[k] = *b;
                }
            }
            Mutation::Insert(f, s) => {
                let k = at(n, *f);
                bytes.splice(k..k, s.bytes());
            }
            Mutation::Delete(f, len) => {
                let k = at(n, *f);
                let e = (k + at(n, *len)).min(n);
                bytes.drain(k..e);
            }
            Mutation::DuplicateLine(f) | Mutation::SwapLines(f, _) | Mutation::Number(f, _) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                if lines.is_empty() {
                    continue;
                }
                let k = at(lines.len() - 1, *f);
                match m {
                    Mutation::DuplicateLine(_) => {
                        let l = lines[k].clone();
                        lines.insert(k, l);
                    }
                    Mutation::SwapLines(_, g) => {
                        let j = at(lines.len() - 1, *g);
                        lines.swap(k, j);
                    }
                    Mutation::Number(_, token) => {
                        // The first number-looking token of the line.
                        let line = &lines[k];
                        if let Some(start) = line.find(|c: char| c.is_ascii_digit() || c == '-') {
                            let end = line[start..]
                                .find(|c: char| {
                                    !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e')
                                })
                                .map_or(line.len(), |e| start + e);
                            lines[k] = format!("{}{token}{}", &line[..start], &line[end..]);
                        }
                    }
                    _ => {}
                }
                bytes = lines.join("\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Runs [`fuzz_n`] with the default case count.
fn fuzz(name: &str, seed: &str, check: impl Fn(&str)) {
    fuzz_n(name, seed, cases(), check);
}

/// Runs `check` on mutated versions of `seed` (1, 2, 4 and 8 mutations), on random
/// printable text, random bytes, and the seed cut at every length class.
fn fuzz_n(name: &str, seed: &str, cases: u32, check: impl Fn(&str)) {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    for depth in [1usize, 2, 4, 8] {
        let mut runner = TestRunner::new(config.clone());
        runner
            .run(&prop::collection::vec(mutation(), 1..=depth), |m| {
                check(&apply(seed, &m));
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{name}, {depth} mutations: {e}"));
    }
    let mut runner = TestRunner::new(config.clone());
    runner
        .run(&"[ -~\n\t]{0,400}", |s| {
            check(&s);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}, random text: {e}"));
    let mut runner = TestRunner::new(config.clone());
    runner
        .run(&prop::collection::vec(any::<u8>(), 0..400), |b| {
            check(&String::from_utf8_lossy(&b));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}, random bytes: {e}"));
    let mut runner = TestRunner::new(config.clone());
    runner
        .run(&(0.0..1.0f64), |f| {
            check(&seed[..seed.floor_char_boundary(at(seed.len(), f))]);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}, truncation: {e}"));
    // And the prefix of the seed's text with random text after it.
    let mut runner = TestRunner::new(config);
    runner
        .run(&(0.0..1.0f64, "[ -~\n]{0,40}"), |(f, tail)| {
            let cut = seed.floor_char_boundary(at(seed.len(), f));
            check(&format!("{}{tail}", &seed[..cut]));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}, prefix + text: {e}"));
}

fn finite(values: impl IntoIterator<Item = f64>) -> bool {
    values.into_iter().all(f64::is_finite)
}

fn curves_csv() -> String {
    let d = presets::default_design();
    let c = valve_designer::analysis::statics::curves::static_curves(&d.to_servo().unwrap(), 21)
        .unwrap();
    valve_designer::export::csv::curves_to_csv(&c).unwrap()
}

#[test]
fn design_files() {
    let seed = presets::default_design().to_toml_string();
    fuzz("design", &seed, |text| {
        if let Ok(d) = Design::from_toml_str(text) {
            assert!(d.validate().is_ok(), "accepted but invalid:\n{text}");
            let servo = d.to_servo().expect("a valid design converts");
            assert!(servo.supply_pa.is_finite() && servo.valve.x_max_m > 0.0);
            assert!(
                finite(d.numeric_parameters().into_iter().map(|(_, v)| v)),
                "{text}"
            );
        }
    });
}

#[test]
fn measured_and_reference_and_flow_test_csv() {
    let seed = curves_csv();
    fuzz("measured", &seed, |text| {
        if let Ok(m) = valve_designer::io::measured::read_measured(text, "t") {
            assert!(m.opening.windows(2).all(|w| w[1] > w[0]), "{text}");
            for q in m.quantities() {
                assert!(finite(m.values(q).unwrap().iter().copied()), "{text}");
            }
        }
    });
    let reference = "opening_pct,speed_mm_s\n-100,-104.2\n-50,-43.8\n0,0\n50,53.4\n100,100.9\n";
    fuzz("reference", reference, |text| {
        if let Ok(r) =
            valve_designer::io::reference::read_speed_reference(text, "t", ReferenceKind::Measured)
        {
            assert!(r.opening_pct.windows(2).all(|w| w[1] > w[0]), "{text}");
            assert!(finite(r.speed_m_s.iter().copied()), "{text}");
        }
    });
    let flow = "opening_mm,flow_l_min,pc_bar,pv_bar\n-0.93,-2.77,8.9,17.8\n0,0,17.5,35\n0.93,2.77,8.9,17.8\n";
    fuzz("flow test", flow, |text| {
        if let Ok(t) = valve_designer::io::flow_test::read_flow_test(text, "t") {
            assert!(t.opening.windows(2).all(|w| w[1] > w[0]), "{text}");
            assert!(finite(t.flow_m3_s.iter().copied()), "{text}");
            assert_eq!(t.line.len(), t.opening.len());
        }
    });
}

#[test]
fn templates_limits_and_doe_results() {
    let toml = valve_designer::io::templates::DEFAULT_TEMPLATE_TOML;
    let check = |t: valve_designer::analysis::dynamics::templates::Template| {
        assert!(t.points.len() >= 2);
        assert!(t.points.windows(2).all(|w| w[1].freq_hz > w[0].freq_hz));
        for p in &t.points {
            assert!(finite([
                p.freq_hz,
                p.gain_lower_db,
                p.gain_upper_db,
                p.phase_lower_deg,
                p.phase_upper_deg
            ]));
        }
    };
    fuzz("template toml", toml, |text| {
        if let Ok(t) = valve_designer::io::templates::from_toml(text) {
            check(t);
        }
    });
    let csv = "freq_hz,gain_lower_db,gain_upper_db,phase_lower_deg,phase_upper_deg\n0.1,-1,1,-20,5\n1,-3,1,-60,0\n10,-20,2,-180,0\n";
    fuzz("template csv", csv, |text| {
        if let Ok(t) = valve_designer::io::templates::from_csv(text, "t") {
            check(t);
        }
    });
    let limits =
        valve_designer::export::limits_toml(&valve_designer::analysis::SpecLimits::default())
            .unwrap();
    fuzz("limits", &limits, |text| {
        if let Ok(l) = valve_designer::io::limits::from_toml(text) {
            assert!(l.validate().is_ok(), "{text}");
        }
    });
    let doe = std::fs::read_to_string("tests/golden/inputs/doe_results.csv").unwrap();
    fuzz("doe results", &doe, |text| {
        if let Ok(r) = valve_designer::io::doe_results::read_doe_results(text, |_| true) {
            assert!(r.runs.iter().flatten().all(|v| v.is_finite()), "{text}");
        }
    });
}

/// The saved session (eframe's RON storage): a mutated one either does not read — the
/// window then keeps it aside and starts afresh (tests/ui_interaction.rs) — or it reads
/// into a window whose design is valid (a stored design that does not read is kept aside
/// as `.corrupt`, never dropped).
#[test]
fn saved_sessions() {
    use valve_designer::ui::{DesignerApp, Settings};
    let ctx = egui::Context::default();
    let dir = tempfile::tempdir().unwrap();
    let mut settings = DesignerApp::fresh(&ctx).persisted();
    settings.recent = vec!["/tmp/a.toml".into()];
    let seed = ron::to_string(&settings).unwrap();
    fuzz_n("session", &seed, cases(), |text| {
        if let Ok(s) = ron::from_str::<Settings>(text) {
            let app = DesignerApp::with_settings_in(&ctx, s, dir.path());
            assert!(
                app.store.design.validate().is_ok() || app.error_banner.is_some(),
                "{text}"
            );
        }
    });
}

/// The servo bench's speeds and time response (SPEC §17): what reads is what the fit
/// takes (its `validate`), or for a response, finite samples at increasing times.
#[test]
fn servo_bench_csv() {
    let speeds = std::fs::read_to_string("examples/servo_bench.csv").unwrap();
    fuzz("servo speeds", &speeds, |text| {
        if let Ok(s) = valve_designer::io::servo_bench::read_servo_speeds(text, "t") {
            assert!(s.validate().is_ok(), "{:?}\n{text}", s.validate());
        }
    });
    let step = std::fs::read_to_string("examples/servo_step.csv").unwrap();
    fuzz("servo response", &step, |text| {
        if let Ok(r) = valve_designer::io::servo_bench::read_response(text, "t") {
            assert!(
                r.t_s.len() >= 2 && r.t_s.windows(2).all(|w| w[1] > w[0]),
                "{text}"
            );
            assert!(r.lever_m.len() == r.t_s.len() && r.rod_m.len() == r.t_s.len());
            assert!(finite(
                r.t_s.iter().chain(&r.lever_m).chain(&r.rod_m).copied()
            ));
        }
    });
}

/// The tolerance file (SPEC §16): what reads is a valid set of finite distributions.
#[test]
fn tolerance_files() {
    use valve_designer::analysis::explore::montecarlo::Dist;
    use valve_designer::analysis::explore::tolerances::ToleranceSet;
    let seed = valve_designer::export::tolerances::to_toml(&ToleranceSet::default(), "shipped");
    fuzz("tolerances", &seed, |text| {
        if let Ok(set) = valve_designer::io::tolerances::from_toml(text) {
            assert!(set.validate().is_ok(), "{text}");
            for e in &set.entries {
                let ok = match e.tolerance.dist {
                    Dist::Uniform { lo, hi } => finite([lo, hi]) && lo <= hi,
                    Dist::Normal { sd } => sd.is_finite() && sd >= 0.0,
                    Dist::TruncatedNormal { sd, limit } => finite([sd, limit]) && sd >= 0.0,
                };
                assert!(ok, "{:?}\n{text}", e.tolerance);
            }
        }
    });
}

/// A measured frequency response (`bode --measured-bode`, `--template-lower-from`).
#[test]
fn measured_bode_csv() {
    let seed = std::fs::read_to_string("examples/measured_bode.csv").unwrap();
    fuzz("measured bode", &seed, |text| {
        if let Ok(m) = valve_designer::io::measured_bode::read_measured_bode(text, "t") {
            assert!(m.freq_hz.first().is_some_and(|f| *f > 0.0), "{text}");
            assert!(m.freq_hz.windows(2).all(|w| w[1] > w[0]), "{text}");
            let n = m.freq_hz.len();
            assert!(m.gain_db.len() == n && m.phase_deg.len() == n);
            let a = m.amplitude_mm.iter().flatten();
            assert!(finite(
                m.gain_db.iter().chain(&m.phase_deg).chain(a).copied()
            ));
        }
    });
}

/// A Monte Carlo sample table read back by `montecarlo --merge`: what reads has finite
/// deviations, one value and verdict per item (a value not computed is empty: NaN, never
/// an infinity).
#[test]
fn montecarlo_sample_tables() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("shard.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(["montecarlo", "--samples", "6", "--statics-only", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let seed = std::fs::read_to_string(&csv).unwrap();
    let header = seed.lines().next().unwrap();
    let columns = header.split(',').count();
    let tolerances = header.split(',').filter(|c| c.starts_with("d_")).count();
    let items = columns - 1 - tolerances - 3;
    fuzz("montecarlo csv", &seed, |text| {
        if let Ok(t) = valve_designer::io::montecarlo_csv::read(text, header, tolerances, items) {
            for s in &t.samples {
                assert!(s.deviations.len() == tolerances && finite(s.deviations.clone()));
                assert!(
                    s.values.len() == items && s.verdicts.len() == items,
                    "{text}"
                );
                assert!(s.values.iter().all(|v| !v.is_infinite()), "{text}");
            }
        }
    });
}

/// A test of the harness: a reader with a planted panic (on a text cut short right after
/// a digit) must make [`fuzz_n`] fail, naming the reader; a sound reader must not.
#[test]
fn the_harness_catches_a_planted_panicking_reader() {
    let seed = "opening_pct,speed_mm_s\n-100,-104.2\n0,0\n100,100.9\n";
    let planted = |text: &str| {
        let cut_after_digit = text.len() < seed.len()
            && seed.starts_with(text)
            && text.ends_with(|c: char| c.is_ascii_digit());
        assert!(!cut_after_digit, "planted panic");
    };
    let caught = std::panic::catch_unwind(|| fuzz_n("planted reader", seed, 200, planted));
    let message = caught
        .expect_err("the harness let a panicking reader pass")
        .downcast::<String>()
        .map(|m| *m)
        .unwrap_or_default();
    assert!(
        message.contains("planted reader") && message.contains("planted panic"),
        "{message}"
    );
    fuzz_n("sound reader", seed, 200, |text| {
        let _ =
            valve_designer::io::reference::read_speed_reference(text, "t", ReferenceKind::Measured);
    });
}
