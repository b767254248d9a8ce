//! The min-max optimization of a drive (MODEL.md section 6): each evaluation elaborates the
//! source again with the trial values as an overlay (so every parameter bound through any
//! expression follows), simulates with the sensitivities to the varied variables, and finds
//! the objective's peaks again.

use super::slp::{self, Objective, Peak, Termination};
use crate::elab::{self, Options, Overlay};
use crate::model::*;
use crate::objective::{self, ObjectiveValue};
use crate::simulate::running_up::{self, RunningUp};
use crate::simulate::{self, Run, SimError};
use crate::source::SourceDb;
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum OptError {
    /// The source with trial values does not check (rendered diagnostics).
    Model(String),
    /// A simulation failed, at the start values or at a trial point (`point`: each varied
    /// variable's name, value and unit).
    Simulation {
        point: Vec<(String, f64, String)>,
        start: bool,
        error: SimError,
    },
    /// The start has no peak in the objective's window; `switch_on` is the earliest time a
    /// motor is switched on, when that is not before the window's end.
    NoPeaks {
        window: (f64, f64),
        switch_on: Option<f64>,
    },
    /// Nothing to lower at the start: an output that is zero throughout the window.
    ZeroOutput(objective::ZeroOutput),
}

impl fmt::Display for OptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptError::Model(d) => write!(f, "the model does not check at the trial values:\n{d}"),
            OptError::Simulation {
                point,
                start,
                error,
            } => {
                let values: Vec<String> = point
                    .iter()
                    .map(|(name, v, unit)| format!("{name} = {v:e} {unit}").trim_end().to_string())
                    .collect();
                let at = if *start {
                    "at the start values"
                } else {
                    "at the trial point"
                };
                write!(
                    f,
                    "the simulation failed {at} {}: {error}",
                    values.join(", ")
                )
            }
            OptError::NoPeaks { window, .. } => write!(
                f,
                "the objective has no peak in its window {} s .. {} s",
                window.0, window.1
            ),
            OptError::ZeroOutput(z) => write!(f, "{z}"),
        }
    }
}

impl OptError {
    /// The diagnostic code `drivec explain` knows: a failed simulation keeps its own.
    pub fn code(&self) -> &'static str {
        match self {
            OptError::Model(_) => "E0601",
            OptError::Simulation { error, .. } => error.code(),
            OptError::NoPeaks { .. } => "E0602",
            OptError::ZeroOutput(z) => z.code(),
        }
    }

    /// What to do about it, for the actual cause.
    pub fn hint(&self) -> String {
        match self {
            OptError::Model(_) => "every value within the design bounds must give a valid model: \
                 narrow the bounds to the values the model accepts"
                .into(),
            OptError::Simulation {
                start: true, error, ..
            } => format!(
                "{} (the start values fail, so `drivec simulate` on the file fails the same way)",
                simulate::hint(error)
            ),
            OptError::Simulation { error, .. } => format!(
                "the start values simulate, this trial point does not: narrow the design bounds \
                 around the start, or: {}",
                simulate::hint(error)
            ),
            OptError::NoPeaks {
                window,
                switch_on: Some(t),
            } => format!(
                "the motors are switched on at {t} s, not before the window ends at {} s: \
                 move the window after the switch-on",
                window.1
            ),
            OptError::NoPeaks { .. } => "the objective's outputs have no local maximum in the \
                 window: widen it, or check with `drivec simulate` that they move in it"
                .into(),
            OptError::ZeroOutput(z) => z.hint(),
        }
    }
}

impl std::error::Error for OptError {}

/// One design variable's start and optimum.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DesignResult {
    pub name: String,
    pub unit: String,
    pub start: f64,
    pub optimum: f64,
    pub lower: f64,
    pub upper: f64,
}

