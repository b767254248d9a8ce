//! Model to matrices: sparse M, C, K over a DOF set, and their exact derivatives with respect
//! to every design variable (element formulas evaluated with dual numbers, never finite
//! differences). Reads the [`Model`] only, never the AST.

pub mod constraints;
mod dofs;
pub mod elements;
pub mod gyroscopic;
pub mod loads;
pub mod motor;
pub mod planetary;
pub mod timoshenko;

pub use dofs::{Coordinate, DofMap, Eliminated};

use crate::ad::{Dual, Dual2, Scalar};
use crate::model::*;
use elements::MeshSide;
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{SMatrix, SVector, Vector3, Vector6};
use std::fmt;

/// Why assembly cannot build the matrices.
#[derive(Clone, Debug, PartialEq)]
pub enum AssembleError {
    /// A part of the model this version cannot assemble yet, named.
    NotYet { what: String },
    /// faer refused the triplets (it cannot for valid indices; kept typed, not a panic).
    Sparse(String),
    /// A rigid mesh eliminated a coordinate the simulation reads by index: `what` ("the
    /// rotor of motor `m1`") on node `node`, eliminated by mesh `mesh`.
    Eliminated {
        what: String,
        node: String,
        mesh: String,
    },
}

impl fmt::Display for AssembleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssembleError::NotYet { what } => write!(f, "{what} cannot be assembled yet"),
            AssembleError::Sparse(e) => write!(f, "sparse matrix construction failed: {e}"),
            AssembleError::Eliminated { what, node, mesh } => write!(
                f,
                "rigid mesh `{mesh}` eliminates the rotation of `{node}`, {what}, which the simulation needs as a coordinate of its own"
            ),
        }
    }
}

impl std::error::Error for AssembleError {}

impl AssembleError {
    /// The diagnostic code `drivec explain` knows.
    pub fn code(&self) -> &'static str {
        match self {
            AssembleError::NotYet { .. } => "E0460",
            AssembleError::Sparse(_) => "E0461",
            AssembleError::Eliminated { .. } => "E0462",
        }
    }

    /// What to do about it, in a line.
    pub fn hint(&self) -> String {
        match self {
            AssembleError::NotYet { .. } => {
                "leave that part out of the model, or run the analysis in another DOF set".into()
            }
            AssembleError::Sparse(_) => "report it with the file that gives it".into(),
            AssembleError::Eliminated { mesh, .. } => format!(
                "put the motor or load on a node joined to the gear's by a shaft or spring, or give mesh `{mesh}` a stiffness"
            ),
        }
    }
}

/// Entries of one matrix, as triplets; duplicates add up.
#[derive(Clone, Debug, Default)]
pub struct Entries(pub Vec<(usize, usize, f64)>);

impl Entries {
    fn push(&mut self, i: usize, j: usize, v: f64) {
        if v != 0.0 {
            self.0.push((i, j, v));
        }
    }

    pub fn to_sparse(&self, n: usize) -> Result<SparseColMat<usize, f64>, AssembleError> {
        let t: Vec<Triplet<usize, usize, f64>> = self
            .0
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t)
            .map_err(|e| AssembleError::Sparse(format!("{e:?}")))
    }

    /// `x^T A x`
    pub fn quadratic(&self, x: &[f64]) -> f64 {
        self.0.iter().map(|&(i, j, v)| x[i] * v * x[j]).sum()
    }
}

/// One element's share of a matrix, kept for energy shares per element.
#[derive(Clone, Debug)]
pub struct Part {
    pub element: String,
    pub entries: Entries,
}

