//! Source texts and byte spans into them. Knows nothing of any phase.
//!
//! Line ends are `\n`, `\r\n` and a lone `\r` (old Mac files): a lone `\r` is stored as `\n`,
//! byte for byte, so every offset stays what it was in the file and every phase (the
//! grammar, line numbers, snippets) sees one kind of line end.
//!
//! Diagnostics show a text through [`Shown`]: there, control characters and
//! bidirectional-text controls are escaped (`\u{1b}`), so that a source can never send raw
//! control sequences to the terminal that shows its diagnostics.

use codespan_reporting::files;
use std::borrow::Cow;
use std::ops::Range;

/// Index of a source text in a [`SourceDb`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceId(pub u32);

/// A byte range `start..end` in one source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    pub source: SourceId,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(source: SourceId, start: usize, end: usize) -> Span {
        Span {
            source,
            start: start as u32,
            end: end as u32,
        }
    }

    /// The smallest span covering both (same source assumed).
    pub fn to(self, other: Span) -> Span {
        Span {
            source: self.source,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

struct File {
    name: String,
    text: String,
    line_starts: Vec<usize>,
    /// The text with its control characters escaped, when it has any.
    shown: Option<Escaped>,
}

/// A text with escapes, and where its offsets moved.
struct Escaped {
    text: String,
    line_starts: Vec<usize>,
    /// For each escaped character: (its end in the source, how much later the shown text
    /// is from there on).
    shifts: Vec<(usize, usize)>,
}

/// Every text the compiler has read: user files and the embedded stdlib modules.
#[derive(Default)]
pub struct SourceDb {
    files: Vec<File>,
}

impl SourceDb {
    pub fn new() -> SourceDb {
        SourceDb::default()
    }

    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> SourceId {
        let text = lone_cr_as_lf(text.into());
        let line_starts = line_starts(&text);
        let shown = escape(&text);
        self.files.push(File {
            name: name.into(),
            text,
            line_starts,
            shown,
        });
        SourceId(self.files.len() as u32 - 1)
    }

    fn file(&self, id: SourceId) -> Option<&File> {
        self.files.get(id.0 as usize)
    }

    pub fn text(&self, id: SourceId) -> &str {
        self.file(id).map_or("", |f| f.text.as_str())
    }

    pub fn name(&self, id: SourceId) -> &str {
        self.file(id).map_or("", |f| f.name.as_str())
    }

    pub fn slice(&self, span: Span) -> &str {
        self.text(span.source).get(span.range()).unwrap_or("")
    }

    /// One-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, id: SourceId, offset: usize) -> (usize, usize) {
        let text = self.text(id);
        let offset = floor_char_boundary(text, offset.min(text.len()));
        let starts = self.file(id).map_or(&[0][..], |f| &f.line_starts[..]);
        let line = starts.partition_point(|&s| s <= offset).max(1);
        let col = text[starts[line - 1]..offset].chars().count() + 1;
        (line, col)
    }

    pub fn len(&self) -> usize {
        self.files.len()
    }

    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// The texts as diagnostics show them.
    pub fn shown(&self) -> Shown<'_> {
        Shown(self)
    }
}

/// A lone `\r` becomes `\n`; `\r\n` stays.
fn lone_cr_as_lf(text: String) -> String {
    let b = text.as_bytes();
    let lone = |i: usize| b[i] == b'\r' && b.get(i + 1) != Some(&b'\n');
    if !(0..b.len()).any(lone) {
        return text;
    }
    let mut bytes = text.into_bytes();
    for i in 0..bytes.len() {
        if bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n') {
            bytes[i] = b'\n';
        }
    }
    // One ASCII byte replaced by another: still UTF-8.
    String::from_utf8(bytes).unwrap_or_default()
}

fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Controls that reorder how text is displayed (it then reads otherwise than it parses).
pub fn is_bidi(c: char) -> bool {
    matches!(
        c,
        '\u{61C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}'
    )
}

/// Characters a terminal would act on instead of showing: controls other than tab and line
/// ends, and bidirectional controls.
fn hidden(c: char) -> bool {
    (c.is_control() && !matches!(c, '\t' | '\n' | '\r')) || is_bidi(c)
}

/// `s` with every hidden character written as its escape, `\u{1b}`.
pub fn escape_text(s: &str) -> Cow<'_, str> {
    if !s.chars().any(hidden) {
        return Cow::Borrowed(s);
    }
    Cow::Owned(
        s.chars()
            .fold(String::with_capacity(s.len()), |mut out, c| {
                if hidden(c) {
                    out.push_str(&c.escape_unicode().to_string());
                } else {
                    out.push(c);
                }
                out
            }),
    )
}

