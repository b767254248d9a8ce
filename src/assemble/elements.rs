//! Element matrices, generic over [`Scalar`] so that one formula gives both the values and,
//! evaluated with dual numbers, their exact parameter derivatives. Every matrix is in node
//! coordinates `[ux, uy, uz, rx, ry, rz]` per node (x the shaft axis). The algebra is
//! nalgebra's fixed-size types: no heap, and the sizes are checked by the compiler.

use super::timoshenko;
use crate::ad::Scalar;
use crate::model::BeamTheory;
use nalgebra::{Matrix2, Matrix3, Matrix4, Matrix6, SMatrix, SVector, Vector3, Vector6};

/// An element matrix over two nodes.
pub type Mat12<T> = SMatrix<T, 12, 12>;

/// Rotation matrix `Rz(c) Ry(b) Rx(a)`: its columns are the principal axes in node axes.
pub fn rotation<T: Scalar>(a: T, b: T, c: T) -> Matrix3<T> {
    let (sa, ca, sb, cb, sc, cc) = (a.sin(), a.cos(), b.sin(), b.cos(), c.sin(), c.cos());
    Matrix3::new(
        cc * cb,
        cc * sb * sa - sc * ca,
        cc * sb * ca + sc * sa,
        sc * cb,
        sc * sb * sa + cc * ca,
        sc * sb * ca - cc * sa,
        -sb,
        cb * sa,
        cb * ca,
    )
}

/// `[r]x`, the matrix of `v -> r x v`.
pub fn skew<T: Scalar>(r: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -r[2], r[1], r[2], o, -r[0], -r[1], r[0], o)
}

/// `R diag(d) R^T`
fn rotate_diag<T: Scalar>(r: &Matrix3<T>, d: &Vector3<T>) -> Matrix3<T> {
    r * Matrix3::from_diagonal(d) * r.transpose()
}

/// `H^T diag(d) H`: the matrix of the energy `sum d_i (H q)_i^2 / 2`. The weights go on the left
/// factor, so each term rounds as `(h_ia d_i) h_ib`.
pub fn weighted_gram<T: Scalar, const R: usize, const C: usize>(
    h: &SMatrix<T, R, C>,
    d: &SVector<T, R>,
) -> SMatrix<T, C, C> {
    let mut hd = h.transpose();
    for (mut column, di) in hd.column_iter_mut().zip(d.iter()) {
        column *= *di;
    }
    hd * h
}

/// Rigid finite element (5.1): `diag(m, m, m)` and the principal inertias turned into node axes.
pub fn rigid_mass<T: Scalar>(m: T, inertia: Vector3<T>, rot: Option<Matrix3<T>>) -> Matrix6<T> {
    let j = match rot {
        Some(r) => rotate_diag(&r, &inertia),
        None => Matrix3::from_diagonal(&inertia),
    };
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(m);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
    out
}

/// Spring-damper element (5.2) between attachment points at offsets `ra`, `rb` from nodes a
/// and b, with diagonal `k` in principal axes given by `rot`: `K = T^T Theta^T K_k Theta T`,
/// 12 x 12 over (node a, node b). With `to_ground`, only the node-a block is meaningful.
pub fn spring<T: Scalar>(
    k: Vector6<T>,
    ra: Vector3<T>,
    rb: Vector3<T>,
    rot: Option<Matrix3<T>>,
) -> Mat12<T> {
    // Deflection in node axes: [ua + ta x ra - ub - tb x rb ; ta - tb] = G q, 6 x 12.
    let mut g = SMatrix::<T, 6, 12>::zeros();
    for (side, r, sign) in [(0, ra, 1.0), (6, rb, -1.0)] {
        let s = T::cst(sign);
        g.fixed_view_mut::<3, 3>(0, side).fill_diagonal(s);
        g.fixed_view_mut::<3, 3>(3, side + 3).fill_diagonal(s);
        // t x r = -[r]x t
        g.fixed_view_mut::<3, 3>(0, side + 3)
            .copy_from(&(skew(&r) * -s));
    }
    // The deflection in principal axes: Theta = blockdiag(R, R)^T.
    if let Some(r) = rot {
        let rt = r.transpose();
        for rows in [0, 3] {
            let turned = rt * g.fixed_rows::<3>(rows);
            g.fixed_rows_mut::<3>(rows).copy_from(&turned);
        }
    }
    weighted_gram(&g, &k)
}

/// Circular cross-section: area, second moment of area, polar moment.
pub fn section<T: Scalar>(outer: T, inner: T) -> (T, T, T) {
    let (a, i) = timoshenko::circle(outer, inner);
    (a, i, i + i)
}

