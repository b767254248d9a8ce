//! The gyroscopic matrix `G` of the spinning parts: with it the free motion at a reference
//! speed `Omega` is `M q'' + Omega G q' + K q = 0`. `G` is skew-symmetric and couples the two
//! tilts of a node (or of a beam's sections); it is assembled per unit reference speed, each
//! part weighted by its spin (its speed per unit reference speed, from the gear train).
//!
//! A body spinning at `s Omega` about its axis x with polar inertia `J_x`, tilted by small
//! `(r_y, r_z)`, keeps its angular momentum `J_x s Omega` along its own axis, whose direction
//! is `(1, r_z, -r_y)`. Its rate `J_x s Omega (0, r_z', -r_y')` is the moment the supports
//! give: `J_d r_y'' + J_x s Omega r_z' = M_y`, `J_d r_z'' - J_x s Omega r_y' = M_z`.
//! A beam spreads this over its sections: `G = s rho I_p int (Psi_y^T Psi_z - Psi_z^T Psi_y) dx`
//! with `Psi_y`, `Psi_z` the rotations `r_y`, `r_z` of a section in terms of the element's
//! coordinates (Nelson & McVaugh 1976, "The dynamics of rotor-bearing systems using finite
//! elements", J. Eng. Ind. 98(2); Nelson 1980 for the Timoshenko form).

use super::elements::{self, Mat12};
use super::timoshenko;
use super::{designs_of, scatter, seed, DofMap, Entries};
use crate::ad::{Dual, Scalar};
use crate::model::{BeamTheory, DesignId, Model, NodeId, Param};
use nalgebra::{Matrix3, Matrix6, SMatrix, SVector, Vector3};

/// `G` per unit reference speed and its derivatives per design variable.
pub struct Gyroscopic {
    pub g: Entries,
    /// Indexed by `DesignId`; the spins are held (see [`changes_a_ratio`]).
    pub dg: Vec<Entries>,
}

/// Whether design variable `d` moves a gear's radius, and with it the spins of the parts
/// beyond that gear: [`assemble`]'s derivatives hold the spins fixed, so they leave that
/// part of `dG/db` out.
pub fn changes_a_ratio(model: &Model, d: DesignId) -> bool {
    model.gears.iter().any(|g| g.radius.derivative(d) != 0.0)
}

/// `G` per unit reference speed over `dofs`: every rigid body and every shaft element,
/// weighted by its node's spin (0 where nothing drives it: a part no motor turns does not
/// spin), a shaft's sections turning as its beam theory has them (`phi` of its Timoshenko
/// element, 0 for Euler-Bernoulli); with its exact derivatives (dual numbers) at fixed spins.
/// The carrier frame's Coriolis and centripetal terms of planetary sets are not included.
pub fn assemble(model: &Model, dofs: &DofMap) -> Gyroscopic {
    let spin = |n: NodeId| model.nodes[n.0].spin.unwrap_or(0.0);
    let mut out = Gyroscopic {
        g: Entries::default(),
        dg: vec![Entries::default(); model.designs.len()],
    };
    let zero = Param::constant(0.0);
    for r in &model.rigids {
        let iy = r.inertia_y.as_ref().unwrap_or(&zero);
        let iz = r.inertia_z.as_ref().unwrap_or(&zero);
        let angles: [&Param; 3] = match &r.orientation {
            Some([a, b, c]) => [a, b, c],
            None => [&zero, &zero, &zero],
        };
        let rotated = r.orientation.is_some();
        let params = [&r.inertia, iy, iz, angles[0], angles[1], angles[2]];
        let s = Dual::cst(spin(r.node));
        let map = dofs.node(r.node);
        add(&mut out, &params, &map, &|p: &[Dual]| {
            let inertia = Vector3::new(p[0], p[1], p[2]);
            let polar = if rotated {
                let rot = elements::rotation(p[3], p[4], p[5]);
                (rot * Matrix3::from_diagonal(&inertia) * rot.transpose())[(0, 0)]
            } else {
                p[0]
            };
            disc(polar * s)
        });
    }
    for sh in &model.shafts {
        let m = &sh.material;
        let params = [
            &m.e,
            &m.g,
            &m.rho,
            &sh.outer_diameter,
            &sh.inner_diameter,
            &sh.length,
        ];
        let n = Dual::cst(sh.elements as f64);
        let theory = sh.beam;
        for w in sh.nodes.windows(2) {
            let mut map = dofs.node(w[0]).to_vec();
            map.extend(dofs.node(w[1]));
            let s = Dual::cst(spin(w[0]));
            add(&mut out, &params, &map, &|p: &[Dual]| {
                let l = p[5] / n;
                let (_, _, polar) = elements::section(p[3], p[4]);
                let phi = match theory {
                    BeamTheory::EulerBernoulli => Dual::cst(0.0),
                    BeamTheory::Timoshenko => timoshenko::shear_ratio(
                        &timoshenko::Section::circular(p[0], p[1], p[2], p[3], p[4]),
                        l,
                    ),
                };
                beam(p[2], polar, l, phi) * s
            });
        }
    }
    out
}

