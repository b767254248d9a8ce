//! Assembly and modes against closed forms, and every matrix derivative against central
//! finite differences of the whole elaboration and assembly.

mod common;
use common::{dense, model};

use drivec::assemble::{self, Entries};
use drivec::modal;
use drivec::model::*;
use std::f64::consts::PI;

fn freqs(m: &Model, set: DofSet, count: usize) -> Vec<f64> {
    modal::modes(m, set, count)
        .unwrap()
        .modes
        .iter()
        .map(|m| m.frequency)
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-12)
}

#[test]
fn two_inertias() {
    let m = model(
        "drive d { rigid a { inertia = 5 kg*m^2 } rigid b { inertia = 0.8 kg*m^2 }
         spring s: a -- b { torsion = 2e5 N*m/rad } }",
    );
    let ms = modal::modes(&m, DofSet::Torsional, 2).unwrap();
    assert!(ms.modes[0].rigid_body && ms.modes[0].frequency == 0.0);
    let w2: f64 = 2e5 * (1.0 / 5.0 + 1.0 / 0.8);
    assert!(close(ms.modes[1].frequency, w2.sqrt() / (2.0 * PI), 1e-12));
    // All strain energy is in the one spring; kinetic shares add up to one.
    assert!(close(ms.modes[1].strain_energy[0].1, 1.0, 1e-12));
    let ke: f64 = ms.modes[1].kinetic_energy.iter().map(|x| x.1).sum();
    assert!(close(ke, 1.0, 1e-12));
}

#[test]
fn free_free_chain_matches_its_closed_form() {
    let n = 12;
    let mut text = String::from("drive d {\n");
    for i in 0..n {
        text.push_str(&format!("rigid n{i} {{ inertia = 2 kg*m^2 }}\n"));
    }
    for i in 1..n {
        text.push_str(&format!(
            "spring s{i}: n{} -- n{i} {{ torsion = 3e4 N*m/rad }}\n",
            i - 1
        ));
    }
    text.push('}');
    let f = freqs(&model(&text), DofSet::Torsional, n);
    for (j, fj) in f.iter().enumerate() {
        let lambda = 4.0 * 3e4 / 2.0 * (j as f64 * PI / (2.0 * n as f64)).sin().powi(2);
        assert!(
            close(*fj, lambda.sqrt() / (2.0 * PI), 1e-9),
            "mode {j}: {fj}"
        );
    }
}

/// Torsional gear pair: w^2 = k_z (rb1^2 / J1 + rb2^2 / J2), rb = r cos(alpha) cos(beta).
#[test]
fn gear_pair_torsional() {
    for (beta, turning) in [(0.0, "left"), (15.0, "right")] {
        let m = model(&format!(
            "drive d {{ rigid a {{ inertia = 0.4 kg*m^2 }} rigid b {{ inertia = 6 kg*m^2 }}
             gear z1 on a {{ radius = 0.1 m, pressure_angle = 20 deg, helix = {beta} deg }}
             gear z2 on b {{ radius = 0.35 m }}
             mesh m: z1 -- z2 {{ stiffness = 1.2e9 N/m, turning = {turning} }} }}"
        ));
        let f = freqs(&m, DofSet::Torsional, 2);
        let c = (20f64.to_radians()).cos() * f64::to_radians(beta).cos();
        let w2 = 1.2e9 * ((0.1 * c).powi(2) / 0.4 + (0.35 * c).powi(2) / 6.0);
        assert!(
            close(f[1], w2.sqrt() / (2.0 * PI), 1e-10),
            "{} vs {}",
            f[1],
            w2.sqrt() / (2.0 * PI)
        );
    }
}

/// The lateral-torsional pair on bearings: 6 coordinates (y, z, torsion per gear). The
/// stiffness is built here independently, from the paper's (5.7) in its own coordinate order.
#[test]
fn lateral_torsional_gear_pair() {
    let (alpha, ri, rj, kz, kb) = (20f64.to_radians(), 0.08, 0.24, 8e8, 3e8);
    let (mi, mj, ji, jj): (f64, f64, f64, f64) = (12.0, 60.0, 0.05, 1.9);
    let m = model(&format!(
        "drive d {{ rigid a {{ inertia = {ji} kg*m^2, mass = {mi} kg, position = (0 m, 0 m, 0 m) }}
         rigid b {{ inertia = {jj} kg*m^2, mass = {mj} kg, position = (0 m, {} m, 0 m) }}
         bearing ba on a {{ radial = {kb} N/m }} bearing bb on b {{ radial = {kb} N/m }}
         gear z1 on a {{ radius = {ri} m, pressure_angle = 20 deg }} gear z2 on b {{ radius = {rj} m }}
         mesh m: z1 -- z2 {{ stiffness = {kz} N/m }} }}",
        ri + rj
    ));
    let f = freqs(&m, DofSet::Planar, 6);
    // Line of centres along +y: the tangent's angle gamma is 90 deg.
    let gamma = PI / 2.0;
    let (sa, ca, sg, cg) = (alpha.sin(), alpha.cos(), gamma.sin(), gamma.cos());
    // (5.7) for beta = 0, u_o = 0, restricted to [v, w, phi].
    let di = [sa * sg + ca * cg, -sa * cg + ca * sg, ri * ca];
    let dj = [sa * sg + ca * cg, -sa * cg + ca * sg, -rj * ca];
    let v = [di[0], di[1], di[2], -dj[0], -dj[1], -dj[2]];
    let mut k = [[0.0; 6]; 6];
    for a in 0..6 {
        for b in 0..6 {
            k[a][b] = kz * v[a] * v[b];
        }
    }
    for d in [0, 1, 3, 4] {
        k[d][d] += kb;
    }
    let mass: [f64; 6] = [mi, mi, ji, mj, mj, jj];
    // Eigenvalues of M^-1/2 K M^-1/2 by Jacobi rotations.
    let mut a = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            a[i][j] = k[i][j] / (mass[i] * mass[j]).sqrt();
        }
    }
    let mut expected = jacobi(a);
    expected.sort_by(f64::total_cmp);
    // The drivec order is per node [y, z, torsion]; eigenvalues do not depend on order.
    let top = expected.iter().fold(0.0f64, |a, l| a.max(*l));
    for (fi, l) in f.iter().zip(&expected) {
        if *l < 1e-9 * top {
            assert_eq!(
                *fi, 0.0,
                "the pair turns freely on its bearings: a rigid-body mode"
            );
            continue;
        }
        assert!(
            close(*fi, l.max(0.0).sqrt() / (2.0 * PI), 1e-9),
            "{fi} vs {}",
            l.sqrt() / (2.0 * PI)
        );
    }
}

