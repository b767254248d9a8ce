//! The motor's electrical matrices against the steady-state equivalent circuit, the peers'
//! rated point (tests/data/peers_model.json), and their derivatives against finite differences.

mod common;
use common::model;

use drivec::assemble::motor::{motor_matrices, MotorMatrices};
use drivec::model::*;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug)]
struct C(f64, f64);
impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn inv(self) -> C {
        let d = self.0 * self.0 + self.1 * self.1;
        C(self.0 / d, -self.1 / d)
    }
    fn par(self, o: C) -> C {
        self.inv().add(o.inv()).inv()
    }
    fn abs2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
}

/// Torque and stator current magnitude from the per-phase equivalent circuit, with the model's
/// (star-equivalent) values and the line-to-line voltage as the phasor magnitude.
fn circuit(m: &Motor, s: f64) -> (f64, f64) {
    let k = if m.supply.connection == Connection::Delta {
        1.0 / 3.0
    } else {
        1.0
    };
    let w0 = 2.0 * PI * m.supply.frequency.value;
    let u = m.supply.voltage.value;
    let zs = C(k * m.rs.value, w0 * k * m.ls.value);
    let zm = C(0.0, w0 * k * m.lm.value);
    let zr = C(k * m.rr.value / s, w0 * k * m.lr.value);
    let (zrot, airgap): (C, Box<dyn Fn(C) -> f64>) = match &m.double {
        None => (zr, Box::new(move |ir: C| ir.abs2() * k * m.rr.value / s)),
        Some(d) => {
            let zp = C(k * d.rp.value / s, w0 * k * d.lp.value);
            let zw = C(k * d.rw.value / s, w0 * k * d.lw.value);
            let rr = k * m.rr.value;
            let (rp, rw) = (k * d.rp.value, k * d.rw.value);
            (
                zw.add(zr.par(zp)),
                Box::new(move |i: C| {
                    // Split the rotor current between the cages in inverse ratio of impedance.
                    let ir = i.mul(zp).mul(zr.add(zp).inv());
                    let ip = i.mul(zr).mul(zr.add(zp).inv());
                    (ir.abs2() * rr + ip.abs2() * rp + i.abs2() * rw) / s
                }),
            )
        }
    };
    let z = zs.add(zm.par(zrot));
    let is = C(u, 0.0).mul(z.inv());
    let em = is.mul(zm.par(zrot));
    let ir = em.mul(zrot.inv());
    (f64::from(m.pole_pairs) / w0 * airgap(ir), is.abs2().sqrt())
}

/// The dynamic model's electrical steady state at slip s in the synchronous frame.
fn steady(mm: &MotorMatrices, m: &Motor, s: f64) -> (f64, f64) {
    let w0 = 2.0 * PI * m.supply.frequency.value;
    let a = mm.r_star(w0, (1.0 - s) * w0);
    let mut b = vec![0.0; mm.n];
    b[0] = m.supply.voltage.value;
    let i = solve(a, b);
    (mm.torque(&i), (i[0] * i[0] + i[1] * i[1]).sqrt())
}

// Gaussian elimination with partial pivoting, written as index loops like the textbook.
#[allow(clippy::needless_range_loop)]
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        x[r] = (b[r] - (r + 1..n).map(|k| a[r][k] * x[k]).sum::<f64>()) / a[r][r];
    }
    x
}

fn single_cage(connection: &str, scale: f64) -> String {
    format!(
        "drive d {{ rigid r {{ inertia = 0.2 kg*m^2 }}
         motor m: single_cage {{ pole_pairs = 2, Rs = {} ohm, Ls = {} mH, Lm = {} mH, Rr = {} ohm, Lr = {} mH, rotor = r
           supply {{ voltage = 400 V, frequency = 50 Hz, connection = {connection} }} }} }}",
        0.171 * scale,
        1.46 * scale,
        54.6 * scale,
        0.164 * scale,
        1.46 * scale
    )
}

