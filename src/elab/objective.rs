//! The objectives of `sensitivity` and `optimize` blocks: `peaks(OUT^2, ..., count = N,
//! separation = T, window = a .. b, normalize = ...)` and `integral(OUT^2, ..., window = a .. b,
//! normalize = ...)`. Outputs of different units are compared only through `normalize`.

use super::outputs::dimension;
use super::wording::show;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;

/// The named arguments of each kind, for the suggestions.
const PEAKS_ARGS: [&str; 4] = ["count", "separation", "window", "normalize"];
const INTEGRAL_ARGS: [&str; 2] = ["window", "normalize"];

/// One output of an objective, with where it is written.
struct Pair {
    output: Output,
    span: Span,
}

impl<'a> Elab<'a> {
    /// A `peaks(...)` or `integral(...)` objective on simulation `sim`.
    pub(super) fn objective(
        &mut self,
        value: &'a ast::Expr,
        sim: Option<AnalysisId>,
    ) -> Option<Objective> {
        let ast::ExprKind::Call { func, args } = &value.kind else {
            return self.bad_objective(value);
        };
        let peaks = match func.name.as_str() {
            "peaks" => true,
            "integral" => false,
            _ => return self.bad_objective(value),
        };
        let f = func.name.as_str();
        let (dofs, run) = match sim.and_then(|i| self.m.analyses.get(i.0)) {
            Some(Analysis::Simulate(s)) => (s.dofs, Some((s.start, s.until))),
            _ => (self.m.dofs, None),
        };
        let mut pairs = Vec::new();
        let (mut count, mut separation, mut window) = (1usize, 0.0, None);
        let mut normalize = None;
        let (mut ok, mut pairs_ok) = (true, true);
        for a in args {
            let good = match &a.name {
                None => {
                    let p = self.pair(&a.value, dofs).map(|p| pairs.push(p));
                    pairs_ok &= p.is_some();
                    p
                }
                Some(n) if peaks && n.name == "count" => self.count(&a.value).map(|c| count = c),
                Some(n) if peaks && n.name == "separation" => {
                    self.separation(&a.value).map(|s| separation = s)
                }
                Some(n) if n.name == "window" => {
                    self.window(&a.value, f, run).map(|w| window = Some(w))
                }
                Some(n) if n.name == "normalize" => {
                    normalize = Some(&a.value);
                    Some(())
                }
                Some(n) => {
                    self.unknown_argument(f, n);
                    None
                }
            };
            ok &= good.is_some();
        }
        if pairs.is_empty() && ok {
            self.err(e0405_no_output(f, value.span));
            return None;
        }
        // References are counted against the outputs: only when every output was understood.
        let normalize = match normalize {
            Some(e) if pairs_ok => self.normalize(e, &pairs, f),
            Some(_) => None,
            None => self.same_units(&pairs, f),
        };
        let window = window.or(run)?;
        let kind = if peaks {
            ObjectiveKind::Peaks { count, separation }
        } else {
            ObjectiveKind::Integral
        };
        (ok && !pairs.is_empty()).then_some(Objective {
            kind,
            pairs: pairs.into_iter().map(|p| p.output).collect(),
            window,
            normalize: normalize?,
        })
    }

    /// An output, written squared as in the paper (`^2` may be left out).
    fn pair(&mut self, value: &'a ast::Expr, dofs: DofSet) -> Option<Pair> {
        let inner = match &value.kind {
            ast::ExprKind::Power { base, exponents } if squared(exponents) => base.as_ref(),
            _ => value,
        };
        let output = self.output(inner, dofs)?;
        Some(Pair {
            output,
            span: value.span,
        })
    }

    fn count(&mut self, value: &'a ast::Expr) -> Option<usize> {
        let q = self.eval_dim(value, 0, Dim::NONE, "peaks", "count")?;
        if q.v.fract() == 0.0 && q.v >= 1.0 && q.v <= 1000.0 {
            return Some(q.v as usize);
        }
        self.err(e0411_peak_count(value.span, q.v));
        None
    }

    /// The least time between counted peaks of one output.
    fn separation(&mut self, value: &'a ast::Expr) -> Option<f64> {
        let q = self.eval_dim(value, 0, Dim::TIME, "peaks", "separation")?;
        if q.v >= 0.0 {
            return Some(q.v);
        }
        self.err(e0401_negative_separation(value.span, q.v));
        None
    }

