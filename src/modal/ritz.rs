//! Rayleigh-Ritz refinement of the lowest computed modes, with `K` from the elements' own
//! deflections ([`Forms`]) and the small eigenproblem by Jacobi rotations ([`jacobi`]): both
//! keep what the assembled `K` and a Householder solver round away beside a stiff part.

use super::energy::Forms;
use super::{dot, jacobi, mass_times, ModalError, RITZ_MAX};
use crate::assemble::System;
use faer::{Mat, Side};

/// Rayleigh-Ritz over the lowest `wanted` (at most [`RITZ_MAX`]) computed modes with the
/// elements' deflection forms for `K`; the modes above are kept as they are.
pub fn refine(
    sys: &System,
    forms: &Forms,
    mut pairs: Vec<(f64, Vec<f64>)>,
    wanted: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    let m = pairs.len().min(wanted).min(RITZ_MAX);
    if m == 0 {
        return Ok(pairs);
    }
    let basis: Vec<&[f64]> = pairs[..m].iter().map(|(_, v)| v.as_slice()).collect();
    let masses: Vec<Vec<f64>> = basis.iter().map(|v| mass_times(sys, v)).collect();
    let ms = Mat::<f64>::from_fn(m, m, |a, b| {
        0.5 * (dot(basis[a], &masses[b]) + dot(basis[b], &masses[a]))
    });
    let gram = forms.gram(&basis);
    let ks = Mat::<f64>::from_fn(m, m, |a, b| gram[a][b]);
    let Ok(llt) = ms.llt(Side::Lower) else {
        // The computed modes are not independent in M: keep them as the solver gave them.
        return Ok(pairs);
    };
    let l = llt.L();
    let mut x = ks.clone();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut a = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    let a: Vec<Vec<f64>> = (0..m)
        .map(|i| (0..m).map(|j| 0.5 * (a[(i, j)] + a[(j, i)])).collect())
        .collect();
    if a.iter().flatten().any(|x| !x.is_finite()) {
        return Ok(pairs);
    }
    let (_, u) = jacobi::eigen(a).ok_or(ModalError::NoConvergence)?;
    let mut y = Mat::<f64>::from_fn(m, m, |i, j| u[i][j]);
    l.transpose().solve_upper_triangular_in_place(y.as_mut());
    let n = sys.len();
    let mut refined: Vec<(f64, Vec<f64>)> = (0..m)
        .map(|c| {
            let mut v = vec![0.0; n];
            for (a, b) in basis.iter().enumerate() {
                let w = y[(a, c)];
                v.iter_mut().zip(*b).for_each(|(x, b)| *x += w * b);
            }
            // The Rayleigh quotient from the deflections: second order in the shape's error.
            let lambda = forms.total(&v, &v) / dot(&v, &mass_times(sys, &v));
            (lambda, v)
        })
        .collect();
    refined.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs.splice(..m, refined);
    Ok(pairs)
}
