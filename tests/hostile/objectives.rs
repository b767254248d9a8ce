//! Careless objectives (issue 14, section 3): outputs of different units without a
//! normalization, references that do not fit their outputs, integrals over windows outside the
//! run, separations that make no sense, a reference that is zero, and a drive still running up
//! where the window or the run ends (a warning, in human and JSON output).

use super::harness::{run_all, Case, Class, Outcome};
use super::{two_inertia_until, TWO_INERTIA};
use serde_json::Value;

/// The tutorial drive with `block` added.
fn with(block: &str) -> String {
    format!("{TWO_INERTIA}\n{block}\n")
}

fn check(name: &str, text: String) -> Case {
    Case::new(Class::Reject, name)
        .file("m.drive", text)
        .args("check m.drive")
}

fn error(name: &str, code: &str, block: &str) -> Case {
    check(name, with(block)).exit(1).code(code)
}

fn study(objective: &str) -> String {
    format!("sensitivity s {{\n    objective = {objective}\n    vary k_c\n}}")
}

fn optimization(objective: &str) -> String {
    format!("optimize o {{\n    minimize max {objective}\n    vary k_c\n    max_iterations = 2\n}}")
}

fn rejected() -> Vec<Case> {
    vec![
        error(
            "a torque and a current without normalize",
            "E0427",
            &optimization("peaks(torque(coupling)^2, current(m1)^2, count = 3)"),
        ),
        error(
            "an integral of a torque and a speed without normalize",
            "E0427",
            &study("integral(torque(coupling)^2, speed(rotor)^2)"),
        ),
        error(
            "normalize with one reference for two outputs",
            "E0428",
            &study("peaks(torque(coupling)^2, current(m1)^2, normalize = [1 kN*m])"),
        ),
        error(
            "normalize with three references for two outputs",
            "E0428",
            &study("peaks(torque(coupling)^2, current(m1)^2, normalize = [1 kN*m, 300 A, 2 A])"),
        ),
        error(
            "normalize with an empty list",
            "E0428",
            &study("peaks(torque(coupling)^2, normalize = [])"),
        ),
        error(
            "normalize with the references swapped",
            "E0428",
            &optimization(
                "integral(torque(coupling)^2, current(m1)^2, normalize = [300 A, 1 kN*m])",
            ),
        ),
        error(
            "normalize with a plain number for a torque",
            "E0428",
            &study("peaks(torque(coupling)^2, normalize = [1000])"),
        ),
        error(
            "normalize with a zero reference",
            "E0401",
            &study("peaks(torque(coupling)^2, normalize = [0 N*m])"),
        ),
        error(
            "normalize = stat (a slip of start)",
            "E0414",
            &study("peaks(torque(coupling)^2, normalize = stat)"),
        ),
        error(
            "an integral over a window past the run",
            "E0402",
            &optimization("integral(torque(coupling)^2, window = 1 s .. 4 s)"),
        ),
        error(
            "an integral over a window before the start",
            "E0402",
            &study("integral(torque(coupling)^2, window = -1 s .. 1 s)"),
        ),
        error(
            "an integral over an empty window",
            "E0404",
            &study("integral(torque(coupling)^2, window = 1 s .. 1 s)"),
        ),
        error(
            "an integral with a separation",
            "E0207",
            &study("integral(torque(coupling)^2, separation = 50 ms)"),
        ),
        error(
            "a negative separation",
            "E0401",
            &study("peaks(torque(coupling)^2, count = 3, separation = -1 ms)"),
        ),
        error(
            "a separation in metres",
            "E0301",
            &study("peaks(torque(coupling)^2, count = 3, separation = 50 mm)"),
        ),
        error(
            "minimize mean(...), which is no objective",
            "E0414",
            &optimization("mean(torque(coupling)^2)"),
        ),
        check(
            "a torque and a current normalized by their start",
            with(&study(
                "peaks(torque(coupling)^2, current(m1)^2, normalize = start)",
            )),
        )
        .exit(0)
        .stderr_lacks("error["),
    ]
}

/// The motor switched on after the window: the output is zero throughout it, so with
/// `normalize = start` there is no reference to divide by, and its integral is nothing to
/// lower.
fn zero_outputs() -> Vec<Case> {
    let late = TWO_INERTIA.replacen("switch_on = 0 s", "switch_on = 1 s", 1);
    assert_ne!(late, TWO_INERTIA);
    let case = |name: &str, objective: &str, says: &'static str| {
        Case::new(Class::Codes, name)
            .file("m.drive", format!("{late}\n{}\n", optimization(objective)))
            .args("optimize m.drive")
            .exit(1)
            .code("E0602")
            .stderr_has("`torque(coupling)` is zero throughout the window")
            .stderr_has(says)
    };
    vec![
        case(
            "optimize: normalize = start over a window before the switch-on",
            "integral(torque(coupling)^2, window = 0 s .. 0.5 s, normalize = start)",
            "no reference",
        ),
        case(
            "optimize: an integral over a window before the switch-on",
            "integral(torque(coupling)^2, window = 0 s .. 0.5 s)",
            "nothing to lower",
        ),
    ]
}

fn stdout_json(o: &Outcome) -> Result<Value, String> {
    serde_json::from_str(&o.stdout).map_err(|e| format!("stdout is not JSON: {e}"))
}

/// A W0602 warning in the result document, naming the motor.
fn warned_in_json(o: &Outcome) -> Result<(), String> {
    let v = stdout_json(o)?;
    let w = v["warnings"]
        .as_array()
        .ok_or("no `warnings` in the JSON")?;
    match w.first() {
        Some(w) if w["code"] == "W0602" && w["motor"] == "m1" => Ok(()),
        _ => Err(format!("warnings: {w:?}")),
    }
}

fn running_up() -> Vec<Case> {
    let short = two_inertia_until("0.5 s");
    let window = with(&study(
        "peaks(torque(coupling)^2, count = 2, window = 0 s .. 0.4 s)",
    ));
    let case = |name: &str, text: &str, args: &str| {
        Case::new(Class::Numerics, name)
            .file("m.drive", text)
            .args(args)
            .exit(0)
    };
    vec![
        case(
            "simulate: the run ends during the run-up",
            &short,
            "simulate m.drive",
        )
        .code("W0602")
        .stderr_has("raise `until`"),
        case(
            "simulate --format json: the run ends during the run-up",
            &short,
            "simulate m.drive --format json",
        )
        .check(warned_in_json),
        case(
            "simulate: the run ends after the run-up",
            TWO_INERTIA,
            "simulate m.drive",
        )
        .stderr_lacks("W0602"),
        case(
            "sensitivity: the window ends during the run-up",
            &window,
            "sensitivity m.drive",
        )
        .code("W0602")
        .stderr_has("extend the window"),
        case(
            "sensitivity --format json: the window ends during the run-up",
            &window,
            "sensitivity m.drive --format json",
        )
        .check(warned_in_json),
    ]
}

#[test]
fn careless_objectives() {
    let mut cases = rejected();
    cases.extend(zero_outputs());
    cases.extend(running_up());
    run_all(cases);
}
