//! Minimizers behind one interface: the `Problem` (energy, gradient, Hessian) is separate
//! from the solver, and every solver returns an honest `Report`.

pub mod criterion;
pub mod fire;
pub mod lbfgs;
pub mod newton;
pub mod problem;
mod saddle;
pub mod status;

pub use criterion::Criterion;
pub use problem::Problem;
pub use status::{Phases, Report, Status, StepKinds, timed};

/// A minimizer: drives `x` towards a local minimum of `p` until `c` is met.
pub trait Minimizer {
    fn name(&self) -> &'static str;
    fn minimize(&mut self, p: &dyn Problem, x: &mut [f64], c: &Criterion) -> Report;
}
