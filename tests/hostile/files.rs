//! Never lose a file: no output may resolve to an input, outputs are written as a set, and
//! inputs that are not regular files are refused. Also the write failures of every command
//! (a full disk, a closed pipe).

use crate::harness::{run_all, Case, Class, Stdout};
use crate::TWO_INERTIA;

/// The tutorial drive, 1 s long, with a sensitivity study and an optimization of its own.
pub fn study() -> String {
    let mut s = crate::two_inertia_until("1 s");
    s.push_str(
        "
sensitivity s1 {
    simulation = startup
    objective = peaks(torque(coupling)^2, count = 3, window = 0 s .. 0.8 s)
    vary k_c, J_rotor
    increase = 10 %
}

optimize opt1 {
    simulation = startup
    minimize max peaks(torque(coupling)^2, count = 3, window = 0 s .. 0.8 s)
    vary k_c
    max_iterations = 5
}
",
    );
    s
}

fn m(name: &str) -> Case {
    Case::new(Class::Files, name).file("m.drive", study())
}

fn outputs_onto_inputs() -> Vec<Case> {
    vec![
        m("simulate --svg onto the model")
            .args("simulate m.drive --svg m.drive")
            .exit(2),
        m("modes --svg onto the model")
            .args("modes m.drive --svg m.drive")
            .exit(2),
        m("sensitivity --svg onto the model")
            .args("sensitivity m.drive --svg m.drive")
            .exit(2),
        m("simulate --svg onto ./model")
            .args("simulate m.drive --svg ./m.drive")
            .exit(2),
        m("simulate --svg onto sub/../model")
            .dir("sub")
            .args("simulate m.drive --svg sub/../m.drive")
            .exit(2),
        m("simulate --svg onto the absolute model path")
            .args("simulate m.drive --svg {dir}/m.drive")
            .exit(2),
        m("simulate --svg onto a symlink to the model")
            .symlink("plot.svg", "m.drive")
            .args("simulate m.drive --svg plot.svg")
            .exit(2),
        m("simulate --svg onto a hard link of the model")
            .hardlink("plot.svg", "m.drive")
            .args("simulate m.drive --svg plot.svg")
            .exit(2),
        m("simulate --svg onto the overlay")
            .file("o.drive", "design k_c = 10 kN*m/rad in 50 % .. 200 %\n")
            .args("simulate m.drive --overlay o.drive --svg o.drive")
            .exit(2),
        m("sensitivity --svg onto the overlay")
            .file("o.drive", "design k_c = 10 kN*m/rad in 50 % .. 200 %\n")
            .args("sensitivity m.drive --overlay o.drive --svg o.drive")
            .exit(2),
        Case::new(Class::Files, "simulate --out onto the model's own name")
            .file("run/startup.json", study())
            .args("simulate run/startup.json --out run")
            .exit(2),
        Case::new(Class::Files, "simulate --out onto the model as csv")
            .file("run/startup.csv", study())
            .args("simulate run/startup.csv --out run")
            .exit(2),
        Case::new(
            Class::Files,
            "simulate --sens --out onto the model as sens csv",
        )
        .file("run/startup_sens.csv", study())
        .args("simulate run/startup_sens.csv --sens --out run")
        .exit(2),
        Case::new(Class::Files, "simulate --out onto the overlay")
            .file("m.drive", study())
            .file(
                "run/startup.json",
                "design k_c = 10 kN*m/rad in 50 % .. 200 %\n",
            )
            .args("simulate m.drive --overlay run/startup.json --out run")
            .exit(2),
        Case::new(Class::Files, "optimize --out onto the model as overlay")
            .file("best/opt1.overlay.drive", study())
            .args("optimize best/opt1.overlay.drive --out best")
            .exit(2),
        Case::new(Class::Files, "optimize --out onto the model as json")
            .file("best/opt1.json", study())
            .args("optimize best/opt1.json --out best")
            .exit(2),
        Case::new(Class::Files, "optimize --out onto the model as svg")
            .file("best/opt1.svg", study())
            .args("optimize best/opt1.svg --out best")
            .exit(2),
        Case::new(Class::Files, "sensitivity --out onto the model")
            .file("s/s1.csv", study())
            .args("sensitivity s/s1.csv --out s")
            .exit(2),
        Case::new(Class::Files, "matrices --out onto the model")
            .file("mats/M.mtx", TWO_INERTIA)
            .args("matrices mats/M.mtx --out mats")
            .exit(2),
        Case::new(
            Class::Files,
            "matrices --out onto the model, other spelling",
        )
        .file("mats/dofs.csv", TWO_INERTIA)
        .args("matrices ./mats/../mats/dofs.csv --out mats/")
        .exit(2),
        m("simulate --out is the model file")
            .args("simulate m.drive --out m.drive")
            .exit(2),
        m("matrices --out is the model file")
            .args("matrices m.drive --out m.drive")
            .exit(2),
        m("simulate --svg is one of the --out files")
            .args("simulate m.drive --out run --svg run/startup.csv")
            .exit(2),
        m("sensitivity --svg is one of the --out files")
            .args("sensitivity m.drive --out s --svg s/s1.json")
            .exit(2),
    ]
}

