//! The simulation report: outputs over time as CSV (and their sensitivities), everything as
//! JSON, and a summary table with each output's range, final value, largest peaks and their
//! relative sensitivities. Numbers are written in Rust's shortest round-trip form, so the
//! same run gives the same bytes.

use super::files::Plan;
use crate::model::Model;
use crate::simulate::running_up::RunningUp;
use crate::simulate::{peaks, Run};
use std::io::{self, Write};
use std::path::Path;

/// How many peaks the summary lists per output.
pub const SUMMARY_PEAKS: usize = 3;

/// A peak this much smaller than the output's largest is round-off (a speed that wobbles by
/// 1e-45 rad/s before the drive moves), not a peak to show an engineer: far below any
/// tolerance, so nothing the integration resolved.
const ROUND_OFF_PEAK: f64 = 1e-9;

/// `t [s],label [unit],...` and one row per output time.
pub fn csv(run: &Run, out: &mut dyn Write) -> io::Result<()> {
    write!(out, "t [s]")?;
    for s in &run.outputs {
        write!(out, ",{} [{}]", s.label, s.unit)?;
    }
    writeln!(out)?;
    for (j, t) in run.times.iter().enumerate() {
        write!(out, "{t}")?;
        for s in &run.outputs {
            write!(out, ",{}", s.values[j])?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// `t [s],d(label)/d(design) [unit/design unit],...`.
pub fn sensitivity_csv(model: &Model, run: &Run, out: &mut dyn Write) -> io::Result<()> {
    write!(out, "t [s]")?;
    for s in &run.outputs {
        for d in &run.vary {
            let d = &model.designs[d.0];
            let unit = if d.unit.is_empty() { "1" } else { &d.unit };
            write!(out, ",d({})/d{} [{}/({unit})]", s.label, d.name, s.unit)?;
        }
    }
    writeln!(out)?;
    for (j, t) in run.times.iter().enumerate() {
        write!(out, "{t}")?;
        for s in &run.outputs {
            for k in 0..run.vary.len() {
                write!(out, ",{}", s.sensitivities[k][j])?;
            }
        }
        writeln!(out)?;
    }
    Ok(())
}

/// The run as JSON, its sensitivities' design variables by name, with the warnings about it
/// (a drive still running up at the end, W0602).
pub fn json(
    model: &Model,
    run: &Run,
    warnings: &[RunningUp],
    out: &mut dyn Write,
) -> io::Result<()> {
    #[derive(serde::Serialize)]
    struct Named<'a> {
        #[serde(flatten)]
        run: &'a Run,
        designs: Vec<&'a str>,
        warnings: &'a [RunningUp],
    }
    let named = Named {
        run,
        designs: design_names(model, run),
        warnings,
    };
    serde_json::to_writer_pretty(&mut *out, &named)?;
    writeln!(out)
}

fn design_names<'a>(model: &'a Model, run: &Run) -> Vec<&'a str> {
    run.vary
        .iter()
        .map(|d| model.designs[d.0].name.as_str())
        .collect()
}

fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        })
}

