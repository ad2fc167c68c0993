//! The design review (SPEC §19): one self-contained HTML document — provenance, the
//! parameters, the slot drawing, every curve as inline SVG, the specification sheet
//! with each verdict's reason and what would make it pass, the Monte Carlo and the
//! allocation when run, and with a second design both sides overlaid with their
//! differences. No network when opened: no script, no external style, font or image; a
//! print stylesheet puts one figure per page width. `review` and the window's File →
//! Export review… both write it from [`ReviewInputs`].

use std::fmt::Write as _;

use super::figure::curves::{self, BodeInputs, Ghost, StaticInputs};
use super::figure::model::{Axis, Figure, Series};
use super::figure::overlay::Measurements;
use super::figure::svg::{Size, escape, to_svg};
use super::report::SpecRow;
use crate::analysis::dynamics::bode::TimeResponse;
use crate::analysis::dynamics::closed_loop::ClosedLoopResult;
use crate::analysis::dynamics::measured::MeasuredBode;
use crate::analysis::dynamics::reachable::Reachable;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::explore::allocate::Allocation;
use crate::analysis::explore::montecarlo::McResult;
use crate::analysis::{Analysis, SpecLimits, SpeedReference};
use crate::design::Design;
use crate::palette;
use crate::units::{format_sig, m_s_to_mm_s, mm_to_m};

/// One reviewed design with its results.
#[derive(Clone, Copy, Debug)]
pub struct ReviewSide<'a> {
    /// The design.
    pub design: &'a Design,
    /// Where it came from: its file, `preset:NAME`, or the window's unsaved design.
    pub source: &'a str,
    /// Its static analysis and whole sheet.
    pub analysis: &'a Analysis,
    /// Its sheet as `report --format json` writes it (verdicts, reasons, to-pass hints).
    pub sheet: &'a [SpecRow],
    /// Its closed loop, when computed.
    pub closed_loop: Option<&'a ClosedLoopResult>,
    /// Its small-amplitude time response, when computed.
    pub small_amplitude: Option<&'a TimeResponse>,
    /// Its reachable domain, when computed.
    pub reachable: Option<&'a Reachable>,
}

/// Everything the review shows.
#[derive(Clone, Copy, Debug)]
pub struct ReviewInputs<'a> {
    /// The reviewed design (B when compared).
    pub main: ReviewSide<'a>,
    /// The design it is compared with (A), when one is.
    pub other: Option<ReviewSide<'a>>,
    /// The mixability reference and its tolerance (mm/s).
    pub reference: (&'a SpeedReference, f64),
    /// The Bode template.
    pub template: &'a Template,
    /// The limits in force.
    pub limits: &'a SpecLimits,
    /// The Monte Carlo, when run.
    pub montecarlo: Option<&'a McResult>,
    /// The tolerance allocation, when run.
    pub allocation: Option<&'a Allocation>,
    /// What the window shows over its curves besides the compared design.
    pub overlays: ReviewOverlays<'a>,
    /// The Rerun recording's file name, when one was saved.
    pub recording: Option<&'a str>,
    /// The tool's version.
    pub tool_version: &'a str,
    /// When the review was written (UTC, RFC 3339).
    pub date: &'a str,
}

/// The window's overlays besides the compared design, drawn in the review's figures as
/// in the window's (none from `review`).
#[derive(Clone, Copy, Debug, Default)]
pub struct ReviewOverlays<'a> {
    /// The visible pins, dashed after the compared design.
    pub ghosts: &'a [Ghost<'a>],
    /// The imported curves shown.
    pub measured: Measurements<'a>,
    /// The measured frequency response shown.
    pub measured_bode: Option<&'a MeasuredBode>,
}

/// The figures' size in the document (CSS px; the SVGs scale to the page width).
const FIGURE: Size = Size {
    width: 900.0,
    height: 480.0,
};

/// Colour of the compared design's curves (the window's too).
pub const OTHER_COLOR: palette::Rgb = palette::COMPARED;

