//! One relaxed state of a sweep: minimize at fixed (γ, ε), then measure the observables and
//! the linear response (exact moduli and the tangents du/dγ, du/dε for the next warm start).

use crate::linalg::{FactorOptions, sym_upper_frobenius};
use anyhow::Result;

use super::protocol::{Solver, SweepProtocol};
use crate::mechanics::response::{Response, ResponseSolver, ResponseStatus};
use crate::mechanics::{Deformation, FiberProblem, Observables};
use crate::minimize::fire::Fire;
use crate::minimize::lbfgs::Lbfgs;
use crate::minimize::newton::{Newton, NewtonOptions};
use crate::minimize::{Criterion, Minimizer, Phases, Problem, Report, Status, StepKinds, timed};

/// A relaxed state on the sweep path.
#[derive(Clone, Debug)]
pub struct State {
    /// Applied (signed) shear strain and normal strain.
    pub gamma: f64,
    pub eps: f64,
    pub u: Vec<f64>,
    pub obs: Observables,
    /// Linear response at (γ, ε, u): K, dσ/dε, dτ/dγ, dτ/dε and the tangents.
    pub response: Response,
    /// The worst status of the relaxations and responses that produced this state.
    pub status: Status,
    pub residual: f64,
}

/// Work done, summed over relaxations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cost {
    pub iterations: usize,
    pub grad_evals: usize,
    pub linear_solves: usize,
    /// The minimizer's wall time by part.
    pub phases: Phases,
    /// Wall seconds of the linear responses and observables.
    pub response_s: f64,
    /// The accepted Newton steps by kind.
    pub kinds: StepKinds,
}

impl Cost {
    pub fn add_report(&mut self, r: &Report) {
        self.iterations += r.iterations;
        self.grad_evals += r.grad_evals;
        self.linear_solves += r.linear_solves;
        self.phases.add(r.phases);
        self.kinds.add(r.kinds);
    }

    pub fn add(&mut self, c: Cost) {
        self.iterations += c.iterations;
        self.grad_evals += c.grad_evals;
        self.linear_solves += c.linear_solves;
        self.phases.add(c.phases);
        self.response_s += c.response_s;
        self.kinds.add(c.kinds);
    }
}

/// The less successful of two statuses (Converged is the best).
pub fn worse(a: Status, b: Status) -> Status {
    let rank = |s| match s {
        Status::Converged => 0,
        Status::Ambiguous | Status::Kappa0Limit => 1,
        Status::MaxIterations => 1,
        Status::Stalled => 2,
        Status::NonFinite => 3,
    };
    if rank(b) > rank(a) { b } else { a }
}

/// Largest Hessian eigenvalue bound by Gershgorin's theorem, from the upper triangle.
pub fn gershgorin_bound(p: &dyn Problem, x: &[f64]) -> f64 {
    let h = p.hessian(x);
    let mut rows = vec![0.0; h.nrows()];
    for j in 0..h.ncols() {
        for (i, v) in h.row_idx_of_col(j).zip(h.val_of_col(j)) {
            rows[i] += v.abs();
            if i != j {
                rows[j] += v.abs();
            }
        }
    }
    rows.into_iter().fold(0.0, f64::max)
}

/// A failed linear response leaves the state unverified as a stable minimum: `Stalled`.
pub fn response_status(s: ResponseStatus) -> Status {
    match s {
        ResponseStatus::Exact | ResponseStatus::Regularized { .. } => Status::Converged,
        ResponseStatus::Failed => Status::Stalled,
    }
}

/// Factor of the rounding level of the gradient in `Relaxer::criterion_for`.
pub const ROUNDING: f64 = 10.0;

/// Relaxes and measures one network along a protocol.
pub struct Relaxer<'a> {
    pub problem: FiberProblem<'a>,
    pub solver: Solver,
    pub criterion: Criterion,
    /// An iteration cap below the criterion's (a probe of `sweep::record`), if set.
    pub cap: Option<usize>,
    /// Kept across relaxations: both reuse the symbolic factorization of the pattern.
    newton: Newton,
    response: ResponseSolver,
}

