//! Sparse Cholesky (LLᵀ) of a symmetric matrix given by its upper triangle, built on faer.
//!
//! The symbolic analysis (fill-reducing ordering, elimination tree, supernodal or
//! simplicial structure, chosen by faer's flop-ratio rule) is done once per sparsity
//! pattern in [`SparseCholesky::new`] and reused by every [`SparseCholesky::factorize`].
//! A factorization fails with [`CholeskyError::NotPositiveDefinite`] when a pivot is
//! negative, or smaller than `pivot_tol · max|diag|` (numerically singular): the caller
//! decides how to regularize, nothing is patched silently.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, factorize_symbolic_cholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Default relative pivot threshold: pivots below `1e-13 · max|diag|` count as zero.
pub const DEFAULT_PIVOT_TOL: f64 = 1e-13;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CholeskyError {
    #[error(
        "matrix is not positive definite (pivot {index} of {n} is non-positive or below the singularity threshold)"
    )]
    NotPositiveDefinite { index: usize, n: usize },
    #[error("the matrix pattern does not match the analysed pattern ({0})")]
    PatternMismatch(&'static str),
    #[error("sparse Cholesky analysis failed: {0}")]
    Analysis(String),
}

/// A reusable sparse Cholesky factorization for one fixed upper-triangular pattern.
pub struct SparseCholesky {
    symbolic: SymbolicCholesky<usize>,
    n: usize,
    /// Position of each diagonal entry in the value array, `None` if structurally absent.
    diag: Vec<Option<usize>>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    l_values: Vec<f64>,
    shifted: Vec<f64>,
    factored: bool,
    /// Relative pivot threshold (see the module doc).
    pub pivot_tol: f64,
}

impl SparseCholesky {
    /// Symbolic analysis of the upper-triangular `pattern` (square).
    pub fn new(pattern: SymbolicSparseColMatRef<'_, usize>) -> Result<Self, CholeskyError> {
        let n = pattern.nrows();
        if pattern.ncols() != n {
            return Err(CholeskyError::PatternMismatch("matrix is not square"));
        }
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Upper,
            Default::default(),
            Default::default(),
        )
        .map_err(|e| CholeskyError::Analysis(format!("{e:?}")))?;
        let (col_ptr, row_idx) = (pattern.col_ptr().to_vec(), pattern.row_idx().to_vec());
        let diag = (0..n)
            .map(|j| (col_ptr[j]..col_ptr[j + 1]).find(|&k| row_idx[k] == j))
            .collect();
        let l_values = vec![0.0; symbolic.len_val()];
        let shifted = vec![0.0; row_idx.len()];
        Ok(SparseCholesky {
            symbolic,
            n,
            diag,
            col_ptr,
            row_idx,
            l_values,
            shifted,
            factored: false,
            pivot_tol: DEFAULT_PIVOT_TOL,
        })
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Numeric factorization of `h + shift·I` (`h` must have the analysed pattern; a
    /// positive `shift` needs every diagonal entry present in the pattern).
    pub fn factorize(
        &mut self,
        h: SparseColMatRef<'_, usize, f64>,
        shift: f64,
    ) -> Result<(), CholeskyError> {
        self.factored = false;
        let sym = h.symbolic();
        if sym.nrows() != self.n || sym.col_ptr() != self.col_ptr || sym.row_idx() != self.row_idx {
            return Err(CholeskyError::PatternMismatch(
                "values do not use the analysed pattern",
            ));
        }
        self.shifted.copy_from_slice(h.val());
        let mut max_diag = 0.0f64;
        for d in &self.diag {
            match d {
                Some(k) => {
                    self.shifted[*k] += shift;
                    max_diag = max_diag.max(self.shifted[*k].abs());
                }
                None if shift != 0.0 => {
                    return Err(CholeskyError::PatternMismatch(
                        "a diagonal entry is missing",
                    ));
                }
                None => {}
            }
        }
        let eps = self.pivot_tol * max_diag;
        let a = SparseColMatRef::new(sym, &self.shifted);
        // Pivots with |d| ≤ eps are replaced by MARK; sqrt(MARK) in L flags them below.
        let reg = LltRegularization {
            dynamic_regularization_delta: MARK,
            dynamic_regularization_epsilon: eps,
        };
        let par = Par::Seq;
        let mut buf = MemBuffer::new(
            self.symbolic
                .factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        );
        let n = self.n;
        self.symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                reg,
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|e| match e {
                LltError::NonPositivePivot { index } => {
                    CholeskyError::NotPositiveDefinite { index, n }
                }
            })?;
        if let Some(index) = self
            .l_values
            .iter()
            .position(|v| v.abs() >= MARK_SQRT || !v.is_finite())
        {
            return Err(CholeskyError::NotPositiveDefinite { index, n });
        }
        self.factored = true;
        Ok(())
    }

