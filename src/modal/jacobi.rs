//! Cyclic Jacobi for the small symmetric eigenproblem of the Ritz refinement. Its matrix
//! holds the computed modes' eigenvalues on the diagonal, from a few 1/s^2 to those of the
//! stiffest parts: a Householder solver's error is a rounding of the largest (1e-4 of a 3 Hz
//! mode beside a 1e18 N/m mesh), while Jacobi rotations with the relative threshold of Demmel
//! and Veselic ("Jacobi's method is more accurate than QR", 1992) find every eigenvalue of such
//! a scaled diagonally dominant matrix to a relative accuracy.

/// Sweeps before giving up (quadratic convergence needs a handful).
const SWEEPS: usize = 60;

/// The eigenvalues of the symmetric `a`, ascending, with its orthonormal eigenvectors as
/// columns (`vectors[row][column]`); `None` if the sweeps did not converge.
pub fn eigen(mut a: Vec<Vec<f64>>) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let m = a.len();
    let mut v: Vec<Vec<f64>> = (0..m)
        .map(|i| (0..m).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let mut converged = false;
    for _ in 0..SWEEPS {
        let mut rotated = false;
        for p in 0..m {
            for q in p + 1..m {
                let apq = a[p][q];
                if apq == 0.0 {
                    continue;
                }
                // The square roots apart: the product of 1e305 and 3e4 overflows.
                if apq.abs() <= f64::EPSILON * a[p][p].abs().sqrt() * a[q][q].abs().sqrt() {
                    a[p][q] = 0.0;
                    a[q][p] = 0.0;
                    continue;
                }
                rotate(&mut a, &mut v, p, q);
                rotated = true;
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.iter().map(|&i| a[i][i]).collect();
    let vectors = (0..m)
        .map(|r| order.iter().map(|&c| v[r][c]).collect())
        .collect();
    Some((values, vectors))
}

/// The rotation in the plane (p, q) that zeroes `a[p][q]` (Rutishauser's form: the diagonal
/// moves by `t a_pq`, never through products of the large entries).
fn rotate(a: &mut [Vec<f64>], v: &mut [Vec<f64>], p: usize, q: usize) {
    let apq = a[p][q];
    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
    let t = if theta.abs() > 1e150 {
        0.5 / theta
    } else {
        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
    };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    a[p][p] -= t * apq;
    a[q][q] += t * apq;
    a[p][q] = 0.0;
    a[q][p] = 0.0;
    for r in 0..a.len() {
        if r != p && r != q {
            let (arp, arq) = (a[r][p], a[r][q]);
            a[r][p] = c * arp - s * arq;
            a[r][q] = s * arp + c * arq;
            a[p][r] = a[r][p];
            a[q][r] = a[r][q];
        }
        let (vrp, vrq) = (v[r][p], v[r][q]);
        v[r][p] = c * vrp - s * vrq;
        v[r][q] = s * vrp + c * vrq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `[[1e5, 1], [1, 4e16]]` and a rigid-body row beside it: the small eigenvalues keep
    /// their relative accuracy (a normwise solver would be off by eps * 4e16 = 9).
    #[test]
    fn graded_matrices_keep_small_eigenvalues() {
        let a = vec![
            vec![1e-12, 1e-9, 0.5],
            vec![1e-9, 1.0e5, 1.0],
            vec![0.5, 1.0, 4e16],
        ];
        let (values, vectors) = eigen(a.clone()).expect("converges");
        // Second-order perturbation of the diagonal, each to far below its own size.
        let expect = [1e-12 - 0.25 / 4e16 - 1e-18 / 1e5, 1e5 - 1.0 / 4e16, 4e16];
        for (v, e) in values.iter().zip(expect) {
            assert!((v - e).abs() <= 1e-13 * e.abs(), "{v:e} vs {e:e}");
        }
        // A v = lambda v for each column.
        let mut compared = 0;
        for c in 0..3 {
            for r in 0..3 {
                let av: f64 = (0..3).map(|k| a[r][k] * vectors[k][c]).sum();
                let scale = 4e16 * vectors.iter().map(|x| x[c].abs()).fold(0.0, f64::max);
                assert!((av - values[c] * vectors[r][c]).abs() <= 1e-14 * scale);
                compared += 1;
            }
        }
        assert_eq!(compared, 9);
    }
}
