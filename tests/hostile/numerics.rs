//! Numerics that failed silently (issue 13, section 6, and the modal part of section 3):
//! rigid-body modes from the connections rather than from a threshold on the eigenvalues,
//! frequencies beside stiff parts and light ones, coded modal failures that name their
//! cause, and steady starts whose step size collapsed or whose first step was 1e-143 s.
//! Where a number matters, the case reads `--format json`.

use super::harness::{run_all, Case, Class, Outcome};
use super::{PAPER_STUDY, TWO_INERTIA};
use serde_json::Value;

fn case(name: &str) -> Case {
    Case::new(Class::Numerics, name)
}

fn json(o: &Outcome) -> Result<Value, String> {
    serde_json::from_str(&o.stdout).map_err(|e| format!("stdout is not JSON: {e}"))
}

/// The paper study with its stage-1 mesh stiffness replaced.
fn paper_with_mesh(k: &str) -> String {
    let nominal = "design k_m12 = 2.4e9 N/m";
    assert!(PAPER_STUDY.contains(nominal));
    PAPER_STUDY.replacen(nominal, &format!("design k_m12 = {k} N/m"), 1)
}

/// `modes` in JSON: `rigid` rigid-body modes, the first elastic one at `f` Hz to a relative
/// tolerance (when given), finite energy shares, the warnings' codes as given.
fn modes_json(
    name: &str,
    text: String,
    args: &str,
    rigid: u64,
    f: Option<(f64, f64)>,
    warnings: &'static [&'static str],
) -> Case {
    case(name)
        .file("m.drive", text)
        .args(&format!("modes m.drive --format json {args}"))
        .exit(0)
        .check(move |o| {
            let v = json(o)?;
            let modes = v["modes"].as_array().ok_or("no modes")?;
            let flagged = modes.iter().filter(|m| m["rigid_body"] == true).count();
            if flagged as u64 != rigid {
                return Err(format!("{flagged} modes flagged rigid, expected {rigid}"));
            }
            let first = modes
                .get(rigid as usize)
                .and_then(|m| m["frequency_hz"].as_f64());
            match (first, f) {
                (Some(_), None) => {}
                (Some(x), Some((f, tolerance))) if (x - f).abs() <= tolerance * f => {}
                (other, _) => {
                    return Err(format!(
                        "first elastic mode at {other:?} Hz, expected {f:?}"
                    ))
                }
            }
            for m in modes {
                for key in ["strain_energy", "kinetic_energy"] {
                    let finite = m[key]
                        .as_array()
                        .is_some_and(|s| s.iter().all(|x| x["share"].as_f64().is_some()));
                    if !finite {
                        return Err(format!("mode {}: {key} not finite", m["mode"]));
                    }
                }
            }
            let found = v["rigid_body_modes"].as_u64();
            if found != Some(rigid) {
                return Err(format!("rigid_body_modes {found:?}, expected {rigid}"));
            }
            let codes: Vec<&str> = v["warnings"]
                .as_array()
                .ok_or("no warnings list")?
                .iter()
                .filter_map(|w| w["code"].as_str())
                .collect();
            if codes != warnings {
                return Err(format!("warnings {codes:?}, expected {warnings:?}"));
            }
            Ok(())
        })
}

/// A failing `modes` run: exit 1, `code`, and the named part in the message.
fn modes_fails(name: &str, text: &str, args: &str, code: &str, names: &'static str) -> Case {
    case(name)
        .file("m.drive", text)
        .args(&format!("modes m.drive {args}"))
        .exit(1)
        .code(code)
        .stderr_has(names)
        .stderr_lacks("node 0")
}

/// `simulate --format json` that must finish within `steps` steps and `failures` Newton
/// failures.
fn steady(name: &str, text: String, args: &str, steps: u64, failures: u64) -> Case {
    case(name)
        .file("m.drive", text)
        .args(&format!("simulate m.drive --format json {args}"))
        .exit(0)
        .check(move |o| {
            let v = json(o)?;
            let s = &v["stats"];
            let (n, f) = (s["steps"].as_u64(), s["newton_failures"].as_u64());
            match (n, f) {
                (Some(n), Some(f)) if n <= steps && f <= failures => Ok(()),
                _ => Err(format!(
                    "{n:?} steps and {f:?} Newton failures, at most {steps} and {failures}"
                )),
            }
        })
}

/// The tutorial with its start from the steady point, until `until`.
fn tutorial_steady(until: &str) -> String {
    let text = TWO_INERTIA.replacen(
        "until = 3 s ",
        &format!("until = {until}, initial = steady "),
        1,
    );
    assert_ne!(text, TWO_INERTIA);
    text
}

