//! The electromechanical modes (`drivec::linearize`): the motor alone against a linearization
//! written here independently, the mechanics alone against the mechanical modes, and the
//! eigenvalue sensitivities against central differences of whole eigen-solves.

// The independent machine model is index algebra over small dense matrices.
#![allow(clippy::needless_range_loop)]

use drivec::elab::{self, Options, Parsed};
use drivec::linearize::{self, Coupling, Kind};
use drivec::model::*;
use drivec::source::SourceDb;
use faer::{c64, Mat};

fn checked(text: &str) -> (Model, Parsed) {
    let mut db = SourceDb::new();
    let id = db.add("case.drive", text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    let errors: Vec<_> = c.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{errors:?}");
    (c.model.expect("checks"), c.parsed.expect("parsed"))
}

// ------------------------------------------------------------------------------------------
// The motor alone, linearized independently
// ------------------------------------------------------------------------------------------

/// The motor on one inertia, as this test writes its equations: state
/// `[i_s, i_r (, i_p); theta; omega]` in the synchronous frame,
/// `psi = L i`, `psi' = U - R i - w J psi` per circuit (w the circuit's frame slip speed),
/// `J_m omega' = p (psi_sx i_sy - psi_sy i_sx) - T_fan (omega / w_ref)^2`.
struct Machine {
    double: bool,
    p: f64,
    l: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
    u: f64,
    ws: f64,
    inertia: f64,
    fan: (f64, f64),
}

impl Machine {
    fn of(m: &Motor, inertia: f64) -> Machine {
        // Per-winding values of a delta winding are the equivalent star's times 3.
        let k = match m.supply.connection {
            Connection::Star => 1.0,
            Connection::Delta => 1.0 / 3.0,
        };
        let (rs, ls, lm, rr, lr) = (
            k * m.rs.value,
            k * m.ls.value,
            k * m.lm.value,
            k * m.rr.value,
            k * m.lr.value,
        );
        let double = m.double.is_some();
        let (self_l, mutual_l, res) = if let Some(d) = &m.double {
            let (rp, lp, lw, rw) = (
                k * d.rp.value,
                k * d.lp.value,
                k * d.lw.value,
                k * d.rw.value,
            );
            (
                vec![ls + lm, lr + lw + lm, lp + lw + lm],
                vec![(0, 1, lm), (0, 2, lm), (1, 2, lw + lm)],
                vec![
                    vec![rs, 0.0, 0.0],
                    vec![0.0, rr + rw, rw],
                    vec![0.0, rw, rp + rw],
                ],
            )
        } else {
            (
                vec![ls + lm, lr + lm],
                vec![(0, 1, lm)],
                vec![vec![rs, 0.0], vec![0.0, rr]],
            )
        };
        let c = self_l.len();
        let mut lc = vec![vec![0.0; c]; c];
        for (a, v) in self_l.iter().enumerate() {
            lc[a][a] = *v;
        }
        for &(a, b, v) in &mutual_l {
            lc[a][b] = v;
            lc[b][a] = v;
        }
        // Circuit matrices to axis matrices: each circuit has an x and a y axis.
        let n = 2 * c;
        let expand = |m: &Vec<Vec<f64>>| {
            let mut o = vec![vec![0.0; n]; n];
            for a in 0..c {
                for b in 0..c {
                    o[2 * a][2 * b] = m[a][b];
                    o[2 * a + 1][2 * b + 1] = m[a][b];
                }
            }
            o
        };
        Machine {
            double,
            p: f64::from(m.pole_pairs),
            l: expand(&lc),
            r: expand(&res),
            u: m.supply.voltage.value,
            ws: 2.0 * std::f64::consts::PI * m.supply.frequency.value,
            inertia,
            fan: (0.0, 1.0),
        }
    }

    fn currents(&self) -> usize {
        if self.double {
            6
        } else {
            4
        }
    }

    /// `x' = f(x)` for `x = [i; theta; omega]`.
    fn rate(&self, x: &[f64]) -> Vec<f64> {
        let n = self.currents();
        let i = &x[..n];
        let omega = x[n + 1];
        let psi: Vec<f64> = (0..n)
            .map(|a| (0..n).map(|b| self.l[a][b] * i[b]).sum())
            .collect();
        let mut dpsi = vec![0.0; n];
        for c in 0..n / 2 {
            let w = if c == 0 {
                self.ws
            } else {
                self.ws - self.p * omega
            };
            for (ax, turn) in [(0, -psi[2 * c + 1]), (1, psi[2 * c])] {
                let a = 2 * c + ax;
                let ri: f64 = (0..n).map(|b| self.r[a][b] * i[b]).sum();
                dpsi[a] = -ri - w * turn;
            }
        }
        dpsi[0] += self.u;
        let di = solve(&self.l, &dpsi);
        let torque = self.p * (psi[0] * i[1] - psi[1] * i[0]);
        let load = self.fan.0 * omega * omega.abs() / (self.fan.1 * self.fan.1);
        let mut f = di;
        f.push(omega);
        f.push((torque - load) / self.inertia);
        f
    }

    /// The steady currents at speed `omega`: `(R + w J L) i = U`.
    fn steady_currents(&self, omega: f64) -> Vec<f64> {
        let n = self.currents();
        let mut a = vec![vec![0.0; n]; n];
        for c in 0..n / 2 {
            let w = if c == 0 {
                self.ws
            } else {
                self.ws - self.p * omega
            };
            for b in 0..n {
                a[2 * c][b] = self.r[2 * c][b] - w * self.l[2 * c + 1][b];
                a[2 * c + 1][b] = self.r[2 * c + 1][b] + w * self.l[2 * c][b];
            }
        }
        let mut u = vec![0.0; n];
        u[0] = self.u;
        solve(&a, &u)
    }

    fn torque_at(&self, omega: f64) -> f64 {
        let i = self.steady_currents(omega);
        let n = self.currents();
        let psi: Vec<f64> = (0..2)
            .map(|a| (0..n).map(|b| self.l[a][b] * i[b]).sum())
            .collect();
        self.p * (psi[0] * i[1] - psi[1] * i[0])
    }

    /// Eigenvalues of the central-difference Jacobian at the operating point `omega`.
    fn eigenvalues(&self, omega: f64) -> Vec<c64> {
        let n = self.currents();
        let mut x = self.steady_currents(omega);
        x.push(0.0);
        x.push(omega);
        let f0 = self.rate(&x);
        let residual = f0
            .iter()
            .take(n)
            .chain(f0.iter().skip(n + 1))
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            residual < 1e-6 * (1.0 + self.u),
            "not an operating point: {residual}"
        );
        let len = n + 2;
        let mut j = Mat::<f64>::zeros(len, len);
        for k in 0..len {
            let h = 1e-6 * x[k].abs().max(1.0);
            let (mut a, mut b) = (x.clone(), x.clone());
            a[k] += h;
            b[k] -= h;
            let (fa, fb) = (self.rate(&a), self.rate(&b));
            for r in 0..len {
                j[(r, k)] = (fa[r] - fb[r]) / (2.0 * h);
            }
        }
        j.eigenvalues().expect("eigenvalues")
    }
}

