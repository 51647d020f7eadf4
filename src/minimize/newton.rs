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

use super::{Criterion, Minimizer, Phases, Problem, Report, Status, StepKinds, saddle, timed};
use crate::linalg::{
    CholeskyError, FactorOptions, SparseCholesky, mean_abs_diag, sym_upper_mul_sub,
};
use faer::sparse::{SparseColMat, SparseColMatRef};

/// Newton–LM minimizer; keeps the symbolic factorization between calls on one pattern.
#[derive(Default)]
pub struct Newton {
    chol: Option<SparseCholesky>,
    options: NewtonOptions,
}

/// Variants of the iteration beyond the shared `Criterion`, all off by default (the default
/// is the solver the stored sweep tables were computed with).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NewtonOptions {
    pub certified_stop: Option<CertifiedStop>,
    /// Restart the LM shift at this factor × the curvature along the last Newton step,
    /// pᵀHp/|p|² (the soft spectrum the step lives in), instead of 1e-6 mean|diag H|; the
    /// restart value is kept within [1e-12, 1e-6] mean|diag H|.
    pub soft_restart: Option<f64>,
    /// Ordering and structure of the sparse Cholesky.
    pub factor: FactorOptions,
    /// Primal–dual iteration: carry the problem's penalty multipliers (`Problem::multipliers`,
    /// the segment tensions) as unknowns, build each matrix at them and update them to the
    /// linearized prediction of the accepted step, y ← y + α(ŷ − y). The right-hand side is the
    /// true gradient, so the step is a descent direction wherever the matrix factorizes; a
    /// state it converges to is tested with the exact Hessian (the saddle test). A run that
    /// stagnates goes on once as the primal iteration.
    pub primal_dual: bool,
}

/// Stop at the looser residual `tol` (above the criterion's) when, at the same state, the
/// exact Hessian factorized with a relative LM shift ≤ `max_shift`: a positive-definite
/// certificate that the state is a minimum and not a saddle or a creeping valley floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CertifiedStop {
    pub tol: f64,
    pub max_shift: f64,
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

/// The best residual and energy so far and the iterations since either improved.
struct Progress {
    residual: f64,
    energy: f64,
    since: usize,
}

impl Progress {
    fn new() -> Self {
        Progress {
            residual: f64::INFINITY,
            energy: f64::INFINITY,
            since: 0,
        }
    }

    /// Records (residual, energy); true after `STAGNATION_ITERS` without progress (a 10%
    /// lower residual or a lower energy beyond rounding).
    fn stagnated(&mut self, residual: f64, energy: f64) -> bool {
        let better = residual < 0.9 * self.residual
            || energy < self.energy - ROUNDING_REL * self.energy.abs();
        self.residual = self.residual.min(residual);
        self.energy = self.energy.min(energy);
        self.since = if better { 0 } else { self.since + 1 };
        self.since >= STAGNATION_ITERS
    }
}

/// The relative LM shift, its growth factor ν and its restart value.
struct Damping {
    lambda: f64,
    nu: f64,
    start: f64,
}

impl Damping {
    /// No shift, the default restart value: the start of every `minimize`.
    fn fresh() -> Self {
        Damping {
            lambda: 0.0,
            nu: 2.0,
            start: LAMBDA_START_REL,
        }
    }

