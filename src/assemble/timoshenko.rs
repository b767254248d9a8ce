//! The bending part of a Timoshenko beam element: shear deformation through Cowper's shear
//! coefficient and the rotary inertia of the cross-section, with the consistent stiffness and
//! mass of the interdependent (static Timoshenko) interpolation, as in Friswell, Penny, Garvey
//! and Lees, *Dynamics of Rotating Machines* (2010), ch. 5, and Nelson, "A finite rotating shaft
//! element using Timoshenko beam theory" (J. Mech. Des. 102, 1980). With `phi = 0` and no rotary
//! inertia it is the Hermite cubic element of Euler-Bernoulli theory.

use crate::ad::Scalar;
use nalgebra::Matrix4;

/// Cowper's shear coefficient of a circular tube ("The shear coefficient in Timoshenko's beam
/// theory", J. Appl. Mech. 33, 1966, table 1), with `m` the ratio of the inner to the outer
/// diameter (0 for a solid section) and `nu` Poisson's ratio:
/// `6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2)`.
pub fn shear_coefficient<T: Scalar>(nu: T, m: T) -> T {
    let c = T::cst;
    let m2 = m * m;
    let p = (T::one() + m2) * (T::one() + m2);
    c(6.0) * (T::one() + nu) * p / ((c(7.0) + c(6.0) * nu) * p + (c(20.0) + c(12.0) * nu) * m2)
}

/// The section and material of one element, as its bending sees them.
pub struct Section<T> {
    pub e: T,
    pub g: T,
    pub rho: T,
    pub area: T,
    /// Second moment of area about a diameter.
    pub i: T,
    /// Cowper's shear coefficient.
    pub kappa: T,
}

/// Area and second moment of area about a diameter of a circular tube.
pub fn circle<T: Scalar>(outer: T, inner: T) -> (T, T) {
    let pi = T::cst(std::f64::consts::PI);
    (
        pi / T::cst(4.0) * (outer.powi(2) - inner.powi(2)),
        pi / T::cst(64.0) * (outer.powi(4) - inner.powi(4)),
    )
}

impl<T: Scalar> Section<T> {
    /// A circular tube (solid with `inner = 0`) of a material with Young's modulus `e`, shear
    /// modulus `g` and density `rho`, with Cowper's coefficient for its own `nu`.
    pub fn circular(e: T, g: T, rho: T, outer: T, inner: T) -> Section<T> {
        let (area, i) = circle(outer, inner);
        Section {
            e,
            g,
            rho,
            area,
            i,
            kappa: shear_coefficient(e / (T::cst(2.0) * g) - T::one(), inner / outer),
        }
    }
}

/// `phi = 12 E I / (kappa G A l^2)`: the ratio of the element's shear to its bending
/// flexibility, which goes to zero as the element gets slender.
pub fn shear_ratio<T: Scalar>(s: &Section<T>, l: T) -> T {
    T::cst(12.0) * s.e * s.i / (s.kappa * s.g * s.area * l * l)
}

/// An element's bending matrices on (deflection, slope) at both ends, each already scaled.
pub struct Bending<T: Scalar> {
    pub stiffness: Matrix4<T>,
    /// The mass of the section's translation, and of its rotation (rotary inertia).
    pub translational: Matrix4<T>,
    pub rotary: Matrix4<T>,
}