/// Gaussian elimination with partial pivoting (small dense systems).
fn solve(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(r, v)| [r.clone(), vec![*v]].concat())
        .collect();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs()))
            .unwrap();
        m.swap(c, p);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            for k in c..=n {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| m[r][k] * x[k]).sum();
        x[r] = (m[r][n] - s) / m[r][r];
    }
    x
}

/// `motor` of the stdlib on one inertia with a fan that it carries at slip `slip`, at the
/// fan's torque for that speed as this test's own model gives it.
fn motor_alone(motor: &str, inertia: f64, slip: f64) -> (Model, Machine, f64) {
    let bare = format!(
        "import motors.{motor}\ndrive d {{\n  rigid r {{ inertia = {inertia} kg*m^2 }}\n  motor m: {motor} {{ rotor = r }}\n}}\n"
    );
    with_fan(&bare, inertia, slip)
}

/// The drive `bare` (a motor `m` on the rigid `r`), with the fan that its motor carries at
/// slip `slip`.
fn with_fan(bare: &str, inertia: f64, slip: f64) -> (Model, Machine, f64) {
    let (model, _) = checked(bare);
    let mut machine = Machine::of(&model.motors[0], inertia);
    let omega = (1.0 - slip) * machine.ws / machine.p;
    let torque = machine.torque_at(omega);
    let text = bare.replace(
        "  motor m:",
        &format!("  load fan on r {{ fan = {torque:e} N*m at {omega:e} rad/s }}\n  motor m:"),
    );
    machine.fan = (torque, omega);
    (checked(&text).0, machine, omega)
}

