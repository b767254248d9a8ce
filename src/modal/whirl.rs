//! Modes at speed: the free motion `M q'' + Omega G q' + K q = 0` of the spinning drive, with
//! `G` the gyroscopic matrix per unit reference speed (the first motor's). Undamped, so that
//! the frequencies are those a Campbell diagram plots; with `M = L L^T` and `q = L^-T y` it
//! is `y'' + Omega G~ y' + K~ y = 0`, whose first-order form `[[0, I], [-K~, -Omega G~]]` has
//! the eigenvalues `+/- i omega`. A mode whirls forward when its orbit turns with the spin of
//! the parts that carry it, backward when against; modes without lateral motion do not whirl.
//!
//! Dense (the first-order form is twice the size of the system and not symmetric), so up to
//! [`super::DENSE_LIMIT`] coordinates.

use super::dense::dense;
use super::ModalError;
use crate::assemble::gyroscopic::{self, Gyroscopic};
use crate::assemble::{Entries, System};
use crate::model::{Axis, DesignId, Model};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::{Mat, Side};
use std::f64::consts::PI;

/// Which way a mode's orbit turns relative to the spin of the parts that move in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Whirl {
    Forward,
    Backward,
    /// Lateral orbits of both senses (neither carries three quarters of the orbits' sum).
    Mixed,
    /// Too little lateral motion to whirl (its lateral coordinates carry under
    /// [`LATERAL_SHARE`] of its kinetic energy: a torsional or axial mode), or the drive stands
    /// still.
    None,
}

/// A mode whirls when its lateral coordinates (translations across the axis and tilts) carry
/// at least this share of its kinetic energy: a torsional mode that the meshes couple to a
/// little lateral motion is not called a whirl.
pub const LATERAL_SHARE: f64 = 0.1;

#[derive(Clone, Debug, serde::Serialize)]
pub struct SpinningMode {
    /// Natural frequency at the speed, in Hz.
    pub frequency: f64,
    pub whirl: Whirl,
}

/// A mode's frequency derivatives at one speed, in Hz per unit.
#[derive(Clone, Debug)]
pub struct Derivatives {
    pub mode: SpinningMode,
    /// d f / d Omega, Hz per rad/s of the reference speed.
    pub by_speed: f64,
    /// d f / d b for the design variables that move no gear ratio.
    pub by_design: Vec<(DesignId, f64)>,
}

/// `x^H A x` of a real matrix and a complex vector (columns: real and imaginary parts), as
/// (real, imaginary).
fn hermitian(a: &Entries, x: &Mat<f64>) -> (f64, f64) {
    a.0.iter().fold((0.0, 0.0), |(re, im), &(i, j, v)| {
        let (ai, bi, aj, bj) = (x[(i, 0)], x[(i, 1)], x[(j, 0)], x[(j, 1)]);
        (re + v * (ai * aj + bi * bj), im + v * (ai * bj - bi * aj))
    })
}

/// A model's spin-dependent system: M, K and G over one DOF set.
pub struct Spinning {
    pub sys: System,
    pub gyro: Gyroscopic,
    /// Design variables whose derivatives are exact: those that move no gear's radius.
    exact: Vec<DesignId>,
    /// The spin of each coordinate's node (per unit reference speed; 0 where nothing drives
    /// it): the sense a forward orbit turns in.
    spins: Vec<f64>,
    /// Lateral coordinate pairs `(y, z)` and `(tilt_y, tilt_z)` of one node.
    pairs: Vec<(usize, usize)>,
    /// `M`'s entries between lateral coordinates: the kinetic energy of a mode's lateral part.
    lateral_mass: Entries,
    /// `M = L L^T`, `L^-1 K L^-T` and `L^-1 G L^-T`, the same at every speed.
    reduced: Result<Reduced, ModalError>,
}

struct Reduced {
    l: Mat<f64>,
    k: Mat<f64>,
    g: Mat<f64>,
}

