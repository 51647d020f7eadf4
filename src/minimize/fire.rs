//! FIRE 2.0: the fast inertial relaxation engine of Guénolé et al., Comput. Mater. Sci. 173,
//! 109584 (2020), Algorithm 2 with the semi-implicit Euler integrator.
//!
//! Damped molecular dynamics with unit masses: the velocity is mixed towards the force
//! direction while the power P = F·v stays positive, and the time step grows after
//! `n_delay` such steps. On P ≤ 0 the state is moved back by half a step, the velocity is
//! zeroed and the time step shrinks (never below `dt_min`). Only gradients are used.

use super::{Criterion, Minimizer, Phases, Problem, Report, Status, StepKinds};

/// FIRE 2.0 parameters; the defaults of `Fire::new` are those of Guénolé et al., Table 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Fire {
    /// Initial time step Δt.
    pub dt: f64,
    pub dt_max: f64,
    pub dt_min: f64,
    /// Steps with P > 0 before Δt may grow (N_delay).
    pub n_delay: usize,
    pub f_inc: f64,
    pub f_dec: f64,
    /// Initial mixing parameter α₀ and its decay factor f_α.
    pub alpha0: f64,
    pub f_alpha: f64,
    /// Consecutive P ≤ 0 steps after which the run counts as stalled (N_P<0,max).
    pub n_neg_max: usize,
    /// Do not shrink Δt during the first `n_delay` steps.
    pub initial_delay: bool,
}

impl Fire {
    /// FIRE 2.0 with MD step `dt`, Δt_max = 10 Δt and Δt_min = 0.02 Δt.
    pub fn new(dt: f64) -> Self {
        Fire {
            dt,
            dt_max: 10.0 * dt,
            dt_min: 0.02 * dt,
            n_delay: 20,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha0: 0.25,
            f_alpha: 0.99,
            n_neg_max: 2000,
            initial_delay: true,
        }
    }

