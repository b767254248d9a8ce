//! Values and expressions from pest's flat `expr` pairs. The grammar reads an expression as
//! a flat sequence (`prefix* primary (infix prefix* primary)*`), and this module groups it by
//! precedence in one pass without recursion per operand: a sum or product of any length, and
//! a chain of `^` of any length, become one node each (see [`ExprKind`]). Only brackets nest,
//! and the pre-scan (`scan.rs`) bounds how deep they go.

use super::ast::*;
use super::build::{error_expr, is_punct, Builder};
use super::errors;
use super::Rule;
use crate::source::Span;
use pest::iterators::Pair;

/// An operand with the prefix operators written before it.
struct Term {
    ops: Vec<(UnOp, Span)>,
    value: Expr,
}

/// The operands of one precedence level collected so far: `first op rest[0] op rest[1] ...`.
#[derive(Default)]
struct Level {
    first: Option<Expr>,
    rest: Vec<(BinOp, Expr)>,
}

impl Level {
    fn push(&mut self, op: BinOp, e: Expr) {
        if self.first.is_none() {
            self.first = Some(e);
        } else {
            self.rest.push((op, e));
        }
    }

    /// The level as one expression: its single operand, or a chain.
    fn finish(&mut self) -> Option<Expr> {
        let first = self.first.take()?;
        let rest = std::mem::take(&mut self.rest);
        let Some(last) = rest.last() else {
            return Some(first);
        };
        let span = first.span.to(last.1.span);
        Some(Expr {
            kind: ExprKind::Chain {
                first: Box::new(first),
                rest,
            },
            span,
        })
    }
}

fn binop(rule: Rule) -> Option<BinOp> {
    Some(match rule {
        Rule::add => BinOp::Add,
        Rule::sub => BinOp::Sub,
        Rule::mul => BinOp::Mul,
        Rule::div => BinOp::Div,
        _ => return None,
    })
}

/// `ops operand`, or the operand itself when there are no prefix operators.
fn unary(ops: Vec<(UnOp, Span)>, operand: Expr) -> Expr {
    let Some(&(_, first)) = ops.first() else {
        return operand;
    };
    let span = first.to(operand.span);
    Expr {
        kind: ExprKind::Unary {
            ops,
            operand: Box::new(operand),
        },
        span,
    }
}

/// `base ^ exponents...`, or the base itself when there are no exponents.
fn power(base: Expr, exponents: Vec<Exponent>) -> Expr {
    let Some(last) = exponents.last() else {
        return base;
    };
    let span = base.span.to(last.value.span);
    Expr {
        kind: ExprKind::Power {
            base: Box::new(base),
            exponents,
        },
        span,
    }
}

