//! The speeds of a `modes` block that spins the drive: `speeds = 0 rpm .. 3000 rpm` (with
//! `steps`, a Campbell diagram) or one speed, and the excitation `orders` whose crossings
//! with the natural frequencies are the critical speeds.

use super::props::Got;
use super::props::Props;
use super::Elab;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;

/// Speeds of a Campbell diagram unless `steps` says otherwise.
const STEPS: u32 = 21;

/// At most this many speeds: each is a dense eigen-solve of twice the system's size.
const MAX_STEPS: u32 = 1000;

/// The fastest speed a Campbell diagram may reach, rad/s (1,000,000 rpm): ten times the
/// fastest turbomachinery, so that only a slip of units goes beyond.
const MAX_SPEED: f64 = 1.0e6 * 2.0 * std::f64::consts::PI / 60.0;

impl<'a> Elab<'a> {
    /// The reference (first motor's) speeds, rad/s, ascending; empty without `speeds`.
    pub(crate) fn speeds(&mut self, p: &mut Props<'a>) -> Option<Vec<f64>> {
        let steps = match self.int(p, "steps", 2) {
            Got::Absent => None,
            g => Some(g.ok()?),
        };
        let Some((_, value, module)) = p.find("speeds") else {
            if let (Some(_), Some((key, _, _))) = (steps, p.find("steps")) {
                self.err(e0405_steps_without_speeds(key.span));
                return None;
            }
            return Some(Vec::new());
        };
        if self.m.motors.is_empty() {
            self.err(e0405_speeds_without_motor(value.span));
            return None;
        }
        let owner = p.owner.clone();
        let speed = |el: &mut Self, e: &'a ast::Expr| {
            let q = el.eval_dim(e, module, Dim::ANGULAR_SPEED, &owner, "speeds")?;
            if q.v < 0.0 {
                el.err(e0401_negative_speed(e.span));
                return None;
            }
            if q.v > MAX_SPEED {
                el.err(e0402_speed_beyond_drives(e.span, q.v));
                return None;
            }
            Some(q.v)
        };
        match &value.kind {
            ast::ExprKind::Range(lo, hi) => {
                let (lo, hi) = (speed(self, lo), speed(self, hi));
                let (lo, hi) = (lo?, hi?);
                if lo >= hi {
                    self.err(e0404_empty_speeds(value.span));
                    return None;
                }
                let n = steps.unwrap_or(STEPS);
                if n > MAX_STEPS {
                    let span = p.find("steps").map_or(value.span, |f| f.1.span);
                    self.err(e0402_too_many_steps(span, n));
                    return None;
                }
                let step = (hi - lo) / f64::from(n - 1);
                Some((0..n).map(|i| lo + step * f64::from(i)).collect())
            }
            _ => {
                if let Some((key, _, _)) = p.find("steps") {
                    self.err(e0405_steps_without_range(key.span));
                    return None;
                }
                Some(vec![speed(self, value)?])
            }
        }
    }

    /// The excitation orders, per revolution of the first motor's rotor (default 1 and 2).
    pub(crate) fn orders(&mut self, p: &mut Props<'a>) -> Option<Vec<f64>> {
        let Some((_, value, module)) = p.find("orders") else {
            return Some(vec![1.0, 2.0]);
        };
        let ast::ExprKind::List(items) = &value.kind else {
            self.err(e0414_orders_list(value.span));
            return None;
        };
        let owner = p.owner.clone();
        let mut out = Vec::new();
        for it in items {
            let q = self.eval_dim(it, module, Dim::NONE, &owner, "orders")?;
            if q.v <= 0.0 {
                self.err(e0401_order_not_positive(it.span));
                return None;
            }
            out.push(q.v);
        }
        Some(out)
    }
}

pub(crate) fn e0436_coupled_at_speeds(span: Span) -> Diagnostic {
    Diagnostic::error("E0436", "`motor = coupled` and `speeds` in one modes block")
        .primary(span, "the coupled modes are at the operating point")
        .help("the coupled modes and the Campbell diagram are separate analyses: give each its own `modes` block")
}

fn e0401_negative_speed(span: Span) -> Diagnostic {
    Diagnostic::error("E0401", "a speed of a Campbell diagram is negative")
        .primary(span, "below zero")
        .help("the speeds are of the first motor's rotor in its positive sense, from 0 up")
}

fn e0402_speed_beyond_drives(span: Span, v: f64) -> Diagnostic {
    Diagnostic::error(
        "E0402",
        format!(
            "a speed of {:.3e} rpm is beyond any drive",
            v * 60.0 / (2.0 * std::f64::consts::PI)
        ),
    )
    .primary(span, "above 1,000,000 rpm")
    .help("check the unit: `rpm` is revolutions per minute, `rad/s` radians per second")
}

fn e0401_order_not_positive(span: Span) -> Diagnostic {
    Diagnostic::error("E0401", "an excitation order must be positive")
        .primary(span, "not above zero")
        .help(
            "an order is the number of excitations per revolution of the motor's rotor: 1, 2, ...",
        )
}

fn e0404_empty_speeds(span: Span) -> Diagnostic {
    Diagnostic::error("E0404", "the speed range is empty")
        .primary(span, "its lower end is not below its upper end")
        .help("write the range from low to high: `speeds = 0 rpm .. 3000 rpm`")
}

fn e0402_too_many_steps(span: Span, n: u32) -> Diagnostic {
    Diagnostic::error(
        "E0402",
        format!("{n} speeds are more than a Campbell diagram takes ({MAX_STEPS})"),
    )
    .primary(span, "too many steps")
    .help("each speed is an eigen-solve; 21 to 101 speeds draw the diagram")
}

fn e0405_steps_without_speeds(span: Span) -> Diagnostic {
    Diagnostic::error("E0405", "`steps` is given without `speeds`")
        .primary(span, "steps of which range?")
        .help("give the range: `speeds = 0 rpm .. 3000 rpm, steps = 31`")
}

fn e0405_steps_without_range(span: Span) -> Diagnostic {
    Diagnostic::error("E0405", "`steps` needs a range of speeds")
        .primary(span, "`speeds` is one speed")
        .help("write `speeds = LOW .. HIGH` for a Campbell diagram, or leave out `steps`")
}

fn e0405_speeds_without_motor(span: Span) -> Diagnostic {
    Diagnostic::error("E0405", "`speeds` needs a motor")
        .primary(span, "the speeds are of the first motor's rotor")
        .help("add the motor that drives the train, or leave out `speeds` for the modes at rest")
}

fn e0414_orders_list(span: Span) -> Diagnostic {
    Diagnostic::error("E0414", "`orders` is a list of numbers")
        .primary(span, "expected `[1, 2, ...]`")
        .help("write `orders = [1, 2]`: excitations per revolution of the motor's rotor")
}
