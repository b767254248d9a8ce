//! The electromechanical modes' report (`drivec modes --motor`): the operating point, a table
//! of the coupled modes beside the mechanical ones they continue, their sensitivities, and the
//! same as JSON.

use super::modes::{truncate, JsonWarning};
use crate::linearize::{CoupledMode, CoupledModes, Kind};
use crate::model::Model;
use serde::Serialize;
use std::io::{self, Write};

/// `(b / f) df/db` of a damped frequency (of `|lambda|` for a real eigenvalue) and
/// `b dzeta/db`, from `d lambda / db`.
fn relative(b: f64, l: faer::c64, dl: faer::c64) -> (f64, f64) {
    let m = l.norm();
    if m == 0.0 {
        return (0.0, 0.0);
    }
    let dm = (l.re * dl.re + l.im * dl.im) / m;
    let df = if l.im != 0.0 {
        b * dl.im / l.im
    } else {
        b * dm / m
    };
    let dz = -b * (dl.re * m - l.re * dm) / (m * m);
    // `+ 0.0` prints a negative zero as 0.
    (df + 0.0, dz + 0.0)
}

pub fn table(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    operating_point(model, cm, out)?;
    rows(cm, out)?;
    sensitivities(model, cm, out)
}

/// What was linearized, and where.
fn operating_point(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "electromechanical modes of drive `{}`: {} DOF set, {} states ({} currents, {} coordinates and their velocities),",
        model.name,
        cm.set.name(),
        cm.states,
        cm.currents,
        (cm.states - cm.currents) / 2
    )?;
    writeln!(
        out,
        "linearized at the steady operating point in each motor's synchronous frame"
    )?;
    for o in &cm.operating {
        let rpm = 60.0 / (2.0 * std::f64::consts::PI);
        writeln!(
            out,
            "  motor `{}`: {:.2} rpm (synchronous {:.2} rpm, slip {:.3} %), air-gap torque {:.6} N*m",
            o.motor,
            o.speed * rpm,
            o.synchronous * rpm,
            100.0 * (1.0 - o.speed / o.synchronous),
            o.torque
        )?;
    }
    Ok(())
}

/// One line per mode, beside its mechanical counterparts.
fn rows(cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out)?;
    writeln!(
        out,
        "{:>5}  {:<12}  {:>12}  {:>12}  {:>10}  {:>9}  {:>6}  {:>12}  {:>6}  {:>12}  {:>10}",
        "mode",
        "kind",
        "f [Hz]",
        "f_n [Hz]",
        "zeta",
        "electric.",
        "mech.",
        "mech. f [Hz]",
        "match",
        "no motor [Hz]",
        "zeta"
    )?;
    for (i, m) in cm.modes.iter().enumerate() {
        let (mech, mf, mac) = match m.uncoupled {
            Some((j, mac)) => (
                format!("{}", j + 1),
                format!("{:.4}", cm.uncoupled.modes[j].frequency),
                format!("{mac:.3}"),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        let (wf, wz) = match m.without_motor {
            Some(d) => (
                format!("{:.4}", d.frequency),
                unsigned_zero(format!("{:.6}", d.damping_ratio)),
            ),
            None => ("-".into(), "-".into()),
        };
        writeln!(
            out,
            "{:>5}  {:<12}  {:>12.4}  {:>12.4}  {:>10}  {:>8.1} %  {:>6}  {:>12}  {:>6}  {:>12}  {:>10}",
            i + 1,
            m.kind.name(),
            m.damped.frequency,
            m.damped.natural,
            unsigned_zero(format!("{:.6}", m.damped.damping_ratio)),
            100.0 * m.electrical,
            mech,
            mf,
            mac,
            wf,
            wz
        )?;
    }
    Ok(())
}

/// A printed number that rounded to zero without its sign: an undamped mode's damping ratio
/// of -1e-17 is `0.000000`, not `-0.000000`.
fn unsigned_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// `(b/f) df/db` and `b dzeta/db` of every mode but the rotation, to every design variable.
fn sensitivities(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    let shown: Vec<(usize, &CoupledMode)> = cm
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.sensitivities.is_empty() && m.kind != Kind::Rotation)
        .collect();
    if model.designs.is_empty() || shown.is_empty() {
        return Ok(());
    }
    writeln!(out)?;
    writeln!(
        out,
        "relative sensitivities (b/f) df/db of the damped frequencies (of |lambda| where real), and b dzeta/db:"
    )?;
    write!(out, "{:>5}", "mode")?;
    for d in &model.designs {
        write!(out, "  {:>21}", truncate(&d.name, 21))?;
    }
    writeln!(out)?;
    for (i, m) in shown {
        write!(out, "{:>5}", i + 1)?;
        for (d, dl) in &m.sensitivities {
            let (df, dz) = relative(model.designs[d.0].nominal, m.lambda, *dl);
            write!(out, "  {:>10.4} {:>10.3e}", df, dz)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

#[derive(Serialize)]
struct JsonOperating<'a> {
    motor: &'a str,
    speed_rad_s: f64,
    synchronous_rad_s: f64,
    torque_n_m: f64,
}

#[derive(Serialize)]
struct JsonPaired {
    mode: usize,
    frequency_hz: f64,
    correlation: f64,
}

#[derive(Serialize)]
struct JsonDamped {
    frequency_hz: f64,
    damping_ratio: f64,
}

#[derive(Serialize)]
struct JsonCoupledSensitivity<'a> {
    design: &'a str,
    dlambda_re: f64,
    dlambda_im: f64,
    relative_frequency: f64,
    relative_damping_ratio: f64,
}

#[derive(Serialize)]
struct JsonCoupledMode<'a> {
    mode: usize,
    kind: Kind,
    lambda_re: f64,
    lambda_im: f64,
    frequency_hz: f64,
    natural_frequency_hz: f64,
    damping_ratio: f64,
    electrical_participation: f64,
    uncoupled: Option<JsonPaired>,
    without_motor: Option<JsonDamped>,
    sensitivities: Vec<JsonCoupledSensitivity<'a>>,
}

