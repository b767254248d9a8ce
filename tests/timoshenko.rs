//! Timoshenko shafts against the closed-form frequencies of Timoshenko beam theory, the rule
//! that picks the theory, the reduction to Euler-Bernoulli and to the torsional element, and
//! the element's derivatives against central differences.
//!
//! The closed forms are those of Han, Benaroya and Wei, "Dynamics of transversely vibrating
//! beams using four engineering theories" (J. Sound Vib. 225(5), 1999): for a simply supported
//! beam the frequency equation is a quadratic in omega^2 per mode number (their section 6), for
//! a free-free beam a transcendental equation, solved here by bracketing its roots, split into
//! the modes symmetric and antisymmetric about mid-span. The shear coefficient is Cowper's
//! ("The shear coefficient in Timoshenko's beam theory", J. Appl. Mech. 33, 1966), written out
//! here on its own.

mod common;
use common::{dense, model};

use drivec::assemble;
use drivec::modal;
use drivec::model::*;
use std::f64::consts::PI;

/// A uniform circular beam.
#[derive(Clone, Copy)]
struct Beam {
    e: f64,
    g: f64,
    rho: f64,
    outer: f64,
    inner: f64,
    l: f64,
}

impl Beam {
    /// Steel (E = 210 GPa, G = 81 GPa, rho = 7850 kg/m^3) of length 1 m, with bore/diameter
    /// `hollow`, at slenderness `L / r_g`.
    fn steel(slenderness: f64, hollow: f64) -> Beam {
        let l = 1.0;
        // r_g = sqrt(D^2 + d^2) / 4
        let outer = 4.0 * l / slenderness / (1.0 + hollow * hollow).sqrt();
        Beam {
            e: 210e9,
            g: 81e9,
            rho: 7850.0,
            outer,
            inner: hollow * outer,
            l,
        }
    }

    fn area(&self) -> f64 {
        PI / 4.0 * (self.outer.powi(2) - self.inner.powi(2))
    }

    fn i(&self) -> f64 {
        PI / 64.0 * (self.outer.powi(4) - self.inner.powi(4))
    }

    fn slenderness(&self) -> f64 {
        self.l / (self.i() / self.area()).sqrt()
    }

    /// Cowper (1966), table 1, the hollow circle.
    fn kappa(&self) -> f64 {
        let nu = self.e / (2.0 * self.g) - 1.0;
        let m2 = (self.inner / self.outer).powi(2);
        let p = (1.0 + m2).powi(2);
        6.0 * (1.0 + nu) * p / ((7.0 + 6.0 * nu) * p + (20.0 + 12.0 * nu) * m2)
    }

    /// kappa G A, rho A, rho I, E I
    fn parts(&self) -> (f64, f64, f64, f64) {
        let (a, i) = (self.area(), self.i());
        (
            self.kappa() * self.g * a,
            self.rho * a,
            self.rho * i,
            self.e * i,
        )
    }

    /// The frequency below which the Timoshenko beam's bending solutions are the
    /// cosh / cos pairs the free-free equation below is written for.
    fn cutoff(&self) -> f64 {
        let (kga, _, ri, _) = self.parts();
        (kga / ri).sqrt()
    }

