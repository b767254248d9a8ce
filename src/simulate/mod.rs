//! `drivec simulate`: the coupled electromechanical transient with forward sensitivities.
//!
//! The run is cut at every event (switch-on, voltage steps and dips, frequency ramps, load
//! steps): the integrator stops exactly there and restarts at order 1, so no step straddles
//! a discontinuity. States and sensitivities are continuous across events whose times do not
//! depend on a design variable (the only kind accepted with sensitivities).

pub mod carrier;
pub mod coupled;
pub mod motor_part;
pub mod newton;
pub mod operating;
pub mod peaks;
pub mod probes;
pub mod runaway;
pub use operating::{operating_point, OperatingPoint};
pub mod running_up;
pub mod steady;
pub mod supply;
pub mod tolerance;
mod transient;

use crate::assemble::{self, AssembleError};
use crate::model::*;
use crate::ode::{Failure, Stats};
use coupled::Coupled;
pub use peaks::Peak;
use std::fmt;
use transient::Transient;

#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    Assemble(AssembleError),
    /// Something this version does not simulate, named.
    NotYet(String),
    /// A sensitivity to a design variable that moves an event in time (its jump terms are not
    /// implemented): which event.
    EventSensitivity(String),
    /// `initial = steady` found no operating point: why.
    Steady(String),
    /// The integrator stopped: when and why.
    Integration {
        failure: Failure,
        cause: String,
    },
    /// A rotor turned far above any synchronous speed of its supply.
    Runaway(runaway::Runaway),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Assemble(e) => write!(f, "{e}"),
            SimError::NotYet(what) => write!(f, "{what} cannot be simulated yet"),
            SimError::EventSensitivity(what) => write!(
                f,
                "a sensitivity to {what} cannot be computed yet: the time of an event depends on a varied design variable"
            ),
            SimError::Steady(why) => write!(f, "no steady operating point to start from: {why}"),
            SimError::Runaway(r) => write!(
                f,
                "the drive runs away: the rotor `{}` of motor `{}` turns at {:.4e} rad/s at t = {} s, more than {} times the synchronous speed of its supply ({:.4e} rad/s)",
                r.node,
                r.motor,
                r.speed,
                seconds(r.t),
                runaway::FACTOR,
                r.synchronous
            ),
            SimError::Integration { failure, cause } => match failure {
                Failure::StepTooSmall { t, h } => write!(
                    f,
                    "the step size collapsed to {h:.3e} s at t = {} s: {cause}",
                    seconds(*t)
                ),
                Failure::Singular { t, .. } => {
                    write!(f, "the Newton matrix is singular at t = {} s: {cause}", seconds(*t))
                }
                Failure::NotFinite { t } => {
                    write!(f, "the state is not finite at t = {} s: {cause}", seconds(*t))
                }
                Failure::TooManySteps { t, steps, h } => write!(
                    f,
                    "the run took its {steps} steps (`max_steps`) by t = {} s, at a step size of {h:.3e} s: {cause}",
                    seconds(*t)
                ),
            },
        }
    }
}

/// A time for a message: microseconds after the start must not read as 0.000000 s.
fn seconds(t: f64) -> String {
    if t != 0.0 && t.abs() < 1e-3 {
        format!("{t:.3e}")
    } else {
        format!("{t:.6}")
    }
}

impl std::error::Error for SimError {}

impl SimError {
    /// The diagnostic code `drivec explain` knows.
    pub fn code(&self) -> &'static str {
        match self {
            SimError::Assemble(e) => e.code(),
            SimError::NotYet(_) => "E0501",
            SimError::EventSensitivity(_) => "E0508",
            SimError::Steady(_) => "E0502",
            SimError::Runaway(_) => "E0507",
            SimError::Integration { failure, .. } => match failure {
                Failure::StepTooSmall { .. } => "E0503",
                Failure::Singular { .. } => "E0504",
                Failure::NotFinite { .. } => "E0505",
                Failure::TooManySteps { .. } => "E0506",
            },
        }
    }
}

impl From<AssembleError> for SimError {
    fn from(e: AssembleError) -> SimError {
        SimError::Assemble(e)
    }
}

/// One output over time, with its sensitivities: `sensitivities[k][j]` is dP/db at time j for
/// the run's `vary[k]`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Series {
    pub label: String,
    pub unit: String,
    pub values: Vec<f64>,
    #[serde(rename = "sens")]
    pub sensitivities: Vec<Vec<f64>>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Run {
    pub analysis: String,
    pub times: Vec<f64>,
    pub outputs: Vec<Series>,
    /// The design variables of the sensitivities (reports name them from the model).
    #[serde(skip)]
    pub vary: Vec<DesignId>,
    pub stats: Stats,
    /// For the state and then each sensitivity, the accepted steps whose error was the
    /// largest of them: which one set the step size (a sensitivity's often does, and then
    /// it, not the state, sets the run's cost).
    pub leading_errors: Vec<usize>,
    /// Per output, every local maximum of P^2 in the run, in time order.
    pub peaks: Vec<Vec<Peak>>,
    /// The stacked final state `[y; s_1; ..]`, in the coupled system's order.
    #[serde(skip)]
    pub final_state: Vec<f64>,
}

