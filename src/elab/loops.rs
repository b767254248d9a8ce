//! The kinematics of the drive as diagnostics: loops of gears, shafts and springs whose
//! ratios do not close, the sense each node turns in when the motors drive, motors that
//! drive against each other, and drives that cannot turn steadily as one body.

use super::kinematics::{Applied, Kinematics};
use super::wording::fmt_num;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use std::f64::consts::PI;

/// A motor's synchronous speed may differ from what the gear train gives it by this much
/// (relative) before the motors are said to fight: slips of a few percent are normal.
const SPEED_MISMATCH: f64 = 0.05;

/// The most element names a message lists.
const LISTED: usize = 8;

/// One relation between node speeds and the element that makes it.
struct Link {
    element: String,
    /// "mesh `m12`"
    owner: String,
    span: Span,
    relation: Vec<(usize, f64)>,
}

impl Elab<'_> {
    /// Follows every torque-carrying element's relation between node speeds, in source
    /// order, reports the loops that cannot turn, and sets each node's driven sense.
    pub(crate) fn kinematics(&mut self) -> Kinematics {
        let links = self.links();
        let n = self.m.nodes.len();
        let mut k = Kinematics::new(n);
        let mut adjacent: Vec<Vec<usize>> = vec![Vec::new(); n];
        // An element of several relations (a planetary set) is reported once.
        let mut reported: std::collections::HashSet<&str> = Default::default();
        for (i, link) in links.iter().enumerate() {
            let d = match k.apply(&link.relation) {
                Applied::Accepted | Applied::Implied => {
                    for &(node, _) in &link.relation {
                        adjacent[node].push(i);
                    }
                    continue;
                }
                Applied::Unusable => continue,
                Applied::Jams => self.e0424_jammed_loop(&links, &adjacent, i, &k),
                Applied::Stops(nodes) => self.e0424_stopping_loop(&links, &adjacent, i, &nodes),
            };
            if reported.insert(&link.element) {
                self.err(d);
            }
        }
        self.driven_senses(&k);
        self.motors_together(&k);
        k
    }

    fn links(&self) -> Vec<Link> {
        let m = &self.m;
        let mut out = Vec::new();
        for s in &m.springs {
            if let (Some(b), Some(_)) = (s.b, &s.stiffness[Axis::Torsion.index()]) {
                out.push(self.link(&s.name, "spring", vec![(s.a.0, 1.0), (b.0, -1.0)]));
            }
        }
        for sh in &m.shafts {
            for w in sh.nodes.windows(2) {
                out.push(self.link(&sh.name, "shaft", vec![(w[0].0, 1.0), (w[1].0, -1.0)]));
            }
        }
        for me in &m.meshes {
            let (ga, gb) = (self.elements.gear_at(me.a), self.elements.gear_at(me.b));
            // A mesh gives its gears their radii; a gear without one meshes with none.
            let (Some(ra), Some(rb)) = (&ga.radius, &gb.radius) else {
                continue;
            };
            let sense = if me.kind == MeshKind::External {
                1.0
            } else {
                -1.0
            };
            let relation = vec![(ga.node.0, ra.value), (gb.node.0, sense * rb.value)];
            out.push(self.link(&me.name, "mesh", relation));
        }
        for p in &m.planetaries {
            let (rs, rp, rr) = (
                p.sun_radius.value,
                p.planet_radius.value,
                p.ring_radius.value,
            );
            for pl in &p.planets {
                // In the carrier's frame sun and planet mesh externally, planet and ring
                // internally: (w_s - w_c) r_s = -(w_p - w_c) r_p, (w_r - w_c) r_r = (w_p - w_c) r_p.
                let sun = vec![(p.sun.0, rs), (pl.node.0, rp), (p.carrier.0, -(rs + rp))];
                out.push(self.link(&p.name, "planetary", sun));
                let mut ring = vec![(pl.node.0, -rp), (p.carrier.0, -(rr - rp))];
                if let Ring::OnNode(r) = p.ring {
                    ring.push((r.0, rr));
                }
                out.push(self.link(&p.name, "planetary", ring));
            }
        }
        out.sort_by_key(|l| l.span.start);
        out
    }

    fn link(&self, name: &str, kind: &str, relation: Vec<(usize, f64)>) -> Link {
        Link {
            element: name.to_string(),
            owner: format!("{kind} `{name}`"),
            span: self.name_span(name),
            relation,
        }
    }

    /// The elements of accepted links that lead from the first node of `targets` to the
    /// others, in the order met (breadth first, so the shortest way round).
    fn path(&self, links: &[Link], adjacent: &[Vec<usize>], targets: &[usize]) -> Vec<usize> {
        let Some((&start, rest)) = targets.split_first() else {
            return Vec::new();
        };
        let mut came: Vec<Option<(usize, usize)>> = vec![None; adjacent.len()];
        let mut seen = vec![false; adjacent.len()];
        seen[start] = true;
        let mut queue = std::collections::VecDeque::from([start]);
        let mut left: Vec<usize> = rest.iter().copied().filter(|t| *t != start).collect();
        while let Some(x) = queue.pop_front() {
            left.retain(|t| *t != x);
            if left.is_empty() {
                break;
            }
            for &li in &adjacent[x] {
                for &(y, _) in &links[li].relation {
                    if !seen[y] {
                        seen[y] = true;
                        came[y] = Some((li, x));
                        queue.push_back(y);
                    }
                }
            }
        }
        let mut used: Vec<usize> = Vec::new();
        for &t in rest {
            let mut chain = Vec::new();
            let mut at = t;
            while let Some((li, prev)) = came[at] {
                chain.push(li);
                at = prev;
            }
            for li in chain.into_iter().rev() {
                if !used.contains(&li) {
                    used.push(li);
                }
            }
        }
        used
    }

    /// Distinct element names of links, in order.
    fn elements_of(links: &[Link], which: &[usize]) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for &li in which {
            if !out.iter().any(|o| links[*o].element == links[li].element) {
                out.push(li);
            }
        }
        out
    }

    fn e0424_jammed_loop(
        &self,
        links: &[Link],
        adjacent: &[Vec<usize>],
        i: usize,
        k: &Kinematics,
    ) -> Diagnostic {
        let closing = &links[i];
        let nodes: Vec<usize> = closing.relation.iter().map(|(n, _)| *n).collect();
        let path = Self::elements_of(links, &self.path(links, adjacent, &nodes));
        let path: Vec<usize> = path
            .into_iter()
            .filter(|li| links[*li].element != closing.element)
            .collect();
        let names = name_list(path.iter().map(|li| links[*li].element.as_str()));
        let mut d = Diagnostic::error(
            "E0424",
            format!("{} closes a loop that cannot turn", closing.owner),
        );
        let ratios = match closing.relation.as_slice() {
            [(a, ca), (b, cb)] => k.ratio(*b, *a).map(|through| (*a, *b, -ca / cb, through)),
            _ => None,
        };
        d = match ratios {
            Some((a, b, own, through)) => {
                let (an, bn) = (&self.m.nodes[a].name, &self.m.nodes[b].name);
                d.primary(
                    closing.span,
                    format!(
                        "it makes `{bn}` turn {}; through {names} it turns {}",
                        sense(own, an),
                        sense(through, an)
                    ),
                )
            }
            None => d.primary(
                closing.span,
                format!("with it, the loop through {names} cannot turn at all"),
            ),
        };
        for li in path.iter().take(LISTED) {
            d = d.secondary(links[*li].span, "in the loop");
        }
        d = d.note(
            "around a loop of gears, shafts and springs the speed ratios must multiply to 1 \
             (an external mesh reverses the sense); otherwise the real gears jam, and the \
             model's elastic elements would wind up without end as the drive turns",
        );
        d.help(match ratios {
            Some((_, _, own, through)) if own * through < 0.0 => {
                "an odd number of external meshes jams a loop: remove the element that closes \
                 it, or give the loop an even number of external meshes"
                    .to_string()
            }
            Some((_, _, own, through)) => format!(
                "the ratios around the loop multiply to {}, not 1: make the teeth (or radii) \
                 of its gears agree, or remove the element that closes the loop",
                times(own / through).trim_end_matches(" x")
            ),
            None => "remove the element that closes the loop, or make its ratio agree with \
                     the rest of the loop"
                .to_string(),
        })
    }

    fn e0424_stopping_loop(
        &self,
        links: &[Link],
        adjacent: &[Vec<usize>],
        i: usize,
        stopped: &[usize],
    ) -> Diagnostic {
        let closing = &links[i];
        let nodes: Vec<usize> = closing.relation.iter().map(|(n, _)| *n).collect();
        let path: Vec<usize> = Self::elements_of(links, &self.path(links, adjacent, &nodes))
            .into_iter()
            .filter(|li| links[*li].element != closing.element)
            .collect();
        let names = name_list(path.iter().map(|li| links[*li].element.as_str()));
        let held = name_list(stopped.iter().map(|n| self.m.nodes[*n].name.as_str()));
        let mut d = Diagnostic::error(
            "E0424",
            format!(
                "{} closes a loop that holds part of the drive",
                closing.owner
            ),
        )
        .primary(
            closing.span,
            format!("with {names}, it keeps {held} from turning"),
        );
        for li in path.iter().take(LISTED) {
            d = d.secondary(links[*li].span, "in the loop");
        }
        d.note("the ratios of this loop can only be met with those nodes at rest")
            .help("remove the element that closes the loop, or change its ratio")
    }

    /// Each node's sense of turning relative to the first motor whose rotor moves with it
    /// in every motion of the drive; 0 where no motor fixes it.
    fn driven_senses(&mut self, k: &Kinematics) {
        let rotors: Vec<usize> = self.m.motors.iter().map(|m| m.rotor.0).collect();
        for x in 0..self.m.nodes.len() {
            let sense = rotors.iter().find_map(|&r| k.sense(x, r));
            self.m.nodes[x].direction = sense.unwrap_or(Sense::Open);
            self.m.nodes[x].spin = rotors
                .iter()
                .find_map(|&r| k.ratio(x, r).filter(|v| v.is_finite() && *v != 0.0));
        }
    }

    /// Motors the gear train ties together must turn their rotors the same way (a motor
    /// drives in its positive sense), at speeds near their synchronous speeds' ratio.
    fn motors_together(&mut self, k: &Kinematics) {
        for j in 1..self.m.motors.len() {
            for i in 0..j {
                let (mi, mj) = (&self.m.motors[i], &self.m.motors[j]);
                let (Some(ratio), Some(sense)) = (
                    k.ratio(mj.rotor.0, mi.rotor.0),
                    k.sense(mj.rotor.0, mi.rotor.0),
                ) else {
                    continue;
                };
                let d = if sense == Sense::Negative {
                    Some(self.e0426_motors_fight(i, j))
                } else {
                    let wanted = synchronous(mj) / synchronous(mi);
                    let off = ratio / wanted - 1.0;
                    (off.abs() > SPEED_MISMATCH)
                        .then(|| self.w0413_motor_speeds_differ(i, j, ratio))
                };
                if let Some(d) = d {
                    self.cx.sink.push(d);
                    break;
                }
            }
        }
    }

    fn e0426_motors_fight(&self, i: usize, j: usize) -> Diagnostic {
        let (a, b) = (&self.m.motors[i].name, &self.m.motors[j].name);
        Diagnostic::error("E0426", format!("motors `{a}` and `{b}` drive against each other"))
            .primary(self.name_span(b), format!("the gear train turns its rotor against `{a}`'s"))
            .secondary(self.name_span(a), "the other motor")
            .note("a motor drives its rotor in the positive sense; the gear train makes the two rotors turn in opposite senses, so their torques oppose")
            .help("connect the motors so that their rotors turn the same way (an even number of external meshes between them), or drive with one of them")
    }

    fn w0413_motor_speeds_differ(&self, i: usize, j: usize, ratio: f64) -> Diagnostic {
        let (mi, mj) = (&self.m.motors[i], &self.m.motors[j]);
        let rpm = |w: f64| fmt_num(w * 60.0 / (2.0 * PI));
        Diagnostic::warning(
            "W0413",
            format!("motors `{}` and `{}` cannot both run near their synchronous speeds", mi.name, mj.name),
        )
        .primary(
            self.name_span(&mj.name),
            format!(
                "at `{}`'s {} rpm the gear train turns this rotor at {} rpm; its synchronous speed is {} rpm",
                mi.name,
                rpm(synchronous(mi)),
                rpm(synchronous(mi) * ratio),
                rpm(synchronous(mj))
            ),
        )
        .secondary(self.name_span(&mi.name), "the other motor")
        .note("one of them would run far from its rated slip, braking the other")
        .help("check the motors' pole pairs and supply frequencies against the ratio of the gears between them")
    }
}

