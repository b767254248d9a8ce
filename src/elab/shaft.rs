//! Shafts as beam elements between nodes, with their materials and generated interior
//! nodes.

use super::mech::add_grad;
use super::mech::Blk;
use super::props::{key, Got, Key, Props};
use super::symbols::DeclKind;
use super::values::Check;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;

/// More elements than this per shaft is a typo, not a model.
const MAX_SHAFT_ELEMENTS: u32 = 1000;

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
    key("beam", "`timoshenko` or `euler_bernoulli`"),
];

const MATERIAL_KEYS: &[Key] = &[
    key("E", "Young's modulus in Pa"),
    key("G", "the shear modulus in Pa"),
    key("rho", "the density in kg/m^3"),
];

impl<'a> Elab<'a> {
    pub(crate) fn material(&mut self, p: &mut Props<'a>) -> Option<Material> {
        let sym = match p.find("material") {
            Some((_, value, module)) => match &value.kind {
                ast::ExprKind::Name(path) => {
                    let role = format!("the material of {}", p.owner);
                    self.resolve(module, path, &[DeclKind::Material], &role)
                }
                _ => {
                    self.err(e0414_unnamed_material(&p.owner, value.span));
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

    pub(crate) fn shaft(&mut self, b: Blk<'a>) {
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
        self.elements.add_shaft_end(x.text());
        self.elements.add_shaft_end(y.text());
        let na = self.node_of_path(x, 0, &role);
        let nb = self.node_of_path(y, 0, &role);
        if self.self_loop(b, na, nb, x, y, "a shaft joins two different nodes") {
            return;
        }
        let mut p = self.block_props(b, SHAFT_KEYS, &[]);
        let length = self.num(&mut p, "length", Dim::LENGTH, Check::Positive);
        let diameter = self.num(&mut p, "diameter", Dim::LENGTH, Check::Positive);
        let bore = self.num(&mut p, "bore", Dim::LENGTH, Check::NonNegative);
        let elements = self.int(&mut p, "elements", 1);
        let beam = self.choice(&mut p, "beam", &["timoshenko", "euler_bernoulli"]);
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
                self.err(e0402_too_many_elements(&p.owner, span, n));
                None
            }
            g => g.ok(),
        };
        if let (Some(d), Some(bo)) = (&diameter, &bore) {
            if bo.value >= d.value {
                let span = p.find("bore").map_or(p.span, |(_, v, _)| v.span);
                self.err(e0402_bore_too_large(&p.owner, span, (bo.value, d.value)));
                self.finish(p);
                return;
            }
        }
        if let (true, Some(l), Some(d), Some(bo)) = (beam.is_absent(), &length, &diameter, &bore) {
            self.warn_theory_switch(&p.owner, b, [l, d, bo]);
        }
        let beam = beam_theory(beam, [&length, &diameter, &bore]);
        let physical = material
            .as_ref()
            .is_none_or(|m| self.poisson_in_range(&mut p, m));
        self.finish(p);
        let (Some(a), Some(bn), Some(length), Some(diameter), Some(bore), Some(n), Some(material)) =
            (na, nb, length, diameter, bore, elements, material)
        else {
            return;
        };
        let (Some(beam), true) = (beam, physical) else {
            return;
        };
        let idx = self.m.shafts.len();
        let name = Self::name_of(b);
        let nodes = self.shaft_nodes(b, idx, (a, bn), n as usize);
        self.elements.register(name.clone(), DeclKind::Shaft, idx);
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
            beam,
        });
    }

    /// A shaft whose default theory its design variables' bounds would switch (first-order
    /// estimate of the slenderness at the corners of the bounds, exact for a variable that
    /// scales one length): the bending frequencies would step by about 1 % where it switches.
    fn warn_theory_switch(&mut self, owner: &str, b: Blk<'a>, sizes: [&Param; 3]) {
        let (s, grad) = slenderness(sizes);
        let (mut lo, mut hi) = (s, s);
        let mut movers = Vec::new();
        for (id, g) in &grad {
            let Some(dv) = self.m.designs.get(id.0).filter(|_| *g != 0.0) else {
                continue;
            };
            let [a, c] = [dv.lower, dv.upper].map(|bound| g * (bound - dv.nominal));
            lo += a.min(c);
            hi += a.max(c);
            movers.push(format!("`{}`", dv.name));
        }
        if lo < BeamTheory::SQUAT && hi >= BeamTheory::SQUAT {
            let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
            self.warn(w0414_theory_switches(owner, span, (lo, hi), &movers));
        }
    }

