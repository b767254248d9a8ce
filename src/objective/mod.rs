//! Objectives and the sensitivity study of the paper's Figs. 12, 15: per output (pair) the
//! largest local maxima of `psi = P^2` in a time window (`peaks.rs`), or the integral of `P^2`
//! over it (`integral.rs`), each with `dpsi/db` from the run's sensitivities; outputs of
//! different units made dimensionless by references (`normalize.rs`); what an optimization
//! fixes at its start (`start.rs`); the study (`study.rs`) and the record of its
//! re-simulations (`actual.rs`).

mod actual;
mod integral;
mod normalize;
mod peaks;
mod start;
mod study;

pub use actual::{Actual, Comparison, Flag, Resimulation};
pub use integral::integral_of_squares;
pub use normalize::{references, zero_reference};
pub use start::{start_point, StartPoint, ZeroOutput};
pub use study::{sensitivity_study, Study};

use crate::model::*;
use crate::simulate::Run;

/// One value of an objective: a peak of one output, or its integral over the window.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ObjectiveValue {
    /// The pair's label, such as `torque(safety)`.
    pub label: String,
    /// The output's unit.
    pub unit: String,
    /// Peaks: 1 for the pair's largest in the window, 2 for the next...; an integral: 1.
    pub rank: usize,
    /// Peaks: the time of the peak; an integral: the window's end.
    pub t: f64,
    /// Peaks: P at the peak (signed); an integral: the root mean square of P over the
    /// window. In the output's unit, never normalized.
    pub value: f64,
    /// What the min-max works on: `P^2` at the peak or the integral of `P^2` over the window,
    /// divided by the reference squared when normalized.
    pub psi: f64,
    /// `dpsi/db` for each varied design variable.
    pub gradient: Vec<f64>,
    pub kind: Measure,
    pub window: (f64, f64),
    /// The unit of `psi`: `(N*m)^2`, `(N*m)^2*s`; `1` or `s` when normalized.
    pub psi_unit: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normalized: Option<Normalized>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    Peak,
    Integral,
}

/// The reference a value's `psi` was divided by (squared).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Normalized {
    /// In the output's unit.
    pub reference: f64,
    /// `start`: the output's largest |P| in the window at the start point; `declared`: the
    /// block's `normalize = [...]`.
    pub by: NormalizedBy,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalizedBy {
    Start,
    Declared,
}

impl ObjectiveValue {
    /// `torque(safety) #2`, or `integral of torque(safety)^2`.
    pub fn name(&self) -> String {
        match self.kind {
            Measure::Peak => format!("{} #{}", self.label, self.rank),
            Measure::Integral => format!("integral of {}^2", self.label),
        }
    }
}

/// Simulation `sim` set up for `objective`: every pair among its outputs, sensitivities to
/// `vary`. Also gives each pair's output index.
pub fn simulation_for(
    sim: &Simulate,
    objective: &Objective,
    vary: &[DesignId],
) -> (Simulate, Vec<usize>) {
    let mut s = sim.clone();
    let index = objective
        .pairs
        .iter()
        .map(|p| match s.outputs.iter().position(|o| o == p) {
            Some(i) => i,
            None => {
                s.outputs.push(p.clone());
                s.outputs.len() - 1
            }
        })
        .collect();
    s.vary = vary.to_vec();
    (s, index)
}

/// The objective's values in `run`, per pair in the objective's order (`index`: the pairs'
/// outputs): its peaks, largest first, or its integral. With `references` (one per pair, from
/// [`references`]) each `psi` and its gradient are divided by the reference squared; the
/// references are constants (fixed at the start of a study), so they add no derivative.
pub fn values(
    run: &Run,
    objective: &Objective,
    index: &[usize],
    references: Option<&[f64]>,
) -> Vec<ObjectiveValue> {
    let mut out = Vec::new();
    for (k, &o) in index.iter().enumerate() {
        let mut found = match objective.kind {
            ObjectiveKind::Peaks { count, separation } => {
                peaks::of(run, o, count, separation, objective.window)
            }
            ObjectiveKind::Integral => vec![integral::of(run, o, objective.window)],
        };
        if let Some(r) = references.map(|r| r[k]) {
            let by = match objective.normalize {
                Normalize::References(_) => NormalizedBy::Declared,
                _ => NormalizedBy::Start,
            };
            found.iter_mut().for_each(|v| normalize::apply(v, r, by));
        }
        out.extend(found);
    }
    out
}

/// The largest value as an engineer reads it: |P| of the largest peak (relative to its
/// reference when normalized), or the largest integral itself.
pub fn shown(kind: &ObjectiveKind, worst_psi: f64) -> f64 {
    match kind {
        ObjectiveKind::Peaks { .. } => worst_psi.max(0.0).sqrt(),
        ObjectiveKind::Integral => worst_psi,
    }
}

/// `unit^2`, bracketed when the unit is a product or quotient: `(N*m)^2`, `A^2`.
fn squared_unit(unit: &str) -> String {
    if unit.contains(['*', '/']) {
        format!("({unit})^2")
    } else {
        format!("{unit}^2")
    }
}
