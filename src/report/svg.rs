//! Mode shapes as an SVG line plot along the drive: one line per mode, the torsional amplitude
//! of each node (normalized to the mode's largest), nodes in model order. Plain SVG text,
//! deterministic to the byte.

use crate::modal::ModeSet;
use crate::model::{Axis, Model};
use std::fmt::Write as _;
use std::io::{self, Write};

const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// Opens an SVG canvas of `w` x `h` px in the charts' font.
pub fn open(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#
    );
}

/// Plots modes `which` (1-based) of `modes`; a mode without torsion at any node is left out.
pub fn mode_shapes(
    model: &Model,
    modes: &ModeSet,
    which: &[usize],
    out: &mut dyn Write,
) -> io::Result<()> {
    let nodes: Vec<usize> = {
        let mut v: Vec<usize> = modes
            .dofs
            .iter()
            .filter(|(_, a)| *a == Axis::Torsion)
            .map(|(n, _)| n.0)
            .collect();
        v.dedup();
        v
    };
    let (w, h, left, right, top, bottom) = (900.0, 440.0, 60.0, 70.0, 30.0, 120.0);
    let pw = w - left - right;
    let ph = h - top - bottom;
    let x = |i: usize| {
        left + if nodes.len() > 1 {
            pw * i as f64 / (nodes.len() - 1) as f64
        } else {
            pw / 2.0
        }
    };
    let y = |v: f64| top + ph * (1.0 - v) / 2.0;
    let mut s = String::new();
    open(&mut s, w, h);
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="18" font-size="13">torsional mode shapes of drive `{}` ({} DOF set)</text>"#,
        esc(&model.name),
        modes.set.name()
    );
    let _ = writeln!(
        s,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
    );
    let _ = writeln!(
        s,
        r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#bbb"/>"##,
        y(0.0),
        left + pw,
        y(0.0)
    );
    for (i, n) in nodes.iter().enumerate() {
        let (xi, yb) = (x(i), top + ph + 8.0);
        let _ = writeln!(
            s,
            r#"<text x="{xi:.1}" y="{yb:.1}" transform="rotate(60 {xi:.1} {yb:.1})">{}</text>"#,
            esc(&model.nodes[*n].name)
        );
    }
    for (k, &m) in which.iter().enumerate() {
        let Some(mode) = modes.modes.get(m.wrapping_sub(1)) else {
            continue;
        };
        let amp: Vec<f64> = nodes
            .iter()
            .map(|n| {
                modes
                    .dofs
                    .iter()
                    .position(|(d, a)| d.0 == *n && *a == Axis::Torsion)
                    .map_or(0.0, |i| mode.shape[i])
            })
            .collect();
        let peak = amp.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if peak == 0.0 {
            continue;
        }
        let color = COLORS[k % COLORS.len()];
        let pts: Vec<String> = amp
            .iter()
            .enumerate()
            .map(|(i, v)| format!("{:.1},{:.1}", x(i), y(v / peak)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{color}" stroke-width="1.8" points="{}"/>"#,
            pts.join(" ")
        );
        let ly = top + 14.0 + 14.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{ly:.1}" fill="{color}">mode {m}: {:.2} Hz</text>"#,
            left + pw - 150.0,
            mode.frequency
        );
    }
    let _ = writeln!(s, "</svg>");
    out.write_all(s.as_bytes())
}

pub(crate) fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One panel of a plot over time: its frame, the series' label, the range's ends labelled,
/// and the map from values to y (a range of zero width is widened to +-1).
pub(crate) struct Panel {
    left: f64,
    pw: f64,
    py: f64,
    ph: f64,
    lo: f64,
    hi: f64,
}

impl Panel {
    pub fn new(left: f64, pw: f64, py: f64, ph: f64, (lo, hi): (f64, f64)) -> Panel {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        Panel {
            left,
            pw,
            py,
            ph,
            lo,
            hi,
        }
    }

    pub fn y(&self, v: f64) -> f64 {
        self.py + self.ph * (self.hi - v) / (self.hi - self.lo)
    }

    /// The range's ends, as the value labels show them.
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// The frame, the label `text [unit]` (with `attrs` on its text element, such as a
    /// fill) and the two ends of the range.
    pub fn frame(&self, s: &mut String, label: &str, unit: &str, attrs: &str) {
        let (left, py, pw, ph) = (self.left, self.py, self.pw, self.ph);
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{py:.1}" width="{pw}" height="{ph:.1}" fill="none" stroke="#888"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}"{attrs}>{} [{}]</text>"#,
            left + 6.0,
            py + 13.0,
            esc(label),
            esc(unit)
        );
        for v in [self.lo, self.hi] {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.4e}</text>"#,
                left - 4.0,
                self.y(v) + 4.0
            );
        }
    }

    /// A series as a polyline, `x` mapping times.
    pub fn line(
        &self,
        s: &mut String,
        (times, values): (&[f64], &[f64]),
        x: &dyn Fn(f64) -> f64,
        (color, width): (&str, &str),
    ) {
        let pts: Vec<String> = times
            .iter()
            .zip(values)
            .map(|(t, v)| format!("{:.2},{:.2}", x(*t), self.y(*v)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{color}" stroke-width="{width}" points="{}"/>"#,
            pts.join(" ")
        );
    }
}

/// The smallest and largest of some values.
pub(crate) fn extent<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    })
}

/// Outputs of a simulation over time, one panel each (their units differ), with the largest
/// peaks of P^2 marked. Plain SVG text, deterministic to the byte.
pub fn time_series(
    model: &Model,
    run: &crate::simulate::Run,
    which: &[usize],
    out: &mut dyn Write,
) -> io::Result<()> {
    let (w, panel, left, right, top) = (900.0, 170.0, 80.0, 30.0, 34.0);
    let h = top + panel * which.len() as f64 + 30.0;
    let pw = w - left - right;
    let (t0, t1) = (
        run.times.first().copied().unwrap_or(0.0),
        run.times.last().copied().unwrap_or(1.0),
    );
    let span = if t1 > t0 { t1 - t0 } else { 1.0 };
    let x = |t: f64| left + pw * (t - t0) / span;
    let mut s = String::new();
    open(&mut s, w, h);
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="18" font-size="13">simulation `{}` of drive `{}`</text>"#,
        esc(&run.analysis),
        esc(&model.name)
    );
    for (k, &o) in which.iter().enumerate() {
        let Some(series) = run.outputs.get(o) else {
            continue;
        };
        let py = top + panel * k as f64;
        let ph = panel - 40.0;
        let peaks = run
            .peaks
            .get(o)
            .map(|p| crate::simulate::peaks::largest(p, 3, (t0, t1)))
            .unwrap_or_default();
        // Peaks between output times may stand out of the sampled range.
        let range = peaks
            .iter()
            .fold(extent(series.values.iter()), |(a, b), p| {
                (a.min(p.value), b.max(p.value))
            });
        let panel_at = Panel::new(left, pw, py, ph, range);
        let (lo, hi) = panel_at.range();
        let y = |v: f64| panel_at.y(v);
        let color = COLORS[k % COLORS.len()];
        panel_at.frame(
            &mut s,
            &series.label,
            &series.unit,
            &format!(r#" fill="{color}""#),
        );
        if lo < 0.0 && hi > 0.0 {
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#ccc"/>"##,
                y(0.0),
                left + pw,
                y(0.0)
            );
        }
        panel_at.line(&mut s, (&run.times, &series.values), &x, (color, "1.2"));
        for p in peaks {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="none" stroke="black"/>"#,
                x(p.t),
                y(p.value)
            );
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
