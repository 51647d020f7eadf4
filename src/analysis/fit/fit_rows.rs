//! Rows of the fits tables (`fits`, `fits_global`): a value with or without an error estimate.

use crate::analysis::frames::FitRow;
use crate::analysis::regression::LineFit;

/// Half-width of a 95% interval in standard errors (least-squares estimates).
const Z95: f64 = 1.96;

/// A value without an error estimate.
pub fn plain(quantity: &str, scope: &str, value: f64, n: usize, method: &str) -> FitRow {
    FitRow {
        quantity: quantity.into(),
        scope: scope.into(),
        value,
        stderr: f64::NAN,
        ci_low: f64::NAN,
        ci_high: f64::NAN,
        n,
        method: method.into(),
    }
}

/// A least-squares estimate with its standard error and the ±1.96 se interval.
pub fn se_row(quantity: &str, scope: &str, value: f64, se: f64, n: usize, method: &str) -> FitRow {
    FitRow {
        quantity: quantity.into(),
        scope: scope.into(),
        value,
        stderr: se,
        ci_low: value - Z95 * se,
        ci_high: value + Z95 * se,
        n,
        method: method.into(),
    }
}

/// A least-squares slope (its error is not estimated, NaN, through two points).
pub fn slope_row(quantity: &str, scope: &str, f: &LineFit, method: &str) -> FitRow {
    se_row(
        quantity,
        scope,
        f.slope,
        if f.n > 2 { f.slope_se } else { f64::NAN },
        f.n,
        method,
    )
}
