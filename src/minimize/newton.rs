//! Damped Newton with a Levenberg–Marquardt shift, on the sparse Cholesky of `linalg`.
//!
//! Each iteration factorizes H + λI (λ = 0 while H is positive definite; compressed, buckling
//! states with indefinite H get the shift that makes it definite, a descent direction). The
//! step p = −(H + λI)⁻¹ g is taken with a backtracking Armijo line search; where
//! energy differences are below rounding (ΔE ≤ 1e-13 |E|) a step is accepted when it does not
//! raise E beyond that and lowers |g|.
//! The shift λ (relative to mean|diag H|) starts at 0 in every `minimize`. It is raised only
//! when H + λI does not factorize, a line search has to shorten the step, or fails: from 1e-6, then ×ν with
//! ν = 2, 4, 8, …; after a full step it follows Nielsen's rule λ ← λ·max(1/3, 1 − (2ρ − 1)³)
//! (ρ = actual / predicted decrease of the quadratic model, ν reset to 2), and drops to 0
//! below 1e-12. All thresholds are relative, so the iteration is invariant under
//! μ, κ → cμ, cκ. The run stops with `Stalled` when λ exceeds 1e8 or when the residual has
//! stopped improving (a rounding floor above the tolerance), never reporting an unconverged
//! state as converged.

use super::{Criterion, Minimizer, Problem, Report, Status};
use crate::linalg::{CholeskyError, SparseCholesky, mean_abs_diag};
use faer::sparse::SparseColMatRef;

/// Newton–LM minimizer; keeps the symbolic factorization between calls on one pattern.
#[derive(Default)]
pub struct Newton {
    chol: Option<SparseCholesky>,
}

const ARMIJO: f64 = 1e-4;
const MAX_HALVINGS: usize = 30;
/// The first nonzero relative shift (Nielsen's τ).
const LAMBDA_START_REL: f64 = 1e-6;
/// Relative shifts below this are dropped to zero.
const LAMBDA_MIN_REL: f64 = 1e-12;
const LAMBDA_MAX_REL: f64 = 1e8;
const ROUNDING_REL: f64 = 1e-13;
/// Stalled after this many iterations without progress (neither the residual dropped by 10%
/// nor the energy beyond rounding): the rounding floor of the gradient has been reached.
const STAGNATION_ITERS: usize = 20;

/// The relative LM shift and its growth factor ν.
struct Damping {
    lambda: f64,
    nu: f64,
}

impl Damping {
    fn raise(&mut self) {
        self.lambda = if self.lambda == 0.0 {
            LAMBDA_START_REL
        } else {
            self.lambda * self.nu
        };
        self.nu *= 2.0;
    }

    /// Nielsen's update after a full step with gain ratio `rho`; a poor model (ρ < ½) at
    /// λ = 0 starts the damping.
    fn full_step(&mut self, rho: f64) {
        let factor = (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
        if self.lambda == 0.0 && factor > 1.0 {
            self.lambda = LAMBDA_START_REL;
        }
        self.lambda *= factor;
        if self.lambda < LAMBDA_MIN_REL {
            self.lambda = 0.0;
        }
        self.nu = 2.0;
    }
}

impl Newton {
    pub fn new() -> Self {
        Newton::default()
    }

