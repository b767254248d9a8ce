//! The actual changes of a sensitivity study beside its predictions (`--resimulate`): they
//! agree for a small increase on a smooth model, the flag fires where the paper study's
//! safety-shaft resonance bends the first-order prediction, a variable past its bound is
//! re-simulated and marked; and the charts keep every label inside the canvas.

mod common;

use drivec::elab::{self, Options, Parsed};
use drivec::model::blocks;
use drivec::model::*;
use drivec::objective::{self, Measure, ObjectiveValue, Study};
use drivec::report::sensitivity as report;
use drivec::source::SourceDb;
use drivec::study_check::{self, Flag};

/// The model and parsed source of a text that must check clean.
fn parsed(text: &str) -> (Model, Parsed) {
    let mut db = SourceDb::new();
    let id = db.add("test.drive", text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    match (c.model, c.parsed) {
        (Some(m), Some(p)) => (m, p),
        _ => panic!("{}", drivec::diag::render_plain(&db, &c.diagnostics)),
    }
}

/// The sensitivity block named `name`.
fn block(m: &Model, name: &str) -> Sensitivity {
    blocks::find::<Sensitivity>(m, Some(name))
        .cloned()
        .unwrap_or_else(|| panic!("no sensitivity block `{name}`"))
}

/// The study of block `name` with its actual changes.
fn checked_study(text: &str, name: &str) -> Study {
    let (m, p) = parsed(text);
    let b = block(&m, name);
    let mut s = objective::sensitivity_study(&m, &b, &mut |_| {}).unwrap();
    s.actual = Some(study_check::check(&p, &m, &b, &s, &mut |_, _| {}).unwrap());
    s
}

/// The tutorial drive over its first second, integrated tightly, with `block` after it.
fn tutorial(block: &str) -> String {
    let text = std::fs::read_to_string("examples/two_inertia.drive").unwrap();
    let text =
        text.replacen("until = 3 s", "until = 1 s", 1)
            .replacen("rtol = 1e-6", "rtol = 1e-9", 1);
    format!("{text}\n{block}\n")
}

/// The tutorial drive with a study of the three largest coupling-torque peaks at `increase`.
fn two_inertia(increase: &str) -> String {
    tutorial(&format!(
        "sensitivity small {{
    simulation = startup
    objective = peaks(torque(coupling)^2, torque(m1)^2, count = 3, window = 0 s .. 0.8 s)
    vary k_c, J_rotor
    increase = {increase}
}}"
    ))
}

/// The tutorial drive with a study of the integrals of two torques, normalized by declared
/// references.
fn two_integrals(increase: &str) -> String {
    tutorial(&format!(
        "sensitivity energy {{
    simulation = startup
    objective = integral(torque(coupling)^2, torque(m1)^2, window = 0.05 s .. 0.8 s,
                         normalize = [1 kN*m, 1 kN*m])
    vary k_c, J_rotor
    increase = {increase}
}}"
    ))
}

/// At +1 % the actual change of every peak of the well-damped tutorial drive (its coupling mode
/// at 41.5 Hz, 8 % damping) is its first-order prediction plus the second-order remainder,
/// which is about half the increase times the first-order term (0.5 %, measured: at most
/// 1.1 %): within 5 % of the prediction plus 5e-5, the absolute part for the air-gap torque's
/// peaks that hardly depend on either variable (predicted 1e-4 .. 1e-3, measured off by up to
/// 2.3e-5; the integration at rtol 1e-9 adds far less). None is flagged.
#[test]
fn actual_changes_agree_with_predictions_for_a_small_increase() {
    let s = checked_study(&two_inertia("1 %"), "small");
    let a = s.actual.as_ref().unwrap();
    assert_eq!(a.runs.len(), 2);
    assert!((a.floor - 0.001).abs() < 1e-15, "floor {}", a.floor);
    let mut compared = 0;
    for (p, row) in s.peaks.iter().zip(&a.comparisons) {
        for ((d, _, _), c) in s.vary.iter().zip(row) {
            let actual = c
                .actual
                .unwrap_or_else(|| panic!("{} #{} lost", p.label, p.rank));
            let off = (actual - c.predicted).abs();
            eprintln!(
                "{} #{} {d}: predicted {:+.4e}, actual {actual:+.4e} ({:.1e})",
                p.label, p.rank, c.predicted, off
            );
            assert!(
                off < 0.05 * c.predicted.abs() + 5e-5,
                "{} #{} {d}: predicted {}, actual {actual}",
                p.label,
                p.rank,
                c.predicted
            );
            assert_eq!(c.flag, Flag::Agrees);
            compared += 1;
        }
    }
    assert_eq!(a.flagged, 0);
    assert_eq!(compared, s.peaks.len() * s.vary.len());
    assert!(compared >= 8, "{compared} predictions compared");
}

