//! The integral objective: `I = integral of P^2 dt` over the window, by the trapezoid rule on
//! the run's output times with the window's ends interpolated linearly. Its gradient is the
//! exact derivative of that same sum (`2 P dP/db` at each point, the ends' interpolation
//! weights being fixed), so it matches differences of whole runs on a fixed output grid.

use super::{squared_unit, Measure, ObjectiveValue};
use crate::simulate::Run;

/// The integral of `P^2` of output `o` of `run` over `window`.
pub(super) fn of(run: &Run, o: usize, window: (f64, f64)) -> ObjectiveValue {
    let series = &run.outputs[o];
    let (psi, gradient) =
        integral_of_squares(&run.times, &series.values, &series.sensitivities, window);
    ObjectiveValue {
        label: series.label.clone(),
        unit: series.unit.clone(),
        rank: 1,
        t: window.1,
        value: (psi / (window.1 - window.0)).sqrt(),
        psi,
        gradient,
        kind: Measure::Integral,
        window,
        psi_unit: format!("{}*s", squared_unit(&series.unit)),
        normalized: None,
    }
}

/// `integral of P^2 dt` over `window` and its derivative for each sensitivity (`sens[k][i]`
/// is `dP/db_k` at `times[i]`): the trapezoid rule over the output times inside the window
/// and the window's ends, where P and dP/db are interpolated linearly. Outside the output
/// times the nearest value holds.
pub fn integral_of_squares(
    times: &[f64],
    values: &[f64],
    sens: &[Vec<f64>],
    window: (f64, f64),
) -> (f64, Vec<f64>) {
    let (a, b) = window;
    let mut total = 0.0;
    let mut gradient = vec![0.0; sens.len()];
    // Interpolation weights of segment i at time t.
    let point = |i: usize, t: f64| -> (f64, f64) {
        let w = ((t - times[i]) / (times[i + 1] - times[i])).clamp(0.0, 1.0);
        (1.0 - w, w)
    };
    let lerp = |v: &[f64], i: usize, (p, q): (f64, f64)| p * v[i] + q * v[i + 1];
    for i in 0..times.len().saturating_sub(1) {
        let (l, r) = (times[i].max(a), times[i + 1].min(b));
        if r <= l {
            continue;
        }
        let (wl, wr) = (point(i, l), point(i, r));
        let (pl, pr) = (lerp(values, i, wl), lerp(values, i, wr));
        let h = r - l;
        total += 0.5 * h * (pl * pl + pr * pr);
        for (g, s) in gradient.iter_mut().zip(sens) {
            *g += h * (pl * lerp(s, i, wl) + pr * lerp(s, i, wr));
        }
    }
    // A window inside one output time or beyond the run: the nearest value holds there.
    let (first, last) = (times.first().copied(), times.last().copied());
    for (from, to, j) in [
        (a, first.map_or(a, |f| f.min(b)), 0),
        (
            last.map_or(b, |l| l.max(a)),
            b,
            times.len().saturating_sub(1),
        ),
    ] {
        if to > from && !values.is_empty() {
            let p = values[j];
            total += (to - from) * p * p;
            for (g, s) in gradient.iter_mut().zip(sens) {
                *g += (to - from) * 2.0 * p * s[j];
            }
        }
    }
    (total, gradient)
}

#[cfg(test)]
mod tests {
    use super::integral_of_squares;
    use std::f64::consts::PI;

    /// P = A sin(w t) on a fine grid over whole periods: the integral of P^2 is A^2 T / 2
    /// (the mean of sin^2 over a period is 1/2), and the trapezoid rule is exact for it up
    /// to rounding over whole periods of an equally spaced grid (its error terms are
    /// periodic). The window's ends between grid points are interpolated.
    #[test]
    fn integral_of_a_sine_squared() {
        let (amp, f) = (3.0, 50.0);
        let n = 2000;
        let times: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-4).collect();
        let values: Vec<f64> = times
            .iter()
            .map(|t| amp * (2.0 * PI * f * t).sin())
            .collect();
        // dP/dA = sin(w t): d(integral)/dA = A T.
        let sens = vec![values.iter().map(|v| v / amp).collect::<Vec<f64>>()];
        let (i, g) = integral_of_squares(&times, &values, &sens, (0.0, 0.2));
        let exact = amp * amp * 0.2 / 2.0;
        assert!((i - exact).abs() < 1e-12 * exact, "{i} vs {exact}");
        assert!((g[0] - amp * 0.2).abs() < 1e-12, "{}", g[0]);
        // Ends between output times: linear interpolation, so a constant P gives P^2 (b - a).
        let flat = vec![2.0; times.len()];
        let (c, _) = integral_of_squares(&times, &flat, &[], (0.01234, 0.05678));
        assert!((c - 4.0 * (0.05678 - 0.01234)).abs() < 1e-14, "{c}");
        // Beyond the output times the nearest value holds.
        let (c, _) = integral_of_squares(&times, &flat, &[], (-0.1, 0.3));
        assert!((c - 4.0 * 0.4).abs() < 1e-13, "{c}");
    }

    /// The gradient is the derivative of the sum itself: against central differences of the
    /// sum with perturbed values, ends interpolated.
    #[test]
    fn gradient_is_the_derivative_of_the_sum() {
        let times = [0.0, 0.1, 0.25, 0.3, 0.5];
        let p = [1.0, -2.0, 0.5, 3.0, 1.5];
        let dp = [0.3, 1.0, -0.7, 0.2, 0.9];
        let window = (0.05, 0.42);
        let (_, g) = integral_of_squares(&times, &p, &[dp.to_vec()], window);
        let h = 1e-6;
        let shifted = |s: f64| -> Vec<f64> { p.iter().zip(&dp).map(|(p, d)| p + s * d).collect() };
        let (up, _) = integral_of_squares(&times, &shifted(h), &[], window);
        let (down, _) = integral_of_squares(&times, &shifted(-h), &[], window);
        let fd = (up - down) / (2.0 * h);
        assert!((g[0] - fd).abs() < 1e-8, "{} vs {fd}", g[0]);
    }
}
