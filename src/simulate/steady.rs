//! The steady operating point for `initial = steady`: the drive turning at constant speed with
//! constant currents in the synchronous frame, its shafts and meshes wound up by the torque
//! they carry, and the exact derivatives of that state for the sensitivities.
//!
//! In the synchronous frame the steady state has `i' = 0` and `v' = 0`, while `q' = v` keeps
//! turning, so `K v = 0`: the velocities are the rigid-body rotation. The unknowns are
//! `x = [i; q; v; lambda]` and the equations
//!
//! ```text
//! f_e(i, v) = 0                       motor circuits
//! f_v(i, q, v) = 0                    Q + M_el - C v - K q = 0
//! K v + e_r lambda = 0                v turns rigidly (lambda = 0 at the solution)
//! q_r = 0                             the angle of the first rotor fixes the gauge
//! ```
//!
//! with `e_r` the first motor's rotor coordinate. `K` is singular along the rotation `e`, so
//! `e^T` of the third row gives `lambda = 0`, and the torque balance `e^T f_v = 0` fixes the
//! speed. The Jacobian is square and regular wherever the torque-speed curves cross with
//! different slopes, so Newton converges fast and `dx/db = -J^-1 dF/db` gives the initial
//! sensitivities exactly.
//!
//! Newton starts from the rotation `e` (one solve with K bordered by the gauge) and the speed
//! where motor and load torque balance along it, found by scanning down from synchronous speed
//! for the first crossing (the stable operating point) and bisecting.

use super::carrier;
use super::coupled::Coupled;
use super::motor_part::{mat_mul, omega_mul, torque_gradient, MotorPart};
use crate::ad::Dual;
use crate::assemble::System;
use crate::linalg::{dense, Pattern, Singular, SparseLu};
use crate::model::*;
use crate::ode::{ErrorNorm, Parameters, Rhs};

/// Why no steady operating point was found.
#[derive(Clone, Debug, PartialEq)]
pub struct NoSteadyState(pub String);

const NEWTON_MAX: usize = 30;
/// Speed resolution of the scan for the torque balance, relative to synchronous speed.
const SCAN_STEP: f64 = 2e-3;

/// The stacked initial state `[y; s_1; ..]` of `run` (frames as `run` has them) at `t0`.
pub fn initial_state(
    model: &Model,
    sys: &System,
    run: &Coupled,
    t0: f64,
) -> Result<Vec<f64>, NoSteadyState> {
    if run.motors.is_empty() {
        return Err(NoSteadyState(
            "the drive has no motor to hold a speed".into(),
        ));
    }
    for m in &model.motors {
        if m.supply.switch_on.value > t0 {
            return Err(NoSteadyState(format!(
                "motor `{}` is switched on at {} s, after the start at {t0} s",
                m.name, m.supply.switch_on.value
            )));
        }
    }
    // The same drive with every motor in the synchronous frame, where the state is constant.
    let mut sync = model.clone();
    for m in &mut sync.motors {
        m.frame = Frame::Synchronous;
    }
    let scales = run.scales();
    let mut cs = Coupled::new(&sync, sys, run.vary.clone(), scales.rtol, scales.atol)
        .map_err(|e| NoSteadyState(e.to_string()))?;
    let x = solve(&mut cs, t0)?;
    let len = cs.len();
    let mut y = vec![0.0; len * (1 + cs.params())];
    y[..len].copy_from_slice(&x[..len]);
    let mut solver = Jacobian::at(&cs, t0, &x)?;
    for k in 0..cs.params() {
        let mut r = derivative_of_residual(&mut cs, k, t0, &x);
        solver.solve(&mut r)?;
        for (s, r) in y[len * (1 + k)..len * (2 + k)].iter_mut().zip(&r) {
            *s = -r;
        }
    }
    to_run_frames(run, t0, &mut y);
    Ok(y)
}

/// Newton on the steady equations from the rigid rotation at the balancing speed.
fn solve(cs: &mut Coupled, t0: f64) -> Result<Vec<f64>, NoSteadyState> {
    let (ne, n) = (cs.ne, cs.n);
    let e = rotation(cs)?;
    let omega = balancing_speed(cs, t0, &e)?;
    let mut x = vec![0.0; ne + 2 * n + 1];
    for mp in &cs.motors {
        let i = steady_currents(mp, t0, omega * e[mp.rotor]).ok_or_else(|| {
            NoSteadyState(format!("the circuits of motor `{}` are singular", mp.name))
        })?;
        x[mp.offset..mp.offset + mp.mx.n].copy_from_slice(&i);
    }
    for (v, e) in x[ne + n..ne + 2 * n].iter_mut().zip(&e) {
        *v = omega * e;
    }
    let mut w = Vec::new();
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_MAX {
        let mut r = residual(cs, t0, &x);
        Jacobian::at(cs, t0, &x)?.solve(&mut r)?;
        for (x, r) in x.iter_mut().zip(&r) {
            *x -= r;
        }
        // The step against the integrator's own weights: far below its tolerance, or at the
        // round-off floor (no longer halving) when the tolerance is near it.
        cs.weights(&x[..ne + 2 * n], &mut w);
        let size = cs.norm(&w, &r[..ne + 2 * n], 1.0);
        if size < 1e-3 || (size < 1e-1 && size > 0.5 * last) {
            return Ok(x);
        }
        last = size;
    }
    Err(NoSteadyState(format!(
        "Newton's method did not converge in {NEWTON_MAX} iterations (an operating point at the breakdown torque?)"
    )))
}

