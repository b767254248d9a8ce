//! Analysis blocks: `simulate`, `modes`, `sensitivity`, `optimize`, their settings, the
//! outputs they name (the objectives are in `objective.rs`).

use super::props::{key, Got, Key, Props};
use super::symbols::DeclKind;
use super::timing::{DriveFacts, SimulationTimes};
use super::values::Check;
use super::Elab;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::source::Span;
use crate::syntax::ast;
use crate::units::Dim;
use std::collections::HashMap;

/// Ten million output times (each holding every output and its sensitivities) is far beyond
/// a plot's or a CSV's use; a grid finer than that is a slip of its unit.
const MAX_OUTPUT_TIMES: usize = 10_000_000;

const SIMULATE_KEYS: &[Key] = &[
    key("until", "the end time, in s"),
    key("start", "the start time, in s"),
    key("rtol", "the relative tolerance"),
    key("atol", "the absolute tolerance"),
    key("grid", "the output interval, in s"),
    key("dofs", "`torsional`, `planar` or `spatial`"),
    key("initial", "`rest` or `steady`"),
    key("max_steps", "the most steps the run may take"),
    key(
        "outputs",
        "a list of outputs such as [torque(safety), speed(n1)]",
    ),
];
const MODES_KEYS: &[Key] = &[
    key("count", "the number of modes"),
    key("dofs", "`torsional`, `planar` or `spatial`"),
    key("plot", "a list of mode numbers to plot"),
    key(
        "motor",
        "`none` or `coupled` (linearized with the mechanics at the operating point)",
    ),
    key(
        "speeds",
        "a speed or a range of speeds of the motor's rotor",
    ),
    key("steps", "the number of speeds of the range"),
    key("orders", "a list of excitation orders per revolution"),
];
const SENSITIVITY_KEYS: &[Key] = &[
    key("simulation", "the `simulate` block to run"),
    key(
        "objective",
        "peaks(OUTPUT^2, ..., count = N, window = T0 .. T1) or integral(OUTPUT^2, ..., window = T0 .. T1)",
    ),
    key(
        "increase",
        "the relative increase of each parameter, such as 10 %",
    ),
];
const OPTIMIZE_KEYS: &[Key] = &[
    key("simulation", "the `simulate` block to run"),
    key("max_iterations", "the iteration limit"),
    key(
        "move_limit",
        "the initial move limit relative to the nominal, such as 20 %",
    ),
    key(
        "tolerance",
        "the smallest move limit, relative, such as 0.1 %",
    ),
    key(
        "verify",
        "the DOF set the start and the optimum are simulated again in: `planar` or `spatial`",
    ),
];
/// The statements each kind of analysis block takes.
const SIMULATE_STATEMENTS: &[&str] = &["@vary"];
const OPTIMIZE_STATEMENTS: &[&str] = &["@vary", "@minimize", "@require"];

