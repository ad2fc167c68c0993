//! The design review (SPEC §19) in a real browser: `review --preset trapezoid-a0.8
//! --compare-with preset:trapezoid-a0.6` written fresh, checked to have no external
//! reference (no `src=`, `href=`, `srcset=`, `url(`, `@import`, `<link` or `<script src`
//! whose value does not start with `data:` or `#`), then opened from a file in headless
//! Chromium (Debian's `chromium` package, `/usr/bin/chromium`) with the network blocked.
//!
//! Chromium runs `--headless --no-sandbox --disable-gpu --disable-background-networking
//! --disable-component-update --disable-sync --no-first-run --disable-quic` with a new
//! empty `--user-data-dir`, and the network is blocked twice over: every host name
//! resolves to nothing (`--host-resolver-rules="MAP * ~NOTFOUND"`) and every request,
//! loopback included, goes to a proxy where nothing listens (`--proxy-server=127.0.0.1:9`
//! with `--proxy-bypass-list=<-loopback>`). The planted page's test shows that a request
//! to a listener on this machine's loopback never arrives.
//!
//! The check runs in the page: a copy of the document gets a hook at the top of its head
//! (uncaught errors, failed loads, `console.error`) and a checker at the end of its body
//! that, on `load`, writes its findings as JSON into a `<pre id="review-checker">`: the
//! rendered size of every `svg.figure` and `svg.slot`, the broken `<img>`s, the errors,
//! the figures' and sections' ids, and every sheet row's `data-id`, `data-pass` and
//! `data-status`. `--dump-dom` prints the DOM after `load`; the test reads the JSON back,
//! and Chromium's own log (`--enable-logging=stderr --v=0`) adds any `CONSOLE` or
//! `Uncaught` line. The page must have every figure rendered at a non-zero size, no
//! broken image, no error; its verdicts (section#sheet, and the compared design's in
//! section#sheet-other) are `report --format json`'s `spec[]`, item by item.
//!
//! Without `/usr/bin/chromium` the test fails on CI (`CI` set) and is skipped elsewhere,
//! saying so (`apt-get install -y chromium`; `.ci/run` and `scripts/test.sh` install it).

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod system_tool;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use serde::Deserialize;

/// Debian's Chromium.
const CHROMIUM: &str = "/usr/bin/chromium";

/// Chromium's flags: headless, no profile state, no background traffic, no network.
const CHROMIUM_FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
    "--enable-logging=stderr",
    "--v=0",
    "--virtual-time-budget=5000",
];

/// How long Chromium may take on one page before the test gives up on it.
const CHROMIUM_TIMEOUT: Duration = Duration::from_mins(2);

/// The figures SPEC §19 lists for a review, and with a compared design.
const FIGURES: &[&str] = &[
    "fig-flow",
    "fig-pressure",
    "fig-leakage",
    "fig-speed-gain",
    "fig-load-speed",
    "fig-bode-gain",
    "fig-bode-phase",
    "fig-small-amplitude",
    "fig-reachable",
    "fig-slot",
];
const COMPARE_FIGURES: &[&str] = &["fig-speed-difference"];

/// First in the head: records uncaught errors, failed loads and `console.error`.
const HOOK: &str = "<script>window.__reviewErrors=[];\
window.addEventListener('error',function(e){var t=e.target;\
window.__reviewErrors.push(t&&t!==window?'failed to load <'+t.tagName+'> '+String(t.src||(t.href&&(t.href.baseVal||t.href))||''):'uncaught: '+e.message);},true);\
var __ce=console.error;console.error=function(){window.__reviewErrors.push('console.error: '+Array.prototype.join.call(arguments,' '));return __ce.apply(console,arguments);};\
</script>";

/// Last in the body: on `load`, the findings as JSON (ASCII, no `<>&`) in a `<pre>`.
const CHECKER: &str = r"<script>(function(){function run(){
var out={svgs:[],broken_images:[],errors:window.__reviewErrors||['the hook did not run'],figures:[],sections:[],rows:[]};
document.querySelectorAll('svg.figure, svg.slot').forEach(function(s){var b=s.getBoundingClientRect();var f=s.closest('figure');
out.svgs.push({class:s.getAttribute('class'),figure:f?f.id:'',width:b.width,height:b.height});});
Array.prototype.forEach.call(document.images,function(i){if(!i.complete||i.naturalWidth===0){out.broken_images.push(i.getAttribute('src')||'');}});
document.querySelectorAll('figure').forEach(function(f){out.figures.push(f.id);});
document.querySelectorAll('section').forEach(function(s){out.sections.push(s.id);});
document.querySelectorAll('tr.item').forEach(function(r){var s=r.closest('section');
out.rows.push({section:s?s.id:'',id:r.getAttribute('data-id'),pass:r.getAttribute('data-pass'),status:r.getAttribute('data-status')});});
var json=JSON.stringify(out).replace(/[^\x20-\x7e]|[<>&]/g,function(c){return '\\u'+('000'+c.charCodeAt(0).toString(16)).slice(-4);});
var p=document.createElement('pre');p.id='review-checker';p.textContent=json;document.body.appendChild(p);}
if(document.readyState==='complete'){run();}else{window.addEventListener('load',run);}})();</script>";

