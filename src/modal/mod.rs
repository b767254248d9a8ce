//! Natural frequencies and mode shapes of `K v = lambda M v` (frozen geometry), with the
//! eigenvalue sensitivities `d lambda / d b = v^T (dK/db - lambda dM/db) v` of mass-normalized
//! modes, and the share of strain energy per element and of kinetic energy per node.
//!
//! Methods: up to [`DENSE_LIMIT`] coordinates, or when most modes are wanted, dense:
//! `M = L L^T` (Cholesky), `A = L^-1 K L^-T`, symmetric eigen-decomposition, `v = L^-T y`;
//! exact and robust for the models drives are built of. Above, sparse shift-invert Lanczos
//! ([`lanczos`]): one sparse Cholesky factorization of `K - sigma M`, cost linear in the
//! coordinates for a banded drive.

mod lanczos;

use crate::assemble::{self, AssembleError, System};
use crate::model::{Axis, DesignId, DofSet, Model, NodeId};
use faer::{Mat, Side};
use std::collections::HashMap;
use std::fmt;

/// Largest system solved densely (a dense n x n eigenproblem costs about n^3).
pub const DENSE_LIMIT: usize = 1500;

/// Largest system solved densely when most of its modes are wanted.
const DENSE_MAX: usize = 6000;

/// How to solve the eigenproblem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Dense below [`DENSE_LIMIT`] or when most modes are wanted, sparse above.
    Auto,
    Dense,
    Sparse,
}

#[derive(Clone, Debug)]
pub struct Mode {
    /// Eigenvalue lambda = omega^2, in 1/s^2 (0 for a rigid-body mode).
    pub lambda: f64,
    pub frequency: f64,
    /// A rigid-body mode: free motion that strains nothing.
    pub rigid_body: bool,
    /// Mass-normalized: v^T M v = 1.
    pub shape: Vec<f64>,
    /// (element, share of the mode's strain energy), largest first.
    pub strain_energy: Vec<(String, f64)>,
    /// (node, share of the mode's kinetic energy), largest first.
    pub kinetic_energy: Vec<(NodeId, f64)>,
    /// d lambda / d b for every design variable.
    pub sensitivities: Vec<(DesignId, f64)>,
}

pub struct Modes {
    pub set: DofSet,
    pub dofs: Vec<(NodeId, Axis)>,
    pub modes: Vec<Mode>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ModalError {
    Assemble(AssembleError),
    /// The mass matrix is not positive definite: a coordinate without inertia.
    MassSingular {
        node: NodeId,
        axis: Axis,
    },
    TooLarge {
        dofs: usize,
    },
    Eigen(String),
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModalError::Assemble(e) => write!(f, "{e}"),
            ModalError::MassSingular { node, axis } => write!(
                f,
                "the mass matrix is singular at node {} ({}): that coordinate has no inertia",
                node.0,
                axis.name()
            ),
            ModalError::TooLarge { dofs } => write!(
                f,
                "{dofs} coordinates is above the dense solver's limit of {DENSE_MAX}; ask for fewer modes (at most a third) to use the sparse solver"
            ),
            ModalError::Eigen(e) => write!(f, "the eigensolver failed: {e}"),
        }
    }
}

impl std::error::Error for ModalError {}

impl From<AssembleError> for ModalError {
    fn from(e: AssembleError) -> ModalError {
        ModalError::Assemble(e)
    }
}

fn dense(n: usize, e: &assemble::Entries) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(n, n);
    for &(i, j, v) in &e.0 {
        m[(i, j)] += v;
    }
    m
}

/// The lowest `count` modes of `model` in `set`.
pub fn modes(model: &Model, set: DofSet, count: usize) -> Result<Modes, ModalError> {
    let sys = assemble::assemble(model, set)?;
    solve(&sys, count)
}

/// The lowest `count` modes of an assembled system.
pub fn solve(sys: &System, count: usize) -> Result<Modes, ModalError> {
    solve_with(sys, count, Method::Auto)
}

