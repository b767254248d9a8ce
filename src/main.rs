//! The `drivec` command line: argument parsing, file IO, diagnostic rendering, exit codes.
//! Holds no model logic.

use clap::{Parser, Subcommand, ValueEnum};
use drivec::diag;
use drivec::elab::{self, Options};
use drivec::model::DofSet;
use drivec::source::SourceDb;
use std::io::{IsTerminal, Write};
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
        files: Vec<std::path::PathBuf>,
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
        file: std::path::PathBuf,
        /// The `modes` block to run (default: the file's first, else 10 modes in the drive's DOF set).
        #[arg(long)]
        analysis: Option<String>,
        /// Number of modes (overrides the block's `count`).
        #[arg(long)]
        count: Option<usize>,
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
        svg: Option<std::path::PathBuf>,
    },
    /// The coupled electromechanical transient, with forward sensitivities (exit 0, 1 on a
    /// numerical failure or bad input, 2 usage or IO).
    Simulate {
        file: std::path::PathBuf,
        /// The `simulate` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.csv, NAME.json (and NAME_sens.csv with --sens) into this directory.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Report the sensitivities to the block's `vary` variables (to every design variable
        /// when the block names none).
        #[arg(long)]
        sens: bool,
        /// Override the block's tolerances.
        #[arg(long)]
        rtol: Option<f64>,
        #[arg(long)]
        atol: Option<f64>,
        /// The summary as a table or the whole run as JSON on stdout.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also plot the outputs into this SVG file.
        #[arg(long)]
        svg: Option<std::path::PathBuf>,
        /// Apply these design values (an overlay `drivec optimize` wrote).
        #[arg(long)]
        overlay: Option<std::path::PathBuf>,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Which design variables drive the objective's peaks: relative sensitivities and the
    /// predicted change of each peak (the paper's Figs. 12, 15).
    Sensitivity {
        file: std::path::PathBuf,
        /// The `sensitivity` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.csv and NAME.json into this directory.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also draw the predicted changes as a bar chart into this SVG file.
        #[arg(long)]
        svg: Option<std::path::PathBuf>,
        /// Apply these design values first (an overlay `drivec optimize` wrote).
        #[arg(long)]
        overlay: Option<std::path::PathBuf>,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Min-max optimization of the objective's peaks by sequential linear programming: the
    /// before/after table; with --out the result as JSON, an overlay for `drivec simulate
    /// --overlay`, and the outputs before and after as SVG.
    Optimize {
        file: std::path::PathBuf,
        /// The `optimize` block to run (default: the file's first).
        #[arg(long)]
        analysis: Option<String>,
        /// Write NAME.json, NAME.overlay.drive and NAME.svg into this directory.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Write M, C, K, the motors' L* and R, and every derivative as Matrix Market files, with
    /// the DOF map as CSV.
    Matrices {
        file: std::path::PathBuf,
        /// The directory to write into (created if missing).
        #[arg(long)]
        out: std::path::PathBuf,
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

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum Format {
    Human,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

#[derive(Clone, Copy, ValueEnum)]
enum Dofs {
    Torsional,
    Planar,
    Spatial,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli.command {
        Command::Check {
            files,
            format,
            dofs,
            color,
            emit_model,
        } => check(&files, format, dofs, color, emit_model),
        Command::Explain { code, list } => explain(code.as_deref(), list),
        Command::Matrices {
            file,
            out,
            dofs,
            color,
        } => matrices(&file, &out, dofs.map(dof_set), color),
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
            color,
        } => simulate(
            &file,
            &SimulateArgs {
                analysis,
                out,
                sens,
                rtol,
                atol,
                format,
                svg,
                overlay,
            },
            color,
        ),
        Command::Sensitivity {
            file,
            analysis,
            out,
            format,
            svg,
            overlay,
            color,
        } => cli::sensitivity::run(
            &file,
            &cli::sensitivity::Args {
                analysis,
                out,
                format,
                svg,
                overlay,
            },
            color,
        ),
        Command::Optimize {
            file,
            analysis,
            out,
            format,
            color,
        } => cli::optimize::run(
            &file,
            &cli::optimize::Args {
                analysis,
                out,
                format,
            },
            color,
        ),
        Command::Modes {
            file,
            analysis,
            count,
            dofs,
            format,
            color,
            svg,
        } => modes(
            &file,
            analysis.as_deref(),
            count,
            dofs.map(dof_set),
            format,
            svg.as_deref(),
            color,
        ),
    }
}

fn dof_set(d: Dofs) -> DofSet {
    match d {
        Dofs::Torsional => DofSet::Torsional,
        Dofs::Planar => DofSet::Planar,
        Dofs::Spatial => DofSet::Spatial,
    }
}

fn use_color(c: Color) -> bool {
    match c {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
    }
}

/// Reads and checks one file; on errors, renders them and gives the exit code.
fn checked_model(
    path: &std::path::Path,
    opts: &Options,
    color: bool,
) -> Result<drivec::model::Model, ExitCode> {
    let bytes = std::fs::read(path).map_err(|e| {
        eprintln!("error: cannot read {}: {e}", path.display());
        ExitCode::from(2)
    })?;
    let mut db = SourceDb::new();
    let checked = elab::check_bytes(&mut db, &path.display().to_string(), &bytes, opts);
    let _ = diag::render_to(&db, &checked.diagnostics, color, &mut std::io::stderr());
    checked.model.ok_or(ExitCode::from(1))
}

/// The options with the overlay read from `path`, if one is given.
fn overlay_options(path: Option<&std::path::Path>) -> Result<Options, ExitCode> {
    let mut opts = Options::default();
    if let Some(path) = path {
        let text = std::fs::read_to_string(path).map_err(|e| {
            eprintln!("error: cannot read the overlay {}: {e}", path.display());
            ExitCode::from(2)
        })?;
        opts.overlay = Some(elab::Overlay {
            name: path.display().to_string(),
            text,
        });
    }
    Ok(opts)
}

/// Writes the file `path` atomically.
fn write_file_atomically(
    path: &std::path::Path,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| std::io::Error::other("not a file name"))?;
    write_atomically(dir, &name, f)
}

/// Something that writes one output file.
type Writer<'a> = Box<dyn Fn(&mut dyn Write) -> std::io::Result<()> + 'a>;

/// Writes each named file into `dir` (created if missing), atomically; exit code 2 on failure.
fn write_files(dir: &std::path::Path, files: &[(String, Writer<'_>)]) -> Result<(), ExitCode> {
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return Err(ExitCode::from(2));
    }
    for (name, f) in files {
        if let Err(e) = write_atomically(dir, name, |w| f(w)) {
            eprintln!("error: cannot write {}: {e}", dir.join(name).display());
            return Err(ExitCode::from(2));
        }
    }
    Ok(())
}

/// Prints the report on stdout: exit 0, or 2 when stdout cannot take it.
fn print_report(f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> ExitCode {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match f(&mut out).and_then(|_| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write the report: {e}");
            ExitCode::from(2)
        }
    }
}

/// Writes `name` in `dir` through a temporary file, so a reader never sees half a file.
fn write_atomically(
    dir: &std::path::Path,
    name: &str,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = dir.join(format!(".{name}.tmp"));
    {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        f(&mut w)?;
        w.flush()?;
    }
    std::fs::rename(&tmp, dir.join(name))
}

fn matrices(
    path: &std::path::Path,
    dir: &std::path::Path,
    dofs: Option<DofSet>,
    color: Color,
) -> ExitCode {
    use drivec::report::matrices as mm;
    let model = match checked_model(
        path,
        &Options {
            dofs,
            ..Default::default()
        },
        use_color(color),
    ) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let set = dofs.unwrap_or(model.dofs);
    let sys = match drivec::assemble::assemble(&model, set) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let motors: Vec<_> = model
        .motors
        .iter()
        .map(|m| {
            (
                m,
                drivec::assemble::motor::motor_matrices(m, model.designs.len()),
            )
        })
        .collect();
    let n = sys.len();
    let what = |m: &str| {
        format!(
            "{m} of drive `{}`, {} DOF set, SI units; rows and columns as in dofs.csv",
            model.name,
            set.name()
        )
    };
    let mut files: Vec<(String, Writer<'_>)> = vec![
        (
            "dofs.csv".into(),
            Box::new(|w: &mut dyn Write| mm::dof_csv(&model, &sys.dofs, w)),
        ),
        (
            "M.mtx".into(),
            Box::new(|w: &mut dyn Write| mm::matrix_market(n, &sys.m, &what("mass matrix M"), w)),
        ),
        (
            "K.mtx".into(),
            Box::new(|w: &mut dyn Write| {
                mm::matrix_market(n, &sys.k, &what("stiffness matrix K"), w)
            }),
        ),
        (
            "C.mtx".into(),
            Box::new(|w: &mut dyn Write| {
                mm::matrix_market(n, &sys.c, &what("damping matrix C"), w)
            }),
        ),
    ];
    for (d, dv) in model.designs.iter().enumerate() {
        for (m, e) in [("M", &sys.dm[d]), ("K", &sys.dk[d]), ("C", &sys.dc[d])] {
            if e.0.iter().all(|(_, _, v)| *v == 0.0) {
                continue;
            }
            let comment = what(&format!("d{m}/d{} (per {})", dv.name, dv.unit));
            files.push((
                format!("d{m}_d{}.mtx", dv.name),
                Box::new(move |w: &mut dyn Write| mm::matrix_market(n, e, &comment, w)),
            ));
        }
    }
    for (si, ps) in model.planetaries.iter().enumerate() {
        let mut rates = vec![
            (
                format!("K_dcarrier_{}", ps.name),
                "K",
                None,
                &sys.dk_dcarrier[si],
            ),
            (
                format!("M_dcarrier_{}", ps.name),
                "M",
                None,
                &sys.dm_dcarrier[si],
            ),
        ];
        for (d, dv) in model.designs.iter().enumerate() {
            rates.push((
                format!("K_dcarrier_{}_d{}", ps.name, dv.name),
                "K",
                Some(dv),
                &sys.dk_dcarrier_db[si][d],
            ));
            rates.push((
                format!("M_dcarrier_{}_d{}", ps.name, dv.name),
                "M",
                Some(dv),
                &sys.dm_dcarrier_db[si][d],
            ));
        }
        for (file, m, dv, e) in rates {
            if e.0.iter().all(|(_, _, v)| *v == 0.0) {
                continue;
            }
            let of = dv.map_or(String::new(), |dv| {
                format!("d/d{} (per {}) of ", dv.name, dv.unit)
            });
            let comment = what(&format!(
                "{of}d{m}/d(carrier angle of `{}`) (per rad)",
                ps.name
            ));
            files.push((
                format!("d{file}.mtx"),
                Box::new(move |w: &mut dyn Write| mm::matrix_market(n, e, &comment, w)),
            ));
        }
    }
    for (m, mx) in &motors {
        let c = |x: &str| {
            format!(
                "{x} of motor `{}`, currents [i_sx, i_sy, i_rx, i_ry{}], SI units",
                m.name,
                if mx.n == 6 { ", i_px, i_py" } else { "" }
            )
        };
        files.push((
            format!("{}_L.mtx", m.name),
            Box::new(move |w: &mut dyn Write| mm::matrix_market_dense(&mx.l, &c("L*"), w)),
        ));
        let c = |x: &str| {
            format!(
                "{x} of motor `{}` (R* = R + Omega L*, Omega from the speeds)",
                m.name
            )
        };
        files.push((
            format!("{}_R.mtx", m.name),
            Box::new(move |w: &mut dyn Write| mm::matrix_market_dense(&mx.r, &c("R"), w)),
        ));
        for (d, dv) in model.designs.iter().enumerate() {
            if mx.dl[d]
                .iter()
                .flatten()
                .chain(mx.dr[d].iter().flatten())
                .all(|v| *v == 0.0)
            {
                continue;
            }
            let (cl, cr) = (
                format!("dL*/d{} of motor `{}`", dv.name, m.name),
                format!("dR/d{} of motor `{}`", dv.name, m.name),
            );
            files.push((
                format!("{}_dL_d{}.mtx", m.name, dv.name),
                Box::new(move |w: &mut dyn Write| mm::matrix_market_dense(&mx.dl[d], &cl, w)),
            ));
            files.push((
                format!("{}_dR_d{}.mtx", m.name, dv.name),
                Box::new(move |w: &mut dyn Write| mm::matrix_market_dense(&mx.dr[d], &cr, w)),
            ));
        }
    }
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return ExitCode::from(2);
    }
    for (name, f) in &files {
        if let Err(e) = write_atomically(dir, name, |w| f(w)) {
            eprintln!("error: cannot write {}: {e}", dir.join(name).display());
            return ExitCode::from(2);
        }
    }
    println!(
        "{}: wrote {} files to {} ({n} coordinates)",
        path.display(),
        files.len(),
        dir.display()
    );
    ExitCode::SUCCESS
}

fn modes(
    path: &std::path::Path,
    analysis: Option<&str>,
    count: Option<usize>,
    dofs: Option<DofSet>,
    format: Format,
    svg: Option<&std::path::Path>,
    color: Color,
) -> ExitCode {
    let opts = Options {
        dofs,
        ..Default::default()
    };
    let model = match checked_model(path, &opts, use_color(color)) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let blocks: Vec<&drivec::model::Modes> = model
        .analyses
        .iter()
        .filter_map(|a| match a {
            drivec::model::Analysis::Modes(m) => Some(m),
            _ => None,
        })
        .collect();
    let block = match analysis {
        Some(name) => match blocks.iter().find(|b| b.name == name) {
            Some(b) => Some(*b),
            None => {
                let names: Vec<&str> = blocks.iter().map(|b| b.name.as_str()).collect();
                eprintln!(
                    "error: no `modes {name}` block in {}; it has: {}",
                    path.display(),
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                );
                return ExitCode::from(2);
            }
        },
        None => blocks.first().copied(),
    };
    let set = dofs.or(block.map(|b| b.dofs)).unwrap_or(model.dofs);
    let n = count.or(block.map(|b| b.count)).unwrap_or(10);
    let result = match drivec::modal::modes(&model, set, n) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error[{}]: {e}\n  = help: {}", e.code(), e.hint());
            return ExitCode::from(1);
        }
    };
    if format == Format::Human {
        for w in &result.warnings {
            eprintln!("warning[{}]: {w}\n  = help: {}", w.code(), w.hint());
        }
    }
    if let Some(path) = svg {
        let mut which: Vec<usize> = block.map(|b| b.plot.clone()).unwrap_or_default();
        if which.is_empty() {
            which = (1..=result.modes.len())
                .filter(|&i| !result.modes[i - 1].rigid_body)
                .take(3)
                .collect();
        }
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "modes.svg".into());
        if let Err(e) = write_atomically(dir, &name, |w| {
            drivec::report::svg::mode_shapes(&model, &result, &which, w)
        }) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let written = match format {
        Format::Human => drivec::report::modes::table(&model, &result, &mut out),
        Format::Json => drivec::report::modes::json(&model, &result, &mut out),
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write the report: {e}");
            ExitCode::from(2)
        }
    }
}

