//! The coupled electromechanical system (3.1), (6.6) as a linearly implicit ODE for the
//! integrator. State `y = [i; q; q']`: the currents of every motor, then the mechanical
//! coordinates and their velocities.
//!
//!     L* i' = U(t) - (R + Omega(omega_x, p q'_rotor) L*) i
//!     q'    = v
//!     M v'  = Q(t, v) + sum M_el e_rotor - C v - K q
//!
//! Everything the sensitivities need is exact: dL*/db, dR/db, dM/db, dC/db, dK/db, dQ/db and
//! dU/db from the assembly, and the cross terms (6.12): dM_el/di in the mechanical rows,
//! d(Omega L* i)/d(omega_1) in the electrical ones.

use super::bdf::Ode;
use super::supply;
use crate::ad::Dual;
use crate::assemble::loads::Loads;
use crate::assemble::motor::{motor_matrices, MotorMatrices};
use crate::assemble::pattern::Pattern;
use crate::assemble::{Entries, System};
use crate::model::*;

/// A sparse matrix as summed triplets, for products.
#[derive(Clone, Debug, Default)]
pub struct Triplets(pub Vec<(usize, usize, f64)>);

impl Triplets {
    pub fn new(e: &Entries) -> Triplets {
        let mut t = e.0.clone();
        t.sort_by_key(|&(i, j, _)| (j, i));
        let mut out: Vec<(usize, usize, f64)> = Vec::with_capacity(t.len());
        for (i, j, v) in t {
            match out.last_mut() {
                Some(last) if last.0 == i && last.1 == j => last.2 += v,
                _ => out.push((i, j, v)),
            }
        }
        out.retain(|e| e.2 != 0.0);
        Triplets(out)
    }

    /// `y += f A x`
    pub fn mul_add(&self, f: f64, x: &[f64], y: &mut [f64]) {
        for &(i, j, v) in &self.0 {
            y[i] += f * v * x[j];
        }
    }
}

pub struct MotorPart {
    pub name: String,
    pub mx: MotorMatrices,
    /// Index of the first current in the state.
    pub offset: usize,
    /// The rotor's torsion coordinate.
    pub rotor: usize,
    pub synchronous: bool,
    pub supply: Supply,
}

impl MotorPart {
    /// The supply voltage vector in the motor's frame and the frame's speed at `t`.
    fn voltage(&self, t: f64) -> ([f64; 2], f64) {
        let s = supply::at(&self.supply, t, &|p| p.value);
        if self.synchronous {
            ([s.voltage, 0.0], s.omega)
        } else {
            ([s.voltage * s.theta.cos(), s.voltage * s.theta.sin()], 0.0)
        }
    }

    /// d/db of the voltage vector and of the frame speed.
    fn voltage_derivative(&self, t: f64, d: DesignId) -> ([f64; 2], f64) {
        let s = supply::at(&self.supply, t, &|p| Dual::new(p.value, p.derivative(d)));
        if self.synchronous {
            ([s.voltage.eps, 0.0], s.omega.eps)
        } else {
            let (sn, cs) = s.theta.re.sin_cos();
            (
                [
                    s.voltage.eps * cs - s.voltage.re * sn * s.theta.eps,
                    s.voltage.eps * sn + s.voltage.re * cs * s.theta.eps,
                ],
                0.0,
            )
        }
    }
}

/// `Omega x` with `omega_x` on the stator block and `omega_x - omega_1` on the rotor blocks.
fn omega_mul(nm: usize, wx: f64, w1: f64, x: &[f64], out: &mut [f64]) {
    for b in 0..nm / 2 {
        let w = if b == 0 { wx } else { wx - w1 };
        out[2 * b] = -w * x[2 * b + 1];
        out[2 * b + 1] = w * x[2 * b];
    }
}

fn mat_mul(m: &[Vec<f64>], x: &[f64], out: &mut [f64]) {
    for (o, row) in out.iter_mut().zip(m) {
        *o = row.iter().zip(x).map(|(a, b)| a * b).sum();
    }
}

/// What the error test weighs: the tolerances and the reference magnitudes of currents,
/// speeds and element forces (`atol` is relative to them).
#[derive(Clone, Debug)]
pub struct Scales {
    pub rtol: f64,
    pub atol: f64,
    pub current: f64,
    pub speed: f64,
    pub force: f64,
}

