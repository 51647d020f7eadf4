//! Sparse linear algebra: the Cholesky factorization the Newton solver and the linear
//! response share.

pub mod cholesky;

pub use cholesky::{CholeskyError, SparseCholesky};