fn escape(text: &str) -> Option<Escaped> {
    if !text.chars().any(hidden) {
        return None;
    }
    let mut out = String::with_capacity(text.len() + 16);
    let mut shifts = Vec::new();
    for (i, c) in text.char_indices() {
        if hidden(c) {
            out.push_str(&c.escape_unicode().to_string());
            shifts.push((i + c.len_utf8(), out.len() - (i + c.len_utf8())));
        } else {
            out.push(c);
        }
    }
    Some(Escaped {
        line_starts: line_starts(&out),
        text: out,
        shifts,
    })
}

/// The texts and names of a [`SourceDb`] as diagnostics show them, for codespan-reporting.
pub struct Shown<'a>(&'a SourceDb);

impl Shown<'_> {
    /// Where a span of the source lies in the shown text.
    pub fn range(&self, span: Span) -> Range<usize> {
        let Some(e) = self.0.file(span.source).and_then(|f| f.shown.as_ref()) else {
            return span.range();
        };
        let at = |x: usize| {
            let k = e.shifts.partition_point(|&(end, _)| end <= x);
            x + k.checked_sub(1).map_or(0, |k| e.shifts[k].1)
        };
        // Spans lie on character boundaries, so never inside an escaped character.
        at(span.start as usize)..at(span.end as usize)
    }

    fn file(&self, id: usize) -> Result<&File, files::Error> {
        self.0.files.get(id).ok_or(files::Error::FileMissing)
    }

    fn text_and_starts(&self, id: usize) -> Result<(&str, &[usize]), files::Error> {
        let f = self.file(id)?;
        Ok(match &f.shown {
            Some(e) => (&e.text, &e.line_starts),
            None => (&f.text, &f.line_starts),
        })
    }
}

impl<'a> files::Files<'a> for Shown<'_> {
    type FileId = usize;
    type Name = Cow<'a, str>;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<Cow<'a, str>, files::Error> {
        Ok(escape_text(&self.file(id)?.name))
    }

    fn source(&'a self, id: usize) -> Result<&'a str, files::Error> {
        Ok(self.text_and_starts(id)?.0)
    }

    fn line_index(&'a self, id: usize, byte_index: usize) -> Result<usize, files::Error> {
        let starts = self.text_and_starts(id)?.1;
        Ok(starts
            .partition_point(|&s| s <= byte_index)
            .saturating_sub(1))
    }

    fn line_range(&'a self, id: usize, line_index: usize) -> Result<Range<usize>, files::Error> {
        let (text, starts) = self.text_and_starts(id)?;
        let start = *starts.get(line_index).ok_or(files::Error::LineTooLarge {
            given: line_index,
            max: starts.len() - 1,
        })?;
        let end = starts.get(line_index + 1).copied().unwrap_or(text.len());
        Ok(start..end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_line_end_starts_a_line() {
        let mut db = SourceDb::new();
        let id = db.add("t", "a\rb\r\nc\nd");
        assert_eq!(db.text(id), "a\nb\r\nc\nd");
        assert_eq!(db.line_col(id, 2), (2, 1));
        assert_eq!(db.line_col(id, 5), (3, 1));
        assert_eq!(db.line_col(id, 7), (4, 1));
        assert_eq!(db.line_col(id, 8), (4, 2));
    }

    #[test]
    fn control_characters_are_escaped_where_shown() {
        let mut db = SourceDb::new();
        let id = db.add("e\u{1b}.drive", "x\u{1b}[31m = 1\n\u{7}y");
        let shown = db.shown();
        use files::Files;
        assert_eq!(shown.name(0).unwrap(), "e\\u{1b}.drive");
        let text = shown.source(0).unwrap();
        assert_eq!(text, "x\\u{1b}[31m = 1\n\\u{7}y");
        // `[31m` starts after the escape; the escape itself is covered whole.
        assert_eq!(&text[shown.range(Span::new(id, 2, 6))], "[31m");
        assert_eq!(&text[shown.range(Span::new(id, 1, 2))], "\\u{1b}");
        assert_eq!(&text[shown.range(Span::new(id, 11, 13))], "\\u{7}y");
        assert_eq!(shown.line_index(0, text.find('y').unwrap()).unwrap(), 1);
        assert_eq!(escape_text("a\u{202E}b"), "a\\u{202e}b");
    }
}
