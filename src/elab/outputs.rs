//! The outputs a file can name, `torque(safety)`, `force(b1, y)`, `speed(s1[2])`,
//! `current(m1)`: one catalogue that the reader of outputs below, the evaluator (which
//! refuses them as values) and the objectives and constraints (their units) all read. A new
//! output is one entry of [`OUTPUTS`] with its reader.

use super::symbols::DeclKind;
use super::wording::form;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;

/// What may follow the element in an output's call (at most one argument does).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum SecondArg {
    /// Nothing: `speed(n1)`.
    Nothing,
    /// The element of a shaft, from 1: `torque(s1, 2)` (a spring's torque takes none).
    ShaftElement,
    /// An axis, `x`, `y` or `z`: `displacement(b1, y)`.
    Axis,
    /// An axis, or nothing or `radial` for the radial magnitude: `force(b1)`, `force(b1, y)`.
    RadialOrAxis,
    /// A motor circuit, `stator`, `rotor` or `operating`: `current(m1, rotor)`.
    Circuit,
}

/// One output a file can name: `NAME(ELEMENT)` or `NAME(ELEMENT, SECOND)`.
pub(crate) struct OutputSpec {
    pub name: &'static str,
    /// The kinds of element it is of.
    pub of: &'static [DeclKind],
    /// The output of a node (speed, angle): it is also of generated nodes such as `s1[2]`.
    pub of_node: Option<fn(NodeId) -> Quantity>,
    pub second: SecondArg,
    /// The dimension of its values (the unit its probe reports).
    pub dim: Dim,
    /// What an element of another kind "has no".
    pub noun: &'static str,
    /// Which elements have it.
    pub doc: &'static str,
    /// The help when it is written as a number, if not the general one.
    pub as_value_help: Option<&'static str>,
    /// Its quantity, once the element is known to be of a kind in `of`.
    read: for<'a> fn(&mut Elab<'a>, &OutputCall<'a>) -> Option<Quantity>,
}

/// The catalogue, in the order messages list the outputs.
pub(crate) const OUTPUTS: &[OutputSpec] = &[TORQUE, FORCE, DISPLACEMENT, SPEED, ANGLE, CURRENT];

const TORQUE: OutputSpec = OutputSpec {
    name: "torque",
    of: &[DeclKind::Spring, DeclKind::Shaft, DeclKind::Motor],
    of_node: None,
    second: SecondArg::ShaftElement,
    dim: Dim::TORQUE,
    noun: "torque",
    doc: "torque(..) is of a spring-damper element, a shaft or a motor",
    as_value_help: None,
    read: |el, c| el.torque_output(c),
};

const FORCE: OutputSpec = OutputSpec {
    name: "force",
    of: &[DeclKind::Mesh, DeclKind::Spring, DeclKind::Bearing],
    of_node: None,
    second: SecondArg::RadialOrAxis,
    dim: Dim::FORCE,
    noun: "force",
    doc: "force(..) is of a mesh, a spring-damper element or a bearing",
    as_value_help: None,
    read: |el, c| el.force_output(c),
};

const DISPLACEMENT: OutputSpec = OutputSpec {
    name: "displacement",
    of: &[DeclKind::Spring, DeclKind::Bearing],
    of_node: None,
    second: SecondArg::Axis,
    dim: Dim::LENGTH,
    noun: "deflection",
    doc: "displacement(..) is of a spring-damper element or a bearing",
    as_value_help: None,
    read: |el, c| el.displacement_output(c),
};

const SPEED: OutputSpec = OutputSpec {
    name: "speed",
    of: &[DeclKind::Rigid, DeclKind::Node, DeclKind::Motor],
    of_node: Some(Quantity::Speed),
    second: SecondArg::Nothing,
    dim: Dim::ANGULAR_SPEED,
    noun: "speed",
    doc: "speed(..) and angle(..) are of a node or a motor",
    as_value_help: Some(
        "a fan-type load is written `fan = 40 kN*m at 7.8 rad/s`: torque T_n at speed \
         w_n, growing with the square of the speed",
    ),
    read: |el, c| el.node_output(c),
};

const ANGLE: OutputSpec = OutputSpec {
    name: "angle",
    of: &[DeclKind::Rigid, DeclKind::Node, DeclKind::Motor],
    of_node: Some(Quantity::Angle),
    second: SecondArg::Nothing,
    dim: Dim::ANGLE,
    noun: "angle",
    doc: "speed(..) and angle(..) are of a node or a motor",
    as_value_help: None,
    read: |el, c| el.node_output(c),
};