// Index loops read as the textbook rotation they implement.
#[allow(clippy::needless_range_loop)]
fn jacobi(mut a: [[f64; 6]; 6]) -> Vec<f64> {
    for _ in 0..100 {
        for p in 0..6 {
            for q in p + 1..6 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let th = 0.5 * (2.0 * a[p][q]).atan2(a[q][q] - a[p][p]);
                let (c, s) = (th.cos(), th.sin());
                for k in 0..6 {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..6 {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..6).map(|i| a[i][i]).collect()
}

fn beam_model(elements: usize, clamped: bool) -> Model {
    let ground = if clamped {
        "spring clamp: a -- ground { axial = 1e12 N/m, radial = 1e12 N/m, torsion = 1e12 N*m/rad, tilt = 1e12 N*m/rad }"
    } else {
        ""
    };
    model(&format!(
        "import materials.steel
         drive d {{ node a {{}} node b {{}}
         shaft s: a -- b {{ length = 1.5 m, diameter = 60 mm, material = steel, elements = {elements} }}
         {ground} }}"
    ))
}

/// Euler-Bernoulli bending frequencies: f = (beta L)^2 / (2 pi) sqrt(E I / (rho A L^4)).
#[test]
fn beams_converge_to_euler_bernoulli() {
    let (e, rho, d, l): (f64, f64, f64, f64) = (210e9, 7850.0, 0.06, 1.5);
    let (a, i) = (PI / 4.0 * d * d, PI / 64.0 * d.powi(4));
    let f = |bl: f64| bl * bl / (2.0 * PI) * (e * i / (rho * a * l.powi(4))).sqrt();
    let mut last_err = f64::INFINITY;
    for n in [1, 2, 4, 8] {
        // Cantilever: first bending mode, double (y and z).
        let fr = freqs(&beam_model(n, true), DofSet::Spatial, 2);
        let err = (fr[0] - f(1.875_104_068_711_961)).abs() / f(1.875_104_068_711_961);
        // The stiff clamp conditions the problem (about 1e7): pairs agree to its round-off.
        assert!(close(fr[0], fr[1], 1e-5), "bending modes come in pairs");
        assert!(
            err < last_err || err < 1e-5,
            "converges: n = {n}, error {err}"
        );
        last_err = err;
    }
    assert!(last_err < 1e-5, "cantilever error {last_err}");
    // Free-free: six rigid-body modes, then the first bending pair at beta L = 4.730.
    let ms = modal::modes(&beam_model(16, false), DofSet::Spatial, 8).unwrap();
    assert_eq!(ms.modes.iter().filter(|m| m.rigid_body).count(), 6);
    assert!(
        close(ms.modes[6].frequency, f(4.730_040_744_862_704), 1e-4),
        "{}",
        ms.modes[6].frequency
    );
}

/// In the torsional set a shaft is exactly the torsional element GJ/L with consistent inertia.
#[test]
fn shaft_reduces_to_the_torsional_element() {
    let m = beam_model(1, false);
    let sys = assemble::assemble(&m, DofSet::Torsional).unwrap();
    let (g, rho, d, l): (f64, f64, f64, f64) = (81e9, 7850.0, 0.06, 1.5);
    let j = PI / 32.0 * d.powi(4);
    let k = dense(2, &sys.k);
    let mm = dense(2, &sys.m);
    assert!(close(k[0][0], g * j / l, 1e-12) && close(k[0][1], -g * j / l, 1e-12));
    assert!(close(mm[0][0], rho * j * l / 3.0, 1e-12) && close(mm[0][1], rho * j * l / 6.0, 1e-12));
}

/// A model whose every kind of parameter is a design variable: inertia, mass, stiffness,
/// damping, radius, angle, offsets, diameters, Rayleigh factors.
fn all_kinds(b: &[f64]) -> String {
    format!(
        "import materials.steel
design J = {} kg*m^2 in 1 kg*m^2 .. 10 kg*m^2
design mass = {} kg in 10 kg .. 100 kg
design k = {} N*m/rad in 1e4 N*m/rad .. 1e6 N*m/rad
design c = {} N*m*s/rad in 1 N*m*s/rad .. 100 N*m*s/rad
design r = {} m in 0.05 m .. 0.2 m
design alpha = {} deg in 15 deg .. 25 deg
design helix = {} deg in 0 deg .. 30 deg
design off = {} m in 0 m .. 0.1 m
design dia = {} m in 0.05 m .. 0.1 m
design beta = {} s in 0 s .. 1e-3 s
design gap = {} m in 0.3 m .. 0.5 m
design kz = {} N/m in 1e8 N/m .. 1e10 N/m
drive d {{
    rigid a {{ inertia = J, mass = mass, inertia_y = 2 kg*m^2, inertia_z = 2 kg*m^2, position = (0 m, 0 m, 0 m) }}
    rigid b {{ inertia = 3 kg*m^2, mass = 80 kg, inertia_y = 4 kg*m^2, inertia_z = 4 kg*m^2, position = (0 m, gap, 0.05 m) }}
    rigid e {{ inertia = 1 kg*m^2, mass = 40 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2, orientation = (0 deg, 10 deg, alpha) }}
    node f {{}}
    spring s: a -- e {{ torsion = k, torsion_damping = c, radial = 1e8 N/m, offset_a = (off, 0.02 m, 0 m), tilt = 5e6 N*m/rad }}
    bearing ba on a {{ radial = 2e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    bearing bb on b {{ radial = 2e8 N/m, axial = 1e8 N/m, tilt = 1e6 N*m/rad }}
    shaft sh: e -- f {{ length = 0.8 m, diameter = dia, bore = 0.01 m, material = steel, elements = 2 }}
    bearing bf on f {{ radial = 1e8 N/m, axial = 1e8 N/m }}
    gear z1 on a {{ radius = r, pressure_angle = alpha, helix = helix, offset = off }}
    gear z2 on b {{ radius = 0.3 m }}
    mesh m: z1 -- z2 {{ stiffness = kz, damping = 1e3 N*s/m }}
    damping rayleigh {{ alpha = 0 1/s, beta = beta }}
}}
modes free {{ count = 4, dofs = spatial }}",
        b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11]
    )
}

const NOMINAL: [f64; 12] = [
    5.0, 50.0, 2e5, 40.0, 0.1, 20.0, 12.0, 0.04, 0.07, 2e-4, 0.4, 1e9,
];

#[test]
fn every_matrix_derivative_matches_central_differences() {
    let m0 = model(&all_kinds(&NOMINAL));
    // Per design variable, the entries its differences move, over every set and matrix.
    let mut moved = vec![0usize; NOMINAL.len()];
    for set in DofSet::ALL {
        let sys = assemble::assemble(&m0, set).unwrap();
        let n = sys.len();
        for d in 0..NOMINAL.len() {
            let h = NOMINAL[d] * 1e-6;
            let mut bp = NOMINAL;
            bp[d] += h;
            let mut bm = NOMINAL;
            bm[d] -= h;
            let sp = assemble::assemble(&model(&all_kinds(&bp)), set).unwrap();
            let sm = assemble::assemble(&model(&all_kinds(&bm)), set).unwrap();
            // The design variable in SI: degrees become radians.
            let hsi = if d == 5 || d == 6 { h.to_radians() } else { h };
            for (name, exact, p, mm) in [
                ("M", &sys.dm[d], &sp.m, &sm.m),
                ("K", &sys.dk[d], &sp.k, &sm.k),
                ("C", &sys.dc[d], &sp.c, &sm.c),
            ] {
                let ex = dense(n, exact);
                let (dp, dmn) = (dense(n, p), dense(n, mm));
                let scale = dp.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()))
                    / NOMINAL[d].abs().max(1e-300);
                for i in 0..n {
                    for j in 0..n {
                        let fd = (dp[i][j] - dmn[i][j]) / (2.0 * hsi);
                        moved[d] += usize::from(
                            fd.abs() > 1e3 * f64::EPSILON * scale * NOMINAL[d].abs() / hsi,
                        );
                        let tol = 1e-6 * (fd.abs() + ex[i][j].abs()) + 1e-9 * scale.max(1.0);
                        assert!(
                            (ex[i][j] - fd).abs() <= tol,
                            "{:?} d{name}/d(design {d}) [{i},{j}]: exact {} vs fd {fd}",
                            set,
                            ex[i][j]
                        );
                    }
                }
            }
        }
    }
    eprintln!("entries each design variable moves: {moved:?}");
    assert!(moved.iter().all(|&m| m > 0), "{moved:?}");
}

#[test]
fn eigenvalue_sensitivities_match_central_differences() {
    // A well-conditioned drive (max lambda / min lambda about 1e3): the round-off of the
    // eigenvalues stays far below the differences, so the comparison is tight for every
    // design variable. The stiff all-kinds model above checks the matrices themselves.
    const B0: [f64; 7] = [2.0, 1e5, 0.1, 20.0, 12.0, 1e8, 0.05];
    let text = |b: &[f64; 7]| {
        format!(
            "import materials.steel
design J = {} kg*m^2 in 1 kg*m^2 .. 5 kg*m^2
design k = {} N*m/rad in 1e4 N*m/rad .. 1e6 N*m/rad
design r = {} m in 0.05 m .. 0.2 m
design alpha = {} deg in 15 deg .. 25 deg
design helix = {} deg in 0 deg .. 30 deg
design kz = {} N/m in 1e7 N/m .. 1e9 N/m
design dia = {} m in 0.03 m .. 0.08 m
drive d {{
    rigid a {{ inertia = J }} rigid b {{ inertia = 3 kg*m^2 }} rigid c {{ inertia = 8 kg*m^2 }} rigid e {{ inertia = 2 kg*m^2 }}
    spring s: a -- b {{ torsion = k }}
    gear z1 on b {{ radius = r, pressure_angle = alpha, helix = helix }} gear z2 on c {{ radius = 0.3 m }}
    mesh m: z1 -- z2 {{ stiffness = kz }}
    shaft sh: c -- e {{ length = 1 m, diameter = dia, material = steel }}
}}",
            b[0], b[1], b[2], b[3], b[4], b[5], b[6]
        )
    };
    let base = modal::modes(&model(&text(&B0)), DofSet::Torsional, usize::MAX).unwrap();
    let top = base.modes.iter().fold(0.0f64, |a, m| a.max(m.lambda));
    let mut compared = 0;
    for d in 0..B0.len() {
        let h = B0[d] * 1e-4;
        let (mut bp, mut bm) = (B0, B0);
        bp[d] += h;
        bm[d] -= h;
        let hsi = if d == 3 || d == 4 { h.to_radians() } else { h };
        let lp = modal::modes(&model(&text(&bp)), DofSet::Torsional, usize::MAX).unwrap();
        let lm = modal::modes(&model(&text(&bm)), DofSet::Torsional, usize::MAX).unwrap();
        // Round-off of each eigenvalue, about n eps max(lambda), divided by the step.
        let noise = 100.0 * f64::EPSILON * top / hsi;
        for (i, mode) in base.modes.iter().enumerate().filter(|(_, m)| !m.rigid_body) {
            let fd = (lp.modes[i].lambda - lm.modes[i].lambda) / (2.0 * hsi);
            let exact = mode.sensitivities[d].1;
            assert!(
                (exact - fd).abs() <= 1e-6 * fd.abs() + noise,
                "mode {i}, design {d}: {exact} vs {fd}"
            );
            if fd != 0.0 {
                assert!(
                    noise < 1e-4 * fd.abs(),
                    "mode {i}, design {d}: the allowance {noise} would hide an error"
                );
                compared += 1;
            }
        }
    }
    assert!(
        compared >= 15,
        "only {compared} nonzero sensitivities compared"
    );
}

/// The peers' benchmark chain (tests/data/peers_frequencies.json): its undamped low modes.
/// The two lowest do not depend on N; the next two move with the shaft's discretization, and
/// the peers' figures are those of N = 8.
#[test]
fn benchmark_chain_matches_the_peers_frequencies() {
    let data: serde_json::Value =
        serde_json::from_str(include_str!("data/peers_frequencies.json")).unwrap();
    let want: Vec<f64> = data["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let tol = data["printed_digits_relative_tolerance"].as_f64().unwrap();
    for n in [8, 64, 512] {
        let f = freqs(&model(&drivec::generate::chain(n)), DofSet::Torsional, 5);
        assert_eq!(f[0], 0.0, "the free chain has one rigid-body mode");
        let k = if n == 8 { want.len() } else { 2 };
        for (got, want) in f[1..].iter().zip(&want[..k]) {
            assert!(close(*got, *want, tol), "N = {n}: {got} Hz vs {want} Hz");
        }
    }
}

fn planetary_set(planets: usize, b: &[f64]) -> String {
    format!(
        "design mn = {} mm in 4 mm .. 10 mm
design ks = {} N/m in 1e8 N/m .. 1e10 N/m
design kb = {} N/m in 1e8 N/m .. 1e10 N/m
design mp = {} kg in 1 kg .. 20 kg
design alpha = {} deg in 15 deg .. 25 deg
drive d {{
    rigid s {{ inertia = 0.05 kg*m^2, mass = 8 kg, inertia_y = 0.03 kg*m^2, inertia_z = 0.03 kg*m^2 }}
    rigid c {{ inertia = 0.9 kg*m^2, mass = 30 kg, inertia_y = 0.5 kg*m^2, inertia_z = 0.5 kg*m^2 }}
    bearing bs on s {{ radial = 5e8 N/m, axial = 1e9 N/m, tilt = 1e7 N*m/rad }}
    bearing bc on c {{ radial = 8e8 N/m, axial = 1e9 N/m, tilt = 1e7 N*m/rad }}
    spring hold_s: s -- ground {{ torsion = 2e5 N*m/rad }}
    spring hold_c: c -- ground {{ torsion = 9e6 N*m/rad }}
    planetary p {{
        sun on s {{ teeth = 24 }}
        ring fixed {{ teeth = 84 }}
        planets {planets} {{ teeth = 30, mass = mp, inertia = 0.08 kg*m^2, inertia_tilt = 0.05 kg*m^2, bearing = kb }}
        carrier on c
        module = mn, pressure_angle = alpha, mesh_stiffness = ks
    }}
}}",
        b[0], b[1], b[2], b[3], b[4]
    )
}

/// Lin and Parker's structure of planetary free vibration (tuned set, ring fixed, planar):
/// with the sun and carrier as central members, 5 rotational modes (single), 5 translational
/// modes (double) and 3 planet modes of multiplicity N - 3, in which the central members rest.
#[test]
fn planetary_free_vibration_has_the_known_structure() {
    let nominal = [6.0, 1e9, 1e9, 5.0, 20.0];
    // Six planets of 30 teeth round a sun of 24 would overlap; a larger sun makes room
    // (60 + 96 = 156 teeth, 26 per planet).
    let text = planetary_set(6, &nominal)
        .replace("teeth = 24", "teeth = 60")
        .replace("teeth = 84", "teeth = 96")
        .replace("teeth = 30", "teeth = 18");
    let m = model(&text);
    let ms = modal::modes(&m, DofSet::Planar, usize::MAX).unwrap();
    assert_eq!(ms.modes.len(), 3 * (6 + 2));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, mode) in ms.modes.iter().enumerate() {
        match groups.last_mut() {
            Some(g) if close(mode.lambda, ms.modes[g[0]].lambda, 1e-8) => g.push(i),
            _ => groups.push(vec![i]),
        }
    }
    let count = |k: usize| groups.iter().filter(|g| g.len() == k).count();
    assert_eq!(
        (count(1), count(2), count(3)),
        (5, 5, 3),
        "multiplicities {:?}",
        groups.iter().map(Vec::len).collect::<Vec<_>>()
    );
    let central: Vec<usize> = ms
        .dofs
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| n.0 < 2)
        .map(|(i, _)| i)
        .collect();
    for g in groups.iter().filter(|g| g.len() == 3) {
        for &i in g {
            let v = &ms.modes[i].shape;
            let total: f64 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let at_centre: f64 = central.iter().map(|&d| v[d] * v[d]).sum::<f64>().sqrt();
            assert!(
                at_centre < 1e-8 * total,
                "planet mode {i}: the sun and carrier rest"
            );
        }
    }
}

#[test]
fn planetary_derivatives_match_central_differences() {
    let nominal = [6.0, 1e9, 1e9, 5.0, 20.0];
    // Entries that each variable moves, over every set: a variable that moved none would
    // have its derivatives checked against nothing.
    let mut moved = [0usize; 5];
    for set in DofSet::ALL {
        let sys = assemble::assemble(&model(&planetary_set(3, &nominal)), set).unwrap();
        let n = sys.len();
        for d in 0..nominal.len() {
            let h = nominal[d] * 1e-4;
            let (mut bp, mut bm) = (nominal, nominal);
            bp[d] += h;
            bm[d] -= h;
            let hsi = match d {
                0 => h * 1e-3,
                4 => h.to_radians(),
                _ => h,
            };
            let sp = assemble::assemble(&model(&planetary_set(3, &bp)), set).unwrap();
            let sm = assemble::assemble(&model(&planetary_set(3, &bm)), set).unwrap();
            for (name, exact, p, q) in [
                ("M", &sys.dm[d], &sp.m, &sm.m),
                ("K", &sys.dk[d], &sp.k, &sm.k),
            ] {
                let what = format!("{set:?} d{name}/d(design {d})");
                moved[d] += matches_central_difference(&what, n, exact, p, q, hsi);
            }
        }
    }
    eprintln!("entries compared that each variable moves: {moved:?}");
    assert!(moved.iter().all(|&m| m > 0), "{moved:?}");
}

/// A stiffer and stiffer mesh tends to the rigid gear constraint: the pinion and wheel turn
/// as one inertia `Jp + Jw (rp / rw)^2` seen from the pinion; the error falls like 1 / k_z.
/// Internal and external pairs alike.
#[test]
fn stiff_mesh_converges_to_the_rigid_gear_constraint() {
    let (j1, ks, jp, jw, rp, rw) = (2.0f64, 5e4f64, 0.05f64, 1.5f64, 0.06f64, 0.24f64);
    let c = 20f64.to_radians().cos();
    let jr = jp + jw * (rp / rw).powi(2);
    let rigid = (ks * (1.0 / j1 + 1.0 / jr)).sqrt() / (2.0 * PI);
    for kind in ["external", "internal"] {
        let mut last = f64::INFINITY;
        let mut errs = Vec::new();
        for kz in [1e7, 1e8, 1e9, 1e10] {
            let m = model(&format!(
                "drive d {{ rigid a {{ inertia = {j1} kg*m^2 }} rigid p {{ inertia = {jp} kg*m^2 }} rigid w {{ inertia = {jw} kg*m^2 }}
                 spring s: a -- p {{ torsion = {ks} N*m/rad }}
                 gear zp on p {{ base_radius = {} m, pressure_angle = 20 deg }} gear zw on w {{ base_radius = {} m }}
                 mesh m: zp -- zw {{ stiffness = {kz} N/m, kind = {kind} }} }}",
                rp * c,
                rw * c
            ));
            let f = freqs(&m, DofSet::Torsional, 2)[1];
            let err = (f - rigid).abs() / rigid;
            assert!(err < last, "{kind}: k_z = {kz}: error {err} does not fall");
            last = err;
            errs.push(err);
        }
        // First order in the mesh compliance: ten times stiffer, ten times closer.
        let rate = errs[2] / errs[3];
        assert!((rate - 10.0).abs() < 0.5, "{kind}: convergence rate {rate}");
        assert!(last < 1e-3, "{kind}: {last}");
    }
}

