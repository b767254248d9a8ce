//! Odd text and big inputs (Class::Text): old Mac, Windows and mixed line ends, control
//! characters, look-alike characters, numbers and units out of range, and inputs whose
//! diagnostics would cost seconds or print megabytes.

use crate::deep::{check, drive};
use crate::harness::{self, repeat, Case, Class};

/// A small drive whose rigid `b` lacks the unit of its inertia: E0301 on line 4.
const LINES: [&str; 6] = [
    "// a comment",
    "drive d {",
    "    rigid a { inertia = 1 kg*m^2 }",
    "    rigid b { inertia = 2 }",
    "    spring s: a -- b { torsion = 1 kN*m/rad }",
    "}",
];

fn text(name: &str, text: impl AsRef<[u8]>) -> Case {
    check(Class::Text, name, text).timeout(10)
}

/// `text` whose only mistake is the reported character: no follow-on error.
fn lone(name: &str, code: &'static str, point: &'static str, text: String) -> Case {
    self::text(name, text)
        .exit(1)
        .code(code)
        .stderr_has(point)
        .check(move |o| {
            let errors = o.stderr.matches("error[").count();
            if errors == 1 {
                Ok(())
            } else {
                Err(format!("{errors} errors, expected only the {point} one"))
            }
        })
}

/// The small drive with `from` replaced by `to` in its source.
fn edited(from: &str, to: &str) -> String {
    let d = drive("", "1 kg*m^2");
    assert!(d.contains(from), "{from}");
    d.replacen(from, to, 1)
}

fn stdout_below(bytes: usize) -> impl Fn(&harness::Outcome) -> Result<(), String> {
    move |o| {
        if o.stdout.len() < bytes {
            Ok(())
        } else {
            Err(format!("{} bytes on stdout", o.stdout.len()))
        }
    }
}

fn line_ends() -> Vec<Case> {
    let mixed: String = LINES
        .iter()
        .zip(["\r", "\n", "\r\n", "\r", "\n", "\r\n"])
        .map(|(l, e)| format!("{l}{e}"))
        .collect();
    vec![
        text("old Mac line ends", LINES.join("\r"))
            .exit(1)
            .code("E0301")
            .stderr_has("m.drive:4:"),
        text("Windows line ends", LINES.join("\r\n"))
            .exit(1)
            .code("E0301")
            .stderr_has("m.drive:4:"),
        text("mixed line ends", mixed)
            .exit(1)
            .code("E0301")
            .stderr_has("m.drive:4:"),
        text(
            "old Mac line ends, clean, with comments",
            LINES
                .join("\r")
                .replace("inertia = 2 }", "inertia = 2 kg*m^2 } // fine"),
        )
        .exit(0),
        text("old Mac line ends in JSON", LINES.join("\r"))
            .args("check m.drive --format json")
            .exit(1)
            .code("E0301")
            .stdout_has("\"line\":4"),
    ]
}

fn controls() -> Vec<Case> {
    let code = "rigid a { inertia = 1 kg*m^2 }";
    vec![
        lone(
            "an escape character in a name",
            "E0106",
            "U+001B",
            edited("rigid a {", "rigid a\u{1b}[31m {"),
        )
        .stderr_lacks("\u{1b}"),
        lone(
            "a bell inside a number",
            "E0106",
            "U+0007",
            edited("1 kg*m^2", "1\u{7} kg*m^2"),
        )
        .stderr_lacks("\u{7}"),
        lone(
            "a NUL byte",
            "E0106",
            "U+0000",
            edited(code, &format!("{code}\0")),
        ),
        lone(
            "a DEL character",
            "E0106",
            "U+007F",
            edited(code, &format!("\u{7f}{code}")),
        ),
        lone(
            "a C1 control character",
            "E0106",
            "U+009B",
            edited(code, &format!("{code} \u{9b}")),
        )
        .stderr_lacks("\u{9b}"),
        lone(
            "a form feed",
            "E0106",
            "U+000C",
            edited(code, &format!("\u{c}{code}")),
        ),
        lone(
            "a right-to-left override in a comment",
            "E0106",
            "U+202E",
            edited(code, &format!("{code} // \u{202e}reversed")),
        )
        .stderr_lacks("\u{202e}"),
        lone(
            "a thousand NUL bytes",
            "E0106",
            "1000 control characters",
            edited(code, &format!("{code}{}", repeat("\0", 1000))),
        )
        .max_stderr(20_000),
        text(
            "an escape sequence in a comment beside an error",
            edited("1 kg*m^2 }", "1 } // \u{1b}[2J\u{1b}[31mred"),
        )
        .exit(1)
        .code("E0301")
        .stderr_lacks("\u{1b}")
        .stderr_has("\\u{1b}[2J"),
        text(
            "control characters in comments only",
            format!(
                "// \u{1b}[31m \u{7} \0\n/* \u{1b} */\n{}",
                drive("", "1 kg*m^2")
            ),
        )
        .exit(0),
    ]
}

