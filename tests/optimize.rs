//! The paper's study end to end (section 8): the safety-shaft stiffness alone, the motor's Lm
//! and Rr, then all three; and the optimum's overlay reproduces the optimum when simulated.

mod common;

use drivec::elab::{self, Options, Overlay};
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
    let block = model
        .analyses
        .iter()
        .find_map(|a| match a {
            Analysis::Optimize(o) if o.name == name => Some(o),
            _ => None,
        })
        .unwrap();
    drive::optimize(parsed, model, block, &mut |_| {}, &mut |_| {}).unwrap()
}

#[test]
fn the_papers_study_lowers_the_worst_peak_most_with_all_three_variables() {
    let text = std::fs::read_to_string(STUDY).unwrap();
    let (model, parsed) = study(&text);
    let mut worst = Vec::new();
    for name in ["safety_shaft", "motor_parameters", "together"] {
        let r = optimize(&parsed, &model, name);
        eprintln!(
            "{name}: largest safety-shaft torque peak {:.1} -> {:.1} N*m ({:+.1} %) in {} simulations: {}",
            r.worst_before,
            r.worst_after,
            100.0 * (r.worst_after / r.worst_before - 1.0),
            r.evaluations,
            r.termination
        );
        for d in &r.designs {
            eprintln!(
                "  {} {:.6e} -> {:.6e} {}",
                d.name, d.start, d.optimum, d.unit
            );
            assert!(d.optimum >= d.lower && d.optimum <= d.upper);
        }
        // Each run lowers the worst peak, and by more than the integration error.
        assert!(r.worst_after < 0.99 * r.worst_before, "{name}");
        let listed = r
            .peaks_after
            .iter()
            .fold(0.0f64, |m, p| m.max(p.value.abs()));
        assert_eq!(
            listed, r.worst_after,
            "{name}: the table's peaks are the optimum's"
        );
        // Every accepted step lowered the incumbent.
        let accepted: Vec<f64> = r
            .steps
            .iter()
            .filter(|s| s.accepted)
            .map(|s| s.worst)
            .collect();
        assert!(
            accepted.windows(2).all(|w| w[1] < w[0]),
            "{name}: {accepted:?}"
        );
        worst.push(r);
    }
    assert!(
        worst[2].worst_after < worst[0].worst_after && worst[2].worst_after < worst[1].worst_after,
        "the combined run gives the lowest worst peak"
    );
    // The overlay of the combined optimum, applied to the source, gives the optimum's peaks.
    let r = &worst[2];
    let block_vary: Vec<DesignId> = r
        .designs
        .iter()
        .map(|d| DesignId(model.designs.iter().position(|v| v.name == d.name).unwrap()))
        .collect();
    let optimum: Vec<f64> = r.designs.iter().map(|d| d.optimum).collect();
    let overlay = drive::overlay_text(&model, &block_vary, &optimum, "test");
    let mut db = SourceDb::new();
    let id = db.add(STUDY, text.clone());
    let opts = Options {
        overlay: Some(Overlay {
            name: "optimum.drive".into(),
            text: overlay,
        }),
        ..Default::default()
    };
    let m = elab::check(&mut db, id, &opts)
        .model
        .expect("the overlay applies");
    for d in &r.designs {
        let v = m.designs.iter().find(|v| v.name == d.name).unwrap();
        assert_eq!(v.nominal, d.optimum, "{} round trip", d.name);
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
