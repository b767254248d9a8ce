//! Rigid meshes (`stiffness = rigid`): the constraint `w . q = 0` eliminated by `q = T q_r`.
//! Against closed forms of geared torsional systems (Friswell, Penny, Garvey & Lees, *Dynamics
//! of Rotating Machines*, 2010, geared systems: a rigid gear pair refers the inertias and
//! stiffnesses of one side to the other by the square of the speed ratio), against the limit
//! of an ever stiffer elastic mesh, and every derivative through the constraint against
//! central differences of elaborating and assembling again.

mod common;
use common::{dense, model};

use drivec::assemble::{self, Coordinate};
use drivec::modal;
use drivec::model::*;
use std::f64::consts::PI;

fn elastic(m: &Model, set: DofSet, count: usize) -> Vec<f64> {
    modal::modes(m, set, count)
        .unwrap()
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.frequency)
        .collect()
}

fn hz(lambda: f64) -> f64 {
    lambda.sqrt() / (2.0 * PI)
}

/// `J1 -- k -- pinion (Jp) =rigid= wheel (J2)`: one elastic mode,
/// `omega^2 = k (1/J1 + 1/(Jp + J2 / n^2))` with `n = r2 / r1` the speed ratio, the wheel's
/// inertia referred to the pinion's side (Friswell et al. 2010, geared systems).
fn pair(z1: u32, z2: u32, kind: &str, (j1, jp, j2, k): (f64, f64, f64, f64)) -> String {
    format!(
        "drive pair {{
    rigid j1 {{ inertia = {j1} kg*m^2 }}
    rigid pinion {{ inertia = {jp} kg*m^2 }}
    spring s1: j1 -- pinion {{ torsion = {k} N*m/rad }}
    gear z1 on pinion {{ teeth = {z1}, module = 5 mm, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = {j2} kg*m^2 }}
    gear z2 on wheel {{ teeth = {z2}, module = 5 mm }}
    mesh m12: z1 -- z2 {{ stiffness = rigid, kind = {kind} }}
}}
modes free {{ count = 2 }}
"
    )
}