/// K and M turn with the carrier: their exact rates dK/dphi and dM/dphi against central
/// differences of the assembly at turned carrier angles.
#[test]
fn carrier_angle_rates_match_central_differences() {
    // With mesh damping and Rayleigh damping, so that C turns with the carrier too.
    let text = planetary_set(3, &[6.0, 1e9, 1e9, 5.0, 20.0])
        .replace(
            "mesh_stiffness = ks\n",
            "mesh_stiffness = ks, mesh_damping = 2e4 N*s/m\n",
        )
        .replace(
            "\n}",
            "\n    damping rayleigh { alpha = 0.5 1/s, beta = 1e-5 s }\n}",
        );
    let m = model(&text);
    assert!(m.damping.is_some() && m.planetaries[0].mesh_damping.is_some());
    for set in [DofSet::Planar, DofSet::Spatial] {
        let phi = 0.3;
        let h = 1e-5;
        let s0 = assemble::assemble_at(&m, set, &[phi]).unwrap();
        let sp = assemble::assemble_at(&m, set, &[phi + h]).unwrap();
        let sm = assemble::assemble_at(&m, set, &[phi - h]).unwrap();
        let n = s0.len();
        for (name, exact, p, q) in [
            ("K", &s0.dk_dcarrier[0], &sp.k, &sm.k),
            ("M", &s0.dm_dcarrier[0], &sp.m, &sm.m),
            ("C", &s0.dc_dcarrier[0], &sp.c, &sm.c),
        ] {
            let moved =
                matches_central_difference(&format!("{set:?} d{name}/dphi"), n, exact, p, q, h);
            assert!(moved > 0, "{set:?}: {name} depends on the carrier angle");
        }
    }
}