/// The SHA-256 of `text`, hexadecimal.
#[must_use]
pub fn sha256_hex(text: &str) -> String {
    use sha2::Digest as _;
    let digest = sha2::Sha256::digest(text.as_bytes());
    digest.iter().fold(String::with_capacity(64), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// The current time, UTC, as RFC 3339 (`2026-12-23T05:30:00Z`).
#[must_use]
pub fn now_utc_rfc3339() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    rfc3339_utc(secs)
}

/// `secs` after the Unix epoch as RFC 3339, UTC: the civil date from the day count
/// (Howard Hinnant's algorithm).
#[must_use]
pub fn rfc3339_utc(secs: u64) -> String {
    let (days, rem) = (secs / 86_400, secs % 86_400);
    #[allow(clippy::cast_possible_wrap)]
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

const STYLE: &str = "body{font-family:Ubuntu,'DejaVu Sans',Arial,sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#111}\
h1{font-size:1.6em}h2{border-bottom:1px solid #999;margin-top:2em}\
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top;text-align:left}\
th{background:#eee}.pass{color:#176b2c;font-weight:bold}.fail{color:#b3161b;font-weight:bold}.other{color:#555}\
figure{margin:1.5em 0}figure svg{width:100%;height:auto;border:1px solid #ddd}figure svg.slot{width:420px;max-width:100%}figcaption{font-size:.9em;color:#333}\
code{font-size:.95em}pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:.85em}.why{color:#333;font-size:.9em}\
@media print{body{max-width:none;margin:0}figure{break-inside:avoid;page-break-inside:avoid;width:100%}\
figure svg{width:100%;border:none}h2{break-after:avoid}table{break-inside:auto}tr{break-inside:avoid}}";

/// The review document.
#[must_use]
pub fn review_html(r: &ReviewInputs<'_>) -> String {
    let m = &r.main;
    let mut h = String::new();
    let title = match &r.other {
        Some(o) => format!(
            "Design review: {} (B) against {} (A)",
            m.design.name, o.design.name
        ),
        None => format!("Design review: {}", m.design.name),
    };
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title><style>{STYLE}</style></head><body>\n<h1>{t}</h1>\n",
        t = escape(&title)
    );
    provenance(&mut h, r);
    parameters(&mut h, r);
    slot(&mut h, r);
    figures(&mut h, r);
    sheet(
        &mut h,
        "sheet",
        &format!("Specification sheet: {}", m.design.name),
        m.sheet,
    );
    if let Some(o) = &r.other {
        sheet(
            &mut h,
            "sheet-other",
            &format!(
                "Specification sheet of the compared design: {} (A)",
                o.design.name
            ),
            o.sheet,
        );
        differences(&mut h, m, o);
    }
    if let Some(mc) = r.montecarlo {
        let _ = writeln!(
            h,
            "<section id=\"montecarlo\"><h2>Tolerance Monte Carlo</h2><pre>{}</pre></section>",
            escape(&super::markdown::mc_markdown(mc))
        );
    }
    if let Some(a) = r.allocation {
        let _ = writeln!(
            h,
            "<section id=\"allocation\"><h2>Tolerance allocation</h2><pre>{}</pre></section>",
            escape(&super::markdown::allocation_markdown(a))
        );
    }
    h.push_str("</body></html>\n");
    h
}

fn provenance(h: &mut String, r: &ReviewInputs<'_>) {
    h.push_str("<section id=\"provenance\"><h2>Provenance</h2><table>");
    let mut row = |k: &str, v: &str| {
        let _ = write!(h, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
    };
    for (side, label) in std::iter::once((&r.main, if r.other.is_some() { " (B)" } else { "" }))
        .chain(r.other.iter().map(|o| (o, " (A)")))
    {
        row(&format!("design{label}"), &side.design.name);
        row(&format!("file{label}"), side.source);
        row(
            &format!("SHA-256 of the saved TOML{label}"),
            &sha256_hex(&side.design.to_toml_string()),
        );
    }
    row("tool", &format!("valve-designer {}", r.tool_version));
    row("date (UTC)", r.date);
    row(
        "mixability reference",
        &format!("{} (± {} mm/s)", r.reference.0.kind.label(), r.reference.1),
    );
    row(
        "Bode template",
        &format!(
            "{}{}",
            r.template.name,
            if r.template.provisional {
                " (provisional)"
            } else {
                ""
            }
        ),
    );
    row(
        "spec sheet",
        &format!("{} bodies; limits as in force at export", r.limits.bodies),
    );
    row("Rerun recording", r.recording.unwrap_or("none saved"));
    h.push_str("</table></section>\n");
}

fn parameters(h: &mut String, r: &ReviewInputs<'_>) {
    h.push_str("<section id=\"parameters\"><h2>Parameters</h2><table><tr><th>key</th>");
    let main = r.main.design.numeric_parameters();
    let other = r.other.map(|o| o.design.numeric_parameters());
    match &other {
        Some(_) => h.push_str("<th>B (reviewed)</th><th>A</th><th>B − A</th></tr>"),
        None => h.push_str("<th>value</th></tr>"),
    }
    let find =
        |set: &[(String, f64)], k: &str| set.iter().find(|(key, _)| key == k).map(|(_, v)| *v);
    let mut keys: Vec<String> = main.iter().map(|(k, _)| k.clone()).collect();
    if let Some(o) = &other {
        keys.extend(
            o.iter()
                .map(|(k, _)| k.clone())
                .filter(|k| find(&main, k).is_none()),
        );
    }
    for k in keys {
        let b = find(&main, &k);
        // The file's own digits (Rust's shortest round-trip decimals).
        let text = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v}"));
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td>",
            escape(&k),
            text(b)
        );
        if let Some(o) = &other {
            let a = find(o, &k);
            let changed = a != b;
            // The difference to 6 significant digits (0.2, not 0.20000000000000007).
            let diff = a
                .zip(b)
                .map_or("—".to_string(), |(a, b)| format_sig(b - a, 6));
            let _ = write!(
                h,
                "<td>{}</td><td>{}</td>",
                text(a),
                if changed { diff } else { String::new() }
            );
        }
        h.push_str("</tr>");
    }
    h.push_str("</table></section>\n");
}

