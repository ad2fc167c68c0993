//! The curve figures of a design (SPEC §19): flow gain, pressure gain, leakage, speed
//! gain with the mixability band, load/speed, Bode with its template, the small-amplitude
//! response and the reachable domain — one builder each, read by the window's plots, by
//! `plot` and by `review`, so that all three draw the same series with the same names,
//! colours and units. Overlays (pins, the compared design, imported measurements) come in
//! as [`Ghost`]s and measured data.

use super::model::{Axis, Figure, Mark, Series};
pub use super::overlay::measured_points;
use super::overlay::{self, Geometry, Measurements};
use crate::analysis::bench::measured::Quantity;
use crate::analysis::dynamics::bode::{BodePoint, TimeResponse};
use crate::analysis::dynamics::closed_loop::{SMALL_AMPLITUDE_FREQ_HZ, SMALL_AMPLITUDE_PP_M};
use crate::analysis::dynamics::measured::MeasuredBode;
use crate::analysis::dynamics::reachable::{BoundaryPoint, Reachable};
use crate::analysis::dynamics::templates::{Limits, Template};
use crate::analysis::{Analysis, CurveSet, LoadSpeed, SpecLimits, SpeedReference};
use crate::palette::{self, Rgb};
use crate::units::{M3_S_PER_L_MIN, PA_PER_BAR, m_s_to_mm_s, m_to_mm, n_to_dan};

/// The opening axis of the opening plots.
pub const OPENING_AXIS: &str = "spool opening X [% of x_max]";

/// Another design drawn dashed over the design's curves: a pin, the compared design.
#[derive(Clone, Copy, Debug)]
pub struct Ghost<'a> {
    /// Its legend entry (`"pin: …"`, `"A: …"`).
    pub name: &'a str,
    /// Its colour.
    pub color: Rgb,
    /// Its static curves.
    pub curves: &'a CurveSet,
    /// Its load/speed diagram.
    pub load_speed: &'a LoadSpeed,
    /// Its Bode points, when it has some.
    pub bode: Option<&'a [BodePoint]>,
}

/// What the static figures read.
#[derive(Clone, Copy, Debug)]
pub struct StaticInputs<'a> {
    /// The design's name (legends, titles).
    pub name: &'a str,
    /// Its analysis.
    pub analysis: &'a Analysis,
    /// The mixability reference and its tolerance (mm/s), when shown.
    pub reference: Option<(&'a SpeedReference, f64)>,
    /// The limits in force (the leakage limit, the load/speed domain).
    pub limits: &'a SpecLimits,
    /// Bodies of the jack (the limits are for all bodies).
    pub bodies: u32,
    /// The stroke x_max (m), for measured openings in mm.
    pub x_max_m: f64,
    /// The lever ratio G, for a servo bench's lever inputs.
    pub lever_ratio: f64,
    /// Overlaid designs, dashed.
    pub ghosts: &'a [Ghost<'a>],
    /// Imported measurements, as open markers.
    pub measured: Measurements<'a>,
}

/// The reference speed gain ± the mixability tolerance (mm/s) at the openings (% of
/// x_max) where the reference has data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceBand {
    /// The tolerance (mm/s).
    pub tol_mm_s: f64,
    /// Openings (% of x_max).
    pub xs: Vec<f64>,
    /// Reference − tolerance (mm/s).
    pub lo: Vec<f64>,
    /// Reference + tolerance (mm/s).
    pub hi: Vec<f64>,
}

impl ReferenceBand {
    /// The band of `reference` at `opening_pct` (%), ± `tol_mm_s`.
    #[must_use]
    pub fn new(reference: &SpeedReference, opening_pct: &[f64], tol_mm_s: f64) -> Self {
        let mut band = Self {
            tol_mm_s,
            ..Self::default()
        };
        for &x in opening_pct {
            if let Some(r) = reference.speed_at(x) {
                let r = m_s_to_mm_s(r);
                band.xs.push(x);
                band.lo.push(r - tol_mm_s);
                band.hi.push(r + tol_mm_s);
            }
        }
        band
    }
}

fn zip(x: &[f64], y: impl Iterator<Item = f64>) -> Vec<[f64; 2]> {
    x.iter().copied().zip(y).map(|(a, b)| [a, b]).collect()
}

