//! The coupled transient against the peers' independent reference, closed forms and
//! finite differences of whole simulations.

mod common;

use common::{first_simulation, model, with_design};
use drivec::assemble;
use drivec::model::*;
use drivec::ode::{Bdf, FirstStep};
use drivec::simulate::coupled::Coupled;
use drivec::simulate::{self, Sensitivities, Settings};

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
    sim.vary.clear();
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
    let (worst, compared) = common::trajectory_differences(&text, &sim, &names);
    eprintln!("largest deviation {worst:.2e} of the outputs' scales, {compared} compared");
}

/// The paper study with every analysis in the planar set. Its optimizations' `verify = planar`
/// adds nothing to a planar simulation (E0432), so it goes.
fn planar_paper_study() -> String {
    let text = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let verify = "\n    verify = planar";
    assert!(text.contains(verify));
    text.replace(verify, "")
        .replace("dofs = torsional", "dofs = planar")
}

/// The paper study in the planar set, where its planetary stage turns with the carrier (the
/// fitted matrices, and the bordered solve with the stage in the border): sensitivities of its
/// outputs along the first 0.2 s against extrapolated central differences of whole runs, for
/// the safety shaft, the motor, the planetary mesh and the carrier's inertia.
#[test]
fn planar_paper_study_sensitivities_match_central_differences() {
    let text = planar_paper_study();
    let m = model(&text);
    let mut sim = first_simulation(&m).clone();
    assert_eq!(sim.dofs, drivec::model::DofSet::Planar);
    sim.until = 0.2;
    sim.grid = Some(0.005);
    let names = ["k_safety", "Lm", "k_planet", "J_carrier"];
    let (worst, compared) = common::trajectory_differences(&text, &sim, &names);
    eprintln!("planar study: largest deviation {worst:.2e} of the scales, {compared} compared");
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
        sensitivities: Sensitivities::To(sens),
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

/// Integrates the coupled system of `m` from the stacked state `y0` to `until`, returning the
/// final state and the run's statistics.
fn integrate(
    m: &Model,
    y0: impl Fn(&Coupled) -> Vec<f64>,
    until: f64,
    rtol: f64,
) -> (Coupled, Vec<f64>) {
    let sys = assemble::assemble(m, m.dofs).unwrap();
    let mut c = Coupled::new(m, &sys, vec![], rtol, rtol * 1e-2).unwrap();
    let y = y0(&c);
    let mut b = Bdf::new(&mut c, 0.0, &y, FirstStep::Auto { span: until }).unwrap();
    while b.t < until {
        b.step(&mut c, until).unwrap();
    }
    let y = b.current().to_vec();
    (c, y)
}

/// A rotor held at constant slip (an inertia of 1e12 kg m^2 started at its speed): the
/// simulated torque and stator current settle to the steady-state equivalent circuit's,
/// single and double cage, star and delta, to 1e-6.
#[test]
fn locked_slip_reproduces_the_equivalent_circuit() {
    let single = |connection: &str, k: f64| {
        format!(
            "drive d {{ rigid r {{ inertia = 1e12 kg*m^2 }}
             motor m: single_cage {{ pole_pairs = 2, Rs = {} ohm, Ls = {} mH, Lm = {} mH, Rr = {} ohm, Lr = {} mH, rotor = r
               supply {{ voltage = 400 V, frequency = 50 Hz, connection = {connection} }} }} }}",
            0.171 * k, 1.46 * k, 54.6 * k, 0.164 * k, 1.46 * k
        )
    };
    // The peers' double-cage motor (examples/chain_8.drive), per winding.
    let double = |connection: &str, k: f64| {
        format!(
            "drive d {{ rigid r {{ inertia = 1e12 kg*m^2 }}
             motor m: double_cage {{ pole_pairs = 2, Rs = {} ohm, Ls = {} H, Lm = {} H, Rr = {} ohm, Lr = {} H,
               Rp = {} ohm, Lp = {} H, Lw = {} H, Rw = 0 ohm, rotor = r
               supply {{ voltage = 690 V, frequency = 50 Hz, connection = {connection} }} }} }}",
            0.01286756756756757 * k,
            0.00036862865711052015 * k,
            0.014335558887631342 * k,
            0.10294054054054055 * k,
            8.191747935789338e-05 * k,
            0.015441081081081082 * k,
            0.0004915048761473602 * k,
            8.191747935789338e-05 * k
        )
    };
    for text in [
        single("star", 1.0),
        single("delta", 3.0),
        double("star", 1.0),
        double("delta", 3.0),
    ] {
        let m = model(&text);
        let motor = &m.motors[0];
        let w0 = 2.0 * std::f64::consts::PI * motor.supply.frequency.value;
        for s in [1.0, 0.2, 0.03] {
            let speed = (1.0 - s) * w0 / f64::from(motor.pole_pairs);
            // In the synchronous frame the electrical transient is a 50 Hz oscillation that
            // decays with the slowest circuit time constant (0.66 s for the small motor at
            // standstill, about 2 s for the peers'); the
            // integration error it accumulates over its decay is about 1e4 rtol in torque.
            let (c, y) = integrate(
                &m,
                |c| {
                    let mut y = vec![0.0; c.ne + 2 * c.n];
                    y[c.ne + c.n] = speed;
                    y
                },
                40.0,
                1e-11,
            );
            let torque = c.torques(&y)[0];
            let current = (y[0] * y[0] + y[1] * y[1]).sqrt();
            let mx = drivec::assemble::motor::motor_matrices(motor, 0);
            let a = mx.r_star(w0, f64::from(motor.pole_pairs) * speed);
            let mut b = vec![0.0; mx.n];
            b[0] = motor.supply.voltage.value;
            let i = drivec::linalg::dense::solve(&a, &b).unwrap();
            let (tc, ic) = (mx.torque(&i), (i[0] * i[0] + i[1] * i[1]).sqrt());
            assert!(
                (torque - tc).abs() < 1e-6 * tc.abs(),
                "slip {s}: torque {torque} vs {tc}"
            );
            assert!(
                (current - ic).abs() < 1e-6 * ic,
                "slip {s}: current {current} vs {ic}"
            );
        }
    }
}

