//! The `drivec` command line: argument parsing and dispatch. Each command lives in `cli/`;
//! none holds model logic.

use clap::{Parser, Subcommand};
use cli::{Color, Dofs, Format, Output, Stop};
use std::path::PathBuf;
use std::process::ExitCode;

mod cli;

#[derive(Parser)]
#[command(
    name = "drivec",
    version,
    about = "Compiler and toolchain for .drive models of electromechanical drive trains"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check .drive files and report every mistake (exit 0 clean, 1 errors, 2 usage or IO).
    Check {
        /// The files to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output format of the diagnostics.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also check the model in this DOF set.
        #[arg(long, value_enum)]
        dofs: Option<Dofs>,
        /// When to colour the output.
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
        /// Print the elaborated model as JSON on stdout (for a single clean file).
        #[arg(long)]
        emit_model: bool,
    },
    /// Natural frequencies and mode shapes, with energy shares and sensitivities.
    Modes {
        file: PathBuf,
        /// The `modes` block to run (default: the file's first, else 10 modes in the drive's DOF set).
        #[arg(long)]
        analysis: Option<String>,
        /// Number of modes (overrides the block's `count`), at least 1.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
        count: Option<u32>,
        /// DOF set (overrides the block's `dofs`).
        #[arg(long, value_enum)]
        dofs: Option<Dofs>,
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
        /// Also plot mode shapes into this SVG file (the block's `plot`, else the first
        /// three elastic modes).
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// The coupled electromechanical transient, with forward sensitivities (exit 0, 1 on a
    /// numerical failure or bad input, 2 usage or IO).
    Simulate {
        file: PathBuf,
        /// The `simulate` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.csv, NAME.json (and NAME_sens.csv with --sens) into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Report the sensitivities to the block's `vary` variables (to every design variable
        /// when the block names none).
        #[arg(long)]
        sens: bool,
        /// Override the block's tolerances (each in (0, 0.1)).
        #[arg(long)]
        rtol: Option<f64>,
        #[arg(long)]
        atol: Option<f64>,
        /// The summary as a table or the whole run as JSON on stdout.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also plot the outputs into this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Apply these design values (an overlay `drivec optimize` wrote).
        #[arg(long)]
        overlay: Option<PathBuf>,
        /// Also simulate with each of these overlays, and show every run's largest peaks
        /// beside the first's and all runs together in `--svg` (the paper's Fig. 16).
        #[arg(long, value_name = "OVERLAY")]
        compare: Vec<PathBuf>,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Which design variables drive the objective's peaks: relative sensitivities and the
    /// predicted change of each peak (the paper's Figs. 12, 15).
    Sensitivity {
        file: PathBuf,
        /// The `sensitivity` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.csv and NAME.json into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also draw the predicted changes as a bar chart into this SVG file (one variable:
        /// against the peaks of every pair, the paper's Fig. 12).
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Study only this one of the block's variables (the paper's Fig. 12).
        #[arg(long, value_name = "NAME")]
        variable: Option<String>,
        /// Also re-simulate with each variable at +increase (one simulation each) and report
        /// the actual change of every peak beside its prediction, flagged where they disagree.
        #[arg(long)]
        resimulate: bool,
        /// Apply these design values first (an overlay `drivec optimize` wrote).
        #[arg(long)]
        overlay: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Min-max optimization of the objective's peaks by sequential linear programming: the
    /// before/after table; with --out the result as JSON, an overlay for `drivec simulate
    /// --overlay`, and the outputs before and after as SVG.
    Optimize {
        file: PathBuf,
        /// The `optimize` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.json, NAME.overlay.drive and NAME.svg into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Write M, C, K, the motors' L* and R, and every derivative as Matrix Market files, with
    /// the DOF map as CSV.
    Matrices {
        file: PathBuf,
        /// The directory to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// DOF set (default: the drive's).
        #[arg(long, value_enum)]
        dofs: Option<Dofs>,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Explain a diagnostic code, such as E0301.
    Explain {
        /// The code; `drivec explain --list` lists them all.
        code: Option<String>,
        #[arg(long)]
        list: bool,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return usage(e),
    };
    let result = match cli.command {
        Command::Check {
            files,
            format,
            dofs,
            color,
            emit_model,
        } => cli::check::run(
            &cli::check::Args {
                files,
                dofs: dofs.map(Dofs::set),
                emit_model,
            },
            Output::new(format, color),
        ),
        Command::Explain { code, list } => cli::explain::run(code.as_deref(), list),
        Command::Matrices {
            file,
            out,
            dofs,
            color,
        } => cli::matrices::run(
            &cli::matrices::Args {
                file,
                out,
                dofs: dofs.map(Dofs::set),
            },
            Output::new(Format::Human, color),
        ),
        Command::Simulate {
            file,
            analysis,
            out,
            sens,
            rtol,
            atol,
            format,
            svg,
            overlay,
            compare,
            color,
        } => cli::simulate::run(
            &cli::simulate::Args {
                file,
                analysis,
                out,
                sens,
                rtol,
                atol,
                svg,
                overlay,
                compare,
            },
            Output::new(format, color),
        ),
        Command::Sensitivity {
            file,
            analysis,
            out,
            format,
            svg,
            variable,
            resimulate,
            overlay,
            color,
        } => cli::sensitivity::run(
            &cli::sensitivity::Args {
                file,
                analysis,
                out,
                svg,
                variable,
                resimulate,
                overlay,
            },
            Output::new(format, color),
        ),
        Command::Optimize {
            file,
            analysis,
            out,
            format,
            color,
        } => cli::optimize::run(
            &cli::optimize::Args {
                file,
                analysis,
                out,
            },
            Output::new(format, color),
        ),
        Command::Modes {
            file,
            analysis,
            count,
            dofs,
            format,
            color,
            svg,
        } => cli::modes::run(
            &cli::modes::Args {
                file,
                analysis,
                count: count.map(|c| c as usize),
                dofs: dofs.map(Dofs::set),
                svg,
            },
            Output::new(format, color),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Stop(code)) => ExitCode::from(code),
    }
}

/// A command line clap refused, or `--help` and `--version`, whose text clap prints: a
/// failure to print it is exit 2 too (a closed pipe a quiet end).
fn usage(e: clap::Error) -> ExitCode {
    let printed = e.print();
    let code = if e.use_stderr() { 2 } else { 0 };
    match printed {
        Ok(()) => ExitCode::from(code),
        Err(io) => ExitCode::from(cli::io::stdout_failed(io).0.max(code)),
    }
}
