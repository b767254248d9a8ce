//! The mechanical elements: nodes and rigid elements, spring-damper elements and bearings,
//! shafts, gears and meshes, Rayleigh damping.

use super::props::{key, Check, Got, Key, Props};
use super::scope::Kind;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::syntax::ast;
use crate::units::Dim;
use std::f64::consts::PI;

/// More elements than this per shaft is a typo, not a model.
const MAX_SHAFT_ELEMENTS: u32 = 1000;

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

/// Stiffness keys of spring-damper elements: (key, axes it sets).
const STIFFNESS_KEYS: &[(&str, &[Axis])] = &[
    ("axial", &[Axis::Axial]),
    ("lateral_y", &[Axis::LateralY]),
    ("lateral_z", &[Axis::LateralZ]),
    ("radial", &[Axis::LateralY, Axis::LateralZ]),
    ("torsion", &[Axis::Torsion]),
    ("tilt_y", &[Axis::TiltY]),
    ("tilt_z", &[Axis::TiltZ]),
    ("tilt", &[Axis::TiltY, Axis::TiltZ]),
];
const DAMPING_KEYS: &[(&str, &str)] = &[
    ("axial_damping", "axial"),
    ("lateral_y_damping", "lateral_y"),
    ("lateral_z_damping", "lateral_z"),
    ("radial_damping", "radial"),
    ("torsion_damping", "torsion"),
    ("tilt_y_damping", "tilt_y"),
    ("tilt_z_damping", "tilt_z"),
    ("tilt_damping", "tilt"),
];
const SPRING_KEYS: &[Key] = &[
    key("axial", "an axial stiffness in N/m"),
    key("lateral_y", "a lateral stiffness in N/m"),
    key("lateral_z", "a lateral stiffness in N/m"),
    key("radial", "a radial stiffness (both lateral axes) in N/m"),
    key("torsion", "a torsional stiffness in N*m/rad"),
    key("tilt_y", "a tilting stiffness in N*m/rad"),
    key("tilt_z", "a tilting stiffness in N*m/rad"),
    key("tilt", "a tilting stiffness (both lateral axes) in N*m/rad"),
    key("axial_damping", "an axial damping coefficient in N*s/m"),
    key(
        "lateral_y_damping",
        "a lateral damping coefficient in N*s/m",
    ),
    key(
        "lateral_z_damping",
        "a lateral damping coefficient in N*s/m",
    ),
    key("radial_damping", "a radial damping coefficient in N*s/m"),
    key(
        "torsion_damping",
        "a torsional damping coefficient in N*m*s/rad",
    ),
    key(
        "tilt_y_damping",
        "a tilting damping coefficient in N*m*s/rad",
    ),
    key(
        "tilt_z_damping",
        "a tilting damping coefficient in N*m*s/rad",
    ),
    key("tilt_damping", "a tilting damping coefficient in N*m*s/rad"),
    key(
        "damping",
        "the damping of the element's only stiffness axis",
    ),
    key(
        "offset_a",
        "the attachment point on the first node (x, y, z), in m",
    ),
    key(
        "offset_b",
        "the attachment point on the second node (x, y, z), in m",
    ),
    key(
        "orientation",
        "rotations (about x, y, z) of the element's principal axes",
    ),
];
const SHAFT_KEYS: &[Key] = &[
    key("length", "the length in m"),
    key("diameter", "the outer diameter in m"),
    key("bore", "the inner diameter in m (0 for a solid shaft)"),
    key(
        "material",
        "a material such as `steel` (import materials.steel)",
    ),
    key("E", "Young's modulus in Pa"),
    key("G", "the shear modulus in Pa"),
    key("rho", "the density in kg/m^3"),
    key("elements", "the number of beam elements"),
];
const GEAR_KEYS: &[Key] = &[
    key("teeth", "the number of teeth"),
    key("module", "the normal module in m (mm)"),
    key("radius", "the pitch radius in m"),
    key("base_radius", "the base-circle radius in m"),
    key(
        "pressure_angle",
        "the normal pressure angle, such as 20 deg",
    ),
    key("helix", "the helix angle (0 deg for spur gears)"),
    key("width", "the face width in m"),
    key(
        "offset",
        "the axial distance from the node to the mesh pole, in m",
    ),
];
const MESH_KEYS: &[Key] = &[
    key(
        "stiffness",
        "the mesh stiffness along the line of action, in N/m",
    ),
    key("damping", "the mesh damping in N*s/m"),
    key("kind", "`external` or `internal`"),
    key("turning", "`left` or `right`"),
    key(
        "pressure_angle",
        "the normal pressure angle, such as 20 deg",
    ),
    key("helix", "the helix angle"),
    key("angle", "the angle of the line of centres (gamma)"),
];
const MATERIAL_KEYS: &[Key] = &[
    key("E", "Young's modulus in Pa"),
    key("G", "the shear modulus in Pa"),
    key("rho", "the density in kg/m^3"),
];
const RAYLEIGH_KEYS: &[Key] = &[
    key("alpha", "the mass-proportional factor in 1/s"),
    key("beta", "the stiffness-proportional factor in s"),
];