struct SimulateArgs {
    analysis: Option<String>,
    out: Option<std::path::PathBuf>,
    sens: bool,
    rtol: Option<f64>,
    atol: Option<f64>,
    format: Format,
    svg: Option<std::path::PathBuf>,
    overlay: Option<std::path::PathBuf>,
}

/// Draws `simulating NAME: t = ... s of ... s` on a terminal, at most ten times a second.
struct Progress {
    name: String,
    until: f64,
    shown: Option<std::time::Instant>,
    on: bool,
}

impl Progress {
    fn new(name: &str, until: f64) -> Progress {
        Progress {
            name: name.to_string(),
            until,
            shown: None,
            on: std::io::stderr().is_terminal(),
        }
    }

    fn tick(&mut self, t: f64) {
        if !self.on || self.shown.is_some_and(|s| s.elapsed().as_millis() < 100) {
            return;
        }
        self.shown = Some(std::time::Instant::now());
        eprint!(
            "\rsimulating `{}`: t = {t:.4} s of {} s ({:.0} %)   ",
            self.name,
            self.until,
            100.0 * t / self.until
        );
    }

    fn done(&self) {
        if self.on && self.shown.is_some() {
            eprint!("\r{}\r", " ".repeat(60 + self.name.len()));
        }
    }
}