/// In the torsional set a planet's position angle enters no matrix: the simulation assembles
/// the planetary part once (simulate::carrier) on this. At turned carrier angles K, M and C
/// agree to the round-off, and their rates are zero.
#[test]
fn torsional_planetary_matrices_do_not_turn() {
    let text = planetary_set(3, &[6.0, 1e9, 1e9, 5.0, 20.0]).replace(
        "\n}",
        "\n    damping rayleigh { alpha = 0.5 1/s, beta = 1e-5 s }\n}",
    );
    let m = model(&text);
    let s0 = assemble::assemble_at(&m, DofSet::Torsional, &[0.0]).unwrap();
    for phi in [0.3, 1.7, -2.9] {
        let s = assemble::assemble_at(&m, DofSet::Torsional, &[phi]).unwrap();
        let n = s.len();
        for (name, a, b, rate) in [
            ("K", &s0.k, &s.k, &s.dk_dcarrier[0]),
            ("M", &s0.m, &s.m, &s.dm_dcarrier[0]),
            ("C", &s0.c, &s.c, &s.dc_dcarrier[0]),
        ] {
            let (a, b) = (dense(n, a), dense(n, b));
            let size = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(size > 0.0, "{name} is empty");
            for (ra, rb) in a.iter().zip(&b) {
                for (x, y) in ra.iter().zip(rb) {
                    assert!((x - y).abs() <= 1e-14 * size, "{name} at {phi}: {x} vs {y}");
                }
            }
            assert!(
                rate.0.iter().all(|e| e.2 == 0.0),
                "d{name}/dphi is not zero"
            );
        }
    }
}