impl Reduced {
    fn new(sys: &System, g: &Entries) -> Result<Reduced, ModalError> {
        let n = sys.len();
        if n > super::DENSE_LIMIT {
            return Err(ModalError::TooLarge { dofs: n });
        }
        let m = dense(n, &sys.m);
        let llt = m.llt(Side::Lower).map_err(|e| {
            let LltError::NonPositivePivot { index } = e;
            ModalError::MassSingular {
                coordinate: sys.dofs.describe(index),
            }
        })?;
        let l = llt.L().to_owned();
        let reduce = |a: &Mat<f64>| {
            let mut x = a.clone();
            l.solve_lower_triangular_in_place(x.as_mut());
            let mut y = x.transpose().to_owned();
            l.solve_lower_triangular_in_place(y.as_mut());
            y.transpose().to_owned()
        };
        let (k, g) = (reduce(&dense(n, &sys.k)), reduce(&dense(n, g)));
        Ok(Reduced { l, k, g })
    }

    /// The first-order form at `omega`, `[[0, I], [-K~, -omega G~]]`.
    fn first_order(&self, sys: &System, omega: f64) -> Result<Mat<f64>, ModalError> {
        let n = self.k.nrows();
        let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(j - n == i)),
            (false, true) => -self.k[(i - n, j)],
            (false, false) => -omega * self.g[(i - n, j - n)],
        });
        let not_finite = (0..2 * n).find(|&i| (0..2 * n).any(|j| !a[(i, j)].is_finite()));
        match not_finite {
            Some(i) => Err(ModalError::Overflow {
                coordinate: sys.dofs.describe(i % n),
            }),
            None => Ok(a),
        }
    }
}

/// The columns of the lowest elastic modes among eigenvalues `s`: the `2 rigid` nearest zero
/// are the rigid-body modes; of each elastic pair `+/- i omega` the one with positive
/// imaginary part, by frequency.
fn elastic(s: &[faer::c64], rigid: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&x, &y| s[x].norm().total_cmp(&s[y].norm()).then(x.cmp(&y)));
    let mut out: Vec<usize> = order[(2 * rigid).min(s.len())..]
        .iter()
        .copied()
        .filter(|&c| s[c].im > 0.0)
        .collect();
    out.sort_by(|&x, &y| s[x].im.total_cmp(&s[y].im).then(x.cmp(&y)));
    out
}

impl Spinning {
    pub fn new(model: &Model, sys: System) -> Spinning {
        let gyro = gyroscopic::assemble(model, &sys.dofs);
        let exact = (0..model.designs.len())
            .map(DesignId)
            .filter(|&d| !gyroscopic::changes_a_ratio(model, d))
            .collect();
        let spins = sys
            .dofs
            .dofs
            .iter()
            .map(|(node, _)| model.nodes[node.0].spin.unwrap_or(0.0))
            .collect();
        let mut pairs = Vec::new();
        for node in 0..model.nodes.len() {
            let at = sys.dofs.node(crate::model::NodeId(node));
            for (a, b) in [(Axis::LateralY, Axis::LateralZ), (Axis::TiltY, Axis::TiltZ)] {
                if let (Some(i), Some(j)) = (at[a.index()], at[b.index()]) {
                    pairs.push((i, j));
                }
            }
        }
        let reduced = Reduced::new(&sys, &gyro.g);
        let mut lateral = vec![false; sys.len()];
        for &(i, j) in &pairs {
            lateral[i] = true;
            lateral[j] = true;
        }
        let lateral_mass = Entries(
            sys.m
                .0
                .iter()
                .copied()
                .filter(|&(i, j, _)| lateral[i] && lateral[j])
                .collect(),
        );
        Spinning {
            sys,
            gyro,
            exact,
            spins,
            pairs,
            lateral_mass,
            reduced,
        }
    }

    /// The lowest `count` elastic modes at reference speed `omega` (rad/s), skipping the
    /// `rigid` rigid-body modes.
    pub fn modes_at(
        &self,
        omega: f64,
        count: usize,
        rigid: usize,
    ) -> Result<Vec<SpinningMode>, ModalError> {
        Ok(self
            .solve(omega, count, rigid)?
            .into_iter()
            .map(|(mode, _)| mode)
            .collect())
    }

