//! The optimization's report: the iteration log line, the before/after table of every peak,
//! JSON, and the objective's outputs before and after as SVG (the paper's Figs. 13, 14, 16).

use super::svg::esc;
use crate::optimize::drive::{OptimizationResult, Step};
use std::fmt::Write as _;
use std::io::{self, Write};

/// One line per SLP step.
pub fn step_line(s: &Step) -> String {
    let excess = match s.excess {
        Some(e) if e > 0.0 => format!(", a constraint {:.3} % beyond its limit", 100.0 * e),
        Some(_) => ", constraints hold".to_string(),
        None => String::new(),
    };
    format!(
        "step {:>3}: largest peak |P| {:.6e}, {}, move limit {:.3} %, {} peaks{excess}",
        s.index,
        s.worst,
        match (s.accepted, s.restoring) {
            (true, true) => "accepted (restoring)",
            (true, false) => "accepted",
            (false, true) => "rejected (restoring)",
            (false, false) => "rejected",
        },
        100.0 * s.move_limit,
        s.peaks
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
    for d in &r.designs {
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
    writeln!(
        out,
        "{:<24} {:>11} {:>14} {:>11} {:>14} {:>9}",
        "peak", "t before", "P before", "t after", "P after", "change"
    )?;
    for b in &r.peaks_before {
        let a = r
            .peaks_after
            .iter()
            .find(|a| a.label == b.label && a.rank == b.rank);
        let (ta, pa, ch) = match a {
            Some(a) => (
                format!("{:.6}", a.t),
                format!("{:.6e}", a.value),
                format!("{:.2}%", 100.0 * (a.value.abs() / b.value.abs() - 1.0)),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        writeln!(
            out,
            "{:<24} {:>11.6} {:>14.6e} {ta:>11} {pa:>14} {ch:>9}",
            format!("{} #{}", b.label, b.rank),
            b.t,
            b.value
        )?;
    }
    let unit = r.peaks_before.first().map_or("", |p| p.unit.as_str());
    writeln!(out)?;
    writeln!(
        out,
        "largest peak: {:.6e} {unit} -> {:.6e} {unit} ({:+.2} %)",
        r.worst_before,
        r.worst_after,
        100.0 * (r.worst_after / r.worst_before - 1.0)
    )?;
    super::constraints::table("constraints:", &r.constraints, out)?;
    match &r.verification {
        Some(v) => super::constraints::verification(r, v, out),
        None => Ok(()),
    }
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
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        s,
        r##"<text x="{left}" y="18" font-size="13">optimization `{}`: before (grey) and after (blue), largest peak {:.4e} -&gt; {:.4e}</text>"##,
        esc(&r.name),
        r.worst_before,
        r.worst_after
    );
    for (k, &o) in r.pairs.iter().enumerate() {
        let py = top + panel * k as f64;
        let ph = panel - 40.0;
        let (sb, sa) = (&before.outputs[o], &after.outputs[o]);
        let (lo, hi) = sb
            .values
            .iter()
            .chain(&sa.values)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let y = |v: f64| py + ph * (hi - v) / (hi - lo);
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{py:.1}" width="{pw}" height="{ph:.1}" fill="none" stroke="#888"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}">{} [{}]</text>"#,
            left + 6.0,
            py + 13.0,
            esc(&sb.label),
            esc(&sb.unit)
        );
        for v in [lo, hi] {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.4e}</text>"#,
                left - 4.0,
                y(v) + 4.0
            );
        }
        for (run, series, color) in [(before, sb, "#999999"), (after, sa, "#1f77b4")] {
            let pts: Vec<String> = run
                .times
                .iter()
                .zip(&series.values)
                .map(|(t, v)| format!("{:.2},{:.2}", x(*t), y(*v)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="{color}" stroke-width="1.2" points="{}"/>"#,
                pts.join(" ")
            );
        }
        for (peaks, color) in [(&r.peaks_before, "#555555"), (&r.peaks_after, "#1f77b4")] {
            for p in peaks.iter().filter(|p| p.label == sb.label) {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="3.5" fill="none" stroke="{color}"/>"#,
                    x(p.t),
                    y(p.value)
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