/// The slot (a, b, h) to scale: its outline, the bases and the length in mm.
fn slot_svg(design: &Design) -> String {
    let (a, b, len) = (
        design.slot.small_base_mm,
        design.large_base_mm(),
        design.slot.length_mm,
    );
    let mut s = String::from(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"slot\" width=\"420\" height=\"200\" viewBox=\"0 0 420 200\" font-family=\"Ubuntu, 'DejaVu Sans', Arial, sans-serif\" font-size=\"12\"><rect width=\"420\" height=\"200\" fill=\"#ffffff\"/>",
    );
    if !(a.is_finite() && b.is_finite() && len > 0.0 && a > 0.0 && b >= 0.0) {
        s.push_str("<text x=\"10\" y=\"100\">no slot geometry to draw</text></svg>");
        return s;
    }
    let scale = (300.0 / len).min(150.0 / a.max(b));
    let (x0, cy) = (60.0, 95.0);
    let p = |sx: f64, w: f64| format!("{:.2},{:.2}", x0 + sx * scale, cy - w * scale / 2.0);
    let _ = write!(
        s,
        "<polygon points=\"{} {} {} {}\" fill=\"#dde8fb\" stroke=\"#222\" stroke-width=\"1.5\"/>",
        p(0.0, a),
        p(len, b),
        p(len, -b),
        p(0.0, -a)
    );
    let _ = write!(
        s,
        "<text x=\"{:.2}\" y=\"{cy}\" text-anchor=\"end\">a {a:.3}</text>",
        x0 - 4.0
    );
    let _ = write!(
        s,
        "<text x=\"{:.2}\" y=\"{cy}\">b {b:.3}</text>",
        x0 + len * scale + 4.0
    );
    let _ = write!(
        s,
        "<text x=\"60\" y=\"190\">h = {len:.3} mm (stroke to the right), widths in mm, to scale</text></svg>"
    );
    s
}

fn slot(h: &mut String, r: &ReviewInputs<'_>) {
    h.push_str("<section id=\"slot\"><h2>Slot</h2>");
    for (side, label) in std::iter::once((&r.main, "")).chain(r.other.iter().map(|o| (o, " (A)"))) {
        let _ = write!(
            h,
            "<figure id=\"fig-slot{}\">{}<figcaption>Slot of {}{label}: {} slot(s) per edge{}</figcaption></figure>",
            if label.is_empty() { "" } else { "-other" },
            slot_svg(side.design),
            escape(&side.design.name),
            side.design.slot.count,
            if side.design.slot.chamber2.is_some() {
                "; chamber 2 has its own slot (adapted valve, E20)"
            } else {
                ""
            }
        );
    }
    h.push_str("</section>\n");
}

fn figure(h: &mut String, id: &str, fig: &Figure, caption: &str) {
    let _ = writeln!(
        h,
        "<figure id=\"fig-{id}\">{}<figcaption>{}</figcaption></figure>",
        to_svg(fig, FIGURE),
        escape(caption)
    );
}