/// Beam element of length `l` along x (axial, torsion, bending in x-y and x-z): consistent
/// stiffness and mass, 12 x 12. Torsion and axial motion are exact linear elements whatever
/// the `theory`, so the torsional DOF set gets `GJ/l [[1, -1], [-1, 1]]` and
/// `rho J l / 6 [[2, 1], [1, 2]]`. Euler-Bernoulli bending is the Hermite cubic without the
/// section's rotary inertia (slender shafts); Timoshenko's adds shear deformation and rotary
/// inertia (`timoshenko.rs`).
pub fn beam<T: Scalar>(
    theory: BeamTheory,
    (e, g, rho): (T, T, T),
    outer: T,
    inner: T,
    l: T,
) -> (Mat12<T>, Mat12<T>) {
    let (a, i, j) = section(outer, inner);
    let mut k = Mat12::zeros();
    let mut m = Mat12::zeros();
    let two = T::cst(2.0);
    // A bar's stiffness kv [[1, -1], [-1, 1]] and mass mv [[2, 1], [1, 2]] on one coordinate.
    let bar_k = Matrix2::new(T::one(), -T::one(), -T::one(), T::one());
    let bar_m = Matrix2::new(two, T::one(), T::one(), two);
    add_on(&mut k, e * a / l, &bar_k, [0, 6]);
    add_on(&mut m, rho * a * l / T::cst(6.0), &bar_m, [0, 6]);
    add_on(&mut k, g * j / l, &bar_k, [3, 9]);
    add_on(&mut m, rho * j * l / T::cst(6.0), &bar_m, [3, 9]);
    // Bending: (v, rz) in x-y with +slope, (w, ry) in x-z with -slope.
    let bent = match theory {
        BeamTheory::EulerBernoulli => None,
        BeamTheory::Timoshenko => Some(timoshenko::Section::circular(e, g, rho, outer, inner)),
    };
    let c = e * i / l.powi(3);
    let mm = rho * a * l / T::cst(420.0);
    for (tr, rot, s) in [(1, 5, 1.0), (2, 4, -1.0)] {
        let at = [tr, rot, 6 + tr, 6 + rot];
        match &bent {
            None => {
                let (kb, mb) = bending(T::cst(s), l);
                add_on(&mut k, c, &kb, at);
                add_on(&mut m, mm, &mb, at);
            }
            Some(section) => {
                let b = timoshenko::bending(section, l, T::cst(s));
                add_on(&mut k, T::one(), &b.stiffness, at);
                add_on(&mut m, T::one(), &b.translational, at);
                add_on(&mut m, T::one(), &b.rotary, at);
            }
        }
    }
    (k, m)
}

/// `out[idx, idx] += s part`: a block on coordinates that need not be adjacent.
fn add_on<T: Scalar, const N: usize>(
    out: &mut Mat12<T>,
    s: T,
    part: &SMatrix<T, N, N>,
    idx: [usize; N],
) {
    for (p, &ip) in idx.iter().enumerate() {
        for (q, &iq) in idx.iter().enumerate() {
            out[(ip, iq)] += s * part[(p, q)];
        }
    }
}

/// The Hermite cubic beam's stiffness (over `E I / l^3`) and mass (over `rho A l / 420`) on
/// (deflection, slope) at both ends, with `s` the sign of the slope.
fn bending<T: Scalar>(s: T, l: T) -> (Matrix4<T>, Matrix4<T>) {
    let c = T::cst;
    let kb = Matrix4::new(
        c(12.0),
        s * c(6.0) * l,
        c(-12.0),
        s * c(6.0) * l,
        s * c(6.0) * l,
        c(4.0) * l * l,
        -s * c(6.0) * l,
        c(2.0) * l * l,
        c(-12.0),
        -s * c(6.0) * l,
        c(12.0),
        -s * c(6.0) * l,
        s * c(6.0) * l,
        c(2.0) * l * l,
        -s * c(6.0) * l,
        c(4.0) * l * l,
    );
    let mb = Matrix4::new(
        c(156.0),
        s * c(22.0) * l,
        c(54.0),
        -s * c(13.0) * l,
        s * c(22.0) * l,
        c(4.0) * l * l,
        s * c(13.0) * l,
        c(-3.0) * l * l,
        c(54.0),
        s * c(13.0) * l,
        c(156.0),
        -s * c(22.0) * l,
        -s * c(13.0) * l,
        c(-3.0) * l * l,
        -s * c(22.0) * l,
        c(4.0) * l * l,
    );
    (kb, mb)
}

