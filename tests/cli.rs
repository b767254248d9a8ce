//! The `drivec` binary: exit codes, the JSON lines format, `explain`, determinism.

use std::process::Command;

fn drivec(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_drivec"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs")
}

#[test]
fn check_exit_codes() {
    let ok = drivec(&["check", "examples/two_inertia.drive"]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).contains("ok: drive `fan_drive`"));

    let bad = drivec(&["check", "--color", "never", "tests/ui/negative_mass.drive"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("error[E0401]"));

    let missing = drivec(&["check", "no/such/file.drive"]);
    assert_eq!(missing.status.code(), Some(2));

    let usage = drivec(&["check"]);
    assert_eq!(usage.status.code(), Some(2));
    let unknown = drivec(&["frobnicate"]);
    assert_eq!(unknown.status.code(), Some(2));
}

#[test]
fn several_files_in_one_run() {
    let out = drivec(&[
        "check",
        "examples/two_inertia.drive",
        "tests/ui/negative_mass.drive",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("two_inertia.drive: ok"));
}

#[test]
fn json_lines() {
    let out = drivec(&[
        "check",
        "--format",
        "json",
        "tests/ui/unknown_node_did_you_mean.drive",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(!lines.is_empty());
    for l in &lines {
        let v: serde_json::Value = serde_json::from_str(l).expect("each line is a JSON object");
        assert!(
            v["code"].as_str().unwrap().starts_with('E')
                || v["code"].as_str().unwrap().starts_with('W')
        );
        assert!(v["line"].as_u64().unwrap() >= 1);
        assert!(!v["help"].as_str().unwrap().is_empty());
        assert!(v["labels"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["primary"] == true));
    }
    let first: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(first["code"], "E0201");
    assert!(first["message"].as_str().unwrap().contains("did you mean"));
}

#[test]
fn explain_every_code() {
    for c in drivec::codes::all() {
        let out = drivec(&["explain", c.code]);
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.starts_with(&format!("{}: {}", c.code, c.title)));
        assert!(text.len() > 60, "{} has a real explanation", c.code);
    }
    assert_eq!(drivec(&["explain", "E9999"]).status.code(), Some(2));
    let list = drivec(&["explain", "--list"]);
    assert_eq!(
        String::from_utf8(list.stdout).unwrap().lines().count(),
        drivec::codes::all().count()
    );
}

#[test]
fn output_is_deterministic() {
    let a = drivec(&["check", "--emit-model", "examples/paper_study.drive"]);
    let b = drivec(&["check", "--emit-model", "examples/paper_study.drive"]);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(a.stdout, b.stdout);
    let c = drivec(&[
        "check",
        "--color",
        "never",
        "tests/ui/syntax_multiple_errors.drive",
    ]);
    let d = drivec(&[
        "check",
        "--color",
        "never",
        "tests/ui/syntax_multiple_errors.drive",
    ]);
    assert_eq!(c.stderr, d.stderr);
}

#[test]
fn dofs_on_the_command_line_checks_that_set_too() {
    let t = drivec(&["check", "examples/two_inertia.drive"]);
    assert_eq!(t.status.code(), Some(0));
    // The tutorial gives no masses: the planar DOF set needs them.
    let p = drivec(&[
        "check",
        "--color",
        "never",
        "--dofs",
        "planar",
        "examples/two_inertia.drive",
    ]);
    assert_eq!(p.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&p.stderr).contains("`mass`"));
    // The study drive gives them.
    let s = drivec(&["check", "--dofs", "planar", "examples/paper_study.drive"]);
    assert_eq!(
        s.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&s.stderr)
    );
}

