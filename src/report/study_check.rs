//! The table of a study's actual changes beside its predictions, with the flag rule stated
//! above it.

use super::sensitivity::{increase_text, label_width, peak_name, short};
use crate::objective::Study;
use crate::study_check::{Actual, Flag};
use std::io::{self, Write};

/// `+7.12 %`, or `-` for a peak not found again.
fn percent(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |v| format!("{:+.2} %", 100.0 * v))
}

/// The flag rule in words, for the table and the chart.
pub fn rule(a: &Actual) -> String {
    format!(
        "flagged where the signs differ by more than {f} % or |actual - predicted| > \
         {} |predicted| + {f} %",
        a.fraction,
        f = short(100.0 * a.floor)
    )
}

pub fn table(s: &Study, a: &Actual, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out)?;
    writeln!(
        out,
        "actual change of each peak |P| at {} of one variable, re-simulated with the others at \
         nominal\nand found again as the same pair and rank in the window;\n{}:",
        increase_text(s.increase),
        rule(a)
    )?;
    let wl = label_width(s);
    let wd = s
        .designs
        .iter()
        .map(|(d, _, _)| d.chars().count())
        .max()
        .unwrap_or(0)
        .max(8);
    writeln!(
        out,
        "{:<wl$} {:<wd$} {:>10} {:>10} {:>10}  flag",
        "peak", "variable", "predicted", "actual", "at t (s)"
    )?;
    for (p, row) in s.peaks.iter().zip(&a.comparisons) {
        for ((d, _, _), c) in s.designs.iter().zip(row) {
            let t = c.t.map_or("-".to_string(), |t| format!("{t:.6}"));
            let flag = if c.flag == Flag::Agrees {
                ""
            } else {
                c.flag.name()
            };
            let line = format!(
                "{:<wl$} {d:<wd$} {:>10} {:>10} {t:>10}  {flag}",
                peak_name(p),
                percent(Some(c.predicted)),
                percent(c.actual),
            );
            writeln!(out, "{}", line.trim_end())?;
        }
    }
    let total = a.comparisons.iter().map(Vec::len).sum::<usize>();
    writeln!(
        out,
        "{} of {total} predictions flagged (sign: the signs differ; size: the size is off;\n\
         lost: the pair has no peak of that rank in the window any more)",
        a.flagged
    )?;
    for r in &a.runs {
        if let Some(bound) = r.past_bound {
            writeln!(
                out,
                "`{}` was re-simulated past its declared bound: {} beyond {}",
                r.design,
                crate::study_check::shown(r),
                crate::study_check::value(bound, &r.unit)
            )?;
        }
    }
    Ok(())
}