#[test]
fn a_rigid_pair_refers_the_wheel_by_the_ratio_squared() {
    let mut compared = 0;
    for (z1, z2, kind) in [
        (20, 60, "external"),
        (31, 17, "external"),
        (25, 25, "external"),
        (18, 90, "internal"),
    ] {
        for values in [(2.0, 0.1, 30.0, 1e5), (0.3, 0.02, 4.0, 2.5e6)] {
            let m = model(&pair(z1, z2, kind, values));
            let (j1, jp, j2, k) = values;
            let n = f64::from(z2) / f64::from(z1);
            let want = hz(k * (1.0 / j1 + 1.0 / (jp + j2 / (n * n))));
            let sys = assemble::assemble(&m, DofSet::Torsional).unwrap();
            assert_eq!(sys.len(), 2, "one coordinate eliminated");
            let ms = modal::modes(&m, DofSet::Torsional, 2).unwrap();
            assert_eq!(ms.rigid_body_modes, 1, "the pair turns as one body");
            let got = ms.modes[1].frequency;
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{z1}:{z2} {kind}: {got} Hz, closed form {want} Hz"
            );
            // The shapes are over the kept coordinates; `T v` gives every node's: the wheel
            // turns by the ratio, opposite ways for an external pair.
            assert_eq!(ms.dofs.len(), 2);
            let e = sys
                .expansion
                .as_ref()
                .expect("an expansion with a rigid mesh");
            let at = |name: &str| {
                let node = m.node_by_name(name).unwrap();
                e.full.dofs.iter().position(|d| d.0 == node).unwrap()
            };
            let sense = if kind == "external" { -1.0 } else { 1.0 };
            for mode in &ms.modes {
                let full = e.expand(&mode.shape);
                let (p, w) = (full[at("pinion")], full[at("wheel")]);
                assert!((w - sense * p / n).abs() <= 1e-12 * p.abs(), "{w} vs {p}");
            }
            // Turning as one body, the wheel holds J2 / n^2 of the inertia seen at the pinion.
            let wheel = m.node_by_name("wheel").unwrap();
            let share = ms.modes[0]
                .kinetic_energy
                .iter()
                .find(|x| x.0 == wheel)
                .unwrap()
                .1;
            let referred = j2 / (n * n);
            let want_share = referred / (j1 + jp + referred);
            assert!(
                (share - want_share).abs() <= 1e-12,
                "{share} vs {want_share}"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 8);
}

/// `J1 -- k1 -- pinion =rigid= wheel -- k2 -- J3`, referred to the motor side: inertias
/// `J1`, `Je = Jp + Jw / n^2`, `J3 / n^2` on springs `k1` and `k2 / n^2`. The free chain's
/// elastic eigenvalues are the roots of the 2x2 problem's characteristic polynomial
/// `lambda^2 - lambda (k1 (1/J1 + 1/Je) + k2' (1/Je + 1/J3')) + k1 k2' (J1 + Je + J3') /
/// (J1 Je J3') = 0` (Friswell et al. 2010, geared systems; the three-inertia chain of any
/// vibrations text).
#[test]
fn a_geared_three_inertia_chain_matches_its_two_by_two_eigenproblem() {
    let mut compared = 0;
    for (z1, z2) in [(20u32, 60u32), (40, 23), (17, 85)] {
        let (j1, jp, jw, j3, k1, k2) = (1.5, 0.05, 0.8, 40.0, 3e5, 8e6);
        let text = format!(
            "drive chain {{
    rigid j1 {{ inertia = {j1} kg*m^2 }}
    rigid pinion {{ inertia = {jp} kg*m^2 }}
    spring k1: j1 -- pinion {{ torsion = {k1} N*m/rad }}
    gear z1 on pinion {{ teeth = {z1}, module = 4 mm, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = {jw} kg*m^2 }}
    gear z2 on wheel {{ teeth = {z2}, module = 4 mm }}
    mesh m12: z1 -- z2 {{ stiffness = rigid }}
    rigid j3 {{ inertia = {j3} kg*m^2 }}
    spring k2: wheel -- j3 {{ torsion = {k2} N*m/rad }}
}}
"
        );
        let n = f64::from(z2) / f64::from(z1);
        let (je, j3r, k2r) = (jp + jw / (n * n), j3 / (n * n), k2 / (n * n));
        let b = k1 * (1.0 / j1 + 1.0 / je) + k2r * (1.0 / je + 1.0 / j3r);
        let c = k1 * k2r * (j1 + je + j3r) / (j1 * je * j3r);
        let root = (b * b - 4.0 * c).sqrt();
        let want = [hz((b - root) / 2.0), hz((b + root) / 2.0)];
        let got = elastic(&model(&text), DofSet::Torsional, 3);
        assert_eq!(got.len(), 2);
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-10 * w,
                "{z1}:{z2}: {g} Hz against {w} Hz"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 6);
}

/// A drive of two stages and bearings, planar when asked: the second stage's mesh is
/// `stiffness` (rigid or a value).
fn two_stages(stiffness: &str, dofs: &str) -> String {
    format!(
        "import materials.steel
drive stages {{
    dofs = {dofs}
    rigid motor {{ inertia = 1.2 kg*m^2, mass = 150 kg, position = (0 m, 0 m, 0 m) }}
    rigid p1 {{ inertia = 0.04 kg*m^2, mass = 12 kg, position = (0.3 m, 0 m, 0 m) }}
    shaft s1: motor -- p1 {{ length = 0.3 m, diameter = 70 mm, material = steel }}
    bearing b1 on p1 {{ radial = 5e8 N/m }}
    bearing b0 on motor {{ radial = 5e8 N/m }}
    gear z1 on p1 {{ teeth = 21, module = 6 mm, pressure_angle = 20 deg }}
    rigid w1 {{ inertia = 1.1 kg*m^2, mass = 90 kg, position = (0.3 m, 0.3255 m, 0 m) }}
    gear z2 on w1 {{ teeth = 87, module = 6 mm }}
    bearing b2 on w1 {{ radial = 8e8 N/m }}
    mesh m12: z1 -- z2 {{ stiffness = {stiffness} }}
    rigid out {{ inertia = 60 kg*m^2, mass = 400 kg, position = (0.9 m, 0.3255 m, 0 m) }}
    shaft s2: w1 -- out {{ length = 0.6 m, diameter = 110 mm, material = steel }}
    bearing b3 on out {{ radial = 8e8 N/m }}
}}
"
    )
}