/// A run that would go on for days stops at its `max_steps` with a typed error saying when
/// and at what step size: here a supply at 1 GHz (a slip of the unit for 50 Hz), whose
/// currents need steps of about 2e-11 s: 200,000 of them reach 3.3e-6 s, so the first 20 ms
/// alone would take 1.2e9 steps, half an hour.
#[test]
fn a_run_stops_at_its_step_budget() {
    let text = std::fs::read_to_string("examples/two_inertia.drive").unwrap();
    let m = model(&text);
    assert_eq!(first_simulation(&m).max_steps, DEFAULT_MAX_STEPS);
    let fast = text.replace("frequency = 50 Hz", "frequency = 1e9 Hz");
    let m = model(&fast.replace("grid = 1 ms", "grid = 1 ms, max_steps = 2000"));
    let sim = first_simulation(&m).clone();
    assert_eq!(sim.max_steps, 2000);
    let err = simulate::simulate(&m, &sim, &Settings::default()).unwrap_err();
    match &err {
        simulate::SimError::Integration {
            failure: drivec::ode::Failure::TooManySteps { t, steps, h },
            ..
        } => {
            assert_eq!(*steps, 2000);
            assert!(*t > 0.0 && *t < 1e-6, "{t}");
            assert!(*h < 1e-10, "{h}");
        }
        other => panic!("{other:?}"),
    }
    let message = err.to_string();
    assert!(message.contains("`max_steps`"), "{message}");
    assert!(simulate::hint(&err).contains("raise `max_steps`"));
}

