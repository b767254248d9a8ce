//! Builds the AST from pest's parse tree, and turns the grammar's recovery rules
//! (`bad_entry`, `bad_top`) into syntax errors by re-parsing them strictly.

use super::ast::*;
use super::errors;
use super::{DriveParser, Rule};
use crate::diag::{Diagnostic, Sink};
use crate::source::{SourceId, Span};
use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};
use pest::Parser;
use std::cell::RefCell;
use std::sync::OnceLock;

struct Builder<'a> {
    text: &'a str,
    source: SourceId,
    errs: RefCell<Vec<Diagnostic>>,
    /// The line of the last syntax error: further errors on it are follow-ons, not reported.
    last_error_line: RefCell<Option<usize>>,
}

pub(super) fn parse_file(text: &str, source: SourceId, sink: &mut Sink) -> File {
    let b = Builder {
        text,
        source,
        errs: RefCell::new(Vec::new()),
        last_error_line: RefCell::new(None),
    };
    let file = match DriveParser::parse(Rule::file, text) {
        Ok(mut pairs) => match pairs.next() {
            Some(file) => b.file(file),
            None => File {
                docs: vec![],
                entries: vec![],
            },
        },
        Err(e) => {
            // The recovery rules make this rare; report it and return what we have: nothing.
            b.push(errors::from_pest(text, source, 0, &e));
            File {
                docs: vec![],
                entries: vec![],
            }
        }
    };
    for d in b.errs.into_inner() {
        sink.push(d);
    }
    file
}

fn pratt() -> &'static PrattParser<Rule> {
    static P: OnceLock<PrattParser<Rule>> = OnceLock::new();
    P.get_or_init(|| {
        PrattParser::new()
            .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
            .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
            .op(Op::prefix(Rule::neg) | Op::prefix(Rule::plus))
            .op(Op::infix(Rule::pow, Assoc::Right))
    })
}