const CURRENT: OutputSpec = OutputSpec {
    name: "current",
    of: &[DeclKind::Motor],
    of_node: None,
    second: SecondArg::Circuit,
    dim: Dim::CURRENT,
    noun: "current",
    doc: "current(..) is of a motor",
    as_value_help: None,
    read: |el, c| el.current_output(c),
};

/// The objectives: calls of outputs that are neither values nor outputs themselves.
pub(crate) const OBJECTIVES: &[&str] = &["peaks", "integral"];

/// The output called `name`.
pub(crate) fn output_spec(name: &str) -> Option<&'static OutputSpec> {
    OUTPUTS.iter().find(|o| o.name == name)
}

/// The catalogue entry of a quantity.
fn spec_of(q: &Quantity) -> &'static OutputSpec {
    match q {
        Quantity::SpringTorque(_) | Quantity::ShaftTorque { .. } | Quantity::MotorTorque(_) => {
            &TORQUE
        }
        Quantity::MeshForce(_) | Quantity::SpringForce { .. } => &FORCE,
        Quantity::Displacement { .. } => &DISPLACEMENT,
        Quantity::Speed(_) => &SPEED,
        Quantity::Angle(_) => &ANGLE,
        Quantity::Current { .. } => &CURRENT,
    }
}

/// The dimension of an output's values (the unit its probe reports).
pub(crate) fn dimension(q: &Quantity) -> Dim {
    match q {
        // The language names translations only; a rotation's deflection is an angle.
        Quantity::Displacement { axis, .. } if axis.is_rotation() => Dim::ANGLE,
        _ => spec_of(q).dim,
    }
}

/// An output call whose element is of a kind the output is of.
struct OutputCall<'a> {
    spec: &'static OutputSpec,
    /// The element as written.
    target: String,
    kind: DeclKind,
    /// The element's index among those of its kind, if it was accepted.
    index: Option<usize>,
    second: Option<&'a ast::Expr>,
    /// The second argument as a word (`y`, `rotor`, `2`).
    word: Option<String>,
    /// `torque(s1, 2)`
    label: String,
    dofs: DofSet,
    /// The whole call.
    span: Span,
}

impl<'a> Elab<'a> {
    /// One named output: `torque(safety)`, `force(b1, y)`, `speed(n1)`.
    pub(crate) fn output(&mut self, e: &'a ast::Expr, dofs: DofSet) -> Option<Output> {
        let ast::ExprKind::Call { func, args } = &e.kind else {
            self.err(e0414_not_an_output(e));
            return None;
        };
        let Some(spec) = output_spec(&func.name) else {
            if OBJECTIVES.contains(&func.name.as_str()) {
                self.err(e0414_objective_out_of_place(
                    &func.name,
                    "an output",
                    e.span,
                ));
            } else {
                self.err(e0201_unknown_output(func));
            }
            return None;
        };
        let f = spec.name;
        let Some(first) = args.first() else {
            self.err(e0405_no_element(e.span, f));
            return None;
        };
        let ast::ExprKind::Name(path) = &first.value.kind else {
            self.err(e0414_not_an_element(first.value.span, f));
            return None;
        };
        let target = path.text();
        let second = args.get(1).map(|a| &a.value);
        let word = second.and_then(word_of);
        let label = match &word {
            Some(a) => format!("{f}({target}, {a})"),
            None => format!("{f}({target})"),
        };
        if args.len() > 2 {
            self.err(e0414_too_many_arguments(e.span, f));
            return None;
        }
        if let (SecondArg::Nothing, Some(extra)) = (spec.second, second) {
            self.err(e0414_takes_one_argument(extra.span, f));
            return None;
        }
        if path.index.is_some() {
            return self.generated_node_output(spec, path, label);
        }
        let Some(sym) = self.lookup(0, path) else {
            self.resolve(0, path, spec.of, &format!("the element of `{f}`"));
            return None;
        };
        self.names.mark_used(0, &sym.name.name);
        if !spec.of.contains(&sym.kind) {
            self.err(e0203_no_such_output(spec, path, sym.kind, sym.name.span));
            return None;
        }
        let call = OutputCall {
            spec,
            index: self.elements.element(&target).map(|x| x.1),
            target,
            kind: sym.kind,
            second,
            word,
            label,
            dofs,
            span: e.span,
        };
        let quantity = (spec.read)(self, &call)?;
        Some(Output {
            label: call.label,
            quantity,
        })
    }

