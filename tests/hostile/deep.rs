//! Deep and long inputs (Class::Crash): nested brackets, calls, lists and blocks beyond the
//! nesting limit, flat sums, products, powers and prefix signs of thousands of terms, and
//! chains and cycles of thousands of constants and design variables. None may overflow the
//! stack; nesting beyond the limit is E0105 at the bracket that goes too deep.

use crate::harness::{self, repeat, Case, Class};

/// The limit of `drivec::syntax::MAX_NESTING`; a property of a rigid inside the drive
/// already stands inside two braces.
const LIMIT: usize = 32;

/// A small clean drive whose first inertia is `expr` (after the declarations `before`).
pub fn drive(before: &str, expr: &str) -> String {
    format!(
        "{before}drive d {{\n    rigid a {{ inertia = {expr} }}\n    rigid b {{ inertia = 2 kg*m^2 }}\n    \
         spring s: a -- b {{ torsion = 1 kN*m/rad }}\n}}\n"
    )
}

/// `drivec check m.drive` on `text`.
pub fn check(class: Class, name: &str, text: impl AsRef<[u8]>) -> Case {
    Case::new(class, name)
        .file("m.drive", text)
        .args("check m.drive")
}

fn nested(open: &str, inner: &str, close: &str, n: usize) -> String {
    format!("{}{inner}{}", repeat(open, n), repeat(close, n))
}

/// The snippet shows the line of the bracket in full: the output may be as long as the
/// input's longest line, and not much longer.
fn deep(name: &str, text: String) -> Case {
    let longest = text.lines().map(str::len).max().unwrap_or(0);
    check(Class::Crash, name, text)
        .exit(1)
        .code("E0105")
        .timeout(10)
        .max_stderr(2 * longest + 2_000)
}

fn long(name: &str, text: String) -> Case {
    check(Class::Crash, name, text).exit(0).timeout(20)
}

/// `const c0 = c1 ... const c{n} = last`, in order or reversed.
fn const_chain(n: usize, last: &str, reversed: bool) -> String {
    let mut lines: Vec<String> = (0..n)
        .map(|i| format!("const c{i} = c{}\n", i + 1))
        .collect();
    lines.push(format!("const c{n} = {last}\n"));
    if reversed {
        lines.reverse();
    }
    lines.concat()
}

fn design_chain(n: usize, last: &str) -> String {
    let mut s: String = (0..n)
        .map(|i| format!("design c{i} = c{} in 50 % .. 200 %\n", i + 1))
        .collect();
    s.push_str(&format!("design c{n} = {last} in 50 % .. 200 %\n"));
    s
}

