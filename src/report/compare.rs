//! Several runs of one simulation on the same panels: the start and each optimum's overlay,
//! as the paper's Fig. 16 shows them. One panel per output (their units differ), one line
//! and one legend entry per run; and the table of each run's largest |P| per output.

use super::svg::{esc, extent, Panel};
use crate::simulate::Run;
use std::fmt::Write as _;
use std::io::{self, Write};

const COLORS: [&str; 6] = [
    "#555555", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
];

/// The largest |P| of output `o` of `run`: its largest local maximum or a grid value.
fn largest(run: &Run, o: usize) -> f64 {
    let grid = run.outputs[o]
        .values
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    run.peaks[o].iter().fold(grid, |m, p| m.max(p.value.abs()))
}

/// `runs` are (name, run) with the same outputs; every output gets a panel.
pub fn svg(title: &str, runs: &[(String, &Run)], out: &mut dyn Write) -> io::Result<()> {
    let Some((_, first)) = runs.first() else {
        return Ok(());
    };
    let outputs = first.outputs.len();
    let (w, panel, left, right, top) = (900.0, 190.0, 90.0, 30.0, 34.0);
    let legend = 16.0 * runs.len() as f64 + 10.0;
    let h = top + legend + panel * outputs as f64 + 20.0;
    let pw = w - left - right;
    let t0 = first.times.first().copied().unwrap_or(0.0);
    let t1 = runs
        .iter()
        .filter_map(|(_, r)| r.times.last().copied())
        .fold(t0, f64::max);
    let span = if t1 > t0 { t1 - t0 } else { 1.0 };
    let x = |t: f64| left + pw * (t - t0) / span;
    let mut s = String::new();
    super::svg::open(&mut s, w, h);
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="18" font-size="13">{}</text>"#,
        esc(title)
    );
    for (k, (name, run)) in runs.iter().enumerate() {
        let y = top + 16.0 * k as f64 + 8.0;
        let color = COLORS[k % COLORS.len()];
        let _ = writeln!(
            s,
            r#"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{color}" stroke-width="2"/>"#,
            left + 24.0
        );
        let worst: Vec<String> = (0..outputs.min(run.outputs.len()))
            .map(|o| format!("{:.4e}", largest(run, o)))
            .collect();
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}">{} (largest |P|: {})</text>"#,
            left + 30.0,
            y + 4.0,
            esc(name),
            worst.join(", ")
        );
    }
    for o in 0..outputs {
        let py = top + legend + panel * o as f64;
        let ph = panel - 40.0;
        let range = extent(
            runs.iter()
                .filter_map(|(_, r)| r.outputs.get(o))
                .flat_map(|s| s.values.iter()),
        );
        let at = Panel::new(left, pw, py, ph, range);
        let series = &first.outputs[o];
        at.frame(&mut s, &series.label, &series.unit, "");
        for (k, (_, run)) in runs.iter().enumerate() {
            let Some(series) = run.outputs.get(o) else {
                continue;
            };
            at.line(
                &mut s,
                (&run.times, &series.values),
                &x,
                (COLORS[k % COLORS.len()], "1"),
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">t: {t0} s .. {t1} s</text>"#,
            left + pw / 2.0,
            py + ph + 14.0
        );
    }
    let _ = writeln!(s, "</svg>");
    out.write_all(s.as_bytes())
}

/// Each output's largest |P| in each run, and its change against the first run.
pub fn table(runs: &[(String, &Run)], out: &mut dyn Write) -> io::Result<()> {
    let Some((_, first)) = runs.first() else {
        return Ok(());
    };
    writeln!(out)?;
    writeln!(
        out,
        "largest |P| of each output, each run against the first:"
    )?;
    let wn = runs.iter().map(|(n, _)| n.len()).fold(4, usize::max);
    write!(out, "{:<wn$}", "run")?;
    for s in &first.outputs {
        write!(out, "  {:>26}", format!("{} [{}]", s.label, s.unit))?;
    }
    writeln!(out)?;
    for (name, run) in runs {
        write!(out, "{name:<wn$}")?;
        for o in 0..first.outputs.len() {
            let v = largest(run, o);
            let base = largest(first, o);
            let change = if base > 0.0 {
                format!(" ({:+.1} %)", 100.0 * (v / base - 1.0))
            } else {
                String::new()
            };
            write!(out, "  {:>26}", format!("{v:.5e}{change}"))?;
        }
        writeln!(out)?;
    }
    Ok(())
}
