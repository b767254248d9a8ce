//! `drivec sensitivity --variable` and `--resimulate`: a variable the block does not vary is a
//! usage error; a re-simulation that cannot be done fails with its cause's code, named by
//! the variable and its value; a value past a bound is warned about (W0605) and re-simulated;
//! an integral objective is re-simulated over the same window.

use crate::files::study;
use crate::harness::{run_all, Case, Class, Outcome};

fn m(name: &str, text: String) -> Case {
    Case::new(Class::Codes, name).file("m.drive", text)
}

/// The tutorial drive, 1 s long, with `extra` spliced in before its first `design J_rotor`
/// and a sensitivity block `s1` of `vary` at `increase`.
fn with(extra: &str, load: &str, vary: &str, increase: &str) -> String {
    let s = crate::two_inertia_until("1 s")
        .replacen("design J_rotor", &format!("{extra}\n\ndesign J_rotor"), 1)
        .replacen(
            "load fan_torque on impeller { fan = 144 N*m at 1459 rpm }",
            &format!("load fan_torque on impeller {{ fan = 144 N*m at 1459 rpm }}\n    {load}"),
            1,
        );
    format!(
        "{s}
sensitivity s1 {{
    simulation = startup
    objective = peaks(torque(coupling)^2, count = 3, window = 0 s .. 0.8 s)
    vary {vary}
    increase = {increase}
}}
"
    )
}

/// A JSON line on stderr with the code and severity.
fn json_line(
    code: &'static str,
    severity: &'static str,
) -> impl Fn(&Outcome) -> Result<(), String> {
    move |o| {
        let found = o.stderr.lines().any(|l| {
            serde_json::from_str::<serde_json::Value>(l)
                .is_ok_and(|v| v["code"] == code && v["severity"] == severity)
        });
        if found {
            Ok(())
        } else {
            Err(format!(
                "no JSON {severity} line with code {code} on stderr"
            ))
        }
    }
}

/// A file of the case's directory holds `text`.
fn file_has(path: &'static str, text: &'static str) -> impl Fn(&Outcome) -> Result<(), String> {
    move |o| {
        let body = std::fs::read_to_string(o.dir.join(path)).map_err(|e| format!("{path}: {e}"))?;
        if body.contains(text) {
            Ok(())
        } else {
            Err(format!("{path} lacks {text:?}"))
        }
    }
}

fn choosing_a_variable() -> Vec<Case> {
    vec![
        m("--variable the block does not vary", study())
            .args("sensitivity m.drive --variable Lm")
            .exit(2)
            .stderr_has("does not vary `Lm`; it varies: k_c, J_rotor"),
        m("--variable with a control character", study())
            .argv(&["sensitivity", "m.drive", "--variable", "k_c\u{1b}[2J"])
            .exit(2)
            .stderr_lacks("\u{1b}"),
        m("--variable: one column", study())
            .args("sensitivity m.drive --variable J_rotor")
            .exit(0)
            .stdout_has("1 design variables")
            .check(|o| {
                if o.stdout.contains("k_c") {
                    Err("the table still shows k_c".into())
                } else {
                    Ok(())
                }
            }),
        m("--variable --svg: the one-variable chart", study())
            .args("sensitivity m.drive --variable k_c --svg bars.svg")
            .exit(0)
            .writes("bars.svg")
            .check(file_has("bars.svg", "for +10 % of `k_c`")),
    ]
}

fn resimulating() -> Vec<Case> {
    let bore = with(
        "import materials.steel\n\n/// The coupling shaft's bore.\ndesign bore_c = 95 mm in 50 % .. 100 %",
        "",
        "bore_c",
        "10 %",
    )
    .replacen(
        "spring coupling: rotor -- impeller { torsion = k_c, damping = 7.5 N*m*s/rad }",
        "shaft coupling: rotor -- impeller { length = 0.5 m, diameter = 100 mm, bore = bore_c, \
         material = steel }\n    spring unused: rotor -- impeller { torsion = k_c }",
        1,
    );
    let runaway = with(
        "/// A driving torque on the impeller.\ndesign T_d = -10 N*m in -20 N*m .. -5 N*m",
        "load push on impeller { torque = T_d }",
        "T_d",
        "1000000 %",
    );
    let at_bound = study().replacen(
        "design k_c = 12 kN*m/rad in 50 % .. 200 %",
        "design k_c = 12 kN*m/rad in 50 % .. 100 %",
        1,
    );
    let integral = study().replacen(
        "objective = peaks(torque(coupling)^2, count = 3, window = 0 s .. 0.8 s)",
        "objective = integral(torque(coupling)^2, window = 0 s .. 0.8 s)",
        1,
    );
    vec![
        m("--resimulate: an integral objective", integral)
            .args("sensitivity m.drive --resimulate --out s")
            .exit(0)
            .writes("s/s1.csv")
            .writes("s/s1.json")
            .stdout_has("actual change of the root mean square of P over the window")
            .stdout_has("integrated again over the same window")
            .check(file_has("s/s1.csv", "integral,1,,")),
        m("--resimulate: the actual changes", study())
            .args("sensitivity m.drive --resimulate")
            .exit(0)
            .stdout_has("predictions flagged")
            .stdout_has("0.5 |predicted| + 1 %"),
        m(
            "--resimulate --out --svg: every output has the actual change",
            study(),
        )
        .args("sensitivity m.drive --resimulate --out s --svg bars.svg")
        .exit(0)
        .writes("s/s1.csv")
        .writes("s/s1.json")
        .writes("bars.svg")
        .check(file_has(
            "s/s1.csv",
            "actual_change,actual_t,flag,past_bound",
        ))
        .check(file_has("s/s1.json", "\"comparisons\""))
        .check(file_has("bars.svg", "actual change (re-simulated")),
        m(
            "--resimulate: a bore past the diameter at +10 %",
            bore.clone(),
        )
        .args("sensitivity m.drive --resimulate")
        .exit(1)
        .code("E0402")
        .stderr_has("W0605")
        .stderr_has("does not check at bore_c = 1.045e-1 m"),
        m("--resimulate --format json: a bore past the diameter", bore)
            .args("sensitivity m.drive --resimulate --format json")
            .exit(1)
            .check(json_line("E0402", "error"))
            .check(json_line("W0605", "warning")),
        m(
            "--resimulate: the drive runs away at +increase",
            runaway.clone(),
        )
        .args("sensitivity m.drive --resimulate")
        .exit(1)
        .code("E0507")
        .stderr_has("the re-simulation at T_d = -1.0001e5 N*m failed")
        .stderr_has("`T_d` at +1000000 % does not"),
        m("without --resimulate the same study runs", runaway)
            .args("sensitivity m.drive")
            .exit(0),
        m("--resimulate: a nominal at its upper bound", at_bound)
            .args("sensitivity m.drive --resimulate")
            .exit(0)
            .code("W0605")
            .stdout_has("`k_c` was re-simulated past its declared bound"),
        m(
            "--resimulate: the nominal run fails first",
            study().replacen("until = 1 s", "until = 1 s, max_steps = 10", 1),
        )
        .args("sensitivity m.drive --resimulate")
        .exit(1)
        .code("E0506"),
    ]
}

#[test]
fn resimulate() {
    let mut cases = choosing_a_variable();
    cases.extend(resimulating());
    assert_eq!(cases.len(), 13);
    run_all(cases);
}
