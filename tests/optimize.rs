//! The paper's study end to end (section 8): the safety-shaft stiffness alone, the motor's Lm
//! and Rr, then all three, with constraints and planar verification; each optimum's overlay
//! re-simulated to check the constraints independently.

use drivec::elab::{self, Options, Overlay};
use drivec::model::blocks;
use drivec::model::*;
use drivec::optimize::drive::{self, OptimizationResult};
use drivec::source::SourceDb;

const STUDY: &str = "examples/paper_study.drive";

/// The study's model and its parsed source.
fn study(text: &str) -> (Model, elab::Parsed) {
    let mut db = SourceDb::new();
    let id = db.add(STUDY, text.to_string());
    let c = elab::check(&mut db, id, &Options::default());
    (
        c.model.expect("the study checks"),
        c.parsed.expect("parsed"),
    )
}

fn optimize(parsed: &elab::Parsed, model: &Model, name: &str) -> OptimizationResult {
    let block = blocks::find::<Optimize>(model, Some(name)).unwrap();
    drive::optimize(parsed, model, block, &mut |_| {}, &mut |_| {}).unwrap()
}

/// The model of the study with the optimum's overlay, elaborated from text as `drivec
/// simulate --overlay` would: independent of the optimizer's own bookkeeping.
fn with_overlay(text: &str, model: &Model, r: &OptimizationResult) -> Model {
    let vary: Vec<DesignId> = r
        .vary
        .iter()
        .map(|d| model.design_by_name(&d.name).unwrap())
        .collect();
    let optimum: Vec<f64> = r.vary.iter().map(|d| d.optimum).collect();
    let mut db = SourceDb::new();
    let id = db.add(STUDY, text.to_string());
    let opts = Options {
        overlay: Some(Overlay {
            name: "optimum.drive".into(),
            text: drive::overlay_text(model, &vary, &optimum, "test"),
        }),
        ..Default::default()
    };
    let m = elab::check(&mut db, id, &opts)
        .model
        .expect("the overlay applies");
    for d in &r.vary {
        let v = m.designs.iter().find(|v| v.name == d.name).unwrap();
        assert_eq!(v.nominal, d.optimum, "{} round trip", d.name);
    }
    m
}

/// The study's requirements checked from scratch on a model: the run-up to 95 % of
/// synchronous speed (linear interpolation of the 1 ms grid), the current at the end of the
/// 3 s run (settled), and the torsional modes outside 45 .. 55 Hz.
struct Requirements {
    run_up: f64,
    current: f64,
    modes_in_band: usize,
}

fn requirements(m: &Model) -> Requirements {
    let sim = run_up(m);
    let run = drivec::simulate::simulate(m, &sim, &Default::default()).unwrap();
    let series = |label: &str| {
        run.outputs
            .iter()
            .find(|o| o.label == label)
            .unwrap()
            .values
            .clone()
    };
    let speed = series("speed(n1)");
    let level = 0.95 * 1500.0 * std::f64::consts::PI / 30.0;
    let i = speed.iter().position(|&w| w >= level).expect("runs up");
    let f = (level - speed[i - 1]) / (speed[i] - speed[i - 1]);
    let run_up = run.times[i - 1] + f * (run.times[i] - run.times[i - 1]);
    let current = *series("current(m1)").last().unwrap();
    let modes = drivec::modal::modes(m, DofSet::Torsional, 12).unwrap();
    let modes_in_band = modes
        .modes
        .iter()
        .filter(|x| x.frequency > 45.0 && x.frequency < 55.0)
        .count();
    Requirements {
        run_up,
        current,
        modes_in_band,
    }
}

/// The study's design-study simulation.
fn run_up(m: &Model) -> Simulate {
    blocks::find::<Simulate>(m, Some("run_up"))
        .cloned()
        .unwrap()
}

/// The largest |P| of the main-shaft torque over the study's run in the planar model.
fn planar_worst(m: &Model) -> f64 {
    let mut sim = run_up(m);
    sim.dofs = DofSet::Planar;
    let run = drivec::simulate::simulate(m, &sim, &Default::default()).unwrap();
    let o = run
        .outputs
        .iter()
        .position(|o| o.label == "torque(out2_3)")
        .unwrap();
    run.peaks[o]
        .iter()
        .fold(0.0f64, |a, p| a.max(p.value.abs()))
}