/// Source: the independent linearization above (the Jacobian by central differences of the
/// machine's equations as written here, with the torque from the stator flux linkage rather
/// than drivec's magnetizing-current form), for four machines of the stdlib: single and double
/// cage, star and delta.
#[test]
fn motor_alone_matches_an_independent_linearization() {
    let cases = [
        ("dc315_690v", 5.0, 0.01),
        ("modelica_aim", 0.29, 0.03),
        ("sc15_400v", 0.1, 0.03),
        ("dc1000_6kv", 25.0, 0.007),
    ];
    let mut compared = 0;
    for (name, inertia, slip) in cases {
        let (model, machine, omega) = motor_alone(name, inertia, slip);
        compared += compare_eigenvalues(name, &model, &machine, omega);
    }
    assert!(compared >= 24, "compared {compared}");
}

/// Each eigenvalue of the test's own linearization has drivec's beside it; how many.
fn compare_eigenvalues(name: &str, model: &Model, machine: &Machine, omega: f64) -> usize {
    let ours = linearize::eigenvalues(model, DofSet::Torsional, Coupling::Full).unwrap();
    let theirs = machine.eigenvalues(omega);
    assert_eq!(ours.len(), theirs.len(), "{name}");
    let scale = theirs.iter().map(|l| l.norm()).fold(0.0, f64::max);
    for t in &theirs {
        let nearest = ours
            .iter()
            .map(|o| (o - t).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1e-6 * scale.max(1.0) + 1e-5 * t.norm(),
            "{name}: eigenvalue {t} (nearest of drivec's off by {nearest:.3e}); drivec: {ours:?}"
        );
    }
    theirs.len()
}

/// Source: the 3, 50, 500 and 2250 hp machines of Krause, Wasynczuk and Sudhoff, "Analysis of
/// Electric Machinery and Drive Systems", 2nd ed., 2002 (their parameter table, copied to
/// tests/data/krause_machines.csv), each on its rotor inertia with a fan it carries at its
/// rated speed, against the independent linearization above.
#[test]
fn krause_machines_match_an_independent_linearization() {
    let table = std::fs::read_to_string("tests/data/krause_machines.csv").unwrap();
    let mut compared = 0;
    for line in table.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (hp, volts, rpm, rs, xls, xm, xlr, rr, j) =
            (v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
        let w = 2.0 * std::f64::consts::PI * 60.0;
        let bare = format!(
            "drive d {{\n  rigid r {{ inertia = {j} kg*m^2 }}\n  motor m: single_cage {{\n    pole_pairs = 2\n    Rs = {rs} ohm, Ls = {} H, Lm = {} H, Rr = {rr} ohm, Lr = {} H\n    rotor = r\n    supply {{ voltage = {volts} V, frequency = 60 Hz, connection = star }}\n  }}\n}}\n",
            xls / w,
            xm / w,
            xlr / w
        );
        let (model, machine, omega) = with_fan(&bare, j, 1.0 - rpm / 1800.0);
        compared += compare_eigenvalues(&format!("{hp} hp"), &model, &machine, omega);
    }
    assert!(compared >= 24, "compared {compared}");
}

// ------------------------------------------------------------------------------------------
// The mechanics alone
// ------------------------------------------------------------------------------------------

