//! Rigid meshes as constraints. A mesh with `stiffness = rigid` does not deflect along its
//! line of action: `w . q = 0`, with `w` the mesh vector an elastic mesh's stiffness
//! `k w w^T` is built from. Each such constraint eliminates one coordinate exactly, `q = T q_r`,
//! and the matrices become `T^T M T`, `T^T C T`, `T^T K T` (Friswell, Penny, Garvey & Lees,
//! *Dynamics of Rotating Machines*, 2010, on geared systems), instead of a stiff spring that
//! double precision cannot resolve beside the drive's shafts.
//!
//! Which coordinate goes: of the constraint's coordinates (after substituting those already
//! eliminated), a torsion not needed by the simulation (a motor's rotor, a load's node, a
//! planetary set's nodes) with the largest `|w|` entry, so that every coefficient of `T` is
//! at most one in size and a torsional and a planar model keep the same rotations; failing
//! that, the largest `|w|` entry of any coordinate. `T` depends on the gears' radii, so its
//! derivatives come from the same elimination run on dual numbers seeded by each design
//! variable, and `dK_r/db = dT^T K T + T^T dK/db T + T^T K dT`.

use super::dofs::{DofMap, Eliminated};
use super::{designs_of, seed, AssembleError, Entries, Expansion, MeshGeometry, System};
use crate::ad::Dual;
use crate::model::*;
use std::collections::BTreeMap;

/// A constraint whose coordinates, once those eliminated before are substituted, are all
/// below this fraction of its largest entry repeats the others: a loop of rigid meshes whose
/// ratios close (E0424 rejects those that do not).
const REDUNDANT: f64 = 1e-12;

/// A linear combination of coordinates.
type Terms = Vec<(usize, Dual)>;

/// A matrix by rows, each a list of (column, value).
type Rows = Vec<Vec<(usize, f64)>>;

/// Names the dependent coordinate of constraint `row`, given its substituted terms.
type Pick<'a> = dyn FnMut(usize, &[(usize, Dual)]) -> Option<usize> + 'a;

/// `q = T q_r` with its derivatives.
pub struct Reduction {
    /// Per coordinate of the full set, its expression in the reduced coordinates.
    t: Rows,
    /// Per design variable (by `DesignId`) that moves `T`: dT, row by row.
    dt: Vec<(DesignId, Rows)>,
    dofs: DofMap,
}

/// The rigid meshes' constraints over `full`, eliminated; `None` when the model has none.
pub fn reduction(model: &Model, full: &DofMap, vary: Option<&[DesignId]>) -> Option<Reduction> {
    if !model.meshes.iter().any(|m| m.rigid) {
        return None;
    }
    let geometries: Vec<(usize, MeshGeometry)> = (model.meshes.iter().enumerate())
        .filter(|(_, m)| m.rigid)
        .map(|(i, m)| (i, MeshGeometry::new(model, m)))
        .collect();
    let kept = needed(model, full);
    let values = rows(model, full, &geometries, None);
    let mut pivots = Vec::new();
    let exprs = eliminate(full.len(), &values, &mut |row, terms| {
        let p = pivot(full, &kept, terms);
        pivots.push((row, p));
        p
    });
    let params: Vec<&Param> = geometries.iter().flat_map(|(_, g)| g.params()).collect();
    let designs = designs_of(&params, vary);
    let rates: Vec<(DesignId, Vec<Option<Terms>>)> = designs
        .iter()
        .map(|&d| {
            let seeded = rows(model, full, &geometries, Some(d));
            let e = eliminate(full.len(), &seeded, &mut |row, _| {
                pivots.iter().find(|(r, _)| *r == row).and_then(|x| x.1)
            });
            (d, e)
        })
        .collect();
    Some(Reduction::new(model, full, &exprs, &rates, &pivots))
}

