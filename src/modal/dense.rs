//! The dense solver: `M = L L^T` (Cholesky), `A = L^-1 K L^-T`, symmetric eigen-decomposition,
//! `v = L^-T y`. Its failures name the coordinate and the cause.

use super::{ModalError, Pairs};
use crate::assemble::{Entries, System};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::evd::{self, SelfAdjointEvdParams};
use faer::{Auto, Mat, MatRef, Side};

pub(super) fn dense(n: usize, e: &Entries) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(n, n);
    for &(i, j, v) in &e.0 {
        m[(i, j)] += v;
    }
    m
}

/// The eigenpairs above the lowest: `A = L^-1 K L^-T`'s eigenvalues and eigenvectors `u_j`
/// (columns), with `L`; the share of a force `r` in mode `j` is `u_j^T L^-1 r`.
pub struct Above {
    pub lambdas: Vec<f64>,
    pub vectors: Mat<f64>,
    pub l: Mat<f64>,
    /// How many modes rounding mixes (see [`super::MIXED`]): more than the lowest returned
    /// leaves the refined ones only as accurate as `eps` times the largest eigenvalue.
    pub mixed: usize,
    pub largest: f64,
}

impl Above {
    /// `(lambda_j, u_j^T L^-1 r)` of every mode above.
    pub fn shares(&self, r: &[f64]) -> Vec<(f64, f64)> {
        let mut y = Mat::<f64>::from_fn(r.len(), 1, |i, _| r[i]);
        self.l.solve_lower_triangular_in_place(y.as_mut());
        let c = self.vectors.transpose() * &y;
        self.lambdas
            .iter()
            .enumerate()
            .map(|(j, l)| (*l, c[(j, 0)]))
            .collect()
    }
}

/// The lowest `count` eigenpairs, lambda ascending, mass-normalized (more when rounding
/// mixes more, see [`super::MIXED`]), and every other mode (in `A`'s coordinates, which cost
/// no solve); with `qr` by the QR algorithm on the tridiagonal form instead of divide and
/// conquer.
pub fn lowest(sys: &System, count: usize, qr: bool) -> Result<(Pairs, Above), ModalError> {
    let n = sys.len();
    let m = dense(n, &sys.m);
    let k = dense(n, &sys.k);
    let llt = m.llt(Side::Lower).map_err(|e| {
        let LltError::NonPositivePivot { index } = e;
        mass_failure(sys, &m, index)
    })?;
    let l = llt.L();
    // A = L^-1 K L^-T, computed as L^-1 (L^-1 K)^T since K is symmetric.
    let mut x = k.clone();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut a = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    // Symmetrize against round-off before the symmetric solver.
    let a = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    if (0..n).any(|i| (0..n).any(|j| !a[(i, j)].is_finite())) {
        return Err(overflow(sys, &m, &k));
    }
    let (s, u) = eigen(a.as_ref(), qr)?;
    let largest = s.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mixed = s
        .iter()
        .filter(|&&x| x < super::MIXED * f64::EPSILON * largest)
        .count();
    let count = count.max(mixed.min(super::RITZ_MAX)).min(n);
    // v = L^-T y for all wanted columns in one blocked solve.
    let mut v = Mat::<f64>::from_fn(n, count, |r, c| u[(r, c)]);
    l.transpose().solve_upper_triangular_in_place(v.as_mut());
    let pairs = (0..count)
        .map(|c| (s[c], (0..n).map(|r| v[(r, c)]).collect()))
        .collect();
    let above = Above {
        lambdas: (count..n).map(|j| s[j]).collect(),
        vectors: Mat::<f64>::from_fn(n, n - count, |r, c| u[(r, count + c)]),
        l: l.to_owned(),
        mixed,
        largest,
    };
    Ok((pairs, above))
}

/// The eigenvalues (ascending) and eigenvectors of the symmetric `a`, from its tridiagonal
/// form by divide and conquer, or by the QR algorithm alone when `qr`.
fn eigen(a: MatRef<'_, f64>, qr: bool) -> Result<(Vec<f64>, Mat<f64>), ModalError> {
    let n = a.nrows();
    let mut params = <SelfAdjointEvdParams as Auto<f64>>::auto();
    if qr {
        params.recursion_threshold = usize::MAX;
    }
    let par = faer::get_global_parallelism();
    let mut s = Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let scratch =
        evd::self_adjoint_evd_scratch::<f64>(n, evd::ComputeEigenvectors::Yes, par, params.into());
    evd::self_adjoint_evd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
        params.into(),
    )
    .map_err(|_| ModalError::NoConvergence)?;
    Ok(((0..n).map(|i| s[i]).collect(), u))
}

/// Why `M` has no Cholesky factor at `index`: inertias further apart than double precision
/// resolves, or a coordinate without inertia. A principal inertia of 1 beside one of 1e300 in
/// the same body, turned, is lost in the other axis' diagonal and fails there.
fn mass_failure(sys: &System, m: &Mat<f64>, index: usize) -> ModalError {
    let range = (m[(index, index)] > 0.0)
        .then(|| super::mass_range(sys, Some(index)))
        .flatten();
    range.unwrap_or_else(|| ModalError::MassSingular {
        coordinate: sys.dofs.describe(index),
    })
}

/// The coordinate whose stiffness over inertia is the largest (or not a number).
fn overflow(sys: &System, m: &Mat<f64>, k: &Mat<f64>) -> ModalError {
    let ratio = |i: usize| {
        let r = k[(i, i)].abs() / m[(i, i)].abs();
        if r.is_nan() {
            f64::INFINITY
        } else {
            r
        }
    };
    let worst = (0..sys.len())
        .max_by(|&a, &b| ratio(a).total_cmp(&ratio(b)))
        .unwrap_or(0);
    ModalError::Overflow {
        coordinate: sys.dofs.describe(worst),
    }
}
