//! Syntax errors in words a user reads: pest's rule lists are renamed ("expected `=`"),
//! deduplicated, and given a help line for the common shapes of mistake.

use super::Rule;
use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};
use pest::error::{ErrorVariant, InputLocation};

/// What a rule means to a reader, or `None` for rules a reader should never see.
fn word(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::ident | Rule::path => "a name",
        Rule::number | Rule::quantity | Rule::integer | Rule::count => "a number",
        Rule::expr | Rule::value | Rule::paren | Rule::list | Rule::call => "a value",
        Rule::neg | Rule::plus => "a value",
        Rule::unit | Rule::unit_term | Rule::unit_name => "a unit",
        Rule::unit_exp => "an integer exponent",
        Rule::unit_op => "`*` or `/` in a unit",
        Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::pow => "an operator",
        Rule::assign => "`=`",
        Rule::colon | Rule::connect | Rule::model_ref => "`:`",
        Rule::link => "`--`",
        Rule::dotdot => "`..`",
        Rule::lbrace | Rule::body | Rule::import_list => "`{`",
        Rule::rbrace => "`}`",
        Rule::comma => "`,`",
        Rule::semicolon => "`;`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::lbracket => "`[`",
        Rule::rbracket => "`]`",
        Rule::dot => "`.`",
        Rule::import_all => "`*`",
        Rule::kw_on | Rule::attach => "`on`",
        Rule::kw_in => "`in`",
        Rule::relation | Rule::at_most | Rule::at_least | Rule::kw_outside => {
            "`<=`, `>=`, `outside` or `in`"
        }
        Rule::kw_at => "`at`",
        Rule::kw_for => "`for`",
        Rule::kw_fixed | Rule::fixed => "`fixed`",
        Rule::kw_import
        | Rule::kw_const
        | Rule::kw_design
        | Rule::kw_minimize
        | Rule::kw_vary
        | Rule::import_stmt
        | Rule::const_decl
        | Rule::design_decl
        | Rule::block
        | Rule::strict_top => "a declaration",
        Rule::property
        | Rule::strict_entry
        | Rule::minimize_stmt
        | Rule::vary_stmt
        | Rule::require_stmt
        | Rule::kw_require => "a property or declaration",
        Rule::EOI => "end of file",
        _ => return None,
    })
}

/// The token at `pos`, as a reader would name it.
fn found_at(text: &str, pos: usize) -> (String, usize) {
    let rest = &text[pos.min(text.len())..];
    let Some(c) = rest.chars().next() else {
        return ("end of file".to_string(), 0);
    };
    if c.is_alphanumeric() || c == '_' {
        let len: usize = rest
            .char_indices()
            .take_while(|(_, c)| c.is_alphanumeric() || *c == '_' || *c == '.')
            .map(|(_, c)| c.len_utf8())
            .sum();
        let w = rest[..len].trim_end_matches('.');
        return (format!("`{w}`"), w.len());
    }
    if c == '\n' || c == '\r' {
        return ("end of line".to_string(), 0);
    }
    let n = if rest.starts_with("--") || rest.starts_with("..") || rest.starts_with("//") {
        2
    } else {
        c.len_utf8()
    };
    (format!("`{}`", &rest[..n]), n)
}

fn join_or(words: &[&str]) -> String {
    match words {
        [] => String::new(),
        [a] => a.to_string(),
        _ => {
            let (last, head) = words.split_last().expect("non-empty");
            format!("{} or {}", head.join(", "), last)
        }
    }
}

pub(super) fn from_pest(
    text: &str,
    source: SourceId,
    offset: usize,
    e: &pest::error::Error<Rule>,
) -> Diagnostic {
    let pos = offset
        + match e.location {
            InputLocation::Pos(p) => p,
            InputLocation::Span((s, _)) => s,
        };
    let mut expected: Vec<&str> = Vec::new();
    if let ErrorVariant::ParsingError { positives, .. } = &e.variant {
        for r in positives {
            if let Some(w) = word(*r) {
                if !expected.contains(&w) {
                    expected.push(w);
                }
            }
        }
    }
    // Order from the most specific punctuation to the most general.
    expected.sort_by_key(|w| (!w.starts_with('`'), *w == "a property or declaration", *w));
    let (found, len) = found_at(text, pos);
    let span = Span::new(source, pos, pos + len);

    let at_end = pos >= text.trim_end().len();
    if at_end {
        if let Some(d) = block_comment_unclosed(text, source) {
            return d;
        }
    }
    if let Some(d) = shape_mistake(text, source, offset) {
        return d;
    }
    if let Some((open, close_at)) = mismatched_closer(text, offset, pos, at_end) {
        let (close, what) = closer_of(text.as_bytes()[open]);
        return Diagnostic::error("E0102", format!("this {what} is never closed"))
            .primary(
                Span::new(source, open, open + 1),
                format!("unclosed {what}"),
            )
            .secondary(
                Span::new(source, close_at, close_at + 1),
                format!("expected `{close}` before this"),
            )
            .help(format!("add the missing `{close}`"));
    }
    if let Some(open) = at_end.then(|| unclosed_delimiter(text, pos)).flatten() {
        let (close, what) = closer_of(text.as_bytes()[open]);
        if found == "end of file" {
            return Diagnostic::error("E0102", format!("this {what} is never closed"))
                .primary(
                    Span::new(source, open, open + 1),
                    format!("unclosed {what}"),
                )
                .secondary(span, format!("the file ends here, expected `{close}`"))
                .help(format!(
                    "add the missing `{close}`; if it is there, look for a `{close}` missing or \
                     doubled inside"
                ));
        }
    }

    let message = if expected.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {}, found {found}", join_or(&expected))
    };
    let label = if expected.is_empty() {
        "not expected here".to_string()
    } else {
        format!("expected {}", join_or(&expected))
    };
    let before = text[..pos.min(text.len())].trim_end();
    let help = help_for(&expected, &found, before, text, pos);
    Diagnostic::error("E0101", message)
        .primary(span, label)
        .help(help)
}

