//! The `require` statements of an `optimize` block and its `verify` setting.

use super::props::Props;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast::{self, Relation};
use crate::units::Dim;

/// The measures a `require` statement may bound.
const MEASURES: &[&str] = &[
    "peak",
    "crossing",
    "final",
    "steady",
    "frequency",
    "frequencies",
];

fn e0430_bad_measure(span: Span, found: impl std::fmt::Display) -> Diagnostic {
    Diagnostic::error("E0430", format!("a constraint cannot measure {found}"))
        .primary(span, "expected a measure of the drive")
        .help(
            "write `peak(OUTPUT)`, `crossing(OUTPUT, LEVEL)`, `final(OUTPUT)`, `steady(OUTPUT)`, \
             `frequency(MODE)` or `frequencies`",
        )
}

fn e0430_wrong_arity(span: Span, func: &str, usage: &str) -> Diagnostic {
    Diagnostic::error("E0430", format!("`{func}` takes {usage}"))
        .primary(span, "not as `require` reads it")
        .help(format!("write `require {func}({usage}) <= LIMIT`"))
}

fn e0430_wrong_relation(span: Span, measure: &str, relation: &str, usage: &str) -> Diagnostic {
    Diagnostic::error(
        "E0430",
        format!("`{measure}` cannot be bounded by `{relation}`"),
    )
    .primary(span, "this relation")
    .help(usage.to_string())
}

fn e0431_unitless_limit(span: Span, label: &str, dim: Dim, found: Dim) -> Diagnostic {
    Diagnostic::error(
        "E0431",
        format!(
            "the limit of `{label}` is {}, the measure is {}",
            found.describe(),
            dim.describe()
        ),
    )
    .primary(span, format!("expected a value in {}", dim.unit_text()))
    .note("a limit carries the unit of what it limits, or is a percentage of the start's value")
    .help(format!(
        "write the limit with its unit ({}), or relative to the start's value: `<= 110 %`",
        dim.unit_text()
    ))
}

impl<'a> Elab<'a> {
    /// `verify = planar`: a DOF set fuller than the simulation's own.
    pub(super) fn verify_setting(
        &mut self,
        p: &mut Props<'a>,
        sim: Option<AnalysisId>,
    ) -> Option<Option<DofSet>> {
        let Some((_, value, _)) = p.find("verify") else {
            return Some(None);
        };
        let set = self.dofs_value(value)?;
        if let Some(Analysis::Simulate(s)) = sim.and_then(|i| self.m.analyses.get(i.0)) {
            if rank(set) <= rank(s.dofs) {
                self.err(e0432_verify_adds_nothing(set, s, value.span));
                return None;
            }
        }
        Some(Some(set))
    }

    /// The constraints of every `require` statement of `b`.
    pub(super) fn constraints(
        &mut self,
        b: &'a ast::Block,
        sim: Option<AnalysisId>,
    ) -> Option<Vec<Constraint>> {
        let dofs = match sim.and_then(|i| self.m.analyses.get(i.0)) {
            Some(Analysis::Simulate(s)) => s.dofs,
            _ => self.m.dofs,
        };
        let mut out = Vec::new();
        let mut ok = true;
        for e in Self::body_of(b) {
            if let ast::EntryKind::Require {
                measure,
                relation,
                relation_span,
                limit,
                ..
            } = &e.kind
            {
                match self.constraint(measure, *relation, *relation_span, limit, dofs) {
                    Some(c) => out.push(c),
                    None => ok = false,
                }
            }
        }
        ok.then_some(out)
    }

