//! The documentation's examples stay true: every ```drive block of docs/language.md and
//! README.md that declares a drive checks without errors.

use drivec::elab::{self, Options};
use drivec::source::SourceDb;

fn blocks(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur: Option<String> = None;
    for line in md.lines() {
        match (&mut cur, line.trim_start()) {
            (None, l) if l.starts_with("```drive") => cur = Some(String::new()),
            (Some(b), l) if l.starts_with("```") => {
                out.push(std::mem::take(b));
                cur = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    out
}

fn check_doc(path: &str) -> usize {
    let md = std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut n = 0;
    for (i, b) in blocks(&md).iter().enumerate() {
        if !b.lines().any(|l| l.trim_start().starts_with("drive ")) {
            continue;
        }
        let mut db = SourceDb::new();
        let id = db.add(format!("{path} block {}", i + 1), b.clone());
        let c = elab::check(&mut db, id, &Options::default());
        assert!(
            !c.has_errors(),
            "{path}, drive block {}:\n{b}\n{}",
            i + 1,
            drivec::diag::render_plain(&db, &c.diagnostics)
        );
        n += 1;
    }
    n
}

#[test]
fn language_reference_examples_check() {
    assert!(check_doc("docs/language.md") >= 1);
}

#[test]
fn readme_examples_check() {
    assert!(check_doc("README.md") >= 1);
}