fn simulate(path: &std::path::Path, args: &SimulateArgs, color: Color) -> ExitCode {
    use drivec::model::Analysis;
    let model = match overlay_options(args.overlay.as_deref())
        .and_then(|opts| checked_model(path, &opts, use_color(color)))
    {
        Ok(m) => m,
        Err(code) => return code,
    };
    let blocks: Vec<&drivec::model::Simulate> = model
        .analyses
        .iter()
        .filter_map(|a| match a {
            Analysis::Simulate(s) => Some(s),
            _ => None,
        })
        .collect();
    let names: Vec<&str> = blocks.iter().map(|b| b.name.as_str()).collect();
    let block = match &args.analysis {
        Some(name) => blocks.iter().find(|b| &b.name == name).copied(),
        None => blocks.first().copied(),
    };
    let Some(block) = block else {
        eprintln!(
            "error: no {} in {}; it has: {}",
            args.analysis
                .as_ref()
                .map_or("`simulate` block".to_string(), |n| format!(
                    "`simulate {n}` block"
                )),
            path.display(),
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        );
        return ExitCode::from(2);
    };
    let mut settings = drivec::simulate::Settings {
        rtol: args.rtol,
        atol: args.atol,
        sensitivities: None,
    };
    if !args.sens {
        settings.sensitivities = Some(vec![]);
    } else if block.sensitivities.is_empty() {
        settings.sensitivities = Some(
            (0..model.designs.len())
                .map(drivec::model::DesignId)
                .collect(),
        );
    }
    for (name, v, ok) in [
        (
            "--rtol",
            args.rtol,
            args.rtol.is_none_or(|r| r > 0.0 && r < 0.1),
        ),
        ("--atol", args.atol, args.atol.is_none_or(|a| a > 0.0)),
    ] {
        if !ok {
            eprintln!(
                "error: {name} {} is out of range (rtol in (0, 0.1), atol > 0)",
                v.unwrap_or(0.0)
            );
            return ExitCode::from(2);
        }
    }
    let mut progress = Progress::new(&block.name, block.until);
    let result =
        drivec::simulate::simulate_with(&model, block, &settings, &mut |t| progress.tick(t));
    progress.done();
    let run = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: simulation `{}` failed: {e}", block.name);
            eprintln!("{}", drivec::simulate::hint(&e));
            return ExitCode::from(1);
        }
    };
    use drivec::report::simulation as rs;
    if let Some(dir) = &args.out {
        let mut files: Vec<(String, Writer<'_>)> = vec![
            (
                format!("{}.csv", run.analysis),
                Box::new(|w: &mut dyn Write| rs::csv(&run, w)),
            ),
            (
                format!("{}.json", run.analysis),
                Box::new(|w: &mut dyn Write| rs::json(&run, w)),
            ),
        ];
        if args.sens {
            files.push((
                format!("{}_sens.csv", run.analysis),
                Box::new(|w: &mut dyn Write| rs::sensitivity_csv(&model, &run, w)),
            ));
        }
        if let Err(code) = write_files(dir, &files) {
            return code;
        }
    }
    if let Some(path) = &args.svg {
        let which: Vec<usize> = (0..run.outputs.len()).collect();
        if let Err(e) = write_file_atomically(path, |w| {
            drivec::report::svg::time_series(&model, &run, &which, w)
        }) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    print_report(|out| match args.format {
        Format::Human => rs::summary(&model, &run, out),
        Format::Json => rs::json(&run, out),
    })
}

