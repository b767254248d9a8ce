//! Objectives beyond the largest peaks: the integral of P^2 against a closed form and its
//! gradient against central differences of whole runs, distinct peaks, outputs of different
//! units made dimensionless in an optimization, and the warning for a drive still running up
//! at the end of the window.

mod common;

use common::{model, with_design};
use drivec::model::blocks;
use drivec::model::*;
use drivec::objective::{self, Measure, NormalizedBy};
use drivec::optimize::drive;
use drivec::simulate::running_up::End;
use drivec::simulate::{self, Run, Series};
use std::f64::consts::PI;

const TWO_INERTIA: &str = include_str!("../examples/two_inertia.drive");

/// The tutorial drive, simulated for `until` at `rtol`, with `extra` blocks.
fn two_inertia(until: &str, rtol: &str, extra: &str) -> String {
    let text = TWO_INERTIA
        .replacen("until = 3 s", &format!("until = {until}"), 1)
        .replacen("rtol = 1e-6", &format!("rtol = {rtol}"), 1);
    format!("{text}\n{extra}\n")
}

fn first_study(m: &Model) -> Sensitivity {
    blocks::find::<Sensitivity>(m, None)
        .cloned()
        .expect("a sensitivity block")
}

fn study(text: &str) -> objective::Study {
    let m = model(text);
    objective::sensitivity_study(&m, &first_study(&m), &mut |_| {}).unwrap()
}

/// A run whose one output is `P(t) = amp sin(2 pi f t)` on a 0.1 ms grid over `span`, with
/// `dP/d amp = sin(2 pi f t)` as its sensitivity.
fn sine_run(amp: f64, f: f64, span: f64) -> Run {
    let n = (span / 1e-4).round() as usize;
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-4).collect();
    let unit: Vec<f64> = times.iter().map(|t| (2.0 * PI * f * t).sin()).collect();
    Run {
        analysis: "sine".into(),
        outputs: vec![Series {
            label: "torque(shaft)".into(),
            unit: "N*m".into(),
            values: unit.iter().map(|s| amp * s).collect(),
            sensitivities: vec![unit],
        }],
        times,
        vary: vec![DesignId(0)],
        stats: Default::default(),
        leading_errors: vec![0, 0],
        peaks: vec![vec![]],
        final_state: vec![],
    }
}

fn integral_of(pair: Output, window: (f64, f64), normalize: Normalize) -> Objective {
    Objective {
        kind: ObjectiveKind::Integral,
        pairs: vec![pair],
        window,
        normalize,
    }
}

