//! A matrix refactored at many states for one parameter `c`, solved as a bordered system.
//! Its entries are fixed (they depend on `c` alone) or state entries, and the state entries
//! all lie among a few unknowns, the border B. The interior I holds the rest,
//! `A = N_II`, fixed. With `X = A^-1 N_IB` and the Schur complement `S = N_BB - N_BI X`,
//!
//! ```text
//! x_B = S^-1 (b_B - N_BI A^-1 b_I),   x_I = A^-1 b_I - X x_B
//! ```
//!
//! solves `N x = b` exactly. A, X and the fixed part of S are formed once per `c`; a new state
//! at the same `c` only re-forms and factors the small dense S, instead of the whole sparse
//! LU. A is factored by the band LU (`banded.rs`) when it is narrow and symmetric positive
//! definite, and by the general [`SparseLu`] otherwise.
//!
//! The integrator's reduced Newton matrix is such a matrix: the sensitivities refactor it
//! at the same `c` after each step, its state entries (the motors' circuit blocks, rotor
//! rows and columns, and the loads' diagonal) lie among the currents and the coordinates
//! they touch, and a chain's interior `(M + c C + c^2 K)_II` is narrow and SPD.

use super::banded::Banded;
use super::dense::DenseLu;
use super::pattern::Pattern;
use super::singular::Singular;
use super::sparse_lu::SparseLu;

/// The largest border. A planar planetary stage puts all its coordinates there (their
/// matrices turn with the carrier): the paper study in the planar set has a border of 27 of
/// 170 unknowns, and with three sensitivities the split took it from 2.3 to 1.55 s against
/// faer's sparse LU at every refactorization.
const BORDER_MAX: usize = 32;

/// Where one reduced unknown lives.
#[derive(Clone, Copy)]
enum Place {
    Interior(usize),
    Border(usize),
}

/// Where one entry of the fixed part lands.
#[derive(Clone, Copy)]
enum Dest {
    /// A value slot of A.
    A(usize),
    /// An index into `x` (column-major, interior rows by coupled border columns), before
    /// the solve.
    Ib(usize),
    /// An index into `bi`.
    Bi(usize),
    /// An index into `f` (row-major, border by border).
    Bb(usize),
}

#[derive(Clone, Copy)]
struct Stretch {
    reduced: usize,
    local: usize,
    len: usize,
}

/// The stretches of consecutive values in the increasing `unknowns`.
fn stretches(unknowns: &[usize]) -> Vec<Stretch> {
    let mut out: Vec<Stretch> = Vec::new();
    for (local, &reduced) in unknowns.iter().enumerate() {
        match out.last_mut() {
            Some(r) if r.reduced + r.len == reduced => r.len += 1,
            _ => out.push(Stretch {
                reduced,
                local,
                len: 1,
            }),
        }
    }
    out
}

/// `local[run] = reduced[run]` for every run.
fn gather(stretches: &[Stretch], reduced: &[f64], local: &mut [f64]) {
    for r in stretches {
        local[r.local..r.local + r.len].copy_from_slice(&reduced[r.reduced..r.reduced + r.len]);
    }
}

/// `reduced[run] = local[run]` for every run.
fn scatter(stretches: &[Stretch], local: &[f64], reduced: &mut [f64]) {
    for r in stretches {
        reduced[r.reduced..r.reduced + r.len].copy_from_slice(&local[r.local..r.local + r.len]);
    }
}

/// A's factorization: the band solver's when A is narrow and symmetric positive definite,
/// the general LU's (which names the unknown of a singular A) otherwise.
struct Interior {
    band: Option<Banded>,
    lu: SparseLu,
    banded: bool,
}

impl Interior {
    fn new(pattern: Pattern) -> Interior {
        Interior {
            band: Banded::new(&pattern),
            lu: SparseLu::new(pattern),
            banded: false,
        }
    }

    fn factor(&mut self, values: &[f64]) -> Result<(), Singular> {
        self.banded = self.band.as_mut().is_some_and(|b| b.factor(values));
        if self.banded {
            return Ok(());
        }
        self.lu.factor(values)
    }

    fn solve_many(&mut self, rhs: &mut [f64], count: usize) {
        match &mut self.band {
            Some(b) if self.banded => b.solve_many(rhs, count),
            _ => self.lu.solve_many(rhs, count),
        }
    }
}

