//! The drive at a design point, as the SLP sees it: the model elaborated at the point, one
//! simulation with the sensitivities to the varied variables, the objective's peaks found
//! again, and every constraint measured with its gradient.

use super::constraints::{self, Measured};
use super::error::OptError;
use super::problem::{MinMaxProblem, PeakRow, Row};
use crate::elab::Parsed;
use crate::model::blocks;
use crate::model::*;
use crate::objective::{self, ObjectiveValue};
use crate::simulate::running_up;
use crate::simulate::{self, Run};

/// What one design point gave.
#[derive(Clone)]
pub(super) struct Evaluation {
    pub b: Vec<f64>,
    pub peaks: Vec<ObjectiveValue>,
    /// Per constraint, what it measured (one value, or one per mode).
    pub measured: Vec<Vec<Measured>>,
    pub rows: Vec<Row>,
    pub run: Run,
    /// The objective pairs' indices among the run's outputs.
    pub pairs: Vec<usize>,
}

impl Evaluation {
    fn worst(&self) -> f64 {
        self.peaks.iter().fold(0.0f64, |m, p| m.max(p.psi))
    }

    /// The largest normalized constraint, `-inf` without constraints.
    pub fn excess(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.value)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn feasible(&self) -> bool {
        self.excess() <= super::slp::FEASIBLE
    }

    /// The SLP's order: a feasible point beats an infeasible one; among feasible points
    /// the lower worst peak wins, among infeasible ones the lower excess.
    fn better_than(&self, other: &Evaluation) -> bool {
        match (self.feasible(), other.feasible()) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.worst() < other.worst(),
            (false, false) => self.excess() < other.excess(),
        }
    }
}

/// The drive as the SLP's min-max problem.
pub(super) struct Drive<'a> {
    pub parsed: &'a Parsed,
    pub base: &'a Model,
    pub block: &'a Optimize,
    /// The start, and the best point so far (the only runs reported).
    pub evaluations: Vec<Evaluation>,
    pub progress: &'a mut dyn FnMut(f64),
    /// The constraints' limits in SI, resolved against the start's values.
    pub limits: Vec<(Option<f64>, Option<f64>)>,
    /// The rows of the point last evaluated.
    pub last_rows: Vec<Row>,
    /// The normalization's references and the warnings, fixed at the start point.
    pub start: Option<objective::StartPoint>,
}

impl<'a> Drive<'a> {
    pub fn new(
        parsed: &'a Parsed,
        base: &'a Model,
        block: &'a Optimize,
        progress: &'a mut dyn FnMut(f64),
    ) -> Drive<'a> {
        Drive {
            parsed,
            base,
            block,
            evaluations: Vec::new(),
            progress,
            limits: Vec::new(),
            last_rows: Vec::new(),
            start: None,
        }
    }

    /// Each varied variable's name, value at `b` and unit, for messages.
    pub fn point(&self, b: &[f64]) -> Vec<(String, f64, String)> {
        self.block
            .vary
            .iter()
            .zip(b)
            .map(|(d, v)| {
                let dv = &self.base.designs[d.0];
                (dv.name.clone(), *v, dv.unit.clone())
            })
            .collect()
    }

    fn model_at(&self, b: &[f64]) -> Result<Model, OptError> {
        let point: Vec<(DesignId, f64)> = self
            .block
            .vary
            .iter()
            .copied()
            .zip(b.iter().copied())
            .collect();
        self.parsed
            .model_at(&point)
            .map_err(|diagnostics| OptError::Model {
                point: self.point(b),
                diagnostics,
            })
    }

    /// The model at `b` evaluated in DOF set `dofs` (the simulation's own when `None`).
    pub fn evaluation(&mut self, b: &[f64], dofs: Option<DofSet>) -> Result<Evaluation, OptError> {
        let model = self.model_at(b)?;
        let sim = blocks::simulation(&model, self.block.simulation);
        let obj = &self.block.objective;
        let (mut sim, index) = objective::simulation_for(sim, obj, &self.block.vary);
        // A verification only compares values: its run needs no sensitivities.
        let vary: &[DesignId] = match dofs {
            Some(set) => {
                sim.dofs = set;
                sim.vary.clear();
                &[]
            }
            None => &self.block.vary,
        };
        let speeds = running_up::speed_outputs(&model, &mut sim);
        let cons = &self.block.constraints;
        let outputs = constraints::outputs_for(&mut sim, cons);
        if !constraints::need_whole_run(cons) {
            // Nothing after the window matters; a little beyond it lets a peak near its end
            // be seen falling.
            sim.until = sim
                .until
                .min(obj.window.1 + 0.02 * (obj.window.1 - obj.window.0));
        }
        let start = self.evaluations.is_empty();
        let run = simulate::simulate_with(&model, &sim, &Default::default(), self.progress)
            .map_err(|error| OptError::Simulation {
                point: self.point(b),
                start,
                error,
            })?;
        if self.start.is_none() {
            let start = objective::start_point(&model, &sim, &run, obj, &index, &speeds);
            self.start = Some(start.map_err(OptError::ZeroOutput)?);
        }
        let refs = self.start.as_ref().and_then(|s| s.references.as_deref());
        let peaks = objective::values(&run, obj, &index, refs);
        let measured =
            constraints::measure(&model, &sim, &run, &outputs, cons, vary).map_err(|error| {
                match error {
                    constraints::MeasureError::Simulation(error) => OptError::Simulation {
                        point: self.point(b),
                        start,
                        error,
                    },
                    error => OptError::Constraint {
                        point: self.point(b),
                        start,
                        error,
                    },
                }
            })?;
        if start {
            let until = run.times.last().copied().unwrap_or(sim.until);
            if let Some(error) = constraints::unmeasurable(cons, &measured, until) {
                return Err(OptError::Constraint {
                    point: self.point(b),
                    start,
                    error,
                });
            }
        }
        if self.limits.is_empty() {
            self.limits = cons
                .iter()
                .zip(&measured)
                .map(|(c, m)| constraints::limits(c, m))
                .collect();
        }
        let rows = self.rows(&measured);
        Ok(Evaluation {
            b: b.to_vec(),
            peaks,
            measured,
            rows,
            run,
            pairs: index,
        })
    }

    /// The normalized rows of every constraint, against the start's values.
    pub fn rows(&self, measured: &[Vec<Measured>]) -> Vec<Row> {
        let start = self.evaluations.first().map(|e| &e.measured);
        self.block
            .constraints
            .iter()
            .enumerate()
            .flat_map(|(i, c)| {
                let s = start.map_or(&measured[i], |m| &m[i]);
                constraints::rows(i, c, self.limits[i], s, &measured[i])
            })
            .collect()
    }

    /// Keeps the start's evaluation and the best one so far, as the SLP ranks them.
    fn keep(&mut self, e: Evaluation) {
        if self.evaluations.is_empty() {
            self.evaluations.push(e);
        } else if self.evaluations.len() == 1 || e.better_than(&self.evaluations[1]) {
            self.evaluations.truncate(1);
            self.evaluations.push(e);
        }
    }
}

impl MinMaxProblem for Drive<'_> {
    type Error = OptError;

    fn evaluate(&mut self, b: &[f64]) -> Result<Vec<PeakRow>, OptError> {
        let e = self.evaluation(b, None)?;
        let peaks = e
            .peaks
            .iter()
            .map(|p| PeakRow {
                value: p.psi,
                gradient: p.gradient.clone(),
            })
            .collect();
        self.last_rows = e.rows.clone();
        self.keep(e);
        Ok(peaks)
    }

    fn constraints(&self) -> Vec<Row> {
        self.last_rows.clone()
    }
}
