//! Outputs of different units in one min-max are made dimensionless: each pair's `psi` is
//! divided by the square of a reference, its largest |P| in the window at the start point of
//! the study (`normalize = start`) or a declared one (`normalize = [10 kN*m, 2 MN]`). The
//! references stay fixed while a study moves, so the min-max compares the same quantities at
//! every trial point.

use super::{Normalized, NormalizedBy, ObjectiveValue};
use crate::model::*;
use crate::simulate::Run;

/// The reference of each pair (in the objective's order; `index`: the pairs' outputs in
/// `run`), or `None` when the objective is not normalized. With `normalize = start`, `run` is
/// the start point's; a pair that is zero throughout the window gets 0 (see
/// [`zero_reference`]).
pub fn references(run: &Run, objective: &Objective, index: &[usize]) -> Option<Vec<f64>> {
    match &objective.normalize {
        Normalize::None => None,
        Normalize::References(r) => Some(r.clone()),
        Normalize::Start => Some(
            index
                .iter()
                .map(|&o| largest_in_window(run, o, objective.window))
                .collect(),
        ),
    }
}

/// The label of the first pair whose reference is zero: nothing to divide by.
pub fn zero_reference(objective: &Objective, references: &[f64]) -> Option<String> {
    references
        .iter()
        .position(|&r| r <= 0.0)
        .map(|k| objective.pairs[k].label.clone())
}

/// The largest |P| of output `o` in `window`: over its output times and local maxima there,
/// and its values at the window's ends.
fn largest_in_window(run: &Run, o: usize, (a, b): (f64, f64)) -> f64 {
    let values = &run.outputs[o].values;
    let inside = run
        .times
        .iter()
        .zip(values)
        .filter(|(t, _)| **t >= a && **t <= b)
        .map(|(_, v)| v.abs());
    let peaks = run.peaks[o]
        .iter()
        .filter(|p| p.t >= a && p.t <= b)
        .map(|p| p.value.abs());
    let ends = [a, b].map(|t| at(&run.times, values, t).abs());
    inside.chain(peaks).chain(ends).fold(0.0, f64::max)
}

/// `values` at `t`, linear between the output times, the nearest beyond them.
fn at(times: &[f64], values: &[f64], t: f64) -> f64 {
    let i = times.partition_point(|&x| x < t);
    match i {
        _ if values.is_empty() => return 0.0,
        0 => return values[0],
        _ if i == times.len() => return values[i - 1],
        _ => {}
    }
    let w = (t - times[i - 1]) / (times[i] - times[i - 1]);
    (1.0 - w) * values[i - 1] + w * values[i]
}

/// Divides one value's `psi` and gradient by `reference^2`. A zero reference leaves it as it
/// is: the pair is zero throughout the window, and so is its value.
pub(super) fn apply(v: &mut ObjectiveValue, reference: f64, by: NormalizedBy) {
    if reference > 0.0 {
        let s = 1.0 / (reference * reference);
        v.psi *= s;
        v.gradient.iter_mut().for_each(|g| *g *= s);
    }
    v.psi_unit = match v.kind {
        super::Measure::Peak => "1".into(),
        super::Measure::Integral => "s".into(),
    };
    v.normalized = Some(Normalized { reference, by });
}