/// The stiffness of each element, as rows of (column, value): the error test measures the
/// coordinates' error by the elastic forces it causes, element by element, so that a drive
/// turning through hundreds of radians keeps its twists of micro-radians accurate.
#[derive(Clone, Debug, Default)]
struct ElementForces {
    /// Per element, a range of `rows`.
    elements: Vec<std::ops::Range<usize>>,
    /// Per row, a range of `entries`.
    rows: Vec<std::ops::Range<usize>>,
    entries: Vec<(usize, f64)>,
}

impl ElementForces {
    fn new(sys: &System) -> ElementForces {
        let mut f = ElementForces::default();
        for part in &sys.stiffness_parts {
            let t = Triplets::new(&part.entries);
            let mut by_row: Vec<(usize, usize, f64)> = t.0.clone();
            by_row.sort_by_key(|&(i, j, _)| (i, j));
            let start = f.rows.len();
            let mut k = 0;
            while k < by_row.len() {
                let row = by_row[k].0;
                let e0 = f.entries.len();
                while k < by_row.len() && by_row[k].0 == row {
                    f.entries.push((by_row[k].1, by_row[k].2));
                    k += 1;
                }
                f.rows.push(e0..f.entries.len());
            }
            if f.rows.len() > start {
                f.elements.push(start..f.rows.len());
            }
        }
        f
    }

    /// Per element, the largest force component of `K_e x`, and of `|K_e| |x|` (the force
    /// error that round-off in x alone causes, over eps).
    fn largest(&self, x: &[f64], out: &mut Vec<f64>, bound: &mut Vec<f64>) {
        out.clear();
        bound.clear();
        for e in &self.elements {
            let (mut m, mut b) = (0.0f64, 0.0f64);
            for r in self.rows[e.clone()].iter() {
                let (mut v, mut a) = (0.0, 0.0);
                for &(j, k) in &self.entries[r.clone()] {
                    v += k * x[j];
                    a += (k * x[j]).abs();
                }
                m = m.max(v.abs());
                b = b.max(a);
            }
            out.push(m);
            bound.push(b);
        }
    }
}

/// Scratch vectors, kept between calls so that the hot paths do not allocate.
type Work = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

pub struct Coupled {
    /// Mechanical coordinates.
    pub n: usize,
    /// Currents, all motors.
    pub ne: usize,
    pub motors: Vec<MotorPart>,
    m: Triplets,
    k: Triplets,
    c: Triplets,
    dm: Vec<Triplets>,
    dk: Vec<Triplets>,
    dc: Vec<Triplets>,
    loads: Loads,
    /// The design variables of the sensitivities, and their nominal magnitudes.
    pub sens: Vec<DesignId>,
    scale_b: Vec<f64>,
    pub scales: Scales,
    forces: ElementForces,
    /// Slots of the Newton matrix's entries in the order `emit` produces them.
    slots: Vec<usize>,
    pattern: Pattern,
    work: std::cell::RefCell<Work>,
}