pub struct Bordered {
    interior: Vec<usize>,
    border: Vec<usize>,
    /// The interior and the border as stretches of consecutive reduced unknowns (reduced start,
    /// local start, length): a chain's interior is one run, copied instead of indexed.
    interior_stretches: Vec<Stretch>,
    border_stretches: Vec<Stretch>,
    fixed_to: Vec<Dest>,
    /// The index into S of each state entry.
    state_to: Vec<usize>,
    a: Interior,
    a_values: Vec<f64>,
    /// `N_BI` as (border row, interior column) with its values.
    bi_pos: Vec<(usize, usize)>,
    bi: Vec<f64>,
    /// The border columns `N_IB` has entries in (the currents have none: they couple to
    /// the mechanics only through the rotor's state entries), and X for those alone.
    coupled: Vec<usize>,
    x: Vec<f64>,
    /// The part of S that depends on `c` alone.
    f: Vec<f64>,
    /// The `c` that A, X and `f` are for, and one at which A was singular (the full
    /// factorization decides then).
    c: Option<f64>,
    failed_c: Option<(f64, Singular)>,
    s: DenseLu,
    bi_rhs: Vec<f64>,
    bb_rhs: Vec<f64>,
}

impl Bordered {
    /// The bordered solver of a reduced matrix of `size` unknowns with the fixed and
    /// state-dependent entries at `fixed` and `state`, or None when its border is too large
    /// for the split to pay (the full sparse LU is then as cheap).
    pub fn new(size: usize, fixed: &[(usize, usize)], state: &[(usize, usize)]) -> Option<Self> {
        let mut in_border = vec![false; size];
        for &(i, j) in state {
            in_border[i] = true;
            in_border[j] = true;
        }
        let border: Vec<usize> = (0..size).filter(|&k| in_border[k]).collect();
        let interior: Vec<usize> = (0..size).filter(|&k| !in_border[k]).collect();
        let nb = border.len();
        // The border must be small enough that S's dense LU and the products with X stay
        // cheap, and at most half the unknowns. Small systems gain too: at N = 8 (18
        // unknowns, border 7) the split took 15 % off the run with 10 sensitivities against
        // a dense LU of the whole matrix at every refactorization.
        if nb > BORDER_MAX || 2 * nb > size {
            return None;
        }
        let mut place = vec![Place::Interior(0); size];
        for (k, &r) in interior.iter().enumerate() {
            place[r] = Place::Interior(k);
        }
        for (k, &r) in border.iter().enumerate() {
            place[r] = Place::Border(k);
        }
        let ni = interior.len();
        let mut a_pos = Vec::new();
        let mut bi_pos = Vec::new();
        let mut coupled = Vec::new();
        for &(i, j) in fixed {
            match (place[i], place[j]) {
                (Place::Interior(a), Place::Interior(b)) => a_pos.push((a, b)),
                (Place::Border(a), Place::Interior(b)) => bi_pos.push((a, b)),
                (Place::Interior(_), Place::Border(b)) => coupled.push(b),
                _ => {}
            }
        }
        bi_pos.sort_unstable();
        bi_pos.dedup();
        coupled.sort_unstable();
        coupled.dedup();
        let pattern = Pattern::new(ni, [a_pos.as_slice()]);
        let fixed_to = fixed
            .iter()
            .map(|&(i, j)| match (place[i], place[j]) {
                (Place::Interior(a), Place::Interior(b)) => {
                    Dest::A(pattern.slot(a, b).expect("built from these positions"))
                }
                (Place::Interior(a), Place::Border(b)) => {
                    let col = coupled.binary_search(&b).expect("listed above");
                    Dest::Ib(col * ni + a)
                }
                (Place::Border(a), Place::Interior(b)) => {
                    Dest::Bi(bi_pos.binary_search(&(a, b)).expect("listed above"))
                }
                (Place::Border(a), Place::Border(b)) => Dest::Bb(a * nb + b),
            })
            .collect();
        let state_to = state
            .iter()
            .map(|&(i, j)| match (place[i], place[j]) {
                (Place::Border(a), Place::Border(b)) => a * nb + b,
                _ => unreachable!("the border holds every state entry"),
            })
            .collect();
        Some(Bordered {
            interior_stretches: stretches(&interior),
            border_stretches: stretches(&border),
            interior,
            border,
            fixed_to,
            state_to,
            a_values: vec![0.0; pattern.nnz()],
            a: Interior::new(pattern),
            bi: vec![0.0; bi_pos.len()],
            bi_pos,
            x: vec![0.0; ni * coupled.len()],
            coupled,
            f: vec![0.0; nb * nb],
            c: None,
            failed_c: None,
            s: DenseLu::new(nb),
            bi_rhs: Vec::new(),
            bb_rhs: Vec::new(),
        })
    }

