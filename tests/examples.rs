//! Every shipped example passes `check` without errors, and the generated chain examples
//! are exactly what the generator writes.

use drivec::elab::{self, Options};
use drivec::source::SourceDb;
use std::path::Path;

fn check(path: &Path) -> elab::Checked {
    let text = std::fs::read_to_string(path).expect("readable example");
    let mut db = SourceDb::new();
    let id = db.add(path.display().to_string(), text);
    let checked = elab::check(&mut db, id, &Options::default());
    if checked.has_errors() {
        panic!(
            "{} has errors:\n{}",
            path.display(),
            drivec::diag::render_plain(&db, &checked.diagnostics)
        );
    }
    checked
}

#[test]
fn every_example_checks_clean() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "drive") {
            let c = check(&p);
            assert!(c.model.is_some());
            n += 1;
        }
    }
    assert!(n >= 6, "expected the shipped examples, found {n}");
}

#[test]
fn chain_examples_match_the_generator() {
    for n in [8, 64, 512] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/chain_{n}.drive"));
        let shipped = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            shipped,
            drivec::generate::chain(n),
            "regenerate {}",
            path.display()
        );
    }
}
