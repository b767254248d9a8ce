//! `drivec modes FILE`: natural frequencies and mode shapes; with `--motor` (or a block's
//! `motor = coupled`) the electromechanical modes beside them.

use super::args::{BlockName, DofsArg, Format, StyleArgs, SvgFile};
use super::{checked_model, failure, io, pick, Stop, Style};
use drivec::model::blocks;
use drivec::model::Modes;
use drivec::report::modes as report;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    pub file: PathBuf,
    #[command(flatten)]
    pub block: BlockName,
    /// Number of modes, at least 1 (default: the block's `count`, else 10).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub count: Option<u32>,
    /// The modes of motor and mechanics linearized at the steady operating point, beside the
    /// mechanical ones (as the block's `motor = coupled`).
    #[arg(long)]
    pub motor: bool,
    #[command(flatten)]
    pub dofs: DofsArg,
    #[command(flatten)]
    pub svg: SvgFile,
    #[command(flatten)]
    pub style: StyleArgs,
}

pub fn run(args: &Args, out: Style) -> Result<(), Stop> {
    let checked = checked_model(&args.file, None, args.dofs.set(), out)?;
    let model = &checked.model;
    let has_blocks = blocks::all::<Modes>(model).next().is_some();
    let block = if has_blocks || args.block.name.is_some() {
        Some(pick::<Modes>(model, &args.file, args.block.get())?)
    } else {
        None
    };
    let planned = report::files(args.svg.file.as_deref());
    io::check_planned(&checked.inputs(), &planned)?;
    let set = args
        .dofs
        .set()
        .or(block.map(|b| b.dofs))
        .unwrap_or(model.dofs);
    let count = args
        .count
        .map(|c| c as usize)
        .or(block.map(|b| b.count))
        .unwrap_or(10);
    let spinning = block.filter(|b| !b.speeds.is_empty());
    if let (Some(_), true) = (spinning, args.motor) {
        return Err(failure::report(
            out,
            "modes",
            "E0436",
            "--motor asks for the coupled modes at the operating point, and the block for modes at speeds",
            "the coupled modes and the Campbell diagram are separate analyses: drop --motor, or pick a block without `speeds`",
        ));
    }
    if let Some(b) = spinning {
        return campbell(args, out, model, b, (set, count), &checked.inputs());
    }
    if args.motor || block.is_some_and(|b| b.coupled) {
        return coupled((model, set, count), &checked, planned, block, out);
    }
    let result = drivec::modal::modes(model, set, count)
        .map_err(|e| failure::report(out, "modes", e.code(), &e.to_string(), &e.hint()))?;
    for w in &result.warnings {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    let plot = report::plotted(block.map_or(&[], |b| &b.plot), &result);
    io::write_planned(&checked.inputs(), planned, |file, w| {
        report::write_file(file, model, &result, &plot, w)
    })?;
    io::print(|w| match out.format {
        Format::Human => report::table(model, &result, w),
        Format::Json => report::json(model, &result, w),
    })
}

/// A modes block with `speeds`: the spinning drive's Campbell diagram.
fn campbell(
    args: &Args,
    out: Style,
    model: &drivec::model::Model,
    block: &Modes,
    (set, count): (drivec::model::DofSet, usize),
    inputs: &[&io::Input],
) -> Result<(), Stop> {
    let c = drivec::modal::campbell::campbell(model, set, count, &block.speeds, &block.orders)
        .map_err(|e| failure::report(out, "modes", e.code(), &e.to_string(), &e.hint()))?;
    let svg: Vec<(PathBuf, ())> = args.svg.file.iter().map(|p| (p.clone(), ())).collect();
    io::write_planned(inputs, svg, |(), w| {
        drivec::report::campbell_svg::write(model, &c, w)
    })?;
    io::print(|w| match out.format {
        Format::Human => drivec::report::campbell::table(model, &c, w),
        Format::Json => drivec::report::campbell::json(model, &c, w),
    })
}

/// The electromechanical modes, with the mechanical ones' shapes plotted as without the motor.
fn coupled(
    (model, set, count): (&drivec::model::Model, drivec::model::DofSet, usize),
    checked: &super::CheckedModel,
    planned: drivec::report::files::Plan<report::ModesFile>,
    block: Option<&Modes>,
    out: Style,
) -> Result<(), Stop> {
    let result = drivec::linearize::coupled_modes(model, set, count)
        .map_err(|e| failure::report(out, "modes", e.code(), &e.to_string(), &e.hint()))?;
    for w in result.uncoupled.warnings.iter() {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    for w in &result.warnings {
        failure::warn(out, w.code(), &w.to_string(), &w.hint());
    }
    let plot = report::plotted(block.map_or(&[], |b| &b.plot), &result.uncoupled);
    io::write_planned(&checked.inputs(), planned, |file, w| {
        report::write_file(file, model, &result.uncoupled, &plot, w)
    })?;
    io::print(|w| match out.format {
        Format::Human => drivec::report::coupled_modes::table(model, &result, w),
        Format::Json => drivec::report::coupled_modes::json(model, &result, w),
    })
}