    fn raise(&mut self) {
        self.lambda = if self.lambda == 0.0 {
            self.start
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
            self.lambda = self.start;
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

    pub fn with_options(options: NewtonOptions) -> Self {
        Newton {
            chol: None,
            options,
        }
    }

    /// Whether the certified stop ends the run at residual `residual`, the exact Hessian
    /// having just factorized with relative shift `lambda`.
    fn certified(&self, residual: f64, lambda: f64) -> bool {
        self.options
            .certified_stop
            .is_some_and(|c| residual <= c.tol && lambda <= c.max_shift)
    }

    /// The LM restart value after a step p with slope gᵀp at relative shift `lambda`:
    /// pᵀHp/|p|² = −gᵀp/|p|² − λ·scale (p solves (H + λ·scale·I)p = −g), relative to `scale`.
    fn restart_value(&self, slope: f64, p_sq: f64, lambda: f64, scale: f64) -> f64 {
        match self.options.soft_restart {
            Some(factor) if p_sq > 0.0 => (factor * (-slope / (p_sq * scale) - lambda))
                .clamp(LAMBDA_MIN_REL, LAMBDA_START_REL),
            _ => LAMBDA_START_REL,
        }
    }

    /// Factorizes h + λI, rebuilding the symbolic analysis if the pattern changed; the time
    /// goes to `phases`.
    fn factorize(
        &mut self,
        h: SparseColMatRef<'_, usize, f64>,
        lambda: f64,
        phases: &mut Phases,
    ) -> Result<(), CholeskyError> {
        if let Some(c) = &mut self.chol {
            match timed(&mut phases.factorize, || c.factorize(h, lambda)) {
                Err(CholeskyError::PatternMismatch(_)) => {}
                r => return r,
            }
        }
        let options = self.options.factor;
        let mut c = timed(&mut phases.analyze, || {
            SparseCholesky::with_options(h.symbolic(), options)
        })?;
        phases.lock_wait += c.lock_wait();
        let r = timed(&mut phases.factorize, || c.factorize(h, lambda));
        self.chol = Some(c);
        r
    }
}

impl Newton {
    /// A direction of negative curvature at x, if H is not positive definite there and the
    /// convex stand-in factorizes (saddle.rs): the saddle test of a relaxed state.
    pub fn saddle_direction(
        &mut self,
        p: &dyn Problem,
        x: &[f64],
        g: &[f64],
    ) -> Option<(Vec<f64>, f64)> {
        let phases = &mut Phases::default();
        let h = p.hessian(x);
        if self.factorize(h.as_ref(), 0.0, phases).is_ok() {
            return None;
        }
        let hc = p.convex_hessian(x)?;
        let scale = mean_abs_diag(hc.as_ref()).max(f64::MIN_POSITIVE);
        self.factorize(hc.as_ref(), CONVEX_SHIFT_REL * scale, phases)
            .ok()?;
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
            phases: Phases::default(),
            kinds: StepKinds::default(),
        };
        let mut damp = Damping::fresh();
        let mut progress = Progress::new();
        let mut work = Work {
            trial: vec![0.0; n],
            g_trial: vec![0.0; n],
            step: vec![0.0; n],
        };
        let (mut last_convex, mut escapes) = (false, 0usize);
        let mut duals = if self.options.primal_dual {
            p.multipliers(x)
        } else {
            None
        };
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
                let clock = std::time::Instant::now();
                let escaped =
                    self.escape_saddle(p, x, &mut g, e, last_convex, &mut escapes, &mut rep);
                rep.phases.saddle += clock.elapsed().as_secs_f64();
                match escaped {
                    Some(et) => {
                        e = et;
                        last_convex = false;
                        continue;
                    }
                    None => return rep,
                }
            }
            if progress.stagnated(rep.residual, e) {
                // A stagnating primal–dual run goes on once as the primal iteration, from a
                // fresh shift (its matrix the exact Hessian).
                if duals.take().is_some() {
                    (progress.since, damp) = (0, Damping::fresh());
                    continue;
                }
                rep.status = Status::Stalled;
                return rep;
            }
            if rep.iterations >= c.max_iter {
                rep.status = Status::MaxIterations;
                return rep;
            }
            rep.iterations += 1;
            let step = self.damped_step(
                p, x, &mut g, e, gn, &mut damp, &mut work, &mut duals, &mut rep,
            );
            match step {
                Ok((et, convex)) => {
                    e = et;
                    // A primal–dual matrix that factorizes does not certify H: test the state.
                    last_convex = convex || duals.is_some();
                }
                Err(status) => {
                    rep.status = status;
                    return rep;
                }
            }
        }
    }
}

