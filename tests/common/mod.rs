//! Helpers shared by the integration tests.
#![allow(dead_code)]

use drivec::assemble::Entries;
use drivec::elab::{self, Checked, Options};
use drivec::model::Model;
use drivec::source::SourceDb;

/// Checks a source text.
pub fn check_text(text: &str) -> (SourceDb, Checked) {
    let mut db = SourceDb::new();
    let id = db.add("test.drive", text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    (db, c)
}

/// The model of a source text that must check clean; the diagnostics otherwise.
pub fn model(text: &str) -> Model {
    let (db, c) = check_text(text);
    match c.model {
        Some(m) => m,
        None => panic!("{}", drivec::diag::render_plain(&db, &c.diagnostics)),
    }
}

/// A dense copy of assembled entries, duplicates summed.
pub fn dense(n: usize, e: &Entries) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; n]; n];
    for &(i, j, v) in &e.0 {
        m[i][j] += v;
    }
    m
}