/// The mesh geometry of one gear: the line-of-action unit vector and the contact point.
pub struct MeshSide<T> {
    /// Pitch radius, and its sign: +1 for the contact point on the pole side of this gear's
    /// centre, -1 on the far side (the wheel of an external pair).
    pub radius: T,
    pub side: f64,
    /// Axial distance from the node to the mesh pole (u_o).
    pub offset: T,
}

/// The vector `delta` of (5.6)-(5.7) for one gear, in node coordinates
/// `[ux, uy, uz, rx, ry, rz]`, derived from rigid-body kinematics: the contact point's
/// displacement `u + theta x rho` projected on the line of action `e_n`, so that the normal
/// deflection is `delta_a . q_a - delta_b . q_b`.
///
/// `gamma` is the paper's configuration angle: the tangent of the pitch circles at the pole is
/// `(0, cos gamma, sin gamma)` and the radial direction from gear a's centre to the pole is
/// `(0, sin gamma, -cos gamma)`. `alpha` is the (normal) pressure angle as it acts, `beta` the
/// helix angle.
pub fn mesh_delta<T: Scalar>(alpha: T, beta: T, gamma: T, g: &MeshSide<T>) -> Vector6<T> {
    let (sg, cg) = (gamma.sin(), gamma.cos());
    let o = Vector3::new(T::zero(), cg, sg);
    let r = Vector3::new(T::zero(), sg, -cg);
    let a = Vector3::new(T::cst(-1.0), T::zero(), T::zero());
    let (ca, sa, cb, sb) = (alpha.cos(), alpha.sin(), beta.cos(), beta.sin());
    let n = scaled(ca * cb, &o) + scaled(sa, &r) + scaled(ca * sb, &a);
    let rad = g.radius * T::cst(g.side);
    let rho = Vector3::new(g.offset, rad * r[1], rad * r[2]);
    // e_n . (theta x rho) = theta . (rho x e_n)
    join(&n, &rho.cross(&n))
}

/// `w = [delta_a; -delta_b]`: the normal deflection `w . [q_a; q_b]` of a mesh.
pub fn mesh_line<T: Scalar>(da: &Vector6<T>, db: &Vector6<T>) -> SVector<T, 12> {
    join(da, &-db)
}

/// `[a; b]`
pub fn join<T: Scalar, const A: usize, const B: usize, const N: usize>(
    a: &SVector<T, A>,
    b: &SVector<T, B>,
) -> SVector<T, N> {
    const { assert!(A + B == N) };
    let mut out = SVector::<T, N>::zeros();
    out.fixed_rows_mut::<A>(0).copy_from(a);
    out.fixed_rows_mut::<B>(A).copy_from(b);
    out
}

/// `[a; b; c]` of three 6-vectors (three nodes).
pub fn join3<T: Scalar>(a: &Vector6<T>, b: &Vector6<T>, c: &Vector6<T>) -> SVector<T, 18> {
    join(a, &join::<T, 6, 6, 12>(b, c))
}

/// `k w w^T`: the stiffness of a deflection `w . q`. Entry by entry as `(k w_a) w_b`: a product
/// of matrices would round `k w_b` first, and the entries of a `w` of dual numbers cancel.
pub fn outer<T: Scalar, const N: usize>(k: T, w: &SVector<T, N>) -> SMatrix<T, N, N> {
    SMatrix::from_fn(|a, b| k * w[a] * w[b])
}

