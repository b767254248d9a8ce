//! Modes at speed against closed forms.

mod common;

use drivec::assemble;
use drivec::modal::whirl::{Spinning, Whirl};
use drivec::model::DofSet;

/// A rigid rotor on a bearing that holds its translations and tilts (Friswell, Penny, Garvey &
/// Lees, "Dynamics of Rotating Machines", 2010, section 3.5: the rigid rotor's conical modes):
/// with polar inertia `J_p`, diametral `J_d` and tilt stiffness `k_t`, the tilts obey
/// `J_d r_y'' + J_p W r_z' + k_t r_y = 0`, `J_d r_z'' - J_p W r_y' + k_t r_z = 0`, so
/// `omega = sqrt(a^2 + k_t / J_d) +/- a` with `a = J_p W / (2 J_d)`: forward above, backward
/// below. The translations, free of the spin, stay at `sqrt(k / m)`; the axial mode too.
#[test]
fn a_rigid_rotor_whirls_forward_and_backward_as_its_closed_form() {
    let (jp, jd, m, k, kt, kx): (f64, f64, f64, f64, f64, f64) =
        (0.8, 0.5, 120.0, 4.0e7, 2.0e5, 9.0e7);
    let text = format!(
        "import motors.sc15_400v
drive rotor_on_bearing {{
    dofs = spatial
    rigid rotor {{ inertia = {jp} kg*m^2, inertia_y = {jd} kg*m^2, inertia_z = {jd} kg*m^2, mass = {m} kg }}
    spring b1: rotor -- ground {{ radial = {k} N/m, axial = {kx} N/m, tilt = {kt} N*m/rad }}
    motor m1: sc15_400v {{ rotor = rotor }}
}}
"
    );
    let model = common::model(&text);
    let sys = assemble::assemble(&model, DofSet::Spatial).unwrap();
    let spinning = Spinning::new(&model, sys);
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut compared = 0;
    for w in [0.0, 150.0, 400.0, 1500.0] {
        let modes = spinning.modes_at(w, 5, 1).unwrap();
        let a = jp * w / (2.0 * jd);
        let root = (a * a + kt / jd).sqrt();
        let mut want = vec![
            ((root - a) / two_pi, Whirl::Backward),
            ((root + a) / two_pi, Whirl::Forward),
            ((k / m).sqrt() / two_pi, Whirl::None),
            ((k / m).sqrt() / two_pi, Whirl::None),
            ((kx / m).sqrt() / two_pi, Whirl::None),
        ];
        want.sort_by(|x, y| x.0.total_cmp(&y.0));
        assert_eq!(modes.len(), want.len());
        for (got, (f, whirl)) in modes.iter().zip(&want) {
            assert!(
                (got.frequency - f).abs() <= 1e-9 * f,
                "at {w} rad/s: {} Hz vs {f} Hz",
                got.frequency
            );
            compared += 1;
            // A tilt mode whirls; the lateral translations at speed are a degenerate pair
            // whose orbits the solver may mix (no gyroscopic coupling separates them), so only
            // the tilt modes' senses are checked.
            if *whirl != Whirl::None && w > 0.0 {
                assert_eq!(got.whirl, *whirl, "at {w} rad/s, {f} Hz");
                compared += 1;
            }
            // The axial mode has no lateral motion at all: it does not whirl.
            if (f - (kx / m).sqrt() / two_pi).abs() <= 1e-9 * f {
                assert_eq!(got.whirl, Whirl::None, "the axial mode at {w} rad/s");
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 4 * 5 + 3 * 2 + 4);
}

/// The critical speeds of the same rigid rotor with `J_p < J_d` (a long rotor), where a tilt
/// mode meets the excitation `n W`: backward at `W = sqrt(k_t / (n^2 J_d + n J_p))`, forward
/// at `W = sqrt(k_t / (n^2 J_d - n J_p))` (from `omega = sqrt(a^2 + k_t / J_d) -/+ a = n W`,
/// Friswell et al. 2010, section 3.5); the axial mode at `W = sqrt(k_x / m) / n`.
#[test]
fn the_rigid_rotors_critical_speeds_are_its_closed_form() {
    let (jp, jd, m, k, kt, kx): (f64, f64, f64, f64, f64, f64) =
        (0.3, 0.5, 120.0, 4.0e7, 2.0e5, 9.0e7);
    let text = format!(
        "import motors.sc15_400v
drive long_rotor {{
    dofs = spatial
    rigid rotor {{ inertia = {jp} kg*m^2, inertia_y = {jd} kg*m^2, inertia_z = {jd} kg*m^2, mass = {m} kg }}
    spring b1: rotor -- ground {{ radial = {k} N/m, axial = {kx} N/m, tilt = {kt} N*m/rad }}
    motor m1: sc15_400v {{ rotor = rotor }}
}}
"
    );
    let model = common::model(&text);
    let speeds: Vec<f64> = (0..25).map(|i| 50.0 * f64::from(i)).collect();
    let c = drivec::modal::campbell::campbell(&model, DofSet::Spatial, 5, &speeds, &[1.0, 2.0])
        .unwrap();
    let mut want = Vec::new();
    for n in [1.0f64, 2.0] {
        want.push((
            (kt / (n * n * jd + n * jp)).sqrt(),
            n,
            Some(Whirl::Backward),
        ));
        want.push(((kt / (n * n * jd - n * jp)).sqrt(), n, Some(Whirl::Forward)));
        want.push(((kx / m).sqrt() / n, n, None));
    }
    let mut compared = 0;
    for (w, n, whirl) in &want {
        let hit = c
            .critical
            .iter()
            .find(|x| (x.speed - w).abs() <= 1e-7 * w && c.excitations[x.excitation].order == *n)
            .unwrap_or_else(|| {
                panic!(
                    "no critical speed at {w} rad/s, order {n}: {:?}",
                    c.critical
                )
            });
        assert!(
            (hit.frequency - n * w / (2.0 * std::f64::consts::PI)).abs() <= 1e-7 * hit.frequency
        );
        if let Some(whirl) = whirl {
            assert_eq!(hit.whirl, *whirl, "at {w} rad/s");
        }
        compared += 1;
    }
    assert_eq!(compared, 6);
}

/// At standstill the first-order form's frequencies are the symmetric solver's (`modes` at
/// rest), in the planar set of the paper study's drive with its shafts, gears and planetary
/// set; and in the torsional set, where nothing tilts, they do not move with speed. The
/// first-order form is not refined as the modes at rest are: beside the study's stiff meshes
/// it agrees to about 1.3e-7 relative (the 62.5 Hz mode), so the bound is 1e-6.
#[test]
fn at_rest_and_in_torsion_the_spinning_modes_are_the_modes_at_rest() {
    let model = common::model(include_str!("../examples/paper_study.drive"));
    let mut compared = 0;
    for (set, speeds) in [
        (DofSet::Planar, vec![0.0]),
        (DofSet::Torsional, vec![0.0, 80.0, 160.0]),
    ] {
        let rest = drivec::modal::modes(&model, set, 14).unwrap();
        let elastic: Vec<f64> = rest
            .modes
            .iter()
            .filter(|m| !m.rigid_body)
            .map(|m| m.frequency)
            .collect();
        let c =
            drivec::modal::campbell::campbell(&model, set, elastic.len(), &speeds, &[1.0]).unwrap();
        assert_eq!(c.rigid_body_modes, rest.rigid_body_modes);
        for modes in &c.modes {
            assert_eq!(modes.len(), elastic.len());
            for (got, want) in modes.iter().zip(&elastic) {
                assert!(
                    (got.frequency - want).abs() <= 1e-6 * want,
                    "{set:?}: {} Hz vs {want} Hz",
                    got.frequency
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 40, "compared {compared}");
}

/// The Campbell SVG's structure: round-number ticks on both axes, every text anchored inside
/// the canvas, and one circle per critical speed.
#[test]
fn the_campbell_svg_has_ticks_and_keeps_its_labels_inside() {
    let text = "import motors.sc15_400v
drive long_rotor {
    dofs = spatial
    rigid rotor { inertia = 0.3 kg*m^2, inertia_y = 0.5 kg*m^2, inertia_z = 0.5 kg*m^2, mass = 120 kg }
    spring b1: rotor -- ground { radial = 4e7 N/m, axial = 9e7 N/m, tilt = 2e5 N*m/rad }
    motor m1: sc15_400v { rotor = rotor }
}
";
    let model = common::model(text);
    let speeds: Vec<f64> = (0..13).map(|i| 100.0 * f64::from(i)).collect();
    let c = drivec::modal::campbell::campbell(&model, DofSet::Spatial, 5, &speeds, &[1.0, 2.0])
        .unwrap();
    let mut svg = Vec::new();
    drivec::report::campbell_svg::write(&model, &c, &mut svg).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let number = |s: &str, key: &str| -> Option<f64> {
        let at = s.find(&format!(" {key}=\""))? + key.len() + 3;
        s[at..].split('"').next()?.parse().ok()
    };
    let (w, h) = (
        number(&svg, "width").unwrap(),
        number(&svg, "height").unwrap(),
    );
    let mut texts = 0;
    let mut labels = Vec::new();
    for piece in svg.split("<text").skip(1) {
        let (x, y) = (number(piece, "x").unwrap(), number(piece, "y").unwrap());
        let content = piece.split('>').nth(1).unwrap().split('<').next().unwrap();
        assert!(
            (0.0..=w).contains(&x) && (0.0..=h).contains(&y),
            "{content} at ({x}, {y})"
        );
        assert!(!content.contains("e-"), "round-off label {content}");
        labels.push(content.to_string());
        texts += 1;
    }
    // 0 .. 11459 rpm in steps of 2000 and 0 .. 190 Hz in steps of 20.
    for tick in ["0", "2000", "4000", "10000", "20", "100", "180"] {
        assert!(
            labels.iter().any(|l| l == tick),
            "no tick {tick}: {labels:?}"
        );
    }
    assert_eq!(svg.matches("<circle").count(), c.critical.len());
    assert!(
        c.critical.len() >= 6 && texts > 20,
        "{} critical, {texts} texts",
        c.critical.len()
    );
}

/// The sensitivities of the rigid rotor's tilt critical speeds to its tilt stiffness and its
/// polar and diametral inertias against the closed form's derivatives: with
/// `W = sqrt(k_t / D)`, `D = n^2 J_d -/+ n J_p` (forward, backward), `dW/dk_t = W / (2 k_t)`,
/// `dW/dJ_d = -n^2 W / (2 D)` and `dW/dJ_p = +/- n W / (2 D)`.
#[test]
fn critical_speed_sensitivities_are_the_closed_forms_derivatives() {
    let (jp, jd, kt): (f64, f64, f64) = (0.3, 0.5, 2.0e5);
    let text = format!(
        "import motors.sc15_400v
design k_t = {kt} N*m/rad in 50 % .. 200 %
design J_p = {jp} kg*m^2 in 50 % .. 150 %
design J_d = {jd} kg*m^2 in 50 % .. 150 %
drive long_rotor {{
    dofs = spatial
    rigid rotor {{ inertia = J_p, inertia_y = J_d, inertia_z = J_d, mass = 120 kg }}
    spring b1: rotor -- ground {{ radial = 4e7 N/m, axial = 9e7 N/m, tilt = k_t }}
    motor m1: sc15_400v {{ rotor = rotor }}
}}
"
    );
    let model = common::model(&text);
    let speeds: Vec<f64> = (0..25).map(|i| 50.0 * f64::from(i)).collect();
    let c = drivec::modal::campbell::campbell(&model, DofSet::Spatial, 5, &speeds, &[1.0, 2.0])
        .unwrap();
    let mut compared = 0;
    for n in [1.0f64, 2.0] {
        for forward in [true, false] {
            let d = n * n * jd - if forward { n * jp } else { -n * jp };
            let w = (kt / d).sqrt();
            let want = [
                w / (2.0 * kt),
                if forward { 1.0 } else { -1.0 } * n * w / (2.0 * d),
                -n * n * w / (2.0 * d),
            ];
            let hit = c
                .critical
                .iter()
                .find(|x| (x.speed - w).abs() <= 1e-7 * w && c.excitations[x.excitation].order == n)
                .expect("the critical speed");
            assert_eq!(hit.sensitivities.len(), 3);
            for ((_, got), want) in hit.sensitivities.iter().zip(want) {
                assert!(
                    (got - want).abs() <= 1e-6 * want.abs(),
                    "n {n}, forward {forward}: {got} vs {want}"
                );
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 12);
}

/// An overhung disc on a squat (Timoshenko) shaft between two bearings: the sensitivities of
/// its critical speeds to the shaft's diameter (stiffness, mass and gyroscopic matrix of the
/// beam) and to the disc's inertias against central differences of whole Campbell solves.
#[test]
fn critical_speed_sensitivities_of_a_shaft_match_central_differences() {
    let text = "import motors.sc15_400v
import materials.steel
design d_s = 0.06 m in 50 % .. 150 %
design J_disc = 0.9 kg*m^2 in 50 % .. 150 %
design J_dia = 0.5 kg*m^2 in 50 % .. 150 %
drive overhung {
    dofs = planar
    rigid rotor { inertia = 0.05 kg*m^2, mass = 20 kg }
    node nb {}
    rigid disc { inertia = J_disc, inertia_y = J_dia, inertia_z = J_dia, mass = 60 kg }
    shaft s1: rotor -- nb { length = 0.3 m, diameter = d_s, material = steel, elements = 3 }
    shaft s2: nb -- disc { length = 0.25 m, diameter = d_s, material = steel, elements = 2 }
    bearing b1 on rotor { radial = 2e8 N/m }
    bearing b2 on nb { radial = 2e8 N/m }
    motor m1: sc15_400v { rotor = rotor }
}
";
    let speeds: Vec<f64> = (0..21).map(|i| 40.0 * f64::from(i)).collect();
    let run = |text: &str| {
        let model = common::model(text);
        drivec::modal::campbell::campbell(&model, DofSet::Planar, 4, &speeds, &[1.0]).unwrap()
    };
    let base = run(text);
    assert!(
        !base.critical.is_empty(),
        "no critical speed below 800 rad/s"
    );
    // The critical speeds are converged to 1e-9, so a step of 1e-3 keeps the differences'
    // noise at 1e-6 and their truncation near 1e-6 too.
    let h = 1e-3;
    let mut compared = 0;
    for (k, name) in ["d_s", "J_disc", "J_dia"].into_iter().enumerate() {
        let (up, down) = (
            run(&common::with_design(text, name, 1.0 + h)),
            run(&common::with_design(text, name, 1.0 - h)),
        );
        let nominal = common::model(text).designs[k].nominal;
        for (i, x) in base.critical.iter().enumerate() {
            let (u, d) = (&up.critical[i], &down.critical[i]);
            assert_eq!((u.mode, u.excitation), (x.mode, x.excitation));
            let fd = (u.speed - d.speed) / (2.0 * h * nominal);
            let got = x.sensitivities[k].1;
            assert!(
                (got - fd).abs() <= 1e-5 * x.speed / nominal,
                "{name}, critical {i} at {} rad/s: {got} vs {fd}",
                x.speed
            );
            compared += 1;
        }
    }
    assert!(compared >= 6, "compared {compared}");
}