    fn constraint(
        &mut self,
        measure: &'a ast::Expr,
        relation: Relation,
        relation_span: Span,
        limit: &'a ast::Expr,
        dofs: DofSet,
    ) -> Option<Constraint> {
        let (m, dim, label) = self.measure(measure, dofs)?;
        let range = match &limit.kind {
            ast::ExprKind::Range(lo, hi) => Some((lo.as_ref(), hi.as_ref())),
            _ => None,
        };
        let name = match relation {
            Relation::AtMost => "<=",
            Relation::AtLeast => ">=",
            Relation::Outside => "outside",
            Relation::Within => "in",
        };
        if matches!(m, Measurement::Frequencies) && relation != Relation::Outside {
            self.err(e0430_wrong_relation(
                relation_span,
                "frequencies",
                name,
                "keep every natural frequency out of a band: `require frequencies outside 45 Hz .. 55 Hz`",
            ));
            return None;
        }
        let bound =
            self.constraint_bound((relation, relation_span, name), (limit, range), dim, &label)?;
        let relative = match &bound {
            Bound::AtMost(l) | Bound::AtLeast(l) => matches!(l, Limit::OfStart(_)),
            Bound::Outside(a, b) | Bound::Within(a, b) => {
                matches!(a, Limit::OfStart(_)) || matches!(b, Limit::OfStart(_))
            }
        };
        if relative && matches!(m, Measurement::Frequencies) {
            // Every mode has its own start value: a band in % of "the start" means none.
            self.err(e0431_relative_frequencies(limit.span));
            return None;
        }
        Some(Constraint {
            label,
            measure: m,
            bound,
            unit: dim.unit_text(),
        })
    }