/// The assembled mechanical system in one DOF set.
#[derive(Clone)]
pub struct System {
    pub dofs: DofMap,
    pub m: Entries,
    pub k: Entries,
    pub c: Entries,
    /// Per design variable (indexed by `DesignId`): dM/db, dK/db, dC/db.
    pub dm: Vec<Entries>,
    pub dk: Vec<Entries>,
    pub dc: Vec<Entries>,
    /// Stiffness by element, for strain-energy shares.
    pub stiffness_parts: Vec<Part>,
    /// Per planetary set: dK/d(carrier angle) and dM/d(carrier angle), exact, for the
    /// integrator's Jacobian (the planets' position angles turn with the carrier).
    pub dk_dcarrier: Vec<Entries>,
    pub dm_dcarrier: Vec<Entries>,
    /// dC/d(carrier angle): the planetary dampers' and Rayleigh damping's share.
    pub dc_dcarrier: Vec<Entries>,
    /// Per planetary set and design variable: d/db of dK/d(carrier angle) and of
    /// dM/d(carrier angle), exact (hyper-dual numbers).
    pub dk_dcarrier_db: Vec<Vec<Entries>>,
    pub dm_dcarrier_db: Vec<Vec<Entries>>,
    /// With rigid meshes, the way back to every coordinate: `None` without them.
    pub expansion: Option<Expansion>,
}

/// `q = T q_r` and the mass matrix over the full coordinates, so that what reports motion by
/// node (kinetic energy shares, a shape over every node) can give an eliminated gear its own.
#[derive(Clone, Debug)]
pub struct Expansion {
    pub full: DofMap,
    t: Vec<Vec<(usize, f64)>>,
    pub m: Entries,
}

impl Expansion {
    /// `T v_r`
    pub fn expand(&self, v: &[f64]) -> Vec<f64> {
        self.t
            .iter()
            .map(|row| row.iter().map(|&(j, c)| c * v[j]).sum())
            .collect()
    }

    /// `M v` over the full coordinates.
    pub fn mass_times(&self, v: &[f64]) -> Vec<f64> {
        let mut mv = vec![0.0; v.len()];
        for &(i, j, x) in &self.m.0 {
            mv[i] += x * v[j];
        }
        mv
    }
}

impl System {
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }
}

/// Which matrix an element adds to.
#[derive(Clone, Copy, PartialEq)]
enum Target {
    M,
    K,
    C,
}

struct Asm<'m> {
    model: &'m Model,
    sys: System,
    carrier: &'m [f64],
    scope: Scope<'m>,
}

/// Which elements an assembly covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    All,
    WithoutPlanetary,
    /// The planetary sets alone (with their share of Rayleigh damping): the part of the
    /// matrices that turns with the carriers.
    OnlyPlanetary,
}

/// What an assembly computes.
#[derive(Clone, Copy, Debug)]
pub struct Scope<'a> {
    pub which: Which,
    /// Keep entries whose value happens to be zero, so that the pattern does not depend on the
    /// carrier angle.
    pub keep_zeros: bool,
    /// Only these design variables' derivatives (all when `None`).
    pub vary: Option<&'a [DesignId]>,
}

impl Default for Scope<'_> {
    fn default() -> Self {
        Scope {
            which: Which::All,
            keep_zeros: false,
            vary: None,
        }
    }
}

/// Assembles M, K and C (Rayleigh damping plus discrete dampers) of `model` in `set`, with
/// every carrier at angle zero.
pub fn assemble(model: &Model, set: DofSet) -> Result<System, AssembleError> {
    assemble_at(model, set, &vec![0.0; model.planetaries.len()])
}

/// As [`assemble`], with the carrier of planetary set `i` turned by `carrier[i]` (rad).
pub fn assemble_at(model: &Model, set: DofSet, carrier: &[f64]) -> Result<System, AssembleError> {
    assemble_scoped(model, set, carrier, Scope::default())
}

