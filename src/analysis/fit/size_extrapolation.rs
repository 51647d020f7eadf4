//! γ_c over box size (docs/claims.md, "γ_c over box size"): γ_c(s) = γ_∞ + a/s, fitted by
//! weighted least squares on the per-size means with their standard errors; the error of γ_∞
//! is that of the fit with the errors taken as known, (XᵀWX)⁻¹.

use crate::analysis::error::{AnalysisError, same_len};

/// γ_∞ and a of γ_c(s) = γ_∞ + a/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extrapolation {
    pub gamma_inf: f64,
    pub gamma_inf_se: f64,
    pub a: f64,
    pub sizes: usize,
}

/// The fit over the sizes with a finite mean and a positive standard error; at least two.
pub fn extrapolate(size: &[f64], mean: &[f64], se: &[f64]) -> Result<Extrapolation, AnalysisError> {
    same_len("mean", mean.len(), size.len())?;
    same_len("se", se.len(), size.len())?;
    let pts: Vec<(f64, f64, f64)> = (0..size.len())
        .filter(|&i| size[i] > 0.0 && mean[i].is_finite() && se[i] > 0.0 && se[i].is_finite())
        .map(|i| (1.0 / size[i], mean[i], 1.0 / (se[i] * se[i])))
        .collect();
    if pts.len() < 2 {
        return Err(AnalysisError::TooFew {
            name: "box sizes with a mean and a standard error",
            have: pts.len(),
            need: 2,
        });
    }
    // Normal equations of y = γ_∞ + a u, u = 1/s, weights w.
    let sum = |f: &dyn Fn(&(f64, f64, f64)) -> f64| pts.iter().map(f).sum::<f64>();
    let (s0, s1, s2) = (
        sum(&|p| p.2),
        sum(&|p| p.2 * p.0),
        sum(&|p| p.2 * p.0 * p.0),
    );
    let (t0, t1) = (sum(&|p| p.2 * p.1), sum(&|p| p.2 * p.0 * p.1));
    let det = s0 * s2 - s1 * s1;
    if !(det > 1e-12 * s0 * s2) {
        return Err(AnalysisError::Degenerate {
            name: "gamma_inf",
            why: "every size is the same",
        });
    }
    Ok(Extrapolation {
        gamma_inf: (s2 * t0 - s1 * t1) / det,
        gamma_inf_se: (s2 / det).sqrt(),
        a: (s0 * t1 - s1 * t0) / det,
        sizes: pts.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_one_over_size_law_is_recovered_with_its_propagated_error() {
        let size = [32.0, 64.0, 128.0];
        let mean: Vec<f64> = size.iter().map(|s| 0.15 + 2.0 / s).collect();
        let e = extrapolate(&size, &mean, &[0.01, 0.01, 0.01]).unwrap();
        assert!((e.gamma_inf - 0.15).abs() < 1e-12 && (e.a - 2.0).abs() < 1e-10);
        // Two sizes: γ_∞ = (s₂ y₂ − s₁ y₁)/(s₂ − s₁), its variance (s₂² σ₂² + s₁² σ₁²)/(s₂ − s₁)².
        let two = extrapolate(&size[..2], &mean[..2], &[0.01, 0.02]).unwrap();
        let se = (64f64.powi(2) * 4e-4 + 32f64.powi(2) * 1e-4).sqrt() / 32.0;
        assert!((two.gamma_inf_se - se).abs() < 1e-12, "{two:?}");
    }

    #[test]
    fn one_size_or_no_errors_is_not_an_extrapolation() {
        assert!(extrapolate(&[32.0], &[0.2], &[0.01]).is_err());
        assert!(extrapolate(&[32.0, 64.0], &[0.2, 0.18], &[f64::NAN, 0.01]).is_err());
        assert!(extrapolate(&[32.0, 32.0], &[0.2, 0.18], &[0.01, 0.01]).is_err());
    }
}