/// `s v`, the scalar on the left: `Dual2` products round by operand order, and nalgebra's
/// `v * s` puts it on the right.
fn scaled<T: Scalar>(s: T, v: &Vector3<T>) -> Vector3<T> {
    v.map(|x| s * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (5.7) term by term: the paper orders a node `[u, v, psi, w, theta, phi]`, which is
    /// `[ux, uy, rz, uz, ry, rx]` in node coordinates.
    #[test]
    fn mesh_delta_reproduces_the_papers_5_7() {
        for &(alpha, beta, gamma, ri, rj, uoi, uoj) in &[
            (0.349, 0.0, 0.0, 0.1, 0.4, 0.0, 0.0),
            (0.349, 0.21, 0.7, 0.12, 0.5, 0.03, -0.02),
            (2.79, 0.3, -1.9, 0.2, 0.35, -0.05, 0.07),
            (0.44, 0.52, 3.0, 0.07, 0.9, 0.11, 0.0),
        ] {
            let (sa, ca, sb, cb, sg, cg) = (
                f64::sin(alpha),
                f64::cos(alpha),
                f64::sin(beta),
                f64::cos(beta),
                f64::sin(gamma),
                f64::cos(gamma),
            );
            let paper = |r: f64, uo: f64| {
                [
                    -ca * sb,
                    sa * sg + ca * cb * cg,
                    r * ca * sb * sg + uo * (sa * sg + ca * cb * cg),
                    -sa * cg + ca * cb * sg,
                    r * ca * sb * cg + uo * (sa * cg - ca * cb * sg),
                    r * ca * cb,
                ]
            };
            let to_paper = |d: Vector6<f64>| [d[0], d[1], d[5], d[2], d[4], d[3]];
            let di = mesh_delta(
                alpha,
                beta,
                gamma,
                &MeshSide {
                    radius: ri,
                    side: 1.0,
                    offset: uoi,
                },
            );
            let dj = mesh_delta(
                alpha,
                beta,
                gamma,
                &MeshSide {
                    radius: rj,
                    side: -1.0,
                    offset: uoj,
                },
            );
            let (pi, pj) = (paper(ri, uoi), paper(-rj, uoj));
            for t in 0..6 {
                assert!((to_paper(di)[t] - pi[t]).abs() < 1e-14, "delta_i term {t}");
                assert!((to_paper(dj)[t] - pj[t]).abs() < 1e-14, "delta_j term {t}");
            }
        }
    }

    /// The energy of a turned spring with offsets, `q^T K q`, against the deflection taken
    /// straight from rigid-body kinematics and turned into principal axes, `sum k_i p_i^2`.
    #[test]
    fn spring_energy_is_that_of_the_principal_deflections() {
        let k = Vector6::new(3.0e8, 1.2e8, 0.7e8, 4.0e5, 2.5e5, 9.0e4);
        let (ra, rb) = (
            Vector3::new(0.05, -0.12, 0.3),
            Vector3::new(-0.2, 0.07, 0.11),
        );
        let mut compared = 0;
        for (a, b, c) in [(0.0, 0.0, 0.0), (0.3, -1.1, 2.0), (2.9, 0.4, -0.6)] {
            let r = rotation(a, b, c);
            let kk = spring(k, ra, rb, Some(r));
            for seed in 0..4 {
                let q = SVector::<f64, 12>::from_fn(|i, _| ((i * 7 + seed * 5) % 11) as f64 - 5.0);
                let part = |at: usize| q.fixed_rows::<3>(at).into_owned();
                let d = part(0) + part(3).cross(&ra) - part(6) - part(9).cross(&rb);
                let p = join::<f64, 3, 3, 6>(&r.tr_mul(&d), &r.tr_mul(&(part(3) - part(9))));
                let want: f64 = (0..6).map(|i| k[i] * p[i] * p[i]).sum();
                let got = (q.transpose() * kk * q)[0];
                assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
                compared += 1;
            }
        }
        assert_eq!(compared, 12);
    }

    /// d K / d (orientation angle) of a turned spring with offsets, dual numbers against
    /// central differences, entry by entry.
    #[test]
    fn turned_spring_derivative_matches_central_differences() {
        use crate::ad::Dual;
        let k = [3.0e8, 1.2e8, 0.7e8, 4.0e5, 2.5e5, 9.0e4];
        let (ra, rb) = ([0.05, -0.12, 0.3], [-0.2, 0.07, 0.11]);
        let at = |angle: Dual| {
            let c = |v: f64| Dual::new(v, 0.0);
            spring(
                Vector6::from_fn(|i, _| c(k[i])),
                Vector3::from_fn(|i, _| c(ra[i])),
                Vector3::from_fn(|i, _| c(rb[i])),
                Some(rotation(c(0.3), angle, c(2.0))),
            )
        };
        let (b, h) = (-1.1, 1e-6);
        let exact = at(Dual::new(b, 1.0));
        let (up, down) = (at(Dual::new(b + h, 0.0)), at(Dual::new(b - h, 0.0)));
        let scale = up.iter().fold(0.0f64, |m, v| m.max(v.re.abs()));
        let mut compared = 0;
        for ((e, u), d) in exact.iter().zip(up.iter()).zip(down.iter()) {
            let fd = (u.re - d.re) / (2.0 * h);
            assert!((e.eps - fd).abs() <= 1e-7 * scale, "{} vs {fd}", e.eps);
            compared += usize::from(fd.abs() > 1e-6 * scale);
        }
        assert!(compared > 50, "only {compared} entries depend on the angle");
    }

    #[test]
    fn beam_is_symmetric_and_has_rigid_body_modes() {
        let (k, m) = beam(
            BeamTheory::EulerBernoulli,
            (210e9, 81e9, 7850.0),
            0.1,
            0.02,
            0.5,
        );
        for i in 0..12 {
            for j in 0..12 {
                assert!((k[(i, j)] - k[(j, i)]).abs() <= 1e-6 * k[(i, i)].abs().max(1.0));
                assert!((m[(i, j)] - m[(j, i)]).abs() <= 1e-12);
            }
        }
        // A rigid translation in y and a rigid rotation about z strain nothing.
        let l = 0.5;
        let mut trans = SVector::<f64, 12>::zeros();
        trans[1] = 1.0;
        trans[7] = 1.0;
        let mut rot = SVector::<f64, 12>::zeros();
        rot[5] = 1.0;
        rot[7] = l;
        rot[11] = 1.0;
        for q in [trans, rot] {
            let f = k * q;
            assert!(f.iter().all(|x| x.abs() < 1e-3), "{f:?}");
        }
        // Total mass on a rigid translation: rho A l.
        let (a, _, _) = section(0.1, 0.02);
        let mt = (trans.transpose() * m * trans)[0];
        assert!((mt - 7850.0 * a * l).abs() < 1e-9 * mt);
    }

    /// With shear made negligible (`G` 1e18 times steel's, `phi` below 1e-15) the
    /// Timoshenko element's stiffness and translational mass are the Hermite element's to
    /// rounding, and what is left of the mass is the rotary inertia alone.
    #[test]
    fn timoshenko_without_shear_is_the_hermite_element() {
        let mut compared = 0;
        for (outer, inner, l) in [(0.1, 0.0, 0.5), (0.3, 0.2, 0.05), (0.06, 0.01, 1.5)] {
            let (a, i, _) = section(outer, inner);
            let shear_free = timoshenko::Section {
                e: 210e9,
                g: 81e27,
                rho: 7850.0,
                area: a,
                i,
                kappa: timoshenko::shear_coefficient(0.3, inner / outer),
            };
            for s in [1.0, -1.0] {
                let t = timoshenko::bending(&shear_free, l, s);
                let (kb, mb) = bending(s, l);
                let (kb, mb) = (kb * (210e9 * i / l.powi(3)), mb * (7850.0 * a * l / 420.0));
                let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-11 * scale;
                let (ks, ms) = (kb.abs().max(), mb.abs().max());
                for (p, q) in (0..4).flat_map(|p| (0..4).map(move |q| (p, q))) {
                    assert!(close(t.stiffness[(p, q)], kb[(p, q)], ks), "K[{p},{q}]");
                    assert!(close(t.translational[(p, q)], mb[(p, q)], ms), "M[{p},{q}]");
                    compared += 2;
                }
                // The rotary part is rho I / (30 l) [[36, 3l, ..]]: no shear left in it.
                let r = 7850.0 * i / (30.0 * l);
                assert!((t.rotary[(0, 0)] - 36.0 * r).abs() <= 1e-11 * 36.0 * r);
                assert!((t.rotary[(0, 1)] - s * 3.0 * l * r).abs() <= 1e-11 * 36.0 * r);
            }
        }
        assert_eq!(compared, 3 * 2 * 32);
    }

    /// The axial and torsion entries, and every entry that couples them to bending, are the
    /// same bits in both theories: the torsional DOF set cannot tell them apart.
    #[test]
    fn axial_and_torsion_entries_do_not_depend_on_the_theory() {
        let mut compared = 0;
        for (outer, inner, l) in [(0.1, 0.0, 0.5), (0.42, 0.2, 0.3), (0.06, 0.01, 1.5)] {
            let material = (210e9, 81e9, 7850.0);
            let (ke, me) = beam(BeamTheory::EulerBernoulli, material, outer, inner, l);
            let (kt, mt) = beam(BeamTheory::Timoshenko, material, outer, inner, l);
            for p in [0, 3, 6, 9] {
                for q in 0..12 {
                    for (x, y) in [(ke[(p, q)], kt[(p, q)]), (me[(p, q)], mt[(p, q)])] {
                        assert_eq!(x.to_bits(), y.to_bits(), "[{p},{q}]");
                        compared += 1;
                    }
                }
            }
            assert_ne!(ke, kt, "the bending differs");
        }
        assert_eq!(compared, 3 * 4 * 12 * 2);
    }
}
