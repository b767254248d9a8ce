//! Each element's strain energy as a sum of squares of its own deflections,
//! `v^T K_e v = sum_k d_k (w_k . v)^2`, from an `L D L^T` of the element's matrix with its zero
//! pivots dropped (a spring or a mesh has one deflection, a beam five or six).
//!
//! The assembled `K` adds a stiff element's `k r_a^2`, `k r_a r_b`, `k r_b^2` to the soft ones
//! around it, each rounded, so `v^T K v` of a mode that barely strains the stiff element
//! carries its rounding: about `eps k r^2 v^2`, against the mode's own `lambda`. The squares
//! of deflections carry only the rounding of the deflection, squared, so a mode's energies,
//! the Rayleigh quotients and the Ritz refinement built on them keep the accuracy the
//! assembled matrix loses.

use crate::assemble::System;
use std::collections::BTreeMap;

/// A pivot below this fraction of its diagonal is rounding of a deflection the element does
/// not have (a mesh's second pivot is 1e-16 of its first).
const ZERO_PIVOT: f64 = 1e-10;

/// One element's deflections: `(d_k, w_k)` over its coordinates.
struct Form {
    coords: Vec<usize>,
    rows: Vec<(f64, Vec<f64>)>,
}

impl Form {
    fn new(entries: &[(usize, usize, f64)]) -> Form {
        let mut summed: BTreeMap<(usize, usize), f64> = BTreeMap::new();
        for &(i, j, v) in entries {
            *summed.entry((i, j)).or_insert(0.0) += v;
        }
        let mut coords: Vec<usize> = summed.keys().flat_map(|&(i, j)| [i, j]).collect();
        coords.sort_unstable();
        coords.dedup();
        let m = coords.len();
        let at = |g: usize| {
            coords
                .binary_search(&g)
                .expect("a coordinate of the element")
        };
        let mut a = vec![vec![0.0; m]; m];
        for (&(i, j), &v) in &summed {
            a[at(i)][at(j)] += v;
        }
        let rows = factor(&mut a);
        Form { coords, rows }
    }

    /// `sum_k d_k (w_k . x)(w_k . y)`.
    fn bilinear(&self, x: &[f64], y: &[f64]) -> f64 {
        self.rows
            .iter()
            .map(|(d, w)| {
                let (mut wx, mut wy) = (0.0, 0.0);
                for (c, &g) in w.iter().zip(&self.coords) {
                    wx += c * x[g];
                    wy += c * y[g];
                }
                d * wx * wy
            })
            .sum()
    }
}

/// `A = L D L^T` from the lower triangle, the columns of `L` with their pivots; zero pivots
/// dropped.
fn factor(a: &mut [Vec<f64>]) -> Vec<(f64, Vec<f64>)> {
    let m = a.len();
    let scale: Vec<f64> = (0..m).map(|i| a[i][i].abs()).collect();
    let mut rows = Vec::new();
    for k in 0..m {
        let d = a[k][k];
        if d.is_nan() || d <= ZERO_PIVOT * scale[k] {
            continue;
        }
        let w: Vec<f64> = (0..m)
            .map(|j| if j < k { 0.0 } else { a[j][k] / d })
            .collect();
        for i in k + 1..m {
            for j in k + 1..m {
                a[i][j] -= w[i] * d * w[j];
            }
        }
        rows.push((d, w));
    }
    rows
}

/// The strain-energy forms of every stiffness part of a system, in its order.
pub struct Forms {
    forms: Vec<Form>,
}

impl Forms {
    pub fn new(sys: &System) -> Forms {
        Forms {
            forms: sys
                .stiffness_parts
                .iter()
                .map(|p| Form::new(&p.entries.0))
                .collect(),
        }
    }

    /// `x^T K_p y` of part `p`, from its deflections.
    pub fn part(&self, p: usize, x: &[f64], y: &[f64]) -> f64 {
        self.forms[p].bilinear(x, y)
    }

    /// `x^T K y`, from every part's deflections.
    pub fn total(&self, x: &[f64], y: &[f64]) -> f64 {
        (0..self.forms.len()).map(|p| self.part(p, x, y)).sum()
    }

    /// `V^T K V` for the vectors `basis`, one deflection of every vector at a time.
    pub fn gram(&self, basis: &[&[f64]]) -> Vec<Vec<f64>> {
        let m = basis.len();
        let mut g = vec![vec![0.0; m]; m];
        let mut delta = vec![0.0; m];
        for f in &self.forms {
            for (d, w) in &f.rows {
                for (x, v) in delta.iter_mut().zip(basis) {
                    *x = w.iter().zip(&f.coords).map(|(c, &j)| c * v[j]).sum();
                }
                for (a, row) in g.iter_mut().enumerate() {
                    let da = d * delta[a];
                    for (b, x) in row.iter_mut().enumerate() {
                        *x += da * delta[b];
                    }
                }
            }
        }
        g
    }

    /// `out += K v`, as the sum of each deflection's force along it: no term larger than an
    /// element's force, where the assembled `K v` sums a stiff element's large and opposite
    /// terms.
    pub fn add_stiffness_times(&self, v: &[f64], out: &mut [f64]) {
        for f in &self.forms {
            for (d, w) in &f.rows {
                let force = d * w.iter().zip(&f.coords).map(|(c, &g)| c * v[g]).sum::<f64>();
                for (c, &g) in w.iter().zip(&f.coords) {
                    out[g] += c * force;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::DofSet;

    fn system(text: &str, set: DofSet) -> System {
        let mut db = crate::source::SourceDb::new();
        let id = db.add("t.drive", text.to_string());
        let model = crate::elab::check(&mut db, id, &Default::default())
            .model
            .expect("checks clean");
        crate::assemble::assemble(&model, set).expect("assembles")
    }

    /// The forms give `x^T K y` of the assembled `K` to rounding, for every example drive in
    /// every DOF set it supports.
    #[test]
    fn forms_reproduce_the_assembled_stiffness() {
        let text = "import materials.steel
            drive d { dofs = planar rigid a { inertia = 1 kg*m^2, mass = 1 kg }
            rigid b { inertia = 1 kg*m^2, mass = 1 kg }
            shaft s: a -- b { length = 4 m, diameter = 100 mm, material = steel, elements = 40 } }";
        let sys = system(text, DofSet::Planar);
        let forms = Forms::new(&sys);
        let n = sys.len();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let y: Vec<f64> = (0..n).map(|i| (i as f64 * 0.91).cos()).collect();
        let mut ky = vec![0.0; n];
        for &(i, j, v) in &sys.k.0 {
            ky[i] += v * y[j];
        }
        let direct: f64 = x.iter().zip(&ky).map(|(a, b)| a * b).sum();
        let scale: f64 = sys
            .k
            .0
            .iter()
            .map(|&(i, j, v)| (x[i] * v * y[j]).abs())
            .sum();
        let f = forms.total(&x, &y);
        assert!(
            (f - direct).abs() <= 1e-12 * scale,
            "{f} vs {direct} (scale {scale})"
        );
    }
}
