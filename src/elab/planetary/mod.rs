//! Planetary sets: sun, planets, ring (fixed or on a node), carrier; the assembly
//! conditions when teeth are given. The sections are read in `sections.rs`, the planets'
//! places checked in `placement.rs`.

mod placement;
mod sections;

use super::gear_pair::w0408_undercut;
use super::props::{key, Got, Key, Props};
use super::symbols::DeclKind;
use super::values::Check;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;
use placement::{misplaced_planets, Placement};
use sections::{PlanetData, Wheel};
use std::f64::consts::PI;

const SET_KEYS: &[Key] = &[
    key("module", "the normal module in m (mm)"),
    key(
        "pressure_angle",
        "the normal pressure angle, such as 20 deg",
    ),
    key("helix", "the helix angle (0 deg for spur gears)"),
    key(
        "mesh_stiffness",
        "the stiffness of both sun and ring meshes, in N/m",
    ),
    key("sun_mesh_stiffness", "the sun-planet mesh stiffness in N/m"),
    key(
        "ring_mesh_stiffness",
        "the ring-planet mesh stiffness in N/m",
    ),
    key("mesh_damping", "the mesh damping in N*s/m"),
];
pub(super) const WHEEL_KEYS: &[Key] = &[
    key("teeth", "the number of teeth"),
    key("radius", "the pitch radius in m"),
];
pub(super) const PLANET_KEYS: &[Key] = &[
    key("teeth", "the number of teeth"),
    key("radius", "the pitch radius in m"),
    key("mass", "the mass of one planet, in kg"),
    key(
        "inertia",
        "the polar moment of inertia of one planet, in kg*m^2",
    ),
    key(
        "inertia_tilt",
        "the diametral moment of inertia of one planet, in kg*m^2",
    ),
    key(
        "bearing",
        "the radial stiffness of a planet's bearing, in N/m",
    ),
    key(
        "bearing_damping",
        "the damping of a planet's bearing, in N*s/m",
    ),
    key(
        "angles",
        "the planets' position angles, a list such as [0 deg, 120 deg, 240 deg]",
    ),
];

/// The sections a set holds.
const SECTIONS: [&str; 4] = ["sun", "ring", "planets", "carrier"];

/// The properties of the set as a whole.
struct SetProps {
    module: Option<Param>,
    alpha: Option<Param>,
    beta: Option<Param>,
    sun_mesh: Option<Param>,
    ring_mesh: Option<Param>,
    mesh_damping: Option<Param>,
}

/// A set whose sections all read: what the checks between them need.
struct Members {
    name: String,
    owner: String,
    /// Where the set is declared.
    span: Span,
    sun: (NodeId, Wheel),
    /// The ring's node, `None` for a fixed ring.
    ring: (Option<NodeId>, Wheel),
    carrier: NodeId,
    planets: PlanetData,
}

/// The radii of sun, ring and planets.
struct Radii {
    sun: Param,
    ring: Param,
    planet: Param,
}

impl<'a> Elab<'a> {
    pub(crate) fn planetary(&mut self, b: &'a ast::Block) {
        let name = Self::name_of(b);
        if b.body.is_none() {
            return;
        }
        let mut p = self.block_props(b, SET_KEYS, &SECTIONS);
        for s in SECTIONS {
            if p.sections_of(s).is_empty() {
                p.need(s);
            }
        }
        let set = self.set_props(&mut p);
        let sun_sec = p.section("sun");
        let ring_sec = p.section("ring");
        let planets_sec = p.section("planets");
        let carrier_sec = p.section("carrier");
        let owner = p.owner.clone();
        let sun = sun_sec.and_then(|(s, _)| self.wheel(s, &name, "sun", true));
        let ring = ring_sec.and_then(|(s, _)| self.wheel(s, &name, "ring", false));
        let carrier = carrier_sec.and_then(|(s, _)| self.carrier(s, &owner));
        // Planets: count from the header, properties from the body.
        let planets = planets_sec.and_then(|(s, _)| self.planets(s, &name, &owner));
        self.finish(p);
        let (Some((Some(sun_node), sun_w)), Some(ring), Some(carrier), Some(planets)) =
            (sun, ring, carrier, planets)
        else {
            return;
        };
        let members = Members {
            name,
            owner,
            span: b.name.as_ref().map_or(b.kind.span, |n| n.span),
            sun: (sun_node, sun_w),
            ring,
            carrier,
            planets,
        };
        self.lower_set(set, members);
    }

