//! Builds the AST from pest's parse tree, and turns the grammar's recovery rules
//! (`bad_entry`, `bad_top`) into syntax errors by re-parsing them strictly.

use super::ast::*;
use super::{errors, scan};
use super::{DriveParser, Rule};
use crate::diag::{Diagnostic, Sink};
use crate::source::{SourceId, Span};
use pest::iterators::{Pair, Pairs};
use pest::Parser;
use std::cell::RefCell;

pub(super) struct Builder<'a> {
    pub(super) text: &'a str,
    pub(super) source: SourceId,
    errs: RefCell<Vec<Diagnostic>>,
    /// The line of the last syntax error: further errors on it are follow-ons, not reported.
    last_error_line: RefCell<Option<usize>>,
    /// Where the first entry that did not parse after the last reported error starts, and
    /// how many such entries there are.
    unreported: RefCell<(usize, usize)>,
}

/// Past this many, further syntax errors are mostly follow-ons of the first ones.
const MAX_SYNTAX_ERRORS: usize = 50;

pub(super) fn parse_file(text: &str, source: SourceId, sink: &mut Sink) -> File {
    let scan = scan::scan(text, source);
    let empty = File {
        docs: vec![],
        entries: vec![],
    };
    if scan.unparsable {
        sink.extend(scan.diagnostics);
        return empty;
    }
    let b = Builder {
        text: &scan.parse_text,
        source,
        errs: RefCell::new(Vec::new()),
        last_error_line: RefCell::new(None),
        unreported: RefCell::new((0, 0)),
    };
    let file = match DriveParser::parse(Rule::file, b.text) {
        Ok(mut pairs) => pairs.next().map_or(empty, |file| b.file(file)),
        Err(e) => {
            // The recovery rules make this rare; report it and return what we have: nothing.
            b.push(errors::from_pest(b.text, source, 0, &e));
            empty
        }
    };
    let (first, count) = b.unreported.take();
    if count > 0 {
        b.push(errors::too_many(
            Span::new(source, first, first),
            MAX_SYNTAX_ERRORS,
            count,
        ));
    }
    let errs = b.errs.into_inner();
    let repeated = |d: &Diagnostic| d.code == "E0101" && scan.repeats(d);
    let errs: Vec<Diagnostic> = errs.into_iter().filter(|d| !repeated(d)).collect();
    sink.extend(scan.diagnostics);
    sink.extend(errs);
    file
}