fn opening_figure(p: &StaticInputs<'_>, title: &str, y: &str) -> Figure {
    Figure::new(
        format!("{title}: {}", p.name),
        Axis::linear(OPENING_AXIS),
        Axis::linear(y),
    )
}

fn ghosts(fig: &mut Figure, p: &StaticInputs<'_>, y: impl Fn(&CurveSet) -> Vec<f64>) {
    for g in p.ghosts {
        fig.series.push(Series::dashed(
            g.name,
            g.color,
            zip(&g.curves.opening_pct, y(g.curves).into_iter()),
        ));
    }
}

fn measured(fig: &mut Figure, p: &StaticInputs<'_>, q: Quantity, rgb: Rgb) {
    overlay::bench(fig, &p.measured, q, rgb, p.x_max_m);
}

fn l_min(v: &[f64]) -> Vec<f64> {
    v.iter().map(|q| q / M3_S_PER_L_MIN).collect()
}

/// Flow gain: the load flow with the ports shorted (L/min).
#[must_use]
pub fn flow(p: &StaticInputs<'_>) -> Figure {
    let c = &p.analysis.curves;
    let mut fig = opening_figure(p, "Flow gain", "load flow Q_L [L/min]");
    ghosts(&mut fig, p, |s| l_min(&s.load_flow_m3_s));
    fig.series.push(Series::line(
        "flow gain (ports shorted)",
        palette::FLOW,
        zip(&c.opening_pct, l_min(&c.load_flow_m3_s).into_iter()),
    ));
    measured(&mut fig, p, Quantity::Flow, palette::FLOW);
    overlay::flow_test(&mut fig, &p.measured, p.x_max_m);
    fig
}

