//! Peak objectives (MODEL.md section 6) and the sensitivity study of the paper's Figs. 12, 15:
//! the `count` largest local maxima of `psi = P^2` of each pair in a time window, found again
//! in every run, with `dpsi/db` from the run's sensitivities.

use crate::model::*;
use crate::simulate::{self, Run, SimError};

/// One peak of an objective.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ObjectivePeak {
    /// The pair's label, such as `torque(safety)`.
    pub label: String,
    pub unit: String,
    /// 1 for the pair's largest peak in the window, 2 for the next...
    pub rank: usize,
    pub t: f64,
    /// P at the peak (signed).
    pub value: f64,
    /// `psi = P^2`.
    pub psi: f64,
    /// `dpsi/db` for each varied design variable.
    pub gradient: Vec<f64>,
}

/// Simulation `sim` set up for `objective`: every pair among its outputs, sensitivities to
/// `vary`. Also gives each pair's output index.
pub fn simulation_for(
    sim: &Simulate,
    objective: &PeakObjective,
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
    s.sensitivities = vary.to_vec();
    (s, index)
}

/// The objective's peaks in `run`: per pair (in the objective's order) its `count` largest
/// local maxima of P^2 inside the window, largest first.
pub fn peaks(run: &Run, objective: &PeakObjective, index: &[usize]) -> Vec<ObjectivePeak> {
    let mut out = Vec::new();
    for &o in index {
        let series = &run.outputs[o];
        let found = simulate::peaks::largest(&run.peaks[o], objective.count, objective.window);
        for (rank, p) in found.into_iter().enumerate() {
            out.push(ObjectivePeak {
                label: series.label.clone(),
                unit: series.unit.clone(),
                rank: rank + 1,
                t: p.t,
                value: p.value,
                psi: p.value * p.value,
                gradient: p.gradient,
            });
        }
    }
    out
}

/// The sensitivity study of one `sensitivity` block.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Study {
    pub name: String,
    pub simulation: String,
    /// The varied design variables: name, value, SI unit.
    pub designs: Vec<(String, f64, String)>,
    pub peaks: Vec<ObjectivePeak>,
    /// `(b / psi) dpsi/db`, per peak and design variable.
    pub relative: Vec<Vec<f64>>,
    /// The relative parameter increase of `predicted` (0.1 = +10 %).
    pub increase: f64,
    /// The predicted relative change of each peak |P| when one variable grows by `increase`,
    /// to first order: `0.5 (b / psi) dpsi/db increase`.
    pub predicted: Vec<Vec<f64>>,
    /// The actual changes from one re-simulation per variable, when asked for
    /// (`study_check::check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actual: Option<crate::study_check::Actual>,
}

/// Runs the simulation of sensitivity block `block` and evaluates its study.
pub fn sensitivity_study(
    model: &Model,
    block: &Sensitivity,
    progress: &mut dyn FnMut(f64),
) -> Result<Study, SimError> {
    let Analysis::Simulate(sim) = &model.analyses[block.simulation] else {
        unreachable!("the elaborator points a sensitivity block at a simulate block")
    };
    let (sim, index) = simulation_for(sim, &block.objective, &block.vary);
    let run = simulate::simulate_with(model, &sim, &Default::default(), progress)?;
    let peaks = peaks(&run, &block.objective, &index);
    let values: Vec<f64> = block
        .vary
        .iter()
        .map(|d| model.designs[d.0].nominal)
        .collect();
    let relative: Vec<Vec<f64>> = peaks
        .iter()
        .map(|p| {
            p.gradient
                .iter()
                .zip(&values)
                .map(|(g, b)| if p.psi > 0.0 { b / p.psi * g } else { 0.0 })
                .collect()
        })
        .collect();
    let predicted = relative
        .iter()
        .map(|row| row.iter().map(|r| 0.5 * r * block.increase).collect())
        .collect();
    Ok(Study {
        name: block.name.clone(),
        simulation: sim.name.clone(),
        designs: block
            .vary
            .iter()
            .map(|d| {
                let v = &model.designs[d.0];
                (v.name.clone(), v.nominal, v.unit.clone())
            })
            .collect(),
        peaks,
        relative,
        increase: block.increase,
        predicted,
        actual: None,
    })
}
