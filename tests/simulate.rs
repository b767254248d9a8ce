//! The coupled transient against the peers' independent reference, closed forms and
//! finite differences of whole simulations.

mod common;

use common::model;
use drivec::model::*;
use drivec::simulate::{self, Settings};

fn first_simulation(m: &Model) -> &Simulate {
    m.analyses
        .iter()
        .find_map(|a| match a {
            Analysis::Simulate(s) => Some(s),
            _ => None,
        })
        .expect("a simulate block")
}

/// The reference's CSV: t, w_rotor, M_el, T_safety, |i_s|.
fn reference() -> Vec<[f64; 5]> {
    let text = std::fs::read_to_string("tests/data/peers_reference_N8.csv").unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// The DOL start of the peers' N = 8 chain follows their Radau reference (rtol 1e-10): the
/// safety-shaft torque within 1e-3 of its peak at rtol 1e-6, on all 2001 points.
#[test]
fn chain_start_matches_the_peers_reference() {
    let m = model(&std::fs::read_to_string("examples/chain_8.drive").unwrap());
    let mut sim = first_simulation(&m).clone();
    sim.sensitivities.clear();
    let run = simulate::simulate(&m, &sim, &Settings::default()).unwrap();
    let r = reference();
    assert_eq!(run.times.len(), r.len());
    let col = |label: &str| {
        &run.outputs
            .iter()
            .find(|s| s.label == label)
            .unwrap_or_else(|| panic!("{label}"))
            .values
    };
    let (ts, w, me, i) = (
        col("torque(safety)"),
        col("speed(rotor)"),
        col("torque(m1)"),
        col("current(m1)"),
    );
    let peak = r.iter().fold(0.0f64, |a, x| a.max(x[3].abs()));
    let mut worst = [0.0f64; 4];
    for (k, x) in r.iter().enumerate() {
        assert!((run.times[k] - x[0]).abs() < 1e-12);
        worst[0] = worst[0].max((ts[k] - x[3]).abs() / peak);
        worst[1] = worst[1].max((w[k] - x[1]).abs() / 157.08);
        worst[2] = worst[2].max((me[k] - x[2]).abs() / 10546.6);
        worst[3] = worst[3].max((i[k] * 3f64.sqrt() - x[4]).abs() / 5244.8);
    }
    eprintln!("worst deviations {worst:?}, stats {:?}", run.stats);
    assert!(
        worst[0] < 1e-3,
        "safety torque off by {} of its peak",
        worst[0]
    );
    assert!(worst.iter().all(|w| *w < 1e-3), "{worst:?}");
}

/// `text` with design variable `name` set to `value` (its bounds are relative).
fn with_design(text: &str, name: &str, factor: f64) -> String {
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

/// Sensitivities of the safety torque and the rotor speed along the run against central
/// differences of whole simulations, for electrical and mechanical design variables.
#[test]
fn trajectory_sensitivities_match_central_differences() {
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let names = ["Lm", "Rr", "k_s", "Ls", "J0", "k_z", "beta", "Lp"];
    let m = model(&text);
    let mut sim = first_simulation(&m).clone();
    sim.until = 0.3;
    sim.grid = Some(0.01);
    let ids: Vec<DesignId> = names
        .iter()
        .map(|n| DesignId(m.designs.iter().position(|d| d.name == *n).unwrap()))
        .collect();
    let tight = Settings {
        rtol: Some(1e-10),
        atol: Some(1e-12),
        sensitivities: Some(ids.clone()),
    };
    let run = simulate::simulate(&m, &sim, &tight).unwrap();
    eprintln!("stats with {} sensitivities: {:?}", ids.len(), run.stats);
    let plain = Settings {
        sensitivities: Some(vec![]),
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
            let mm = model(&with_design(&text, name, f));
            simulate::simulate(&mm, &sim, &plain).unwrap()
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
                let exact = series.sens[k][j];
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
    eprintln!("largest deviation {worst:.2e} of the outputs' scales, {compared} compared");
    assert!(compared > 100, "{compared} significant comparisons");
}

/// The three largest peaks of the safety torque (the largest local maxima of T_s^2), located
/// on the interpolant, and their sensitivities: against the reference's peaks and its central
/// differences (h = 1e-3 of each parameter), and against extrapolated central differences of
/// drivec's own runs to 1e-4 relative.
#[test]
fn peak_sensitivities_match_the_reference_and_differences() {
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let fd: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("tests/data/peers_reference_fd_N8.json").unwrap(),
    )
    .unwrap();
    let m = model(&text);
    let mut sim = first_simulation(&m).clone();
    sim.until = 0.3;
    sim.grid = None;
    sim.outputs.retain(|o| o.label == "torque(safety)");
    let names: Vec<String> = m.designs.iter().map(|d| d.name.clone()).collect();
    let all: Vec<DesignId> = (0..names.len()).map(DesignId).collect();
    let settings = |sens: Vec<DesignId>| Settings {
        rtol: Some(1e-10),
        atol: Some(1e-12),
        sensitivities: Some(sens),
    };
    let top = |run: &simulate::Run| simulate::peaks::largest(&run.peaks[0], 3, (0.0, 0.3));
    let run = simulate::simulate(&m, &sim, &settings(all.clone())).unwrap();
    let peaks = top(&run);
    let ref_t = fd["peaks_t"].as_array().unwrap();
    let ref_v = fd["peaks_T"].as_array().unwrap();
    for (p, (t, v)) in peaks.iter().zip(ref_t.iter().zip(ref_v)) {
        let (t, v) = (t.as_f64().unwrap(), v.as_f64().unwrap());
        assert!((p.t - t).abs() < 1e-6, "peak time {} vs {t}", p.t);
        assert!((p.value - v).abs() < 1e-6 * v, "peak {} vs {v}", p.value);
    }
    let h = 1e-3;
    let (mut worst_ref, mut worst_own) = (0.0f64, 0.0f64);
    for (k, name) in names.iter().enumerate() {
        let b = m.designs[k].nominal;
        // Every local maximum of the perturbed runs: the ranking of nearly equal peaks may
        // change, so each is matched by time.
        let at = |f: f64| {
            let mm = model(&with_design(&text, name, f));
            simulate::simulate(&mm, &sim, &settings(vec![]))
                .unwrap()
                .peaks[0]
                .clone()
        };
        let runs: Vec<Vec<simulate::Peak>> = [1.0 + h, 1.0 - h, 1.0 + 2.0 * h, 1.0 - 2.0 * h]
            .iter()
            .map(|f| at(*f))
            .collect();
        let reference = fd["sens"][name]["rel_sens"].as_array().unwrap();
        for (j, p) in peaks.iter().enumerate() {
            // Relative sensitivity (b / T) dT/db, with dpsi/db = 2 T dT/db.
            let exact = p.gradient[k] / (2.0 * p.value) * b / p.value;
            let v = |r: usize| {
                let near = runs[r]
                    .iter()
                    .min_by(|a, b| (a.t - p.t).abs().total_cmp(&(b.t - p.t).abs()))
                    .unwrap();
                near.value
            };
            let d1 = (v(0) - v(1)) / (2.0 * h);
            let d2 = (v(2) - v(3)) / (4.0 * h);
            let own = (4.0 * d1 - d2) / 3.0 / p.value;
            let theirs = reference[j].as_f64().unwrap();
            let e_own = (exact - own).abs() / own.abs().max(1e-2);
            assert!(
                e_own < 1e-4,
                "peak {j} d/d{name}: {exact} vs own differences {own} ({e_own:.1e})"
            );
            worst_own = worst_own.max(e_own);
            // The reference's differences carry an h^2 error of about 1e-4 of the value.
            let e_ref = (exact - theirs).abs();
            assert!(
                e_ref < 2e-3,
                "peak {j} d/d{name}: {exact} vs the reference's differences {theirs}"
            );
            worst_ref = worst_ref.max(e_ref);
        }
    }
    eprintln!("peak sensitivities: {worst_own:.1e} relative from own differences, {worst_ref:.1e} absolute from the reference's");
}