/// The paper's three runs with an engineer's constraints (run-up at most 10 % longer, steady
/// current at most 5 % above rated, no torsional mode within 10 % of 50 Hz), each verified
/// on the planar model; every optimum's requirements checked again by an independent
/// re-simulation of its overlay.
#[test]
fn the_papers_study_keeps_its_constraints_and_the_combined_run_is_lowest() {
    let text = std::fs::read_to_string(STUDY).unwrap();
    let (model, parsed) = study(&text);
    let start = requirements(&model);
    assert_eq!(start.modes_in_band, 1, "the safety-shaft mode, 46.2 Hz");
    let mut results = Vec::new();
    let clock = std::time::Instant::now();
    for name in ["safety_shaft", "motor_parameters", "together"] {
        let r = optimize(&parsed, &model, name);
        eprintln!(
            "{name}: largest main-shaft peak {:.1} -> {:.1} N*m ({:+.2} %) in {} simulations, {}",
            r.worst_before,
            r.worst_after,
            100.0 * (r.worst_after / r.worst_before - 1.0),
            r.evaluations,
            r.termination
        );
        assert!(r.feasible, "{name}: every constraint holds at the result");
        for c in &r.constraints {
            assert!(c.after.satisfied, "{name}: {}", c.label);
        }
        for d in &r.vary {
            let interior = d.optimum > d.lower * (1.0 + 1e-9) && d.optimum < d.upper * (1.0 - 1e-9);
            eprintln!(
                "  {} {:.6e} -> {:.6e} {} ({})",
                d.name,
                d.start,
                d.optimum,
                d.unit,
                if interior { "interior" } else { "on a bound" }
            );
        }
        // Independently: the overlay's model, simulated from scratch.
        let again = requirements(&with_overlay(&text, &model, &r));
        eprintln!(
            "  re-simulated: run-up {:.4} s (start {:.4} s), current {:.2} A, {} modes in 45 .. 55 Hz",
            again.run_up, start.run_up, again.current, again.modes_in_band
        );
        assert!(
            again.run_up <= 1.10 * start.run_up * (1.0 + 1e-4),
            "{name}: run-up"
        );
        assert!(
            again.current <= 1.05 * 301.2 * (1.0 + 1e-4),
            "{name}: current"
        );
        let v = r
            .verification
            .as_ref()
            .expect("verified on the planar model");
        assert_eq!(v.dofs, "planar");
        // The verification's worst peak is that of the overlay's model simulated planar.
        let planar = planar_worst(&with_overlay(&text, &model, &r));
        assert!(
            (planar - v.worst_after).abs() <= 1e-9 * planar,
            "{name}: {planar} against {}",
            v.worst_after
        );
        eprintln!(
            "  planar: {:.1} -> {:.1} N*m; {}",
            v.worst_before,
            v.worst_after,
            if v.disagreements.is_empty() {
                "agrees".to_string()
            } else {
                v.disagreements.join("; ")
            }
        );
        results.push((r, again));
    }
    eprintln!(
        "three runs with verification: {:.1} s",
        clock.elapsed().as_secs_f64()
    );
    let (k, motor, both) = (&results[0], &results[1], &results[2]);
    // The runs that vary k_safety start inside the band and leave it.
    for (r, again) in [k, both] {
        assert!(!r.feasible_start && again.modes_in_band == 0, "{}", r.name);
    }
    // The motor's parameters cannot move a mechanical mode: the motor-only optimum keeps the
    // safety-shaft mode inside the band, so it does not meet the study's requirements.
    assert_eq!(motor.1.modes_in_band, 1);
    assert!(motor.0.worst_after < 0.9 * motor.0.worst_before);
    // Of the designs that meet every requirement, the combined run's is the lowest.
    assert!(both.0.worst_after < k.0.worst_after);
    assert!(both.0.worst_after < 0.9 * both.0.worst_before);
    // The planar model confirms the improvement of the runs that made one.
    for (r, _) in [motor, both] {
        let v = r.verification.as_ref().unwrap();
        assert!(v.worst_after < v.worst_before, "{}", r.name);
    }
}

/// A design point gives the same model as the overlay that `drivec optimize` writes for it:
/// the same values, derivatives and bindings, byte for byte in JSON.
#[test]
fn the_model_at_a_design_point_is_the_model_with_its_overlay() {
    let text = std::fs::read_to_string(STUDY).unwrap();
    let (model, parsed) = study(&text);
    let vary: Vec<DesignId> = ["k_safety", "Lm", "Rr", "J_z2"]
        .iter()
        .map(|n| DesignId(model.designs.iter().position(|d| &d.name == n).unwrap()))
        .collect();
    let point: Vec<f64> = vary
        .iter()
        .map(|d| {
            let v = &model.designs[d.0];
            v.lower + 0.37 * (v.upper - v.lower)
        })
        .collect();
    let mut db = SourceDb::new();
    let id = db.add(STUDY, text.clone());
    let opts = Options {
        overlay: Some(Overlay {
            name: "point.drive".into(),
            text: drive::overlay_text(&model, &vary, &point, "test"),
        }),
        ..Default::default()
    };
    let from_text = elab::check(&mut db, id, &opts)
        .model
        .expect("overlay applies");
    let pairs: Vec<(DesignId, f64)> = vary.iter().copied().zip(point.iter().copied()).collect();
    let direct = parsed.model_at(&pairs).expect("the point checks");
    let json = |m: &Model| serde_json::to_string(m).unwrap();
    assert_eq!(json(&direct), json(&from_text));
    assert_ne!(json(&direct), json(&model), "the point moved the model");
    // Outside its bounds a value is refused with the bounds' code, as the overlay would be.
    let k = &model.designs[vary[0].0];
    let err = parsed.model_at(&[(vary[0], 2.0 * k.upper)]).unwrap_err();
    assert!(err.iter().any(|d| d.code == "E0403"), "{err:?}");
}