    /// Forms A, X and the fixed part of S for `c` from the fixed entries `emit` produces (in
    /// the order given to [`Bordered::new`]), unless they are already for `c`. False when A is
    /// singular (the reduced unknown named): the caller factors the full matrix instead.
    pub fn prepare(
        &mut self,
        c: f64,
        emit: impl FnOnce(&mut dyn FnMut(usize, usize, f64)),
    ) -> Result<(), Singular> {
        if self.c == Some(c) {
            return Ok(());
        }
        if let Some((failed, why)) = self.failed_c {
            if failed == c {
                return Err(why);
            }
        }
        self.c = None;
        let (ni, nb) = (self.interior.len(), self.border.len());
        self.a_values.fill(0.0);
        self.x.fill(0.0);
        self.bi.fill(0.0);
        self.f.fill(0.0);
        let mut k = 0;
        {
            let (to, a, x, bi, f) = (
                &self.fixed_to,
                &mut self.a_values,
                &mut self.x,
                &mut self.bi,
                &mut self.f,
            );
            emit(&mut |_, _, v| {
                match to[k] {
                    Dest::A(s) => a[s] += v,
                    Dest::Ib(s) => x[s] += v,
                    Dest::Bi(s) => bi[s] += v,
                    Dest::Bb(s) => f[s] += v,
                }
                k += 1;
            });
        }
        if let Err(Singular { index }) = self.a.factor(&self.a_values) {
            let why = Singular {
                index: index.map(|i| self.interior[i]),
            };
            self.failed_c = Some((c, why));
            return Err(why);
        }
        self.a.solve_many(&mut self.x, self.coupled.len());
        // The sparse LU reports structural zeros only; a numerically singular A shows here.
        if let Some(k) = self.x.iter().position(|v| !v.is_finite()) {
            let why = Singular {
                index: Some(self.interior[k % ni]),
            };
            self.failed_c = Some((c, why));
            return Err(why);
        }
        for (&(b, i), &v) in self.bi_pos.iter().zip(&self.bi) {
            for (&k, x) in self.coupled.iter().zip(self.x.chunks_exact(ni)) {
                self.f[b * nb + k] -= v * x[i];
            }
        }
        self.c = Some(c);
        Ok(())
    }

    /// Forms and factors S with the state entries `emit` produces (in the order given to
    /// [`Bordered::new`]), after [`Bordered::prepare`] succeeded.
    pub fn factor(
        &mut self,
        emit: impl FnOnce(&mut dyn FnMut(usize, usize, f64)),
    ) -> Result<(), Singular> {
        let s = self.s.matrix_mut();
        s.copy_from_slice(&self.f);
        let to = &self.state_to;
        let mut k = 0;
        emit(&mut |_, _, v| {
            s[to[k]] += v;
            k += 1;
        });
        self.s.factor().map_err(|Singular { index }| Singular {
            index: index.map(|i| self.border[i]),
        })
    }

