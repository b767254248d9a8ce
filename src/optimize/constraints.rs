//! The constraints of an optimization at a design point: each `require` statement measured
//! on the run (peak, crossing time, final value), at the steady operating point, or on the
//! natural frequencies, with its exact gradient, and turned into the SLP's normalized rows.

use super::efficiency;
pub use super::measured::Measured;
use super::problem::Row;
use crate::modal::{self, ModalError};
use crate::model::*;
use crate::simulate::{self, Run, SimError};

/// Why a constraint could not be measured.
#[derive(Clone, Debug, PartialEq)]
pub enum MeasureError {
    Simulation(SimError),
    Modes(ModalError),
    /// The run never reaches a crossing's level.
    NeverCrosses {
        label: String,
        until: f64,
    },
    /// The model has fewer modes than a `frequency(N)` asks for.
    NoSuchMode {
        mode: usize,
        modes: usize,
    },
}

impl std::fmt::Display for MeasureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeasureError::Simulation(e) => write!(f, "{e}"),
            MeasureError::Modes(e) => write!(f, "{e}"),
            MeasureError::NeverCrosses { label, until } => {
                write!(
                    f,
                    "`{label}`: the output never reaches the level before {until} s"
                )
            }
            MeasureError::NoSuchMode { mode, modes } => {
                write!(f, "`frequency({mode})`: the model has {modes} modes")
            }
        }
    }
}

impl MeasureError {
    pub fn code(&self) -> &'static str {
        match self {
            MeasureError::Simulation(e) => e.code(),
            MeasureError::Modes(e) => e.code(),
            MeasureError::NeverCrosses { .. } | MeasureError::NoSuchMode { .. } => "E0604",
        }
    }

    pub fn hint(&self) -> String {
        match self {
            MeasureError::Simulation(e) => simulate::hint(e),
            MeasureError::Modes(e) => e.hint(),
            MeasureError::NeverCrosses { .. } => "lengthen the simulation (`until`) so that the \
                 start point reaches the level, or choose a level the output reaches"
                .into(),
            MeasureError::NoSuchMode { .. } => {
                "number the mode as `drivec modes` lists them, rigid-body modes included".into()
            }
        }
    }
}

/// The outputs each constraint measures on the run, added to `sim`'s outputs; gives each
/// constraint's output index (`None` for steady and frequency constraints).
pub fn outputs_for(sim: &mut Simulate, constraints: &[Constraint]) -> Vec<Option<usize>> {
    constraints
        .iter()
        .map(|c| match &c.measure {
            Measurement::Peak(o)
            | Measurement::Crossing { output: o, .. }
            | Measurement::Final(o) => Some(match sim.outputs.iter().position(|x| x == o) {
                Some(i) => i,
                None => {
                    sim.outputs.push(o.clone());
                    sim.outputs.len() - 1
                }
            }),
            _ => None,
        })
        .collect()
}

/// Whether any constraint needs the whole run (not only the objective's window).
pub fn need_whole_run(constraints: &[Constraint]) -> bool {
    constraints.iter().any(|c| {
        matches!(
            c.measure,
            Measurement::Peak(_) | Measurement::Crossing { .. } | Measurement::Final(_)
        )
    })
}

/// Every constraint measured at `model` (the model at the design point), from `run` (a run of
/// `sim` with the sensitivities to `vary`) and `index` (from [`outputs_for`]). A crossing
/// the run never reaches is infinitely late, with no gradient (see [`unmeasurable`]).
pub fn measure(
    model: &Model,
    sim: &Simulate,
    run: &Run,
    index: &[Option<usize>],
    constraints: &[Constraint],
    vary: &[DesignId],
) -> Result<Vec<Vec<Measured>>, MeasureError> {
    let steady = steady_values(model, sim, constraints, vary)?;
    let modes = modes_for(model, sim.dofs, constraints)?;
    let mut steady = steady.into_iter();
    constraints
        .iter()
        .zip(index)
        .map(|(c, &o)| {
            Ok(match &c.measure {
                Measurement::Peak(_) => vec![peak(run, o.expect("run output"))],
                Measurement::Final(_) => vec![at_end(run, o.expect("run output"))],
                // Never reached is infinitely late: it breaks `<=` and keeps `>=`.
                Measurement::Crossing { level, .. } => {
                    vec![
                        crossing(run, o.expect("run output"), *level).unwrap_or_else(|| Measured {
                            value: f64::INFINITY,
                            gradient: vec![0.0; vary.len()],
                            t: None,
                            mode: None,
                        }),
                    ]
                }
                Measurement::Steady(_) | Measurement::SteadyEfficiency { .. } => {
                    vec![steady.next().expect("one per steady constraint")]
                }
                Measurement::Frequency { mode } => {
                    let m = modes.as_ref().expect("modes computed");
                    let Some(found) = m.modes.get(mode - 1) else {
                        return Err(MeasureError::NoSuchMode {
                            mode: *mode,
                            modes: m.modes.len(),
                        });
                    };
                    vec![frequency(found, *mode, vary)]
                }
                Measurement::Frequencies => {
                    let m = modes.as_ref().expect("modes computed");
                    m.modes
                        .iter()
                        .enumerate()
                        .filter(|(_, x)| !x.rigid_body)
                        .map(|(i, x)| frequency(x, i + 1, vary))
                        .collect()
                }
            })
        })
        .collect()
}

