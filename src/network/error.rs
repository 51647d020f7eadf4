//! Errors of network generation; every message names the parameter and its allowed range.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum NetworkError {
    /// A parameter outside its allowed range.
    #[error("{param} = {value} is not allowed: {allowed}")]
    OutOfRange {
        param: &'static str,
        value: String,
        allowed: &'static str,
    },
    /// A target (z or L/l_c) that no p or density in the allowed range reaches.
    #[error("target {target} = {value} is unreachable for {arch}: reachable range is {reachable}")]
    Unreachable {
        target: &'static str,
        value: f64,
        arch: &'static str,
        reachable: String,
    },
    /// Nothing survives dilution and pruning.
    #[error("the network is empty after pruning ({context}); increase p or the density")]
    Empty { context: String },
}

impl NetworkError {
    pub(crate) fn range(param: &'static str, value: impl ToString, allowed: &'static str) -> Self {
        NetworkError::OutOfRange {
            param,
            value: value.to_string(),
            allowed,
        }
    }
}
