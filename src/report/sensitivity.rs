//! The sensitivity study (the paper's Figs. 12, 15): a table, CSV, JSON and an SVG bar chart of
//! the relative sensitivity of every objective peak to every design variable.

use super::objective::{references, relative, window_text};
use super::svg::esc;
use crate::objective::{Measure, ObjectiveValue, Study};
use std::fmt::Write as _;
use std::io::{self, Write};

const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

fn peak_name(p: &ObjectiveValue) -> String {
    p.name()
}

fn is_integral(s: &Study) -> bool {
    s.peaks.iter().any(|p| p.kind == Measure::Integral)
}

fn is_normalized(s: &Study) -> bool {
    s.peaks.iter().any(|p| p.normalized.is_some())
}

/// One row of the values table: a peak's time, P and unit (and |P| relative to its
/// reference), or an integral with its unit and the root mean square of P.
fn value_row(p: &ObjectiveValue, out: &mut dyn Write) -> io::Result<()> {
    match p.kind {
        Measure::Peak => {
            write!(
                out,
                "{:<28} {:>11.6} {:>14.6e}   {}",
                peak_name(p),
                p.t,
                p.value,
                p.unit
            )?;
            if p.normalized.is_some() {
                write!(out, ", |P|/ref {:.6e}", relative(p))?;
            }
            writeln!(out)
        }
        Measure::Integral => writeln!(
            out,
            "{:<36} {:>14.6e}   {} {} (root mean square of P {:.6e} {})",
            peak_name(p),
            p.psi,
            p.psi_unit,
            window_text(p),
            p.value,
            p.unit
        ),
    }
}

pub fn table(s: &Study, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "sensitivity study `{}` (simulation `{}`): {} {}, {} design variables",
        s.name,
        s.simulation,
        s.peaks.len(),
        if is_integral(s) { "integrals" } else { "peaks" },
        s.designs.len()
    )?;
    writeln!(out)?;
    if is_integral(s) {
        writeln!(out, "{:<36} {:>14}   unit", "integral", "value")?;
    } else {
        writeln!(
            out,
            "{:<28} {:>11} {:>14}   peak P at t",
            "peak", "t (s)", "P"
        )?;
    }
    for p in &s.peaks {
        value_row(p, out)?;
    }
    let refs = references(&s.peaks);
    if !refs.is_empty() {
        writeln!(out)?;
        writeln!(
            out,
            "normalized: psi relative to the square of its output's reference"
        )?;
        for line in refs {
            writeln!(out, "{line}")?;
        }
    }
    let (psi, changed) = if is_integral(s) {
        (
            "the integral of P^2",
            "the root mean square of P over the window",
        )
    } else {
        ("P^2", "each peak |P|")
    };
    for (title, m, percent) in [
        (
            &*format!("relative sensitivity (b/psi) dpsi/db, psi = {psi}"),
            &s.relative,
            false,
        ),
        (
            &*format!(
                "predicted change of {changed} for a {:+.0} % change of one variable",
                100.0 * s.increase
            ),
            &s.predicted,
            true,
        ),
    ] {
        writeln!(out)?;
        writeln!(out, "{title}:")?;
        let (head, width) = if is_integral(s) {
            ("integral", 36)
        } else {
            ("peak", 28)
        };
        write!(out, "{head:<width$}")?;
        for (d, _, _) in &s.designs {
            write!(out, " {d:>12}")?;
        }
        writeln!(out)?;
        for (p, row) in s.peaks.iter().zip(m.iter()) {
            write!(out, "{:<width$}", peak_name(p))?;
            for v in row {
                if percent {
                    write!(out, " {:>11.2}%", 100.0 * v)?;
                } else {
                    write!(out, " {v:>12.4}")?;
                }
            }
            writeln!(out)?;
        }
    }
    Ok(())
}

