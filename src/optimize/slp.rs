//! Sequential linear programming for `min_b max_j psi_j(b)` with adaptive move limits.
//!
//! Each iteration linearizes every current peak and solves, in the scaled step `d` (`b = s x`,
//! `s` the variables' nominal magnitudes),
//!
//! ```text
//! min tau   s.t.   (psi_j + grad psi_j . (s d) - worst) / f - tau <= 0,   j = 1..k
//!                  max(-rho_i, (lo_i - b_i)/s_i) <= d_i <= min(rho_i, (hi_i - b_i)/s_i)
//! ```
//!
//! The shift by the current worst peak and the division by the problem's magnitude `f` keep the
//! LP near unit size, whatever the units of `psi`. The objective is a black box that is asked
//! again at every trial point, so peaks may appear or vanish between iterations.

use std::cmp::Ordering;
use std::fmt;

use super::lp::{LpOutcome, LpProblem, LpSolver};

/// One peak `psi_j` at the evaluated point, with `d psi_j / d b` in the variables' own units.
#[derive(Clone, Debug, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub gradient: Vec<f64>,
}

/// The function whose largest peak is minimized.
pub trait Objective {
    type Error;
    /// The peaks at `b` (one entry per design variable, in [`Variable`] order).
    fn evaluate(&mut self, b: &[f64]) -> Result<Vec<Peak>, Self::Error>;
}

/// A design variable. The run starts at `nominal`, and steps are measured relative to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub nominal: f64,
    pub lower: f64,
    pub upper: f64,
}

impl Variable {
    /// The unit of the scaled variable: a zero nominal gives no magnitude to be relative to.
    fn scale(&self) -> f64 {
        let s = self.nominal.abs();
        if s > 0.0 && s.is_finite() {
            s
        } else {
            1.0
        }
    }
}

/// Move limit and tolerance are fractions of each variable's nominal magnitude.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub max_iterations: usize,
    pub move_limit: f64,
    pub tolerance: f64,
}

impl Default for Settings {
    /// The defaults of the language's `optimize` block.
    fn default() -> Settings {
        Settings {
            max_iterations: 30,
            move_limit: 0.2,
            tolerance: 0.001,
        }
    }
}

/// Why the run stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Termination {
    Converged,
    MoveLimitBelowTolerance,
    NoProgress,
    IterationLimit,
    LpInfeasible,
    LpUnbounded,
    LpFailed(String),
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Termination::Converged => {
                write!(
                    f,
                    "converged: no step within the move limits lowers the linearized largest peak"
                )
            }
            Termination::MoveLimitBelowTolerance => {
                write!(f, "stopped: every move limit shrank below the tolerance")
            }
            Termination::NoProgress => {
                write!(
                    f,
                    "stopped: the last steps no longer lowered the largest peak"
                )
            }
            Termination::IterationLimit => write!(f, "stopped: the iteration limit was reached"),
            Termination::LpInfeasible => write!(
                f,
                "stopped: the linearized problem is infeasible (is the start outside the bounds?)"
            ),
            Termination::LpUnbounded => write!(
                f,
                "stopped: the linearized problem is unbounded (were any peaks found?)"
            ),
            Termination::LpFailed(why) => write!(f, "stopped: the LP solver failed: {why}"),
        }
    }
}

impl Termination {
    /// A warning code when the run ended on a failure of an LP instead of at an optimum or a
    /// limit: the result is the best point found before it.
    pub fn code(&self) -> Option<&'static str> {
        match self {
            Termination::LpInfeasible | Termination::LpUnbounded | Termination::LpFailed(_) => {
                Some("W0601")
            }
            _ => None,
        }
    }
}

/// One trial step: the point tried, what the linearization promised and what it gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Iteration {
    /// 1-based.
    pub index: usize,
    /// The trial point.
    pub b: Vec<f64>,
    /// The largest peak at the trial point.
    pub worst: f64,
    /// The largest peak at the current point after this step (the trial's if accepted).
    pub incumbent: f64,
    /// Decrease of the largest peak predicted by the linearization.
    pub predicted: f64,
    /// Decrease actually obtained at the trial point (negative when it got worse).
    pub actual: f64,
    /// The largest relative move limit this step was taken with.
    pub move_limit: f64,
    pub accepted: bool,
    /// How many peaks the trial point has.
    pub peaks: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub start: Vec<f64>,
    pub best: Vec<f64>,
    pub worst_start: f64,
    pub worst_best: f64,
    pub peaks_start: Vec<Peak>,
    pub peaks_best: Vec<Peak>,
    pub iterations: Vec<Iteration>,
    pub termination: Termination,
    /// Calls of [`Objective::evaluate`].
    pub evaluations: usize,
}