/// The rigid-body rotation `e` with `e[rotor] = 1`: `[K e_r; e_r^T 0] [e; mu] = [0; 1]`.
fn rotation(cs: &Coupled) -> Result<Vec<f64>, NoSteadyState> {
    let n = cs.n;
    let r = cs.motors[0].rotor;
    let zero = vec![0.0; n];
    let part = cs.carriers.as_ref().map(|cr| cr.at(&zero));
    let mut entries: Vec<(usize, usize, f64)> = cs.k.0.clone();
    if let Some(p) = &part {
        entries.extend(p.k.0.iter().copied());
    }
    entries.push((r, n, 1.0));
    entries.push((n, r, 1.0));
    let mut rhs = vec![0.0; n + 1];
    rhs[n] = 1.0;
    factor_and_solve(n + 1, &entries, &mut rhs).map_err(|_| {
        NoSteadyState(
            "the drive has no single rigid-body rotation (parts that turn freely of each other, or a coordinate without stiffness)".into(),
        )
    })?;
    rhs.truncate(n);
    Ok(rhs)
}

/// The steady currents of one motor (synchronous frame) at mechanical rotor speed `w`.
fn steady_currents(mp: &MotorPart, t: f64, w: f64) -> Option<Vec<f64>> {
    let (u, wx) = mp.voltage(t);
    let a = mp.mx.r_star(wx, mp.mx.pole_pairs * w);
    let mut b = vec![0.0; mp.mx.n];
    b[0] = u[0];
    b[1] = u[1];
    dense::solve(&a, &b).ok()
}

/// The net driving torque along the rotation `e` at speed `omega` of the first rotor.
fn net_torque(cs: &Coupled, t: f64, e: &[f64], omega: f64) -> Option<f64> {
    let n = cs.n;
    let v: Vec<f64> = e.iter().map(|e| omega * e).collect();
    let mut f = vec![0.0; n];
    for mp in &cs.motors {
        let i = steady_currents(mp, t, v[mp.rotor])?;
        f[mp.rotor] += mp.mx.torque(&i);
    }
    cs.c.mul_add(-1.0, &v, &mut f);
    if let Some(cr) = &cs.carriers {
        carrier::mul_add(&cr.at(&vec![0.0; n]).c, -1.0, &v, &mut f);
    }
    let mut dq = vec![0.0; n];
    cs.loads.add(t, &v, &mut f, &mut dq);
    Some(f.iter().zip(e).map(|(f, e)| f * e).sum())
}

/// The stable speed of the first rotor: the first sign change of the net torque below
/// synchronous speed (above it when the load drives), refined by bisection.
fn balancing_speed(cs: &Coupled, t: f64, e: &[f64]) -> Result<f64, NoSteadyState> {
    let mp = &cs.motors[0];
    let sync = mp.frame_speed(t) / mp.mx.pole_pairs;
    let h = |w: f64| {
        net_torque(cs, t, e, w).ok_or_else(|| {
            NoSteadyState(format!("the circuits of motor `{}` are singular", mp.name))
        })
    };
    let at_sync = h(sync)?;
    let dir = if at_sync > 0.0 { 1.0 } else { -1.0 };
    let steps = (1.0 / SCAN_STEP).round() as usize;
    let mut a = sync;
    for k in 1..=steps {
        let b = sync * (1.0 + dir * SCAN_STEP * k as f64);
        let hb = h(b)?;
        if (hb > 0.0) != (at_sync > 0.0) {
            let (mut lo, mut hi) = (a.min(b), a.max(b));
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                // h falls with speed at the stable point.
                if h(mid)? > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok(0.5 * (lo + hi));
        }
        a = b;
    }
    Err(NoSteadyState(if dir < 0.0 {
        "the motors cannot carry the load at any speed: the load torque exceeds the motor torque down to standstill".into()
    } else {
        "the load drives the motors beyond twice synchronous speed".into()
    }))
}

