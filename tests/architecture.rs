//! The house rules, read from the sources: data flows one way (design | io → model →
//! analysis → ui | export | cli), `main.rs` stays a few lines, no file grows past 700
//! lines, nothing in the repository points at a SPEC outside it, and no error below the
//! window is a bare `String`.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// Lines of `file` that name `crate::<module>` (a `use` or a path), outside comments.
fn mentions(file: &Path, module: &str) -> Vec<String> {
    let text = std::fs::read_to_string(file).unwrap();
    let needle = format!("crate::{module}");
    text.lines()
        .filter(|l| {
            let code = l.split("//").next().unwrap_or("");
            code.contains(&needle)
                && code[code.find(&needle).unwrap() + needle.len()..]
                    .chars()
                    .next()
                    .is_none_or(|c| !c.is_alphanumeric() && c != '_')
        })
        .map(|l| format!("{}: {}", file.display(), l.trim()))
        .collect()
}

/// Every mention in `layer` of a module it must not use.
fn violations(layer: &str, forbidden: &[&str]) -> Vec<String> {
    rust_files(&Path::new("src").join(layer))
        .iter()
        .flat_map(|f| forbidden.iter().flat_map(move |m| mentions(f, m)))
        .collect()
}

#[test]
fn data_flows_one_way() {
    let rules: [(&str, &[&str]); 6] = [
        (
            "model",
            &["design", "analysis", "io", "export", "ui", "cli"],
        ),
        ("design", &["analysis", "io", "export", "ui", "cli"]),
        (
            "numerics",
            &["model", "design", "analysis", "io", "export", "ui", "cli"],
        ),
        ("analysis", &["io", "export", "ui", "cli"]),
        ("io", &["export", "ui", "cli"]),
        ("export", &["ui", "cli"]),
    ];
    let mut all = Vec::new();
    for (layer, forbidden) in rules {
        all.extend(violations(layer, forbidden));
    }
    assert!(
        all.is_empty(),
        "imports against the flow:\n{}",
        all.join("\n")
    );
}

/// The sibling files (`super::name`, `crate::<dir>::name`) that `file` in `dir` names.
fn siblings_named(file: &Path, dir: &Path, names: &[String]) -> Vec<String> {
    let text = std::fs::read_to_string(file).unwrap();
    let module = dir
        .strip_prefix("src")
        .unwrap()
        .to_string_lossy()
        .replace('/', "::");
    names
        .iter()
        .filter(|n| file.file_stem().is_some_and(|s| s != n.as_str()))
        .filter(|n| {
            let needles = [format!("super::{n}"), format!("crate::{module}::{n}")];
            text.lines().any(|l| {
                let code = l.split("//").next().unwrap_or("");
                needles.iter().any(|needle| {
                    code.match_indices(needle.as_str()).any(|(i, _)| {
                        code[i + needle.len()..]
                            .chars()
                            .next()
                            .is_none_or(|c| !c.is_alphanumeric() && c != '_')
                    })
                })
            })
        })
        .cloned()
        .collect()
}

#[test]
fn no_two_sibling_files_import_each_other() {
    // A circle of imports between two files of one folder (report ⇄ redundancy, say)
    // means neither can be read alone: what both need belongs in their parent.
    let mut dirs = vec![PathBuf::from("src")];
    let mut circles = Vec::new();
    while let Some(dir) = dirs.pop() {
        let mut files = Vec::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs")
                && path
                    .file_stem()
                    .is_some_and(|s| s != "mod" && s != "lib" && s != "main")
            {
                files.push(path);
            }
        }
        let names: Vec<String> = files
            .iter()
            .map(|f| f.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        for (f, name) in files.iter().zip(&names) {
            for other in siblings_named(f, &dir, &names) {
                let back = dir.join(format!("{other}.rs"));
                if name < &other && siblings_named(&back, &dir, &names).contains(name) {
                    circles.push(format!("{}: {name} ⇄ {other}", dir.display()));
                }
            }
        }
    }
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_model_never_sees_the_window_or_the_recordings() {
    for f in rust_files(Path::new("src/model")) {
        let text = std::fs::read_to_string(&f).unwrap();
        for lib in ["egui", "eframe", "rerun"] {
            assert!(
                !text.contains(&format!("{lib}::")),
                "{} uses {lib}",
                f.display()
            );
        }
    }
}

#[test]
fn main_is_a_few_lines_and_no_file_is_over_700_lines() {
    let main = std::fs::read_to_string("src/main.rs").unwrap();
    assert!(
        main.lines().count() < 80,
        "src/main.rs: {} lines",
        main.lines().count()
    );
    let long: Vec<String> = rust_files(Path::new("src"))
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).unwrap().lines().count();
            (n > 700).then(|| format!("{}: {n} lines", f.display()))
        })
        .collect();
    assert!(
        long.is_empty(),
        "files over 700 lines:\n{}",
        long.join("\n")
    );
}