fn look_alikes() -> Vec<Case> {
    let motor = crate::TWO_INERTIA;
    vec![
        lone(
            "the Ohm sign for Omega",
            "E0107",
            "U+2126",
            motor.replacen("Rs = 171 mohm", "Rs = 171 m\u{2126}", 1),
        ),
        lone(
            "the Greek mu for the micro sign",
            "E0107",
            "U+03BC",
            edited("torsion = 1 kN*m/rad", "torsion = 1e6 \u{3bc}N*m/rad"),
        ),
        lone(
            "a no-break space before a unit",
            "E0107",
            "U+00A0",
            edited("1 kg*m^2", "1\u{a0}kg*m^2"),
        ),
        lone(
            "smart quotes around a name",
            "E0107",
            "U+201C",
            edited("rigid a {", "rigid \u{201c}a\u{201d} {"),
        ),
        lone(
            "an en dash between two nodes",
            "E0107",
            "U+2013",
            edited("a -- b", "a \u{2013} b"),
        ),
        lone(
            "a minus sign",
            "E0107",
            "U+2212",
            edited("1 kN*m/rad", "2 kN*m/rad \u{2212} 1 kN*m/rad"),
        ),
        lone(
            "a multiplication sign in a unit",
            "E0107",
            "U+00D7",
            edited("1 kN*m/rad", "1 kN\u{d7}m/rad"),
        ),
        lone(
            "a middle dot in a unit",
            "E0107",
            "U+00B7",
            edited("1 kN*m/rad", "1 kN\u{b7}m/rad"),
        ),
        lone(
            "a full-width equals sign",
            "E0107",
            "U+FF1D",
            edited("inertia = 1", "inertia \u{ff1d} 1"),
        ),
        lone(
            "full-width digits",
            "E0107",
            "U+FF11",
            edited("inertia = 1 kg", "inertia = \u{ff11}\u{ff12} kg"),
        ),
        lone(
            "a superscript two",
            "E0107",
            "U+00B2",
            edited("1 kg*m^2", "1 kg*m\u{b2}"),
        ),
        lone(
            "a superscript minus one",
            "E0107",
            "U+207B",
            edited("1 kN*m/rad", "1 kN*m*rad\u{207b}\u{b9}"),
        ),
        lone(
            "a zero width space between number and unit",
            "E0107",
            "U+200B",
            edited("1 kg*m^2", "1 \u{200b}kg*m^2"),
        ),
        text(
            "a Cyrillic letter in a name",
            edited("rigid a {", "rigid \u{430} {"),
        )
        .exit(1)
        .code("E0107")
        .stderr_has("U+0430"),
        text(
            "a Greek name",
            edited("rigid b { inertia = 2 kg*m^2 }", "const \u{3b2} = 2"),
        )
        .exit(1)
        .code("E0108")
        .stderr_has("U+03B2"),
        text("an emoji in a name", edited("rigid a {", "rigid a\u{1f600} {"))
            .exit(1)
            .code("E0108")
            .stderr_has("U+1F600"),
        text(
            "look-alikes in comments only",
            format!(
                "// 5 \u{2126}, \u{3bc}m, \u{201c}x\u{201d}, a \u{2013} b, 2 \u{d7} 3, \u{ff1d}, m\u{b2}, \u{3b2}\n{}",
                drive("", "1 kg*m^2")
            ),
        )
        .exit(0),
    ]
}