fn help_for(expected: &[&str], found: &str, before: &str, text: &str, pos: usize) -> String {
    let rest = &text[pos.min(text.len())..];
    if rest.starts_with("///") {
        return "a doc comment `///` documents the declaration or property after it; \
                use `//` for a plain comment"
            .to_string();
    }
    if expected.contains(&"`=`") && (found.starts_with('`') && found.len() > 2) {
        if rest.starts_with(|c: char| c.is_ascii_digit()) {
            return "a property is written `name = value`".to_string();
        }
        return "a property is written `name = value`; a declaration is written \
                `kind name { ... }`"
            .to_string();
    }
    if expected.contains(&"a unit")
        || before.ends_with(|c: char| c.is_ascii_digit()) && found.starts_with("`(")
    {
        return "units follow their number on the same line: `2.1e5 N*m/rad`, `0.84 mH`, `20 deg`"
            .to_string();
    }
    if expected.contains(&"a value") {
        return "a value is a number with its unit (`12 kg*m^2`), a name, a call such as \
                `sqrt(x)`, a list `[a, b]` or a tuple `(x, y, z)`"
            .to_string();
    }
    if expected.contains(&"`{`") {
        return "a declaration is written `kind name { property = value ... }`".to_string();
    }
    if expected.contains(&"`}`") {
        return "close the block with `}`, or separate its entries with a new line, `,` or `;`"
            .to_string();
    }
    if expected.contains(&"a declaration") {
        return "at the top level of a file come `import`, `const`, `design`, `drive`, \
                `material`, `motor_type` and the analyses `simulate`, `modes`, `sensitivity`, \
                `optimize`"
            .to_string();
    }
    "see `drivec explain E0101` for the shapes of declarations, properties and values".to_string()
}

fn closer_of(open: u8) -> (char, &'static str) {
    match open {
        b'(' => (')', "parenthesis"),
        b'[' => (']', "bracket"),
        _ => ('}', "brace"),
    }
}

/// `/*` without its `*/`.
pub(super) fn block_comment_unclosed(text: &str, source: SourceId) -> Option<Diagnostic> {
    let mut depth = 0usize;
    let mut first_open = None;
    let b = text.as_bytes();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'/' && b[i + 1] == b'/' && depth == 0 {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if b[i] == b'/' && b[i + 1] == b'*' && depth == 0 {
            first_open = Some(i);
            depth = 1;
            i += 2;
            continue;
        }
        if b[i] == b'*' && b[i + 1] == b'/' && depth > 0 {
            depth -= 1;
            i += 2;
            continue;
        }
        i += 1;
    }
    let open = first_open.filter(|_| depth > 0)?;
    Some(
        Diagnostic::error("E0102", "this block comment is never closed")
            .primary(Span::new(source, open, open + 2), "opened here")
            .help("close it with `*/`"),
    )
}

/// Common shapes of mistake at the start of an entry, said in their own words.
fn shape_mistake(text: &str, source: SourceId, offset: usize) -> Option<Diagnostic> {
    let rest = text.get(offset..)?;
    let ident_len = rest
        .char_indices()
        .take_while(|(i, c)| c.is_ascii_alphabetic() || *c == '_' || (*i > 0 && c.is_ascii_digit()))
        .count();
    if ident_len > 0 {
        let after = &rest[ident_len..];
        let blanks = after.len() - after.trim_start_matches([' ', '\t']).len();
        let next = after[blanks..].chars().next();
        if blanks > 0 && next.is_some_and(|c| c.is_ascii_digit() || "-+([".contains(c)) {
            let name = &rest[..ident_len];
            let at = offset + ident_len;
            return Some(
                Diagnostic::error("E0101", format!("expected `=` after `{name}`"))
                    .primary(Span::new(source, at, at + blanks), "expected `=` here")
                    .help(format!(
                        "a property is written `name = value`: `{name} = {}`",
                        after[blanks..]
                            .split(['\n', '}', ',', ';'])
                            .next()
                            .unwrap_or("")
                            .split("//")
                            .next()
                            .unwrap_or("")
                            .trim()
                    )),
            );
        }
    }
    let op = rest.chars().next()?;
    if "+*/^".contains(op) {
        return Some(
            Diagnostic::error("E0101", format!("expected a value after `{op}`"))
                .primary(
                    Span::new(source, offset, offset + 1),
                    "this operator has nothing on its right",
                )
                .help("complete the expression, or remove the operator"),
        );
    }
    None
}

