//! `cargo xtask layering`: no module imports one that imports it back.
//!
//! For every crate's `src/`, each file is a module (`a.rs` and `a/mod.rs` are `a`,
//! `a/b.rs` is `a::b`, `lib.rs` and `main.rs` the crate root). Every `crate::` and `super::`
//! path in code (comments are left out, doc links included) is resolved to the deepest module
//! it names; a path to an item the crate root re-exports (`crate::Robot`) counts as a use of
//! the module it is re-exported from. Then, for every two sibling modules (children of the
//! same parent, the crate's top-level modules included), it is a circle if anything in the
//! one uses anything in the other and the other way round. A parent and its own children may
//! use each other (a child adds to its parent's type; the parent re-exports the child).
//!
//! Files under `src/bin/` are crate roots of their own and are checked apart.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Where one module uses another: the file and the line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Use {
    /// The file, relative to the crate's `src/`.
    pub file: PathBuf,
    /// Its line, from 1.
    pub line: usize,
}

/// Two sibling modules that use each other.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Circle {
    /// The one module (`::`-joined path from the crate root).
    pub a: String,
    /// The other.
    pub b: String,
    /// A place where `a` (or a module inside it) uses `b`.
    pub a_uses_b: Use,
    /// A place where `b` (or a module inside it) uses `a`.
    pub b_uses_a: Use,
}