    /// The bound of `require MEASURE RELATION LIMIT`: one limit for `<=` and `>=`, a band
    /// `LOWER .. UPPER` for `outside` and `in`.
    fn constraint_bound(
        &mut self,
        (relation, relation_span, name): (Relation, Span, &str),
        (limit, range): (&'a ast::Expr, Option<(&'a ast::Expr, &'a ast::Expr)>),
        dim: Dim,
        label: &str,
    ) -> Option<Bound> {
        match (relation, range) {
            (Relation::AtMost | Relation::AtLeast, None) => {
                let l = self.limit(limit, dim, label)?;
                Some(if relation == Relation::AtMost {
                    Bound::AtMost(l)
                } else {
                    Bound::AtLeast(l)
                })
            }
            (Relation::Outside | Relation::Within, Some((lo, hi))) => {
                let (l, h) = (self.limit(lo, dim, label), self.limit(hi, dim, label));
                let (l, h) = (l?, h?);
                if let (Limit::Value(a), Limit::Value(b)) | (Limit::OfStart(a), Limit::OfStart(b)) =
                    (l, h)
                {
                    if a >= b {
                        self.err(e0404_empty_band(label, limit.span));
                        return None;
                    }
                }
                Some(if relation == Relation::Outside {
                    Bound::Outside(l, h)
                } else {
                    Bound::Within(l, h)
                })
            }
            (Relation::AtMost | Relation::AtLeast, Some(_)) => {
                let usage = format!(
                    "`{name}` takes one limit; for a band write `require {label} in LOWER .. UPPER`"
                );
                self.err(e0430_wrong_relation(relation_span, label, name, &usage));
                None
            }
            (Relation::Outside | Relation::Within, None) => {
                let usage =
                    format!("`{name}` takes a band: `require {label} {name} LOWER .. UPPER`");
                self.err(e0430_wrong_relation(relation_span, label, name, &usage));
                None
            }
        }
    }

    /// The measure, its dimension and its label.
    fn measure(&mut self, e: &'a ast::Expr, dofs: DofSet) -> Option<(Measurement, Dim, String)> {
        let (func, args) = match &e.kind {
            ast::ExprKind::Name(p) if p.text() == "frequencies" => {
                return Some((
                    Measurement::Frequencies,
                    Dim::FREQUENCY,
                    "frequencies".into(),
                ));
            }
            ast::ExprKind::Call { func, args } => (func, args),
            _ => {
                self.err(e0430_bad_measure(e.span, super::wording::form(e)));
                return None;
            }
        };
        let f = func.name.as_str();
        match (f, args.as_slice()) {
            ("steady", [a]) if is_call(&a.value, "efficiency") => self.efficiency(&a.value),
            ("peak" | "final" | "steady", [a]) => self.measure_of_output(f, a, e.span, dofs),
            ("crossing", [a, level]) if level.name.is_none() => {
                let o = self.measured_output(f, a, dofs)?;
                let dim = super::outputs::dimension(&o.quantity);
                let q = self.eval_dim(&level.value, 0, dim, "`crossing`", "the level")?;
                let label = format!("crossing({}, {})", o.label, six_digits(q.v, dim));
                let m = Measurement::Crossing {
                    output: o,
                    level: q.v,
                };
                Some((m, Dim::TIME, label))
            }
            ("frequency", [a]) if a.name.is_none() => self.mode_frequency(a),
            ("peak" | "final" | "steady", _) => {
                self.err(e0430_wrong_arity(e.span, f, "one output"));
                None
            }
            ("crossing", _) => {
                self.err(e0430_wrong_arity(e.span, f, "an output and a level"));
                None
            }
            ("frequency", _) => {
                self.err(e0430_wrong_arity(e.span, f, "a mode number"));
                None
            }
            _ => {
                self.err(e0201_unknown_measure(func));
                None
            }
        }
    }

    /// The output a measure takes, written without a name.
    fn measured_output(&mut self, f: &str, a: &'a ast::Arg, dofs: DofSet) -> Option<Output> {
        if a.name.is_some() {
            self.err(e0430_wrong_arity(a.value.span, f, "an output"));
            return None;
        }
        self.output(&a.value, dofs)
    }

    /// `peak(OUTPUT)`, `final(OUTPUT)` or `steady(OUTPUT)`; `span` is the whole measure's.
    fn measure_of_output(
        &mut self,
        f: &str,
        a: &'a ast::Arg,
        span: Span,
        dofs: DofSet,
    ) -> Option<(Measurement, Dim, String)> {
        let o = self.measured_output(f, a, dofs)?;
        if f == "steady" && self.m.motors.is_empty() && self.elements.declared_motors() == 0 {
            self.err(e0433_steady_without_motor(span));
            return None;
        }
        let dim = super::outputs::dimension(&o.quantity);
        let label = format!("{f}({})", o.label);
        let m = match f {
            "peak" => Measurement::Peak(o),
            "final" => Measurement::Final(o),
            _ => Measurement::Steady(o),
        };
        Some((m, dim, label))
    }

    /// `frequency(MODE)`: a natural frequency by its number, from 1.
    fn mode_frequency(&mut self, a: &'a ast::Arg) -> Option<(Measurement, Dim, String)> {
        let q = self.eval_dim(&a.value, 0, Dim::NONE, "`frequency`", "the mode number")?;
        if q.v.fract() != 0.0 || !(1.0..=100_000.0).contains(&q.v) {
            self.err(e0430_mode_number(a.value.span, q.v));
            return None;
        }
        let mode = q.v as usize;
        Some((
            Measurement::Frequency { mode },
            Dim::FREQUENCY,
            format!("frequency({mode})"),
        ))
    }

    /// `steady(efficiency(MOTOR))`: a motor's efficiency at the operating point.
    fn efficiency(&mut self, call: &'a ast::Expr) -> Option<(Measurement, Dim, String)> {
        let ast::ExprKind::Call { args, .. } = &call.kind else {
            return None;
        };
        let name = match args.as_slice() {
            [a] if a.name.is_none() => match &a.value.kind {
                ast::ExprKind::Name(p) => p.text(),
                _ => String::new(),
            },
            _ => String::new(),
        };
        let Some(motor) = self.m.motors.iter().position(|m| m.name == name) else {
            let names: Vec<&str> = self.m.motors.iter().map(|m| m.name.as_str()).collect();
            self.err(e0430_not_a_motor(call.span, &names));
            return None;
        };
        Some((
            Measurement::SteadyEfficiency {
                motor: MotorId(motor),
            },
            Dim::NONE,
            format!("steady(efficiency({name}))"),
        ))
    }

    /// A limit in the measure's dimension, or a percentage of the start's value.
    fn limit(&mut self, e: &'a ast::Expr, dim: Dim, label: &str) -> Option<Limit> {
        let q = self.eval(e, 0)?;
        if !q.grad.is_empty() {
            self.err(e0411_dependent_limit(e.span));
            return None;
        }
        // For a plain-number measure a percentage is just a number, as for design bounds.
        if super::design::is_percent(e) && dim != Dim::NONE {
            if q.v <= 0.0 {
                self.err(e0430_relative_limit(e.span));
                return None;
            }
            return Some(Limit::OfStart(q.v));
        }
        if q.dim != dim {
            self.err(e0431_unitless_limit(e.span, label, dim, q.dim));
            return None;
        }
        Some(Limit::Value(q.v))
    }
}

/// A level as a label shows it: six significant digits and the SI unit.
fn six_digits(v: f64, dim: Dim) -> String {
    let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    format!("{r} {}", dim.unit_text()).trim_end().to_string()
}

fn is_call(e: &ast::Expr, name: &str) -> bool {
    matches!(&e.kind, ast::ExprKind::Call { func, .. } if func.name == name)
}

/// Torsional < planar < spatial.
fn rank(set: DofSet) -> u8 {
    match set {
        DofSet::Torsional => 0,
        DofSet::Planar => 1,
        DofSet::Spatial => 2,
    }
}

fn e0431_relative_frequencies(span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0431",
        "the band of `frequencies` cannot be a percentage of the start",
    )
    .primary(span, "every mode has its own start value")
    .help("give the band in Hz, such as `outside 45 Hz .. 55 Hz`, or bound one mode: `frequency(3) outside 90 % .. 110 %`")
}

