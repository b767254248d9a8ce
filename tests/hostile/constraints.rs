//! Careless constraints and verifications (issue 14, section 2 and 4): limits without units,
//! constraints where they do not belong, a verification that adds nothing, a crossing the
//! start never reaches, constraints no point can meet, a mode that does not exist.

use super::harness::{run_all, Case, Class};
use super::TWO_INERTIA;

/// The tutorial drive with an optimization of the coupling's peaks under `require`.
fn with(require: &str) -> String {
    format!(
        "{TWO_INERTIA}\noptimize o {{\n    minimize max peaks(torque(coupling)^2)\n    vary k_c\n    \
         max_iterations = 4\n{require}\n}}\n"
    )
}

fn check(name: &str, text: String, code: &str) -> Case {
    Case::new(Class::Reject, name)
        .file("m.drive", text)
        .args("check m.drive")
        .exit(1)
        .code(code)
}

fn optimize(name: &str, require: &str) -> Case {
    Case::new(Class::Codes, name)
        .file("m.drive", with(require))
        .args("optimize m.drive --analysis o")
        .timeout(60)
}

fn rejected() -> Vec<Case> {
    vec![
        check(
            "a current limit without a unit",
            with("    require peak(current(m1)) <= 400"),
            "E0431",
        ),
        check(
            "a run-up limit in N*m",
            with("    require crossing(speed(rotor), 1400 rpm) <= 2 N*m"),
            "E0431",
        ),
        check(
            "a crossing level in the wrong unit",
            with("    require crossing(speed(rotor), 1400 A) <= 2 s"),
            "E0301",
        ),
        check(
            "a limit bound to a design variable",
            with("    require peak(current(m1)) <= k_c * 1 A*rad/N/m"),
            "E0411",
        ),
        check(
            "a band with one end",
            with("    require frequency(2) outside 45 Hz"),
            "E0430",
        ),
        check(
            "frequencies bounded from above",
            with("    require frequencies <= 100 Hz"),
            "E0430",
        ),
        check(
            "mode number zero",
            with("    require frequency(0) >= 1 Hz"),
            "E0430",
        ),
        check(
            "a band of every mode in % of the start",
            with("    require frequencies outside 90 % .. 110 %"),
            "E0431",
        ),
        check(
            "a negative percentage",
            with("    require steady(current(m1)) <= -10 %"),
            "E0430",
        ),
        check(
            "an empty band",
            with("    require steady(current(m1)) in 40 A .. 30 A"),
            "E0404",
        ),
        check(
            "the efficiency of something that is not a motor",
            with("    require steady(efficiency(rotor)) >= 90 %"),
            "E0430",
        ),
        check(
            "an unknown measure",
            with("    require maximum(current(m1)) <= 40 A"),
            "E0201",
        ),
        check(
            "require in a simulate block",
            TWO_INERTIA.replacen(
                "    vary k_c, J_rotor",
                "    vary k_c, J_rotor\n    require peak(current(m1)) <= 40 A",
                1,
            ),
            "E0414",
        ),
        check(
            "verify in the simulation's own DOF set",
            with("    verify = torsional"),
            "E0432",
        ),
        check(
            "verify planar on a drive without masses",
            with("    verify = planar"),
            "E0405",
        ),
    ]
}

fn at_run_time() -> Vec<Case> {
    vec![
        optimize(
            "a crossing the start never reaches",
            "    require crossing(speed(rotor), 2000 rpm) <= 2 s",
        )
        .exit(1)
        .code("E0604"),
        optimize(
            "a mode the model does not have",
            "    require frequency(9) >= 1 Hz",
        )
        .exit(1)
        .code("E0604"),
        optimize(
            "constraints that no design point meets",
            "    require peak(current(m1)) <= 1 A",
        )
        .exit(1)
        .code("E0603")
        .stderr_has("no feasible point"),
        optimize(
            "no feasible point still writes the whole result",
            "    require peak(current(m1)) <= 1 A",
        )
        .args("optimize m.drive --analysis o --out best")
        .exit(1)
        .code("E0603")
        .writes("best/o.json")
        .writes("best/o.overlay.drive")
        .writes("best/o.svg"),
        optimize(
            "an active constraint is reported as such",
            "    require frequency(2) <= 41 Hz",
        )
        .exit(0)
        .stdout_has("active"),
    ]
}

#[test]
fn careless_constraints() {
    let mut cases = rejected();
    cases.extend(at_run_time());
    run_all(cases);
}
