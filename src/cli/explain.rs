//! `drivec explain CODE` and `drivec explain --list`.

use super::{io, Stop};

#[derive(clap::Args)]
pub struct Args {
    /// The code; `drivec explain --list` lists them all.
    pub code: Option<String>,
    /// List every code with its title.
    #[arg(long)]
    pub list: bool,
}

pub fn run(code: Option<&str>, list: bool) -> Result<(), Stop> {
    match (code, list) {
        (Some(c), true) => {
            say!("error: give a code or --list, not both (`drivec explain {c}` explains it)");
            Err(Stop::USAGE)
        }
        (None, _) => io::print(|w| {
            for c in drivec::codes::all() {
                writeln!(w, "{}  {}", c.code, c.title)?;
            }
            Ok(())
        }),
        (Some(code), false) => match drivec::codes::lookup(code) {
            Some(c) => io::print(|w| writeln!(w, "{}: {}\n\n{}", c.code, c.title, c.explanation)),
            None => {
                say!("error: no diagnostic code `{code}`; `drivec explain --list` lists them");
                Err(Stop::USAGE)
            }
        },
    }
}