/// The offsets and bytes of the brackets in `text[from..to]`, outside comments.
fn brackets(text: &str, from: usize, to: usize) -> Vec<(usize, u8)> {
    let b = text.as_bytes();
    let end = to.min(b.len());
    let mut out = Vec::new();
    let mut i = from;
    while i < end {
        match (b[i], b.get(i + 1)) {
            (b'/', Some(b'/')) => {
                while i < end && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            (b'/', Some(b'*')) => {
                i += 2;
                while i + 1 < end && !(b[i] == b'*' && b[i + 1] == b'/') {
                    i += 1;
                }
                i += 2;
                continue;
            }
            (c @ (b'(' | b'[' | b'{' | b')' | b']' | b'}'), _) => out.push((i, c)),
            _ => {}
        }
        i += 1;
    }
    out
}

/// A closing bracket before or at `pos` that closes a different kind of bracket, or that
/// sits at the indentation of an outer block: (offset of the unclosed opener, of the closer).
fn mismatched_closer(
    text: &str,
    from: usize,
    pos: usize,
    by_indent: bool,
) -> Option<(usize, usize)> {
    let b = text.as_bytes();
    let indent_of = |i: usize| {
        let line_start = text[..i].rfind('\n').map_or(0, |k| k + 1);
        text[line_start..].len() - text[line_start..].trim_start_matches([' ', '\t']).len()
    };
    let mut stack: Vec<usize> = Vec::new();
    for (i, c) in brackets(text, from, pos + 1) {
        let want = match c {
            b')' => b'(',
            b']' => b'[',
            b'}' => b'{',
            _ => {
                stack.push(i);
                continue;
            }
        };
        match stack.last() {
            Some(&top) if b[top] == want => {
                // A `}` at the indentation of an outer `{` line: the inner one is open.
                if by_indent && c == b'}' && text[..i].trim_end_matches([' ', '\t']).ends_with('\n')
                {
                    let ind = indent_of(i);
                    if indent_of(top) != ind
                        && stack
                            .iter()
                            .rev()
                            .skip(1)
                            .any(|&o| b[o] == b'{' && indent_of(o) == ind)
                    {
                        return Some((top, i));
                    }
                }
                stack.pop();
            }
            Some(&top) => return Some((top, i)),
            None => {}
        }
    }
    None
}

/// The byte offset of an opening bracket before `pos` that is still open at `pos`, skipping
/// comments. Used to point at the real culprit when the parser only notices at the end.
fn unclosed_delimiter(text: &str, pos: usize) -> Option<usize> {
    let mut stack: Vec<usize> = Vec::new();
    for (i, c) in brackets(text, 0, pos) {
        if matches!(c, b'(' | b'[' | b'{') {
            stack.push(i);
        } else {
            stack.pop();
        }
    }
    stack.last().copied()
}

/// A declaration parsed on its own but the parser could not continue after it.
pub(super) fn unexpected_after(text: &str, source: SourceId, pos: usize) -> Diagnostic {
    let (found, len) = found_at(text, pos);
    Diagnostic::error("E0101", format!("unexpected {found}"))
        .primary(Span::new(source, pos, pos + len), "not expected here")
        .help("separate entries with a new line, `,` or `;`")
}

pub(super) fn bad_number(span: Span, text: &str) -> Diagnostic {
    let small = text.contains("e-") || text.contains("E-");
    let text = crate::suggest::clip(text);
    Diagnostic::error(
        "E0103",
        format!(
            "the number `{text}` is too {}",
            if small { "small" } else { "large" }
        ),
    )
    .primary(
        span,
        if small {
            "below the smallest normal 64-bit float, about 2.2e-308"
        } else {
            "not a finite number"
        },
    )
    .help("numbers must fit a 64-bit float (about 2.2e-308 to 1.8e308); check the exponent")
}

pub(super) fn bad_index(span: Span, text: &str) -> Diagnostic {
    let text = crate::suggest::clip(text);
    Diagnostic::error("E0103", format!("the index `{text}` is too large"))
        .primary(span, "not an index of any node")
        .help("interior nodes and planets are numbered from 1: `s1[2]`, `p1.planet[1]`")
}

/// Syntax errors past the limit: said once, where the first unreported one begins.
pub(super) fn too_many(span: Span, reported: usize, more: usize) -> Diagnostic {
    let (entries, verb, label) = if more == 1 {
        ("entry", "does", "it starts here")
    } else {
        ("entries", "do", "the first of them starts here")
    };
    Diagnostic::error(
        "E0109",
        format!(
            "{more} more {entries} {verb} not parse, not reported after the first {reported} \
             syntax errors"
        ),
    )
    .primary(span, label)
    .help("fix the first errors and check again: many of the others may be their follow-ons")
}
