//! Natural frequencies and mode shapes of `K v = lambda M v` (frozen geometry), with the
//! eigenvalue sensitivities `d lambda / d b = v^T (dK/db - lambda dM/db) v` of mass-normalized
//! modes, and the share of strain energy per element and of kinetic energy per node.
//!
//! Methods: up to [`DENSE_LIMIT`] coordinates, or when most modes are wanted, dense
//! ([`dense`]); above, sparse shift-invert Lanczos ([`lanczos`]): one sparse Cholesky
//! factorization of `K - sigma M`, cost linear in the coordinates for a banded drive.
//!
//! Either solves the assembled `K`, whose rounding reaches a low mode through a stiff element
//! (a 1e18 N/m mesh: 1e-3 of a 3 Hz mode's eigenvalue). The lowest modes are therefore
//! refined by Rayleigh-Ritz in the space of the computed ones, with the stiffness taken from
//! each element's own deflections ([`energy`]), and each frequency's error is estimated from
//! its residual (Kato-Temple); a coded warning names the modes it still reaches. How many
//! modes are rigid-body modes follows from the elements' connections ([`rigid`]), not from
//! how small an eigenvalue came out.

mod accuracy;
pub mod campbell;
mod dense;
mod energy;
mod error;
mod jacobi;
mod lanczos;
mod rigid;
mod ritz;
mod shares;
pub mod whirl;

pub use error::{ModalError, ModalWarning};

use crate::assemble::{self, System};
use crate::model::{Axis, DesignId, DofSet, Model, NodeId};
use accuracy::{frequency_error, inaccurate, Computed};
use energy::Forms;

/// Largest system solved densely (a dense n x n eigenproblem costs about n^3).
pub const DENSE_LIMIT: usize = 1500;

/// Largest system solved densely when most of its modes are wanted.
const DENSE_MAX: usize = 6000;

/// At most this many of the lowest modes are refined: the projection costs `m^2` per
/// element deflection and its eigenproblem `m^3` per sweep (256: a few tenths of a second).
const RITZ_MAX: usize = 256;

/// Modes computed beyond those asked for, so that the top of the refined space (the least
/// accurate part of it) lies above them.
const RITZ_EXTRA: usize = 4;

/// Modes whose eigenvalue is below this many roundings of the largest one mix into each
/// other's shapes by more than 1e-8, so the dense solver's refined space holds all of them
/// (within [`RITZ_MAX`]): with a mesh of 1e22 N/m the eight lowest of the paper study left a
/// 3 Hz mode off by 3e-3, its 33 elastic ones by 3e-5.
const MIXED: f64 = 1e8;

/// A frequency whose estimated relative error from rounding exceeds this is warned about.
pub const WARN_ERROR: f64 = 1e-6;

/// Inertias further apart than this cannot be factored together (1 / eps, with a margin).
const RESOLVED_RANGE: f64 = 1e15;

/// Eigenpairs `(lambda, shape)`, lambda ascending.
type Pairs = Vec<(f64, Vec<f64>)>;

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
    /// Estimated relative error of `frequency` from rounding (0 for a rigid-body mode,
    /// infinite for an elastic mode that came out at or below zero).
    pub frequency_error: f64,
    /// Mass-normalized: v^T M v = 1.
    pub shape: Vec<f64>,
    /// (element, share of the mode's strain energy), largest first.
    pub strain_energy: Vec<(String, f64)>,
    /// (node, share of the mode's kinetic energy), largest first.
    pub kinetic_energy: Vec<(NodeId, f64)>,
    /// d lambda / d b for every design variable.
    pub sensitivities: Vec<(DesignId, f64)>,
}

/// The modes of one DOF set: what `modes` computes.
pub struct ModeSet {
    pub set: DofSet,
    pub dofs: Vec<(NodeId, Axis)>,
    pub modes: Vec<Mode>,
    /// The drive's rigid-body modes, from its connections: the lowest this many are flagged.
    pub rigid_body_modes: usize,
    pub warnings: Vec<ModalWarning>,
}

/// The lowest `count` modes of `model` in `set`.
pub fn modes(model: &Model, set: DofSet, count: usize) -> Result<ModeSet, ModalError> {
    let sys = assemble::assemble(model, set)?;
    solve(&sys, count)
}

/// The lowest `count` modes of an assembled system.
pub fn solve(sys: &System, count: usize) -> Result<ModeSet, ModalError> {
    solve_with(sys, count, Method::Auto)
}

