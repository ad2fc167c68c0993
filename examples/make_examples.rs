//! Writes every model-made sample input of `examples/` (see examples/README.md) from the
//! library: `cargo run --release --example make_examples` rewrites them in `examples/`,
//! `… -- DIR` writes them into DIR. `tests/example_files.rs` runs [`write_all`] into a
//! temporary folder and compares each file byte for byte with the shipped one.
//!
//! The files are model outputs of the shipped presets, not measurements. Several were
//! made when the presets' seal frictions were 60 N (extension) and 120 N (retraction),
//! twice today's 30/60 N; they are kept so (the README's command lines and the tests that
//! read them were written on them), and each generator below says so.
//!
//! The files written by hand (`bench_tests.csv`, the TOML designs, limits and template)
//! are not made here.

// An example program: a failed step is reported and ends it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use valve_designer::analysis::CurveSet;
use valve_designer::analysis::dynamics::bode::{RunOptions, bode_sweep, time_response};
use valve_designer::analysis::statics::curves::static_curves;
use valve_designer::design::{Design, presets};
use valve_designer::export::csv::{curves_to_csv, table_to_csv};
use valve_designer::model::Servo;
use valve_designer::model::closed_loop::{ClosedLoop, Input, ModelKind};
use valve_designer::units::{m_s_to_mm_s, m_to_mm, m3_s_to_l_min, pa_to_bar};

type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// The files [`write_all`] makes, in `examples/`.
pub const MADE: [&str; 8] = [
    "bench.csv",
    "measured_speed.csv",
    "pgain.csv",
    "pgain2.csv",
    "flow_test.csv",
    "measured_bode.csv",
    "servo_bench.csv",
    "servo_step.csv",
];

fn main() -> Result<()> {
    let dir = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("examples"), PathBuf::from);
    for path in write_all(&dir)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Writes every file of [`MADE`] into `dir`; returns their paths.
///
/// # Errors
/// A preset, a solve or a write that fails.
pub fn write_all(dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    for name in MADE {
        let text = make(name)?;
        let path = dir.join(name);
        std::fs::write(&path, text)?;
        written.push(path);
    }
    Ok(written)
}

/// The text of the file `name` of [`MADE`].
///
/// # Errors
/// An unknown name, a preset or a solve that fails.
pub fn make(name: &str) -> Result<String> {
    match name {
        "bench.csv" => bench(),
        "measured_speed.csv" => measured_speed(),
        "pgain.csv" => pgain(),
        "pgain2.csv" => pgain2(),
        "flow_test.csv" => flow_test(),
        "measured_bode.csv" => measured_bode(),
        "servo_bench.csv" => servo_bench(),
        "servo_step.csv" => servo_step(),
        _ => Err(format!("{name}: not a generated example").into()),
    }
}

/// `name` with the metering stage alone (no `[backup]`: the safety stage's clearance
/// leak left out) and, when given, seal frictions `(extension, retraction)` N.
fn preset(name: &str, backup: bool, frictions_n: Option<(f64, f64)>) -> Result<Design> {
    let mut d = presets::load(name)?;
    if !backup {
        d.backup = None;
    }
    if let Some((ext, ret)) = frictions_n {
        d.jack.friction_ext_n = ext;
        d.jack.friction_ret_n = ret;
    }
    Ok(d)
}

fn curves(design: &Design, points: usize) -> Result<CurveSet> {
    Ok(static_curves(&design.to_servo()?, points)?)
}

/// `bench.csv`: the measured-edges preset's curves (the `curves` table, 81 openings),
/// metering stage alone, seal frictions 60/120 N.
fn bench() -> Result<String> {
    let d = preset("measured-edges", false, Some((60.0, 120.0)))?;
    Ok(curves_to_csv(&curves(&d, 81)?)?)
}

