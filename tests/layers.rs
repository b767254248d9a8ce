//! The import rules of ARCHITECTURE.md, checked on the source: each top-level module imports
//! only the modules its layer allows, and no two files of one module import each other,
//! directly or around a loop. Test code (`#[cfg(test)]` onwards, `tests.rs`) is left out:
//! a unit test may elaborate a source to get a model.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Who may import whom: every top-level module of `src/` with the modules it may name.
const ALLOWED: &[(&str, &[&str])] = &[
    ("ad", &[]),
    ("units", &[]),
    ("source", &[]),
    ("suggest", &[]),
    ("codes", &[]),
    ("stdlib", &[]),
    ("generate", &[]),
    ("linalg", &[]),
    ("ode", &["linalg"]),
    ("diag", &["codes", "source"]),
    ("model", &["ad"]),
    ("syntax", &["diag", "source", "suggest"]),
    (
        "elab",
        &[
            "ad", "diag", "model", "source", "stdlib", "suggest", "syntax", "units",
        ],
    ),
    ("assemble", &["ad", "linalg", "model"]),
    ("modal", &["ad", "assemble", "codes", "linalg", "model"]),
    ("simulate", &["ad", "assemble", "linalg", "model", "ode"]),
    (
        "linearize",
        &["ad", "assemble", "modal", "model", "ode", "simulate"],
    ),
    ("objective", &["model", "simulate"]),
    (
        "study_check",
        &["diag", "elab", "model", "objective", "simulate"],
    ),
    (
        "optimize",
        &[
            "ad",
            "assemble",
            "diag",
            "elab",
            "linalg",
            "modal",
            "model",
            "objective",
            "simulate",
        ],
    ),
    (
        "report",
        &[
            "assemble",
            "diag",
            "linearize",
            "modal",
            "model",
            "objective",
            "optimize",
            "simulate",
            "source",
            "study_check",
            "units",
        ],
    ),
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src readable")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The file's text without its tests and comments.
fn production_code(path: &Path) -> String {
    if path.file_name().is_some_and(|n| n == "tests.rs") {
        return String::new();
    }
    let text = std::fs::read_to_string(path).expect("source readable");
    let text = match text.find("#[cfg(test)]") {
        Some(at) => &text[..at],
        None => &text[..],
    };
    text.lines()
        .map(|l| match l.find("//") {
            Some(at) => &l[..at],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The first path segment of every item after each occurrence of `prefix` (which ends in
/// `::`), through one level of braces: `super::{a::X, b}` names `a` and `b`.
fn named_after(code: &str, prefix: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                names.push(first_ident(item.trim()));
            }
        } else {
            names.push(first_ident(rest));
        }
    }
    names.retain(|n| !n.is_empty());
    names
}

fn first_ident(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

/// The top-level module a file belongs to (`src/simulate/coupled.rs` -> `simulate`).
fn top_module(path: &Path) -> String {
    let rel = path.strip_prefix(src()).expect("under src");
    let first = rel.components().next().expect("a component");
    let name = first.as_os_str().to_string_lossy();
    name.trim_end_matches(".rs").to_string()
}

#[test]
fn top_level_modules_import_only_their_layer() {
    let allowed: BTreeMap<&str, &[&str]> = ALLOWED.iter().copied().collect();
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let (mut checked, mut broken) = (0, Vec::new());
    for path in &files {
        let module = top_module(path);
        if matches!(module.as_str(), "main" | "lib" | "cli") {
            continue;
        }
        let may = allowed
            .get(module.as_str())
            .unwrap_or_else(|| panic!("module `{module}` is not in ALLOWED: add its layer"));
        for used in named_after(&production_code(path), "crate::") {
            checked += 1;
            if used != module && !may.contains(&used.as_str()) {
                broken.push(format!("{} imports crate::{used}", path.display()));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} imports found: is the scan broken?"
    );
    assert!(
        broken.is_empty(),
        "imports against the layers:\n{}",
        broken.join("\n")
    );
}

/// The files (and subfolders) of one folder that a file of it names through `super::` or its
/// module's full path.
fn sibling_graph(dir: &Path, module_path: &str) -> BTreeMap<String, BTreeSet<String>> {
    let mut members = BTreeSet::new();
    for e in std::fs::read_dir(dir).expect("readable") {
        let p = e.expect("entry").path();
        let stem = p.file_stem().expect("a name").to_string_lossy().to_string();
        if stem != "mod"
            && stem != "tests"
            && (p.is_dir() || p.extension().is_some_and(|x| x == "rs"))
        {
            members.insert(stem);
        }
    }
    let mut graph = BTreeMap::new();
    for member in &members {
        let mut files = Vec::new();
        let file = dir.join(format!("{member}.rs"));
        if file.exists() {
            files.push(file);
        }
        let sub = dir.join(member);
        if sub.is_dir() {
            rust_files(&sub, &mut files);
        }
        let mut names = BTreeSet::new();
        for f in &files {
            let code = production_code(f);
            // `super::` from a file directly in the folder names a sibling; from a file
            // of a subfolder it names the member itself.
            let direct = f.parent() == Some(dir);
            if direct {
                names.extend(named_after(&code, "super::"));
            }
            names.extend(named_after(&code, &format!("{module_path}::")));
        }
        names.retain(|n| n != member && members.contains(n));
        graph.insert(member.clone(), names);
    }
    graph
}

/// A cycle through `start`, if any, as the list of members along it.
fn cycle_from(graph: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((node, path)) = stack.pop() {
        for next in graph.get(&node).into_iter().flatten() {
            if next == start {
                let mut cycle = path.clone();
                cycle.push(start.to_string());
                return Some(cycle);
            }
            if seen.insert(next.clone()) {
                let mut longer = path.clone();
                longer.push(next.clone());
                stack.push((next.clone(), longer));
            }
        }
    }
    None
}

#[test]
fn no_file_imports_one_that_imports_it() {
    let mut dirs = vec![src()];
    let mut i = 0;
    while i < dirs.len() {
        let mut subdirs: Vec<_> = std::fs::read_dir(&dirs[i])
            .expect("readable")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.is_dir())
            .collect();
        subdirs.sort();
        dirs.extend(subdirs);
        i += 1;
    }
    let (mut edges, mut cycles) = (0, Vec::new());
    for dir in &dirs {
        let rel = dir.strip_prefix(src()).expect("under src");
        let module_path = std::iter::once("crate".to_string())
            .chain(
                rel.components()
                    .map(|c| c.as_os_str().to_string_lossy().to_string()),
            )
            .collect::<Vec<_>>()
            .join("::");
        let graph = sibling_graph(dir, &module_path);
        edges += graph.values().map(BTreeSet::len).sum::<usize>();
        for member in graph.keys() {
            if let Some(c) = cycle_from(&graph, member) {
                if c.iter().min() == Some(member) {
                    cycles.push(format!("{}: {}", rel.display(), c.join(" -> ")));
                }
            }
        }
    }
    assert!(
        edges > 50,
        "only {edges} imports between files found: is the scan broken?"
    );
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}