/// The bending of an element of length `l`, with `sign` the sign of the slope (+1 for `rz` in
/// x-y, -1 for `ry` in x-z).
pub fn bending<T: Scalar>(s: &Section<T>, l: T, sign: T) -> Bending<T> {
    let c = T::cst;
    let phi = shear_ratio(s, l);
    let p2 = phi * phi;
    let one_phi = T::one() + phi;
    let ll = l * l;
    let k = pattern(
        sign,
        [
            c(12.0),
            c(6.0) * l,
            c(-12.0),
            c(-6.0) * l,
            (c(4.0) + phi) * ll,
            -(c(2.0) - phi) * ll,
        ],
    ) * (s.e * s.i / (one_phi * l * l * l));
    let translational = pattern(
        sign,
        [
            c(312.0) + c(588.0) * phi + c(280.0) * p2,
            (c(44.0) + c(77.0) * phi + c(35.0) * p2) * l,
            c(108.0) + c(252.0) * phi + c(140.0) * p2,
            (c(26.0) + c(63.0) * phi + c(35.0) * p2) * l,
            (c(8.0) + c(14.0) * phi + c(7.0) * p2) * ll,
            (c(6.0) + c(14.0) * phi + c(7.0) * p2) * ll,
        ],
    ) * (s.rho * s.area * l / (c(840.0) * one_phi * one_phi));
    let m7 = c(3.0) - c(15.0) * phi;
    let rotary = pattern(
        sign,
        [
            c(36.0),
            m7 * l,
            c(-36.0),
            -m7 * l,
            (c(4.0) + c(5.0) * phi + c(10.0) * p2) * ll,
            (c(1.0) + c(5.0) * phi - c(5.0) * p2) * ll,
        ],
    ) * (s.rho * s.i / (c(30.0) * l * one_phi * one_phi));
    Bending {
        stiffness: k,
        translational,
        rotary,
    }
}

/// The symmetric pattern every two-node beam matrix on `(w1, t1, w2, t2)` shares, from its six
/// distinct entries `[a, b, c, d, e, f]`:
/// `[[a, b, c, -d], [b, e, d, -f], [c, d, a, -b], [-d, -f, -b, e]]`, the entries that couple a
/// deflection with a slope (`b`, `d`) taken with the slope's sign.
fn pattern<T: Scalar>(sign: T, [a, b, c, d, e, f]: [T; 6]) -> Matrix4<T> {
    let (b, d) = (sign * b, sign * d);
    Matrix4::new(a, b, c, -d, b, e, d, -f, c, d, a, -b, -d, -f, -b, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel(outer: f64, inner: f64) -> Section<f64> {
        let pi = std::f64::consts::PI;
        let (e, g) = (210e9, 81e9);
        Section {
            e,
            g,
            rho: 7850.0,
            area: pi / 4.0 * (outer * outer - inner * inner),
            i: pi / 64.0 * (outer.powi(4) - inner.powi(4)),
            kappa: shear_coefficient(e / (2.0 * g) - 1.0, inner / outer),
        }
    }

    /// Cowper's table 1: a solid circle `6 (1 + nu) / (7 + 6 nu)`, a thin-walled tube
    /// `2 (1 + nu) / (4 + 3 nu)`.
    #[test]
    fn shear_coefficient_has_cowpers_limits() {
        for nu in [0.0, 0.25, 0.3, 0.5] {
            let solid = shear_coefficient(nu, 0.0);
            assert!((solid - 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)).abs() < 1e-15);
            let thin = shear_coefficient(nu, 1.0);
            assert!((thin - 2.0 * (1.0 + nu) / (4.0 + 3.0 * nu)).abs() < 1e-15);
        }
    }

    /// A rigid translation and a rigid rotation strain nothing, whatever the shear; the
    /// stiffness is symmetric and the rigid translation carries the element's mass `rho A l`.
    #[test]
    fn squat_element_moves_rigidly_without_strain() {
        let s = steel(0.4, 0.1);
        let l = 0.3;
        let mut checked = 0;
        for sign in [1.0, -1.0] {
            let b = bending(&s, l, sign);
            let (k, m) = (b.stiffness, b.translational + b.rotary);
            assert!(shear_ratio(&s, l) > 1.0, "a squat element");
            assert_eq!(k, k.transpose());
            assert_eq!(m, m.transpose());
            let translate = nalgebra::Vector4::new(1.0, 0.0, 1.0, 0.0);
            // A slope theta turns the far end by sign * theta * l.
            let rotate = nalgebra::Vector4::new(0.0, 1.0, sign * l, 1.0);
            for q in [translate, rotate] {
                let f = k * q;
                let scale = k.abs().max();
                assert!(f.iter().all(|x| x.abs() < 1e-12 * scale), "{f:?}");
                checked += 1;
            }
            let mass = (translate.transpose() * m * translate)[0];
            assert!((mass - s.rho * s.area * l).abs() < 1e-12 * mass);
        }
        assert_eq!(checked, 4);
    }
}
