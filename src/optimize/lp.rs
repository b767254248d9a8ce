//! Small dense linear programs, `min c^T x  s.t.  A x <= b, lower <= x <= upper`, solved by
//! clarabel's interior-point method.
//!
//! The SLP loop solves one such LP per iteration, usually with the same number of rows, so
//! [`LpSolver`] keeps the clarabel solver and only overwrites its values while the shape (size
//! and which bounds are finite) is unchanged. Every stored entry of `A` is kept, zeros included,
//! so that new values never change the sparsity pattern.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};

/// An LP with dense rows. Infinite bounds are simply absent constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct LpProblem {
    /// Objective coefficients, one per variable.
    pub c: Vec<f64>,
    /// Rows of `A`, each as long as `c`.
    pub rows: Vec<Vec<f64>>,
    /// Right-hand sides, one per row.
    pub rhs: Vec<f64>,
    /// Lower bounds (may be `-inf`).
    pub lower: Vec<f64>,
    /// Upper bounds (may be `+inf`).
    pub upper: Vec<f64>,
}

/// What the LP solve established.
#[derive(Clone, Debug, PartialEq)]
pub enum LpOutcome {
    /// A minimizer and `c^T x` there.
    Optimal { x: Vec<f64>, objective: f64 },
    /// No point satisfies the constraints.
    Infeasible,
    /// The objective decreases without limit on the feasible set.
    Unbounded,
    /// The solver could not decide (bad input, numerical trouble, iteration limit).
    Failed(String),
}

/// The parts of a problem that fix clarabel's sparsity pattern.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Shape {
    n: usize,
    rows: usize,
    finite_upper: Vec<bool>,
    finite_lower: Vec<bool>,
}

impl Shape {
    fn of(p: &LpProblem) -> Shape {
        Shape {
            n: p.c.len(),
            rows: p.rows.len(),
            finite_upper: p.upper.iter().map(|u| u.is_finite()).collect(),
            finite_lower: p.lower.iter().map(|l| l.is_finite()).collect(),
        }
    }

    fn constraints(&self) -> usize {
        let bounds = |mask: &[bool]| mask.iter().filter(|f| **f).count();
        self.rows + bounds(&self.finite_upper) + bounds(&self.finite_lower)
    }
}

/// A reusable LP solver: the clarabel solver is built once per [`Shape`] and its values are
/// updated in place while the shape holds.
#[derive(Default)]
pub struct LpSolver {
    cached: Option<(Shape, DefaultSolver<f64>)>,
    builds: usize,
}

impl LpSolver {
    pub fn new() -> LpSolver {
        LpSolver::default()
    }

    /// How many times a clarabel solver was set up from scratch (the rest were value updates).
    pub fn builds(&self) -> usize {
        self.builds
    }

    pub fn solve(&mut self, problem: &LpProblem) -> LpOutcome {
        if let Err(message) = validate(problem) {
            return LpOutcome::Failed(message);
        }
        let shape = Shape::of(problem);
        let (nzval, b) = values(problem, &shape);
        let reused = match &mut self.cached {
            Some((cached, solver)) if *cached == shape => {
                match update(solver, problem, nzval.clone(), &b) {
                    Ok(()) => true,
                    Err(message) => return LpOutcome::Failed(message),
                }
            }
            _ => false,
        };
        if !reused {
            if let Err(message) = self.build(problem, shape.clone(), nzval.clone(), &b) {
                return LpOutcome::Failed(message);
            }
        }
        let outcome = self.run(problem);
        // Values written into an old setup inherit its equilibration; when that goes wrong a
        // fresh setup is the cheap and sure remedy.
        if reused && matches!(outcome, LpOutcome::Failed(_)) {
            if let Err(message) = self.build(problem, shape, nzval, &b) {
                return LpOutcome::Failed(message);
            }
            return self.run(problem);
        }
        outcome
    }

    fn build(
        &mut self,
        problem: &LpProblem,
        shape: Shape,
        nzval: Vec<f64>,
        b: &[f64],
    ) -> Result<(), String> {
        self.cached = None;
        let n = shape.n;
        let m = shape.constraints();
        let (colptr, rowval) = pattern(&shape);
        let a = CscMatrix::new(m, n, colptr, rowval, nzval);
        let p = CscMatrix::<f64>::zeros((n, n));
        let cones = [NonnegativeConeT(m)];
        let solver = DefaultSolver::new(&p, &problem.c, &a, b, &cones, settings())
            .map_err(|e| format!("clarabel setup: {e}"))?;
        self.builds += 1;
        self.cached = Some((shape, solver));
        Ok(())
    }

    fn run(&mut self, problem: &LpProblem) -> LpOutcome {
        let Some((_, solver)) = &mut self.cached else {
            return LpOutcome::Failed("no solver was set up".into());
        };
        solver.solve();
        let solution = &solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x = solution.x.clone();
                let objective = problem.c.iter().zip(&x).map(|(c, x)| c * x).sum();
                LpOutcome::Optimal { x, objective }
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                LpOutcome::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                LpOutcome::Unbounded
            }
            other => LpOutcome::Failed(format!(
                "clarabel stopped with {other:?} after {} iterations",
                solution.iterations
            )),
        }
    }
}

/// One-shot convenience around [`LpSolver`].
pub fn solve(problem: &LpProblem) -> LpOutcome {
    LpSolver::new().solve(problem)
}