/// As [`assemble_at`], for the elements and derivatives `scope` names.
pub fn assemble_scoped<'m>(
    model: &'m Model,
    set: DofSet,
    carrier: &'m [f64],
    scope: Scope<'m>,
) -> Result<System, AssembleError> {
    let dofs = DofMap::new(model, set);
    let nd = model.designs.len();
    let mut a = Asm {
        model,
        sys: System {
            dofs,
            m: Entries::default(),
            k: Entries::default(),
            c: Entries::default(),
            dm: vec![Entries::default(); nd],
            dk: vec![Entries::default(); nd],
            dc: vec![Entries::default(); nd],
            stiffness_parts: Vec::new(),
            dk_dcarrier: vec![Entries::default(); model.planetaries.len()],
            dm_dcarrier: vec![Entries::default(); model.planetaries.len()],
            dc_dcarrier: vec![Entries::default(); model.planetaries.len()],
            dk_dcarrier_db: vec![vec![Entries::default(); nd]; model.planetaries.len()],
            dm_dcarrier_db: vec![vec![Entries::default(); nd]; model.planetaries.len()],
            expansion: None,
        },
        carrier,
        scope,
    };
    if scope.which != Which::OnlyPlanetary {
        a.rigids();
        a.springs();
        a.shafts();
        a.meshes();
    }
    if scope.which != Which::WithoutPlanetary {
        a.planetaries();
    }
    a.rayleigh();
    let mut sys = a.sys;
    if let Some(r) = constraints::reduction(model, &sys.dofs, scope.vary) {
        r.apply(&mut sys);
    }
    Ok(sys)
}

/// The designs any of `params` depends on, among `only` if given.
fn designs_of(params: &[&Param], only: Option<&[DesignId]>) -> Vec<DesignId> {
    let mut d: Vec<DesignId> = params
        .iter()
        .flat_map(|p| p.grad.iter().map(|(id, _)| *id))
        .filter(|id| only.is_none_or(|o| o.contains(id)))
        .collect();
    d.sort();
    d.dedup();
    d
}

/// Adds an element matrix to `out` through `map` (the global index of each local row; `None`
/// for coordinates the DOF set does not keep), taking the value or the derivative part.
fn scatter<T, const N: usize>(
    out: &mut Entries,
    mat: &SMatrix<T, N, N>,
    map: &[Option<usize>],
    part: fn(&T) -> f64,
    keep_zeros: bool,
) {
    // Row by row, as the triplets' order is the order duplicates are summed in.
    for (a, row) in mat.row_iter().enumerate() {
        let Some(i) = map[a] else { continue };
        for (b, v) in row.iter().enumerate() {
            let Some(j) = map[b] else { continue };
            if keep_zeros {
                out.0.push((i, j, part(v)));
            } else {
                out.push(i, j, part(v));
            }
        }
    }
}

/// The values, with derivative 1 on parameter `k` alone.
fn seed_one(params: &[&Param], k: usize) -> Vec<Dual> {
    params
        .iter()
        .enumerate()
        .map(|(i, p)| Dual::new(p.value, if i == k { 1.0 } else { 0.0 }))
        .collect()
}

fn seed(params: &[&Param], d: Option<DesignId>) -> Vec<Dual> {
    params
        .iter()
        .map(|p| Dual::new(p.value, d.map_or(0.0, |d| p.derivative(d))))
        .collect()
}

fn opt(p: &Option<Param>) -> Param {
    p.clone().unwrap_or(Param::constant(0.0))
}

