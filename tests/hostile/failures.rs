//! Every failure has a code that `drivec explain` knows, in human and JSON output, names the
//! cause by name and points the help at it. Also the command lines that must be refused.

use crate::files::study;
use crate::harness::{run_all, Case, Class, Outcome};
use crate::TWO_INERTIA;

/// The study drive with `from` replaced by `to` (which must be there).
fn study_with(from: &str, to: &str) -> String {
    let s = study();
    assert!(s.contains(from), "the study drive has {from:?}");
    s.replacen(from, to, 1)
}

fn case(name: &str, text: String) -> Case {
    Case::new(Class::Codes, name).file("m.drive", text)
}

/// A JSON line on stderr with the code, as `--format json` prints failures.
fn json_failure(code: &'static str) -> impl Fn(&Outcome) -> Result<(), String> {
    move |o| {
        let found = o.stderr.lines().any(|l| {
            serde_json::from_str::<serde_json::Value>(l)
                .is_ok_and(|v| v["code"] == code && v["severity"] == "error")
        });
        if found {
            Ok(())
        } else {
            Err(format!("no JSON line with code {code} on stderr"))
        }
    }
}

/// A motor on a rigid pair's pinion and the load on its wheel, with `output`.
fn rigid_pair(output: &str) -> String {
    format!(
        "import motors.sc15_400v
drive geared {{
    rigid motor {{ inertia = 0.1 kg*m^2 }}
    rigid pinion {{ inertia = 0.02 kg*m^2 }}
    spring coupling: motor -- pinion {{ torsion = 2e4 N*m/rad }}
    gear z1 on pinion {{ teeth = 21, module = 3 mm, pressure_angle = 20 deg }}
    rigid wheel {{ inertia = 1.8 kg*m^2 }}
    gear z2 on wheel {{ teeth = 86, module = 3 mm }}
    mesh m12: z1 -- z2 {{ stiffness = rigid }}
    motor m1: sc15_400v {{ rotor = pinion }}
    load mill on wheel {{ torque = 100 N*m }}
}}
simulate run {{ until = 0.05 s, outputs = [{output}] }}
modes free {{ count = 2 }}
"
    )
}