/// `F(x)` of the module's equations.
fn residual(cs: &mut Coupled, t: f64, x: &[f64]) -> Vec<f64> {
    let (ne, n) = (cs.ne, cs.n);
    let len = ne + 2 * n;
    let mut f = vec![0.0; len];
    cs.rhs(t, &x[..len], &mut f);
    let mut r = vec![0.0; len + 1];
    r[..ne].copy_from_slice(&f[..ne]);
    r[ne..ne + n].copy_from_slice(&f[ne + n..]);
    let (q, v) = (&x[ne..ne + n], &x[ne + n..len]);
    let out = &mut r[ne + n..len];
    cs.k.mul_add(1.0, v, out);
    if let Some(cr) = &cs.carriers {
        carrier::mul_add(&cr.at(q).k, 1.0, v, out);
    }
    out[cs.motors[0].rotor] += x[len];
    r[len] = q[cs.motors[0].rotor];
    r
}

/// `dF/db_k` at fixed `x`.
fn derivative_of_residual(cs: &mut Coupled, k: usize, t: f64, x: &[f64]) -> Vec<f64> {
    let (ne, n) = (cs.ne, cs.n);
    let len = ne + 2 * n;
    let z = vec![0.0; len];
    let mut f = vec![0.0; len];
    cs.sens_rhs(k, t, &x[..len], &z, 1.0, &mut f);
    let mut r = vec![0.0; len + 1];
    r[..ne].copy_from_slice(&f[..ne]);
    r[ne..ne + n].copy_from_slice(&f[ne + n..]);
    let (q, v) = (&x[ne..ne + n], &x[ne + n..len]);
    let out = &mut r[ne + n..len];
    cs.dk[k].mul_add(1.0, v, out);
    if let Some(cr) = &cs.carriers {
        carrier::mul_add(&cr.at(q).dk[cr.design(k).0], 1.0, v, out);
    }
    r
}

/// The factored Jacobian of `F` at one `x`.
struct Jacobian {
    lu: SparseLu,
}

impl Jacobian {
    fn at(cs: &Coupled, t: f64, x: &[f64]) -> Result<Jacobian, NoSteadyState> {
        let (ne, n) = (cs.ne, cs.n);
        let (iq, iv, il) = (ne, ne + n, ne + 2 * n);
        // Rows: motor circuits [0, ne), force balance [ne, ne+n), rotation [ne+n, ne+2n), gauge.
        let (rf, rk) = (ne, ne + n);
        let mut e: Vec<(usize, usize, f64)> = Vec::new();
        for mp in &cs.motors {
            let (o, nm, p) = (mp.offset, mp.mx.n, mp.mx.pole_pairs);
            let rs = mp.mx.r_star(mp.frame_speed(t), p * x[iv + mp.rotor]);
            for (a, row) in rs.iter().enumerate() {
                for (b, r) in row.iter().enumerate() {
                    e.push((o + a, o + b, -r));
                }
            }
            let i = &x[o..o + nm];
            let mut li = vec![0.0; nm];
            mat_mul(&mp.mx.l, i, &mut li);
            let mut g = vec![0.0; nm];
            omega_mul(nm, 0.0, -1.0, &li, &mut g);
            for (a, ga) in g.iter().enumerate() {
                e.push((o + a, iv + mp.rotor, p * ga));
            }
            for (a, da) in torque_gradient(&mp.mx, i).iter().enumerate() {
                e.push((rf + mp.rotor, o + a, *da));
            }
        }
        let (q, v) = (&x[iq..iv], &x[iv..il]);
        let part = cs.carriers.as_ref().map(|cr| cr.at(q));
        let stiffness = cs.k.0.iter().chain(part.iter().flat_map(|p| p.k.0.iter()));
        for &(i, j, k) in stiffness {
            e.push((rf + i, iq + j, -k));
            e.push((rk + i, iv + j, k));
        }
        let damping = cs.c.0.iter().chain(part.iter().flat_map(|p| p.c.0.iter()));
        for &(i, j, c) in damping {
            e.push((rf + i, iv + j, -c));
        }
        if let (Some(cr), Some(p)) = (&cs.carriers, &part) {
            let zero = vec![0.0; n];
            for (s, &col) in cr.coordinates.iter().enumerate() {
                let force = carrier::column(p, s, 1.0, q, v, &zero);
                let turn = carrier::column(p, s, 1.0, v, &zero, &zero);
                for row in carrier::rate_rows(p, s) {
                    e.push((rf + row, iq + col, -force[row]));
                    e.push((rk + row, iq + col, turn[row]));
                }
            }
        }
        cs.loads
            .each_speed_derivative(t, v, |d, dq| e.push((rf + d, iv + d, dq)));
        let r = cs.motors[0].rotor;
        e.push((rk + r, il, 1.0));
        e.push((il, iq + r, 1.0));
        let size = il + 1;
        let lu = factored(size, &e).map_err(|s| singular(cs, s.index, size))?;
        Ok(Jacobian { lu })
    }