/// `integral of (A sin(w t))^2 dt` over whole periods is `A^2 T / 2`, the mean of `sin^2` over a
/// period being 1/2; its derivative by A is `A T`. The trapezoid rule on an equally spaced grid
/// is exact for it over whole periods (its error terms are periodic), up to rounding. With a
/// declared reference both are divided by its square, in s.
#[test]
fn integral_of_a_sine_squared_is_its_closed_form() {
    let (amp, f) = (1.5e3, 50.0);
    let run = sine_run(amp, f, 0.5);
    let pair = Output {
        label: "torque(shaft)".into(),
        quantity: Quantity::SpringTorque(SpringId(0)),
    };
    let mut compared = 0;
    for (a, b) in [(0.0, 0.5), (0.1, 0.3), (0.02, 0.42)] {
        let o = integral_of(pair.clone(), (a, b), Normalize::None);
        let v = objective::values(&run, &o, &[0], None);
        assert_eq!(v.len(), 1);
        let t = b - a;
        let (exact, slope) = (amp * amp * t / 2.0, amp * t);
        eprintln!("{a} .. {b} s: {:.12e} vs {exact:.12e}", v[0].psi);
        assert!(
            (v[0].psi - exact).abs() < 1e-10 * exact,
            "{} vs {exact}",
            v[0].psi
        );
        assert!((v[0].gradient[0] - slope).abs() < 1e-10 * slope);
        // Its root mean square is A / sqrt(2).
        assert!((v[0].value - amp / 2f64.sqrt()).abs() < 1e-9 * amp);
        assert_eq!(
            (v[0].kind, v[0].psi_unit.as_str()),
            (Measure::Integral, "(N*m)^2*s")
        );
        let r = 1e3;
        let n = integral_of(pair.clone(), (a, b), Normalize::References(vec![r]));
        let refs = objective::references(&run, &n, &[0]);
        let w = objective::values(&run, &n, &[0], refs.as_deref());
        assert!((w[0].psi - exact / (r * r)).abs() < 1e-10 * exact / (r * r));
        assert!((w[0].gradient[0] - slope / (r * r)).abs() < 1e-10 * slope / (r * r));
        assert_eq!(w[0].psi_unit, "s");
        assert_eq!(w[0].normalized.map(|n| n.by), Some(NormalizedBy::Declared));
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// d(integral)/db of two outputs of the tutorial drive against central differences of whole
/// runs (the integral of each run computed on its own grid), to 1e-5 of `psi / b`.
#[test]
fn integral_gradients_match_central_differences_of_whole_runs() {
    let text = two_inertia(
        "0.7 s",
        "1e-9",
        "sensitivity energy {
    simulation = startup
    objective = integral(torque(coupling)^2, torque(m1)^2, window = 0.05 s .. 0.6 s)
    vary k_c, J_rotor
}",
    );
    let s = study(&text);
    assert_eq!(s.peaks.len(), 2);
    let h = 1e-4;
    let mut compared = 0;
    for (k, (name, b, _)) in s.vary.iter().enumerate() {
        let (up, down) = (
            study(&with_design(&text, name, 1.0 + h)),
            study(&with_design(&text, name, 1.0 - h)),
        );
        for (i, v) in s.peaks.iter().enumerate() {
            let fd = (up.peaks[i].psi - down.peaks[i].psi) / (2.0 * h * b);
            let err = (v.gradient[k] - fd).abs() / (v.psi / b);
            eprintln!(
                "{} d/d{name}: {:.8e} vs {fd:.8e} ({err:.1e} of psi/b)",
                v.name(),
                v.gradient[k]
            );
            assert!(err < 1e-5, "{}: {} vs {fd}", v.name(), v.gradient[k]);
            compared += 1;
        }
    }
    assert!(compared >= 4, "{compared} gradients compared");
}

/// The start-up torque of the coupling beats: its largest local maxima are adjacent cycles
/// 20-25 ms apart. With `separation = 50 ms` the counted peaks are at least that far apart, the
/// largest is the same, and the others are the largest of what remains.
#[test]
fn separation_counts_distinct_peaks() {
    let block = |sep: &str| {
        format!(
            "sensitivity beat {{
    simulation = startup
    objective = peaks(torque(coupling)^2, count = 3{sep}, window = 0 s .. 0.5 s)
    vary k_c
}}"
        )
    };
    let every = study(&two_inertia("0.6 s", "1e-6", &block("")));
    let distinct = study(&two_inertia(
        "0.6 s",
        "1e-6",
        &block(", separation = 50 ms"),
    ));
    let times = |s: &objective::Study| s.peaks.iter().map(|p| p.t).collect::<Vec<_>>();
    let (te, td) = (times(&every), times(&distinct));
    eprintln!("every local maximum: {te:?}\nat least 50 ms apart: {td:?}");
    let close = |t: &[f64]| {
        t.iter()
            .enumerate()
            .any(|(i, a)| t[i + 1..].iter().any(|b| (a - b).abs() < 0.05))
    };
    assert!(close(&te), "the beat shows as adjacent cycles: {te:?}");
    assert!(!close(&td), "{td:?}");
    assert_eq!(td.len(), 3);
    assert_eq!(te[0], td[0]);
    // Each counted peak is the largest local maximum farther than 50 ms from the larger ones.
    // The same run as the study's (its sensitivities take part in the step size control).
    let m = model(&two_inertia("0.6 s", "1e-6", &block("")));
    let b = first_study(&m);
    let Analysis::Simulate(sim) = &m.analyses[b.simulation.0] else {
        unreachable!()
    };
    let (sim, index) = objective::simulation_for(sim, &b.objective, &b.vary);
    let run = simulate::simulate(&m, &sim, &Default::default()).unwrap();
    let mut compared = 0;
    for (i, p) in distinct.peaks.iter().enumerate() {
        let best = run.peaks[index[0]]
            .iter()
            .filter(|q| q.t <= 0.5 && td[..i].iter().all(|t| (q.t - t).abs() >= 0.05))
            .map(|q| q.value.abs())
            .fold(0.0, f64::max);
        assert!(
            (p.value.abs() - best).abs() <= 1e-9 * best,
            "{} vs {best}",
            p.value
        );
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// A torque and a current in one min-max, made dimensionless by their start values: the
/// values are relative (unit 1) and 1 at the start for each output's largest, the references
/// stay those of the start, the report never gives the relative values in N*m, and the run
/// is short (the tutorial drive over 0.3 s, a few simulations).
#[test]
fn a_normalized_optimization_compares_relative_values() {
    let text = two_inertia(
        "0.4 s",
        "1e-6",
        "optimize mixed {
    simulation = startup
    minimize max peaks(torque(coupling)^2, current(m1)^2, count = 2, separation = 30 ms, window = 0 s .. 0.3 s, normalize = start)
    vary k_c
    max_iterations = 4
}",
    );
    let (_, checked) = common::check_text(&text);
    let (m, parsed) = (checked.model.unwrap(), checked.parsed.unwrap());
    let block = blocks::find::<Optimize>(&m, None).cloned().unwrap();
    let started = std::time::Instant::now();
    let r = drive::optimize(&parsed, &m, &block, &mut |_| {}, &mut |_| {}).unwrap();
    eprintln!(
        "{} simulations in {:.2} s: {} -> {}",
        r.evaluations,
        started.elapsed().as_secs_f64(),
        r.worst_before,
        r.worst_after
    );
    assert!((r.worst_before - 1.0).abs() < 1e-12, "{}", r.worst_before);
    assert!(r.worst_after <= r.worst_before);
    let mut compared = 0;
    for p in r.peaks_before.iter().chain(&r.peaks_after) {
        let n = p.normalized.expect("every value is normalized");
        assert_eq!((p.psi_unit.as_str(), n.by), ("1", NormalizedBy::Start));
        let start = r.peaks_before.iter().find(|q| q.label == p.label).unwrap();
        assert_eq!(n.reference, start.normalized.unwrap().reference);
        assert!((p.psi - (p.value / n.reference).powi(2)).abs() < 1e-12 * p.psi.max(1.0));
        compared += 1;
    }
    assert!(compared >= 4, "{compared}");
    // The first of each output's peaks at the start is its largest: 1 relative.
    for label in ["torque(coupling)", "current(m1)"] {
        let first = r.peaks_before.iter().find(|p| p.label == label).unwrap();
        assert!((first.psi - 1.0).abs() < 1e-12, "{label}: {}", first.psi);
    }
    let mut table = Vec::new();
    drivec::report::optimization::table(&r, &mut table).unwrap();
    let table = String::from_utf8(table).unwrap();
    let last = table.lines().last().unwrap();
    assert!(last.starts_with("largest peak |P| / reference:"), "{last}");
    assert!(!last.contains("N*m") && !last.contains(" A "), "{last}");
    assert!(
        table.contains("its largest |P| in the window at the start"),
        "{table}"
    );
    // At 0.3 s the rotor has barely started: the warning names the motor.
    assert_eq!(r.warnings.len(), 1);
    assert_eq!(r.warnings[0].motor, "m1");
}