/// One SLP iteration, in the engineer's units: the largest peak is `sqrt(psi)`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Step {
    pub index: usize,
    pub values: Vec<f64>,
    /// Largest |P| at the trial point.
    pub worst: f64,
    /// Predicted and actual decrease of the largest psi = P^2.
    pub predicted: f64,
    pub actual: f64,
    pub move_limit: f64,
    pub accepted: bool,
    pub peaks: usize,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct OptimizationResult {
    pub name: String,
    pub simulation: String,
    pub designs: Vec<DesignResult>,
    pub peaks_before: Vec<ObjectiveValue>,
    pub peaks_after: Vec<ObjectiveValue>,
    /// Largest |P| before and after (relative to its reference when normalized; for an
    /// integral objective, the largest integral).
    pub worst_before: f64,
    pub worst_after: f64,
    pub steps: Vec<Step>,
    pub termination: String,
    /// A warning code when the run ended on a failure of an LP (see `Termination::code`).
    pub termination_code: Option<&'static str>,
    /// Whether the run ended at a (first-order) optimum rather than at a limit.
    pub converged: bool,
    pub evaluations: usize,
    /// Motors still running up at the window's end at the start point (W0602).
    pub warnings: Vec<RunningUp>,
    #[serde(skip)]
    pub run_before: Option<Run>,
    #[serde(skip)]
    pub run_after: Option<Run>,
    /// The objective pairs' indices among the runs' outputs.
    #[serde(skip)]
    pub pairs: Vec<usize>,
}

/// `design NAME = VALUE UNIT in LOWER UNIT .. UPPER UNIT` for each variable, in SI.
pub fn overlay_text(model: &Model, vary: &[DesignId], values: &[f64], header: &str) -> String {
    let mut s = String::new();
    for line in header.lines() {
        s.push_str("//! ");
        s.push_str(line);
        s.push('\n');
    }
    for (d, v) in vary.iter().zip(values) {
        let dv = &model.designs[d.0];
        let u = if dv.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", dv.unit)
        };
        s.push_str(&format!(
            "design {} = {v:e}{u} in {:e}{u} .. {:e}{u}\n",
            dv.name, dv.lower, dv.upper
        ));
    }
    s
}

/// One simulation at trial values: the values, the objective's peaks, the run, and the pairs'
/// indices among its outputs.
#[derive(Clone)]
struct Evaluation {
    b: Vec<f64>,
    peaks: Vec<ObjectiveValue>,
    run: Run,
    pairs: Vec<usize>,
}

impl Evaluation {
    fn worst(&self) -> f64 {
        self.peaks.iter().fold(0.0f64, |m, p| m.max(p.psi))
    }
}

/// The drive as an SLP objective.
struct Drive<'a> {
    name: &'a str,
    text: &'a str,
    base: &'a Model,
    block: &'a Optimize,
    evaluations: Vec<Evaluation>,
    progress: &'a mut dyn FnMut(f64),
    /// The normalization's references and the warnings, fixed at the start point.
    start: Option<objective::StartPoint>,
}

impl Drive<'_> {
    fn model_at(&self, b: &[f64]) -> Result<Model, OptError> {
        let mut db = SourceDb::new();
        let id = db.add(self.name, self.text.to_string());
        let opts = Options {
            overlay: Some(Overlay {
                name: "trial values".into(),
                text: overlay_text(self.base, &self.block.vary, b, ""),
            }),
            ..Default::default()
        };
        let c = elab::check(&mut db, id, &opts);
        c.model
            .ok_or_else(|| OptError::Model(crate::diag::render_plain(&db, &c.diagnostics)))
    }
}

impl Objective for Drive<'_> {
    type Error = OptError;

    fn evaluate(&mut self, b: &[f64]) -> Result<Vec<Peak>, OptError> {
        let model = self.model_at(b)?;
        let Analysis::Simulate(sim) = &model.analyses[self.block.simulation] else {
            unreachable!("the elaborator points an optimize block at a simulate block")
        };
        let obj = &self.block.objective;
        let (mut sim, index) = objective::simulation_for(sim, obj, &self.block.vary);
        let speeds = running_up::speed_outputs(&model, &mut sim);
        // Nothing after the window matters; a little beyond it lets a peak near its end be
        // seen falling.
        sim.until = sim
            .until
            .min(obj.window.1 + 0.02 * (obj.window.1 - obj.window.0));
        let run = simulate::simulate_with(&model, &sim, &Default::default(), self.progress)
            .map_err(|error| OptError::Simulation {
                point: self
                    .block
                    .vary
                    .iter()
                    .zip(b)
                    .map(|(d, v)| {
                        let dv = &self.base.designs[d.0];
                        (dv.name.clone(), *v, dv.unit.clone())
                    })
                    .collect(),
                start: self.evaluations.is_empty(),
                error,
            })?;
        if self.start.is_none() {
            let start = objective::start_point(&model, &sim, &run, obj, &index, &speeds);
            self.start = Some(start.map_err(OptError::ZeroOutput)?);
        }
        let refs = self.start.as_ref().and_then(|s| s.references.as_deref());
        let peaks = objective::values(&run, obj, &index, refs);
        let out = peaks
            .iter()
            .map(|p| Peak {
                value: p.psi,
                gradient: p.gradient.clone(),
            })
            .collect();
        self.evaluations.push(Evaluation {
            b: b.to_vec(),
            peaks,
            run,
            pairs: index,
        });
        // Only the start and the best so far are reported: keep their runs, drop the rest.
        if self.evaluations.len() > 2 {
            let last = self.evaluations.len() - 1;
            let keep = if self.evaluations[last].worst() < self.evaluations[1].worst() {
                last
            } else {
                1
            };
            let kept = self.evaluations.swap_remove(keep);
            self.evaluations.truncate(1);
            self.evaluations.push(kept);
        }
        Ok(out)
    }
}

