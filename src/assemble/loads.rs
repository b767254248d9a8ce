//! The load vector Q(t, q'): the torques of `load` blocks on their nodes' torsion coordinates,
//! with the exact derivatives dQ/dq' (the integrator's Jacobian) and dQ/db (the sensitivities'
//! right-hand side). Loads brake: constant, tabulated and absolute-step torques act against the
//! node's driven sense, a fan opposes the actual rotation.

use super::{AssembleError, DofMap};
use crate::ad::{Dual, Dual2, Scalar};
use crate::model::*;

/// One load, on one coordinate.
#[derive(Clone, Debug)]
struct Term {
    dof: usize,
    load: Load,
}

/// The loads of a model in one DOF set.
#[derive(Clone, Debug, Default)]
pub struct Loads {
    terms: Vec<Term>,
    /// The coordinates loads act on, each once: two loads on one node share its Jacobian
    /// entry, which must hold their sum, not be emitted twice.
    dofs: Vec<usize>,
}

/// `w |w|`, the fan's law, odd in w.
fn signed_square<T: Scalar>(w: T) -> T {
    if w.value() < 0.0 {
        -(w * w)
    } else {
        w * w
    }
}

/// Linear between the points, constant outside.
fn interpolate<T: Scalar>(points: &[(T, T)], x: T) -> T {
    let (first, last) = (points[0], points[points.len() - 1]);
    if x.value() <= first.0.value() {
        return first.1;
    }
    if x.value() >= last.0.value() {
        return last.1;
    }
    let k = points
        .windows(2)
        .position(|w| x.value() < w[1].0.value())
        .unwrap_or(points.len() - 2);
    let ((x0, y0), (x1, y1)) = (points[k], points[k + 1]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// The torque a load puts on its coordinate at time `t` and speed `w`; `val` reads a
/// parameter (as a plain value or seeded with a derivative).
fn torque<T: Scalar>(load: &Load, t: f64, w: T, val: &dyn Fn(&Param) -> T) -> T {
    let d = T::cst(load.direction.sign());
    let mut factor = T::cst(1.0);
    let mut extra = T::default();
    for step in &load.steps {
        match step {
            LoadStep::Relative { time, change } if t >= time.value => factor += val(change),
            LoadStep::Absolute { time, torque } if t >= time.value => extra += val(torque),
            _ => {}
        }
    }
    let mut braking = load.torque.as_ref().map_or(T::default(), val);
    if !load.table.is_empty() {
        let pts: Vec<(T, T)> = load.table.iter().map(|(s, q)| (val(s), val(q))).collect();
        braking += interpolate(&pts, d * w);
    }
    let mut q = -(factor * d * braking) - d * extra;
    if let Some(fan) = &load.fan {
        let wn = val(&fan.speed);
        q -= factor * val(&fan.torque) * signed_square(w) / (wn * wn);
    }
    q
}

impl Loads {
    /// The loads of `model` on the coordinates of `dofs`. A load needs its node's torsion
    /// coordinate, which every DOF set keeps.
    pub fn new(model: &Model, dofs: &DofMap) -> Result<Loads, AssembleError> {
        let mut terms = Vec::new();
        for l in &model.loads {
            let dof = dofs
                .get(l.node, Axis::Torsion)
                .ok_or_else(|| AssembleError::NotYet {
                    what: format!("load `{}` on a node without a torsion coordinate", l.name),
                })?;
            terms.push(Term {
                dof,
                load: l.clone(),
            });
        }
        let mut dofs: Vec<usize> = terms.iter().map(|x| x.dof).collect();
        dofs.sort_unstable();
        dofs.dedup();
        Ok(Loads { terms, dofs })
    }

    /// The times at which a step changes a load: the integrator stops and restarts there.
    pub fn events(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self
            .terms
            .iter()
            .flat_map(|x| x.load.steps.iter())
            .map(|s| match s {
                LoadStep::Relative { time, .. } | LoadStep::Absolute { time, .. } => time.value,
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        t
    }

    /// The event times that depend on a design variable (their sensitivities would need
    /// jump conditions, which the integrator does not apply).
    pub fn designed_events(&self) -> Vec<String> {
        let mut out = Vec::new();
        for x in &self.terms {
            for s in &x.load.steps {
                let (LoadStep::Relative { time, .. } | LoadStep::Absolute { time, .. }) = s;
                if !time.grad.is_empty() {
                    out.push(format!("the time of a step of load `{}`", x.load.name));
                }
            }
        }
        out
    }

    /// `q[dof] += Q` and `dq_dv[dof] += dQ/dq'` at time `t` and speeds `v`.
    pub fn add(&self, t: f64, v: &[f64], q: &mut [f64], dq_dv: &mut [f64]) {
        for x in &self.terms {
            let w = Dual::new(v[x.dof], 1.0);
            let r = torque(&x.load, t, w, &|p| Dual::cst(p.value));
            q[x.dof] += r.re;
            dq_dv[x.dof] += r.eps;
        }
    }

    /// `f(dof, sum of part(load, speed))` over the loads on each coordinate of
    /// [`Loads::dofs`], in order: a derivative per coordinate without a state-length vector.
    fn each_summed(
        &self,
        v: &[f64],
        part: impl Fn(&Load, f64) -> f64,
        mut f: impl FnMut(usize, f64),
    ) {
        for &dof in &self.dofs {
            let on = self.terms.iter().filter(|x| x.dof == dof);
            f(dof, on.fold(0.0, |s, x| s + part(&x.load, v[dof])));
        }
    }

    /// `f(dof, dQ_dof/dq'_dof)` for each coordinate of [`Loads::dofs`] in order, the loads on
    /// one coordinate summed.
    pub fn each_speed_derivative(&self, t: f64, v: &[f64], f: impl FnMut(usize, f64)) {
        let part = |l: &Load, w: f64| torque(l, t, Dual::new(w, 1.0), &|p| Dual::cst(p.value)).eps;
        self.each_summed(v, part, f);
    }

    /// `f(dof, dQ_dof/db)` for design variable `d` at fixed speeds, for each coordinate of
    /// [`Loads::dofs`] in order, the loads on one coordinate summed.
    pub fn each_design_derivative(
        &self,
        t: f64,
        v: &[f64],
        d: DesignId,
        f: impl FnMut(usize, f64),
    ) {
        let seed = |p: &Param| Dual::new(p.value, p.derivative(d));
        let part = |l: &Load, w: f64| torque(l, t, Dual::cst(w), &seed).eps;
        self.each_summed(v, part, f);
    }

    /// `f(dof, d(dQ/dq')/db)` for design `d` with the speeds moving at `dv` (the total rate of
    /// the Jacobian's entry, by hyper-dual numbers), per coordinate of [`Loads::dofs`] in order.
    pub fn each_speed_derivative_rate(
        &self,
        t: f64,
        (v, dv): (&[f64], &[f64]),
        d: DesignId,
        mut f: impl FnMut(usize, f64),
    ) {
        let seed = |p: &Param| Dual2::new(p.value, 0.0, p.derivative(d));
        for &dof in &self.dofs {
            let w = Dual2::new(v[dof], 1.0, dv[dof]);
            let on = self.terms.iter().filter(|x| x.dof == dof);
            f(
                dof,
                on.fold(0.0, |s, x| s + torque(&x.load, t, w, &seed).ab),
            );
        }
    }

    /// Whether any load's torque depends on design variable `d`: most designs are not the
    /// loads', and their zero derivative cost a dual evaluation per load, sensitivity and step.
    pub fn depends_on(&self, d: DesignId) -> bool {
        let on = |p: &Param| p.derivative(d) != 0.0;
        self.terms.iter().any(|x| {
            let l = &x.load;
            l.torque.as_ref().is_some_and(on)
                || l.fan
                    .as_ref()
                    .is_some_and(|f| on(&f.torque) || on(&f.speed))
                || l.table.iter().any(|(s, q)| on(s) || on(q))
                || l.steps.iter().any(|s| match s {
                    LoadStep::Relative { change: p, .. } | LoadStep::Absolute { torque: p, .. } => {
                        on(p)
                    }
                })
        })
    }

    /// `out[dof] += dQ/db` for design variable `d`, at fixed speeds.
    pub fn add_design(&self, t: f64, v: &[f64], d: DesignId, out: &mut [f64]) {
        self.each_design_derivative(t, v, d, |dof, x| out[dof] += x);
    }

    /// The coordinates loads act on, sorted, each once (the Jacobian's pattern).
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(v: f64) -> Param {
        Param::constant(v)
    }

    fn load(direction: Sense) -> Load {
        Load {
            name: "l".into(),
            node: NodeId(0),
            direction,
            torque: Some(p(100.0)),
            fan: Some(Fan {
                torque: p(1000.0),
                speed: p(10.0),
            }),
            table: vec![(p(0.0), p(0.0)), (p(20.0), p(40.0))],
            steps: vec![
                LoadStep::Relative {
                    time: p(1.0),
                    change: p(0.5),
                },
                LoadStep::Absolute {
                    time: p(2.0),
                    torque: p(7.0),
                },
            ],
        }
    }

    #[test]
    fn torque_follows_its_laws() {
        let v = |p: &Param| p.value;
        let l = load(Sense::Negative);
        // Turning negative at 5 rad/s, before any step: brakes with +100 +10 (table) and the fan
        // opposes the rotation: +1000 * 0.25.
        assert!((torque(&l, 0.0, -5.0, &v) - (110.0 + 250.0)).abs() < 1e-12);
        // After the relative step the whole load is 1.5 times; after the absolute one, +7.
        assert!((torque(&l, 1.5, -5.0, &v) - 1.5 * 360.0).abs() < 1e-12);
        assert!((torque(&l, 2.5, -5.0, &v) - (1.5 * 360.0 + 7.0)).abs() < 1e-12);
        // Beyond the table's last point, its torque holds.
        assert!((torque(&l, 0.0, -30.0, &v) - (140.0 + 9000.0)).abs() < 1e-9);
    }

    #[test]
    fn derivatives_match_central_differences() {
        let l = load(Sense::Positive);
        let v = |p: &Param| p.value;
        for w in [-12.0, 3.0, 15.0, 25.0] {
            let exact = torque(&l, 1.5, Dual::new(w, 1.0), &|p| Dual::cst(p.value)).eps;
            let h = 1e-6;
            let fd = (torque(&l, 1.5, w + h, &v) - torque(&l, 1.5, w - h, &v)) / (2.0 * h);
            assert!(
                (exact - fd).abs() < 1e-6 * fd.abs().max(1.0),
                "{exact} vs {fd}"
            );
        }
    }
}
