//! Which coupled eigenvalue is which mode: its electrical participation, and the mechanics-only
//! mode it continues, by the mass-weighted correlation of the mechanical part of its shape
//! with that mode's shape (`|phi^T M q|^2 / (phi^T M phi  q^H M q)`, 1 for the same shape).

use super::eigen::Eigen;
use super::point::Point;
use super::{CoupledMode, Damped, Kind, ELECTRICAL};
use crate::modal::ModeSet;
use faer::c64;

/// An eigenvalue below this fraction of the largest is the drive's free angle.
const ZERO: f64 = 1e-9;

/// One candidate per eigenvalue pair (`Im >= 0`), with its electrical share and kind.
struct Candidate {
    index: usize,
    electrical: f64,
    kind: Kind,
}

fn candidates(p: &Point, e: &Eigen) -> Vec<Candidate> {
    let ne = p.cs.ne;
    let len = e.values.len();
    let rho = e.values.iter().map(|l| l.norm()).fold(0.0, f64::max);
    // Without left eigenvectors (the uncoupled mechanics, whose modes are wholly electrical or
    // wholly mechanical), where the right eigenvector lies tells the same.
    let with_left = e.left.nrows() == len;
    (0..len)
        .filter(|&i| e.values[i].im >= 0.0)
        .map(|i| {
            let part = |k: usize| {
                if with_left {
                    (e.left[(i, k)] * e.right[(k, i)]).norm()
                } else {
                    e.right[(k, i)].norm()
                }
            };
            let total: f64 = (0..len).map(part).sum();
            let electrical = if total > 0.0 {
                (0..ne).map(part).sum::<f64>() / total
            } else {
                0.0
            };
            let kind = if e.values[i].norm() <= ZERO * rho {
                Kind::Rotation
            } else if electrical >= ELECTRICAL {
                Kind::Electrical
            } else if electrical > 1.0 - ELECTRICAL {
                Kind::Electromechanical
            } else {
                Kind::Mechanical
            };
            Candidate {
                index: i,
                electrical,
                kind,
            }
        })
        .collect()
}

/// The correlation of mode `i`'s mechanical coordinates with the mass-normalized `phi`.
fn correlation(p: &Point, e: &Eigen, i: usize, phi: &[f64]) -> f64 {
    let (ne, n) = (p.cs.ne, p.cs.n);
    let q: Vec<c64> = (0..n).map(|k| e.right[(ne + k, i)]).collect();
    let mut mq = vec![c64::new(0.0, 0.0); n];
    for &(r, c, v) in &p.sys.m.0 {
        mq[r] += q[c] * v;
    }
    let cross: c64 = (0..n).map(|k| mq[k] * phi[k]).sum();
    let own: f64 = (0..n).map(|k| (q[k].conj() * mq[k]).re).sum();
    if own > 0.0 {
        cross.norm_sqr() / own
    } else {
        0.0
    }
}

/// The coupled modes worth showing: every mode that is not mechanical, and for each
/// mechanics-only mode the coupled one that continues it; by natural frequency.
pub fn modes(p: &Point, e: &Eigen, uncoupled: &ModeSet) -> Vec<CoupledMode> {
    let cands = candidates(p, e);
    let mut paired: Vec<Option<(usize, f64)>> = vec![None; cands.len()];
    for (j, m) in uncoupled.modes.iter().enumerate() {
        let fits = |c: &Candidate| {
            if m.rigid_body {
                c.kind == Kind::Rotation
            } else {
                matches!(c.kind, Kind::Mechanical | Kind::Electromechanical)
            }
        };
        let best = (0..cands.len())
            .filter(|&k| paired[k].is_none() && fits(&cands[k]))
            .map(|k| (k, correlation(p, e, cands[k].index, &m.shape)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, mac)) = best {
            paired[k] = Some((j, mac));
        }
    }
    let mut out: Vec<CoupledMode> = cands
        .iter()
        .zip(paired)
        .filter(|(c, pair)| c.kind != Kind::Mechanical || pair.is_some())
        .map(|(c, pair)| CoupledMode {
            lambda: e.values[c.index],
            // The free angle's eigenvalue is zero but for rounding, whose sign means nothing.
            damped: if c.kind == Kind::Rotation {
                Damped::of(c64::new(0.0, 0.0))
            } else {
                Damped::of(e.values[c.index])
            },
            electrical: c.electrical,
            kind: c.kind,
            uncoupled: pair,
            without_motor: None,
            sensitivities: Vec::new(),
        })
        .collect();
    out.sort_by(|a, b| {
        (a.damped.natural, a.lambda.im)
            .partial_cmp(&(b.damped.natural, b.lambda.im))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

/// Each mode's counterpart in the mechanics without the motor's coupling (`removed`): the
/// mechanical eigenvalue whose shape best matches the same mechanics-only mode.
pub fn without_motor(p: &Point, removed: &Eigen, uncoupled: &ModeSet, modes: &mut [CoupledMode]) {
    let cands = candidates(p, removed);
    for m in modes.iter_mut() {
        let Some((j, _)) = m.uncoupled else { continue };
        let u = &uncoupled.modes[j];
        if u.rigid_body {
            continue;
        }
        let best = cands
            .iter()
            .filter(|c| c.kind == Kind::Mechanical)
            .map(|c| (c.index, correlation(p, removed, c.index, &u.shape)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        m.without_motor = best.map(|(i, _)| Damped::of(removed.values[i]));
    }
}

/// The position of eigenvalue `l` among `e`'s.
pub fn index_of(e: &Eigen, l: c64) -> usize {
    e.values
        .iter()
        .position(|v| *v == l)
        .expect("a mode's eigenvalue is one of the solve's")
}