impl Builder<'_> {
    fn push(&self, d: Diagnostic) {
        self.errs.borrow_mut().push(d);
    }

    /// The span of a pair, without the whitespace and comments pest keeps at its end.
    fn span(&self, p: &Pair<Rule>) -> Span {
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
        // Past this many, further syntax errors are mostly follow-ons of the first ones.
        if self.errs.borrow().len() >= 50 {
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
                let nominal = self.expr_opt(it.next(), span);
                let lower = self.expr_opt(it.next(), span);
                let upper = self.expr_opt(it.next(), span);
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
            Rule::block => EntryKind::Block(self.block(rest)),
            _ => EntryKind::Error,
        };
        Entry { docs, kind, span }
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
        pairs
            .filter(|p| !is_punct(p.as_rule()))
            .map(|p| self.entry(p))
            .collect()
    }

    fn ident(&self, p: Option<Pair<Rule>>) -> Ident {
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

    fn path(&self, p: Pair<Rule>) -> Path {
        let span = self.span(&p);
        let mut parts = Vec::new();
        let mut index = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => parts.push(self.ident(Some(c))),
                Rule::index => index = c.into_inner().next().and_then(|n| n.as_str().parse().ok()),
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

    /// `value = expr (.. expr)? (at expr (for expr)?)?`
    fn value(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        let mut exprs = Vec::new();
        let mut has_range = false;
        let mut has_at = false;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::expr => exprs.push(self.expr(c)),
                Rule::dotdot => has_range = true,
                Rule::kw_at => has_at = true,
                _ => {}
            }
        }
        let mut it = exprs.into_iter();
        let Some(first) = it.next() else {
            return error_expr(span);
        };
        let mut value = first;
        if has_range {
            if let Some(hi) = it.next() {
                let s = value.span.to(hi.span);
                value = Expr {
                    kind: ExprKind::Range(Box::new(value), Box::new(hi)),
                    span: s,
                };
            }
        }
        if has_at {
            if let Some(time) = it.next() {
                let duration = it.next().map(Box::new);
                value = Expr {
                    kind: ExprKind::At {
                        value: Box::new(value),
                        time: Box::new(time),
                        duration,
                    },
                    span,
                };
            }
        }
        value
    }

    fn expr(&self, p: Pair<Rule>) -> Expr {
        pratt()
            .map_primary(|prim| self.primary(prim))
            .map_prefix(|op, rhs| {
                let s = self.span(&op).to(rhs.span);
                let u = if op.as_rule() == Rule::neg {
                    UnOp::Neg
                } else {
                    UnOp::Plus
                };
                Expr {
                    kind: ExprKind::Unary(u, Box::new(rhs)),
                    span: s,
                }
            })
            .map_infix(|lhs, op, rhs| {
                let o = match op.as_rule() {
                    Rule::add => BinOp::Add,
                    Rule::sub => BinOp::Sub,
                    Rule::mul => BinOp::Mul,
                    Rule::div => BinOp::Div,
                    _ => BinOp::Pow,
                };
                let s = lhs.span.to(rhs.span);
                Expr {
                    kind: ExprKind::Binary(o, Box::new(lhs), Box::new(rhs)),
                    span: s,
                }
            })
            .parse(p.into_inner())
    }

    fn primary(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        let kind = match p.as_rule() {
            Rule::quantity => {
                let mut value = 0.0;
                let mut text = String::new();
                let mut unit = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::number => {
                            text = c.as_str().to_string();
                            value = text.replace('_', "").parse::<f64>().unwrap_or(f64::NAN);
                            let nonzero = text
                                .split(['e', 'E'])
                                .next()
                                .is_some_and(|m| m.chars().any(|c| ('1'..='9').contains(&c)));
                            if !value.is_finite() || (value == 0.0 && nonzero) {
                                self.push(errors::bad_number(self.span(&c), &text));
                            }
                        }
                        Rule::unit => unit = Some(self.unit(c)),
                        _ => {}
                    }
                }
                ExprKind::Number { value, text, unit }
            }
            Rule::path => ExprKind::Name(self.path(p)),
            Rule::call => {
                let mut it = p.into_inner().filter(|p| !is_punct(p.as_rule()));
                let func = self.ident(it.next());
                let args = it
                    .filter(|a| a.as_rule() == Rule::arg)
                    .map(|a| self.arg(a))
                    .collect();
                ExprKind::Call { func, args }
            }
            Rule::paren => {
                let commas = p
                    .clone()
                    .into_inner()
                    .filter(|c| c.as_rule() == Rule::comma)
                    .count();
                let mut items: Vec<Expr> = p
                    .into_inner()
                    .filter(|c| c.as_rule() == Rule::expr)
                    .map(|e| self.expr(e))
                    .collect();
                if items.len() == 1 && commas == 0 {
                    ExprKind::Paren(Box::new(items.remove(0)))
                } else {
                    ExprKind::Tuple(items)
                }
            }
            Rule::list => ExprKind::List(
                p.into_inner()
                    .filter(|c| c.as_rule() == Rule::value)
                    .map(|v| self.value(v))
                    .collect(),
            ),
            _ => return error_expr(span),
        };
        Expr { kind, span }
    }

    fn arg(&self, a: Pair<Rule>) -> Arg {
        let Some(inner) = a.into_inner().next() else {
            return Arg {
                name: None,
                value: error_expr(Span::new(self.source, 0, 0)),
            };
        };
        if inner.as_rule() == Rule::named_arg {
            let mut it = inner.into_inner().filter(|p| !is_punct(p.as_rule()));
            let name = Some(self.ident(it.next()));
            let value = match it.next() {
                Some(v) => self.value(v),
                None => error_expr(Span::new(self.source, 0, 0)),
            };
            Arg { name, value }
        } else {
            Arg {
                name: None,
                value: self.value(inner),
            }
        }
    }

    fn unit(&self, p: Pair<Rule>) -> Unit {
        let span = self.span(&p);
        let mut factors = Vec::new();
        let mut divide = false;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::unit_op => divide = c.as_str() == "/",
                Rule::unit_term => {
                    let fspan = self.span(&c);
                    let mut name = String::new();
                    let mut exponent = 1i32;
                    for t in c.into_inner() {
                        match t.as_rule() {
                            Rule::unit_name => name = t.as_str().to_string(),
                            Rule::unit_exp => exponent = t.as_str().parse().unwrap_or(i32::MAX),
                            _ => {}
                        }
                    }
                    factors.push(UnitFactor {
                        name,
                        exponent: if divide { -exponent } else { exponent },
                        span: fspan,
                    });
                }
                _ => {}
            }
        }
        Unit { factors, span }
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

fn error_expr(span: Span) -> Expr {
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

fn is_punct(r: Rule) -> bool {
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
