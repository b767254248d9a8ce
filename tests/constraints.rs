//! The constraints of an optimization: every kind's gradient against central differences of
//! whole runs, and the steady operating point against the end of a long run.

use drivec::elab::{self, Options, Parsed};
use drivec::model::blocks;
use drivec::model::*;
use drivec::optimize::constraints::{self, Measured};
use drivec::simulate;
use drivec::source::SourceDb;

/// The two-inertia drive with one constraint of each kind. Its motor (Krause's 3 hp class
/// machine of the stdlib) runs up in about 1.6 s; the coupling mode is at 41.5 Hz.
/// The fan's rated torque is a design variable too, so that the steady point and the final
/// speed move.
fn source() -> String {
    let text = std::fs::read_to_string("examples/two_inertia.drive").unwrap();
    let fan = "load fan_torque on impeller { fan = 144 N*m at 1459 rpm }";
    assert!(text.contains(fan));
    text.replace(
        fan,
        "load fan_torque on impeller { fan = T_fan at 1459 rpm }",
    ) + r#"
design T_fan = 144 N*m in 50 % .. 150 %

optimize constrained {
    simulation = startup
    minimize max peaks(torque(coupling)^2, count = 1)
    vary k_c, J_rotor, T_fan
    require peak(current(m1)) <= 400 A
    require crossing(speed(rotor), 1400 rpm) <= 110 %
    require final(speed(impeller)) >= 1400 rpm
    require steady(current(m1)) <= 110 %
    require frequency(2) outside 45 Hz .. 55 Hz
    require frequencies outside 95 Hz .. 105 Hz
}
"#
}

fn parsed() -> (Model, Parsed) {
    let mut db = SourceDb::new();
    let id = db.add("constrained.drive", source());
    let c = elab::check(&mut db, id, &Options::default());
    if c.model.is_none() {
        panic!("{}", drivec::diag::render_plain(&db, &c.diagnostics));
    }
    (c.model.unwrap(), c.parsed.unwrap())
}

fn block(m: &Model) -> Optimize {
    blocks::find::<Optimize>(m, None).cloned().unwrap()
}

/// Every constraint measured at the model `m`, from a run at tight tolerances.
fn measured(m: &Model, o: &Optimize, vary: &[DesignId]) -> Vec<Vec<Measured>> {
    let Analysis::Simulate(sim) = &m.analyses[o.simulation.0] else {
        unreachable!()
    };
    let mut sim = sim.clone();
    sim.rtol = 1e-10;
    sim.atol = 1e-12;
    sim.vary = vary.to_vec();
    let index = constraints::outputs_for(&mut sim, &o.constraints);
    let run = simulate::simulate(m, &sim, &Default::default()).unwrap();
    constraints::measure(m, &sim, &run, &index, &o.constraints, vary).unwrap()
}

#[test]
fn every_constraint_kinds_gradient_matches_central_differences_of_whole_runs() {
    let (m, parsed) = parsed();
    let o = block(&m);
    let vary = o.vary.clone();
    let at = measured(&m, &o, &vary);
    let mut compared = 0;
    let mut kinds = std::collections::BTreeSet::new();
    for (k, d) in vary.iter().enumerate() {
        let b = m.designs[d.0].nominal;
        let h = 1e-4 * b;
        let plus = measured(&parsed.model_at(&[(*d, b + h)]).unwrap(), &o, &[]);
        let minus = measured(&parsed.model_at(&[(*d, b - h)]).unwrap(), &o, &[]);
        for (i, c) in o.constraints.iter().enumerate() {
            // `frequencies` lists every elastic mode: compare those of the same number.
            for (j, x) in at[i].iter().enumerate() {
                let (p, q) = (&plus[i][j], &minus[i][j]);
                assert_eq!((p.mode, q.mode), (x.mode, x.mode), "{}", c.label);
                let fd = (p.value - q.value) / (2.0 * h);
                let exact = x.gradient[k];
                // Relative to the measure's own size over the variable's: the same scale the
                // optimizer's rows use.
                let unit = x.value.abs() / b;
                let err = (fd - exact).abs() / unit;
                eprintln!(
                    "{:<40} d/d{:<8} exact {exact:+.6e}  fd {fd:+.6e}  rel {err:.1e}",
                    c.label, m.designs[d.0].name
                );
                assert!(err < 2e-5, "{}: {exact} against {fd}", c.label);
                // A kind counts as checked where its gradient is well above rounding.
                if exact.abs() > 1e-3 * unit {
                    compared += 1;
                    kinds.insert(c.label.split('(').next().unwrap().to_string());
                }
            }
        }
    }
    assert_eq!(
        kinds.len(),
        6,
        "peak, crossing, final, steady, frequency, frequencies: {kinds:?}"
    );
    assert!(compared >= 8, "{compared} significant comparisons");
}