    /// Poisson's ratio `nu = E / (2 G) - 1` of an isotropic material is at most 1/2; a larger
    /// one is a slip in `E` or `G` (a factor 10 in `G` makes `nu` about 12), which would give a
    /// Timoshenko shaft its shear coefficient and any shaft its torsion. `E` and `G` are
    /// positive, so `nu > -1` holds already.
    fn poisson_in_range(&mut self, p: &mut Props<'a>, m: &Material) -> bool {
        let nu = m.e.value / (2.0 * m.g.value) - 1.0;
        if nu <= MAX_POISSON {
            return true;
        }
        let span = ["G", "E", "material"]
            .iter()
            .find_map(|k| p.find(k).map(|(_, v, _)| v.span))
            .unwrap_or(p.span);
        self.err(e0434_poisson_out_of_range(
            &p.owner,
            span,
            (m.e.value, m.g.value, nu),
        ));
        false
    }

    /// The nodes of shaft `idx` from end to end: its ends and, between them, the interior
    /// nodes its `n` elements make.
    fn shaft_nodes(
        &mut self,
        b: Blk<'a>,
        idx: usize,
        (a, bn): (NodeId, NodeId),
        n: usize,
    ) -> Vec<NodeId> {
        let name = Self::name_of(b);
        let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
        let mut nodes = vec![a];
        for k in 1..n {
            let origin = NodeOrigin::ShaftInterior {
                shaft: ShaftId(idx),
                index: k,
            };
            nodes.push(self.add_node(format!("{name}[{k}]"), origin, span));
        }
        nodes.push(bn);
        nodes
    }

    /// The distance between two positioned nodes, with its derivatives.
    pub(crate) fn distance(&self, a: NodeId, b: NodeId) -> Option<Param> {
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
}

/// Poisson's ratio of an isotropic material lies in (-1, 1/2].
const MAX_POISSON: f64 = 0.5;

/// The shaft's `beam`, or without it the default for its slenderness; `None` when the word is
/// wrong (reported) or the slenderness unknown.
fn beam_theory(
    word: Got<&str>,
    [length, diameter, bore]: [&Option<Param>; 3],
) -> Option<BeamTheory> {
    match word {
        Got::Ok("timoshenko") => Some(BeamTheory::Timoshenko),
        Got::Ok(_) => Some(BeamTheory::EulerBernoulli),
        Got::Absent => Some(default_theory(
            length.as_ref()?,
            diameter.as_ref()?,
            bore.as_ref()?,
        )),
        Got::Bad => None,
    }
}

/// The theory of a shaft without a `beam` key: Timoshenko where the shaft is squat.
fn default_theory(length: &Param, outer: &Param, inner: &Param) -> BeamTheory {
    if slenderness([length, outer, inner]).0 < BeamTheory::SQUAT {
        BeamTheory::Timoshenko
    } else {
        BeamTheory::EulerBernoulli
    }
}

/// `L / r_g` with `r_g = sqrt(I / A) = sqrt(D^2 + d^2) / 4` for a circular tube, and its
/// derivatives by design variable.
fn slenderness([length, outer, inner]: [&Param; 3]) -> (f64, Vec<(DesignId, f64)>) {
    let (d, b) = (outer.value, inner.value);
    let gyration = (d * d + b * b).sqrt() / 4.0;
    let s = length.value / gyration;
    let mut grad = Vec::new();
    for (id, g) in &length.grad {
        add_grad(&mut grad, *id, g / gyration);
    }
    // d r_g = (D dD + d dd) / (16 r_g), and d s = -s / r_g d r_g.
    for (p, v) in [(outer, d), (inner, b)] {
        for (id, g) in &p.grad {
            add_grad(&mut grad, *id, -s * v * g / (16.0 * gyration * gyration));
        }
    }
    (s, grad)
}

/// A shaft's diameter grows with the cube root of its torque, so within one drive (gear
/// ratios up to some thousands) diameters stay within about 30 x of each other, while a
/// unit slip (m for mm) is 1000 x. Lengths vary more (a coupling stub beside a line shaft).
const DIAMETER_SPREAD: f64 = 30.0;
const LENGTH_SPREAD: f64 = 300.0;

impl Elab<'_> {
    /// Shafts far out of scale with the drive's others, by diameter or length: each is
    /// compared with the (lower) median of all, which a few slips cannot move.
    pub(crate) fn shaft_scales(&mut self) {
        if self.m.shafts.len() < 2 {
            return;
        }
        let median = |values: Vec<f64>| {
            let mut v = values;
            v.sort_by(f64::total_cmp);
            v[(v.len() - 1) / 2]
        };
        let d_mid = median(
            self.m
                .shafts
                .iter()
                .map(|s| s.outer_diameter.value)
                .collect(),
        );
        let l_mid = median(self.m.shafts.iter().map(|s| s.length.value).collect());
        for i in 0..self.m.shafts.len() {
            let s = &self.m.shafts[i];
            let (name, d, l) = (s.name.clone(), s.outer_diameter.value, s.length.value);
            for (what, key, v, mid, spread) in [
                ("diameter", "diameter", d, d_mid, DIAMETER_SPREAD),
                ("length", "length", l, l_mid, LENGTH_SPREAD),
            ] {
                let factor = (v / mid).max(mid / v);
                if factor > spread && factor.is_finite() {
                    let span = self
                        .value_span(&name, None, key)
                        .unwrap_or_else(|| self.name_span(&name));
                    self.cx.sink.push(w0411_out_of_scale(
                        &name,
                        what,
                        (v, mid, factor),
                        span,
                        spread,
                    ));
                    break;
                }
            }
        }
    }
}