/// Adds a part's `G` and, per design variable its parameters depend on, its derivative.
fn add<const N: usize>(
    out: &mut Gyroscopic,
    params: &[&Param],
    map: &[Option<usize>],
    f: &dyn Fn(&[Dual]) -> SMatrix<Dual, N, N>,
) {
    scatter(&mut out.g, &f(&seed(params, None)), map, |v| v.re, false);
    for d in designs_of(params, None) {
        scatter(
            &mut out.dg[d.0],
            &f(&seed(params, Some(d))),
            map,
            |v| v.eps,
            false,
        );
    }
}

/// Three-point Gauss-Legendre on [0, 1]: exact for the quartic products of the quadratic
/// rotation shape functions.
const GAUSS: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// The rotation of a section at `xi = x / l` of a beam element in one bending plane, on
/// (deflection, rotation) at both ends in that plane's slope convention: the derivative of
/// the Hermite cubic for Euler-Bernoulli (`phi = 0`), and the shear-deformable rotation field
/// of the Timoshenko element with `phi = 12 E I / (kappa G A l^2)`.
pub fn rotation_shape<T: Scalar>(xi: f64, l: T, phi: T) -> [T; 4] {
    let c = T::cst;
    let one = T::one() + phi;
    [
        c(6.0 * (xi * xi - xi)) / (l * one),
        (c(1.0 - 4.0 * xi + 3.0 * xi * xi) + phi * c(1.0 - xi)) / one,
        c(-6.0 * (xi * xi - xi)) / (l * one),
        (c(-2.0 * xi + 3.0 * xi * xi) + phi * c(xi)) / one,
    ]
}

/// `(Psi_y, Psi_z)` of a beam element over its 12 coordinates (node a then b, each
/// `[ux, uy, uz, rx, ry, rz]`): `r_z = v'` in x-y on (uy, rz), `r_y = -w'` in x-z on (uz, ry).
fn section_rotations<T: Scalar>(xi: f64, l: T, phi: T) -> (SVector<T, 12>, SVector<T, 12>) {
    let p = rotation_shape(xi, l, phi);
    let mut ry = SVector::<T, 12>::zeros();
    let mut rz = SVector::<T, 12>::zeros();
    for (k, (tr_rz, rot_rz, tr_ry, rot_ry)) in
        [(1, 5, 2, 4), (7, 11, 8, 10)].into_iter().enumerate()
    {
        rz[tr_rz] = p[2 * k];
        rz[rot_rz] = p[2 * k + 1];
        // w = -(slope) convention: r_y = -w', so the deflection terms change sign.
        ry[tr_ry] = -p[2 * k];
        ry[rot_ry] = p[2 * k + 1];
    }
    (ry, rz)
}

/// The gyroscopic matrix of a beam element of length `l`, per unit spin: `rho I_p` times the
/// skew part of `int Psi_y^T Psi_z dx`.
pub fn beam<T: Scalar>(rho: T, polar: T, l: T, phi: T) -> Mat12<T> {
    let mut g = Mat12::zeros();
    for (xi, w) in GAUSS {
        let (ry, rz) = section_rotations(xi, l, phi);
        let s = rho * polar * l * T::cst(w);
        for a in 0..12 {
            for b in 0..12 {
                g[(a, b)] += s * (ry[a] * rz[b] - rz[a] * ry[b]);
            }
        }
    }
    g
}

/// The rotary inertia of a beam element's sections, `rho I int (Psi_y^T Psi_y + Psi_z^T
/// Psi_z) dx`: the mass the rotations carry (here to check [`beam`]'s shape functions against
/// the textbook matrix).
pub fn rotary_inertia<T: Scalar>(rho: T, inertia: T, l: T, phi: T) -> Mat12<T> {
    let mut m = Mat12::zeros();
    for (xi, w) in GAUSS {
        let (ry, rz) = section_rotations(xi, l, phi);
        let s = rho * inertia * l * T::cst(w);
        for a in 0..12 {
            for b in 0..12 {
                m[(a, b)] += s * (ry[a] * ry[b] + rz[a] * rz[b]);
            }
        }
    }
    m
}

