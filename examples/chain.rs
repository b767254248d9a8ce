//! Prints the peers' benchmark chain with N shaft segments as `.drive` source.
//!
//! ```text
//! cargo run --example chain -- 64 > examples/chain_64.drive
//! ```
//!
//! N defaults to 8. The text is that of `drivec::generate::chain(N)`; the checked-in
//! `examples/chain_{8,64,512}.drive` are its output, and a unit test keeps them in step.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let arg = std::env::args().nth(1);
    let n = match arg.as_deref() {
        None => 8,
        Some(text) => match text.parse::<usize>() {
            Ok(n) if n >= 1 => n,
            _ => {
                eprintln!("usage: chain [N]   (N: number of shaft segments, an integer >= 1; got `{text}`)");
                return ExitCode::from(2);
            }
        },
    };
    let text = drivec::generate::chain(n);
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("chain: cannot write the output: {e}");
            ExitCode::FAILURE
        }
    }
}
