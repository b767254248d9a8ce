//! The modal report: a table of frequencies with the element and node that carry most of each
//! mode's energy and the relative sensitivities of the frequencies, and the same as JSON (the
//! electromechanical modes beside them are `coupled_modes.rs`'s).

use super::files::Plan;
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

pub(super) fn truncate(s: &str, n: usize) -> String {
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
pub(super) struct JsonWarning {
    pub code: &'static str,
    pub message: String,
    pub help: String,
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