/// Without the motor's coupling, without damping and without loads, the mechanical
/// eigenvalues of the linearization are `+-i omega_j` of `K v = omega^2 M v`: the frequencies
/// of `drivec::modal` (the same matrices), to rounding.
#[test]
fn mechanics_alone_have_the_mechanical_modes() {
    let study = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let two = std::fs::read_to_string("examples/two_inertia.drive").unwrap();
    let undamped = |text: &str, load: &str| {
        let mut t = text
            .replace(load, "")
            .replace("beta = 2e-5 s", "beta = 0 s");
        t = t.replace("beta = 1e-4 s", "beta = 0 s");
        t.replace("damping = 40 N*m*s/rad", "damping = 0 N*m*s/rad")
            .replace("damping = 7.5 N*m*s/rad", "damping = 0 N*m*s/rad")
    };
    let cases = [
        undamped(
            &study,
            "load machine on n31 { fan = 2025.5 N*m * i_total at 1485.06 rpm / i_total }",
        ),
        undamped(
            &two,
            "load fan_torque on impeller { fan = 144 N*m at 1459 rpm }",
        ),
    ];
    let mut compared = 0;
    for text in &cases {
        assert!(!text.contains("load machine on") && !text.contains("load fan_torque"));
        let (model, _) = checked(text);
        let modes = drivec::modal::modes(&model, DofSet::Torsional, 1000).unwrap();
        let l = linearize::eigenvalues(&model, DofSet::Torsional, Coupling::Removed).unwrap();
        let coupled = linearize::eigenvalues(&model, DofSet::Torsional, Coupling::Full).unwrap();
        let mut differs = 0;
        for m in modes.modes.iter().filter(|m| !m.rigid_body) {
            let w = 2.0 * std::f64::consts::PI * m.frequency;
            let nearest = l
                .iter()
                .filter(|v| v.im > 0.0)
                .map(|v| (v.im - w).abs() + v.re.abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= 1e-8 * w,
                "mode at {} Hz: off by {nearest:.3e} rad/s",
                m.frequency
            );
            let with_motor = coupled
                .iter()
                .map(|v| (v.im - w).abs() + v.re.abs())
                .fold(f64::INFINITY, f64::min);
            if with_motor > 1e-6 * w {
                differs += 1;
            }
            compared += 1;
        }
        // The motor's coupling moves at least the lowest mode: the removal is what matches.
        assert!(differs >= 1);
    }
    assert!(compared >= 30, "compared {compared}");
}

// ------------------------------------------------------------------------------------------
// Sensitivities
// ------------------------------------------------------------------------------------------

/// The two-inertia drive with the fan torque and the supply frequency as design variables
/// too, so that the loads' and the supply's rates enter.
fn two_inertia() -> String {
    let text = std::fs::read_to_string("examples/two_inertia.drive").unwrap();
    let fan = "load fan_torque on impeller { fan = 144 N*m at 1459 rpm }";
    let f = "frequency = 50 Hz";
    assert!(text.contains(fan) && text.contains(f));
    text.replace(
        fan,
        "load fan_torque on impeller { fan = T_fan at 1459 rpm }",
    )
    .replace(f, "frequency = f_s")
        + "\ndesign T_fan = 144 N*m in 50 % .. 150 %\ndesign f_s = 50 Hz in 90 % .. 110 %\n"
}