    /// Simply supported, wave number `k = n pi / L`: the two roots in omega^2 of
    /// `rhoA rhoI w^4 - (rhoA (EI k^2 + kGA) + rhoI kGA k^2) w^2 + kGA EI k^4 = 0`, the lower
    /// one the bending mode, the upper one the second spectrum's, the sections shearing against
    /// the deflection.
    fn simply_supported_pair(&self, n: usize) -> (f64, f64) {
        let (kga, ra, ri, ei) = self.parts();
        let k = n as f64 * PI / self.l;
        let (a, b, c) = (
            ra * ri,
            ra * (ei * k * k + kga) + ri * kga * k * k,
            kga * ei * k.powi(4),
        );
        // The lower root as c / (a big), without the cancellation of (b - sqrt) / 2a.
        let big = (b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        ((c / (a * big)).sqrt(), big.sqrt())
    }

    /// The lowest `count` frequencies of the simply supported beam: both roots for each mode
    /// number, and `n = 0` of the second spectrum, the sections turning without deflection
    /// at the cutoff frequency (the supports hold no slope).
    fn simply_supported(&self, count: usize) -> Vec<f64> {
        let mut all = vec![self.cutoff()];
        for n in 1..=count {
            let (bending, shear) = self.simply_supported_pair(n);
            all.extend([bending, shear]);
        }
        all.sort_by(f64::total_cmp);
        // The bending roots grow with n, so those of n > count lie above the first count.
        all.truncate(count);
        all
    }

    /// The free-free frequency determinant at `w` for the modes symmetric (`sym`) or
    /// antisymmetric about mid-span, divided by cosh(a L / 2) so it stays finite. With
    /// `w = A cosh(a x) + B cos(b x)` (or sinh, sin) from the middle, a^2 and -b^2 the roots in
    /// s^2 of `EI kGA s^4 + w^2 (EI rhoA + kGA rhoI) s^2 + rhoA w^2 (rhoI w^2 - kGA) = 0`, the
    /// ends free of bending moment (`psi' = 0`) and of shear force (`w' - psi = 0`).
    fn free_free_det(&self, w: f64, sym: bool) -> f64 {
        let (kga, ra, ri, ei) = self.parts();
        let (qa, qb, qc) = (
            ei * kga,
            w * w * (ei * ra + kga * ri),
            ra * w * w * (ri * w * w - kga),
        );
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let s1 = (disc - qb) / (2.0 * qa);
        let s2 = (-qb - disc) / (2.0 * qa);
        let (a, b) = (s1.sqrt(), (-s2).sqrt());
        let q = ra * w * w / kga;
        let c = self.l / 2.0;
        // psi = alpha A sinh(a x) + beta B sin(b x) for the symmetric modes.
        let (alpha, beta) = ((a * a + q) / a, (q - b * b) / b);
        let t = (a * c).tanh();
        if sym {
            alpha * a * (b * c).sin() / b - beta * b * (b * c).cos() * t / a
        } else {
            alpha * a * t * (b * c).cos() / b + beta * b * (b * c).sin() / a
        }
    }

    /// The free-free elastic frequencies below the cutoff, at most `count`, by scanning the
    /// two determinants for sign changes and bisecting each.
    fn free_free(&self, count: usize) -> Vec<f64> {
        let top = 0.9999 * self.cutoff().min(self.euler_free_free_bound(count));
        let mut roots = Vec::new();
        for sym in [true, false] {
            let steps = 20_000;
            let at = |k: usize| top * k as f64 / steps as f64;
            let mut prev = (at(1), self.free_free_det(at(1), sym));
            for k in 2..=steps {
                let here = (at(k), self.free_free_det(at(k), sym));
                if prev.1 * here.1 < 0.0 {
                    roots.push(bisect(|w| self.free_free_det(w, sym), prev.0, here.0));
                }
                prev = here;
            }
        }
        roots.sort_by(f64::total_cmp);
        roots.truncate(count);
        roots
    }

    /// Above the Euler-Bernoulli frequency of mode `count + 1`: Timoshenko's lie below
    /// Euler-Bernoulli's, so the scan to here holds the first `count`.
    fn euler_free_free_bound(&self, count: usize) -> f64 {
        let bl = (count as f64 + 1.5) * PI;
        self.euler(bl)
    }

    /// Euler-Bernoulli: `w = (beta L)^2 sqrt(E I / (rho A L^4))`.
    fn euler(&self, beta_l: f64) -> f64 {
        let (_, ra, _, ei) = self.parts();
        beta_l * beta_l * (ei / (ra * self.l.powi(4))).sqrt()
    }

    /// The shaft as `.drive` text in the planar set, simply supported by stiff radial bearings
    /// at both ends or free.
    fn drive(&self, elements: usize, supported: bool, theory: &str) -> String {
        // Stiff enough that the supports' compliance moves no frequency by more than 1e-7.
        let k = 1e10 * self.e * self.i() / self.l.powi(3);
        let bearings = if supported {
            format!(
                "bearing ba on a {{ radial = {k:e} N/m }} bearing bb on b {{ radial = {k:e} N/m }}"
            )
        } else {
            String::new()
        };
        format!(
            "drive d {{ node a {{}} node b {{}}
             shaft s: a -- b {{ length = {} m, diameter = {:e} m, bore = {:e} m, E = {:e} Pa,
                 G = {:e} Pa, rho = {} kg/m^3, elements = {elements}{theory} }}
             {bearings} }}",
            self.l, self.outer, self.inner, self.e, self.g, self.rho
        )
    }
}

fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) < 0.0) == (flo < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The bending frequencies (rad/s) of a planar model, one per pair: a shaft's bending in x-y
/// and x-z has the same frequencies, and its torsion (whose modes hold no deflection) is left
/// out.
fn bending_frequencies(m: &Model, count: usize) -> Vec<f64> {
    let ms = modal::modes(m, DofSet::Planar, count).unwrap();
    let mut bent: Vec<f64> = ms
        .modes
        .iter()
        .filter(|mode| !mode.rigid_body)
        .filter(|mode| {
            let twist: f64 = ms
                .dofs
                .iter()
                .zip(&mode.shape)
                .filter(|((_, axis), _)| *axis == Axis::Torsion)
                .map(|(_, v)| v * v)
                .sum();
            let all: f64 = mode.shape.iter().map(|v| v * v).sum();
            twist < 0.5 * all
        })
        .map(|mode| 2.0 * PI * mode.frequency)
        .collect();
    bent.sort_by(f64::total_cmp);
    for pair in bent.chunks(2).filter(|p| p.len() == 2) {
        assert!(
            (pair[0] - pair[1]).abs() <= 1e-6 * pair[1],
            "bending comes in pairs: {pair:?}"
        );
    }
    bent.chunks(2)
        .filter(|p| p.len() == 2)
        .map(|p| p[0])
        .collect()
}

const SLENDERNESS: [f64; 4] = [5.0, 10.0, 20.0, 50.0];
const HOLLOW: [f64; 2] = [0.0, 0.6];
/// Elements per shaft, and the relative error the frequencies keep from the closed forms. The
/// element's shear strain is constant along it, so where shear matters the frequencies
/// converge as `1 / n^2` (measured: the error falls 4x per doubling), and Richardson's
/// extrapolation of `n / 2` and `n` elements, `(4 f_n - f_n/2) / 3`, removes that term.
const ELEMENTS: usize = 80;
const TOLERANCE: f64 = 1e-3;
const EXTRAPOLATED: f64 = 1e-5;

/// Each closed-form frequency against the shafts of `ELEMENTS / 2` and `ELEMENTS` elements:
/// the finer within `TOLERANCE`, the extrapolation within `EXTRAPOLATED`. How many it compared.
fn converges(what: &str, want: &[f64], half: &[f64], full: &[f64]) -> usize {
    for (n, w) in want.iter().enumerate() {
        let err = (full[n] - w).abs() / w;
        let richardson = (4.0 * full[n] - half[n]) / 3.0;
        let extrapolated = (richardson - w).abs() / w;
        assert!(
            err <= TOLERANCE && extrapolated <= EXTRAPOLATED,
            "{what}, mode {}: {} vs {w} ({err:e}, extrapolated {extrapolated:e})",
            n + 1,
            full[n]
        );
    }
    want.len()
}

#[test]
fn simply_supported_frequencies_match_timoshenkos_closed_form() {
    let mut compared = 0;
    for slender in SLENDERNESS {
        for hollow in HOLLOW {
            let beam = Beam::steel(slender, hollow);
            let [half, full] = [ELEMENTS / 2, ELEMENTS]
                .map(|n| bending_frequencies(&model(&beam.drive(n, true, "")), 30));
            let what = format!("simply supported, L/r_g {slender}, bore/D {hollow}");
            compared += converges(&what, &beam.simply_supported(4), &half, &full);
        }
    }
    assert_eq!(compared, SLENDERNESS.len() * HOLLOW.len() * 4);
}

#[test]
fn free_free_frequencies_match_timoshenkos_closed_form() {
    let mut compared = 0;
    for slender in SLENDERNESS {
        for hollow in HOLLOW {
            let beam = Beam::steel(slender, hollow);
            let want = beam.free_free(4);
            assert!(
                !want.is_empty(),
                "L/r_g {slender}: no root below the cutoff"
            );
            let [half, full] = [ELEMENTS / 2, ELEMENTS]
                .map(|n| bending_frequencies(&model(&beam.drive(n, false, "")), 30));
            let what = format!("free-free, L/r_g {slender}, bore/D {hollow}");
            compared += converges(&what, &want, &half, &full);
        }
    }
    eprintln!("free-free frequencies compared: {compared}");
    // The squattest beams have only their first modes below the cutoff.
    assert!(compared >= 20, "only {compared} free-free modes compared");
}

/// A slender shaft (L / r_g = 150) with `beam = euler_bernoulli` against the Euler-Bernoulli
/// closed forms: simply supported `beta L = n pi`, free-free the roots of
/// `cos(beta L) cosh(beta L) = 1` (4.7300, 7.8532, 10.9956).
#[test]
fn euler_bernoulli_matches_its_closed_form_when_slender() {
    let mut compared = 0;
    for hollow in HOLLOW {
        let beam = Beam::steel(150.0, hollow);
        let theory = ", beam = euler_bernoulli";
        let ss = bending_frequencies(&model(&beam.drive(ELEMENTS, true, theory)), 30);
        let ff = bending_frequencies(&model(&beam.drive(ELEMENTS, false, theory)), 30);
        let roots = [
            4.730_040_744_862_704,
            7.853_204_624_095_838,
            10.995_607_838_001_67,
        ];
        for n in 1..=3 {
            for (got, bl) in [(ss[n - 1], n as f64 * PI), (ff[n - 1], roots[n - 1])] {
                let want = beam.euler(bl);
                // Hermite elements converge as 1 / n^4: far inside the Timoshenko tolerance.
                assert!(
                    (got - want).abs() <= EXTRAPOLATED * want,
                    "mode {n}: {got} vs {want}"
                );
                compared += 1;
            }
        }
        // The default at this slenderness is Euler-Bernoulli too.
        let m = model(&beam.drive(1, false, ""));
        assert_eq!(m.shafts[0].beam, BeamTheory::EulerBernoulli);
    }
    assert_eq!(compared, 12);
}

/// The default rule, measured: the slenderness below which Euler-Bernoulli's first free-free
/// bending frequency of a steel shaft is more than 1 % above Timoshenko's, for sections from
/// solid to thin-walled. `BeamTheory::SQUAT` must cover every one, and by no more than 2.
#[test]
fn the_squat_rule_is_where_euler_bernoulli_errs_by_one_percent() {
    let mut worst: f64 = 0.0;
    let mut measured = 0;
    for hollow in [0.0, 0.3, 0.6, 0.8, 0.95] {
        let excess = |slender: f64| {
            let beam = Beam::steel(slender, hollow);
            beam.euler(4.730_040_744_862_704) / beam.free_free(1)[0] - 1.0 - 0.01
        };
        let crossing = bisect(excess, 20.0, 200.0);
        assert!(excess(0.9 * crossing) > 0.0 && excess(1.1 * crossing) < 0.0);
        eprintln!("bore/D {hollow}: Euler-Bernoulli errs by 1 % at L/r_g = {crossing:.1}");
        worst = worst.max(crossing);
        measured += 1;
    }
    assert_eq!(measured, 5);
    assert!(
        BeamTheory::SQUAT >= worst && BeamTheory::SQUAT - worst < 2.0,
        "rule {} vs measured {worst}",
        BeamTheory::SQUAT
    );
    // The elaborated default on both sides of the rule.
    for (slender, want) in [
        (0.99 * BeamTheory::SQUAT, BeamTheory::Timoshenko),
        (1.01 * BeamTheory::SQUAT, BeamTheory::EulerBernoulli),
    ] {
        let beam = Beam::steel(slender, 0.5);
        assert!((beam.slenderness() - slender).abs() < 1e-9 * slender);
        assert_eq!(model(&beam.drive(1, false, "")).shafts[0].beam, want);
    }
}

/// A very slender Timoshenko shaft (L / r_g = 1e4, phi about 3e-7 per element) assembles to the
/// Euler-Bernoulli matrices within that phi and the rotary inertia's (r_g / L)^2.
#[test]
fn slender_timoshenko_shaft_is_euler_bernoulli() {
    let beam = Beam::steel(1e4, 0.4);
    let mut compared = 0;
    for set in [DofSet::Planar, DofSet::Spatial] {
        let t = assemble::assemble(&model(&beam.drive(4, false, ", beam = timoshenko")), set);
        let e = assemble::assemble(
            &model(&beam.drive(4, false, ", beam = euler_bernoulli")),
            set,
        );
        let (t, e) = (t.unwrap(), e.unwrap());
        let n = t.len();
        for (a, b) in [(&t.k, &e.k), (&t.m, &e.m)] {
            let (a, b) = (dense(n, a), dense(n, b));
            let scale = b.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            for (ra, rb) in a.iter().zip(&b) {
                for (x, y) in ra.iter().zip(rb) {
                    assert!((x - y).abs() <= 1e-5 * scale, "{x} vs {y}");
                    compared += usize::from(*y != 0.0);
                }
            }
        }
    }
    assert!(compared > 100, "{compared}");
}

/// In the torsional set the theory changes nothing, bit for bit.
#[test]
fn torsional_set_does_not_see_the_theory() {
    let mut compared = 0;
    for slender in SLENDERNESS {
        let beam = Beam::steel(slender, 0.5);
        let [t, e] = [", beam = timoshenko", ", beam = euler_bernoulli"].map(|theory| {
            assemble::assemble(&model(&beam.drive(6, false, theory)), DofSet::Torsional).unwrap()
        });
        assert_eq!(t.k.0, e.k.0);
        assert_eq!(t.m.0, e.m.0);
        compared += t.k.0.len() + t.m.0.len();
    }
    assert!(compared > 0);
}

/// Every parameter of a Timoshenko shaft a design variable: dK/db and dM/db against central
/// differences of elaborating and assembling again, in the planar and spatial sets.
fn squat_shaft(b: &[f64; 6]) -> String {
    format!(
        "design dia = {} m in 0.1 m .. 0.3 m
design bore = {} m in 0 m .. 0.1 m
design len = {} m in 0.2 m .. 1 m
design youngs = {} Pa in 1e11 Pa .. 3e11 Pa
design shear = {} Pa in 5e10 Pa .. 1e11 Pa
design density = {} kg/m^3 in 7000 kg/m^3 .. 9000 kg/m^3
drive d {{
    rigid a {{ inertia = 2 kg*m^2, mass = 40 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
    node f {{}}
    bearing ba on a {{ radial = 2e9 N/m, axial = 1e9 N/m }}
    bearing bf on f {{ radial = 2e9 N/m, axial = 1e9 N/m }}
    shaft sh: a -- f {{ length = len, diameter = dia, bore = bore, E = youngs, G = shear,
        rho = density, elements = 2, beam = timoshenko }}
}}",
        b[0], b[1], b[2], b[3], b[4], b[5]
    )
}

#[test]
fn timoshenko_derivatives_match_central_differences() {
    const B0: [f64; 6] = [0.2, 0.06, 0.5, 2.1e11, 8.1e10, 7850.0];
    let m0 = model(&squat_shaft(&B0));
    assert_eq!(m0.shafts[0].beam, BeamTheory::Timoshenko);
    let mut moved = [0usize; 6];
    let mut compared = 0;
    for set in [DofSet::Planar, DofSet::Spatial] {
        let sys = assemble::assemble(&m0, set).unwrap();
        let n = sys.len();
        for d in 0..6 {
            let h = B0[d] * 1e-6;
            let (mut bp, mut bm) = (B0, B0);
            bp[d] += h;
            bm[d] -= h;
            let sp = assemble::assemble(&model(&squat_shaft(&bp)), set).unwrap();
            let sm = assemble::assemble(&model(&squat_shaft(&bm)), set).unwrap();
            for (exact, p, mm) in [(&sys.dm[d], &sp.m, &sm.m), (&sys.dk[d], &sp.k, &sm.k)] {
                let ex = dense(n, exact);
                let (dp, dmn) = (dense(n, p), dense(n, mm));
                let scale = dp.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs())) / B0[d];
                for i in 0..n {
                    for j in 0..n {
                        let fd = (dp[i][j] - dmn[i][j]) / (2.0 * h);
                        let tol = 1e-6 * (fd.abs() + ex[i][j].abs()) + 1e-9 * scale;
                        assert!(
                            (ex[i][j] - fd).abs() <= tol,
                            "{set:?} d/d(design {d}) [{i},{j}]: exact {} vs fd {fd}",
                            ex[i][j]
                        );
                        moved[d] += usize::from(fd.abs() > 1e-7 * scale);
                        compared += 1;
                    }
                }
            }
        }
    }
    eprintln!("entries each design variable moves: {moved:?}, {compared} compared");
    assert!(moved.iter().all(|&m| m > 0), "{moved:?}");
}

/// A motor driving a gear pair through a squat shaft (L / r_g = 13, Timoshenko by default):
/// the mesh force bends the shaft, whose diameter and shear modulus are design variables.
fn geared_drive(dofs: &str, theory: &str) -> String {
    format!(
        "import materials.steel
design dia = 0.09 m in 0.05 m .. 0.2 m
design shear = 81e9 Pa in 5e10 Pa .. 1e11 Pa
drive d {{
    dofs = {dofs}
    rigid r {{ inertia = 0.2 kg*m^2, mass = 60 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2, position = (0 m, 0 m, 0 m) }}
    rigid p {{ inertia = 0.02 kg*m^2, mass = 8 kg, inertia_y = 0.05 kg*m^2, inertia_z = 0.05 kg*m^2, position = (0.3 m, 0 m, 0 m) }}
    rigid w {{ inertia = 3 kg*m^2, mass = 80 kg, inertia_y = 2 kg*m^2, inertia_z = 2 kg*m^2, position = (0.3 m, 0.4 m, 0 m) }}
    bearing br on r {{ radial = 5e8 N/m, axial = 5e8 N/m, tilt = 1e6 N*m/rad }}
    bearing bp on p {{ radial = 5e8 N/m, axial = 5e8 N/m }}
    bearing bw on w {{ radial = 1e9 N/m, axial = 1e9 N/m, tilt = 1e7 N*m/rad }}
    shaft s: r -- p {{ diameter = dia, material = steel, G = shear, elements = 2{theory} }}
    gear z1 on p {{ radius = 0.1 m, pressure_angle = 20 deg }}
    gear z2 on w {{ radius = 0.3 m }}
    mesh m: z1 -- z2 {{ stiffness = 1e9 N/m, damping = 1e3 N*s/m }}
    motor m1: single_cage {{
        pole_pairs = 2, Rs = 171 mohm, Ls = 1.46 mH, Lm = 54.6 mH, Rr = 164 mohm, Lr = 1.46 mH
        rotor = r
        supply {{ voltage = 400 V, frequency = 50 Hz, connection = star }}
    }}
    load l on w {{ fan = 300 N*m at 50 rad/s }}
    damping rayleigh {{ alpha = 0 1/s, beta = 2e-5 s }}
}}
simulate startup {{ until = 0.1 s, grid = 1 ms, outputs = [torque(s, 1), force(m), speed(w)] }}"
    )
}

/// The Timoshenko shaft in the spatial transient: its sensitivities against extrapolated
/// central differences of whole runs, and the theory visible in the mesh force, while the
/// torsional transient does not see it at all.
#[test]
fn spatial_transient_with_a_squat_shaft_has_exact_sensitivities() {
    use drivec::simulate::{self, Sensitivities, Settings};
    let text = geared_drive("spatial", "");
    let m = model(&text);
    assert_eq!(m.shafts[0].beam, BeamTheory::Timoshenko);
    let sim = common::first_simulation(&m).clone();
    let (worst, compared) = common::trajectory_differences(&text, &sim, &["dia", "shear"]);
    eprintln!("spatial Timoshenko shaft: largest deviation {worst:.2e}, {compared} compared");
    let run = |dofs: &str, theory: &str| {
        let m = model(&geared_drive(dofs, theory));
        let sim = common::first_simulation(&m).clone();
        let settings = Settings {
            rtol: Some(1e-8),
            atol: Some(1e-10),
            sensitivities: Sensitivities::Off,
        };
        simulate::simulate(&m, &sim, &settings).unwrap()
    };
    let theories = [", beam = timoshenko", ", beam = euler_bernoulli"];
    let [t, e] = theories.map(|th| run("spatial", th));
    let force = |r: &simulate::Run| r.outputs[1].values.clone();
    assert_ne!(
        force(&t),
        force(&e),
        "the mesh force sees the shaft's bending"
    );
    let [t, e] = theories.map(|th| run("torsional", th));
    for (a, b) in t.outputs.iter().zip(&e.outputs) {
        assert_eq!(a.values, b.values, "{}", a.label);
    }
}

/// W0414 where a design variable carries a shaft's default theory across the rule, and
/// neither where the shaft names its theory nor where its bounds stay on one side.
#[test]
fn a_default_theory_that_the_bounds_switch_is_flagged() {
    let line = |bounds: &str, theory: &str| {
        format!(
            "import materials.steel
design d_line = 150 mm in {bounds}
drive d {{
    rigid a {{ inertia = 1 kg*m^2 }}
    rigid b {{ inertia = 2 kg*m^2 }}
    shaft line: a -- b {{ length = 3 m, diameter = d_line, material = steel{theory} }}
}}
modes free {{ count = 2 }}"
        )
    };
    let mut checked = 0;
    for (bounds, theory, flagged) in [
        ("120 mm .. 200 mm", "", true),
        ("120 mm .. 200 mm", ", beam = timoshenko", false),
        ("120 mm .. 155 mm", "", false),
        ("120 mm .. 200 mm", ", beam = euler_bernoulli", false),
    ] {
        let (_, c) = common::check_text(&line(bounds, theory));
        assert!(!c.has_errors());
        let warned = c.diagnostics.iter().any(|d| d.code == "W0414");
        assert_eq!(warned, flagged, "{bounds}{theory}");
        checked += 1;
    }
    assert_eq!(checked, 4);
}
