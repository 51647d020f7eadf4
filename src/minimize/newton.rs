//! Damped Newton with a Levenberg–Marquardt shift, on the sparse Cholesky of `linalg`.
//!
//! Each iteration factorizes H + λI (λ = 0 while H is positive definite). Where H is
//! indefinite (compressed, buckling states) the iteration switches to the problem's convex
//! stand-in (`Problem::convex_hessian`, a projected Newton step) and raises λ only if that
//! does not factorize either; either way the step is a descent direction. A state such
//! steps bring below the tolerance is checked for negative curvature and, at a saddle,
//! moved off it (`saddle.rs`) before the run goes on. The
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

use super::{Criterion, Minimizer, Problem, Report, Status, saddle};
use crate::linalg::{CholeskyError, SparseCholesky, mean_abs_diag, sym_upper_mul_sub};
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
/// Saddle escapes per `minimize`; a saddle left after them ends the run as `Stalled`.
const MAX_ESCAPES: usize = 10;
/// Relative shift of the convex stand-in in the saddle test (its floppy modes).
const CONVEX_SHIFT_REL: f64 = 1e-12;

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

impl Newton {
    /// A direction of negative curvature at x, if H is not positive definite there and the
    /// convex stand-in factorizes (saddle.rs).
    fn saddle_direction(
        &mut self,
        p: &dyn Problem,
        x: &[f64],
        g: &[f64],
    ) -> Option<(Vec<f64>, f64)> {
        let h = p.hessian(x);
        if self.factorize(h.as_ref(), 0.0).is_ok() {
            return None;
        }
        let hc = p.convex_hessian(x)?;
        let scale = mean_abs_diag(hc.as_ref()).max(f64::MIN_POSITIVE);
        self.factorize(hc.as_ref(), CONVEX_SHIFT_REL * scale).ok()?;
        let chol = self.chol.as_ref().expect("factorized above");
        let h_scale = mean_abs_diag(h.as_ref()).max(f64::MIN_POSITIVE);
        saddle::negative_curvature(h.as_ref(), hc.as_ref(), chol, g, h_scale)
    }

    /// Solves (m + shift·I) p = −g with the current factorization, plus one step of
    /// iterative refinement: the Hessians of Mikado networks (segment lengths spanning 10⁴)
    /// are ill-conditioned enough that a plain Cholesky solve loses the digits the last
    /// Newton steps need.
    fn solve_refined(
        &self,
        m: SparseColMatRef<'_, usize, f64>,
        shift: f64,
        g: &[f64],
        p: &mut [f64],
    ) {
        let chol = self.chol.as_ref().expect("factorized before solving");
        p.iter_mut().zip(g).for_each(|(s, gi)| *s = -gi);
        chol.solve_in_place(p);
        let mut r: Vec<f64> = g
            .iter()
            .zip(p.iter())
            .map(|(gi, pi)| -gi - shift * pi)
            .collect();
        sym_upper_mul_sub(m, p, &mut r);
        chol.solve_in_place(&mut r);
        p.iter_mut().zip(&r).for_each(|(pi, ri)| *pi += ri);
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
        let (mut last_convex, mut escapes) = (false, 0usize);
        loop {
            let gn = norm(&g);
            rep.energy = e;
            rep.residual = c.residual(gn, p.force_scale(x));
            if !(e.is_finite() && gn.is_finite()) {
                rep.status = Status::NonFinite;
                return rep;
            }
            if rep.residual <= c.tol {
                // A state reached by convex steps may be a saddle: escape it (saddle.rs).
                let Some(dir) = last_convex
                    .then(|| self.saddle_direction(p, x, &g))
                    .flatten()
                else {
                    rep.status = Status::Converged;
                    return rep;
                };
                rep.hessian_evals += 2;
                rep.linear_solves += 1;
                last_convex = false;
                escapes += 1;
                if escapes > MAX_ESCAPES {
                    rep.status = Status::Stalled;
                    return rep;
                }
                let d = (dir.0.as_slice(), dir.1);
                match saddle::descend(p, x, &mut g, e, d, ROUNDING_REL, &mut rep.grad_evals) {
                    Some(et) => {
                        e = et;
                        continue;
                    }
                    // Curvature too weak to lower E beyond rounding: a minimum to within
                    // what the arithmetic resolves.
                    None => {
                        rep.status = Status::Converged;
                        return rep;
                    }
                }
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
            // The problem's convex stand-in, once the Hessian proves indefinite.
            let mut convex = None;
            let mut accepted = false;
            while !accepted {
                // Raise λ until H + λI factorizes (H: the Hessian or, once that fails, its
                // convex stand-in).
                loop {
                    if damp.lambda > LAMBDA_MAX_REL {
                        rep.status = Status::Stalled;
                        return rep;
                    }
                    let m = convex.as_ref().unwrap_or(&h);
                    match self.factorize(m.as_ref(), damp.lambda * scale) {
                        Ok(()) => break,
                        Err(CholeskyError::NotPositiveDefinite { .. }) => {
                            if convex.is_none()
                                && let Some(c) = p.convex_hessian(x)
                            {
                                convex = Some(c);
                                rep.hessian_evals += 1;
                            } else {
                                damp.raise();
                            }
                        }
                        Err(_) => {
                            rep.status = Status::Stalled;
                            return rep;
                        }
                    }
                }
                let m = convex.as_ref().unwrap_or(&h);
                self.solve_refined(m.as_ref(), damp.lambda * scale, &g, &mut step);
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
            last_convex = convex.is_some();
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
