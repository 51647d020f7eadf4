//! The mechanics of one network (issue 3): deformation, energy, forces, Hessian, stresses and
//! the exact linear response. Conventions: docs/model.md.

pub mod assembly;
pub mod convex;
pub mod defect;
pub mod deformation;
pub mod energy;
pub mod fixtures;
pub mod pattern;
pub mod problem;
pub mod response;
pub mod stress;
pub mod tension;

pub use deformation::{Deformation, Strain};
pub use energy::Material;
pub use problem::FiberProblem;
pub use response::{Response, ResponseSolver, ResponseStatus, linear_response};
pub use stress::{Observables, affine_modulus};

/// Bad input to the mechanics: names the parameter and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechanicsError {
    #[error("invalid {name} = {value}: must be {allowed}")]
    Param {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("invalid network: {0}")]
    Network(String),
    #[error("x has {got} entries, expected n_dof = {expected}")]
    DofCount { got: usize, expected: usize },
}

impl MechanicsError {
    pub fn param(name: &'static str, value: f64, allowed: &'static str) -> Self {
        MechanicsError::Param {
            name,
            value,
            allowed,
        }
    }
}