pub fn solve_with(sys: &System, count: usize, method: Method) -> Result<ModeSet, ModalError> {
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
    let rigid = rigid::count(sys);
    let forms = Forms::new(sys);
    let solver = if use_dense {
        Solver::Dense { qr: false }
    } else {
        Solver::Sparse
    };
    let mut modes = compute(sys, &forms, count, rigid, solver)?;
    if use_dense && worst_error(&modes) > WARN_ERROR {
        // faer's divide and conquer returned eigenvectors with residuals of 2.4e6 in
        // `A u = s u` (a free planar shaft of 40 elements: its y and z bending pairs split by
        // 0.4 %, a rigid-body mode at 2.6 Hz after refinement); the QR algorithm, 35 % slower
        // at 1,000 coordinates, did not.
        let again = compute(sys, &forms, count, rigid, Solver::Dense { qr: true })?;
        if worst_error(&again) < worst_error(&modes) {
            modes = again;
        }
    }
    let warnings = inaccurate(sys, &modes).into_iter().collect();
    Ok(ModeSet {
        set: sys.dofs.set,
        dofs: sys.dofs.dofs.clone(),
        modes,
        rigid_body_modes: rigid,
        warnings,
    })
}

#[derive(Clone, Copy)]
enum Solver {
    Dense { qr: bool },
    Sparse,
}

/// The lowest `count` modes by `solver`, refined, the lowest `rigid` flagged.
fn compute(
    sys: &System,
    forms: &Forms,
    count: usize,
    rigid: usize,
    solver: Solver,
) -> Result<Vec<Mode>, ModalError> {
    let n = sys.len();
    let (pairs, above) = match solver {
        Solver::Dense { qr } => {
            // A few modes beyond the wanted ones keep the top of the refined space above
            // them; every other mode comes with the decomposition, for the error estimates.
            let (pairs, above) = dense::lowest(sys, (count + RITZ_EXTRA).min(n), qr)?;
            (pairs, Some(above))
        }
        Solver::Sparse => (lanczos::lowest(sys, count)?, None),
    };
    let wanted = pairs.len();
    // Modes mixed beyond the refined ones leave every refined one only as accurate as the
    // dense solver's bound, eps n times the largest eigenvalue: a shaft of 80 elements beside
    // a 1e30 N*m/rad spring lost its lowest elastic mode, and its error estimate said 7e-3.
    let floor = above.as_ref().map_or(0.0, |a| {
        if a.mixed > wanted.min(RITZ_MAX) {
            f64::EPSILON * n as f64 * a.largest
        } else {
            0.0
        }
    });
    let pairs = ritz::refine(sys, forms, pairs, wanted)?;
    let masses = pairs.iter().map(|(_, v)| mass_times(sys, v)).collect();
    let computed = Computed {
        pairs,
        masses,
        above,
    };
    let mut modes = Vec::with_capacity(count);
    for (i, (lambda, shape)) in computed.pairs.iter().enumerate().take(count) {
        let is_rigid = i < rigid;
        let error = if is_rigid {
            0.0
        } else {
            frequency_error(sys, forms, &computed, i).max(0.5 * floor / lambda.abs())
        };
        let lambda = if is_rigid { 0.0 } else { *lambda };
        let mode = shares::describe(sys, forms, lambda, is_rigid, error, shape.clone());
        modes.push(mode.map_err(|(what, at)| ModalError::NotFinite {
            mode: i + 1,
            what,
            coordinate: sys.dofs.describe(at),
        })?);
    }
    Ok(modes)
}

/// The largest estimated frequency error of the elastic modes.
fn worst_error(modes: &[Mode]) -> f64 {
    modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.frequency_error)
        .fold(0.0, f64::max)
}

/// The mass matrix's diagonal spanning more than [`RESOLVED_RANGE`], as the cause of a failed
/// factorization at `failed` (at its smallest entry when not known).
fn mass_range(sys: &System, failed: Option<usize>) -> Option<ModalError> {
    let d = diagonal(sys);
    let at = |pick: fn(f64, f64) -> bool| {
        (0..d.len())
            .filter(|&i| d[i] > 0.0)
            .reduce(|a, b| if pick(d[b], d[a]) { b } else { a })
    };
    let (largest, smallest) = (at(|b, a| b > a)?, at(|b, a| b < a)?);
    let ratio = d[largest] / d[smallest];
    (ratio > RESOLVED_RANGE).then(|| ModalError::MassRange {
        failed: sys.dofs.describe(failed.unwrap_or(smallest)),
        largest: sys.dofs.describe(largest),
        ratio,
    })
}

/// `M v` of one vector.
fn mass_times(sys: &System, v: &[f64]) -> Vec<f64> {
    let mut mv = vec![0.0; v.len()];
    for &(i, j, x) in &sys.m.0 {
        mv[i] += x * v[j];
    }
    mv
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn diagonal(sys: &System) -> Vec<f64> {
    diagonal_of(sys.len(), &sys.m)
}

fn diagonal_of(n: usize, e: &assemble::Entries) -> Vec<f64> {
    let mut d = vec![0.0; n];
    for &(i, j, x) in &e.0 {
        if i == j {
            d[i] += x;
        }
    }
    d
}