impl<'a> Relaxer<'a> {
    pub fn new(problem: FiberProblem<'a>, p: &SweepProtocol) -> Self {
        let criterion = Criterion {
            tol: p.tol,
            max_iter: p.max_iter,
            ..Criterion::default()
        };
        let response = ResponseSolver::with_ordering(&problem, p.ordering);
        Relaxer {
            problem,
            solver: p.solver,
            criterion,
            cap: None,
            newton: Newton::with_options(NewtonOptions {
                primal_dual: p.solver == Solver::NewtonPd,
                factor: FactorOptions::ordered(p.ordering),
                ..NewtonOptions::default()
            }),
            response,
        }
    }

    /// Relaxes with the Newton variant `options` (measurements of solver experiments).
    pub fn with_newton(mut self, options: NewtonOptions) -> Self {
        self.newton = Newton::with_options(options);
        self
    }

    /// The criterion of one relaxation at (γ, ε) from `u`. Its absolute floor makes the
    /// test |g| ≤ max(tol · force_scale, g_round) with the rounding level of the gradient
    /// g_round = ROUNDING · ε_mach · s · ‖H(u)‖_F: s = |γ| + |ε| + max|u| is the size of the
    /// displacements the segment vectors carry, whose rounding (~ ε_mach s per coordinate)
    /// the Hessian maps onto the node forces. Below g_round no solver can lower |g| (a floppy
    /// κ = 0 state relaxing to zero energy, a tolerance finer than machine precision at
    /// κ̃ ~ 1e-8, or the stiff short segments and hinges of a Mikado network, ℓ_j down to
    /// 1e-5 L). Above it the test is the shared `Criterion`.
    fn criterion_for(&self, gamma: f64, eps: f64, u: &[f64]) -> Criterion {
        let s = gamma.abs() + eps.abs() + u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let h = self.problem.hessian(u);
        let g_round = ROUNDING * f64::EPSILON * s * sym_upper_frobenius(h.as_ref());
        Criterion {
            abs_floor: self.criterion.abs_floor.max(g_round / self.criterion.tol),
            max_iter: self
                .cap
                .map_or(self.criterion.max_iter, |c| c.min(self.criterion.max_iter)),
            ..self.criterion
        }
    }

    /// Relaxes from `u` at (γ, ε) and measures the state.
    pub fn relax(
        &mut self,
        gamma: f64,
        eps: f64,
        mut u: Vec<f64>,
        cost: &mut Cost,
    ) -> Result<State> {
        self.problem.set_deformation(Deformation { gamma, eps })?;
        let c = self.criterion_for(gamma, eps, &u);
        let (p, c) = (&self.problem, &c);
        let report = match self.solver {
            Solver::Newton | Solver::NewtonPd => self.newton.minimize(p, &mut u, c),
            Solver::Lbfgs => Lbfgs::default().minimize(p, &mut u, c),
            Solver::Fire => Fire::for_max_curvature(gershgorin_bound(p, &u)).minimize(p, &mut u, c),
        };
        cost.add_report(&report);
        self.measure(gamma, eps, u, report.status, report.residual, cost)
    }

    /// Measures the state (γ, ε, u) without relaxing it, e.g. the stress-free reference state.
    pub fn measure(
        &mut self,
        gamma: f64,
        eps: f64,
        u: Vec<f64>,
        status: Status,
        residual: f64,
        cost: &mut Cost,
    ) -> Result<State> {
        self.problem.set_deformation(Deformation { gamma, eps })?;
        let (response, obs) = timed(&mut cost.response_s, || {
            let response = self.response.solve(&self.problem, &u);
            (response, self.problem.observables(&u))
        });
        cost.linear_solves += 1;
        let status = worse(status, response_status(response.status));
        Ok(State {
            gamma,
            eps,
            u,
            obs,
            response,
            status,
            residual,
        })
    }
}