/// A start whose derivative the Newton matrix cannot give (Lm = 1e30 H beside Ls: singular to
/// rounding, so an infinite slope) fails at the start with its time, found by the property
/// test in tests/simulate_no_panic.rs: it used to take a NaN first step and report t = NaN.
#[test]
fn a_start_without_a_finite_slope_fails_at_the_start() {
    let text = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let lm = "design Lm = 0.014335558887631342 H";
    assert!(text.contains(lm));
    let m = model(&text.replace(lm, "design Lm = 1e30 H"));
    let sim = first_simulation(&m).clone();
    let err = simulate::simulate(&m, &sim, &Settings::default()).unwrap_err();
    let simulate::SimError::Integration { failure, .. } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(failure.t(), sim.start, "{failure:?}");
    assert!(!err.to_string().contains("NaN"), "{err}");
}

/// The motor's equations in a stationary frame (sinusoidal voltages) and in the synchronous
/// frame (constant voltages) give the same torques and speeds.
#[test]
fn stationary_and_synchronous_frames_agree() {
    let text = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let stationary = text.replace("pole_pairs = 2", "pole_pairs = 2, frame = stationary");
    assert_ne!(text, stationary);
    let run = |t: &str| {
        let m = model(t);
        let mut sim = first_simulation(&m).clone();
        sim.until = 0.5;
        let tight = Settings {
            rtol: Some(1e-10),
            atol: Some(1e-12),
            sensitivities: Sensitivities::Off,
        };
        simulate::simulate(&m, &sim, &tight).unwrap()
    };
    let (a, b) = (run(&text), run(&stationary));
    common::assert_runs_agree(&a, &b, 1e-6);
}

/// Without damping, load or supply, a spinning two-inertia drive keeps its energy
/// (kinetic plus elastic) while it oscillates, up to the integrator's own dissipation, which
/// falls with the tolerance.
#[test]
fn undamped_two_inertia_drive_conserves_energy() {
    let text = "drive d {
        rigid a { inertia = 2 kg*m^2 }
        rigid b { inertia = 5 kg*m^2 }
        spring s: a -- b { torsion = 1e5 N*m/rad }
        motor m: single_cage { pole_pairs = 2, Rs = 0.171 ohm, Ls = 1.46 mH, Lm = 54.6 mH,
            Rr = 0.164 ohm, Lr = 1.46 mH, rotor = a
            supply { voltage = 400 V, frequency = 50 Hz, connection = star, switch_on = 100 s } }
    }";
    let m = model(text);
    let sys = assemble::assemble(&m, m.dofs).unwrap();
    let energy = |c: &Coupled, y: &[f64]| {
        let (q, v) = (&y[c.ne..c.ne + c.n], &y[c.ne + c.n..]);
        0.5 * sys.m.quadratic(v) + 0.5 * sys.k.quadratic(q)
    };
    for rtol in [1e-6, 1e-9] {
        // Rotor a at 100 rad/s, b at rest: they exchange energy at sqrt(k (1/2 + 1/5)) rad/s.
        let (c, y) = integrate(
            &m,
            |c| {
                let mut y = vec![0.0; c.ne + 2 * c.n];
                y[c.ne + c.n] = 100.0;
                y
            },
            2.0,
            rtol,
        );
        let e0 = 0.5 * 2.0 * 100.0f64.powi(2);
        let e = energy(&c, &y);
        eprintln!(
            "rtol {rtol}: energy drift {:.1e} over 2 s (70 periods)",
            (e - e0).abs() / e0
        );
        // BDF damps oscillations a little each step: the drift is dissipation (energy only
        // falls) and shrinks with the tolerance.
        assert!(
            e <= e0 * (1.0 + 1e-12),
            "rtol {rtol}: energy grew: {e} vs {e0}"
        );
        assert!((e - e0).abs() < 1e4 * rtol * e0, "rtol {rtol}: {e} vs {e0}");
        // The momentum is exact for any integrator of this linear system.
        let momentum = 2.0 * y[c.ne + c.n] + 5.0 * y[c.ne + c.n + 1];
        assert!((momentum - 200.0).abs() < 1e-9 * 200.0);
    }
}

