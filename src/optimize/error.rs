//! Why an optimization could not give a result: each cause with its code and a hint for it.

use super::constraints::MeasureError;
use crate::diag::Diagnostic;
use crate::simulate::{self, SimError};
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum OptError {
    /// The source does not check at a trial point (`point` as for `Simulation`); the
    /// diagnostics point into the sources that were checked.
    Model {
        point: Vec<(String, f64, String)>,
        diagnostics: Vec<Diagnostic>,
    },
    /// A simulation failed, at the start values or at a trial point (`point`: each varied
    /// variable's name, value and unit).
    Simulation {
        point: Vec<(String, f64, String)>,
        start: bool,
        error: SimError,
    },
    /// A constraint could not be measured at the start or a trial point.
    Constraint {
        point: Vec<(String, f64, String)>,
        start: bool,
        error: MeasureError,
    },
    /// The start has no peak in the objective's window; `switch_on` is the earliest time a
    /// motor is switched on, when that is not before the window's end.
    NoPeaks {
        window: (f64, f64),
        switch_on: Option<f64>,
    },
    /// Nothing to lower at the start: an output that is zero throughout the window.
    ZeroOutput(crate::objective::ZeroOutput),
}

impl fmt::Display for OptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptError::Model { point, diagnostics } => {
                let first = diagnostics.iter().find(|d| d.is_error());
                write!(
                    f,
                    "the model does not check at the trial point {}: {}",
                    shown_point(point),
                    first.map_or("(no message)".to_string(), |d| format!(
                        "{}: {}",
                        d.code, d.message
                    ))
                )
            }
            OptError::Simulation {
                point,
                start,
                error,
            } => {
                let at = if *start {
                    "at the start values"
                } else {
                    "at the trial point"
                };
                write!(
                    f,
                    "the simulation failed {at} {}: {error}",
                    shown_point(point)
                )
            }
            OptError::Constraint {
                point,
                start,
                error,
            } => {
                let at = if *start {
                    "at the start values"
                } else {
                    "at the trial point"
                };
                write!(
                    f,
                    "a constraint cannot be measured {at} {}: {error}",
                    shown_point(point)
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
            OptError::Model { .. } => "E0601",
            OptError::Simulation { error, .. } => error.code(),
            OptError::Constraint { error, .. } => error.code(),
            OptError::NoPeaks { .. } => "E0602",
            OptError::ZeroOutput(z) => z.code(),
        }
    }

    /// What to do about it, for the actual cause.
    pub fn hint(&self) -> String {
        match self {
            OptError::Model { .. } => {
                "every value within the design bounds must give a valid model: \
                 narrow the bounds to the values the model accepts"
                    .into()
            }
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
            OptError::Constraint { error, .. } => error.hint(),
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

/// `k = 2e5 N*m/rad, Lm = 0.0143 H`.
fn shown_point(point: &[(String, f64, String)]) -> String {
    let values: Vec<String> = point
        .iter()
        .map(|(name, v, unit)| format!("{name} = {v:e} {unit}").trim_end().to_string())
        .collect();
    values.join(", ")
}
