//! The modal report: a table of frequencies with the element and node that carry most of each
//! mode's energy and the relative sensitivities of the frequencies, and the same as JSON; the
//! electromechanical modes (motor and mechanics linearized together) likewise.

use super::files::Plan;
use crate::linearize::{CoupledModes, Kind};
use crate::modal::ModeSet;
use crate::model::Model;
use serde::Serialize;
use std::io::{self, Write};
use std::path::Path;

/// (b / f) df/db = (b / (2 lambda)) d lambda / db, for elastic modes.
fn relative(model: &Model, lambda: f64, d: usize, dl: f64) -> f64 {
    if lambda <= 0.0 {
        return 0.0;
    }
    model.designs[d].nominal / (2.0 * lambda) * dl
}

pub fn table(model: &Model, modes: &ModeSet, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "modes of drive `{}`: {} DOF set, {} coordinates",
        model.name,
        modes.set.name(),
        modes.dofs.len()
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "{:>5}  {:>12}  {:<10}  {:<30}  most kinetic energy",
        "mode", "f [Hz]", "kind", "most strain energy"
    )?;
    for (i, m) in modes.modes.iter().enumerate() {
        let strain = match m.strain_energy.first() {
            Some((e, s)) if !m.rigid_body => format!("{e} ({:.0} %)", 100.0 * s),
            _ => "-".to_string(),
        };
        let kinetic = match m.kinetic_energy.first() {
            Some((n, s)) => format!("{} ({:.0} %)", model.nodes[n.0].name, 100.0 * s),
            None => "-".to_string(),
        };
        let kind = if m.rigid_body {
            "rigid body"
        } else {
            "elastic"
        };
        writeln!(
            out,
            "{:>5}  {:>12.4}  {:<10}  {:<30}  {kinetic}",
            i + 1,
            m.frequency,
            kind,
            strain
        )?;
    }
    if model.designs.is_empty() {
        return Ok(());
    }
    writeln!(out)?;
    writeln!(
        out,
        "relative sensitivities (b/f) df/db of the elastic modes:"
    )?;
    write!(out, "{:>5}", "mode")?;
    for d in &model.designs {
        write!(out, "  {:>12}", truncate(&d.name, 12))?;
    }
    writeln!(out)?;
    for (i, m) in modes
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.rigid_body)
    {
        write!(out, "{:>5}", i + 1)?;
        for (d, dl) in &m.sensitivities {
            write!(out, "  {:>12.4}", relative(model, m.lambda, d.0, *dl))?;
        }
        writeln!(out)?;
    }
    Ok(())
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

#[derive(Serialize)]
struct JsonCoordinate<'a> {
    node: &'a str,
    axis: &'a str,
}

#[derive(Serialize)]
struct JsonShare<'a> {
    name: &'a str,
    share: f64,
}

#[derive(Serialize)]
struct JsonSensitivity<'a> {
    design: &'a str,
    dlambda: f64,
    relative_frequency: f64,
}

#[derive(Serialize)]
struct JsonMode<'a> {
    mode: usize,
    frequency_hz: f64,
    lambda: f64,
    rigid_body: bool,
    /// Estimated relative error of the frequency from rounding.
    frequency_error: f64,
    shape: &'a [f64],
    strain_energy: Vec<JsonShare<'a>>,
    kinetic_energy: Vec<JsonShare<'a>>,
    sensitivities: Vec<JsonSensitivity<'a>>,
}

#[derive(Serialize)]
struct JsonWarning {
    code: &'static str,
    message: String,
    help: String,
}

#[derive(Serialize)]
struct JsonModes<'a> {
    drive: &'a str,
    dofs: &'a str,
    coordinates: Vec<JsonCoordinate<'a>>,
    rigid_body_modes: usize,
    modes: Vec<JsonMode<'a>>,
    warnings: Vec<JsonWarning>,
}