impl Coupled {
    pub fn new(
        model: &Model,
        sys: &System,
        sens: Vec<DesignId>,
        rtol: f64,
        atol: f64,
    ) -> Result<Coupled, crate::assemble::AssembleError> {
        let n = sys.len();
        let nd = model.designs.len();
        let mut motors = Vec::new();
        let mut ne = 0;
        for m in &model.motors {
            let mx = motor_matrices(m, nd);
            let rotor = sys.dofs.get(m.rotor, Axis::Torsion).ok_or_else(|| {
                crate::assemble::AssembleError::NotYet {
                    what: format!("motor `{}` on a node without a torsion coordinate", m.name),
                }
            })?;
            let nm = mx.n;
            motors.push(MotorPart {
                name: m.name.clone(),
                mx,
                offset: ne,
                rotor,
                synchronous: m.frame == Frame::Synchronous,
                supply: m.supply.clone(),
            });
            ne += nm;
        }
        let loads = Loads::new(model, &sys.dofs)?;
        let pick = |v: &[Entries]| -> Vec<Triplets> {
            sens.iter().map(|d| Triplets::new(&v[d.0])).collect()
        };
        let scale_b = sens
            .iter()
            .map(|d| {
                let v = model.designs[d.0].nominal.abs();
                if v > 0.0 {
                    v
                } else {
                    1.0
                }
            })
            .collect();
        let scales = reference_scales(&motors, rtol, atol);
        let mut c = Coupled {
            n,
            ne,
            motors,
            m: Triplets::new(&sys.m),
            k: Triplets::new(&sys.k),
            c: Triplets::new(&sys.c),
            dm: pick(&sys.dm),
            dk: pick(&sys.dk),
            dc: pick(&sys.dc),
            loads,
            sens,
            scale_b,
            scales,
            forces: ElementForces::new(sys),
            slots: Vec::new(),
            pattern: Pattern::new(0, std::iter::empty()),
            work: Default::default(),
        };
        let len = c.len();
        let mut pos = Vec::new();
        let y = vec![0.0; len];
        c.emit(0.0, &y, 1.0, &mut |i, j, _| pos.push((i, j)));
        c.pattern = Pattern::new(len, [pos.as_slice()]);
        c.slots = pos
            .iter()
            .map(|&(i, j)| c.pattern.slot(i, j).expect("built from these positions"))
            .collect();
        Ok(c)
    }

    fn iq(&self) -> usize {
        self.ne
    }

    fn iv(&self) -> usize {
        self.ne + self.n
    }

    /// Every structural entry of `B - c J` at `(t, y)`, in a fixed order (zeros included).
    fn emit(&self, t: f64, y: &[f64], c: f64, out: &mut dyn FnMut(usize, usize, f64)) {
        let (iq, iv, n) = (self.iq(), self.iv(), self.n);
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            let (_, wx) = mp.voltage(t);
            let p = mp.mx.pole_pairs;
            let w1 = p * y[iv + mp.rotor];
            let rs = mp.mx.r_star(wx, w1);
            for (a, (lrow, rrow)) in mp.mx.l.iter().zip(&rs).enumerate() {
                for (b, (l, r)) in lrow.iter().zip(rrow).enumerate() {
                    out(o + a, o + b, l + c * r);
                }
            }
            // d f_e / d v_rotor = p Jrot L* i, with Jrot = J on the rotor blocks.
            let i = &y[o..o + nm];
            let mut li = vec![0.0; nm];
            mat_mul(&mp.mx.l, i, &mut li);
            let mut g = vec![0.0; nm];
            omega_mul(nm, 0.0, -1.0, &li, &mut g);
            for (a, ga) in g.iter().enumerate() {
                out(o + a, iv + mp.rotor, -c * p * ga);
            }
            let dt = torque_gradient(&mp.mx, i);
            for (a, da) in dt.iter().enumerate() {
                out(iv + mp.rotor, o + a, -c * da);
            }
        }
        for d in 0..n {
            out(iq + d, iq + d, 1.0);
            out(iq + d, iv + d, -c);
        }
        for &(i, j, v) in &self.k.0 {
            out(iv + i, iq + j, c * v);
        }
        for &(i, j, v) in &self.m.0 {
            out(iv + i, iv + j, v);
        }
        for &(i, j, v) in &self.c.0 {
            out(iv + i, iv + j, c * v);
        }
        if !self.loads.is_empty() {
            let v = &y[iv..iv + n];
            let mut q = vec![0.0; n];
            let mut dq = vec![0.0; n];
            self.loads.add(t, v, &mut q, &mut dq);
            for d in self.loads.dofs() {
                out(iv + d, iv + d, -c * dq[d]);
            }
        }
    }

    /// The reference scales of the error test.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// The air-gap torque of each motor.
    pub fn torques(&self, y: &[f64]) -> Vec<f64> {
        self.motors
            .iter()
            .map(|mp| mp.mx.torque(&y[mp.offset..mp.offset + mp.mx.n]))
            .collect()
    }

    pub fn loads(&self) -> &Loads {
        &self.loads
    }
}