    /// Factorizes h + λI, rebuilding the symbolic analysis if the pattern changed.
    fn factorize(
        &mut self,
        h: SparseColMatRef<'_, usize, f64>,
        lambda: f64,
    ) -> Result<(), CholeskyError> {
        if let Some(c) = &mut self.chol {
            match c.factorize(h, lambda) {
                Err(CholeskyError::PatternMismatch(_)) => {}
                r => return r,
            }
        }
        let mut c = SparseCholesky::new(h.symbolic())?;
        let r = c.factorize(h, lambda);
        self.chol = Some(c);
        r
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl Minimizer for Newton {
    fn name(&self) -> &'static str {
        "newton"
    }

    fn minimize(&mut self, p: &dyn Problem, x: &mut [f64], c: &Criterion) -> Report {
        let n = p.n_dof();
        let mut g = vec![0.0; n];
        let mut e = p.energy_gradient(x, &mut g);
        let mut rep = Report {
            status: Status::MaxIterations,
            iterations: 0,
            grad_evals: 1,
            hessian_evals: 0,
            linear_solves: 0,
            residual: f64::NAN,
            energy: e,
        };
        let mut damp = Damping {
            lambda: 0.0,
            nu: 2.0,
        };
        let (mut best, mut best_e, mut since_best) = (f64::INFINITY, f64::INFINITY, 0usize);
        let (mut trial, mut g_trial, mut step) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        loop {
            let gn = norm(&g);
            rep.energy = e;
            rep.residual = c.residual(gn, p.force_scale(x));
            if !(e.is_finite() && gn.is_finite()) {
                rep.status = Status::NonFinite;
                return rep;
            }
            if rep.residual <= c.tol {
                rep.status = Status::Converged;
                return rep;
            }
            // Progress is a 10% lower residual or a lower energy beyond rounding.
            let progress = rep.residual < 0.9 * best || e < best_e - ROUNDING_REL * best_e.abs();
            best = best.min(rep.residual);
            best_e = best_e.min(e);
            since_best = if progress { 0 } else { since_best + 1 };
            if since_best >= STAGNATION_ITERS {
                rep.status = Status::Stalled;
                return rep;
            }
            if rep.iterations >= c.max_iter {
                rep.status = Status::MaxIterations;
                return rep;
            }
            rep.iterations += 1;
            let h = p.hessian(x);
            rep.hessian_evals += 1;
            let scale = mean_abs_diag(h.as_ref()).max(f64::MIN_POSITIVE);
            let mut accepted = false;
            while !accepted {
                // Raise λ until H + λI factorizes.
                loop {
                    if damp.lambda > LAMBDA_MAX_REL {
                        rep.status = Status::Stalled;
                        return rep;
                    }
                    match self.factorize(h.as_ref(), damp.lambda * scale) {
                        Ok(()) => break,
                        Err(CholeskyError::NotPositiveDefinite { .. }) => damp.raise(),
                        Err(_) => {
                            rep.status = Status::Stalled;
                            return rep;
                        }
                    }
                }
                step.iter_mut().zip(&g).for_each(|(s, gi)| *s = -gi);
                self.chol
                    .as_ref()
                    .expect("factorized above")
                    .solve_in_place(&mut step);
                rep.linear_solves += 1;
                let slope: f64 = step.iter().zip(&g).map(|(s, gi)| s * gi).sum();
                // Decrease the quadratic model predicts for the full step: ½ pᵀ(λp − g).
                let predicted =
                    0.5 * (damp.lambda * scale * step.iter().map(|s| s * s).sum::<f64>() - slope);
                let mut alpha = 1.0;
                for _ in 0..MAX_HALVINGS {
                    trial
                        .iter_mut()
                        .zip(x.iter())
                        .zip(&step)
                        .for_each(|((t, xi), s)| *t = xi + alpha * s);
                    let et = p.energy_gradient(&trial, &mut g_trial);
                    rep.grad_evals += 1;
                    let armijo = et <= e + ARMIJO * alpha * slope;
                    let flat = et - e <= ROUNDING_REL * e.abs() && norm(&g_trial) < gn;
                    if et.is_finite() && (armijo || flat) {
                        if alpha == 1.0 {
                            damp.full_step((e - et) / predicted);
                        } else {
                            damp.raise();
                        }
                        x.copy_from_slice(&trial);
                        std::mem::swap(&mut g, &mut g_trial);
                        e = et;
                        accepted = true;
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    damp.raise();
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::lbfgs::test_problems::{
        check_ill_conditioned_quadratic, check_max_iterations, check_rosenbrock,
    };

    #[test]
    fn converges_through_the_indefinite_region_of_rosenbrock() {
        let r = check_rosenbrock(&mut Newton::new(), 200);
        assert!(
            r.iterations < 100 && r.linear_solves >= r.iterations,
            "{r:?}"
        );
    }

    #[test]
    fn ill_conditioned_quadratic_in_one_newton_step() {
        let r = check_ill_conditioned_quadratic(&mut Newton::new(), 5);
        assert!(r.iterations <= 2, "{r:?}");
    }

    #[test]
    fn max_iterations_is_reported_honestly() {
        check_max_iterations(&mut Newton::new(), 2);
    }
}
