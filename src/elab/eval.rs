//! Expressions to quantities: SI value, dimension and the exact derivatives with respect to
//! the design variables (forward mode: every operation applies its chain rule).

mod finite;
mod order;
mod unknown;

#[cfg(test)]
mod deep_tests;

use super::outputs::{e0414_objective_out_of_place, output_spec, OutputSpec, OBJECTIVES};
use super::quantity::Q;
use super::symbols::DeclKind;
use super::wording::form;
use super::Elab;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::suggest;
use crate::syntax::ast::{self, BinOp, ExprKind, UnOp};
use crate::units::{self, Dim};
use finite::Op;
use order::Definition;

const FUNCTIONS: &[&str] = &[
    "sqrt", "sin", "cos", "tan", "atan", "abs", "exp", "ln", "min", "max",
];

impl<'a> Elab<'a> {
    /// Evaluates an expression in the scope of `module`. `None`: an error was reported.
    /// Every value it gives is finite, and zero or a normal float (see `finite.rs`).
    pub(crate) fn eval(&mut self, e: &'a ast::Expr, module: usize) -> Option<Q> {
        match &e.kind {
            ExprKind::Number { value, unit, .. } => self.number(*value, unit.as_ref(), e),
            ExprKind::Name(path) => self.eval_name(path, module),
            ExprKind::Paren(inner) => self.eval(inner, module),
            ExprKind::Unary { ops, operand } => {
                let q = self.eval(operand, module)?;
                Some(prefixed(ops, q))
            }
            ExprKind::Chain { first, rest } => self.chain(first, rest, module),
            ExprKind::Power { base, exponents } => self.power_chain(base, exponents, module),
            ExprKind::Call { func, args } => self.call(func, args, module, e),
            ExprKind::Tuple(items) if items.is_empty() => None,
            ExprKind::Tuple(_) | ExprKind::List(_) | ExprKind::Range(..) | ExprKind::At { .. } => {
                self.err(e0414_not_a_number(e));
                None
            }
        }
    }

    /// A literal in SI: its value times the scale of its unit.
    fn number(&mut self, value: f64, unit: Option<&ast::Unit>, e: &ast::Expr) -> Option<Q> {
        if !(value.is_normal() || value == 0.0) {
            // Too large or too small for a float: reported as such by the parser.
            self.fail_silently();
            return None;
        }
        let Some(u) = unit else {
            return Some(Q::plain(value, Dim::NONE));
        };
        let mut scale = 1.0;
        let mut dim = Some(Dim::NONE);
        let mut ok = true;
        for f in &u.factors {
            if f.exponent.abs() > units::MAX_EXPONENT {
                self.err(finite::e0308_unit_exponent_out_of_range(f));
                ok = false;
                continue;
            }
            match units::lookup(&f.name) {
                Some(def) => {
                    scale *= def.scale.powi(f.exponent);
                    dim = dim.and_then(|d| d.checked_times(def.dim.checked_powi(f.exponent)?));
                }
                None => {
                    ok = false;
                    self.unknown_unit(f);
                }
            }
        }
        if !ok {
            return None;
        }
        let Some(dim) = dim else {
            self.err(finite::e0308_dimension_out_of_range(u.span, "this unit"));
            return None;
        };
        let q = Q::plain(value * scale, dim);
        self.finite(q, Op::Conversion, e.span, &[value, scale])
    }

    fn eval_name(&mut self, path: &'a ast::Path, module: usize) -> Option<Q> {
        let Some(sym) = self.lookup(module, path) else {
            if path.parts.len() == 1 && path.parts[0].name == "pi" {
                return Some(Q::plain(std::f64::consts::PI, Dim::NONE));
            }
            let text = path.text();
            if self.names.import_failed(&text) {
                self.fail_silently();
                return None;
            }
            self.unknown_name(path, module);
            return None;
        };
        self.names.mark_used(sym.module, &sym.name.name);
        match sym.kind {
            DeclKind::Const => self.const_value(sym),
            DeclKind::Design => {
                if let Some(i) = self.designs.id(&sym.name.name) {
                    if self.designs.is_pending(i) {
                        self.evaluate_in_order(Definition::Design(i));
                    }
                }
                self.design_value(sym.name)
            }
            other => {
                self.err(e0203_not_a_value(path, other, sym.name.span));
                None
            }
        }
    }

