//! The load vector's design derivatives against central differences of re-elaboration.

mod common;

use common::model;
use drivec::assemble::{loads::Loads, DofMap};
use drivec::model::*;

fn drive(b: &[f64]) -> String {
    format!(
        "design tn = {} N*m in 1 N*m .. 1e5 N*m
design wn = {} rad/s in 1 rad/s .. 1e3 rad/s
design t2 = {} N*m in 1 N*m .. 1e5 N*m
design up = {} in 0 .. 1
drive d {{
    rigid a {{ inertia = 2 kg*m^2 }}
    rigid b {{ inertia = 5 kg*m^2 }}
    spring s: a -- b {{ torsion = 1e5 N*m/rad }}
    load l on b {{
        torque = 50 N*m
        fan = tn at wn
        table = [(0 rad/s, 0 N*m), (20 rad/s, t2), (40 rad/s, 900 N*m)]
        step = [up at 0.5 s, +20 N*m at 0.8 s]
        direction = positive
    }}
}}",
        b[0], b[1], b[2], b[3]
    )
}

#[test]
fn load_design_derivatives_match_central_differences() {
    let nominal = [800.0, 30.0, 400.0, 0.3];
    let m = model(&drive(&nominal));
    let dofs = DofMap::new(&m, DofSet::Torsional);
    let loads = Loads::new(&m, &dofs).unwrap();
    let eval = |m: &Model, t: f64, v: &[f64]| {
        let l = Loads::new(m, &DofMap::new(m, DofSet::Torsional)).unwrap();
        let (mut q, mut dq) = (vec![0.0; 2], vec![0.0; 2]);
        l.add(t, v, &mut q, &mut dq);
        q[1]
    };
    // Each design is one of the load's parameters (the fan's two, a table point, a step).
    assert!((0..nominal.len()).all(|d| loads.depends_on(DesignId(d))));
    let mut compared = 0;
    for (t, w) in [(0.2, 12.0), (0.6, 27.0), (0.9, -4.0)] {
        let v = [0.0, w];
        for d in 0..nominal.len() {
            let mut exact = vec![0.0; 2];
            loads.add_design(t, &v, DesignId(d), &mut exact);
            let h = 1e-5 * nominal[d];
            let (mut bp, mut bm) = (nominal, nominal);
            bp[d] += h;
            bm[d] -= h;
            let fd =
                (eval(&model(&drive(&bp)), t, &v) - eval(&model(&drive(&bm)), t, &v)) / (2.0 * h);
            assert!(
                (exact[1] - fd).abs() < 1e-6 * fd.abs().max(1e-3),
                "t = {t}, w = {w}, design {d}: {} vs {fd}",
                exact[1]
            );
            compared += usize::from(fd.abs() > 1e-3);
        }
    }
    assert!(compared >= 8, "{compared} nonzero derivatives compared");
    assert_eq!(loads.events(), vec![0.5, 0.8]);
}

/// Two loads on one node share its coordinate: their design derivatives add there, each
/// counted once.
#[test]
fn two_loads_on_one_node_add_their_derivatives() {
    let drive = |tn: f64, t2: f64| {
        format!(
            "design tn = {tn} N*m in 1 N*m .. 1e5 N*m
design t2 = {t2} N*m in 1 N*m .. 1e5 N*m
drive d {{
    rigid a {{ inertia = 2 kg*m^2 }}
    rigid b {{ inertia = 5 kg*m^2 }}
    spring s: a -- b {{ torsion = 1e5 N*m/rad }}
    load fan on b {{ fan = tn at 30 rad/s, direction = positive }}
    load brake on b {{ torque = t2, direction = positive }}
}}"
        )
    };
    let torque = |m: &Model, v: &[f64]| {
        let l = Loads::new(m, &DofMap::new(m, DofSet::Torsional)).unwrap();
        let (mut q, mut dq) = (vec![0.0; 2], vec![0.0; 2]);
        l.add(0.1, v, &mut q, &mut dq);
        q[1]
    };
    let (tn, t2) = (800.0, 300.0);
    let m = model(&drive(tn, t2));
    let loads = Loads::new(&m, &DofMap::new(&m, DofSet::Torsional)).unwrap();
    assert_eq!(loads.dofs(), &[1]);
    let v = [0.0, 21.0];
    for (d, h) in [(0, 1e-3 * tn), (1, 1e-3 * t2)] {
        let mut exact = vec![0.0; 2];
        loads.add_design(0.1, &v, DesignId(d), &mut exact);
        let (p, q) = match d {
            0 => (model(&drive(tn + h, t2)), model(&drive(tn - h, t2))),
            _ => (model(&drive(tn, t2 + h)), model(&drive(tn, t2 - h))),
        };
        let fd = (torque(&p, &v) - torque(&q, &v)) / (2.0 * h);
        assert!(fd.abs() > 0.1, "design {d}: {fd}");
        assert!(
            (exact[1] - fd).abs() < 1e-8 * fd.abs(),
            "design {d}: {} vs {fd}",
            exact[1]
        );
    }
}

/// A design that no load uses gives no load derivative: the sensitivities skip the loads for
/// it (simulate::coupled), so `depends_on` must say no for it and yes for the load's.
#[test]
fn loads_depend_only_on_their_designs() {
    let m = model(
        "design tn = 800 N*m in 1 N*m .. 1e5 N*m
design k = 1e5 N*m/rad in 1e4 N*m/rad .. 1e6 N*m/rad
drive d {
    rigid a { inertia = 2 kg*m^2 }
    rigid b { inertia = 5 kg*m^2 }
    spring s: a -- b { torsion = k }
    load fan on b { fan = tn at 30 rad/s }
}",
    );
    let loads = Loads::new(&m, &DofMap::new(&m, DofSet::Torsional)).unwrap();
    assert!(loads.depends_on(DesignId(0)));
    assert!(!loads.depends_on(DesignId(1)));
}
