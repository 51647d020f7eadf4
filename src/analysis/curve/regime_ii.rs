//! The regime-II window γ₀ ≤ γ ≤ γ_c of one curve, with both of its ends: the onset state at
//! γ₀ and the state interpolated at γ_c (log–log between the bracketing steps, unless a step
//! lies at γ_c). A coarse strain grid with no step, or one, inside the window (the paper
//! profile's 6 per decade often has one) still gives at least two points.

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::interp_loglog;

/// Points (x, y) of the window: `start` = (x, y) at γ₀, the steps with γ₀ < γ ≤ γ_c, and
/// (x, y) interpolated at γ_c; non-finite points are left out.
pub fn window_with_ends(
    gamma: &[f64],
    x: &[f64],
    y: &[f64],
    start: (f64, f64),
    gamma_0: f64,
    gamma_c: f64,
) -> Result<Vec<(f64, f64)>, AnalysisError> {
    same_len("x", x.len(), gamma.len())?;
    same_len("y", y.len(), gamma.len())?;
    if !(gamma_0 > 0.0 && gamma_c > gamma_0) {
        return Err(AnalysisError::Range {
            name: "gamma_c",
            value: gamma_c,
            allowed: "gamma_c > gamma_0 > 0",
        });
    }
    let ok = |i: usize| gamma[i].is_finite() && x[i].is_finite() && y[i].is_finite();
    let mut window = vec![start];
    window.extend(
        (0..gamma.len())
            .filter(|&i| ok(i) && gamma[i] > gamma_0 && gamma[i] <= gamma_c)
            .map(|i| (x[i], y[i])),
    );
    if !gamma.iter().any(|g| *g == gamma_c)
        && let Some(i) = (1..gamma.len())
            .find(|&i| ok(i - 1) && ok(i) && gamma[i - 1] < gamma_c && gamma[i] > gamma_c)
    {
        let at = |v: &[f64]| interp_loglog(gamma[i - 1], v[i - 1], gamma[i], v[i], gamma_c);
        window.push((at(x), at(y)));
    }
    window.retain(|p| p.0.is_finite() && p.1.is_finite());
    Ok(window)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_are_added_and_the_gamma_c_end_interpolated_in_log_log() {
        let gamma = [0.01, 0.1, 1.0];
        let x = [1.0, 10.0, 100.0];
        let y = [1.0, 100.0, 10000.0];
        let w = window_with_ends(&gamma, &x, &y, (2.0, 4.0), 0.02, 0.5).unwrap();
        assert_eq!(w.len(), 3);
        assert_eq!((w[0], w[1]), ((2.0, 4.0), (10.0, 100.0)));
        assert!((w[2].0 - 50.0).abs() < 1e-9 && (w[2].1 - 2500.0).abs() < 1e-6);
        assert!(window_with_ends(&gamma, &x, &y, (2.0, 4.0), 0.5, 0.02).is_err());
        assert!(window_with_ends(&gamma, &x[..2], &y, (2.0, 4.0), 0.02, 0.5).is_err());
    }
}
