//! The one diagnostic type of drivec, the sink that collects them, and their rendering
//! (codespan-reporting for people, JSON lines for editors and CI).
//!
//! Phases build [`Diagnostic`]s; only this module knows codespan-reporting.

use crate::source::{escape_text, Shown, SourceDb, Span};
use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;
use serde::Serialize;
use std::borrow::Cow;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Warning,
    Error,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub span: Span,
    pub message: String,
    pub primary: bool,
}

/// A finding about the source: a code from [`crate::codes`], a message, a primary span,
/// secondary labels, notes and one help line saying what to do.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: &'static str,
    pub message: String,
    pub labels: Vec<Label>,
    pub notes: Vec<String>,
    pub help: String,
}

impl Diagnostic {
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Error, code, message)
    }

    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Warning, code, message)
    }

    fn new(severity: Severity, code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity,
            code,
            message: message.into(),
            labels: Vec::new(),
            notes: Vec::new(),
            help: String::new(),
        }
    }

    /// The span the diagnostic is about. Every diagnostic has exactly one.
    pub fn primary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: true,
        });
        self
    }

    pub fn secondary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: false,
        });
        self
    }

    pub fn note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = help.into();
        self
    }

    pub fn primary_span(&self) -> Option<Span> {
        self.labels.iter().find(|l| l.primary).map(|l| l.span)
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Collects the diagnostics of a run, in the order they were found.
#[derive(Default, Debug)]
pub struct Sink {
    diags: Vec<Diagnostic>,
}

impl Sink {
    pub fn new() -> Sink {
        Sink::default()
    }

    pub fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    pub fn error_count(&self) -> usize {
        self.diags.iter().filter(|d| d.is_error()).count()
    }

    pub fn has_errors(&self) -> bool {
        self.diags.iter().any(Diagnostic::is_error)
    }

    pub fn extend(&mut self, diags: impl IntoIterator<Item = Diagnostic>) {
        self.diags.extend(diags);
    }

    /// Moves another sink's diagnostics into this one.
    pub fn append(&mut self, mut other: Sink) {
        self.diags.append(&mut other.diags);
    }

    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diags
    }

    /// Diagnostics sorted by file and position, so output does not depend on the order in
    /// which checks ran.
    pub fn into_sorted(mut self) -> Vec<Diagnostic> {
        self.diags.sort_by_key(|d| {
            let s = d.primary_span();
            (s.map(|s| (s.source, s.start, s.end)), d.code)
        });
        self.diags
    }
}

/// The most diagnostics shown for one run. Past it, errors are shown before warnings, each in
/// source order, and one last diagnostic (E0109) says how many more there are: a file with
/// 100,000 mistakes prints a page, not megabytes.
pub const MAX_SHOWN: usize = 100;

/// The diagnostics to show, in their order, and the notice of the rest, if any.
fn limited(diags: &[Diagnostic]) -> (Vec<&Diagnostic>, Option<Diagnostic>) {
    if diags.len() <= MAX_SHOWN {
        return (diags.iter().collect(), None);
    }
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let mut room_for_warnings = MAX_SHOWN.saturating_sub(errors);
    let mut room_for_errors = MAX_SHOWN;
    let mut shown = Vec::with_capacity(MAX_SHOWN);
    // The first hidden error, else the first hidden warning, and how many of each.
    let (mut first_error, mut first_warning) = (None, None);
    let (mut hidden_errors, mut hidden_warnings) = (0, 0);
    for d in diags {
        let room = if d.is_error() {
            &mut room_for_errors
        } else {
            &mut room_for_warnings
        };
        if *room > 0 {
            *room -= 1;
            shown.push(d);
        } else if d.is_error() {
            first_error.get_or_insert(d);
            hidden_errors += 1;
        } else {
            first_warning.get_or_insert(d);
            hidden_warnings += 1;
        }
    }
    let notice = first_error
        .or(first_warning)
        .map(|d| not_shown(d, hidden_errors, hidden_warnings));
    (shown, notice)
}

fn not_shown(first: &Diagnostic, errors: usize, warnings: usize) -> Diagnostic {
    let count = |n: usize, what: &str| match n {
        0 => None,
        1 => Some(format!("1 more {what}")),
        n => Some(format!("{n} more {what}s")),
    };
    let what = [count(errors, "error"), count(warnings, "warning")]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(" and ");
    let mut d = Diagnostic::error("E0109", format!("{what} not shown")).help(format!(
        "drivec shows {MAX_SHOWN} diagnostics, errors first; fix these and check again"
    ));
    if let Some(span) = first.primary_span() {
        d = d.primary(
            span,
            format!("the first not shown, {}, is here", first.code),
        );
    }
    d
}