fn simulation_failures() -> Vec<Case> {
    let budget = || study_with("until = 1 s", "until = 1 s, max_steps = 10");
    let singular = || study_with("Lm = 54.6 mH", "Lm = 1e30 H");
    let overload = || {
        study_with("until = 1 s", "until = 1 s, initial = steady").replacen(
            "fan = 144 N*m at 1459 rpm",
            "torque = 1000 N*m",
            1,
        )
    };
    vec![
        case("simulate: the step budget", budget())
            .args("simulate m.drive")
            .exit(1)
            .code("E0506")
            .stderr_has("max_steps"),
        case("simulate --format json: the step budget", budget())
            .args("simulate m.drive --format json")
            .exit(1)
            .check(json_failure("E0506")),
        case("simulate --sens: the step budget", budget())
            .args("simulate m.drive --sens")
            .exit(1)
            .code("E0506"),
        case("simulate: a singular motor", singular())
            .args("simulate m.drive")
            .exit(1)
            .code("E0504")
            .stderr_has("motor `m1`")
            .stderr_lacks("named\n"),
        case("simulate --format json: a singular motor", singular())
            .args("simulate m.drive --format json")
            .exit(1)
            .check(json_failure("E0504")),
        case("simulate: no steady point under overload", overload())
            .args("simulate m.drive")
            .exit(1)
            .code("E0502"),
        case("simulate --format json: no steady point", overload())
            .args("simulate m.drive --format json")
            .exit(1)
            .check(json_failure("E0502")),
        case("sensitivity: the step budget", budget())
            .args("sensitivity m.drive")
            .exit(1)
            .code("E0506"),
        case("sensitivity --format json: the step budget", budget())
            .args("sensitivity m.drive --format json")
            .exit(1)
            .check(json_failure("E0506")),
        case(
            "simulate: a load that drives the train away",
            study_with("fan = 144 N*m at 1459 rpm", "torque = -1e12 N*m"),
        )
        .args("simulate m.drive")
        .exit(1)
        .code("E0507")
        .stderr_has("rotor `rotor` of motor `m1`"),
        case(
            "simulate: a load in the wrong unit runs away, not singular",
            study_with("fan = 144 N*m at 1459 rpm", "torque = -1e100 N*m"),
        )
        .args("simulate m.drive")
        .exit(1)
        .code("E0507")
        .stderr_lacks("inductances"),
        case(
            "simulate: a load at the edge of the numbers runs away",
            study_with("fan = 144 N*m at 1459 rpm", "torque = -1e300 N*m"),
        )
        .args("simulate m.drive")
        .exit(1)
        .code("E0507"),
        case(
            "simulate --sens: a sensitivity to an event's time",
            study_with(
                "design J_rotor",
                "design t_step = 0.5 s in 80 % .. 120 %\n\ndesign J_rotor",
            )
            .replacen(
                "fan = 144 N*m at 1459 rpm",
                "fan = 144 N*m at 1459 rpm, step = +30 % at t_step",
                1,
            )
            .replacen("vary k_c, J_rotor\n}", "vary k_c, J_rotor, t_step\n}", 1),
        )
        .args("simulate m.drive --sens")
        .exit(1)
        .code("E0508")
        .stderr_has("out of `vary`"),
        case(
            "simulate: a rigid mesh between motor and load",
            rigid_pair("speed(wheel)"),
        )
        .args("simulate m.drive")
        .exit(1)
        .code("E0462")
        .stderr_has("rigid mesh `m12`")
        .stderr_has("give mesh `m12` a stiffness"),
        case(
            "modes: a rigid mesh between motor and load",
            rigid_pair("speed(wheel)"),
        )
        .args("modes m.drive")
        .exit(0),
        case(
            "simulate: the force of a rigid mesh",
            rigid_pair("force(m12)").replacen("rotor = pinion", "rotor = motor", 1),
        )
        .args("simulate m.drive")
        .exit(1)
        .code("E0501")
        .stderr_has("rigid mesh `m12`"),
        case("simulate: no output file after a failure", budget())
            .args("simulate m.drive --out run --svg plot.svg")
            .exit(1)
            .code("E0506"),
        case("simulate: a failure with stderr full", budget())
            .args("simulate m.drive")
            .stderr_full()
            .exit(1),
    ]
}

fn optimization_failures() -> Vec<Case> {
    let late = || study_with("switch_on = 0 s", "switch_on = 0.9 s");
    vec![
        case("optimize: the motor switches on after the window", late())
            .args("optimize m.drive")
            .exit(1)
            .code("E0602")
            .stderr_has("switched on at 0.9 s")
            .stderr_lacks("narrow the design bounds"),
        case("optimize --format json: no peak in the window", late())
            .args("optimize m.drive --format json")
            .exit(1)
            .check(json_failure("E0602")),
        case(
            "optimize: a flat objective",
            study_with(
                "0.8 s)\n    vary k_c\n    max_iterations",
                "0.0001 s)\n    vary k_c\n    max_iterations",
            ),
        )
        .args("optimize m.drive")
        .exit(1)
        .code("E0602")
        .stderr_has("widen it"),
        case(
            "optimize: a trial point the model rejects",
            study_with("torsion = k_c,", "torsion = k_c - 10 kN*m/rad,"),
        )
        .args("optimize m.drive")
        .exit(1)
        .code("E0601")
        .stderr_has("narrow the bounds"),
        case(
            "optimize: the start fails to simulate",
            study_with("until = 1 s", "until = 1 s, max_steps = 10"),
        )
        .args("optimize m.drive")
        .exit(1)
        .code("E0506")
        .stderr_has("start values")
        .stderr_lacks("narrow the design bounds"),
        case(
            "optimize --out: nothing written on failure",
            study_with("switch_on = 0 s", "switch_on = 0.9 s"),
        )
        .args("optimize m.drive --out best")
        .exit(1)
        .code("E0602"),
    ]
}