/// The coordinates the simulation reads by index: motors' rotors, loads' nodes, every node
/// of a planetary set.
fn needed(model: &Model, full: &DofMap) -> Vec<bool> {
    let mut kept = vec![false; full.len()];
    let mut keep = |n: NodeId, axes: &[Axis]| {
        for &a in axes {
            if let Some(i) = full.get(n, a) {
                kept[i] = true;
            }
        }
    };
    for m in &model.motors {
        keep(m.rotor, &[Axis::Torsion]);
    }
    for l in &model.loads {
        keep(l.node, &[Axis::Torsion]);
    }
    for p in &model.planetaries {
        let ring = match p.ring {
            Ring::OnNode(r) => Some(r),
            Ring::Fixed => None,
        };
        let nodes = [p.sun, p.carrier].into_iter().chain(ring);
        for n in nodes.chain(p.planets.iter().map(|pl| pl.node)) {
            keep(n, &Axis::ALL);
        }
    }
    kept
}

/// Each rigid mesh's `w` over the full coordinates, seeded with design `d`'s derivatives.
fn rows(
    model: &Model,
    full: &DofMap,
    geometries: &[(usize, MeshGeometry)],
    d: Option<DesignId>,
) -> Vec<(usize, Terms)> {
    geometries
        .iter()
        .map(|(i, g)| {
            let me = &model.meshes[*i];
            let (ga, gb) = (&model.gears[me.a.0], &model.gears[me.b.0]);
            let map = full.node(ga.node).into_iter().chain(full.node(gb.node));
            let w = g.line(&seed(&g.params(), d));
            let terms = map
                .zip(w.iter())
                .filter_map(|(k, v)| k.map(|k| (k, *v)))
                .filter(|(_, v)| v.re != 0.0 || v.eps != 0.0)
                .collect();
            (*i, terms)
        })
        .collect()
}

/// The dependent coordinate of a constraint (after substitution), or `None` if it repeats
/// the constraints before it.
fn pivot(full: &DofMap, kept: &[bool], terms: &[(usize, Dual)]) -> Option<usize> {
    let largest = terms.iter().fold(0.0f64, |m, (_, v)| m.max(v.re.abs()));
    let live = |&&(i, v): &&(usize, Dual)| v.re.abs() > REDUNDANT * largest && !kept[i];
    let torsion = |&&(i, _): &&(usize, Dual)| full.dofs[i].1 == Axis::Torsion;
    let best = |it: Vec<&(usize, Dual)>| {
        it.into_iter()
            .fold(None, |b: Option<(usize, f64)>, &(i, v)| match b {
                Some((_, m)) if m >= v.re.abs() => b,
                _ => Some((i, v.re.abs())),
            })
            .map(|(i, _)| i)
    };
    let free: Vec<&(usize, Dual)> = terms.iter().filter(live).collect();
    let any: Vec<&(usize, Dual)> = terms
        .iter()
        .filter(|(_, v)| v.re.abs() > REDUNDANT * largest)
        .collect();
    best(free.iter().copied().filter(torsion).collect())
        .or_else(|| best(free))
        .or_else(|| best(any))
}

/// Gaussian elimination of the constraints in order: each row has the coordinates eliminated
/// before substituted, then `pick` names its dependent coordinate, which is expressed in the
/// others and substituted into the expressions found before. Returns, per coordinate, its
/// expression in the coordinates that remain (`None` for those).
fn eliminate(n: usize, rows: &[(usize, Terms)], pick: &mut Pick) -> Vec<Option<Terms>> {
    let mut expr: Vec<Option<Terms>> = vec![None; n];
    for (row, terms) in rows {
        let substituted = substitute(terms, &expr);
        let Some(p) = pick(*row, &substituted) else {
            continue;
        };
        let wp = substituted.iter().find(|(i, _)| *i == p).map(|x| x.1);
        let Some(wp) = wp else { continue };
        let of_p: Terms = substituted
            .iter()
            .filter(|(i, _)| *i != p)
            .map(|&(i, w)| (i, -w / wp))
            .collect();
        for e in expr.iter_mut().flatten() {
            if e.iter().any(|(i, _)| *i == p) {
                *e = substitute(e, &single(p, &of_p, n));
            }
        }
        expr[p] = Some(of_p);
    }
    expr
}

