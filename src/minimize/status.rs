//! What a solve reports: how it ended and what it cost.

use serde::{Deserialize, Serialize};

/// How a minimization ended. Only `Converged` means the criterion was met.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Status {
    Converged,
    MaxIterations,
    /// No further decrease possible (line search / trust region failed) above tolerance.
    Stalled,
    /// A NaN or infinity appeared in the energy or gradient.
    NonFinite,
    /// κ = 0 by the cone program: the state is solved, but K is not resolved: it depends on
    /// which near-slack cables count as taut (`conic::stiffness`), or the duality gap exceeds
    /// `conic::energy::MAX_GAP_TO_ENERGY` of the energy.
    Ambiguous,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Stalled => "stalled",
            Status::NonFinite => "non_finite",
            Status::Ambiguous => "ambiguous",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        [
            Status::Converged,
            Status::MaxIterations,
            Status::Stalled,
            Status::NonFinite,
            Status::Ambiguous,
        ]
        .into_iter()
        .find(|st| st.as_str() == s)
    }
}

/// The outcome and cost of one minimization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    pub status: Status,
    pub iterations: usize,
    pub grad_evals: usize,
    pub hessian_evals: usize,
    pub linear_solves: usize,
    /// Final residual as defined by `Criterion::residual`.
    pub residual: f64,
    pub energy: f64,
}