    fn window(
        &mut self,
        value: &'a ast::Expr,
        f: &str,
        run: Option<(f64, f64)>,
    ) -> Option<(f64, f64)> {
        let ast::ExprKind::Range(lo, hi) = &value.kind else {
            self.err(e0414_window_range(value.span));
            return None;
        };
        let l = self.eval_dim(lo, 0, Dim::TIME, f, "window");
        let h = self.eval_dim(hi, 0, Dim::TIME, f, "window");
        let (l, h) = (l?.v, h?.v);
        if l >= h {
            self.err(e0404_empty_window(value.span));
            return None;
        }
        if let Some((s, u)) = run.filter(|&(s, u)| l < s || h > u) {
            self.err(e0402_window_outside(value.span, (s, u)));
            return None;
        }
        Some((l, h))
    }

    /// `normalize = start` or `normalize = [REF1, REF2, ...]`, one reference per output in its
    /// unit.
    fn normalize(&mut self, value: &'a ast::Expr, pairs: &[Pair], f: &str) -> Option<Normalize> {
        let items = match &value.kind {
            ast::ExprKind::Name(p) if p.text() == "start" => return Some(Normalize::Start),
            ast::ExprKind::List(items) => items,
            _ => {
                self.err(e0414_normalize_form(value.span, pairs));
                return None;
            }
        };
        if items.len() != pairs.len() {
            self.err(e0428_reference_count(value.span, items.len(), pairs, f));
            return None;
        }
        let mut refs = Vec::new();
        for (item, pair) in items.iter().zip(pairs) {
            let want = dimension(&pair.output.quantity);
            let q = self.eval(item, 0)?;
            if q.dim != want {
                self.err(e0428_reference_dimension(
                    item.span,
                    &pair.output.label,
                    want,
                    q.dim,
                ));
                return None;
            }
            if q.v <= 0.0 {
                self.err(e0401_reference_positive(
                    &pair.output.label,
                    item.span,
                    q.v,
                    q.dim,
                ));
                return None;
            }
            refs.push(q.v);
        }
        Some(Normalize::References(refs))
    }

    /// No `normalize`: every output must have the first one's unit.
    fn same_units(&mut self, pairs: &[Pair], f: &str) -> Option<Normalize> {
        let first = pairs.first()?;
        let dim = dimension(&first.output.quantity);
        match pairs[1..]
            .iter()
            .find(|p| dimension(&p.output.quantity) != dim)
        {
            Some(other) => {
                self.err(e0427_mixed_units(f, first, other, pairs));
                None
            }
            None => Some(Normalize::None),
        }
    }

    fn unknown_argument(&mut self, f: &str, n: &ast::Ident) {
        self.err(e0207_unknown_argument(f, n));
    }

    fn bad_objective(&mut self, value: &ast::Expr) -> Option<Objective> {
        self.err(e0414_not_an_objective(value.span));
        None
    }
}

/// Whether the exponents are a plain `^2`.
fn squared(exponents: &[ast::Exponent]) -> bool {
    matches!(exponents, [two] if two.ops.is_empty()
        && matches!(&two.value.kind, ast::ExprKind::Number { value, unit: None, .. } if *value == 2.0))
}

/// `REF in N*m, REF in N`: what each output's reference is written in.
fn reference_hint(pairs: &[Pair]) -> String {
    pairs
        .iter()
        .map(|p| format!("REF in {}", dimension(&p.output.quantity).unit_text()))
        .collect::<Vec<_>>()
        .join(", ")
}

fn e0427_mixed_units(f: &str, first: &Pair, other: &Pair, pairs: &[Pair]) -> Diagnostic {
    let (a, b) = (
        dimension(&first.output.quantity),
        dimension(&other.output.quantity),
    );
    Diagnostic::error(
        "E0427",
        format!(
            "`{f}` compares outputs of different units: `{}` is {}, `{}` {}",
            first.output.label,
            a.describe(),
            other.output.label,
            b.describe()
        ),
    )
    .primary(other.span, format!("in {}", b.unit_text()))
    .secondary(first.span, format!("in {}", a.unit_text()))
    .help(format!(
        "make them dimensionless: add `normalize = start` (each output divided by its largest |P| in the window at the start) or `normalize = [{}]`",
        reference_hint(pairs)
    ))
}

fn e0428_reference_count(span: Span, given: usize, pairs: &[Pair], f: &str) -> Diagnostic {
    let refs = if given == 1 {
        "reference"
    } else {
        "references"
    };
    let outs = if pairs.len() == 1 {
        "output"
    } else {
        "outputs"
    };
    let labels: Vec<String> = pairs
        .iter()
        .map(|p| format!("`{}`", p.output.label))
        .collect();
    Diagnostic::error(
        "E0428",
        format!(
            "`normalize` gives {given} {refs} for the {} {outs} of `{f}`",
            pairs.len()
        ),
    )
    .primary(span, format!("{given} {refs}"))
    .help(format!(
        "give one reference per output, in their order ({}): `normalize = [{}]`",
        labels.join(", "),
        reference_hint(pairs)
    ))
}