    pub(super) fn const_value(&mut self, sym: super::symbols::Sym<'a>) -> Option<Q> {
        let (module, name) = (sym.module, sym.name.name.as_str());
        if let Some(v) = self.names.const_value(module, name) {
            if v.is_none() {
                // Its error is reported at its declaration.
                self.fail_silently();
            }
            return v;
        }
        if let Some(cycle) = self.names.cycle_from(module, name) {
            let mut names: Vec<String> = cycle.iter().map(|n| format!("`{n}`")).collect();
            names.push(format!("`{name}`"));
            let note = format!("the cycle: {}", names.join(" -> "));
            self.err(e0209_const_cycle(sym.name, note));
            self.names.fail_const(module, name);
            return None;
        }
        self.evaluate_in_order(Definition::Const(sym));
        self.names.const_value(module, name).flatten()
    }

    /// `first op rest[0] op rest[1] ...`, left to right. Every operand is evaluated, so that
    /// each reports its own errors.
    fn chain(
        &mut self,
        first: &'a ast::Expr,
        rest: &'a [(BinOp, ast::Expr)],
        module: usize,
    ) -> Option<Q> {
        let mut acc = self.eval(first, module);
        let mut left = first.span;
        for (op, e) in rest {
            let right = self.eval(e, module);
            let whole = left.to(e.span);
            acc = match (acc, right) {
                (Some(a), Some(b)) => self.binary(*op, a, b, [whole, left, e.span]),
                _ => None,
            };
            left = whole;
        }
        acc
    }

    /// `a op b`; `spans` are those of the whole, of `a` and of `b`.
    fn binary(&mut self, op: BinOp, a: Q, b: Q, spans: [Span; 3]) -> Option<Q> {
        let operands = [a.v, b.v];
        let (q, what) = match op {
            BinOp::Add | BinOp::Sub => self.sum(op, a, b, spans)?,
            BinOp::Mul => (self.product(a, b, spans[0])?, Op::Product),
            BinOp::Div => (self.quotient(a, b, spans)?, Op::Quotient),
        };
        self.finite(q, what, spans[0], &operands)
    }

    fn sum(&mut self, op: BinOp, a: Q, b: Q, spans: [Span; 3]) -> Option<(Q, Op<'static>)> {
        if a.dim != b.dim {
            self.err(e0303_incompatible(op, &a, &b, spans));
            return None;
        }
        let (s, what) = if op == BinOp::Add {
            (1.0, Op::Sum)
        } else {
            (-1.0, Op::Difference)
        };
        let q = Q {
            v: a.v + s * b.v,
            dim: a.dim,
            grad: a.combine(1.0, &b, s),
        };
        Some((q, what))
    }

    fn product(&mut self, a: Q, b: Q, whole: Span) -> Option<Q> {
        let Some(dim) = a.dim.checked_times(b.dim) else {
            self.err(finite::e0308_dimension_out_of_range(whole, "this product"));
            return None;
        };
        Some(Q {
            v: a.v * b.v,
            dim,
            grad: a.combine(b.v, &b, a.v),
        })
    }

    fn quotient(&mut self, a: Q, b: Q, spans: [Span; 3]) -> Option<Q> {
        if b.v == 0.0 {
            self.err(e0306_division_by_zero(spans[2]));
            return None;
        }
        let Some(dim) = a.dim.checked_per(b.dim) else {
            self.err(finite::e0308_dimension_out_of_range(
                spans[0],
                "this quotient",
            ));
            return None;
        };
        Some(Q {
            v: a.v / b.v,
            dim,
            grad: a.combine(1.0 / b.v, &b, -a.v / (b.v * b.v)),
        })
    }

