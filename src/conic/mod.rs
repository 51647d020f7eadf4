//! κ = 0 as a convex program (issue 29; docs/model.md, "κ = 0 as a cone program").
//!
//! At κ = 0 every joint is free and every bond carries a midpoint, so a segment's stretching
//! energy may be replaced by its tension-only form (μ/2ℓ) max(|d| − ℓ, 0)², convex in d, and d
//! is affine in (positions, γ). Hence γ_c is a second-order cone program and E_min(γ) a conic
//! QP, both solved by Clarabel (interior point) on the reduced network:
//! - `reduce`: dangling trees pruned, chains of degree-2 nodes merged into cables;
//! - `dofs`: which nodes carry unknowns (one pinned per connected piece);
//! - `cones`: the cone rows of the cables, |d_c(u, γ)| ≤ ℓ_c (+ t_c);
//! - `program`: the two problems (constraints, objective) as data;
//! - `solver`: the one Clarabel call, its settings and status;
//! - `rigidity`: γ_c and its certificate (the dual tensions of the critical backbone);
//! - `energy`: E_min, σ, τ at one strain, the minimizer polished by Newton (`polish`) where it
//!   converges; `stiffness`: K by linear response on the taut cables;
//! - `tension`: the tension-only energy of one cable (value, gradient, Hessian);
//! - `onset`: the onset of extensive rigidity, where K first reaches a fraction of G_aff;
//! - `cli`: `fibernet rigidity`; `fixtures`: hand-built networks with known answers.

pub mod cli;
pub mod cones;
pub mod dofs;
pub mod energy;
pub mod fixtures;
pub mod onset;
pub mod polish;
pub mod program;
pub mod reduce;
pub mod rigidity;
pub mod solver;
pub mod stiffness;
pub mod tension;

pub use cli::{RigidityArgs, run_rigidity};
pub use energy::{EnergyState, min_energy};
pub use onset::{COUNTED_FRACTION, ONSET_FRACTIONS, Onset, OnsetScan, rigidity_onset};
pub use reduce::{Reduced, reduce};
pub use rigidity::{Rigidity, critical_strain, critical_strain_of};
pub use stiffness::{Stiffness, stiffness};

/// What went wrong in the conic κ = 0 mechanics; every variant names the cause.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConicError {
    #[error(
        "never rigid in direction {direction:+}: no strain makes a cable taut (solver status \
         {status}: the problem max ±γ is unbounded; e.g. no strand spans the box)"
    )]
    NeverRigid { direction: f64, status: String },
    #[error(
        "the conic solver ended with status {status} after {iterations} iterations: no number \
         is reported"
    )]
    NotSolved { status: String, iterations: u32 },
    #[error("invalid {name} = {value}: must be {allowed}")]
    Param {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("invalid network for the conic κ = 0 model: {0}")]
    Network(String),
    #[error("linear response on the taut cables: {0}")]
    Response(String),
}