#[test]
fn steady_state_equals_the_equivalent_circuit() {
    let models = [
        model(&single_cage("star", 1.0)),
        model(&single_cage("delta", 3.0)),
        model(&drivec::generate::chain(8)),
    ];
    for m in &models {
        let motor = &m.motors[0];
        let mm = motor_matrices(motor, m.designs.len());
        for s in [1.0, 0.3, 0.05, 0.01, -0.02] {
            let (t, i) = steady(&mm, motor, s);
            let (tc, ic) = circuit(motor, s);
            assert!(
                (t - tc).abs() <= 1e-10 * tc.abs(),
                "slip {s}: torque {t} vs circuit {tc}"
            );
            assert!(
                (i - ic).abs() <= 1e-10 * ic,
                "slip {s}: current {i} vs circuit {ic}"
            );
            assert_eq!(t > 0.0, s > 0.0, "motoring below synchronous speed");
        }
    }
    // Per-winding values of a delta winding are three times the equivalent star's.
    let (a, b) = (&models[0].motors[0], &models[1].motors[0]);
    let (ma, mb) = (motor_matrices(a, 0), motor_matrices(b, 0));
    for (ra, rb) in ma.l.iter().zip(&mb.l) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-15 * x.abs().max(1e-12));
        }
    }
}

#[test]
fn the_peers_rated_point() {
    let data: serde_json::Value =
        serde_json::from_str(include_str!("data/peers_model.json")).unwrap();
    let rated = &data["rated_point"];
    let m = model(&drivec::generate::chain(8));
    let motor = &m.motors[0];
    let mm = motor_matrices(motor, 0);
    let (t, i) = steady(&mm, motor, rated["s_rated"].as_f64().unwrap());
    let (tn, in_) = (
        rated["T_rated"].as_f64().unwrap(),
        rated["I_rated"].as_f64().unwrap(),
    );
    assert!((t - tn).abs() < 1e-9 * tn, "{t} vs {tn}");
    assert!((i - in_).abs() < 1e-9 * in_, "{i} vs {in_}");
    let (ts, is) = steady(&mm, motor, 1.0);
    assert!((ts - rated["T_start"].as_f64().unwrap()).abs() < 1e-9 * ts);
    assert!((is - rated["I_start"].as_f64().unwrap()).abs() < 1e-9 * is);
}

#[test]
fn matrix_derivatives_match_central_differences() {
    let base = drivec::generate::chain(8);
    let m0 = model(&base);
    let mm = motor_matrices(&m0.motors[0], m0.designs.len());
    for (d, dv) in m0.designs.iter().enumerate() {
        let h = dv.nominal * 1e-6;
        // Re-elaborate with the nominal moved (the bounds are relative, so they move along).
        let shifted = |x: f64| {
            let text = with_nominal(&base, &dv.name, x);
            motor_matrices(&model(&text).motors[0], 0)
        };
        let (p, q) = (shifted(dv.nominal + h), shifted(dv.nominal - h));
        for (exact, pm, qm, what) in [(&mm.dl[d], &p.l, &q.l, "L*"), (&mm.dr[d], &p.r, &q.r, "R")] {
            for i in 0..mm.n {
                for j in 0..mm.n {
                    let fd = (pm[i][j] - qm[i][j]) / (2.0 * h);
                    assert!(
                        (exact[i][j] - fd).abs() <= 1e-6 * fd.abs() + 1e-12,
                        "d{what}/d{} [{i},{j}]: {} vs {fd}",
                        dv.name,
                        exact[i][j]
                    );
                }
            }
        }
    }
}

/// The text with the nominal of `design NAME = NOMINAL UNIT in ...` replaced.
fn with_nominal(text: &str, name: &str, x: f64) -> String {
    let head = format!("design {name} = ");
    let mut found = false;
    let lines: Vec<String> = text
        .lines()
        .map(|l| match l.strip_prefix(&head) {
            Some(rest) => {
                found = true;
                let unit_and_bounds = rest.split_once(' ').map_or("", |(_, r)| r);
                format!("{head}{x:e} {unit_and_bounds}")
            }
            None => l.to_string(),
        })
        .collect();
    assert!(found, "design {name} is in the text");
    lines.join("\n")
}
