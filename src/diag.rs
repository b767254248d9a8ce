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

#[derive(Clone, Debug)]
pub struct Label {
    pub span: Span,
    pub message: String,
    pub primary: bool,
}

/// A finding about the source: a code from [`crate::codes`], a message, a primary span,
/// secondary labels, notes and one help line saying what to do.
#[derive(Clone, Debug)]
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
    let mut out = String::new();
    for d in diags {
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
    let mut w = term::termcolor::Ansi::new(out);
    for d in diags {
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
    let mut out = String::new();
    for d in diags {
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
