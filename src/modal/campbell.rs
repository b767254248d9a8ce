//! The Campbell diagram: the spinning drive's natural frequencies over a range of speeds, the
//! excitations that grow with speed (orders of the motor's revolution, and each mesh's tooth
//! passing), and the critical speeds where a frequency meets an excitation.
//!
//! Modes are followed by rank (the i-th lowest at every speed), as most Campbell tools do: two
//! modes that cross swap lines there. A critical speed is found between two speeds of the
//! grid where a mode's frequency minus the excitation changes sign, by the secant method on
//! fresh eigen-solves, to [`CRITICAL_TOL`] relative.

use super::whirl::{Derivatives, Spinning, SpinningMode};
use super::{rigid, ModalError};
use crate::assemble;
use crate::model::{DofSet, Model};
use std::f64::consts::PI;

/// Relative accuracy of a critical speed.
const CRITICAL_TOL: f64 = 1e-9;

/// Secant steps at most per crossing (it converges in a handful on smooth frequencies).
const SECANT_STEPS: usize = 30;

/// An excitation whose frequency is `per_rad_s * speed` (Hz, speed in rad/s).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Excitation {
    /// `1x`, `2x`, `mesh m12 (23 x 1.000)`.
    pub label: String,
    /// Excitations per revolution of the motor's rotor.
    pub order: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Critical {
    /// The motor's speed, rad/s.
    pub speed: f64,
    /// d speed / d b (rad/s per SI unit) for each design variable that moves no gear ratio:
    /// from `omega(W, b) = n W`, `dW/db = -(d omega/db) / (d omega/dW - n)`. Empty where the
    /// mode touches the excitation without crossing it (the derivative is not defined).
    #[serde(skip)]
    pub sensitivities: Vec<(crate::model::DesignId, f64)>,
    /// The frequency there (Hz): the excitation's and the mode's.
    pub frequency: f64,
    /// The mode's rank at that speed (1-based, elastic modes only).
    pub mode: usize,
    pub excitation: usize,
    pub whirl: super::whirl::Whirl,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Campbell {
    pub set: DofSet,
    /// The motor's speeds, rad/s.
    pub speeds: Vec<f64>,
    /// Per speed, the lowest elastic modes.
    pub modes: Vec<Vec<SpinningMode>>,
    pub excitations: Vec<Excitation>,
    pub critical: Vec<Critical>,
    pub rigid_body_modes: usize,
}

/// The Campbell diagram of `model` in `set`: the lowest `count` elastic modes at each of
/// `speeds` (rad/s of the first motor), with the excitation `orders` and every mesh's tooth
/// passing.
pub fn campbell(
    model: &Model,
    set: DofSet,
    count: usize,
    speeds: &[f64],
    orders: &[f64],
) -> Result<Campbell, ModalError> {
    let sys = assemble::assemble(model, set)?;
    let rigid = rigid::count(&sys);
    let spinning = Spinning::new(model, sys);
    let modes = speeds
        .iter()
        .map(|&w| spinning.modes_at(w, count, rigid))
        .collect::<Result<Vec<_>, _>>()?;
    let excitations = excitations(model, orders);
    let mut critical = Vec::new();
    for (e, ex) in excitations.iter().enumerate() {
        let line = |w: f64| ex.order * w / (2.0 * PI);
        for rank in 0..count {
            for k in 1..speeds.len() {
                let (Some(a), Some(b)) = (modes[k - 1].get(rank), modes[k].get(rank)) else {
                    continue;
                };
                let (da, db) = (
                    a.frequency - line(speeds[k - 1]),
                    b.frequency - line(speeds[k]),
                );
                if da == 0.0 || da.signum() == db.signum() {
                    continue;
                }
                let found = crossing(
                    &spinning,
                    rigid,
                    rank,
                    line,
                    (speeds[k - 1], da),
                    (speeds[k], db),
                )?;
                let Some(speed) = found else { continue };
                // The whirl and the sensitivities at the crossing, from one solve with
                // eigenvectors.
                let Some(d) = spinning.derivatives_at(speed, rank, rigid)? else {
                    continue;
                };
                critical.push(Critical {
                    speed,
                    sensitivities: critical_sensitivities(&d, ex.order),
                    frequency: line(speed),
                    mode: rank + 1,
                    excitation: e,
                    whirl: d.mode.whirl,
                });
            }
        }
    }
    critical.sort_by(|x, y| x.speed.total_cmp(&y.speed).then(x.mode.cmp(&y.mode)));
    Ok(Campbell {
        set,
        speeds: speeds.to_vec(),
        modes,
        excitations,
        critical,
        rigid_body_modes: rigid,
    })
}

/// `dW/db` at a critical speed where the mode of derivatives `d` meets `order W`.
fn critical_sensitivities(d: &Derivatives, order: f64) -> Vec<(crate::model::DesignId, f64)> {
    // In Hz: f(W, b) = order W / (2 pi).
    let slope = d.by_speed - order / (2.0 * PI);
    if slope.abs() <= 1e-9 * (order / (2.0 * PI)) {
        return Vec::new();
    }
    d.by_design
        .iter()
        .map(|&(b, df)| (b, -df / slope))
        .collect()
}

/// The orders asked for, then each mesh's tooth passing: gear a's teeth times its spin.
fn excitations(model: &Model, orders: &[f64]) -> Vec<Excitation> {
    let mut out: Vec<Excitation> = orders
        .iter()
        .map(|&o| Excitation {
            label: format!("{o}x"),
            order: o,
        })
        .collect();
    for me in &model.meshes {
        let g = &model.gears[me.a.0];
        let (Some(teeth), Some(spin)) = (g.teeth, model.nodes[g.node.0].spin) else {
            continue;
        };
        let order = f64::from(teeth) * spin.abs();
        out.push(Excitation {
            label: format!("mesh {} ({teeth} teeth at {:.4}x)", me.name, spin.abs()),
            order,
        });
    }
    out
}

/// The speed in `(lo, hi)` where mode `rank` meets `line`, by the secant method (bracketed:
/// a step that leaves the bracket bisects instead).
fn crossing(
    spinning: &Spinning,
    rigid: usize,
    rank: usize,
    line: impl Fn(f64) -> f64,
    (mut lo, mut dlo): (f64, f64),
    (mut hi, mut dhi): (f64, f64),
) -> Result<Option<f64>, ModalError> {
    let mut best = None;
    for _ in 0..SECANT_STEPS {
        let mut w = hi - dhi * (hi - lo) / (dhi - dlo);
        if !(w > lo && w < hi) {
            w = 0.5 * (lo + hi);
        }
        let Some(f) = spinning.frequency_at(w, rank, rigid)? else {
            return Ok(None);
        };
        let d = f - line(w);
        let done = (hi - lo) <= CRITICAL_TOL * hi || d == 0.0;
        best = Some(w);
        if done {
            break;
        }
        if d.signum() == dlo.signum() {
            (lo, dlo) = (w, d);
        } else {
            (hi, dhi) = (w, d);
        }
        // The secant closes in from one side; the bracket's width stops it only when the
        // step lands within the tolerance of the end it keeps.
        if (d / line(w).max(f64::MIN_POSITIVE)).abs() <= CRITICAL_TOL {
            break;
        }
    }
    Ok(best)
}