fn single(p: usize, of_p: &Terms, n: usize) -> Vec<Option<Terms>> {
    let mut v = vec![None; n];
    v[p] = Some(of_p.clone());
    v
}

/// `terms` with every coordinate that has an expression replaced by it, summed per
/// coordinate in index order.
fn substitute(terms: &[(usize, Dual)], expr: &[Option<Terms>]) -> Terms {
    let mut acc: BTreeMap<usize, Dual> = BTreeMap::new();
    for &(i, w) in terms {
        match &expr[i] {
            Some(e) => {
                for &(j, c) in e {
                    *acc.entry(j).or_insert(Dual::new(0.0, 0.0)) += w * c;
                }
            }
            None => *acc.entry(i).or_insert(Dual::new(0.0, 0.0)) += w,
        }
    }
    acc.into_iter().collect()
}

impl Reduction {
    fn new(
        model: &Model,
        full: &DofMap,
        exprs: &[Option<Terms>],
        rates: &[(DesignId, Vec<Option<Terms>>)],
        pivots: &[(usize, Option<usize>)],
    ) -> Reduction {
        let mut index = vec![None; full.len()];
        let mut count = 0;
        for (i, e) in exprs.iter().enumerate() {
            if e.is_none() {
                index[i] = Some(count);
                count += 1;
            }
        }
        let at = |j: usize| index[j].unwrap_or(usize::MAX);
        let t = (exprs.iter().enumerate())
            .map(|(i, e)| match e {
                None => vec![(at(i), 1.0)],
                Some(e) => e.iter().map(|&(j, c)| (at(j), c.re)).collect(),
            })
            .collect();
        let dt = rates
            .iter()
            .map(|(d, es)| {
                let rows = es
                    .iter()
                    .map(|e| e.iter().flatten().map(|&(j, c)| (at(j), c.eps)).collect())
                    .collect();
                (*d, rows)
            })
            .collect();
        let by = |i: usize| {
            let row = pivots.iter().find(|(_, p)| *p == Some(i)).map(|x| x.0);
            row.map_or_else(String::new, |r| model.meshes[r].name.clone())
        };
        let eliminated = (exprs.iter().enumerate())
            .filter_map(|(i, e)| {
                let e = e.as_ref()?;
                let (node, axis) = full.dofs[i];
                // A coefficient zero at the design point may still move with it.
                let mut columns: Vec<usize> = e.iter().map(|x| x.0).collect();
                for (_, es) in rates {
                    columns.extend(es[i].iter().flatten().map(|x| x.0));
                }
                columns.sort_unstable();
                columns.dedup();
                let coefficient = |es: &[Option<Terms>], j: usize| {
                    es[i].as_ref()?.iter().find(|x| x.0 == j).map(|x| x.1)
                };
                let terms = columns
                    .into_iter()
                    .map(|j| {
                        let value = coefficient(exprs, j).map_or(0.0, |c| c.re);
                        let grad = (rates.iter())
                            .filter_map(|(d, es)| {
                                let c = coefficient(es, j)?;
                                (c.eps != 0.0).then_some((*d, c.eps))
                            })
                            .collect();
                        (at(j), Param { value, grad })
                    })
                    .collect();
                Some(Eliminated {
                    node,
                    axis,
                    mesh: by(i),
                    terms,
                })
            })
            .collect();
        let kept: Vec<bool> = exprs.iter().map(Option::is_none).collect();
        Reduction {
            t,
            dt,
            dofs: full.reduced(&kept, eliminated),
        }
    }

    /// `T^T X T`
    fn product(&self, x: &Entries) -> Entries {
        let mut out = Vec::with_capacity(x.0.len());
        for &(i, j, v) in &x.0 {
            for &(a, ta) in &self.t[i] {
                for &(b, tb) in &self.t[j] {
                    out.push((a, b, ta * v * tb));
                }
            }
        }
        Entries(out)
    }

