//! The error test's weights. `rtol` is relative to each quantity; `atol` is relative to a
//! reference magnitude of its kind (the motor's locked-rotor current and torque, its
//! synchronous speed, 1 rad or 1 m for coordinates), so it is a plain number as the language
//! says.
//!
//! Coordinates are also weighed by the elastic forces their error causes, element by element:
//! a drive turns through hundreds of radians while its shafts twist by micro-radians, and a
//! tolerance on the angles alone would leave the shaft torques, which the engineer wants,
//! uncontrolled. A force's tolerance never falls below the round-off of the absolute
//! coordinates it is computed from.

use super::coupled::Triplets;
use crate::assemble::System;

#[derive(Clone, Debug)]
pub struct Scales {
    pub rtol: f64,
    pub atol: f64,
    pub current: f64,
    pub speed: f64,
    pub force: f64,
}

/// The stiffness rows of each element, flattened: row `r` holds
/// `cols, vals[row_ptr[r]..row_ptr[r + 1]]`, and element `e` owns rows
/// `elem_ptr[e]..elem_ptr[e + 1]`. A row that is a multiple (at most 1 in size) of another row
/// of its element is dropped: it never holds the largest component, so a spring or a mesh
/// (rank one) keeps one row.
#[derive(Clone, Debug, Default)]
pub struct ElementForces {
    elem_ptr: Vec<usize>,
    row_ptr: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

/// Whether `a` is `f b` with `|f| <= 1` (same columns, sorted).
fn dominated(a: &[(usize, f64)], b: &[(usize, f64)]) -> bool {
    if a.len() != b.len() || a.is_empty() {
        return false;
    }
    let f = a[0].1 / b[0].1;
    f.abs() <= 1.0
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.0 == y.0 && (x.1 - f * y.1).abs() <= 1e-12 * x.1.abs().max(y.1.abs()))
}

impl ElementForces {
    pub fn new(sys: &System) -> ElementForces {
        let mut f = ElementForces {
            elem_ptr: vec![0],
            row_ptr: vec![0],
            ..ElementForces::default()
        };
        for part in &sys.stiffness_parts {
            let mut t = Triplets::new(&part.entries).0;
            if t.is_empty() {
                continue;
            }
            t.sort_by_key(|&(i, j, _)| (i, j));
            let mut rows: Vec<Vec<(usize, f64)>> = Vec::new();
            for (k, &(i, j, v)) in t.iter().enumerate() {
                if k == 0 || t[k - 1].0 != i {
                    rows.push(Vec::new());
                }
                rows.last_mut().expect("pushed").push((j, v));
            }
            let keep: Vec<&Vec<(usize, f64)>> =
                rows.iter()
                    .enumerate()
                    .filter(|(k, r)| {
                        !rows.iter().enumerate().any(|(m, o)| {
                            m != *k && dominated(r, o) && (!dominated(o, r) || m < *k)
                        })
                    })
                    .map(|(_, r)| r)
                    .collect();
            for r in keep {
                for &(j, v) in r {
                    f.cols.push(j);
                    f.vals.push(v);
                }
                f.row_ptr.push(f.cols.len());
            }
            f.elem_ptr.push(f.row_ptr.len() - 1);
        }
        f
    }

    pub fn len(&self) -> usize {
        self.elem_ptr.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `f(element, largest |K_e x| component, largest |K_e| |x| component)` for each
    /// element in order; `bound` false skips the second (passed as 0).
    fn each(&self, x: &[f64], bound: bool, mut f: impl FnMut(usize, f64, f64)) {
        for (e, w) in self.elem_ptr.windows(2).enumerate() {
            let (mut m, mut b) = (0.0f64, 0.0f64);
            for r in w[0]..w[1] {
                let span = self.row_ptr[r]..self.row_ptr[r + 1];
                let (cols, vals) = (&self.cols[span.clone()], &self.vals[span]);
                let (mut v, mut a) = (0.0, 0.0);
                for (&j, &k) in cols.iter().zip(vals) {
                    let p = k * x[j];
                    v += p;
                    a += p.abs();
                }
                m = m.max(v.abs());
                if bound {
                    b = b.max(a);
                }
            }
            f(e, m, b);
        }
    }
}

/// The layout of a state: currents, coordinates, velocities.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    pub ne: usize,
    pub n: usize,
}

/// Error weights (inverse tolerances) for a state near `y`: one per state component, then
/// one per element force.
///
/// `round_off` adds the force floor of absolute coordinates; sensitivities, which are solved
/// directly rather than iterated, do without.
pub fn weights(
    s: &Scales,
    l: Layout,
    forces: &ElementForces,
    y: &[f64],
    round_off: bool,
    tol: &mut Vec<f64>,
) {
    let (iq, iv) = (l.ne, l.ne + l.n);
    tol.clear();
    tol.resize(y.len(), 0.0);
    // Straight loops over each kind, so that they vectorize.
    for (range, reference) in [(0..iq, s.current), (iq..iv, 1.0), (iv..y.len(), s.speed)] {
        let floor = s.atol * reference;
        for (w, v) in tol[range.clone()].iter_mut().zip(&y[range]) {
            *w = 1.0 / (s.rtol * v.abs() + floor);
        }
    }
    forces.each(&y[iq..iv], round_off, |_, f, bound| {
        tol.push(1.0 / (s.rtol * f + s.atol * s.force + 100.0 * f64::EPSILON * bound));
    });
}

/// The RMS of `scale e` weighted by `w`, element forces included.
pub fn norm(l: Layout, forces: &ElementForces, w: &[f64], e: &[f64], scale: f64) -> f64 {
    let len = e.len();
    let mut sum = sum_of_squares(e, &w[..len]);
    let mut fsum = 0.0;
    forces.each(&e[l.ne..l.ne + l.n], false, |k, f, _| {
        fsum += (f * w[len + k]).powi(2)
    });
    sum += fsum;
    scale.abs() * (sum / (len + forces.len()) as f64).sqrt()
}

/// `sum (e_i w_i)^2` with four partial sums, which lets the loop vectorize.
fn sum_of_squares(e: &[f64], w: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ec, wc) = (e.chunks_exact(4), w.chunks_exact(4));
    let (er, wr) = (ec.remainder(), wc.remainder());
    for (a, b) in ec.zip(wc) {
        for k in 0..4 {
            let x = a[k] * b[k];
            acc[k] += x * x;
        }
    }
    let tail: f64 = er.iter().zip(wr).map(|(a, b)| (a * b) * (a * b)).sum();
    acc.iter().sum::<f64>() + tail
}
