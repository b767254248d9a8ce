//! The shape of the drive: is every part connected to the motor, does every node have
//! inertia, and which way does each node turn when the motor drives the train.

use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;

/// An edge between nodes, and the DOF sets it couples in.
struct Edge {
    a: NodeId,
    b: NodeId,
    sets: [bool; 3],
}

impl Elab<'_> {
    /// The shape checks. They reason about the whole drive, so they are skipped after a
    /// syntax error (an unparsed entry may be the missing link) and read the links of
    /// elements that were rejected for their values, to report no follow-on errors.
    pub(crate) fn topology(&mut self) {
        let mut edges = self.edges();
        let (rejected, complete) = self.rejected_links();
        let any_rejected = !rejected.is_empty() || !complete;
        edges.extend(rejected);
        self.massless_nodes();
        if self.cx.syntax_errors {
            return;
        }
        let motors_ok = self.m.motors.len() == self.elements.declared_motors();
        let kinematics = self.kinematics();
        if motors_ok && complete {
            self.connectivity(&edges);
            if !any_rejected {
                self.load_directions();
            }
        }
        self.steady_needs_one_motion(&kinematics);
        if !any_rejected {
            self.orphan_gears();
        }
    }

    /// Links of springs, shafts, meshes and planetary sets that were declared but rejected,
    /// as far as their nodes resolve; they couple in every DOF set and fix no sense of turning.
    /// Also says whether every rejected link could be placed: if not, the connection checks
    /// would guess, and are skipped.
    fn rejected_links(&self) -> (Vec<Edge>, bool) {
        let mut out = Vec::new();
        let mut complete = true;
        let node = |p: &ast::Path| self.elements.node(&p.text());
        let gear_node = |p: &ast::Path| -> Option<NodeId> {
            if let Some(g) = self.elements.gear(&p.text()) {
                return Some(self.elements.gear_at(g).node);
            }
            if let Some(n) = node(p) {
                return Some(n);
            }
            let sym = self.names.declared(&p.text())?;
            match &sym.block()?.header {
                Some(ast::Header::On(n)) => node(n),
                _ => None,
            }
        };
        for e in self.cx.drive_body {
            let ast::EntryKind::Block(b) = &e.kind else {
                continue;
            };
            let name = b.name.as_ref().map_or("", |n| n.name.as_str());
            if self.elements.element(name).is_some() && !self.elements.is_tainted(name) {
                continue;
            }
            let mut link = |a: Option<NodeId>, c: Option<NodeId>| match (a, c) {
                (Some(a), Some(c)) => out.push(Edge {
                    a,
                    b: c,
                    sets: [true; 3],
                }),
                _ => complete = false,
            };
            match (b.kind.name.as_str(), &b.header) {
                ("spring" | "shaft", Some(ast::Header::Connect(_, y))) if y.text() == "ground" => {}
                ("spring" | "shaft", Some(ast::Header::Connect(x, y))) => link(node(x), node(y)),
                ("mesh", Some(ast::Header::Connect(x, y))) => link(gear_node(x), gear_node(y)),
                ("spring" | "shaft" | "mesh", _) => complete = false,
                // An element of an unknown kind still shows what the user meant to connect.
                (k, Some(ast::Header::Connect(x, y)))
                    if !super::symbols::DRIVE_KINDS.contains(&k) && y.text() != "ground" =>
                {
                    link(node(x), node(y))
                }
                ("planetary", _) => {
                    let nodes: Vec<NodeId> = b
                        .body
                        .iter()
                        .flatten()
                        .filter_map(|e| match &e.kind {
                            ast::EntryKind::Block(s) => match &s.header {
                                Some(ast::Header::On(n)) => node(n),
                                _ => None,
                            },
                            _ => None,
                        })
                        .collect();
                    for w in nodes.windows(2) {
                        link(Some(w[0]), Some(w[1]));
                    }
                }
                _ => {}
            }
        }
        (out, complete)
    }

    fn edges(&self) -> Vec<Edge> {
        let m = &self.m;
        let mut e = Vec::new();
        for s in &m.springs {
            let Some(b) = s.b else { continue };
            if self.elements.is_tainted(&s.name) {
                continue;
            }
            let mut sets = [false; 3];
            for (i, d) in DofSet::ALL.iter().enumerate() {
                sets[i] = d
                    .axes()
                    .iter()
                    .any(|ax| s.stiffness[ax.index()].is_some() || s.damping[ax.index()].is_some());
            }
            e.push(Edge { a: s.a, b, sets });
        }
        for sh in &m.shafts {
            for w in sh.nodes.windows(2) {
                e.push(Edge {
                    a: w[0],
                    b: w[1],
                    sets: [true; 3],
                });
            }
        }
        for me in &m.meshes {
            e.push(Edge {
                a: self.elements.gear_at(me.a).node,
                b: self.elements.gear_at(me.b).node,
                sets: [true; 3],
            });
        }
        for p in &m.planetaries {
            for pl in &p.planets {
                e.push(Edge {
                    a: p.sun,
                    b: pl.node,
                    sets: [true; 3],
                });
                e.push(Edge {
                    a: pl.node,
                    b: p.carrier,
                    sets: [true; 3],
                });
                if let Ring::OnNode(r) = p.ring {
                    e.push(Edge {
                        a: r,
                        b: pl.node,
                        sets: [true; 3],
                    });
                }
            }
        }
        e
    }

    fn massless_nodes(&mut self) {
        let mut on_shaft = vec![false; self.m.nodes.len()];
        for s in &self.m.shafts {
            for n in &s.nodes {
                on_shaft[n.0] = true;
            }
        }
        let massless: Vec<bool> = self
            .m
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                n.origin == NodeOrigin::Declared
                    && !on_shaft[i]
                    && !self.elements.is_shaft_end(&n.name)
            })
            .collect();
        let held = self.rigidly_meshed_to_inertia(&massless);
        for (i, n) in self.m.nodes.iter().enumerate() {
            if massless[i] && !held[i] {
                self.cx
                    .sink
                    .push(e0409_massless(&n.name, self.elements.node_span(NodeId(i))));
            }
        }
    }

    /// The massless nodes that need no inertia of their own: in a drive analysed in the
    /// torsional set alone, a rigid mesh eliminates one of its gears' rotations, so the two
    /// turn as one coordinate with the inertia of both. A group of nodes that rigid meshes tie
    /// together needs inertia on one of them; in the planar and spatial sets every node's
    /// translations still need its own.
    fn rigidly_meshed_to_inertia(&self, massless: &[bool]) -> Vec<bool> {
        let n = massless.len();
        let torsional_only = self
            .elements
            .dof_sets()
            .iter()
            .all(|d| *d == DofSet::Torsional);
        if !torsional_only {
            return vec![false; n];
        }
        let mut group: Vec<usize> = (0..n).collect();
        fn root(group: &mut [usize], mut x: usize) -> usize {
            while group[x] != x {
                group[x] = group[group[x]];
                x = group[x];
            }
            x
        }
        let mut rigid = vec![false; n];
        for me in self.m.meshes.iter().filter(|me| me.rigid) {
            let (a, b) = (
                self.elements.gear_at(me.a).node.0,
                self.elements.gear_at(me.b).node.0,
            );
            rigid[a] = true;
            rigid[b] = true;
            let (ra, rb) = (root(&mut group, a), root(&mut group, b));
            group[ra] = rb;
        }
        let mut has_inertia = vec![false; n];
        for (i, &m) in massless.iter().enumerate() {
            if !m {
                let r = root(&mut group, i);
                has_inertia[r] = true;
            }
        }
        (0..n)
            .map(|i| rigid[i] && has_inertia[root(&mut group, i)])
            .collect()
    }

    fn connectivity(&mut self, edges: &[Edge]) {
        let n = self.m.nodes.len();
        if n == 0 {
            return;
        }
        let sets: Vec<DofSet> = self.elements.dof_sets().to_vec();
        let mut reported = vec![false; n];
        for d in sets {
            let si = DofSet::ALL.iter().position(|x| *x == d).unwrap_or(0);
            let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
            for e in edges.iter().filter(|e| e.sets[si]) {
                adj[e.a.0].push(e.b.0);
                adj[e.b.0].push(e.a.0);
            }
            let mut comp = vec![usize::MAX; n];
            let mut count = 0;
            for start in 0..n {
                if comp[start] != usize::MAX {
                    continue;
                }
                let mut stack = vec![start];
                comp[start] = count;
                while let Some(x) = stack.pop() {
                    for &other in &adj[x] {
                        if comp[other] == usize::MAX {
                            comp[other] = count;
                            stack.push(other);
                        }
                    }
                }
                count += 1;
            }
            if count <= 1 {
                continue;
            }
            let driven: Vec<usize> = self.m.motors.iter().map(|m| comp[m.rotor.0]).collect();
            if driven.is_empty() {
                if !reported[0] {
                    reported[0] = true;
                    let span = self.elements.node_span(NodeId(0));
                    self.warn(w0403_falls_apart(span, count, d));
                }
                continue;
            }
            let motor_name = self.m.motors[0].name.clone();
            for c in 0..count {
                if driven.contains(&c) {
                    continue;
                }
                let members: Vec<usize> = (0..n).filter(|&i| comp[i] == c).collect();
                if members.iter().any(|&i| reported[i]) {
                    continue;
                }
                for &i in &members {
                    reported[i] = true;
                    self.elements.disconnect(NodeId(i));
                }
                let first = members[0];
                let names: Vec<String> = members
                    .iter()
                    .map(|&i| format!("`{}`", self.m.nodes[i].name))
                    .collect();
                let span: Span = self.elements.node_span(NodeId(first));
                let why = (d != DofSet::Torsional).then(|| self.elements.dofs_why(d));
                let part = (self.m.nodes[first].name.as_str(), &names[..]);
                let diag = e0406_not_connected(part, &motor_name, (d, why), span);
                self.err(diag);
            }
        }
    }

    fn load_directions(&mut self) {
        for i in 0..self.m.loads.len() {
            let l = &self.m.loads[i];
            if !l.direction.is_open() {
                continue;
            }
            let d = self.m.nodes[l.node.0].direction;
            if self.elements.is_disconnected(l.node) {
                continue;
            }
            let needs = l.torque.is_some()
                || !l.table.is_empty()
                || l.steps
                    .iter()
                    .any(|s| matches!(s, LoadStep::Absolute { .. }));
            if d.is_open() && needs {
                let span = self
                    .names
                    .declared(&l.name)
                    .map_or(self.elements.node_span(l.node), |s| s.name.span);
                let node = self.m.nodes[l.node.0].name.clone();
                self.err(e0415_open_direction(&node, &l.name, span));
            }
            self.m.loads[i].direction = d;
        }
    }

    fn orphan_gears(&mut self) {
        let gears = self.elements.gears();
        let mut meshed = vec![false; gears.len()];
        for me in &self.m.meshes {
            meshed[me.a.0] = true;
            meshed[me.b.0] = true;
        }
        for (i, g) in gears.iter().enumerate() {
            if !meshed[i] {
                let span = self.names.declared(&g.name).map(|s| s.name.span);
                if let Some(span) = span {
                    self.cx.sink.push(w0404_orphan_gear(&g.name, span));
                }
            }
        }
    }
}