/// The solver's statistics on the peers' N = 8 start, without and with three sensitivities,
/// pinned: a change in the integrator's behaviour shows here first. `BLESS=1` rewrites the
/// snapshot after a deliberate change.
#[test]
fn solver_statistics_are_pinned() {
    let m = model(&std::fs::read_to_string("examples/chain_8.drive").unwrap());
    let sim = first_simulation(&m).clone();
    let mut text = String::new();
    for sens in [vec![], sim.vary.clone()] {
        let settings = Settings {
            sensitivities: Sensitivities::To(sens.clone()),
            ..Settings::default()
        };
        let run = simulate::simulate(&m, &sim, &settings).unwrap();
        let st = run.stats;
        // Every accepted step has one largest error: the state's or a sensitivity's.
        assert_eq!(run.leading_errors.len(), 1 + sens.len());
        assert_eq!(run.leading_errors.iter().sum::<usize>(), st.steps);
        text.push_str(&format!(
            "{} sensitivities: {} steps, {} rejected, {} Newton failures, {} right-hand sides, {} factorizations, {} solves; largest error of a step (state, sensitivities): {:?}\n",
            sens.len(),
            st.steps,
            st.rejected_steps,
            st.newton_failures,
            st.rhs_evaluations,
            st.factorizations,
            st.solves,
            run.leading_errors
        ));
    }
    let path = "tests/snapshots/chain_8_stats.txt";
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(path, &text).unwrap();
    }
    let want = std::fs::read_to_string(path).unwrap_or_default();
    assert_eq!(text, want, "solver statistics changed (BLESS=1 to accept)");
}

/// At rtol 1e-10 the round-off of elastic forces formed from absolute angles (hundreds of
/// radians turned, micro-radians of twist) sits near the tolerances: the integrator must
/// still reach the end, without Newton failing step after step. Before the round-off floors
/// the N = 8 run with its sensitivities collapsed its step size at t = 1.03 s, and the N = 64
/// run without them took 855k steps, failing Newton at 716k of them.
#[test]
fn tight_tolerances_reach_the_end() {
    let tight = |sens: Vec<DesignId>| Settings {
        sensitivities: Sensitivities::To(sens),
        rtol: Some(1e-10),
        atol: Some(1e-12),
    };
    let m8 = model(&std::fs::read_to_string("examples/chain_8.drive").unwrap());
    let sim8 = first_simulation(&m8).clone();
    let m64 = model(&drivec::generate::chain(64));
    let sim64 = first_simulation(&m64).clone();
    for (m, sim, sens) in [(&m8, &sim8, sim8.vary.clone()), (&m64, &sim64, vec![])] {
        let run = simulate::simulate(m, sim, &tight(sens.clone())).unwrap();
        let st = run.stats;
        eprintln!("rtol 1e-10, {} sensitivities: {st:?}", sens.len());
        assert!(st.steps < 100_000, "{st:?}");
        assert!(st.newton_failures * 100 < st.steps, "{st:?}");
    }
}

/// A planetary stage driven by a motor on the sun, in the planar DOF set, where the planets'
/// positions turn with the carrier (K, C and M depend on the carrier angle). One planet, so
/// that the sun and carrier bearings carry the rotating mesh forces (a balanced set would
/// cancel them): sensitivities to a mesh stiffness, the planet mass, a bearing stiffness and
/// the motor's Lm against extrapolated central differences of whole runs.
#[test]
fn planetary_sensitivities_match_central_differences() {
    planetary_against_differences(
        "planar",
        "speed(c), torque(m), force(bs, y), force(bc, z)",
        40,
    );
}

/// The same stage in the torsional DOF set, where nothing turns with the carrier and the
/// planetary part is assembled once with the rest (the planet bearing does not enter).
#[test]
fn torsional_planetary_sensitivities_match_central_differences() {
    planetary_against_differences("torsional", "speed(c), torque(m), speed(s)", 60);
}

