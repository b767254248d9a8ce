//! `drivec modes FILE`: natural frequencies and mode shapes.

use super::{checked_model, failure, io, pick, Format, Output, Stop};
use drivec::model::{Analysis, DofSet};
use std::path::PathBuf;

pub struct Args {
    pub file: PathBuf,
    pub analysis: Option<String>,
    pub count: Option<usize>,
    pub dofs: Option<DofSet>,
    pub svg: Option<PathBuf>,
}

pub fn run(args: &Args, out: Output) -> Result<(), Stop> {
    let checked = checked_model(&args.file, None, args.dofs, out)?;
    let model = &checked.model;
    let has_blocks = model
        .analyses
        .iter()
        .any(|a| matches!(a, Analysis::Modes(_)));
    let block = if has_blocks || args.analysis.is_some() {
        Some(pick(
            model,
            &args.file,
            "modes",
            args.analysis.as_deref(),
            |a| match a {
                Analysis::Modes(m) => Some(m),
                _ => None,
            },
            |m| m.name.as_str(),
        )?)
    } else {
        None
    };
    let planned: Vec<(PathBuf, ())> = args.svg.iter().map(|p| (p.clone(), ())).collect();
    io::check_planned(&checked.inputs(), &planned)?;
    let set = args.dofs.or(block.map(|b| b.dofs)).unwrap_or(model.dofs);
    let count = args.count.or(block.map(|b| b.count)).unwrap_or(10);
    let result = drivec::modal::modes(model, set, count)
        .map_err(|e| failure::report(out, "modes", e.code(), &e.to_string(), &e.hint()))?;
    for w in &result.warnings {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    let mut plot: Vec<usize> = block.map(|b| b.plot.clone()).unwrap_or_default();
    if plot.is_empty() {
        plot = (1..=result.modes.len())
            .filter(|&i| !result.modes[i - 1].rigid_body)
            .take(3)
            .collect();
    }
    io::write_planned(&checked.inputs(), planned, |()| -> io::Writer<'_> {
        Box::new(|w| drivec::report::svg::mode_shapes(model, &result, &plot, w))
    })?;
    io::print(|w| match out.format {
        Format::Human => drivec::report::modes::table(model, &result, w),
        Format::Json => drivec::report::modes::json(model, &result, w),
    })
}
