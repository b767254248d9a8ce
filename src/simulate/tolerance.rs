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

/// The stiffness of each element as rows of (column, value), flattened: row `r` holds
/// `entries[row_ptr[r]..row_ptr[r + 1]]` and belongs to element `element[r]` (rows of one
/// element are consecutive).
#[derive(Clone, Debug, Default)]
pub struct ElementForces {
    row_ptr: Vec<usize>,
    element: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    count: usize,
}

impl ElementForces {
    pub fn new(sys: &System) -> ElementForces {
        let mut f = ElementForces {
            row_ptr: vec![0],
            ..ElementForces::default()
        };
        for part in &sys.stiffness_parts {
            let mut t = Triplets::new(&part.entries).0;
            if t.is_empty() {
                continue;
            }
            t.sort_by_key(|&(i, j, _)| (i, j));
            for (k, &(i, j, v)) in t.iter().enumerate() {
                if k > 0 && t[k - 1].0 != i {
                    f.row_ptr.push(f.cols.len());
                    f.element.push(f.count);
                }
                f.cols.push(j);
                f.vals.push(v);
            }
            f.row_ptr.push(f.cols.len());
            f.element.push(f.count);
            f.count += 1;
        }
        f
    }

    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Calls `f(element, largest |K_e x| component, largest |K_e| |x| component)` for each
    /// element in order; `bound` false skips the second (passed as 0).
    fn each(&self, x: &[f64], bound: bool, mut f: impl FnMut(usize, f64, f64)) {
        let (mut m, mut b) = (0.0f64, 0.0f64);
        for r in 0..self.element.len() {
            let (mut v, mut a) = (0.0, 0.0);
            for k in self.row_ptr[r]..self.row_ptr[r + 1] {
                let p = self.vals[k] * x[self.cols[k]];
                v += p;
                if bound {
                    a += p.abs();
                }
            }
            m = m.max(v.abs());
            b = b.max(a);
            let e = self.element[r];
            if self.element.get(r + 1) != Some(&e) {
                f(e, m, b);
                (m, b) = (0.0, 0.0);
            }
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
    for (i, v) in y.iter().enumerate() {
        let reference = if i < iq {
            s.current
        } else if i < iv {
            1.0
        } else {
            s.speed
        };
        tol.push(1.0 / (s.rtol * v.abs() + s.atol * reference));
    }
    forces.each(&y[iq..iv], round_off, |_, f, bound| {
        tol.push(1.0 / (s.rtol * f + s.atol * s.force + 100.0 * f64::EPSILON * bound));
    });
}

/// The RMS of `scale e` weighted by `w`, element forces included.
pub fn norm(l: Layout, forces: &ElementForces, w: &[f64], e: &[f64], scale: f64) -> f64 {
    let len = e.len();
    let mut sum: f64 = e.iter().zip(w).map(|(e, w)| (e * w).powi(2)).sum();
    let mut fsum = 0.0;
    forces.each(&e[l.ne..l.ne + l.n], false, |k, f, _| {
        fsum += (f * w[len + k]).powi(2)
    });
    sum += fsum;
    scale.abs() * (sum / (len + forces.len()) as f64).sqrt()
}
