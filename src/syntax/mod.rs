//! Text to [`ast::File`]: the pest grammar binding, the tree builder and syntax errors.
//! Resolves no names and interprets no units.

pub mod ast;
mod build;
mod chars;
mod errors;
mod expr;
mod scan;

pub use scan::MAX_NESTING;

use crate::diag::Sink;
use crate::source::{SourceDb, SourceId};

#[derive(pest_derive::Parser)]
#[grammar = "grammar/drive.pest"]
pub struct DriveParser;

/// Parses one source text. Syntax errors go to `sink`; the entries that did parse are
/// returned, so later phases can still check them.
pub fn parse(db: &SourceDb, source: SourceId, sink: &mut Sink) -> ast::File {
    build::parse_file(db.text(source), source, sink)
}

/// Does `text` match grammar rule `rule` in full? For grammar tests.
pub fn matches_rule(rule: Rule, text: &str) -> bool {
    use pest::Parser;
    match DriveParser::parse(rule, text) {
        Ok(mut pairs) => pairs
            .next()
            .is_some_and(|p| p.as_span().end() == text.len()),
        Err(_) => false,
    }
}