pub fn summary(model: &Model, run: &Run, out: &mut dyn Write) -> io::Result<()> {
    let (t0, t1) = (
        run.times.first().copied().unwrap_or(0.0),
        run.times.last().copied().unwrap_or(0.0),
    );
    writeln!(
        out,
        "simulation `{}` of drive `{}`: {t0} s .. {t1} s, {} output times",
        run.analysis,
        model.name,
        run.times.len()
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "{:<24} {:>7}  {:>13} {:>13} {:>13}   largest peaks of P^2: P at t",
        "output", "unit", "min", "max", "final"
    )?;
    for (o, s) in run.outputs.iter().enumerate() {
        let (lo, hi) = range(&s.values);
        let last = s.values.last().copied().unwrap_or(f64::NAN);
        let top = peaks::largest(&run.peaks[o], SUMMARY_PEAKS, (t0, t1));
        let largest = top.first().map_or(0.0, |p| p.value.abs());
        let list: Vec<String> = top
            .iter()
            .filter(|p| p.value.abs() >= ROUND_OFF_PEAK * largest)
            .map(|p| format!("{:.6e} at {:.6} s", p.value, p.t))
            .collect();
        writeln!(
            out,
            "{:<24} {:>7}  {lo:>13.6e} {hi:>13.6e} {last:>13.6e}   {}",
            s.label,
            s.unit,
            if list.is_empty() {
                "-".to_string()
            } else {
                list.join(", ")
            }
        )?;
    }
    if !run.vary.is_empty() {
        writeln!(out)?;
        writeln!(
            out,
            "relative sensitivities (b/P) dP/db of each output's largest peak:"
        )?;
        write!(out, "{:<24}", "output")?;
        for d in design_names(model, run) {
            write!(out, " {d:>10}")?;
        }
        writeln!(out)?;
        for (o, s) in run.outputs.iter().enumerate() {
            let Some(p) = peaks::largest(&run.peaks[o], 1, (t0, t1)).pop() else {
                continue;
            };
            write!(out, "{:<24}", s.label)?;
            for (k, d) in run.vary.iter().enumerate() {
                let b = model.designs[d.0].nominal;
                // dpsi/db = 2 P dP/db
                let rel = p.gradient[k] / (2.0 * p.value) * b / p.value;
                write!(out, " {rel:>10.4}")?;
            }
            writeln!(out)?;
        }
    }
    let st = &run.stats;
    writeln!(out)?;
    writeln!(
        out,
        "{} steps ({} rejected), {} right-hand sides, {} factorizations, {} solves",
        st.steps, st.rejected_steps, st.rhs_evaluations, st.factorizations, st.solves
    )?;
    if !run.vary.is_empty() {
        writeln!(out, "{}", leading_errors(model, run))?;
    }
    Ok(())
}

/// Which error set the step size, in shares of the accepted steps: with sensitivities in
/// the error test, one of them often takes several times the steps the state alone would,
/// and the engineer can then decide whether that variable is worth its cost.
fn leading_errors(model: &Model, run: &Run) -> String {
    let steps = run.leading_errors.iter().sum::<usize>().max(1);
    let names = std::iter::once("the state".to_string()).chain(
        design_names(model, run)
            .into_iter()
            .map(|d| format!("d/d{d}")),
    );
    let shares: Vec<String> = names
        .zip(&run.leading_errors)
        .map(|(name, &n)| format!("{name} {:.0} %", 100.0 * n as f64 / steps as f64))
        .collect();
    format!(
        "which error set the step size (share of the accepted steps): {}",
        shares.join(", ")
    )
}

/// The files `drivec simulate` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimulationFile {
    Csv,
    Json,
    SensitivityCsv,
    Svg,
}

/// `NAME.csv`, `NAME.json` (and `NAME_sens.csv` with sensitivities) in `dir`, and the plot at
/// `svg`.
pub fn files(
    name: &str,
    dir: Option<&Path>,
    sensitivities: bool,
    svg: Option<&Path>,
) -> Plan<SimulationFile> {
    let mut in_dir = vec![
        (".csv", SimulationFile::Csv),
        (".json", SimulationFile::Json),
    ];
    if sensitivities {
        in_dir.push(("_sens.csv", SimulationFile::SensitivityCsv));
    }
    super::files::plan(dir, name, in_dir, svg.map(|p| (p, SimulationFile::Svg)))
}

/// A simulation as its files show it.
pub struct Simulated<'a> {
    pub model: &'a Model,
    pub run: &'a Run,
    /// What was found about the run (a drive still running up at its end).
    pub warnings: &'a [RunningUp],
    /// Every run shown together, each named, the first `run` itself; more than one when runs
    /// are compared.
    pub runs: &'a [(String, &'a Run)],
}

/// Writes one of the files of [`files`]; compared runs are plotted together.
pub fn write_file(file: SimulationFile, s: &Simulated, out: &mut dyn Write) -> io::Result<()> {
    match file {
        SimulationFile::Csv => csv(s.run, out),
        SimulationFile::Json => json(s.model, s.run, s.warnings, out),
        SimulationFile::SensitivityCsv => sensitivity_csv(s.model, s.run, out),
        SimulationFile::Svg if s.runs.len() > 1 => {
            let title = format!(
                "simulation `{}` of drive `{}`",
                s.run.analysis, s.model.name
            );
            super::compare::svg(&title, s.runs, out)
        }
        SimulationFile::Svg => {
            let all: Vec<usize> = (0..s.run.outputs.len()).collect();
            super::svg::time_series(s.model, s.run, &all, out)
        }
    }
}