/// Pressure gain: P1, P2 and ΔP with the ports blocked (bar), the hydraulic null.
#[must_use]
pub fn pressure(p: &StaticInputs<'_>) -> Figure {
    let c = &p.analysis.curves;
    let bar = |v: &[f64]| v.iter().map(|p| p / PA_PER_BAR).collect::<Vec<_>>();
    let (p1, p2) = (bar(&c.p1_pa), bar(&c.p2_pa));
    let dp: Vec<f64> = p1.iter().zip(&p2).map(|(a, b)| a - b).collect();
    let mut fig = opening_figure(p, "Pressure gain", "pressure [bar]");
    ghosts(&mut fig, p, |s| {
        s.p1_pa
            .iter()
            .zip(&s.p2_pa)
            .map(|(a, b)| (a - b) / PA_PER_BAR)
            .collect()
    });
    fig.series.push(Series::line(
        "P1 (chamber 1)",
        palette::P1,
        zip(&c.opening_pct, p1.into_iter()),
    ));
    fig.series.push(Series::line(
        "P2 (chamber 2)",
        palette::P2,
        zip(&c.opening_pct, p2.into_iter()),
    ));
    fig.series.push(Series::line(
        "ΔP = P1 − P2",
        palette::DP,
        zip(&c.opening_pct, dp.iter().copied()),
    ));
    measured(&mut fig, p, Quantity::P1, palette::P1);
    measured(&mut fig, p, Quantity::P2, palette::P2);
    if let Some(x) = p.analysis.figures.hydraulic_null_m {
        let pct = 100.0 * x / p.x_max_m;
        let (lo, hi) = dp
            .iter()
            .fold((0.0f64, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
        fig.series.push(Series::dashed(
            "hydraulic null",
            palette::DP,
            vec![[pct, lo], [pct, hi]],
        ));
    }
    fig
}

/// Internal leakage with the ports blocked (L/min), and the limit per body.
#[must_use]
pub fn leakage(p: &StaticInputs<'_>) -> Figure {
    let c = &p.analysis.curves;
    let q = l_min(&c.leakage_m3_s);
    let limit = p.limits.leakage_max_l_min / f64::from(p.bodies.max(1));
    let mut fig = opening_figure(p, "Internal leakage", "internal leakage [L/min]");
    ghosts(&mut fig, p, |s| l_min(&s.leakage_m3_s));
    fig.series.push(Series::line(
        "leakage (ports blocked)",
        palette::LEAKAGE,
        zip(&c.opening_pct, q.iter().copied()),
    ));
    measured(&mut fig, p, Quantity::Leakage, palette::LEAKAGE);
    let peak = q.iter().copied().fold(0.0, f64::max);
    // The limit where it reads against the curve (not far above it).
    if limit < 3.0 * peak.max(1e-12) {
        let (x0, x1) = (
            c.opening_pct.first().copied().unwrap_or(-100.0),
            c.opening_pct.last().copied().unwrap_or(100.0),
        );
        fig.series.push(Series::dashed(
            format!("spec per body {limit:.2} L/min"),
            palette::SPEC,
            vec![[x0, limit], [x1, limit]],
        ));
    }
    fig
}

/// The speed gain (mm/s) against the reference with its ± tolerance band, the openings
/// where |Δv| reaches the tolerance marked.
#[must_use]
pub fn speed_gain(p: &StaticInputs<'_>) -> Figure {
    let c = &p.analysis.curves;
    let v: Vec<f64> = c.speed_m_s.iter().map(|s| m_s_to_mm_s(*s)).collect();
    let mut fig = opening_figure(p, "Speed gain", "jack speed v [mm/s]  (+ extension)");
    if let Some((reference, tol)) = p.reference {
        let band = ReferenceBand::new(reference, &c.opening_pct, tol);
        if !band.xs.is_empty() {
            fig.series.push(Series::band(
                format!("±{tol} mm/s mixability band"),
                palette::BAND,
                &band.xs,
                &band.lo,
                &band.hi,
            ));
            let mid = band.lo.iter().map(|l| l + tol);
            fig.series.push(Series::dashed(
                format!("reference ({})", reference.kind.label()),
                palette::REFERENCE,
                zip(&band.xs, mid),
            ));
        }
    }
    ghosts(&mut fig, p, |s| {
        s.speed_m_s.iter().map(|v| m_s_to_mm_s(*v)).collect()
    });
    fig.series.push(Series::line(
        format!("speed gain: {}", p.name),
        palette::SPEED,
        zip(&c.opening_pct, v.iter().copied()),
    ));
    measured(&mut fig, p, Quantity::Speed, palette::SPEED);
    overlay::speeds(
        &mut fig,
        &p.measured,
        Geometry {
            x_max_m: p.x_max_m,
            lever_ratio: p.lever_ratio,
        },
    );
    if let (Some(m), Some((_, tol))) = (&p.analysis.mixability, p.reference) {
        let failing: Vec<[f64; 2]> = (0..c.len())
            .filter(|&k| m.fails_at(k))
            .map(|k| [c.opening_pct[k], v[k]])
            .collect();
        if !failing.is_empty() {
            fig.series.push(Series {
                name: format!("|Δv| ≥ {tol} mm/s"),
                ..Series::points("", palette::FAIL, failing)
            });
        }
    }
    fig
}

/// The load/speed diagram at full opening (daN, mm/s) with the spec's domain: the
/// no-load speed bands and the reversibility loads per body.
#[must_use]
pub fn load_speed(p: &StaticInputs<'_>) -> Figure {
    let ls = &p.analysis.load_speed;
    let bodies = f64::from(p.bodies.max(1));
    let rev_ext = p.limits.reversibility_extension_min_dan / bodies;
    let rev_ret = p.limits.reversibility_retraction_min_dan / bodies;
    let (vmin, vmax) = (
        p.limits.no_load_speed_min_mm_s,
        p.limits.no_load_speed_max_mm_s,
    );
    let mut fig = Figure::new(
        format!("Load/speed at full opening: {}", p.name),
        Axis::linear("external load [daN]  (+ opposes extension)"),
        Axis::linear("jack speed [mm/s]"),
    );
    let w = rev_ext.max(rev_ret) * 0.04;
    fig.series.push(Series::band(
        "spec: no-load speed",
        palette::SPEC,
        &[-w, w],
        &[vmin, vmin],
        &[vmax, vmax],
    ));
    fig.series.push(Series::band(
        "",
        palette::SPEC,
        &[-w, w],
        &[-vmax, -vmax],
        &[-vmin, -vmin],
    ));
    let speeds = ls
        .speed_extension_m_s
        .iter()
        .chain(&ls.speed_retraction_m_s)
        .map(|v| m_s_to_mm_s(*v));
    let (lo, hi) = speeds.fold((-vmax, vmax), |(l, h), v| (l.min(v), h.max(v)));
    fig.series.push(Series::dashed(
        format!("spec: reversibility ≥ {rev_ext:.0} daN ext (per body)"),
        palette::EXTENSION,
        vec![[rev_ext, lo], [rev_ext, hi]],
    ));
    fig.series.push(Series::dashed(
        format!("spec: reversibility ≥ {rev_ret:.0} daN ret (per body)"),
        palette::RETRACTION,
        vec![[-rev_ret, lo], [-rev_ret, hi]],
    ));
    let branches = |fig: &mut Figure, name: &str, color: Rgb, ls: &LoadSpeed, dashed: bool| {
        let loads: Vec<f64> = ls.load_n.iter().map(|f| n_to_dan(*f)).collect();
        for (k, speeds) in [&ls.speed_extension_m_s, &ls.speed_retraction_m_s]
            .into_iter()
            .enumerate()
        {
            let pts = zip(&loads, speeds.iter().map(|v| m_s_to_mm_s(*v)));
            // One legend entry for a ghost's two branches.
            let label = if dashed && k == 1 {
                String::new()
            } else {
                name.to_string()
            };
            fig.series.push(if dashed {
                Series::dashed(label, color, pts)
            } else {
                Series::line(label, color, pts)
            });
        }
    };
    for g in p.ghosts {
        branches(&mut fig, g.name, g.color, g.load_speed, true);
    }
    let loads: Vec<f64> = ls.load_n.iter().map(|f| n_to_dan(*f)).collect();
    fig.series.push(Series::line(
        "extension, X = +x_max",
        palette::EXTENSION,
        zip(
            &loads,
            ls.speed_extension_m_s.iter().map(|v| m_s_to_mm_s(*v)),
        ),
    ));
    fig.series.push(Series::line(
        "retraction, X = −x_max",
        palette::RETRACTION,
        zip(
            &loads,
            ls.speed_retraction_m_s.iter().map(|v| m_s_to_mm_s(*v)),
        ),
    ));
    fig
}

/// What the Bode figures read.
#[derive(Clone, Copy, Debug)]
pub struct BodeInputs<'a> {
    /// The design's name.
    pub name: &'a str,
    /// Its response, increasing frequency.
    pub points: &'a [BodePoint],
    /// The template, drawn as its band.
    pub template: Option<&'a Template>,
    /// The amplitude sweep's responses `(lever amplitude m, points)`, one colour each.
    pub amplitude_sweep: &'a [(f64, Vec<BodePoint>)],
    /// Overlaid designs (their Bode points, when they have some), dashed.
    pub ghosts: &'a [Ghost<'a>],
    /// A measured frequency response, as points.
    pub measured: Option<&'a MeasuredBode>,
}