impl Builder<'_> {
    pub(super) fn push(&self, d: Diagnostic) {
        self.errs.borrow_mut().push(d);
    }

    /// The span of a pair, without the whitespace and comments pest keeps at its end.
    pub(super) fn span(&self, p: &Pair<Rule>) -> Span {
        let s = p.as_span();
        Span::new(
            self.source,
            s.start(),
            trim_end(self.text, s.start(), s.end()),
        )
    }

    fn file(&self, file: Pair<Rule>) -> File {
        let mut docs = Vec::new();
        let mut entries = Vec::new();
        for p in file.into_inner() {
            match p.as_rule() {
                Rule::inner_doc => docs.push(doc_text(p)),
                Rule::EOI => {}
                Rule::bad_top => {
                    let span = self.span(&p);
                    self.recover(Rule::strict_top, span.start as usize);
                    entries.push(Entry {
                        docs: vec![],
                        kind: EntryKind::Error,
                        span,
                    });
                }
                _ => entries.push(self.entry(p)),
            }
        }
        File { docs, entries }
    }

    /// Re-parses from `start` with the strict rule to find and report the real error.
    fn recover(&self, rule: Rule, start: usize) {
        if self.errs.borrow().len() >= MAX_SYNTAX_ERRORS {
            let mut u = self.unreported.borrow_mut();
            if u.1 == 0 {
                u.0 = start;
            }
            u.1 += 1;
            return;
        }
        let line = self.text[..start].matches('\n').count();
        if self.last_error_line.replace(Some(line)) == Some(line) {
            return;
        }
        let rest = &self.text[start..];
        match DriveParser::parse(rule, rest) {
            Err(e) => self.push(errors::from_pest(self.text, self.source, start, &e)),
            Ok(pairs) => {
                // The strict rule matched here but not in context: what follows it is wrong.
                let end = pairs.last().map_or(0, |p| p.as_span().end());
                self.push(errors::unexpected_after(
                    self.text,
                    self.source,
                    start + end,
                ));
            }
        }
    }

    fn entry(&self, p: Pair<Rule>) -> Entry {
        let span = self.span(&p);
        let rule = p.as_rule();
        if rule == Rule::bad_entry {
            self.recover(Rule::strict_entry, span.start as usize);
            return Entry {
                docs: vec![],
                kind: EntryKind::Error,
                span,
            };
        }
        let mut inner = p.into_inner().peekable();
        let mut docs = Vec::new();
        while let Some(d) = inner.peek() {
            if d.as_rule() == Rule::doc {
                docs.push(doc_text(inner.next().expect("peeked")));
            } else {
                break;
            }
        }
        let rest: Vec<Pair<Rule>> = inner.filter(|p| !is_punct(p.as_rule())).collect();
        let kind = match rule {
            Rule::import_stmt => self.import(rest),
            Rule::const_decl => {
                let mut it = rest.into_iter();
                let name = self.ident(it.next());
                let value = self.value_opt(it.next(), span);
                EntryKind::Const { name, value }
            }
            Rule::design_decl => {
                let mut it = rest.into_iter();
                let name = self.ident(it.next());
                let nominal = Box::new(self.expr_opt(it.next(), span));
                let lower = Box::new(self.expr_opt(it.next(), span));
                let upper = Box::new(self.expr_opt(it.next(), span));
                EntryKind::Design {
                    name,
                    nominal,
                    lower,
                    upper,
                }
            }
            Rule::property => {
                let mut it = rest.into_iter();
                let key = self.ident(it.next());
                let value = self.value_opt(it.next(), span);
                EntryKind::Property { key, value }
            }
            Rule::minimize_stmt => {
                let keyword = rest.first().map_or(span, |k| self.span(k));
                let value = self.value_opt(rest.into_iter().last(), span);
                EntryKind::Minimize { keyword, value }
            }
            Rule::vary_stmt => {
                let keyword = rest.first().map_or(span, |k| self.span(k));
                let names = rest
                    .into_iter()
                    .filter(|p| p.as_rule() == Rule::ident)
                    .map(|p| self.ident(Some(p)))
                    .collect();
                EntryKind::Vary { keyword, names }
            }
            Rule::require_stmt => self.require(rest, span),
            Rule::block => EntryKind::Block(self.block(rest)),
            _ => EntryKind::Error,
        };
        Entry { docs, kind, span }
    }

    /// `require MEASURE RELATION LIMIT`: the keyword, the measure, the relation, the limit.
    fn require(&self, rest: Vec<Pair<Rule>>, span: Span) -> EntryKind {
        let mut it = rest.into_iter();
        let keyword = it.next().map_or(span, |k| self.span(&k));
        let measure = self.expr_opt(it.next(), span);
        let rel = it.next();
        let relation_span = rel.as_ref().map_or(span, |r| self.span(r));
        let relation = match rel.and_then(|r| r.into_inner().next()).map(|r| r.as_rule()) {
            Some(Rule::at_least) => Relation::AtLeast,
            Some(Rule::kw_outside) => Relation::Outside,
            Some(Rule::kw_in) => Relation::Within,
            _ => Relation::AtMost,
        };
        let limit = self.value_opt(it.next(), span);
        EntryKind::Require {
            keyword,
            measure,
            relation,
            relation_span,
            limit,
        }
    }

    fn import(&self, rest: Vec<Pair<Rule>>) -> EntryKind {
        let mut path = Vec::new();
        let mut items = ImportItems::Path;
        for p in rest {
            match p.as_rule() {
                Rule::ident => path.push(self.ident(Some(p))),
                Rule::import_list => {
                    items = ImportItems::List(
                        p.into_inner()
                            .filter(|p| p.as_rule() == Rule::ident)
                            .map(|p| self.ident(Some(p)))
                            .collect(),
                    )
                }
                Rule::import_all => items = ImportItems::All(self.span(&p)),
                _ => {}
            }
        }
        EntryKind::Import(Import { path, items })
    }

    fn block(&self, rest: Vec<Pair<Rule>>) -> Block {
        let mut it = rest.into_iter().peekable();
        let kind = self.ident(it.next());
        let name = match it.peek() {
            Some(p) if p.as_rule() == Rule::ident => Some(self.ident(it.next())),
            _ => None,
        };
        let mut header = None;
        let mut body = None;
        let mut body_span = None;
        for p in it {
            match p.as_rule() {
                Rule::connect => {
                    let paths: Vec<Path> = p
                        .into_inner()
                        .filter(|p| p.as_rule() == Rule::path)
                        .map(|p| self.path(p))
                        .collect();
                    if let [a, b] = &paths[..] {
                        header = Some(Header::Connect(a.clone(), b.clone()));
                    }
                }
                Rule::model_ref => {
                    if let Some(path) = p.into_inner().find(|p| p.as_rule() == Rule::path) {
                        header = Some(Header::Model(self.path(path)));
                    }
                }
                Rule::attach => {
                    if let Some(path) = p.into_inner().find(|p| p.as_rule() == Rule::path) {
                        header = Some(Header::On(self.path(path)));
                    }
                }
                Rule::fixed => header = Some(Header::Fixed(self.span(&p))),
                Rule::count => {
                    let span = self.span(&p);
                    let n = p.as_str().parse::<u64>().unwrap_or(u64::MAX);
                    header = Some(Header::Count(n, span));
                }
                Rule::body => {
                    body_span = Some(self.span(&p));
                    body = Some(self.body(p.into_inner()));
                }
                _ => {}
            }
        }
        Block {
            kind,
            name,
            header,
            body,
            body_span,
        }
    }

    fn body(&self, pairs: Pairs<Rule>) -> Vec<Entry> {
        let entries = pairs.filter(|p| !is_punct(p.as_rule()));
        // Sized first: collected from a filter, a vector has room for at least four, and a
        // block's body often holds one entry (a chain of 200,000 elements kept 200 MB free).
        let mut body = Vec::with_capacity(entries.clone().count());
        body.extend(entries.map(|p| self.entry(p)));
        body
    }

    pub(super) fn ident(&self, p: Option<Pair<Rule>>) -> Ident {
        match p {
            Some(p) => Ident {
                name: p.as_str().to_string(),
                span: self.span(&p),
            },
            None => Ident {
                name: String::new(),
                span: Span::new(self.source, 0, 0),
            },
        }
    }

    pub(super) fn path(&self, p: Pair<Rule>) -> Path {
        let span = self.span(&p);
        let dots = p.as_str().bytes().filter(|&b| b == b'.').count();
        let mut parts = Vec::with_capacity(dots + 1);
        let mut index = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => parts.push(self.ident(Some(c))),
                Rule::index => {
                    if let Some(n) = c.into_inner().next() {
                        index = Some(n.as_str().parse().unwrap_or_else(|_| {
                            self.push(errors::bad_index(self.span(&n), n.as_str()));
                            u64::MAX
                        }));
                    }
                }
                _ => {}
            }
        }
        Path { parts, index, span }
    }

    fn value_opt(&self, p: Option<Pair<Rule>>, at: Span) -> Expr {
        match p {
            Some(p) => self.value(p),
            None => error_expr(at),
        }
    }

    fn expr_opt(&self, p: Option<Pair<Rule>>, at: Span) -> Expr {
        match p {
            Some(p) => self.expr(p),
            None => error_expr(at),
        }
    }
}

