//! The elaborated model: SI values, resolved references, design-variable bindings and their
//! exact derivatives (checked against central finite differences of the elaboration itself).

mod common;
use common::{check_text, model};

use drivec::model::*;

const TWO_INERTIA: &str = r#"
import materials.steel
design k = 2e5 N*m/rad in 1e5 N*m/rad .. 6e5 N*m/rad
design Lm = 14.3 mH in 80 % .. 120 %
const r = 0.1 m
drive d {
    rigid a { inertia = 5 kg*m^2 }
    rigid b { inertia = 0.5 * 10 kg * r^2 }
    spring s: a -- b { torsion = 2 * k, damping = 40 N*m*s/rad }
    motor m1: single_cage {
        pole_pairs = 2
        Rs = 12.9 mohm, Ls = 0.369 mH, Lm = Lm, Rr = 0.1 ohm, Lr = 0.4 mH
        rotor = a
        supply { voltage = 690 V, frequency = 50 Hz, connection = star }
    }
    load l on b { fan = 2 kN*m at 1480 rpm }
}
simulate run { until = 2 s, outputs = [torque(s), speed(a), torque(m1), current(m1)] ; vary k }
"#;

#[test]
fn values_are_in_si() {
    let m = model(TWO_INERTIA);
    assert_eq!(m.nodes.len(), 2);
    assert!((m.rigids[1].inertia.value - 0.05).abs() < 1e-15);
    let mo = &m.motors[0];
    assert!((mo.rs.value - 0.0129).abs() < 1e-15);
    assert!((mo.ls.value - 0.369e-3).abs() < 1e-18);
    assert_eq!(mo.supply.connection, Connection::Star);
    assert_eq!(mo.rotor, NodeId(0));
    let fan = m.loads[0].fan.as_ref().unwrap();
    assert!((fan.speed.value - 1480.0 * 2.0 * std::f64::consts::PI / 60.0).abs() < 1e-12);
    assert!((fan.torque.value - 2000.0).abs() < 1e-12);
    assert_eq!(
        m.springs[0].stiffness[Axis::Torsion.index()]
            .as_ref()
            .unwrap()
            .value,
        4e5
    );
}

#[test]
fn design_variables_bind_parameters_with_exact_derivatives() {
    let m = model(TWO_INERTIA);
    assert_eq!(m.designs.len(), 2);
    let k = &m.designs[0];
    assert_eq!(k.bindings.len(), 1);
    assert_eq!(k.bindings[0].parameter, "s.torsion");
    assert_eq!(k.bindings[0].derivative, 2.0);
    let lm = &m.designs[1];
    assert!((lm.lower - 0.8 * 14.3e-3).abs() < 1e-15 && (lm.upper - 1.2 * 14.3e-3).abs() < 1e-15);
    assert_eq!(lm.bindings[0].parameter, "m1.Lm");
    let sim = match &m.analyses[0] {
        Analysis::Simulate(s) => s,
        _ => unreachable!(),
    };
    assert_eq!(sim.vary, vec![DesignId(0)]);
    assert_eq!(sim.outputs.len(), 4);
    assert_eq!(sim.outputs[0].label, "torque(s)");
}

/// A parameter that depends nonlinearly on a design variable: the derivative the elaborator
/// reports matches a central difference of re-elaborating with a shifted nominal.
#[test]
fn nonlinear_binding_matches_finite_differences() {
    let src = |b: f64| {
        format!(
            r#"
design beta = {b} deg in 0 deg .. 30 deg
design mn = 8 mm in 5 mm .. 10 mm
drive d {{
    rigid a {{ inertia = 1 kg*m^2 }}
    rigid b {{ inertia = 2 kg*m^2 }}
    gear z1 on a {{ teeth = 23, module = mn, pressure_angle = 20 deg, helix = beta }}
    gear z2 on b {{ teeth = 97, module = mn }}
    mesh m: z1 -- z2 {{ stiffness = 1e9 N/m * cos(beta)^2 }}
    rigid c {{ inertia = sqrt(mn / 1 m) * 1 kg*m^2 }}
    spring s: b -- c {{ torsion = 1e6 N*m/rad }}
}}
modes f {{ count = 2 }}
"#
        )
    };
    let b0 = 12.0;
    let m = model(&src(b0));
    let r1 = &m.gears[0].radius;
    let k = &m.meshes[0].stiffness;
    let h = 1e-4;
    let mp = model(&src(b0 + h));
    let mm = model(&src(b0 - h));
    let dbeta = (h).to_radians() * 2.0;
    let fd_r = (mp.gears[0].radius.value - mm.gears[0].radius.value) / dbeta;
    let fd_k = (mp.meshes[0].stiffness.value - mm.meshes[0].stiffness.value) / dbeta;
    let d = DesignId(0);
    assert!(
        (r1.derivative(d) - fd_r).abs() < 1e-7 * fd_r.abs(),
        "{} vs {fd_r}",
        r1.derivative(d)
    );
    assert!(
        (k.derivative(d) - fd_k).abs() < 1e-6 * fd_k.abs(),
        "{} vs {fd_k}",
        k.derivative(d)
    );
    // d r1 / d mn = z / (2 cos beta)
    let expect = 23.0 / (2.0 * b0.to_radians().cos());
    assert!((r1.derivative(DesignId(1)) - expect).abs() < 1e-12);
    // The wheel takes the pair's helix from the pinion: its radius depends on beta too.
    let fd_r2 = (mp.gears[1].radius.value - mm.gears[1].radius.value) / dbeta;
    let r2 = &m.gears[1].radius;
    assert!((r2.value - 97.0 * 8e-3 / (2.0 * b0.to_radians().cos())).abs() < 1e-12);
    assert!((r2.derivative(d) - fd_r2).abs() < 1e-7 * fd_r2.abs());
    let c = &m.rigids[2].inertia;
    let expect = 0.5 / (8e-3f64).sqrt();
    assert!((c.derivative(DesignId(1)) - expect).abs() < 1e-9);
}