/// Runs optimization `block` of the model elaborated from `text` (named `name`).
pub fn optimize(
    name: &str,
    text: &str,
    model: &Model,
    block: &Optimize,
    log: &mut dyn FnMut(&Step),
    progress: &mut dyn FnMut(f64),
) -> Result<OptimizationResult, OptError> {
    let vars: Vec<slp::Variable> = block
        .vary
        .iter()
        .map(|d| {
            let v = &model.designs[d.0];
            slp::Variable {
                name: v.name.clone(),
                nominal: v.nominal,
                lower: v.lower,
                upper: v.upper,
            }
        })
        .collect();
    let settings = slp::Settings {
        max_iterations: block.max_iterations,
        move_limit: block.move_limit,
        tolerance: block.tolerance,
    };
    let mut drive = Drive {
        name,
        text,
        base: model,
        block,
        evaluations: Vec::new(),
        progress,
        start: None,
    };
    let mut steps = Vec::new();
    let outcome = slp::minimize_max(&mut drive, &vars, &settings, &mut |it| {
        let step = Step {
            index: it.index,
            values: it.b.clone(),
            worst: objective::shown(&block.objective.kind, it.worst),
            predicted: it.predicted,
            actual: it.actual,
            move_limit: it.move_limit,
            accepted: it.accepted,
            peaks: it.peaks,
        };
        log(&step);
        steps.push(step);
    })?;
    if outcome.peaks_start.is_empty() {
        let window = block.objective.window;
        let switch_on = model
            .motors
            .iter()
            .map(|m| m.supply.switch_on.value)
            .reduce(f64::min)
            .filter(|&t| t >= window.1);
        return Err(OptError::NoPeaks { window, switch_on });
    }
    let mut evaluations = std::mem::take(&mut drive.evaluations);
    let (start, best) = (&outcome.start, &outcome.best);
    let before = evaluations.remove(0);
    let after = match evaluations.pop() {
        Some(e) if &e.b == best => e,
        _ if best == start => before.clone(),
        // Not kept (it cannot happen when every accepted step lowers the worst peak, but
        // the report must not depend on that): simulate it again.
        _ => {
            drive.evaluate(best)?;
            drive.evaluations.pop().expect("just evaluated")
        }
    };
    let designs = block
        .vary
        .iter()
        .zip(start.iter().zip(best))
        .map(|(d, (s, b))| {
            let v = &model.designs[d.0];
            DesignResult {
                name: v.name.clone(),
                unit: v.unit.clone(),
                start: *s,
                optimum: *b,
                lower: v.lower,
                upper: v.upper,
            }
        })
        .collect();
    Ok(OptimizationResult {
        name: block.name.clone(),
        simulation: before.run.analysis.clone(),
        designs,
        worst_before: objective::shown(&block.objective.kind, outcome.worst_start),
        worst_after: objective::shown(&block.objective.kind, outcome.worst_best),
        peaks_before: before.peaks,
        peaks_after: after.peaks,
        steps,
        converged: matches!(outcome.termination, Termination::Converged),
        termination: outcome.termination.to_string(),
        termination_code: outcome.termination.code(),
        evaluations: outcome.evaluations,
        warnings: drive.start.take().map(|s| s.warnings).unwrap_or_default(),
        run_before: Some(before.run),
        run_after: Some(after.run),
        pairs: before.pairs,
    })
}