pub fn json(model: &Model, modes: &ModeSet, out: &mut dyn Write) -> io::Result<()> {
    let j = JsonModes {
        drive: &model.name,
        dofs: modes.set.name(),
        coordinates: modes
            .dofs
            .iter()
            .map(|(n, a)| JsonCoordinate {
                node: &model.nodes[n.0].name,
                axis: a.name(),
            })
            .collect(),
        rigid_body_modes: modes.rigid_body_modes,
        modes: modes
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| JsonMode {
                mode: i + 1,
                frequency_hz: m.frequency,
                lambda: m.lambda,
                rigid_body: m.rigid_body,
                frequency_error: m.frequency_error,
                shape: &m.shape,
                strain_energy: m
                    .strain_energy
                    .iter()
                    .map(|(e, s)| JsonShare { name: e, share: *s })
                    .collect(),
                kinetic_energy: m
                    .kinetic_energy
                    .iter()
                    .map(|(n, s)| JsonShare {
                        name: &model.nodes[n.0].name,
                        share: *s,
                    })
                    .collect(),
                sensitivities: m
                    .sensitivities
                    .iter()
                    .map(|(d, dl)| JsonSensitivity {
                        design: &model.designs[d.0].name,
                        dlambda: *dl,
                        relative_frequency: relative(model, m.lambda, d.0, *dl),
                    })
                    .collect(),
            })
            .collect(),
        warnings: modes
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

/// The files `drivec modes` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModesFile {
    /// The mode shapes' plot.
    Shapes,
}

/// The plot at `svg`, if asked for.
pub fn files(svg: Option<&Path>) -> Plan<ModesFile> {
    svg.map(|p| (p.to_path_buf(), ModesFile::Shapes))
        .into_iter()
        .collect()
}

/// The modes a plot shows: those asked for (1-based), else the first three elastic ones.
pub fn plotted(asked: &[usize], modes: &ModeSet) -> Vec<usize> {
    if !asked.is_empty() {
        return asked.to_vec();
    }
    (1..=modes.modes.len())
        .filter(|&i| !modes.modes[i - 1].rigid_body)
        .take(3)
        .collect()
}

/// Writes one of the files of [`files`], plotting modes `plot` (1-based).
pub fn write_file(
    file: ModesFile,
    model: &Model,
    modes: &ModeSet,
    plot: &[usize],
    out: &mut dyn Write,
) -> io::Result<()> {
    match file {
        ModesFile::Shapes => super::svg::mode_shapes(model, modes, plot, out),
    }
}

/// `(b / f) df/db` of a damped frequency (of `|lambda|` for a real eigenvalue) and
/// `b dzeta/db`, from `d lambda / db`.
fn coupled_relative(b: f64, l: faer::c64, dl: faer::c64) -> (f64, f64) {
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

pub fn coupled_table(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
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
                format!("{:.6}", d.damping_ratio),
            ),
            None => ("-".into(), "-".into()),
        };
        writeln!(
            out,
            "{:>5}  {:<12}  {:>12.4}  {:>12.4}  {:>10.6}  {:>8.1} %  {:>6}  {:>12}  {:>6}  {:>12}  {:>10}",
            i + 1,
            m.kind.name(),
            m.damped.frequency,
            m.damped.natural,
            m.damped.damping_ratio,
            100.0 * m.electrical,
            mech,
            mf,
            mac,
            wf,
            wz
        )?;
    }
    let shown: Vec<(usize, &crate::linearize::CoupledMode)> = cm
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
            let (df, dz) = coupled_relative(model.designs[d.0].nominal, m.lambda, *dl);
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

pub fn coupled_json(model: &Model, cm: &CoupledModes, out: &mut dyn Write) -> io::Result<()> {
    let mode = |(i, m): (usize, &'_ crate::linearize::CoupledMode)| JsonCoupledMode {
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
                let (df, dz) = coupled_relative(model.designs[d.0].nominal, m.lambda, *dl);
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