/// The review's figures of `r`, `(id, figure, caption)`, in document order: the curves
/// of SPEC §19 and, with a compared design, its curves overlaid and the B − A speed gain.
#[must_use]
pub fn review_figures(r: &ReviewInputs<'_>) -> Vec<(String, Figure, String)> {
    let m = &r.main;
    let ghost_name = r.other.map(|o| format!("A: {}", o.design.name));
    let ghost_bode = r
        .other
        .and_then(|o| o.closed_loop.map(|c| c.points.as_slice()));
    let ghosts: Vec<Ghost<'_>> = r
        .other
        .iter()
        .zip(&ghost_name)
        .map(|(o, name)| Ghost {
            name,
            color: OTHER_COLOR,
            curves: &o.analysis.curves,
            load_speed: &o.analysis.load_speed,
            bode: ghost_bode,
        })
        .chain(r.overlays.ghosts.iter().copied())
        .collect();
    let inputs = StaticInputs {
        name: &m.design.name,
        analysis: m.analysis,
        reference: Some(r.reference),
        limits: r.limits,
        bodies: r.limits.bodies,
        x_max_m: mm_to_m(m.design.stroke.x_max_mm),
        lever_ratio: m.design.stroke.lever_ratio,
        ghosts: &ghosts,
        measured: r.overlays.measured,
    };
    let mut out = vec![
        ("flow".to_string(), curves::flow(&inputs), "Flow gain: the load flow with the ports shorted (E12), the compared design dashed.".to_string()),
        ("pressure".into(), curves::pressure(&inputs), "Pressure gain: P1, P2 and ΔP with the ports blocked; the compared design's ΔP dashed.".into()),
        ("leakage".into(), curves::leakage(&inputs), "Internal leakage with the ports blocked (the limit per body drawn when it is within three times the curve's peak).".into()),
        ("speed-gain".into(), curves::speed_gain(&inputs), format!("Speed gain against the reference with the ±{} mm/s mixability band (the mixability requirement); failing openings marked.", r.reference.1)),
        ("load-speed".into(), curves::load_speed(&inputs), "Load/speed at full opening with the spec domain (no-load speeds, reversibility per body).".into()),
    ];
    if let Some(c) = m.closed_loop {
        {
            let [gain, phase] = curves::bode(&BodeInputs {
                name: &m.design.name,
                points: &c.points,
                template: Some(r.template),
                amplitude_sweep: &[],
                ghosts: &ghosts,
                measured: r.overlays.measured_bode,
            });
            let verdict = if c.check.pass { "inside" } else { "outside" };
            out.push(("bode-gain".into(), gain, format!("Closed-loop Bode gain ({} model, lever amplitude {} mm) against the template: {verdict}.", c.model.label(), format_sig(c.amplitude_m * 1e3, 3))));
            out.push((
                "bode-phase".into(),
                phase,
                "Closed-loop Bode phase against the template.".into(),
            ));
            if let Some(trace) = m.small_amplitude {
                out.push(("small-amplitude".into(), curves::small_amplitude(&m.design.name, trace, c.small_amplitude_pct), format!("Small-amplitude test: {} mm peak to peak at 1 Hz from rest; the reading is the rod's p-p over the lever's, on the settled cycles.", format_sig(c.small_amplitude_pp_m * 1e3, 3))));
            }
        }
    }
    if let Some(reach) = m.reachable {
        let tests = match m.closed_loop {
            Some(c) => curves::reachable_test_points(
                reach,
                &c.points.iter().map(|p| p.freq_hz).collect::<Vec<_>>(),
                &[c.amplitude_m],
            ),
            None => (Vec::new(), Vec::new()),
        };
        out.push(("reachable".into(), curves::reachable(&m.design.name, reach, None, (&tests.0, &tests.1)), "Reachable domain (E17): the stroke, speed, acceleration and low-amplitude limits, the hydraulic natural frequency, and the test points.".into()));
    }
    if let Some(o) = r.other {
        out.push((
            "speed-difference".into(),
            speed_difference(m, &o, r.reference.1),
            "B − A speed gain at each opening, with the ± mixability tolerance.".into(),
        ));
    }
    out
}

fn figures(h: &mut String, r: &ReviewInputs<'_>) {
    h.push_str("<section id=\"curves\"><h2>Curves</h2>");
    for (id, fig, caption) in review_figures(r) {
        figure(h, &id, &fig, &caption);
    }
    h.push_str("</section>\n");
}