/// `exact` against `(p - q) / (2 h)` entry by entry; returns how many entries are not zero.
fn matches_central_difference(
    what: &str,
    n: usize,
    exact: &Entries,
    p: &Entries,
    q: &Entries,
    h: f64,
) -> usize {
    let (ex, dp, dq) = (dense(n, exact), dense(n, p), dense(n, q));
    let scale = dp.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut moved = 0;
    for i in 0..n {
        for j in 0..n {
            let fd = (dp[i][j] - dq[i][j]) / (2.0 * h);
            // A comparison that can fail: the difference well above its rounding floor.
            moved += usize::from(fd.abs() > 1e3 * f64::EPSILON * scale / h);
            assert!(
                // Entries that cancel to round-off differ by eps * scale / step.
                (ex[i][j] - fd).abs()
                    <= 1e-6 * (fd.abs() + ex[i][j].abs()) + 100.0 * f64::EPSILON * scale / h,
                "{what} [{i},{j}]: {} vs {fd}",
                ex[i][j]
            );
        }
    }
    moved
}

/// d/db of dK/dphi and dM/dphi (hyper-dual numbers) against central differences over each
/// design variable of the exact rates.
#[test]
fn carrier_rates_design_derivatives_match_central_differences() {
    let nominal = [6.0, 1e9, 1e9, 5.0, 20.0];
    let phi = [0.3];
    for set in [DofSet::Planar, DofSet::Spatial] {
        let sys = assemble::assemble_at(&model(&planetary_set(3, &nominal)), set, &phi).unwrap();
        let n = sys.len();
        let mut moved = 0;
        for d in 0..nominal.len() {
            let h = nominal[d] * 1e-4;
            let (mut bp, mut bm) = (nominal, nominal);
            bp[d] += h;
            bm[d] -= h;
            let hsi = match d {
                0 => h * 1e-3,
                4 => h.to_radians(),
                _ => h,
            };
            let sp = assemble::assemble_at(&model(&planetary_set(3, &bp)), set, &phi).unwrap();
            let sm = assemble::assemble_at(&model(&planetary_set(3, &bm)), set, &phi).unwrap();
            for (name, exact, p, q) in [
                (
                    "K",
                    &sys.dk_dcarrier_db[0][d],
                    &sp.dk_dcarrier[0],
                    &sm.dk_dcarrier[0],
                ),
                (
                    "M",
                    &sys.dm_dcarrier_db[0][d],
                    &sp.dm_dcarrier[0],
                    &sm.dm_dcarrier[0],
                ),
            ] {
                let what = format!("{set:?} d2{name}/dphi d(design {d})");
                moved += matches_central_difference(&what, n, exact, p, q, hsi);
            }
        }
        assert!(moved > 50, "{set:?}: {moved} mixed derivatives");
    }
}

