//! Helpers shared by the integration tests.
#![allow(dead_code)]

use drivec::assemble::Entries;
use drivec::elab::{self, Checked, Options};
use drivec::model::blocks;
use drivec::model::{DesignId, Model, Simulate};
use drivec::simulate::{self, Sensitivities, Settings};
use drivec::source::SourceDb;

/// Checks a source text.
pub fn check_text(text: &str) -> (SourceDb, Checked) {
    let mut db = SourceDb::new();
    let id = db.add("test.drive", text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    (db, c)
}

/// The model of a source text that must check clean; the diagnostics otherwise.
pub fn model(text: &str) -> Model {
    let (db, c) = check_text(text);
    match c.model {
        Some(m) => m,
        None => panic!("{}", drivec::diag::render_plain(&db, &c.diagnostics)),
    }
}

/// A dense copy of assembled entries, duplicates summed.
pub fn dense(n: usize, e: &Entries) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; n]; n];
    for &(i, j, v) in &e.0 {
        m[i][j] += v;
    }
    m
}

/// The first simulate block of a model.
pub fn first_simulation(m: &Model) -> &Simulate {
    blocks::find::<Simulate>(m, None).expect("a simulate block")
}

/// The source text with design variable `name`'s nominal value times `factor`.
pub fn with_design(text: &str, name: &str, factor: f64) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let prefix = format!("design {name} = ");
        if let Some(rest) = line.strip_prefix(&prefix) {
            let (num, tail) = rest.split_once(' ').unwrap();
            let v: f64 = num.parse().unwrap();
            out.push_str(&format!("{prefix}{:e} {tail}\n", v * factor));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Every output's sensitivities to `names` along simulation `sim` of `text` (at rtol 1e-10)
/// against extrapolated central differences of whole simulations: asserts agreement to 1e-4
/// of each output's largest magnitude and returns the largest deviation and the number of
/// significant comparisons.
pub fn trajectory_differences(text: &str, sim: &Simulate, names: &[&str]) -> (f64, usize) {
    let m = model(text);
    let ids: Vec<DesignId> = names
        .iter()
        .map(|n| DesignId(m.designs.iter().position(|d| d.name == *n).unwrap()))
        .collect();
    let tight = Settings {
        rtol: Some(1e-10),
        atol: Some(1e-12),
        sensitivities: Sensitivities::To(ids.clone()),
    };
    let run = simulate::simulate(&m, sim, &tight).unwrap();
    eprintln!("stats with {} sensitivities: {:?}", ids.len(), run.stats);
    let plain = Settings {
        sensitivities: Sensitivities::Off,
        ..tight.clone()
    };
    // Central differences at h and 2 h, extrapolated (Richardson): the truncation error falls
    // to h^4 while the integration error stays rtol / h.
    let h = 1e-3;
    let mut compared = 0;
    let mut worst = 0.0f64;
    for (k, name) in names.iter().enumerate() {
        let b = m.designs[ids[k].0].nominal;
        let sim_at = |f: f64| {
            let mm = model(&with_design(text, name, f));
            simulate::simulate(&mm, sim, &plain).unwrap()
        };
        let runs: Vec<_> = [1.0 + h, 1.0 - h, 1.0 + 2.0 * h, 1.0 - 2.0 * h]
            .iter()
            .map(|f| sim_at(*f))
            .collect();
        for (o, series) in run.outputs.iter().enumerate() {
            let scale = series.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for j in (5..series.values.len()).step_by(3) {
                let v = |r: usize| runs[r].outputs[o].values[j];
                let d1 = (v(0) - v(1)) / (2.0 * h * b);
                let d2 = (v(2) - v(3)) / (4.0 * h * b);
                let fd = (4.0 * d1 - d2) / 3.0;
                let exact = series.sensitivities[k][j];
                // Relative to the output's own scale: b dP/db against max |P|.
                let err = (exact - fd).abs() * b / scale;
                assert!(
                    err < 1e-4,
                    "{} d/d{name} at t = {}: {exact} vs {fd} (error {err:.2e} of the scale)",
                    series.label,
                    run.times[j]
                );
                compared += usize::from((fd * b / scale).abs() > 1e-3);
                worst = worst.max(err);
            }
        }
    }
    assert!(compared > 100, "{compared} significant comparisons");
    (worst, compared)
}

/// Every output of `a` and `b` agrees to `tol` of its largest magnitude in `a`.
pub fn assert_runs_agree(a: &simulate::Run, b: &simulate::Run, tol: f64) {
    // Zipping runs of different shapes would compare a prefix and call it agreement.
    assert_eq!(
        a.outputs.len(),
        b.outputs.len(),
        "the runs have different outputs"
    );
    assert!(!a.outputs.is_empty(), "no outputs to compare");
    for (sa, sb) in a.outputs.iter().zip(&b.outputs) {
        assert_eq!(sa.label, sb.label);
        assert_eq!(
            sa.values.len(),
            sb.values.len(),
            "{}: the runs have different output times",
            sa.label
        );
        let scale = sa.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = sa
            .values
            .iter()
            .zip(&sb.values)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        eprintln!(
            "{}: runs differ by {:.1e} of the peak",
            sa.label,
            worst / scale
        );
        assert!(worst < tol * scale, "{}: {worst} of {scale}", sa.label);
    }
}
