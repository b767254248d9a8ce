//! The optimization's report: the iteration log line, the before/after table of every peak,
//! JSON, and the objective's outputs before and after as SVG (the paper's Figs. 13, 14, 16).

use super::files::Plan;
use super::objective::{references, relative, worst_name, worst_unit};
use super::svg::{esc, extent, Panel};
use crate::model::{Normalize, Objective, ObjectiveKind};
use crate::objective::{Measure, ObjectiveValue};
use crate::optimize::drive::{IterationResult, OptimizationResult};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::Path;

/// One line per SLP step of an optimization of `objective`.
pub fn iteration_line(s: &IterationResult, objective: &Objective) -> String {
    let normalized = objective.normalize != Normalize::None;
    let what = match (objective.kind, normalized) {
        (ObjectiveKind::Integral, false) => "integral of P^2",
        (ObjectiveKind::Integral, true) => "integral of (P / reference)^2",
        (_, false) => "peak |P|",
        (_, true) => "peak |P| / reference",
    };
    let excess = match s.excess {
        Some(e) if e > 0.0 => format!(", a constraint {:.3} % beyond its limit", 100.0 * e),
        Some(_) => ", constraints hold".to_string(),
        None => String::new(),
    };
    format!(
        "step {:>3}: largest {what} {:.6e}, {}, move limit {:.3} %, {} {}{excess}",
        s.index,
        s.worst,
        match (s.accepted, s.restoring) {
            (true, true) => "accepted (restoring)",
            (true, false) => "accepted",
            (false, true) => "rejected (restoring)",
            (false, false) => "rejected",
        },
        100.0 * s.move_limit,
        s.peaks,
        if objective.kind == ObjectiveKind::Integral {
            "integrals"
        } else {
            "peaks"
        }
    )
}

pub fn table(r: &OptimizationResult, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "optimization `{}` (simulation `{}`): {}",
        r.name, r.simulation, r.termination
    )?;
    writeln!(
        out,
        "{} simulations, {} steps",
        r.evaluations,
        r.steps.len()
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "{:<20} {:>14} {:>14} {:>9}   bounds",
        "design variable", "start", "optimum", "change"
    )?;
    for d in &r.vary {
        writeln!(
            out,
            "{:<20} {:>14.6e} {:>14.6e} {:>8.2}%   {:.4e} .. {:.4e} {}",
            d.name,
            d.start,
            d.optimum,
            100.0 * (d.optimum / d.start - 1.0),
            d.lower,
            d.upper,
            d.unit
        )?;
    }
    writeln!(out)?;
    match r.peaks_before.first().map(|p| p.kind) {
        Some(Measure::Integral) => integral_table(r, out)?,
        _ => peak_table(r, out)?,
    }
    let refs = references(&r.peaks_before);
    if !refs.is_empty() {
        writeln!(out)?;
        writeln!(
            out,
            "normalized: each value relative to its output's reference"
        )?;
        for line in refs {
            writeln!(out, "{line}")?;
        }
    }
    writeln!(out)?;
    writeln!(
        out,
        "largest {}: {} -> {} ({:+.2} %)",
        worst_name(&r.peaks_before),
        with_unit(r.worst_before, &worst_unit(&r.peaks_before)),
        with_unit(r.worst_after, &worst_unit(&r.peaks_before)),
        100.0 * (r.worst_after / r.worst_before - 1.0)
    )?;
    super::constraints::table("constraints:", &r.constraints, out)?;
    match &r.verification {
        Some(v) => super::constraints::verification(r, v, out),
        None => Ok(()),
    }
}

/// `1.5e4 N*m`; a relative value (unit `1`) bare.
fn with_unit(v: f64, unit: &str) -> String {
    match unit {
        "" | "1" => format!("{v:.6e}"),
        u => format!("{v:.6e} {u}"),
    }
}

/// The same value after the optimization: the peak of the same pair and rank.
fn after<'a>(r: &'a OptimizationResult, b: &ObjectiveValue) -> Option<&'a ObjectiveValue> {
    r.peaks_after
        .iter()
        .find(|a| a.label == b.label && a.rank == b.rank)
}