/// Below this relative decrease the LP is taken to say "no descent" (a first-order stationary
/// point of the min-max): the interior-point LP is only accurate to about 1e-8 of its scale.
const CONVERGED: f64 = 1e-9;
/// Accepted decreases below this fraction of the scale count as no progress.
const NEGLIGIBLE: f64 = 1e-12;
/// Consecutive steps without progress before giving up.
const STALL_LIMIT: usize = 3;
/// Trust ratios (actual / predicted) that shrink and grow the move limits.
const POOR: f64 = 0.25;
const GOOD: f64 = 0.75;
/// A move limit this close to the step counts as active.
const ACTIVE: f64 = 0.99;
/// Growth stops at this multiple of the initial move limit, so that one lucky linear stretch
/// cannot send the next step far outside where the peaks were found.
const GROWTH_CAP: f64 = 4.0;

/// Minimizes the largest peak from the variables' nominal values. The returned point is never
/// worse than the start: only steps that lower the largest peak are accepted.
pub fn minimize_max<O: Objective>(
    objective: &mut O,
    vars: &[Variable],
    settings: &Settings,
    log: &mut dyn FnMut(&Iteration),
) -> Result<Outcome, O::Error> {
    let scale: Vec<f64> = vars.iter().map(Variable::scale).collect();
    let start: Vec<f64> = vars.iter().map(|v| v.nominal).collect();
    let peaks_start = objective.evaluate(&start)?;
    let worst_start = worst_of(&peaks_start);
    let mut evaluations = 1;
    let (mut b, mut peaks, mut worst) = (start.clone(), peaks_start.clone(), worst_start);
    let mut rho = vec![settings.move_limit; vars.len()];
    let rho_max = settings.move_limit * GROWTH_CAP;
    let mut lp = LpSolver::new();
    let mut iterations = Vec::new();
    let mut lps = 0;
    let mut stalled = 0;
    let termination = loop {
        if lps >= settings.max_iterations {
            break Termination::IterationLimit;
        }
        if !rho.is_empty() && rho.iter().all(|r| below(*r, settings.tolerance)) {
            break Termination::MoveLimitBelowTolerance;
        }
        lps += 1;
        let step = match linearized_step(&mut lp, vars, &scale, &b, &peaks, worst, &rho) {
            Ok(step) => step,
            Err(stop) => break stop,
        };
        let predicted = worst - step.model;
        if !above(predicted, CONVERGED * step.magnitude) {
            break Termination::Converged;
        }
        let trial: Vec<f64> = (0..vars.len())
            .map(|i| (b[i] + scale[i] * step.d[i]).clamp(vars[i].lower, vars[i].upper))
            .collect();
        let trial_peaks = objective.evaluate(&trial)?;
        evaluations += 1;
        let trial_worst = worst_of(&trial_peaks);
        let actual = worst - trial_worst;
        let accepted = trial_worst < worst;
        // Rejections are answered by shrinking the move limits, which ends on the tolerance;
        // stalling is an accepted step that gains nothing measurable, or a step too short to
        // move the point at all.
        if accepted && actual > NEGLIGIBLE * step.magnitude {
            stalled = 0;
        } else if accepted || trial == b {
            stalled += 1;
        }
        let move_limit = rho.iter().copied().fold(0.0, f64::max);
        adapt(&mut rho, &step.d, accepted, actual / predicted, rho_max);
        let record = Iteration {
            index: lps,
            b: trial.clone(),
            worst: trial_worst,
            incumbent: if accepted { trial_worst } else { worst },
            predicted,
            actual,
            move_limit,
            accepted,
            peaks: trial_peaks.len(),
        };
        if accepted {
            (b, peaks, worst) = (trial, trial_peaks, trial_worst);
        }
        log(&record);
        iterations.push(record);
        if stalled >= STALL_LIMIT {
            break Termination::NoProgress;
        }
    };
    Ok(Outcome {
        start,
        best: b,
        worst_start,
        worst_best: worst,
        peaks_start,
        peaks_best: peaks,
        iterations,
        termination,
        evaluations,
    })
}

/// `value < limit`, where a NaN is below too: it must never keep the run going.
fn below(value: f64, limit: f64) -> bool {
    !matches!(
        value.partial_cmp(&limit),
        Some(Ordering::Greater | Ordering::Equal)
    )
}

/// `value > limit`, where a NaN is not.
fn above(value: f64, limit: f64) -> bool {
    value.partial_cmp(&limit) == Some(Ordering::Greater)
}