fn e0409_massless(node: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0409", format!("node `{node}` has no inertia"))
        .primary(span, "no rigid element and no shaft gives it mass")
        .note("a massless node makes the mass matrix singular (in the torsional set a rigid mesh to a part with inertia is enough)")
        .help(format!(
            "make it a rigid element (`rigid {node} {{ inertia = ... }}`), or attach a shaft to it"
        ))
}

fn w0403_falls_apart(span: Span, parts: usize, d: DofSet) -> Diagnostic {
    Diagnostic::warning(
        "W0403",
        format!(
            "the drive falls apart into {parts} unconnected parts ({} DOF set)",
            d.name()
        ),
    )
    .primary(span, "this node's part is one of them")
    .help("connect the parts with springs, shafts or meshes, or model them as separate drives")
}

/// The part of the drive that holds `first` and the nodes `names` (quoted), not connected
/// to motor `motor` in DOF set `d`, which `why` asks for (when not the torsional one).
fn e0406_not_connected(
    (first, names): (&str, &[String]),
    motor: &str,
    (d, why): (DofSet, Option<String>),
    span: Span,
) -> Diagnostic {
    let mut diag = Diagnostic::error(
        "E0406",
        format!(
            "`{first}` is not connected to motor `{motor}` in the {} DOF set",
            d.name()
        ),
    )
    .primary(
        span,
        "no spring, shaft, mesh or planetary set leads from the motor to here",
    );
    if names.len() > 1 {
        diag = diag.note(format!("this part holds the nodes {}", names.join(", ")));
    }
    if let Some(why) = why {
        diag = diag.note(format!("the {} DOF set is asked for by {why}", d.name()));
    }
    diag.help(if d == DofSet::Torsional {
        "connect it, e.g. with `spring NAME: A -- B { torsion = ... }`; a spring with only lateral stiffness does not transmit torque"
    } else {
        "connect it in this DOF set too, or remove it"
    })
}

fn e0415_open_direction(node: &str, load: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0415",
        format!("cannot tell which way `{node}` turns for load `{load}`"),
    )
    .primary(span, "a constant or tabulated load brakes against the driven sense of turning")
    .note("the sense follows from the gear train from the motor; here no motor, or a planetary set with a turning ring, leaves it open")
    .help("say it: `direction = positive` or `direction = negative`")
}

fn w0404_orphan_gear(gear: &str, span: Span) -> Diagnostic {
    Diagnostic::warning("W0404", format!("gear `{gear}` meshes with no other gear"))
        .primary(span, "no mesh names this gear")
        .help(format!(
            "mesh it: `mesh NAME: {gear} -- OTHER {{ stiffness = ... }}`, or remove it"
        ))
}
