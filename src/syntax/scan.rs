//! The pre-scan: one pass over the text before pest sees it. It refuses brackets nested
//! deeper than [`MAX_NESTING`]: the grammar recurses once per bracket, so such a text is
//! reported at the bracket that goes too deep and not parsed at all (a real file nests a few
//! levels).

use crate::diag::Diagnostic;
use crate::source::{SourceId, Span};

/// The deepest nesting of `(`, `[` and `{` (together) that a file may have.
/// The shipped examples nest 4 deep at most; at 32 the whole front end stays well inside a
/// 256 KiB stack (a nested call costs about 2.4 KiB of it, mostly in the parser).
pub const MAX_NESTING: usize = 32;

pub(super) struct Scan {
    pub diagnostics: Vec<Diagnostic>,
    /// Nested too deep to be parsed.
    pub too_deep: bool,
}

pub(super) fn scan(text: &str, source: SourceId) -> Scan {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut diagnostics = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if matches!(b.get(i + 1), Some(b'/' | b'*')) => {
                i += comment_len(&text[i..]);
                continue;
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING && diagnostics.is_empty() {
                    diagnostics.push(too_deep_at(Span::new(source, i, i + 1)));
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    Scan {
        too_deep: !diagnostics.is_empty(),
        diagnostics,
    }
}

/// The length of the comment at the start of `rest`, as the grammar reads it.
fn comment_len(rest: &str) -> usize {
    if let Some(body) = rest.strip_prefix("/*") {
        body.find("*/").map_or(rest.len(), |k| k + 4)
    } else {
        rest.find('\n').unwrap_or(rest.len())
    }
}

fn too_deep_at(span: Span) -> Diagnostic {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(text: &str) -> Vec<&'static str> {
        scan(text, SourceId(0))
            .diagnostics
            .iter()
            .map(|d| d.code)
            .collect()
    }

    #[test]
    fn nesting_is_counted_outside_comments_only() {
        let deep = "(".repeat(MAX_NESTING + 1);
        assert_eq!(codes(&deep), ["E0105"]);
        assert!(codes(&"(".repeat(MAX_NESTING)).is_empty());
        assert!(codes(&format!("// {deep}\n/* {deep} */")).is_empty());
        let text = format!("x = {deep}");
        let s = scan(&text, SourceId(0));
        assert!(s.too_deep);
        assert_eq!(
            s.diagnostics[0].primary_span().map(|s| s.start),
            Some(4 + MAX_NESTING as u32)
        );
    }
}