    fn solve(&mut self, r: &mut [f64]) -> Result<(), NoSteadyState> {
        self.lu.solve(r);
        if r.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(NoSteadyState(
                "the steady equations are singular (motor and load torque curves touching?)".into(),
            ))
        }
    }
}

fn singular(cs: &Coupled, index: Option<usize>, size: usize) -> NoSteadyState {
    let what = match index {
        None => "or not finite",
        Some(i) if i < cs.ne => "in the motor circuits",
        Some(i) if i + 1 == size => "in the speed",
        Some(_) => "in the mechanical coordinates",
    };
    NoSteadyState(format!(
        "the steady equations are singular {what} (a drive that cannot turn, or torque curves that touch)"
    ))
}

/// Factors the summed `entries` of an `n` x `n` matrix and solves `rhs` in place.
fn factor_and_solve(n: usize, entries: &[(usize, usize, f64)], rhs: &mut [f64]) -> Result<(), ()> {
    let mut lu = factored(n, entries).map_err(|_| ())?;
    lu.solve(rhs);
    if rhs.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(())
    }
}

/// The LU of the summed `entries` of an `n` x `n` matrix.
fn factored(n: usize, entries: &[(usize, usize, f64)]) -> Result<SparseLu, Singular> {
    let (pattern, values) = Pattern::summed(n, entries);
    let mut lu = SparseLu::new(pattern);
    lu.factor(&values)?;
    Ok(lu)
}

/// Rotates the currents of motors simulated in the stationary frame from the synchronous
/// frame, whose x axis is at the supply angle `theta(t0)`, with their sensitivities.
fn to_run_frames(run: &Coupled, t0: f64, y: &mut [f64]) {
    let len = run.len();
    for mp in run.motors.iter().filter(|mp| !mp.synchronous) {
        let at = super::supply::at(&mp.supply, t0, &|p| p.value);
        let (sn, co) = at.theta.sin_cos();
        let dtheta: Vec<f64> = run
            .vary
            .iter()
            .map(|d| {
                super::supply::at(&mp.supply, t0, &|p| Dual::new(p.value, p.derivative(*d)))
                    .theta
                    .eps
            })
            .collect();
        for b in 0..mp.mx.n / 2 {
            let (ix, iy) = (mp.offset + 2 * b, mp.offset + 2 * b + 1);
            let (a, c) = (y[ix], y[iy]);
            let rot = |x: f64, z: f64| (co * x - sn * z, sn * x + co * z);
            (y[ix], y[iy]) = rot(a, c);
            for (k, dt) in dtheta.iter().enumerate() {
                let o = len * (1 + k);
                let (sa, sc) = rot(y[o + ix], y[o + iy]);
                // d(Rot(theta) i)/d theta = Rot(theta + 90 deg) i.
                let (ra, rc) = rot(-c, a);
                y[o + ix] = sa + dt * ra;
                y[o + iy] = sc + dt * rc;
            }
        }
    }
}

/// A motor's rotor speeds at the steady operating point, rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadySpeed {
    pub steady: f64,
    /// The mechanical synchronous speed of its supply.
    pub synchronous: f64,
}

/// Each motor's rotor speed at the steady operating point with the supply and loads of time
/// `t`: where the drive settles if nothing changes after `t`. Kept apart from the start state
/// so that a full operating point can take its place.
pub fn steady_speeds(
    model: &Model,
    sim: &Simulate,
    t: f64,
) -> Result<Vec<SteadySpeed>, super::SimError> {
    let fail = |why: String| super::SimError::Steady(why);
    if model.motors.is_empty() {
        return Err(fail("the drive has no motor to hold a speed".into()));
    }
    if let Some(m) = model.motors.iter().find(|m| m.supply.switch_on.value > t) {
        return Err(fail(format!(
            "motor `{}` is switched on at {} s, after {t} s",
            m.name, m.supply.switch_on.value
        )));
    }
    let mut sync = model.clone();
    for m in &mut sync.motors {
        m.frame = Frame::Synchronous;
    }
    let sys = crate::assemble::assemble(&sync, sim.dofs)?;
    let mut cs = Coupled::new(&sync, &sys, Vec::new(), sim.rtol, sim.atol)?;
    let x = solve(&mut cs, t).map_err(|e| fail(e.0))?;
    let iv = cs.ne + cs.n;
    Ok(cs
        .motors
        .iter()
        .map(|mp| SteadySpeed {
            steady: x[iv + mp.rotor],
            synchronous: mp.frame_speed(t) / mp.mx.pole_pairs,
        })
        .collect())
}
