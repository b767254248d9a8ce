//! The eigenpairs of the pencil `J v = lambda B v`, dense: `A = B^-1 J` (B is block diagonal
//! and regular: the inductances, the identity, the mass matrix), faer's real non-symmetric
//! eigensolver for `A`, and the left eigenvectors as the rows of `V^-1`, so that each pair is
//! normalized `w_i v_i = 1` and the participation factors `w_ik v_ki` of a mode sum to one.

use super::LinearError;
use faer::{c64, Mat};

pub struct Eigen {
    pub values: Vec<c64>,
    /// Right eigenvectors as columns.
    pub right: Mat<c64>,
    /// Left eigenvectors of `A` as rows, `W = V^-1`.
    pub left: Mat<c64>,
    /// Left eigenvectors of the pencil as rows, `U = W B^-1`: `u_i B v_i = 1`.
    pub pencil_left: Mat<c64>,
}

/// Whether the left eigenvectors are wanted: the mechanics without the motor's coupling and
/// without damping has a double zero eigenvalue (the free angle and speed), a Jordan block
/// whose left eigenvectors do not exist; its values and right vectors are all it is used for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Left {
    Wanted,
    Not,
}

/// The eigenpairs of `J v = lambda B v` (`len x len`, row-major); without `left`, `left` and
/// `pencil_left` are empty.
pub fn solve(len: usize, j: &[f64], b: &[f64], want: Left) -> Result<Eigen, LinearError> {
    let jm = Mat::from_fn(len, len, |r, c| j[r * len + c]);
    let bm = Mat::from_fn(len, len, |r, c| b[r * len + c]);
    let lu = bm.partial_piv_lu();
    let binv = faer::linalg::solvers::DenseSolveCore::inverse(&lu);
    let mut a = &binv * &jm;
    if !finite(a.as_ref()) {
        return Err(LinearError::Singular {
            what: "an inductance or an inertia is zero".into(),
        });
    }
    let d = balance(&mut a);
    let evd = a.eigen().map_err(|e| LinearError::NoConvergence {
        what: format!("the eigensolver stopped ({e:?})"),
    })?;
    // Back from the balanced `D^-1 A D`: its right vectors are `D^-1 v`.
    let right = Mat::from_fn(len, len, |r, c| evd.U()[(r, c)] * d[r]);
    let values: Vec<c64> = (0..len).map(|i| evd.S()[i]).collect();
    if !values.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
        return Err(LinearError::NoConvergence {
            what: "the eigenvalues are not finite".into(),
        });
    }
    if want == Left::Not {
        return Ok(Eigen {
            values,
            right,
            left: Mat::zeros(0, 0),
            pencil_left: Mat::zeros(0, 0),
        });
    }
    let left = faer::linalg::solvers::DenseSolveCore::inverse(&right.full_piv_lu());
    let binv_c = Mat::from_fn(len, len, |r, c| c64::new(binv[(r, c)], 0.0));
    let pencil_left = &left * &binv_c;
    if !values.iter().all(|v| v.re.is_finite() && v.im.is_finite()) || !finite_c(left.as_ref()) {
        return Err(LinearError::NoConvergence {
            what: "the eigenvectors are not independent (a defective eigenvalue)".into(),
        });
    }
    Ok(Eigen {
        values,
        right,
        left,
        pencil_left,
    })
}

fn finite(m: faer::MatRef<'_, f64>) -> bool {
    (0..m.ncols()).all(|c| (0..m.nrows()).all(|r| m[(r, c)].is_finite()))
}

fn finite_c(m: faer::MatRef<'_, c64>) -> bool {
    (0..m.ncols())
        .all(|c| (0..m.nrows()).all(|r| m[(r, c)].re.is_finite() && m[(r, c)].im.is_finite()))
}

/// Balances `a` in place by a diagonal similarity `D^-1 A D` of powers of two (so exactly),
/// making each coordinate's row and column norms alike, and returns `D`. Unbalanced, the
/// first-order form of the mechanics holds `1` beside `K/M` of 1e8 1/s^2 and more, and the
/// eigensolver's error (eps times the norm) reached a 3 Hz mode by 3e-7 of its frequency.
fn balance(a: &mut Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    let mut changed = true;
    let mut sweeps = 0;
    while changed && sweeps < 100 {
        changed = false;
        sweeps += 1;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for k in (0..n).filter(|&k| k != i) {
                c += a[(k, i)].abs();
                r += a[(i, k)].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut f, s) = (1.0, c + r);
            let (mut c, mut r) = (c, r);
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if (c + r) < 0.95 * s {
                changed = true;
                d[i] *= f;
                for k in 0..n {
                    a[(i, k)] /= f;
                    a[(k, i)] *= f;
                }
            }
        }
    }
    d
}