fn refused_command_lines() -> Vec<Case> {
    let usage = |name: &str, line: &str| {
        Case::new(Class::Codes, name)
            .file("m.drive", study())
            .args(line)
            .exit(2)
    };
    vec![
        usage("modes --count 0", "modes m.drive --count 0"),
        usage("modes --count -1", "modes m.drive --count -1"),
        usage("modes --count 1e9", "modes m.drive --count 1000000000"),
        usage("simulate --atol inf", "simulate m.drive --atol inf"),
        usage("simulate --atol nan", "simulate m.drive --atol nan"),
        usage("simulate --atol 0", "simulate m.drive --atol 0"),
        usage("simulate --atol 1", "simulate m.drive --atol 1"),
        usage("simulate --rtol -1e-6", "simulate m.drive --rtol -1e-6"),
        usage("simulate --rtol 0.5", "simulate m.drive --rtol 0.5"),
        usage("simulate --rtol inf", "simulate m.drive --rtol inf"),
        usage("explain --list with a code", "explain --list E0301"),
        usage("explain an unknown code", "explain E9999"),
        usage(
            "simulate an unknown analysis",
            "simulate m.drive --analysis nothing",
        ),
        usage(
            "modes an unknown analysis",
            "modes m.drive --analysis nothing",
        ),
        usage(
            "optimize an unknown analysis",
            "optimize m.drive --analysis nothing",
        ),
        Case::new(Class::Codes, "explain a lower-case code")
            .args("explain e0301")
            .exit(0)
            .stdout_has("E0301"),
        Case::new(Class::Codes, "explain a run-time code")
            .args("explain E0503")
            .exit(0)
            .stdout_has("step size collapsed"),
        Case::new(Class::Codes, "a check with errors and stderr full")
            .file("bad.drive", "rigid n1 { inertia = 5 kg }\n")
            .args("check bad.drive")
            .stderr_full()
            .exit(1),
        Case::new(Class::Codes, "check --format json of an error")
            .file("bad.drive", TWO_INERTIA.replacen("= J_rotor", "= 5 kg", 1))
            .args("check --format json bad.drive")
            .exit(1)
            .code("E0301"),
        Case::new(Class::Codes, "simulate --format json of a model error")
            .file("bad.drive", TWO_INERTIA.replacen("= J_rotor", "= 5 kg", 1))
            .args("simulate --format json bad.drive")
            .exit(1)
            .check(|o| {
                let ok = o.stderr.lines().any(|l| {
                    serde_json::from_str::<serde_json::Value>(l).is_ok_and(|v| v["code"] == "E0301")
                });
                if ok && o.stdout.is_empty() {
                    Ok(())
                } else {
                    Err("the model's error is not a JSON line on stderr".into())
                }
            }),
    ]
}

/// The coupled modes (`modes --motor`) without a motor or an operating point.
fn coupled_modes_failures() -> Vec<Case> {
    let overload = || study_with("fan = 144 N*m at 1459 rpm", "torque = 1000 N*m");
    let motorless = "drive d {\n    rigid a { inertia = 1 kg*m^2 }\n    rigid b { inertia = 2 kg*m^2 }\n    spring s: a -- b { torsion = 1e4 N*m/rad }\n}\n".to_string();
    vec![
        case("modes --motor: no steady point under overload", overload())
            .args("modes m.drive --motor")
            .exit(1)
            .code("E0457")
            .stderr_has("breakdown torque"),
        case("modes --motor --format json: no steady point", overload())
            .args("modes m.drive --motor --format json")
            .exit(1)
            .check(json_failure("E0457")),
        case("modes --motor: a drive without a motor", motorless)
            .args("modes m.drive --motor")
            .exit(1)
            .code("E0456")
            .stderr_has("no motor"),
        case(
            "modes --motor on a block with speeds",
            format!(
                "{}\nmodes spinning {{ speeds = 0 rpm .. 1500 rpm, steps = 3 }}\n",
                study()
            ),
        )
        .args("modes m.drive --analysis spinning --motor")
        .exit(1)
        .code("E0436")
        .stderr_has("separate analyses"),
        case("modes --motor: the svg of the mechanical shapes", study())
            .args("modes m.drive --motor --svg modes.svg")
            .writes("modes.svg")
            .stdout_has("electromechanical modes of drive")
            .exit(0),
    ]
}

/// Every code of the commands that compute is asserted by some case here.
#[test]
fn every_failure_has_a_code() {
    let mut cases = simulation_failures();
    cases.extend(coupled_modes_failures());
    cases.extend(optimization_failures());
    cases.extend(refused_command_lines());
    run_all(cases);
}
