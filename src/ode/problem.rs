//! What a problem brings to the integrator, one capability per trait. A problem
//! `B(y, b) y' = f(t, y, b)` in states `y` and parameters `b` implements all five; every one
//! but [`Rhs`] and [`NewtonSystem`] has defaults that fit the simple case (identity mass, no
//! parameters, a weighted RMS norm), so a test problem states only what it has.
//!
//! The integrator's own quantities in the arguments: `c = h / alpha` of the step, and `z` the
//! step's scaled derivative `c y'` (the history part of it plus the Newton correction).

use super::rms;

/// The Newton matrix failed to factor: linalg's one failure of a factorization, so that a
/// problem passes its solver's error straight on.
pub use crate::linalg::Singular;

/// The right-hand side `f(t, y)`.
pub trait Rhs {
    /// The number of states.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]);
}

/// The mass `B(y)`; the default is the identity, an explicit ODE `y' = f`.
pub trait Mass {
    /// `out = B(y) z`.
    fn mass(&self, y: &[f64], z: &[f64], out: &mut [f64]) {
        let _ = y;
        out.copy_from_slice(z);
    }
}

/// The Newton matrix `N = B(y) + (dB/dy .) z - c df/dy`, in two forms: factored, which the
/// problem may approximate or reduce as it likes (the iteration only needs it to converge),
/// and exact, for the products that enter the sensitivities' equations.
pub trait NewtonSystem {
    /// Forms and factors `N` at `(t, y, z, c)`.
    fn factor(&mut self, t: f64, y: &[f64], z: &[f64], c: f64) -> Result<(), Singular>;
    /// Solves `N x = r` in place with the last factorization; `r` may hold several
    /// right-hand sides one after the other.
    fn solve(&mut self, r: &mut [f64]);
    /// Makes [`NewtonSystem::exact_mul`] use the Newton matrix at `(t, y, z, c)`.
    fn linearize(&mut self, t: f64, y: &[f64], z: &[f64], c: f64);
    /// `out = N x` with the matrix of the last [`NewtonSystem::linearize`].
    fn exact_mul(&self, x: &[f64], out: &mut [f64]);
}

/// The parameters `b_k` whose forward sensitivities `s_k = dy/db_k` are integrated. The
/// defaults: none, and when there are some, parameters that enter only the initial state
/// (`f` and `B` do not depend on them).
pub trait Parameters {
    /// The number of sensitivity parameters.
    fn params(&self) -> usize {
        0
    }
    /// `out = c df/db_k - (dB/db_k) z`: the parameter's own forcing of its sensitivity's
    /// Newton system. A mass that depends on `b_k` enters here.
    fn sens_rhs(&mut self, k: usize, t: f64, y: &[f64], z: &[f64], c: f64, out: &mut [f64]) {
        let _ = (k, t, y, z, c);
        out.fill(0.0);
    }
    /// The typical magnitude of parameter `k`: sensitivities are error-tested as `b_k s_k`,
    /// the change of the state for a relative change of the parameter.
    fn param_scale(&self, k: usize) -> f64 {
        let _ = k;
        1.0
    }
}

/// The tolerances the error test stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

/// The error test's norm, in which 1 is the tolerance. The defaults are the weighted RMS of
/// [`rms`], with weights `1 / (rtol |y_i| + atol)` (for a sensitivity, of `b s` instead of `y`).
pub trait ErrorNorm {
    /// The tolerances: the default weights are formed from them, and the Newton iteration
    /// converges to a fraction of `rtol` whatever the weights.
    fn tolerances(&self) -> Tolerances;
    /// The weight (inverse tolerance) of each error component for a state near `y`.
    fn weights(&self, y: &[f64], w: &mut Vec<f64>) {
        rms::weights(self.tolerances(), y, w);
    }
    /// The states whose derivative is another state (coordinates, `q' = v`): a steady
    /// rotation moves them at constant speed, which every order integrates exactly, so
    /// their slope does not bound the first step.
    fn kinematic(&self) -> std::ops::Range<usize> {
        0..0
    }
    /// The RMS of `scale e` with the weights `w`.
    fn norm(&self, w: &[f64], e: &[f64], scale: f64) -> f64 {
        rms::norm(w, e, scale)
    }
    /// The norms of `e`, `lo + e` and `e - hi` with the scales, each as
    /// [`ErrorNorm::norm`] gives it: a step's error and the neighbouring orders' estimates
    /// after it, in one pass.
    fn norms3(&self, w: &[f64], e: (&[f64], &[f64], &[f64]), scale: [f64; 3]) -> [f64; 3] {
        rms::norms3(w, e, scale)
    }
    /// [`ErrorNorm::norm`] for a sensitivity near `s` of a parameter of typical magnitude
    /// `b`, with the weights of the sensitivity `b s` formed on the fly.
    fn sens_norm(&self, s: (&[f64], f64), e: &[f64], scale: f64) -> f64 {
        rms::sens_norms3(self.tolerances(), s, (e, e, e), [scale, 0.0, 0.0])[0]
    }
    /// [`ErrorNorm::norms3`] for a sensitivity, as [`ErrorNorm::sens_norm`].
    fn sens_norms3(
        &self,
        s: (&[f64], f64),
        e: (&[f64], &[f64], &[f64]),
        scale: [f64; 3],
    ) -> [f64; 3] {
        rms::sens_norms3(self.tolerances(), s, e, scale)
    }
}

/// Everything the integrator asks of a problem.
pub trait Problem: Rhs + Mass + NewtonSystem + Parameters + ErrorNorm {}

impl<T: Rhs + Mass + NewtonSystem + Parameters + ErrorNorm> Problem for T {}
