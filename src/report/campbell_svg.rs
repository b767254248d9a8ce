//! The Campbell diagram as SVG: natural frequency against the motor's speed, one line per
//! mode rank (solid where it whirls forward, dashed backward), the excitations as grey rays
//! from the origin, and a circle at every critical speed. Round-number ticks and a grid on
//! both axes. Plain SVG text, deterministic to the byte.

use super::chart::{text_width, COLORS};
use super::svg::esc;
use crate::modal::campbell::Campbell;
use crate::modal::whirl::Whirl;
use crate::model::Model;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io::{self, Write};

const W: f64 = 860.0;
const H: f64 = 560.0;
const LEFT: f64 = 70.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;

/// Ticks at 1, 2 or 5 times a power of ten over `0 ..= hi`, as near `target` intervals as
/// those steps come.
pub fn ticks(hi: f64, target: usize) -> Vec<f64> {
    if !(hi > 0.0 && hi.is_finite()) {
        return vec![0.0];
    }
    let target = target.max(1) as f64;
    let power = 10f64.powf((hi / target).log10().floor());
    let off = |step: f64| (hi / step - target).abs();
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .fold(power, |best, s| if off(s) <= off(best) { s } else { best });
    let n = (hi / step + 1e-9).floor() as usize;
    (0..=n).map(|i| step * i as f64).collect()
}

/// A tick's label: no more digits than the step needs, never a round-off tail.
fn label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    format!("{v:.decimals$}")
}

pub fn write(model: &Model, c: &Campbell, out: &mut dyn Write) -> io::Result<()> {
    let legend_w = legend_width(c);
    let right = 20.0 + legend_w;
    let (pw, ph) = (W - LEFT - right, H - TOP - BOTTOM);
    let rpm_hi = c
        .speeds
        .last()
        .map_or(1.0, |w| w * 60.0 / (2.0 * PI))
        .max(1e-9);
    let f_hi = c
        .modes
        .iter()
        .flatten()
        .map(|m| m.frequency)
        .fold(0.0f64, f64::max)
        .max(1e-9)
        * 1.08;
    let (xt, yt) = (ticks(rpm_hi, 8), ticks(f_hi, 8));
    let (x_hi, y_hi) = (rpm_hi, f_hi);
    let x = |rpm: f64| LEFT + pw * rpm / x_hi;
    let y = |f: f64| TOP + ph * (1.0 - f / y_hi);
    let mut s = String::new();
    super::svg::open(&mut s, W, H);
    let _ = writeln!(
        s,
        r#"<text x="{LEFT}" y="20" font-size="13">Campbell diagram of drive `{}` ({} DOF set)</text>"#,
        esc(&model.name),
        c.set.name()
    );
    grid(&mut s, (&xt, &yt), &x, &y, (pw, ph));
    excitations(&mut s, c, &x, &y, (x_hi, y_hi));
    modes(&mut s, c, &x, &y);
    for cr in &c.critical {
        let (cx, cy) = (x(cr.speed * 60.0 / (2.0 * PI)), y(cr.frequency));
        if cy >= TOP {
            let _ = writeln!(
                s,
                r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="4" fill="none" stroke="black" stroke-width="1.2"/>"#
            );
        }
    }
    legend(&mut s, c, LEFT + pw + 20.0);
    let _ = writeln!(s, "</svg>");
    out.write_all(s.as_bytes())
}

fn grid(
    s: &mut String,
    (xt, yt): (&[f64], &[f64]),
    x: &dyn Fn(f64) -> f64,
    y: &dyn Fn(f64) -> f64,
    (pw, ph): (f64, f64),
) {
    let step = |t: &[f64]| t.get(1).map_or(1.0, |v| v - t[0]);
    for &v in xt {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{TOP}" x2="{0:.1}" y2="{1:.1}" stroke="#e4e4e4"/><text x="{0:.1}" y="{2:.1}" text-anchor="middle">{3}</text>"##,
            x(v),
            TOP + ph,
            TOP + ph + 15.0,
            label(v, step(xt))
        );
    }
    for &v in yt {
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{0:.1}" x2="{1:.1}" y2="{0:.1}" stroke="#e4e4e4"/><text x="{2:.1}" y="{3:.1}" text-anchor="end">{4}</text>"##,
            y(v),
            LEFT + pw,
            LEFT - 6.0,
            y(v) + 4.0,
            label(v, step(yt))
        );
    }
    let _ = writeln!(
        s,
        r##"<rect x="{LEFT}" y="{TOP}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="#000"/>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">motor speed [rpm]</text>"#,
        LEFT + pw / 2.0,
        TOP + ph + 36.0
    );
    let _ = writeln!(
        s,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">frequency [Hz]</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0
    );
}