/// `measured_speed.csv`: the trapezoid a = 0.6 mm's speed gain (101 openings), metering
/// stage alone, seal frictions 60/120 N.
fn measured_speed() -> Result<String> {
    let d = preset("trapezoid-a0.6", false, Some((60.0, 120.0)))?;
    let c = curves(&d, 101)?;
    let rows: Vec<Vec<f64>> = (0..c.len())
        .map(|k| vec![c.opening_pct[k], m_s_to_mm_s(c.speed_m_s[k])])
        .collect();
    Ok(table_to_csv(&["opening_pct", "speed_mm_s"], &rows)?)
}

/// The ports-blocked pressures of `c` as `opening_mm, p1_bar, p2_bar` rows.
fn pressure_rows(c: &CurveSet) -> Vec<Vec<f64>> {
    (0..c.len())
        .map(|k| {
            vec![
                m_to_mm(c.opening_m[k]),
                pa_to_bar(c.p1_pa[k]),
                pa_to_bar(c.p2_pa[k]),
            ]
        })
        .collect()
}

/// `pgain.csv`: the default design's (trapezoid a = 0.8 mm, 20 µm overlaps) pressure
/// gain at 161 openings, metering stage alone.
fn pgain() -> Result<String> {
    let d = preset("trapezoid-a0.8", false, None)?;
    let rows = pressure_rows(&curves(&d, 161)?);
    Ok(table_to_csv(&["opening_mm", "p1_bar", "p2_bar"], &rows)?)
}

/// `pgain2.csv`: the same valve after a grinding step, overlaps 17, 14.5, 16, 12.5 µm
/// (with its back-up stage), 161 openings, 6 decimals.
fn pgain2() -> Result<String> {
    let mut d = preset("trapezoid-a0.8", true, None)?;
    d.edges.overlap_um = [17.0, 14.5, 16.0, 12.5];
    let mut s = String::from("opening_mm,p1_bar,p2_bar\n");
    for r in pressure_rows(&curves(&d, 161)?) {
        writeln!(s, "{:.6},{:.6},{:.6}", r[0], r[1], r[2])?;
    }
    Ok(s)
}

/// `flow_test.csv`: the default design's flow gain, ports shorted (81 openings), 6
/// decimals.
fn flow_test() -> Result<String> {
    let d = preset("trapezoid-a0.8", true, None)?;
    let c = curves(&d, 81)?;
    let mut s = String::from("opening_mm,flow_l_min\n");
    for k in 0..c.len() {
        let (x, q) = (m_to_mm(c.opening_m[k]), m3_s_to_l_min(c.load_flow_m3_s[k]));
        writeln!(s, "{x:.6},{q:.6}")?;
    }
    Ok(s)
}

/// `measured_bode.csv`: the rectangular-1.38 preset's quasi-static Bode at 1 mm (the
/// `bode` command's), seal frictions 60/120 N, gain to 0.001 dB, phase to 0.01°.
fn measured_bode() -> Result<String> {
    let d = preset("rectangular-1.38", true, Some((60.0, 120.0)))?;
    let model = ClosedLoop::new(
        &d.to_servo()?,
        ModelKind::QuasiStatic,
        d.dynamics_or_default().to_model(),
    )?;
    let freqs = [0.1, 0.2, 0.5, 1.0, 2.0, 4.0, 6.3, 10.0];
    let points = bode_sweep(
        &model,
        &freqs,
        1e-3,
        &RunOptions::default(),
        &AtomicBool::new(false),
        &|_, _| {},
    )?;
    let mut s = String::from("freq_hz,gain_db,phase_deg,amplitude_mm\n");
    for p in points {
        writeln!(
            s,
            "{:.1},{:.3},{:.2},1.0",
            p.freq_hz, p.gain_db, p.phase_deg
        )?;
    }
    Ok(s)
}

/// Deterministic noise: a sum of four uniforms (≈ normal), standard deviation `sd` (the
/// generator of tests/servo_fit.rs).
struct Noise(u64);

impl Noise {
    fn next(&mut self, sd: f64) -> f64 {
        let mut s = 0.0;
        for _ in 0..4 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            s += (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        }
        s * sd * 3f64.sqrt()
    }
}

