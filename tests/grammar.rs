//! Grammar rules on their own: what each accepts and rejects.

use drivec::syntax::{matches_rule, Rule};

#[test]
fn quantities_take_their_unit_on_the_same_line() {
    for ok in [
        "2.1e5 N*m/rad",
        "0.84 mH",
        "20 deg",
        "1480 rpm",
        "30 %",
        "0 1/s",
        "5kg",
        "200_000 N",
        "12 kg*m^2",
        "3 s^-1",
    ] {
        assert!(matches_rule(Rule::quantity, ok), "{ok}");
    }
    assert!(!matches_rule(Rule::quantity, "5\nkg"));
    assert!(!matches_rule(Rule::quantity, "5 N * m"));
}

#[test]
fn numbers() {
    for ok in ["0", "12", "2.5", "2.1e5", "2.1E-5", "1_000_000"] {
        assert!(matches_rule(Rule::number, ok), "{ok}");
    }
    for bad in [".5", "1.", "1e", "_1"] {
        assert!(!matches_rule(Rule::number, bad), "{bad}");
    }
}

#[test]
fn expressions() {
    for ok in [
        "2 * pi * 50 Hz",
        "40 kN*m * (x / 7.8 rad/s)^2",
        "-x",
        "sqrt(E / rho)",
        "a.b",
        "(1 m, 2 m, 3 m)",
        "[1, 2, 3]",
        "torque(safety)^2",
        "peaks(torque(s)^2, count = 3, window = 0 s .. 1 s)",
    ] {
        assert!(matches_rule(Rule::expr, ok), "{ok}");
    }
    for bad in ["2 *", "(1 m", "a..", "x ++"] {
        assert!(!matches_rule(Rule::expr, bad), "{bad}");
    }
}

#[test]
fn values_may_be_ranges_and_timed() {
    for ok in [
        "0 s .. 2 s",
        "+30 % at 1.5 s",
        "70 % at 1 s for 200 ms",
        "5 Hz .. 50 Hz at 0 s for 2 s",
        "40 kN*m at 7.8 rad/s",
    ] {
        assert!(matches_rule(Rule::value, ok), "{ok}");
    }
}

#[test]
fn blocks_and_headers() {
    for ok in [
        "rigid n1 { inertia = 5 kg*m^2 }",
        "spring s: a -- b { torsion = 1 N*m/rad }",
        "spring s: a -- ground { radial = 1 N/m }",
        "gear z on n8 { teeth = 23 }",
        "motor m: double_cage { }",
        "ring fixed { teeth = 71 }",
        "planets 3 { teeth = 26 }",
        "carrier on n25",
        "supply { voltage = 690 V, frequency = 50 Hz; connection = star }",
    ] {
        assert!(matches_rule(Rule::block, ok), "{ok}");
    }
    assert!(!matches_rule(Rule::block, "rigid n1"));
    assert!(!matches_rule(Rule::block, "spring s: a - b { }"));
}

#[test]
fn declarations() {
    assert!(matches_rule(
        Rule::design_decl,
        "design k = 2e5 N*m/rad in 1e5 N*m/rad .. 6e5 N*m/rad"
    ));
    assert!(matches_rule(
        Rule::design_decl,
        "design Lm = 14.3 mH in 80 % .. 120 %"
    ));
    assert!(matches_rule(Rule::const_decl, "const r = 0.1 m"));
    assert!(matches_rule(Rule::import_stmt, "import materials.steel"));
    assert!(matches_rule(
        Rule::import_stmt,
        "import materials.{steel, cast_iron}"
    ));
    assert!(matches_rule(Rule::import_stmt, "import materials.*"));
    assert!(matches_rule(
        Rule::minimize_stmt,
        "minimize max peaks(torque(s)^2, count = 3)"
    ));
    assert!(matches_rule(Rule::vary_stmt, "vary a, b, c"));
}

#[test]
fn keywords_are_not_names() {
    for kw in [
        "in", "at", "for", "on", "fixed", "import", "const", "design", "vary", "minimize",
    ] {
        assert!(!matches_rule(Rule::ident, kw), "{kw}");
    }
    assert!(matches_rule(Rule::ident, "inertia"));
    assert!(matches_rule(Rule::ident, "on_shaft"));
}

#[test]
fn comments_and_docs() {
    // `file` always matches (its recovery rules swallow anything), so these parse and count
    // the syntax errors instead.
    for ok in [
        "// a comment\n/* block\n comment */\n",
        "//! file doc\n/// doc\nconst a = 1\n",
        // A doc comment is not a division: `dofs = torsional` then a documented element.
        "drive d {\n dofs = torsional\n /// doc\n rigid r { inertia = 1 kg*m^2 }\n}\n",
    ] {
        assert_eq!(syntax_errors(ok), 0, "{ok}");
    }
    assert_eq!(syntax_errors("/* never closed\nconst a = 1\n"), 1);
    assert_eq!(syntax_errors("drive d {\n /// dangling\n}\n"), 1);
}

fn syntax_errors(text: &str) -> usize {
    let mut db = drivec::source::SourceDb::new();
    let id = db.add("t.drive", text.to_string());
    let mut sink = drivec::diag::Sink::new();
    drivec::syntax::parse(&db, id, &mut sink);
    sink.error_count()
}
