//! Output quantities from the state: `P(y, b)`, evaluated once with plain numbers for the
//! value and once per design variable with dual numbers seeded by the state's sensitivity and
//! the parameters' derivatives, which gives `dP/db = dP/dy s + dP/db` exactly.
//!
//! Element forces are the elastic forces `k Delta q` of the paper's (2.1): a spring's torque
//! is `k (phi_a - phi_b)`, positive when it carries torque from `a` to `b` while motoring; a
//! mesh's force is `k_z` times the deflection along the line of action. A current is the RMS
//! line current, `|i| / sqrt(3)` of the power-invariant space vector.

use super::motor_part::MotorPart;
use crate::ad::{Dual, Scalar};
use crate::assemble::{Coordinate, DofMap, MeshGeometry};
use crate::model::*;
use std::f64::consts::PI;

/// A coordinate in the state: one entry, or the combination of entries a rigid mesh made
/// of an eliminated coordinate (its coefficients with their design derivatives).
enum At {
    One(usize),
    Sum(Vec<(usize, Param)>),
}

impl At {
    fn new(c: Coordinate, offset: usize) -> At {
        match c {
            Coordinate::Kept(i) => At::One(offset + i),
            Coordinate::Combination(terms) => {
                At::Sum(terms.into_iter().map(|(i, c)| (offset + i, c)).collect())
            }
        }
    }

    fn read<T: Scalar>(&self, y: &dyn Fn(usize) -> T, p: &dyn Fn(&Param) -> T) -> T {
        match self {
            At::One(i) => y(*i),
            At::Sum(terms) => {
                let mut sum = T::default();
                for (i, c) in terms {
                    sum += p(c) * y(*i);
                }
                sum
            }
        }
    }
}

enum Formula {
    /// `k (x_a - x_b)` over one axis of two nodes (b may be ground).
    Spring {
        k: Param,
        a: Option<At>,
        b: Option<At>,
    },
    /// `k w . q` over two nodes' coordinates.
    Line {
        k: Param,
        geometry: MeshGeometry,
        map: Vec<Option<At>>,
    },
    /// The radial force of a bearing: `k |(x_a - x_b, y_a - y_b)|`.
    Radial {
        k: [Param; 2],
        a: [Option<At>; 2],
        b: [Option<At>; 2],
    },
    /// A coordinate's displacement or velocity.
    State(At),
    /// The air-gap torque of motor `i`.
    Torque(usize),
    /// The RMS line current of one circuit of motor `i`.
    Current { motor: usize, circuit: usize },
}

pub struct Probe {
    pub label: String,
    pub unit: &'static str,
    formula: Formula,
}

/// Why an output cannot be computed in this DOF set.
#[derive(Clone, Debug, PartialEq)]
pub struct Unsupported(pub String);

