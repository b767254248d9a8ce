//! AST to [`Model`]: names and imports, units to SI, design variables and their bindings,
//! the element catalogue and every check a model needs before assembly. Builds no matrices.
//!
//! Every error found is reported and elaboration goes on with the rest; no value is ever
//! invented to continue. A [`Model`] is returned only when there is no error.

mod analysis;
mod constraints;
mod design;
mod elements;
mod eval;
mod gear;
mod gear_pair;
mod kinematics;
mod load;
mod loops;
mod mech;
mod motor;
mod objective;
mod outputs;
mod planetary;
mod props;
mod quantity;
mod shaft;
mod speeds;
mod spring;
mod symbols;
mod timing;
mod topology;
mod values;
mod wide;
mod wording;

use crate::diag::{Diagnostic, Sink};
use crate::model::*;
use crate::source::{SourceDb, SourceId, Span};
use crate::syntax::{self, ast};
use design::Designs;
use elements::Elements;
use symbols::{DeclKind, Sym, Symbols};
use timing::Timeline;

/// Choices made outside the source file.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Also check the model in this DOF set (as `drivec check --dofs`).
    pub dofs: Option<DofSet>,
    /// Design declarations that replace the main file's of the same names.
    pub overlay: Option<Overlay>,
}

/// A `.drive` text of `design` declarations only, such as `drivec optimize` writes: each
/// replaces the main file's declaration of that name (nominal and bounds).
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// The name diagnostics show for it (its path).
    pub name: String,
    pub text: String,
}

/// The outcome of checking one file.
pub struct Checked {
    pub model: Option<Model>,
    pub diagnostics: Vec<Diagnostic>,
    /// The parsed source, when it gave a model: it gives the model at other design points.
    pub parsed: Option<Parsed>,
}

/// A parsed source that checked, kept so that the model at another design point is one
/// elaboration of the same syntax trees with other design values: no text is written or
/// parsed again, and what fails comes back as diagnostics on the original sources.
pub struct Parsed {
    modules: Vec<Module>,
    overlay: Option<ast::File>,
    opts: Options,
    /// The model's design variables, in `Model::designs` order.
    designs: Vec<String>,
}

impl Parsed {
    /// The model with design variable `id` at `value` for each pair of `point` (the others at
    /// their nominals). Each value replaces the nominal; the bounds stay as declared.
    pub fn model_at(&self, point: &[(DesignId, f64)]) -> Result<Model, Vec<Diagnostic>> {
        self.elaborate_at(point, false)
    }

    /// As [`Parsed::model_at`], but the values may lie beyond the declared bounds (which stay
    /// in the model as declared): for a check of the model past a bound, such as a
    /// re-simulation at +increase from a variable at its upper bound, never for a design.
    pub fn model_past_bounds(&self, point: &[(DesignId, f64)]) -> Result<Model, Vec<Diagnostic>> {
        self.elaborate_at(point, true)
    }