    /// `base ^ (e1 ^ (e2 ^ ...))`, folded from the right without recursion.
    fn power_chain(
        &mut self,
        base: &'a ast::Expr,
        exponents: &'a [ast::Exponent],
        module: usize,
    ) -> Option<Q> {
        let end = exponents.last().map_or(base.span, |x| x.value.span);
        // The exponent of the operand being folded: its value (or its error) and its span.
        let mut right: Option<(Option<Q>, Span)> = None;
        for x in exponents.iter().rev() {
            let value = self.eval(&x.value, module);
            let raised = match right {
                None => value,
                Some((exp, exp_span)) => match (value, exp) {
                    (Some(b), Some(n)) => self.power(b, n, exp_span, x.value.span.to(end)),
                    _ => None,
                },
            };
            let from = x.ops.first().map_or(x.value.span, |&(_, s)| s);
            right = Some((raised.map(|q| prefixed(&x.ops, q)), from.to(end)));
        }
        let (exp, exp_span) = right?;
        let b = self.eval(base, module)?;
        self.power(b, exp?, exp_span, base.span.to(end))
    }

    /// `base ^ x`: `x` a plain constant, and the result's dimension whole powers of units.
    fn power(&mut self, base: Q, x: Q, exp_span: Span, whole: Span) -> Option<Q> {
        if !x.dim.is_none() || !x.grad.is_empty() {
            self.err(e0304_exponent_not_plain(exp_span, x.dim));
            return None;
        }
        let n = x.v;
        let dim = self.power_dim(base.dim, n, whole)?;
        let d = if n == 0.0 {
            0.0
        } else {
            n * base.v.powf(n - 1.0)
        };
        let q = Q {
            v: base.v.powf(n),
            dim,
            grad: base.scaled(d),
        };
        self.finite(q, Op::Power, whole, &[base.v, n])
    }

    /// The dimension of a quantity of dimension `dim` to the power `n`: whole powers of its
    /// units, within the exponents' range.
    fn power_dim(&mut self, dim: Dim, n: f64, whole: Span) -> Option<Dim> {
        if dim.is_none() {
            return Some(Dim::NONE);
        }
        let exponents = dim.0.map(|e| f64::from(e) * n);
        if exponents.iter().any(|e| e.fract() != 0.0) {
            self.err(e0304_no_whole_power(whole, dim, n));
            return None;
        }
        if exponents
            .iter()
            .any(|e| e.abs() > f64::from(units::MAX_EXPONENT))
        {
            self.err(finite::e0308_dimension_out_of_range(whole, "this power"));
            return None;
        }
        Some(Dim(exponents.map(|e| e as i8)))
    }

    fn call(
        &mut self,
        func: &ast::Ident,
        args: &'a [ast::Arg],
        module: usize,
        e: &ast::Expr,
    ) -> Option<Q> {
        let name = func.name.as_str();
        if let Some(d) = not_a_function_call(func, args, e) {
            self.err(d);
            return None;
        }
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.eval(&a.value, module));
        }
        let vals: Vec<Q> = vals.into_iter().collect::<Option<_>>()?;
        let x = &vals[0];
        if let [_, y] = vals.as_slice() {
            if x.dim != y.dim {
                self.err(e0303_min_max_dimensions(name, x.dim, y.dim, e.span));
                return None;
            }
            let first = (name == "min") == (x.v <= y.v);
            return Some(if first { x.clone() } else { y.clone() });
        }
        let (v, d, dim) = match function_of(name, x) {
            Ok(r) => r,
            Err(want) => {
                self.err(e0304_function_dimension(
                    name,
                    want,
                    x.dim,
                    args[0].value.span,
                ));
                return None;
            }
        };
        if let Some(d) = outside_domain(name, x.v, args[0].value.span) {
            self.err(d);
            return None;
        }
        let q = Q {
            v,
            dim,
            grad: x.scaled(d),
        };
        self.finite(q, Op::Function(name), e.span, &[x.v])
    }
}