/// An integral objective is re-simulated as the same pair's integral over the same window: at
/// +1 % the actual change of each root mean square is its prediction plus the second-order
/// remainder (measured: off by 2.3 % and 2.6 % of the prediction for the coupling, by 2.7e-5
/// for the air-gap torque), within 5 % of the prediction plus 5e-5 as for the peaks. The references only scale psi, so the changes are those of the values in
/// their units. An integral has no time of its own: no `t`, no time column, never lost.
#[test]
fn integral_objectives_are_resimulated_over_the_same_window() {
    let s = checked_study(&two_integrals("1 %"), "energy");
    let a = s.actual.as_ref().unwrap();
    assert!(s.peaks.iter().all(|p| p.kind == Measure::Integral));
    let mut compared = 0;
    for (p, row) in s.peaks.iter().zip(&a.comparisons) {
        for ((d, _, _), c) in s.vary.iter().zip(row) {
            let actual = c.actual.expect("an integral is always found again");
            let off = (actual - c.predicted).abs();
            eprintln!(
                "{} {d}: predicted {:+.4e}, actual {actual:+.4e} ({off:.1e})",
                p.name(),
                c.predicted
            );
            assert!(
                off < 0.05 * c.predicted.abs() + 5e-5,
                "{} {d}: predicted {}, actual {actual}",
                p.name(),
                c.predicted
            );
            assert_eq!(c.t, None);
            assert_eq!(c.flag, Flag::Agrees);
            compared += 1;
        }
    }
    assert_eq!(compared, 4);
    let mut table = Vec::new();
    report::table(&s, &mut table).unwrap();
    let table = String::from_utf8(table).unwrap();
    assert!(
        table.contains("actual change of the root mean square of P over the window at +1 %"),
        "{table}"
    );
    assert!(
        !table.contains("at t (s)") && !table.contains("lost"),
        "{table}"
    );
    let mut csv = Vec::new();
    report::csv(&s, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for row in rows {
        let cells: Vec<&str> = row.split(',').collect();
        // ... actual_change, actual_t (empty), flag, past_bound (empty).
        let n = cells.len();
        assert_eq!(&cells[n - 3..], ["", "agrees", ""], "{row}");
    }
}

/// The case: on the paper study the safety-shaft mode (46 Hz) sits near the 50 Hz
/// pulsation of the air-gap torque, so k_safety +10 % is predicted to raise the first
/// safety-shaft peak by about 7 % while the re-simulation lowers it. The flag must say so.
#[test]
fn the_flag_fires_where_a_resonance_bends_the_prediction() {
    let text = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let s = checked_study(&text, "fig12");
    let a = s.actual.as_ref().unwrap();
    let i = s
        .peaks
        .iter()
        .position(|p| p.label == "torque(safety)" && p.rank == 1)
        .expect("the safety-shaft peak");
    let c = &a.comparisons[i][0];
    eprintln!(
        "torque(safety) #1, k_safety +10 %: predicted {:+.4}, actual {:+.4?}",
        c.predicted, c.actual
    );
    assert!(c.predicted > 0.05, "predicted {}", c.predicted);
    assert!(c.actual.unwrap() < 0.0, "actual {:?}", c.actual);
    assert_eq!(c.flag, Flag::Sign);
    // The peaks of the low-speed shafts follow their prediction's sign.
    let agreeing = a
        .comparisons
        .iter()
        .filter(|row| row[0].flag == Flag::Agrees)
        .count();
    assert!(
        agreeing >= 5 && a.flagged >= 1,
        "{agreeing} agree, {} flagged",
        a.flagged
    );
    assert_eq!(agreeing + a.flagged, s.peaks.len());
}

/// A nominal at its upper bound is re-simulated at +10 % past it, as a check, and marked.
#[test]
fn a_variable_at_its_bound_is_resimulated_past_it_and_marked() {
    let text = two_inertia("10 %").replacen(
        "design k_c = 12 kN*m/rad in 50 % .. 200 %",
        "design k_c = 12 kN*m/rad in 50 % .. 100 %",
        1,
    );
    let s = checked_study(&text, "small");
    let a = s.actual.as_ref().unwrap();
    assert_eq!(a.runs[0].past_bound, Some(12e3));
    assert!((a.runs[0].value - 13.2e3).abs() < 1e-9);
    assert_eq!(
        a.runs[1].past_bound, None,
        "J_rotor +10 % is inside 80 % .. 120 %"
    );
    let found = a
        .comparisons
        .iter()
        .filter(|r| r[0].actual.is_some())
        .count();
    assert_eq!(
        found,
        s.peaks.len(),
        "every peak found again past the bound"
    );
    let mut table = Vec::new();
    report::table(&s, &mut table).unwrap();
    let table = String::from_utf8(table).unwrap();
    assert!(
        table.contains("`k_c` was re-simulated past its declared bound"),
        "{table}"
    );
}

// ------------------------------------------------------------------------------------------
// The charts
// ------------------------------------------------------------------------------------------

/// A study with `pairs` pairs of `ranks` peaks each over `designs` variables, made up (the
/// layout does not depend on the physics); with actual changes when `actual`, every third
/// flagged.
fn made_up(pairs: &[&str], ranks: usize, designs: &[&str], actual: bool) -> Study {
    let mut peaks = Vec::new();
    for (j, label) in pairs.iter().enumerate() {
        for r in 1..=ranks {
            peaks.push(ObjectiveValue {
                label: label.to_string(),
                unit: "N*m".into(),
                rank: r,
                t: 0.1 + 0.01 * (j * ranks + r) as f64,
                value: 1e4 / r as f64,
                psi: 1e8 / (r * r) as f64,
                gradient: vec![1.0; designs.len()],
                kind: Measure::Peak,
                window: (0.0, 1.5),
                psi_unit: "(N*m)^2".into(),
                normalized: None,
            });
        }
    }
    let n = peaks.len();
    let value = |i: usize, k: usize| 0.08 * (((i * 7 + k * 3) % 11) as f64 - 5.0) / 5.0;
    let predicted: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..designs.len()).map(|k| value(i, k)).collect())
        .collect();
    let actual = actual.then(|| {
        let comparisons: Vec<Vec<study_check::Comparison>> = predicted
            .iter()
            .enumerate()
            .map(|(i, row)| {
                row.iter()
                    .map(|&p| study_check::Comparison {
                        predicted: p,
                        actual: Some(if i % 3 == 0 { -p } else { p }),
                        t: Some(0.1),
                        flag: if i % 3 == 0 { Flag::Sign } else { Flag::Agrees },
                    })
                    .collect()
            })
            .collect();
        study_check::Actual {
            fraction: study_check::FRACTION,
            floor: 0.01,
            runs: designs
                .iter()
                .map(|d| study_check::Resimulation {
                    design: d.to_string(),
                    value: 1.0,
                    unit: String::new(),
                    past_bound: None,
                })
                .collect(),
            flagged: n.div_ceil(3) * designs.len(),
            comparisons,
        }
    });
    Study {
        name: "made_up".into(),
        simulation: "startup".into(),
        vary: designs
            .iter()
            .map(|d| (d.to_string(), 1.0, String::new()))
            .collect(),
        relative: predicted
            .iter()
            .map(|r| r.iter().map(|v| 20.0 * v).collect())
            .collect(),
        predicted,
        peaks,
        increase: 0.1,
        warnings: Vec::new(),
        actual,
    }
}

