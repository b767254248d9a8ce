//! The one-line progress of a simulation on a terminal.

use std::io::{IsTerminal, Write};

/// Draws `simulating NAME: t = ... s of ... s` on a terminal, at most ten times a second.
pub struct Progress {
    /// What the line says before the time (`simulating `NAME``).
    what: String,
    until: f64,
    shown: Option<std::time::Instant>,
    on: bool,
}

impl Progress {
    pub fn new(name: &str, until: f64) -> Progress {
        Progress::titled(format!("simulating `{name}`"), until)
    }

    /// A progress line that starts with `what` instead.
    pub fn titled(what: String, until: f64) -> Progress {
        Progress {
            what,
            until,
            shown: None,
            on: std::io::stderr().is_terminal(),
        }
    }

    pub fn tick(&mut self, t: f64) {
        if !self.on || self.shown.is_some_and(|s| s.elapsed().as_millis() < 100) {
            return;
        }
        self.shown = Some(std::time::Instant::now());
        let _ = write!(
            std::io::stderr(),
            "\r{}: t = {t:.4} s of {} s ({:.0} %)   ",
            self.what,
            self.until,
            100.0 * t / self.until
        );
    }

    pub fn done(&self) {
        if self.on && self.shown.is_some() {
            let _ = write!(
                std::io::stderr(),
                "\r{}\r",
                " ".repeat(48 + self.what.len())
            );
        }
    }
}