fn numbers() -> Vec<Case> {
    let num = |name: &str, expr: &str, code: &str| text(name, drive("", expr)).exit(1).code(code);
    vec![
        num("a unit exponent of 65", "1 kg*m^2*s^65/s^65", "E0308"),
        num(
            "a unit exponent beyond 32 bits",
            "1 kg*m^2*s^99999999999",
            "E0308",
        ),
        num(
            "a negative unit exponent beyond 32 bits",
            "1 kg*m^2*s^-99999999999",
            "E0308",
        ),
        num(
            "a dimension exponent of 80",
            "(1 m)^40 * (1 m)^40 * 1 kg",
            "E0308",
        ),
        num(
            "a unit whose exponents add up to 128",
            "1 kg*m^2*s^64*s^64",
            "E0308",
        ),
        num("a product that overflows", "1e308 kg*m^2 * 10", "E0306")
            .stderr_has("the product overflows"),
        num(
            "a sum that overflows",
            "1e308 kg*m^2 + 1e308 kg*m^2",
            "E0306",
        )
        .stderr_has("the sum overflows"),
        num("a unit conversion that overflows", "1e308 kg*km^2", "E0306"),
        num("a subnormal literal", "1e-320 kg*m^2", "E0103"),
        num(
            "a product that underflows",
            "1e-200 kg*m^2 * 1e-200",
            "E0307",
        ),
        num(
            "a unit conversion that underflows",
            "1e-300 kg*nm^2",
            "E0307",
        ),
        num("exp that overflows", "exp(1000) * 1 kg*m^2", "E0306"),
        num(
            "exp that underflows",
            "(1 + exp(-1000)) * 1 kg*m^2",
            "E0307",
        ),
        num(
            "infinity minus infinity",
            "1e308 kg*m^2 * 10 - 1e308 kg*m^2 * 10",
            "E0306",
        )
        .stderr_lacks("must be positive"),
        num(
            "a fractional power of a negative number",
            "(-8)^0.5 * 1 kg*m^2",
            "E0306",
        )
        .stderr_has("no real value"),
        text(
            "a node index beyond 64 bits",
            edited("a -- b", "a -- b[99999999999999999999999]"),
        )
        .exit(1)
        .code("E0103"),
        num(
            "a million digits",
            &format!("1{} kg*m^2", repeat("0", 1_000_000)),
            "E0103",
        )
        .max_stderr(4 << 20),
    ]
}

/// A drive of `n` nodes joined by springs, each naming its second node with a typo.
fn typos(n: usize) -> String {
    let mut s = String::from("drive d {\n");
    for i in 0..n {
        s.push_str(&format!("    rigid node{i} {{ inertia = 1 kg*m^2 }}\n"));
    }
    for i in 1..n {
        s.push_str(&format!(
            "    spring s{i}: node{} -- nod{i} {{ torsion = 1 kN*m/rad }}\n",
            i - 1
        ));
    }
    s.push_str("}\n");
    s
}

fn big() -> Vec<Case> {
    let many_errors = format!(
        "drive d {{\n{}}}\n",
        (0..100_000)
            .map(|i| format!("    rigid n{i} {{ inertia = 1 }}\n"))
            .collect::<String>()
    );
    let many_syntax_errors = format!(
        "drive d {{\n{}}}\n",
        repeat("    rigid a { inertia = = }\n", 100_000)
    );
    vec![
        text(
            "a 1 MB unknown unit",
            drive("", &format!("1 {}", repeat("x", 1 << 20))),
        )
        .exit(1)
        .code("E0302")
        .max_stderr(8 << 20),
        text("a 1 MB unknown name", drive("", &repeat("x", 1 << 20)))
            .exit(1)
            .code("E0201")
            .max_stderr(8 << 20),
        text("100,000 errors", many_errors.clone())
            .exit(1)
            .code("E0301")
            .stderr_has("[E0109]")
            .max_stderr(100_000)
            .timeout(30),
        text("100,000 errors as JSON", many_errors.clone())
            .args("check m.drive --format json")
            .exit(1)
            .code("E0109")
            .check(stdout_below(200_000))
            .timeout(30),
        text("100,000 errors before modes", many_errors)
            .args("modes m.drive")
            .exit(1)
            .stderr_has("[E0109]")
            .max_stderr(100_000)
            .timeout(30),
        text("100,000 syntax errors", many_syntax_errors)
            .exit(1)
            .code("E0101")
            .stderr_has("[E0109]")
            .max_stderr(100_000)
            .timeout(30),
        text("20,000 misspelled node names", typos(20_000))
            .exit(1)
            .code("E0201")
            .stderr_has("[E0109]")
            .max_stderr(100_000)
            .timeout(30),
        text(
            "a 1 MB comment",
            format!("// {}\n{}", repeat("x", 1 << 20), drive("", "1 kg*m^2")),
        )
        .exit(0),
        text(
            "a byte order mark and tabs",
            format!("\u{feff}{}", drive("", "1 kg*m^2").replace("    ", "\t")),
        )
        .exit(0),
    ]
}

#[test]
fn odd_text_and_big_inputs() {
    let mut cases = line_ends();
    cases.extend(controls());
    cases.extend(look_alikes());
    cases.extend(numbers());
    cases.extend(big());
    harness::run_all(cases);
}