/// The template's band of one quantity over its frequencies (Hz), 120 points
/// log-spaced: `(freqs, lower, upper)`.
#[must_use]
pub fn template_band(
    t: &Template,
    lower: fn(&Limits) -> f64,
    upper: fn(&Limits) -> f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (Some(first), Some(last)) = (t.points.first(), t.points.last()) else {
        return (Vec::new(), Vec::new(), Vec::new());
    };
    let (f0, f1) = (first.freq_hz, last.freq_hz);
    let n = 120;
    let (mut xs, mut lo, mut hi) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let f = f0 * (f1 / f0).powf(k as f64 / (n - 1) as f64);
        if let Some(l) = t.limits_at(f.clamp(f0, f1)) {
            xs.push(f);
            lo.push(lower(&l));
            hi.push(upper(&l));
        }
    }
    (xs, lo, hi)
}

/// The closed-loop Bode diagram against its template: `[gain (dB), phase (°)]`.
#[must_use]
pub fn bode(b: &BodeInputs<'_>) -> [Figure; 2] {
    type Pick = fn(&BodePoint) -> f64;
    type Bound = fn(&Limits) -> f64;
    let panes: [(&str, &str, Pick, Bound, Bound); 2] = [
        (
            "gain",
            "gain [dB]",
            |p| p.gain_db,
            |l| l.gain_lower_db,
            |l| l.gain_upper_db,
        ),
        (
            "phase",
            "phase [deg]",
            |p| p.phase_deg,
            |l| l.phase_lower_deg,
            |l| l.phase_upper_deg,
        ),
    ];
    panes.map(|(what, label, value, lower, upper)| {
        let of = |pts: &[BodePoint]| {
            pts.iter()
                .map(|q| [q.freq_hz, value(q)])
                .collect::<Vec<_>>()
        };
        let mut fig = Figure::new(
            format!("Closed-loop Bode {what}: {}", b.name),
            Axis::log("frequency [Hz] (log)"),
            Axis::linear(label),
        );
        if let Some(t) = b.template {
            let (xs, lo, hi) = template_band(t, lower, upper);
            let name = format!(
                "template: {}{}",
                t.name,
                if t.provisional { " (provisional)" } else { "" }
            );
            fig.series
                .push(Series::band(name, palette::BAND, &xs, &lo, &hi));
        }
        for g in b.ghosts {
            if let Some(pts) = g.bode {
                fig.series.push(Series::dashed(g.name, g.color, of(pts)));
            }
        }
        let n = b.amplitude_sweep.len();
        for (k, (a, pts)) in b.amplitude_sweep.iter().enumerate() {
            fig.series.push(Series {
                mark: super::model::Mark::Line {
                    width: 1.2,
                    dashed: false,
                },
                ..Series::line(
                    format!("amplitude {} mm", crate::units::format_sig(m_to_mm(*a), 2)),
                    palette::ramp(k, n),
                    of(pts),
                )
            });
        }
        if let Some(m) = b.measured {
            let values = if what == "gain" {
                &m.gain_db
            } else {
                &m.phase_deg
            };
            fig.series.push(Series::measured(
                format!("measured: {}", m.name),
                palette::RETRACTION,
                zip(&m.freq_hz, values.iter().copied()),
            ));
        }
        fig.series.push(Series::line(
            format!("design: {}", b.name),
            palette::SPEED,
            of(b.points),
        ));
        fig.series
            .push(Series::points("", palette::SPEED, of(b.points)));
        fig
    })
}