/// dM_el/di for `M_el = p Lm (i_mx i_sy - i_my i_sx)`.
pub fn torque_gradient(mx: &MotorMatrices, i: &[f64]) -> Vec<f64> {
    let (mut imx, mut imy) = (0.0, 0.0);
    for b in 0..mx.n / 2 {
        imx += i[2 * b];
        imy += i[2 * b + 1];
    }
    let f = mx.pole_pairs * mx.lm;
    let mut g = vec![0.0; mx.n];
    for b in 0..mx.n / 2 {
        g[2 * b] = f * i[1];
        g[2 * b + 1] = -f * i[0];
    }
    g[0] -= f * imy;
    g[1] += f * imx;
    g
}

/// Reference magnitudes for `atol`: the locked-rotor current and torque of the first motor
/// (its steady state at standstill), and its synchronous speed.
fn reference_scales(motors: &[MotorPart], rtol: f64, atol: f64) -> Scales {
    let mut s = Scales {
        rtol,
        atol,
        current: 1.0,
        speed: 1.0,
        force: 1.0,
    };
    let Some(mp) = motors.first() else { return s };
    let nm = mp.mx.n;
    let at = supply::at(&mp.supply, mp.supply.switch_on.value, &|p| p.value);
    // Steady state in the synchronous frame at standstill: R*(omega_0, 0) i = U.
    let mut a = mp.mx.r_star(at.omega, 0.0);
    let mut b = vec![0.0; nm];
    b[0] = at.voltage;
    if let Some(i) = solve_dense(&mut a, &mut b) {
        s.current = (i[0] * i[0] + i[1] * i[1]).sqrt().max(1e-12);
        s.force = mp.mx.torque(&i).abs().max(1e-12);
    }
    s.speed = (at.omega / mp.mx.pole_pairs).max(1e-12);
    s
}

