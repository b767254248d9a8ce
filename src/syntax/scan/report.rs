//! The pre-scan's diagnostics: each names the character by its code point and says what to
//! write instead.

use super::MAX_NESTING;
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::chars::{self, LookAlike};

/// `U+FF11 U+FF12`, at most four of them.
fn code_points(run: &[char]) -> String {
    let mut s: Vec<String> = run.iter().take(4).map(|&c| chars::code_point(c)).collect();
    if run.len() > 4 {
        s.push(format!("and {} more", run.len() - 4));
    }
    s.join(" ")
}

/// The run as shown in a message: at most 16 characters.
fn shown(run: &[char]) -> String {
    let mut s: String = run.iter().take(16).collect();
    if run.len() > 16 {
        s.push('…');
    }
    s
}

pub(super) fn too_deep_at(span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0105",
        format!("brackets are nested more than {MAX_NESTING} deep"),
    )
    .primary(
        span,
        format!("this bracket opens level {}", MAX_NESTING + 1),
    )
    .help(format!(
        "drivec reads at most {MAX_NESTING} levels of `(`, `[` and `{{` together; name inner \
         parts with `const` declarations, or remove brackets that group nothing"
    ))
}

pub(super) fn control(span: Span, run: &[char]) -> Diagnostic {
    let first = run[0];
    let what = format!(
        "{} {}",
        chars::code_point(first),
        chars::control_name(first)
    );
    let message = if run.len() == 1 {
        format!("a control character, {what}, in the source")
    } else {
        format!(
            "{} control characters in the source, the first {what}",
            run.len()
        )
    };
    let it = if run.len() == 1 { "it" } else { "them" };
    Diagnostic::error("E0106", message)
        .primary(span, code_points(run))
        .help(format!(
            "delete {it}; control characters may appear only in comments (the file may be \
             damaged, or hold text pasted from a terminal)"
        ))
}

pub(super) fn escape_sequence(span: Span, tail: &str) -> Diagnostic {
    Diagnostic::error(
        "E0106",
        format!("a terminal escape sequence, U+001B ESCAPE then `{tail}`, in the source"),
    )
    .primary(span, "U+001B and what follows it")
    .help(
        "delete it: it is a terminal's colour or cursor code, pasted along with copied text; \
         control characters may appear only in comments",
    )
}

pub(super) fn bidi(span: Span, c: char) -> Diagnostic {
    Diagnostic::error(
        "E0106",
        format!(
            "a bidirectional-text control, {} {}, in the source",
            chars::code_point(c),
            chars::control_name(c)
        ),
    )
    .primary(span, "invisible, reorders the text around it")
    .help("delete it: it makes the text display in another order than drivec reads it")
}

pub(super) fn look_alike(span: Span, l: &LookAlike, run: &[char]) -> Diagnostic {
    let invisible = l.is_invisible();
    let what = format!("{} {}", chars::code_point(l.c), l.name);
    let message = if invisible {
        format!("{what} looks like {}", l.looks_like)
    } else {
        format!("`{}` ({what}) looks like {}", shown(run), l.looks_like)
    };
    let label = if run.len() == 1 {
        what
    } else {
        format!("{} times {what}", run.len())
    };
    Diagnostic::error("E0107", message)
        .primary(span, label)
        .help(l.help)
}

pub(super) fn full_width(span: Span, run: &[char], ascii: &str) -> Diagnostic {
    Diagnostic::error(
        "E0107",
        format!(
            "`{}` ({}) is the full-width form of `{ascii}`",
            shown(run),
            code_points(run)
        ),
    )
    .primary(span, "full-width characters")
    .help(format!(
        "write `{ascii}` in plain (half-width) characters; an input method may be set to \
         full width"
    ))
}

pub(super) fn superscript(span: Span, run: &[char], exp: &str) -> Diagnostic {
    Diagnostic::error(
        "E0107",
        format!(
            "`{}` ({}) is a superscript exponent",
            shown(run),
            code_points(run)
        ),
    )
    .primary(span, format!("write `{exp}`"))
    .help(format!(
        "exponents are written with `^`: `{exp}`, as in `kg*m^2`"
    ))
}

pub(super) fn latin_look_alike(span: Span, c: char, latin: char) -> Diagnostic {
    Diagnostic::error(
        "E0107",
        format!(
            "`{c}` ({}) is a Cyrillic or Greek letter that looks like the Latin `{latin}`",
            chars::code_point(c)
        ),
    )
    .primary(span, format!("not the Latin `{latin}`"))
    .help(format!(
        "retype it as the Latin letter `{latin}`: names are written in ASCII letters, digits \
         and `_`"
    ))
}

pub(super) fn foreign(span: Span, run: &[char]) -> Diagnostic {
    Diagnostic::error(
        "E0108",
        format!(
            "`{}` ({}) is not part of the .drive syntax",
            shown(run),
            code_points(run)
        ),
    )
    .primary(span, "not read outside comments")
    .help(
        "names, numbers and operators are ASCII (`beta`, not `β`); units may use `µ`, `Ω` and \
         `°`; anything else belongs in a comment (`// ...`)",
    )
}