impl<'a> Elab<'a> {
    fn analysis_blocks(&self) -> Vec<&'a ast::Block> {
        self.cx.mods[0]
            .file
            .entries
            .iter()
            .filter_map(|e| match &e.kind {
                ast::EntryKind::Block(b)
                    if matches!(
                        b.kind.name.as_str(),
                        "simulate" | "modes" | "sensitivity" | "optimize"
                    ) =>
                {
                    Some(b)
                }
                _ => None,
            })
            .collect()
    }

    /// Records the DOF sets the analyses ask for, before the elements are checked.
    pub(crate) fn analysis_dofs(&mut self) {
        for b in self.analysis_blocks() {
            for e in Self::body_of(b) {
                if let ast::EntryKind::Property { key, value } = &e.kind {
                    if key.name == "dofs" || (key.name == "verify" && b.kind.name == "optimize") {
                        if let ast::ExprKind::Name(p) = &value.kind {
                            let d = match p.text().as_str() {
                                "torsional" => DofSet::Torsional,
                                "planar" => DofSet::Planar,
                                "spatial" => DofSet::Spatial,
                                _ => continue,
                            };
                            self.elements
                                .use_dofs(d, format!("{} `{}`", b.kind.name, Self::name_of(b)));
                        }
                    }
                }
            }
        }
    }

    pub(crate) fn lower_analyses(&mut self) {
        let blocks = self.analysis_blocks();
        let mut sims: HashMap<String, usize> = HashMap::new();
        for b in blocks.iter().filter(|b| b.kind.name == "simulate") {
            if let Some(s) = self.simulate(b) {
                sims.insert(s.name.clone(), self.m.analyses.len());
                self.m.analyses.push(Analysis::Simulate(s));
            }
        }
        let sim_count = blocks.iter().filter(|b| b.kind.name == "simulate").count();
        for b in blocks.iter().filter(|b| b.kind.name != "simulate") {
            let a = match b.kind.name.as_str() {
                "modes" => self.modes(b).map(Analysis::Modes),
                "sensitivity" => self
                    .sensitivity(b, &sims, sim_count)
                    .map(Analysis::Sensitivity),
                _ => self.optimize(b, &sims, sim_count).map(Analysis::Optimize),
            };
            if let Some(a) = a {
                self.m.analyses.push(a);
            }
        }
        self.timeline
            .events_after_every_run(&self.m, &mut self.cx.sink);
        if blocks.is_empty() {
            if let Some(s) = self.cx.mods[0].file.entries.first().map(|e| e.span) {
                let span = Span::new(s.source, s.start as usize, s.start as usize);
                self.warn(w0405_no_analysis(span));
            }
        }
    }

    fn analysis_props(
        &mut self,
        b: &'a ast::Block,
        keys: &'static [Key],
        statements: &'static [&'static str],
    ) -> Props<'a> {
        self.block_props(b, keys, statements)
    }

    fn dofs_setting(&mut self, p: &mut Props<'a>) -> Option<DofSet> {
        match p.find("dofs") {
            Some((_, v, _)) => self.dofs_value(v),
            None => Some(self.m.dofs),
        }
    }

    fn plain(
        &mut self,
        p: &mut Props<'a>,
        name: &'static str,
        dim: Dim,
        check: Check,
        default: f64,
    ) -> Option<f64> {
        match self.num(p, name, dim, check) {
            Got::Absent => Some(default),
            Got::Ok(v) => {
                if !v.grad.is_empty() {
                    self.constant_setting(p, name);
                    return None;
                }
                Some(v.value)
            }
            Got::Bad => None,
        }
    }

    fn constant_setting(&mut self, p: &mut Props<'a>, name: &str) {
        let span = p.find(name).map_or(p.span, |(_, v, _)| v.span);
        self.err(e0411_constant_setting(name, &p.owner, span));
    }

    fn simulate(&mut self, b: &'a ast::Block) -> Option<Simulate> {
        b.body.as_ref()?;
        let mut p = self.analysis_props(b, SIMULATE_KEYS, SIMULATE_STATEMENTS);
        let dofs = self.dofs_setting(&mut p);
        let until = match self.num(&mut p, "until", Dim::TIME, Check::Positive) {
            Got::Ok(v) => Some(v.value),
            Got::Absent => {
                p.need("until");
                None
            }
            Got::Bad => None,
        };
        let start = self.plain(&mut p, "start", Dim::TIME, Check::NonNegative, 0.0);
        let rtol = self.plain(&mut p, "rtol", Dim::NONE, Check::Open(0.0, 0.1), 1e-6);
        let atol = self.plain(&mut p, "atol", Dim::NONE, Check::Positive, 1e-8);
        let grid = match self.num(&mut p, "grid", Dim::TIME, Check::Positive) {
            Got::Ok(v) => Some(Some(v.value)),
            Got::Absent => Some(None),
            Got::Bad => None,
        };
        let max_steps = match self.int(&mut p, "max_steps", 1) {
            Got::Absent => Some(DEFAULT_MAX_STEPS),
            g => g.ok().map(|n| n as usize),
        };
        let initial = match self.choice(&mut p, "initial", &["rest", "steady"]) {
            Got::Ok("steady") => Some(Start::Steady),
            Got::Bad => None,
            _ => Some(Start::Rest),
        };
        let mut outputs = Some(Vec::new());
        if let Some((_, value, _)) = p.find("outputs") {
            outputs = self.output_list(value, dofs.unwrap_or(self.m.dofs));
        }
        let vary = self.vary(b, true);
        if let (Some(s), Some(u)) = (start, until) {
            if u <= s {
                let span = p.find("until").map_or(p.span, |(_, v, _)| v.span);
                self.err(e0402_ends_before_start(&p.owner, span, (s, u)));
                self.finish(p);
                return None;
            }
            if let Some(Some(g)) = grid {
                let times = (u - s) / g;
                if times > MAX_OUTPUT_TIMES as f64 {
                    let span = p.find("grid").map_or(p.span, |(_, v, _)| v.span);
                    self.err(e0402_grid_too_fine(&p.owner, span, (s, u), times));
                    self.finish(p);
                    return None;
                }
            }
        }
        let value_span = |p: &mut Props<'a>, key: &str| p.find(key).map(|(_, v, _)| v.span);
        let initial_span = value_span(&mut p, "initial");
        let until_span = value_span(&mut p, "until");
        self.finish(p);
        if let (Some(start), Some(until), Some(initial)) = (start, until, initial) {
            let name = Self::name_of(b);
            let run = SimulationTimes {
                name: &name,
                start,
                until,
                initial,
                initial_span,
                until_span,
                span: b.name.as_ref().map_or(b.kind.span, |n| n.span),
            };
            let drive = DriveFacts {
                declared_motors: self.elements.declared_motors(),
                has_loads: !self.m.loads.is_empty(),
            };
            self.timeline.check_run(&run, &drive, &mut self.cx.sink);
        }
        Some(Simulate {
            name: Self::name_of(b),
            dofs: dofs?,
            start: start?,
            until: until?,
            rtol: rtol?,
            atol: atol?,
            grid: grid?,
            initial: initial?,
            outputs: outputs?,
            vary: vary?,
            max_steps: max_steps?,
        })
    }

    fn modes(&mut self, b: &'a ast::Block) -> Option<Modes> {
        b.body.as_ref()?;
        let mut p = self.analysis_props(b, MODES_KEYS, &[]);
        let dofs = self.dofs_setting(&mut p);
        let count = match self.int(&mut p, "count", 1) {
            Got::Absent => Some(10),
            g => g.ok(),
        };
        let mut plot = Some(Vec::new());
        if let Some((_, value, module)) = p.find("plot") {
            plot = None;
            if let ast::ExprKind::List(items) = &value.kind {
                let mut v = Vec::new();
                for it in items {
                    let q = self.eval_dim(it, module, Dim::NONE, &p.owner.clone(), "plot");
                    match q {
                        Some(q)
                            if q.v.fract() == 0.0
                                && q.v >= 1.0
                                && count.is_some_and(|c| q.v <= c as f64) =>
                        {
                            v.push(q.v as usize)
                        }
                        Some(q) => self.err(e0402_no_such_mode(&p.owner, it.span, q.v, count)),
                        None => {}
                    }
                }
                if v.len() == items.len() {
                    plot = Some(v);
                }
            } else {
                self.err(e0414_plot_list(value.span));
            }
        }
        let speeds = self.speeds(&mut p);
        let orders = self.orders(&mut p);
        let motor_span = p.find("motor").map(|(_, v, _)| v.span);
        let coupled = match self.choice(&mut p, "motor", &["none", "coupled"]) {
            Got::Ok("coupled") => self.coupled_modes_motor(b, motor_span),
            Got::Bad => None,
            _ => Some(false),
        };
        let coupled = match (coupled, &speeds, motor_span) {
            (Some(true), Some(s), Some(span)) if !s.is_empty() => {
                self.err(super::speeds::e0436_coupled_at_speeds(span));
                None
            }
            _ => coupled,
        };
        self.finish(p);
        Some(Modes {
            name: Self::name_of(b),
            dofs: dofs?,
            count: count? as usize,
            plot: plot?,
            speeds: speeds?,
            orders: orders?,
            coupled: coupled?,
        })
    }

    /// `motor = coupled` needs a motor in the drive.
    fn coupled_modes_motor(&mut self, b: &'a ast::Block, span: Option<Span>) -> Option<bool> {
        if self.elements.declared_motors() > 0 {
            return Some(true);
        }
        let span = span.unwrap_or(b.kind.span);
        self.err(e0435_coupled_without_motor(&Self::name_of(b), span));
        None
    }

    fn which_simulation(
        &mut self,
        p: &mut Props<'a>,
        sims: &HashMap<String, usize>,
        count: usize,
    ) -> Option<AnalysisId> {
        match p.find("simulation") {
            Some((_, value, module)) => {
                let ast::ExprKind::Name(path) = &value.kind else {
                    self.err(e0414_simulation_name(value.span));
                    return None;
                };
                let s = self.resolve(
                    module,
                    path,
                    &[DeclKind::Simulate],
                    &format!("`simulation` of {}", p.owner),
                )?;
                sims.get(&s.name.name).copied().map(AnalysisId)
            }
            None => match count {
                1 => sims.values().next().copied().map(AnalysisId),
                0 => {
                    let span = p.span;
                    self.err(e0405_no_simulation(&p.owner, span));
                    None
                }
                _ => {
                    p.need("simulation");
                    None
                }
            },
        }
    }

    fn sensitivity(
        &mut self,
        b: &'a ast::Block,
        sims: &HashMap<String, usize>,
        count: usize,
    ) -> Option<Sensitivity> {
        b.body.as_ref()?;
        let mut p = self.analysis_props(b, SENSITIVITY_KEYS, SIMULATE_STATEMENTS);
        let sim = self.which_simulation(&mut p, sims, count);
        let objective = match p.find("objective") {
            Some((_, value, _)) => self.objective(value, sim),
            None => {
                p.need("objective");
                None
            }
        };
        let increase = self.plain(&mut p, "increase", Dim::NONE, Check::Positive, 0.1);
        let vary = self.vary(b, true).map(|v| {
            if v.is_empty() {
                (0..self.m.designs.len()).map(DesignId).collect()
            } else {
                v
            }
        });
        self.finish(p);
        Some(Sensitivity {
            name: Self::name_of(b),
            simulation: sim?,
            objective: objective?,
            vary: vary?,
            increase: increase?,
        })
    }

    fn optimize(
        &mut self,
        b: &'a ast::Block,
        sims: &HashMap<String, usize>,
        count: usize,
    ) -> Option<Optimize> {
        b.body.as_ref()?;
        let mut p = self.analysis_props(b, OPTIMIZE_KEYS, OPTIMIZE_STATEMENTS);
        let sim = self.which_simulation(&mut p, sims, count);
        let minimize: Vec<&'a ast::Expr> = Self::body_of(b)
            .iter()
            .filter_map(|e| match &e.kind {
                ast::EntryKind::Minimize { value, .. } => Some(value),
                _ => None,
            })
            .collect();
        let objective = match minimize.as_slice() {
            [one] => self.objective(one, sim),
            [] => {
                let span = p.span;
                self.err(e0405_nothing_to_minimize(&p.owner, span));
                None
            }
            [_, second, ..] => {
                self.err(e0208_minimizes_twice(&p.owner, second.span));
                None
            }
        };
        let max_iterations = match self.int(&mut p, "max_iterations", 1) {
            Got::Absent => Some(30),
            g => g.ok(),
        };
        let move_limit = self.plain(&mut p, "move_limit", Dim::NONE, Check::Open(0.0, 10.0), 0.2);
        let tolerance = self.plain(&mut p, "tolerance", Dim::NONE, Check::Open(0.0, 1.0), 1e-3);
        let vary = self.vary(b, false);
        if matches!(&vary, Some(v) if v.is_empty()) {
            let span = p.span;
            self.err(e0405_varies_nothing(&p.owner, span));
        }
        let verify = self.verify_setting(&mut p, sim);
        let constraints = self.constraints(b, sim);
        self.finish(p);
        let vary = vary.filter(|v| !v.is_empty());
        Some(Optimize {
            name: Self::name_of(b),
            simulation: sim?,
            objective: objective?,
            vary: vary?,
            max_iterations: max_iterations? as usize,
            move_limit: move_limit?,
            tolerance: tolerance?,
            constraints: constraints?,
            verify: verify?,
        })
    }

    /// The design variables of `vary` statements.
    fn vary(&mut self, b: &'a ast::Block, _optional: bool) -> Option<Vec<DesignId>> {
        let mut out = Vec::new();
        let mut ok = true;
        for e in Self::body_of(b) {
            let ast::EntryKind::Vary { names, .. } = &e.kind else {
                continue;
            };
            for n in names {
                let path = ast::Path {
                    parts: vec![n.clone()],
                    index: None,
                    span: n.span,
                };
                let role = format!("`vary` of {}", Self::owner(b));
                match self.lookup(0, &path) {
                    Some(s) if s.kind == DeclKind::Design => {
                        self.names.mark_used(0, &n.name);
                        match self.m.design_by_name(&n.name) {
                            Some(id) if !out.contains(&id) => out.push(id),
                            Some(_) => {
                                self.err(e0208_varied_twice(n));
                                ok = false;
                            }
                            None => ok = false,
                        }
                    }
                    _ => {
                        // Reports unknown names and wrong kinds with the usual wording.
                        self.resolve(0, &path, &[DeclKind::Design], &role);
                        ok = false;
                    }
                }
            }
        }
        ok.then_some(out)
    }

    fn output_list(&mut self, value: &'a ast::Expr, dofs: DofSet) -> Option<Vec<Output>> {
        let ast::ExprKind::List(items) = &value.kind else {
            self.err(e0414_outputs_list(value.span));
            return None;
        };
        let mut out = Vec::new();
        let mut ok = true;
        for it in items {
            match self.output(it, dofs) {
                Some(o) => out.push(o),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }
}

fn w0405_no_analysis(span: Span) -> Diagnostic {
    Diagnostic::warning("W0405", "the file asks for no analysis")
        .primary(
            span,
            "no `simulate`, `modes`, `sensitivity` or `optimize` block",
        )
        .help("add e.g. `modes free { count = 10 }` or `simulate startup { until = 2 s }`")
}

fn e0411_constant_setting(name: &str, owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0411",
        format!("`{name}` of {owner} cannot depend on a design variable"),
    )
    .primary(span, "an analysis setting is a constant")
    .help("give a constant value")
}