/// The drawn width of a text as the charts estimate it (0.6 em a character).
fn width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}

/// One `<text>` element: its anchor point, anchor, rotation, font size and content.
struct Text {
    x: f64,
    y: f64,
    anchor: String,
    rotated: Option<f64>,
    size: f64,
    body: String,
}

fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

fn texts(svg: &str) -> Vec<Text> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let close = rest.find('>').unwrap();
        let tag = &rest[..close];
        let end = rest.find("</text>").unwrap();
        let body = rest[close + 1..end]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&amp;", "&");
        let rotated = attribute(tag, "transform").map(|t| {
            let inner = t.trim_start_matches("rotate(");
            inner.split_whitespace().next().unwrap().parse().unwrap()
        });
        out.push(Text {
            x: attribute(tag, "x").unwrap().parse().unwrap(),
            y: attribute(tag, "y").unwrap().parse().unwrap(),
            anchor: attribute(tag, "text-anchor").unwrap_or("start").to_string(),
            rotated,
            size: attribute(tag, "font-size").map_or(11.0, |s| s.parse().unwrap()),
            body,
        });
        rest = &rest[end..];
    }
    out
}

/// Every text of `svg` lies inside its canvas, by its anchor point and by the extent its
/// width and anchor give it (turned, where it is turned); returns the texts.
fn inside_canvas(svg: &str) -> Vec<Text> {
    let w: f64 = attribute(svg, "width").unwrap().parse().unwrap();
    let h: f64 = attribute(svg, "height").unwrap().parse().unwrap();
    let all = texts(svg);
    for t in &all {
        let len = width(&t.body, t.size);
        let (before, after) = match t.anchor.as_str() {
            "end" => (len, 0.0),
            "middle" => (len / 2.0, len / 2.0),
            _ => (0.0, len),
        };
        // Along the text's direction: level, or turned by `rotated` degrees.
        let (c, s) = t.rotated.map_or((1.0, 0.0), |a: f64| {
            (a.to_radians().cos(), a.to_radians().sin())
        });
        let ends = [
            (t.x - before * c, t.y - before * s),
            (t.x + after * c, t.y + after * s),
        ];
        for (x, y) in [(t.x, t.y)].into_iter().chain(ends) {
            // The baseline's point, with the glyphs' ascent above and descent below it.
            let level = (0.0..=w).contains(&x) && y - 0.8 * t.size >= 0.0;
            assert!(
                level && y + 0.3 * t.size <= h,
                "`{}` at ({x:.1}, {y:.1}) is outside {w} x {h}",
                t.body
            );
        }
    }
    all
}

