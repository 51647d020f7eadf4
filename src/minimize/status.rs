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
    /// A sweep row from the κ̃ → 0 limit (`sweep::limit`): the κ = 0 state's σ, τ, K and U
    /// standing for the κ̃ > 0 state's, u_bend unknown.
    Kappa0Limit,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Stalled => "stalled",
            Status::NonFinite => "non_finite",
            Status::Ambiguous => "ambiguous",
            Status::Kappa0Limit => "kappa0_limit",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        [
            Status::Converged,
            Status::MaxIterations,
            Status::Stalled,
            Status::NonFinite,
            Status::Ambiguous,
            Status::Kappa0Limit,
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
    /// Where the wall time went (Newton; zero for the gradient-only solvers).
    pub phases: Phases,
    /// What kind of Newton steps were accepted (zero for the gradient-only solvers).
    pub kinds: StepKinds,
}

/// Counts of accepted Newton steps by kind (issue 30: why the iterations are many).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepKinds {
    /// Taken with the convex stand-in (the Hessian was indefinite).
    pub convex: usize,
    /// Taken with a nonzero Levenberg–Marquardt shift.
    pub shifted: usize,
    /// Shortened by the line search (α < 1).
    pub shortened: usize,
}

impl StepKinds {
    pub fn add(&mut self, o: StepKinds) {
        self.convex += o.convex;
        self.shifted += o.shifted;
        self.shortened += o.shortened;
    }
}

/// Wall-clock seconds of a solve by part (issue 30: where the time goes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Phases {
    /// Building Hessians (exact, convex stand-in, primal–dual).
    pub assemble: f64,
    /// Symbolic analysis of the Cholesky, the fill-reducing ordering included.
    pub analyze: f64,
    /// Of `analyze`: waiting for the METIS lock (`linalg::metis`).
    pub lock_wait: f64,
    /// Numeric factorizations, failed ones included.
    pub factorize: f64,
    /// Triangular solves with their refinement.
    pub solve: f64,
    /// Energy and gradient evaluations of the line search.
    pub line_search: f64,
    /// The saddle test and escape, everything in them included.
    pub saddle: f64,
}

impl Phases {
    pub fn add(&mut self, o: Phases) {
        self.assemble += o.assemble;
        self.analyze += o.analyze;
        self.lock_wait += o.lock_wait;
        self.factorize += o.factorize;
        self.solve += o.solve;
        self.line_search += o.line_search;
        self.saddle += o.saddle;
    }
}

/// Runs `f`, adding its wall time in seconds to `acc`.
pub fn timed<T>(acc: &mut f64, f: impl FnOnce() -> T) -> T {
    let clock = std::time::Instant::now();
    let out = f();
    *acc += clock.elapsed().as_secs_f64();
    out
}