/// The synchronous mechanical speed of a motor at its nominal supply, in rad/s.
fn synchronous(m: &Motor) -> f64 {
    2.0 * PI * m.supply.frequency.value / f64::from(m.pole_pairs)
}

/// "the other way at 2 x the speed of `n1`"
fn sense(ratio: f64, of: &str) -> String {
    let way = if ratio < 0.0 {
        "the other way"
    } else {
        "the same way"
    };
    let size = ratio.abs();
    if (size - 1.0).abs() <= 1e-9 {
        format!("{way} at the speed of `{of}`")
    } else {
        format!("{way} at {} the speed of `{of}`", times(size))
    }
}

/// "2 x", and for ratios beyond f64 (a long train of stages) what they are beyond.
fn times(size: f64) -> String {
    if size == 0.0 {
        "less than 1e-300 x".to_string()
    } else if size.is_infinite() {
        "more than 1e300 x".to_string()
    } else {
        format!("{} x", fmt_num(size))
    }
}

/// "`a`, `b` and `c`", at most [`LISTED`] names and how many more.
pub(crate) fn name_list<'n>(names: impl Iterator<Item = &'n str>) -> String {
    let all: Vec<String> = names.map(|n| format!("`{n}`")).collect();
    match all.len() {
        0 => "the rest of the drive".to_string(),
        1 => all[0].clone(),
        n if n <= LISTED => format!("{} and {}", all[..n - 1].join(", "), all[n - 1]),
        n => format!("{} and {} more", all[..LISTED].join(", "), n - LISTED),
    }
}

