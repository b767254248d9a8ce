//! The coupled system linearized at its steady operating point: `B x' = f(x)` gives
//! `B dx' = J dx` with `J = df/dx`, both dense, in the frame that turns with each motor's
//! supply (where the currents of the operating point are constant).
//!
//! `J` comes from the integrator's own exact Newton matrix `N = B - c J` (`c = 1`) and the
//! system's mass product: `J x = B x - N x` column by column, so the linearization is the
//! one the transient integrates, with no differences taken.

use super::LinearError;
use crate::assemble::{self, System};
use crate::model::*;
use crate::ode::{Mass, NewtonSystem, Rhs};
use crate::simulate::coupled::Coupled;
use crate::simulate::steady;

/// The steady solve's tolerances: tight, so Newton runs to its round-off floor.
const TOLERANCE: f64 = 1e-10;

/// Whether the motors' electromagnetic coupling to the mechanics is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    Full,
    /// The cross terms `d f_e / d v_rotor` and `d M_el / d i` set to zero: the mechanics and
    /// the circuits side by side, each with its own eigenvalues.
    Removed,
}

/// The drive's coupled problem at its operating point.
pub struct Point {
    pub sys: System,
    pub cs: Coupled,
    /// When the operating point is taken: the last switch-on (or 0).
    pub t: f64,
    /// `[x; dx/db_1; ..]`, one block per design variable of the model.
    pub y: Vec<f64>,
}

impl Point {
    pub fn states(&self) -> usize {
        self.cs.len()
    }

    /// The operating point `x = [i; q; v]`.
    pub fn x(&self) -> &[f64] {
        &self.y[..self.states()]
    }

    /// `dx/db` for design variable `d`.
    pub fn dx(&self, d: DesignId) -> &[f64] {
        let n = self.states();
        &self.y[n * (1 + d.0)..n * (2 + d.0)]
    }
}

/// The steady operating point of `model` in `set`, every motor in its supply's frame, with
/// its derivatives to every design variable.
pub fn operating_point(model: &Model, set: DofSet) -> Result<Point, LinearError> {
    if model.motors.is_empty() {
        return Err(LinearError::NoMotor);
    }
    let mut sync = model.clone();
    for m in &mut sync.motors {
        m.frame = Frame::Synchronous;
    }
    let sys = assemble::assemble(&sync, set)?;
    let designs = (0..model.designs.len()).map(DesignId).collect();
    let cs = Coupled::new(&sync, &sys, designs, TOLERANCE, TOLERANCE)?;
    let t = model
        .motors
        .iter()
        .map(|m| m.supply.switch_on.value)
        .fold(0.0, f64::max);
    let y = steady::initial_state(&sync, &sys, &cs, t)
        .map_err(|e| LinearError::NoOperatingPoint(e.0))?;
    Ok(Point { sys, cs, t, y })
}

/// Dense `J` and `B` (row-major, `len x len`) at the operating point.
pub fn linearized(p: &mut Point, coupling: Coupling) -> (Vec<f64>, Vec<f64>) {
    let (ne, n, len) = (p.cs.ne, p.cs.n, p.states());
    let x = p.x().to_vec();
    // The state's rate there: constant currents and speeds, the coordinates turning.
    let mut z = vec![0.0; len];
    z[ne..ne + n].copy_from_slice(&x[ne + n..]);
    p.cs.linearize(p.t, &x, &z, 1.0);
    let (mut j, mut b) = (vec![0.0; len * len], vec![0.0; len * len]);
    let (mut e, mut nx, mut bx) = (vec![0.0; len], vec![0.0; len], vec![0.0; len]);
    for k in 0..len {
        e[k] = 1.0;
        p.cs.exact_mul(&e, &mut nx);
        p.cs.mass(&x, &e, &mut bx);
        for r in 0..len {
            j[r * len + k] = bx[r] - nx[r];
            b[r * len + k] = bx[r];
        }
        e[k] = 0.0;
    }
    if coupling == Coupling::Removed {
        let iv = ne + n;
        for mp in &p.cs.motors {
            let rotor = iv + mp.rotor;
            for a in mp.offset..mp.offset + mp.mx.n {
                j[a * len + rotor] = 0.0;
                j[rotor * len + a] = 0.0;
            }
        }
    }
    (j, b)
}
