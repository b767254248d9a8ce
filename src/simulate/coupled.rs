//! The coupled electromechanical system (3.1), (6.6) as a linearly implicit ODE for the
//! integrator. State `y = [i; q; q']`: the currents of every motor, then the mechanical
//! coordinates and their velocities.
//!
//! ```text
//! L* i' = U(t) - (R + Omega(omega_x, p q'_rotor) L*) i
//! q'    = v
//! M v'  = Q(t, v) + sum M_el e_rotor - C v - K q
//! ```
//!
//! Everything the sensitivities need is exact: dL*/db, dR/db, dM/db, dC/db, dK/db, dQ/db and
//! dU/db from the assembly, and the cross terms (6.12): dM_el/di in the mechanical rows,
//! d(Omega L* i)/d(omega_1) in the electrical ones.

use super::carrier::{self, Carriers};
use super::motor_part::{mat_mul, omega_mul, torque_gradient, MotorPart};
use super::newton::{HasParts, Linearization, Parts, Reduced};
use super::supply;
use super::tolerance::{self, ElementForces, Layout, Scales, Weights};
use crate::assemble::loads::Loads;
use crate::assemble::motor::motor_matrices;
use crate::assemble::{Entries, System};
use crate::linalg::{dense, Triplets};
use crate::model::*;
use crate::ode::{ErrorNorm, Mass, NewtonSystem, Parameters, Rhs, Singular, Tolerances};

/// Scratch vectors, kept between calls so that the hot paths do not allocate.
#[derive(Default)]
struct Work {
    li: Vec<f64>,
    om: Vec<f64>,
    dq: Vec<f64>,
}

pub struct Coupled {
    /// Mechanical coordinates.
    pub n: usize,
    /// Currents, all motors.
    pub ne: usize,
    pub motors: Vec<MotorPart>,
    pub(super) m: Triplets,
    pub(super) k: Triplets,
    pub(super) c: Triplets,
    dm: Vec<Triplets>,
    pub(super) dk: Vec<Triplets>,
    dc: Vec<Triplets>,
    pub(super) loads: Loads,
    /// Whether the loads depend on each sensitivity's design variable.
    loads_depend: Vec<bool>,
    /// The part of M, C, K that turns with planetary carriers.
    pub(super) carriers: Option<Carriers>,
    /// The design variables of the sensitivities, and their nominal magnitudes.
    pub vary: Vec<DesignId>,
    scale_b: Vec<f64>,
    pub scales: Scales,
    /// The absolute part of each state component's tolerance.
    floors: Vec<f64>,
    forces: ElementForces,
    pub(super) newton: Reduced,
    pub(super) linear: Linearization,
    work: std::cell::RefCell<Work>,
}