/// The trial state, its gradient and the Newton step: buffers reused across iterations.
struct Work {
    trial: Vec<f64>,
    g_trial: Vec<f64>,
    step: Vec<f64>,
}

impl Newton {
    /// At a state with residual ≤ tol: the energy after a saddle escape, or None with the run's
    /// final status in `rep` (converged, or stalled after `MAX_ESCAPES`). Only a state reached
    /// by convex steps (`last_convex`) is tested for being a saddle.
    #[allow(clippy::too_many_arguments)]
    fn escape_saddle(
        &mut self,
        p: &dyn Problem,
        x: &mut [f64],
        g: &mut [f64],
        e: f64,
        last_convex: bool,
        escapes: &mut usize,
        rep: &mut Report,
    ) -> Option<f64> {
        let Some(dir) = last_convex
            .then(|| self.saddle_direction(p, x, g))
            .flatten()
        else {
            rep.status = Status::Converged;
            return None;
        };
        rep.hessian_evals += 2;
        rep.linear_solves += 1;
        *escapes += 1;
        if *escapes > MAX_ESCAPES {
            rep.status = Status::Stalled;
            return None;
        }
        let d = (dir.0.as_slice(), dir.1);
        let descended = saddle::descend(p, x, g, e, d, ROUNDING_REL, &mut rep.grad_evals);
        if descended.is_none() {
            // Curvature too weak to lower E beyond rounding: a minimum to within what the
            // arithmetic resolves.
            rep.status = Status::Converged;
        }
        descended
    }

    /// One Levenberg–Marquardt-damped Newton iteration from (x, g, e): the new energy and
    /// whether the accepted step used the convex stand-in, or the status that ends the run
    /// (stalled; converged by the certified stop). With `duals` (primal–dual) the matrix is
    /// built at them and they follow the accepted step.
    #[allow(clippy::too_many_arguments)]
    fn damped_step(
        &mut self,
        p: &dyn Problem,
        x: &mut [f64],
        g: &mut Vec<f64>,
        e: f64,
        gn: f64,
        damp: &mut Damping,
        w: &mut Work,
        duals: &mut Option<Vec<f64>>,
        rep: &mut Report,
    ) -> Result<(f64, bool), Status> {
        let h = timed(&mut rep.phases.assemble, || match duals {
            Some(y) => p.hessian_at_multipliers(x, y),
            None => p.hessian(x),
        });
        rep.hessian_evals += 1;
        let scale = mean_abs_diag(h.as_ref()).max(f64::MIN_POSITIVE);
        // The problem's convex stand-in, once the Hessian proves indefinite.
        let mut convex = None;
        loop {
            self.factorize_damped(p, x, &h, duals.as_deref(), &mut convex, scale, damp, rep)?;
            if convex.is_none() && duals.is_none() && self.certified(rep.residual, damp.lambda) {
                return Err(Status::Converged);
            }
            let m = convex.as_ref().unwrap_or(&h);
            let shift = damp.lambda * scale;
            timed(&mut rep.phases.solve, || {
                self.solve_refined(m.as_ref(), shift, g, &mut w.step)
            });
            rep.linear_solves += 1;
            let slope: f64 = w.step.iter().zip(g.iter()).map(|(s, gi)| s * gi).sum();
            let p_sq: f64 = w.step.iter().map(|s| s * s).sum();
            damp.start = self.restart_value(slope, p_sq, damp.lambda, scale);
            // Decrease the quadratic model predicts for the full step: ½ pᵀ(λp − g).
            let predicted = 0.5 * (damp.lambda * scale * p_sq - slope);
            let target = duals.as_ref().map(|_| p.linearized_multipliers(x, &w.step));
            let (clock, shift) = (std::time::Instant::now(), damp.lambda);
            let searched = line_search(p, x, g, e, gn, slope, predicted, damp, w, rep);
            rep.phases.line_search += clock.elapsed().as_secs_f64();
            if let Some((et, alpha)) = searched {
                rep.kinds.convex += convex.is_some() as usize;
                rep.kinds.shifted += (shift > 0.0) as usize;
                rep.kinds.shortened += (alpha < 1.0) as usize;
                if let (Some(y), Some(t)) = (duals.as_mut(), target) {
                    y.iter_mut()
                        .zip(&t)
                        .for_each(|(yi, ti)| *yi += alpha * (ti - *yi));
                }
                return Ok((et, convex.is_some()));
            }
            damp.raise();
        }
    }