    /// The set's module, angles, mesh stiffnesses and damping.
    fn set_props(&mut self, p: &mut Props<'a>) -> SetProps {
        let module = self.num(p, "module", Dim::LENGTH, Check::Positive).ok();
        let (alpha, beta) = self.gear_angles(p);
        let both = self.num(p, "mesh_stiffness", Dim::STIFFNESS, Check::Positive);
        let ks = self.num(p, "sun_mesh_stiffness", Dim::STIFFNESS, Check::Positive);
        let kr = self.num(p, "ring_mesh_stiffness", Dim::STIFFNESS, Check::Positive);
        let mesh_damping = self
            .num(p, "mesh_damping", Dim::DAMPING, Check::NonNegative)
            .ok();
        let alpha = p.req("pressure_angle", alpha);
        let beta = match beta {
            Got::Absent => Some(Param::constant(0.0)),
            g => g.ok(),
        };
        let (sun_mesh, ring_mesh) = match (both, ks, kr) {
            (Got::Ok(k), Got::Absent, Got::Absent) => (Some(k.clone()), Some(k)),
            (Got::Absent, s, r) => (
                p.req("sun_mesh_stiffness", s),
                p.req("ring_mesh_stiffness", r),
            ),
            (Got::Bad, _, _) => (None, None),
            (Got::Ok(_), _, _) => {
                self.err(e0410_mesh_stiffness_twice(&p.owner, p.span));
                (None, None)
            }
        };
        SetProps {
            module,
            alpha,
            beta,
            sun_mesh,
            ring_mesh,
            mesh_damping,
        }
    }

    /// The checks between the members of a set, and the set in the model if they pass.
    fn lower_set(&mut self, set: SetProps, m: Members) {
        let (Some(alpha), Some(beta), Some(ks), Some(kr)) = (
            set.alpha.clone(),
            set.beta.clone(),
            set.sun_mesh.clone(),
            set.ring_mesh.clone(),
        ) else {
            return;
        };
        if !self.members_apart(&m.owner, m.span, m.sun.0, m.carrier, m.ring.0) {
            return;
        }
        let Some(radii) = self.radii(&set, &m, beta.value.cos()) else {
            return;
        };
        if let Some(d) = misfit(&m, &radii) {
            self.err(d);
            return;
        }
        let misplaced = misplaced_planets(&placement(&m, &radii, set.module.as_ref()));
        if !misplaced.is_empty() {
            for d in misplaced {
                self.err(d);
            }
            return;
        }
        for (what, w) in [("the sun", &m.sun.1), ("the planets", &m.planets.wheel)] {
            if let (Some(z), Some(at)) = (w.teeth, w.teeth_span) {
                let who = format!("{what} of {}", m.owner);
                if let Some(d) = w0408_undercut(&who, z, alpha.value, beta.value, at) {
                    self.warn(d);
                }
            }
        }
        let index = self.m.planetaries.len();
        let planets = self.planet_nodes(&m, index);
        self.elements
            .register(m.name.clone(), DeclKind::Planetary, index);
        let pl = m.planets;
        self.m.planetaries.push(Planetary {
            name: m.name,
            sun: m.sun.0,
            carrier: m.carrier,
            ring: match m.ring.0 {
                Some(n) => Ring::OnNode(n),
                None => Ring::Fixed,
            },
            sun_teeth: m.sun.1.teeth,
            ring_teeth: m.ring.1.teeth,
            planet_teeth: pl.wheel.teeth,
            sun_radius: radii.sun,
            ring_radius: radii.ring,
            planet_radius: radii.planet,
            pressure_angle: alpha,
            helix: beta,
            sun_mesh_stiffness: ks,
            ring_mesh_stiffness: kr,
            mesh_damping: set.mesh_damping,
            planet_bearing_stiffness: pl.bearing,
            planet_bearing_damping: pl.bearing_damping,
            planet_mass: pl.mass,
            planet_inertia: pl.inertia,
            planet_inertia_tilt: pl.inertia_tilt,
            planets,
        });
    }

