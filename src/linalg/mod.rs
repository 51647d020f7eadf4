//! Sparse linear algebra: the Cholesky factorization the Newton solver and the linear
//! response share, and three helpers on symmetric matrices stored as their upper triangle.

pub mod cholesky;
mod metis;

pub use cholesky::{CholeskyError, FactorOptions, Ordering, SparseCholesky, Structure};
pub use metis::metis_kkt_ordering;

use faer::sparse::SparseColMatRef;

/// out −= H z for symmetric H given by its upper triangle.
pub fn sym_upper_mul_sub(h: SparseColMatRef<'_, usize, f64>, z: &[f64], out: &mut [f64]) {
    let (s, v) = (h.symbolic(), h.val());
    for c in 0..s.ncols() {
        for k in s.col_ptr()[c]..s.col_ptr()[c + 1] {
            let r = s.row_idx()[k];
            out[r] -= v[k] * z[c];
            if r != c {
                out[c] -= v[k] * z[r];
            }
        }
    }
}

/// Frobenius norm of a symmetric H given by its upper triangle.
pub fn sym_upper_frobenius(h: SparseColMatRef<'_, usize, f64>) -> f64 {
    let (s, v) = (h.symbolic(), h.val());
    let mut sum = 0.0;
    for c in 0..s.ncols() {
        for k in s.col_ptr()[c]..s.col_ptr()[c + 1] {
            sum += if s.row_idx()[k] == c { 1.0 } else { 2.0 } * v[k] * v[k];
        }
    }
    sum.sqrt()
}

/// Mean |H_ii| over all columns (missing diagonal entries count as 0) — the scale that
/// makes diagonal shifts relative.
pub fn mean_abs_diag(h: SparseColMatRef<'_, usize, f64>) -> f64 {
    let (s, v) = (h.symbolic(), h.val());
    let sum: f64 = (0..s.ncols())
        .filter_map(|c| {
            (s.col_ptr()[c]..s.col_ptr()[c + 1])
                .find(|&k| s.row_idx()[k] == c)
                .map(|k| v[k].abs())
        })
        .sum();
    sum / s.ncols().max(1) as f64
}