fn outputs_as_a_set() -> Vec<Case> {
    vec![
        m("simulate: the --svg cannot be written")
            .file("blocker", "a file, not a directory")
            .args("simulate m.drive --out run --sens --svg blocker/plot.svg")
            .exit(2),
        m("simulate: a directory where a csv goes")
            .dir("run/startup.csv")
            .args("simulate m.drive --out run")
            .exit(2),
        m("simulate: a directory where the sens csv goes")
            .dir("run/startup_sens.csv")
            .args("simulate m.drive --out run --sens")
            .exit(2),
        m("simulate: an old result stays whole when the set fails")
            .file("run/startup.csv", "old\n")
            .dir("run/startup.json")
            .args("simulate m.drive --out run")
            .exit(2),
        m("simulate: --svg is a directory")
            .dir("plot.svg")
            .args("simulate m.drive --out run --svg plot.svg")
            .exit(2),
        m("simulate: --svg is the current directory")
            .args("simulate m.drive --svg .")
            .exit(2),
        m("simulate: --out below a file")
            .file("blocker", "x")
            .args("simulate m.drive --out blocker/run")
            .exit(2),
        m("modes: --svg below a file")
            .file("blocker", "x")
            .args("modes m.drive --svg blocker/modes.svg")
            .exit(2),
        m("sensitivity: the --svg cannot be written")
            .file("blocker", "x")
            .args("sensitivity m.drive --out s --svg blocker/bars.svg")
            .exit(2),
        m("optimize: a directory where the svg goes")
            .dir("best/opt1.svg")
            .args("optimize m.drive --out best")
            .exit(2),
        m("optimize: --out is a file")
            .file("best", "x")
            .args("optimize m.drive --out best")
            .exit(2),
        m("matrices: a directory where K.mtx goes")
            .dir("mats/K.mtx")
            .args("matrices m.drive --out mats")
            .exit(2),
        m("simulate: every output written")
            .args("simulate m.drive --out run --sens --svg plot.svg")
            .writes("run/startup.csv")
            .writes("run/startup.json")
            .writes("run/startup_sens.csv")
            .writes("plot.svg")
            .exit(0),
        m("simulate: outputs replace an earlier run's")
            .file("run/startup.csv", "old\n")
            .args("simulate m.drive --out run")
            .writes("run/startup.csv")
            .writes("run/startup.json")
            .check(|o| {
                let csv = std::fs::read_to_string(o.dir.join("run/startup.csv"))
                    .map_err(|e| e.to_string())?;
                if csv == "old\n" {
                    Err("the old csv was kept".into())
                } else {
                    Ok(())
                }
            })
            .exit(0),
        m("optimize: every output written")
            .args("optimize m.drive --out best")
            .writes("best/opt1.json")
            .writes("best/opt1.overlay.drive")
            .writes("best/opt1.svg")
            .exit(0),
        m("sensitivity: every output written")
            .args("sensitivity m.drive --out s --svg bars.svg")
            .writes("s/s1.csv")
            .writes("s/s1.json")
            .writes("bars.svg")
            .exit(0),
        m("modes: the svg written")
            .args("modes m.drive --svg modes.svg")
            .writes("modes.svg")
            .exit(0),
    ]
}

