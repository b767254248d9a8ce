//! The constraints and the verification of an optimization, as tables.

use crate::optimize::drive::{ConstraintResult, ConstraintState, OptimizationResult, Verification};
use std::io::{self, Write};

/// `<= 330 A`, `outside 45 Hz .. 55 Hz`.
fn limit_text(c: &ConstraintResult) -> String {
    let u = &c.unit;
    match (c.relation, c.lower, c.upper) {
        ("<=", _, Some(h)) => format!("<= {h:.6e} {u}"),
        (">=", Some(l), _) => format!(">= {l:.6e} {u}"),
        (rel, Some(l), Some(h)) => format!("{rel} {l:.6e} .. {h:.6e} {u}"),
        (rel, _, _) => rel.to_string(),
    }
}

fn state_text(s: &ConstraintState) -> String {
    let mut t = format!("{:.6e}", s.value);
    if let Some(m) = s.mode {
        t.push_str(&format!(" (mode {m})"));
    }
    t.push_str(match (s.satisfied, s.active) {
        (false, _) => " VIOLATED",
        (true, true) => " active",
        (true, false) => "",
    });
    t
}

/// One line per constraint: its limit, the start's value and the result's.
pub fn table(title: &str, constraints: &[ConstraintResult], out: &mut dyn Write) -> io::Result<()> {
    if constraints.is_empty() {
        return Ok(());
    }
    writeln!(out)?;
    writeln!(out, "{title}")?;
    let w = constraints
        .iter()
        .map(|c| c.label.len())
        .fold(10, usize::max);
    let wl = constraints
        .iter()
        .map(|c| limit_text(c).len())
        .fold(5, usize::max);
    writeln!(
        out,
        "{:<w$}  {:<wl$}  {:>26}  {:>26}",
        "constraint", "limit", "start", "result"
    )?;
    for c in constraints {
        writeln!(
            out,
            "{:<w$}  {:<wl$}  {:>26}  {:>26}",
            c.label,
            limit_text(c),
            state_text(&c.before),
            state_text(&c.after)
        )?;
    }
    writeln!(
        out,
        "(active: within 1 % of its limit; a band's value is its mode nearest to the band)"
    )
}

/// The verification's peaks and constraints beside the optimization's.
pub fn verification(
    r: &OptimizationResult,
    v: &Verification,
    out: &mut dyn Write,
) -> io::Result<()> {
    writeln!(out)?;
    writeln!(
        out,
        "verification in the {} model: largest peak {:.6e} -> {:.6e} ({:+.2} %), optimization \
         model {:.6e} -> {:.6e}",
        v.dofs,
        v.worst_before,
        v.worst_after,
        100.0 * (v.worst_after / v.worst_before - 1.0),
        r.worst_before,
        r.worst_after
    )?;
    for (b, a) in v.peaks_before.iter().zip(&v.peaks_after) {
        writeln!(
            out,
            "  {:<24} {:>14.6e} -> {:>14.6e}",
            format!("{} #{}", b.label, b.rank),
            b.value,
            a.value
        )?;
    }
    table(
        &format!("constraints in the {} model:", v.dofs),
        &v.constraints,
        out,
    )?;
    if v.disagreements.is_empty() {
        writeln!(out, "the verification agrees with the optimization")
    } else {
        for d in &v.disagreements {
            writeln!(out, "disagreement: {d}")?;
        }
        Ok(())
    }
}
