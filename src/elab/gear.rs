//! Gears and meshes (5.3)-(5.8): sizes from teeth and module, pitch or base radius; the
//! pair's pressure and helix angles, given once on the mesh or a gear.

use super::mech::add_grad;
use super::mech::Blk;
use super::props::{key, Got, Key, Props};
use super::symbols::DeclKind;
use super::values::Check;
use super::wording::{fmt_num, show};
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;
use std::f64::consts::PI;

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
        "the mesh stiffness along the line of action, in N/m, or `rigid`",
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

impl<'a> Elab<'a> {
    pub(crate) fn gear(&mut self, b: Blk<'a>) {
        if !self.need_body(b) {
            return;
        }
        let Ok(node) = self.attached(
            b,
            "sits on",
            "gear NAME on NODE { teeth = ..., module = ... }",
        ) else {
            return;
        };
        let mut p = self.block_props(b, GEAR_KEYS, &[]);
        let teeth = self.int(&mut p, "teeth", 3);
        let module = self.num(&mut p, "module", Dim::LENGTH, Check::Positive);
        let radius = self.num(&mut p, "radius", Dim::LENGTH, Check::Positive);
        let base = self.num(&mut p, "base_radius", Dim::LENGTH, Check::Positive);
        let (alpha, beta) = self.gear_angles(&mut p);
        let (alpha, beta) = (alpha.ok(), beta.ok());
        let width = self.num(&mut p, "width", Dim::LENGTH, Check::Positive).ok();
        let offset = self.num(&mut p, "offset", Dim::LENGTH, Check::Any).ok();
        let given = [
            teeth.is_present() || module.is_present(),
            radius.is_present(),
            base.is_present(),
        ];
        if given.iter().filter(|x| **x).count() > 1 {
            let span = p.span;
            self.err(e0410_size_twice(&p.owner, span));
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
        let radius = gear_radius(&size, alpha.as_ref(), beta.as_ref());
        self.elements.add_gear(GearDraft {
            name: Self::name_of(b),
            node,
            teeth: teeth_v,
            module: module_v,
            size,
            radius,
            pressure_angle: alpha,
            helix: beta,
            width,
            offset,
        });
    }

    /// The normal pressure angle, in (0, 45) deg, and the helix angle, in [0, 90) deg.
    pub(crate) fn gear_angles(&mut self, p: &mut Props<'a>) -> (Got<Param>, Got<Param>) {
        let alpha = self.num(p, "pressure_angle", Dim::ANGLE, Check::Open(0.0, PI / 4.0));
        let beta = self.num(p, "helix", Dim::ANGLE, Check::HalfOpen(0.0, PI / 2.0));
        (alpha, beta)
    }

    /// After the meshes have given every gear its pair's angles: gears still without a size.
    pub(crate) fn unsized_gears(&mut self) {
        let unsized_gears: Vec<String> = self
            .elements
            .gears()
            .iter()
            .filter(|g| g.radius.is_none())
            .map(|g| g.name.clone())
            .collect();
        for name in unsized_gears {
            let span = self
                .names
                .declared(&name)
                .map_or(self.elements.node_span(NodeId(0)), |s| s.name.span);
            self.err(e0405_no_pressure_angle(&name, span));
        }
    }

    pub(crate) fn gear_of(&mut self, path: &'a ast::Path, role: &str) -> Option<GearId> {
        let s = self.resolve(0, path, &[DeclKind::Gear], role)?;
        self.elements.gear(&s.name.name)
    }

    pub(crate) fn mesh(&mut self, b: Blk<'a>) {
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
            if a == g || self.elements.gear_at(a).node == self.elements.gear_at(g).node {
                self.err(e0413_same_node(b, x.span.to(y.span)));
                return;
            }
        }
        let mut p = self.block_props(b, MESH_KEYS, &[]);
        let rigid = self.rigid_word(&mut p);
        let k = match rigid {
            Some(_) => Some(Param::constant(0.0)),
            None => {
                let k = self.num(&mut p, "stiffness", Dim::STIFFNESS, Check::Positive);
                p.req("stiffness", k)
            }
        };
        let damping_span = p.find("damping").map(|(_, v, _)| v.span);
        let c = self
            .num(&mut p, "damping", Dim::DAMPING, Check::NonNegative)
            .ok();
        if let (Some(at), Some(damped)) = (rigid, damping_span) {
            self.err(e0446_rigid_damped(b, at, damped));
            self.finish(p);
            return;
        }
        let kind = match self.choice(&mut p, "kind", &["external", "internal"]) {
            Got::Ok("internal") => MeshKind::Internal,
            _ => MeshKind::External,
        };
        let turning = match self.choice(&mut p, "turning", &["left", "right"]) {
            Got::Ok("right") => Turning::Right,
            _ => Turning::Left,
        };
        let (alpha, beta) = self.gear_angles(&mut p);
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
            let na = self.elements.gear_at(ga).node;
            let nb = self.elements.gear_at(gb).node;
            if self.m.nodes[na.0].position.is_none() || self.m.nodes[nb.0].position.is_none() {
                p.need("angle");
            }
        }
        self.finish(p);
        let (Some(k), Some(pa), Some(pb)) = (k, pa, pb) else {
            return;
        };
        for g in [ga, gb] {
            self.elements.gear_at_mut(g).meshed_at(&pa, &pb);
        }
        if !self.gears_can_mesh(b, (ga, gb), kind) {
            return;
        }
        if angle.is_none() {
            self.warn_centre_distance(ga, gb, kind, b);
        }
        let idx = self.m.meshes.len();
        self.elements.add_mesh_pair((ga, gb), Self::name_of(b));
        self.elements
            .register(Self::name_of(b), DeclKind::Mesh, idx);
        self.m.meshes.push(Mesh {
            name: Self::name_of(b),
            a: ga,
            b: gb,
            stiffness: k,
            damping: c,
            rigid: rigid.is_some(),
            kind,
            turning,
            pressure_angle: pa,
            helix: pb,
            angle,
        });
    }

    /// Gears on positioned nodes should sit at the centre distance their radii make.
    fn warn_centre_distance(&mut self, ga: GearId, gb: GearId, kind: MeshKind, b: Blk<'a>) {
        let (g1, g2) = (self.elements.gear_at(ga), self.elements.gear_at(gb));
        let (Some(p1), Some(p2), Some(r1), Some(r2)) = (
            self.m.nodes[g1.node.0].position.as_ref(),
            self.m.nodes[g2.node.0].position.as_ref(),
            &g1.radius,
            &g2.radius,
        ) else {
            return;
        };
        let dy = p2[1].value - p1[1].value;
        let dz = p2[2].value - p1[2].value;
        let actual = (dy * dy + dz * dz).sqrt();
        let want = match kind {
            MeshKind::External => r1.value + r2.value,
            MeshKind::Internal => (r1.value - r2.value).abs(),
        };
        if want.is_finite() && (actual - want).abs() > 0.01 * want {
            let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
            self.warn(w0407_centre_distance(b, span, (actual, want)));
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
        get: impl Fn(&GearDraft) -> Option<Param>,
    ) -> Result<Option<Param>, ()> {
        let (g1, g2) = (self.elements.gear_at(ga), self.elements.gear_at(gb));
        let (va, vb) = (get(g1), get(g2));
        let mut vals: Vec<(String, Param)> = Vec::new();
        if let Some(v) = own {
            vals.push((p.owner.clone(), v));
        }
        if let Some(v) = va {
            vals.push((format!("gear `{}`", g1.name), v));
        }
        if let Some(v) = vb {
            vals.push((format!("gear `{}`", g2.name), v));
        }
        let Some(first) = vals.first().cloned() else {
            return Ok(None);
        };
        for (who, v) in &vals[1..] {
            if (v.value - first.1.value).abs() > 1e-12 * first.1.value.abs().max(1.0) {
                self.err(e0410_pair_disagrees(
                    p,
                    key,
                    (&first.0, first.1.value),
                    (who, v.value),
                ));
                return Err(());
            }
        }
        Ok(Some(first.1))
    }
}

