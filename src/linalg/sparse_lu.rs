//! The LU of a matrix on a [`Pattern`], refactored with new values many times (the
//! integrator's Newton matrix, the steady start's Jacobian, the bordered solve's interior).
//! Small systems use a dense LU with partial pivoting (below about a hundred unknowns, sparse
//! bookkeeping costs more than it saves); larger ones faer's sparse LU, with the symbolic
//! analysis done once for the pattern and only the numeric factorization repeated. Never an
//! inverse.

use super::dense::DenseLu;
use super::pattern::Pattern;
use super::singular::Singular;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuRef, NumericLu, SymbolicLu};
use faer::sparse::SparseColMat;
use faer::{Conj, MatMut, Par};

/// Up to this many unknowns the dense LU is used.
pub const DENSE_MAX: usize = 24;

enum Factors {
    Dense(DenseLu),
    Faer(Box<FaerLu>),
}

/// faer's factorization and the scratch it solves in, kept between refactorizations.
struct FaerLu {
    matrix: SparseColMat<usize, f64>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_mem: MemBuffer,
    solve_mem: MemBuffer,
    /// The number of right-hand sides `solve_mem` is sized for.
    solve_cols: usize,
    ready: bool,
}

/// The LU of matrices on one pattern: dense up to [`DENSE_MAX`] unknowns, faer's sparse LU
/// above. Counts its factorizations and solves for the integrator's statistics.
pub struct SparseLu {
    pattern: Pattern,
    factors: Factors,
    pub factorizations: usize,
    pub solves: usize,
}

impl SparseLu {
    pub fn new(pattern: Pattern) -> SparseLu {
        let n = pattern.n();
        let factors = if n <= DENSE_MAX {
            Factors::Dense(DenseLu::new(n))
        } else {
            let matrix = pattern
                .matrix(vec![0.0; pattern.nnz()])
                .expect("the pattern's own size");
            let symbolic = factorize_symbolic_lu(matrix.symbolic(), Default::default())
                .expect("a square pattern with its diagonal");
            let factor_mem = MemBuffer::new(
                symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            );
            let solve_mem = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
            Factors::Faer(Box::new(FaerLu {
                matrix,
                symbolic,
                numeric: NumericLu::new(),
                factor_mem,
                solve_mem,
                solve_cols: 1,
                ready: false,
            }))
        };
        SparseLu {
            pattern,
            factors,
            factorizations: 0,
            solves: 0,
        }
    }

    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    /// Factors the matrix with `values` on the pattern.
    pub fn factor(&mut self, values: &[f64]) -> Result<(), Singular> {
        self.factorizations += 1;
        let n = self.pattern.n();
        match &mut self.factors {
            Factors::Dense(d) => {
                let lu = d.matrix_mut();
                lu.fill(0.0);
                self.pattern.for_each(values, |i, j, v| lu[i * n + j] += v);
                d.factor()
            }
            Factors::Faer(lu) => {
                let FaerLu {
                    matrix,
                    symbolic,
                    numeric,
                    factor_mem,
                    ready,
                    ..
                } = &mut **lu;
                *ready = false;
                matrix.val_mut().copy_from_slice(values);
                if values.iter().any(|v| !v.is_finite()) {
                    return Err(Singular { index: None });
                }
                symbolic
                    .factorize_numeric_lu(
                        numeric,
                        matrix.as_ref(),
                        Par::Seq,
                        MemStack::new(factor_mem),
                        Default::default(),
                    )
                    .map_err(|e| match e {
                        faer::sparse::linalg::LuError::SymbolicSingular { index } => {
                            Singular { index: Some(index) }
                        }
                        faer::sparse::linalg::LuError::Generic(_) => Singular { index: None },
                    })?;
                *ready = true;
                Ok(())
            }
        }
    }

    /// Solves in place with the last factorization.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        self.solve_many(rhs, 1);
    }

    /// Solves `count` right-hand sides stored one after the other, in place.
    pub fn solve_many(&mut self, rhs: &mut [f64], count: usize) {
        self.solves += count;
        let n = self.pattern.n();
        match &mut self.factors {
            Factors::Dense(d) => d.solve_many(&mut rhs[..n * count]),
            Factors::Faer(lu) => {
                let FaerLu {
                    symbolic,
                    numeric,
                    solve_mem,
                    solve_cols,
                    ready,
                    ..
                } = &mut **lu;
                debug_assert!(*ready);
                if *solve_cols < count {
                    *solve_mem =
                        MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(count, Par::Seq));
                    *solve_cols = count;
                }
                // SAFETY: `numeric` comes from `symbolic.factorize_numeric_lu` on a matrix of
                // this pattern (`factor`), as `new_unchecked` requires.
                let lu = LuRef::new_unchecked(symbolic, numeric);
                let m = MatMut::from_column_major_slice_mut(rhs, n, count);
                lu.solve_in_place_with_conj(Conj::No, m, Par::Seq, MemStack::new(solve_mem));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::pattern::positions;

    /// A tridiagonal, non-symmetric system of size n: dense and sparse paths solve it.
    fn check(n: usize) {
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, 4.0 + i as f64 * 0.01));
            if i + 1 < n {
                e.push((i, i + 1, -1.0));
                e.push((i + 1, i, -2.0));
            }
        }
        let p = Pattern::new(n, [positions(&e).as_slice()]);
        let mut v = vec![0.0; p.nnz()];
        p.slots(&e).add(&mut v, &e, 1.0);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut b = vec![0.0; n];
        p.mul_add(&v, &x, &mut b);
        let mut s = SparseLu::new(p);
        s.factor(&v).unwrap();
        s.solve(&mut b);
        for (a, b) in x.iter().zip(&b) {
            assert!((a - b).abs() < 1e-12, "n = {n}: {a} vs {b}");
        }
    }

    #[test]
    fn dense_and_sparse_solve() {
        check(5);
        check(DENSE_MAX + 50);
    }

    #[test]
    fn singular_matrix_names_the_unknown() {
        let e = [(0, 0, 1.0), (1, 1, 0.0), (2, 2, 3.0)];
        let p = Pattern::new(3, [positions(&e).as_slice()]);
        let mut v = vec![0.0; p.nnz()];
        p.slots(&e).add(&mut v, &e, 1.0);
        let mut s = SparseLu::new(p);
        assert_eq!(s.factor(&v), Err(Singular { index: Some(1) }));
    }
}
