//! The code table stays whole: every code the source emits is explained, each once, and the
//! check codes and the run codes keep their prefixes.

use std::collections::BTreeSet;
use std::path::Path;

/// Every `"E0123"` / `"W0123"` string literal in the files under `dir`.
fn literals(dir: &Path, found: &mut BTreeSet<String>) {
    for entry in std::fs::read_dir(dir).expect("src is readable").flatten() {
        let path = entry.path();
        if path.is_dir() {
            literals(&path, found);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let text = std::fs::read_to_string(&path).expect("source is UTF-8");
            let b = text.as_bytes();
            for i in 0..b.len().saturating_sub(6) {
                let is_code = b[i] == b'"'
                    && (b[i + 1] == b'E' || b[i + 1] == b'W')
                    && b[i + 2..i + 6].iter().all(u8::is_ascii_digit)
                    && b[i + 6] == b'"';
                if is_code {
                    found.insert(text[i + 1..i + 6].to_string());
                }
            }
        }
    }
}

#[test]
fn every_emitted_code_is_explained() {
    let mut found = BTreeSet::new();
    literals(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut found,
    );
    assert!(found.len() >= 50, "only {} codes found in src", found.len());
    let missing: Vec<&String> = found
        .iter()
        .filter(|c| drivec::codes::lookup(c).is_none())
        .collect();
    assert!(
        missing.is_empty(),
        "codes without an explanation: {missing:?}"
    );
}

#[test]
fn codes_are_unique_and_explained() {
    let mut seen = BTreeSet::new();
    let mut count = 0;
    for c in drivec::codes::all() {
        assert!(seen.insert(c.code), "{} is listed twice", c.code);
        assert!(
            c.code.len() == 5 && (c.code.starts_with('E') || c.code.starts_with('W')),
            "{} is not a code",
            c.code
        );
        assert!(
            !c.title.is_empty() && c.explanation.len() > 60,
            "{}",
            c.code
        );
        count += 1;
    }
    assert!(count >= 50);
    for c in drivec::codes::RUN_CODES {
        assert!(
            ["E045", "E046", "E05", "E06", "W043", "W06"]
                .iter()
                .any(|p| c.code.starts_with(p)),
            "{} is a run code outside E045x, E046x, E05xx, E06xx, W043x, W06xx",
            c.code
        );
    }
}