fn cases() -> Vec<Case> {
    let unit = "1 kg*m^2";
    vec![
        deep(
            "10,000 nested parentheses",
            drive("", &nested("(", unit, ")", 10_000)),
        ),
        deep(
            "100,000 unclosed parentheses",
            drive("", &repeat("(", 100_000)),
        ),
        deep(
            "5,000 nested sqrt calls",
            drive("", &nested("sqrt(", "1 kg^2*m^4", ")", 5_000)),
        ),
        deep(
            "10,000 nested lists",
            drive("", &nested("[", unit, "]", 10_000)),
        ),
        deep(
            "10,000 nested tuples",
            drive("", &nested("(", "1 m,", ")", 10_000)),
        ),
        deep(
            "10,000 nested negated parentheses",
            drive("", &nested("-(", unit, ")", 10_000)),
        ),
        deep(
            "10,000 nested blocks",
            format!("drive d {{ {} }}", nested("rigid a { ", "", "}", 10_000)),
        ),
        deep("50,000 unclosed brackets at the top", repeat("[", 50_000)),
        Case::new(Class::Crash, "nesting in an overlay")
            .file("m.drive", crate::TWO_INERTIA)
            .file(
                "o.drive",
                format!(
                    "design k_c = {} in 50 % .. 200 %\n",
                    nested("(", "12 kN*m/rad", ")", 1_000)
                ),
            )
            .args("simulate m.drive --overlay o.drive")
            .exit(1)
            .code("E0105")
            .timeout(10),
        deep(
            "one level beyond the limit",
            drive("", &nested("(", unit, ")", LIMIT - 1)),
        ),
        long(
            "nesting at the limit",
            drive("", &nested("(", unit, ")", LIMIT - 2)),
        )
        .stderr_lacks("E0105"),
        long(
            "a million brackets in comments",
            format!(
                "// {}\n/* {} */\n{}",
                repeat("(", 1_000_000),
                repeat("[{", 500_000),
                drive("", unit)
            ),
        ),
        long(
            "a sum of 10,000 terms",
            drive("", &vec![unit; 10_000].join(" + ")),
        ),
        long(
            "a sum of 100,000 terms",
            drive("", &format!("{unit}{}", repeat(" - 0 kg*m^2", 100_000))),
        ),
        long(
            "a product of 10,000 factors",
            drive("", &format!("{unit}{}", repeat(" * 1", 10_000))),
        ),
        long(
            "a quotient chain of 10,000 divisors",
            drive("", &format!("{unit}{}", repeat(" / 1", 10_000))),
        ),
        long(
            "6,000 chained powers of one",
            drive("", &format!("{unit} * 1{}", repeat("^1", 6_000))),
        ),
        check(
            Class::Crash,
            "6,000 chained powers of two",
            drive("", &format!("{unit} * 2{}", repeat("^2", 6_000))),
        )
        .exit(1)
        .code("E0306")
        .max_stderr(30_000),
        long(
            "6,000 powers with negated exponents",
            drive("", &format!("{unit} * 1{}", repeat("^-1", 6_000))),
        ),
        long(
            "10,000 prefix minus signs",
            drive("", &format!("{}{unit}", repeat("- ", 10_000))),
        ),
        check(
            Class::Crash,
            "10,001 prefix minus signs",
            drive("", &format!("{}{unit}", repeat("- ", 10_001))),
        )
        .exit(1)
        .code("E0401"),
        long(
            "a mixed flat expression of 30,000 operators",
            drive(
                "",
                &format!("{unit}{}", repeat(" + 0 kg*m^2 * -1 / 2^2", 10_000)),
            ),
        ),
        long(
            "12,000 constants each defined by the next",
            drive(&const_chain(12_000, unit, false), "c0"),
        ),
        long(
            "100,000 constants each defined by the next",
            drive(&const_chain(100_000, unit, false), "c0"),
        ),
        long(
            "12,000 chained constants declared last first",
            drive(&const_chain(12_000, unit, true), "c0"),
        ),
        check(
            Class::Crash,
            "a cycle of 12,000 constants",
            drive(&const_chain(12_000, "c0", false), "c0"),
        )
        .exit(1)
        .code("E0209")
        .stderr_has("more)")
        .max_stderr(20_000),
        check(
            Class::Crash,
            "12,000 design variables each named by the previous",
            drive(&design_chain(12_000, unit), "c0"),
        )
        .exit(1)
        .code("E0411")
        .max_stderr(100_000),
        check(
            Class::Crash,
            "a cycle of 12,000 design variables",
            drive(&design_chain(12_000, "c0"), "c0"),
        )
        .exit(1)
        .code("E0209")
        .max_stderr(100_000),
        check(
            Class::Crash,
            "a constant chain through a design variable",
            drive(
                &format!(
                    "{}design k = c0 in 50 % .. 200 %\n",
                    const_chain(12_000, unit, false)
                ),
                "k",
            ),
        )
        .exit(0),
        check(
            Class::Crash,
            "30,000 brackets closed by the wrong kind",
            drive("", &repeat("(]", 30_000)),
        )
        .exit(1)
        .code("E0102")
        .timeout(10)
        .max_stderr(200_000),
        check(
            Class::Crash,
            "30,000 brackets after an unclosed comment",
            drive("", &format!("{unit} /* {}", repeat("(", 30_000))),
        )
        .exit(1)
        .code("E0102")
        .timeout(10)
        .max_stderr(200_000),
        check(
            Class::Crash,
            "100,000 lines that do not parse",
            format!("drive d {{\n{}}}\n", repeat("    x y z\n", 100_000)),
        )
        .exit(1)
        .code("E0101")
        .stderr_has("[E0109]")
        .timeout(10),
        long(
            "a chain of 40,000 elements",
            drivec::generate::chain(20_000),
        )
        .timeout(60),
    ]
}

#[test]
fn deep_and_long_inputs() {
    harness::run_all(cases());
}
