//! The total rates `dJ/db` and `dB/db` of the linearization for one design variable: the
//! explicit dependence (dL*/db, dR/db, dLm/db, dK/db, dC/db, dM/db and the loads' and supply's
//! parameters) plus the operating point's own motion, `dJ/dx dx/db`. Every entry of `J` is
//! at most bilinear in the currents, the speed and the circuit values, so each rate is
//! written exactly; the loads' second derivative comes from hyper-dual numbers.

use super::point::Point;
use crate::ad::Dual;
use crate::assemble::motor::MotorMatrices;
use crate::model::DesignId;
use crate::simulate::motor_part::{torque_gradient, MotorPart};
use crate::simulate::supply;

/// Entries `(row, column, value)`, summed where they repeat.
pub type Entries = Vec<(usize, usize, f64)>;

/// `(dJ/db, dB/db)` for design variable `d` at the operating point.
pub fn rates(p: &Point, d: DesignId) -> (Entries, Entries) {
    let (ne, n) = (p.cs.ne, p.cs.n);
    let iv = ne + n;
    let (x, s) = (p.x(), p.dx(d));
    let (mut dj, mut db) = (Vec::new(), Vec::new());
    for mp in &p.cs.motors {
        motor_rates(mp, p.t, d, (x, s), iv, (&mut dj, &mut db));
    }
    let sys = &p.sys;
    dj.extend(sys.dk[d.0].0.iter().map(|&(i, j, v)| (iv + i, ne + j, -v)));
    dj.extend(sys.dc[d.0].0.iter().map(|&(i, j, v)| (iv + i, iv + j, -v)));
    db.extend(sys.dm[d.0].0.iter().map(|&(i, j, v)| (iv + i, iv + j, v)));
    let (v, sv) = (&x[iv..iv + n], &s[iv..iv + n]);
    p.cs.loads()
        .each_speed_derivative_rate(p.t, (v, sv), d, |dof, r| dj.push((iv + dof, iv + dof, r)));
    (dj, db)
}

/// One motor's share: its circuit block, its speed column and its torque row of `dJ/db`,
/// its `dL*/db` in `dB/db`.
fn motor_rates(
    mp: &MotorPart,
    t: f64,
    d: DesignId,
    (x, s): (&[f64], &[f64]),
    iv: usize,
    (dj, db): (&mut Entries, &mut Entries),
) {
    let (o, nm, mx) = (mp.offset, mp.mx.n, &mp.mx);
    let p = mx.pole_pairs;
    let rotor = iv + mp.rotor;
    let (i, si) = (&x[o..o + nm], &s[o..o + nm]);
    let w = supply::at(&mp.supply, t, &|q| Dual::new(q.value, q.derivative(d))).omega;
    let w1 = Dual::new(p * x[rotor], p * s[rotor]);
    let drs = r_star_rate(mx, d.0, w, w1);
    for (a, (row, dl)) in drs.iter().zip(&mx.dl[d.0]).enumerate() {
        for (b, (r, l)) in row.iter().zip(dl).enumerate() {
            dj.push((o + a, o + b, -r));
            db.push((o + a, o + b, *l));
        }
    }
    // d/db of p Jrot L* i: p Jrot (dL* i + L* di).
    let dli: Vec<f64> = (0..nm)
        .map(|a| {
            (0..nm)
                .map(|b| mx.dl[d.0][a][b] * i[b] + mx.l[a][b] * si[b])
                .sum()
        })
        .collect();
    for (a, g) in rotor_turn(&dli).into_iter().enumerate() {
        dj.push((o + a, rotor, p * g));
    }
    // dM_el/di is linear in the currents and proportional to Lm.
    let (tg, ts) = (torque_gradient(mx, i), torque_gradient(mx, si));
    let f = if mx.lm != 0.0 {
        mx.dlm[d.0] / mx.lm
    } else {
        0.0
    };
    for a in 0..nm {
        dj.push((rotor, o + a, ts[a] + f * tg[a]));
    }
}

/// d/db of `R* = R + Omega(omega_x, omega_1) L*`, with the frame speed `wx` and the
/// electrical rotor speed `w1` carrying their rates.
fn r_star_rate(mx: &MotorMatrices, d: usize, wx: Dual, w1: Dual) -> Vec<Vec<f64>> {
    let n = mx.n;
    let (dl, dr) = (&mx.dl[d], &mx.dr[d]);
    (0..n)
        .map(|a| {
            let w = if a < 2 { wx } else { wx - w1 };
            // Row 2b of Omega holds -w at column 2b + 1, row 2b + 1 holds w at column 2b.
            let (o, k) = if a % 2 == 0 { (-w, a + 1) } else { (w, a - 1) };
            (0..n)
                .map(|j| dr[a][j] + o.re * dl[k][j] + o.eps * mx.l[k][j])
                .collect()
        })
        .collect()
}

/// `Jrot x`: `J = [[0, -1], [1, 0]]` on each rotor circuit, zero on the stator.
fn rotor_turn(x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; x.len()];
    for b in 1..x.len() / 2 {
        out[2 * b] = -x[2 * b + 1];
        out[2 * b + 1] = x[2 * b];
    }
    out
}