/// Settings that the source does not give.
#[derive(Clone, Debug, Default)]
pub struct Settings {
    /// Overrides the analysis' tolerances (for convergence studies).
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// Which sensitivities to integrate.
    pub sensitivities: Sensitivities,
}

/// Which sensitivities a run integrates.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Sensitivities {
    /// The analysis' own `vary`.
    #[default]
    OfAnalysis,
    /// None: the state alone.
    Off,
    /// To these design variables, whatever the analysis says.
    To(Vec<DesignId>),
}

/// Runs simulation `sim` of `model`.
pub fn simulate(model: &Model, sim: &Simulate, settings: &Settings) -> Result<Run, SimError> {
    simulate_with(model, sim, settings, &mut |_| {})
}

/// As [`simulate`], calling `progress(t)` after every step.
pub fn simulate_with(
    model: &Model,
    sim: &Simulate,
    settings: &Settings,
    progress: &mut dyn FnMut(f64),
) -> Result<Run, SimError> {
    let rtol = settings.rtol.unwrap_or(sim.rtol);
    let atol = settings.atol.unwrap_or(sim.atol);
    let vary = match &settings.sensitivities {
        Sensitivities::OfAnalysis => sim.vary.clone(),
        Sensitivities::Off => Vec::new(),
        Sensitivities::To(ids) => ids.clone(),
    };
    let mut transient = Transient::new(model, sim, vary, (rtol, atol))?;
    let mut y = transient.start()?;
    let guard = transient.guard();
    let (mut t, mut h) = (sim.start, None);
    for stop in transient.stops() {
        h = Some(transient.segment(&guard, (t, &mut y), (stop, h), progress)?);
        t = stop;
    }
    Ok(transient.finish(y))
}

/// What the user can do about a failure.
pub fn hint(e: &SimError) -> String {
    let h = match e {
        SimError::Assemble(a @ AssembleError::Eliminated { .. }) => return a.hint(),
        SimError::Steady(_) => {
            "a steady start needs a drive that turns freely as one body, with motors switched on at the start that can carry the load; otherwise use `initial = rest`"
        }
        SimError::Runaway(_) => {
            "a load drives the train harder than the motors can brake it: check the sign and the size of the loads (a braking torque is positive) and their units"
        }
        SimError::EventSensitivity(_) => {
            "leave the design variables that set event times out of `vary` (or simulate without `--sens`); their values may still change between runs"
        }
        SimError::Assemble(_) | SimError::NotYet(_) => {
            "this part of the model cannot be simulated by this version; simulate a model without it, or use `drivec modes` for its modal view"
        }
        SimError::Integration { failure, .. } => match failure {
            Failure::StepTooSmall { .. } => {
                "loosen `rtol`/`atol`, or look for a discontinuity or a runaway at that time (an unbraked load, a motor without supply)"
            }
            Failure::Singular { .. } => {
                "every coordinate needs mass or inertia, and every motor positive inductances: check the part named above"
            }
            Failure::NotFinite { .. } => {
                "the model diverges: check signs of stiffness and damping, and that loads brake"
            }
            Failure::TooManySteps { .. } => {
                "check the model's frequencies and stiffnesses against their units; if the run is meant to be this long, raise `max_steps` in the simulate block"
            }
        },
    };
    h.to_string()
}

/// A cause in the drive's terms: the coordinate a singular matrix fails on.
fn describe(model: &Model, sys: &assemble::System, c: &Coupled, f: &Failure) -> String {
    match f {
        Failure::Singular { index: None, .. } => "it holds values that are not finite or is \
             singular to rounding, with no one coordinate to blame (values many orders of \
             magnitude apart?)"
            .into(),
        Failure::Singular { index: Some(i), .. } => {
            let i = *i;
            if i < c.ne {
                let m = c
                    .motors
                    .iter()
                    .find(|m| i >= m.offset && i < m.offset + m.mx.n);
                format!(
                    "in the currents of motor `{}` (check its inductances)",
                    m.map_or("", |m| m.name.as_str())
                )
            } else {
                let d = (i - c.ne) % c.n;
                let (node, axis) = sys.dofs.dofs[d];
                format!(
                    "at coordinate {} of node `{}` (a node without mass or inertia on it?)",
                    axis.name(),
                    model.nodes[node.0].name
                )
            }
        }
        Failure::StepTooSmall { .. } => {
            "the tolerances may be too tight, or the model has a discontinuity or a \
             finite-time blow-up there"
                .into()
        }
        Failure::NotFinite { .. } => "the motion diverges (an unstable model?)".into(),
        Failure::TooManySteps { .. } => "something in the model moves far faster than the \
             run is long (a supply frequency, a stiff part without damping)"
            .into(),
    }
}