/// A gear as the elaboration holds it until the model is built: its radius is known once
/// its size gives one, which for a base radius takes the pressure angle a mesh may bring.
pub(crate) struct GearDraft {
    pub name: String,
    pub node: NodeId,
    pub teeth: Option<u32>,
    /// Normal module.
    pub module: Option<Param>,
    pub size: GearSize,
    /// The transverse pitch radius, once known.
    pub radius: Option<Param>,
    pub pressure_angle: Option<Param>,
    pub helix: Option<Param>,
    pub width: Option<Param>,
    pub offset: Option<Param>,
}

impl GearDraft {
    /// Takes the pair's pressure and helix angles where the gear gives none, and the radius
    /// they make.
    fn meshed_at(&mut self, alpha: &Param, beta: &Param) {
        self.pressure_angle.get_or_insert_with(|| alpha.clone());
        self.helix.get_or_insert_with(|| beta.clone());
        if let Some(r) = gear_radius(
            &self.size,
            self.pressure_angle.as_ref(),
            self.helix.as_ref(),
        ) {
            self.radius = Some(r);
        }
    }

    /// The model's gear, once its radius is known.
    pub fn finished(self) -> Option<Gear> {
        Some(Gear {
            name: self.name,
            node: self.node,
            teeth: self.teeth,
            module: self.module,
            radius: self.radius?,
            pressure_angle: self.pressure_angle,
            helix: self.helix,
            width: self.width,
            offset: self.offset,
        })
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

fn e0410_size_twice(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0410", format!("{owner} gives its size more than once"))
        .primary(
            span,
            "give one of: `teeth` and `module`, `radius`, `base_radius`",
        )
        .help("keep one way of giving the gear's size, so they cannot disagree")
}

fn e0405_no_pressure_angle(name: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0405",
        format!("gear `{name}` is missing `pressure_angle`"),
    )
    .primary(
        span,
        "a base radius gives the pitch radius only with the pressure angle",
    )
    .help("add `pressure_angle = 20 deg` to the gear or to its mesh")
}

impl<'a> Elab<'a> {
    /// The span of `stiffness = rigid`, the word that makes a mesh a constraint. A declared
    /// name `rigid` (a constant, a design variable) would make the word ambiguous: E0447.
    fn rigid_word(&mut self, p: &mut Props<'a>) -> Option<Span> {
        if !p.has("stiffness") {
            return None;
        }
        let (_, value, module) = p.find("stiffness")?;
        let ast::ExprKind::Name(path) = &value.kind else {
            return None;
        };
        if path.parts.len() != 1 || path.parts[0].name != "rigid" {
            return None;
        }
        if let Some(sym) = self.lookup(module, path) {
            self.err(e0447_rigid_declared(
                value.span,
                sym.name.span,
                sym.kind.article(),
            ));
        }
        Some(value.span)
    }
}

fn e0447_rigid_declared(used: Span, declared: Span, what: &str) -> Diagnostic {
    Diagnostic::error("E0447", "`rigid` is declared as a name and is the word of a rigid mesh")
        .primary(used, "`stiffness = rigid` makes the mesh rigid")
        .secondary(declared, format!("but `rigid` is declared here as {what}"))
        .note("a mesh's `stiffness = rigid` is a word of the language; a name `rigid` would make it read as that name's value")
        .help("rename the declaration (`k_rigid`) and write that name where a stiffness is meant")
}

fn e0446_rigid_damped(b: &ast::Block, rigid: Span, damping: Span) -> Diagnostic {
    Diagnostic::error(
        "E0446",
        format!("rigid {} is given a damping", Elab::owner(b)),
    )
    .primary(damping, "a rigid mesh does not deflect, so nothing is damped")
    .secondary(rigid, "made rigid here")
    .note("a rigid mesh is the constraint that its gears' pitch points move together along the line of action; damping acts on a deflection it does not have")
    .help("remove `damping`, or give the mesh its stiffness (`stiffness = 1.6e9 N/m`) to damp its deflection")
}

fn e0413_same_node(b: &ast::Block, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0413",
        format!("{} meshes gears on the same node", Elab::owner(b)),
    )
    .primary(span, "both gears turn together")
    .help("a mesh joins gears on two different nodes")
}