    /// An output of a generated node: `s1[2]`, `p1.planet[1]`.
    fn generated_node_output(
        &mut self,
        spec: &OutputSpec,
        path: &'a ast::Path,
        label: String,
    ) -> Option<Output> {
        let n = self.node_of_path(path, 0, &format!("the node of `{}`", spec.name))?;
        let Some(of_node) = spec.of_node else {
            self.err(e0203_node_has_no(spec, path));
            return None;
        };
        Some(Output {
            label,
            quantity: of_node(n),
        })
    }

    fn torque_output(&mut self, c: &OutputCall<'a>) -> Option<Quantity> {
        let quantity = match c.kind {
            DeclKind::Spring => Quantity::SpringTorque(SpringId(c.index?)),
            DeclKind::Motor => Quantity::MotorTorque(MotorId(c.index?)),
            _ => {
                let shaft = c.index?;
                let element = self.shaft_element(c, shaft)?;
                Quantity::ShaftTorque {
                    shaft: ShaftId(shaft),
                    element,
                }
            }
        };
        if matches!(quantity, Quantity::SpringTorque(_)) && c.word.is_some() {
            self.err(e0414_spring_torque_takes_one(c.span, &c.target));
            return None;
        }
        Some(quantity)
    }

    /// The element of shaft `shaft` that `torque(SHAFT, N)` names; the only one if it has one.
    fn shaft_element(&mut self, c: &OutputCall<'a>, shaft: usize) -> Option<usize> {
        let n = self.m.shafts[shaft].elements;
        let Some(x) = c.second else {
            if n == 1 {
                return Some(1);
            }
            self.err(e0405_which_shaft_element(c.span, &c.target, n));
            return None;
        };
        let q = self.eval_dim(x, 0, Dim::NONE, "torque", "element")?;
        if q.v.fract() == 0.0 && q.v >= 1.0 && q.v <= n as f64 {
            return Some(q.v as usize);
        }
        self.err(e0402_no_such_shaft_element(x.span, &c.target, n));
        None
    }

    fn force_output(&mut self, c: &OutputCall<'a>) -> Option<Quantity> {
        if c.kind == DeclKind::Mesh {
            return Some(Quantity::MeshForce(MeshId(c.index?)));
        }
        let spring = SpringId(c.index?);
        let axis = self.spring_axis(c)?;
        Some(Quantity::SpringForce { spring, axis })
    }

    fn displacement_output(&mut self, c: &OutputCall<'a>) -> Option<Quantity> {
        let spring = SpringId(c.index?);
        let axis = self.spring_axis(c)?;
        Some(Quantity::Displacement {
            spring,
            axis: axis?,
        })
    }

    /// The axis of a spring's force or displacement (none: a force's radial magnitude), in
    /// a DOF set that has it.
    fn spring_axis(&mut self, c: &OutputCall<'a>) -> Option<Option<Axis>> {
        let radial = c.spec.second == SecondArg::RadialOrAxis;
        let axis = match c.word.as_deref() {
            None if radial => None,
            Some("radial") if radial => None,
            Some("x") => Some(Axis::Axial),
            Some("y") => Some(Axis::LateralY),
            Some("z") => Some(Axis::LateralZ),
            _ => {
                let at = c.second.map_or(c.span, |s| s.span);
                self.err(e0210_no_axis(at, c.spec.name, &c.target));
                return None;
            }
        };
        if c.dofs == DofSet::Torsional {
            self.err(e0417_needs_lateral(c.span, &c.label));
            return None;
        }
        Some(axis)
    }

    /// The speed or angle of a node, or of a motor's rotor.
    fn node_output(&mut self, c: &OutputCall<'a>) -> Option<Quantity> {
        let node = if c.kind == DeclKind::Motor {
            self.m.motors.get(c.index?)?.rotor
        } else {
            self.elements.node(&c.target)?
        };
        Some((c.spec.of_node?)(node))
    }