fn e0404_empty_band(label: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0404", format!("the band of `{label}` is empty"))
        .primary(span, "its lower end is not below its upper")
        .help("write `LOWER .. UPPER` with LOWER < UPPER")
}

fn e0433_steady_without_motor(span: Span) -> Diagnostic {
    Diagnostic::error("E0433", "a steady operating point needs a motor")
        .primary(span, "the drive has no motor")
        .help("add a motor, or bound `final(...)` of the run instead")
}

fn e0430_mode_number(span: Span, v: f64) -> Diagnostic {
    Diagnostic::error("E0430", "a mode number is a whole number from 1")
        .primary(span, format!("this is {v}"))
        .help("modes are numbered from 1 as `drivec modes` lists them, rigid-body modes included")
}

fn e0201_unknown_measure(func: &ast::Ident) -> Diagnostic {
    let f = func.name.as_str();
    Diagnostic::error(
        "E0201",
        format!(
            "unknown measure `{f}`{}",
            crate::suggest::did_you_mean(f, MEASURES.iter().copied())
        ),
    )
    .primary(func.span, "not a measure a constraint can bound")
    .help(if f == "efficiency" {
        "an efficiency is that of the steady operating point: write \
         `steady(efficiency(MOTOR))`"
            .to_string()
    } else {
        format!(
            "the measures are: {}, and steady(efficiency(MOTOR))",
            MEASURES.join(", ")
        )
    })
}

/// `motors`: the drive's motors.
fn e0430_not_a_motor(span: Span, motors: &[&str]) -> Diagnostic {
    Diagnostic::error("E0430", "`efficiency` takes the name of a motor")
        .primary(span, "not a motor of the drive")
        .help(if motors.is_empty() {
            "the drive has no motor".to_string()
        } else {
            format!(
                "write `steady(efficiency(NAME))` with one of: {}",
                motors.join(", ")
            )
        })
}

fn e0411_dependent_limit(span: Span) -> Diagnostic {
    Diagnostic::error("E0411", "a limit cannot depend on a design variable")
        .primary(span, "must be a constant")
        .help("give the limit as a constant value, or relative to the start in `%`")
}

fn e0430_relative_limit(span: Span) -> Diagnostic {
    Diagnostic::error("E0430", "a limit relative to the start must be positive")
        .primary(span, "a percentage of the start's value")
        .help("write e.g. `<= 110 %` for at most 10 % above the start")
}

/// `verify = set` on simulation `sim`, whose DOF set is as full already.
fn e0432_verify_adds_nothing(set: DofSet, sim: &Simulate, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0432",
        format!(
            "`verify = {}` does not add to simulation `{}`, which is {} already",
            set.name(),
            sim.name,
            sim.dofs.name()
        ),
    )
    .primary(span, "verification needs a fuller DOF set")
    .note("the optimization runs on the simulation's DOF set; verification simulates the start and the optimum again on the complete model")
    .help("write `verify = planar` or `verify = spatial` for a torsional simulation")
}