    /// The radii of the wheels: given, or from the teeth and the set's module.
    fn radii(&mut self, set: &SetProps, m: &Members, helix_cos: f64) -> Option<Radii> {
        let module = set.module.as_ref();
        let mut radius = |w: &Wheel, what: &str| match wheel_radius(w, module, helix_cos) {
            Some(r) => Some(r),
            None => {
                self.err(e0405_wheel_size(what, &m.owner, m.span));
                None
            }
        };
        let rs = radius(&m.sun.1, "sun");
        let rr = radius(&m.ring.1, "ring");
        let rp = radius(&m.planets.wheel, "planets");
        Some(Radii {
            sun: rs?,
            ring: rr?,
            planet: rp?,
        })
    }

    /// The planets' nodes, generated, and their angles on the carrier of set `index`.
    fn planet_nodes(&mut self, m: &Members, index: usize) -> Vec<Planet> {
        let pl = &m.planets;
        let mut planets = Vec::new();
        for k in 0..pl.count as usize {
            let node = self.add_node(
                format!("{}.planet[{}]", m.name, k + 1),
                NodeOrigin::Planet {
                    set: PlanetaryId(index),
                    index: k + 1,
                },
                m.span,
            );
            let angle = match &pl.angles {
                Some(a) => a[k].clone(),
                None => Param::constant(equal_spacing(k, pl.count)),
            };
            planets.push(Planet { node, angle });
        }
        planets
    }

    /// Sun, carrier and a turning ring on three different nodes; true if so.
    fn members_apart(
        &mut self,
        owner: &str,
        span: Span,
        sun: NodeId,
        carrier: NodeId,
        ring: Option<NodeId>,
    ) -> bool {
        let named = [
            ("sun", Some(sun)),
            ("carrier", Some(carrier)),
            ("ring", ring),
        ];
        for i in 0..named.len() {
            for j in i + 1..named.len() {
                let (Some(a), Some(b)) = (named[i].1, named[j].1) else {
                    continue;
                };
                if a == b {
                    let node = self.m.nodes[a.0].name.clone();
                    self.err(e0413_one_node(owner, span, (named[i].0, named[j].0), &node));
                    return false;
                }
            }
        }
        true
    }
}

/// The angle of planet `k` of `count` equally spaced ones.
fn equal_spacing(k: usize, count: u32) -> f64 {
    2.0 * PI * k as f64 / count as f64
}

/// A wheel's radius: given, or `z m_n / (2 cos beta)` from its teeth and the set's module.
fn wheel_radius(w: &Wheel, module: Option<&Param>, helix_cos: f64) -> Option<Param> {
    if let Some(r) = &w.radius {
        return Some(r.clone());
    }
    let (z, m) = (w.teeth?, module?);
    Some(Param {
        value: z as f64 * m.value / (2.0 * helix_cos),
        grad: m
            .grad
            .iter()
            .map(|(d, g)| (*d, z as f64 / (2.0 * helix_cos) * g))
            .collect(),
    })
}