/// Gaussian elimination with partial pivoting on a small dense system.
pub fn solve_dense(a: &mut [Vec<f64>], b: &mut [f64]) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k] == 0.0 {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (top, below) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for (r, row) in below.iter_mut().enumerate() {
            let f = row[k] / pivot[k];
            for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            b[k + 1 + r] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    Some(x)
}

impl Ode for Coupled {
    fn len(&self) -> usize {
        self.ne + 2 * self.n
    }

    fn params(&self) -> usize {
        self.sens.len()
    }

    fn pattern(&self) -> Pattern {
        self.pattern.clone()
    }

    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) {
        let (iq, iv, n) = (self.iq(), self.iv(), self.n);
        let mut w = self.work.borrow_mut();
        let (li, om, ..) = &mut *w;
        f[iv..].iter_mut().for_each(|v| *v = 0.0);
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            let (u, wx) = mp.voltage(t);
            let w1 = mp.mx.pole_pairs * y[iv + mp.rotor];
            let i = &y[o..o + nm];
            li.resize(nm, 0.0);
            om.resize(nm, 0.0);
            mat_mul(&mp.mx.l, i, li);
            omega_mul(nm, wx, w1, li, om);
            for a in 0..nm {
                let ri: f64 = mp.mx.r[a].iter().zip(i).map(|(r, x)| r * x).sum();
                f[o + a] = -ri - om[a];
            }
            f[o] += u[0];
            f[o + 1] += u[1];
            f[iv + mp.rotor] += mp.mx.torque(i);
        }
        f[iq..iv].copy_from_slice(&y[iv..iv + n]);
        let (q, v) = (&y[iq..iv], &y[iv..iv + n]);
        let fv = &mut f[iv..iv + n];
        self.k.mul_add(-1.0, q, fv);
        self.c.mul_add(-1.0, v, fv);
        if !self.loads.is_empty() {
            let mut dq = vec![0.0; n];
            self.loads.add(t, v, fv, &mut dq);
        }
    }

    fn mass(&self, _y: &[f64], z: &[f64], out: &mut [f64]) {
        let (iq, iv, n) = (self.iq(), self.iv(), self.n);
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            mat_mul(&mp.mx.l, &z[o..o + nm], &mut out[o..o + nm]);
        }
        out[iq..iv].copy_from_slice(&z[iq..iv]);
        out[iv..].iter_mut().for_each(|v| *v = 0.0);
        self.m.mul_add(1.0, &z[iv..iv + n], &mut out[iv..iv + n]);
    }

    fn newton(&mut self, t: f64, y: &[f64], _z: &[f64], c: f64, values: &mut [f64]) {
        values.iter_mut().for_each(|v| *v = 0.0);
        let slots = std::mem::take(&mut self.slots);
        let mut k = 0;
        self.emit(t, y, c, &mut |_, _, v| {
            values[slots[k]] += v;
            k += 1;
        });
        self.slots = slots;
    }

    fn sens_rhs(&mut self, k: usize, t: f64, y: &[f64], z: &[f64], c: f64, out: &mut [f64]) {
        let (iq, iv, n) = (self.iq(), self.iv(), self.n);
        let d = self.sens[k];
        out.iter_mut().for_each(|v| *v = 0.0);
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            let (u, wx) = mp.voltage(t);
            let _ = u;
            let (du, dwx) = mp.voltage_derivative(t, d);
            let w1 = mp.mx.pole_pairs * y[iv + mp.rotor];
            let i = &y[o..o + nm];
            let (dl, dr) = (&mp.mx.dl[d.0], &mp.mx.dr[d.0]);
            // c (dU - dR i - Omega dL i - dOmega/d(omega_x) L i dwx) - dL z
            let mut dli = vec![0.0; nm];
            mat_mul(dl, i, &mut dli);
            let mut om = vec![0.0; nm];
            omega_mul(nm, wx, w1, &dli, &mut om);
            let mut li = vec![0.0; nm];
            mat_mul(&mp.mx.l, i, &mut li);
            let mut jli = vec![0.0; nm];
            omega_mul(nm, dwx, 0.0, &li, &mut jli);
            let mut dlz = vec![0.0; nm];
            mat_mul(dl, &z[o..o + nm], &mut dlz);
            for a in 0..nm {
                let dri: f64 = dr[a].iter().zip(i).map(|(r, x)| r * x).sum();
                out[o + a] = c * (-dri - om[a] - jli[a]) - dlz[a];
            }
            out[o] += c * du[0];
            out[o + 1] += c * du[1];
            // dM_el/db through Lm alone (the currents are states).
            let dlm = mp.mx.dlm[d.0];
            if dlm != 0.0 && mp.mx.lm != 0.0 {
                out[iv + mp.rotor] += c * mp.mx.torque(i) * dlm / mp.mx.lm;
            }
        }
        let (q, v) = (&y[iq..iv], &y[iv..iv + n]);
        let ov = &mut out[iv..iv + n];
        self.dk[k].mul_add(-c, q, ov);
        self.dc[k].mul_add(-c, v, ov);
        self.dm[k].mul_add(-1.0, &z[iv..iv + n], ov);
        if !self.loads.is_empty() {
            let mut dq = vec![0.0; n];
            self.loads.add_design(t, v, d, &mut dq);
            for (o, x) in ov.iter_mut().zip(&dq) {
                *o += c * x;
            }
        }
    }

    fn param_scale(&self, k: usize) -> f64 {
        self.scale_b[k]
    }

    fn norm(&self, y: &[f64], e: &[f64]) -> f64 {
        let (iq, iv, n) = (self.iq(), self.iv(), self.n);
        let s = &self.scales;
        let mut sum = 0.0;
        let mut add = |err: f64, val: f64, reference: f64| {
            let tol = s.rtol * val.abs() + s.atol * reference;
            sum += (err / tol).powi(2);
        };
        for i in 0..iq {
            add(e[i], y[i], s.current);
        }
        for i in iq..iv {
            add(e[i], y[i], 1.0);
        }
        for i in iv..iv + n {
            add(e[i], y[i], s.speed);
        }
        let mut w = self.work.borrow_mut();
        let (_, _, fe, fy, _, round) = &mut *w;
        let mut unused = Vec::new();
        self.forces.largest(&e[iq..iv], fe, &mut unused);
        self.forces.largest(&y[iq..iv], fy, round);
        for ((a, b), r) in fe.iter().zip(fy.iter()).zip(round.iter()) {
            // Forces from absolute coordinates cannot be more accurate than their round-off:
            // the tolerance never goes below it.
            let tol = s.rtol * b + s.atol * s.force + 100.0 * f64::EPSILON * r;
            sum += (a / tol).powi(2);
        }
        let count = self.len() + fe.len();
        (sum / count as f64).sqrt()
    }
}