pub fn solve_with(sys: &System, count: usize, method: Method) -> Result<Modes, ModalError> {
    let n = sys.len();
    let count = count.min(n);
    let use_dense = match method {
        Method::Dense => true,
        Method::Sparse => false,
        Method::Auto => n <= DENSE_LIMIT || 3 * count >= n,
    };
    if use_dense && n > DENSE_MAX {
        return Err(ModalError::TooLarge { dofs: n });
    }
    if !use_dense {
        let pairs = lanczos::lowest(n, &sys.k, &sys.m, count)?;
        let modes = pairs
            .into_iter()
            .map(|(l, v)| {
                // Shift-invert leaves a rigid-body mode at the accuracy of solves with the
                // ill-conditioned K - sigma M of a stiff drive: up to about 1e-2 1/s^2 (0.016 Hz)
                // at 10,000 coordinates. No drive has an elastic mode that low, so below it a
                // mode is reported as rigid-body, with the frequency as computed.
                let rigid = l.abs() <= 1e-2;
                describe(sys, l, rigid, v)
            })
            .collect();
        return Ok(Modes {
            set: sys.dofs.set,
            dofs: sys.dofs.dofs.clone(),
            modes,
        });
    }
    let m = dense(n, &sys.m);
    let k = dense(n, &sys.k);
    let llt = m.llt(Side::Lower).map_err(|_| {
        let i = (0..n).find(|&i| m[(i, i)] <= 0.0).unwrap_or(0);
        let (node, axis) = sys
            .dofs
            .dofs
            .get(i)
            .copied()
            .unwrap_or((NodeId(0), Axis::Torsion));
        ModalError::MassSingular { node, axis }
    })?;
    let l = llt.L();
    // A = L^-1 K L^-T, computed as L^-1 (L^-1 K)^T since K is symmetric.
    let mut x = k.clone();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut a = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    // Symmetrize against round-off before the symmetric solver.
    let a = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let eig = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ModalError::Eigen(format!("{e:?}")))?;
    let s = eig.S();
    let u = eig.U();
    let lambdas: Vec<f64> = (0..n).map(|i| s[i]).collect();
    let scale = lambdas.iter().fold(0.0f64, |acc, l| acc.max(l.abs()));
    let mut out = Vec::new();
    for i in 0..count.min(n) {
        let mut v = Mat::<f64>::from_fn(n, 1, |r, _| u[(r, i)]);
        l.transpose().solve_upper_triangular_in_place(v.as_mut());
        let shape: Vec<f64> = (0..n).map(|r| v[(r, 0)]).collect();
        // Rigid-body modes sit at round-off level: |lambda| of order n eps max|lambda|.
        let rigid =
            lambdas[i].abs() <= 4.0 * n as f64 * f64::EPSILON * scale.max(f64::MIN_POSITIVE);
        let lambda = if rigid { 0.0 } else { lambdas[i] };
        out.push(describe(sys, lambda, rigid, shape));
    }
    Ok(Modes {
        set: sys.dofs.set,
        dofs: sys.dofs.dofs.clone(),
        modes: out,
    })
}

fn describe(sys: &System, lambda: f64, rigid: bool, shape: Vec<f64>) -> Mode {
    // Shares are summed through index maps: a linear search per part or per coordinate is
    // quadratic in the model size, and dominated the sparse solve at 10,000 coordinates.
    let mut strain: Vec<(String, f64)> = Vec::new();
    if lambda > 0.0 {
        let mut at: HashMap<&str, usize> = HashMap::new();
        for p in &sys.stiffness_parts {
            let e = p.entries.quadratic(&shape) / lambda;
            let k = *at.entry(p.element.as_str()).or_insert_with(|| {
                strain.push((p.element.clone(), 0.0));
                strain.len() - 1
            });
            strain[k].1 += e;
        }
    }
    strain.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut mv = vec![0.0; shape.len()];
    for &(i, j, v) in &sys.m.0 {
        mv[i] += v * shape[j];
    }
    let nodes = sys
        .dofs
        .dofs
        .iter()
        .map(|(n, _)| n.0 + 1)
        .max()
        .unwrap_or(0);
    let mut per_node = vec![None::<f64>; nodes];
    for (i, (node, _)) in sys.dofs.dofs.iter().enumerate() {
        *per_node[node.0].get_or_insert(0.0) += shape[i] * mv[i];
    }
    let mut kinetic: Vec<(NodeId, f64)> = per_node
        .into_iter()
        .enumerate()
        .filter_map(|(n, e)| e.map(|e| (NodeId(n), e)))
        .collect();
    kinetic.sort_by(|a, b| b.1.total_cmp(&a.1));
    let sensitivities = (0..sys.dk.len())
        .map(|d| {
            let dl = sys.dk[d].quadratic(&shape) - lambda * sys.dm[d].quadratic(&shape);
            (DesignId(d), dl)
        })
        .collect();
    Mode {
        lambda,
        frequency: lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
        rigid_body: rigid,
        shape,
        strain_energy: strain,
        kinetic_energy: kinetic,
        sensitivities,
    }
}
