//! Variable-order (1 to 5), quasi-constant step size backward differentiation (the NDF
//! variant of Shampine and Reichelt, as in MATLAB's ode15s and scipy's BDF), for linearly
//! implicit systems `B(y) y' = f(t, y)`, with forward sensitivities by the staggered direct
//! method: after the state's Newton iteration converges, each sensitivity is solved on the
//! state's Newton matrix, and its local error enters the step-size test.
//!
//! The history is kept as backward differences `D` of the stacked vector `[y; s_1; ..; s_P]`,
//! so a change of step size or order, the predictor and the dense output treat the states and
//! their sensitivities alike. Error weights are fixed at the start of each step from the last
//! accepted state, as in CVODES.
//!
//! Linear algebra belongs to the problem ([`super::NewtonSystem`]), which may reduce
//! the Newton system before factoring it. The Newton matrix is refactored when the step size
//! changed or the iteration failed; with sensitivities, once more at the accepted state, so
//! that each sensitivity is one exact solve.

use super::{Failure, Problem, Singular, Stats};

mod history;
#[cfg(test)]
mod tests;

pub const MAX_ORDER: usize = 5;
const NEWTON_MAXITER: usize = 4;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// How the first step size is chosen.
#[derive(Clone, Copy, Debug)]
pub enum FirstStep {
    Given(f64),
    /// From the initial slope, for a run of length `span`.
    Auto {
        span: f64,
    },
}

/// The BDF coefficients of one order.
struct Coefficients {
    gamma: [f64; MAX_ORDER + 2],
    alpha: [f64; MAX_ORDER + 2],
    error_const: [f64; MAX_ORDER + 2],
}

impl Coefficients {
    fn new() -> Coefficients {
        let mut c = Coefficients {
            gamma: [0.0; MAX_ORDER + 2],
            alpha: [0.0; MAX_ORDER + 2],
            error_const: [0.0; MAX_ORDER + 2],
        };
        for k in 1..=MAX_ORDER {
            c.gamma[k] = c.gamma[k - 1] + 1.0 / k as f64;
        }
        for (k, kappa) in KAPPA.iter().enumerate() {
            c.alpha[k] = (1.0 - kappa) * c.gamma[k];
            c.error_const[k] = kappa * c.gamma[k] + 1.0 / (k + 1) as f64;
        }
        c.error_const[MAX_ORDER + 1] = 1.0 / (MAX_ORDER + 2) as f64;
        c
    }
}

/// Work vectors of state length.
#[derive(Default)]
struct Work {
    y: Vec<f64>,
    f: Vec<f64>,
    r: Vec<f64>,
    w: Vec<f64>,
    z: Vec<f64>,

    /// The right-hand sides of all sensitivities.
    many: Vec<f64>,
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
    /// The `c` the factorization was made for (None: refactor before use).
    lu_c: Option<f64>,
    k: Coefficients,
    newton_tol: f64,
    /// [`roundoff`] at the problem's `rtol`.
    roundoff: f64,
    /// The order and step-size factor chosen after the last step, applied before the next
    /// (so the last step's interpolant stays valid in between).
    pending: Option<(usize, f64)>,
    /// The state's error weights, fixed for a step (the sensitivities' are formed in their
    /// norms, from the sensitivities at the step's start).
    tol: Vec<f64>,
    pub stats: Stats,
    /// For the state and then each sensitivity, the accepted steps whose error was the
    /// largest: which of them set the step size.
    pub leading: Vec<usize>,
    /// The state's derivative at the current point (the BDF's own, `(psi + d) / c`).
    slope: Vec<f64>,
    pred: Vec<f64>,
    /// The history part of the derivative for the state, the predictor minus it for each
    /// sensitivity (see [`history::Prediction`]). Both always hold the predictor of the
    /// history as it stands, at the current order: every pass that changes the history forms
    /// them.
    psi: Vec<f64>,
    dvec: Vec<f64>,
    work: Work,
}