/// `dJ/db` and `dB/db` (the operating point's motion included) against central differences of
/// the linearization at `b +- h`, entry by entry, for every design variable of the paper study
/// and of the two-inertia drive with its fan torque and supply frequency as designs.
#[test]
fn linearization_rates_match_central_differences() {
    let study = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let mut compared = 0;
    for text in [study, two_inertia()] {
        let (model, parsed) = checked(&text);
        let nominal = linearize::linearized(&model, DofSet::Torsional).unwrap();
        let n = nominal.states;
        for (d, design) in model.designs.iter().enumerate() {
            let b = design.nominal;
            let h = 1e-6 * b.abs();
            let at = |v: f64| {
                let m = parsed.model_at(&[(DesignId(d), v)]).unwrap();
                linearize::linearized(&m, DofSet::Torsional).unwrap()
            };
            let (plus, minus) = (at(b + h), at(b - h));
            let (dj, db) = &nominal.rates[d];
            for (exact, p, m, base) in [
                (dj, &plus.j, &minus.j, &nominal.j),
                (db, &plus.b, &minus.b, &nominal.b),
            ] {
                for r in 0..n {
                    // Rounding of the row's entries, over 2h, is the differences' floor.
                    let row = (0..n).map(|c| base[r * n + c].abs()).fold(0.0, f64::max);
                    for c in 0..n {
                        let k = r * n + c;
                        let fd = (p[k] - m[k]) / (2.0 * h);
                        let err = (fd - exact[k]).abs();
                        assert!(
                            err <= 1e-5 * exact[k].abs() + 1e-12 * row / h,
                            "{}: d/d {} of entry ({r}, {c}): {} exact, {fd} by differences",
                            model.name,
                            design.name,
                            exact[k]
                        );
                        if exact[k] != 0.0 {
                            compared += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(compared >= 400, "compared {compared} nonzero entries");
}

/// `d lambda / db` of every reported mode against central differences of whole eigen-solves
/// (each an elaboration at `b +- h`, a new operating point and a new linearization), for every
/// design variable of the paper study and of the two-inertia drive.
#[test]
fn sensitivities_match_central_differences() {
    let study = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let mut compared = 0;
    for text in [study, two_inertia()] {
        let (model, parsed) = checked(&text);
        let nominal = linearize::coupled_modes(&model, DofSet::Torsional, 12).unwrap();
        let rho = nominal
            .modes
            .iter()
            .map(|m| m.lambda.norm())
            .fold(0.0, f64::max);
        for (d, design) in model.designs.iter().enumerate() {
            let b = design.nominal;
            // Each eigenvalue is exact to about eps times the norm of the balanced A, about
            // 1e5 times its largest eigenvalue here; that over 2h is the differences' floor.
            let h = 1e-3 * b.abs();
            let floor = 1e-11 * rho / h;
            let at = |v: f64| {
                let m = parsed.model_at(&[(DesignId(d), v)]).unwrap();
                linearize::eigenvalues(&m, DofSet::Torsional, Coupling::Full).unwrap()
            };
            let (plus, minus) = (at(b + h), at(b - h));
            for m in nominal.modes.iter().filter(|m| m.kind != Kind::Rotation) {
                let near = |set: &[c64]| {
                    *set.iter()
                        .min_by(|x, y| (**x - m.lambda).norm().total_cmp(&(**y - m.lambda).norm()))
                        .unwrap()
                };
                let fd = (near(&plus) - near(&minus)) / (2.0 * h);
                let exact = m.sensitivities[d].1;
                let err = (fd - exact).norm();
                assert!(
                    err <= 1e-4 * exact.norm() + floor,
                    "{}: mode {} (lambda {}): d lambda / d {} = {exact}, differences {fd}",
                    model.name,
                    m.damped.frequency,
                    m.lambda,
                    design.name
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 100, "compared {compared}");
}

/// The paper study's safety-shaft mode (46.2 Hz without the motor) is the coupled system's
/// mode that continues it, and the motor moves it: the numbers docs/model.md quotes.
#[test]
fn the_safety_shaft_mode_is_paired_and_shifted() {
    let study = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let (model, _) = checked(&study);
    let cm = linearize::coupled_modes(&model, DofSet::Torsional, 12).unwrap();
    let safety = cm
        .modes
        .iter()
        .find(|m| {
            m.uncoupled
                .is_some_and(|(j, _)| (cm.uncoupled.modes[j].frequency - 46.23).abs() < 0.05)
        })
        .expect("the safety-shaft mode is paired");
    let (_, correlation) = safety.uncoupled.unwrap();
    assert!(correlation > 0.99, "{correlation}");
    let without = safety.without_motor.expect("and found without the motor");
    assert!((without.frequency - 46.2).abs() < 0.1, "{without:?}");
    assert!(
        (safety.damped.frequency - without.frequency).abs() > 0.1,
        "{:?}",
        safety.damped
    );
    // Every electrical mode is reported, and the currents' count is the double cage's six.
    assert_eq!(cm.currents, 6);
    let electrical = cm
        .modes
        .iter()
        .filter(|m| m.kind == Kind::Electrical)
        .count();
    assert!(electrical >= 2);
}