/// The default design with seal frictions 180 N (extension) and 140 N (retraction): the
/// servo bench's truth.
fn servo_truth() -> Design {
    let mut d = Design::default();
    d.jack.friction_ext_n = 180.0;
    d.jack.friction_ret_n = 140.0;
    d
}

/// One body's steady speed at opening `x` (m) under `load` (N).
fn one_body_speed(s: &Servo, x: f64, load: f64) -> Result<f64> {
    let b = s.bridge_at(x);
    let stall = b.solve_blocked(None)?;
    Ok(b.solve_motion(&s.jack, load, &stall, None)?.speed_m_s)
}

/// `servo_bench.csv`: the truth's speeds at −100…100 % by 10 % (no 0) at 0, +600 and
/// −600 N, noise 0.1 mm/s, to 0.001 mm/s.
fn servo_bench() -> Result<String> {
    let servo = servo_truth().to_servo()?;
    let mut noise = Noise(7);
    let mut s = String::from(
        "# Servo-bench speeds, model-made: the default design with seal frictions 180 N \
         (extension) and 140 N (retraction), noise 0.1 mm/s (see examples/README.md)\n\
         opening_pct,load_n,speed_mm_s\n",
    );
    for load in [0.0, 600.0, -600.0] {
        for k in (-10..=10).filter(|&k| k != 0) {
            let pct = f64::from(k) * 10.0;
            let v = one_body_speed(&servo, pct / 100.0 * servo.valve.x_max_m, load)?;
            let v_mm_s = m_s_to_mm_s(v + noise.next(0.1) * 1e-3);
            writeln!(s, "{pct},{load},{v_mm_s:.3}")?;
        }
    }
    Ok(s)
}

/// `servo_step.csv`: the truth with a 40 kg moving mass on the dynamic loop, settled
/// 0.3 s with the lever held, then a 1 mm lever step ramped over 2 ms at 5 ms, sampled at
/// 2 kHz for 60 ms; the rod from its rest, noise 1 µm.
fn servo_step() -> Result<String> {
    let mut truth = servo_truth();
    let mut dynamics = truth.dynamics_or_default();
    dynamics.mass_kg = 40.0;
    truth.dynamics = Some(dynamics);
    let t: Vec<f64> = (0..=120).map(|k| f64::from(k) * 5e-4).collect();
    let lever: Vec<f64> = t
        .iter()
        .map(|t| 1e-3 * ((t - 5e-3) / 2e-3).clamp(0.0, 1.0))
        .collect();
    let settle = 0.3;
    let input = Input::Samples(t.iter().map(|t| t + settle).zip(lever.clone()).collect());
    let model = ClosedLoop::new(
        &truth.to_servo()?,
        ModelKind::Dynamic,
        truth.dynamics_or_default().to_model(),
    )?;
    let response = time_response(&model, &input, settle + t[t.len() - 1], 1_000_000)?;
    let samples = &response.samples;
    let at = |time: f64| {
        let k = samples
            .partition_point(|x| x.t_s <= time)
            .clamp(1, samples.len() - 1);
        let (a, b) = (samples[k - 1], samples[k]);
        a.body_m + (b.body_m - a.body_m) * (time - a.t_s) / (b.t_s - a.t_s).max(1e-15)
    };
    let rest = at(settle);
    let mut noise = Noise(11);
    let mut s = String::from(
        "# Servo-bench time response, model-made: the default design with a 40 kg moving \
         mass, seal frictions 180/140 N, settled at rest; a 1 mm lever step ramped over 2 ms \
         at 5 ms; rod from its rest position, noise 1 µm\nt_s,lever_mm,rod_mm\n",
    );
    for (&time, &x) in t.iter().zip(&lever) {
        let rod = at(time + settle) - rest + noise.next(1e-6);
        writeln!(s, "{time:.4},{:.4},{:.5}", m_to_mm(x), m_to_mm(rod))?;
    }
    Ok(s)
}
