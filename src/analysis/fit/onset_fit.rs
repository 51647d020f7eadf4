//! Fits of the onset strain across networks (paper Eqs. 11 and 13, Fig. 6) and of the onset
//! stresses (Fig. 2a inset):
//! - γ_g = A (l_c/L)² (Eq. 11): A with the exponent fixed at −2, and the free exponent;
//! - γ₀ = γ_g + B κ̃ (Eq. 13): A and B jointly, with γ_g = A (l_c/L)²;
//! - σ₀ ∝ κ̃ and σ₀ ≈ −τ₀.

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::{LineFit, median, power_law};

/// The architecture Eqs. 11 and 13 are fitted on: Fig. 6 is a 2D-lattice figure whose 3D and
/// Mikado data are "shown for comparison" (its caption), and Mikado's κ̃ is in other units
/// (docs/model.md). Fits over every architecture (scope `all`) are kept beside them.
pub const ONSET_ARCH: &str = "triangular";

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GammaGFit {
    /// A of Eq. 11 with the exponent fixed at −2: the geometric mean of γ_g (L/l_c)².
    pub a: f64,
    /// Standard error of A (delta method on the mean of ln A); 0 with a single network.
    pub a_se: f64,
    /// The free fit γ_g ∼ (L/l_c)^e (Eq. 11: e = −2).
    pub free: LineFit,
}

/// A and the free exponent from the floppy-limit onset strains γ_g of networks with L/l_c.
pub fn fit_gamma_g(l_over_lc: &[f64], gamma_g: &[f64]) -> Result<GammaGFit, AnalysisError> {
    same_len("gamma_g", gamma_g.len(), l_over_lc.len())?;
    let ln_a: Vec<f64> = l_over_lc
        .iter()
        .zip(gamma_g)
        .filter(|(l, g)| **l > 0.0 && **g > 0.0)
        .map(|(l, g)| g.ln() + 2.0 * l.ln())
        .collect();
    let free = power_law("gamma_g vs L/l_c", l_over_lc, gamma_g)?;
    let n = ln_a.len() as f64;
    let m = ln_a.iter().sum::<f64>() / n;
    let sd = (ln_a.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    Ok(GammaGFit {
        a: m.exp(),
        a_se: m.exp() * sd / n.sqrt(),
        free,
    })
}

/// One network at one κ̃ with its onset strain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetSample {
    pub l_over_lc: f64,
    pub kappa_tilde: f64,
    pub gamma_0: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetFit {
    pub a: f64,
    pub a_se: f64,
    pub b: f64,
    pub b_se: f64,
    pub n: usize,
}

/// A and B of γ₀ = A (l_c/L)² + B κ̃ (Eqs. 11, 13), least squares in relative residuals
/// (γ₀ spans decades across L/l_c), over samples with γ₀ ≤ `gamma_max`: Eq. 13 is linear in
/// κ̃ while rigid fibers saturate at γ₀ → 1, which it does not describe (fibernet uses 0.5).
pub fn fit_onset(samples: &[OnsetSample], gamma_max: f64) -> Result<OnsetFit, AnalysisError> {
    if gamma_max.is_nan() || gamma_max <= 0.0 {
        return Err(AnalysisError::Range {
            name: "gamma_max",
            value: gamma_max,
            allowed: "> 0",
        });
    }
    let rows: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| {
            s.l_over_lc > 0.0 && s.kappa_tilde >= 0.0 && s.gamma_0 > 0.0 && s.gamma_0 <= gamma_max
        })
        .map(|s| {
            (
                1.0 / (s.l_over_lc * s.l_over_lc * s.gamma_0),
                s.kappa_tilde / s.gamma_0,
            )
        })
        .collect();
    let n = rows.len();
    if n < 3 {
        return Err(AnalysisError::TooFew {
            name: "onset samples with gamma_0 <= gamma_max",
            have: n,
            need: 3,
        });
    }
    // Relative residual: 1 − A u − B v with u = (l_c/L)²/γ₀, v = κ̃/γ₀.
    let (suu, suv, svv) = rows.iter().fold((0.0, 0.0, 0.0), |a, (u, v)| {
        (a.0 + u * u, a.1 + u * v, a.2 + v * v)
    });
    let (su, sv) = rows.iter().fold((0.0, 0.0), |a, (u, v)| (a.0 + u, a.1 + v));
    let det = suu * svv - suv * suv;
    if det <= 1e-12 * suu * svv {
        return Err(AnalysisError::Degenerate {
            name: "onset samples",
            why: "L/l_c and kappa_tilde do not vary independently",
        });
    }
    let a = (su * svv - sv * suv) / det;
    let b = (sv * suu - su * suv) / det;
    let rss: f64 = rows
        .iter()
        .map(|(u, v)| (1.0 - a * u - b * v).powi(2))
        .sum();
    let s2 = rss / (n as f64 - 2.0);
    Ok(OnsetFit {
        a,
        a_se: (s2 * svv / det).sqrt(),
        b,
        b_se: (s2 * suu / det).sqrt(),
        n,
    })
}