/// The rigid model is the limit of a stiff one: as the mesh stiffness grows by decades the
/// stiff model's frequencies approach the rigid model's, each decade about ten times closer
/// (the error of a penalty goes as 1/k), until the stiff one's own rounding.
#[test]
fn a_stiffening_mesh_tends_to_the_rigid_one() {
    let mut compared = 0;
    for (set, dofs) in [(DofSet::Torsional, "torsional"), (DofSet::Planar, "planar")] {
        let count = if set == DofSet::Torsional { 4 } else { 8 };
        let rigid = elastic(&model(&two_stages("rigid", dofs)), set, count);
        assert!(!rigid.is_empty());
        let mut last = f64::INFINITY;
        let mut previous: Vec<f64> = Vec::new();
        for k in [1e9, 1e10, 1e11, 1e12] {
            let stiff = elastic(
                &model(&two_stages(&format!("{k:e} N/m"), dofs)),
                set,
                count + 1,
            );
            // Richardson on the 1/k error: (10 f(10 k) - f(k)) / 9 leaves the 1/k^2 term.
            for ((r, s), p) in rigid.iter().zip(&stiff).zip(&previous) {
                let limit = (10.0 * s - p) / 9.0;
                assert!(
                    (limit - r).abs() <= (s - r).abs() / 10.0 + 1e-9 * r,
                    "{dofs} k = {k:e}: extrapolated {limit} Hz, stiff {s} Hz, rigid {r} Hz"
                );
                compared += 1;
            }
            previous = stiff.clone();
            // The stiff model has one mode more, the mesh's own, far above.
            let err = (rigid.iter().zip(&stiff))
                .map(|(r, s)| (r - s).abs() / r)
                .fold(0.0f64, f64::max);
            eprintln!("{dofs}: k = {k:e} N/m, largest relative difference {err:.3e}");
            assert!(
                err < last / 5.0 || err < 1e-9,
                "{dofs} k = {k:e}: {err} after {last}"
            );
            last = err;
            compared += rigid.len();
        }
        assert!(last < 1e-4, "{dofs}: {last} at 1e12 N/m");
    }
    assert!(compared >= 8, "{compared}");
}