/// Why the start's constraints cannot be linearized, if they cannot: a crossing it never
/// reaches has no gradient to move it with.
pub fn unmeasurable(
    constraints: &[Constraint],
    measured: &[Vec<Measured>],
    until: f64,
) -> Option<MeasureError> {
    constraints
        .iter()
        .zip(measured)
        .find(|(c, m)| {
            matches!(c.measure, Measurement::Crossing { .. })
                && m.iter().any(|x| x.value.is_infinite())
        })
        .map(|(c, _)| MeasureError::NeverCrosses {
            label: c.label.clone(),
            until,
        })
}

/// The steady operating point's values of the steady constraints (`steady(...)` and
/// `steady(efficiency(...))`), in order, with their gradients to `vary`.
pub fn steady_values(
    model: &Model,
    sim: &Simulate,
    constraints: &[Constraint],
    vary: &[DesignId],
) -> Result<Vec<Measured>, MeasureError> {
    let mut outputs: Vec<Output> = Vec::new();
    for c in constraints {
        match &c.measure {
            Measurement::Steady(o) => outputs.push(o.clone()),
            Measurement::SteadyEfficiency { motor } => {
                outputs.extend(efficiency::outputs(model, *motor));
            }
            _ => {}
        }
    }
    if outputs.is_empty() {
        return Ok(Vec::new());
    }
    let mut s = sim.clone();
    s.outputs = outputs;
    s.vary = vary.to_vec();
    let op = simulate::operating_point(model, &s).map_err(MeasureError::Simulation)?;
    let mut values = op
        .values
        .into_iter()
        .zip(op.gradients)
        .map(|(value, gradient)| Measured {
            value,
            gradient,
            t: None,
            mode: None,
        });
    let mut out = Vec::new();
    for c in constraints {
        match &c.measure {
            Measurement::Steady(_) => out.push(values.next().expect("one per output")),
            Measurement::SteadyEfficiency { motor } => {
                let three: Vec<Measured> = values.by_ref().take(3).collect();
                out.push(efficiency::of(model, *motor, &three, s.start, vary));
            }
            _ => {}
        }
    }
    Ok(out)
}

/// The modes the frequency constraints need: up to the highest `frequency(N)`, and for
/// `frequencies` until the modes pass 1.5 times the highest band's upper end.
fn modes_for(
    model: &Model,
    set: DofSet,
    constraints: &[Constraint],
) -> Result<Option<modal::ModeSet>, MeasureError> {
    let mut count = 0;
    let mut above = 0.0f64;
    for c in constraints {
        match (&c.measure, &c.bound) {
            (Measurement::Frequency { mode }, _) => count = count.max(*mode),
            (Measurement::Frequencies, Bound::Outside(_, hi)) => {
                count = count.max(16);
                if let Limit::Value(h) = hi {
                    above = above.max(1.5 * h);
                }
            }
            _ => {}
        }
    }
    if count == 0 {
        return Ok(None);
    }
    loop {
        let m = modal::modes(model, set, count).map_err(MeasureError::Modes)?;
        let top = m.modes.last().map_or(0.0, |x| x.frequency);
        if top >= above || m.modes.len() < count {
            return Ok(Some(m));
        }
        count *= 2;
    }
}

fn frequency(m: &modal::Mode, index: usize, vary: &[DesignId]) -> Measured {
    // f = sqrt(lambda) / (2 pi), so df/db = dlambda/db / (8 pi^2 f).
    let f = m.frequency;
    let per = 8.0 * std::f64::consts::PI.powi(2) * f;
    let gradient = vary
        .iter()
        .map(|d| {
            let dl = m
                .sensitivities
                .iter()
                .find(|(id, _)| id == d)
                .map_or(0.0, |(_, g)| *g);
            if per > 0.0 {
                dl / per
            } else {
                0.0
            }
        })
        .collect();
    Measured {
        value: f,
        gradient,
        t: None,
        mode: Some(index),
    }
}

