//! `drivec check` on generated models. Target (issue 2): a 10,000-element model checks in
//! under 0.2 s in release on one core. Run with `cargo bench --bench check`.
//!
//! `generate::chain(n)` writes n + 4 rigid elements, n + 2 springs, two gears, a mesh, a motor
//! and a load: n = 5000 is a model of about 10,000 elements.

use drivec::elab::{self, Options};
use drivec::source::SourceDb;

fn main() {
    divan::main();
}

fn elements(text: &str) -> usize {
    let mut db = SourceDb::new();
    let id = db.add("chain.drive", text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    c.model
        .expect("the generated chain checks clean")
        .element_count()
}

#[divan::bench(args = [500, 5000])]
fn check_chain(bencher: divan::Bencher, n: usize) {
    let text = drivec::generate::chain(n);
    assert!(n < 5000 || elements(&text) >= 10_000);
    bencher.bench(|| {
        let mut db = SourceDb::new();
        let id = db.add("chain.drive", divan::black_box(text.clone()));
        let c = elab::check(&mut db, id, &Options::default());
        divan::black_box(c.model.is_some())
    });
}

#[divan::bench(args = [5000])]
fn parse_chain(bencher: divan::Bencher, n: usize) {
    let text = drivec::generate::chain(n);
    bencher.bench(|| {
        let mut db = SourceDb::new();
        let id = db.add("chain.drive", divan::black_box(text.clone()));
        let mut sink = drivec::diag::Sink::new();
        divan::black_box(drivec::syntax::parse(&db, id, &mut sink).entries.len())
    });
}
