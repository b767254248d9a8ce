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
        }
    }
    assert_eq!(compared, 4 * 5 + 3 * 2);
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
    // 0 .. 12000 rpm in steps of 2000 and 0 .. 190 Hz in steps of 20 or 50.
    for tick in ["0", "2000", "4000", "10000", "50", "100"] {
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