    fn current_output(&mut self, c: &OutputCall<'a>) -> Option<Quantity> {
        let motor = c.index?;
        let circuit = match c.word.as_deref() {
            None | Some("stator") => Circuit::Stator,
            Some("rotor") => Circuit::Rotor,
            Some("operating") if self.m.motors[motor].double.is_some() => Circuit::Operating,
            Some(other) => {
                let at = c.second.map_or(c.span, |s| s.span);
                self.err(e0210_no_circuit(at, &c.target, other));
                return None;
            }
        };
        Some(Quantity::Current {
            motor: MotorId(motor),
            circuit,
        })
    }
}

/// A second argument as a label shows it: a name or a number as written.
fn word_of(x: &ast::Expr) -> Option<String> {
    match &x.kind {
        ast::ExprKind::Name(p) => Some(p.text()),
        ast::ExprKind::Number { text, .. } => Some(text.clone()),
        _ => None,
    }
}

fn names() -> impl Iterator<Item = &'static str> {
    OUTPUTS.iter().map(|o| o.name)
}

fn e0414_not_an_output(e: &ast::Expr) -> Diagnostic {
    let calls: Vec<String> = names().map(|n| format!("{n}(..)")).collect();
    Diagnostic::error("E0414", format!("expected an output, found {}", form(e)))
        .primary(e.span, "expected e.g. `torque(safety)`")
        .help(format!("outputs are {}", calls.join(", ")))
}

/// `peaks(..)` or `integral(..)` where a number or an output is expected.
pub(crate) fn e0414_objective_out_of_place(name: &str, expected: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!("`{name}(...)` is an objective, not {expected}"),
    )
    .primary(span, "an objective of outputs over a run")
    .help("an objective follows `minimize` in an `optimize` block or `objective =` in a `sensitivity` block")
}

fn e0201_unknown_output(func: &ast::Ident) -> Diagnostic {
    let f = &func.name;
    Diagnostic::error(
        "E0201",
        format!(
            "unknown output `{f}`{}",
            crate::suggest::did_you_mean(f, names())
        ),
    )
    .primary(func.span, "not an output quantity")
    .help(format!(
        "the outputs are: {}",
        names().collect::<Vec<_>>().join(", ")
    ))
}

fn e0405_no_element(span: Span, f: &str) -> Diagnostic {
    Diagnostic::error("E0405", format!("`{f}` needs the element it is of"))
        .primary(span, "no element named")
        .help(format!("write `{f}(NAME)`"))
}

fn e0414_not_an_element(span: Span, f: &str) -> Diagnostic {
    Diagnostic::error("E0414", format!("`{f}` takes the name of an element"))
        .primary(span, "expected a name")
        .help(format!("write `{f}(NAME)`"))
}

fn e0414_too_many_arguments(span: Span, f: &str) -> Diagnostic {
    Diagnostic::error("E0414", format!("`{f}` takes at most two arguments"))
        .primary(span, "too many arguments")
        .help(format!("write `{f}(NAME)` or `{f}(NAME, ...)`"))
}

fn e0414_takes_one_argument(span: Span, f: &str) -> Diagnostic {
    Diagnostic::error("E0414", format!("`{f}` takes one argument"))
        .primary(span, "not an argument of this output")
        .help(format!(
            "write `{f}(NAME)` with the name of a node or a motor"
        ))
}

fn e0203_node_has_no(spec: &OutputSpec, path: &ast::Path) -> Diagnostic {
    let (f, target) = (spec.name, path.text());
    Diagnostic::error("E0203", format!("`{f}({target})`: `{target}` is a node"))
        .primary(path.span, format!("a node has no {f}"))
        .help(spec.doc)
}

fn e0203_no_such_output(
    spec: &OutputSpec,
    path: &ast::Path,
    kind: DeclKind,
    declared: Span,
) -> Diagnostic {
    let (f, target, what) = (spec.name, path.text(), spec.noun);
    Diagnostic::error(
        "E0203",
        format!(
            "`{f}({target})`: `{target}` is {}, which has no {what}",
            kind.article()
        ),
    )
    .primary(path.span, format!("has no {what}"))
    .secondary(declared, "declared here")
    .help(spec.doc)
}

fn e0405_which_shaft_element(span: Span, target: &str, n: usize) -> Diagnostic {
    Diagnostic::error(
        "E0405",
        format!("shaft `{target}` has {n} elements: which one?"),
    )
    .primary(span, "name the element")
    .help(format!(
        "write `torque({target}, 1)` ... `torque({target}, {n})`"
    ))
}