/// The largest |P| of output `o`: its largest local maximum or an end of the run.
fn peak(run: &Run, o: usize) -> Measured {
    let series = &run.outputs[o];
    let p = series.sensitivities.len();
    let mut best: Option<Measured> = None;
    let mut offer = |m: Measured| {
        if best.as_ref().is_none_or(|b| m.value > b.value) {
            best = Some(m);
        }
    };
    for x in &run.peaks[o] {
        let a = x.value.abs();
        offer(Measured {
            value: a,
            // dpsi/db = 2 P dP/db, so d|P|/db = dpsi/db / (2 |P|).
            gradient: x
                .gradient
                .iter()
                .map(|g| if a > 0.0 { g / (2.0 * a) } else { 0.0 })
                .collect(),
            t: Some(x.t),
            mode: None,
        });
    }
    let n = run.times.len();
    for i in [0, n.saturating_sub(1)] {
        if let Some(&v) = series.values.get(i) {
            offer(Measured {
                value: v.abs(),
                gradient: (0..p)
                    .map(|k| v.signum() * series.sensitivities[k][i])
                    .collect(),
                t: Some(run.times[i]),
                mode: None,
            });
        }
    }
    best.unwrap_or(Measured {
        value: 0.0,
        gradient: vec![0.0; p],
        t: None,
        mode: None,
    })
}

fn at_end(run: &Run, o: usize) -> Measured {
    let series = &run.outputs[o];
    let i = run.times.len() - 1;
    Measured {
        value: series.values[i],
        gradient: series.sensitivities.iter().map(|s| s[i]).collect(),
        t: Some(run.times[i]),
        mode: None,
    }
}

/// The first time output `o` reaches `level` from the side it starts on, interpolated
/// linearly between output times; the gradient is that interpolation's exact derivative,
/// `dt/db = -(dy/db) / (dy/dt)` with both taken on the same interval.
fn crossing(run: &Run, o: usize, level: f64) -> Option<Measured> {
    let series = &run.outputs[o];
    let y = &series.values;
    let above = *y.first()? > level;
    let i = (1..y.len()).find(|&i| (y[i] > level) != above || y[i] == level)?;
    let (t0, t1) = (run.times[i - 1], run.times[i]);
    let (y0, y1) = (y[i - 1], y[i]);
    let theta = if y1 == y0 {
        1.0
    } else {
        (level - y0) / (y1 - y0)
    };
    let slope = (y1 - y0) / (t1 - t0);
    let gradient = series
        .sensitivities
        .iter()
        .map(|s| -((1.0 - theta) * s[i - 1] + theta * s[i]) / slope)
        .collect();
    Some(Measured {
        value: t0 + theta * (t1 - t0),
        gradient,
        t: None,
        mode: None,
    })
}

/// The limits of a constraint in SI, with `OfStart` resolved against the start's value.
pub fn limits(c: &Constraint, start: &[Measured]) -> (Option<f64>, Option<f64>) {
    let of = |l: &Limit| match l {
        Limit::Value(v) => *v,
        Limit::OfStart(x) => x * start.first().map_or(0.0, |m| m.value),
    };
    match &c.bound {
        Bound::AtMost(l) => (None, Some(of(l))),
        Bound::AtLeast(l) => (Some(of(l)), None),
        Bound::Outside(a, b) | Bound::Within(a, b) => (Some(of(a)), Some(of(b))),
    }
}

/// The scale of a limit: its magnitude, or the start's value for a limit of zero.
fn scale(limit: f64, start: &[Measured]) -> f64 {
    let s = if limit != 0.0 {
        limit.abs()
    } else {
        start.first().map_or(0.0, |m| m.value.abs())
    };
    if s > 0.0 && s.is_finite() {
        s
    } else {
        1.0
    }
}

/// The normalized rows `g <= 0` of constraint `i` (keys `1000 i + j`), with the limits
/// `(lower, upper)` resolved at the start. An `outside` band takes the side each value is on.
pub fn rows(
    i: usize,
    c: &Constraint,
    (lower, upper): (Option<f64>, Option<f64>),
    start: &[Measured],
    values: &[Measured],
) -> Vec<Row> {
    let mut out = Vec::new();
    let row = |key: usize, sign: f64, limit: f64, m: &Measured| {
        let s = scale(limit, start);
        Row {
            key,
            value: sign * (m.value - limit) / s,
            gradient: m.gradient.iter().map(|g| sign * g / s).collect(),
        }
    };
    for (j, m) in values.iter().enumerate() {
        let key = 1000 * i + 2 * j.min(499);
        match (&c.bound, lower, upper) {
            (Bound::Outside(..), Some(lo), Some(hi)) => {
                if m.value < 0.5 * (lo + hi) {
                    out.push(row(key, 1.0, lo, m));
                } else {
                    out.push(row(key, -1.0, hi, m));
                }
            }
            (_, lo, hi) => {
                if let Some(hi) = hi {
                    out.push(row(key, 1.0, hi, m));
                }
                if let Some(lo) = lo {
                    out.push(row(key + 1, -1.0, lo, m));
                }
            }
        }
    }
    out
}