/// How far below the error test's tolerance the Newton iteration converges: scipy's
/// `max(10 eps / rtol, min(0.03, sqrt(rtol)))`, but never below 1e-3. At tight tolerances
/// scipy's rule can ask for corrections below the round-off of the right-hand side itself, and
/// then every step fails its Newton iteration; a thousandth of the tolerance leaves the Newton
/// error far below the local error it serves (CVODES converges to about a tenth). The
/// measurements behind the floor are in docs/decisions/transient.md.
fn newton_tol(rtol: f64) -> f64 {
    roundoff(rtol).max(0.03f64.min(rtol.sqrt())).max(1e-3)
}

/// The round-off of a state in the error norm, with a margin: `eps |y|` against a weight of at
/// most `1 / (rtol |y|)` is `eps / rtol`. A Newton correction below it cannot be told from
/// the round-off of the residual it comes from.
fn roundoff(rtol: f64) -> f64 {
    10.0 * f64::EPSILON / rtol
}

/// Where a history pass leaves the predictor at `order` for a state of length `state`, with
/// the weights `g_j = gamma_j / alpha_order` of its history part.
fn prediction<'a>(
    k: &Coefficients,
    order: usize,
    state: usize,
    (pred, psi): (&'a mut [f64], &'a mut [f64]),
) -> history::Prediction<'a> {
    let mut g = [0.0; MAX_ORDER + 1];
    for (j, g) in g.iter_mut().enumerate().take(order + 1).skip(1) {
        *g = k.gamma[j] / k.alpha[order];
    }
    history::Prediction {
        g,
        state,
        pred,
        psi,
    }
}