fn e0428_reference_dimension(span: Span, label: &str, want: Dim, found: Dim) -> Diagnostic {
    Diagnostic::error(
        "E0428",
        format!(
            "the reference of `{label}` must be {}, found {}",
            want.describe(),
            found.describe()
        ),
    )
    .primary(
        span,
        format!(
            "this is in {}, `{label}` in {}",
            found.unit_text(),
            want.unit_text()
        ),
    )
    .help(format!(
        "write each reference in its output's unit, in the outputs' order: this one in {}",
        want.unit_text()
    ))
}

fn e0405_no_output(f: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0405", format!("`{f}` names no output"))
        .primary(span, "which forces or torques?")
        .help(format!("write `{f}(torque(safety)^2, ...)`"))
}

fn e0411_peak_count(span: Span, v: f64) -> Diagnostic {
    Diagnostic::error("E0411", "`count` of `peaks` must be a whole number from 1")
        .primary(span, format!("this is {v}"))
        .help("write e.g. `count = 3`")
}

fn e0401_negative_separation(span: Span, v: f64) -> Diagnostic {
    Diagnostic::error("E0401", "`separation` of `peaks` cannot be negative")
        .primary(span, format!("this is {v} s"))
        .help("give the least time between counted peaks, such as `separation = 50 ms`, or leave it out to count every local maximum")
}

fn e0414_window_range(span: Span) -> Diagnostic {
    Diagnostic::error("E0414", "`window` is a time range")
        .primary(span, "expected `T0 .. T1`")
        .help("write `window = 0 s .. 1.5 s`")
}

fn e0404_empty_window(span: Span) -> Diagnostic {
    Diagnostic::error("E0404", "the window is empty")
        .primary(span, "its start is not before its end")
        .help("write `window = T0 .. T1` with T0 < T1")
}

/// `(start, until)`: the simulated time, in s.
fn e0402_window_outside(span: Span, (s, u): (f64, f64)) -> Diagnostic {
    Diagnostic::error("E0402", "the window reaches outside the simulated time")
        .primary(span, format!("the simulation runs from {s} s to {u} s"))
        .help("keep the window within the simulation's `start .. until`")
}

fn e0414_normalize_form(span: Span, pairs: &[Pair]) -> Diagnostic {
    Diagnostic::error("E0414", "`normalize` is `start` or a list of references")
        .primary(span, "expected `start` or `[REF1, REF2, ...]`")
        .help(format!("write `normalize = start` (each output by its largest |P| in the window at the start) or `normalize = [{}]`", reference_hint(pairs)))
}

fn e0401_reference_positive(label: &str, span: Span, v: f64, dim: Dim) -> Diagnostic {
    Diagnostic::error(
        "E0401",
        format!("the reference of `{label}` must be positive"),
    )
    .primary(span, format!("this is {}", show(v, dim)))
    .help("give the size of this output that counts as 1, such as its rated value")
}

/// An argument `n` that objective `f` (`peaks` or `integral`) does not take.
fn e0207_unknown_argument(f: &str, n: &ast::Ident) -> Diagnostic {
    let known: &[&str] = if f == "peaks" {
        &PEAKS_ARGS
    } else {
        &INTEGRAL_ARGS
    };
    let help = if f == "peaks" {
        "`peaks` takes outputs, `count = N`, `separation = T`, `window = T0 .. T1` and `normalize = ...`"
    } else if PEAKS_ARGS.contains(&n.name.as_str()) {
        "`integral` takes the whole window, not single peaks: give outputs, `window = T0 .. T1` and `normalize = ...`"
    } else {
        "`integral` takes outputs, `window = T0 .. T1` and `normalize = ...`"
    };
    Diagnostic::error(
        "E0207",
        format!(
            "unknown argument `{}` of `{f}`{}",
            n.name,
            crate::suggest::did_you_mean(&n.name, known.iter().copied())
        ),
    )
    .primary(n.span, format!("not an argument of `{f}`"))
    .help(help)
}

fn e0414_not_an_objective(span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        "an objective is the peaks or the integral of squared forces or torques",
    )
    .primary(span, "expected `peaks(...)` or `integral(...)`")
    .help("write `peaks(torque(safety)^2, count = 3, window = 0 s .. 1.5 s)` or `integral(torque(safety)^2, window = 0 s .. 1.5 s)`")
}