/// Every design variable a rigid mesh's `T` depends on (radius, pressure angle, helix, the
/// line of centres, the axial offset) and one it does not (an inertia): dM/db, dK/db, dC/db of
/// the reduced system, and of an eliminated coordinate's coefficients, against central
/// differences, in every DOF set.
fn designed(b: &[f64]) -> String {
    format!(
        "import materials.steel
design r = {} m in 0.05 m .. 0.2 m
design alpha = {} deg in 15 deg .. 25 deg
design helix = {} deg in 5 deg .. 30 deg
design gamma = {} deg in 0 deg .. 90 deg
design off = {} m in 0 m .. 0.1 m
design J = {} kg*m^2 in 1 kg*m^2 .. 10 kg*m^2
drive d {{
    rigid a {{ inertia = J, mass = 50 kg, inertia_y = 2 kg*m^2, inertia_z = 2 kg*m^2 }}
    rigid b {{ inertia = 3 kg*m^2, mass = 80 kg, inertia_y = 4 kg*m^2, inertia_z = 4 kg*m^2 }}
    rigid e {{ inertia = 1 kg*m^2, mass = 40 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
    node f {{}}
    spring s: e -- a {{ torsion = 2e5 N*m/rad, radial = 1e8 N/m, axial = 1e8 N/m, tilt = 5e6 N*m/rad }}
    bearing ba on a {{ radial = 2e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    bearing bb on b {{ radial = 2e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    shaft sh: b -- f {{ length = 0.8 m, diameter = 80 mm, material = steel, elements = 2 }}
    bearing bf on f {{ radial = 1e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    bearing be on e {{ radial = 1e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    gear z1 on a {{ radius = r, pressure_angle = alpha, helix = helix, offset = off }}
    gear z2 on b {{ radius = 0.3 m }}
    mesh m: z1 -- z2 {{ stiffness = rigid, angle = gamma }}
    damping rayleigh {{ alpha = 0.5 1/s, beta = 2e-4 s }}
}}
modes free {{ count = 4, dofs = spatial }}",
        b[0], b[1], b[2], b[3], b[4], b[5]
    )
}

const NOMINAL: [f64; 6] = [0.1, 20.0, 12.0, 30.0, 0.04, 5.0];

/// In SI: degrees become radians.
fn step_si(d: usize, h: f64) -> f64 {
    if (1..=3).contains(&d) {
        h.to_radians()
    } else {
        h
    }
}

#[test]
fn derivatives_through_the_constraint_match_central_differences() {
    let m0 = model(&designed(&NOMINAL));
    let mut moved = vec![0usize; NOMINAL.len()];
    let mut compared = 0;
    for set in DofSet::ALL {
        let sys = assemble::assemble(&m0, set).unwrap();
        assert_eq!(sys.dofs.eliminated().len(), 1, "{set:?}");
        let n = sys.len();
        for d in 0..NOMINAL.len() {
            let h = NOMINAL[d] * 1e-6;
            let at = |f: f64| {
                let mut b = NOMINAL;
                b[d] += f * h;
                assemble::assemble(&model(&designed(&b)), set).unwrap()
            };
            let (sp, sm) = (at(1.0), at(-1.0));
            assert_eq!(sp.len(), n, "the same coordinate is eliminated");
            let hsi = step_si(d, h);
            for (name, exact, p, q) in [
                ("M", &sys.dm[d], &sp.m, &sm.m),
                ("K", &sys.dk[d], &sp.k, &sm.k),
                ("C", &sys.dc[d], &sp.c, &sm.c),
            ] {
                let (ex, dp, dq) = (dense(n, exact), dense(n, p), dense(n, q));
                let scale = dp.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
                for i in 0..n {
                    for j in 0..n {
                        let fd = (dp[i][j] - dq[i][j]) / (2.0 * hsi);
                        moved[d] += usize::from(fd.abs() > 1e4 * f64::EPSILON * scale / hsi);
                        let tol =
                            1e-6 * (fd.abs() + ex[i][j].abs()) + 100.0 * f64::EPSILON * scale / hsi;
                        assert!(
                            (ex[i][j] - fd).abs() <= tol,
                            "{set:?} d{name}/d(design {d}) [{i},{j}]: exact {} vs fd {fd}",
                            ex[i][j]
                        );
                        compared += 1;
                    }
                }
            }
            // The eliminated coordinate's coefficients: dT/db.
            let e = &sys.dofs.eliminated()[0];
            let terms = |s: &assemble::System| match s.dofs.coordinate(e.node, e.axis) {
                Some(Coordinate::Combination(t)) => t,
                other => panic!("{other:?}"),
            };
            let (tp, tm) = (terms(&sp), terms(&sm));
            for (k, (j, c)) in e.terms.iter().enumerate() {
                let value =
                    |t: &[(usize, Param)]| t.iter().find(|x| x.0 == *j).map_or(0.0, |x| x.1.value);
                let fd = (value(&tp) - value(&tm)) / (2.0 * hsi);
                let exact = c.derivative(DesignId(d));
                assert!(
                    (exact - fd).abs() <= 1e-6 * (fd.abs() + exact.abs()) + 1e-9,
                    "{set:?} dT/d(design {d}) term {k}: {exact} vs {fd}"
                );
                compared += 1;
            }
        }
    }
    eprintln!("entries each design variable moves: {moved:?}; {compared} compared");
    // The inertia J moves M only through the kept coordinate; every geometric variable moves
    // the reduced matrices through T.
    assert!(moved.iter().all(|&m| m > 0), "{moved:?}");
}

/// Four equal external gears in a ring: the fourth constraint repeats the other three (the
/// loop's ratios close) and is dropped, leaving one coordinate for the four nodes.
#[test]
fn a_loop_of_rigid_meshes_that_closes_leaves_one_rotation() {
    let gears: String = (1..=4)
        .map(|i| {
            format!(
                "rigid n{i} {{ inertia = {i} kg*m^2 }}\n gear z{i} on n{i} {{ teeth = 30, module = 4 mm, pressure_angle = 20 deg }}\n"
            )
        })
        .collect();
    let text = format!(
        "drive ring {{
    {gears}
    mesh m12: z1 -- z2 {{ stiffness = rigid }}
    mesh m23: z2 -- z3 {{ stiffness = rigid }}
    mesh m34: z3 -- z4 {{ stiffness = rigid }}
    mesh m41: z4 -- z1 {{ stiffness = rigid }}
    rigid tail {{ inertia = 2 kg*m^2 }}
    spring s: n1 -- tail {{ torsion = 1e5 N*m/rad }}
}}
"
    );
    let m = model(&text);
    let sys = assemble::assemble(&m, DofSet::Torsional).unwrap();
    assert_eq!(sys.dofs.eliminated().len(), 3);
    assert_eq!(sys.len(), 2);
    // The four gears turn as one inertia of 1 + 2 + 3 + 4 kg*m^2 against the tail.
    let want = hz(1e5 * (1.0 / 10.0 + 1.0 / 2.0));
    let got = elastic(&m, DofSet::Torsional, 2);
    assert_eq!(got.len(), 1);
    assert!(
        (got[0] - want).abs() <= 1e-12 * want,
        "{} vs {want}",
        got[0]
    );
}

/// Two rigid stages on a compound shaft (`z2` and `z3` on one node), so the second
/// constraint meets a coordinate the first eliminated: `J0 -- k -- a =rigid= b =rigid= c`
/// turns as one inertia `Ja + Jb / n1^2 + Jc / (n1 n2)^2` against `J0` (Friswell et al.
/// 2010, geared systems: each stage refers the inertias beyond it by its ratio squared).
#[test]
fn two_rigid_stages_refer_the_output_by_the_product_of_the_ratios() {
    let mut compared = 0;
    for (z1, z2, z3, z4) in [
        (20u32, 60u32, 17u32, 85u32),
        (40, 23, 31, 19),
        (25, 75, 90, 30),
    ] {
        let (j0, ja, jb, jc, k) = (1.5, 0.05, 0.8, 40.0, 3e5);
        let text = format!(
            "drive two {{
    rigid j0 {{ inertia = {j0} kg*m^2 }}
    rigid a {{ inertia = {ja} kg*m^2 }}
    spring s: j0 -- a {{ torsion = {k} N*m/rad }}
    gear z1 on a {{ teeth = {z1}, module = 4 mm, pressure_angle = 20 deg }}
    rigid b {{ inertia = {jb} kg*m^2 }}
    gear z2 on b {{ teeth = {z2}, module = 4 mm }}
    gear z3 on b {{ teeth = {z3}, module = 5 mm, pressure_angle = 20 deg }}
    rigid c {{ inertia = {jc} kg*m^2 }}
    gear z4 on c {{ teeth = {z4}, module = 5 mm }}
    mesh m12: z1 -- z2 {{ stiffness = rigid }}
    mesh m34: z3 -- z4 {{ stiffness = rigid }}
}}
"
        );
        let m = model(&text);
        let sys = assemble::assemble(&m, DofSet::Torsional).unwrap();
        assert_eq!((sys.len(), sys.dofs.eliminated().len()), (2, 2));
        let (n1, n2) = (f64::from(z2) / f64::from(z1), f64::from(z4) / f64::from(z3));
        let je = ja + jb / (n1 * n1) + jc / (n1 * n2).powi(2);
        let want = hz(k * (1.0 / j0 + 1.0 / je));
        let got = elastic(&m, DofSet::Torsional, 2);
        assert!((got[0] - want).abs() <= 1e-12 * want, "{got:?} vs {want}");
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// The modes' eigenvalue sensitivities through `T`: d lambda / d(pinion radius) and
/// d lambda / d(wheel inertia) of a rigid pair against central differences of the
/// frequencies, in the torsional and planar sets.
#[test]
fn eigenvalue_sensitivities_through_a_rigid_mesh_match_central_differences() {
    let text = |r: f64, j: f64| {
        format!(
            "import materials.steel
design r1 = {r} m in 0.02 m .. 0.2 m
design J2 = {j} kg*m^2 in 1 kg*m^2 .. 100 kg*m^2
drive d {{
    rigid j1 {{ inertia = 2 kg*m^2, mass = 80 kg, position = (0 m, 0 m, 0 m) }}
    bearing b1 on j1 {{ radial = 2e8 N/m }}
    rigid pinion {{ inertia = 0.1 kg*m^2, mass = 10 kg, position = (0.5 m, 0 m, 0 m) }}
    bearing bp on pinion {{ radial = 3e8 N/m }}
    spring s1: j1 -- pinion {{ torsion = 1e5 N*m/rad, radial = 1e7 N/m }}
    gear z1 on pinion {{ radius = r1, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = J2, mass = 60 kg }}
    bearing bw on wheel {{ radial = 3e8 N/m }}
    gear z2 on wheel {{ radius = 0.25 m }}
    mesh m12: z1 -- z2 {{ stiffness = rigid, angle = 90 deg }}
}}
"
        )
    };
    let (r, j) = (0.07, 30.0);
    let mut compared = 0;
    for set in [DofSet::Torsional, DofSet::Planar] {
        let modes = |r: f64, j: f64| modal::modes(&model(&text(r, j)), set, 6).unwrap();
        let base = modes(r, j);
        for (d, step) in [(0usize, r * 1e-5), (1, j * 1e-5)] {
            let at = |f: f64| {
                let (rr, jj) = if d == 0 {
                    (r + f * step, j)
                } else {
                    (r, j + f * step)
                };
                modes(rr, jj)
            };
            let (p, q) = (at(1.0), at(-1.0));
            for (k, mode) in base.modes.iter().enumerate().filter(|(_, m)| !m.rigid_body) {
                let fd = (p.modes[k].lambda - q.modes[k].lambda) / (2.0 * step);
                let exact = mode
                    .sensitivities
                    .iter()
                    .find(|x| x.0 == DesignId(d))
                    .unwrap()
                    .1;
                assert!(
                    (exact - fd).abs() <= 1e-5 * fd.abs().max(1e-6 * mode.lambda / step),
                    "{set:?} mode {} d lambda/d(design {d}): {exact} vs {fd}",
                    k + 1
                );
                compared += usize::from(fd.abs() > 1e-3 * mode.lambda);
            }
        }
    }
    eprintln!("{compared} significant eigenvalue sensitivities compared");
    assert!(compared >= 4, "{compared}");
}

/// A pinion without inertia of its own, as a `node`, rigidly meshed to a wheel: in the
/// torsional set the two turn as one coordinate with the wheel's inertia, so the closed form
/// of the rigid pair holds with `J_p = 0`; asked for the planar set, its translations have no
/// mass, and E0409 says so.
#[test]
fn a_massless_pinion_needs_no_inertia_of_its_own_when_rigidly_meshed() {
    let text = |dofs: &str| {
        format!(
            "drive pair {{
    dofs = {dofs}
    rigid j1 {{ inertia = 2 kg*m^2, mass = 40 kg }}
    node pinion {{}}
    spring s1: j1 -- pinion {{ torsion = 1e5 N*m/rad }}
    gear z1 on pinion {{ teeth = 20, module = 5 mm, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = 30 kg*m^2, mass = 300 kg }}
    gear z2 on wheel {{ teeth = 60, module = 5 mm }}
    mesh m12: z1 -- z2 {{ stiffness = rigid }}
}}
modes free {{ count = 2 }}
"
        )
    };
    let m = model(&text("torsional"));
    let (j1, j2, k, n): (f64, f64, f64, f64) = (2.0, 30.0, 1e5, 3.0);
    let want = hz(k * (1.0 / j1 + n * n / j2));
    let got = elastic(&m, DofSet::Torsional, 2);
    assert_eq!(got.len(), 1);
    assert!(
        (got[0] - want).abs() <= 1e-12 * want,
        "{} vs {want}",
        got[0]
    );
    let (_, checked) = common::check_text(&text("planar"));
    let codes: Vec<&str> = checked.diagnostics.iter().map(|d| d.code).collect();
    assert!(codes.contains(&"E0409"), "{codes:?}");
}
