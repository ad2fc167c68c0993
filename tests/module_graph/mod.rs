//! The import graph of a crate's modules, read from its sources: one node per file
//! (`src/ui/app/store.rs` is `ui::app::store`, a `mod.rs` is its folder's module), one
//! edge per path a file names (`crate::…`, `super::…`, `self::…`, a child module's
//! name), resolved to the longest prefix that is a module of the crate. A path to an item
//! a module defines or re-exports is an edge to that module: `super::Tab` from
//! `ui::app::store` is an edge to `ui::app`. Comments and string literals are not code.
//!
//! Used by `tests/architecture.rs` (and tested there on a fixture with a planted cycle).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Modules and the modules each one names.
pub struct Graph {
    /// Module → the modules it imports (itself excluded).
    pub edges: BTreeMap<String, BTreeSet<String>>,
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `src/ui/app/store.rs` → `ui::app::store`; `src/ui/mod.rs` → `ui`; `src/lib.rs` → ``.
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop()?;
    let stem = last.strip_suffix(".rs")?;
    if parts.is_empty() && stem == "main" {
        return None; // the binary: not a module of the library
    }
    if !(stem == "mod" || (parts.is_empty() && stem == "lib")) {
        parts.push(stem.to_string());
    }
    Some(parts.join("::"))
}

/// The text with comments, string literals and char literals blanked (lifetimes kept).
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < c.len() {
        let at = |k: usize| c.get(k).copied().unwrap_or('\0');
        if c[i] == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c[i] == 'r'
            && (at(i + 1) == '"' || (at(i + 1) == '#' && matches!(at(i + 2), '"' | '#')))
            && !(i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            let mut k = i + 1;
            let mut hashes = 0;
            while at(k) == '#' {
                hashes += 1;
                k += 1;
            }
            k += 1; // the opening quote
            let close: String = std::iter::once('"')
                .chain(std::iter::repeat_n('#', hashes))
                .collect();
            let close: Vec<char> = close.chars().collect();
            while k < c.len() && c[k..].iter().take(close.len()).ne(close.iter()) {
                k += 1;
            }
            i = k + close.len();
            out.push_str("\"\"");
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c[i] == '\'' && (at(i + 1) == '\\' || at(i + 2) == '\'') {
            i += 1;
            while i < c.len() && c[i] != '\'' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("' '");
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    Punct(String),
}

fn tokens(code: &str) -> Vec<Token> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].is_alphabetic() || c[i] == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Token::Ident(c[start..i].iter().collect()));
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            out.push(Token::Punct("::".into()));
            i += 2;
        } else if c[i].is_whitespace() {
            i += 1;
        } else {
            out.push(Token::Punct(c[i].to_string()));
            i += 1;
        }
    }
    out
}

fn is_punct(t: Option<&Token>, p: &str) -> bool {
    matches!(t, Some(Token::Punct(q)) if q == p)
}

fn ident(t: Option<&Token>) -> Option<&str> {
    match t {
        Some(Token::Ident(s)) => Some(s),
        _ => None,
    }
}

/// Expands the use tree starting at `toks[*i]` (after `use`) under `prefix`.
fn use_tree(toks: &[Token], i: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut path = prefix.to_vec();
    loop {
        match toks.get(*i) {
            Some(Token::Ident(s)) => {
                path.push(s.clone());
                *i += 1;
                if ident(toks.get(*i)) == Some("as") {
                    *i += 2;
                }
                if is_punct(toks.get(*i), "::") {
                    *i += 1;
                    continue;
                }
                out.push(path);
                return;
            }
            Some(Token::Punct(p)) if p == "*" => {
                *i += 1;
                out.push(path);
                return;
            }
            Some(Token::Punct(p)) if p == "{" => {
                *i += 1;
                loop {
                    if is_punct(toks.get(*i), "}") {
                        *i += 1;
                        return;
                    }
                    if toks.get(*i).is_none() {
                        return;
                    }
                    use_tree(toks, i, &path, out);
                    if is_punct(toks.get(*i), ",") {
                        *i += 1;
                    }
                }
            }
            _ => {
                out.push(path);
                return;
            }
        }
    }
}

/// A path a file names: the inline module it sits in (`tests`, say), its segments, and,
/// for a `pub use`, the name it is re-exported under.
struct Named {
    scope: Vec<String>,
    path: Vec<String>,
    reexport: Option<String>,
}