#[test]
fn modes_command() {
    let out = drivec(&["modes", "examples/chain_8.drive"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("rigid body") && text.contains("22.6"));
    let json = drivec(&[
        "modes",
        "--format",
        "json",
        "--count",
        "3",
        "examples/two_inertia.drive",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(
        v["modes"].as_array().unwrap().len(),
        2,
        "two coordinates give two modes"
    );
    assert_eq!(v["modes"][0]["rigid_body"], true);
    assert!(v["modes"][1]["sensitivities"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s["design"] == "k_c"));
    // A check error stops before any analysis.
    assert_eq!(
        drivec(&["modes", "tests/ui/negative_mass.drive"])
            .status
            .code(),
        Some(1)
    );
    // Planetary sets in the planar DOF set.
    let p = drivec(&["modes", "examples/planetary.drive"]);
    assert_eq!(
        p.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&p.stderr)
    );
    assert!(String::from_utf8_lossy(&p.stdout).contains("p1.planet_bearing"));
    // A large model goes to the sparse solver; too many of its modes would need the dense
    // one, which says so, with exit 1.
    let big = std::env::temp_dir().join(format!("drivec-big-{}.drive", std::process::id()));
    std::fs::write(&big, drivec::generate::chain(6100)).unwrap();
    let b = drivec(&["modes", "--count", "4", big.to_str().unwrap()]);
    assert_eq!(
        b.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&b.stderr)
    );
    assert!(String::from_utf8_lossy(&b.stdout).contains(" 22.6"));
    let t = drivec(&["modes", "--count", "3000", big.to_str().unwrap()]);
    let _ = std::fs::remove_file(&big);
    assert_eq!(t.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&t.stderr).contains("dense solver's limit"));
}