impl Asm<'_> {
    /// Adds an element: `f` gives its matrix over `map` (global index of each local row)
    /// from the parameters; it is evaluated once for the values and once per design variable
    /// the parameters depend on, seeded with their derivatives.
    fn add<const N: usize>(
        &mut self,
        target: Target,
        name: &str,
        params: &[&Param],
        map: &[Option<usize>],
        f: &dyn Fn(&[Dual]) -> SMatrix<Dual, N, N>,
    ) {
        let mut part = Entries::default();
        let keep = self.scope.keep_zeros;
        scatter(&mut part, &f(&seed(params, None)), map, |v| v.re, keep);
        for d in designs_of(params, self.scope.vary) {
            let out = match target {
                Target::M => &mut self.sys.dm[d.0],
                Target::K => &mut self.sys.dk[d.0],
                Target::C => &mut self.sys.dc[d.0],
            };
            scatter(out, &f(&seed(params, Some(d))), map, |v| v.eps, keep);
        }
        let whole = match target {
            Target::M => &mut self.sys.m,
            Target::K => &mut self.sys.k,
            Target::C => &mut self.sys.c,
        };
        whole.0.extend_from_slice(&part.0);
        if target == Target::K {
            self.sys.stiffness_parts.push(Part {
                element: name.to_string(),
                entries: part,
            });
        }
    }

    /// The derivative of an element with respect to its parameter `k` (a planet's angle),
    /// added to `out`.
    fn rate<const N: usize>(
        scope: Scope,
        out: &mut Entries,
        params: &[&Param],
        k: usize,
        map: &[Option<usize>],
        f: &dyn Fn(&[Dual]) -> SMatrix<Dual, N, N>,
    ) {
        scatter(
            out,
            &f(&seed_one(params, k)),
            map,
            |v| v.eps,
            scope.keep_zeros,
        );
    }

    /// The mixed derivative d2/(d parameter k)(d design) of an element, per design variable
    /// its parameters depend on, added to `out[design]`.
    fn rate_db<const N: usize>(
        scope: Scope,
        out: &mut [Entries],
        params: &[&Param],
        k: usize,
        map: &[Option<usize>],
        f: &dyn Fn(&[Dual2]) -> SMatrix<Dual2, N, N>,
    ) {
        for d in designs_of(params, scope.vary) {
            let seeded: Vec<Dual2> = params
                .iter()
                .enumerate()
                .map(|(i, p)| Dual2::new(p.value, if i == k { 1.0 } else { 0.0 }, p.derivative(d)))
                .collect();
            scatter(&mut out[d.0], &f(&seeded), map, |v| v.ab, scope.keep_zeros);
        }
    }

    fn two(&self, a: NodeId, b: Option<NodeId>) -> Vec<Option<usize>> {
        let mut map: Vec<Option<usize>> = self.sys.dofs.node(a).to_vec();
        match b {
            Some(b) => map.extend(self.sys.dofs.node(b)),
            None => map.extend([None; 6]),
        }
        map
    }

    fn rigids(&mut self) {
        let model = self.model;
        for r in &model.rigids {
            let m = opt(&r.mass);
            let iy = opt(&r.inertia_y);
            let iz = opt(&r.inertia_z);
            let z = Param::constant(0.0);
            let (oa, ob, oc) = match &r.orientation {
                Some([a, b, c]) => (a.clone(), b.clone(), c.clone()),
                None => (z.clone(), z.clone(), z.clone()),
            };
            let rotated = r.orientation.is_some();
            let map = self.sys.dofs.node(r.node).to_vec();
            let params = [&m, &r.inertia, &iy, &iz, &oa, &ob, &oc];
            self.add(Target::M, &r.name, &params, &map, &|p| {
                let rot = rotated.then(|| elements::rotation(p[4], p[5], p[6]));
                elements::rigid_mass(p[0], Vector3::new(p[1], p[2], p[3]), rot)
            });
        }
    }

    fn springs(&mut self) {
        let model = self.model;
        for s in &model.springs {
            let map = self.two(s.a, s.b);
            let z = Param::constant(0.0);
            let v3 = |v: &Option<Vec3>| match v {
                Some([a, b, c]) => [a.clone(), b.clone(), c.clone()],
                None => [z.clone(), z.clone(), z.clone()],
            };
            let (ra, rb, or) = (v3(&s.offset_a), v3(&s.offset_b), v3(&s.orientation));
            let rotated = s.orientation.is_some();
            for (target, vals) in [(Target::K, &s.stiffness), (Target::C, &s.damping)] {
                if vals.iter().all(Option::is_none) {
                    continue;
                }
                let k: Vec<Param> = vals.iter().map(opt).collect();
                let mut params: Vec<&Param> = k.iter().collect();
                params.extend(ra.iter().chain(rb.iter()).chain(or.iter()));
                self.add(target, &s.name, &params, &map, &|p| {
                    let rot = rotated.then(|| elements::rotation(p[12], p[13], p[14]));
                    elements::spring(
                        Vector6::from_column_slice(&p[..6]),
                        Vector3::new(p[6], p[7], p[8]),
                        Vector3::new(p[9], p[10], p[11]),
                        rot,
                    )
                });
            }
        }
    }

    fn shafts(&mut self) {
        let model = self.model;
        for s in &model.shafts {
            let n = s.elements as f64;
            let mat = &s.material;
            let params = [
                &mat.e,
                &mat.g,
                &mat.rho,
                &s.outer_diameter,
                &s.inner_diameter,
                &s.length,
            ];
            for (k, w) in s.nodes.windows(2).enumerate() {
                let map = self.two(w[0], Some(w[1]));
                let name = if s.elements == 1 {
                    s.name.clone()
                } else {
                    format!("{}[{}]", s.name, k + 1)
                };
                for target in [Target::K, Target::M] {
                    self.add(target, &name, &params, &map, &|p| {
                        let material = (p[0], p[1], p[2]);
                        let (kk, mm) =
                            elements::beam(s.beam, material, p[3], p[4], p[5] / Dual::cst(n));
                        if target == Target::K {
                            kk
                        } else {
                            mm
                        }
                    });
                }
            }
        }
    }

    fn meshes(&mut self) {
        let model = self.model;
        for me in model.meshes.iter().filter(|m| !m.rigid) {
            let (ga, gb) = (&model.gears[me.a.0], &model.gears[me.b.0]);
            let map = self.two(ga.node, Some(gb.node));
            let geometry = MeshGeometry::new(model, me);
            for (target, coef) in [
                (Target::K, Some(me.stiffness.clone())),
                (Target::C, me.damping.clone()),
            ] {
                let Some(coef) = coef else { continue };
                let mut params = vec![&coef];
                params.extend(geometry.params());
                self.add(target, &me.name, &params, &map, &|p| {
                    let w = geometry.line(&p[1..]);
                    elements::outer(p[0], &w)
                });
            }
        }
    }

    /// Per planet: the sun and ring meshes, the planet bearing and the planet's inertia, all at
    /// carrier angle zero (frozen geometry).
    fn planetaries(&mut self) {
        let model = self.model;
        for (si, ps) in model.planetaries.iter().enumerate() {
            let turned = self.carrier.get(si).copied().unwrap_or(0.0);
            let dofs = self.sys.dofs.clone();
            let node = |n: NodeId| dofs.node(n).to_vec();
            let (sun, carrier) = (node(ps.sun), node(ps.carrier));
            let ring = match ps.ring {
                Ring::OnNode(r) => node(r),
                Ring::Fixed => vec![None; 6],
            };
            let m = opt(&ps.planet_mass);
            let it = opt(&ps.planet_inertia_tilt);
            for (k, pl) in ps.planets.iter().enumerate() {
                let planet = node(pl.node);
                let psi = Param {
                    value: pl.angle.value + turned,
                    grad: pl.angle.grad.clone(),
                };
                let tag = |what: &str| format!("{}.{what}[{}]", ps.name, k + 1);
                let scp: Vec<Option<usize>> =
                    [sun.clone(), carrier.clone(), planet.clone()].concat();
                let cpr: Vec<Option<usize>> =
                    [carrier.clone(), planet.clone(), ring.clone()].concat();
                let cp: Vec<Option<usize>> = [carrier.clone(), planet.clone()].concat();
                for (target, ks, kr) in [
                    (
                        Target::K,
                        Some(&ps.sun_mesh_stiffness),
                        Some(&ps.ring_mesh_stiffness),
                    ),
                    (
                        Target::C,
                        ps.mesh_damping.as_ref(),
                        ps.mesh_damping.as_ref(),
                    ),
                ] {
                    let (Some(ks), Some(kr)) = (ks, kr) else {
                        continue;
                    };
                    let sp = [
                        ks,
                        &ps.pressure_angle,
                        &ps.helix,
                        &ps.sun_radius,
                        &ps.planet_radius,
                        &psi,
                    ];
                    self.add(target, &tag("sun_mesh"), &sp, &scp, &planetary::sun_mesh);
                    let rp = [
                        kr,
                        &ps.pressure_angle,
                        &ps.helix,
                        &ps.sun_radius,
                        &ps.planet_radius,
                        &ps.ring_radius,
                        &psi,
                    ];
                    self.add(target, &tag("ring_mesh"), &rp, &cpr, &planetary::ring_mesh);
                    let scope = self.scope;
                    let out = match target {
                        Target::K => &mut self.sys.dk_dcarrier[si],
                        _ => &mut self.sys.dc_dcarrier[si],
                    };
                    Self::rate(scope, out, &sp, 5, &scp, &planetary::sun_mesh);
                    Self::rate(scope, out, &rp, 6, &cpr, &planetary::ring_mesh);
                    if target == Target::K {
                        let out = &mut self.sys.dk_dcarrier_db[si];
                        Self::rate_db(scope, out, &sp, 5, &scp, &planetary::sun_mesh);
                        Self::rate_db(scope, out, &rp, 6, &cpr, &planetary::ring_mesh);
                    }
                }
                self.add(
                    Target::K,
                    &tag("planet_bearing"),
                    &[&ps.planet_bearing_stiffness],
                    &planet,
                    &|p| planetary::bearing(p[0]),
                );
                if let Some(c) = &ps.planet_bearing_damping {
                    self.add(Target::C, &tag("planet_bearing"), &[c], &planet, &|p| {
                        planetary::bearing(p[0])
                    });
                }
                let mp = [
                    &m,
                    &ps.planet_inertia,
                    &it,
                    &ps.sun_radius,
                    &ps.planet_radius,
                    &psi,
                ];
                fn mass<T: Scalar>(p: &[T]) -> elements::Mat12<T> {
                    planetary::planet_mass(&[p[0], p[1], p[2], p[3] + p[4], p[5]])
                }
                self.add(Target::M, &tag("planet"), &mp, &cp, &mass);
                let scope = self.scope;
                Self::rate(scope, &mut self.sys.dm_dcarrier[si], &mp, 5, &cp, &mass);
                Self::rate_db(scope, &mut self.sys.dm_dcarrier_db[si], &mp, 5, &cp, &mass);
            }
        }
    }

    /// `C += alpha M + beta K`, and its derivatives
    /// `dC += d(alpha) M + alpha dM + d(beta) K + beta dK`.
    fn rayleigh(&mut self) {
        let Some(r) = &self.model.damping else { return };
        let (al, be) = (r.alpha.value, r.beta.value);
        let System {
            m,
            k,
            c,
            dm,
            dk,
            dc,
            dk_dcarrier,
            dm_dcarrier,
            dc_dcarrier,
            ..
        } = &mut self.sys;
        let add = |c: &mut Entries, src: &Entries, f: f64| {
            if f != 0.0 {
                c.0.extend(src.0.iter().map(|&(i, j, v)| (i, j, f * v)));
            }
        };
        for (d, dcd) in dc.iter_mut().enumerate() {
            let id = DesignId(d);
            add(dcd, &dm[d], al);
            add(dcd, &dk[d], be);
            add(dcd, m, r.alpha.derivative(id));
            add(dcd, k, r.beta.derivative(id));
        }
        for ((dcs, dms), dks) in dc_dcarrier
            .iter_mut()
            .zip(dm_dcarrier.iter())
            .zip(dk_dcarrier.iter())
        {
            add(dcs, dms, al);
            add(dcs, dks, be);
        }
        add(c, m, al);
        add(c, k, be);
    }
}