    /// Raises λ until H + λI factorizes (H: the Hessian or, once that fails, its convex
    /// stand-in, which is then kept in `convex`).
    #[allow(clippy::too_many_arguments)]
    fn factorize_damped(
        &mut self,
        p: &dyn Problem,
        x: &[f64],
        h: &SparseColMat<usize, f64>,
        duals: Option<&[f64]>,
        convex: &mut Option<SparseColMat<usize, f64>>,
        scale: f64,
        damp: &mut Damping,
        rep: &mut Report,
    ) -> Result<(), Status> {
        loop {
            if damp.lambda > LAMBDA_MAX_REL {
                return Err(Status::Stalled);
            }
            let m = convex.as_ref().unwrap_or(h);
            match self.factorize(m.as_ref(), damp.lambda * scale, &mut rep.phases) {
                Ok(()) => return Ok(()),
                Err(CholeskyError::NotPositiveDefinite { .. }) => {
                    let stand_in = || match duals {
                        Some(y) => p.convex_hessian_at_multipliers(x, y),
                        None => p.convex_hessian(x),
                    };
                    if convex.is_none()
                        && let Some(c) = timed(&mut rep.phases.assemble, stand_in)
                    {
                        *convex = Some(c);
                        rep.hessian_evals += 1;
                    } else {
                        damp.raise();
                    }
                }
                Err(_) => return Err(Status::Stalled),
            }
        }
    }
}