/// `(start, until)` in s.
fn e0402_ends_before_start(owner: &str, span: Span, (s, u): (f64, f64)) -> Diagnostic {
    Diagnostic::error("E0402", format!("{owner} ends before it starts"))
        .primary(span, format!("until {u} s, start {s} s"))
        .help("`until` must be later than `start`")
}

/// `(start, until)` in s, and the number of output times the grid makes.
fn e0402_grid_too_fine(owner: &str, span: Span, (s, u): (f64, f64), times: f64) -> Diagnostic {
    Diagnostic::error(
        "E0402",
        format!("the output grid of {owner} has too many times"),
    )
    .primary(span, format!("{times:.3e} output times from {s} s to {u} s"))
    .help(format!(
        "give a `grid` of at least {:.3e} s (at most {MAX_OUTPUT_TIMES} output times), or leave it out to report every step",
        (u - s) / MAX_OUTPUT_TIMES as f64
    ))
}

/// `count`: the modes the analysis computes, if known.
fn e0402_no_such_mode(owner: &str, span: Span, mode: f64, count: Option<u32>) -> Diagnostic {
    Diagnostic::error("E0402", format!("{owner} has no mode {mode}"))
        .primary(
            span,
            format!("modes are numbered 1 to {}", count.unwrap_or(0)),
        )
        .help("plot mode numbers within `count`")
}