/// The geometry of a gear mesh: its deflection `w . [q_a; q_b]` along the line of action, the
/// contact-point displacement of gear a minus gear b's (5.5)-(5.7).
pub struct MeshGeometry {
    right: bool,
    side_b: f64,
    /// Pressure angle, helix, line-of-centres angle, radii a and b, axial offsets a and b.
    params: [Param; 7],
}

impl MeshGeometry {
    pub fn new(model: &Model, me: &Mesh) -> MeshGeometry {
        let (ga, gb) = (&model.gears[me.a.0], &model.gears[me.b.0]);
        let z = Param::constant(0.0);
        MeshGeometry {
            right: me.turning == Turning::Right,
            side_b: if me.kind == MeshKind::External {
                -1.0
            } else {
                1.0
            },
            params: [
                me.pressure_angle.clone(),
                me.helix.clone(),
                mesh_angle(model, me),
                ga.radius.clone(),
                gb.radius.clone(),
                ga.offset.clone().unwrap_or(z.clone()),
                gb.offset.clone().unwrap_or(z),
            ],
        }
    }

    /// The parameters [`line`](Self::line) takes, in order.
    pub fn params(&self) -> [&Param; 7] {
        let p = &self.params;
        [&p[0], &p[1], &p[2], &p[3], &p[4], &p[5], &p[6]]
    }