/// What the checker found in the rendered page.
#[derive(Debug, Deserialize)]
struct Findings {
    svgs: Vec<RenderedSvg>,
    broken_images: Vec<String>,
    errors: Vec<String>,
    figures: Vec<String>,
    sections: Vec<String>,
    rows: Vec<Row>,
}

/// One `svg.figure` or `svg.slot` as laid out (CSS px).
#[derive(Debug, Deserialize)]
struct RenderedSvg {
    class: String,
    /// The id of the `<figure>` it is in ("" when none).
    figure: String,
    width: f64,
    height: f64,
}

/// One sheet row's attributes.
#[derive(Debug, Deserialize)]
struct Row {
    section: String,
    id: String,
    pass: String,
    status: String,
}

/// The page as Chromium rendered it.
struct Rendered {
    findings: Findings,
    /// Chromium's log lines about the page's console (`CONSOLE`, `Uncaught`).
    console: Vec<String>,
}

fn run(args: &[&str]) -> String {
    let started = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_valve-designer"))
        .args(args)
        .output()
        .unwrap();
    eprintln!(
        "{:>6.2} s  valve-designer {}",
        started.elapsed().as_secs_f64(),
        args.join(" ")
    );
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The references in `html` that point outside it (each as its byte offset and text):
/// the values of the attributes `src`, `href` (`xlink:href` too) and `srcset`, of `url(`
/// and `@import`, and the `<link>` and `<script src>` tags, unless the value starts with
/// `data:` or `#`. Case and spaces around `=` do not matter.
fn external_references(html: &str) -> Vec<String> {
    let lower = html.to_ascii_lowercase();
    let bytes = lower.as_bytes();
    let allowed = |at: usize| {
        let rest = lower[at..].trim_start();
        let rest = rest.trim_start_matches(['"', '\'']).trim_start();
        rest.starts_with("data:") || rest.starts_with('#')
    };
    let snippet = |at: usize| {
        let end = (at + 80).min(html.len());
        let end = (end..=html.len())
            .find(|e| html.is_char_boundary(*e))
            .unwrap();
        format!("at byte {at}: {}", &html[at..end])
    };
    let mut found = Vec::new();
    for name in ["src", "href", "srcset"] {
        for (at, _) in lower.match_indices(name) {
            // An attribute's name is a whole word (`data-src`, `srcset` for `src`: not
            // this one), then `=`.
            let before = at.checked_sub(1).map(|k| bytes[k]);
            if before.is_some_and(|b| b.is_ascii_alphanumeric() || b == b'-') {
                continue;
            }
            let rest = &lower[at + name.len()..];
            let Some(value) = rest.trim_start().strip_prefix('=') else {
                continue;
            };
            if !allowed(lower.len() - value.len()) {
                found.push(snippet(at));
            }
        }
    }
    for needle in ["url(", "@import"] {
        for (at, _) in lower.match_indices(needle) {
            if !allowed(at + needle.len()) {
                found.push(snippet(at));
            }
        }
    }
    // A `<link>` needs an href, and that href must be data: or #; a `<script>` may not
    // load a file (both attributes are checked above; a bare `<link>` is named here).
    for (at, _) in lower.match_indices("<link") {
        let tag = &lower[at..at + lower[at..].find('>').unwrap_or(lower.len() - at)];
        if !tag.contains("href=") {
            found.push(snippet(at));
        }
    }
    found.sort();
    found.dedup();
    found
}

/// `html` with the hook first in its head and the checker last in its body.
fn instrument(html: &str) -> String {
    let lower = html.to_ascii_lowercase();
    let head = lower
        .find("<meta charset=\"utf-8\">")
        .map(|i| i + "<meta charset=\"utf-8\">".len())
        .or_else(|| lower.find("<head>").map(|i| i + "<head>".len()))
        .unwrap_or(0);
    let body_end = lower.rfind("</body>").unwrap_or(html.len());
    assert!(head <= body_end, "a document with a head before its body");
    format!(
        "{}{HOOK}{}{CHECKER}{}",
        &html[..head],
        &html[head..body_end],
        &html[body_end..]
    )
}

/// Opens `page` (an HTML file) in headless Chromium with the network blocked; the
/// checker's findings and Chromium's console lines.
fn render(chromium: &Path, page: &Path) -> Rendered {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("checked.html");
    std::fs::write(&copy, instrument(&std::fs::read_to_string(page).unwrap())).unwrap();
    let profile = dir.path().join("profile");
    std::fs::create_dir(&profile).unwrap();
    let (dom, log) = (dir.path().join("dom.html"), dir.path().join("chromium.log"));
    let started = Instant::now();
    let mut child = Command::new(chromium)
        .args(CHROMIUM_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", copy.display()))
        .stdout(std::fs::File::create(&dom).unwrap())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > CHROMIUM_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium took over {CHROMIUM_TIMEOUT:?} on {}",
                page.display()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    eprintln!(
        "{:>6.2} s  chromium --dump-dom {}",
        started.elapsed().as_secs_f64(),
        page.display()
    );
    let log = std::fs::read_to_string(&log).unwrap();
    assert!(status.success(), "chromium: {status}\n{log}");
    let dom = std::fs::read_to_string(&dom).unwrap();
    let open = "<pre id=\"review-checker\">";
    let start = dom
        .find(open)
        .unwrap_or_else(|| panic!("the checker wrote nothing; chromium's log:\n{log}"))
        + open.len();
    let end = start + dom[start..].find("</pre>").unwrap();
    let findings = serde_json::from_str(&dom[start..end])
        .unwrap_or_else(|e| panic!("the checker's JSON: {e}\n{}", &dom[start..end]));
    let console = log
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .map(str::to_string)
        .collect();
    Rendered { findings, console }
}

/// What is wrong with a rendered page: an SVG of no size, a broken image, an error.
fn problems(r: &Rendered) -> Vec<String> {
    let f = &r.findings;
    let mut out = Vec::new();
    if f.svgs.is_empty() {
        out.push("no svg.figure or svg.slot in the page".to_string());
    }
    for s in &f.svgs {
        if !(s.width > 0.0 && s.height > 0.0) {
            out.push(format!(
                "svg.{} in figure#{} rendered {} × {} px",
                s.class, s.figure, s.width, s.height
            ));
        }
    }
    out.extend(
        f.broken_images
            .iter()
            .map(|s| format!("broken <img src={s}>")),
    );
    out.extend(f.errors.iter().map(|e| format!("page error: {e}")));
    out.extend(r.console.iter().map(|c| format!("console: {c}")));
    out
}

/// `(id, pass, status)` of the rows of `section` (pass as the page writes it).
fn page_verdicts(f: &Findings, section: &str) -> Vec<(String, String, String)> {
    f.rows
        .iter()
        .filter(|r| r.section == section)
        .map(|r| (r.id.clone(), r.pass.clone(), r.status.clone()))
        .collect()
}

/// `(id, pass, status)` of `report --format json`'s `spec[]`.
fn report_verdicts(report: &str) -> Vec<(String, String, String)> {
    let json: serde_json::Value = serde_json::from_str(report).unwrap();
    json["spec"]
        .as_array()
        .expect("report's spec[]")
        .iter()
        .map(|s| {
            let pass = match &s["pass"] {
                serde_json::Value::Bool(b) => b.to_string(),
                serde_json::Value::Null => "null".to_string(),
                other => panic!("spec[].pass = {other}"),
            };
            let text = |k: &str| s[k].as_str().unwrap_or_default().to_string();
            (text("id"), pass, text("status"))
        })
        .collect()
}

/// The page's sheet in `section` is `report`'s, item by item.
fn assert_same_verdicts(f: &Findings, section: &str, report: &str) {
    let (page, report) = (page_verdicts(f, section), report_verdicts(report));
    assert!(!report.is_empty(), "report's sheet is empty");
    for (k, expected) in report.iter().enumerate() {
        let shown = page.get(k);
        assert_eq!(
            shown,
            Some(expected),
            "section#{section}, row {k}: the page shows {shown:?}, report (id, pass, status) {expected:?}"
        );
    }
    assert_eq!(page.len(), report.len(), "section#{section}: {page:?}");
}

#[test]
fn the_review_renders_offline_in_chromium_with_reports_verdicts() {
    let Some(chromium) = system_tool::required(
        CHROMIUM,
        "chromium",
        "review_browser: the review document in headless Chromium",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let out = page.to_str().unwrap();
    run(&[
        "review",
        "--preset",
        "trapezoid-a0.8",
        "--compare-with",
        "preset:trapezoid-a0.6",
        "--out",
        out,
    ]);
    let report_b = run(&["report", "--preset", "trapezoid-a0.8", "--format", "json"]);
    let report_a = run(&["report", "--preset", "trapezoid-a0.6", "--format", "json"]);
    let html = std::fs::read_to_string(&page).unwrap();
    let external = external_references(&html);
    assert!(external.is_empty(), "external references:\n{external:#?}");
    // SPEC §19: the document runs no script (the checker is added to a copy).
    assert!(
        !html.to_ascii_lowercase().contains("<script"),
        "a <script> in the review"
    );

    let rendered = render(&chromium, &page);
    let wrong = problems(&rendered);
    assert!(
        wrong.is_empty(),
        "the rendered review:\n{}",
        wrong.join("\n")
    );
    let f = &rendered.findings;
    for id in FIGURES.iter().chain(COMPARE_FIGURES) {
        assert!(
            f.svgs.iter().any(|s| s.figure == *id),
            "{id}: no rendered SVG (figures: {:?})",
            f.figures
        );
    }
    for id in ["sheet", "sheet-other", "differences"] {
        assert!(
            f.sections.iter().any(|s| s == id),
            "section#{id} (sections: {:?})",
            f.sections
        );
    }
    assert_same_verdicts(f, "sheet", &report_b);
    assert_same_verdicts(f, "sheet-other", &report_a);
}

/// A page with every fault the check is for: the check names each, and a request to a
/// listener on this machine's loopback never arrives.
#[test]
fn the_check_catches_a_planted_faulty_page() {
    let Some(chromium) = system_tool::required(
        CHROMIUM,
        "chromium",
        "review_browser: the planted faulty page in headless Chromium",
    ) else {
        return;
    };
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    listener.set_nonblocking(true).unwrap();
    let local = format!("http://{}", listener.local_addr().unwrap());
    let dir = tempfile::tempdir().unwrap();
    let page: PathBuf = dir.path().join("planted.html");
    let html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>planted</title></head><body>\
         <figure id=\"fig-good\"><svg class=\"figure\" width=\"300\" height=\"100\"><rect width=\"300\" height=\"100\"/></svg></figure>\
         <figure id=\"fig-empty\"><svg class=\"figure\" width=\"0\" height=\"0\"></svg></figure>\
         <figure id=\"fig-hidden\"><svg class=\"slot\" width=\"40\" height=\"40\" style=\"display:none\"></svg></figure>\
         <p>Ünïcode “quotes” & <b>markup</b></p>\
         <img src=\"{local}/local.png\"><img src=\"http://example.com/remote.png\">\
         <div style=\"width:10px;height:10px;background:url({local}/background.png)\"></div>\
         <script>console.error('planted console error'); plantedMissingFunction();</script>\
         </body></html>"
    );
    std::fs::write(&page, &html).unwrap();
    assert_eq!(external_references(&html).len(), 3, "{html}");

    let rendered = render(&chromium, &page);
    let wrong = problems(&rendered).join("\n");
    for needle in [
        "svg.figure in figure#fig-empty rendered 0 × 0 px",
        "svg.slot in figure#fig-hidden rendered 0 × 0 px",
        "broken <img src=http://example.com/remote.png>",
        &format!("broken <img src={local}/local.png>"),
        "page error: console.error: planted console error",
        "page error: uncaught: Uncaught ReferenceError: plantedMissingFunction",
        "console: ",
    ] {
        assert!(wrong.contains(needle), "{needle:?} not in:\n{wrong}");
    }
    assert!(!wrong.contains("fig-good"), "{wrong}");
    match listener.accept() {
        Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
        other => panic!("the page reached {local} on loopback: {other:?}"),
    }
}

#[test]
fn the_reference_finder_finds_planted_references_and_nothing_else() {
    let planted = "<img src=\"http://a/x.png\"><use xlink:href='http://b/s.svg#s'/>\
                   <div style=\"background:url( 'http://c/y.png')\"></div>\
                   <style>@import \"d.css\";</style><LINK REL=stylesheet HREF=e.css>\
                   <script src=f.js></script><link rel=preload><img alt=x SRC = \"g.png\">";
    let found = external_references(planted);
    assert_eq!(found.len(), 8, "{found:#?}");
    for needle in [
        "http://a", "http://b", "http://c", "d.css", "e.css", "f.js", "preload", "g.png",
    ] {
        assert!(
            found.iter().any(|f| f.contains(needle)),
            "{needle}: {found:#?}"
        );
    }
    let decoys = "<svg xmlns=\"http://www.w3.org/2000/svg\"><use href=\"#marker\"/>\
                  <rect fill=\"url(#grad)\"/></svg><img src=\"data:image/png;base64,AAAA\">\
                  <a href='#sheet'>sheet</a><i data-src=\"x\">a src of truth, srcs, href</i>\
                  <link rel=icon href=\"data:,\">";
    assert_eq!(external_references(decoys), Vec::<String>::new());
}
