//! The drive's elements in order, and the nodes, rigid elements (5.1) and Rayleigh damping
//! (5.14); springs, shafts and gears have modules of their own.

use super::props::{key, Got, Key, Props};
use super::values::Check;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;

const RIGID_KEYS: &[Key] = &[
    key(
        "inertia",
        "the polar moment of inertia about the shaft axis, in kg*m^2",
    ),
    key("mass", "the mass, in kg"),
    key(
        "inertia_y",
        "the moment of inertia about the lateral y axis, in kg*m^2",
    ),
    key(
        "inertia_z",
        "the moment of inertia about the lateral z axis, in kg*m^2",
    ),
    key(
        "position",
        "the position (x, y, z) in the global frame, in m",
    ),
    key(
        "orientation",
        "rotations (about x, y, z) of the principal axes, as angles",
    ),
];
const NODE_KEYS: &[Key] = &[key(
    "position",
    "the position (x, y, z) in the global frame, in m",
)];

const RAYLEIGH_KEYS: &[Key] = &[
    key("alpha", "the mass-proportional factor in 1/s"),
    key("beta", "the stiffness-proportional factor in s"),
];

/// A block of the drive: an element's declaration.
pub(crate) type Blk<'a> = &'a ast::Block;

/// How the elements of some kinds are lowered.
struct Lowering {
    /// The block kinds, lowered together in source order.
    kinds: &'static [&'static str],
    read: for<'b> fn(&mut Elab<'b>, Blk<'b>),
    /// An error in the element's lowering taints it (see [`Elab::lower_drive`]).
    taints: bool,
}

/// The element kinds in the order they are lowered: nodes before the elements between
/// them, gears before their meshes, motors and loads last. A new element kind is one entry
/// (and a kind in `symbols.rs`).
const LOWERINGS: &[Lowering] = &[
    Lowering {
        kinds: &["rigid"],
        read: |e, b| e.rigid(b),
        taints: false,
    },
    Lowering {
        kinds: &["node"],
        read: |e, b| e.plain_node(b),
        taints: false,
    },
    Lowering {
        kinds: &["shaft"],
        read: |e, b| e.shaft(b),
        taints: true,
    },
    Lowering {
        kinds: &["spring", "bearing"],
        read: |e, b| e.spring(b),
        taints: true,
    },
    Lowering {
        kinds: &["gear"],
        read: |e, b| e.gear(b),
        taints: true,
    },
    Lowering {
        kinds: &["mesh"],
        read: |e, b| e.mesh(b),
        taints: true,
    },
    Lowering {
        kinds: &["planetary"],
        read: |e, b| e.planetary(b),
        taints: true,
    },
    Lowering {
        kinds: &["motor"],
        read: |e, b| e.motor(b),
        taints: false,
    },
    Lowering {
        kinds: &["load"],
        read: |e, b| e.load(b),
        taints: false,
    },
];