/// The small-amplitude test's time response: the lever input and the rod (mm) against
/// time (s), its reading in the title.
#[must_use]
pub fn small_amplitude(name: &str, trace: &TimeResponse, reading_pct: f64) -> Figure {
    let t: Vec<f64> = trace.samples.iter().map(|s| s.t_s).collect();
    Figure::new(
        format!("Small-amplitude response: {name} (output/input p-p {reading_pct:.1} %)"),
        Axis::linear("time t [s]"),
        Axis::linear("position [mm]"),
    )
    .with(Series::dashed(
        "lever input x_e",
        palette::REFERENCE,
        zip(&t, trace.samples.iter().map(|s| m_to_mm(s.lever_m))),
    ))
    .with(Series::line(
        "rod y",
        palette::SPEED,
        zip(&t, trace.samples.iter().map(|s| m_to_mm(s.body_m))),
    ))
}

/// The reachable domain's lines over 0.1…100 Hz, `(Hz, mm)`: the stroke, speed,
/// acceleration and low-amplitude limits and the least upper limit, each where it can
/// bound the domain (up to 4 × the stroke, above 0).
#[must_use]
pub fn reachable_lines(r: &Reachable) -> [Vec<[f64; 2]>; 5] {
    let freqs = crate::analysis::dynamics::bode::log_spaced(0.1, 100.0, 61);
    let top = 4.0 * r.position_limit_m;
    let line = |a: &dyn Fn(f64) -> f64| -> Vec<[f64; 2]> {
        freqs
            .iter()
            .filter(|&&f| a(f) > 0.0 && a(f) <= top)
            .map(|&f| [f, m_to_mm(a(f))])
            .collect()
    };
    let w = |f: f64| 2.0 * std::f64::consts::PI * f;
    [
        line(&|_| r.position_limit_m),
        line(&|f| r.speed_limit_m_s / w(f)),
        line(&|f| r.acceleration_limit_m_s2 / (w(f) * w(f))),
        line(&|_| r.low_amplitude_limit_m),
        line(&|f| r.max_amplitude_m(f)),
    ]
}