    /// `w` over the 12 coordinates of gear a's and gear b's nodes, from the parameters.
    pub fn line<T: Scalar>(&self, p: &[T]) -> SVector<T, 12> {
        let alpha = if self.right {
            T::cst(std::f64::consts::PI) - p[0]
        } else {
            p[0]
        };
        // gamma (the tangent's angle) is the line of centres' angle plus 90 deg.
        let gamma = p[2] + T::cst(std::f64::consts::FRAC_PI_2);
        let side = |radius: T, side: f64, offset: T| MeshSide {
            radius,
            side,
            offset,
        };
        let da = elements::mesh_delta(alpha, p[1], gamma, &side(p[3], 1.0, p[5]));
        let db = elements::mesh_delta(alpha, p[1], gamma, &side(p[4], self.side_b, p[6]));
        elements::mesh_line(&da, &db)
    }
}

/// The direction from gear a's centre towards the pitch point (for an internal pair, from the
/// ring's centre through the pinion's), in the y-z plane from +y towards +z: the mesh's `angle`,
/// or the direction between the gears' node positions, or 0 when neither is known (only the
/// torsional DOF set, where it does not matter).
pub fn mesh_angle(model: &Model, me: &Mesh) -> Param {
    if let Some(a) = &me.angle {
        return a.clone();
    }
    let (ga, gb) = (&model.gears[me.a.0], &model.gears[me.b.0]);
    let (Some(pa), Some(pb)) = (
        &model.nodes[ga.node.0].position,
        &model.nodes[gb.node.0].position,
    ) else {
        return Param::constant(0.0);
    };
    // Internal pair: the pitch point lies beyond the pinion, away from the ring's centre.
    let ring_first = ga.radius.value > gb.radius.value;
    let sign = match me.kind {
        MeshKind::External => 1.0,
        MeshKind::Internal if ring_first => 1.0,
        MeshKind::Internal => -1.0,
    };
    let dy = sign * (pb[1].value - pa[1].value);
    let dz = sign * (pb[2].value - pa[2].value);
    let r2 = dy * dy + dz * dz;
    // d atan2(dz, dy) = (dy d(dz) - dz d(dy)) / r2
    let mut grad: Vec<(DesignId, f64)> = Vec::new();
    let mut acc = |p: &Param, f: f64| {
        for (d, g) in &p.grad {
            match grad.iter_mut().find(|(x, _)| x == d) {
                Some(e) => e.1 += f * g,
                None => grad.push((*d, f * g)),
            }
        }
    };
    acc(&pb[2], sign * dy / r2);
    acc(&pa[2], -sign * dy / r2);
    acc(&pb[1], -sign * dz / r2);
    acc(&pa[1], sign * dz / r2);
    grad.sort_by_key(|(d, _)| *d);
    Param {
        value: dz.atan2(dy),
        grad,
    }
}