/// `v_B − v_A` against the opening (mm/s), on A's grid (both sides share it).
fn speed_difference(b: &ReviewSide<'_>, a: &ReviewSide<'_>, tol: f64) -> Figure {
    let (cb, ca) = (&b.analysis.curves, &a.analysis.curves);
    let (x0, x1) = (
        ca.opening_pct.first().copied().unwrap_or(-100.0),
        ca.opening_pct.last().copied().unwrap_or(100.0),
    );
    let pts: Vec<[f64; 2]> = ca
        .opening_pct
        .iter()
        .zip(ca.speed_m_s.iter().zip(&cb.speed_m_s))
        .map(|(x, (va, vb))| [*x, m_s_to_mm_s(vb - va)])
        .collect();
    Figure::new(
        format!("Speed gain B − A: {} − {}", b.design.name, a.design.name),
        Axis::linear(curves::OPENING_AXIS),
        Axis::linear("v_B − v_A [mm/s]"),
    )
    .with(Series::dashed(
        format!("+{tol} mm/s"),
        palette::FAIL,
        vec![[x0, tol], [x1, tol]],
    ))
    .with(Series::dashed(
        format!("−{tol} mm/s"),
        palette::FAIL,
        vec![[x0, -tol], [x1, -tol]],
    ))
    .with(Series::line("B − A", palette::SPEED, pts))
}

fn sheet(h: &mut String, id: &str, title: &str, rows: &[SpecRow]) {
    let _ = write!(
        h,
        "<section id=\"{id}\"><h2>{}</h2><table class=\"sheet\"><tr><th>id</th><th>item</th><th>value</th><th>requirement</th><th>verdict</th><th>definition, reading and reason</th><th>to pass</th></tr>",
        escape(title)
    );
    for s in rows {
        let class = match s.pass {
            Some(true) => "pass",
            Some(false) => "fail",
            None => "other",
        };
        let pass_attr = s.pass.map_or("null", |p| if p { "true" } else { "false" });
        let value = if s.value_text.is_empty() {
            s.value.map_or("—".to_string(), |v| {
                format!("{} {}", format_sig(v, 4), s.unit)
            })
        } else {
            s.value_text.clone()
        };
        let _ = write!(
            h,
            "<tr class=\"item\" data-id=\"{}\" data-status=\"{}\" data-pass=\"{pass_attr}\"><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td class=\"{class}\">{}</td><td class=\"why\">{}<br><i>reading:</i> {}<br><i>reason:</i> {}</td><td>{}</td></tr>",
            escape(&s.id),
            escape(&s.status),
            escape(&s.id),
            escape(&s.item),
            escape(&value),
            escape(&s.requirement),
            escape(&s.status),
            escape(&s.definition),
            escape(&s.reading),
            escape(&s.reason),
            escape(s.to_pass_text.as_deref().unwrap_or(""))
        );
    }
    h.push_str("</table></section>\n");
}

fn differences(h: &mut String, b: &ReviewSide<'_>, a: &ReviewSide<'_>) {
    h.push_str("<section id=\"differences\"><h2>Differences (B − A)</h2><table><tr><th>item</th><th>A</th><th>B</th><th>B − A</th><th>verdict A → B</th></tr>");
    for rb in b.sheet {
        let ra = a.sheet.iter().find(|r| r.id == rb.id);
        let val = |r: Option<&SpecRow>| {
            r.and_then(|r| r.value)
                .map_or("—".to_string(), |v| format_sig(v, 4))
        };
        let diff = ra
            .and_then(|r| r.value)
            .zip(rb.value)
            .map_or(String::new(), |(x, y)| {
                format!("{} {}", format_sig(y - x, 3), rb.unit)
            });
        let verdicts = format!("{} → {}", ra.map_or("—", |r| r.status.as_str()), rb.status);
        let changed = ra.is_none_or(|r| r.status != rb.status);
        let _ = write!(
            h,
            "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            if changed {
                " class=\"changed\" style=\"background:#fff3c4\""
            } else {
                ""
            },
            escape(&rb.item),
            val(ra),
            val(Some(rb)),
            escape(&diff),
            escape(&verdicts)
        );
    }
    h.push_str("</table></section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_the_calendars() {
        assert_eq!(rfc3339_utc(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a century year) and the day after.
        assert_eq!(rfc3339_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339_utc(951_868_799), "2000-02-29T23:59:59Z");
        assert_eq!(rfc3339_utc(951_868_800), "2000-03-01T00:00:00Z");
        assert_eq!(rfc3339_utc(1_798_000_000), "2026-12-23T04:26:40Z");
    }

    #[test]
    fn the_hash_is_sha256() {
        assert_eq!(
            sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
