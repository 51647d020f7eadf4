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

    /// The multipliers y of the problem's stiff penalty terms (k/2)c(x)², y = k·c(x), for the
    /// primal–dual Newton iteration; `None` if the problem has none (the iteration is primal).
    fn multipliers(&self, _x: &[f64]) -> Option<Vec<f64>> {
        None
    }

    /// k·(c(x) + ∇c(x)·dx): the multipliers the linearized penalties predict after step dx.
    fn linearized_multipliers(&self, _x: &[f64], _dx: &[f64]) -> Vec<f64> {
        Vec::new()
    }

    /// The Hessian with the penalties' curvature Σ y ∇²c taken at the multipliers `y` instead
    /// of at k·c(x) (the primal–dual matrix; equal to `hessian` at y = k·c(x)).
    fn hessian_at_multipliers(&self, x: &[f64], _y: &[f64]) -> SparseColMat<usize, f64> {
        self.hessian(x)
    }

    /// The convex stand-in with the penalties' curvature taken at the multipliers `y` (those
    /// below zero dropped, as `convex_hessian` drops compressive curvature).
    fn convex_hessian_at_multipliers(
        &self,
        x: &[f64],
        _y: &[f64],
    ) -> Option<SparseColMat<usize, f64>> {
        self.convex_hessian(x)
    }

    /// The force scale the convergence test compares the residual against
    /// (see `Criterion`). Must be positive or zero.
    fn force_scale(&self, x: &[f64]) -> f64;
}
