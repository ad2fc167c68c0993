//! Entity paths of a recording: a name made path-safe, a parameter key's path and the
//! root of a design's export.

use crate::design::Design;

/// An entity-path-safe form of a name: lower case, `[a-z0-9._-]`, others as `_`.
#[must_use]
pub fn slug(name: &str) -> String {
    let s: String = name
        .trim()
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "design".to_string()
    } else {
        s
    }
}

/// Entity path of a parameter key: `edges.overlap_um[1]` → `edges/overlap_um/b`.
#[must_use]
pub fn parameter_path(key: &str) -> String {
    let mut out = key.replace('.', "/");
    for (i, letter) in ['a', 'b', 'c', 'd'].iter().enumerate() {
        out = out.replace(&format!("[{i}]"), &format!("/{letter}"));
    }
    out
}

/// Entity root of a design's export.
#[must_use]
pub fn design_root(design: &Design) -> String {
    format!("design/{}", slug(&design.name))
}
