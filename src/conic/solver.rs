//! The one call of the interior-point solver Clarabel: settings, status, what comes back.
//!
//! Settings (issue 29; they solved every case of the prototype): tol_feas =
//! tol_gap_rel = 1e-12, tol_gap_abs = 1e-14 (the default 1e-8 put K 5–30% off at the first
//! rigid strain), static regularization 1e-10 (the default with tight tolerances ended in
//! "insufficient progress" on FCC n = 6), one thread, silent. The LDL backend: see
//! `ldl_method`.

use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
};

use super::ConicError;
use super::program::ConeProgram;

/// What the solver returned; only built for Solved and AlmostSolved (`solve`) or for an
/// infeasibility certificate (`Outcome::Infeasible`).
#[derive(Clone, Debug)]
pub struct ConeSolution {
    /// Primal unknowns.
    pub x: Vec<f64>,
    /// Dual variables, one block per cone (z ∈ K*, for SOC (z₀, z₁…) with |z₁…| ≤ z₀).
    pub z: Vec<f64>,
    pub status: SolverStatus,
    pub iterations: u32,
    /// Seconds inside the solver (setup and factorizations included).
    pub solve_time: f64,
    /// |primal − dual objective| and that relative to the objectives.
    pub gap_abs: f64,
    pub gap_rel: f64,
    pub objective: f64,
}

/// A solution, or a certificate that the primal (`PrimalInfeasible`) or the dual
/// (`DualInfeasible`: the primal is unbounded) has no feasible point.
#[derive(Clone, Debug)]
pub enum Outcome {
    Solved(ConeSolution),
    Infeasible {
        status: SolverStatus,
        iterations: u32,
    },
}

/// Solves `p`; a status other than solved, almost solved or an infeasibility certificate is
/// an error naming it (never a number).
pub fn solve(p: &ConeProgram) -> Result<Outcome, ConicError> {
    let mut solver = DefaultSolver::new(&p.p, &p.q, &p.a, &p.b, &p.cones, settings())
        .map_err(|e| ConicError::Network(format!("cone program rejected by Clarabel: {e}")))?;
    solver.solve();
    let s = &solver.solution;
    match s.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Outcome::Solved(ConeSolution {
            x: s.x.clone(),
            z: s.z.clone(),
            status: s.status,
            iterations: s.iterations,
            solve_time: s.solve_time,
            gap_abs: solver.info.gap_abs,
            gap_rel: solver.info.gap_rel,
            objective: s.obj_val,
        })),
        SolverStatus::PrimalInfeasible
        | SolverStatus::DualInfeasible
        | SolverStatus::AlmostPrimalInfeasible
        | SolverStatus::AlmostDualInfeasible => Ok(Outcome::Infeasible {
            status: s.status,
            iterations: s.iterations,
        }),
        status => Err(ConicError::NotSolved {
            status: status.to_string(),
            iterations: s.iterations,
        }),
    }
}

/// Solves `p`, which has a solution: an infeasibility certificate is an error too.
pub fn solve_feasible(p: &ConeProgram) -> Result<ConeSolution, ConicError> {
    match solve(p)? {
        Outcome::Solved(s) => Ok(s),
        Outcome::Infeasible { status, iterations } => Err(ConicError::NotSolved {
            status: status.to_string(),
            iterations,
        }),
    }
}

/// The settings of the module doc (public for the settings comparison of `examples/conic_settings.rs`).
pub fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .tol_feas(1e-12)
        .tol_gap_rel(1e-12)
        .tol_gap_abs(1e-14)
        .static_regularization_constant(1e-10)
        .max_threads(1)
        .verbose(false)
        .direct_solve_method(ldl_method().to_owned())
        .build()
        .expect("the fixed solver settings are valid")
}

/// The sparse LDLᵀ backend: faer's when fibernet's feature `conic-faer` (default; it builds
/// Clarabel's `faer-sparse`) is on, else Clarabel's QDLDL (measured: docs/speed.md, sessions 15
/// and 16: faer 3–10× faster in 3D, 2.5–2.8× on the 2D W = 64 QPs, as fast at W = 32).
pub fn ldl_method() -> &'static str {
    if cfg!(feature = "conic-faer") {
        "faer"
    } else {
        "qdldl"
    }
}