/// The sparse shift-invert solver agrees with the dense one, rigid-body modes included.
#[test]
fn sparse_and_dense_solvers_agree() {
    // The chain has inertias only: torsional. The other model has every element, in space too.
    for (text, sets) in [
        (drivec::generate::chain(300), vec![DofSet::Torsional]),
        (
            all_kinds(&NOMINAL),
            vec![DofSet::Torsional, DofSet::Planar, DofSet::Spatial],
        ),
    ] {
        let m = model(&text);
        for set in sets {
            let sys = assemble::assemble(&m, set).unwrap();
            let count = 8.min(sys.len() / 3);
            let d = modal::solve_with(&sys, count, modal::Method::Dense).unwrap();
            let s = modal::solve_with(&sys, count, modal::Method::Sparse).unwrap();
            for (a, b) in d.modes.iter().zip(&s.modes) {
                assert_eq!(
                    a.rigid_body, b.rigid_body,
                    "{set:?}: dense {} {} sparse {} {}",
                    a.lambda, a.frequency, b.lambda, b.frequency
                );
                assert!(
                    close(b.frequency, a.frequency, 1e-8) || (a.rigid_body && b.rigid_body),
                    "{set:?}: {} vs {}",
                    b.frequency,
                    a.frequency
                );
                // The same mode up to sign: |v_a . M v_b| = 1 (distinct frequencies only).
                let dot: f64 = sys
                    .m
                    .0
                    .iter()
                    .map(|&(i, j, v)| a.shape[i] * v * b.shape[j])
                    .sum();
                if !a.rigid_body
                    && d.modes
                        .iter()
                        .filter(|o| close(o.frequency, a.frequency, 1e-6))
                        .count()
                        == 1
                {
                    assert!(close(dot.abs(), 1.0, 1e-6), "{set:?}: mode overlap {dot}");
                }
            }
        }
    }
}