fn trim_end(text: &str, start: usize, mut end: usize) -> usize {
    loop {
        let slice = &text[start..end];
        let trimmed = slice.trim_end();
        end = start + trimmed.len();
        // A trailing line comment: the last line starts, after blanks, with `//`.
        let last_line = trimmed.rfind('\n').map_or(0, |i| i + 1);
        let line = &trimmed[last_line..];
        match line.find("//") {
            Some(i) if i > 0 || last_line > 0 => end = start + last_line + i,
            _ => return end,
        }
    }
}

pub(super) fn error_expr(span: Span) -> Expr {
    Expr {
        kind: ExprKind::Tuple(vec![]),
        span,
    }
}

fn doc_text(p: Pair<Rule>) -> String {
    let t = p
        .into_inner()
        .find(|c| c.as_rule() == Rule::doc_text)
        .map_or("", |c| c.as_str());
    t.strip_prefix(' ').unwrap_or(t).trim_end().to_string()
}

pub(super) fn is_punct(r: Rule) -> bool {
    matches!(
        r,
        Rule::assign
            | Rule::colon
            | Rule::link
            | Rule::dotdot
            | Rule::lbrace
            | Rule::rbrace
            | Rule::comma
            | Rule::semicolon
            | Rule::lparen
            | Rule::rparen
            | Rule::lbracket
            | Rule::rbracket
            | Rule::dot
            | Rule::kw_import
            | Rule::kw_const
            | Rule::kw_design
            | Rule::kw_in
            | Rule::kw_for
            | Rule::kw_on
            | Rule::kw_fixed
            | Rule::kw_max
            | Rule::EOI
    )
}
