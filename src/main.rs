//! The `drivec` command line: argument parsing, file IO, diagnostic rendering, exit codes.
//! Holds no model logic.

use clap::{Parser, Subcommand, ValueEnum};
use drivec::diag;
use drivec::elab::{self, Options};
use drivec::model::DofSet;
use drivec::source::SourceDb;
use std::io::{IsTerminal, Write};
use std::process::ExitCode;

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
    }
}

fn check(
    files: &[std::path::PathBuf],
    format: Format,
    dofs: Option<Dofs>,
    color: Color,
    emit_model: bool,
) -> ExitCode {
    let opts = Options {
        dofs: dofs.map(|d| match d {
            Dofs::Torsional => DofSet::Torsional,
            Dofs::Planar => DofSet::Planar,
            Dofs::Spatial => DofSet::Spatial,
        }),
    };
    let color = match color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
    };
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