    fn elaborate_at(
        &self,
        point: &[(DesignId, f64)],
        past_bounds: bool,
    ) -> Result<Model, Vec<Diagnostic>> {
        let values = point
            .iter()
            .map(|(d, v)| (self.designs[d.0].clone(), *v))
            .collect();
        let designs = Designs::at(values, past_bounds);
        let mut e = Elab::new(
            &self.modules,
            &self.opts,
            self.overlay.as_ref(),
            designs,
            false,
        );
        let model = e.run();
        let sink = std::mem::replace(&mut e.cx.sink, Sink::new());
        match model {
            Some(m) if !sink.has_errors() => Ok(m),
            _ => Err(sink.into_sorted()),
        }
    }
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// A parsed source: the user's file (index 0) or an imported stdlib module.
pub(crate) struct Module {
    pub name: String,
    pub source: SourceId,
    pub file: ast::File,
}

/// Checks the bytes of a file: text that is not UTF-8 gets a diagnostic at its first bad
/// byte, like any other mistake in the input.
pub fn check_bytes(db: &mut SourceDb, name: &str, bytes: &[u8], opts: &Options) -> Checked {
    match std::str::from_utf8(bytes) {
        Ok(text) => {
            let id = db.add(name, text);
            check(db, id, opts)
        }
        Err(e) => {
            let good = e.valid_up_to();
            let text = String::from_utf8_lossy(bytes).into_owned();
            let id = db.add(name, text);
            Checked {
                model: None,
                diagnostics: vec![e0104_not_utf8(id, good)],
                parsed: None,
            }
        }
    }
}

/// Parses, imports and elaborates the file `main` of `db`.
pub fn check(db: &mut SourceDb, main: SourceId, opts: &Options) -> Checked {
    let mut sink = Sink::new();
    let file = syntax::parse(db, main, &mut sink);
    let mut modules = vec![Module {
        name: db.name(main).to_string(),
        source: main,
        file,
    }];
    symbols::load_imports(db, &mut modules, &mut sink);
    let overlay = opts.overlay.as_ref().map(|o| {
        let id = db.add(&o.name, o.text.clone());
        syntax::parse(db, id, &mut sink)
    });
    let model = {
        let designs = Designs::default();
        let mut e = Elab::new(&modules, opts, overlay.as_ref(), designs, sink.has_errors());
        let model = e.run();
        sink.append(e.cx.sink);
        model
    };
    let model = if sink.has_errors() { None } else { model };
    let parsed = model.as_ref().map(|m| Parsed {
        designs: m.designs.iter().map(|d| d.name.clone()).collect(),
        modules,
        overlay,
        opts: opts.clone(),
    });
    Checked {
        model,
        diagnostics: sink.into_sorted(),
        parsed,
    }
}

/// What every part of an elaboration reads and reports into: the parsed sources, the
/// choices made outside them, and the sink.
struct Context<'a> {
    mods: &'a [Module],
    opts: &'a Options,
    /// The overlay's declarations, when there is one.
    overlay: Option<&'a ast::File>,
    sink: Sink,
    /// The entries of the `drive` block.
    drive_body: &'a [ast::Entry],
    syntax_errors: bool,
    /// Values that failed because of an error reported elsewhere (a bad design variable).
    silent_failures: usize,
}

/// One elaboration, in parts: the symbols (declared names and constants), the designs (the
/// design variables and the design point), the elements (the nodes, gears and elements
/// lowered so far and the facts the shape checks need), the timeline (times in the drive
/// against the simulations) and the model they build, around the context.
pub(crate) struct Elab<'a> {
    cx: Context<'a>,
    names: Symbols<'a>,
    designs: Designs<'a>,
    elements: Elements,
    timeline: Timeline,
    /// The model under construction.
    m: Model,
}