    /// Mode `rank`'s (0-based, elastic) frequency derivatives at `omega`: with respect to the
    /// speed and to each design variable, for a mass-normalized-free eigenvector `x` of the
    /// gyroscopic problem (its left eigenvector is `x` itself):
    /// `d lambda / d b = -x^H (lambda^2 dM + lambda Omega dG + dK) x / x^H (2 lambda M + Omega G) x`.
    pub fn derivatives_at(
        &self,
        omega: f64,
        rank: usize,
        rigid: usize,
    ) -> Result<Option<Derivatives>, ModalError> {
        let solved = self.solve(omega, rank + 1, rigid)?;
        let Some((mode, x)) = solved.into_iter().nth(rank) else {
            return Ok(None);
        };
        let w = 2.0 * PI * mode.frequency;
        // x^H M x and x^H K x are real, x^H G x = i gamma for the skew G.
        let m = hermitian(&self.sys.m, &x).0;
        let gamma = hermitian(&self.gyro.g, &x).1;
        let d0 = 2.0 * w * m + omega * gamma;
        let by_speed = -w * gamma / d0;
        let design = self
            .exact
            .iter()
            .map(|&d| {
                let n = hermitian(&self.sys.dk[d.0], &x).0
                    - w * w * hermitian(&self.sys.dm[d.0], &x).0
                    - w * omega * hermitian(&self.gyro.dg[d.0], &x).1;
                (d, n / d0 / (2.0 * PI))
            })
            .collect();
        Ok(Some(Derivatives {
            mode,
            by_speed: by_speed / (2.0 * PI),
            by_design: design,
        }))
    }

    /// The lowest `count` elastic modes at `omega` with their displacement eigenvectors
    /// (real and imaginary parts, the columns of `n x 2`).
    fn solve(
        &self,
        omega: f64,
        count: usize,
        rigid: usize,
    ) -> Result<Vec<(SpinningMode, Mat<f64>)>, ModalError> {
        let r = self.reduced.as_ref().map_err(Clone::clone)?;
        let n = r.k.nrows();
        let evd = r
            .first_order(&self.sys, omega)?
            .eigen()
            .map_err(|_| ModalError::NoConvergence)?;
        let (s, u) = (evd.S(), evd.U());
        let values: Vec<faer::c64> = (0..2 * n).map(|i| s[i]).collect();
        let mut out = Vec::new();
        for &c in elastic(&values, rigid).iter().take(count) {
            // q = L^-T y for the real and imaginary parts of the mode's displacement part.
            let mut q = Mat::<f64>::from_fn(n, 2, |row, part| {
                let z = u[(row, c)];
                if part == 0 {
                    z.re
                } else {
                    z.im
                }
            });
            r.l.transpose().solve_upper_triangular_in_place(q.as_mut());
            let mode = SpinningMode {
                frequency: values[c].im / (2.0 * PI),
                whirl: self.whirl(&q, omega),
            };
            out.push((mode, q));
        }
        Ok(out)
    }

    /// The frequency (Hz) of elastic mode `rank` at `omega` from the eigenvalues alone
    /// (no eigenvectors: about a third of the work), as [`Spinning::modes_at`] orders them.
    pub fn frequency_at(
        &self,
        omega: f64,
        rank: usize,
        rigid: usize,
    ) -> Result<Option<f64>, ModalError> {
        let r = self.reduced.as_ref().map_err(Clone::clone)?;
        let values = r
            .first_order(&self.sys, omega)?
            .eigenvalues()
            .map_err(|_| ModalError::NoConvergence)?;
        Ok(elastic(&values, rigid)
            .get(rank)
            .map(|&c| values[c].im / (2.0 * PI)))
    }

    /// The sense of the mode's orbits, each `Im(q_y conj q_z)` (positive: turning from y to z,
    /// about +x) against the spin of its node.
    fn whirl(&self, q: &Mat<f64>, omega: f64) -> Whirl {
        let total = hermitian(&self.sys.m, q).0;
        let lateral = hermitian(&self.lateral_mass, q).0;
        if lateral < LATERAL_SHARE * total || lateral.is_nan() {
            return Whirl::None;
        }
        let (mut with, mut against) = (0.0f64, 0.0f64);
        for &(i, j) in &self.pairs {
            // Im((a + i b)(c - i d)) = b c - a d
            let turn = q[(i, 1)] * q[(j, 0)] - q[(i, 0)] * q[(j, 1)];
            let sense = turn * (self.spins[i] * omega).signum();
            if self.spins[i] * omega == 0.0 {
                continue;
            }
            if sense > 0.0 {
                with += sense;
            } else {
                against -= sense;
            }
        }
        if with + against == 0.0 {
            return Whirl::None;
        }
        if with >= 0.75 * (with + against) {
            Whirl::Forward
        } else if against >= 0.75 * (with + against) {
            Whirl::Backward
        } else {
            Whirl::Mixed
        }
    }
}