/// Each excitation as a ray `f = order n / 60` from the origin, clipped to the plot.
fn excitations(
    s: &mut String,
    c: &Campbell,
    x: &dyn Fn(f64) -> f64,
    y: &dyn Fn(f64) -> f64,
    (x_hi, y_hi): (f64, f64),
) {
    for e in &c.excitations {
        let slope = e.order / 60.0;
        let end = x_hi.min(y_hi / slope);
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#888" stroke-dasharray="5 3"/>"##,
            x(0.0),
            y(0.0),
            x(end),
            y(slope * end)
        );
        let (lx, ly) = (x(end) - 4.0, y(slope * end) + 12.0);
        let _ = writeln!(
            s,
            r##"<text x="{lx:.1}" y="{ly:.1}" text-anchor="end" fill="#555">{}</text>"##,
            esc(&short(&e.label))
        );
    }
}

/// `mesh m12 (23 teeth at 1.0000x)` -> `m12 23x`: the ray's label.
fn short(label: &str) -> String {
    match label.strip_prefix("mesh ") {
        Some(rest) => {
            let name = rest.split(' ').next().unwrap_or(rest);
            format!("{name} teeth")
        }
        None => label.to_string(),
    }
}

/// One polyline per rank, split into runs of one whirl: solid forward, dashed backward.
fn modes(s: &mut String, c: &Campbell, x: &dyn Fn(f64) -> f64, y: &dyn Fn(f64) -> f64) {
    let count = c.modes.iter().map(Vec::len).max().unwrap_or(0);
    for rank in 0..count {
        let color = COLORS[rank % COLORS.len()];
        let points: Vec<(f64, f64, Whirl)> = c
            .speeds
            .iter()
            .zip(&c.modes)
            .filter_map(|(w, m)| m.get(rank).map(|m| (*w, m.frequency, m.whirl)))
            .collect();
        for pair in points.windows(2) {
            let dash = if pair[1].2 == Whirl::Backward {
                r#" stroke-dasharray="6 3""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="1.6"{dash}/>"#,
                x(pair[0].0 * 60.0 / (2.0 * PI)),
                y(pair[0].1),
                x(pair[1].0 * 60.0 / (2.0 * PI)),
                y(pair[1].1)
            );
        }
    }
}

fn legend_lines(c: &Campbell) -> Vec<String> {
    let count = c.modes.iter().map(Vec::len).max().unwrap_or(0);
    let mut out: Vec<String> = (1..=count).map(|i| format!("mode {i}")).collect();
    out.push("solid: forward or no whirl".into());
    out.push("dashed: backward whirl".into());
    out.push("o critical speed".into());
    out
}

fn legend_width(c: &Campbell) -> f64 {
    legend_lines(c)
        .iter()
        .map(|t| 18.0 + text_width(t, 11.0))
        .fold(0.0, f64::max)
}

fn legend(s: &mut String, c: &Campbell, x: f64) {
    let count = c.modes.iter().map(Vec::len).max().unwrap_or(0);
    for (i, text) in legend_lines(c).iter().enumerate() {
        let ly = TOP + 12.0 + 16.0 * i as f64;
        if i < count {
            let _ = write!(
                s,
                r#"<line x1="{x:.1}" y1="{0:.1}" x2="{1:.1}" y2="{0:.1}" stroke="{2}" stroke-width="2"/>"#,
                ly - 4.0,
                x + 12.0,
                COLORS[i % COLORS.len()]
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{ly:.1}">{}</text>"#,
            x + 18.0,
            esc(text)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let mut compared = 0;
        for (hi, step) in [(3000.0, 500.0), (177.2, 20.0), (0.93, 0.1), (12.0, 2.0)] {
            let t = ticks(hi, 8);
            assert_eq!(t[0], 0.0);
            assert!((t[1] - step).abs() < 1e-12 * step, "{hi}: {t:?}");
            assert!(*t.last().unwrap() <= hi && hi - t.last().unwrap() < step);
            compared += 1;
        }
        assert_eq!(label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(compared, 4);
    }
}