/// Why `func(args)` is not a call of a function of numbers, if it is not: an output, an
/// unknown function or the wrong number of arguments.
fn not_a_function_call(func: &ast::Ident, args: &[ast::Arg], e: &ast::Expr) -> Option<Diagnostic> {
    let name = func.name.as_str();
    let output = output_spec(name);
    if let Some(output) = output {
        return Some(e0414_output_as_value(name, output, e.span));
    }
    if OBJECTIVES.contains(&name) {
        return Some(e0414_objective_out_of_place(name, "a number", e.span));
    }
    if !FUNCTIONS.contains(&name) {
        return Some(e0201_unknown_function(func));
    }
    let arity = if matches!(name, "min" | "max") { 2 } else { 1 };
    if args.len() != arity || args.iter().any(|a| a.name.is_some()) {
        return Some(e0414_arity(name, arity, args.len(), e.span));
    }
    None
}

/// A one-argument function of `x`: its value, its derivative and its dimension; or, for an
/// argument of the wrong dimension, what the function needs.
fn function_of(name: &str, x: &Q) -> Result<(f64, f64, Dim), &'static str> {
    Ok(match name {
        "sqrt" => {
            let dim = x
                .dim
                .sqrt()
                .ok_or("a quantity with even powers of its units")?;
            let r = x.v.sqrt();
            (r, if r > 0.0 { 0.5 / r } else { 0.0 }, dim)
        }
        "sin" | "cos" | "tan" => {
            if !(x.dim.is_none() || x.dim == Dim::ANGLE) {
                return Err("an angle");
            }
            match name {
                "sin" => (x.v.sin(), x.v.cos(), Dim::NONE),
                "cos" => (x.v.cos(), -x.v.sin(), Dim::NONE),
                _ => (x.v.tan(), 1.0 / x.v.cos().powi(2), Dim::NONE),
            }
        }
        "atan" | "exp" | "ln" => {
            if !x.dim.is_none() {
                return Err("a plain number");
            }
            match name {
                "atan" => (x.v.atan(), 1.0 / (1.0 + x.v * x.v), Dim::ANGLE),
                "exp" => (x.v.exp(), x.v.exp(), Dim::NONE),
                _ => (x.v.ln(), 1.0 / x.v, Dim::NONE),
            }
        }
        _ => (x.v.abs(), if x.v < 0.0 { -1.0 } else { 1.0 }, x.dim),
    })
}

/// The error of a square root of a negative number or a logarithm of one <= 0.
fn outside_domain(name: &str, x: f64, span: Span) -> Option<Diagnostic> {
    match name {
        "sqrt" if x < 0.0 => Some(e0306_negative_root(span, x)),
        "ln" if x <= 0.0 => Some(e0306_logarithm(span, x)),
        _ => None,
    }
}

/// `q` under the prefix operators `ops` (outermost first).
fn prefixed(ops: &[(UnOp, Span)], q: Q) -> Q {
    let negations = ops.iter().filter(|(op, _)| *op == UnOp::Neg).count();
    if negations % 2 == 0 {
        q
    } else {
        Q {
            v: -q.v,
            dim: q.dim,
            grad: q.scaled(-1.0),
        }
    }
}

/// `+` or `-` of two dimensions; `spans` are those of the whole, of `a` and of `b`.
fn e0303_incompatible(op: BinOp, a: &Q, b: &Q, spans: [Span; 3]) -> Diagnostic {
    let verb = if op == BinOp::Add { "add" } else { "subtract" };
    Diagnostic::error(
        "E0303",
        format!(
            "cannot {verb} {} and {}",
            a.dim.describe(),
            b.dim.describe()
        ),
    )
    .primary(spans[0], "the two sides have different dimensions")
    .secondary(spans[1], a.dim.unit_text())
    .secondary(spans[2], b.dim.unit_text())
    .help("both sides of `+` and `-` need the same dimension")
}

