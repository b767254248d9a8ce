//! Variable-order (1 to 5), quasi-constant step size backward differentiation (the NDF
//! variant of Shampine and Reichelt, as in MATLAB's ode15s and scipy's BDF), for linearly
//! implicit systems `B(y) y' = f(t, y)`, with forward sensitivities by the staggered direct
//! method: after the state's Newton iteration converges, each sensitivity is solved on the
//! state's Newton matrix, and its local error enters the step-size test.
//!
//! The history is kept as backward differences `D` of the stacked vector `[y; s_1; ..; s_P]`,
//! so a change of step size or order, the predictor and the dense output treat the states and
//! their sensitivities alike. The Newton matrix `B + (dB/dy) z - c J` is refactored when the
//! step size changed or the iteration failed to converge; the sensitivities then still solve
//! exactly, iterating with the exact Jacobian's product (see [`Bdf::sensitivities`]).

use super::linear::{Newton, Singular};
use crate::assemble::pattern::Pattern;

pub const MAX_ORDER: usize = 5;
const NEWTON_MAXITER: usize = 4;
const SENS_MAXITER: usize = 8;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// A linearly implicit system with parameters: `B(y) y' = f(t, y)`.
pub trait Ode {
    /// The number of states.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The number of sensitivity parameters.
    fn params(&self) -> usize;
    /// The Newton matrix's pattern (fixed for the whole run).
    fn pattern(&self) -> Pattern;
    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]);
    /// `out = B(y) z`.
    fn mass(&self, y: &[f64], z: &[f64], out: &mut [f64]);
    /// The values of `B(y) + (dB/dy . ) z - c df/dy` on the pattern.
    fn newton(&mut self, t: f64, y: &[f64], z: &[f64], c: f64, values: &mut [f64]);
    /// `out = c df/db_k - (dB/db_k) z`.
    fn sens_rhs(&mut self, k: usize, t: f64, y: &[f64], z: &[f64], c: f64, out: &mut [f64]);
    /// The typical magnitude of parameter k: sensitivities are error-tested as `b_k s_k`.
    fn param_scale(&self, k: usize) -> f64;
    /// The weighted RMS norm of the error `e` of a state near `y` (1 is the tolerance).
    fn norm(&self, y: &[f64], e: &[f64]) -> f64;
}

/// How the first step size is chosen.
#[derive(Clone, Copy, Debug)]
pub enum FirstStep {
    Given(f64),
    /// From the initial slope, for a run of length `span`.
    Auto {
        span: f64,
    },
}

/// Why the integration stopped short.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The step size fell below round-off of the time.
    StepTooSmall { t: f64, h: f64 },
    /// The Newton matrix is singular in unknown `index`.
    Singular { t: f64, index: usize },
    /// The right-hand side is not finite.
    NotFinite { t: f64 },
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_failures: usize,
    pub rhs_evaluations: usize,
    pub jacobians: usize,
    pub factorizations: usize,
    pub solves: usize,
}

pub struct Bdf {
    n: usize,
    p: usize,
    /// Backward differences of the stacked vector, rows 0 ..= MAX_ORDER + 2.
    d: Vec<Vec<f64>>,
    order: usize,
    h: f64,
    pub t: f64,
    n_equal_steps: usize,
    newton: Newton,
    /// The Newton matrix factored, valid for `lu_c` (None: refactor before use).
    lu_c: Option<f64>,
    values: Vec<f64>,
    exact: Vec<f64>,
    gamma: [f64; MAX_ORDER + 2],
    alpha: [f64; MAX_ORDER + 2],
    error_const: [f64; MAX_ORDER + 2],
    newton_tol: f64,
    /// The last convergence rate of the state's Newton iteration.
    rate: f64,
    /// The order and step-size factor chosen after the last step, applied before the next
    /// (so the last step's interpolant stays valid in between).
    pending: Option<(usize, f64)>,
    pub stats: Stats,
    // Work vectors.
    pred: Vec<f64>,
    psi: Vec<f64>,
    dvec: Vec<f64>,
    y: Vec<f64>,
    f: Vec<f64>,
    r: Vec<f64>,
    w: Vec<f64>,
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

/// The matrix that changes differences for a step size ratio `factor` (scipy's `compute_R`).
fn compute_r(order: usize, factor: f64) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; order + 1]; order + 1];
    for (i, row) in m.iter_mut().enumerate().skip(1) {
        for (j, v) in row.iter_mut().enumerate().skip(1) {
            *v = (i as f64 - 1.0 - factor * j as f64) / i as f64;
        }
    }
    m[0].iter_mut().for_each(|v| *v = 1.0);
    for i in 1..=order {
        let (above, rest) = m.split_at_mut(i);
        for (v, a) in rest[0].iter_mut().zip(&above[i - 1]) {
            *v *= a;
        }
    }
    m
}