/// A block in the drive and the module its expressions are evaluated in (always the main
/// file; kept for uniformity with motor types).
type Blk<'a> = &'a ast::Block;

impl<'a> Elab<'a> {
    pub(crate) fn lower_drive(&mut self, body: &'a [ast::Entry]) {
        let blocks: Vec<Blk<'a>> = body
            .iter()
            .filter_map(|e| match &e.kind {
                ast::EntryKind::Block(b) => Some(b),
                _ => None,
            })
            .collect();
        let of = |k: &'static str| blocks.clone().into_iter().filter(move |b| b.kind.name == k);
        for b in of("rigid").chain(of("node")).collect::<Vec<_>>() {
            self.declare_node(b);
        }
        for b in of("rigid").collect::<Vec<_>>() {
            self.rigid(b);
        }
        for b in of("node").collect::<Vec<_>>() {
            self.plain_node(b);
        }
        // An element whose lowering reported an error is "tainted": the shape checks treat
        // it as linking its ends in every DOF set, so its error has no follow-ons.
        let watch = |this: &mut Self, b: Blk<'a>, f: fn(&mut Self, Blk<'a>)| {
            let before = (this.sink.error_count(), this.silent_failures);
            f(this, b);
            if (this.sink.error_count(), this.silent_failures) != before {
                this.tainted.insert(Self::name_of(b));
            }
        };
        for b in of("shaft").collect::<Vec<_>>() {
            watch(self, b, Self::shaft);
        }
        for b in blocks
            .iter()
            .filter(|b| matches!(b.kind.name.as_str(), "spring" | "bearing"))
        {
            watch(self, b, Self::spring);
        }
        for b in of("gear").collect::<Vec<_>>() {
            watch(self, b, Self::gear);
        }
        for b in of("mesh").collect::<Vec<_>>() {
            watch(self, b, Self::mesh);
        }
        for b in of("planetary").collect::<Vec<_>>() {
            watch(self, b, Self::planetary);
        }
        for b in of("motor").collect::<Vec<_>>() {
            self.motor(b);
        }
        for b in of("load").collect::<Vec<_>>() {
            self.load(b);
        }
        let damping: Vec<Blk<'a>> = of("damping").collect();
        for (i, b) in damping.iter().enumerate() {
            if i > 0 {
                self.err(
                    Diagnostic::error("E0208", "the drive has two `damping` blocks")
                        .primary(b.kind.span, "a second damping block")
                        .secondary(damping[0].kind.span, "the first is here")
                        .help("merge them into one `damping rayleigh { alpha = ..., beta = ... }`"),
                );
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
    pub(crate) fn add_node(
        &mut self,
        name: String,
        origin: NodeOrigin,
        span: crate::source::Span,
    ) -> NodeId {
        let id = NodeId(self.m.nodes.len());
        self.node_ids.insert(name.clone(), id);
        self.m.nodes.push(Node {
            name,
            origin,
            position: None,
            direction: 0,
        });
        self.node_spans.push(span);
        id
    }

    fn declare_node(&mut self, b: Blk<'a>) {
        let Some(n) = &b.name else { return };
        if self.node_ids.contains_key(&n.name) || n.name == "ground" || n.name == "pi" {
            return;
        }
        let origin = if b.kind.name == "rigid" {
            NodeOrigin::Rigid(usize::MAX)
        } else {
            NodeOrigin::Declared
        };
        self.add_node(n.name.clone(), origin, n.span);
    }

    fn need_body(&mut self, b: &ast::Block) -> bool {
        if b.body.is_some() {
            return true;
        }
        self.err(
            Diagnostic::error(
                "E0414",
                format!("{} needs a body `{{ ... }}`", Self::owner(b)),
            )
            .primary(
                b.kind
                    .span
                    .to(b.name.as_ref().map_or(b.kind.span, |n| n.span)),
                "no body",
            )
            .help(format!(
                "write `{} {} {{ ... }}` with its parameters",
                b.kind.name,
                Self::name_of(b)
            )),
        );
        false
    }

    fn no_header(&mut self, b: &ast::Block, shape: &str) -> bool {
        if b.header.is_none() {
            return true;
        }
        self.err(
            Diagnostic::error(
                "E0414",
                format!("{} takes no `:`, `on` or count", Self::owner(b)),
            )
            .primary(b.kind.span, "unexpected header")
            .help(format!("write `{shape}`")),
        );
        false
    }

    fn rigid(&mut self, b: Blk<'a>) {
        if !self.need_body(b) || !self.no_header(b, "rigid NAME { inertia = ... }") {
            return;
        }
        let Some(&node) = b.name.as_ref().and_then(|n| self.node_ids.get(&n.name)) else {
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
        self.m.nodes[node.0].origin = NodeOrigin::Rigid(idx);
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
        self.dof_use.sets.iter().any(|s| *s >= d)
    }

    fn dofs_note(&self, p: &Props<'a>) -> Option<String> {
        let needs_dof = p
            .missing
            .iter()
            .any(|m| matches!(*m, "mass" | "inertia_y" | "inertia_z"));
        if !needs_dof {
            return None;
        }
        let richest = *self.dof_use.sets.last()?;
        let why = self.dof_use.why.get(&richest).cloned().unwrap_or_default();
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
        let Some(&node) = b.name.as_ref().and_then(|n| self.node_ids.get(&n.name)) else {
            return;
        };
        let mut p = self.block_props(b, NODE_KEYS, &[]);
        let position = self.vec3(&mut p, "position", Dim::LENGTH).ok();
        self.finish(p);
        self.m.nodes[node.0].position = position;
    }

    /// The two ends of `: a -- b`; `b` may be `ground` when `ground_ok`.
    fn connection(
        &mut self,
        b: &'a ast::Block,
        shape: &str,
    ) -> Option<(&'a ast::Path, &'a ast::Path)> {
        match &b.header {
            Some(ast::Header::Connect(x, y)) => Some((x, y)),
            _ => {
                self.err(
                    Diagnostic::error(
                        "E0414",
                        format!("{} must say what it connects", Self::owner(b)),
                    )
                    .primary(
                        b.name.as_ref().map_or(b.kind.span, |n| n.span),
                        "expected `: a -- b`",
                    )
                    .help(format!("write `{shape}`")),
                );
                None
            }
        }
    }

    fn spring(&mut self, b: Blk<'a>) {
        if !self.need_body(b) {
            return;
        }
        let bearing = b.kind.name == "bearing";
        let (a, other) = if bearing {
            match &b.header {
                Some(ast::Header::On(n)) => {
                    let role = format!("the node of {}", Self::owner(b));
                    (self.node_of_path(n, 0, &role), None)
                }
                _ => {
                    self.err(
                        Diagnostic::error(
                            "E0414",
                            format!("{} must say which node it supports", Self::owner(b)),
                        )
                        .primary(
                            b.name.as_ref().map_or(b.kind.span, |n| n.span),
                            "expected `on NODE`",
                        )
                        .help("write `bearing NAME on NODE { radial = ..., axial = ... }`"),
                    );
                    return;
                }
            }
        } else {
            let Some((x, y)) = self.connection(b, "spring NAME: NODE -- NODE { torsion = ... }")
            else {
                return;
            };
            let role = format!("an end of {}", Self::owner(b));
            let a = self.node_of_path(x, 0, &role);
            let other = if y.text() == "ground" {
                None
            } else {
                Some(self.node_of_path(y, 0, &role))
            };
            if let (Some(a), Some(Some(bn))) = (a, other) {
                if a == bn {
                    self.err(
                        Diagnostic::error(
                            "E0413",
                            format!("{} connects `{}` to itself", Self::owner(b), x.text()),
                        )
                        .primary(x.span.to(y.span), "both ends are the same node")
                        .help("connect two different nodes, or a node to `ground`"),
                    );
                    return;
                }
            }
            (a, other)
        };
        let mut p = self.block_props(b, SPRING_KEYS, &[]);
        let mut stiffness: [Option<Param>; 6] = Default::default();
        let mut damping: [Option<Param>; 6] = Default::default();
        let mut given: Vec<&'static str> = Vec::new();
        for (k, axes) in STIFFNESS_KEYS {
            let dim = if axes[0].is_rotation() {
                Dim::TORSIONAL_STIFFNESS
            } else {
                Dim::STIFFNESS
            };
            if let Got::Ok(v) = self.num(&mut p, k, dim, Check::Positive) {
                for ax in *axes {
                    stiffness[ax.index()] = Some(v.clone());
                }
                given.push(k);
            } else if p.has(k) {
                given.push(k);
            }
        }
        for (dk, sk) in DAMPING_KEYS {
            let axes = STIFFNESS_KEYS
                .iter()
                .find(|(k, _)| k == sk)
                .map_or(&[][..], |(_, a)| *a);
            let dim = if axes[0].is_rotation() {
                Dim::TORSIONAL_DAMPING
            } else {
                Dim::DAMPING
            };
            if let Got::Ok(v) = self.num(&mut p, dk, dim, Check::NonNegative) {
                for ax in axes {
                    damping[ax.index()] = Some(v.clone());
                }
            }
        }
        let plain_damping = p.has("damping");
        if let Some((key, value, module)) = p.find("damping") {
            if given.len() == 1 {
                let (_, axes) = STIFFNESS_KEYS
                    .iter()
                    .find(|(k, _)| *k == given[0])
                    .expect("known key");
                let dim = if axes[0].is_rotation() {
                    Dim::TORSIONAL_DAMPING
                } else {
                    Dim::DAMPING
                };
                let owner = p.owner.clone();
                if let Some(q) = self.eval_dim(value, module, dim, &owner, "damping") {
                    if self.check_value(&q, value, key, Check::NonNegative, &owner) {
                        let v = self.param(&q, &format!("{}.damping", p.path));
                        for ax in *axes {
                            damping[ax.index()] = Some(v.clone());
                        }
                    }
                }
            } else {
                let help = if given.is_empty() {
                    "give a stiffness too; a pure damper is written with `torsion_damping = ...`"
                        .to_string()
                } else {
                    format!(
                        "name the axis: {}",
                        given
                            .iter()
                            .map(|g| format!("`{g}_damping`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                let (msg, label) = if given.is_empty() {
                    (
                        format!("`damping` of {} has no axis", p.owner),
                        "no stiffness tells which axis it damps".to_string(),
                    )
                } else {
                    (
                        format!("`damping` of {} is ambiguous", p.owner),
                        format!("{} stiffness axes are given", given.len()),
                    )
                };
                self.err(
                    Diagnostic::error("E0414", msg)
                        .primary(key.span, label)
                        .help(help),
                );
            }
        }
        let offset_a = self.vec3(&mut p, "offset_a", Dim::LENGTH).ok();
        let offset_b = self.vec3(&mut p, "offset_b", Dim::LENGTH).ok();
        let orientation = self.vec3(&mut p, "orientation", Dim::ANGLE).ok();
        if stiffness.iter().all(Option::is_none)
            && damping.iter().all(Option::is_none)
            && given.is_empty()
            && !plain_damping
        {
            p.need("torsion");
            let owner = p.owner.clone();
            let span = p.span;
            p.missing.clear();
            self.err(
                Diagnostic::error("E0405", format!("{owner} has no stiffness"))
                    .primary(span, "needs at least one stiffness or damping")
                    .help(if bearing {
                        "add `radial = ...` and/or `axial = ...` in N/m"
                    } else {
                        "add `torsion = ...` in N*m/rad, or a translational stiffness such as `radial = ...` in N/m"
                    }),
            );
        }
        self.finish(p);
        let Some(a) = a else { return };
        let b_node = match other {
            None => None,
            Some(Some(n)) => Some(n),
            Some(None) => return,
        };
        let idx = self.m.springs.len();
        self.element_ids.insert(
            Self::name_of(b),
            (if bearing { Kind::Bearing } else { Kind::Spring }, idx),
        );
        self.m.springs.push(Spring {
            name: Self::name_of(b),
            bearing,
            a,
            b: b_node,
            stiffness,
            damping,
            offset_a,
            offset_b,
            orientation,
        });
    }

    pub(crate) fn material(&mut self, p: &mut Props<'a>) -> Option<Material> {
        let sym = match p.find("material") {
            Some((_, value, module)) => match &value.kind {
                ast::ExprKind::Name(path) => {
                    let role = format!("the material of {}", p.owner);
                    self.resolve(module, path, &[Kind::Material], &role)
                }
                _ => {
                    self.err(
                        Diagnostic::error(
                            "E0414",
                            format!("the material of {} must be named", p.owner),
                        )
                        .primary(value.span, "expected a material name")
                        .help("write `material = steel` (after `import materials.steel`)"),
                    );
                    return None;
                }
            },
            None => None,
        };
        let mut base: Option<Material> = None;
        if let Some(s) = sym {
            let mb = s.block()?;
            let mut mp = self.props(
                format!("material `{}`", s.name.name),
                s.name.name.clone(),
                s.name.span,
                &[(Self::body_of(mb), s.module)],
                MATERIAL_KEYS,
                &[],
            );
            let e = self.num(&mut mp, "E", Dim::PRESSURE, Check::Positive);
            let g = self.num(&mut mp, "G", Dim::PRESSURE, Check::Positive);
            let rho = self.num(&mut mp, "rho", Dim::DENSITY, Check::Positive);
            let e = mp.req("E", e);
            let g = mp.req("G", g);
            let rho = mp.req("rho", rho);
            self.finish(mp);
            base = Some(Material {
                name: s.name.name.clone(),
                e: e?,
                g: g?,
                rho: rho?,
            });
        }
        let e = self.num(p, "E", Dim::PRESSURE, Check::Positive);
        let g = self.num(p, "G", Dim::PRESSURE, Check::Positive);
        let rho = self.num(p, "rho", Dim::DENSITY, Check::Positive);
        let mut bad = matches!(e, Got::Bad) || matches!(g, Got::Bad) || matches!(rho, Got::Bad);
        let (e, g, rho) = match base {
            Some(m) => (
                e.ok().unwrap_or(m.e),
                g.ok().unwrap_or(m.g),
                rho.ok().unwrap_or(m.rho),
            ),
            None => {
                if !p.has("material") {
                    let e = p.req("E", e);
                    let g = p.req("G", g);
                    let rho = p.req("rho", rho);
                    match (e, g, rho) {
                        (Some(e), Some(g), Some(rho)) => (e, g, rho),
                        _ => {
                            if !p.missing.is_empty() {
                                p.missing.retain(|m| !matches!(*m, "E" | "G" | "rho"));
                                p.need("material");
                            }
                            return None;
                        }
                    }
                } else {
                    bad = true;
                    (
                        Param::constant(0.0),
                        Param::constant(0.0),
                        Param::constant(0.0),
                    )
                }
            }
        };
        if bad {
            return None;
        }
        let name = sym.map_or_else(|| "custom".to_string(), |s| s.name.name.clone());
        Some(Material { name, e, g, rho })
    }

    fn shaft(&mut self, b: Blk<'a>) {
        if !self.need_body(b) {
            return;
        }
        let Some((x, y)) = self.connection(
            b,
            "shaft NAME: NODE -- NODE { length = ..., diameter = ... }",
        ) else {
            return;
        };
        let role = format!("an end of {}", Self::owner(b));
        self.shaft_ends.insert(x.text());
        self.shaft_ends.insert(y.text());
        let na = self.node_of_path(x, 0, &role);
        let nb = self.node_of_path(y, 0, &role);
        if let (Some(a), Some(bn)) = (na, nb) {
            if a == bn {
                self.err(
                    Diagnostic::error(
                        "E0413",
                        format!("{} connects `{}` to itself", Self::owner(b), x.text()),
                    )
                    .primary(x.span.to(y.span), "both ends are the same node")
                    .help("a shaft joins two different nodes"),
                );
                return;
            }
        }
        let mut p = self.block_props(b, SHAFT_KEYS, &[]);
        let length = self.num(&mut p, "length", Dim::LENGTH, Check::Positive);
        let diameter = self.num(&mut p, "diameter", Dim::LENGTH, Check::Positive);
        let bore = self.num(&mut p, "bore", Dim::LENGTH, Check::NonNegative);
        let elements = self.int(&mut p, "elements", 1);
        let material = self.material(&mut p);
        let length = match (length, na, nb) {
            (Got::Absent, Some(a), Some(bn)) => match self.distance(a, bn) {
                Some(l) => Some(l),
                None => {
                    p.need("length");
                    None
                }
            },
            (g, _, _) => p.req("length", g),
        };
        let diameter = p.req("diameter", diameter);
        let bore = match bore {
            Got::Absent => Some(Param::constant(0.0)),
            g => g.ok(),
        };
        let elements = match elements {
            Got::Absent => Some(1),
            Got::Ok(n) if n > MAX_SHAFT_ELEMENTS => {
                let span = p.find("elements").map_or(p.span, |(_, v, _)| v.span);
                self.err(
                    Diagnostic::error("E0402", format!("{} asks for {n} beam elements", p.owner))
                        .primary(span, format!("at most {MAX_SHAFT_ELEMENTS} per shaft"))
                        .help("a few elements per shaft section resolve its low modes; split a long shaft at its bearings and gears"),
                );
                None
            }
            g => g.ok(),
        };
        if let (Some(d), Some(bo)) = (&diameter, &bore) {
            if bo.value >= d.value {
                let span = p.find("bore").map_or(p.span, |(_, v, _)| v.span);
                self.err(
                    Diagnostic::error(
                        "E0402",
                        format!("the bore of {} is not smaller than its diameter", p.owner),
                    )
                    .primary(span, format!("bore {} m, diameter {} m", bo.value, d.value))
                    .help("the bore (inner diameter) must be smaller than the outer diameter"),
                );
                self.finish(p);
                return;
            }
        }
        self.finish(p);
        let (Some(a), Some(bn), Some(length), Some(diameter), Some(bore), Some(n), Some(material)) =
            (na, nb, length, diameter, bore, elements, material)
        else {
            return;
        };
        let idx = self.m.shafts.len();
        let name = Self::name_of(b);
        let mut nodes = vec![a];
        let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
        for k in 1..n as usize {
            nodes.push(self.add_node(
                format!("{name}[{k}]"),
                NodeOrigin::ShaftInterior {
                    shaft: idx,
                    index: k,
                },
                span,
            ));
        }
        nodes.push(bn);
        self.element_ids.insert(name.clone(), (Kind::Shaft, idx));

        self.m.shafts.push(Shaft {
            name,
            a,
            b: bn,
            nodes,
            elements: n as usize,
            length,
            outer_diameter: diameter,
            inner_diameter: bore,
            material,
        });
    }

    /// The distance between two positioned nodes, with its derivatives.
    fn distance(&self, a: NodeId, b: NodeId) -> Option<Param> {
        let pa = self.m.nodes[a.0].position.as_ref()?;
        let pb = self.m.nodes[b.0].position.as_ref()?;
        let d: Vec<f64> = (0..3).map(|i| pb[i].value - pa[i].value).collect();
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if l <= 0.0 {
            return None;
        }
        // dl = sum_i d_i/l (d pb_i - d pa_i)
        let mut grad: Vec<(DesignId, f64)> = Vec::new();
        for i in 0..3 {
            for (id, g) in &pb[i].grad {
                add_grad(&mut grad, *id, d[i] / l * g);
            }
            for (id, g) in &pa[i].grad {
                add_grad(&mut grad, *id, -d[i] / l * g);
            }
        }
        Some(Param { value: l, grad })
    }

    fn gear(&mut self, b: Blk<'a>) {
        if !self.need_body(b) {
            return;
        }
        let node = match &b.header {
            Some(ast::Header::On(n)) => {
                let role = format!("the node of {}", Self::owner(b));
                self.node_of_path(n, 0, &role)
            }
            _ => {
                self.err(
                    Diagnostic::error(
                        "E0414",
                        format!("{} must say which node it sits on", Self::owner(b)),
                    )
                    .primary(
                        b.name.as_ref().map_or(b.kind.span, |n| n.span),
                        "expected `on NODE`",
                    )
                    .help("write `gear NAME on NODE { teeth = ..., module = ... }`"),
                );
                return;
            }
        };
        let mut p = self.block_props(b, GEAR_KEYS, &[]);
        let teeth = self.int(&mut p, "teeth", 3);
        let module = self.num(&mut p, "module", Dim::LENGTH, Check::Positive);
        let radius = self.num(&mut p, "radius", Dim::LENGTH, Check::Positive);
        let base = self.num(&mut p, "base_radius", Dim::LENGTH, Check::Positive);
        let alpha = self
            .num(
                &mut p,
                "pressure_angle",
                Dim::ANGLE,
                Check::Open(0.0, PI / 4.0),
            )
            .ok();
        let beta = self
            .num(&mut p, "helix", Dim::ANGLE, Check::HalfOpen(0.0, PI / 2.0))
            .ok();
        let width = self.num(&mut p, "width", Dim::LENGTH, Check::Positive).ok();
        let offset = self.num(&mut p, "offset", Dim::LENGTH, Check::Any).ok();
        let given = [
            teeth.is_present() || module.is_present(),
            radius.is_present(),
            base.is_present(),
        ];
        if given.iter().filter(|x| **x).count() > 1 {
            let span = p.span;
            self.err(
                Diagnostic::error(
                    "E0410",
                    format!("{} gives its size more than once", p.owner),
                )
                .primary(
                    span,
                    "give one of: `teeth` and `module`, `radius`, `base_radius`",
                )
                .help("keep one way of giving the gear's size, so they cannot disagree"),
            );
            self.finish(p);
            return;
        }
        let teeth_v = match &teeth {
            Got::Ok(t) => Some(*t),
            _ => None,
        };
        let size = match (teeth, module.ok(), radius, base) {
            (Got::Ok(z), Some(m), _, _) => Some(GearSize::Teeth(z, m)),
            (_, _, Got::Ok(r), _) => Some(GearSize::Pitch(r)),
            (_, _, _, Got::Ok(rb)) => Some(GearSize::Base(rb)),
            (Got::Ok(_), None, _, _) if !p.has("module") => {
                p.need("module");
                None
            }
            (Got::Absent, _, Got::Absent, Got::Absent) if p.has("module") => {
                p.need("teeth");
                None
            }
            (Got::Absent, _, Got::Absent, Got::Absent) => {
                p.need("radius");
                None
            }
            _ => None,
        };
        self.finish(p);
        let (Some(node), Some(size)) = (node, size) else {
            return;
        };
        let module_v = match &size {
            GearSize::Teeth(_, m) => Some(m.clone()),
            _ => None,
        };
        // The radius may need the pair's pressure and helix angles, known once meshed.
        let radius =
            gear_radius(&size, alpha.as_ref(), beta.as_ref()).unwrap_or(Param::constant(f64::NAN));
        let idx = self.m.gears.len();
        self.gear_ids.insert(Self::name_of(b), GearId(idx));
        self.gear_sizes.push(size);
        self.m.gears.push(Gear {
            name: Self::name_of(b),
            node,
            teeth: teeth_v,
            module: module_v,
            radius,
            pressure_angle: alpha,
            helix: beta,
            width,
            offset,
        });
    }

    /// After the meshes have given every gear its pair's angles: gears still without a size.
    pub(crate) fn unsized_gears(&mut self) {
        for i in 0..self.m.gears.len() {
            if self.m.gears[i].radius.value.is_nan() {
                let name = self.m.gears[i].name.clone();
                let span = self.scopes[0]
                    .get(&name)
                    .map_or(self.node_spans[0], |s| s.name.span);
                self.err(
                    Diagnostic::error(
                        "E0405",
                        format!("gear `{name}` is missing `pressure_angle`"),
                    )
                    .primary(
                        span,
                        "a base radius gives the pitch radius only with the pressure angle",
                    )
                    .help("add `pressure_angle = 20 deg` to the gear or to its mesh"),
                );
            }
        }
    }

    fn gear_of(&mut self, path: &'a ast::Path, role: &str) -> Option<GearId> {
        let s = self.resolve(0, path, &[Kind::Gear], role)?;
        self.gear_ids.get(&s.name.name).copied()
    }

    fn mesh(&mut self, b: Blk<'a>) {
        if !self.need_body(b) {
            return;
        }
        let Some((x, y)) = self.connection(b, "mesh NAME: GEAR -- GEAR { stiffness = ... }") else {
            return;
        };
        let role = format!("a gear of {}", Self::owner(b));
        let ga = self.gear_of(x, &role);
        let gb = self.gear_of(y, &role);
        if let (Some(a), Some(g)) = (ga, gb) {
            if a == g || self.m.gears[a.0].node == self.m.gears[g.0].node {
                self.err(
                    Diagnostic::error(
                        "E0413",
                        format!("{} meshes gears on the same node", Self::owner(b)),
                    )
                    .primary(x.span.to(y.span), "both gears turn together")
                    .help("a mesh joins gears on two different nodes"),
                );
                return;
            }
        }
        let mut p = self.block_props(b, MESH_KEYS, &[]);
        let k = self.num(&mut p, "stiffness", Dim::STIFFNESS, Check::Positive);
        let k = p.req("stiffness", k);
        let c = self
            .num(&mut p, "damping", Dim::DAMPING, Check::NonNegative)
            .ok();
        let kind = match self.choice(&mut p, "kind", &["external", "internal"]) {
            Got::Ok("internal") => MeshKind::Internal,
            _ => MeshKind::External,
        };
        let turning = match self.choice(&mut p, "turning", &["left", "right"]) {
            Got::Ok("right") => Turning::Right,
            _ => Turning::Left,
        };
        let alpha = self.num(
            &mut p,
            "pressure_angle",
            Dim::ANGLE,
            Check::Open(0.0, PI / 4.0),
        );
        let beta = self.num(&mut p, "helix", Dim::ANGLE, Check::HalfOpen(0.0, PI / 2.0));
        let angle = self.num(&mut p, "angle", Dim::ANGLE, Check::Any).ok();
        let (Some(ga), Some(gb)) = (ga, gb) else {
            self.finish(p);
            return;
        };
        let alpha_bad = matches!(alpha, Got::Bad);
        let beta_bad = matches!(beta, Got::Bad);
        let pa = self.pair_value(&mut p, alpha.ok(), ga, gb, "pressure_angle", |g| {
            g.pressure_angle.clone()
        });
        let pb = self.pair_value(&mut p, beta.ok(), ga, gb, "helix", |g| g.helix.clone());
        let pa = match pa {
            Ok(Some(v)) => Some(v),
            Ok(None) if !alpha_bad => {
                p.need("pressure_angle");
                None
            }
            _ => None,
        };
        let pb = match pb {
            Ok(Some(v)) => Some(v),
            Ok(None) if !beta_bad => Some(Param::constant(0.0)),
            _ => None,
        };
        if self.needs(DofSet::Planar) && angle.is_none() {
            let na = self.m.gears[ga.0].node;
            let nb = self.m.gears[gb.0].node;
            if self.m.nodes[na.0].position.is_none() || self.m.nodes[nb.0].position.is_none() {
                p.need("angle");
            }
        }
        self.finish(p);
        let (Some(k), Some(pa), Some(pb)) = (k, pa, pb) else {
            return;
        };
        for g in [ga, gb] {
            let gear = &mut self.m.gears[g.0];
            gear.pressure_angle.get_or_insert_with(|| pa.clone());
            gear.helix.get_or_insert_with(|| pb.clone());
            if let Some(r) = gear_radius(
                &self.gear_sizes[g.0],
                gear.pressure_angle.as_ref(),
                gear.helix.as_ref(),
            ) {
                gear.radius = r;
            }
        }
        if angle.is_none() {
            self.warn_centre_distance(ga, gb, kind, b);
        }
        let idx = self.m.meshes.len();
        self.element_ids.insert(Self::name_of(b), (Kind::Mesh, idx));
        self.m.meshes.push(Mesh {
            name: Self::name_of(b),
            a: ga,
            b: gb,
            stiffness: k,
            damping: c,
            kind,
            turning,
            pressure_angle: pa,
            helix: pb,
            angle,
        });
    }

    /// Gears on positioned nodes should sit at the centre distance their radii make.
    fn warn_centre_distance(&mut self, ga: GearId, gb: GearId, kind: MeshKind, b: Blk<'a>) {
        let (g1, g2) = (&self.m.gears[ga.0], &self.m.gears[gb.0]);
        let (Some(p1), Some(p2)) = (
            self.m.nodes[g1.node.0].position.as_ref(),
            self.m.nodes[g2.node.0].position.as_ref(),
        ) else {
            return;
        };
        let dy = p2[1].value - p1[1].value;
        let dz = p2[2].value - p1[2].value;
        let actual = (dy * dy + dz * dz).sqrt();
        let want = match kind {
            MeshKind::External => g1.radius.value + g2.radius.value,
            MeshKind::Internal => (g1.radius.value - g2.radius.value).abs(),
        };
        if want.is_finite() && (actual - want).abs() > 0.01 * want {
            let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
            self.sink.push(
                Diagnostic::warning("W0407", format!("the gears of mesh `{}` are not at their centre distance", Self::name_of(b)))
                    .primary(span, format!("the nodes are {} m apart, the radii make {} m", super::props::fmt_num(actual), super::props::fmt_num(want)))
                    .help("move the gears' nodes, check the radii (transverse pitch radius = teeth * module / (2 cos helix)), or give the mesh its `angle`"),
            );
        }
    }

    /// A property of a gear pair given on the mesh or on the gears; they must agree.
    fn pair_value(
        &mut self,
        p: &mut Props<'a>,
        own: Option<Param>,
        ga: GearId,
        gb: GearId,
        key: &str,
        get: impl Fn(&Gear) -> Option<Param>,
    ) -> Result<Option<Param>, ()> {
        let va = get(&self.m.gears[ga.0]);
        let vb = get(&self.m.gears[gb.0]);
        let mut vals: Vec<(String, Param)> = Vec::new();
        if let Some(v) = own {
            vals.push((p.owner.clone(), v));
        }
        if let Some(v) = va {
            vals.push((format!("gear `{}`", self.m.gears[ga.0].name), v));
        }
        if let Some(v) = vb {
            vals.push((format!("gear `{}`", self.m.gears[gb.0].name), v));
        }
        let Some(first) = vals.first().cloned() else {
            return Ok(None);
        };
        for (who, v) in &vals[1..] {
            if (v.value - first.1.value).abs() > 1e-12 * first.1.value.abs().max(1.0) {
                self.err(
                    Diagnostic::error(
                        "E0410",
                        format!("the gears of {} disagree on `{key}`", p.owner),
                    )
                    .primary(
                        p.span,
                        format!(
                            "{} gives {}, {who} gives {}",
                            first.0,
                            super::props::show(first.1.value, Dim::ANGLE),
                            super::props::show(v.value, Dim::ANGLE)
                        ),
                    )
                    .help(format!(
                        "meshing gears share one `{key}`: give it once, on the mesh or on one gear"
                    )),
                );
                return Err(());
            }
        }
        Ok(Some(first.1))
    }

    fn rayleigh(&mut self, b: Blk<'a>) {
        if b.name.as_ref().map(|n| n.name.as_str()) != Some("rayleigh") {
            self.err(
                Diagnostic::error("E0206", "unknown kind of damping")
                    .primary(
                        b.name.as_ref().map_or(b.kind.span, |n| n.span),
                        "expected `rayleigh`",
                    )
                    .help("write `damping rayleigh { alpha = ... 1/s, beta = ... s }`"),
            );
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

/// How a gear's size was given.
pub(crate) enum GearSize {
    /// Teeth and normal module.
    Teeth(u32, Param),
    /// Pitch radius.
    Pitch(Param),
    /// Base-circle radius.
    Base(Param),
}

/// The transverse pitch radius, with its derivatives: `z m_n / (2 cos beta)` from the teeth,
/// `r_b / cos alpha_t` from the base radius, where `tan alpha_t = tan alpha_n / cos beta`.
pub(crate) fn gear_radius(
    size: &GearSize,
    alpha: Option<&Param>,
    beta: Option<&Param>,
) -> Option<Param> {
    let zero = Param::constant(0.0);
    let beta = beta.unwrap_or(&zero);
    let cb = beta.value.cos();
    match size {
        GearSize::Pitch(r) => Some(r.clone()),
        GearSize::Teeth(z, m) => {
            let z = *z as f64;
            let r = z * m.value / (2.0 * cb);
            let mut grad: Vec<(DesignId, f64)> = m
                .grad
                .iter()
                .map(|(d, g)| (*d, z / (2.0 * cb) * g))
                .collect();
            for (d, g) in &beta.grad {
                add_grad(&mut grad, *d, r * beta.value.tan() * g);
            }
            Some(Param { value: r, grad })
        }
        GearSize::Base(rb) => {
            let a = alpha?;
            let t = a.value.tan() / cb;
            let at = t.atan();
            let r = rb.value / at.cos();
            let mut grad: Vec<(DesignId, f64)> =
                rb.grad.iter().map(|(d, g)| (*d, g / at.cos())).collect();
            // dr/dat = r tan(at); dat/dt = 1/(1+t^2); dt/da = sec^2(a)/cb; dt/db = tan(a) sin(b)/cb^2
            let dr_dt = r * at.tan() / (1.0 + t * t);
            for (d, g) in &a.grad {
                add_grad(&mut grad, *d, dr_dt / (a.value.cos().powi(2) * cb) * g);
            }
            for (d, g) in &beta.grad {
                add_grad(
                    &mut grad,
                    *d,
                    dr_dt * a.value.tan() * beta.value.sin() / (cb * cb) * g,
                );
            }
            Some(Param { value: r, grad })
        }
    }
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