fn check(
    files: &[std::path::PathBuf],
    format: Format,
    dofs: Option<Dofs>,
    color: Color,
    emit_model: bool,
) -> ExitCode {
    let opts = Options {
        dofs: dofs.map(dof_set),
        ..Default::default()
    };
    let color = use_color(color);
    let mut any_error = false;
    let mut io_error = false;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for path in files {
        let bytes = match std::fs::read(path) {
            Ok(bytes) => bytes,
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", path.display());
                io_error = true;
                continue;
            }
        };
        let mut db = SourceDb::new();
        let checked = elab::check_bytes(&mut db, &path.display().to_string(), &bytes, &opts);
        let errors = checked.diagnostics.iter().filter(|d| d.is_error()).count();
        let warnings = checked.diagnostics.len() - errors;
        any_error |= errors > 0;
        match format {
            Format::Json => {
                let _ =
                    out.write_all(diag::render_json_lines(&db, &checked.diagnostics).as_bytes());
            }
            Format::Human => {
                let _ = diag::render_to(&db, &checked.diagnostics, color, &mut std::io::stderr());
                let summary = match (&checked.model, errors) {
                    (Some(m), _) => format!(
                        "{}: ok: drive `{}`, {} nodes, {} elements, {} design variables, {}{}",
                        path.display(),
                        m.name,
                        m.nodes.len(),
                        m.element_count(),
                        m.designs.len(),
                        match m.analyses.len() {
                            1 => "1 analysis".to_string(),
                            n => format!("{n} analyses"),
                        },
                        plural_warnings(warnings)
                    ),
                    (None, e) => format!(
                        "{}: {e} error{}{}",
                        path.display(),
                        if e == 1 { "" } else { "s" },
                        plural_warnings(warnings)
                    ),
                };
                if checked.model.is_some() {
                    let _ = writeln!(out, "{summary}");
                } else {
                    eprintln!("{summary}");
                }
            }
        }
        if emit_model {
            if let Some(m) = &checked.model {
                match serde_json::to_string_pretty(m) {
                    Ok(s) => {
                        let _ = writeln!(out, "{s}");
                    }
                    Err(e) => eprintln!("error: cannot write the model: {e}"),
                }
            }
        }
    }
    if io_error {
        ExitCode::from(2)
    } else if any_error {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn plural_warnings(w: usize) -> String {
    match w {
        0 => String::new(),
        1 => ", 1 warning".to_string(),
        n => format!(", {n} warnings"),
    }
}

fn explain(code: Option<&str>, list: bool) -> ExitCode {
    if list || code.is_none() {
        for c in drivec::codes::CODES {
            println!("{}  {}", c.code, c.title);
        }
        return ExitCode::SUCCESS;
    }
    let code = code.unwrap_or_default();
    match drivec::codes::lookup(code) {
        Some(c) => {
            println!("{}: {}\n\n{}", c.code, c.title, c.explanation);
            ExitCode::SUCCESS
        }
        None => {
            eprintln!("error: no diagnostic code `{code}`; `drivec explain --list` lists them");
            ExitCode::from(2)
        }
    }
}