    /// Time steps for a problem whose largest Hessian eigenvalue is at most `lambda_max`
    /// (fastest angular frequency ω = √λ_max): Δt_max = 1/ω, one radian of the fastest mode
    /// per step, and Δt = Δt_max/10. A Δt_max near the stability limit 2/ω keeps the stiff
    /// modes ringing, P changes sign often and every restart discards the momentum of the
    /// soft modes: on a quadratic with condition number 1e8, Δt_max = π/ω (10 × T/20) did not
    /// reach a residual of 1e-10 in 4·10⁶ steps, Δt_max = 1/ω took 9·10⁴.
    pub fn for_max_curvature(lambda_max: f64) -> Self {
        Fire::new(0.1 / lambda_max.max(f64::MIN_POSITIVE).sqrt())
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A gradient-only solver's report (no Hessians, no linear solves).
pub(crate) fn gradient_report(
    status: Status,
    iterations: usize,
    grad_evals: usize,
    residual: f64,
    energy: f64,
) -> Report {
    Report {
        status,
        iterations,
        grad_evals,
        hessian_evals: 0,
        linear_solves: 0,
        residual,
        energy,
        phases: Phases::default(),
        kinds: StepKinds::default(),
    }
}

/// The test at the top of every iteration of FIRE and L-BFGS: `Err` with the final report
/// (non-finite, converged, or out of iterations), else `Ok` with the residual.
pub(crate) fn stopping_test(
    p: &dyn Problem,
    x: &[f64],
    c: &Criterion,
    energy: f64,
    g_norm: f64,
    it: usize,
    grad_evals: usize,
) -> Result<f64, Report> {
    if !energy.is_finite() || !g_norm.is_finite() {
        return Err(gradient_report(
            Status::NonFinite,
            it,
            grad_evals,
            f64::NAN,
            energy,
        ));
    }
    let residual = c.residual(g_norm, p.force_scale(x));
    if residual <= c.tol {
        return Err(gradient_report(
            Status::Converged,
            it,
            grad_evals,
            residual,
            energy,
        ));
    }
    if it == c.max_iter {
        return Err(gradient_report(
            Status::MaxIterations,
            it,
            grad_evals,
            residual,
            energy,
        ));
    }
    Ok(residual)
}

impl Minimizer for Fire {
    fn name(&self) -> &'static str {
        "fire"
    }

    fn minimize(&mut self, p: &dyn Problem, x: &mut [f64], c: &Criterion) -> Report {
        let n = x.len();
        let mut g = vec![0.0; n];
        let mut v = vec![0.0; n];
        let mut energy = p.energy_gradient(x, &mut g);
        let mut grad_evals = 1;
        let (mut dt, mut alpha) = (self.dt, self.alpha0);
        let (mut n_pos, mut n_neg) = (0usize, 0usize);
        let mut it = 0;
        loop {
            let g_norm = dot(&g, &g).sqrt();
            let residual = match stopping_test(p, x, c, energy, g_norm, it, grad_evals) {
                Ok(r) => r,
                Err(done) => return done,
            };
            // The force is −g, so the power F·v is −g·v.
            let power = -dot(&g, &v);
            if power > 0.0 {
                n_pos += 1;
                n_neg = 0;
                if n_pos > self.n_delay {
                    dt = (dt * self.f_inc).min(self.dt_max);
                    alpha *= self.f_alpha;
                }
            } else {
                n_pos = 0;
                n_neg += 1;
                if n_neg > self.n_neg_max {
                    return gradient_report(Status::Stalled, it, grad_evals, residual, energy);
                }
                if !(self.initial_delay && it < self.n_delay) {
                    if dt * self.f_dec >= self.dt_min {
                        dt *= self.f_dec;
                    }
                    alpha = self.alpha0;
                }
                for (xi, vi) in x.iter_mut().zip(&mut v) {
                    *xi -= 0.5 * dt * *vi;
                    *vi = 0.0;
                }
            }
            // Semi-implicit Euler: v ← v + Δt F, mix, then x ← x + Δt v.
            for (vi, gi) in v.iter_mut().zip(&g) {
                *vi -= dt * gi;
            }
            if power > 0.0 {
                let v_norm = dot(&v, &v).sqrt();
                let scale = alpha * v_norm / g_norm;
                for (vi, gi) in v.iter_mut().zip(&g) {
                    *vi = (1.0 - alpha) * *vi - scale * gi;
                }
            }
            for (xi, vi) in x.iter_mut().zip(&v) {
                *xi += dt * vi;
            }
            energy = p.energy_gradient(x, &mut g);
            grad_evals += 1;
            it += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::lbfgs::test_problems::*;

    #[test]
    fn converges_on_a_quadratic_with_condition_number_1e8() {
        let r = check_ill_conditioned_quadratic(&mut Fire::for_max_curvature(1.0), 2_000_000);
        assert_eq!(r.grad_evals, r.iterations + 1);
        eprintln!("fire quadratic 1e8: {r:?}");
    }

    #[test]
    fn finds_the_rosenbrock_minimum() {
        // λ_max of the Rosenbrock Hessian near the valley is about 1000.
        eprintln!(
            "fire rosenbrock: {:?}",
            check_rosenbrock(&mut Fire::for_max_curvature(1e3), 1_000_000)
        );
    }

    #[test]
    fn zero_mode_is_left_untouched() {
        check_zero_mode(&mut Fire::for_max_curvature(400.0), 1_000_000);
    }

    #[test]
    fn reports_max_iterations_honestly() {
        check_max_iterations(&mut Fire::for_max_curvature(1e3), 5);
    }

    #[test]
    fn reports_non_finite() {
        check_non_finite(&mut Fire::new(0.1));
    }

    #[test]
    fn an_unstable_time_step_is_recovered_by_the_backstep() {
        // Δt three times the stability limit 2/√λ_max: P < 0 halves Δt until motion is stable.
        let p = Quadratic::new(10, 1e2);
        let mut x = vec![0.0; 10];
        let c = Criterion {
            tol: 1e-10,
            abs_floor: 1e-14,
            max_iter: 100_000,
        };
        let r = Fire::new(6.0).minimize(&p, &mut x, &c);
        assert_eq!(r.status, Status::Converged, "{r:?}");
    }
}