/// Peaks before and after; normalized ones also relative to their reference, with the unit
/// of P on every row (the outputs' units differ).
fn peak_table(r: &OptimizationResult, out: &mut dyn Write) -> io::Result<()> {
    let normalized = r.peaks_before.iter().any(|p| p.normalized.is_some());
    write!(
        out,
        "{:<24} {:>11} {:>14} {:>11} {:>14} {:>9}",
        "peak", "t before", "P before", "t after", "P after", "change"
    )?;
    if normalized {
        write!(
            out,
            " {:>14} {:>14}   unit of P",
            "|P|/ref before", "|P|/ref after"
        )?;
    }
    writeln!(out)?;
    for b in &r.peaks_before {
        let a = after(r, b);
        let (ta, pa, ch, ra) = match a {
            Some(a) => (
                format!("{:.6}", a.t),
                format!("{:.6e}", a.value),
                format!("{:.2}%", 100.0 * (a.value.abs() / b.value.abs() - 1.0)),
                format!("{:.6e}", relative(a)),
            ),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        write!(
            out,
            "{:<24} {:>11.6} {:>14.6e} {ta:>11} {pa:>14} {ch:>9}",
            b.name(),
            b.t,
            b.value
        )?;
        if normalized {
            write!(out, " {:>14.6e} {ra:>14}   {}", relative(b), b.unit)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// Integrals of P^2 before and after, in psi's unit (`s` when normalized).
fn integral_table(r: &OptimizationResult, out: &mut dyn Write) -> io::Result<()> {
    let window = r
        .peaks_before
        .first()
        .map_or(String::new(), super::objective::window_text);
    writeln!(
        out,
        "{:<32} {:>14} {:>14} {:>9}   unit ({window})",
        "integral", "before", "after", "change"
    )?;
    for b in &r.peaks_before {
        let (pa, ch) = match after(r, b) {
            Some(a) => (
                format!("{:.6e}", a.psi),
                format!("{:.2}%", 100.0 * (a.psi / b.psi - 1.0)),
            ),
            None => ("-".into(), "-".into()),
        };
        writeln!(
            out,
            "{:<32} {:>14.6e} {pa:>14} {ch:>9}   {}",
            b.name(),
            b.psi,
            b.psi_unit
        )?;
    }
    Ok(())
}

pub fn json(r: &OptimizationResult, out: &mut dyn Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, r)?;
    writeln!(out)
}

/// One panel per objective pair: before (grey) and after (blue), peaks marked.
pub fn before_after(r: &OptimizationResult, out: &mut dyn Write) -> io::Result<()> {
    let (Some(before), Some(after)) = (&r.run_before, &r.run_after) else {
        return Ok(());
    };
    let (w, panel, left, right, top) = (900.0, 200.0, 80.0, 30.0, 34.0);
    let h = top + panel * r.pairs.len() as f64 + 20.0;
    let pw = w - left - right;
    let t0 = before.times.first().copied().unwrap_or(0.0);
    let t1 = before.times.last().copied().unwrap_or(1.0).max(t0 + 1e-12);
    let x = |t: f64| left + pw * (t - t0) / (t1 - t0);
    let mut s = String::new();
    super::svg::open(&mut s, w, h);
    let _ = writeln!(
        s,
        r##"<text x="{left}" y="18" font-size="13">optimization `{}`: before (grey) and after (blue), largest {} {:.4e} -&gt; {:.4e}</text>"##,
        esc(&r.name),
        esc(worst_name(&r.peaks_before)),
        r.worst_before,
        r.worst_after
    );
    for (k, &o) in r.pairs.iter().enumerate() {
        let py = top + panel * k as f64;
        let ph = panel - 40.0;
        let (sb, sa) = (&before.outputs[o], &after.outputs[o]);
        let at = Panel::new(left, pw, py, ph, extent(sb.values.iter().chain(&sa.values)));
        let y = |v: f64| at.y(v);
        at.frame(&mut s, &sb.label, &sb.unit, "");
        for (run, series, color) in [(before, sb, "#999999"), (after, sa, "#1f77b4")] {
            at.line(&mut s, (&run.times, &series.values), &x, (color, "1.2"));
        }
        for (peaks, color) in [(&r.peaks_before, "#555555"), (&r.peaks_after, "#1f77b4")] {
            for p in peaks
                .iter()
                .filter(|p| p.label == sb.label && p.kind == Measure::Peak)
            {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="3.5" fill="none" stroke="{color}"/>"#,
                    x(p.t),
                    y(p.value)
                );
            }
        }
        // An integral's window, as dashed lines.
        for p in r
            .peaks_before
            .iter()
            .filter(|p| p.label == sb.label && p.kind == Measure::Integral)
        {
            for t in [p.window.0, p.window.1] {
                let _ = writeln!(
                    s,
                    r##"<line x1="{:.2}" y1="{py:.1}" x2="{:.2}" y2="{:.1}" stroke="#555" stroke-dasharray="4 3"/>"##,
                    x(t),
                    x(t),
                    py + ph
                );
            }
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{t0} s .. {t1} s</text>"#,
            left + pw / 2.0,
            py + ph + 14.0
        );
    }
    let _ = writeln!(s, "</svg>");
    out.write_all(s.as_bytes())
}

/// The files `drivec optimize` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimizationFile {
    Json,
    /// The optimum as design values, for `drivec simulate --overlay`.
    Overlay,
    Svg,
}

/// `NAME.json`, `NAME.overlay.drive` and `NAME.svg` in `dir`.
pub fn files(name: &str, dir: Option<&Path>) -> Plan<OptimizationFile> {
    let in_dir = [
        (".json", OptimizationFile::Json),
        (".overlay.drive", OptimizationFile::Overlay),
        (".svg", OptimizationFile::Svg),
    ];
    super::files::plan(dir, name, in_dir, None)
}

/// Writes one of the files of [`files`]; `overlay` is the optimum's overlay text.
pub fn write_file(
    file: OptimizationFile,
    r: &OptimizationResult,
    overlay: &str,
    out: &mut dyn Write,
) -> io::Result<()> {
    match file {
        OptimizationFile::Json => json(r, out),
        OptimizationFile::Overlay => out.write_all(overlay.as_bytes()),
        OptimizationFile::Svg => before_after(r, out),
    }
}