impl<'a> Elab<'a> {
    fn new(
        mods: &'a [Module],
        opts: &'a Options,
        overlay: Option<&'a ast::File>,
        designs: Designs<'a>,
        syntax_errors: bool,
    ) -> Elab<'a> {
        Elab {
            cx: Context {
                mods,
                opts,
                overlay,
                sink: Sink::new(),
                drive_body: &[],
                syntax_errors,
                silent_failures: 0,
            },
            names: Symbols::default(),
            designs,
            elements: Elements::default(),
            timeline: Timeline::default(),
            m: empty_model(),
        }
    }

    /// Reports an error.
    fn err(&mut self, d: Diagnostic) {
        self.cx.sink.push(d);
    }

    /// Reports a warning.
    fn warn(&mut self, d: Diagnostic) {
        self.cx.sink.push(d);
    }

    /// Counts a value that failed for an error reported elsewhere.
    fn fail_silently(&mut self) {
        self.cx.silent_failures += 1;
    }

    fn run(&mut self) -> Option<Model> {
        self.collect_scopes();
        let drive = self.find_drive()?;
        self.m.name = drive.0.name.clone();
        self.m.doc = doc_of(drive.1);
        let body = drive.2;
        self.cx.drive_body = body;
        self.drive_settings(body);
        self.analysis_dofs();
        self.collect_designs();
        self.lower_drive(body);
        self.shaft_scales();
        self.unsized_gears();
        self.undercut_gears();
        self.lower_analyses();
        self.evaluate_unused_constants();
        self.topology();
        self.unused_warnings();
        // Every gear has its radius unless an error says which has none.
        self.m.gears = self.elements.finished_gears()?;
        Some(std::mem::replace(&mut self.m, empty_model()))
    }

    /// The file's one `drive` block: (name, entry, body).
    fn find_drive(&mut self) -> Option<(&'a ast::Ident, &'a ast::Entry, &'a [ast::Entry])> {
        let mut found: Vec<(&'a ast::Ident, &'a ast::Entry, &'a [ast::Entry])> = Vec::new();
        for e in &self.cx.mods[0].file.entries {
            if let ast::EntryKind::Block(b) = &e.kind {
                if b.kind.name == "drive" {
                    if let (Some(n), Some(body)) = (&b.name, &b.body) {
                        found.push((n, e, body));
                    }
                }
            }
        }
        match found.len() {
            0 if self.cx.syntax_errors => None,
            0 => {
                let span = self.cx.mods[0]
                    .file
                    .entries
                    .first()
                    .map_or(Span::new(self.cx.mods[0].source, 0, 0), |e| {
                        Span::new(e.span.source, e.span.start as usize, e.span.start as usize)
                    });
                self.err(e0412_no_drive(span));
                None
            }
            1 => Some(found[0]),
            _ => {
                let first = found[0].0.span;
                for extra in &found[1..] {
                    self.err(e0412_second_drive(extra.0.span, first));
                }
                Some(found[0])
            }
        }
    }

    fn drive_settings(&mut self, body: &'a [ast::Entry]) {
        let mut seen: Option<&ast::Ident> = None;
        for e in body {
            if let ast::EntryKind::Property { key, value } = &e.kind {
                if key.name == "dofs" {
                    if let Some(prev) = seen {
                        self.err(e0208_dofs_twice(key.span, prev.span));
                        continue;
                    }
                    seen = Some(key);
                    if let Some(d) = self.dofs_value(value) {
                        self.m.dofs = d;
                    }
                } else {
                    self.err(e0207_drive_setting(key));
                }
            }
        }
        let d = self.m.dofs;
        self.elements.use_dofs(d, "the drive's `dofs`".to_string());
        if let Some(d) = self.cx.opts.dofs {
            self.elements
                .use_dofs(d, "`--dofs` on the command line".to_string());
        }
    }

    pub fn dofs_value(&mut self, value: &ast::Expr) -> Option<DofSet> {
        let w = self.word(value, &["torsional", "planar", "spatial"], "a DOF set")?;
        Some(match w {
            "torsional" => DofSet::Torsional,
            "planar" => DofSet::Planar,
            _ => DofSet::Spatial,
        })
    }

    /// A keyword value such as `star`, checked against its options.
    pub fn word(
        &mut self,
        value: &ast::Expr,
        options: &[&'static str],
        what: &str,
    ) -> Option<&'static str> {
        if let ast::ExprKind::Name(p) = &value.kind {
            if p.parts.len() == 1 {
                let w = &p.parts[0].name;
                if let Some(o) = options.iter().find(|o| **o == w.as_str()) {
                    return Some(o);
                }
                self.err(e0210_not_a_word(w, what, options, value.span));
                return None;
            }
        }
        self.err(e0210_no_word(what, options, value.span));
        None
    }

    /// A constant nothing uses is still checked: `const x = 1 m + 1 s` is an error whether or
    /// not a parameter names it.
    fn evaluate_unused_constants(&mut self) {
        let unused: Vec<Sym<'a>> = self
            .names
            .declared_in_main(DeclKind::Const)
            .into_iter()
            .filter(|s| !self.names.is_evaluated(0, &s.name.name))
            .collect();
        for sym in unused {
            let _ = self.const_value(sym);
        }
    }

    fn unused_warnings(&mut self) {
        if self.cx.sink.has_errors() || self.cx.syntax_errors {
            // A rejected parameter may be what used the variable or constant.
            return;
        }
        for d in &self.m.designs {
            if d.bindings.is_empty() {
                let Some(declared) = self.designs.id(&d.name).and_then(|i| self.designs.name(i))
                else {
                    continue;
                };
                let span = declared.span;
                self.cx.sink.push(w0401_unbound(&d.name, span));
            }
        }
        for (span, name) in self.names.unused_constants() {
            self.warn(w0402_unused_constant(&name, span));
        }
    }
}