/// Backtracking from the full step (Armijo, or flat within rounding with a smaller gradient):
/// on acceptance x, g move to the trial state, λ follows the step (Nielsen after a full step,
/// raised after a shortened one) and the new energy and the step length α are returned.
#[allow(clippy::too_many_arguments)]
fn line_search(
    p: &dyn Problem,
    x: &mut [f64],
    g: &mut Vec<f64>,
    e: f64,
    gn: f64,
    slope: f64,
    predicted: f64,
    damp: &mut Damping,
    w: &mut Work,
    rep: &mut Report,
) -> Option<(f64, f64)> {
    let mut alpha = 1.0;
    for _ in 0..MAX_HALVINGS {
        w.trial
            .iter_mut()
            .zip(x.iter())
            .zip(&w.step)
            .for_each(|((t, xi), s)| *t = xi + alpha * s);
        let et = p.energy_gradient(&w.trial, &mut w.g_trial);
        rep.grad_evals += 1;
        let armijo = et <= e + ARMIJO * alpha * slope;
        let flat = et - e <= ROUNDING_REL * e.abs() && norm(&w.g_trial) < gn;
        if et.is_finite() && (armijo || flat) {
            if alpha == 1.0 {
                damp.full_step((e - et) / predicted);
            } else {
                damp.raise();
            }
            x.copy_from_slice(&w.trial);
            std::mem::swap(g, &mut w.g_trial);
            return Some((et, alpha));
        }
        alpha *= 0.5;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::lbfgs::test_problems::{
        Rosenbrock, check_ill_conditioned_quadratic, check_max_iterations, check_rosenbrock,
    };
    use faer::sparse::{SparseColMat, Triplet};

    /// E = ½x² + c(y² − 1)²: a saddle at the origin, minima at (0, ±1); c sets the softness.
    struct DoubleWell {
        c: f64,
    }

    impl Problem for DoubleWell {
        fn n_dof(&self) -> usize {
            2
        }
        fn energy(&self, x: &[f64]) -> f64 {
            0.5 * x[0] * x[0] + self.c * (x[1] * x[1] - 1.0).powi(2)
        }
        fn energy_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            g[0] = x[0];
            g[1] = 4.0 * self.c * x[1] * (x[1] * x[1] - 1.0);
            self.energy(x)
        }
        fn hessian(&self, x: &[f64]) -> SparseColMat<usize, f64> {
            let t = [
                Triplet::new(0, 0, 1.0),
                Triplet::new(0, 1, 0.0),
                Triplet::new(1, 1, 4.0 * self.c * (3.0 * x[1] * x[1] - 1.0)),
            ];
            SparseColMat::try_new_from_triplets(2, 2, &t).unwrap()
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
    }

    fn certified(tol: f64) -> Newton {
        Newton::with_options(NewtonOptions {
            certified_stop: Some(CertifiedStop {
                tol,
                max_shift: 1e-8,
            }),
            ..NewtonOptions::default()
        })
    }

    fn crit(tol: f64) -> Criterion {
        Criterion {
            tol,
            max_iter: 200,
            ..Criterion::default()
        }
    }

    #[test]
    fn certified_stop_ends_early_at_a_positive_definite_state() {
        let tight = crit(1e-12);
        let (mut x0, mut x1) = (vec![-1.2, 1.0], vec![-1.2, 1.0]);
        let plain = Newton::new().minimize(&Rosenbrock, &mut x0, &tight);
        let r = certified(1e-3).minimize(&Rosenbrock, &mut x1, &tight);
        assert_eq!(r.status, Status::Converged, "{r:?}");
        assert!(r.residual <= 1e-3 && r.residual > 1e-12, "{r:?}");
        assert!(r.iterations < plain.iterations, "{r:?} vs {plain:?}");
    }

    #[test]
    fn certified_stop_refuses_a_state_that_needs_a_large_shift() {
        // Near the saddle (0, 1e-3) the residual is 4e-6, below both tolerances, and
        // H_yy = −4e-3: a plain tol 1e-4 stops there, the certificate refuses.
        let p = DoubleWell { c: 1e-3 };
        let mut x = vec![0.0, 1e-3];
        let plain = Newton::new().minimize(&p, &mut x.clone(), &crit(1e-4));
        assert_eq!(plain.iterations, 0, "{plain:?}");
        let r = certified(1e-4).minimize(&p, &mut x, &crit(1e-10));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        // Stopped at a minimum: the residual 1e-4 allows |y − 1| ≤ 1e-4 / (8c) = 0.0125.
        assert!(
            r.iterations > 0 && (x[1] - 1.0).abs() < 0.0125,
            "{r:?} {x:?}"
        );
        assert!(r.energy < 1e-3 * p.c, "{r:?}");
    }

    #[test]
    fn soft_restart_follows_the_curvature_along_the_step() {
        let n = Newton::with_options(NewtonOptions {
            soft_restart: Some(1.0),
            ..NewtonOptions::default()
        });
        // pᵀ(H + λI)p = −gᵀp = 2e-8 |p|² at λ = 1e-8 (scale 1): pᵀHp/|p|² = 1e-8.
        let start = n.restart_value(-2e-8, 1.0, 1e-8, 1.0);
        assert!((start - 1e-8).abs() < 1e-20, "{start:e}");
        // Never more damping than the default restart, never below the zero threshold.
        assert_eq!(n.restart_value(-1.0, 1.0, 0.0, 1.0), LAMBDA_START_REL);
        assert_eq!(n.restart_value(-1e-20, 1.0, 0.0, 1.0), LAMBDA_MIN_REL);
        assert_eq!(
            Newton::new().restart_value(-2e-8, 1.0, 1e-8, 1.0),
            LAMBDA_START_REL
        );
    }

    #[test]
    fn the_report_counts_step_kinds_and_times_the_parts() {
        // A quadratic: one full unshifted Newton step, no convex stand-in.
        let q = BadMultiplier;
        let r = Newton::new().minimize(&q, &mut vec![1.0, -2.0], &crit(1e-10));
        assert_eq!((r.iterations, r.kinds), (1, StepKinds::default()), "{r:?}");
        // Next to the saddle of the double well the Hessian is indefinite and the problem has
        // no convex stand-in: shifted steps.
        let p = DoubleWell { c: 1e-3 };
        let r = Newton::new().minimize(&p, &mut vec![0.0, 1e-3], &crit(1e-10));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        let k = r.kinds;
        assert!(k.convex == 0 && k.shifted > 0, "{r:?}");
        assert!(k.shifted.max(k.shortened) <= r.iterations, "{r:?}");
        let t = r.phases;
        let parts = [
            t.assemble,
            t.analyze,
            t.lock_wait,
            t.factorize,
            t.solve,
            t.line_search,
        ];
        assert!(
            parts.iter().all(|x| *x >= 0.0) && t.factorize > 0.0,
            "{t:?}"
        );
        assert!(t.lock_wait <= t.analyze, "{t:?}");
    }

    #[test]
    fn converges_through_the_indefinite_region_of_rosenbrock() {
        let r = check_rosenbrock(&mut Newton::new(), 200);
        assert!(
            r.iterations < 100 && r.linear_solves >= r.iterations,
            "{r:?}"
        );
    }

    #[test]
    fn primal_dual_without_multipliers_is_the_primal_iteration() {
        let primal = check_rosenbrock(&mut Newton::new(), 200);
        let pd = NewtonOptions {
            primal_dual: true,
            ..NewtonOptions::default()
        };
        let r = check_rosenbrock(&mut Newton::with_options(pd), 200);
        // Rosenbrock has no penalty multipliers: the iteration stays primal.
        assert_eq!(
            (r.iterations, r.grad_evals, r.energy),
            (primal.iterations, primal.grad_evals, primal.energy)
        );
    }

    /// E = ½|x|² with a fake multiplier whose primal–dual matrix is 1e14·I: each step lowers E
    /// by less than rounding, so the primal–dual run stagnates; it then goes on as the primal
    /// iteration (exact Hessian I) and converges.
    struct BadMultiplier;

    impl Problem for BadMultiplier {
        fn n_dof(&self) -> usize {
            2
        }
        fn energy(&self, x: &[f64]) -> f64 {
            0.5 * (x[0] * x[0] + x[1] * x[1])
        }
        fn energy_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            g.copy_from_slice(x);
            self.energy(x)
        }
        fn hessian(&self, _x: &[f64]) -> SparseColMat<usize, f64> {
            self.diagonal(1.0)
        }
        fn force_scale(&self, _x: &[f64]) -> f64 {
            1.0
        }
        fn multipliers(&self, _x: &[f64]) -> Option<Vec<f64>> {
            Some(vec![0.0])
        }
        fn linearized_multipliers(&self, _x: &[f64], _dx: &[f64]) -> Vec<f64> {
            vec![0.0]
        }
        fn hessian_at_multipliers(&self, _x: &[f64], _y: &[f64]) -> SparseColMat<usize, f64> {
            self.diagonal(1e14)
        }
    }

    impl BadMultiplier {
        fn diagonal(&self, d: f64) -> SparseColMat<usize, f64> {
            let t = [
                Triplet::new(0, 0, d),
                Triplet::new(0, 1, 0.0),
                Triplet::new(1, 1, d),
            ];
            SparseColMat::try_new_from_triplets(2, 2, &t).unwrap()
        }
    }

    #[test]
    fn a_stagnating_primal_dual_run_goes_on_as_the_primal_iteration() {
        let pd = NewtonOptions {
            primal_dual: true,
            ..NewtonOptions::default()
        };
        let mut x = vec![1.0, -2.0];
        let r = Newton::with_options(pd).minimize(&BadMultiplier, &mut x, &crit(1e-10));
        assert_eq!(r.status, Status::Converged, "{r:?}");
        assert!(r.iterations > STAGNATION_ITERS, "{r:?}: it stagnated first");
        assert!(x.iter().all(|v| v.abs() < 1e-10), "{x:?}");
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