pub fn probes(
    model: &Model,
    dofs: &DofMap,
    motors: &[MotorPart],
    outputs: &[Output],
    offsets: (usize, usize),
) -> Result<Vec<Probe>, Unsupported> {
    let (iq, iv) = offsets;
    let dof = |n: NodeId, ax: Axis| dofs.coordinate(n, ax).map(|c| At::new(c, iq));
    let need = |d: Option<At>, what: &str| {
        d.ok_or_else(|| Unsupported(format!("{what}: the DOF set has no such coordinate")))
    };
    let mut out = Vec::new();
    for o in outputs {
        let (formula, unit) = match &o.quantity {
            Quantity::SpringTorque(i) => {
                let s = &model.springs[i.0];
                if s.orientation.is_some() || s.offset_a.is_some() || s.offset_b.is_some() {
                    return Err(Unsupported(format!(
                        "{}: the torque of a spring with offsets or an orientation",
                        o.label
                    )));
                }
                let k = s.stiffness[Axis::Torsion.index()]
                    .clone()
                    .unwrap_or(Param::constant(0.0));
                let a = dof(s.a, Axis::Torsion);
                let b = s.b.and_then(|b| dof(b, Axis::Torsion));
                (Formula::Spring { k, a, b }, "N*m")
            }
            Quantity::ShaftTorque { shaft, element } => {
                let s = &model.shafts[shaft.0];
                let (na, nb) = (s.nodes[element - 1], s.nodes[*element]);
                // G J / (L / n) as a parameter expression is built at evaluation time.
                let k = shaft_torsion(s);
                let a = dof(na, Axis::Torsion);
                let b = dof(nb, Axis::Torsion);
                (Formula::Spring { k, a, b }, "N*m")
            }
            Quantity::MotorTorque(i) => (Formula::Torque(i.0), "N*m"),
            Quantity::MeshForce(i) => {
                let me = &model.meshes[i.0];
                if me.rigid {
                    return Err(Unsupported(format!(
                        "{}: the force of rigid mesh `{}` (the constraint's force)",
                        o.label, me.name
                    )));
                }
                let (ga, gb) = (&model.gears[me.a.0], &model.gears[me.b.0]);
                // `w` runs over both nodes' six coordinates in axis order.
                let map: Vec<Option<At>> = [ga.node, gb.node]
                    .into_iter()
                    .flat_map(|n| Axis::ALL.map(|ax| dof(n, ax)))
                    .collect();
                let geometry = MeshGeometry::new(model, me);
                (
                    Formula::Line {
                        k: me.stiffness.clone(),
                        geometry,
                        map,
                    },
                    "N",
                )
            }
            Quantity::SpringForce { spring, axis } => {
                let s = &model.springs[spring.0];
                if s.orientation.is_some() || s.offset_a.is_some() || s.offset_b.is_some() {
                    return Err(Unsupported(format!(
                        "{}: the force of a spring with offsets or an orientation",
                        o.label
                    )));
                }
                let kk = |ax: Axis| {
                    s.stiffness[ax.index()]
                        .clone()
                        .unwrap_or(Param::constant(0.0))
                };
                match axis {
                    Some(ax) => {
                        let a = Some(need(dof(s.a, *ax), &o.label)?);
                        let b = s.b.and_then(|b| dof(b, *ax));
                        (Formula::Spring { k: kk(*ax), a, b }, "N")
                    }
                    None => {
                        let axes = [Axis::LateralY, Axis::LateralZ];
                        let a = [
                            Some(need(dof(s.a, axes[0]), &o.label)?),
                            Some(need(dof(s.a, axes[1]), &o.label)?),
                        ];
                        let b = [
                            s.b.and_then(|b| dof(b, axes[0])),
                            s.b.and_then(|b| dof(b, axes[1])),
                        ];
                        (
                            Formula::Radial {
                                k: [kk(axes[0]), kk(axes[1])],
                                a,
                                b,
                            },
                            "N",
                        )
                    }
                }
            }
            Quantity::Displacement { spring, axis } => {
                let s = &model.springs[spring.0];
                let a = Some(need(dof(s.a, *axis), &o.label)?);
                let b = s.b.and_then(|b| dof(b, *axis));
                let unit = if matches!(axis, Axis::Torsion | Axis::TiltY | Axis::TiltZ) {
                    "rad"
                } else {
                    "m"
                };
                (
                    Formula::Spring {
                        k: Param::constant(1.0),
                        a,
                        b,
                    },
                    unit,
                )
            }
            Quantity::Speed(n) => {
                let c = dofs.coordinate(*n, Axis::Torsion).map(|c| At::new(c, iv));
                (Formula::State(need(c, &o.label)?), "rad/s")
            }
            Quantity::Angle(n) => {
                let d = need(dof(*n, Axis::Torsion), &o.label)?;
                (Formula::State(d), "rad")
            }
            Quantity::Current { motor, circuit } => {
                let c = match circuit {
                    Circuit::Stator => 0,
                    Circuit::Rotor => 1,
                    Circuit::Operating => 2,
                };
                if 2 * c >= motors[motor.0].mx.n {
                    return Err(Unsupported(format!("{}: a single-cage motor", o.label)));
                }
                (
                    Formula::Current {
                        motor: motor.0,
                        circuit: c,
                    },
                    "A",
                )
            }
        };
        out.push(Probe {
            label: o.label.clone(),
            unit,
            formula,
        });
    }
    Ok(out)
}