fn planetary_against_differences(dofs: &str, outputs: &str, at_least: usize) {
    let drive = |b: &[f64]| {
        format!(
            "design ks = {} N/m in 1e8 N/m .. 1e10 N/m
design mp = {} kg in 1 kg .. 20 kg
design kb = {} N/m in 1e8 N/m .. 1e10 N/m
design Lm = {} mH in 20 mH .. 100 mH
drive d {{
    dofs = {dofs}
    rigid s {{ inertia = 0.05 kg*m^2, mass = 8 kg }}
    rigid c {{ inertia = 0.9 kg*m^2, mass = 30 kg }}
    bearing bs on s {{ radial = 5e8 N/m }}
    bearing bc on c {{ radial = 8e8 N/m }}
    planetary p {{
        sun on s {{ teeth = 24 }}
        ring fixed {{ teeth = 84 }}
        planets 1 {{ teeth = 30, mass = mp, inertia = 0.08 kg*m^2, bearing = kb }}
        carrier on c
        module = 6 mm, pressure_angle = 20 deg, mesh_stiffness = ks, mesh_damping = 1e3 N*s/m
    }}
    load l on c {{ fan = 800 N*m at 30 rad/s }}
    motor m: single_cage {{ pole_pairs = 2, Rs = 0.171 ohm, Ls = 1.46 mH, Lm = Lm,
        Rr = 0.164 ohm, Lr = 1.46 mH, rotor = s
        supply {{ voltage = 400 V, frequency = 50 Hz, connection = star }} }}
    damping rayleigh {{ alpha = 0 1/s, beta = 2e-5 s }}
}}
simulate run {{ until = 0.15 s, grid = 5 ms, outputs = [{outputs}] }}",
            b[0], b[1], b[2], b[3]
        )
    };
    let nominal = [1e9, 5.0, 1e9, 54.6];
    let m = model(&drive(&nominal));
    let sim = first_simulation(&m).clone();
    let ids: Vec<DesignId> = (0..4).map(DesignId).collect();
    let settings = |sens: Vec<DesignId>| Settings {
        rtol: Some(1e-10),
        atol: Some(1e-9),
        sensitivities: Sensitivities::To(sens),
    };
    let run = simulate::simulate(&m, &sim, &settings(ids)).unwrap();
    eprintln!("{dofs} planetary: {:?}", run.stats);
    let h = 1e-3;
    let (mut worst, mut compared) = (0.0f64, 0);
    for k in 0..4 {
        let at = |f: f64| {
            let mut b = nominal;
            b[k] *= f;
            simulate::simulate(&model(&drive(&b)), &sim, &settings(vec![])).unwrap()
        };
        let runs: Vec<_> = [1.0 + h, 1.0 - h, 1.0 + 2.0 * h, 1.0 - 2.0 * h]
            .iter()
            .map(|f| at(*f))
            .collect();
        let b = m.designs[k].nominal;
        for (o, series) in run.outputs.iter().enumerate() {
            let scale = series.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for j in (2..series.values.len()).step_by(2) {
                let v = |r: usize| runs[r].outputs[o].values[j];
                let fd = (4.0 * (v(0) - v(1)) / (2.0 * h) - (v(2) - v(3)) / (4.0 * h)) / 3.0;
                let exact = series.sensitivities[k][j] * b;
                let err = (exact - fd).abs() / scale;
                assert!(
                    err < 1e-4,
                    "{} d/d{} at t = {}: {exact} vs {fd} ({err:.1e} of the scale)",
                    series.label,
                    m.designs[k].name,
                    run.times[j]
                );
                worst = worst.max(err);
                compared += usize::from(fd.abs() > 1e-3 * scale);
            }
        }
    }
    eprintln!(
        "{dofs} planetary sensitivities: largest deviation {worst:.1e} of the scale, {compared} compared"
    );
    assert!(compared > at_least, "{compared}");
}

