//! Transients through rigid meshes: the reduced system integrates, outputs of eliminated
//! coordinates come from `q = T q_r`, sensitivities through `T` match central differences of
//! whole runs, a stiff elastic mesh's run approaches the rigid one's, and what cannot be
//! simulated is refused with its code.

mod common;
use common::{first_simulation, model};

use drivec::model::*;
use drivec::simulate::{self, Sensitivities, Settings};

/// A motor, a coupling, a rigid 30 mm : `z_out` pair, an output shaft and a fan: the wheel's
/// rotation is eliminated (the larger |w|, no motor or load on it), so `speed(wheel)` and
/// `torque(out)` are read through `T`, and `z_out` moves `T`.
fn geared(mesh: &str) -> String {
    format!(
        "design k_c = 12e3 N*m/rad in 50 % .. 200 %
design z_out = 60e-3 m in 80 % .. 120 %
drive geared {{
    rigid rotor {{ inertia = 0.19 kg*m^2 }}
    rigid pinion {{ inertia = 0.01 kg*m^2 }}
    spring coupling: rotor -- pinion {{ torsion = k_c, damping = 7.5 N*m*s/rad }}
    gear z1 on pinion {{ radius = 30 mm, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = 0.5 kg*m^2 }}
    gear z2 on wheel {{ radius = z_out }}
    mesh m12: z1 -- z2 {{ {mesh} }}
    rigid impeller {{ inertia = 10 kg*m^2 }}
    spring out: wheel -- impeller {{ torsion = 40 kN*m/rad, damping = 20 N*m*s/rad }}
    motor m1: single_cage {{
        pole_pairs = 2
        Rs = 171 mohm, Ls = 1.46 mH
        Lm = 54.6 mH
        Rr = 171 mohm, Lr = 1.46 mH
        rotor = rotor
        frame = synchronous
        supply {{ voltage = 400 V, frequency = 50 Hz, connection = star, switch_on = 0 s }}
    }}
    load fan_torque on impeller {{ fan = 280 N*m at 730 rpm }}
    damping rayleigh {{ alpha = 0 1/s, beta = 1e-4 s }}
}}
simulate startup {{
    until = 0.3 s
    grid = 5 ms
    outputs = [torque(coupling), torque(out), speed(rotor), speed(pinion), speed(wheel), angle(wheel), torque(m1)]
    vary k_c, z_out
}}
"
    )
}

#[test]
fn an_eliminated_wheel_turns_by_the_ratio() {
    let m = model(&geared("stiffness = rigid"));
    let sys = drivec::assemble::assemble(&m, DofSet::Torsional).unwrap();
    let wheel = m.node_by_name("wheel").unwrap();
    assert_eq!(sys.dofs.eliminated().len(), 1);
    assert_eq!(sys.dofs.eliminated()[0].node, wheel);
    let run = simulate::simulate(&m, first_simulation(&m), &Settings::default()).unwrap();
    let series = |label: &str| {
        let s = run.outputs.iter().find(|s| s.label == label).unwrap();
        s.values.clone()
    };
    let (pinion, wheel) = (series("speed(pinion)"), series("speed(wheel)"));
    let mut compared = 0;
    for (p, w) in pinion.iter().zip(&wheel) {
        // An external pair of radii 30 mm and 60 mm: the wheel turns back at half speed.
        assert!(
            (w + 0.5 * p).abs() <= 1e-12 * p.abs().max(1.0),
            "{w} vs {p}"
        );
        compared += usize::from(p.abs() > 1.0);
    }
    assert!(compared > 10, "{compared}");
}

/// Sensitivities of every output, those of the eliminated wheel included, to the coupling's
/// stiffness and to the wheel's radius (which moves `T`) against extrapolated central
/// differences of whole runs.
#[test]
fn sensitivities_through_a_rigid_mesh_match_central_differences() {
    let text = geared("stiffness = rigid");
    let m = model(&text);
    let sim = first_simulation(&m).clone();
    let (worst, compared) = common::trajectory_differences(&text, &sim, &["k_c", "z_out"]);
    eprintln!("rigid mesh: largest deviation {worst:.2e} of the scales, {compared} compared");
}

