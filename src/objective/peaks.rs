//! Peak objectives: the `count` largest local maxima of `psi = P^2` of one output in the
//! window, counted ones at least `separation` apart, with `dpsi/db = 2 P dP/db` at each (the
//! peak's shift in time adds nothing, since `dpsi/dt = 0` there).

use super::{squared_unit, Measure, ObjectiveValue};
use crate::simulate::{peaks, Run};

/// The peaks of output `o` of `run`, largest first.
pub(super) fn of(
    run: &Run,
    o: usize,
    count: usize,
    separation: f64,
    window: (f64, f64),
) -> Vec<ObjectiveValue> {
    let series = &run.outputs[o];
    peaks::distinct(&run.peaks[o], count, separation, window)
        .into_iter()
        .enumerate()
        .map(|(rank, p)| ObjectiveValue {
            label: series.label.clone(),
            unit: series.unit.clone(),
            rank: rank + 1,
            t: p.t,
            value: p.value,
            psi: p.value * p.value,
            gradient: p.gradient,
            kind: Measure::Peak,
            window,
            psi_unit: squared_unit(&series.unit),
            normalized: None,
        })
        .collect()
}
