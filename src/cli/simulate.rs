//! `drivec simulate FILE`: the transient, its summary, and its outputs as files.

use super::progress::Progress;
use super::{checked_model, failure, io, pick, Format, Output, Stop};
use drivec::model::{Analysis, DesignId};
use drivec::report::simulation as report;
use drivec::simulate::running_up::{self, End};
use drivec::simulate::Settings;
use std::io::Write;
use std::path::PathBuf;

pub struct Args {
    pub file: PathBuf,
    pub analysis: Option<String>,
    pub out: Option<PathBuf>,
    pub sens: bool,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub svg: Option<PathBuf>,
    pub overlay: Option<PathBuf>,
}

/// The files a run writes.
#[derive(Clone, Copy)]
enum Part {
    Csv,
    Json,
    SensitivityCsv,
    Svg,
}

/// The tolerances' range, as the simulate block's `rtol` and `atol` have it.
fn check_tolerance(flag: &str, v: Option<f64>) -> Result<(), Stop> {
    match v {
        Some(v) if !(v > 0.0 && v < 0.1) => {
            say!("error: {flag} {v} is out of range: it must lie in (0, 0.1), as in the simulate block");
            Err(Stop::USAGE)
        }
        _ => Ok(()),
    }
}

pub fn run(args: &Args, out: Output) -> Result<(), Stop> {
    check_tolerance("--rtol", args.rtol)?;
    check_tolerance("--atol", args.atol)?;
    let checked = checked_model(&args.file, args.overlay.as_deref(), None, out)?;
    let model = &checked.model;
    let block = pick(
        model,
        &args.file,
        "simulate",
        args.analysis.as_deref(),
        |a| match a {
            Analysis::Simulate(s) => Some(s),
            _ => None,
        },
        |s| s.name.as_str(),
    )?;
    let name = &block.name;
    let mut planned: Vec<(PathBuf, Part)> = Vec::new();
    if let Some(dir) = &args.out {
        planned.push((dir.join(format!("{name}.csv")), Part::Csv));
        planned.push((dir.join(format!("{name}.json")), Part::Json));
        if args.sens {
            planned.push((dir.join(format!("{name}_sens.csv")), Part::SensitivityCsv));
        }
    }
    if let Some(svg) = &args.svg {
        planned.push((svg.clone(), Part::Svg));
    }
    io::check_planned(&checked.inputs(), &planned)?;
    let sensitivities = match (args.sens, block.sensitivities.is_empty()) {
        (false, _) => Some(vec![]),
        (true, true) => Some((0..model.designs.len()).map(DesignId).collect()),
        (true, false) => None,
    };
    let settings = Settings {
        rtol: args.rtol,
        atol: args.atol,
        sensitivities,
    };
    // Each motor's speed, to tell whether the drive is still running up at the end; added
    // outputs are dropped again before the reports.
    let mut sim = block.clone();
    let speeds = running_up::speed_outputs(model, &mut sim);
    let mut progress = Progress::new(name, block.until);
    let result = drivec::simulate::simulate_with(model, &sim, &settings, &mut |t| progress.tick(t));
    progress.done();
    let mut run = result.map_err(|e| failure::simulation(out, name, &e))?;
    let warnings = running_up::check(model, &sim, &run, &speeds, sim.until, End::Run);
    run.outputs.truncate(block.outputs.len());
    run.peaks.truncate(block.outputs.len());
    for w in &warnings {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    let all: Vec<usize> = (0..run.outputs.len()).collect();
    io::write_planned(&checked.inputs(), planned, |part| -> io::Writer<'_> {
        match part {
            Part::Csv => Box::new(|w: &mut dyn Write| report::csv(&run, w)),
            Part::Json => Box::new(|w: &mut dyn Write| report::json(model, &run, &warnings, w)),
            Part::SensitivityCsv => {
                Box::new(|w: &mut dyn Write| report::sensitivity_csv(model, &run, w))
            }
            Part::Svg => {
                Box::new(|w: &mut dyn Write| drivec::report::svg::time_series(model, &run, &all, w))
            }
        }
    })?;
    io::print(|w| match out.format {
        Format::Human => report::summary(model, &run, w),
        Format::Json => report::json(model, &run, &warnings, w),
    })
}
