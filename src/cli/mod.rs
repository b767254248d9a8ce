//! The commands of the sensitivity study and the optimization (the rest is in `main.rs`).

pub mod optimize;
pub mod sensitivity;

use drivec::model::{Analysis, Model};
use std::process::ExitCode;

/// The analysis block of kind `kind` named `name` (the first without a name), or the usage
/// error that lists what the file has.
pub fn pick<'m, T>(
    model: &'m Model,
    path: &std::path::Path,
    kind: &str,
    name: Option<&str>,
    of: impl Fn(&'m Analysis) -> Option<&'m T>,
    name_of: impl Fn(&T) -> &str,
) -> Result<&'m T, ExitCode> {
    let blocks: Vec<&T> = model.analyses.iter().filter_map(of).collect();
    let found = match name {
        Some(n) => blocks.iter().find(|b| name_of(b) == n).copied(),
        None => blocks.first().copied(),
    };
    found.ok_or_else(|| {
        let names: Vec<&str> = blocks.iter().map(|b| name_of(b)).collect();
        eprintln!(
            "error: no `{kind}{}` block in {}; it has: {}",
            name.map_or(String::new(), |n| format!(" {n}")),
            path.display(),
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        );
        ExitCode::from(2)
    })
}