/// A 315 kW double-cage motor driving a fan at its rated point, started steady for 20 ms.
const DOUBLE_CAGE: &str = "import motors.dc315_690v
drive d {
    rigid rotor { inertia = 5 kg*m^2 }
    rigid drum { inertia = 20 kg*m^2 }
    spring coupling: rotor -- drum { torsion = 1e6 N*m/rad, damping = 200 N*m*s/rad }
    motor m1: dc315_690v { rotor = rotor }
    load fan on drum { fan = 2025.5 N*m at 1485.06 rpm }
}
simulate run { until = 20 ms, initial = steady, outputs = [torque(coupling), speed(rotor)] }
";

/// Three inertias, the first two joined by a spring of `k1`, the last by 1e5 N*m/rad.
fn three_inertias(k1: &str) -> String {
    format!(
        "drive d {{ rigid a {{ inertia = 0.4 kg*m^2 }} rigid b {{ inertia = 6 kg*m^2 }}
         rigid c {{ inertia = 1 kg*m^2 }} spring s1: a -- b {{ torsion = {k1} N*m/rad }}
         spring s2: b -- c {{ torsion = 1e5 N*m/rad }} }}
         modes free {{ count = 3 }}"
    )
}

/// A pinion and a wheel meshed at `k`, the wheel driving a third inertia through a spring.
fn geared(k: &str) -> String {
    format!(
        "drive d {{ rigid a {{ inertia = 0.4 kg*m^2 }} rigid b {{ inertia = 6 kg*m^2 }}
         rigid c {{ inertia = 1 kg*m^2 }}
         gear z1 on a {{ radius = 0.1 m, pressure_angle = 20 deg }} gear z2 on b {{ radius = 0.35 m }}
         mesh m: z1 -- z2 {{ stiffness = {k} N/m }} spring s: b -- c {{ torsion = 1e5 N*m/rad }} }}
         modes free {{ count = 3 }}"
    )
}

