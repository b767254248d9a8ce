//! How far rounding may have moved each computed frequency, from its residual over the
//! computed modes, and the warning that names the modes it reaches and their cause.

use super::energy::Forms;
use super::{dense, diagonal, diagonal_of, dot, mass_times, ModalWarning, Mode, WARN_ERROR};
use crate::assemble::System;

/// The relative error of mode `i`'s frequency, from its residual `r = K v - lambda M v` (K
/// from the deflection forms) over the computed modes: each one's share `c_j = v_j^T r`
/// moves lambda by about `c_j^2 / |lambda_j - lambda|`, and what no computed mode holds by at
/// most `|r|_{M^-1}`, or `|r|^2 / gap` (Kato-Temple) with the gap to the highest computed one;
/// halved for the frequency. The rounding of a stiff element's deflection leaves a large
/// residual along its own mode, whose share moves a low mode by almost nothing: a bound from
/// `|r|` alone overstated the error a thousandfold.
pub fn frequency_error(sys: &System, forms: &Forms, computed: &Computed, i: usize) -> f64 {
    let (lambda, v) = (computed.pairs[i].0, &computed.pairs[i].1);
    if lambda.is_nan() || lambda <= 0.0 {
        return f64::INFINITY;
    }
    let mut r: Vec<f64> = mass_times(sys, v).iter().map(|x| -lambda * x).collect();
    forms.add_stiffness_times(v, &mut r);
    let mut within = 0.0;
    if let Some(above) = &computed.above {
        for (lj, c) in above.shares(&r) {
            within += shift(c, lj - lambda);
        }
    }
    for (j, ((lj, vj), mvj)) in computed.pairs.iter().zip(&computed.masses).enumerate() {
        let c = dot(vj, &r);
        if j != i {
            within += shift(c, lj - lambda);
        }
        r.iter_mut().zip(mvj).for_each(|(r, m)| *r -= c * m);
    }
    let rest = if computed.above.is_some() || computed.pairs.len() >= sys.len() {
        0.0
    } else {
        let norm2: f64 = r
            .iter()
            .zip(&diagonal(sys))
            .map(|(r, m)| if *m > 0.0 { r * r / m } else { 0.0 })
            .sum();
        let top = computed.pairs.iter().fold(lambda, |t, p| t.max(p.0));
        norm2.sqrt().min(norm2 / (top - lambda))
    };
    // Below the rounding of the frequency itself an estimate says nothing more.
    let error = 0.5 * (within + rest) / lambda;
    if error.is_nan() {
        f64::INFINITY
    } else {
        error.max(f64::EPSILON)
    }
}

/// How far a coupling `c` to a mode `gap` away moves an eigenvalue: that of the 2 x 2 problem
/// `[[0, c], [c, gap]]`, `c^2 / gap` when the gap is wide and `|c|` when the two are equal
/// (a pair of equal frequencies, as a round shaft bends alike in y and z).
fn shift(c: f64, gap: f64) -> f64 {
    let (c, half) = (c.abs(), 0.5 * gap.abs());
    if c == 0.0 {
        return 0.0;
    }
    // In ratios: c and the gap of a 1e-300 kg*m^2 part reach 1e154 and 1e305.
    let t = c / half;
    if t.is_finite() {
        c * t / ((1.0 + t * t).sqrt() + 1.0)
    } else {
        c
    }
}

/// The computed eigenpairs (the lowest refined) with `M v` of each, and with the dense
/// solver every mode above them.
pub struct Computed {
    pub pairs: Vec<(f64, Vec<f64>)>,
    pub masses: Vec<Vec<f64>>,
    pub above: Option<dense::Above>,
}

/// The warning for the modes whose frequency error exceeds [`WARN_ERROR`]. Its cause is the
/// fastest coordinate: its stiffness over its inertia, far above the mode's eigenvalue, sets
/// the rounding of every eigenvalue below it (a stiff element there, or a light part).
pub fn inaccurate(sys: &System, modes: &[Mode]) -> Option<ModalWarning> {
    let bad: Vec<usize> = (0..modes.len())
        .filter(|&i| !modes[i].rigid_body && !within_warning(modes[i].frequency_error))
        .collect();
    let &worst = bad.iter().max_by(|&&a, &&b| {
        modes[a]
            .frequency_error
            .total_cmp(&modes[b].frequency_error)
    })?;
    let mode = &modes[worst];
    let (k, m) = (diagonal_of(sys.len(), &sys.k), diagonal(sys));
    let rate = |i: usize| if m[i] > 0.0 { k[i] / m[i] } else { 0.0 };
    let fastest = (0..sys.len()).max_by(|&a, &b| rate(a).total_cmp(&rate(b)))?;
    let element = sys
        .stiffness_parts
        .iter()
        .map(|p| {
            let own: f64 = p
                .entries
                .0
                .iter()
                .filter(|e| e.0 == fastest && e.1 == fastest)
                .map(|e| e.2)
                .sum();
            (p.element.as_str(), own)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(String::new(), |(e, _)| e.to_string());
    Some(ModalWarning::Inaccurate {
        modes: bad.iter().map(|i| i + 1).collect(),
        worst: worst + 1,
        frequency: mode.frequency,
        error: mode.frequency_error,
        coordinate: sys.dofs.describe(fastest),
        element,
        ratio: rate(fastest) / mode.lambda.abs().max(f64::MIN_POSITIVE),
    })
}

/// Small enough to go unmentioned (a NaN is not).
fn within_warning(error: f64) -> bool {
    error <= WARN_ERROR
}
