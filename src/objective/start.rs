//! What an optimization fixes at its start point: the references of `normalize = start`, and
//! whether the drive is still running up at the window's end (W0602). An objective with
//! nothing to lower there (an output without a reference, integrals of outputs that are zero)
//! is refused, with the output named.

use super::{references, values, zero_reference};
use crate::model::*;
use crate::simulate::running_up::{self, End, RunningUp};
use crate::simulate::Run;
use std::fmt;

/// The start point's references (`None`: not normalized) and warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StartPoint {
    pub references: Option<Vec<f64>>,
    pub warnings: Vec<RunningUp>,
}

/// A pair zero throughout the window at the start: with `normalize = start` it has no
/// reference; for an integral objective (every pair zero) nothing to lower.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroOutput {
    pub pair: String,
    pub window: (f64, f64),
    pub normalized: bool,
}

impl fmt::Display for ZeroOutput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` is zero throughout the window {} s .. {} s at the start values, so {}",
            self.pair,
            self.window.0,
            self.window.1,
            if self.normalized {
                "`normalize = start` has no reference for it"
            } else {
                "its integral has nothing to lower"
            }
        )
    }
}

impl ZeroOutput {
    /// Nothing to minimize in the window, as a window without peaks.
    pub fn code(&self) -> &'static str {
        "E0602"
    }

    pub fn hint(&self) -> String {
        if self.normalized {
            "move the window to where the output moves, or declare the references: \
             `normalize = [REF1, REF2, ...]`"
                .into()
        } else {
            "move the window to where the outputs move (after the motors' switch-on), or check \
             with `drivec simulate` that they move in it"
                .into()
        }
    }
}

/// The start point of an optimization of `objective` from its start run (`index`: the pairs'
/// outputs, `speeds`: each motor's speed output).
pub fn start_point(
    model: &Model,
    sim: &Simulate,
    run: &Run,
    objective: &Objective,
    index: &[usize],
    speeds: &[usize],
) -> Result<StartPoint, ZeroOutput> {
    let window = objective.window;
    let refs = references(run, objective, index);
    if let Some(pair) = refs.as_deref().and_then(|r| zero_reference(objective, r)) {
        let normalized = true;
        return Err(ZeroOutput {
            pair,
            window,
            normalized,
        });
    }
    // Peaks of zero are never found; integrals of zero are, with nothing to lower.
    let start = values(run, objective, index, refs.as_deref());
    if objective.kind == ObjectiveKind::Integral && start.iter().all(|v| v.psi == 0.0) {
        let pair = objective.pairs[0].label.clone();
        let normalized = false;
        return Err(ZeroOutput {
            pair,
            window,
            normalized,
        });
    }
    Ok(StartPoint {
        references: refs,
        warnings: running_up::check(model, sim, run, speeds, window.1, End::Window),
    })
}