fn settings() -> DefaultSettings<f64> {
    // Presolve would drop rows and forbid the in-place updates the SLP loop relies on. The
    // LPs are tiny, so tolerances tighter than the defaults (1e-8) cost a few iterations and
    // let the SLP's last steps land where the linearization says.
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .expect("the fixed clarabel settings are valid")
}

fn update(
    solver: &mut DefaultSolver<f64>,
    problem: &LpProblem,
    nzval: Vec<f64>,
    b: &[f64],
) -> Result<(), String> {
    let b = b.to_vec();
    solver
        .update_q(&problem.c)
        .and_then(|()| solver.update_A(&nzval))
        .and_then(|()| solver.update_b(&b))
        .map_err(|e| format!("clarabel update: {e}"))
}

fn validate(p: &LpProblem) -> Result<(), String> {
    let n = p.c.len();
    if n == 0 {
        return Err("the LP has no variables".into());
    }
    if p.lower.len() != n || p.upper.len() != n {
        return Err(format!(
            "{n} variables but {} lower and {} upper bounds",
            p.lower.len(),
            p.upper.len()
        ));
    }
    if p.rhs.len() != p.rows.len() {
        return Err(format!(
            "{} rows but {} right-hand sides",
            p.rows.len(),
            p.rhs.len()
        ));
    }
    if let Some(i) = p.rows.iter().position(|r| r.len() != n) {
        return Err(format!(
            "row {i} has {} entries, expected {n}",
            p.rows[i].len()
        ));
    }
    let mut data = p.c.iter().chain(p.rows.iter().flatten()).chain(&p.rhs);
    if data.any(|v| !v.is_finite()) {
        return Err("the LP data contain a NaN or an infinity".into());
    }
    if p.lower.iter().chain(&p.upper).any(|v| v.is_nan()) {
        return Err("a bound is NaN".into());
    }
    Ok(())
}

/// Column by column: every dense row, then the variable's upper-bound row, then its
/// lower-bound row, where those bounds are finite.
fn pattern(shape: &Shape) -> (Vec<usize>, Vec<usize>) {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let (upper_rows, lower_rows) = bound_rows(shape);
    for i in 0..shape.n {
        rowval.extend(0..shape.rows);
        rowval.extend(upper_rows[i]);
        rowval.extend(lower_rows[i]);
        colptr.push(rowval.len());
    }
    (colptr, rowval)
}

/// The constraint index of each variable's bound rows, upper bounds before lower ones.
fn bound_rows(shape: &Shape) -> (Vec<Option<usize>>, Vec<Option<usize>>) {
    let mut next = shape.rows;
    let mut number = |mask: &[bool]| -> Vec<Option<usize>> {
        mask.iter()
            .map(|finite| {
                finite.then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    };
    let upper = number(&shape.finite_upper);
    let lower = number(&shape.finite_lower);
    (upper, lower)
}

/// The nonzero values in [`pattern`]'s order and the right-hand side `b` of `A x + s = b`.
fn values(p: &LpProblem, shape: &Shape) -> (Vec<f64>, Vec<f64>) {
    let mut nzval = Vec::new();
    for i in 0..shape.n {
        nzval.extend(p.rows.iter().map(|row| row[i]));
        if shape.finite_upper[i] {
            nzval.push(1.0);
        }
        if shape.finite_lower[i] {
            nzval.push(-1.0);
        }
    }
    let mut b = p.rhs.clone();
    b.extend(p.upper.iter().filter(|u| u.is_finite()));
    b.extend(p.lower.iter().filter(|l| l.is_finite()).map(|l| -l));
    (nzval, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem() -> LpProblem {
        LpProblem {
            c: vec![1.0, 2.0, 3.0],
            rows: vec![vec![1.0, 0.0, 2.0], vec![0.0, 4.0, 5.0]],
            rhs: vec![7.0, 8.0],
            lower: vec![-1.0, f64::NEG_INFINITY, -3.0],
            upper: vec![f64::INFINITY, 2.0, 3.0],
        }
    }

    #[test]
    fn the_pattern_keeps_zeros_and_sorts_each_column() {
        let p = problem();
        let shape = Shape::of(&p);
        let (colptr, rowval) = pattern(&shape);
        let (nzval, b) = values(&p, &shape);
        assert_eq!(shape.constraints(), 6);
        assert_eq!(colptr, [0, 3, 6, 10]);
        assert_eq!(rowval, [0, 1, 4, 0, 1, 2, 0, 1, 3, 5]);
        assert_eq!(nzval, [1.0, 0.0, -1.0, 0.0, 4.0, 1.0, 2.0, 5.0, 1.0, -1.0]);
        assert_eq!(b, [7.0, 8.0, 2.0, 3.0, 1.0, 3.0]);
    }

    #[test]
    fn free_variables_without_rows_are_bounded_only_by_the_objective() {
        let free = |c: f64| LpProblem {
            c: vec![c],
            rows: vec![],
            rhs: vec![],
            lower: vec![f64::NEG_INFINITY],
            upper: vec![f64::INFINITY],
        };
        assert_eq!(solve(&free(1.0)), LpOutcome::Unbounded);
        assert!(
            matches!(solve(&free(0.0)), LpOutcome::Optimal { objective, .. } if objective == 0.0)
        );
    }
}