impl Coupled {
    pub fn new(
        model: &Model,
        sys: &System,
        vary: Vec<DesignId>,
        rtol: f64,
        atol: f64,
    ) -> Result<Coupled, crate::assemble::AssembleError> {
        crate::assemble::constraints::kept_for_simulation(model, &sys.dofs)?;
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
            let nonzero = |m: &Vec<Vec<f64>>| m.iter().flatten().any(|v| *v != 0.0);
            let circuit_depends = (0..nd)
                .map(|d| nonzero(&mx.dl[d]) || nonzero(&mx.dr[d]))
                .collect();
            motors.push(MotorPart {
                circuit_depends,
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
        let carriers = Carriers::new(model, sys.dofs.set, &sys.dofs, &vary)?;
        // With planetary sets, the fixed part of the matrices is assembled without them.
        let without;
        let fixed = if carriers.is_some() {
            let scope = crate::assemble::Scope {
                which: crate::assemble::Which::WithoutPlanetary,
                ..Default::default()
            };
            let angles = vec![0.0; model.planetaries.len()];
            without = crate::assemble::assemble_scoped(model, sys.dofs.set, &angles, scope)?;
            &without
        } else {
            sys
        };
        let pick = |v: &[Entries]| -> Vec<Triplets> {
            vary.iter().map(|d| Triplets::new(&v[d.0].0)).collect()
        };
        let scale_b = vary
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
            m: Triplets::new(&fixed.m.0),
            k: Triplets::new(&fixed.k.0),
            c: Triplets::new(&fixed.c.0),
            dm: pick(&fixed.dm),
            dk: pick(&fixed.dk),
            dc: pick(&fixed.dc),
            loads_depend: vary.iter().map(|d| loads.depends_on(*d)).collect(),
            loads,
            carriers,
            vary,
            scale_b,
            floors: tolerance::floors(&scales, Layout { ne, n }),
            scales,
            forces: ElementForces::new(sys),
            newton: Reduced::default(),
            linear: Linearization::default(),
            work: Default::default(),
        };
        c.newton = Reduced::new(&c.parts(), !c.vary.is_empty());
        Ok(c)
    }

    /// The weights of a sensitivity near `s`, scaled by its parameter's `b`.
    fn sens_weights<'a>(&'a self, s: &'a [f64], b: f64) -> Weights<'a> {
        Weights::Sensitivity {
            scales: &self.scales,
            floors: &self.floors,
            y: s,
            scale: b,
        }
    }

    fn layout(&self) -> Layout {
        Layout {
            ne: self.ne,
            n: self.n,
        }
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

    /// The torsion coordinate of each planetary carrier.
    pub fn carriers_coordinates(&self) -> Option<Vec<usize>> {
        self.carriers.as_ref().map(|c| c.coordinates.clone())
    }

    /// Whether the last Newton matrix was factored by the bordered solve (for tests).
    pub fn bordered_in_use(&self) -> bool {
        self.newton.bordered_in_use()
    }

    /// The reference scales of the error test.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }
}

impl HasParts for Coupled {
    fn parts(&self) -> Parts<'_> {
        Parts {
            ne: self.ne,
            n: self.n,
            motors: &self.motors,
            m: &self.m,
            c: &self.c,
            k: &self.k,
            loads: &self.loads,
            carriers: self.carriers.as_ref(),
        }
    }
}

/// Reference magnitudes for `atol`, from the first motor's steady state at standstill (the
/// locked rotor): its torque, its synchronous speed, and for currents the current error whose
/// air-gap torque there is that torque, `T_lr / |dM_el/di|`. Currents are thus weighed by the
/// torque their error causes, as coordinates are by the elastic forces theirs cause. (The
/// locked-rotor current itself, 140 times larger on the peers' motor, held the currents'
/// sensitivities so loosely that the peak-torque sensitivities were about 1.3 times less
/// accurate than with this reference, at N = 8 and 512 and at the same step count.)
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
    let a = mp.mx.r_star(at.omega, 0.0);
    let mut b = vec![0.0; nm];
    b[0] = at.voltage;
    if let Ok(i) = dense::solve(&a, &b) {
        s.force = mp.mx.torque(&i).abs().max(1e-12);
        let g = torque_gradient(&mp.mx, &i);
        let g = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        s.current = if g > 0.0 {
            s.force / g
        } else {
            (i[0] * i[0] + i[1] * i[1]).sqrt()
        }
        .max(1e-12);
    }
    s.speed = (at.omega / mp.mx.pole_pairs).max(1e-12);
    s
}

impl Rhs for Coupled {
    fn len(&self) -> usize {
        self.ne + 2 * self.n
    }

    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) {
        let (ne, n) = (self.ne, self.n);
        let (iq, iv) = (ne, ne + n);
        let mut w = self.work.borrow_mut();
        let Work { li, om, dq } = &mut *w;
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
        if let Some(cr) = &self.carriers {
            let p = cr.at(q);
            carrier::mul_add(&p.k, -1.0, q, fv);
            carrier::mul_add(&p.c, -1.0, v, fv);
        }
        if !self.loads.is_empty() {
            dq.resize(n, 0.0);
            self.loads.add(t, v, fv, dq);
        }
    }
}

impl Mass for Coupled {
    fn mass(&self, y: &[f64], z: &[f64], out: &mut [f64]) {
        let (iq, iv, n) = (self.ne, self.ne + self.n, self.n);
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            mat_mul(&mp.mx.l, &z[o..o + nm], &mut out[o..o + nm]);
        }
        out[iq..iv].copy_from_slice(&z[iq..iv]);
        out[iv..].iter_mut().for_each(|v| *v = 0.0);
        self.m.mul_add(1.0, &z[iv..iv + n], &mut out[iv..iv + n]);
        if let Some(cr) = &self.carriers {
            let p = cr.at(&y[iq..iv]);
            carrier::mul_add(&p.m, 1.0, &z[iv..iv + n], &mut out[iv..iv + n]);
        }
    }
}

/// The Newton matrix reduced onto the currents and velocities ([`Reduced`]), and exact
/// ([`Linearization`]).
impl NewtonSystem for Coupled {
    fn factor(&mut self, t: f64, y: &[f64], z: &[f64], c: f64) -> Result<(), Singular> {
        let mut newton = std::mem::take(&mut self.newton);
        let r = newton.factor(self, t, y, z, c);
        self.newton = newton;
        r
    }