/// `(actual, want)`: the nodes' distance and the radii's centre distance, in m.
fn w0407_centre_distance(b: &ast::Block, span: Span, (actual, want): (f64, f64)) -> Diagnostic {
    Diagnostic::warning(
        "W0407",
        format!(
            "the gears of mesh `{}` are not at their centre distance",
            Elab::name_of(b)
        ),
    )
    .primary(
        span,
        format!(
            "the nodes are {} m apart, the radii make {} m",
            fmt_num(actual),
            fmt_num(want)
        ),
    )
    .help("move the gears' nodes, check the radii (transverse pitch radius = teeth * module / (2 cos helix)), or give the mesh its `angle`")
}

/// `first` and `other`: who gives the angle `key`, and its value.
fn e0410_pair_disagrees(
    p: &Props,
    key: &str,
    first: (&str, f64),
    other: (&str, f64),
) -> Diagnostic {
    Diagnostic::error(
        "E0410",
        format!("the gears of {} disagree on `{key}`", p.owner),
    )
    .primary(
        p.span,
        format!(
            "{} gives {}, {} gives {}",
            first.0,
            show(first.1, Dim::ANGLE),
            other.0,
            show(other.1, Dim::ANGLE)
        ),
    )
    .help(format!(
        "meshing gears share one `{key}`: give it once, on the mesh or on one gear"
    ))
}