fn e0414_plot_list(span: Span) -> Diagnostic {
    Diagnostic::error("E0414", "`plot` is a list of mode numbers")
        .primary(span, "expected a list")
        .help("write `plot = [1, 2, 3]`")
}

fn e0414_simulation_name(span: Span) -> Diagnostic {
    Diagnostic::error("E0414", "`simulation` names a `simulate` block")
        .primary(span, "expected a name")
        .help("write `simulation = startup`")
}

fn e0405_no_simulation(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0405", format!("{owner} has no simulation to run"))
        .primary(span, "the file has no `simulate` block")
        .help("add `simulate NAME { until = ... }` and refer to it with `simulation = NAME`")
}

fn e0405_nothing_to_minimize(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0405", format!("{owner} has nothing to minimize"))
        .primary(span, "no `minimize` statement")
        .help("add `minimize max peaks(torque(NAME)^2, count = 3, window = 0 s .. 1.5 s)`")
}

fn e0208_minimizes_twice(owner: &str, second: Span) -> Diagnostic {
    Diagnostic::error("E0208", format!("{owner} minimizes twice"))
        .primary(second, "a second objective")
        .help("put all pairs into one `peaks(...)`: `minimize max peaks(a^2, b^2, count = 3)`")
}

fn e0405_varies_nothing(owner: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E0405", format!("{owner} varies nothing"))
        .primary(span, "no `vary` statement")
        .help("say which design variables to choose: `vary k_safety, Lm`")
}

fn e0208_varied_twice(n: &ast::Ident) -> Diagnostic {
    Diagnostic::error("E0208", format!("`{}` is varied twice", n.name))
        .primary(n.span, "named again here")
        .help("name each design variable once")
}

fn e0414_outputs_list(span: Span) -> Diagnostic {
    Diagnostic::error("E0414", "`outputs` is a list")
        .primary(span, "expected `[...]`")
        .help("write `outputs = [torque(safety), speed(n1)]`")
}

/// `motor = coupled` in modes block `name` of a drive without a motor.
fn e0435_coupled_without_motor(name: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0435",
        format!("modes `{name}` couple a motor, but the drive has none"),
    )
    .primary(
        span,
        "the coupled modes linearize a motor with the mechanics",
    )
    .note("`motor = coupled` adds the motor's currents to the modes at the steady operating point")
    .help("add a motor to the drive, or compute the mechanical modes alone (`motor = none`)")
}