    fn solve(&mut self, r: &mut [f64]) {
        let mut newton = std::mem::take(&mut self.newton);
        newton.solve(self, r);
        self.newton = newton;
    }

    fn linearize(&mut self, t: f64, y: &[f64], z: &[f64], c: f64) {
        self.linear = Linearization::at(self, t, y, z, c);
    }

    fn exact_mul(&self, x: &[f64], out: &mut [f64]) {
        self.linear.mul(self, x, out);
    }
}

impl Parameters for Coupled {
    fn params(&self) -> usize {
        self.vary.len()
    }

    fn sens_rhs(&mut self, k: usize, t: f64, y: &[f64], z: &[f64], c: f64, out: &mut [f64]) {
        let (iq, iv, n) = (self.ne, self.ne + self.n, self.n);
        let d = self.vary[k];
        out.iter_mut().for_each(|v| *v = 0.0);
        let mut w = self.work.borrow_mut();
        let Work { li, om, .. } = &mut *w;
        for mp in &self.motors {
            let (o, nm) = (mp.offset, mp.mx.n);
            let wx = mp.frame_speed(t);
            let (du, dwx) = mp.voltage_derivative(t, d);
            let w1 = mp.mx.pole_pairs * y[iv + mp.rotor];
            let i = &y[o..o + nm];
            let (dl, dr) = (&mp.mx.dl[d.0], &mp.mx.dr[d.0]);
            li.resize(nm, 0.0);
            om.resize(nm, 0.0);
            // c (dU - dR i - Omega dL i - dOmega/d(omega_x) dwx L i) - dL z; the products
            // are skipped for the designs of the mechanics (all zero: at N = 8 they were a
            // tenth of the run with ten sensitivities).
            if mp.circuit_depends[d.0] {
                mat_mul(dl, i, li);
                omega_mul(nm, wx, w1, li, om);
                for a in 0..nm {
                    let dri: f64 = dr[a].iter().zip(i).map(|(r, x)| r * x).sum();
                    let dlz: f64 = dl[a].iter().zip(&z[o..o + nm]).map(|(l, x)| l * x).sum();
                    out[o + a] = c * (-dri - om[a]) - dlz;
                }
            }
            if dwx != 0.0 {
                mat_mul(&mp.mx.l, i, li);
                omega_mul(nm, dwx, 0.0, li, om);
                for a in 0..nm {
                    out[o + a] -= c * om[a];
                }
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
        if let Some(cr) = &self.carriers {
            let p = cr.at(q);
            carrier::mul_add(&p.dk[d.0], -c, q, ov);
            carrier::mul_add(&p.dc[d.0], -c, v, ov);
            carrier::mul_add(&p.dm[d.0], -1.0, &z[iv..iv + n], ov);
        }
        if self.loads_depend[k] {
            self.loads
                .each_design_derivative(t, v, d, |dof, x| ov[dof] += c * x);
        }
    }

    fn param_scale(&self, k: usize) -> f64 {
        self.scale_b[k]
    }
}

/// The norm of the state and of the element forces its error causes ([`tolerance`]).
impl ErrorNorm for Coupled {
    fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.scales.rtol,
            atol: self.scales.atol,
        }
    }

    fn weights(&self, y: &[f64], w: &mut Vec<f64>) {
        let (l, f) = (self.layout(), &self.forces);
        tolerance::weights(&self.scales, l, f, &self.floors, y, w);
    }

    fn kinematic(&self) -> std::ops::Range<usize> {
        self.ne..self.ne + self.n
    }

    fn norm(&self, w: &[f64], e: &[f64], scale: f64) -> f64 {
        tolerance::norm(self.layout(), &self.forces, Weights::Given(w), e, scale)
    }

    fn norms3(&self, w: &[f64], e: (&[f64], &[f64], &[f64]), scale: [f64; 3]) -> [f64; 3] {
        tolerance::norms3(self.layout(), &self.forces, Weights::Given(w), e, scale)
    }

    fn sens_norm(&self, (s, b): (&[f64], f64), e: &[f64], scale: f64) -> f64 {
        tolerance::norm(
            self.layout(),
            &self.forces,
            self.sens_weights(s, b),
            e,
            scale,
        )
    }

    fn sens_norms3(
        &self,
        (s, b): (&[f64], f64),
        e: (&[f64], &[f64], &[f64]),
        scale: [f64; 3],
    ) -> [f64; 3] {
        tolerance::norms3(
            self.layout(),
            &self.forces,
            self.sens_weights(s, b),
            e,
            scale,
        )
    }
}