fn inputs_that_are_not_files() -> Vec<Case> {
    let io = |name: &str| Case::new(Class::Crash, name).file("m.drive", study());
    vec![
        io("check a named pipe")
            .fifo("p.drive")
            .args("check p.drive")
            .exit(2)
            .timeout(10),
        io("simulate a named pipe")
            .fifo("p.drive")
            .args("simulate p.drive")
            .exit(2)
            .timeout(10),
        io("an overlay that is a named pipe")
            .fifo("o.drive")
            .args("simulate m.drive --overlay o.drive")
            .exit(2)
            .timeout(10),
        io("optimize a named pipe")
            .fifo("p.drive")
            .args("optimize p.drive")
            .exit(2)
            .timeout(10),
        io("check /dev/zero")
            .args("check /dev/zero")
            .exit(2)
            .timeout(10),
        io("check /dev/null")
            .args("check /dev/null")
            .exit(2)
            .timeout(10),
        io("check a directory").dir("d").args("check d").exit(2),
        io("modes a directory").dir("d").args("modes d").exit(2),
        io("a huge sparse input")
            .sparse("big.drive", 3 << 30)
            .args("check big.drive")
            .exit(2)
            .timeout(10),
        io("a missing file named with an escape sequence")
            .argv(&["check", "no\u{1b}[31m.drive"])
            .exit(2)
            .stderr_lacks("\u{1b}"),
        io("an output named with an escape sequence onto the model")
            .symlink("x\u{1b}[2J.svg", "m.drive")
            .argv(&["simulate", "m.drive", "--svg", "x\u{1b}[2J.svg"])
            .exit(2)
            .stderr_lacks("\u{1b}"),
        io("check a file that does not exist")
            .args("check nothing.drive")
            .exit(2),
    ]
}

fn write_failures() -> Vec<Case> {
    let full = |name: &str, line: &str| {
        Case::new(Class::Crash, name)
            .file("m.drive", study())
            .file("bad.drive", "rigid n1 { inertia = 5 kg }\n")
            .args(line)
            .stdout(Stdout::Full)
            .exit(2)
    };
    let closed = |name: &str, line: &str| {
        Case::new(Class::Crash, name)
            .file("m.drive", study())
            .args(line)
            .stdout(Stdout::ClosedAfterFirstLine)
            .stderr_lacks("error")
    };
    vec![
        full("explain --list to a full disk", "explain --list"),
        full("explain E0301 to a full disk", "explain E0301"),
        full("check to a full disk", "check m.drive"),
        full(
            "check --emit-model to a full disk",
            "check --emit-model m.drive",
        ),
        full(
            "check --format json to a full disk",
            "check --format json bad.drive",
        ),
        full("modes to a full disk", "modes m.drive"),
        full(
            "modes --format json to a full disk",
            "modes m.drive --format json",
        ),
        full("simulate to a full disk", "simulate m.drive"),
        full(
            "simulate --format json to a full disk",
            "simulate m.drive --format json",
        ),
        full("sensitivity to a full disk", "sensitivity m.drive"),
        full("optimize to a full disk", "optimize m.drive"),
        full("matrices to a full disk", "matrices m.drive --out mats")
            .output("mats/dofs.csv")
            .output("mats/M.mtx")
            .output("mats/K.mtx")
            .output("mats/C.mtx")
            .output("mats/dK_dk_c.mtx")
            .output("mats/dM_dJ_rotor.mtx")
            .output("mats/dC_dk_c.mtx")
            .output("mats/dC_dJ_rotor.mtx")
            .output("mats/m1_L.mtx")
            .output("mats/m1_R.mtx"),
        full("--help to a full disk", "--help"),
        full("--version to a full disk", "--version"),
        closed("explain | head -1", "explain E0301").exit(0),
        closed("explain --list | head -1", "explain --list").exit(0),
        closed("check --emit-model | head -1", "check --emit-model m.drive").exit(0),
        closed("modes | head -1", "modes m.drive").exit(0),
        closed("simulate | head -1", "simulate m.drive").exit(0),
        closed(
            "simulate --format json | head -1",
            "simulate m.drive --format json",
        )
        .exit(0),
        closed("--help | head -1", "--help").exit(0),
    ]
}

#[test]
fn never_lose_a_file() {
    let mut cases = outputs_onto_inputs();
    cases.extend(outputs_as_a_set());
    cases.extend(inputs_that_are_not_files());
    cases.extend(write_failures());
    run_all(cases);
}