    /// Solves `(h + shift·I) x = rhs` in place with the last successful factorization.
    /// Panics if the last `factorize` failed (a programming error, not user input).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        assert!(
            self.factored && rhs.len() == self.n,
            "solve without a valid factorization"
        );
        let llt = LltRef::new(&self.symbolic, &self.l_values);
        let par = Par::Seq;
        let mut buf = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(1, par));
        let rhs = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        llt.solve_in_place_with_conj(Conj::No, rhs, par, MemStack::new(&mut buf));
    }
}

/// Stand-in pivot for a numerically zero one; its square root in L is unmistakable.
const MARK: f64 = 1e200;
const MARK_SQRT: f64 = 1e99;

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    fn upper(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let t: Vec<_> = entries
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// 1D chain Laplacian + diag: tridiagonal SPD.
    fn chain(n: usize, d: f64) -> SparseColMat<usize, f64> {
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, 2.0 + d));
            if i + 1 < n {
                e.push((i, i + 1, -1.0));
            }
        }
        upper(n, &e)
    }

    #[test]
    fn solves_spd_system_and_reuses_symbolic() {
        let n = 50;
        let mut c = SparseCholesky::new(chain(n, 0.0).symbolic()).unwrap();
        for shift in [0.0, 0.5] {
            let h = chain(n, 0.0);
            c.factorize(h.as_ref(), shift).unwrap();
            let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
            let mut b = vec![0.0; n];
            for i in 0..n {
                b[i] = (2.0 + shift) * x_true[i];
                if i > 0 {
                    b[i] -= x_true[i - 1];
                }
                if i + 1 < n {
                    b[i] -= x_true[i + 1];
                }
            }
            c.solve_in_place(&mut b);
            for i in 0..n {
                assert!((b[i] - x_true[i]).abs() < 1e-12, "shift {shift} i {i}");
            }
        }
    }

    #[test]
    fn indefinite_matrix_is_rejected() {
        let h = upper(2, &[(0, 0, 1.0), (0, 1, 2.0), (1, 1, 1.0)]);
        let mut c = SparseCholesky::new(h.symbolic()).unwrap();
        assert!(matches!(
            c.factorize(h.as_ref(), 0.0),
            Err(CholeskyError::NotPositiveDefinite { .. })
        ));
        c.factorize(h.as_ref(), 1.5).unwrap();
    }

    #[test]
    fn singular_psd_matrix_is_rejected() {
        // Periodic-free chain Laplacian without diagonal shift: constant vector in the kernel.
        let n = 20;
        let mut e = Vec::new();
        for i in 0..n {
            let deg = if i == 0 || i + 1 == n { 1.0 } else { 2.0 };
            e.push((i, i, deg));
            if i + 1 < n {
                e.push((i, i + 1, -1.0));
            }
        }
        let h = upper(n, &e);
        let mut c = SparseCholesky::new(h.symbolic()).unwrap();
        assert!(matches!(
            c.factorize(h.as_ref(), 0.0),
            Err(CholeskyError::NotPositiveDefinite { .. })
        ));
        c.factorize(h.as_ref(), 1e-6).unwrap();
    }

    #[test]
    fn wrong_pattern_is_an_error() {
        let c0 = chain(5, 0.0);
        let mut c = SparseCholesky::new(c0.symbolic()).unwrap();
        let other = upper(
            5,
            &[
                (0, 0, 1.0),
                (1, 1, 1.0),
                (2, 2, 1.0),
                (3, 3, 1.0),
                (4, 4, 1.0),
            ],
        );
        assert!(matches!(
            c.factorize(other.as_ref(), 0.0),
            Err(CholeskyError::PatternMismatch(_))
        ));
    }
}