/// A free shaft of `elements` beams in `set` between two small rigid bodies.
fn free_shaft(set: &str, elements: usize, count: usize) -> String {
    format!(
        "import materials.steel
         drive d {{ dofs = {set}
           rigid a {{ inertia = 1 kg*m^2, mass = 1 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
           rigid b {{ inertia = 1 kg*m^2, mass = 1 kg, inertia_y = 1 kg*m^2, inertia_z = 1 kg*m^2 }}
           shaft s: a -- b {{ length = 4 m, diameter = 100 mm, material = steel, elements = {elements} }} }}
         modes free {{ count = {count}, dofs = {set} }}"
    )
}

fn w(k: f64, ja: f64, jb: f64) -> f64 {
    (k * (1.0 / ja + 1.0 / jb)).sqrt() / (2.0 * std::f64::consts::PI)
}

fn modal_cases() -> Vec<Case> {
    // The paper study's 3.27 Hz mode, its value as the mesh stiffness tends to infinity.
    let paper_f2 = 3.268058;
    // A pinion of 0.4 kg*m^2 reflected through 3.5:1 onto 6 kg*m^2, against 1 kg*m^2.
    let reflected = w(1e5, 6.0 + 0.4 * 3.5 * 3.5, 1.0);
    vec![
        modes_json("paper study, mesh 1e18 N/m", paper_with_mesh("1e18"), "", 1, Some((paper_f2, 1e-6)), &[]),
        modes_json("paper study, mesh 1e16 N/m", paper_with_mesh("1e16"), "", 1, Some((paper_f2, 1e-6)), &[]),
        modes_json("paper study, mesh 1e25 N/m", paper_with_mesh("1e25"), "", 1, Some((paper_f2, 1e-6)), &[]),
        modes_json(
            "paper study, mesh 1e32 N/m: rounding reaches it",
            paper_with_mesh("1e32"),
            "--count 4",
            1,
            Some((paper_f2, 1e-4)),
            &["W0430"],
        ),
        modes_json("stiff pair beside a soft spring", three_inertias("1e20"), "", 1, Some((w(1e5, 6.4, 1.0), 1e-9)), &[]),
        modes_json("pinion reflected through a 1e18 N/m mesh", geared("1e18"), "", 1, Some((reflected, 1e-9)), &[]),
        modes_json("pinion reflected through a 1e26 N/m mesh", geared("1e26"), "", 1, Some((reflected, 1e-9)), &[]),
        modes_json(
            "two parts that turn freely of each other",
            "drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 1 kg*m^2 }
             rigid c { inertia = 1 kg*m^2 } rigid e { inertia = 1 kg*m^2 }
             spring s1: a -- b { torsion = 1e18 N*m/rad } spring s2: c -- e { torsion = 1e5 N*m/rad } }
             modes free { count = 4 }"
                .into(),
            "",
            2,
            Some((w(1e5, 1.0, 1.0), 1e-9)),
            &[],
        ),
        modes_json(
            "a drive held to the ground",
            "drive d { rigid a { inertia = 1 kg*m^2 } spring g: a -- ground { torsion = 1e5 N*m/rad } }
             modes free { count = 1 }"
                .into(),
            "",
            0,
            Some(((1e5f64).sqrt() / (2.0 * std::f64::consts::PI), 1e-12)),
            &[],
        ),
        // The first bending pair of the free round shaft: its y and z bending are equal.
        modes_json("free planar shaft, 100 elements", free_shaft("planar", 100, 8), "", 5, None, &[])
            .check(|o| {
                let v = json(o)?;
                let f = |i: usize| v["modes"][i]["frequency_hz"].as_f64().unwrap_or(f64::NAN);
                if (f(5) - f(6)).abs() <= 1e-9 * f(5) {
                    Ok(())
                } else {
                    Err(format!("the bending pair split: {} and {} Hz", f(5), f(6)))
                }
            }),
        modes_json("free spatial shaft", free_shaft("spatial", 12, 8), "", 6, None, &[]),
        modes_json(
            "a part of 1e-300 kg*m^2 follows its neighbour",
            "drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 2 kg*m^2 }
             rigid c { inertia = 1e-300 kg*m^2 }
             spring s: a -- b { torsion = 1e5 N*m/rad } spring s2: b -- c { torsion = 1e5 N*m/rad } }
             modes free { count = 3 }"
                .into(),
            "",
            1,
            Some((w(1e5, 1.0, 2.0), 1e-12)),
            &[],
        ),
        case("stiff spring beside 300 shaft elements: a named warning")
            .file(
                "m.drive",
                "import materials.steel
                 drive d { rigid a { inertia = 1 kg*m^2 } rigid b { inertia = 2 kg*m^2 }
                 rigid c { inertia = 3 kg*m^2 }
                 shaft s: a -- b { length = 2 m, diameter = 60 mm, material = steel, elements = 300 }
                 spring stiff: b -- c { torsion = 1e30 N*m/rad } }
                 modes free { count = 4 }",
            )
            .args("modes m.drive")
            .exit(0)
            .code("W0430")
            .stderr_has("`stiff`"),
        modes_fails(
            "a turned body of 1e300 and 1 kg*m^2",
            include_str!("../ui/modes_mass_range.drive"),
            "",
            "E0451",
            "`hub` (tilt_y)",
        ),
        modes_fails(
            "1e9 N*m/rad on 1e-300 kg*m^2",
            include_str!("../ui/modes_overflow.drive"),
            "",
            "E0452",
            "`blade` (torsion)",
        ),
        modes_fails(
            "a third of 6,006 coordinates' modes",
            include_str!("../ui/modes_too_large.drive"),
            "",
            "E0453",
            "at most 2001 modes",
        ),
        modes_fails(
            "equal bending pairs in the sparse solver",
            include_str!("../ui/modes_no_convergence.drive"),
            "",
            "E0454",
            "at least 669",
        ),
        modes_fails(
            "a sensitivity to 1e-300 kg*m^2",
            include_str!("../ui/modes_not_finite.drive"),
            "",
            "E0455",
            "`blade` (torsion)",
        ),
        modes_fails(
            "a modal failure in JSON mode still names its code",
            include_str!("../ui/modes_overflow.drive"),
            "--format json",
            "E0452",
            "`blade`",
        ),
    ]
}

fn steady_cases() -> Vec<Case> {
    let mut cases: Vec<Case> = ["1 s", "2 s", "3 s", "10 s", "60 s"]
        .iter()
        .map(|u| {
            steady(
                &format!("tutorial started steady until {u}"),
                tutorial_steady(u),
                "",
                25,
                10,
            )
        })
        .collect();
    cases.push(steady(
        "tutorial started steady until 3 s, with sensitivities",
        tutorial_steady("3 s"),
        "--sens",
        25,
        10,
    ));
    for rtol in ["1e-6", "1e-7", "1e-8"] {
        cases.push(steady(
            &format!("double cage started steady at rtol {rtol}"),
            DOUBLE_CAGE.into(),
            &format!("--rtol {rtol}"),
            15,
            3,
        ));
    }
    cases.push(
        steady(
            "double cage started steady: first step",
            DOUBLE_CAGE.into(),
            "--rtol 1e-8",
            15,
            3,
        )
        .check(|o| {
            let v = json(o)?;
            let t = v["times"].as_array().ok_or("no times")?;
            let first = t.get(1).and_then(Value::as_f64).unwrap_or(0.0);
            if first >= 1e-6 {
                Ok(())
            } else {
                Err(format!("first step {first:e} s"))
            }
        }),
    );
    cases
}

#[test]
fn numerics() {
    let mut cases = modal_cases();
    cases.extend(steady_cases());
    run_all(cases);
}
