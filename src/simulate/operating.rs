//! The outputs of a simulation at the drive's steady operating point, with their exact
//! derivatives: what a design study constrains as "the steady current" or "the rated slip",
//! found by the steady-start solver without integrating a run-up.

use super::transient::drive_problem;
use super::{steady, SimError};
use crate::model::*;
use crate::ode::Rhs;

/// Each output of the simulation at the operating point: its value and its derivative to
/// each of the simulation's sensitivities.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint {
    pub values: Vec<f64>,
    pub gradients: Vec<Vec<f64>>,
}

/// The steady operating point of `sim`'s drive with the supply as it is once every motor is
/// on (the simulation's start, or the last switch-on if that is later): `sim.outputs` there,
/// and their derivatives to `sim.sensitivities` from the steady solver's own.
pub fn operating_point(model: &Model, sim: &Simulate) -> Result<OperatingPoint, SimError> {
    let vary = sim.vary.clone();
    let (sys, c, probes) = drive_problem(model, sim, vary.clone(), (sim.rtol, sim.atol))?;
    let t0 = model
        .motors
        .iter()
        .map(|m| m.supply.switch_on.value)
        .fold(sim.start, f64::max);
    let y = steady::initial_state(model, &sys, &c, t0).map_err(|e| SimError::Steady(e.0))?;
    let n = c.len();
    let values = probes.iter().map(|p| p.value(&c.motors, &y[..n])).collect();
    let gradients = probes
        .iter()
        .map(|p| {
            vary.iter()
                .enumerate()
                .map(|(k, d)| p.derivative(&c.motors, &y[..n], &y[n * (1 + k)..n * (2 + k)], *d))
                .collect()
        })
        .collect();
    Ok(OperatingPoint { values, gradients })
}