#[test]
fn matrices_command_writes_matrix_market() {
    let dir = std::env::temp_dir().join(format!("drivec-mtx-{}", std::process::id()));
    let out = drivec(&[
        "matrices",
        "examples/two_inertia.drive",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let k = std::fs::read_to_string(dir.join("K.mtx")).unwrap();
    assert!(k.starts_with("%%MatrixMarket matrix coordinate real general"));
    let size = k.lines().find(|l| !l.starts_with('%')).unwrap();
    assert_eq!(size, "2 2 4", "a torsional spring between two nodes");
    assert!(dir.join("dK_dk_c.mtx").exists() && dir.join("dM_dJ_rotor.mtx").exists());
    assert!(
        !dir.join("dM_dk_c.mtx").exists(),
        "zero derivatives are not written"
    );
    assert!(dir.join("m1_L.mtx").exists() && dir.join("dofs.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_svg_plot() {
    let path = std::env::temp_dir().join(format!("drivec-modes-{}.svg", std::process::id()));
    let out = drivec(&[
        "modes",
        "examples/chain_8.drive",
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = std::fs::read_to_string(&path).unwrap();
    assert!(a.starts_with("<svg") && a.trim_end().ends_with("</svg>"));
    assert_eq!(
        a.matches("<polyline").count(),
        3,
        "the first three elastic modes"
    );
    assert!(a.contains("mode 2: 22.65 Hz"));
    drivec(&[
        "modes",
        "examples/chain_8.drive",
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert_eq!(
        a,
        std::fs::read_to_string(&path).unwrap(),
        "the same input gives the same bytes"
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn simulate_command_writes_outputs_and_sensitivities() {
    let dir = std::env::temp_dir().join(format!("drivec-sim-{}", std::process::id()));
    let svg = dir.join("plot.svg");
    let args = [
        "simulate",
        "examples/chain_8.drive",
        "--sens",
        "--out",
        dir.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ];
    let out = drivec(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("simulation `startup` of drive `chain_8`"),
        "{table}"
    );
    assert!(
        table.contains("relative sensitivities (b/P) dP/db"),
        "{table}"
    );
    // Which error set the step size, in the shares the pinned statistics give (tests/snapshots).
    let last = table.lines().last().unwrap();
    assert_eq!(
        last,
        "which error set the step size (share of the accepted steps): the state 38 %, d/dLm 4 %, d/dRr 42 %, d/dk_s 16 %"
    );
    let csv = std::fs::read_to_string(dir.join("startup.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "t [s],torque(safety) [N*m],speed(rotor) [rad/s],torque(m1) [N*m],current(m1) [A]"
    );
    assert_eq!(csv.lines().count(), 1 + 2001, "a 1 ms grid over 2 s");
    let sens = std::fs::read_to_string(dir.join("startup_sens.csv")).unwrap();
    let cols = sens.lines().next().unwrap().split(',').count();
    assert_eq!(cols, 1 + 4 * 3, "4 outputs x 3 design variables");
    assert!(sens.contains("d(torque(safety))/dk_s [N*m/(N*m/rad)]"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("startup.json")).unwrap()).unwrap();
    assert_eq!(json["designs"], serde_json::json!(["Lm", "Rr", "k_s"]));
    let leading = json["leading_errors"].as_array().unwrap();
    assert_eq!(leading.len(), 1 + 3, "the state and 3 sensitivities");
    let led: u64 = leading.iter().map(|n| n.as_u64().unwrap()).sum();
    assert_eq!(led, json["stats"]["steps"].as_u64().unwrap());
    assert!(json["peaks"][0].as_array().unwrap().len() > 10);
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(plot.matches("<polyline").count(), 4);
    // The same input gives the same bytes.
    let again = drivec(&args);
    assert_eq!(String::from_utf8(again.stdout).unwrap(), table);
    assert_eq!(
        std::fs::read_to_string(dir.join("startup.csv")).unwrap(),
        csv
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_command_failures() {
    let none = drivec(&["simulate", "examples/chain_8.drive", "--analysis", "nope"]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("it has: startup"));
    let bad = drivec(&["simulate", "examples/chain_8.drive", "--rtol", "0.5"]);
    assert_eq!(bad.status.code(), Some(2));
    // A failure of the run is a typed error with a hint, exit code 1.
    let dir = std::env::temp_dir().join(format!("drivec-simfail-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.drive");
    let chain = std::fs::read_to_string("examples/chain_8.drive").unwrap();
    let text = chain.replace("until = 2 s,", "until = 2 s, max_steps = 5,");
    std::fs::write(&file, text).unwrap();
    let out = drivec(&["simulate", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`max_steps`") && err.contains("help:"),
        "{err}"
    );
    // A steady start with a motor switched on later fails already in the check.
    let text = chain
        .replace("until = 2 s,", "until = 2 s, initial = steady,")
        .replace("switch_on = 0 s", "switch_on = 0.1 s");
    std::fs::write(&file, text).unwrap();
    let out = drivec(&["simulate", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("[E0425]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `drivec sensitivity` on the peers' chain with a study block: a table, CSV, JSON and an SVG
/// bar chart, the same bytes on every run; a missing block is a usage error.
#[test]
fn sensitivity_command_reports_and_is_deterministic() {
    let dir = std::env::temp_dir().join(format!("drivec-sens-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("chain.drive");
    let text = std::fs::read_to_string("examples/chain_8.drive")
        .unwrap()
        .replace("until = 2 s,", "until = 0.3 s,");
    let text = format!(
        "{text}\nsensitivity peaks {{\n    objective = peaks(torque(safety)^2, count = 2, window = 0 s .. 0.3 s)\n    vary Lm, k_s\n}}\n"
    );
    std::fs::write(&file, text).unwrap();
    let run = |k: usize| {
        let out = dir.join(format!("out{k}"));
        let svg = dir.join(format!("bars{k}.svg"));
        let o = drivec(&[
            "sensitivity",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let read = |p: std::path::PathBuf| std::fs::read(p).unwrap();
        (
            o.stdout,
            read(out.join("peaks.csv")),
            read(out.join("peaks.json")),
            read(svg),
        )
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b, "two runs differ");
    let table = String::from_utf8_lossy(&a.0);
    assert!(
        table.contains("relative sensitivity (b/psi) dpsi/db"),
        "{table}"
    );
    assert!(table.contains("torque(safety) #2"), "{table}");
    let csv = String::from_utf8_lossy(&a.1);
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "{csv}");
    assert!(String::from_utf8_lossy(&a.3).starts_with("<svg"));
    let none = drivec(&["sensitivity", "examples/chain_8.drive"]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("no `sensitivity` block"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `drivec optimize --out` writes the result, an overlay and the before/after plot; the
/// overlay applies with `drivec simulate --overlay`, and a bad overlay is a diagnostic.
#[test]
fn optimize_command_writes_an_overlay_that_simulate_applies() {
    let dir = std::env::temp_dir().join(format!("drivec-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("chain.drive");
    let text = std::fs::read_to_string("examples/chain_8.drive")
        .unwrap()
        .replace("until = 2 s,", "until = 0.3 s,");
    let text = format!(
        "{text}\noptimize soft {{\n    minimize max peaks(torque(safety)^2, count = 2, window = 0 s .. 0.25 s)\n    vary k_s\n    max_iterations = 3\n}}\n"
    );
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let o = drivec(&[
        "optimize",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("step   1:"), "the iteration log: {stderr}");
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("largest peak:") && table.contains("k_s"),
        "{table}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("soft.json")).unwrap()).unwrap();
    let (before, after) = (
        json["worst_before"].as_f64().unwrap(),
        json["worst_after"].as_f64().unwrap(),
    );
    assert!(after <= before, "{after} > {before}");
    assert!(std::fs::read_to_string(out.join("soft.svg"))
        .unwrap()
        .starts_with("<svg"));
    let overlay = out.join("soft.overlay.drive");
    let sim = drivec(&[
        "simulate",
        file.to_str().unwrap(),
        "--overlay",
        overlay.to_str().unwrap(),
    ]);
    assert_eq!(
        sim.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let bad = dir.join("bad.drive");
    std::fs::write(&bad, "design k_q = 1 N*m/rad in 0.5 N*m/rad .. 2 N*m/rad\n").unwrap();
    let sim = drivec(&[
        "simulate",
        file.to_str().unwrap(),
        "--overlay",
        bad.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&sim.stderr);
    assert_eq!(sim.status.code(), Some(1), "{err}");
    assert!(err.contains("E0418") && err.contains("bad.drive"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The summary lists peaks an engineer can use: in the paper study the last shaft's speed has
/// one maximum, and before the drive moves it wobbles at round-off (1e-45 rad/s), local
/// maxima too that the summary leaves out.
#[test]
fn simulate_summary_leaves_out_round_off_peaks() {
    let out = drivec(&["simulate", "examples/paper_study.drive"]);
    assert_eq!(out.status.code(), Some(0));
    let table = String::from_utf8(out.stdout).unwrap();
    let line = table
        .lines()
        .find(|l| l.starts_with("speed(n31)"))
        .unwrap_or_else(|| panic!("{table}"));
    assert_eq!(line.matches(" at ").count(), 1, "{line}");
    // Outputs with three real peaks keep them.
    let safety = table
        .lines()
        .find(|l| l.starts_with("torque(safety)"))
        .unwrap();
    assert_eq!(safety.matches(" at ").count(), 3, "{safety}");
}

/// `simulate --compare`: the start and two overlays on one plot (the paper's Fig. 16), each
/// run's largest peaks beside the first's.
#[test]
fn simulate_compares_overlays_on_one_plot() {
    let dir = std::env::temp_dir().join(format!("drivec-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let overlay = |name: &str, k: &str| {
        let p = dir.join(name);
        std::fs::write(
            &p,
            format!("design k_c = {k} N*m/rad in 6000 N*m/rad .. 24000 N*m/rad\n"),
        )
        .unwrap();
        p.display().to_string()
    };
    let (soft, stiff) = (
        overlay("soft.drive", "6000"),
        overlay("stiff.drive", "24000"),
    );
    let svg = dir.join("fig16.svg").display().to_string();
    let out = drivec(&[
        "simulate",
        "examples/two_inertia.drive",
        "--compare",
        &soft,
        "--compare",
        &stiff,
        "--svg",
        &svg,
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("largest |P| of each output, each run against the first"));
    assert!(stdout.contains("soft.drive") && stdout.contains("stiff.drive"));
    let text = std::fs::read_to_string(&svg).unwrap();
    let panels = text.matches("<rect ").count();
    let lines = text.matches("<polyline ").count();
    assert_eq!(panels, 5, "one panel per output");
    assert_eq!(lines, 3 * panels, "three runs in every panel");
    assert_eq!(
        text.matches("(largest |P|: ").count(),
        3,
        "a legend entry per run"
    );
    // A softer coupling lowers its torque peak: the compared runs are different models.
    let row = |name: &str| {
        stdout
            .lines()
            .find(|l| l.contains(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap()
    };
    assert!(row("soft.drive") < row("stiff.drive"));
    // A compared overlay is an input: an SVG onto it is refused before anything runs.
    let refused = drivec(&[
        "simulate",
        "examples/two_inertia.drive",
        "--compare",
        &soft,
        "--svg",
        &soft,
    ]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(std::fs::read_to_string(&soft)
        .unwrap()
        .starts_with("design k_c"));
    std::fs::remove_dir_all(&dir).unwrap();
}