/// The gyroscopic matrix of a rigid body on one node, per unit spin: `J_x` couples the
/// tilts, `G[ry, rz] = J_x`, `G[rz, ry] = -J_x`.
pub fn disc<T: Scalar>(polar: T) -> Matrix6<T> {
    let mut g = Matrix6::zeros();
    g[(4, 5)] = polar;
    g[(5, 4)] = -polar;
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotary inertia of the Euler-Bernoulli (Rayleigh) beam in one plane, `rho I / (30 l)`
    /// times the textbook matrix (Przemieniecki, "Theory of Matrix Structural Analysis", 1968,
    /// eq. 11.42; Friswell et al. 2010, eq. 5.106), from the shape functions by quadrature.
    #[test]
    fn rotary_inertia_is_the_textbook_matrix() {
        let (rho, i, l) = (7850.0, 3.1e-6, 0.37);
        let m = rotary_inertia(rho, i, l, 0.0);
        let s = rho * i / (30.0 * l);
        let book = [
            [36.0, 3.0 * l, -36.0, 3.0 * l],
            [3.0 * l, 4.0 * l * l, -3.0 * l, -l * l],
            [-36.0, -3.0 * l, 36.0, -3.0 * l],
            [3.0 * l, -l * l, -3.0 * l, 4.0 * l * l],
        ];
        let mut compared = 0;
        // x-y on (uy, rz) keeps the signs; x-z on (uz, ry) flips the deflection-rotation ones.
        for (idx, flip) in [([1, 5, 7, 11], 1.0), ([2, 4, 8, 10], -1.0)] {
            for a in 0..4 {
                for b in 0..4 {
                    let sign = if (a % 2) != (b % 2) { flip } else { 1.0 };
                    let want = s * book[a][b] * sign;
                    let got = m[(idx[a], idx[b])];
                    assert!(
                        (got - want).abs() <= 1e-12 * s * 36.0,
                        "{a} {b}: {got} vs {want}"
                    );
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 32);
    }

    /// A beam spinning as a rigid body tilts without bending: its gyroscopic moment is that of
    /// a rigid body of polar inertia `rho I_p l`, so `G` on a rigid tilt rate equals
    /// [`disc`]'s with that inertia (the moments, about the element's middle).
    #[test]
    fn a_rigidly_tilting_beam_has_the_gyroscopic_moment_of_a_disc() {
        let (rho, ip, l) = (7850.0, 6.2e-6, 0.5);
        for phi in [0.0, 0.3, 2.0] {
            let g = beam(rho, ip, l, phi);
            // Rigid tilt rate about y: r_y' = 1 at both nodes, w' = -(x - l/2) r_y'.
            let mut q = SVector::<f64, 12>::zeros();
            q[4] = 1.0;
            q[10] = 1.0;
            q[2] = l / 2.0;
            q[8] = -l / 2.0;
            let f = g * q;
            // The moment about z of the element's generalized forces: rz moments plus the
            // lateral y forces times their arm about the middle.
            let mz = f[5] + f[11] + f[1] * (-l / 2.0) + f[7] * (l / 2.0);
            let want = -rho * ip * l;
            assert!(
                (mz - want).abs() <= 1e-12 * want.abs(),
                "phi {phi}: {mz} vs {want}"
            );
        }
    }

    /// The sections of the Timoshenko element turn as its mass has them: the rotary inertia
    /// from [`rotation_shape`] with the element's `phi` is its rotary mass, in both planes.
    #[test]
    fn the_rotation_field_is_the_timoshenko_elements() {
        let mut compared = 0;
        for (outer, inner, l) in [(0.2, 0.0, 0.1), (0.3, 0.18, 0.05), (0.06, 0.0, 0.4)] {
            let s = timoshenko::Section::circular(210e9, 81e9, 7850.0, outer, inner);
            let phi = timoshenko::shear_ratio(&s, l);
            let m = rotary_inertia(s.rho, s.i, l, phi);
            for (sign, idx) in [(1.0, [1, 5, 7, 11]), (-1.0, [2, 4, 8, 10])] {
                let rotary = timoshenko::bending(&s, l, sign).rotary;
                let scale = rotary.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for a in 0..4 {
                    for b in 0..4 {
                        let got = m[(idx[a], idx[b])];
                        assert!(
                            (got - rotary[(a, b)]).abs() <= 1e-12 * scale,
                            "phi {phi}: {got} vs {}",
                            rotary[(a, b)]
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert_eq!(compared, 96);
    }

    #[test]
    fn beam_gyroscopic_matrix_is_skew_symmetric() {
        let g = beam(7850.0, 6.2e-6, 0.5, 0.4);
        let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0);
        for a in 0..12 {
            for b in 0..12 {
                assert!((g[(a, b)] + g[(b, a)]).abs() <= 1e-15 * scale);
            }
        }
    }
}