impl Bdf {
    /// Starts at `t0` from the stacked `y0 = [y; s_1; ..]`.
    pub fn new<O: Ode>(
        ode: &mut O,
        t0: f64,
        y0: &[f64],
        first: FirstStep,
        rtol: f64,
    ) -> Result<Bdf, Failure> {
        let n = ode.len();
        let p = ode.params();
        let len = n * (1 + p);
        let mut gamma = [0.0; MAX_ORDER + 2];
        let mut alpha = [0.0; MAX_ORDER + 2];
        let mut error_const = [0.0; MAX_ORDER + 2];
        for k in 1..=MAX_ORDER {
            gamma[k] = gamma[k - 1] + 1.0 / k as f64;
        }
        for k in 0..=MAX_ORDER {
            alpha[k] = (1.0 - KAPPA[k]) * gamma[k];
            error_const[k] = KAPPA[k] * gamma[k] + 1.0 / (k + 1) as f64;
        }
        error_const[MAX_ORDER + 1] = 1.0 / (MAX_ORDER + 2) as f64;
        let pattern = ode.pattern();
        let nnz = pattern.nnz();
        let mut b = Bdf {
            n,
            p,
            d: vec![vec![0.0; len]; MAX_ORDER + 3],
            order: 1,
            h: 0.0,
            t: t0,
            n_equal_steps: 0,
            newton: Newton::new(pattern),
            lu_c: None,
            values: vec![0.0; nnz],
            exact: vec![0.0; nnz],
            gamma,
            alpha,
            error_const,
            newton_tol: (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt())),
            rate: 1.0,
            pending: None,
            stats: Stats::default(),
            pred: vec![0.0; len],
            psi: vec![0.0; len],
            dvec: vec![0.0; len],
            y: vec![0.0; n],
            f: vec![0.0; n],
            r: vec![0.0; n],
            w: vec![0.0; n],
        };
        b.d[0].copy_from_slice(y0);
        let slope = b.derivative(ode, t0, y0)?;
        let h0 = match first {
            FirstStep::Given(h) => h,
            FirstStep::Auto { span } => {
                // The slope's size against the tolerance: a first order step of error 0.01.
                let d1 = ode.norm(&y0[..n], &slope[..n]);
                let h = if d1 < 1e-10 { 1e-6 * span } else { 0.01 / d1 };
                h.clamp(1e-12 * span, 1e-3 * span)
            }
        };
        b.h = h0;
        for (d, s) in b.d[1].iter_mut().zip(&slope) {
            *d = h0 * s;
        }
        Ok(b)
    }

    /// The stacked derivative `[y'; s_1'; ..]` at `t` from `B y' = f` and the sensitivity
    /// equations, solved with B.
    pub fn derivative<O: Ode>(
        &mut self,
        ode: &mut O,
        t: f64,
        y0: &[f64],
    ) -> Result<Vec<f64>, Failure> {
        let n = self.n;
        let mut out = vec![0.0; y0.len()];
        let zero = vec![0.0; n];
        ode.newton(t, &y0[..n], &zero, 0.0, &mut self.values);
        self.factor(t)?;
        self.lu_c = None;
        let y = &y0[..n];
        ode.rhs(t, y, &mut out[..n]);
        self.stats.rhs_evaluations += 1;
        if out[..n].iter().any(|v| !v.is_finite()) {
            return Err(Failure::NotFinite { t });
        }
        self.newton.solve(&mut out[..n]);
        let yp = out[..n].to_vec();
        // B s' = J s + f_k - B_k y' - (dB/dy s) y' = f_k - B_k y' + (B - N(1, y')) s
        ode.newton(t, y, &yp, 1.0, &mut self.exact);
        for k in 0..self.p {
            let s = &y0[n * (1 + k)..n * (2 + k)];
            let mut r = vec![0.0; n];
            ode.sens_rhs(k, t, y, &yp, 1.0, &mut r);
            let mut bs = vec![0.0; n];
            ode.mass(y, s, &mut bs);
            axpy(1.0, &bs, &mut r);
            let mut ns = vec![0.0; n];
            self.newton.pattern().mul_add(&self.exact, s, &mut ns);
            axpy(-1.0, &ns, &mut r);
            self.newton.solve(&mut r);
            out[n * (1 + k)..n * (2 + k)].copy_from_slice(&r);
        }
        Ok(out)
    }

    fn factor(&mut self, t: f64) -> Result<(), Failure> {
        self.stats.factorizations += 1;
        self.newton
            .factor(&self.values)
            .map_err(|Singular { index }| Failure::Singular { t, index })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    pub fn step_size(&self) -> f64 {
        self.h
    }

    fn change_d(&mut self, factor: f64) {
        let order = self.order;
        let r = compute_r(order, factor);
        let u = compute_r(order, 1.0);
        // RU = R U; D[:order+1] = RU^T D[:order+1]
        let mut ru = vec![vec![0.0; order + 1]; order + 1];
        for i in 0..=order {
            for j in 0..=order {
                ru[i][j] = (0..=order).map(|k| r[i][k] * u[k][j]).sum();
            }
        }
        let len = self.d[0].len();
        let old: Vec<Vec<f64>> = self.d[..=order].to_vec();
        for (j, row) in self.d[..=order].iter_mut().enumerate() {
            row.iter_mut().for_each(|v| *v = 0.0);
            for (k, o) in old.iter().enumerate() {
                let c = ru[k][j];
                if c != 0.0 {
                    for i in 0..len {
                        row[i] += c * o[i];
                    }
                }
            }
        }
        self.h *= factor;
        self.n_equal_steps = 0;
    }

    /// The stacked solution at `t` in the last step, by the BDF interpolant.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.d[0]);
        let mut p = 1.0;
        for j in 0..self.order {
            let shift = self.t - self.h * j as f64;
            p *= (t - shift) / (self.h * (j + 1) as f64);
            axpy(p, &self.d[j + 1], out);
        }
    }

    /// The stacked solution at the current time.
    pub fn current(&self) -> &[f64] {
        &self.d[0]
    }

    /// One accepted step, not beyond `t_stop`.
    pub fn step<O: Ode>(&mut self, ode: &mut O, t_stop: f64) -> Result<(), Failure> {
        if let Some((order, factor)) = self.pending.take() {
            self.order = order;
            self.change_d(factor);
            self.lu_c = None;
        }
        let n = self.n;
        let t = self.t;
        let min_step = 10.0 * (t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
        loop {
            if self.h < min_step {
                return Err(Failure::StepTooSmall { t, h: self.h });
            }
            let mut t_new = t + self.h;
            if t_new >= t_stop || t_stop - t_new < min_step {
                t_new = t_stop;
                let factor = (t_new - t) / self.h;
                if factor != 1.0 {
                    self.change_d(factor);
                    self.lu_c = None;
                }
            }
            let h = t_new - t;
            let order = self.order;
            // Predictor and the history part of the derivative.
            self.pred.copy_from_slice(&self.d[0]);
            for row in &self.d[1..=order] {
                axpy(1.0, row, &mut self.pred);
            }
            self.psi.iter_mut().for_each(|v| *v = 0.0);
            for (j, row) in self.d.iter().enumerate().take(order + 1).skip(1) {
                axpy(self.gamma[j] / self.alpha[order], row, &mut self.psi);
            }
            let c = h / self.alpha[order];
            let mut converged = false;
            let mut iterations;
            let mut fresh = false;
            loop {
                if self.lu_c != Some(c) {
                    ode.newton(t_new, &self.pred[..n], &self.psi[..n], c, &mut self.values);
                    self.stats.jacobians += 1;
                    self.factor(t_new)?;
                    self.lu_c = Some(c);
                    fresh = true;
                }
                let (ok, k) = self.solve_state(ode, t_new, c)?;
                iterations = k;
                if ok {
                    converged = true;
                    break;
                }
                if fresh {
                    break;
                }
                self.lu_c = None;
            }
            if !converged {
                self.stats.newton_failures += 1;
                self.change_d(0.5);
                self.lu_c = None;
                continue;
            }
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
            // The state's error, then the sensitivities' (solved on the same matrix).
            let ec = self.error_const[order];
            let e: Vec<f64> = self.dvec[..n].iter().map(|v| ec * v).collect();
            let mut error_norm = ode.norm(&self.y, &e);
            if self.p > 0 {
                let z: Vec<f64> = (0..n).map(|i| self.psi[i] + self.dvec[i]).collect();
                ode.newton(t_new, &self.y, &z, c, &mut self.exact);
                self.stats.jacobians += 1;
                if !self.sensitivities(ode, t_new, c, &z)? {
                    // The old matrix is too far from the exact one: refactor and redo.
                    self.values.copy_from_slice(&self.exact);
                    self.factor(t_new)?;
                    self.lu_c = Some(c);
                    if !self.sensitivities(ode, t_new, c, &z)? {
                        self.stats.newton_failures += 1;
                        self.change_d(0.5);
                        self.lu_c = None;
                        continue;
                    }
                }
                for k in 0..self.p {
                    let b = ode.param_scale(k);
                    let r = n * (1 + k)..n * (2 + k);
                    let s: Vec<f64> = r
                        .clone()
                        .map(|i| b * (self.pred[i] + self.dvec[i]))
                        .collect();
                    let e: Vec<f64> = r.map(|i| b * ec * self.dvec[i]).collect();
                    error_norm = error_norm.max(ode.norm(&s, &e));
                }
            }
            if error_norm > 1.0 {
                self.stats.rejected_steps += 1;
                let factor = MIN_FACTOR.max(safety * error_norm.powf(-1.0 / (order as f64 + 1.0)));
                self.change_d(factor);
                continue;
            }
            // Accepted: update the differences.
            self.stats.steps += 1;
            self.n_equal_steps += 1;
            self.t = t_new;
            let len = self.d[0].len();
            for i in 0..len {
                self.d[order + 2][i] = self.dvec[i] - self.d[order + 1][i];
                self.d[order + 1][i] = self.dvec[i];
            }
            for j in (0..=order).rev() {
                let (lo, hi) = self.d.split_at_mut(j + 1);
                axpy(1.0, &hi[0], &mut lo[j]);
            }
            self.choose_next(ode, safety, error_norm);
            return Ok(());
        }
    }

    /// The state's Newton iteration (scipy's `solve_bdf_system` with a mass matrix): fills
    /// `y` and the state part of `dvec`; returns whether it converged, and the iterations.
    fn solve_state<O: Ode>(
        &mut self,
        ode: &mut O,
        t: f64,
        c: f64,
    ) -> Result<(bool, usize), Failure> {
        let n = self.n;
        self.y.copy_from_slice(&self.pred[..n]);
        self.dvec.iter_mut().for_each(|v| *v = 0.0);
        let mut old: Option<f64> = None;
        for k in 0..NEWTON_MAXITER {
            ode.rhs(t, &self.y, &mut self.f);
            self.stats.rhs_evaluations += 1;
            if self.f.iter().any(|v| !v.is_finite()) {
                return Ok((false, k + 1));
            }
            for i in 0..n {
                self.w[i] = self.psi[i] + self.dvec[i];
            }
            ode.mass(&self.y, &self.w, &mut self.r);
            for i in 0..n {
                self.r[i] = c * self.f[i] - self.r[i];
            }
            self.newton.solve(&mut self.r);
            self.stats.solves += 1;
            let dy_norm = ode.norm(&self.pred[..n], &self.r);
            let rate = old.map(|o| dy_norm / o);
            if let Some(rate) = rate {
                let left = (NEWTON_MAXITER - k) as i32;
                if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * dy_norm > self.newton_tol {
                    return Ok((false, k + 1));
                }
            }
            axpy(1.0, &self.r, &mut self.y);
            axpy(1.0, &self.r, &mut self.dvec[..n]);
            if dy_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < self.newton_tol) {
                self.rate = rate.unwrap_or(0.0);
                return Ok((true, k + 1));
            }
            old = Some(dy_norm);
        }
        Ok((false, NEWTON_MAXITER))
    }

    /// Solves each sensitivity on the factored Newton matrix, iterating with the exact
    /// matrix `exact` at the new state (one iteration when the factored one is close):
    /// fills the sensitivity parts of `dvec`. `false` if an iteration does not converge.
    fn sensitivities<O: Ode>(
        &mut self,
        ode: &mut O,
        t: f64,
        c: f64,
        z: &[f64],
    ) -> Result<bool, Failure> {
        let n = self.n;
        let mut rhs = vec![0.0; n];
        let mut s = vec![0.0; n];
        let mut res = vec![0.0; n];
        let mut diff = vec![0.0; n];
        for k in 0..self.p {
            let r = n * (1 + k)..n * (2 + k);
            let b = ode.param_scale(k);
            for (i, g) in r.clone().enumerate() {
                diff[i] = self.pred[g] - self.psi[g];
            }
            ode.mass(&self.y, &diff, &mut rhs);
            ode.sens_rhs(k, t, &self.y, z, c, &mut res);
            axpy(1.0, &res, &mut rhs);
            s.copy_from_slice(&self.pred[r.clone()]);
            let mut old: Option<f64> = None;
            let mut done = false;
            for _ in 0..SENS_MAXITER {
                res.copy_from_slice(&rhs);
                let neg: Vec<f64> = s.iter().map(|v| -v).collect();
                self.newton.pattern().mul_add(&self.exact, &neg, &mut res);
                self.newton.solve(&mut res);
                self.stats.solves += 1;
                axpy(1.0, &res, &mut s);
                let scaled_s: Vec<f64> = s.iter().map(|v| b * v).collect();
                let scaled_d: Vec<f64> = res.iter().map(|v| b * v).collect();
                let nrm = ode.norm(&scaled_s, &scaled_d);
                let rate = old.map_or(self.rate, |o| nrm / o);
                // A second correction below the tolerance is done, whatever its rate (at
                // round-off level the rate means nothing).
                let small = old.is_some() && nrm < self.newton_tol;
                if nrm == 0.0
                    || small
                    || (rate < 1.0 && rate / (1.0 - rate) * nrm < self.newton_tol)
                {
                    done = true;
                    break;
                }
                if old.is_some() && rate >= 1.0 {
                    // Stalled at round-off: done if that is well inside the error tolerance.
                    done = nrm < 0.1;
                    break;
                }
                old = Some(nrm);
            }
            if !done {
                if std::env::var_os("DRIVEC_DEBUG").is_some() {
                    eprintln!("sens {k} failed at t = {t}: old {old:?}");
                }
                return Ok(false);
            }
            for (i, g) in r.enumerate() {
                self.dvec[g] = s[i] - self.pred[g];
            }
        }
        Ok(true)
    }

    /// The stacked norm: the state's, and each sensitivity's scaled by its parameter.
    fn stacked_norm<O: Ode>(&self, ode: &O, e: &[f64]) -> f64 {
        let n = self.n;
        let cur = &self.d[0];
        let mut m = ode.norm(&cur[..n], &e[..n]);
        for k in 0..self.p {
            let b = ode.param_scale(k);
            let r = n * (1 + k)..n * (2 + k);
            let s: Vec<f64> = cur[r.clone()].iter().map(|v| b * v).collect();
            let ek: Vec<f64> = e[r].iter().map(|v| b * v).collect();
            m = m.max(ode.norm(&s, &ek));
        }
        m
    }

    /// After an accepted step: the next order and step size (scipy's rule), once the step size
    /// has been constant for order + 1 steps. Small increases are skipped, which keeps the
    /// factorization.
    fn choose_next<O: Ode>(&mut self, ode: &O, safety: f64, error_norm: f64) {
        let order = self.order;
        if self.n_equal_steps < order + 1 {
            return;
        }
        let scaled = |k: usize, row: &[f64]| -> Vec<f64> {
            row.iter().map(|v| self.error_const[k] * v).collect()
        };
        let em = if order > 1 {
            self.stacked_norm(ode, &scaled(order - 1, &self.d[order]))
        } else {
            f64::INFINITY
        };
        let ep = if order < MAX_ORDER {
            self.stacked_norm(ode, &scaled(order + 1, &self.d[order + 2]))
        } else {
            f64::INFINITY
        };
        let norms = [em, error_norm, ep];
        let mut best = (1usize, 0.0f64);
        for (i, nrm) in norms.iter().enumerate() {
            let f = if *nrm == 0.0 {
                f64::INFINITY
            } else {
                nrm.powf(-1.0 / (order + i) as f64)
            };
            if f > best.1 {
                best = (i, f);
            }
        }
        let new_order = order + best.0 - 1;
        let factor = MAX_FACTOR.min(safety * best.1);
        if new_order == order && (1.0..1.2).contains(&factor) {
            return;
        }
        self.pending = Some((new_order, factor));
    }
}