/// The exact Newton matrix `B(y) + (dB/dy) z - c df/dy` against central differences of
/// `B(y) z - c f(t, y)`, at a state where the motor runs, the gears are loaded and the
/// carrier has turned: the electromechanical cross terms, the carrier-angle terms and two
/// loads on one node.
#[test]
fn newton_matrix_matches_differences_of_the_residual() {
    use drivec::ode::{Mass, NewtonSystem, Rhs};
    let planetary = "drive d {
    dofs = planar
    rigid s { inertia = 0.05 kg*m^2, mass = 8 kg }
    rigid c { inertia = 0.9 kg*m^2, mass = 30 kg }
    bearing bs on s { radial = 5e8 N/m }
    bearing bc on c { radial = 8e8 N/m }
    planetary p {
        sun on s { teeth = 24 }
        ring fixed { teeth = 84 }
        planets 2 { teeth = 30, mass = 5 kg, inertia = 0.08 kg*m^2, bearing = 1e9 N/m }
        carrier on c
        module = 6 mm, pressure_angle = 20 deg, mesh_stiffness = 1e9 N/m, mesh_damping = 1e3 N*s/m
    }
    load l on c { fan = 800 N*m at 30 rad/s }
    // A second load on the same node: the Jacobian's one entry holds both.
    load l2 on c { torque = 100 N*m, fan = 300 N*m at 25 rad/s }
    motor m: single_cage { pole_pairs = 2, Rs = 0.171 ohm, Ls = 1.46 mH, Lm = 54.6 mH,
        Rr = 0.164 ohm, Lr = 1.46 mH, rotor = s
        supply { voltage = 400 V, frequency = 50 Hz, connection = star } }
    damping rayleigh { alpha = 0.3 1/s, beta = 2e-5 s }
}";
    for text in [
        std::fs::read_to_string("examples/chain_8.drive").unwrap(),
        planetary.to_string(),
    ] {
        let m = model(&text);
        let sys = assemble::assemble(&m, m.dofs).unwrap();
        let mut c = Coupled::new(&m, &sys, vec![], 1e-6, 1e-8).unwrap();
        let len = c.len();
        // A state with everything moving: currents, twists, speeds, a turned carrier.
        let y: Vec<f64> = (0..len)
            .map(|i| 0.37 + 0.61 * ((i as f64) * 1.7).sin())
            .collect();
        let mut y = y;
        y[..c.ne].iter_mut().for_each(|v| *v *= 300.0);
        y[c.ne..c.ne + c.n].iter_mut().for_each(|v| *v *= 1e-4);
        if let Some(cr) = &c.carriers_coordinates() {
            for &k in cr {
                y[c.ne + k] = 0.8;
            }
        }
        let z: Vec<f64> = (0..len).map(|i| 0.2 * ((i as f64) * 0.9).cos()).collect();
        let (t, cc) = (0.1, 3e-4);
        // G(y) = B(y) (z + y - y0) - c f(t, y) has the Newton matrix as its derivative at y0.
        let y0 = y.clone();
        let residual = |c: &mut Coupled, y: &[f64]| {
            let (mut f, mut b) = (vec![0.0; len], vec![0.0; len]);
            c.rhs(t, y, &mut f);
            let w: Vec<f64> = (0..len).map(|i| z[i] + y[i] - y0[i]).collect();
            c.mass(y, &w, &mut b);
            b.iter()
                .zip(&f)
                .map(|(b, f)| b - cc * f)
                .collect::<Vec<f64>>()
        };
        c.linearize(t, &y, &z, cc);
        let x: Vec<f64> = (0..len).map(|i| ((i as f64) * 2.3).cos()).collect();
        let mut nx = vec![0.0; len];
        c.exact_mul(&x, &mut nx);
        // Step relative to each component's size.
        let hs: Vec<f64> = y.iter().map(|v| 1e-6 * v.abs().max(1e-6)).collect();
        let mut yp = y.clone();
        let mut ym = y.clone();
        for i in 0..len {
            yp[i] += hs[i] * x[i];
            ym[i] -= hs[i] * x[i];
        }
        // Differences along the scaled direction: compare with N (h x).
        let (rp, rm) = (residual(&mut c, &yp), residual(&mut c, &ym));
        let hx: Vec<f64> = x.iter().zip(&hs).map(|(x, h)| x * h).collect();
        let mut nhx = vec![0.0; len];
        c.exact_mul(&hx, &mut nhx);
        let scale = nhx.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..len {
            let fd = (rp[i] - rm[i]) / 2.0;
            assert!(
                (nhx[i] - fd).abs() < 1e-6 * scale,
                "row {i}: {} vs {fd} (scale {scale})",
                nhx[i]
            );
        }
        // The factored (reduced) matrix solves the same system.
        c.factor(t, &y, &z, cc).unwrap();
        let mut back = nx.clone();
        c.solve(&mut back);
        for (a, b) in back.iter().zip(&x) {
            assert!((a - b).abs() < 1e-8 * b.abs().max(1.0), "solve: {a} vs {b}");
        }
    }
}