impl std::fmt::Display for Circle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` and `{}` import each other ({}:{} uses `{}`, {}:{} uses `{}`)",
            self.a,
            self.b,
            self.a_uses_b.file.display(),
            self.a_uses_b.line,
            self.b,
            self.b_uses_a.file.display(),
            self.b_uses_a.line,
            self.a
        )
    }
}

type ModPath = Vec<String>;

/// One crate's modules and who uses whom.
struct Crate {
    modules: BTreeSet<ModPath>,
    /// (from, to) -> first place.
    edges: BTreeMap<(ModPath, ModPath), Use>,
}

/// The circles among the modules of the crate whose sources are in `src` (each crate root
/// under `src/bin/` on its own).
///
/// # Errors
///
/// If a file cannot be read.
pub fn check(src: &Path) -> Result<Vec<Circle>, String> {
    let mut files = Vec::new();
    collect(src, src, &mut files)?;
    let (bins, main): (Vec<PathBuf>, Vec<PathBuf>) =
        files.into_iter().partition(|f| f.starts_with("bin"));
    let mut circles = circles_of(src, &main)?;
    for b in bins {
        circles.extend(circles_of(src, &[b])?);
    }
    Ok(circles)
}

fn collect(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            collect(root, &p, out)?;
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p.strip_prefix(root).unwrap_or(&p).to_path_buf());
        }
    }
    Ok(())
}

/// The module a file is, relative to `src/`.
fn module_of(file: &Path) -> ModPath {
    let mut parts: Vec<String> = file
        .iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect();
    if parts.first().is_some_and(|p| p == "bin") && parts.len() == 2 {
        return Vec::new();
    }
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs").to_string();
    if !(stem == "mod" || (parts.is_empty() && (stem == "lib" || stem == "main"))) {
        parts.push(stem);
    }
    parts
}

fn circles_of(src: &Path, files: &[PathBuf]) -> Result<Vec<Circle>, String> {
    let mut texts = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(src.join(f))
            .map_err(|e| format!("{}: {e}", src.join(f).display()))?;
        texts.push((f.clone(), module_of(f), strip_comments(&text)));
    }
    let mut modules: BTreeSet<ModPath> = texts.iter().map(|(_, m, _)| m.clone()).collect();
    // Every ancestor of a module is a module.
    for m in modules.clone() {
        for i in 0..m.len() {
            modules.insert(m[..i].to_vec());
        }
    }
    let root_exports = texts
        .iter()
        .find(|(_, m, _)| m.is_empty())
        .map(|(_, _, t)| re_exports(t, &modules))
        .unwrap_or_default();
    let mut krate = Crate {
        modules,
        edges: BTreeMap::new(),
    };
    for (file, module, text) in &texts {
        for (line_no, line) in text.lines().enumerate() {
            for path in paths_in(line) {
                if let Some(to) = resolve(&krate.modules, &root_exports, module, &path) {
                    krate
                        .edges
                        .entry((module.clone(), to))
                        .or_insert_with(|| Use {
                            file: file.clone(),
                            line: line_no + 1,
                        });
                }
            }
        }
    }
    Ok(find_circles(&krate))
}

/// Each line with its `//` comment cut off (doc comments included), so that the lines keep
/// their numbers.
fn strip_comments(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every `crate::` or `super::` path in a line, braces expanded: the segments from the
/// keyword on (`["super", "super", "a", "B"]`).
fn paths_in(line: &str) -> Vec<Vec<String>> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let word_start = i == 0 || !is_ident(b[i - 1]);
        if word_start && (line[i..].starts_with("crate::") || line[i..].starts_with("super::")) {
            let (paths, end) = parse_path(b, i);
            out.extend(paths);
            i = end.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// A path from `i`: `seg::seg::{a, b::c}`; returns the expanded paths and where it ended.
fn parse_path(b: &[u8], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut prefix = Vec::new();
    loop {
        i = skip_ws(b, i);
        if i < b.len() && b[i] == b'{' {
            let (items, end) = parse_group(b, i + 1);
            let paths = items
                .into_iter()
                .map(|item| prefix.iter().cloned().chain(item).collect())
                .collect();
            return (paths, end);
        }
        let start = i;
        while i < b.len() && is_ident(b[i]) {
            i += 1;
        }
        if i == start {
            // `*` or nothing: the path so far.
            return (vec![prefix], i);
        }
        prefix.push(String::from_utf8_lossy(&b[start..i]).into_owned());
        if b[i..].starts_with(b"::") {
            i += 2;
        } else {
            return (vec![prefix], i);
        }
    }
}

/// The items of a `{...}` group from just inside it; returns them and the index after `}`.
fn parse_group(b: &[u8], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut items = Vec::new();
    loop {
        i = skip_ws(b, i);
        if i >= b.len() {
            return (items, i);
        }
        match b[i] {
            b'}' => return (items, i + 1),
            b',' => i += 1,
            _ => {
                let (paths, end) = parse_path(b, i);
                items.extend(paths);
                i = end;
                // ` as Alias`: skipped.
                let j = skip_ws(b, i);
                if b[j..].starts_with(b"as ") {
                    i = skip_ws(b, j + 3);
                    while i < b.len() && is_ident(b[i]) {
                        i += 1;
                    }
                }
                if i < b.len() && b[i] != b',' && b[i] != b'}' {
                    i += 1;
                }
            }
        }
    }
}

/// The root's `pub use` items: name -> the module it comes from.
fn re_exports(root: &str, modules: &BTreeSet<ModPath>) -> BTreeMap<String, ModPath> {
    let mut out = BTreeMap::new();
    // Statements may span lines: join them on `;`.
    for stmt in root.split(';') {
        let s = stmt.trim();
        let Some(rest) = s.strip_prefix("pub use ") else {
            continue;
        };
        let rest = rest.trim_start_matches("crate::");
        let (paths, _) = parse_path(rest.as_bytes(), 0);
        for p in paths {
            let Some(name) = p.last() else { continue };
            let mut m: ModPath = Vec::new();
            for seg in &p {
                let mut next = m.clone();
                next.push(seg.clone());
                if modules.contains(&next) {
                    m = next;
                } else {
                    break;
                }
            }
            if !m.is_empty() {
                out.insert(name.clone(), m);
            }
        }
    }
    out
}

/// The deepest module a path names, seen from `here`.
fn resolve(
    modules: &BTreeSet<ModPath>,
    root_exports: &BTreeMap<String, ModPath>,
    here: &ModPath,
    path: &[String],
) -> Option<ModPath> {
    let mut segs = path.iter().peekable();
    let mut at: ModPath = match segs.next()?.as_str() {
        "crate" => Vec::new(),
        "super" => {
            let mut m = here.clone();
            m.pop()?;
            while segs.peek().is_some_and(|s| *s == "super") {
                segs.next();
                m.pop()?;
            }
            m
        }
        _ => return None,
    };
    let base = at.clone();
    for seg in segs {
        if seg == "self" {
            break;
        }
        let mut next = at.clone();
        next.push(seg.clone());
        if modules.contains(&next) {
            at = next;
        } else {
            if at.is_empty() {
                return root_exports.get(seg).cloned();
            }
            break;
        }
    }
    (at != base || !at.is_empty()).then_some(at)
}

fn is_within(m: &ModPath, top: &ModPath) -> bool {
    m.len() >= top.len() && m[..top.len()] == top[..]
}

fn find_circles(k: &Crate) -> Vec<Circle> {
    let mut out = Vec::new();
    for parent in &k.modules {
        let children: Vec<&ModPath> = k
            .modules
            .iter()
            .filter(|m| m.len() == parent.len() + 1 && is_within(m, parent))
            .collect();
        for (i, a) in children.iter().enumerate() {
            for b in &children[i + 1..] {
                let first = |x: &ModPath, y: &ModPath| {
                    k.edges
                        .iter()
                        .find(|((from, to), _)| is_within(from, x) && is_within(to, y))
                        .map(|(_, u)| u.clone())
                };
                if let (Some(ab), Some(ba)) = (first(a, b), first(b, a)) {
                    out.push(Circle {
                        a: a.join("::"),
                        b: b.join("::"),
                        a_uses_b: ab,
                        b_uses_a: ba,
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crate made of these files in a fresh temporary folder.
    fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("xtask-layering-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for (path, text) in files {
            let p = dir.join(path);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        }
        dir
    }

    #[test]
    fn two_top_level_modules_that_use_each_other_are_a_circle() {
        let dir = tree(
            "top",
            &[
                ("lib.rs", "pub mod a;\npub mod b;\n"),
                ("a.rs", "use crate::b::B;\npub struct A;\n"),
                ("b.rs", "pub struct B;\n\nfn f(_: crate::a::A) {}\n"),
            ],
        );
        let c = check(&dir).unwrap();
        assert_eq!(c.len(), 1, "{c:?}");
        assert_eq!((c[0].a.as_str(), c[0].b.as_str()), ("a", "b"));
        assert_eq!(c[0].a_uses_b.line, 1);
        assert_eq!(c[0].b_uses_a.line, 3);
    }

    #[test]
    fn siblings_through_super_braces_and_re_exports_are_found() {
        let dir = tree(
            "nested",
            &[
                ("lib.rs", "pub mod g;\npub use g::q::Q;\n"),
                ("g/mod.rs", "pub mod p;\npub mod q;\n"),
                ("g/p.rs", "use super::{q::Q as R, super::Other};\n"),
                ("g/q.rs", "pub struct Q;\nfn f(_: &crate::g::p::P) {}\n"),
                ("x.rs", "use crate::Q;\n"),
            ],
        );
        let c = check(&dir).unwrap();
        assert_eq!(c.len(), 1, "{c:?}");
        assert_eq!((c[0].a.as_str(), c[0].b.as_str()), ("g::p", "g::q"));
    }

    #[test]
    fn one_way_uses_parents_and_comments_are_no_circle() {
        let dir = tree(
            "clean",
            &[
                ("lib.rs", "pub mod a;\npub mod b;\npub use a::A;\n"),
                // A child adds to its parent's type; the parent re-exports the child.
                ("a/mod.rs", "mod c;\npub use c::C;\npub struct A;\n"),
                ("a/c.rs", "use super::A;\npub struct C;\n"),
                ("b.rs", "use crate::A;\n/// See [`crate::b`]\n"),
                // Only a comment names `b`.
                ("a/d.rs", "// crate::b::B\n"),
            ],
        );
        assert_eq!(check(&dir).unwrap(), Vec::new());
    }

    #[test]
    fn a_re_exported_item_counts_as_its_module() {
        let dir = tree(
            "reexport",
            &[
                ("lib.rs", "pub mod a;\npub mod b;\npub use b::{B, Other};\n"),
                ("a.rs", "use crate::B;\npub struct A;\n"),
                ("b.rs", "use crate::a::A;\npub struct B;\n"),
            ],
        );
        assert_eq!(check(&dir).unwrap().len(), 1);
    }
}
