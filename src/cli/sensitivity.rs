//! `drivec sensitivity FILE`: which parameters drive the peaks.

use crate::{checked_model, overlay_options, use_color, Color, Format, Progress};
use drivec::model::Analysis;
use drivec::report::sensitivity as report;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub struct Args {
    pub analysis: Option<String>,
    pub out: Option<PathBuf>,
    pub format: Format,
    pub svg: Option<PathBuf>,
    pub overlay: Option<PathBuf>,
}

pub fn run(path: &Path, args: &Args, color: Color) -> ExitCode {
    let model = match overlay_options(args.overlay.as_deref())
        .and_then(|opts| checked_model(path, &opts, use_color(color)))
    {
        Ok(m) => m,
        Err(code) => return code,
    };
    let block = match super::pick(
        &model,
        path,
        "sensitivity",
        args.analysis.as_deref(),
        |a| match a {
            Analysis::Sensitivity(s) => Some(s),
            _ => None,
        },
        |s| s.name.as_str(),
    ) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let Analysis::Simulate(sim) = &model.analyses[block.simulation] else {
        unreachable!("checked by the elaborator")
    };
    let mut progress = Progress::new(&sim.name, sim.until);
    let result = drivec::objective::sensitivity_study(&model, block, &mut |t| progress.tick(t));
    progress.done();
    let study = match result {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: simulation `{}` failed: {e}", sim.name);
            eprintln!("{}", drivec::simulate::hint(&e));
            return ExitCode::from(1);
        }
    };
    if let Some(dir) = &args.out {
        let name = &study.name;
        let files: [(String, crate::Writer<'_>); 2] = [
            (
                format!("{name}.csv"),
                Box::new(|w: &mut dyn Write| report::csv(&study, w)),
            ),
            (
                format!("{name}.json"),
                Box::new(|w: &mut dyn Write| report::json(&study, w)),
            ),
        ];
        if let Err(code) = crate::write_files(dir, &files) {
            return code;
        }
    }
    if let Some(svg) = &args.svg {
        if let Err(e) = crate::write_file_atomically(svg, |w| report::bar_chart(&study, w)) {
            eprintln!("error: cannot write {}: {e}", svg.display());
            return ExitCode::from(2);
        }
    }
    crate::print_report(|out| match args.format {
        Format::Human => report::table(&study, out),
        Format::Json => report::json(&study, out),
    })
}