/// The names of [`reachable_lines`], in order.
pub const REACHABLE_LINE_NAMES: [&str; 5] = [
    "stroke limit L",
    "speed limit v_lim/(2πf)",
    "acceleration limit a_lim/(2πf)²",
    "low-amplitude limit A_min",
    "reachable (least upper limit)",
];

/// The reachable domain on log–log axes (Hz, mm): its limits, the hydraulic natural
/// frequency, the dynamic boundary when searched, and the test points `(f Hz, A mm)`
/// inside and outside.
#[must_use]
pub fn reachable(
    name: &str,
    r: &Reachable,
    boundary: Option<&[BoundaryPoint]>,
    tests: (&[[f64; 2]], &[[f64; 2]]),
) -> Figure {
    let mut fig = Figure::new(
        format!("Reachable domain: {name}"),
        Axis::log("frequency [Hz] (log)"),
        Axis::log("rod amplitude [mm] (log)"),
    );
    let colors = [
        palette::REFERENCE,
        palette::SPEED,
        palette::DP,
        palette::LEAKAGE,
        palette::SPEED,
    ];
    let lines = reachable_lines(r);
    for (k, pts) in lines.iter().enumerate() {
        let s = if k == 4 {
            Series::line(REACHABLE_LINE_NAMES[k], colors[k], pts.clone())
        } else {
            Series::dashed(REACHABLE_LINE_NAMES[k], colors[k], pts.clone())
        };
        fig.series.push(s);
    }
    if r.natural_frequency_hz <= 1000.0 {
        let ys = lines.iter().flatten().map(|p| p[1]);
        let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(l, h), y| (l.min(y), h.max(y)));
        if lo.is_finite() {
            fig.series.push(Series::line(
                "hydraulic natural frequency f_h",
                palette::FAIL,
                vec![[r.natural_frequency_hz, lo], [r.natural_frequency_hz, hi]],
            ));
        }
    }
    if let Some(points) = boundary {
        let pts: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [p.freq_hz, m_to_mm(p.amplitude_m)])
            .collect();
        fig.series.push(Series::line(
            "dynamic boundary (−3 dB)",
            palette::PASS,
            pts.clone(),
        ));
        fig.series.push(Series::points("", palette::PASS, pts));
    }
    let (inside, outside) = tests;
    if !inside.is_empty() {
        fig.series.push(Series::points(
            "Bode test points, inside",
            palette::PASS,
            inside.to_vec(),
        ));
    }
    if !outside.is_empty() {
        fig.series.push(Series::points(
            "Bode test points, outside",
            palette::FAIL,
            outside.to_vec(),
        ));
    }
    // The small-amplitude test (SPEC §18): 0.35 mm peak to peak at 1 Hz.
    let (f, a) = (SMALL_AMPLITUDE_FREQ_HZ, SMALL_AMPLITUDE_PP_M / 2.0);
    let small_inside = r.contains(f, a);
    fig.series.push(Series {
        mark: Mark::Points {
            radius: 5.0,
            filled: false,
        },
        ..Series::points(
            format!(
                "small-amplitude test ({} mm p-p, {f} Hz), {}",
                crate::units::format_sig(m_to_mm(SMALL_AMPLITUDE_PP_M), 2),
                if small_inside { "inside" } else { "outside" }
            ),
            if small_inside {
                palette::PASS
            } else {
                palette::FAIL
            },
            vec![[f, m_to_mm(a)]],
        )
    });
    fig
}

/// The Bode test's lever amplitudes `amplitudes_m` at `freqs_hz`, as `(f Hz, A mm)`
/// points inside the domain `r` and outside it (the rod follows the lever one to one in
/// the loop's band).
#[must_use]
pub fn reachable_test_points(
    r: &Reachable,
    freqs_hz: &[f64],
    amplitudes_m: &[f64],
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    for &f in freqs_hz {
        for &a in amplitudes_m {
            let p = [f, m_to_mm(a)];
            if r.contains(f, a) {
                inside.push(p);
            } else {
                outside.push(p);
            }
        }
    }
    (inside, outside)
}