    /// `dT^T X T + T^T X dT` for one design variable's `dT`.
    fn rate(&self, dt: &[Vec<(usize, f64)>], x: &Entries) -> Entries {
        let mut out = Vec::new();
        for &(i, j, v) in &x.0 {
            for &(a, da) in &dt[i] {
                for &(b, tb) in &self.t[j] {
                    out.push((a, b, da * v * tb));
                }
            }
            for &(a, ta) in &self.t[i] {
                for &(b, db) in &dt[j] {
                    out.push((a, b, ta * v * db));
                }
            }
        }
        Entries(out)
    }

    /// `T^T dX T + dT^T X T + T^T X dT` for design `d`.
    fn derivative(&self, d: usize, dx: &Entries, x: &Entries) -> Entries {
        let mut out = self.product(dx);
        if let Some((_, dt)) = self.dt.iter().find(|(id, _)| id.0 == d) {
            out.0.extend(self.rate(dt, x).0);
        }
        out
    }

    /// Every matrix of `sys` and its derivatives in the reduced coordinates.
    pub fn apply(&self, sys: &mut System) {
        sys.expansion = Some(Expansion {
            full: sys.dofs.clone(),
            t: self.t.clone(),
            m: sys.m.clone(),
        });
        let p = |x: &Entries| self.product(x);
        for (d, (dm, (dk, dc))) in (sys.dm.iter_mut())
            .zip(sys.dk.iter_mut().zip(sys.dc.iter_mut()))
            .enumerate()
        {
            *dm = self.derivative(d, dm, &sys.m);
            *dk = self.derivative(d, dk, &sys.k);
            *dc = self.derivative(d, dc, &sys.c);
        }
        for (s, rates) in sys.dk_dcarrier_db.iter_mut().enumerate() {
            for (d, r) in rates.iter_mut().enumerate() {
                *r = self.derivative(d, r, &sys.dk_dcarrier[s]);
            }
        }
        for (s, rates) in sys.dm_dcarrier_db.iter_mut().enumerate() {
            for (d, r) in rates.iter_mut().enumerate() {
                *r = self.derivative(d, r, &sys.dm_dcarrier[s]);
            }
        }
        for x in [&mut sys.m, &mut sys.k, &mut sys.c].into_iter().chain(
            (sys.dk_dcarrier.iter_mut())
                .chain(sys.dm_dcarrier.iter_mut())
                .chain(sys.dc_dcarrier.iter_mut()),
        ) {
            *x = p(x);
        }
        for part in &mut sys.stiffness_parts {
            part.entries = p(&part.entries);
        }
        sys.dofs = self.dofs.clone();
    }
}

/// The coordinates a simulation reads by index must stay: a rigid mesh between two of them
/// (two motors' rotors, a motor and a load on the gears' own nodes) has eliminated one.
pub fn kept_for_simulation(model: &Model, dofs: &DofMap) -> Result<(), AssembleError> {
    let mut needs: Vec<(NodeId, String)> = Vec::new();
    for m in &model.motors {
        needs.push((m.rotor, format!("the rotor of motor `{}`", m.name)));
    }
    for l in &model.loads {
        needs.push((l.node, format!("the node of load `{}`", l.name)));
    }
    for p in &model.planetaries {
        needs.push((
            p.carrier,
            format!("the carrier of planetary set `{}`", p.name),
        ));
        needs.push((p.sun, format!("the sun of planetary set `{}`", p.name)));
        if let Ring::OnNode(r) = p.ring {
            needs.push((r, format!("the ring of planetary set `{}`", p.name)));
        }
    }
    for (node, what) in needs {
        if let Some(e) = dofs.eliminated().iter().find(|e| e.node == node) {
            return Err(AssembleError::Eliminated {
                what,
                node: dofs.node_name(node).to_string(),
                mesh: e.mesh.clone(),
            });
        }
    }
    Ok(())
}