#[cfg(test)]
mod tests {
    use crate::elab::{check, Checked, Options};
    use crate::source::SourceDb;

    /// A drive of two gears on rigid elements, `za` given by its base radius, meshed by a
    /// mesh with `angles`.
    fn meshed(angles: &str) -> Checked {
        let text = format!(
            "drive d {{\n rigid a {{ inertia = 1 kg*m^2 }}\n rigid b {{ inertia = 2 kg*m^2 }}\n \
             gear za on a {{ base_radius = 93.97 mm }}\n gear zb on b {{ radius = 200 mm }}\n \
             mesh m: za -- zb {{ stiffness = 1e9 N/m {angles} }}\n}}\nmodes f {{ count = 2 }}\n"
        );
        let mut db = SourceDb::new();
        let id = db.add("t.drive", text);
        check(&mut db, id, &Options::default())
    }

    /// The pitch radius of a spur gear is its base radius over cos(pressure angle): the
    /// base circle is d_b = d cos(alpha_t) (ISO 21771:2007, 5.2.3).
    #[test]
    fn a_base_radius_gear_takes_its_pitch_radius_from_the_mesh() {
        let c = meshed(", pressure_angle = 20 deg");
        let m = c.model.expect("checks");
        let want = 0.09397 / 20f64.to_radians().cos();
        let got = m.gears[0].radius.value;
        assert!((got - want).abs() <= 1e-15 * want, "{got} against {want}");
    }

    #[test]
    fn a_base_radius_gear_without_a_pressure_angle_has_no_model() {
        let c = meshed("");
        let unsized_gear = c
            .diagnostics
            .iter()
            .find(|d| d.message == "gear `za` is missing `pressure_angle`");
        assert!(
            unsized_gear.is_some_and(|d| d.code == "E0405"),
            "{:?}",
            c.diagnostics
        );
        assert!(c.model.is_none());
    }
}
