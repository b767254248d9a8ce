//! `drivec optimize FILE`: the min-max optimization of the objective's peaks.

use crate::{use_color, Color, Format, Progress};
use drivec::model::Analysis;
use drivec::optimize::drive;
use drivec::report::optimization as report;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub struct Args {
    pub analysis: Option<String>,
    pub out: Option<PathBuf>,
    pub format: Format,
}

pub fn run(path: &Path, args: &Args, color: Color) -> ExitCode {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let model = match crate::checked_model(path, &Default::default(), use_color(color)) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let block = match super::pick(
        &model,
        path,
        "optimize",
        args.analysis.as_deref(),
        |a| match a {
            Analysis::Optimize(o) => Some(o),
            _ => None,
        },
        |o| o.name.as_str(),
    ) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let Analysis::Simulate(sim) = &model.analyses[block.simulation] else {
        unreachable!("checked by the elaborator")
    };
    let terminal = std::io::stderr().is_terminal();
    let mut progress = Progress::new(&sim.name, sim.until);
    let result = drive::optimize(
        &path.display().to_string(),
        &text,
        &model,
        block,
        &mut |step| {
            // The log goes to stderr, one line per step, terminal or not.
            if terminal {
                eprint!("\r");
            }
            eprintln!("{}", report::step_line(step));
        },
        &mut |t| progress.tick(t),
    );
    progress.done();
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: optimization `{}` failed: {e}", block.name);
            eprintln!(
                "help: check that the simulation runs at the start values (`drivec simulate`), and narrow the design bounds if it fails at a trial point"
            );
            return ExitCode::from(1);
        }
    };
    if let Some(dir) = &args.out {
        let overlay = drive::overlay_text(
            &model,
            &block.vary,
            &result
                .designs
                .iter()
                .map(|d| d.optimum)
                .collect::<Vec<f64>>(),
            &format!(
                "The optimum of `optimize {}` in {} (drivec optimize).\nApply it with `drivec simulate {} --overlay THIS_FILE`.",
                block.name,
                path.display(),
                path.display()
            ),
        );
        let name = &result.name;
        let files: [(String, crate::Writer<'_>); 3] = [
            (
                format!("{name}.json"),
                Box::new(|w: &mut dyn Write| report::json(&result, w)),
            ),
            (
                format!("{name}.overlay.drive"),
                Box::new(|w: &mut dyn Write| w.write_all(overlay.as_bytes())),
            ),
            (
                format!("{name}.svg"),
                Box::new(|w: &mut dyn Write| report::before_after(&result, w)),
            ),
        ];
        if let Err(code) = crate::write_files(dir, &files) {
            return code;
        }
    }
    crate::print_report(|out| match args.format {
        Format::Human => report::table(&result, out),
        Format::Json => report::json(&result, out),
    })
}
