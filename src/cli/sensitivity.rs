//! `drivec sensitivity FILE`: which parameters drive the peaks.

use super::progress::Progress;
use super::{checked_model, failure, io, pick, simulation_of, Format, Output, Stop};
use drivec::model::Analysis;
use drivec::report::sensitivity as report;
use std::io::Write;
use std::path::PathBuf;

pub struct Args {
    pub file: PathBuf,
    pub analysis: Option<String>,
    pub out: Option<PathBuf>,
    pub svg: Option<PathBuf>,
    pub overlay: Option<PathBuf>,
}

/// The files a study writes.
#[derive(Clone, Copy)]
enum Part {
    Csv,
    Json,
    Bars,
}

pub fn run(args: &Args, out: Output) -> Result<(), Stop> {
    let checked = checked_model(&args.file, args.overlay.as_deref(), None, out)?;
    let model = &checked.model;
    let block = pick(
        model,
        &args.file,
        "sensitivity",
        args.analysis.as_deref(),
        |a| match a {
            Analysis::Sensitivity(s) => Some(s),
            _ => None,
        },
        |s| s.name.as_str(),
    )?;
    let name = &block.name;
    let mut planned: Vec<(PathBuf, Part)> = Vec::new();
    if let Some(dir) = &args.out {
        planned.push((dir.join(format!("{name}.csv")), Part::Csv));
        planned.push((dir.join(format!("{name}.json")), Part::Json));
    }
    if let Some(svg) = &args.svg {
        planned.push((svg.clone(), Part::Bars));
    }
    io::check_planned(&checked.inputs(), &planned)?;
    let sim = simulation_of(model, block.simulation);
    let mut progress = Progress::new(&sim.name, sim.until);
    let result = drivec::objective::sensitivity_study(model, block, &mut |t| progress.tick(t));
    progress.done();
    let study = result.map_err(|e| failure::simulation(out, &sim.name, &e))?;
    for w in &study.warnings {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    io::write_planned(&checked.inputs(), planned, |part| -> io::Writer<'_> {
        match part {
            Part::Csv => Box::new(|w: &mut dyn Write| report::csv(&study, w)),
            Part::Json => Box::new(|w: &mut dyn Write| report::json(&study, w)),
            Part::Bars => Box::new(|w: &mut dyn Write| report::bar_chart(&study, w)),
        }
    })?;
    io::print(|w| match out.format {
        Format::Human => report::table(&study, w),
        Format::Json => report::json(&study, w),
    })
}