/// The largest peak; no peaks at all is `-inf`, nothing left to lower.
fn worst_of(peaks: &[Peak]) -> f64 {
    peaks
        .iter()
        .map(|p| p.value)
        .fold(f64::NEG_INFINITY, f64::max)
}

struct Step {
    /// Scaled step, `delta b_i = s_i d_i`.
    d: Vec<f64>,
    /// The linearized largest peak at the step, computed from `d` itself rather than the LP's
    /// objective so that it carries no solver tolerance.
    model: f64,
    /// The size of the peaks and of their scaled gradients, the unit of "negligible".
    magnitude: f64,
}

fn linearized_step(
    lp: &mut LpSolver,
    vars: &[Variable],
    scale: &[f64],
    b: &[f64],
    peaks: &[Peak],
    worst: f64,
    rho: &[f64],
) -> Result<Step, Termination> {
    let n = vars.len();
    if let Some(p) = peaks.iter().find(|p| p.gradient.len() != n) {
        return Err(Termination::LpFailed(format!(
            "a peak has {} derivatives for {n} design variables",
            p.gradient.len()
        )));
    }
    let scaled: Vec<Vec<f64>> = peaks
        .iter()
        .map(|p| p.gradient.iter().zip(scale).map(|(g, s)| g * s).collect())
        .collect();
    let magnitude = peaks
        .iter()
        .map(|p| p.value.abs())
        .chain(scaled.iter().flatten().map(|g| g.abs()))
        .fold(0.0, f64::max);
    let f = if magnitude > 0.0 && magnitude.is_finite() {
        magnitude
    } else {
        1.0
    };
    let rows = scaled
        .iter()
        .map(|g| g.iter().map(|g| g / f).chain([-1.0]).collect())
        .collect();
    let rhs = peaks.iter().map(|p| (worst - p.value) / f).collect();
    let mut c = vec![0.0; n];
    c.push(1.0);
    let lower = (0..n)
        .map(|i| (-rho[i]).max((vars[i].lower - b[i]) / scale[i]))
        .chain([f64::NEG_INFINITY])
        .collect();
    let upper = (0..n)
        .map(|i| rho[i].min((vars[i].upper - b[i]) / scale[i]))
        .chain([f64::INFINITY])
        .collect();
    let problem = LpProblem {
        c,
        rows,
        rhs,
        lower,
        upper,
    };
    match lp.solve(&problem) {
        LpOutcome::Optimal { mut x, .. } => {
            x.truncate(n);
            let model = peaks
                .iter()
                .zip(&scaled)
                .map(|(p, g)| p.value + g.iter().zip(&x).map(|(g, d)| g * d).sum::<f64>())
                .fold(f64::NEG_INFINITY, f64::max);
            Ok(Step {
                d: x,
                model,
                magnitude: f,
            })
        }
        LpOutcome::Infeasible => Err(Termination::LpInfeasible),
        LpOutcome::Unbounded => Err(Termination::LpUnbounded),
        LpOutcome::Failed(why) => Err(Termination::LpFailed(why)),
    }
}

/// Trust-region style update of the relative move limits from `ratio = actual / predicted`.
fn adapt(rho: &mut [f64], d: &[f64], accepted: bool, ratio: f64, rho_max: f64) {
    // An accepted step has a number for `ratio` (at worst +inf, when its peaks vanished).
    if !accepted || ratio < POOR {
        // Halving alone may leave the next LP step unchanged when it was not limited by the
        // move limits; capping by the step just taken makes the next one strictly shorter.
        let longest = d.iter().map(|d| d.abs()).fold(0.0, f64::max);
        for r in rho.iter_mut() {
            *r = 0.5 * r.min(longest);
        }
    } else if ratio > GOOD {
        for (r, d) in rho.iter_mut().zip(d) {
            if d.abs() >= ACTIVE * *r {
                *r = (2.0 * *r).min(rho_max.max(*r));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn move_limits_shrink_below_the_rejected_step_and_grow_only_where_active() {
        let mut rho = vec![0.2, 0.2];
        adapt(&mut rho, &[0.05, -0.01], false, 1.0, 0.8);
        assert_eq!(rho, [0.025, 0.025]);
        let mut rho = vec![0.2, 0.2];
        adapt(&mut rho, &[0.2, -0.1], true, 0.9, 0.8);
        assert_eq!(rho, [0.4, 0.2]);
        adapt(&mut rho, &[0.4, 0.0], true, 0.5, 0.8);
        assert_eq!(rho, [0.4, 0.2]);
        adapt(&mut rho, &[-0.4, 0.0], true, 1.0, 0.5);
        assert_eq!(rho, [0.5, 0.2]);
    }
}