/// The rigid run is the limit of stiff ones: a mesh of 1e9 N/m and one of 1e10 N/m, the
/// second ten times closer (the penalty's error goes as 1/k).
#[test]
fn a_stiff_mesh_run_approaches_the_rigid_run() {
    let tight = Settings {
        rtol: Some(1e-9),
        atol: Some(1e-11),
        sensitivities: Sensitivities::Off,
    };
    let run = |mesh: &str| {
        let m = model(&geared(mesh));
        simulate::simulate(&m, first_simulation(&m), &tight).unwrap()
    };
    let rigid = run("stiffness = rigid");
    let mut errors = Vec::new();
    for k in ["1e9 N/m", "1e10 N/m"] {
        let stiff = run(&format!("stiffness = {k}"));
        assert_eq!(stiff.times, rigid.times);
        let mut worst = 0.0f64;
        for (r, s) in rigid.outputs.iter().zip(&stiff.outputs) {
            assert_eq!(r.label, s.label);
            let scale = r.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (a, b) in r.values.iter().zip(&s.values) {
                worst = worst.max((a - b).abs() / scale);
            }
        }
        eprintln!("mesh {k}: outputs differ by {worst:.2e} of their peaks");
        errors.push(worst);
    }
    assert_eq!(errors.len(), 2);
    assert!(errors[1] < errors[0] / 4.0, "{errors:?}");
    assert!(errors[1] < 1e-2, "{errors:?}");
}

/// A motor on one gear and the load on the other: both rotations are needed, so the
/// simulation is refused (E0462) while the modes are computed.
#[test]
fn a_rigid_mesh_between_a_motor_and_a_load_is_refused_with_its_code() {
    let text = geared("stiffness = rigid")
        .replace("rotor = rotor", "rotor = pinion")
        .replace("load fan_torque on impeller", "load fan_torque on wheel");
    let m = model(&text);
    let e = simulate::simulate(&m, first_simulation(&m), &Settings::default()).unwrap_err();
    assert_eq!(e.code(), "E0462", "{e}");
    assert!(e.to_string().contains("m12"), "{e}");
    assert!(drivec::modal::modes(&m, DofSet::Torsional, 3).is_ok());
}

/// The force of a rigid mesh is its constraint's, which this version does not compute.
#[test]
fn a_rigid_mesh_force_is_refused_with_its_code() {
    let text = geared("stiffness = rigid").replace("torque(m1)]", "torque(m1), force(m12)]");
    let m = model(&text);
    let e = simulate::simulate(&m, first_simulation(&m), &Settings::default()).unwrap_err();
    assert_eq!(e.code(), "E0501", "{e}");
    assert!(e.to_string().contains("rigid mesh `m12`"), "{e}");
}

/// The planar set: the constraint ties the gears' lateral motion along the line of action as
/// well as their rotations, so the bearings carry the mesh's reaction. Sensitivities of
/// torques, speeds (the eliminated wheel's too) and bearing forces to the coupling and the
/// wheel's radius against extrapolated central differences of whole runs.
#[test]
fn planar_sensitivities_through_a_rigid_mesh_match_central_differences() {
    let text = std::fs::read_to_string("tests/data/rigid_planar.drive").unwrap();
    let m = model(&text);
    let sys = drivec::assemble::assemble(&m, DofSet::Planar).unwrap();
    assert_eq!(sys.dofs.eliminated().len(), 1);
    assert_eq!(sys.dofs.eliminated()[0].axis, Axis::Torsion);
    let sim = first_simulation(&m).clone();
    assert_eq!(sim.dofs, DofSet::Planar);
    let (worst, compared) = common::trajectory_differences(&text, &sim, &["k_c", "z_out"]);
    eprintln!("planar rigid mesh: largest deviation {worst:.2e}, {compared} compared");
}

/// From the steady operating point: the drive turns as one body through the reduced
/// system's rigid-body rotation (the wheel back at half the pinion's speed), stays there,
/// and the sensitivities of the steady start through `T` match central differences.
#[test]
fn a_steady_start_through_a_rigid_mesh_stays_steady() {
    let text = geared("stiffness = rigid")
        .replace("until = 0.3 s", "until = 0.1 s, initial = steady")
        .replace("grid = 5 ms", "grid = 1 ms");
    let m = model(&text);
    let run = simulate::simulate(&m, first_simulation(&m), &Settings::default()).unwrap();
    let series = |label: &str| {
        &run.outputs
            .iter()
            .find(|s| s.label == label)
            .unwrap()
            .values
    };
    let (rotor, wheel) = (series("speed(rotor)"), series("speed(wheel)"));
    let mut compared = 0;
    for (r, w) in rotor.iter().zip(wheel) {
        assert!(
            (r - rotor[0]).abs() <= 1e-6 * rotor[0],
            "{r} vs {}",
            rotor[0]
        );
        assert!((w + 0.5 * r).abs() <= 1e-6 * r, "{w} vs {r}");
        compared += 1;
    }
    assert!(
        compared > 10 && rotor[0] > 100.0,
        "{compared}, {}",
        rotor[0]
    );
    let sim = first_simulation(&m).clone();
    let (worst, n) = common::trajectory_differences(&text, &sim, &["k_c", "z_out"]);
    eprintln!("steady start: largest deviation {worst:.2e}, {n} compared");
}