/// The error of a sun and ring that are not coaxial: by their teeth when all are given,
/// else by their radii.
fn misfit(m: &Members, r: &Radii) -> Option<Diagnostic> {
    if let (Some(zs), Some(zr), Some(zp)) = (m.sun.1.teeth, m.ring.1.teeth, m.planets.wheel.teeth) {
        // In u64: teeth may be any u32, and their sums must not wrap.
        let (zs, zr, zp) = (u64::from(zs), u64::from(zr), u64::from(zp));
        return (zr != zs + 2 * zp).then(|| e0408_teeth_misfit(&m.owner, m.span, (zs, zr, zp)));
    }
    let (rs, rr, rp) = (r.sun.value, r.ring.value, r.planet.value);
    ((rr - (rs + 2.0 * rp)).abs() > 1e-6 * rr)
        .then(|| e0408_radii_misfit(&m.owner, m.span, rr, rs + 2.0 * rp))
}

/// Where the planets sit, for the checks of `placement.rs`.
fn placement<'m>(m: &'m Members, r: &Radii, module: Option<&Param>) -> Placement<'m> {
    let pl = &m.planets;
    let angles: Vec<f64> = (0..pl.count as usize)
        .map(|k| match &pl.angles {
            Some(a) => a[k].value,
            None => equal_spacing(k, pl.count),
        })
        .collect();
    let with_module = module.filter(|_| pl.wheel.teeth.is_some());
    Placement {
        owner: &m.owner,
        angles,
        explicit: pl.angles.is_some(),
        spans: &pl.spans,
        arm: r.sun.value + r.planet.value,
        tip: r.planet.value + with_module.map_or(0.0, |m| m.value),
        has_module: with_module.is_some(),
        teeth_sum: m
            .sun
            .1
            .teeth
            .zip(m.ring.1.teeth)
            .map(|(a, b)| u64::from(a) + u64::from(b)),
    }
}

fn e0410_mesh_stiffness_twice(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0410", format!("{owner} gives its mesh stiffness twice"))
        .primary(span, "`mesh_stiffness` and a sun or ring mesh stiffness")
        .help("give `mesh_stiffness` for both meshes, or `sun_mesh_stiffness` and `ring_mesh_stiffness`")
}

fn e0405_wheel_size(what: &str, owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0405", format!("the {what} of {owner} has no size"))
        .primary(span, format!("the {what} needs `radius`, or `teeth` and the set's `module`"))
        .help(format!("add `teeth = ...` to the {what} and `module = ...` to the set, or give the {what} a `radius`"))
}

fn e0408_teeth_misfit(owner: &str, span: Span, (zs, zr, zp): (u64, u64, u64)) -> Diagnostic {
    Diagnostic::error("E0408", format!("the teeth of {owner} do not fit together"))
        .primary(
            span,
            format!(
                "ring {zr} teeth, but sun {zs} + 2 x planet {zp} = {}",
                zs + 2 * zp
            ),
        )
        .note("coaxial sun and ring need Zr = Zs + 2 Zp (standard, unshifted gears)")
        .help(format!(
            "give the ring {} teeth, or change the sun or planets",
            zs + 2 * zp
        ))
}

/// `ring` and `sum`: the ring's radius and the sun's plus twice the planets', in m.
fn e0408_radii_misfit(owner: &str, span: Span, ring: f64, sum: f64) -> Diagnostic {
    Diagnostic::error("E0408", format!("the radii of {owner} do not fit together"))
        .primary(
            span,
            format!("ring radius {ring} m, but sun + 2 x planet = {sum} m"),
        )
        .help("coaxial sun and ring need r_ring = r_sun + 2 r_planet")
}

/// `members`: the two that share node `node`.
fn e0413_one_node(owner: &str, span: Span, members: (&str, &str), node: &str) -> Diagnostic {
    let (a, b) = members;
    Diagnostic::error(
        "E0413",
        format!("the {a} and the {b} of {owner} sit on one node"),
    )
    .primary(span, format!("both on `{node}`"))
    .note("members of a planetary set on one node turn together, which locks the set (or, with a fixed ring, the drive)")
    .help(format!("put the {a} and the {b} on nodes of their own"))
}