fn e0402_no_such_shaft_element(span: Span, target: &str, n: usize) -> Diagnostic {
    Diagnostic::error("E0402", format!("shaft `{target}` has elements 1 to {n}"))
        .primary(span, "no such element")
        .help(format!("choose an element from 1 to {n}"))
}

fn e0210_no_axis(span: Span, f: &str, target: &str) -> Diagnostic {
    Diagnostic::error("E0210", format!("`{f}` of `{target}` needs a direction"))
        .primary(span, "expected `x`, `y` or `z`")
        .help(format!("write `{f}({target}, y)`"))
}

fn e0417_needs_lateral(span: Span, label: &str) -> Diagnostic {
    Diagnostic::error(
        "E0417",
        format!("`{label}` needs lateral or axial coordinates"),
    )
    .primary(span, "the torsional DOF set has torsion only")
    .help("set `dofs = planar` or `dofs = spatial` for this analysis")
}

fn e0210_no_circuit(span: Span, target: &str, other: &str) -> Diagnostic {
    Diagnostic::error(
        "E0210",
        format!("motor `{target}` has no circuit `{other}`"),
    )
    .primary(span, "expected `stator`, `rotor` or `operating`")
    .help("`operating` is the second cage of a double-cage motor")
}

fn e0414_spring_torque_takes_one(span: Span, target: &str) -> Diagnostic {
    Diagnostic::error("E0414", format!("`torque({target})` takes one argument"))
        .primary(span, "a spring carries one torque")
        .help(format!("write `torque({target})`"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elab::{check, Options};
    use crate::source::SourceDb;

    /// The error codes of checking a drive of two rigid elements `a`, `b` joined by spring
    /// `s`, driven by motor `m` on `a`, with `extra` in the drive and `sim` in a simulation.
    fn codes(extra: &str, sim: &str) -> Vec<&'static str> {
        let text = format!(
            "import motors.*\ndrive d {{\n rigid a {{ inertia = 1 kg*m^2 {extra} }}\n \
             rigid b {{ inertia = 2 kg*m^2 }}\n spring s: a -- b {{ torsion = 1 kN*m/rad }}\n \
             motor m: sc15_400v {{ rotor = a }}\n}}\nsimulate r {{ until = 1 s {sim} }}\n"
        );
        let mut db = SourceDb::new();
        let id = db.add("t.drive", text);
        let c = check(&mut db, id, &Options::default());
        c.diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect()
    }

    #[test]
    fn the_catalogue_names_each_output_once_and_node_outputs_are_of_nodes() {
        let mut compared = 0;
        for (i, o) in OUTPUTS.iter().enumerate() {
            assert!(
                OUTPUTS[..i].iter().all(|p| p.name != o.name),
                "{} is listed twice",
                o.name
            );
            let of_nodes = o.of.contains(&DeclKind::Rigid) && o.of.contains(&DeclKind::Node);
            assert_eq!(o.of_node.is_some(), of_nodes, "{}", o.name);
            assert!(output_spec(o.name).is_some_and(|p| p.dim == o.dim));
            compared += 1;
        }
        assert_eq!(compared, 6);
    }

    #[test]
    fn a_sound_drive_checks_so_the_cases_below_test_their_outputs() {
        assert_eq!(codes("", ", outputs = [speed(a)]"), Vec::<&str>::new());
    }

    /// The evaluator refuses every output of the catalogue as a number (E0414).
    #[test]
    fn every_output_is_refused_as_a_value() {
        let mut compared = 0;
        for o in OUTPUTS {
            let got = codes(&format!(", mass = {}(s)", o.name), "");
            assert_eq!(got, vec!["E0414"], "{}", o.name);
            compared += 1;
        }
        assert_eq!(compared, OUTPUTS.len());
        assert!(compared > 0);
    }

    /// An output of a rigid element reads where the catalogue says it is of one, and is an
    /// E0203 elsewhere.
    #[test]
    fn outputs_of_a_rigid_element_follow_the_catalogue() {
        let mut compared = 0;
        for o in OUTPUTS {
            let got = codes("", &format!(", outputs = [{}(a)]", o.name));
            let want: Vec<&str> = if o.of.contains(&DeclKind::Rigid) {
                vec![]
            } else {
                vec!["E0203"]
            };
            assert_eq!(got, want, "{}", o.name);
            compared += 1;
        }
        assert!(compared == OUTPUTS.len() && compared > 0);
    }
}