impl<'a> Elab<'a> {
    pub(crate) fn lower_drive(&mut self, body: &'a [ast::Entry]) {
        let blocks: Vec<Blk<'a>> = body
            .iter()
            .filter_map(|e| match &e.kind {
                ast::EntryKind::Block(b) => Some(b),
                _ => None,
            })
            .collect();
        let of = |kinds: &[&str]| -> Vec<Blk<'a>> {
            blocks
                .iter()
                .copied()
                .filter(|b| kinds.contains(&b.kind.name.as_str()))
                .collect()
        };
        // Nodes in source order, so that coordinates and plots follow the file.
        for b in of(&["rigid", "node"]) {
            self.declare_node(b);
        }
        for lowering in LOWERINGS {
            for b in of(lowering.kinds) {
                if !lowering.taints {
                    (lowering.read)(self, b);
                    continue;
                }
                // An element whose lowering reported an error is "tainted": the shape checks
                // treat it as linking its ends in every DOF set, so its error has no
                // follow-ons.
                let before = (self.cx.sink.error_count(), self.cx.silent_failures);
                (lowering.read)(self, b);
                if (self.cx.sink.error_count(), self.cx.silent_failures) != before {
                    self.elements.taint(Self::name_of(b));
                }
            }
        }
        let damping: Vec<Blk<'a>> = of(&["damping"]);
        for (i, b) in damping.iter().enumerate() {
            if i > 0 {
                self.err(e0208_damping_twice(b.kind.span, damping[0].kind.span));
                continue;
            }
            self.rayleigh(b);
        }
    }

    pub(crate) fn name_of(b: &ast::Block) -> String {
        b.name.as_ref().map_or(String::new(), |n| n.name.clone())
    }

    pub(crate) fn owner(b: &ast::Block) -> String {
        format!("{} `{}`", b.kind.name, Self::name_of(b))
    }

    pub(crate) fn body_of(b: &'a ast::Block) -> &'a [ast::Entry] {
        b.body.as_deref().unwrap_or(&[])
    }

    pub(crate) fn block_props(
        &mut self,
        b: &'a ast::Block,
        keys: &'static [Key],
        sections: &[&str],
    ) -> Props<'a> {
        let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
        self.props(
            Self::owner(b),
            Self::name_of(b),
            span,
            &[(Self::body_of(b), 0)],
            keys,
            sections,
        )
    }

    /// Registers a generated or declared node and returns its id.
    pub(crate) fn add_node(&mut self, name: String, origin: NodeOrigin, span: Span) -> NodeId {
        let id = NodeId(self.m.nodes.len());
        self.elements.name_node(name.clone(), id, span);
        self.m.nodes.push(Node {
            name,
            origin,
            position: None,
            direction: Sense::Open,
            spin: None,
        });
        id
    }

    pub(crate) fn declare_node(&mut self, b: Blk<'a>) {
        let Some(n) = &b.name else { return };
        if self.elements.node(&n.name).is_some() || n.name == "ground" || n.name == "pi" {
            return;
        }
        let origin = if b.kind.name == "rigid" {
            NodeOrigin::Rigid(RigidId::UNREAD)
        } else {
            NodeOrigin::Declared
        };
        self.add_node(n.name.clone(), origin, n.span);
    }

    /// The node of `kind NAME on NODE`: `Err` (reported) without the `on` header, `Ok(None)`
    /// when the node does not resolve (reported too). `verb` ends "must say which node it ...".
    pub(crate) fn attached(
        &mut self,
        b: &'a ast::Block,
        verb: &str,
        shape: &str,
    ) -> Result<Option<NodeId>, ()> {
        match &b.header {
            Some(ast::Header::On(n)) => {
                let role = format!("the node of {}", Self::owner(b));
                Ok(self.node_of_path(n, 0, &role))
            }
            _ => {
                self.err(e0414_no_node(b, verb, shape));
                Err(())
            }
        }
    }

    /// Reports an element whose two ends are the same node (E0413); true if so.
    pub(crate) fn self_loop(
        &mut self,
        b: &ast::Block,
        a: Option<NodeId>,
        c: Option<NodeId>,
        x: &ast::Path,
        y: &ast::Path,
        help: &str,
    ) -> bool {
        if a.is_none() || a != c {
            return false;
        }
        self.err(e0413_self_loop(b, x, y, help));
        true
    }

    pub(crate) fn need_body(&mut self, b: &ast::Block) -> bool {
        if b.body.is_some() {
            return true;
        }
        self.err(e0414_no_body(b));
        false
    }

    pub(crate) fn no_header(&mut self, b: &ast::Block, shape: &str) -> bool {
        if b.header.is_none() {
            return true;
        }
        self.err(e0414_header(b, shape));
        false
    }

    fn rigid(&mut self, b: Blk<'a>) {
        if !self.need_body(b) || !self.no_header(b, "rigid NAME { inertia = ... }") {
            return;
        }
        let Some(node) = b.name.as_ref().and_then(|n| self.elements.node(&n.name)) else {
            return;
        };
        let mut p = self.block_props(b, RIGID_KEYS, &[]);
        let inertia = self.num(&mut p, "inertia", Dim::INERTIA, Check::Positive);
        let inertia = p.req("inertia", inertia);
        let mass = self.num(&mut p, "mass", Dim::MASS, Check::Positive);
        let iy = self.num(&mut p, "inertia_y", Dim::INERTIA, Check::Positive);
        let iz = self.num(&mut p, "inertia_z", Dim::INERTIA, Check::Positive);
        let position = self.vec3(&mut p, "position", Dim::LENGTH).ok();
        let orientation = self.vec3(&mut p, "orientation", Dim::ANGLE).ok();
        if self.needs(DofSet::Planar) && mass.is_absent() {
            p.need("mass");
        }
        if self.needs(DofSet::Spatial) {
            if iy.is_absent() {
                p.need("inertia_y");
            }
            if iz.is_absent() {
                p.need("inertia_z");
            }
        }
        let dofs_note = self.dofs_note(&p);
        self.finish_with(p, dofs_note);
        let Some(inertia) = inertia else { return };
        let idx = self.m.rigids.len();
        self.m.nodes[node.0].origin = NodeOrigin::Rigid(RigidId(idx));
        self.m.nodes[node.0].position = position;
        self.m.rigids.push(Rigid {
            name: Self::name_of(b),
            node,
            mass: mass.ok(),
            inertia,
            inertia_y: iy.ok(),
            inertia_z: iz.ok(),
            orientation,
        });
    }

    /// True if some analysis (or the drive) uses a DOF set at least as rich as `d`.
    pub(crate) fn needs(&self, d: DofSet) -> bool {
        self.elements.needs(d)
    }

    pub(crate) fn dofs_note(&self, p: &Props<'a>) -> Option<String> {
        let needs_dof = p
            .missing
            .iter()
            .any(|m| matches!(*m, "mass" | "inertia_y" | "inertia_z"));
        if !needs_dof {
            return None;
        }
        let richest = *self.elements.dof_sets().last()?;
        let why = self.elements.dofs_why(richest);
        let them = if p.missing.len() == 1 { "it" } else { "them" };
        Some(format!(
            "the {} DOF set asked for by {why} needs {them}",
            richest.name()
        ))
    }

    fn plain_node(&mut self, b: Blk<'a>) {
        if !self.no_header(b, "node NAME { position = (...) }") {
            return;
        }
        let Some(node) = b.name.as_ref().and_then(|n| self.elements.node(&n.name)) else {
            return;
        };
        let mut p = self.block_props(b, NODE_KEYS, &[]);
        let position = self.vec3(&mut p, "position", Dim::LENGTH).ok();
        self.finish(p);
        self.m.nodes[node.0].position = position;
    }

    /// The two ends of `: a -- b`; `b` may be `ground` when `ground_ok`.
    pub(crate) fn connection(
        &mut self,
        b: &'a ast::Block,
        shape: &str,
    ) -> Option<(&'a ast::Path, &'a ast::Path)> {
        match &b.header {
            Some(ast::Header::Connect(x, y)) => Some((x, y)),
            _ => {
                self.err(e0414_no_connection(b, shape));
                None
            }
        }
    }

    fn rayleigh(&mut self, b: Blk<'a>) {
        if b.name.as_ref().map(|n| n.name.as_str()) != Some("rayleigh") {
            self.err(e0206_damping_kind(b));
            return;
        }
        if !self.need_body(b) {
            return;
        }
        let mut p = self.block_props(b, RAYLEIGH_KEYS, &[]);
        p.path = "rayleigh".to_string();
        let alpha = self.num(&mut p, "alpha", Dim::FREQUENCY, Check::NonNegative);
        let beta = self.num(&mut p, "beta", Dim::TIME, Check::NonNegative);
        if alpha.is_absent() && beta.is_absent() {
            p.need("alpha");
            p.need("beta");
        }
        let bad = matches!(alpha, Got::Bad) || matches!(beta, Got::Bad);
        self.finish(p);
        if bad {
            return;
        }
        self.m.damping = Some(Rayleigh {
            alpha: alpha.ok().unwrap_or(Param::constant(0.0)),
            beta: beta.ok().unwrap_or(Param::constant(0.0)),
        });
    }
}