/// W0602: at 0.5 s the tutorial drive (a two-second run-up) is far below its steady speed; at
/// 3 s it has settled. Its fan is sized for the motor's rated point, 1459 rpm by its equivalent
/// circuit (the example's own derivation), which is the steady speed the check compares with.
#[test]
fn a_window_that_ends_during_the_run_up_is_warned_about() {
    let block = |end: &str| {
        format!(
            "sensitivity up {{
    simulation = startup
    objective = peaks(torque(coupling)^2, count = 2, window = 0 s .. {end})
    vary k_c
}}"
        )
    };
    let early = study(&two_inertia("3 s", "1e-6", &block("0.5 s")));
    assert_eq!(early.warnings.len(), 1, "{:?}", early.warnings);
    let w = &early.warnings[0];
    eprintln!("{w}");
    assert_eq!((w.motor.as_str(), w.end, w.t), ("m1", End::Window, 0.5));
    assert!((w.steady * 30.0 / PI - 1459.0).abs() < 1.0, "{}", w.steady);
    assert!((w.synchronous * 30.0 / PI - 1500.0).abs() < 1e-9);
    assert!(w.speed < w.steady - 0.02 * w.synchronous);
    let message = w.to_string();
    assert!(
        message.contains("`m1`") && message.contains("0.5 s"),
        "{message}"
    );
    let late = study(&two_inertia("3 s", "1e-6", &block("3 s")));
    assert!(late.warnings.is_empty(), "{:?}", late.warnings);
}
