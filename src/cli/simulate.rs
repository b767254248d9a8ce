//! `drivec simulate FILE`: the transient, its summary, and its outputs as files.

use super::args::{BlockName, Format, OutDir, OverlayArg, StyleArgs, SvgFile};
use super::progress::Progress;
use super::{checked_model, failure, io, pick, Stop, Style};
use drivec::model::blocks;
use drivec::model::{DesignId, Simulate};
use drivec::report::simulation as report;
use drivec::simulate::running_up::{self, End};
use drivec::simulate::{Sensitivities, Settings};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    pub file: PathBuf,
    #[command(flatten)]
    pub block: BlockName,
    #[command(flatten)]
    pub out: OutDir,
    /// Report the sensitivities to the block's `vary` variables (to every design variable
    /// when the block names none).
    #[arg(long)]
    pub sens: bool,
    /// Override the block's relative tolerance (in (0, 0.1)).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Override the block's absolute tolerance (in (0, 0.1)).
    #[arg(long)]
    pub atol: Option<f64>,
    #[command(flatten)]
    pub svg: SvgFile,
    #[command(flatten)]
    pub overlay: OverlayArg,
    /// Also simulate with each of these overlays, and show every run's largest peaks
    /// beside the first's and all runs together in `--svg` (the paper's Fig. 16).
    #[arg(long, value_name = "OVERLAY")]
    pub compare: Vec<PathBuf>,
    #[command(flatten)]
    pub style: StyleArgs,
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

pub fn run(args: &Args, out: Style) -> Result<(), Stop> {
    check_tolerance("--rtol", args.rtol)?;
    check_tolerance("--atol", args.atol)?;
    let checked = checked_model(&args.file, args.overlay.file.as_deref(), None, out)?;
    let model = &checked.model;
    let block = pick::<Simulate>(model, &args.file, args.block.get())?;
    let name = &block.name;
    let planned = report::files(
        name,
        args.out.dir.as_deref(),
        args.sens,
        args.svg.file.as_deref(),
    );
    // Every compared model is checked, and its overlay becomes an input, before anything runs.
    let compared: Vec<super::CheckedModel> = args
        .compare
        .iter()
        .map(|o| checked_model(&args.file, Some(o), None, out))
        .collect::<Result<_, _>>()?;
    let mut inputs = checked.inputs();
    inputs.extend(compared.iter().flat_map(|c| c.inputs.iter().skip(1)));
    io::check_planned(&inputs, &planned)?;
    let sensitivities = match (args.sens, block.vary.is_empty()) {
        (false, _) => Sensitivities::Off,
        (true, true) => Sensitivities::To((0..model.designs.len()).map(DesignId).collect()),
        (true, false) => Sensitivities::OfAnalysis,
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
    let others = compare_runs(&args.compare, &compared, name, &settings, out)?;
    let mut runs: Vec<(String, &drivec::simulate::Run)> = vec![(
        args.overlay
            .file
            .as_ref()
            .map_or("the file's values".into(), |o| super::shown(o)),
        &run,
    )];
    runs.extend(others.iter().map(|(n, r)| (n.clone(), r)));
    let simulated = report::Simulated {
        model,
        run: &run,
        warnings: &warnings,
        runs: &runs,
    };
    io::write_planned(&inputs, planned, |file, w| {
        report::write_file(file, &simulated, w)
    })?;
    io::print(|w| match out.format {
        Format::Human if runs.len() > 1 => {
            report::summary(model, &run, w)?;
            drivec::report::compare::table(&runs, w)
        }
        Format::Human => report::summary(model, &run, w),
        Format::Json => report::json(model, &run, &warnings, w),
    })
}

/// The same simulation of each compared model (without sensitivities), named by its overlay.
fn compare_runs(
    paths: &[PathBuf],
    compared: &[super::CheckedModel],
    name: &str,
    settings: &Settings,
    out: Style,
) -> Result<Vec<(String, drivec::simulate::Run)>, Stop> {
    let settings = Settings {
        sensitivities: Sensitivities::Off,
        ..settings.clone()
    };
    paths
        .iter()
        .zip(compared)
        .map(|(path, c)| {
            let sim = blocks::find::<Simulate>(&c.model, Some(name))
                .expect("the overlay changes design values only, not the analyses");
            let mut progress = Progress::new(name, sim.until);
            let run = drivec::simulate::simulate_with(&c.model, sim, &settings, &mut |t| {
                progress.tick(t)
            });
            progress.done();
            let run = run.map_err(|e| failure::simulation(out, name, &e))?;
            Ok((super::shown(path), run))
        })
        .collect()
}
