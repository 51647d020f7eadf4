//! The problem interface every minimizer works on (argmin-style: the problem knows its
//! energy, gradient and Hessian; the solver knows nothing of fibers).

use faer::sparse::SparseColMat;

/// A smooth objective on `n_dof()` unknowns.
pub trait Problem: Sync {
    fn n_dof(&self) -> usize;

    /// Energy at `x`.
    fn energy(&self, x: &[f64]) -> f64;

    /// Energy at `x`; writes ∂E/∂x into `grad`.
    fn energy_gradient(&self, x: &[f64], grad: &mut [f64]) -> f64;

    /// Sparse Hessian ∂²E/∂x², upper triangle (row ≤ column) in compressed-column form,
    /// with a sparsity pattern that does not depend on `x`.
    fn hessian(&self, x: &[f64]) -> SparseColMat<usize, f64>;

    /// A positive semi-definite approximation of the Hessian on the same pattern, for steps
    /// where the Hessian is indefinite (projected Newton); `None` if the problem has none.
    fn convex_hessian(&self, _x: &[f64]) -> Option<SparseColMat<usize, f64>> {
        None
    }

    /// The force scale the convergence test compares the residual against
    /// (see `Criterion`). Must be positive or zero.
    fn force_scale(&self, x: &[f64]) -> f64;
}
