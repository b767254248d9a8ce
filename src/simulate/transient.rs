//! One simulation run, step by step: the drive's problem and its outputs set up, the start,
//! and the integration between events, recording the grid and the peaks.

use super::coupled::Coupled;
use super::{describe, peaks, probes, runaway, steady, supply};
use super::{Peak, Run, Series, SimError};
use crate::assemble::{self, System};
use crate::model::*;
use crate::ode::{Bdf, Failure, FirstStep, Rhs, Stats};

/// A run under way: the problem, its outputs and what it has recorded.
pub(super) struct Transient<'a> {
    model: &'a Model,
    sim: &'a Simulate,
    sys: System,
    c: Coupled,
    probes: Vec<probes::Probe>,
    vary: Vec<DesignId>,
    /// The output times (the start alone without a grid: every step is recorded then).
    grid: Vec<f64>,
    next_grid: usize,
    tracker: peaks::Tracker,
    run: Run,
}

/// The assembled system, the drive's problem with sensitivities to `vary`, and the probes of
/// `sim`'s outputs: what a transient run and an operating point both start from.
pub(super) fn drive_problem(
    model: &Model,
    sim: &Simulate,
    vary: Vec<DesignId>,
    (rtol, atol): (f64, f64),
) -> Result<(System, Coupled, Vec<probes::Probe>), SimError> {
    let sys = assemble::assemble(model, sim.dofs)?;
    let c = Coupled::new(model, &sys, vary, rtol, atol)?;
    let probes = probes::probes(
        model,
        &sys.dofs,
        &c.motors,
        &sim.outputs,
        (c.ne, c.ne + c.n),
    )
    .map_err(|e| SimError::NotYet(e.0))?;
    Ok((sys, c, probes))
}