/// `G J n / L` of one element of a shaft, as a parameter with its derivatives.
fn shaft_torsion(s: &Shaft) -> Param {
    let f = |p: &[Dual]| {
        let (g, d, di, l) = (p[0], p[1], p[2], p[3]);
        g * Dual::cst(PI / 32.0) * (d.powi(4) - di.powi(4)) * Dual::cst(s.elements as f64) / l
    };
    let ps = [
        &s.material.g,
        &s.outer_diameter,
        &s.inner_diameter,
        &s.length,
    ];
    let value = f(&ps.map(|p| Dual::cst(p.value))).re;
    let mut ids: Vec<DesignId> = ps.iter().flat_map(|p| p.grad.iter().map(|g| g.0)).collect();
    ids.sort();
    ids.dedup();
    let grad = ids
        .into_iter()
        .map(|d| (d, f(&ps.map(|p| Dual::new(p.value, p.derivative(d)))).eps))
        .collect();
    Param { value, grad }
}

impl Probe {
    fn eval<T: Scalar>(
        &self,
        motors: &[MotorPart],
        y: &dyn Fn(usize) -> T,
        p: &dyn Fn(&Param) -> T,
        lm: &dyn Fn(&MotorPart) -> T,
    ) -> T {
        let at = |i: &Option<At>| i.as_ref().map_or(T::default(), |a| a.read(y, p));
        match &self.formula {
            Formula::Spring { k, a, b } => p(k) * (at(a) - at(b)),
            Formula::Line { k, geometry, map } => {
                let gp: Vec<T> = geometry.params().iter().map(|x| p(x)).collect();
                let w = geometry.line(&gp);
                let mut d = T::default();
                for (wi, m) in w.iter().zip(map) {
                    d += *wi * at(m);
                }
                p(k) * d
            }
            Formula::Radial { k, a, b } => {
                let fy = p(&k[0]) * (at(&a[0]) - at(&b[0]));
                let fz = p(&k[1]) * (at(&a[1]) - at(&b[1]));
                (fy * fy + fz * fz).sqrt()
            }
            Formula::State(i) => i.read(y, p),
            Formula::Torque(m) => {
                let mp = &motors[*m];
                let (mut mx, mut my) = (T::default(), T::default());
                for b in 0..mp.mx.n / 2 {
                    mx += y(mp.offset + 2 * b);
                    my += y(mp.offset + 2 * b + 1);
                }
                let (isx, isy) = (y(mp.offset), y(mp.offset + 1));
                T::cst(mp.mx.pole_pairs) * lm(mp) * (mx * isy - my * isx)
            }
            Formula::Current { motor, circuit } => {
                let mp = &motors[*motor];
                let (x, z) = (y(mp.offset + 2 * circuit), y(mp.offset + 2 * circuit + 1));
                (x * x + z * z).sqrt() / T::cst(3f64.sqrt())
            }
        }
    }

    pub fn value(&self, motors: &[MotorPart], y: &[f64]) -> f64 {
        self.eval(motors, &|i| y[i], &|p| p.value, &|m| m.mx.lm)
    }

    /// `dP/dt` from the state `y` and its derivative `yp`.
    pub fn rate(&self, motors: &[MotorPart], y: &[f64], yp: &[f64]) -> f64 {
        self.eval(
            motors,
            &|i| Dual::new(y[i], yp[i]),
            &|p| Dual::cst(p.value),
            &|m| Dual::cst(m.mx.lm),
        )
        .eps
    }

    /// `dP/db` for design variable `d`, from the state `y` and its sensitivity `s`.
    pub fn derivative(&self, motors: &[MotorPart], y: &[f64], s: &[f64], d: DesignId) -> f64 {
        self.eval(
            motors,
            &|i| Dual::new(y[i], s[i]),
            &|p| Dual::new(p.value, p.derivative(d)),
            &|m| Dual::new(m.mx.lm, m.mx.dlm[d.0]),
        )
        .eps
    }
}