impl Elab<'_> {
    /// A steady start needs a drive that turns as one body: exactly one motion, in which
    /// the motors' rotors turn (what the steady solver looks for).
    pub(crate) fn steady_needs_one_motion(&mut self, k: &Kinematics) {
        if self.cx.sink.has_errors() || self.timeline.steady_starts().is_empty() {
            return;
        }
        let Some(rotor) = self.m.motors.first().map(|m| m.rotor.0) else {
            return;
        };
        let group = k.group(rotor);
        let grounded: Vec<&Spring> = self
            .m
            .springs
            .iter()
            .filter(|s| s.b.is_none() && s.stiffness[Axis::Torsion.index()].is_some())
            .filter(|s| k.group(s.a.0) == group)
            .collect();
        let nodes: Vec<usize> = grounded.iter().map(|s| s.a.0).collect();
        let free = k.freedoms(rotor) - k.held_freedoms(&nodes);
        if free == 1 {
            return;
        }
        let why = if free == 0 {
            let names = name_list(grounded.iter().map(|s| s.name.as_str()));
            let hold = if grounded.len() == 1 { "holds" } else { "hold" };
            (
                format!("{names} {hold} the drive to ground: it cannot turn steadily"),
                "use `initial = rest`, or drop the torsional stiffness to ground".to_string(),
            )
        } else {
            let sets: Vec<&str> = self
                .m
                .planetaries
                .iter()
                .filter(|p| matches!(p.ring, Ring::OnNode(_)) && k.group(p.sun.0) == group)
                .map(|p| p.name.as_str())
                .collect();
            (
                format!(
                    "with its turning ring, {} lets the drive turn in {free} independent ways",
                    name_list(sets.iter().copied())
                ),
                "tie the ring to the drive or fix it (`ring fixed`), or use `initial = rest`"
                    .to_string(),
            )
        };
        for (sim, span) in self.timeline.steady_starts().to_vec() {
            self.err(e0425_no_steady_motion(&sim, span, (&why.0, &why.1)));
        }
    }
}

/// `(why, help)`: what keeps the drive from turning as one body, and what to do.
fn e0425_no_steady_motion(sim: &str, span: Span, (why, help): (&str, &str)) -> Diagnostic {
    Diagnostic::error(
        "E0425",
        format!("simulation `{sim}` cannot start from a steady operating point"),
    )
    .primary(span, why)
    .note("a steady start turns the whole drive as one body at the speed where the motors carry the load")
    .help(help)
}
