//! Sparse Cholesky (LLᵀ) of a symmetric matrix given by its upper triangle, built on faer.
//!
//! The symbolic analysis (fill-reducing ordering, elimination tree, supernodal or
//! simplicial structure, chosen by faer's flop-ratio rule) is done once per sparsity
//! pattern in [`SparseCholesky::new`] and reused by every [`SparseCholesky::factorize`].
//! A factorization fails with [`CholeskyError::NotPositiveDefinite`] when a pivot is not
//! positive: the caller decides how to regularize, nothing is patched silently. faer's
//! dynamic regularization is deliberately not used: in its supernodal (dense) kernel it
//! replaces *negative* pivots too, which would hide an indefinite matrix. A numerically
//! singular positive semi-definite matrix can therefore factorize with a rounding-level
//! pivot; callers check their solves (the linear response checks |Hz − Ξ|, Newton's line
//! search rejects wild steps).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use super::metis::metis_nested_dissection;

/// The fill-reducing ordering of the symbolic analysis; the name is the one written in
/// pipeline.toml and on the command line.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Ordering {
    /// faer's approximate minimum degree.
    #[default]
    Amd,
    /// METIS's multilevel nested dissection (`metis.rs`).
    Metis,
    /// The DOF order as given.
    Natural,
}

impl Ordering {
    /// The name: amd | metis | natural.
    pub fn as_str(self) -> &'static str {
        match self {
            Ordering::Amd => "amd",
            Ordering::Metis => "metis",
            Ordering::Natural => "natural",
        }
    }

    /// The other of AMD and METIS (AMD for the natural order): a second try's ordering.
    pub fn other(self) -> Ordering {
        match self {
            Ordering::Amd => Ordering::Metis,
            Ordering::Metis | Ordering::Natural => Ordering::Amd,
        }
    }
}

/// Simplicial (column by column) or supernodal (dense blocks) numeric factorization.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Structure {
    /// faer's flop-ratio rule.
    #[default]
    Auto,
    Simplicial,
    Supernodal,
}

/// How the symbolic analysis is done; the default is faer's (AMD, automatic structure).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FactorOptions {
    pub ordering: Ordering,
    pub structure: Structure,
}

impl FactorOptions {
    /// faer's defaults but the fill-reducing `ordering`.
    pub fn ordered(ordering: Ordering) -> Self {
        FactorOptions {
            ordering,
            ..FactorOptions::default()
        }
    }
}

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
    /// Workspace of the numeric factorization, allocated once per pattern.
    scratch: MemBuffer,
    factored: bool,
    /// Seconds the analysis waited for the METIS lock.
    lock_wait: f64,
}

impl SparseCholesky {
    /// Symbolic analysis of the upper-triangular `pattern` (square), faer's defaults.
    pub fn new(pattern: SymbolicSparseColMatRef<'_, usize>) -> Result<Self, CholeskyError> {
        Self::with_options(pattern, FactorOptions::default())
    }

    /// Symbolic analysis of the upper-triangular `pattern` (square) with `options`.
    pub fn with_options(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        options: FactorOptions,
    ) -> Result<Self, CholeskyError> {
        let n = pattern.nrows();
        if pattern.ncols() != n {
            return Err(CholeskyError::PatternMismatch("matrix is not square"));
        }
        let threshold = match options.structure {
            Structure::Auto => SupernodalThreshold::AUTO,
            Structure::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
            Structure::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
        };
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            ..Default::default()
        };
        let mut lock_wait = 0.0;
        let (fwd, inv) = match options.ordering {
            Ordering::Metis => metis_nested_dissection(pattern, &mut lock_wait),
            _ => (Vec::new(), Vec::new()),
        };
        let ordering = match options.ordering {
            Ordering::Amd => SymmetricOrdering::Amd,
            Ordering::Natural => SymmetricOrdering::Identity,
            Ordering::Metis => SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
        };
        let symbolic = factorize_symbolic_cholesky(pattern, Side::Upper, ordering, params)
            .map_err(|e| CholeskyError::Analysis(format!("{e:?}")))?;
        let (col_ptr, row_idx) = (pattern.col_ptr().to_vec(), pattern.row_idx().to_vec());
        let diag = (0..n)
            .map(|j| (col_ptr[j]..col_ptr[j + 1]).find(|&k| row_idx[k] == j))
            .collect();
        let l_values = vec![0.0; symbolic.len_val()];
        let shifted = vec![0.0; row_idx.len()];
        let scratch = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        Ok(SparseCholesky {
            symbolic,
            n,
            diag,
            col_ptr,
            row_idx,
            l_values,
            shifted,
            scratch,
            factored: false,
            lock_wait,
        })
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Seconds the symbolic analysis waited for the METIS lock (0 for the other orderings).
    pub fn lock_wait(&self) -> f64 {
        self.lock_wait
    }

    /// Stored entries of the factor L (its fill).
    pub fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Whether faer chose the supernodal (rather than simplicial) factorization.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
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
        for d in &self.diag {
            match d {
                Some(k) => self.shifted[*k] += shift,
                None if shift != 0.0 => {
                    return Err(CholeskyError::PatternMismatch(
                        "a diagonal entry is missing",
                    ));
                }
                None => {}
            }
        }
        let a = SparseColMatRef::new(sym, &self.shifted);
        let n = self.n;
        self.symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .map_err(|e| match e {
                LltError::NonPositivePivot { index } => {
                    CholeskyError::NotPositiveDefinite { index, n }
                }
            })?;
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

    /// Neumann Laplacian of an m × m grid (+ `d` on the diagonal): singular for d = 0.
    fn grid(m: usize, d: f64) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| i * m + j;
        let mut e = Vec::new();
        for i in 0..m {
            for j in 0..m {
                let mut deg = d;
                for (a, b) in [(i + 1, j), (i, j + 1)] {
                    if a < m && b < m {
                        e.push((id(i, j), id(a, b), -1.0));
                    }
                }
                for (a, b) in [
                    (i.wrapping_sub(1), j),
                    (i + 1, j),
                    (i, j.wrapping_sub(1)),
                    (i, j + 1),
                ] {
                    if a < m && b < m {
                        deg += 1.0;
                    }
                }
                e.push((id(i, j), id(i, j), deg));
            }
        }
        upper(m * m, &e)
    }

    #[test]
    fn supernodal_path_solves_and_rejects_indefinite() {
        // Laplacian − 1e-3·I: the constant mode has eigenvalue −1e-3.
        let m = 150;
        let h = grid(m, -1e-3);
        let mut c = SparseCholesky::new(h.symbolic()).unwrap();
        assert!(c.is_supernodal());
        assert!(matches!(
            c.factorize(h.as_ref(), 0.0),
            Err(CholeskyError::NotPositiveDefinite { .. })
        ));
        c.factorize(h.as_ref(), 2e-3).unwrap();
        let shifted = grid(m, 1e-3);
        c.factorize(shifted.as_ref(), 0.0).unwrap();
        let x_true: Vec<f64> = (0..m * m).map(|i| (i as f64 * 0.01).cos()).collect();
        let mut b = vec![0.0; m * m];
        crate::linalg::sym_upper_mul_sub(shifted.as_ref(), &x_true, &mut b);
        b.iter_mut().for_each(|v| *v = -*v);
        c.solve_in_place(&mut b);
        let err = b
            .iter()
            .zip(&x_true)
            .map(|(a, t)| (a - t).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "max error {err:e}");
    }
}