#[test]
fn shafts_generate_interior_nodes_and_planetary_sets_planets() {
    let m = model(
        r#"
import materials.steel
drive d {
    rigid a { inertia = 1 kg*m^2 }
    rigid b { inertia = 1 kg*m^2 }
    rigid c { inertia = 3 kg*m^2 }
    shaft s: a -- b { length = 1 m, diameter = 100 mm, material = steel, elements = 4 }
    planetary p {
        sun on b { teeth = 19 }
        ring fixed { teeth = 71 }
        planets 3 { teeth = 26, mass = 10 kg, inertia = 0.2 kg*m^2, bearing = 2e9 N/m }
        carrier on c
        module = 10 mm, pressure_angle = 20 deg, mesh_stiffness = 1e9 N/m
    }
    motor m: single_cage {
        pole_pairs = 2, Rs = 0.1 ohm, Ls = 1 mH, Lm = 30 mH, Rr = 0.1 ohm, Lr = 1 mH
        rotor = a
        supply { voltage = 400 V, frequency = 50 Hz, connection = delta }
    }
    load l on c { torque = 1 kN*m }
}
modes f { count = 3 }
"#,
    );
    assert_eq!(m.shafts[0].nodes.len(), 5);
    assert_eq!(m.nodes[m.shafts[0].nodes[1].0].name, "s[1]");
    assert_eq!(m.planetaries[0].planets.len(), 3);
    assert!(
        (m.planetaries[0].planets[1].angle.value - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-15
    );
    assert!((m.planetaries[0].sun_radius.value - 0.095).abs() < 1e-15);
    assert!((m.shafts[0].material.e.value - 210e9).abs() < 1.0);
    // With the ring fixed, the carrier turns with the sun; the load brakes against it.
    assert_eq!(m.loads[0].direction, Sense::Positive);
}

#[test]
fn external_meshes_reverse_the_sense_of_turning() {
    let m = model(
        r#"
drive d {
    rigid a { inertia = 1 kg*m^2 }
    rigid b { inertia = 2 kg*m^2 }
    gear z1 on a { radius = 0.1 m, pressure_angle = 20 deg }
    gear z2 on b { radius = 0.3 m }
    mesh m: z1 -- z2 { stiffness = 1e9 N/m }
    motor mo: single_cage {
        pole_pairs = 2, Rs = 0.1 ohm, Ls = 1 mH, Lm = 30 mH, Rr = 0.1 ohm, Lr = 1 mH
        rotor = a
        supply { voltage = 400 V, frequency = 50 Hz, connection = star }
    }
    load l on b { torque = 100 N*m, step = +30 % at 1 s }
}
simulate s { until = 2 s }
"#,
    );
    assert_eq!(m.nodes[0].direction, Sense::Positive);
    assert_eq!(m.nodes[1].direction, Sense::Negative);
    assert_eq!(m.loads[0].direction, Sense::Negative);
    assert!(
        matches!(&m.loads[0].steps[0], LoadStep::Relative { change, .. } if (change.value - 0.3).abs() < 1e-15)
    );
}

#[test]
fn a_doc_comment_after_a_property_is_not_a_division() {
    let m = model("drive d {\n dofs = torsional\n /// the rotor\n rigid r { inertia = 1 kg*m^2 }\n}\nmodes f { count = 1 }\n");
    assert_eq!(m.rigids.len(), 1);
}

#[test]
fn elaboration_is_deterministic() {
    let a = serde_json::to_string(&model(TWO_INERTIA)).unwrap();
    for _ in 0..5 {
        assert_eq!(a, serde_json::to_string(&model(TWO_INERTIA)).unwrap());
    }
}

#[test]
fn every_error_is_reported_not_only_the_first() {
    let (_, c) = check_text(
        "drive d {\n rigid a { inertia = -1 kg*m^2 }\n rigid b { inertia = 1 kg }\n spring s: a -- c { torsion = 1 N/m }\n}\n",
    );
    let codes: Vec<&str> = c
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect();
    assert!(codes.contains(&"E0401"), "{codes:?}");
    assert!(codes.contains(&"E0301"), "{codes:?}");
    assert!(codes.contains(&"E0201"), "{codes:?}");
    assert!(c.model.is_none());
}

#[test]
fn generated_nodes_can_be_named() {
    let m = model(
        r#"
import materials.steel
import motors.sc15_400v
drive conveyor {
    rigid rotor { inertia = 0.1 kg*m^2 }
    rigid drum { inertia = 2.5 kg*m^2 }
    shaft line: rotor -- drum { length = 1.2 m, diameter = 60 mm, material = steel, elements = 4 }
    bearing b on line[2] { radial = 1e9 N/m }
    motor m1: sc15_400v { rotor = rotor }
    load belt on drum { torque = 90 N*m }
}
simulate startup { until = 3 s, outputs = [torque(line, 1), speed(line[2])] }
"#,
    );
    let mid = m.node_by_name("line[2]").unwrap();
    assert_eq!(m.springs[0].a, mid);
    let Analysis::Simulate(s) = &m.analyses[0] else {
        unreachable!()
    };
    assert_eq!(s.outputs[1].quantity, Quantity::Speed(mid));
    assert_eq!(
        s.outputs[0].quantity,
        Quantity::ShaftTorque {
            shaft: ShaftId(0),
            element: 1
        }
    );
    // Motor types supply the circuit; the delta connection is kept for the assembly's mapping.
    assert_eq!(m.motors[0].supply.connection, Connection::Delta);
}