impl<'a> Transient<'a> {
    /// The drive's problem with sensitivities to `vary`, and an empty run.
    pub fn new(
        model: &'a Model,
        sim: &'a Simulate,
        vary: Vec<DesignId>,
        (rtol, atol): (f64, f64),
    ) -> Result<Transient<'a>, SimError> {
        let (sys, c, probes) = drive_problem(model, sim, vary.clone(), (rtol, atol))?;
        if !vary.is_empty() {
            no_designed_event_times(model, &c)?;
        }
        let p = vary.len();
        let run = Run {
            analysis: sim.name.clone(),
            times: Vec::new(),
            outputs: probes
                .iter()
                .map(|pr| Series {
                    label: pr.label.clone(),
                    unit: pr.unit.to_string(),
                    values: Vec::new(),
                    sensitivities: vec![Vec::new(); p],
                })
                .collect(),
            vary: vary.clone(),
            stats: Stats::default(),
            leading_errors: vec![0; 1 + p],
            peaks: vec![Vec::new(); probes.len()],
            final_state: Vec::new(),
        };
        Ok(Transient {
            model,
            sim,
            sys,
            tracker: peaks::Tracker::new(probes.len()),
            c,
            probes,
            vary,
            grid: grid(sim),
            next_grid: 0,
            run,
        })
    }

    /// The stacked state `[y; s_1; ..]` at the start, recorded when the grid starts there.
    pub fn start(&mut self) -> Result<Vec<f64>, SimError> {
        let (n, p) = (self.c.len(), self.vary.len());
        let sim = self.sim;
        let y = match sim.initial {
            Start::Rest => vec![0.0; n * (1 + p)],
            Start::Steady => steady::initial_state(self.model, &self.sys, &self.c, sim.start)
                .map_err(|e| SimError::Steady(e.0))?,
        };
        if self.grid.first() == Some(&sim.start) {
            self.record(sim.start, &y);
            self.next_grid = 1;
        }
        Ok(y)
    }

    /// The times the integrator stops and restarts at: the events in the run, then its end.
    pub fn stops(&self) -> Vec<f64> {
        let mut stops = events(self.model, &self.c, self.sim.start, self.sim.until);
        stops.push(self.sim.until);
        stops
    }

    /// Integrates from `(t, y)` to `stop`, starting with step `h` (none: from the slope), and
    /// leaves the state at `stop` in `y`; the last step size.
    pub fn segment(
        &mut self,
        guard: &runaway::Guard,
        (t, y): (f64, &mut [f64]),
        (stop, h): (f64, Option<f64>),
        progress: &mut dyn FnMut(f64),
    ) -> Result<f64, SimError> {
        let sim = self.sim;
        let span = sim.until - sim.start;
        let first = match h {
            Some(h) => FirstStep::Given(h),
            None => FirstStep::Auto { span },
        };
        let mut integ = Bdf::new(&mut self.c, t, y, first).map_err(|f| self.failed(guard, f, y))?;
        integ.stats.add(&self.run.stats);
        self.tracker.restart();
        self.watch_peaks(&integ, None);
        let mut buf = vec![0.0; y.len()];
        while integ.t < stop {
            let before = integ.t;
            if let Err(f) = integ.step(&mut self.c, stop) {
                return Err(self.failed(guard, f, integ.current()));
            }
            if let Some(r) = guard.check(&self.c, integ.t, integ.current()) {
                return Err(SimError::Runaway(r));
            }
            self.watch_peaks(&integ, Some(before));
            progress(integ.t);
            if integ.stats.steps >= sim.max_steps && integ.t < sim.until {
                let f = Failure::TooManySteps {
                    t: integ.t,
                    steps: integ.stats.steps,
                    h: integ.step_size(),
                };
                return Err(self.failed(guard, f, integ.current()));
            }
            if sim.grid.is_none() {
                self.record(integ.t, integ.current());
            }
            while self.next_grid < self.grid.len()
                && self.grid[self.next_grid] <= integ.t + 1e-12 * span
            {
                let tg = self.grid[self.next_grid].min(integ.t);
                integ.interpolate(tg, &mut buf);
                self.record(self.grid[self.next_grid], &buf);
                self.next_grid += 1;
            }
        }
        self.run.stats = integ.stats;
        for (all, here) in self.run.leading_errors.iter_mut().zip(&integ.leading) {
            *all += here;
        }
        y.copy_from_slice(integ.current());
        Ok(integ.step_size())
    }

    /// The run, ended in the stacked state `y`.
    pub fn finish(mut self, y: Vec<f64>) -> Run {
        self.run.final_state = y;
        self.run
    }

    /// The guard against a runaway, for this run's motors.
    pub fn guard(&self) -> runaway::Guard {
        runaway::Guard::new(self.model, &self.c)
    }

    /// Every output and its sensitivities at `t` from the stacked state `y`.
    fn record(&mut self, t: f64, y: &[f64]) {
        let n = self.c.len();
        let motors = &self.c.motors;
        self.run.times.push(t);
        for (series, pr) in self.run.outputs.iter_mut().zip(&self.probes) {
            series.values.push(pr.value(motors, &y[..n]));
            for (k, d) in self.vary.iter().enumerate() {
                let s = &y[n * (1 + k)..n * (2 + k)];
                series.sensitivities[k].push(pr.derivative(motors, &y[..n], s, *d));
            }
        }
    }

    /// A failure of the integrator in the drive's terms; of a run that has run away, the
    /// runaway, its cause.
    fn failed(&self, guard: &runaway::Guard, f: Failure, y: &[f64]) -> SimError {
        match guard.check(&self.c, f.t(), y) {
            Some(r) => SimError::Runaway(r),
            None => SimError::Integration {
                cause: describe(self.model, &self.sys, &self.c, &f),
                failure: f,
            },
        }
    }

    /// Checks every output for a maximum of P^2 in the step from `before` to the integrator's
    /// time, and locates it on the step's interpolant (the step alone holds it).
    fn watch_peaks(&mut self, integ: &Bdf, before: Option<f64>) {
        let c = &self.c;
        let n = c.len();
        let y = &integ.current()[..n];
        let mut state = vec![0.0; n];
        for (o, pr) in self.probes.iter().enumerate() {
            let g = pr.value(&c.motors, y) * pr.rate(&c.motors, y, integ.slope());
            if !self.tracker.rises_then_falls(o, g) {
                continue;
            }
            let Some(a) = before else { continue };
            let t = peaks::argmax(a, integ.t, &mut |t| {
                integ.interpolate_state(t, &mut state);
                pr.value(&c.motors, &state).powi(2)
            });
            let mut all = vec![0.0; integ.current().len()];
            integ.interpolate(t, &mut all);
            let value = pr.value(&c.motors, &all[..n]);
            let gradient = self
                .vary
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    let s = &all[n * (1 + k)..n * (2 + k)];
                    2.0 * value * pr.derivative(&c.motors, &all[..n], s, *d)
                })
                .collect();
            self.run.peaks[o].push(Peak { t, value, gradient });
        }
    }
}

/// With sensitivities, no event may move with a design variable (its jump terms are not
/// implemented).
fn no_designed_event_times(model: &Model, c: &Coupled) -> Result<(), SimError> {
    let designed = c.loads().designed_events();
    if let Some(w) = designed.first() {
        return Err(SimError::EventSensitivity(w.to_string()));
    }
    if model
        .motors
        .iter()
        .any(|m| supply::designed_times(&m.supply))
    {
        return Err(SimError::EventSensitivity(
            "the time of a supply event".into(),
        ));
    }
    Ok(())
}

/// The output times of `sim` with a grid: from the start at every grid step, and the end when
/// the grid misses it; the start alone without one.
fn grid(sim: &Simulate) -> Vec<f64> {
    let span = sim.until - sim.start;
    let mut grid: Vec<f64> = match sim.grid {
        Some(g) => {
            let count = (span / g + 1e-9).floor() as usize;
            (0..=count).map(|k| sim.start + k as f64 * g).collect()
        }
        None => vec![sim.start],
    };
    if sim.grid.is_some() && grid.last().is_some_and(|&t| sim.until - t > 1e-9 * span) {
        grid.push(sim.until);
    }
    grid
}

/// The events in `(start, until)`, sorted.
fn events(model: &Model, c: &Coupled, start: f64, until: f64) -> Vec<f64> {
    let mut t: Vec<f64> = c.loads().events();
    for m in &model.motors {
        t.extend(supply::events(&m.supply));
    }
    t.retain(|&x| x > start && x < until);
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}