#[test]
fn nothing_points_outside_the_repository() {
    let mut files = rust_files(Path::new("src"));
    files.extend(rust_files(Path::new("tests")));
    files.extend(rust_files(Path::new("benches")));
    files.extend(
        ["README.md", "docs/model.md", "Cargo.toml"]
            .iter()
            .map(PathBuf::from),
    );
    let outside = ["../shared", "SPEC.md"];
    let mut found = Vec::new();
    for f in files {
        if f.ends_with("architecture.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        for (k, line) in text.lines().enumerate() {
            if outside.iter().any(|o| line.contains(o)) {
                found.push(format!("{}:{}: {}", f.display(), k + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "references outside the repository:\n{}",
        found.join("\n")
    );
    assert!(Path::new("docs/model.md").is_file());
}

mod module_graph;

#[test]
fn the_cycle_finder_finds_a_planted_cycle() {
    // A test of the test: a → b::c → d → a planted in a fixture, with decoys (a path in a
    // comment, one in a string, `super::*` in an inline test module).
    let g = module_graph::graph(Path::new("tests/fixtures/planted_cycle/src"));
    assert_eq!(
        g.cycles(),
        vec![vec!["a".to_string(), "b::c".into(), "d".into(), "a".into()]]
    );
    assert!(g.edges["a"].contains("b::c") && !g.edges["a"].contains("e"));
    assert_eq!(g.edges["d"].iter().collect::<Vec<_>>(), ["a", "e"]);
    assert!(g.edges["e"].is_empty() && g.edges[""].is_empty());
}

#[test]
fn no_import_cycle_of_any_length() {
    let sets = module_graph::graph(Path::new("src")).strongly_connected();
    assert!(
        sets.is_empty(),
        "import cycles among src/ modules (one cycle through each set, then all its \
         modules):\n{}",
        sets.iter()
            .map(|(cycle, all)| format!(
                "{}\n    ({} modules: {})",
                cycle.join(" → "),
                all.len(),
                all.join(", ")
            ))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn the_window_layers_point_down() {
    // docs/architecture.md: panels and tools never reach the app shell; tools see no
    // panel and not the store; the store sees no panel, no tool and not the shell; commands are
    // plain data below the panels (naming the store's plain settings types, as Tab).
    let g = module_graph::graph(Path::new("src"));
    let under = |m: &str, root: &str| m == root || m.starts_with(&format!("{root}::"));
    let rules: [(&str, &[&str]); 4] = [
        ("ui::panels", &["ui::app"]),
        ("ui::tools", &["ui::app", "ui::panels", "ui::store"]),
        ("ui::store", &["ui::app", "ui::panels", "ui::tools"]),
        ("ui::command", &["ui::app", "ui::panels"]),
    ];
    let mut wrong = Vec::new();
    for (from, edges) in &g.edges {
        for (layer, forbidden) in &rules {
            if !under(from, layer) {
                continue;
            }
            for to in edges {
                if forbidden.iter().any(|f| under(to, f)) {
                    wrong.push(format!("{from} → {to}"));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the window's layers:\n{}",
        wrong.join("\n")
    );
}

/// The field names of `pub struct NAME { … }` in `text`.
fn struct_fields(text: &str, name: &str) -> Vec<String> {
    let start = text
        .find(&format!("pub struct {name} {{"))
        .unwrap_or_else(|| panic!("no struct {name}"));
    let body = &text[start..];
    let body = &body[..body.find("\n}").expect("the struct ends")];
    body.lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l
                .strip_prefix("pub(crate) ")
                .or(l.strip_prefix("pub "))
                .unwrap_or(l);
            let (field, _) = l.split_once(':')?;
            (!l.starts_with("//") && field.chars().all(|c| c.is_alphanumeric() || c == '_'))
                .then(|| field.to_string())
        })
        .collect()
}

#[test]
fn no_store_field_is_named_after_a_tool() {
    // The store keeps the design, its history, the limits and the view models; every
    // tool's job and result lives in the app's `Tools` (docs/architecture.md).
    let store = std::fs::read_to_string("src/ui/store.rs").unwrap();
    let tools = std::fs::read_to_string("src/ui/tools/set.rs").unwrap();
    let mut names: Vec<String> = struct_fields(&tools, "Tools");
    for entry in std::fs::read_dir("src/ui/tools").unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        if stem != "mod" {
            names.push(stem);
        }
    }
    assert!(names.len() > 20, "{names:?}");
    let fields = struct_fields(&store, "Store");
    assert!(fields.contains(&"design".to_string()), "{fields:?}");
    let wrong: Vec<&String> = fields.iter().filter(|f| names.contains(f)).collect();
    assert!(
        wrong.is_empty(),
        "store fields named after a tool: {wrong:?}"
    );
    // The test can tell: the struct reader sees a planted tool field.
    let planted = "pub struct Store {\n    /// x\n    pub sweep: Sweep,\n}\n";
    assert_eq!(struct_fields(planted, "Store"), ["sweep"]);
}

#[test]
#[ignore = "a tool: prints the edges inside each circle"]
fn print_circles() {
    let g = module_graph::graph(Path::new("src"));
    for (_, all) in g.strongly_connected() {
        println!("--");
        for m in &all {
            for to in &g.edges[m] {
                if all.contains(to) {
                    println!("{m} -> {to}");
                }
            }
        }
    }
}

/// `text` with every `//` comment blanked (newlines kept, so lines still count), for the
/// scans that must not read prose.
fn without_comments(text: &str) -> String {
    text.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The 1-based lines of `text` (comments ignored) where a `Result<…>` has `String` as its
/// error type — its second type argument at depth 1, however nested the first is
/// (`Result<Vec<(f64, f64)>, String>`, a closure's `-> Result<_, String>`, an
/// `Option<Result<_, String>>`) — or where a `FromStr`/`TryFrom` says `type Err = String`.
fn string_errors(text: &str) -> Vec<usize> {
    let code = without_comments(text);
    let bytes = code.as_bytes();
    let line_of = |i: usize| code[..i].matches('\n').count() + 1;
    let mut found = Vec::new();
    for (start, _) in code.match_indices("Result<") {
        if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_') {
            continue;
        }
        let mut depth = 1;
        let mut args = vec![String::new()];
        let mut i = start + "Result<".len();
        while i < bytes.len() {
            let c = bytes[i] as char;
            match c {
                '<' | '(' | '[' => depth += 1,
                // The arrow of a `Fn(…) -> T` closes nothing.
                '>' if bytes[i - 1] == b'-' => {}
                '>' | ')' | ']' => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
            if c == ',' && depth == 1 {
                args.push(String::new());
            } else if let Some(arg) = args.last_mut() {
                arg.push(c);
            }
            i += 1;
        }
        let error = args
            .get(1)
            .map(|a| a.split_whitespace().collect::<String>());
        if error.is_some_and(|e| {
            ["String", "std::string::String", "alloc::string::String"].contains(&e.as_str())
        }) {
            found.push(line_of(start));
        }
    }
    for (k, line) in code.lines().enumerate() {
        let squeezed: String = line.split_whitespace().collect::<Vec<_>>().join(" ");
        if squeezed.contains("type Err = String;") || squeezed.contains("type Error = String;") {
            found.push(k + 1);
        }
    }
    found.sort_unstable();
    found
}

#[test]
fn the_string_error_finder_finds_planted_ones_and_nothing_else() {
    // A test of the test: nested generics, a closure, an Option around, lines apart.
    let planted = "fn a() -> Result<Vec<(f64, f64)>, String> {}\n\
                   let f = |d: &D| -> Result<(Vec<f64>, Vec<f64>), String> { x };\n\
                   fn b() -> Option<Result<u8,\n    String>> {}\n\
                   impl FromStr for X {\n    type Err = String;\n}\n";
    assert_eq!(string_errors(planted), vec![1, 2, 3, 6]);
    // Decoys: a String as the value, inside the value, a one-argument alias, an arrow in
    // the value's type, a longer name, and the same text in comments.
    let decoys = "fn a() -> Result<String, MyError> {}\n\
                  fn b() -> Result<Vec<String>, MyError> {}\n\
                  fn c() -> anyhow::Result<String> {}\n\
                  fn d() -> Result<Box<dyn Fn(u8) -> String>, E> {}\n\
                  fn e() -> LoopResult<u8, String> {}\n\
                  // fn f() -> Result<(), String>\n\
                  /// type Err = String;\n";
    assert_eq!(string_errors(decoys), Vec::<usize>::new());
}

#[test]
fn no_string_errors_in_src() {
    // Errors are typed (thiserror enums) in every layer, the window's included; `main.rs`'s
    // last formatting (through the CLI's Failure) is where one becomes text.
    let mut found = Vec::new();
    for f in rust_files(Path::new("src")) {
        let name = f.to_string_lossy().replace('\\', "/");
        if name == "src/main.rs" {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for n in string_errors(&text) {
            found.push(format!("{name}:{n}: {}", lines[n - 1].trim()));
        }
    }
    assert!(
        found.is_empty(),
        "String errors (give them a thiserror type):\n{}",
        found.join("\n")
    );
}

/// `text` with every comment and every string or char literal's content blanked
/// (newlines kept), so that braces are the code's own.
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            while i < c.len() && !(c[i] == '*' && c.get(i + 1) == Some(&'/')) {
                out.push(blank(c[i]));
                i += 1;
            }
            out.push_str("  ");
            i += 2;
        } else if c[i] == 'r' && (next == Some('"') || next == Some('#')) && {
            let mut j = i + 1;
            while c.get(j) == Some(&'#') {
                j += 1;
            }
            c.get(j) == Some(&'"') && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        } {
            let mut hashes = 0;
            i += 1;
            while c[i] == '#' {
                hashes += 1;
                i += 1;
            }
            i += 1;
            out.push_str("r\"");
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '"' && (0..hashes).all(|h| c.get(i + 1 + h) == Some(&'#')) {
                    i += 1 + hashes;
                    break;
                }
                out.push(blank(c[i]));
                i += 1;
            }
            out.push('"');
        } else if c[i] == '"' {
            out.push('"');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            out.push('"');
            i += 1;
        } else if c[i] == '\''
            && (c.get(i + 2) == Some(&'\'') || (next == Some('\\') && c.get(i + 3) == Some(&'\'')))
        {
            // A char literal ('x', '\n'); a lifetime ('a) is left as it is.
            let len = if next == Some('\\') { 4 } else { 3 };
            out.push_str(&" ".repeat(len));
            i += len;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Each function of `text` longer than `limit` lines, from its `fn` line to its closing
/// brace: (name, first line, lines).
fn long_functions(text: &str, limit: usize) -> Vec<(String, usize, usize)> {
    let code = code_only(text);
    let lines: Vec<&str> = code.lines().collect();
    let mut found = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        let Some(at) = line.find("fn ") else {
            continue;
        };
        if at > 0 && line.as_bytes()[at - 1].is_ascii_alphanumeric() {
            continue;
        }
        let name: String = line[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        // The body: from the first `{` after the signature (none before a `;` outside
        // brackets: a declaration; `[f64; 4]` in a signature is a type) to the brace
        // that closes it.
        let mut depth = 0usize;
        let mut brackets = 0usize;
        let mut opened = false;
        let mut end = None;
        'scan: for (j, l) in lines.iter().enumerate().skip(k) {
            let from = if j == k { at } else { 0 };
            for ch in l[from..].chars() {
                match ch {
                    '[' if !opened => brackets += 1,
                    ']' if !opened => brackets = brackets.saturating_sub(1),
                    ';' if !opened && brackets == 0 => break 'scan,
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' if opened => {
                        depth -= 1;
                        if depth == 0 {
                            end = Some(j);
                            break 'scan;
                        }
                    }
                    _ => {}
                }
            }
        }
        if let Some(end) = end
            && end - k + 1 > limit
        {
            found.push((name, k + 1, end - k + 1));
        }
    }
    found
}

#[test]
fn no_function_over_100_lines() {
    // Functions are split where a reader would name the parts, the window's too.
    let mut found = Vec::new();
    for f in rust_files(Path::new("src")) {
        let name = f.to_string_lossy().replace('\\', "/");
        let text = std::fs::read_to_string(&f).unwrap();
        for (func, line, n) in long_functions(&text, 100) {
            found.push(format!("{name}:{line}: fn {func}: {n} lines"));
        }
    }
    assert!(
        found.is_empty(),
        "functions over 100 lines:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_function_measure_sees_a_planted_long_function_and_no_decoy() {
    let body = "    let x = 1;\n".repeat(100);
    let planted = format!(
        "/// fn in_a_comment() {{\nfn long() {{\n    let s = \"}} {{ fn fake() {{\";\n    let c = '}}';\n    let r = r#\"}}\"#;\n{body}}}\nfn short<'a>(x: &'a str) -> &'a str {{\n    x\n}}\nfn declared();\nfn typed(p: [f64; 2], q: &mut [[f64; 2]]) {{\n{body}}}\n"
    );
    assert_eq!(
        long_functions(&planted, 100),
        [
            ("long".to_string(), 2, 105),
            ("typed".to_string(), 111, 102)
        ]
    );
    assert!(long_functions(&planted, 200).is_empty());
}