/// The number of rigid-body modes follows from the connections, per DOF set: free parts turn
/// on their own, a ground spring holds one, a mesh joins two rotations, a free shaft keeps
/// its three translations and rotations the DOF set allows (planar: y, z, torsion and the two
/// tilts; spatial: all six), and bearings hold its translations and tilts.
#[test]
fn rigid_body_modes_follow_the_connections() {
    let shaft = |set: &str, bearings: &str| {
        format!(
            "import materials.steel
             drive d {{ dofs = {set}
               rigid a {{ inertia = 1 kg*m^2, mass = 5 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
               rigid b {{ inertia = 1 kg*m^2, mass = 5 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
               shaft s: a -- b {{ length = 1.5 m, diameter = 60 mm, material = steel, elements = 6 }}
               {bearings} }}"
        )
    };
    let bearings = "bearing ba on a { radial = 1e9 N/m, axial = 1e9 N/m }
                    bearing bb on b { radial = 1e9 N/m }";
    let cases = [
        (
            "drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 2 kg*m^2 }
             rigid c { inertia = 1 kg*m^2 } rigid e { inertia = 3 kg*m^2 }
             spring s1: a -- b { torsion = 1e5 N*m/rad } spring s2: c -- e { torsion = 1e5 N*m/rad } }"
                .to_string(),
            DofSet::Torsional,
            2,
        ),
        (
            "drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 2 kg*m^2 }
             spring s1: a -- b { torsion = 1e5 N*m/rad } spring g: b -- ground { torsion = 1e3 N*m/rad } }"
                .to_string(),
            DofSet::Torsional,
            0,
        ),
        (
            "drive d { rigid a { inertia = 0.4 kg*m^2 } rigid b { inertia = 6 kg*m^2 }
             gear z1 on a { radius = 0.1 m, pressure_angle = 20 deg } gear z2 on b { radius = 0.35 m }
             mesh m: z1 -- z2 { stiffness = 1.2e9 N/m } }"
                .to_string(),
            DofSet::Torsional,
            1,
        ),
        (shaft("planar", ""), DofSet::Planar, 5),
        (shaft("spatial", ""), DofSet::Spatial, 6),
        (shaft("planar", bearings), DofSet::Planar, 1),
        (shaft("spatial", bearings), DofSet::Spatial, 1),
    ];
    let mut compared = 0;
    for (text, set, rigid) in &cases {
        let ms = modal::modes(&model(text), *set, 12).unwrap();
        assert_eq!(ms.rigid_body_modes, *rigid, "{set:?}: {text}");
        let flagged = ms.modes.iter().filter(|m| m.rigid_body).count();
        assert_eq!(flagged, *rigid, "{set:?}: {text}");
        assert!(
            ms.modes[*rigid].frequency > 1.0,
            "the first elastic mode of {text}"
        );
        compared += 1;
    }
    let paper = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    assert_eq!(
        modal::modes(&model(&paper), DofSet::Torsional, 4)
            .unwrap()
            .rigid_body_modes,
        1
    );
    assert_eq!(compared, 7);
}

/// The free two-inertia torsional oscillator, `f = sqrt(k (1/J1 + 1/J2)) / (2 pi)` (textbook,
/// e.g. Rao, Mechanical Vibrations, two-degree-of-freedom systems), with a spring from 1e5 to
/// 1e18 N*m/rad; and a soft spring to a third inertia beside a stiff pair, against the roots of
/// its characteristic polynomial `J1 J2 J3 l^2 - (k1 J3 (J1 + J2) + k2 J1 (J2 + J3)) l + k1 k2
/// (J1 + J2 + J3) = 0` (the pair's own rotation factored out), whose lower root tends to the
/// two-inertia formula with the pair as one inertia. A threshold relative to the largest
/// eigenvalue called the 3-inertia system's 52 Hz mode rigid beyond 1e15.
#[test]
fn a_stiff_spring_leaves_the_soft_mode_exact() {
    let (j1, j2, j3, k2) = (0.4f64, 6.0f64, 1.0f64, 1e5f64);
    let mut compared = 0;
    for p in [0, 4, 8, 10, 12, 14, 16, 18, 20] {
        let k1 = k2 * 10f64.powi(p);
        let two = model(&format!(
            "drive d {{ rigid a {{ inertia = {j1} kg*m^2 }} rigid b {{ inertia = {j2} kg*m^2 }}
             spring s1: a -- b {{ torsion = {k1:e} N*m/rad }} }}"
        ));
        let f = freqs(&two, DofSet::Torsional, 2);
        let w2 = k1 * (1.0 / j1 + 1.0 / j2);
        assert!(
            close(f[1], w2.sqrt() / (2.0 * PI), 1e-12),
            "k1 = {k1:e}: {}",
            f[1]
        );
        let three = model(&format!(
            "drive d {{ rigid a {{ inertia = {j1} kg*m^2 }} rigid b {{ inertia = {j2} kg*m^2 }}
             rigid c {{ inertia = {j3} kg*m^2 }} spring s1: a -- b {{ torsion = {k1:e} N*m/rad }}
             spring s2: b -- c {{ torsion = {k2:e} N*m/rad }} }}"
        ));
        let ms = modal::modes(&three, DofSet::Torsional, 3).unwrap();
        let (a, b, c) = (
            j1 * j2 * j3,
            k1 * j3 * (j1 + j2) + k2 * j1 * (j2 + j3),
            k1 * k2 * (j1 + j2 + j3),
        );
        let low = 2.0 * c / (b + (b * b - 4.0 * a * c).sqrt());
        assert_eq!(ms.rigid_body_modes, 1);
        assert!(!ms.modes[1].rigid_body, "k1 = {k1:e}");
        assert!(
            close(ms.modes[1].lambda, low, 1e-12),
            "k1 = {k1:e}: {} vs {low}",
            ms.modes[1].lambda
        );
        assert!(ms.warnings.is_empty(), "k1 = {k1:e}: {:?}", ms.warnings);
        compared += 1;
    }
    // The limit: the pair turns as one inertia J1 + J2 against J3.
    let joined = k2 * (1.0 / (j1 + j2) + 1.0 / j3);
    let stiffest = modal::modes(
        &model(&format!(
            "drive d {{ rigid a {{ inertia = {j1} kg*m^2 }} rigid b {{ inertia = {j2} kg*m^2 }}
             rigid c {{ inertia = {j3} kg*m^2 }} spring s1: a -- b {{ torsion = 1e25 N*m/rad }}
             spring s2: b -- c {{ torsion = {k2:e} N*m/rad }} }}"
        )),
        DofSet::Torsional,
        3,
    )
    .unwrap();
    assert!(close(stiffest.modes[1].lambda, joined, 1e-12));
    assert_eq!(compared, 9);
}

