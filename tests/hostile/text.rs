//! Odd text and big inputs (Class::Text): numbers and units out of range.

use crate::deep::{check, drive};
use crate::harness::{self, repeat, Case, Class};

fn text(name: &str, text: impl AsRef<[u8]>) -> Case {
    check(Class::Text, name, text).timeout(10)
}

/// The small drive with `from` replaced by `to` in its source.
fn edited(from: &str, to: &str) -> String {
    let d = drive("", "1 kg*m^2");
    assert!(d.contains(from), "{from}");
    d.replacen(from, to, 1)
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

#[test]
fn odd_text_and_big_inputs() {
    harness::run_all(numbers());
}
