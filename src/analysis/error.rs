//! The one error type of the analysis: every message names the parameter and what is allowed.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    /// Input slices that must pair up element by element have different lengths.
    #[error("{name}: {len} values, expected {expected} (one per strain step or point)")]
    Length {
        name: &'static str,
        len: usize,
        expected: usize,
    },
    /// Too few usable (finite, in-range) points for the requested estimate.
    #[error("{name}: {have} usable points, at least {need} required")]
    TooFew {
        name: &'static str,
        have: usize,
        need: usize,
    },
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: allowed range is {allowed}")]
    Range {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// The data do not determine the quantity (e.g. all abscissae equal).
    #[error("{name}: not determined by the data ({why})")]
    Degenerate {
        name: &'static str,
        why: &'static str,
    },
}

/// Check that `len == expected`, naming the slice in the error.
pub fn same_len(name: &'static str, len: usize, expected: usize) -> Result<(), AnalysisError> {
    if len == expected {
        Ok(())
    } else {
        Err(AnalysisError::Length {
            name,
            len,
            expected,
        })
    }
}