/// A geared pair meshed at 1e18 N/m driving a third inertia through a soft spring: the pair
/// turns as one with the pinion's inertia reflected through the ratio, `J_b + J_a (r_b /
/// r_a)^2` (textbook reflected inertia), so `f = sqrt(k (1 / J_eq + 1 / J_c)) / (2 pi)`
/// = 52.5872 Hz, to 1e-10 from 1e18 to 1e26 N/m (the finite mesh moves it by 1e-13).
#[test]
fn a_stiff_mesh_reflects_the_pinion_inertia() {
    let (ja, jb, jc, k) = (0.4f64, 6.0f64, 1.0f64, 1e5f64);
    let ratio = 0.35f64 / 0.1;
    let reflected = k * (1.0 / (jb + ja * ratio * ratio) + 1.0 / jc);
    let mut compared = 0;
    for stiffness in ["1e18", "1e22", "1e26"] {
        let m = model(&format!(
            "drive d {{ rigid a {{ inertia = {ja} kg*m^2 }} rigid b {{ inertia = {jb} kg*m^2 }}
             rigid c {{ inertia = {jc} kg*m^2 }}
             gear z1 on a {{ radius = 0.1 m, pressure_angle = 20 deg }} gear z2 on b {{ radius = 0.35 m }}
             mesh m: z1 -- z2 {{ stiffness = {stiffness} N/m }}
             spring s: b -- c {{ torsion = {k:e} N*m/rad }} }}"
        ));
        let ms = modal::modes(&m, DofSet::Torsional, 3).unwrap();
        assert_eq!(ms.rigid_body_modes, 1);
        assert!(
            close(ms.modes[1].lambda, reflected, 1e-10),
            "{stiffness} N/m: {} against {reflected}",
            ms.modes[1].lambda
        );
        assert!(ms.warnings.is_empty(), "{stiffness} N/m: {:?}", ms.warnings);
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// The paper study with its stage-1 mesh at 1e18 N/m (issue 13: its 3.27 Hz mode was
/// reported as a second rigid-body mode), and at 1e32 N/m, where rounding finally reaches it:
/// a coded warning whose estimate is within a factor of three of the actual error (against
/// the mode at 1e20 N/m, which differs from the limit by 1e-11).
#[test]
fn the_paper_study_keeps_its_modes_beside_a_stiff_mesh() {
    let paper = std::fs::read_to_string("examples/paper_study.drive").unwrap();
    let at = |k: &str| {
        let text = paper.replace(
            "design k_m12 = 2.4e9 N/m",
            &format!("design k_m12 = {k} N/m"),
        );
        assert_ne!(text, paper);
        modal::modes(&model(&text), DofSet::Torsional, 4).unwrap()
    };
    let reference = at("1e20");
    assert!(reference.warnings.is_empty());
    let f = reference.modes[1].frequency;
    assert!(close(f, 3.268058, 1e-6), "{f}");
    let stiff = at("1e18");
    assert_eq!(stiff.rigid_body_modes, 1);
    assert!(!stiff.modes[1].rigid_body);
    assert!(close(stiff.modes[1].frequency, f, 1e-9));
    assert!(stiff.warnings.is_empty());
    let extreme = at("1e32");
    let actual = (extreme.modes[1].frequency - f).abs() / f;
    let estimate = extreme.modes[1].frequency_error;
    eprintln!("1e32 N/m: error {actual:.2e}, estimated {estimate:.2e}");
    assert!(actual > 1e-7, "rounding reaches the mode: {actual:e}");
    assert!(
        estimate > actual / 3.0 && estimate < 3.0 * actual,
        "{estimate:e} vs {actual:e}"
    );
    let [drivec::modal::ModalWarning::Inaccurate { worst, element, .. }] = &extreme.warnings[..]
    else {
        panic!("{:?}", extreme.warnings)
    };
    assert_eq!((*worst, element.as_str()), (2, "m12"));
}

/// A round shaft bends alike in y and z: its planar modes come in pairs. faer's divide and
/// conquer left 100 elements' pairs 3.6 % apart and a rigid-body mode at 0 Hz called elastic;
/// the refinement's estimate catches it and the QR algorithm solves it.
#[test]
fn a_round_shaft_bends_in_equal_pairs() {
    let m = model(
        "import materials.steel
         drive d { dofs = planar rigid a { inertia = 1 kg*m^2, mass = 1 kg }
         rigid b { inertia = 1 kg*m^2, mass = 1 kg }
         shaft s: a -- b { length = 4 m, diameter = 100 mm, material = steel, elements = 100 } }",
    );
    let ms = modal::modes(&m, DofSet::Planar, 13).unwrap();
    assert_eq!(ms.rigid_body_modes, 5);
    assert!(ms.warnings.is_empty(), "{:?}", ms.warnings);
    let f: Vec<f64> = ms.modes.iter().map(|m| m.frequency).collect();
    let mut compared = 0;
    // After the five rigid-body modes: two bending pairs, the first torsion mode, a pair.
    for (a, b) in [(5, 6), (7, 8), (10, 11)] {
        assert!(close(f[a], f[b], 1e-9), "{} and {}", f[a], f[b]);
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// A part of 1e-300 kg*m^2 at the end of a chain moves with its neighbour: the chain's mode is
/// that of the two others, `sqrt(k (1/J_a + 1/J_b)) / (2 pi)`, its shares finite and summing
/// to one. Before, the dense solver fixed the light part in place (65.76 Hz for 61.64 Hz),
/// and shares of 1e-320 kg*m^2 parts came out as NaN.
#[test]
fn a_part_without_inertia_follows_its_neighbour() {
    let m = model(
        "drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 2 kg*m^2 }
         rigid c { inertia = 1e-300 kg*m^2 }
         spring s: a -- b { torsion = 1e5 N*m/rad } spring s2: b -- c { torsion = 1e5 N*m/rad } }",
    );
    let ms = modal::modes(&m, DofSet::Torsional, 3).unwrap();
    let w2: f64 = 1e5 * (1.0 + 0.5);
    assert!(close(ms.modes[1].frequency, w2.sqrt() / (2.0 * PI), 1e-12));
    let mut compared = 0;
    for mode in &ms.modes {
        let ke: f64 = mode.kinetic_energy.iter().map(|x| x.1).sum();
        assert!(close(ke, 1.0, 1e-12), "{ke}");
        if !mode.rigid_body {
            let se: f64 = mode.strain_energy.iter().map(|x| x.1).sum();
            assert!(close(se, 1.0, 1e-12), "{se}");
        }
        compared += 1;
    }
    assert_eq!(compared, 3);
}