/// One row per peak and design variable. Integrals and normalized values also give `psi`,
/// its unit and the reference (an integral's `t` is empty, its `P` the root mean square).
pub fn csv(s: &Study, out: &mut dyn Write) -> io::Result<()> {
    let extended = is_integral(s) || is_normalized(s);
    if extended {
        writeln!(out, "peak,measure,rank,t,P,unit,psi,psi_unit,reference,design,value,dpsi_db,relative,predicted_change")?;
    } else {
        writeln!(
            out,
            "peak,rank,t,P,unit,design,value,dpsi_db,relative,predicted_change"
        )?;
    }
    for (i, p) in s.peaks.iter().enumerate() {
        for (k, (d, b, _)) in s.designs.iter().enumerate() {
            if extended {
                let (measure, t) = match p.kind {
                    Measure::Peak => ("peak", format!("{:e}", p.t)),
                    Measure::Integral => ("integral", String::new()),
                };
                let reference = p
                    .normalized
                    .map_or(String::new(), |n| format!("{:e}", n.reference));
                write!(
                    out,
                    "{},{measure},{},{t},{:e},{},{:e},{},{reference},",
                    p.label, p.rank, p.value, p.unit, p.psi, p.psi_unit
                )?;
            } else {
                write!(
                    out,
                    "{},{},{:e},{:e},{},",
                    p.label, p.rank, p.t, p.value, p.unit
                )?;
            }
            writeln!(
                out,
                "{},{:e},{:e},{:e},{:e}",
                d, b, p.gradient[k], s.relative[i][k], s.predicted[i][k]
            )?;
        }
    }
    Ok(())
}

pub fn json(s: &Study, out: &mut dyn Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, s)?;
    writeln!(out)
}

/// Grouped bars: per design variable, one bar per peak, the predicted change of the peak.
pub fn bar_chart(s: &Study, out: &mut dyn Write) -> io::Result<()> {
    let (nd, np) = (s.designs.len(), s.peaks.len());
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 90.0);
    let group = (np as f64 * 14.0 + 16.0).max(40.0);
    let pw = group * nd.max(1) as f64;
    let w = left + pw + right;
    let ph = 300.0;
    let h = top + ph + bottom + 16.0 * np.min(12) as f64;
    let big = s
        .predicted
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-12);
    let y = |v: f64| top + ph / 2.0 - v / big * ph / 2.0;
    let mut t = String::new();
    let _ = writeln!(
        t,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        t,
        r#"<text x="{left}" y="18" font-size="13">`{}`: change of each peak for {:+.0} % of one variable</text>"#,
        esc(&s.name),
        100.0 * s.increase
    );
    let _ = writeln!(
        t,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
    );
    let _ = writeln!(
        t,
        r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#444"/>"##,
        y(0.0),
        left + pw,
        y(0.0)
    );
    for v in [-big, big] {
        let _ = writeln!(
            t,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{:+.2} %</text>"#,
            left - 4.0,
            y(v) + 4.0,
            100.0 * v
        );
    }
    for (k, (d, _, _)) in s.designs.iter().enumerate() {
        let gx = left + group * k as f64;
        for (i, row) in s.predicted.iter().enumerate() {
            let v = row[k];
            let (a, b) = (y(0.0), y(v));
            let _ = writeln!(
                t,
                r#"<rect x="{:.1}" y="{:.1}" width="12" height="{:.1}" fill="{}"/>"#,
                gx + 8.0 + 14.0 * i as f64,
                a.min(b),
                (a - b).abs(),
                COLORS[i % COLORS.len()]
            );
        }
        let _ = writeln!(
            t,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end" transform="rotate(-45 {:.1} {:.1})">{}</text>"#,
            gx + group / 2.0,
            top + ph + 14.0,
            gx + group / 2.0,
            top + ph + 14.0,
            esc(d)
        );
    }
    for (i, p) in s.peaks.iter().enumerate().take(12) {
        let ly = top + ph + bottom + 16.0 * i as f64;
        let when = match p.kind {
            Measure::Peak => format!("at {:.4} s", p.t),
            Measure::Integral => window_text(p),
        };
        let _ = writeln!(
            t,
            r#"<rect x="{left}" y="{:.1}" width="10" height="10" fill="{}"/><text x="{:.1}" y="{:.1}">{} {when}</text>"#,
            ly - 9.0,
            COLORS[i % COLORS.len()],
            left + 14.0,
            ly,
            esc(&peak_name(p)),
        );
    }
    let _ = writeln!(t, "</svg>");
    out.write_all(t.as_bytes())
}
