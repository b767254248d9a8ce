//! Peaks of an output: the local maxima of `psi = P^2` (the paper's objective), found between
//! steps where `d psi/dt = 2 P P'` turns from positive to negative, and located inside the
//! step on the integrator's own interpolant (not at the nearest step or grid point). At a peak
//! `d psi/dt = 0`, so `d psi/db = 2 P dP/db` there: the peak's shift in time adds nothing.

use serde::Serialize;

/// One local maximum of P^2.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    pub t: f64,
    /// P at the peak (its sign says which way the torque or force acts).
    pub value: f64,
    /// d psi / db for each sensitivity parameter, `psi = P^2`.
    pub gradient: Vec<f64>,
}

/// The sign of `d psi/dt` at the last step end, per output.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    last: Vec<Option<f64>>,
}

impl Tracker {
    pub fn new(outputs: usize) -> Tracker {
        Tracker {
            last: vec![None; outputs],
        }
    }

    /// Records `g = P P'` of output `o` at a step end; true when a maximum of P^2 lies in the
    /// step just taken.
    pub fn rises_then_falls(&mut self, o: usize, g: f64) -> bool {
        let before = self.last[o].replace(g);
        matches!(before, Some(b) if b > 0.0 && g <= 0.0)
    }

    /// Forgets the last step (after an event, where P' may jump).
    pub fn restart(&mut self) {
        self.last.iter_mut().for_each(|g| *g = None);
    }
}

/// The `t` in `[a, b]` where `f` is largest, for `f` unimodal there (golden-section search to
/// round-off of the interval).
pub fn argmax(a: f64, b: f64, f: &mut dyn FnMut(f64) -> f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if b - a <= 4.0 * f64::EPSILON * b.abs().max(a.abs()).max(1e-300) {
            break;
        }
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = f(x2);
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = f(x1);
        }
    }
    if f1 > f2 {
        x1
    } else {
        x2
    }
}

/// The `count` largest peaks with `t` in `window`, largest first.
pub fn largest(peaks: &[Peak], count: usize, window: (f64, f64)) -> Vec<Peak> {
    distinct(peaks, count, 0.0, window)
}

/// The `count` largest peaks with `t` in `window` that are at least `separation` apart,
/// largest first: greedily, a peak within `separation` of a larger one already counted is
/// skipped. Adjacent cycles of one oscillation are one event; a separation longer than its
/// period counts only the largest of them.
pub fn distinct(peaks: &[Peak], count: usize, separation: f64, window: (f64, f64)) -> Vec<Peak> {
    let mut v: Vec<&Peak> = peaks
        .iter()
        .filter(|p| p.t >= window.0 && p.t <= window.1)
        .collect();
    // Stable: equal peaks keep their order in time.
    v.sort_by(|a, b| (b.value * b.value).total_cmp(&(a.value * a.value)));
    let mut out: Vec<Peak> = Vec::new();
    for p in v {
        if out.len() == count {
            break;
        }
        if out.iter().all(|q| (q.t - p.t).abs() >= separation) {
            out.push(p.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peak(t: f64, value: f64) -> Peak {
        Peak {
            t,
            value,
            gradient: vec![],
        }
    }

    /// A beat of three adjacent cycles 0.25 s apart (largest in the middle) and two later,
    /// smaller events: with a separation of 0.5 s the beat counts once. Times are binary
    /// fractions, so the separations compare exactly.
    #[test]
    fn separation_counts_each_event_once() {
        let list = [
            peak(1.0, 9.0),
            peak(1.25, -10.0),
            peak(1.5, 9.5),
            peak(4.0, 6.0),
            peak(4.25, 5.0),
            peak(8.0, 8.0),
        ];
        let times = |v: Vec<Peak>| v.iter().map(|p| p.t).collect::<Vec<_>>();
        let all = (0.0, 10.0);
        let every = times(distinct(&list, 3, 0.0, all));
        assert_eq!(every, [1.25, 1.5, 1.0]);
        assert_eq!(every, times(largest(&list, 3, all)));
        assert_eq!(times(distinct(&list, 3, 0.5, all)), [1.25, 8.0, 4.0]);
        // A peak exactly `separation` away counts.
        assert_eq!(times(distinct(&list, 2, 0.25, all)), [1.25, 1.5]);
        // The window applies first: a larger peak outside it hides nothing inside.
        assert_eq!(times(distinct(&list, 2, 0.5, (1.3, 5.0))), [1.5, 4.0]);
        // Fewer distinct peaks than asked for: all of them.
        assert_eq!(times(distinct(&list, 10, 7.0, all)), [1.25]);
    }

    #[test]
    fn golden_section_finds_the_maximum() {
        let t = argmax(0.0, 2.0, &mut |x| -(x - 0.7f64).powi(2) + 3.0);
        assert!((t - 0.7).abs() < 1e-7, "{t}");
        let t = argmax(0.1, 0.15, &mut |x| (40.0 * x).sin().powi(2));
        assert!((t - 3.0 * std::f64::consts::PI / 80.0).abs() < 1e-7, "{t}");
    }
}