/// Whether every component is finite, without an exit per component, so that the test
/// vectorizes (the exit per component made it a scalar loop of a few percent of the run).
fn all_finite(x: &[f64]) -> bool {
    x.chunks(256)
        .all(|c| c.iter().fold(true, |ok, v| ok & v.is_finite()))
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
    pub fn new<P: Problem>(
        ode: &mut P,
        t0: f64,
        y0: &[f64],
        first: FirstStep,
    ) -> Result<Bdf, Failure> {
        let rtol = ode.tolerances().rtol;
        let n = ode.len();
        let p = ode.params();
        let len = n * (1 + p);
        let mut b = Bdf {
            n,
            p,
            d: vec![vec![0.0; len]; MAX_ORDER + 3],
            order: 1,
            h: 0.0,
            t: t0,
            n_equal_steps: 0,
            lu_c: None,
            k: Coefficients::new(),
            newton_tol: newton_tol(rtol),
            roundoff: roundoff(rtol),
            pending: None,
            tol: Vec::new(),
            stats: Stats::default(),
            leading: vec![0; 1 + p],
            slope: vec![0.0; n],
            pred: vec![0.0; len],
            psi: vec![0.0; len],
            dvec: vec![0.0; len],
            work: Work {
                y: vec![0.0; n],
                f: vec![0.0; n],
                r: vec![0.0; n],
                w: vec![0.0; n],
                z: vec![0.0; n],

                many: Vec::new(),
            },
        };
        b.d[0].copy_from_slice(y0);
        let slope = b.derivative(ode, t0, y0)?;
        b.set_tolerances(ode);
        let h0 = match first {
            FirstStep::Given(h) => h,
            FirstStep::Auto { span } => {
                // The slope's size against the tolerance: a first order step of error 0.01.
                // Without the coordinates' slope (the velocities, zero at rest): at a steady
                // start the angles turn at 150 rad/s against a tolerance of 1e-8 rad, which
                // asked for a first step of 1e-12 of the run.
                let mut rates = slope[..n].to_vec();
                rates[ode.kinematic()].iter_mut().for_each(|v| *v = 0.0);
                let d1 = ode.norm(&b.tol, &rates, 1.0);
                let h = if d1 < 1e-10 { 1e-6 * span } else { 0.01 / d1 };
                h.clamp(1e-12 * span, 1e-3 * span)
            }
        };
        b.h = h0;
        b.slope.copy_from_slice(&slope[..n]);
        for (d, s) in b.d[1].iter_mut().zip(&slope) {
            *d = h0 * s;
        }
        let out = prediction(&b.k, b.order, n, (&mut b.pred, &mut b.psi));
        history::predict(&mut b.d, b.order, out);
        Ok(b)
    }

    /// The stacked derivative `[y'; s_1'; ..]` at `t` from `B y' = f` and the sensitivity
    /// equations `B s' = f_k - B_k y' + (B - N(1, y')) s`, solved with B.
    fn derivative<P: Problem>(
        &mut self,
        ode: &mut P,
        t: f64,
        y0: &[f64],
    ) -> Result<Vec<f64>, Failure> {
        let n = self.n;
        let mut out = vec![0.0; y0.len()];
        let y = &y0[..n];
        let zero = vec![0.0; n];
        self.factor(ode, t, y, &zero, 0.0)?;
        self.lu_c = None;
        ode.rhs(t, y, &mut out[..n]);
        self.stats.rhs_evaluations += 1;
        ode.solve(&mut out[..n]);
        let yp = out[..n].to_vec();
        ode.linearize(t, y, &yp, 1.0);
        let (mut r, mut bs, mut ns) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in 0..self.p {
            let s = &y0[n * (1 + k)..n * (2 + k)];
            ode.sens_rhs(k, t, y, &yp, 1.0, &mut r);
            ode.mass(y, s, &mut bs);
            ode.exact_mul(s, &mut ns);
            for i in 0..n {
                r[i] += bs[i] - ns[i];
            }
            ode.solve(&mut r);
            out[n * (1 + k)..n * (2 + k)].copy_from_slice(&r);
        }
        // Checked after the solves: a finite right-hand side on a matrix singular to
        // rounding (Lm = 1e30 H beside Ls) gave an infinite slope, a NaN first step, and a
        // failure reported at t = NaN.
        if !all_finite(&out) {
            return Err(Failure::NotFinite { t });
        }
        Ok(out)
    }

    fn factor<P: Problem>(
        &mut self,
        ode: &mut P,
        t: f64,
        y: &[f64],
        z: &[f64],
        c: f64,
    ) -> Result<(), Failure> {
        self.stats.factorizations += 1;
        ode.factor(t, y, z, c)
            .map_err(|Singular { index }| Failure::Singular { t, index })
    }

    fn set_tolerances<P: Problem>(&mut self, ode: &P) {
        ode.weights(&self.d[0][..self.n], &mut self.tol);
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
        let mut ru = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
        for (i, row) in ru.iter_mut().enumerate().take(order + 1) {
            for (j, v) in row.iter_mut().enumerate().take(order + 1) {
                *v = (0..=order).map(|k| r[i][k] * u[k][j]).sum();
            }
        }
        let next = prediction(&self.k, order, self.n, (&mut self.pred, &mut self.psi));
        history::change(&mut self.d, &ru, order, next);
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

    /// The state part of the solution at `t` in the last step.
    pub fn interpolate_state(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        out.copy_from_slice(&self.d[0][..n]);
        let mut p = 1.0;
        for j in 0..self.order {
            let shift = self.t - self.h * j as f64;
            p *= (t - shift) / (self.h * (j + 1) as f64);
            axpy(p, &self.d[j + 1][..n], out);
        }
    }

    /// The state's derivative at the current time.
    pub fn slope(&self) -> &[f64] {
        &self.slope
    }

    /// The stacked solution at the current time.
    pub fn current(&self) -> &[f64] {
        &self.d[0]
    }

    /// One accepted step, not beyond `t_stop`.
    pub fn step<P: Problem>(&mut self, ode: &mut P, t_stop: f64) -> Result<(), Failure> {
        if let Some((order, factor)) = self.pending.take() {
            self.order = order;
            self.change_d(factor);
            self.lu_c = None;
        }
        self.set_tolerances(ode);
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
            let c = h / self.k.alpha[order];
            let mut fresh = false;
            let iterations = loop {
                if self.lu_c != Some(c) {
                    let (pred, psi) = (&self.pred[..n], &self.psi[..n]);
                    self.stats.factorizations += 1;
                    ode.factor(t_new, pred, psi, c)
                        .map_err(|Singular { index }| Failure::Singular { t: t_new, index })?;
                    self.lu_c = Some(c);
                    fresh = true;
                }
                match self.solve_state(ode, t_new, c) {
                    Some(k) => break Some(k),
                    None if fresh => break None,
                    None => self.lu_c = None,
                }
            };
            let Some(iterations) = iterations else {
                self.stats.newton_failures += 1;
                self.change_d(0.5);
                self.lu_c = None;
                continue;
            };
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
            // The state's error, then the sensitivities' (solved on the same matrix).
            // When the step will be followed by a choice of order, the neighbouring orders'
            // estimates come from the same pass over the weights.
            let ahead = self.n_equal_steps >= order;
            let mut norms = self.block_norms(ode, 0, ahead);
            let mut lead = 0;
            if self.p > 0 {
                for i in 0..n {
                    self.work.z[i] = self.psi[i] + self.dvec[i];
                }
                let z = std::mem::take(&mut self.work.z);
                let y = std::mem::take(&mut self.work.y);
                // One factorization at the new state makes each sensitivity one exact solve
                // (measured on the peers' chain: cheaper than iterating on the state's matrix
                // with the exact product, from one parameter on).
                let ok = self
                    .factor(ode, t_new, &y, &z, c)
                    .and_then(|()| self.sensitivities(ode, t_new, c, (&y, &z)));
                self.work.z = z;
                self.work.y = y;
                self.lu_c = Some(c);
                ok?;
                for k in 0..self.p {
                    let b = self.block_norms(ode, 1 + k, ahead);
                    if b[0] > norms[0] {
                        lead = 1 + k;
                    }
                    for (m, b) in norms.iter_mut().zip(b) {
                        *m = m.max(b);
                    }
                }
            }
            let error_norm = norms[0];
            if error_norm > 1.0 {
                self.stats.rejected_steps += 1;
                let factor = MIN_FACTOR.max(safety * error_norm.powf(-1.0 / (order as f64 + 1.0)));
                self.change_d(factor);
                continue;
            }
            // Accepted: update the differences.
            self.stats.steps += 1;
            self.leading[lead] += 1;
            self.n_equal_steps += 1;
            self.t = t_new;
            for i in 0..n {
                self.slope[i] = (self.psi[i] + self.dvec[i]) / c;
            }
            let next = prediction(&self.k, order, self.n, (&mut self.pred, &mut self.psi));
            history::accept(&mut self.d, order, &self.dvec, next);
            self.choose_next(safety, norms);
            return Ok(());
        }
    }

    /// The state's Newton iteration (scipy's `solve_bdf_system` with a mass matrix): fills
    /// `work.y` and the state part of `dvec`; the iterations it took, if it converged.
    fn solve_state<P: Problem>(&mut self, ode: &mut P, t: f64, c: f64) -> Option<usize> {
        let n = self.n;
        let w = &mut self.work;
        w.y.copy_from_slice(&self.pred[..n]);
        self.dvec[..n].iter_mut().for_each(|v| *v = 0.0);
        let mut old: Option<f64> = None;
        for k in 0..NEWTON_MAXITER {
            ode.rhs(t, &w.y, &mut w.f);
            self.stats.rhs_evaluations += 1;
            if !all_finite(&w.f) {
                return None;
            }
            for i in 0..n {
                w.w[i] = self.psi[i] + self.dvec[i];
            }
            ode.mass(&w.y, &w.w, &mut w.r);
            for i in 0..n {
                w.r[i] = c * w.f[i] - w.r[i];
            }
            ode.solve(&mut w.r);
            self.stats.solves += 1;
            let dy_norm = ode.norm(&self.tol, &w.r, 1.0);
            let rate = old.map(|o| dy_norm / o);
            if let Some(rate) = rate {
                let left = (NEWTON_MAXITER - k) as i32;
                if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * dy_norm > self.newton_tol {
                    // Corrections at the state's own round-off have no meaningful ratio: at a
                    // steady start they were 1e-31 of the tolerance, each twice the last, and
                    // every step size was refused down to 1e-143 s.
                    if dy_norm > self.roundoff {
                        return None;
                    }
                    axpy(1.0, &w.r, &mut w.y);
                    axpy(1.0, &w.r, &mut self.dvec[..n]);
                    return Some(k + 1);
                }
            }
            axpy(1.0, &w.r, &mut w.y);
            axpy(1.0, &w.r, &mut self.dvec[..n]);
            if dy_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < self.newton_tol) {
                return Some(k + 1);
            }
            old = Some(dy_norm);
        }
        None
    }

    /// Solves every sensitivity on the Newton matrix factored at the new state (one solve
    /// with all right-hand sides): `N s_k = B (s_pred - psi_s) + c f_k - B_k z`, with
    /// `s_pred - psi_s` stored in `psi`. Fills the sensitivity parts of `dvec`.
    fn sensitivities<P: Problem>(
        &mut self,
        ode: &mut P,
        t: f64,
        c: f64,
        (y, z): (&[f64], &[f64]),
    ) -> Result<(), Failure> {
        let n = self.n;
        let mut all = std::mem::take(&mut self.work.many);
        all.resize(n * self.p, 0.0);
        let w = &mut self.work;
        for (k, rhs) in all.chunks_exact_mut(n).enumerate() {
            let r = n * (1 + k)..n * (2 + k);
            ode.mass(y, &self.psi[r], rhs);
            ode.sens_rhs(k, t, y, z, c, &mut w.r);
            axpy(1.0, &w.r, rhs);
        }
        ode.solve(&mut all);
        self.stats.solves += self.p;
        if !all_finite(&all) {
            return Err(Failure::NotFinite { t });
        }
        for (k, s) in all.chunks_exact(n).enumerate() {
            for (i, g) in (n * (1 + k)..n * (2 + k)).enumerate() {
                self.dvec[g] = s[i] - self.pred[g];
            }
        }
        self.work.many = all;
        Ok(())
    }

    /// The norms of block `b` of the stacked vector (the state, then each sensitivity scaled
    /// by its parameter): of the step's correction and, when `ahead`, of the differences
    /// `D_order` and `D_{order+2}` as the step's acceptance will leave them, the error
    /// estimates of the orders below and above (NaN when not `ahead`).
    fn block_norms<P: Problem>(&self, ode: &P, b: usize, ahead: bool) -> [f64; 3] {
        let (n, order) = (self.n, self.order);
        let f = if b == 0 { 1.0 } else { ode.param_scale(b - 1) };
        let r = n * b..n * (b + 1);
        let e = &self.dvec[r.clone()];
        let s = (&self.d[0][r.clone()], f);
        let ec = &self.k.error_const;
        if !ahead {
            let norm = match b {
                0 => ode.norm(&self.tol, e, ec[order]),
                _ => ode.sens_norm(s, e, f * ec[order]),
            };
            return [norm, f64::NAN, f64::NAN];
        }
        let lo = &self.d[order][r.clone()];
        let hi = &self.d[order + 1][r];
        // Order 1 has no order below; its estimate is computed and not used.
        let below = ec[order.max(2) - 1];
        let scale = [f * ec[order], f * below, f * ec[order + 1]];
        match b {
            0 => ode.norms3(&self.tol, (e, lo, hi), scale),
            _ => ode.sens_norms3(s, (e, lo, hi), scale),
        }
    }

    /// After an accepted step: the next order and step size (scipy's rule), once the step size
    /// has been constant for order + 1 steps. Small increases are skipped, which keeps the
    /// factorization.
    fn choose_next(&mut self, safety: f64, [error_norm, em, ep]: [f64; 3]) {
        let order = self.order;
        if self.n_equal_steps < order + 1 {
            return;
        }
        let em = if order > 1 { em } else { f64::INFINITY };
        let ep = if order < MAX_ORDER { ep } else { f64::INFINITY };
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