/// With sensitivities, a model whose border (currents and the coordinates they touch) is at
/// most half its unknowns takes the bordered solve, from the 18 unknowns of chain(8) up, whose
/// interior goes to the band LU when it is narrow: the torsional chain's is tridiagonal, and a
/// planar chain (lateral springs, masses and the mesh's line of action) gives a wider band; a
/// turning planetary stage puts its coordinates in the border. At two states with the same
/// `c`, the second reusing the interior's factorization, the solve inverts the exact Newton
/// matrix.
#[test]
fn bordered_solve_inverts_the_newton_matrix() {
    use drivec::ode::{NewtonSystem, Rhs};
    let planar: String = drivec::generate::chain(30)
        .lines()
        .map(|l| {
            let l = l.replace("dofs = torsional", "dofs = planar");
            if l.starts_with("    rigid ") {
                l.replace(" }", ", mass = 40 kg }")
            } else if l.starts_with("    spring ") {
                l.replace(" }", ", radial = 3e8 N/m }")
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let small = drivec::generate::chain(8);
    // The planar paper study: its planetary stage turns with the carrier, so all the stage's
    // coordinates join the border (27 of 170 unknowns).
    let study = planar_paper_study();
    for text in [small, drivec::generate::chain(64), planar, study] {
        let m = model(&text);
        let sys = assemble::assemble(&m, m.dofs).unwrap();
        let sens = (0..m.designs.len()).map(DesignId).collect();
        let mut c = Coupled::new(&m, &sys, sens, 1e-6, 1e-8).unwrap();
        let len = c.len();
        let z: Vec<f64> = (0..len).map(|i| 0.2 * ((i as f64) * 0.9).cos()).collect();
        let x: Vec<f64> = (0..len).map(|i| ((i as f64) * 2.3).cos()).collect();
        let (t, cc) = (0.1, 3e-4);
        for phase in [0.0, 0.5] {
            // Currents, twists and speeds all moving, and differently at the second state.
            let mut y: Vec<f64> = (0..len)
                .map(|i| 0.37 + 0.61 * ((i as f64) * 1.7 + phase).sin())
                .collect();
            y[..c.ne].iter_mut().for_each(|v| *v *= 300.0);
            y[c.ne..c.ne + c.n].iter_mut().for_each(|v| *v *= 1e-4);
            c.linearize(t, &y, &z, cc);
            let mut nx = vec![0.0; len];
            c.exact_mul(&x, &mut nx);
            c.factor(t, &y, &z, cc).unwrap();
            assert!(
                c.bordered_in_use(),
                "{len} unknowns: not the bordered solve"
            );
            c.solve(&mut nx);
            let worst = nx
                .iter()
                .zip(&x)
                .fold(0.0f64, |w, (a, b)| w.max((a - b).abs()));
            eprintln!("bordered solve, {len} unknowns: largest error {worst:.1e}");
            assert!(worst < 1e-9);
        }
    }
}