/// The steady operating point is where a long run settles: its current and speed agree with
/// the end of a 6 s run of the same drive to the run's own accuracy.
#[test]
fn the_steady_operating_point_is_where_the_run_settles() {
    let (m, _) = parsed();
    let o = block(&m);
    let Analysis::Simulate(sim) = &m.analyses[o.simulation.0] else {
        unreachable!()
    };
    let mut long = sim.clone();
    long.until = 6.0;
    long.rtol = 1e-9;
    long.atol = 1e-11;
    long.vary.clear();
    let run = simulate::simulate(&m, &long, &Default::default()).unwrap();
    let op = simulate::operating_point(&m, &long).unwrap();
    let mut compared = 0;
    for (s, v) in run.outputs.iter().zip(&op.values) {
        let end = *s.values.last().unwrap();
        let scale = s.values.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        eprintln!("{:<20} end of run {end:+.9e}  steady {v:+.9e}", s.label);
        assert!(
            (end - v).abs() < 1e-5 * scale,
            "{}: {end} against {v}",
            s.label
        );
        compared += 1;
    }
    assert_eq!(compared, run.outputs.len());
    assert!(compared >= 4);
}

/// The paper study's drive with a steady efficiency constraint on its motor.
fn study_with_efficiency() -> (Model, Parsed, Optimize) {
    let text = std::fs::read_to_string("examples/paper_study.drive").unwrap()
        + "\noptimize eff {\n    simulation = run_up\n    minimize max peaks(torque(out2_3)^2)\n    \
           vary Rs, Lm, Rr\n    require steady(efficiency(m1)) >= 97 %\n}\n";
    let mut db = SourceDb::new();
    let id = db.add("study.drive", text);
    let c = elab::check(&mut db, id, &Options::default());
    if c.model.is_none() {
        panic!("{}", drivec::diag::render_plain(&db, &c.diagnostics));
    }
    let m = c.model.unwrap();
    let o = blocks::find::<Optimize>(&m, Some("eff")).cloned().unwrap();
    (m, c.parsed.unwrap(), o)
}

fn efficiency_at(m: &Model, o: &Optimize, vary: &[DesignId]) -> Measured {
    let Analysis::Simulate(sim) = &m.analyses[o.simulation.0] else {
        unreachable!()
    };
    let mut sim = sim.clone();
    sim.rtol = 1e-10;
    sim.atol = 1e-12;
    constraints::steady_values(m, &sim, &o.constraints, vary)
        .unwrap()
        .remove(0)
}

/// At the study's start the drive settles at the motor's rated point (its load is sized so),
/// where the peers' model.json (tests/data/peers_model.json, "rated_point") gives the
/// efficiency of the equivalent circuit without iron and friction losses: 0.97926. And the
/// percentage limit of a plain-number measure is a fraction, 97 % = 0.97.
#[test]
fn the_steady_efficiency_is_the_rated_points_and_its_gradient_is_exact() {
    let (m, parsed, o) = study_with_efficiency();
    let data: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("tests/data/peers_model.json").unwrap())
            .unwrap();
    let rated = data["rated_point"]["efficiency"].as_f64().unwrap();
    let eta = efficiency_at(&m, &o, &[]);
    eprintln!(
        "steady efficiency {:.9} against the rated point's {rated:.9}",
        eta.value
    );
    assert!(
        (eta.value - rated).abs() < 1e-5,
        "{} against {rated}",
        eta.value
    );
    assert_eq!(o.constraints[0].bound, Bound::AtLeast(Limit::Value(0.97)));
    let vary = o.vary.clone();
    let at = efficiency_at(&m, &o, &vary);
    let mut compared = 0;
    for (k, d) in vary.iter().enumerate() {
        let b = m.designs[d.0].nominal;
        let h = 1e-5 * b;
        let plus = efficiency_at(&parsed.model_at(&[(*d, b + h)]).unwrap(), &o, &[]).value;
        let minus = efficiency_at(&parsed.model_at(&[(*d, b - h)]).unwrap(), &o, &[]).value;
        let fd = (plus - minus) / (2.0 * h);
        let exact = at.gradient[k];
        let rel = (fd - exact).abs() / (exact.abs() + 1e-12 / b);
        eprintln!(
            "d eta/d{:<4} exact {exact:+.6e}  fd {fd:+.6e}  rel {rel:.1e}",
            m.designs[d.0].name
        );
        assert!(rel < 1e-5, "{}: {exact} against {fd}", m.designs[d.0].name);
        assert!(exact.abs() * b > 1e-6, "a gradient worth checking");
        compared += 1;
    }
    assert_eq!(compared, 3);
}