impl<'a> Elab<'a> {
    /// The block of a drive element, by name.
    pub(crate) fn element_block(&self, name: &str) -> Option<&'a ast::Block> {
        self.names.declared(name)?.block()
    }

    /// Where an element of the drive is declared.
    pub(crate) fn name_span(&self, name: &str) -> Span {
        self.names
            .declared(name)
            .map_or_else(|| Span::new(self.cx.mods[0].source, 0, 0), |s| s.name.span)
    }

    /// Where the value of `key` is written in the block of drive element `name`, or in its
    /// section `section` (`supply`, `planets`).
    pub(crate) fn value_span(&self, name: &str, section: Option<&str>, key: &str) -> Option<Span> {
        let block = self.element_block(name)?;
        let body = match section {
            None => Self::body_of(block),
            Some(sec) => Self::body_of(section_of(block, sec)?),
        };
        value_in(body, key)
    }
}

/// The value of `key = value` among `entries`.
pub(crate) fn value_in(entries: &[ast::Entry], key: &str) -> Option<Span> {
    entries.iter().find_map(|e| match &e.kind {
        ast::EntryKind::Property { key: k, value } if k.name == key => Some(value.span),
        _ => None,
    })
}

/// The first section `kind { ... }` of a block.
pub(crate) fn section_of<'b>(block: &'b ast::Block, kind: &str) -> Option<&'b ast::Block> {
    block.body.iter().flatten().find_map(|e| match &e.kind {
        ast::EntryKind::Block(s) if s.kind.name == kind => Some(s),
        _ => None,
    })
}