/// σ₀ ∼ κ̃^slope (Fig. 2a inset: slope 1), and the median of σ₀/(−τ₀) (paper: ≈ 1).
pub fn onset_stress_scaling(
    kappa_tilde: &[f64],
    sigma_0: &[f64],
    tau_0: &[f64],
) -> Result<(LineFit, f64), AnalysisError> {
    same_len("tau_0", tau_0.len(), sigma_0.len())?;
    let fit = power_law("sigma_0 vs kappa_tilde", kappa_tilde, sigma_0)?;
    let ratios: Vec<f64> = sigma_0
        .iter()
        .zip(tau_0)
        .filter(|(_, t)| **t < 0.0)
        .map(|(s, t)| s / -t)
        .collect();
    let ratio = median(&ratios).ok_or(AnalysisError::TooFew {
        name: "tau_0 < 0",
        have: 0,
        need: 1,
    })?;
    Ok((fit, ratio))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq11_prefactor_and_exponent() {
        let l = [3.0, 6.0, 9.0, 15.0];
        let gg: Vec<f64> = l.iter().map(|x| 1.1 / (x * x)).collect();
        let f = fit_gamma_g(&l, &gg).unwrap();
        assert!((f.a - 1.1).abs() < 1e-12 && f.a_se < 1e-12 && (f.free.slope + 2.0).abs() < 1e-12);
    }

    #[test]
    fn eq13_recovers_a_and_b_and_ignores_saturated_rigid_fibers() {
        let mut s = Vec::new();
        for l in [3.0, 6.0, 9.0, 15.0] {
            for j in 0..8 {
                let kappa_tilde = 1e-6 * 10f64.powi(j);
                let g0 = 0.9 / (l * l) + 28.0 * kappa_tilde;
                s.push(OnsetSample {
                    l_over_lc: l,
                    kappa_tilde,
                    gamma_0: g0.min(1.0),
                });
            }
        }
        let f = fit_onset(&s, 0.5).unwrap();
        assert!(
            (f.a - 0.9).abs() < 1e-9 && (f.b - 28.0).abs() < 1e-7,
            "{f:?}"
        );
        let noisy: Vec<OnsetSample> = s
            .iter()
            .enumerate()
            .map(|(i, p)| OnsetSample {
                gamma_0: p.gamma_0 * (1.0 + 0.05 * ((i % 3) as f64 - 1.0)),
                ..*p
            })
            .collect();
        let g = fit_onset(&noisy, 0.5).unwrap();
        assert!(
            (g.b - 28.0).abs() < 3.0 * g.b_se + 1.0 && g.b_se > 0.0,
            "{g:?}"
        );
    }

    #[test]
    fn degenerate_onset_samples() {
        let same: Vec<OnsetSample> = (0..4)
            .map(|_| OnsetSample {
                l_over_lc: 3.0,
                kappa_tilde: 1e-4,
                gamma_0: 0.1,
            })
            .collect();
        assert!(fit_onset(&same, 0.5).is_err());
        assert!(fit_onset(&same, 0.0).is_err());
        assert!(fit_gamma_g(&[3.0], &[0.1]).is_err());
    }

    #[test]
    fn onset_stresses_scale_with_kappa() {
        let kappa_tilde = [1e-5, 1e-4, 1e-3];
        let s0: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| 3.0 * kappa_tilde)
            .collect();
        let t0: Vec<f64> = s0.iter().map(|s| -s / 1.1).collect();
        let (f, r) = onset_stress_scaling(&kappa_tilde, &s0, &t0).unwrap();
        assert!((f.slope - 1.0).abs() < 1e-12 && (r - 1.1).abs() < 1e-12);
    }
}
