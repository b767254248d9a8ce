//! A drive that runs away: a rotor far above any synchronous speed its supply reaches. No motor
//! drives its rotor there; a load that drives the train (a negative `torque` of the wrong size,
//! a value in the wrong unit) does, and the run would otherwise go on until its state overflows,
//! its step budget is spent or its Newton matrix turns singular in the motor's currents, each
//! naming a wrong cause.

use super::coupled::Coupled;
use crate::model::{Model, SupplyEvent};
use std::f64::consts::PI;

/// How far above its highest synchronous speed a rotor may turn. A generator driven by its
/// load runs a few per cent above synchronous speed, a flying restart at most near it.
pub const FACTOR: f64 = 10.0;

/// A rotor past its limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Runaway {
    pub t: f64,
    pub motor: String,
    pub node: String,
    /// The rotor's speed, rad/s.
    pub speed: f64,
    /// The highest synchronous speed of its supply, rad/s.
    pub synchronous: f64,
}

/// Each motor's speed limit: `FACTOR` times the mechanical synchronous speed of the highest
/// frequency its supply reaches.
pub struct Guard {
    limits: Vec<f64>,
    nodes: Vec<String>,
}

impl Guard {
    pub fn new(model: &Model, c: &Coupled) -> Guard {
        let limits = c
            .motors
            .iter()
            .map(|m| {
                let s = &m.supply;
                let highest = s
                    .events
                    .iter()
                    .filter_map(|e| match e {
                        SupplyEvent::FrequencyRamp { from, to, .. } => {
                            Some(from.value.abs().max(to.value.abs()))
                        }
                        _ => None,
                    })
                    .fold(s.frequency.value.abs(), f64::max);
                2.0 * PI * highest / m.mx.pole_pairs
            })
            .collect();
        let nodes = model
            .motors
            .iter()
            .map(|m| model.nodes[m.rotor.0].name.clone())
            .collect();
        Guard { limits, nodes }
    }

    /// The first motor whose rotor is past its limit in state `y` at `t`.
    pub fn check(&self, c: &Coupled, t: f64, y: &[f64]) -> Option<Runaway> {
        let speeds = c.ne + c.n;
        c.motors
            .iter()
            .zip(&self.limits)
            .zip(&self.nodes)
            .find_map(|((m, &sync), node)| {
                let speed = y[speeds + m.rotor];
                (sync > 0.0 && speed.abs() > FACTOR * sync).then(|| Runaway {
                    t,
                    motor: m.name.clone(),
                    node: node.clone(),
                    speed,
                    synchronous: sync,
                })
            })
    }
}
