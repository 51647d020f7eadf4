//! The error of a sweep parameter out of range, shared by the protocol and its recording rules
//! (its own module, so that `protocol` uses `record` and neither imports the other back).

use thiserror::Error;

/// A protocol parameter outside its allowed range.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("invalid sweep parameter {parameter} = {value}: allowed is {allowed}")]
pub struct ProtocolError {
    pub parameter: &'static str,
    pub value: String,
    pub allowed: &'static str,
}