fn empty_model() -> Model {
    Model {
        name: String::new(),
        doc: None,
        dofs: DofSet::Torsional,
        designs: vec![],
        nodes: vec![],
        rigids: vec![],
        springs: vec![],
        shafts: vec![],
        gears: vec![],
        meshes: vec![],
        planetaries: vec![],
        motors: vec![],
        loads: vec![],
        damping: None,
        analyses: vec![],
    }
}

pub(crate) fn doc_of(e: &ast::Entry) -> Option<String> {
    if e.docs.is_empty() {
        None
    } else {
        Some(e.docs.join("\n"))
    }
}

/// Text that is not UTF-8 from byte `good` of source `id`.
fn e0104_not_utf8(id: SourceId, good: usize) -> Diagnostic {
    Diagnostic::error("E0104", "the file is not valid UTF-8 text")
        .primary(
            Span::new(id, good, good + '\u{FFFD}'.len_utf8()),
            format!("byte {good} is not UTF-8"),
        )
        .help("save the file as UTF-8 (any editor can), then check it again")
}

fn e0412_no_drive(span: Span) -> Diagnostic {
    Diagnostic::error("E0412", "this file declares no `drive`")
        .primary(span, "expected a `drive NAME { ... }` block in this file")
        .help(
            "describe the drive train in a `drive NAME { ... }` block; \
             `drivec explain E0412` shows a minimal one",
        )
}

fn e0412_second_drive(second: Span, first: Span) -> Diagnostic {
    Diagnostic::error("E0412", "a file describes one drive")
        .primary(second, "a second `drive`")
        .secondary(first, "the first `drive` is here")
        .help("put each drive in a file of its own")
}

fn e0208_dofs_twice(again: Span, first: Span) -> Diagnostic {
    Diagnostic::error("E0208", "`dofs` is given twice in the drive")
        .primary(again, "given again here")
        .secondary(first, "first given here")
        .help("keep one; an analysis can choose another DOF set with its own `dofs`")
}

fn e0207_drive_setting(key: &ast::Ident) -> Diagnostic {
    let known = ["dofs"];
    Diagnostic::error(
        "E0207",
        format!(
            "unknown drive setting `{}`{}",
            key.name,
            crate::suggest::did_you_mean(&key.name, known)
        ),
    )
    .primary(key.span, "not a setting of a drive")
    .help(
        "a drive block holds `dofs = torsional | planar | spatial`, \
         `const` and `design` declarations and element declarations",
    )
}

/// `options` quoted and listed: "`star`, `delta`".
fn option_list(options: &[&str]) -> String {
    options
        .iter()
        .map(|o| format!("`{o}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A name `w` that is none of `options`, where `what` ("a DOF set") is expected.
fn e0210_not_a_word(w: &str, what: &str, options: &[&'static str], span: Span) -> Diagnostic {
    let list = option_list(options);
    Diagnostic::error(
        "E0210",
        format!(
            "`{w}` is not {what}{}",
            crate::suggest::did_you_mean(w, options.iter().copied())
        ),
    )
    .primary(span, format!("expected one of {list}"))
    .help(format!("write one of {list}"))
}

/// Something other than a name where `what`, one of `options`, is expected.
fn e0210_no_word(what: &str, options: &[&str], span: Span) -> Diagnostic {
    let list = option_list(options);
    Diagnostic::error("E0210", format!("expected {what}"))
        .primary(span, format!("expected one of {list}"))
        .help(format!("write one of {list}"))
}

fn w0401_unbound(name: &str, span: Span) -> Diagnostic {
    Diagnostic::warning(
        "W0401",
        format!("design variable `{name}` binds no parameter"),
    )
    .primary(span, "declared here, used by no parameter of the drive")
    .help(format!(
        "bind it to a parameter (`torsion = {name}`) or remove it"
    ))
}

fn w0402_unused_constant(name: &str, span: Span) -> Diagnostic {
    Diagnostic::warning("W0402", format!("constant `{name}` is never used"))
        .primary(span, "declared here")
        .help("remove it, or use it in a parameter")
}