const FIFTEEN: [&str; 15] = [
    "torque(motor_de)",
    "torque(safety)",
    "torque(input1)",
    "torque(input2)",
    "torque(inter2)",
    "torque(inter3)",
    "torque(out2_2)",
    "torque(out2_3)",
    "torque(sun_coupling)",
    "torque(sun1)",
    "torque(sun3)",
    "torque(carrier_rear)",
    "torque(output1)",
    "torque(machine_coupling)",
    "torque(line3)",
];

fn chart(s: &Study) -> String {
    let mut out = Vec::new();
    report::bar_chart(s, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// Fig. 12 with fifteen pairs of three ranks, re-simulated: every pair's label once, level,
/// inside the canvas; the title whole; one legend line per rank plus the two markers; one bar
/// per peak and one marker per actual change.
#[test]
fn fig12_shows_every_pair_inside_the_canvas() {
    let mut checked = 0;
    for (ranks, actual) in [(1, false), (3, true)] {
        let s = made_up(&FIFTEEN, ranks, &["k_safety"], actual);
        let svg = chart(&s);
        let all = inside_canvas(&svg);
        for pair in FIFTEEN {
            let n = all.iter().filter(|t| t.body == pair).count();
            assert_eq!(n, 1, "{pair} labelled {n} times");
            checked += 1;
        }
        assert!(all.iter().any(|t| t.body.contains("of `k_safety`")));
        let legend = all
            .iter()
            .filter(|t| t.body.starts_with("predicted"))
            .count();
        assert_eq!(legend, ranks);
        let markers = svg.matches("<path").count();
        let expected = if actual { 15 * ranks + 2 } else { 0 };
        assert_eq!(
            markers, expected,
            "markers (each actual change and two in the legend)"
        );
        let bars = svg.matches("<rect").count();
        assert_eq!(bars, 1 + 15 * ranks + ranks, "frame, bars, legend swatches");
        if actual {
            assert!(all.iter().any(|t| t.body.contains("0.5 |predicted| + 1 %")));
        }
    }
    assert_eq!(checked, 30);
}

/// Fig. 15 with sixteen variables and 45 peaks: every variable's label (turned) and every
/// peak's legend line inside the canvas, none dropped.
#[test]
fn fig15_keeps_every_label_and_legend_line() {
    let designs = [
        "Lm",
        "Ls",
        "Lr",
        "Rs",
        "Rr",
        "J_rotor",
        "J_z2",
        "J_z4",
        "J_carrier",
        "J_machine",
        "k_safety",
        "k_m12",
        "k_m34",
        "k_planet",
        "k_sun_coupling",
        "k_machine_coupling",
    ];
    for pairs in [&FIFTEEN[..2], &FIFTEEN[..]] {
        let s = made_up(pairs, 3, &designs, true);
        let all = inside_canvas(&chart(&s));
        for d in designs {
            assert_eq!(all.iter().filter(|t| t.body == d).count(), 1, "{d}");
        }
        for p in &s.peaks {
            let line = format!("{} #{} at", p.label, p.rank);
            assert!(all.iter().any(|t| t.body.starts_with(&line)), "{line}");
        }
    }
    // Two variables, two peaks: the title, not the bars, sets the width.
    let small = made_up(&FIFTEEN[..1], 2, &["Lm", "k_s"], false);
    inside_canvas(&chart(&small));
}

/// `drivec sensitivity --resimulate` writes the same bytes on every run: table, CSV, JSON and
/// chart, for a study of one variable (Fig. 12) and of two (Fig. 15).
#[test]
fn resimulated_reports_are_deterministic() {
    let dir = std::env::temp_dir().join(format!("drivec-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("m.drive");
    std::fs::write(&file, two_inertia("10 %")).unwrap();
    let run = |k: usize, variable: &[&str]| {
        let out = dir.join(format!("out{k}"));
        let svg = dir.join(format!("bars{k}.svg"));
        let mut args = vec![
            "sensitivity".to_string(),
            file.display().to_string(),
            "--resimulate".into(),
            "--out".into(),
            out.display().to_string(),
            "--svg".into(),
            svg.display().to_string(),
        ];
        args.extend(variable.iter().map(|v| v.to_string()));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_drivec"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let read = |p: std::path::PathBuf| std::fs::read(p).unwrap();
        (
            o.stdout,
            read(out.join("small.csv")),
            read(out.join("small.json")),
            read(svg),
        )
    };
    let mut compared = 0;
    for (k, variable) in [&[][..], &["--variable", "k_c"][..]]
        .into_iter()
        .enumerate()
    {
        let (a, b) = (run(2 * k, variable), run(2 * k + 1, variable));
        assert!(a == b, "two runs differ ({variable:?})");
        let csv = String::from_utf8_lossy(&a.1);
        let rows = csv.lines().skip(1).filter(|l| !l.ends_with(",,,")).count();
        assert_eq!(rows, 6 * (2 - k), "{csv}");
        compared += rows;
    }
    assert_eq!(compared, 18);
    let _ = std::fs::remove_dir_all(&dir);
}