fn e0414_unnamed_material(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0414", format!("the material of {owner} must be named"))
        .primary(span, "expected a material name")
        .help("write `material = steel` (after `import materials.steel`)")
}

fn e0402_too_many_elements(owner: &str, span: Span, n: u32) -> Diagnostic {
    Diagnostic::error("E0402", format!("{owner} asks for {n} beam elements"))
        .primary(span, format!("at most {MAX_SHAFT_ELEMENTS} per shaft"))
        .help("a few elements per shaft section resolve its low modes; split a long shaft at its bearings and gears")
}

/// `(bore, diameter)` in m.
fn e0402_bore_too_large(owner: &str, span: Span, (bore, diameter): (f64, f64)) -> Diagnostic {
    Diagnostic::error(
        "E0402",
        format!("the bore of {owner} is not smaller than its diameter"),
    )
    .primary(span, format!("bore {bore} m, diameter {diameter} m"))
    .help("the bore (inner diameter) must be smaller than the outer diameter")
}

/// `(E, G, nu)`, in Pa and plain.
fn e0434_poisson_out_of_range(owner: &str, span: Span, (e, g, nu): (f64, f64, f64)) -> Diagnostic {
    use super::wording::fmt_num;
    Diagnostic::error(
        "E0434",
        format!("the material of {owner} has no physical Poisson's ratio"),
    )
    .primary(
        span,
        format!(
            "E = {} Pa and G = {} Pa make nu = E / (2 G) - 1 = {nu:.2}",
            fmt_num(e),
            fmt_num(g),
        ),
    )
    .note("an isotropic material's nu = E / (2 G) - 1 is at most 0.5 (steel's is 0.3); a Timoshenko shaft's shear coefficient is made from it")
    .help("check `E` and `G` and their units (steel: E = 210 GPa, G = 81 GPa)")
}

/// `(lowest, highest)` slenderness over the bounds.
fn w0414_theory_switches(
    owner: &str,
    span: Span,
    (lo, hi): (f64, f64),
    movers: &[String],
) -> Diagnostic {
    Diagnostic::warning(
        "W0414",
        format!("the beam theory of {owner} switches within its design variables' bounds"),
    )
    .primary(
        span,
        format!(
            "L / r_g from {lo:.1} to {hi:.1} over the bounds of {}; Timoshenko below {}",
            movers.join(", "),
            BeamTheory::SQUAT
        ),
    )
    .note("where the default theory switches, the shaft's bending frequencies step by about 1 %, which an optimization sees as a jump")
    .help("name the theory, `beam = timoshenko` (or `euler_bernoulli`), so it stays as the design moves")
}

fn w0411_out_of_scale(
    name: &str,
    what: &str,
    (v, mid, factor): (f64, f64, f64),
    span: Span,
    spread: f64,
) -> Diagnostic {
    let more = if v > mid { "larger" } else { "smaller" };
    Diagnostic::warning(
        "W0411",
        format!("the {what} of shaft `{name}` is out of scale with the drive's other shafts"),
    )
    .primary(
        span,
        format!(
            "{} m, {} x {more} than the drive's typical {} m",
            super::wording::fmt_num(v),
            super::wording::fmt_num(factor.round()),
            super::wording::fmt_num(mid)
        ),
    )
    .note(format!("the {what}s of one drive's shafts rarely differ by more than {spread} x; a unit slip (m for mm) makes 1000 x"))
    .help(format!("check the {what} and its unit"))
}
