//! `drivec sensitivity FILE`: which parameters drive the peaks.

use crate::{checked_model, overlay_options, use_color, write_atomically, Color, Format, Progress};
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
        if let Err(e) = std::fs::create_dir_all(dir) {
            eprintln!("error: cannot create {}: {e}", dir.display());
            return ExitCode::from(2);
        }
        for (name, csv) in [
            (format!("{}.csv", study.name), true),
            (format!("{}.json", study.name), false),
        ] {
            let r = write_atomically(dir, &name, |w| {
                if csv {
                    report::csv(&study, w)
                } else {
                    report::json(&study, w)
                }
            });
            if let Err(e) = r {
                eprintln!("error: cannot write {}: {e}", dir.join(&name).display());
                return ExitCode::from(2);
            }
        }
    }
    if let Some(svg) = &args.svg {
        if let Err(e) = crate::write_file_atomically(svg, |w| report::bar_chart(&study, w)) {
            eprintln!("error: cannot write {}: {e}", svg.display());
            return ExitCode::from(2);
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let r = match args.format {
        Format::Human => report::table(&study, &mut out),
        Format::Json => report::json(&study, &mut out),
    };
    match r.and_then(|_| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write the report: {e}");
            ExitCode::from(2)
        }
    }
}
