//! The backward differences' own arithmetic, each operation one pass over the stacked
//! vector: with sensitivities the rows are long, and a pass per row (an axpy each) spent more
//! time moving them through the cache than computing. Every sum is formed in the order of
//! the row-by-row form, so the results are the same to the bit.

use super::MAX_ORDER;

/// The rows of the differences as slices, for passes over all of them at once.
fn rows(d: &mut [Vec<f64>]) -> [&mut [f64]; MAX_ORDER + 3] {
    let mut it = d.iter_mut();
    std::array::from_fn(|_| it.next().expect("MAX_ORDER + 3 rows").as_mut_slice())
}

/// The predictor `sum_{j <= order} D_j` and the history part of the derivative,
/// `sum_{1 <= j <= order} g_j D_j`.
pub fn predict(d: &mut [Vec<f64>], order: usize, g: &[f64], pred: &mut [f64], psi: &mut [f64]) {
    let r = rows(d);
    match order {
        1 => predict_n::<1>(&r, g, pred, psi),
        2 => predict_n::<2>(&r, g, pred, psi),
        3 => predict_n::<3>(&r, g, pred, psi),
        4 => predict_n::<4>(&r, g, pred, psi),
        _ => predict_n::<MAX_ORDER>(&r, g, pred, psi),
    }
}

fn predict_n<const O: usize>(r: &[&mut [f64]], g: &[f64], pred: &mut [f64], psi: &mut [f64]) {
    let len = pred.len();
    let first: &[f64] = &r[0][..len];
    let hist: [&[f64]; O] = std::array::from_fn(|j| &r[j + 1][..len]);
    let g: [f64; O] = std::array::from_fn(|j| g[j + 1]);
    for (i, (p, s)) in pred.iter_mut().zip(psi.iter_mut()).enumerate() {
        let (mut a, mut b) = (first[i], 0.0);
        for (row, gj) in hist.iter().zip(g) {
            a += row[i];
            b += gj * row[i];
        }
        *p = a;
        *s = b;
    }
}

/// After an accepted step with correction `dvec`: `D_{order+2} = dvec - D_{order+1}`,
/// `D_{order+1} = dvec`, then `D_j += D_{j+1}` from `j = order` down.
pub fn accept(d: &mut [Vec<f64>], order: usize, dvec: &[f64]) {
    let mut r = rows(d);
    match order {
        1 => accept_n::<1>(&mut r, dvec),
        2 => accept_n::<2>(&mut r, dvec),
        3 => accept_n::<3>(&mut r, dvec),
        4 => accept_n::<4>(&mut r, dvec),
        _ => accept_n::<MAX_ORDER>(&mut r, dvec),
    }
}

fn accept_n<const O: usize>(r: &mut [&mut [f64]; MAX_ORDER + 3], dvec: &[f64]) {
    let len = dvec.len();
    let (low, high) = r.split_at_mut(O + 1);
    let (first, hist) = low.split_first_mut().expect("O + 1 rows");
    let first = &mut first[..len];
    let mut hist: [&mut [f64]; O] = {
        let mut it = hist.iter_mut();
        std::array::from_fn(|_| &mut it.next().expect("O rows")[..len])
    };
    let (next, above) = high.split_at_mut(1);
    let (next, above) = (&mut next[0][..len], &mut above[0][..len]);
    for (i, &v) in dvec.iter().enumerate() {
        above[i] = v - next[i];
        next[i] = v;
        let mut carry = v;
        for row in hist.iter_mut().rev() {
            row[i] += carry;
            carry = row[i];
        }
        first[i] += carry;
    }
}

/// `D[..=order] = (R U)^T D[..=order]`: the differences for a step size times `factor`
/// (scipy's `change_D`), with `ru` the matrix `R U`. The history is finite (a step with a
/// non-finite error is never accepted), so a zero coefficient adds an exact zero.
pub fn change(d: &mut [Vec<f64>], ru: &[[f64; MAX_ORDER + 1]; MAX_ORDER + 1], order: usize) {
    let mut r = rows(d);
    match order {
        1 => change_n::<2>(&mut r, ru),
        2 => change_n::<3>(&mut r, ru),
        3 => change_n::<4>(&mut r, ru),
        4 => change_n::<5>(&mut r, ru),
        _ => change_n::<{ MAX_ORDER + 1 }>(&mut r, ru),
    }
}

fn change_n<const R: usize>(
    r: &mut [&mut [f64]; MAX_ORDER + 3],
    ru: &[[f64; MAX_ORDER + 1]; MAX_ORDER + 1],
) {
    let len = r[0].len();
    let mut it = r.iter_mut();
    let mut rows: [&mut [f64]; R] = std::array::from_fn(|_| &mut it.next().expect("R rows")[..len]);
    for i in 0..len {
        let old: [f64; R] = std::array::from_fn(|k| rows[k][i]);
        for (j, row) in rows.iter_mut().enumerate() {
            let mut v = 0.0;
            for (k, o) in old.iter().enumerate() {
                v += ru[k][j] * o;
            }
            row[i] = v;
        }
    }
}