    /// Solves `count` reduced right-hand sides stored one after the other, in place.
    pub fn solve_many(&mut self, rhs: &mut [f64], count: usize) {
        let (ni, nb) = (self.interior.len(), self.border.len());
        let size = ni + nb;
        // Grown only: a shrink and regrow between one and many right-hand sides would
        // zero-fill each time.
        if self.bi_rhs.len() < ni * count {
            self.bi_rhs.resize(ni * count, 0.0);
            self.bb_rhs.resize(nb * count, 0.0);
        }
        let (bi_rhs, bb_rhs) = (
            &mut self.bi_rhs[..ni * count],
            &mut self.bb_rhs[..nb * count],
        );
        for ((r, yi), yb) in rhs
            .chunks_exact(size)
            .zip(bi_rhs.chunks_exact_mut(ni))
            .zip(bb_rhs.chunks_exact_mut(nb))
        {
            gather(&self.interior_stretches, r, yi);
            gather(&self.border_stretches, r, yb);
        }
        self.a.solve_many(bi_rhs, count);
        for (yi, yb) in bi_rhs.chunks_exact(ni).zip(bb_rhs.chunks_exact_mut(nb)) {
            for (&(b, i), &v) in self.bi_pos.iter().zip(&self.bi) {
                yb[b] -= v * yi[i];
            }
        }
        self.s.solve_many(bb_rhs);
        for ((r, yi), yb) in rhs
            .chunks_exact_mut(size)
            .zip(bi_rhs.chunks_exact_mut(ni))
            .zip(bb_rhs.chunks_exact(nb))
        {
            for (&k, col) in self.coupled.iter().zip(self.x.chunks_exact(ni)) {
                let xb = yb[k];
                for (y, x) in yi.iter_mut().zip(col) {
                    *y -= x * xb;
                }
            }
            scatter(&self.interior_stretches, yi, r);
            scatter(&self.border_stretches, yb, r);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::pattern::positions as pos;

    type Entries = [(usize, usize, f64)];

    /// `count` right-hand sides solved by the factored `b` and by the full LU of the matrix
    /// with the `fixed` and `state` entries.
    fn both_solutions(
        b: &mut Bordered,
        n: usize,
        (fixed, state): (&Entries, &Entries),
        count: usize,
    ) -> (Vec<f64>, Vec<f64>) {
        let (pattern, values) = Pattern::summed(n, &[fixed, state].concat());
        let mut full = SparseLu::new(pattern);
        full.factor(&values).unwrap();
        let r: Vec<f64> = (0..count * n).map(|i| (i as f64 * 0.37).cos()).collect();
        let (mut x, mut y) = (r.clone(), r);
        b.solve_many(&mut x, count);
        full.solve_many(&mut y, count);
        (x, y)
    }

    /// A non-symmetric chain of `n` unknowns whose first three and last are the border, with
    /// state entries among them: the bordered solve matches the full LU's.
    #[test]
    fn matches_the_full_factorization() {
        let n = 40;
        let mut fixed = Vec::new();
        for i in 0..n {
            fixed.push((i, i, 4.0 + 0.01 * i as f64));
            if i + 1 < n {
                fixed.push((i, i + 1, -1.0));
                fixed.push((i + 1, i, -1.5));
            }
        }
        let state = [
            (0, 1, 0.3),
            (1, 0, -0.2),
            (2, 39, 0.5),
            (39, 2, 0.1),
            (39, 39, 2.0),
        ];
        let (fp, sp) = (pos(&fixed), pos(&state));
        let mut b = Bordered::new(n, &fp, &sp).expect("a small border");
        b.prepare(0.5, |out| fixed.iter().for_each(|&(i, j, v)| out(i, j, v)))
            .unwrap();
        b.factor(|out| state.iter().for_each(|&(i, j, v)| out(i, j, v)))
            .unwrap();
        let (x, y) = both_solutions(&mut b, n, (&fixed, &state), 2);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }

    /// A symmetric positive definite chain with an entry closing a loop far from the
    /// diagonal (a mesh back onto the chain): the interior goes to the band solver, in its
    /// own order, and the solve still matches the full LU's.
    #[test]
    fn a_narrow_interior_is_solved_in_the_band() {
        let n = 60;
        let mut fixed = Vec::new();
        let mut spring = |a: usize, b: usize, k: f64| {
            fixed.extend([(a, a, k), (b, b, k), (a, b, -k), (b, a, -k)]);
        };
        for i in 0..n - 1 {
            spring(i, i + 1, 1.0 + 0.1 * i as f64);
        }
        spring(10, 45, 3.0);
        for i in 0..n {
            fixed.push((i, i, 0.01 + 0.001 * i as f64));
        }
        let state = [(0, 0, 0.5), (0, 59, -0.1), (59, 0, 0.2), (59, 59, 1.5)];
        let (fp, sp) = (pos(&fixed), pos(&state));
        let mut b = Bordered::new(n, &fp, &sp).expect("a small border");
        b.prepare(0.5, |out| fixed.iter().for_each(|&(i, j, v)| out(i, j, v)))
            .unwrap();
        // The natural order's half-bandwidth is 35; reverse Cuthill–McKee folds the loop,
        // with the chain's far end hanging off it, into one of 3.
        assert!(b.a.banded);
        assert!(b.a.band.as_ref().is_some_and(|s| s.bandwidth() == 3));
        b.factor(|out| state.iter().for_each(|&(i, j, v)| out(i, j, v)))
            .unwrap();
        let (x, y) = both_solutions(&mut b, n, (&fixed, &state), 5);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-10 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }

    #[test]
    fn singular_interior_names_the_unknown() {
        // An interior of 24: the dense LU, which names its zero pivot.
        let n = 25;
        let fixed: Vec<(usize, usize, f64)> = (0..n)
            .map(|i| (i, i, if i == 17 { 0.0 } else { 1.0 }))
            .collect();
        let mut b = Bordered::new(n, &pos(&fixed), &[(0, 0)]).expect("a small border");
        let r = b.prepare(1.0, |out| fixed.iter().for_each(|&(i, j, v)| out(i, j, v)));
        assert_eq!(r, Err(Singular { index: Some(17) }));
    }
}