/// Every path the file names.
fn paths(code: &str, children: &BTreeSet<String>) -> Vec<Named> {
    let toks = tokens(code);
    let mut out = Vec::new();
    // Inline modules: (name, brace depth at which it closes).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    let starts = |s: &str| s == "crate" || s == "super" || s == "self" || children.contains(s);
    while i < toks.len() {
        match &toks[i] {
            Token::Punct(p) if p == "{" => {
                depth += 1;
                i += 1;
            }
            Token::Punct(p) if p == "}" => {
                depth = depth.saturating_sub(1);
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
                i += 1;
            }
            Token::Ident(s)
                if s == "mod"
                    && ident(toks.get(i + 1)).is_some()
                    && is_punct(toks.get(i + 2), "{") =>
            {
                inline.push((ident(toks.get(i + 1)).unwrap().to_string(), depth));
                i += 2;
            }
            Token::Ident(s) if s == "use" => {
                // `pub use`, `pub(crate) use`, `pub(super) use`: a re-export.
                let public = ident(i.checked_sub(1).and_then(|k| toks.get(k))) == Some("pub")
                    || (is_punct(i.checked_sub(1).and_then(|k| toks.get(k)), ")")
                        && ident(i.checked_sub(4).and_then(|k| toks.get(k))) == Some("pub"));
                let alias_at = |k: usize| {
                    (ident(toks.get(k)) == Some("as"))
                        .then(|| ident(toks.get(k + 1)).map(String::from))
                        .flatten()
                };
                i += 1;
                let mut found = Vec::new();
                let from = i;
                use_tree(&toks, &mut i, &[], &mut found);
                // Aliases (`use a::B as C`): the name after `as` for that leaf.
                let mut aliases = Vec::new();
                for k in from..i {
                    if let Some(a) = alias_at(k) {
                        aliases.push((ident(toks.get(k - 1)).unwrap_or("").to_string(), a));
                    }
                }
                let scope: Vec<String> = inline.iter().map(|(n, _)| n.clone()).collect();
                for p in found {
                    if p.first().is_some_and(|f| starts(f)) {
                        let last = p.last().cloned().unwrap_or_default();
                        let name = aliases
                            .iter()
                            .find(|(from, _)| *from == last)
                            .map_or(last, |(_, a)| a.clone());
                        out.push(Named {
                            scope: scope.clone(),
                            path: p,
                            reexport: (public && name != "self").then_some(name),
                        });
                    }
                }
            }
            Token::Ident(s)
                if starts(s)
                    && is_punct(toks.get(i + 1), "::")
                    && !is_punct(i.checked_sub(1).and_then(|k| toks.get(k)), "::")
                    && !(ident(i.checked_sub(1).and_then(|k| toks.get(k))) == Some("in")
                        && is_punct(i.checked_sub(2).and_then(|k| toks.get(k)), "(")) =>
            {
                let mut p = vec![s.clone()];
                let mut k = i + 1;
                while is_punct(toks.get(k), "::") {
                    match ident(toks.get(k + 1)) {
                        Some(n) => p.push(n.to_string()),
                        None => break,
                    }
                    k += 2;
                }
                let scope: Vec<String> = inline.iter().map(|(n, _)| n.clone()).collect();
                out.push(Named {
                    scope,
                    path: p,
                    reexport: None,
                });
                i = k;
            }
            _ => i += 1,
        }
    }
    out
}

/// The path's segments from the crate root: `crate`/`super`/`self` resolved from
/// `here` (the file's module and its inline modules), a child's name from `here`.
fn absolute(here: &[String], path: &[String]) -> Option<Vec<String>> {
    let mut abs: Vec<String> = here.to_vec();
    let mut rest = path;
    if path.first().map(String::as_str) == Some("crate") {
        abs.clear();
        rest = &path[1..];
    } else {
        while let Some(s) = rest.first() {
            match s.as_str() {
                "super" => {
                    abs.pop()?;
                }
                "self" => {}
                _ => break,
            }
            rest = &rest[1..];
        }
    }
    abs.extend(rest.iter().cloned());
    Some(abs)
}

/// Module → (name → the absolute path it re-exports).
type Reexports = BTreeMap<String, BTreeMap<String, Vec<String>>>;

/// The module an absolute path names: the longest prefix that is a module, followed
/// through that module's re-exports (`crate::model::Jack` is `model::jack`'s when
/// `model` says `pub use jack::Jack`).
fn module_named(abs: &[String], modules: &BTreeSet<String>, reexports: &Reexports) -> String {
    let mut abs = abs.to_vec();
    for _ in 0..16 {
        let (n, m) = (0..=abs.len())
            .map(|n| (n, abs[..n].join("::")))
            .rfind(|(_, m)| modules.contains(m))
            .unwrap_or((0, String::new()));
        match abs
            .get(n)
            .and_then(|name| reexports.get(&m).and_then(|r| r.get(name)))
        {
            Some(target) if target.as_slice() != &abs[..=n] => {
                let mut next = target.clone();
                next.extend(abs[n + 1..].iter().cloned());
                abs = next;
            }
            _ => return m,
        }
    }
    abs.join("::")
}

