//! The Campbell report: the spinning drive's frequencies per speed with each mode's whirl,
//! the excitations and the critical speeds, as a table and as JSON.

use crate::modal::campbell::Campbell;
use crate::modal::whirl::Whirl;
use crate::model::Model;
use serde::Serialize;
use std::f64::consts::PI;
use std::io::{self, Write};

fn rpm(w: f64) -> f64 {
    w * 60.0 / (2.0 * PI)
}

fn tag(w: Whirl) -> &'static str {
    match w {
        Whirl::Forward => "F",
        Whirl::Backward => "B",
        Whirl::Mixed => "M",
        Whirl::None => " ",
    }
}

/// What the model leaves out of the gyroscopic terms, said beside every result.
fn notes(model: &Model) -> Vec<&'static str> {
    let mut out =
        vec!["the speeds are of the first motor's rotor; every part spins at its ratio to it"];
    if !model.planetaries.is_empty() {
        out.push(
            "the planetary sets' carrier frame adds Coriolis and centripetal terms that are not included",
        );
    }
    out
}

pub fn table(model: &Model, c: &Campbell, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "Campbell diagram of drive `{}`: {} DOF set, {} speeds, {} elastic modes",
        model.name,
        c.set.name(),
        c.speeds.len(),
        c.modes.first().map_or(0, Vec::len)
    )?;
    writeln!(out, "whirl: F forward, B backward, M mixed, blank none")?;
    writeln!(out)?;
    let count = c.modes.iter().map(Vec::len).max().unwrap_or(0);
    write!(out, "{:>10}", "n [rpm]")?;
    for i in 1..=count {
        write!(out, "  {:>12}", format!("f{i} [Hz]"))?;
    }
    writeln!(out)?;
    for (w, modes) in c.speeds.iter().zip(&c.modes) {
        write!(out, "{:>10.1}", rpm(*w))?;
        for m in modes {
            write!(out, "  {:>10.4} {}", m.frequency, tag(m.whirl))?;
        }
        writeln!(out)?;
    }
    writeln!(out)?;
    writeln!(out, "excitations (per revolution of the motor's rotor):")?;
    for e in &c.excitations {
        writeln!(out, "  {:<40} order {:.4}", e.label, e.order)?;
    }
    writeln!(out)?;
    if c.critical.is_empty() {
        writeln!(out, "no critical speed in the range")?;
    } else {
        writeln!(out, "critical speeds:")?;
        writeln!(
            out,
            "{:>10}  {:>12}  {:>4}  {:<8}  excitation",
            "n [rpm]", "f [Hz]", "mode", "whirl"
        )?;
        for x in &c.critical {
            let whirl = match x.whirl {
                Whirl::Forward => "forward",
                Whirl::Backward => "backward",
                Whirl::Mixed => "mixed",
                Whirl::None => "-",
            };
            writeln!(
                out,
                "{:>10.1}  {:>12.4}  {:>4}  {:<8}  {}",
                rpm(x.speed),
                x.frequency,
                x.mode,
                whirl,
                c.excitations[x.excitation].label
            )?;
        }
    }
    sensitivity_table(model, c, out)?;
    writeln!(out)?;
    for n in notes(model) {
        writeln!(out, "note: {n}")?;
    }
    Ok(())
}

/// `(b / W) dW/db` of every critical speed, a column per design variable that has one.
fn sensitivity_table(model: &Model, c: &Campbell, out: &mut dyn Write) -> io::Result<()> {
    let designs: Vec<usize> = (0..model.designs.len())
        .filter(|&d| {
            c.critical
                .iter()
                .any(|x| x.sensitivities.iter().any(|s| s.0 .0 == d))
        })
        .collect();
    let left_out: Vec<&str> = (0..model.designs.len())
        .filter(|&d| crate::assemble::gyroscopic::changes_a_ratio(model, crate::model::DesignId(d)))
        .map(|d| model.designs[d].name.as_str())
        .collect();
    if !designs.is_empty() && !c.critical.is_empty() {
        writeln!(out)?;
        writeln!(
            out,
            "relative sensitivities (b/n) dn/db of the critical speeds:"
        )?;
        write!(out, "{:>10}  {:>4}", "n [rpm]", "mode")?;
        for &d in &designs {
            write!(out, "  {:>12}", short_name(&model.designs[d].name))?;
        }
        writeln!(out)?;
        for x in &c.critical {
            write!(out, "{:>10.1}  {:>4}", rpm(x.speed), x.mode)?;
            for &d in &designs {
                match x.sensitivities.iter().find(|s| s.0 .0 == d) {
                    Some(&(_, v)) => {
                        write!(out, "  {:>12.4}", model.designs[d].nominal / x.speed * v)?
                    }
                    None => write!(out, "  {:>12}", "-")?,
                }
            }
            writeln!(out)?;
        }
    }
    if !left_out.is_empty() {
        writeln!(
            out,
            "no sensitivity to {}: it changes a gear ratio, which the spins are held at",
            left_out.join(", ")
        )?;
    }
    Ok(())
}

fn short_name(name: &str) -> String {
    name.chars().take(12).collect()
}

#[derive(Serialize)]
struct JsonCampbell<'a> {
    drive: &'a str,
    dofs: &'a str,
    speeds_rpm: Vec<f64>,
    #[serde(flatten)]
    campbell: &'a Campbell,
    /// Per critical speed (in the order of `critical`), `dW/db` in rad/s per SI unit.
    critical_sensitivities: Vec<Vec<JsonSensitivity<'a>>>,
    notes: Vec<&'static str>,
}

#[derive(Serialize)]
struct JsonSensitivity<'a> {
    design: &'a str,
    dspeed: f64,
    relative: f64,
}

pub fn json(model: &Model, c: &Campbell, out: &mut dyn Write) -> io::Result<()> {
    let j = JsonCampbell {
        drive: &model.name,
        dofs: c.set.name(),
        speeds_rpm: c.speeds.iter().map(|w| rpm(*w)).collect(),
        campbell: c,
        critical_sensitivities: c
            .critical
            .iter()
            .map(|x| {
                x.sensitivities
                    .iter()
                    .map(|&(d, v)| JsonSensitivity {
                        design: &model.designs[d.0].name,
                        dspeed: v,
                        relative: model.designs[d.0].nominal / x.speed * v,
                    })
                    .collect()
            })
            .collect(),
        notes: notes(model),
    };
    serde_json::to_writer_pretty(&mut *out, &j).map_err(io::Error::other)?;
    writeln!(out)
}