impl Builder<'_> {
    /// `value = expr (.. expr)? (at expr (for expr)?)?`
    pub(super) fn value(&self, p: Pair<Rule>) -> Expr {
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

    /// Groups the flat sequence by precedence, lowest first: `+ -`, `* /`, prefix `- +`,
    /// then `^` (right-associative).
    pub(super) fn expr(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        let mut terms = Vec::new();
        let mut infix = Vec::new();
        let mut ops = Vec::new();
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::neg => ops.push((UnOp::Neg, self.span(&c))),
                Rule::plus => ops.push((UnOp::Plus, self.span(&c))),
                r @ (Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::pow) => infix.push(r),
                _ => terms.push(Term {
                    ops: std::mem::take(&mut ops),
                    value: self.primary(c),
                }),
            }
        }
        if terms.len() != infix.len() + 1 || !ops.is_empty() {
            // The grammar alternates operands and operators; anything else did not parse.
            return error_expr(span);
        }
        group(terms, infix).unwrap_or_else(|| error_expr(span))
    }

    fn primary(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        let kind = match p.as_rule() {
            Rule::quantity => self.quantity(p),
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

    fn quantity(&self, p: Pair<Rule>) -> ExprKind {
        let mut value = 0.0;
        let mut text = String::new();
        let mut unit = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::number => {
                    text = c.as_str().to_string();
                    value = text.replace('_', "").parse::<f64>().unwrap_or(f64::NAN);
                    if !representable(value, &text) {
                        self.push(errors::bad_number(self.span(&c), &text));
                    }
                }
                Rule::unit => unit = Some(self.unit(c)),
                _ => {}
            }
        }
        ExprKind::Number { value, text, unit }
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
                Rule::unit_op => {
                    divide = matches!(c.as_str(), "/" | "\u{F7}" | "\u{2044}" | "\u{2215}")
                }
                Rule::unit_term => {
                    let fspan = self.span(&c);
                    let mut name = String::new();
                    let mut exponent = 1i32;
                    for t in c.into_inner() {
                        match t.as_rule() {
                            Rule::unit_name => name = t.as_str().to_string(),
                            Rule::unit_exp => exponent = unit_exponent(t.as_str()),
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

/// Folds the operands and operators into the precedence levels, left to right.
fn group(terms: Vec<Term>, infix: Vec<Rule>) -> Option<Expr> {
    let mut terms = terms.into_iter();
    let mut infix = infix.into_iter().peekable();
    let mut sum = Level::default();
    let mut product = Level::default();
    let (mut sum_op, mut product_op) = (BinOp::Add, BinOp::Mul);
    loop {
        let Term { ops, value } = terms.next()?;
        let mut exponents = Vec::new();
        while infix.next_if_eq(&Rule::pow).is_some() {
            let t = terms.next()?;
            exponents.push(Exponent {
                ops: t.ops,
                value: t.value,
            });
        }
        product.push(product_op, unary(ops, power(value, exponents)));
        match infix.next() {
            Some(r @ (Rule::mul | Rule::div)) => product_op = binop(r)?,
            Some(r) => {
                sum.push(sum_op, product.finish()?);
                (sum_op, product_op) = (binop(r)?, BinOp::Mul);
            }
            None => {
                sum.push(sum_op, product.finish()?);
                return sum.finish();
            }
        }
    }
}

/// A literal's value is a normal 64-bit float, or exactly zero when written as zero:
/// infinity, and a nonzero literal that rounds to zero or to a subnormal (below about
/// 2.2e-308, where digits are lost), are not.
fn representable(value: f64, text: &str) -> bool {
    let written_nonzero = text
        .split(['e', 'E'])
        .next()
        .is_some_and(|m| m.chars().any(|c| ('1'..='9').contains(&c)));
    value.is_finite() && (value.is_normal() || (value == 0.0 && !written_nonzero))
}

/// An exponent as written; one too large for an `i32` keeps its sign, so that the unit check
/// reports it as out of range.
fn unit_exponent(text: &str) -> i32 {
    // A look-alike of `-` (reported by the pre-scan) stands for `-`.
    let minus = text.starts_with(|c: char| !c.is_ascii_digit());
    let digits = text.trim_start_matches(|c: char| !c.is_ascii_digit());
    let text = if minus {
        format!("-{digits}")
    } else {
        digits.to_string()
    };
    text.parse()
        .unwrap_or(if minus { -i32::MAX } else { i32::MAX })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subnormal_and_infinite_literals_are_not_representable() {
        assert!(representable(1e-307, "1e-307"));
        assert!(representable(0.0, "0.0e-5"));
        assert!(!representable(1e-320, "1e-320"));
        assert!(!representable(0.0, "1e-400"));
        assert!(!representable(f64::INFINITY, "1e400"));
    }

    #[test]
    fn out_of_range_exponents_keep_their_sign() {
        assert_eq!(unit_exponent("-3"), -3);
        assert_eq!(unit_exponent("99999999999"), i32::MAX);
        assert_eq!(unit_exponent("-99999999999"), -i32::MAX);
        assert_eq!(unit_exponent("\u{2212}2"), -2);
    }
}