#[derive(Serialize)]
struct JsonUncoupled {
    mode: usize,
    frequency_hz: f64,
    rigid_body: bool,
}

#[derive(Serialize)]
struct JsonCoupledModes<'a> {
    drive: &'a str,
    dofs: &'a str,
    states: usize,
    currents: usize,
    operating_point: Vec<JsonOperating<'a>>,
    modes: Vec<JsonCoupledMode<'a>>,
    uncoupled_modes: Vec<JsonUncoupled>,
    warnings: Vec<JsonWarning>,
}

pub fn json(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    let mode = |(i, m): (usize, &'_ CoupledMode)| JsonCoupledMode {
        mode: i + 1,
        kind: m.kind,
        lambda_re: m.lambda.re,
        lambda_im: m.lambda.im,
        frequency_hz: m.damped.frequency,
        natural_frequency_hz: m.damped.natural,
        damping_ratio: m.damped.damping_ratio,
        electrical_participation: m.electrical,
        uncoupled: m.uncoupled.map(|(j, c)| JsonPaired {
            mode: j + 1,
            frequency_hz: cm.uncoupled.modes[j].frequency,
            correlation: c,
        }),
        without_motor: m.without_motor.map(|d| JsonDamped {
            frequency_hz: d.frequency,
            damping_ratio: d.damping_ratio,
        }),
        sensitivities: m
            .sensitivities
            .iter()
            .map(|(d, dl)| {
                let (df, dz) = relative(model.designs[d.0].nominal, m.lambda, *dl);
                JsonCoupledSensitivity {
                    design: &model.designs[d.0].name,
                    dlambda_re: dl.re,
                    dlambda_im: dl.im,
                    relative_frequency: df,
                    relative_damping_ratio: dz,
                }
            })
            .collect(),
    };
    let j = JsonCoupledModes {
        drive: &model.name,
        dofs: cm.set.name(),
        states: cm.states,
        currents: cm.currents,
        operating_point: cm
            .operating
            .iter()
            .map(|o| JsonOperating {
                motor: &o.motor,
                speed_rad_s: o.speed,
                synchronous_rad_s: o.synchronous,
                torque_n_m: o.torque,
            })
            .collect(),
        modes: cm.modes.iter().enumerate().map(mode).collect(),
        uncoupled_modes: cm
            .uncoupled
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| JsonUncoupled {
                mode: i + 1,
                frequency_hz: m.frequency,
                rigid_body: m.rigid_body,
            })
            .collect(),
        warnings: cm
            .warnings
            .iter()
            .map(|w| JsonWarning {
                code: w.code(),
                message: w.to_string(),
                help: w.hint(),
            })
            .collect(),
    };
    serde_json::to_writer_pretty(&mut *out, &j).map_err(io::Error::other)?;
    writeln!(out)
}

#[cfg(test)]
mod tests {
    use super::unsigned_zero;

    #[test]
    fn a_rounded_zero_loses_its_sign_and_nothing_else_does() {
        let cases = [
            ("-0.000000", "0.000000"),
            ("-0.000001", "-0.000001"),
            ("0.000000", "0.000000"),
            ("-1.5", "-1.5"),
        ];
        let mut compared = 0;
        for (given, want) in cases {
            assert_eq!(unsigned_zero(given.to_string()), want);
            compared += 1;
        }
        assert_eq!(compared, 4);
    }
}