/// The graph of the crate whose sources are in `src`.
pub fn graph(src: &Path) -> Graph {
    let mut all = Vec::new();
    files(src, &mut all);
    all.sort();
    let named: Vec<(PathBuf, String)> = all
        .iter()
        .filter_map(|f| module_of(src, f).map(|m| (f.clone(), m)))
        .collect();
    let modules: BTreeSet<String> = named.iter().map(|(_, m)| m.clone()).collect();
    let mut named_paths: Vec<(String, Vec<Vec<String>>)> = Vec::new();
    let mut reexports: Reexports = BTreeMap::new();
    for (file, module) in &named {
        let here: Vec<String> = if module.is_empty() {
            Vec::new()
        } else {
            module.split("::").map(String::from).collect()
        };
        let children: BTreeSet<String> = modules
            .iter()
            .filter_map(|m| {
                let rest = if module.is_empty() {
                    Some(m.as_str())
                } else {
                    m.strip_prefix(module.as_str())
                        .and_then(|r| r.strip_prefix("::"))
                };
                rest.filter(|r| !r.is_empty() && !r.contains("::"))
                    .map(String::from)
            })
            .collect();
        let code = code_only(&std::fs::read_to_string(file).unwrap());
        let mut abs_paths = Vec::new();
        for n in paths(&code, &children) {
            let mut at = here.clone();
            at.extend(n.scope.iter().cloned());
            let Some(abs) = absolute(&at, &n.path) else {
                continue;
            };
            if let (Some(name), true) = (n.reexport, n.scope.is_empty()) {
                reexports
                    .entry(module.clone())
                    .or_default()
                    .insert(name, abs.clone());
            }
            abs_paths.push(abs);
        }
        named_paths.push((module.clone(), abs_paths));
    }
    let mut edges = BTreeMap::new();
    for (module, abs_paths) in named_paths {
        let to: BTreeSet<String> = abs_paths
            .iter()
            .map(|p| module_named(p, &modules, &reexports))
            .filter(|m| *m != module)
            .collect();
        edges.insert(module, to);
    }
    Graph { edges }
}

impl Graph {
    /// Every strongly connected set of two modules or more (Tarjan), each as one cycle
    /// through it (the shortest from its first module) for the message.
    pub fn cycles(&self) -> Vec<Vec<String>> {
        self.strongly_connected()
            .into_iter()
            .map(|(cycle, _)| cycle)
            .collect()
    }

    /// Each strongly connected set of two modules or more: one cycle through it, and all
    /// its modules.
    pub fn strongly_connected(&self) -> Vec<(Vec<String>, Vec<String>)> {
        let names: Vec<&String> = self.edges.keys().collect();
        let index_of: BTreeMap<&String, usize> =
            names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
        let adj: Vec<Vec<usize>> = names
            .iter()
            .map(|n| {
                self.edges[*n]
                    .iter()
                    .filter_map(|m| index_of.get(m).copied())
                    .collect()
            })
            .collect();
        let sccs = tarjan(&adj);
        sccs.into_iter()
            .filter(|s| s.len() > 1)
            .map(|s| {
                let set: BTreeSet<usize> = s.iter().copied().collect();
                let start = *set.iter().next().unwrap();
                let cycle = shortest_cycle(&adj, start, &set)
                    .into_iter()
                    .map(|i| names[i].clone())
                    .collect();
                (cycle, set.iter().map(|&i| names[i].clone()).collect())
            })
            .collect()
    }
}

fn tarjan(adj: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        adj: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State<'_>, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in &s.adj[v] {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut scc = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                scc.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(scc);
        }
    }
    let n = adj.len();
    let mut s = State {
        adj,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The shortest path from `start` back to itself inside `set` (breadth first).
fn shortest_cycle(adj: &[Vec<usize>], start: usize, set: &BTreeSet<usize>) -> Vec<usize> {
    let mut prev: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in &adj[v] {
            if !set.contains(&w) {
                continue;
            }
            if w == start {
                let mut path = vec![start];
                let mut at = v;
                while at != start {
                    path.push(at);
                    at = prev[&at];
                }
                path.push(start);
                let n = path.len();
                path[1..n - 1].reverse();
                return path;
            }
            if let std::collections::btree_map::Entry::Vacant(e) = prev.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}