fn e0414_not_a_number(e: &ast::Expr) -> Diagnostic {
    Diagnostic::error("E0414", format!("expected a number, found {}", form(e)))
        .primary(e.span, "expected a single number with its unit")
        .help("write a number with its unit, such as `12 kg*m^2`")
}

fn e0203_not_a_value(path: &ast::Path, kind: DeclKind, declared: Span) -> Diagnostic {
    Diagnostic::error(
        "E0203",
        format!("`{}` is {}, not a value", path.text(), kind.article()),
    )
    .primary(path.span, "expected a number")
    .secondary(declared, "declared here")
    .help("only constants and design variables can be used in arithmetic")
}

/// `note` spells out the cycle.
pub(super) fn e0209_const_cycle(name: &ast::Ident, note: String) -> Diagnostic {
    Diagnostic::error(
        "E0209",
        format!("constant `{}` is defined in terms of itself", name.name),
    )
    .primary(name.span, "this definition depends on itself")
    .note(note)
    .help("give one of the constants in the cycle a value of its own")
}

fn e0306_division_by_zero(divisor: Span) -> Diagnostic {
    Diagnostic::error("E0306", "division by zero")
        .primary(divisor, "this is zero")
        .help("check the divisor")
}

fn e0304_exponent_not_plain(span: Span, found: Dim) -> Diagnostic {
    Diagnostic::error("E0304", "an exponent must be a plain constant number")
        .primary(span, format!("found {}", found.describe()))
        .help("write the exponent as a number, such as `^2`")
}

fn e0304_no_whole_power(whole: Span, dim: Dim, n: f64) -> Diagnostic {
    Diagnostic::error(
        "E0304",
        format!("{} cannot be raised to the power {n}", dim.describe()),
    )
    .primary(whole, "the result would have no unit")
    .help("only plain numbers take any power; a quantity takes powers that leave whole powers of its units")
}

fn e0414_output_as_value(name: &str, output: &OutputSpec, span: Span) -> Diagnostic {
    let help = output
        .as_value_help
        .unwrap_or("outputs belong in `outputs = [...]` of a `simulate` block or in an objective");
    Diagnostic::error(
        "E0414",
        format!("`{name}(...)` is a simulation output, not a number"),
    )
    .primary(span, "has no value while the model is built")
    .help(help)
}

fn e0201_unknown_function(func: &ast::Ident) -> Diagnostic {
    let name = func.name.as_str();
    Diagnostic::error(
        "E0201",
        format!(
            "unknown function `{name}`{}",
            suggest::did_you_mean(name, FUNCTIONS.iter().copied())
        ),
    )
    .primary(func.span, "not a function")
    .help(format!("the functions are: {}", FUNCTIONS.join(", ")))
}

fn e0414_arity(name: &str, arity: usize, given: usize, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!(
            "`{name}` takes {arity} argument{}",
            if arity == 1 { "" } else { "s" }
        ),
    )
    .primary(span, format!("called with {given}"))
    .help(format!(
        "write `{name}({})`",
        if arity == 1 { "x" } else { "a, b" }
    ))
}

fn e0303_min_max_dimensions(name: &str, a: Dim, b: Dim, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0303",
        format!("`{name}` of {} and {}", a.describe(), b.describe()),
    )
    .primary(span, "the arguments have different dimensions")
    .help("compare quantities of the same dimension")
}

fn e0304_function_dimension(name: &str, want: &str, found: Dim, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0304",
        format!("`{name}` needs {want}, found {}", found.describe()),
    )
    .primary(span, format!("this is in {}", found.unit_text()))
    .help(format!("give `{name}` {want}"))
}

fn e0306_negative_root(span: Span, x: f64) -> Diagnostic {
    Diagnostic::error("E0306", "square root of a negative number")
        .primary(span, format!("this is {x}"))
        .help("check the argument")
}

fn e0306_logarithm(span: Span, x: f64) -> Diagnostic {
    Diagnostic::error("E0306", "logarithm of a number <= 0")
        .primary(span, format!("this is {x}"))
        .help("`ln` takes a positive number")
}
