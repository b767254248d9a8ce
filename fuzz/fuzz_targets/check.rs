//! Any bytes through the whole front end: parse, import, elaborate, render. It must not
//! panic, and it must return a model exactly when it reports no error.
#![no_main]

use drivec::elab::{self, Options};
use drivec::source::SourceDb;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut db = SourceDb::new();
    let id = db.add("fuzz.drive", text.to_string());
    let checked = elab::check(&mut db, id, &Options::default());
    assert_eq!(checked.model.is_some(), !checked.has_errors());
    let _ = drivec::diag::render_plain(&db, &checked.diagnostics);
    let _ = drivec::diag::render_json_lines(&db, &checked.diagnostics);
});