pub(crate) fn add_grad(grad: &mut Vec<(DesignId, f64)>, id: DesignId, g: f64) {
    match grad.iter_mut().find(|(d, _)| *d == id) {
        Some(e) => e.1 += g,
        None => {
            grad.push((id, g));
            grad.sort_by_key(|(d, _)| *d);
        }
    }
}

/// Where a block is named, or its kind when it has no name.
fn named_at(b: &ast::Block) -> Span {
    b.name.as_ref().map_or(b.kind.span, |n| n.span)
}

fn e0208_damping_twice(second: Span, first: Span) -> Diagnostic {
    Diagnostic::error("E0208", "the drive has two `damping` blocks")
        .primary(second, "a second damping block")
        .secondary(first, "the first is here")
        .help("merge them into one `damping rayleigh { alpha = ..., beta = ... }`")
}

/// `verb` ends "must say which node it ..."; `shape` is the declaration as it should read.
fn e0414_no_node(b: &ast::Block, verb: &str, shape: &str) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!("{} must say which node it {verb}", Elab::owner(b)),
    )
    .primary(named_at(b), "expected `on NODE`")
    .help(format!("write `{shape}`"))
}

fn e0413_self_loop(b: &ast::Block, x: &ast::Path, y: &ast::Path, help: &str) -> Diagnostic {
    Diagnostic::error(
        "E0413",
        format!("{} connects `{}` to itself", Elab::owner(b), x.text()),
    )
    .primary(x.span.to(y.span), "both ends are the same node")
    .help(help)
}

fn e0414_no_body(b: &ast::Block) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!("{} needs a body `{{ ... }}`", Elab::owner(b)),
    )
    .primary(b.kind.span.to(named_at(b)), "no body")
    .help(format!(
        "write `{} {} {{ ... }}` with its parameters",
        b.kind.name,
        Elab::name_of(b)
    ))
}

fn e0414_header(b: &ast::Block, shape: &str) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!("{} takes no `:`, `on` or count", Elab::owner(b)),
    )
    .primary(b.kind.span, "unexpected header")
    .help(format!("write `{shape}`"))
}

fn e0414_no_connection(b: &ast::Block, shape: &str) -> Diagnostic {
    Diagnostic::error(
        "E0414",
        format!("{} must say what it connects", Elab::owner(b)),
    )
    .primary(named_at(b), "expected `: a -- b`")
    .help(format!("write `{shape}`"))
}

fn e0206_damping_kind(b: &ast::Block) -> Diagnostic {
    Diagnostic::error("E0206", "unknown kind of damping")
        .primary(named_at(b), "expected `rayleigh`")
        .help("write `damping rayleigh { alpha = ... 1/s, beta = ... s }`")
}