fn to_codespan(shown: &Shown, d: &Diagnostic) -> cs::Diagnostic<usize> {
    let severity = match d.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    let labels = d
        .labels
        .iter()
        .map(|l| {
            let style = if l.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            cs::Label::new(style, l.span.source.0 as usize, shown.range(l.span))
                .with_message(escape_text(&l.message))
        })
        .collect();
    let mut notes: Vec<String> = d
        .notes
        .iter()
        .map(|n| format!("note: {}", escape_text(n)))
        .collect();
    if !d.help.is_empty() {
        notes.push(format!("help: {}", escape_text(&d.help)));
    }
    cs::Diagnostic::new(severity)
        .with_code(d.code)
        .with_message(escape_text(&d.message))
        .with_labels(labels)
        .with_notes(notes)
}

fn config() -> term::Config {
    term::Config::default()
}

/// Renders without colour, as the golden tests compare it.
pub fn render_plain(db: &SourceDb, diags: &[Diagnostic]) -> String {
    let shown = db.shown();
    let (diags, notice) = limited(diags);
    let mut out = String::new();
    for d in diags.into_iter().chain(notice.as_ref()) {
        match term::emit_into_string(&config(), &shown, &to_codespan(&shown, d)) {
            Ok(s) => out.push_str(&s),
            Err(e) => out.push_str(&format!(
                "{}[{}]: {} (render failed: {e})\n",
                sev(d),
                d.code,
                escape_text(&d.message)
            )),
        }
    }
    out
}

/// Renders for a terminal, with colour when `color` is set.
pub fn render_to(
    db: &SourceDb,
    diags: &[Diagnostic],
    color: bool,
    out: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    if !color {
        return out.write_all(render_plain(db, diags).as_bytes());
    }
    let shown = db.shown();
    let (diags, notice) = limited(diags);
    let mut w = term::termcolor::Ansi::new(out);
    for d in diags.into_iter().chain(notice.as_ref()) {
        term::emit_to_write_style(&mut w, &config(), &shown, &to_codespan(&shown, d))
            .map_err(std::io::Error::other)?;
    }
    Ok(())
}

fn sev(d: &Diagnostic) -> &'static str {
    match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    file: &'a str,
    start: u32,
    end: u32,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    primary: bool,
    message: Cow<'a, str>,
}

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    severity: Severity,
    code: &'a str,
    message: Cow<'a, str>,
    file: &'a str,
    line: usize,
    column: usize,
    labels: Vec<JsonLabel<'a>>,
    notes: Vec<Cow<'a, str>>,
    help: Cow<'a, str>,
}

/// One JSON object per line per diagnostic; positions are one-based lines and columns
/// (characters) plus byte offsets.
pub fn render_json_lines(db: &SourceDb, diags: &[Diagnostic]) -> String {
    let (diags, notice) = limited(diags);
    let mut out = String::new();
    for d in diags.into_iter().chain(notice.as_ref()) {
        let labels: Vec<JsonLabel> = d
            .labels
            .iter()
            .map(|l| {
                let (line, column) = db.line_col(l.span.source, l.span.start as usize);
                let (end_line, end_column) = db.line_col(l.span.source, l.span.end as usize);
                JsonLabel {
                    file: db.name(l.span.source),
                    start: l.span.start,
                    end: l.span.end,
                    line,
                    column,
                    end_line,
                    end_column,
                    primary: l.primary,
                    message: escape_text(&l.message),
                }
            })
            .collect();
        let primary = labels.iter().find(|l| l.primary);
        let j = JsonDiagnostic {
            severity: d.severity,
            code: d.code,
            message: escape_text(&d.message),
            file: primary.map_or("", |l| l.file),
            line: primary.map_or(0, |l| l.line),
            column: primary.map_or(0, |l| l.column),
            labels,
            notes: d.notes.iter().map(|n| escape_text(n)).collect(),
            help: escape_text(&d.help),
        };
        match serde_json::to_string(&j) {
            Ok(s) => out.push_str(&s),
            Err(_) => out.push_str("{}"),
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceId;

    fn at(code: &'static str, warning: bool, i: usize) -> Diagnostic {
        let d = if warning {
            Diagnostic::warning(code, "w")
        } else {
            Diagnostic::error(code, "e")
        };
        d.primary(Span::new(SourceId(0), i, i + 1), "here")
    }

    #[test]
    fn errors_are_shown_before_warnings_and_the_rest_is_counted() {
        let mut diags: Vec<Diagnostic> = (0..50).map(|i| at("W0402", true, i)).collect();
        diags.extend((50..250).map(|i| at("E0301", false, i)));
        let (shown, notice) = limited(&diags);
        assert_eq!(shown.len(), MAX_SHOWN);
        assert!(shown.iter().all(|d| d.is_error()));
        let notice = notice.expect("a notice");
        assert_eq!(notice.code, "E0109");
        assert_eq!(
            notice.message,
            "100 more errors and 50 more warnings not shown"
        );
        // It points at the first error left out, not at the first warning.
        assert_eq!(notice.primary_span().map(|s| s.start), Some(150));
        let few: Vec<Diagnostic> = (0..MAX_SHOWN).map(|i| at("E0301", false, i)).collect();
        assert!(limited(&few).1.is_none());
    }
}
